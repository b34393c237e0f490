//! Closed-loop claims of Section 3.2 for the trace-error laws on the setup of the
//! thesis's Chapter 3 simulations (`Ω_d = [0, 0, 1]` rad/s), in `f64` and `f32`:
//! (3.13)+(3.20) (Figs. 3.6–3.7), (3.24)+(3.25) (Figs. 3.8–3.9), (3.32)–(3.34).
//!
//! Tolerances: per step `V` may rise by `h·r + tol_v·V(0)`, where `r` is the residual
//! the proof allows (`0` for (3.13), `β` of (3.179) for (3.24), `l m φ ΣΔᵢ/4` for the
//! sign law with boundary layer `φ`) and `tol_v` is `1e-9` (f64) or `2e-5` (f32).
#![allow(clippy::pedantic, clippy::unwrap_used)]

mod harness;

use formation_so3::Real;
use formation_so3::sync::{
    Adaptation, SignRobust, SmoothRobust, SyncGains, TraceAdaptive, TraceRobustSign,
    TraceRobustSmooth, trace_disagreement, trace_lyapunov, trace_robust_bound,
    trace_robust_measure,
};
use harness::*;
use nalgebra::{Matrix3, Vector3};

fn disturbance<T: Real>(amplitude: f64) -> impl Fn(usize, T) -> Vector3<T> {
    move |k, t| Vector3::repeat((t + T::lit(k as f64)).sin() * T::lit(amplitude))
}

