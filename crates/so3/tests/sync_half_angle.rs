//! Closed-loop claims of Section 3.3: Theorem 3.1 for (3.47) and Theorem 3.2 for
//! (3.67)+(3.73), on the setup of the thesis's Chapter 3 simulations (`Ω_d = [0, 0, 1]` rad/s,
//! `μ = 5`, `α = 1`), in `f64` and `f32`.
//!
//! Tolerances: `V` may rise by at most `tol_v · V(0)` in one step (integration and
//! rounding error; `1e-9` in f64, `2e-5` in f32, RKMK4 with `h = 5 ms`); at the end
//! `max ‖Ωₖ − Ω_d‖` and the disagreement `Ψ₂` are below `tol_end` (`1e-6`/`1e-3`).
#![allow(clippy::pedantic, clippy::unwrap_used)]

mod harness;

use formation_so3::attitude_error::AntipodalPolicy;
use formation_so3::rigid_body::AgentLaw;
use formation_so3::sync::{
    Adaptation, GainError, HalfAngleAdaptive, HalfAngleKnownInertia, Inertia, SyncGains,
    half_angle_adaptive_lyapunov, half_angle_disagreement, half_angle_lyapunov,
};
use formation_so3::{Real, SO3};
use harness::*;
use nalgebra::{Matrix3, Quaternion, Vector3};

fn sync<T: Real>(omega_d: Vector3<f64>) -> SyncGains<T> {
    SyncGains::try_new(T::lit(5.0), T::lit(1.0), T::lit(1.0), omega_d.map(T::lit)).unwrap()
}

