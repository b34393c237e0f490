//! Link-time proof that the per-agent torque functions of `formation_so3::sync` (every
//! law of `SyncLawKind::ALL`, the half-angle laws also with attitudes as unit
//! quaternions, and the `SyncLaw` dispatch through `AgentLaw::output`) and the tracking
//! laws of `formation_so3::tracking` (`torque` under every `Adaptation`,
//! `torque_input_dependent`, and `TrackingLaw` through `AgentLaw::output`) contain no
//! panic path, for `f32` and `f64`.
//!
//! So are the distributed estimators of `formation_consensus::estimation`
//! (`estimation.rs`), the linear consensus law (`consensus.rs`), the per-agent laws
//! of `formation_extremum` (`extremum.rs`) and the Chapter 5 laws of
//! `formation_consensus` with the plants they drive (`formation.rs`).
//!
//! Every wrapper below carries `#[no_panic]`: if the optimizer cannot remove every
//! path to a panic from the wrapped function, linking this binary fails. Build with
//! `cargo build --release` (the check needs optimization). Building with
//! `--features deliberate-panic` adds a wrapper that indexes a slice and must fail.

mod consensus;
mod estimation;
mod extremum;
mod formation;

use formation_so3::rigid_body::AgentLaw;
use formation_so3::rigid_body::{AttitudeNeighbor, Output, RigidBodyState, neighbor};
use formation_so3::sync::{
    HalfAngleAdaptive, HalfAngleKnownInertia, HalfAngleRobustSign, HalfAngleRobustSmooth, SyncLaw,
    SyncLawKind, SyncParameters, TraceAdaptive, TraceKnownInertia, TraceRobustSign,
    TraceRobustSmooth,
};
use formation_so3::tracking::{
    self, Estimates, InertiaSignals, InputDependentOutput, MomentError, Reference, TrackingGains,
};
use formation_so3::tracking::{SignalRates, TrackedBody, TrackingLaw};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use no_panic::no_panic;

macro_rules! tracking {
    ($name:ident, $input:ident, $t:ty, $n:literal) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            gains: &TrackingGains<$t, $n>,
            state: &RigidBodyState<$t>,
            reference: &Reference<$t>,
            signals: &InertiaSignals<$t, $n>,
            estimates: &Estimates<$t, $n>,
        ) -> Output<Vector3<$t>, Estimates<$t, $n>> {
            tracking::torque(gains, state, reference, signals, estimates)
        }

        #[no_panic]
        #[inline(never)]
        fn $input(
            gains: &TrackingGains<$t, $n>,
            state: &RigidBodyState<$t>,
            reference: &Reference<$t>,
            psi: &[$t; $n],
            estimates: &Estimates<$t, $n>,
        ) -> Result<InputDependentOutput<$t, $n>, MomentError> {
            tracking::torque_input_dependent(gains, state, reference, psi, estimates)
        }
    };
}

tracking!(tracking_f64_1, tracking_input_f64_1, f64, 1);
tracking!(tracking_f32_1, tracking_input_f32_1, f32, 1);
tracking!(tracking_f64_2, tracking_input_f64_2, f64, 2);
tracking!(tracking_f32_2, tracking_input_f32_2, f32, 2);

/// A wrapper of an adaptive law's torque; attitudes as `SO3` unless `$a` is given.
macro_rules! adaptive {
    ($name:ident, $law:ident, $t:ty) => {
        adaptive!($name, $law, $t, formation_so3::SO3<$t>);
    };
    ($name:ident, $law:ident, $t:ty, $a:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            law: &$law<$t>,
            own: &RigidBodyState<$t, $a>,
            j_hat: &Matrix3<$t>,
            n: &[AttitudeNeighbor<$t, $a>],
        ) -> Output<Vector3<$t>, Matrix3<$t>> {
            law.torque(own, j_hat, n)
        }
    };
}

/// A wrapper of a known-inertia law's torque; attitudes as `SO3` unless `$a` is given.
macro_rules! known {
    ($name:ident, $law:ident, $t:ty) => {
        known!($name, $law, $t, formation_so3::SO3<$t>);
    };
    ($name:ident, $law:ident, $t:ty, $a:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            law: &$law<$t>,
            own: &RigidBodyState<$t, $a>,
            n: &[AttitudeNeighbor<$t, $a>],
        ) -> Output<Vector3<$t>, ()> {
            law.torque(own, n)
        }
    };
}

