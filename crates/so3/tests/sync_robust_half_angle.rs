//! Closed-loop claims of Section 3.3.5 for the robust optimal-norm laws, in `f64`
//! and `f32`: (3.77)–(3.79) on the 13-agent tree of Fig. 3.13 under
//! `δ = 10 sin(t)[1, 1, 1]` N·m, and (3.82) on the 6-agent line of Fig. 3.14 with the
//! ultimate bound (3.87).
//!
//! Tolerances: `V` rises per step by at most `h·r + tol_v·V(0)` (`r = l m φ ΣΔᵢ/4` for
//! the boundary-layer sign law; `tol_v = 1e-9` f64, `2e-5` f32); the bound (3.87) is
//! checked with a relative slack of `tol_v`.
#![allow(clippy::pedantic, clippy::unwrap_used)]

mod harness;

use formation_so3::Real;
use formation_so3::attitude_error::AntipodalPolicy;
use formation_so3::sync::{
    Adaptation, HalfAngleRobustSign, HalfAngleRobustSmooth, Inertia, SignRobust, SmoothRobust,
    SyncGains, UltimateBound, half_angle_adaptive_lyapunov, half_angle_disagreement,
    half_angle_lyapunov,
};
use harness::*;
use nalgebra::{Matrix3, Vector3};

macro_rules! robust_tests {
    ($mod:ident, $t:ty, $tol_v:expr) => {
        mod $mod {
            use super::*;
            type T = $t;

            #[test]
            fn given_fig_3_13_tree_under_10_sin_t_disturbance_when_law_3_77_3_79_runs_then_v_3_68_rises_at_most_by_the_layer_residual_and_agents_synchronize() {
                let omega_d = Vector3::z();
                let mut rng = Rng(51);
                let w0: Vec<_> = (0..13).map(|_| omega_d + rng.vec3() * 0.5).collect();
                let j0 = Matrix3::<T>::identity() * T::lit(0.5);
                let mut net: Net<T, Matrix3<T>> = network(&attitudes(7, 13, 1.2), &w0, &tree13(), |_| j0);
                let g = SyncGains::try_new(T::lit(5.0), T::lit(1.0), T::lit(1.0), omega_d.map(T::lit)).unwrap();
                let a = Adaptation::try_new(T::lit(1.0), T::lit(0.0)).unwrap();
                let phi = 0.1;
                let sg = SignRobust::try_new(Vector3::repeat(T::lit(10.0)), T::lit(phi)).unwrap();
                let law = HalfAngleRobustSign { sync: g, adaptation: a, sign: sg, policy: AntipodalPolicy::Printed };
                let laws = vec![law; 13];
                let residual = T::lit(13.0 * phi * 30.0 / 4.0);
                let dist = |_: usize, t: T| Vector3::repeat(t.sin() * T::lit(10.0));
                let v = |n: &Net<T, Matrix3<T>>| half_angle_adaptive_lyapunov(&n.states(), &n.inertias(), &n.estimates(), n.weight(), &g, &a, AntipodalPolicy::Printed);
                let v0 = v(&net);
                let psi0 = half_angle_disagreement(&net.states(), net.weight());
                let mut prev = v0;
                let h = T::lit(0.005);
                for _ in 0..6000 {
                    net.step(&laws, h, &dist, &mut identity_recv);
                    let now = v(&net);
                    assert!(now <= prev + h * residual + T::lit($tol_v) * v0, "V rose from {prev} to {now} at t = {}", net.t);
                    prev = now;
                }
                let psi = half_angle_disagreement(&net.states(), net.weight());
                let we = rate_error(&net, &omega_d.map(T::lit));
                eprintln!("(3.77) tree, {}: Ψ₂ {psi0} → {psi}, ‖Ω − Ω_d‖ = {we} at 30 s", stringify!($t));
                assert!(psi < psi0 * T::lit(1e-3), "Ψ₂ = {psi} (from {psi0})");
                // Inside the layer |sᵢ| ≤ φ, so ‖Ωʳ‖ ≤ √3 φ + ‖G‖ (measured 0.167 for φ = 0.1).
                assert!(we < T::lit(2.0 * phi), "‖Ω − Ω_d‖ = {we}");
            }

            /// Fig. 3.14: six agents on a line, `Δ = 20`, disturbance `‖δ‖ ≤ 20`.
            fn smooth_run(eps: f64) -> (T, T) {
                let omega_d = Vector3::z();
                let mut rng = Rng(61);
                let w0: Vec<_> = (0..6).map(|_| omega_d + rng.vec3()).collect();
                let mut net: Net<T, ()> = network(&attitudes(12, 6, 1.5), &w0, &line(6), |_| ());
                let g = SyncGains::try_new(T::lit(5.0), T::lit(1.0), T::lit(1.0), omega_d.map(T::lit)).unwrap();
                let r = SmoothRobust::try_new(T::lit(20.0), T::lit(eps)).unwrap();
                let laws: Vec<_> = (0..6)
                    .map(|k| HalfAngleRobustSmooth { sync: g, inertia: Inertia::try_new(inertia(k)).unwrap(), robust: r, policy: AntipodalPolicy::Printed })
                    .collect();
                let lambda2 = T::lit(2.0 * (1.0 - (core::f64::consts::PI / 6.0).cos()));
                let jmax = T::lit(1.0);
                let bound = UltimateBound::try_new(&g, lambda2, jmax, T::lit(6.0 * eps)).unwrap();
                let amp = 20.0 / 3.0_f64.sqrt() * 0.99;
                let dist = move |k: usize, t: T| Vector3::repeat((t + T::lit(k as f64)).sin() * T::lit(amp));
                let v = |n: &Net<T, ()>| half_angle_lyapunov(&n.states(), &n.inertias(), n.weight(), &g, AntipodalPolicy::Printed);
                let v0 = v(&net);
                let h = T::lit(0.002);
                let mut tail = T::lit(0.0);
                for i in 0..7500 {
                    net.step(&laws, h, &dist, &mut identity_recv);
                    let now = v(&net);
                    let b = bound.at(net.t, v0);
                    assert!(now <= b * (T::lit(1.0) + T::lit($tol_v)), "V = {now} above the bound (3.87) {b} at t = {}", net.t);
                    if i >= 5000 {
                        tail = tail.max(now);
                    }
                }
                eprintln!("(3.82) line, {}, ε = {eps}: V(0) = {v0}, max V on [10, 15] s = {tail}, β = {}, limit lΣε/β = {}", stringify!($t), bound.beta(), bound.limit());
                (tail, bound.limit())
            }

            #[test]
            fn given_fig_3_14_line_under_disturbance_when_law_3_82_runs_then_v_stays_below_the_bound_3_87_and_smaller_eps_is_tighter() {
                let (tail_a, limit_a) = smooth_run(1.0);
                let (tail_b, limit_b) = smooth_run(0.1);
                assert!(limit_b < limit_a);
                assert!(tail_b < tail_a, "ε = 0.1: max V on [10, 15] s = {tail_b}; ε = 1: {tail_a}");
            }
        }
    };
}

robust_tests!(f64_tests, f64, 1e-9);
robust_tests!(f32_tests, f32, 2e-5);