/// Initial attitudes for the 13-agent tree with `Ψ₂(0) = 23.1443` (Section 3.5):
/// seeded directions, a common scale found by bisection.
fn tree_attitudes() -> Vec<SO3<f64>> {
    let edges = tree13();
    let psi = |scale: f64| {
        let net: Net<f64, ()> = network(
            &attitudes(7, 13, scale),
            &[Vector3::zeros(); 13],
            &edges,
            |_| (),
        );
        half_angle_disagreement(&net.states(), net.weight())
    };
    let (mut lo, mut hi) = (0.0, 2.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if psi(mid) < 23.1443 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let att = attitudes(7, 13, lo);
    assert!((psi(lo) - 23.1443).abs() < 1e-6);
    att
}

macro_rules! half_angle_tests {
    ($mod:ident, $t:ty, $tol_v:expr, $tol_end:expr) => {
        mod $mod {
            use super::*;

            #[test]
            fn given_three_agents_complete_graph_when_law_3_47_runs_then_v_3_48_never_increases_and_agents_synchronize() {
                let omega_d = Vector3::z();
                let mut rng = Rng(11);
                let att = attitudes(3, 3, 2.0);
                let w0: Vec<_> = (0..3).map(|_| rng.vec3()).collect();
                let mut net: Net<$t, ()> = network(&att, &w0, &complete(3), |_| ());
                let g = sync::<$t>(omega_d);
                let laws: Vec<_> = (0..3)
                    .map(|k| HalfAngleKnownInertia {
                        sync: g,
                        inertia: Inertia::try_new(inertia::<$t>(k)).unwrap(),
                        policy: AntipodalPolicy::Printed,
                    })
                    .collect();
                let v = |n: &Net<$t, ()>| half_angle_lyapunov(&n.states(), &n.inertias(), n.weight(), &g, AntipodalPolicy::Printed);
                let v0 = v(&net);
                let mut prev = v0;
                let h = <$t>::lit(0.005);
                for _ in 0..4000 {
                    net.step(&laws, h, &no_disturbance, &mut identity_recv);
                    let now = v(&net);
                    assert!(now <= prev + <$t>::lit($tol_v) * v0, "V rose from {prev} to {now} at t = {}", net.t);
                    prev = now;
                }
                let od = omega_d.map(<$t>::lit);
                assert!(rate_error(&net, &od) < <$t>::lit($tol_end));
                assert!(half_angle_disagreement(&net.states(), net.weight()) < <$t>::lit($tol_end));
            }

            #[test]
            fn given_13_agent_tree_at_psi2_23_1443_when_law_3_67_3_73_runs_then_v_3_68_never_increases_estimates_stay_symmetric_and_agents_synchronize() {
                let omega_d = Vector3::z();
                let att = tree_attitudes();
                let mut rng = Rng(5);
                let w0: Vec<_> = (0..13).map(|_| omega_d + rng.vec3() * 0.5).collect();
                // Ĵ(0) = 0.5 I for every agent (true J: harness::inertia).
                let j0 = Matrix3::<$t>::identity() * <$t>::lit(0.5);
                let mut net: Net<$t, Matrix3<$t>> = network(&att, &w0, &tree13(), |_| j0);
                let g = sync::<$t>(omega_d);
                let a = Adaptation::try_new(<$t>::lit(1.0), <$t>::lit(0.0)).unwrap();
                let law = HalfAngleAdaptive { sync: g, adaptation: a, policy: AntipodalPolicy::Printed };
                let laws = vec![law; 13];
                let v = |n: &Net<$t, Matrix3<$t>>| {
                    half_angle_adaptive_lyapunov(&n.states(), &n.inertias(), &n.estimates(), n.weight(), &g, &a, AntipodalPolicy::Printed)
                };
                let v0 = v(&net);
                let mut prev = v0;
                let h = <$t>::lit(0.01);
                let od = omega_d.map(<$t>::lit);
                let mut at_20s = (<$t>::lit(0.0), <$t>::lit(0.0));
                for i in 0..4000 {
                    if i == 2000 {
                        at_20s = (rate_error(&net, &od), half_angle_disagreement(&net.states(), net.weight()));
                    }
                    net.step(&laws, h, &no_disturbance, &mut identity_recv);
                    let now = v(&net);
                    assert!(now <= prev + <$t>::lit($tol_v) * v0, "V rose from {prev} to {now} at t = {}", net.t);
                    prev = now;
                    for ag in &net.agents {
                        assert_eq!(ag.estimate, ag.estimate.transpose(), "estimate lost symmetry");
                    }
                }
                // The tree is slow (measured in f64: ‖Ω − Ω_d‖ = 1.9e-3, Ψ₂ = 2.8e-4 at 40 s,
                // decaying ~ e^{−0.11 t}): both must be small and still shrinking.
                let (w_end, psi_end) = (rate_error(&net, &od), half_angle_disagreement(&net.states(), net.weight()));
                assert!(w_end < <$t>::lit(5e-3) && w_end < at_20s.0 * <$t>::lit(0.25), "rate error {w_end}, at 20 s {}", at_20s.0);
                assert!(psi_end < <$t>::lit(1e-3) && psi_end < at_20s.1 * <$t>::lit(0.1), "Ψ₂ {psi_end}, at 20 s {}", at_20s.1);
            }
        }
    };
}

half_angle_tests!(f64_tests, f64, 1e-9, 1e-6);
half_angle_tests!(f32_tests, f32, 2e-5, 1e-3);

#[test]
fn given_gains_below_theorem_3_1_when_validated_then_the_condition_is_named() {
    let e = SyncGains::try_new(0.2, 1.0, 2.0, Vector3::z()).unwrap_err();
    assert!(matches!(e, GainError::TheoremCondition { .. }), "{e}");
    assert!(SyncGains::try_new(0.25, 1.0, 2.0, Vector3::z()).is_ok());
    let e = SyncGains::try_new(5.0, f64::NAN, 1.0, Vector3::z()).unwrap_err();
    assert!(e.to_string().contains("alpha"), "{e}");
    let e = SyncGains::try_new(-1.0, 1.0, 1.0, Vector3::z()).unwrap_err();
    assert_eq!(
        e,
        GainError::NotPositive {
            gain: "mu",
            value: -1.0
        }
    );
    let e = GainError::from(
        Inertia::try_new(Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)).unwrap_err(),
    );
    assert_eq!(e, GainError::InertiaNotSymmetric { asymmetry: 0.5 });
    assert!(e.to_string().contains("`inertia`"));
    let e = GainError::from(
        Inertia::try_new(Matrix3::from_diagonal(&Vector3::new(f64::NAN, 1.0, 1.0))).unwrap_err(),
    );
    assert!(matches!(
        e,
        GainError::NotFinite {
            gain: "inertia",
            ..
        }
    ));
    let e = GainError::from(
        Inertia::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0))).unwrap_err(),
    );
    assert!(matches!(
        e,
        GainError::InertiaNotPositiveDefinite { order: 2, .. }
    ));
    let e = Adaptation::try_new(1.0, -0.1).unwrap_err();
    assert_eq!(
        e,
        GainError::Negative {
            gain: "sigma",
            value: -0.1
        }
    );
}

/// Two agents exactly a half-turn apart about `z`, at rest, `Ω_d = 0`.
fn antipodal_pair() -> (Net<f64, ()>, SyncGains<f64>) {
    let half_turn = SO3::from_quaternion(&Quaternion::new(0.0, 0.0, 0.0, 1.0)).unwrap();
    let mut net: Net<f64, ()> = network(
        &[SO3::identity(), half_turn],
        &[Vector3::zeros(); 2],
        &line(2),
        |_| (),
    );
    for a in &mut net.agents {
        a.inertia = Matrix3::identity();
    }
    (
        net,
        SyncGains::try_new(5.0, 1.0, 1.0, Vector3::zeros()).unwrap(),
    )
}