known!(trace_known_f64, TraceKnownInertia, f64);
known!(trace_known_f32, TraceKnownInertia, f32);
adaptive!(trace_adaptive_f64, TraceAdaptive, f64);
adaptive!(trace_adaptive_f32, TraceAdaptive, f32);
adaptive!(trace_robust_smooth_f64, TraceRobustSmooth, f64);
adaptive!(trace_robust_smooth_f32, TraceRobustSmooth, f32);
adaptive!(trace_robust_sign_f64, TraceRobustSign, f64);
adaptive!(trace_robust_sign_f32, TraceRobustSign, f32);
known!(half_angle_known_f64, HalfAngleKnownInertia, f64);
known!(half_angle_known_f32, HalfAngleKnownInertia, f32);
adaptive!(half_angle_adaptive_f64, HalfAngleAdaptive, f64);
adaptive!(half_angle_adaptive_f32, HalfAngleAdaptive, f32);
adaptive!(half_angle_robust_sign_f64, HalfAngleRobustSign, f64);
adaptive!(half_angle_robust_sign_f32, HalfAngleRobustSign, f32);
known!(half_angle_robust_smooth_f64, HalfAngleRobustSmooth, f64);
known!(half_angle_robust_smooth_f32, HalfAngleRobustSmooth, f32);

/// `AgentLaw::output` of the dispatching enum of the synchronization laws (what the
/// simulator runs) and of the tracking law.
macro_rules! agent_laws {
    ($sync:ident, $track:ident, $t:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $sync(
            law: &SyncLaw<$t>,
            own: &RigidBodyState<$t>,
            j_hat: &Matrix3<$t>,
            n: &[AttitudeNeighbor<$t>],
        ) -> Output<Vector3<$t>, Matrix3<$t>> {
            law.output(0.0, own, &(), j_hat, n)
        }

        #[no_panic]
        #[inline(never)]
        fn $track(
            law: &TrackingLaw<$t, 1>,
            own: &TrackedBody<$t, 1>,
            reference: &Reference<$t>,
            estimates: &Estimates<$t, 1>,
        ) -> Output<Vector3<$t>, Estimates<$t, 1>> {
            law.output(0.0, own, reference, estimates, &[])
        }
    };
}

agent_laws!(sync_law_f64, tracking_law_f64, f64);
agent_laws!(sync_law_f32, tracking_law_f32, f32);

/// Every law of `SyncLawKind::ALL` through the dispatch, then the tracking law under
/// both ways of knowing `ψ̇`.
macro_rules! drive_agent_laws {
    ($t:ty, $sync_fn:ident, $track_fn:ident, $params:expr, $gains:expr) => {{
        let own: RigidBodyState<$t> = opaque(RigidBodyState::default());
        let msg = [neighbor(1.0, own.attitude, own.omega); 3];
        let n: &[AttitudeNeighbor<$t>] = opaque(&msg[..]);
        let j: Matrix3<$t> = opaque(Matrix3::identity());
        let mut acc: $t = 0.0;
        for kind in SyncLawKind::ALL {
            if let Ok(law) = SyncLaw::try_new(kind, &$params) {
                acc += $sync_fn(&opaque(law), &own, &j, n).command.x;
            }
        }
        for rates in [SignalRates::Measured, SignalRates::FromMoment] {
            let law = opaque(TrackingLaw {
                gains: $gains,
                rates,
            });
            let body = opaque(TrackedBody {
                body: RigidBodyState::default(),
                signals: InertiaSignals {
                    psi: [0.0],
                    psi_dot: [0.0],
                },
            });
            let est: Estimates<$t, 1> = opaque(formation_so3::tracking::PerTerm::splat(
                Matrix3::identity() * 8.0,
            ));
            acc += $track_fn(&law, &body, &opaque(Reference::default()), &est)
                .command
                .norm();
        }
        acc
    }};
}

/// The half-angle laws with attitudes as unit quaternions.
type Quat<T> = UnitQuaternion<T>;

