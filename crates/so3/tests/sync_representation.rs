//! The laws depend on attitudes, not on their representation: a neighbour's attitude
//! received as the quaternion `q` or `−q` (flipped at random every stage of a
//! closed-loop run) gives bit-identical torques and trajectories — no unwinding.
#![allow(clippy::pedantic, clippy::unwrap_used)]

mod harness;

use formation_so3::SO3;
use formation_so3::attitude_error::AntipodalPolicy;
use formation_so3::rigid_body::{AgentLaw, RigidBodyState};
use formation_so3::sync::*;
use harness::*;
use nalgebra::{Matrix3, Vector3};

fn via_quaternion(rng: &mut Rng, flip: bool) -> impl FnMut(SO3<f64>) -> SO3<f64> + '_ {
    move |r| {
        let q = r.quaternion();
        let q = if flip && rng.bool() { -q } else { q };
        SO3::from_quaternion(&q).unwrap()
    }
}

fn check<L, E>(laws: &[L], est: impl Fn(usize) -> E + Copy)
where
    E: Integrable<f64> + PartialEq + core::fmt::Debug,
    L: AgentLaw<
            f64,
            State = RigidBodyState<f64>,
            Input = (),
            Message = RigidBodyState<f64>,
            Estimate = E,
            Command = Vector3<f64>,
        >,
{
    let mut rng = Rng(77);
    let att = attitudes(17, 3, 3.0);
    let w0: Vec<_> = (0..3).map(|_| rng.vec3()).collect();
    let mut plain: Net<f64, E> = network(&att, &w0, &complete(3), est);
    let mut flipped = plain.clone();
    let mut straight = plain.clone();
    let mut r1 = Rng(1);
    let mut r2 = Rng(2);
    let mut flips = 0;
    for _ in 0..300 {
        let t_plain = plain.step(
            laws,
            0.01,
            &no_disturbance,
            &mut via_quaternion(&mut r1, false),
        );
        let t_flip = flipped.step(laws, 0.01, &no_disturbance, &mut |r| {
            let q = r.quaternion();
            let f = r2.bool();
            flips += usize::from(f);
            SO3::from_quaternion(&if f { -q } else { q }).unwrap()
        });
        let t_straight = straight.step(laws, 0.01, &no_disturbance, &mut identity_recv);
        assert_eq!(t_plain, t_flip, "torques differ at t = {}", plain.t);
        assert_eq!(plain.states(), flipped.states());
        assert_eq!(plain.estimates(), flipped.estimates());
        for (a, b) in t_plain.iter().zip(&t_straight) {
            assert!(
                (a - b).norm() <= 1e-9 * (1.0 + b.norm()),
                "representation changed a torque: {a} vs {b}"
            );
        }
    }
    assert!(flips > 1000, "the run must really flip signs ({flips})");
}

fn sync() -> SyncGains<f64> {
    SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap()
}
fn adapt() -> Adaptation<f64> {
    Adaptation::try_new(1.0, 0.1).unwrap()
}
fn j_hat(_: usize) -> Matrix3<f64> {
    Matrix3::identity() * 0.6
}
fn known(k: usize) -> Inertia<f64> {
    Inertia::try_new(inertia(k)).unwrap()
}
const P: AntipodalPolicy = AntipodalPolicy::Printed;

#[test]
fn given_random_q_or_minus_q_messages_when_law_3_13_runs_then_torques_are_identical() {
    check(
        &[TraceAdaptive {
            sync: sync(),
            adaptation: adapt(),
        }; 3],
        j_hat,
    );
}

#[test]
fn given_random_q_or_minus_q_messages_when_law_3_24_runs_then_torques_are_identical() {
    let robust = SmoothRobust::try_new(10.0, 1.0).unwrap();
    check(
        &[TraceRobustSmooth {
            sync: sync(),
            adaptation: adapt(),
            robust,
        }; 3],
        j_hat,
    );
}

#[test]
fn given_random_q_or_minus_q_messages_when_law_3_32_runs_then_torques_are_identical() {
    let sign = SignRobust::try_new(Vector3::repeat(1.0), 0.1).unwrap();
    check(
        &[TraceRobustSign {
            sync: sync(),
            adaptation: adapt(),
            sign,
        }; 3],
        j_hat,
    );
}

#[test]
fn given_random_q_or_minus_q_messages_when_law_3_47_runs_then_torques_are_identical() {
    let laws: Vec<_> = (0..3)
        .map(|k| HalfAngleKnownInertia {
            sync: sync(),
            inertia: known(k),
            policy: P,
        })
        .collect();
    check(&laws, |_| ());
}

#[test]
fn given_random_q_or_minus_q_messages_when_law_3_67_runs_then_torques_are_identical() {
    check(
        &[HalfAngleAdaptive {
            sync: sync(),
            adaptation: adapt(),
            policy: P,
        }; 3],
        j_hat,
    );
}

#[test]
fn given_random_q_or_minus_q_messages_when_law_3_77_runs_then_torques_are_identical() {
    let sign = SignRobust::try_new(Vector3::repeat(1.0), 0.0).unwrap();
    check(
        &[HalfAngleRobustSign {
            sync: sync(),
            adaptation: adapt(),
            sign,
            policy: P,
        }; 3],
        j_hat,
    );
}

#[test]
fn given_random_q_or_minus_q_messages_when_law_3_82_runs_then_torques_are_identical() {
    let robust = SmoothRobust::try_new(10.0, 0.5).unwrap();
    let laws: Vec<_> = (0..3)
        .map(|k| HalfAngleRobustSmooth {
            sync: sync(),
            inertia: known(k),
            robust,
            policy: P,
        })
        .collect();
    check(&laws, |_| ());
}
