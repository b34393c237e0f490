//! The half-angle laws read attitudes as quaternions in the simulator (what it
//! integrates and what the wire carries) and as rotation matrices everywhere else: both
//! forms give the same run to rounding, for every half-angle law kind.
#![allow(clippy::unwrap_used)] // test code

mod sections;
mod test_cores;

use formation_law::AgentLaw;
use formation_sim::kinds::rigid_body::{Antipodal, EstimateSpec, SyncSpec};
use formation_sim::runner::LogCollector;
use formation_sim::sample::AgentSample;
use formation_sim::scenario::bundled;
use formation_sim::{Runner, Scenario};
use formation_so3::SO3;
use formation_so3::attitude_error::AntipodalPolicy;
use formation_so3::nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use formation_so3::rigid_body::{RigidBodyState, WithAttitude, neighbor};
use formation_so3::sync::{
    Adaptation, Inertia, SignRobust, SmoothRobust, SyncGains, SyncLaw, SyncLawKind, SyncParameters,
};
use test_cores::{Body, Drive, Start, body_core, run_cores};

/// The law of `[law]` for an agent of inertia `j`, built as the kind builds it.
fn law_of(spec: &SyncSpec, j: Matrix3<f64>) -> SyncLaw<f64> {
    let kind = SyncLawKind::from_name(&spec.kind).unwrap();
    let params = SyncParameters {
        sync: SyncGains::try_new(spec.mu, spec.alpha, spec.l, Vector3::from(spec.omega_d)).unwrap(),
        adaptation: Adaptation::try_new(spec.adaptation, spec.sigma.unwrap_or(0.0)).unwrap(),
        inertia: kind.knows_inertia().then(|| Inertia::try_new(j).unwrap()),
        smooth: match (spec.delta, spec.epsilon) {
            (Some(d), Some(e)) => Some(SmoothRobust::try_new(d, e).unwrap()),
            _ => None,
        },
        sign: spec.delta.map(|d| {
            SignRobust::try_new(Vector3::repeat(d), spec.boundary_layer.unwrap_or(0.0)).unwrap()
        }),
        policy: match spec.antipodal {
            Antipodal::Printed => AntipodalPolicy::Printed,
            Antipodal::Axis => AntipodalPolicy::Axis,
        },
    };
    SyncLaw::try_new(kind, &params).unwrap()
}

/// `Ĵ(0)` of `[law]` for an agent of inertia `j`.
fn estimate_of(spec: &SyncSpec, j: Matrix3<f64>) -> Matrix3<f64> {
    if !SyncLawKind::from_name(&spec.kind).unwrap().adaptive() {
        return Matrix3::zeros();
    }
    match &spec.estimate {
        EstimateSpec::True => j,
        EstimateSpec::Scaled { factor } => j * *factor,
        EstimateSpec::Principal { values } => Matrix3::from_diagonal(&Vector3::from(*values)),
        EstimateSpec::Identity => Matrix3::identity(),
    }
}

/// Every agent's last sample of `scenario` run by its kind.
fn finals(log: &formation_sim::sample::RunLog) -> Vec<AgentSample> {
    log.agents
        .iter()
        .map(|a| a.last().unwrap().clone())
        .collect()
}

/// The run of `scenario` with every agent's law reading matrices.
fn via_matrices(runner: &Runner) -> Vec<AgentSample> {
    let s = runner.scenario();
    let sections = sections::RigidBody::of(s);
    let spec = &sections.law;
    let adaptive = SyncLawKind::from_name(&spec.kind).unwrap().adaptive();
    let core = |k: u32| {
        let j = sections.inertia(s, k);
        let agents = sections.agents();
        let start = Start {
            inertia: j,
            attitude: agents.attitude.of(s.seed, k),
            rate: agents.rate.of(s.seed, k),
            estimate: estimate_of(spec, j),
        };
        body_core(
            Body::<WithAttitude<SyncLaw<f64>, SO3<f64>>, SO3<f64>>::new(
                adaptive,
                s.kind().message_schema(),
            ),
            WithAttitude::new(law_of(spec, j)),
            &start,
            sections.disturbance.for_agent(s.seed, k),
        )
    };
    let mut log = LogCollector::new(s.agent_count() as usize);
    run_cores(runner, Drive::InTurn, &core, &mut log);
    finals(&log.log)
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
        let runner = Runner::new(scenario).unwrap();
        assert!(
            runner.law_name().starts_with("(3.47)")
                || runner.law_name().starts_with("(3.67)")
                || runner.law_name().starts_with("(3.77)")
                || runner.law_name().starts_with("(3.82)"),
            "{name}: {}",
            runner.law_name()
        );
        let kind = SyncLawKind::from_name(&sections::RigidBody::of(runner.scenario()).law.kind);
        assert!(kind.unwrap().half_angle(), "{name}");
        let (a, b) = (
            finals(&runner.collect().unwrap().log),
            via_matrices(&runner),
        );
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            let q = |s: &AgentSample| {
                UnitQuaternion::from_quaternion(Quaternion::new(
                    s.state[0], s.state[1], s.state[2], s.state[3],
                ))
            };
            let angle = q(x).angle_to(&q(y));
            assert!(angle < 1e-9, "{name}, agent {}: {angle:e} rad", x.agent);
            let omega = |s: &AgentSample| Vector3::new(s.state[4], s.state[5], s.state[6]);
            let dw = (omega(x) - omega(y)).norm();
            assert!(dw < 1e-9, "{name}, agent {}: Δω = {dw:e}", x.agent);
            assert_eq!(x.estimates.len(), y.estimates.len());
            for (e, f) in x.estimates.iter().zip(&y.estimates) {
                assert!((e - f).abs() < 1e-9 * (1.0 + e.abs()), "{name}: {e} vs {f}");
            }
        }
        // the two forms differ by rounding only, not by nothing: the paths are distinct
        assert_ne!(a, b, "{name}: the matrix path must be exercised");
    }
}

#[test]
fn the_quaternion_form_gives_the_torque_of_the_matrix_form() {
    let scenario =
        Scenario::from_toml(bundled("fig3_11_tree13_optimal_adaptive").unwrap()).unwrap();
    let sections = sections::RigidBody::of(&scenario);
    let law = law_of(&sections.law, sections.inertia(&scenario, 0));
    let quaternions = WithAttitude::<_, UnitQuaternion<f64>>::new(law);
    let matrices = WithAttitude::<_, SO3<f64>>::new(law);
    let (q, p) = (
        UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.1, 0.2)),
        UnitQuaternion::from_scaled_axis(Vector3::new(-0.5, 0.4, 0.0)),
    );
    let m = |q: &UnitQuaternion<f64>| SO3::from_unit_quaternion_unchecked(q.quaternion());
    let (w, v) = (Vector3::new(0.1, 0.0, 1.0), Vector3::new(0.0, 0.2, 1.0));
    let est = Matrix3::identity();
    let a = quaternions.output(
        0.0,
        &RigidBodyState {
            attitude: q,
            omega: w,
        },
        &(),
        &est,
        &[neighbor(1.0, p, v)],
    );
    let b = matrices.output(
        0.0,
        &RigidBodyState {
            attitude: m(&q),
            omega: w,
        },
        &(),
        &est,
        &[neighbor(1.0, m(&p), v)],
    );
    assert!(
        (a.command - b.command).norm() < 1e-14,
        "{} vs {}",
        a.command,
        b.command
    );
    assert!((a.estimate_rate - b.estimate_rate).norm() < 1e-14);
    assert!(a.command.norm() > 0.1);
}
