//! The half-angle laws read attitudes as quaternions in the runner (what it integrates
//! and what the wire carries) and as rotation matrices everywhere else: both forms
//! give the same run to rounding, for every half-angle law kind.
#![allow(clippy::unwrap_used)] // test code

use std::sync::Arc;

use formation_sim::agent::{AttitudeLaw, QuaternionNeighbor};
use formation_sim::runner::NoHooks;
use formation_sim::sample::AgentSample;
use formation_sim::scenario::bundled;
use formation_sim::{Runner, Scenario, SimError};
use formation_so3::law::{Neighbor, RigidBodyState};
use formation_so3::nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// A law that hides whether the wrapped one reads quaternions, so the runner hands it
/// matrices.
#[derive(Debug)]
struct Matrices(Arc<dyn AttitudeLaw>);

impl AttitudeLaw for Matrices {
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn estimate_len(&self) -> usize {
        self.0.estimate_len()
    }
    fn torque(
        &self,
        time: f64,
        own: &RigidBodyState<f64>,
        estimates: &[f64],
        neighbors: &[Neighbor<f64>],
        estimate_rate: &mut [f64],
    ) -> Vector3<f64> {
        self.0
            .torque(time, own, estimates, neighbors, estimate_rate)
    }
    fn lyapunov(
        &self,
        states: &[RigidBodyState<f64>],
        inertias: &[Matrix3<f64>],
        estimates: &[Matrix3<f64>],
        weight: &dyn Fn(usize, usize) -> f64,
    ) -> f64 {
        self.0.lyapunov(states, inertias, estimates, weight)
    }
}

fn finals(runner: &Runner) -> Vec<AgentSample> {
    let run = runner.run(&mut NoHooks).unwrap();
    run.log
        .agents
        .iter()
        .map(|a| a.last().unwrap().clone())
        .collect()
}

#[test]
fn half_angle_laws_give_the_same_run_from_quaternions_and_from_matrices() {
    for name in [
        "fig3_11_tree13_optimal_adaptive",
        "fig3_03a_line4_antipodal_optimal",
        "fig3_13_tree13_robust_sign",
        "fig3_14a_line6_robust_smooth",
    ] {
        let Some(text) = bundled(name) else {
            panic!("no bundled scenario {name}");
        };
        let mut scenario = Scenario::from_toml(text).unwrap();
        scenario.duration = scenario.duration.min(3.0);
        let direct = Runner::new(scenario.clone()).unwrap();
        assert!(
            direct.law_name().starts_with("(3.47)")
                || direct.law_name().starts_with("(3.67)")
                || direct.law_name().starts_with("(3.77)")
                || direct.law_name().starts_with("(3.82)"),
            "{name}: {}",
            direct.law_name()
        );
        let factory = |s: &Scenario, k: u32| -> Result<Arc<dyn AttitudeLaw>, SimError> {
            let law = formation_sim::laws::build(s, k)?;
            assert!(law.reads_quaternions(), "{name}");
            Ok(Arc::new(Matrices(law)))
        };
        let via_matrices = Runner::with_laws(scenario, &factory).unwrap();
        let (a, b) = (finals(&direct), finals(&via_matrices));
        for (x, y) in a.iter().zip(&b) {
            let q = |s: &AgentSample| {
                let [w, i, j, k] = s.attitude;
                UnitQuaternion::from_quaternion(formation_so3::nalgebra::Quaternion::new(
                    w, i, j, k,
                ))
            };
            let angle = q(x).angle_to(&q(y));
            assert!(angle < 1e-9, "{name}, agent {}: {angle:e} rad", x.agent);
            let dw = (Vector3::from(x.omega) - Vector3::from(y.omega)).norm();
            assert!(dw < 1e-9, "{name}, agent {}: Δω = {dw:e}", x.agent);
            for (e, f) in x.estimates.iter().zip(&y.estimates) {
                assert!((e - f).abs() < 1e-9 * (1.0 + e.abs()), "{name}: {e} vs {f}");
            }
        }
        // the two forms differ by rounding only, not by nothing: the paths are distinct
        assert_ne!(a, b, "{name}: the matrix path must be exercised");
    }
}

#[test]
fn the_default_quaternion_torque_converts_to_matrices() {
    let scenario =
        Scenario::from_toml(bundled("fig3_11_tree13_optimal_adaptive").unwrap()).unwrap();
    let law = formation_sim::laws::build(&scenario, 0).unwrap();
    let wrapped = Matrices(Arc::clone(&law));
    let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.1, 0.2));
    let own = RigidBodyState {
        attitude: q,
        omega: Vector3::new(0.1, 0.0, 1.0),
    };
    let n: [QuaternionNeighbor; 1] = [Neighbor {
        weight: 1.0,
        attitude: UnitQuaternion::from_scaled_axis(Vector3::new(-0.5, 0.4, 0.0)),
        omega: Vector3::new(0.0, 0.2, 1.0),
    }];
    let est = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let (mut r1, mut r2) = ([0.0; 9], [0.0; 9]);
    let u1 = law.torque_quaternion(0.0, &own, &est, &n, &mut r1);
    let u2 = wrapped.torque_quaternion(0.0, &own, &est, &n, &mut r2);
    assert!((u1 - u2).norm() < 1e-14, "{u1} vs {u2}");
    assert!(r1.iter().zip(&r2).all(|(a, b)| (a - b).abs() < 1e-14));
    assert!(u1.norm() > 0.1);
}