adaptive!(quat_adaptive_f64, HalfAngleAdaptive, f64, Quat<f64>);
adaptive!(quat_adaptive_f32, HalfAngleAdaptive, f32, Quat<f32>);
adaptive!(quat_sign_f64, HalfAngleRobustSign, f64, Quat<f64>);
adaptive!(quat_sign_f32, HalfAngleRobustSign, f32, Quat<f32>);
known!(quat_known_f64, HalfAngleKnownInertia, f64, Quat<f64>);
known!(quat_known_f32, HalfAngleKnownInertia, f32, Quat<f32>);
known!(quat_smooth_f64, HalfAngleRobustSmooth, f64, Quat<f64>);
known!(quat_smooth_f32, HalfAngleRobustSmooth, f32, Quat<f32>);

/// Runs the quaternion wrappers of one type on synchronized agents (zero torques).
macro_rules! drive_quaternion {
    ($t:ty, $adaptive:ident, $sign:ident, $known:ident, $smooth:ident,
     $sync:expr, $adaptation:expr, $inertia:expr, $robust:expr, $signs:expr) => {{
        use formation_so3::attitude_error::AntipodalPolicy::Printed;
        let own: RigidBodyState<$t, Quat<$t>> = opaque(RigidBodyState {
            attitude: Quat::identity(),
            omega: Vector3::zeros(),
        });
        let msg = [neighbor(1.0, own.attitude, own.omega); 3];
        let n: &[AttitudeNeighbor<$t, Quat<$t>>] = opaque(&msg[..]);
        let j: Matrix3<$t> = opaque(Matrix3::identity());
        let (sync, adaptation, inertia, robust, sign) =
            ($sync, $adaptation, $inertia, $robust, $signs);
        $adaptive(
            &opaque(HalfAngleAdaptive {
                sync,
                adaptation,
                policy: Printed,
            }),
            &own,
            &j,
            n,
        )
        .command
        .x + $sign(
            &opaque(HalfAngleRobustSign {
                sync,
                adaptation,
                sign,
                policy: Printed,
            }),
            &own,
            &j,
            n,
        )
        .command
        .x + $known(
            &opaque(HalfAngleKnownInertia {
                sync,
                inertia,
                policy: Printed,
            }),
            &own,
            n,
        )
        .command
        .x + $smooth(
            &opaque(HalfAngleRobustSmooth {
                sync,
                inertia,
                robust,
                policy: Printed,
            }),
            &own,
            n,
        )
        .command
        .x
    }};
}

#[cfg(feature = "deliberate-panic")]
#[no_panic]
#[inline(never)]
fn deliberate(
    law: &HalfAngleKnownInertia<f64>,
    own: &RigidBodyState<f64>,
    n: &[AttitudeNeighbor<f64>],
) -> Output<Vector3<f64>, ()> {
    law.torque(own, &n[..1])
}

/// Opaque values, so nothing is constant-folded away.
fn opaque<T>(x: T) -> T {
    core::hint::black_box(x)
}

macro_rules! drive {
    ($t:ty, $($adaptive:ident : $law_a:expr),* ; $($known:ident : $law_k:expr),*) => {{
        let own: RigidBodyState<$t> = opaque(RigidBodyState::default());
        let msg = [neighbor(1.0, own.attitude, own.omega); 3];
        let n: &[AttitudeNeighbor<$t>] = opaque(&msg[..]);
        let j: Matrix3<$t> = opaque(Matrix3::identity());
        let mut acc: $t = 0.0;
        $( acc += $adaptive(&opaque($law_a), &own, &j, n).command.x; )*
        $( acc += $known(&opaque($law_k), &own, n).command.x; )*
        acc
    }};
}