#[test]
fn given_agents_exactly_pi_apart_when_policy_is_printed_then_no_coupling_torque_and_they_stay_antipodal()
 {
    let (mut net, g) = antipodal_pair();
    let law = HalfAngleKnownInertia {
        sync: g,
        inertia: Inertia::try_new(Matrix3::identity()).unwrap(),
        policy: AntipodalPolicy::Printed,
    };
    let laws = [law, law];
    let start = net.states();
    for _ in 0..1000 {
        let tq = net.step(&laws, 0.01, &no_disturbance, &mut identity_recv);
        assert!(tq.iter().all(|u| *u == Vector3::zeros()));
    }
    assert_eq!(
        net.states(),
        start,
        "an exactly antipodal pair is an equilibrium of the printed branch"
    );
    assert_eq!(
        net.agents[0]
            .state
            .attitude
            .angle_to(&net.agents[1].state.attitude),
        core::f64::consts::PI
    );
}

#[test]
fn given_agents_exactly_pi_apart_when_policy_is_axis_then_both_get_the_same_axis_torque() {
    let (net, g) = antipodal_pair();
    let law = HalfAngleKnownInertia {
        sync: g,
        inertia: Inertia::try_new(Matrix3::identity()).unwrap(),
        policy: AntipodalPolicy::Axis,
    };
    let s = net.states();
    let n0 = [formation_so3::rigid_body::neighbor(
        1.0,
        s[1].attitude,
        s[1].omega,
    )];
    let n1 = [formation_so3::rigid_body::neighbor(
        1.0,
        s[0].attitude,
        s[0].omega,
    )];
    let u0 = law.output(0.0, &s[0], &(), &(), &n0).command;
    let u1 = law.output(0.0, &s[1], &(), &(), &n1).command;
    // μ α · (unit axis, largest component positive) on both: at a half-turn Q₁₂ = Q₂₁.
    assert_eq!(u0, Vector3::new(0.0, 0.0, 5.0));
    assert_eq!(u1, u0);
}

/// Fig. 3.3: four agents on a line, each neighbour pair `π − 0.1` apart.
fn fig_3_3() -> Vec<SO3<f64>> {
    let t = core::f64::consts::PI - 0.1;
    let r0 = SO3::exp(&Vector3::new(0.01, -0.02, 0.015));
    let r1 = r0 * SO3::exp(&(Vector3::x() * t));
    let r2 = r1 * SO3::exp(&(Vector3::y() * t));
    let r3 = r2 * SO3::exp(&(Vector3::x() * t));
    vec![r0, r1, r2, r3]
}

fn edge_angles<E: Integrable<f64>>(net: &Net<f64, E>) -> f64 {
    line(4)
        .iter()
        .map(|&(a, b)| {
            net.agents[a]
                .state
                .attitude
                .angle_to(&net.agents[b].state.attitude)
        })
        .sum()
}

#[test]
fn given_fig_3_3_line_near_pi_when_both_laws_run_with_equal_gains_then_the_optimal_norm_law_reduces_disagreement_faster_at_the_start()
 {
    use formation_so3::sync::TraceAdaptive;
    let omega_d = Vector3::z();
    let att = fig_3_3();
    let w0 = vec![omega_d; 4];
    let g = sync::<f64>(omega_d);
    // (3.47), known inertia.
    let mut opt: Net<f64, ()> = network(&att, &w0, &line(4), |_| ());
    let laws: Vec<_> = (0..4)
        .map(|k| HalfAngleKnownInertia {
            sync: g,
            inertia: Inertia::try_new(inertia(k)).unwrap(),
            policy: AntipodalPolicy::Printed,
        })
        .collect();
    // The trace law (3.13) with the exact inertia and a negligible adaptation gain.
    let mut tr: Net<f64, Matrix3<f64>> = network(&att, &w0, &line(4), inertia);
    let tlaw = TraceAdaptive {
        sync: g,
        adaptation: Adaptation::try_new(1e-12, 0.0).unwrap(),
    };
    let tlaws = vec![tlaw; 4];
    let theta0 = edge_angles(&opt);
    let window: f64 = 0.1;
    let h = 0.005;
    for _ in 0..(window / h).round() as usize {
        opt.step(&laws, h, &no_disturbance, &mut identity_recv);
        tr.step(&tlaws, h, &no_disturbance, &mut identity_recv);
    }
    let rate_opt = (theta0 - edge_angles(&opt)) / window;
    let rate_tr = (theta0 - edge_angles(&tr)) / window;
    eprintln!(
        "Fig. 3.3: Σθ(0) = {theta0:.4} rad; mean decay over the first {window} s: optimal norm {rate_opt:.4} rad/s, trace {rate_tr:.4} rad/s"
    );
    // Measured: 1.77 vs 0.41 rad/s (4.3×).
    assert!(
        rate_opt > 3.0 * rate_tr,
        "optimal {rate_opt} vs trace {rate_tr}"
    );
}

