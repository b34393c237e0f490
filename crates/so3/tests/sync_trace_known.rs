//! Closed-loop claim of the known-inertia trace-error law (3.13) with `Ĵ = J` (the
//! comparison law of Fig. 3.3), in `f64` and `f32`: the Lyapunov function (3.14) with
//! `J̃ = 0` never increases (per step it may rise by at most `tol_v·V(0)`, `1e-9` in
//! f64, `2e-5` in f32), `Ω → Ω_d` and `Ψ` of (3.177) vanishes.
#![allow(clippy::pedantic, clippy::unwrap_used)]

mod harness;

use formation_so3::Real;
use formation_so3::SO3;
use formation_so3::rigid_body::{AgentLaw, RigidBodyState};
use formation_so3::sync::{
    Adaptation, Inertia, SyncGains, TraceKnownInertia, trace_disagreement, trace_lyapunov,
};
use harness::*;
use nalgebra::Vector3;

macro_rules! known_tests {
    ($mod:ident, $t:ty, $tol_v:expr, $tol_end:expr) => {
        mod $mod {
            use super::*;
            type T = $t;

            #[test]
            fn given_three_agents_complete_when_law_3_13_with_true_inertia_runs_then_v_3_14_never_increases_and_agents_synchronize() {
                let omega_d = Vector3::z();
                let mut rng = Rng(21);
                let w0: Vec<_> = (0..3).map(|_| rng.vec3()).collect();
                let mut net: Net<T, ()> = network(&attitudes(9, 3, 1.5), &w0, &complete(3), |_| ());
                let g = SyncGains::try_new(T::lit(5.0), T::lit(1.0), T::lit(1.0), omega_d.map(T::lit)).unwrap();
                let a = Adaptation::try_new(T::lit(1.0), T::lit(0.0)).unwrap();
                let laws: Vec<_> = (0..3)
                    .map(|k| TraceKnownInertia { sync: g, inertia: Inertia::try_new(inertia::<T>(k)).unwrap() })
                    .collect();
                // J̃ = 0: the estimates of (3.14) are the true inertias.
                let v = |n: &Net<T, ()>| trace_lyapunov(&n.states(), &n.inertias(), &n.inertias(), n.weight(), &g, &a);
                let v0 = v(&net);
                assert!(v0 > T::lit(0.1));
                let mut prev = v0;
                let h = T::lit(0.005);
                for _ in 0..3000 {
                    net.step(&laws, h, &no_disturbance, &mut identity_recv);
                    let now = v(&net);
                    assert!(now <= prev + T::lit($tol_v) * v0, "V rose from {prev} to {now} at t = {}", net.t);
                    prev = now;
                }
                let od = omega_d.map(T::lit);
                let (we, psi) = (rate_error(&net, &od), trace_disagreement(&net.states(), net.weight()));
                assert!(we < T::lit($tol_end) && psi < T::lit($tol_end), "‖Ω − Ω_d‖ = {we}, Ψ = {psi}");
                assert!(prev < T::lit(1e-3) * v0, "V(15 s) = {prev}, V(0) = {v0}");
            }

            #[test]
            fn given_synchronized_agents_when_law_3_13_with_true_inertia_evaluates_then_torque_is_gyroscopic_only() {
                let w = Vector3::new(0.2, -0.1, 1.0).map(T::lit);
                let j = inertia::<T>(1);
                let law = TraceKnownInertia { sync: SyncGains::try_new(T::lit(5.0), T::lit(1.0), T::lit(1.0), w).unwrap(), inertia: Inertia::try_new(j).unwrap() };
                let r = SO3::<T>::exp(&Vector3::new(0.3, 0.2, -0.4).map(T::lit));
                let own = RigidBodyState { attitude: r, omega: w };
                let n = [formation_so3::rigid_body::neighbor(T::lit(1.0), r, w)];
                let u = law.output(T::lit(0.0), &own, &(), &(), &n).command;
                let expect = -(j * w).cross(&w);
                assert!((u - expect).norm() < T::lit(1e-5), "u = {u}, expected {expect}");
            }
        }
    };
}

known_tests!(f64_tests, f64, 1e-9, 1e-3);
known_tests!(f32_tests, f32, 2e-5, 1e-2);