/// Runs the tracking wrappers of type `$t` and `N = $n` under every adaptation law.
macro_rules! drive_tracking {
    ($t:ty, $n:literal, $torque:ident, $input:ident) => {{
        use formation_so3::tracking::{InertiaBounds, PerTerm, TrackingAdaptation};
        use formation_so3::weighted_error::ErrorWeight;
        let mut acc: $t = 0.0;
        let Ok(weight) =
            ErrorWeight::<$t>::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, 1.5, 2.0)))
        else {
            return;
        };
        let bounds = InertiaBounds::<$t> {
            sigma_min: 5.0,
            sigma_max: 12.0,
        };
        let adaptations: [TrackingAdaptation<$t, $n>; 3] = [
            TrackingAdaptation::Gradient,
            TrackingAdaptation::SigmaModification {
                sigma0: PerTerm::splat(0.1),
                m0: PerTerm::splat(10.0),
            },
            TrackingAdaptation::Projection {
                epsilon: PerTerm::splat(100.0),
            },
        ];
        for adaptation in adaptations {
            let Ok(gains) = TrackingGains::<$t, $n>::with_thesis_b2(
                weight,
                2.0,
                8.0,
                bounds,
                PerTerm::splat(1.0),
                adaptation,
            ) else {
                return;
            };
            let gains = opaque(gains);
            let state: RigidBodyState<$t> = opaque(RigidBodyState::default());
            let reference: Reference<$t> = opaque(Reference::default());
            let psi: [$t; $n] = opaque([0.0; $n]);
            let signals = opaque(InertiaSignals { psi, psi_dot: psi });
            let est: Estimates<$t, $n> = opaque(PerTerm::splat(Matrix3::identity() * 8.0));
            acc += $torque(&gains, &state, &reference, &signals, &est)
                .command
                .norm();
            if let Ok(out) = $input(&gains, &state, &reference, &psi, &est) {
                acc += out.output.command.norm();
            }
        }
        acc
    }};
}

/// The f32 quaternion wrappers, driven.
fn b_quaternion(
    sync: formation_so3::sync::SyncGains<f32>,
    adaptation: formation_so3::sync::Adaptation<f32>,
    inertia: formation_so3::sync::Inertia<f32>,
    robust: formation_so3::sync::SmoothRobust<f32>,
    sign: formation_so3::sync::SignRobust<f32>,
) -> f32 {
    drive_quaternion!(
        f32,
        quat_adaptive_f32,
        quat_sign_f32,
        quat_known_f32,
        quat_smooth_f32,
        sync,
        adaptation,
        inertia,
        robust,
        sign
    )
}

/// The parameters of every synchronization law at once.
fn parameters<T: formation_so3::Real>(
    sync: formation_so3::sync::SyncGains<T>,
    adaptation: formation_so3::sync::Adaptation<T>,
    inertia: formation_so3::sync::Inertia<T>,
    robust: formation_so3::sync::SmoothRobust<T>,
    sign: formation_so3::sync::SignRobust<T>,
) -> SyncParameters<T> {
    SyncParameters {
        sync,
        adaptation,
        inertia: Some(inertia),
        smooth: Some(robust),
        sign: Some(sign),
        policy: formation_so3::attitude_error::AntipodalPolicy::Printed,
    }
}

/// Tracking gains with the thesis's `b₂` and the gradient adaptation.
fn tracking_gains<T: formation_so3::Real>() -> Option<TrackingGains<T, 1>> {
    use formation_so3::tracking::{InertiaBounds, PerTerm, TrackingAdaptation};
    use formation_so3::weighted_error::ErrorWeight;
    let weight = ErrorWeight::<T>::try_new(Matrix3::from_diagonal(&Vector3::new(
        T::lit(1.0),
        T::lit(1.5),
        T::lit(2.0),
    )))
    .ok()?;
    let bounds = InertiaBounds::<T> {
        sigma_min: T::lit(5.0),
        sigma_max: T::lit(12.0),
    };
    TrackingGains::with_thesis_b2(
        weight,
        T::lit(2.0),
        T::lit(8.0),
        bounds,
        PerTerm::splat(T::one()),
        TrackingAdaptation::Gradient,
    )
    .ok()
}