#[test]
fn given_two_agents_near_pi_when_the_kinematic_controllers_3_64_and_trace_act_then_dv_dt_matches_3_65_and_3_66()
 {
    use formation_so3::attitude_error::{half_angle_error, trace_error};
    // dV/dt of V = 2 − √(1 + tr RᵢᵀRⱼ) along Ṙ = R hat(Ω), by central differences (test only).
    for &theta in &[0.5, 2.0, core::f64::consts::PI - 0.1] {
        let ri = SO3::exp(&Vector3::new(0.1, 0.2, -0.1));
        let rj = ri * SO3::exp(&(Vector3::new(1.0, 2.0, 2.0).normalize() * theta));
        let z = Vector3::zeros();
        let v = |a: &SO3<f64>, b: &SO3<f64>| {
            half_angle_error(a, b, &z, &z, AntipodalPolicy::Printed).value
        };
        let rate = |wi: Vector3<f64>, wj: Vector3<f64>| {
            let h = 1e-6;
            let f = |t: f64| v(&(ri * SO3::exp(&(wi * t))), &(rj * SO3::exp(&(wj * t))));
            (f(h) - f(-h)) / (2.0 * h)
        };
        // (3.64): Ωᵢ = vᵢⱼ, Ωⱼ = vⱼᵢ (half-angle vectors).
        let hi = half_angle_error(&ri, &rj, &z, &z, AntipodalPolicy::Printed).vector;
        let hj = half_angle_error(&rj, &ri, &z, &z, AntipodalPolicy::Printed).vector;
        let s2 = (theta / 2.0).sin();
        assert!(
            (rate(hi, hj) + 2.0 * s2 * s2).abs() < 1e-6,
            "(3.65) at θ = {theta}"
        );
        // trace controllers Ωᵢ = (RᵢᵀRⱼ − RⱼᵀRᵢ)^∨ = 2 eᵢⱼ.
        let ti = trace_error(&ri, &rj, &z, &z).vector * 2.0;
        let tj = trace_error(&rj, &ri, &z, &z).vector * 2.0;
        assert!(
            (rate(ti, tj) + 4.0 * s2 * theta.sin()).abs() < 1e-6,
            "(3.66) at θ = {theta}"
        );
        if theta > 3.0 {
            assert!(
                rate(hi, hj) < 4.0 * rate(ti, tj),
                "near π the half-angle controller is > 4× faster"
            );
        }
    }
}

#[test]
fn given_fig_3_10b_star_when_law_3_67_3_73_runs_then_v_3_68_never_increases_and_agents_synchronize()
{
    let omega_d = Vector3::z();
    let edges: Vec<_> = (1..7).map(|k| (0, k)).collect();
    let mut rng = Rng(8);
    let w0: Vec<_> = (0..7).map(|_| omega_d + rng.vec3() * 0.5).collect();
    let j0 = Matrix3::<f64>::identity() * 0.5;
    let mut net: Net<f64, Matrix3<f64>> = network(&attitudes(19, 7, 2.0), &w0, &edges, |_| j0);
    let g = sync::<f64>(omega_d);
    let a = Adaptation::try_new(1.0, 0.0).unwrap();
    let laws = vec![
        HalfAngleAdaptive {
            sync: g,
            adaptation: a,
            policy: AntipodalPolicy::Printed
        };
        7
    ];
    let v = |n: &Net<f64, Matrix3<f64>>| {
        half_angle_adaptive_lyapunov(
            &n.states(),
            &n.inertias(),
            &n.estimates(),
            n.weight(),
            &g,
            &a,
            AntipodalPolicy::Printed,
        )
    };
    let v0 = v(&net);
    let mut prev = v0;
    for _ in 0..3000 {
        net.step(&laws, 0.01, &no_disturbance, &mut identity_recv);
        let now = v(&net);
        assert!(
            now <= prev + 1e-9 * v0,
            "V rose from {prev} to {now} at t = {}",
            net.t
        );
        prev = now;
    }
    let (we, psi) = (
        rate_error(&net, &omega_d),
        half_angle_disagreement(&net.states(), net.weight()),
    );
    eprintln!("(3.67) star: ‖Ω − Ω_d‖ = {we}, Ψ₂ = {psi} at 30 s");
    assert!(we < 5e-3 && psi < 1e-3, "‖Ω − Ω_d‖ = {we}, Ψ₂ = {psi}");
}