macro_rules! trace_tests {
    ($mod:ident, $t:ty, $tol_v:expr, $tol_end:expr) => {
        mod $mod {
            use super::*;
            type T = $t;

            #[test]
            fn given_fig_3_6_three_agents_complete_when_law_3_13_3_20_runs_then_v_3_14_never_increases_and_omega3_reaches_1_and_psi_3_177_vanishes() {
                let omega_d = Vector3::z();
                let mut rng = Rng(21);
                let w0: Vec<_> = (0..3).map(|_| rng.vec3()).collect();
                // Ĵ(0): a non-symmetric guess, to exercise the exact (transposed) gradient.
                let j0 = Matrix3::new(0.5, 0.1, 0.0, -0.1, 0.6, 0.05, 0.0, 0.0, 0.7).map(T::lit);
                let mut net: Net<T, Matrix3<T>> = network(&attitudes(9, 3, 1.5), &w0, &complete(3), |_| j0);
                let g = SyncGains::try_new(T::lit(5.0), T::lit(1.0), T::lit(1.0), omega_d.map(T::lit)).unwrap();
                let a = Adaptation::try_new(T::lit(1.0), T::lit(0.0)).unwrap();
                let laws = vec![TraceAdaptive { sync: g, adaptation: a }; 3];
                let v = |n: &Net<T, Matrix3<T>>| trace_lyapunov(&n.states(), &n.inertias(), &n.estimates(), n.weight(), &g, &a);
                let v0 = v(&net);
                let mut prev = v0;
                let h = T::lit(0.005);
                let od = omega_d.map(T::lit);
                for i in 0..3000 {
                    net.step(&laws, h, &no_disturbance, &mut identity_recv);
                    let now = v(&net);
                    assert!(now <= prev + T::lit($tol_v) * v0, "V rose from {prev} to {now} at t = {}", net.t);
                    prev = now;
                    if i == 999 {
                        // Fig. 3.6: Ω₃ of every agent in a band around 1 after ≈ 2 s (here 5 s, band 0.05).
                        assert!(net.agents.iter().all(|a| (a.state.omega.z - T::lit(1.0)).abs() < T::lit(0.05)));
                    }
                }
                let (we, psi) = (rate_error(&net, &od), trace_disagreement(&net.states(), net.weight()));
                // Ω converges slowly with adaptation (measured: 2.1e-3 at 15 s in both widths).
                assert!(we < T::lit(5e-3) && psi < T::lit($tol_end), "‖Ω − Ω_d‖ = {we}, Ψ = {psi}");
            }

            /// Figs. 3.8–3.9: three agents on a line, `λ_{K,M} = 1`, `μ = 5`, `α = 3`,
            /// `Δ = √300`, disturbance `10 sin(t + k)[1, 1, 1]` (`‖δ‖ ≤ 10√3`).
            fn robust_run(eps: f64, sigma: f64) -> (T, T) {
                let omega_d = Vector3::z();
                let mut rng = Rng(33);
                let w0: Vec<_> = (0..3).map(|_| omega_d + rng.vec3()).collect();
                let j0 = Matrix3::<T>::identity() * T::lit(0.5);
                let mut net: Net<T, Matrix3<T>> = network(&attitudes(4, 3, 1.5), &w0, &line(3), |_| j0);
                let g = SyncGains::try_new(T::lit(5.0), T::lit(3.0), T::lit(1.0), omega_d.map(T::lit)).unwrap();
                let a = Adaptation::try_new(T::lit(1.0), T::lit(sigma)).unwrap();
                let r = SmoothRobust::try_new(T::lit(300.0_f64.sqrt()), T::lit(eps)).unwrap();
                let laws = vec![TraceRobustSmooth { sync: g, adaptation: a, robust: r }; 3];
                let bound = trace_robust_bound(&g, &a, &r, T::lit(1.0), 3);
                let dist = disturbance::<T>(10.0);
                let v = |n: &Net<T, Matrix3<T>>| trace_lyapunov(&n.states(), &n.inertias(), &n.estimates(), n.weight(), &g, &a);
                let w = |n: &Net<T, Matrix3<T>>| trace_robust_measure(&n.states(), &n.inertias(), &n.estimates(), n.weight(), &g, &a);
                let v0 = v(&net);
                let mut prev = v0;
                let h = T::lit(0.002);
                let mut worst_tail = T::lit(0.0);
                for i in 0..10000 {
                    net.step(&laws, h, &dist, &mut identity_recv);
                    let now = v(&net);
                    // V̇ ≤ −W + β: V never rises by more than h β.
                    assert!(now <= prev + h * bound + T::lit($tol_v) * v0, "V rose from {prev} to {now} at t = {}", net.t);
                    prev = now;
                    if i >= 5000 {
                        worst_tail = worst_tail.max(w(&net));
                    }
                }
                eprintln!("(3.24) line, {}, ε = {eps}, σ = {sigma}: max W on [10, 20] s = {worst_tail}, bound {bound}", stringify!($t));
                (worst_tail, bound)
            }

            #[test]
            fn given_fig_3_8_line_under_disturbance_when_law_3_24_3_25_runs_then_trajectories_enter_the_set_3_178_3_179() {
                let (worst, bound) = robust_run(1.0, 1.0);
                assert!((bound - T::lit(7.5)).abs() < T::lit(1e-6), "(3.179): 15/2");
                assert!(worst <= bound, "W over t ∈ [10, 20] s reached {worst} > {bound}");
            }

            #[test]
            fn given_fig_3_9_small_eps_sigma_when_law_3_24_3_25_runs_then_the_set_3_180_is_tighter() {
                let (worst_small, bound_small) = robust_run(0.01, 0.01);
                let (worst_large, _) = robust_run(1.0, 1.0);
                assert!((bound_small - T::lit(0.075)).abs() < T::lit(1e-6), "(3.180): 0.15/2");
                assert!(worst_small <= bound_small, "W reached {worst_small} > {bound_small}");
                assert!(worst_small < worst_large, "tighter: {worst_small} vs {worst_large}");
            }

            #[test]
            fn given_disturbance_within_delta_when_sign_law_3_32_3_34_runs_with_a_boundary_layer_then_v_3_14_rises_at_most_by_the_layer_residual_and_agents_synchronize() {
                let omega_d = Vector3::z();
                let mut rng = Rng(41);
                let w0: Vec<_> = (0..3).map(|_| omega_d + rng.vec3()).collect();
                let j0 = Matrix3::<T>::identity() * T::lit(0.5);
                let mut net: Net<T, Matrix3<T>> = network(&attitudes(8, 3, 1.5), &w0, &complete(3), |_| j0);
                let g = SyncGains::try_new(T::lit(5.0), T::lit(1.0), T::lit(1.0), omega_d.map(T::lit)).unwrap();
                let a = Adaptation::try_new(T::lit(1.0), T::lit(0.0)).unwrap();
                let phi = 0.1;
                let sg = SignRobust::try_new(Vector3::repeat(T::lit(10.0)), T::lit(phi)).unwrap();
                let laws = vec![TraceRobustSign { sync: g, adaptation: a, sign: sg }; 3];
                let residual = T::lit(3.0 * phi * 30.0 / 4.0); // l m φ ΣΔᵢ / 4
                let dist = disturbance::<T>(10.0);
                let v = |n: &Net<T, Matrix3<T>>| trace_lyapunov(&n.states(), &n.inertias(), &n.estimates(), n.weight(), &g, &a);
                let v0 = v(&net);
                let mut prev = v0;
                let h = T::lit(0.002);
                for _ in 0..10000 {
                    net.step(&laws, h, &dist, &mut identity_recv);
                    let now = v(&net);
                    assert!(now <= prev + h * residual + T::lit($tol_v) * v0, "V rose from {prev} to {now} at t = {}", net.t);
                    prev = now;
                }
                // Inside the layer |sᵢ| ≲ φ: synchronized to O(φ) despite δ.
                assert!(rate_error(&net, &omega_d.map(T::lit)) < T::lit(2.0 * phi));
                assert!(trace_disagreement(&net.states(), net.weight()) < T::lit(0.1));
            }
        }
    };
}

trace_tests!(f64_tests, f64, 1e-9, 1e-4);
trace_tests!(f32_tests, f32, 2e-5, 1e-3);