fn main() {
    use formation_so3::attitude_error::AntipodalPolicy::Printed;
    use formation_so3::sync::{Adaptation, Inertia, SignRobust, SmoothRobust, SyncGains};
    macro_rules! laws {
        ($t:ty) => {{
            let (Ok(sync), Ok(adaptation), Ok(inertia), Ok(robust), Ok(sign)) = (
                SyncGains::<$t>::try_new(5.0, 1.0, 1.0, Vector3::z()),
                Adaptation::<$t>::try_new(1.0, 0.0),
                Inertia::<$t>::try_new(Matrix3::identity()),
                SmoothRobust::<$t>::try_new(1.0, 1.0),
                SignRobust::<$t>::try_new(Vector3::repeat(1.0), 0.0),
            ) else {
                return;
            };
            (sync, adaptation, inertia, robust, sign)
        }};
    }
    let (sync, adaptation, inertia, robust, sign) = laws!(f64);
    let a = drive!(f64,
        trace_adaptive_f64: TraceAdaptive { sync, adaptation },
        trace_robust_smooth_f64: TraceRobustSmooth { sync, adaptation, robust },
        trace_robust_sign_f64: TraceRobustSign { sync, adaptation, sign },
        half_angle_adaptive_f64: HalfAngleAdaptive { sync, adaptation, policy: Printed },
        half_angle_robust_sign_f64: HalfAngleRobustSign { sync, adaptation, sign, policy: Printed };
        trace_known_f64: TraceKnownInertia { sync, inertia },
        half_angle_known_f64: HalfAngleKnownInertia { sync, inertia, policy: Printed },
        half_angle_robust_smooth_f64: HalfAngleRobustSmooth { sync, inertia, robust, policy: Printed }
    );
    #[cfg(feature = "deliberate-panic")]
    let a = a + deliberate(
        &HalfAngleKnownInertia {
            sync,
            inertia,
            policy: Printed,
        },
        &opaque(RigidBodyState::default()),
        opaque(&[]),
    )
    .command
    .x;
    let a = a + drive_quaternion!(
        f64,
        quat_adaptive_f64,
        quat_sign_f64,
        quat_known_f64,
        quat_smooth_f64,
        sync,
        adaptation,
        inertia,
        robust,
        sign
    );
    let (sync, adaptation, inertia, robust, sign) = laws!(f32);
    let b = b_quaternion(sync, adaptation, inertia, robust, sign);
    let b = b
        + drive!(f32,
            trace_adaptive_f32: TraceAdaptive { sync, adaptation },
            trace_robust_smooth_f32: TraceRobustSmooth { sync, adaptation, robust },
            trace_robust_sign_f32: TraceRobustSign { sync, adaptation, sign },
            half_angle_adaptive_f32: HalfAngleAdaptive { sync, adaptation, policy: Printed },
            half_angle_robust_sign_f32: HalfAngleRobustSign { sync, adaptation, sign, policy: Printed };
            trace_known_f32: TraceKnownInertia { sync, inertia },
            half_angle_known_f32: HalfAngleKnownInertia { sync, inertia, policy: Printed },
            half_angle_robust_smooth_f32: HalfAngleRobustSmooth { sync, inertia, robust, policy: Printed }
        );
    let c = drive_tracking!(f64, 1, tracking_f64_1, tracking_input_f64_1)
        + drive_tracking!(f64, 2, tracking_f64_2, tracking_input_f64_2);
    let d = drive_tracking!(f32, 1, tracking_f32_1, tracking_input_f32_1)
        + drive_tracking!(f32, 2, tracking_f32_2, tracking_input_f32_2);
    let (Some(g64), Some(g32)) = (tracking_gains::<f64>(), tracking_gains::<f32>()) else {
        return;
    };
    let (sync, adaptation, inertia, robust, sign) = laws!(f64);
    let e = drive_agent_laws!(
        f64,
        sync_law_f64,
        tracking_law_f64,
        parameters(sync, adaptation, inertia, robust, sign),
        g64
    );
    let (sync, adaptation, inertia, robust, sign) = laws!(f32);
    let f = drive_agent_laws!(
        f32,
        sync_law_f32,
        tracking_law_f32,
        parameters(sync, adaptation, inertia, robust, sign),
        g32
    );
    // Synchronized agents: every torque is zero; on the reference, so is every moment.
    // The consensus commands are zero at consensus; the estimators' checksum is finite.
    let g = consensus::drive();
    let h = estimation::drive();
    // The extremum laws' commands are finite.
    let i = extremum::drive();
    // The Chapter 5 laws at rest on a reference at rest command nothing.
    let j = formation::drive();
    std::process::exit(i32::from(
        a != 0.0
            || b != 0.0
            || c != 0.0
            || d != 0.0
            || e != 0.0
            || f != 0.0
            || g != 0.0
            || !h.is_finite()
            || !i.is_finite()
            || j != 0.0,
    ));
}
