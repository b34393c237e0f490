//! Link-time proof that the per-agent torque functions of `formation_so3::sync`
//! contain no panic path, for `f32` and `f64`.
//!
//! Every wrapper below carries `#[no_panic]`: if the optimizer cannot remove every
//! path to a panic from the wrapped function, linking this binary fails. Build with
//! `cargo build --release` (the check needs optimization). Building with
//! `--features deliberate-panic` adds a wrapper that indexes a slice and must fail.

use formation_so3::law::{Neighbor, Output, RigidBodyState};
use formation_so3::sync::{
    HalfAngleAdaptive, HalfAngleKnownInertia, HalfAngleRobustSign, HalfAngleRobustSmooth,
    TraceAdaptive, TraceRobustSign, TraceRobustSmooth,
};
use nalgebra::{Matrix3, Vector3};
use no_panic::no_panic;

macro_rules! adaptive {
    ($name:ident, $law:ident, $t:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            law: &$law<$t>,
            own: &RigidBodyState<$t>,
            j_hat: &Matrix3<$t>,
            n: &[Neighbor<$t>],
        ) -> Output<Vector3<$t>, Matrix3<$t>> {
            law.torque(own, j_hat, n)
        }
    };
}

macro_rules! known {
    ($name:ident, $law:ident, $t:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            law: &$law<$t>,
            own: &RigidBodyState<$t>,
            n: &[Neighbor<$t>],
        ) -> Output<Vector3<$t>, ()> {
            law.torque(own, n)
        }
    };
}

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

#[cfg(feature = "deliberate-panic")]
#[no_panic]
#[inline(never)]
fn deliberate(
    law: &HalfAngleKnownInertia<f64>,
    own: &RigidBodyState<f64>,
    n: &[Neighbor<f64>],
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
        let msg = [Neighbor { weight: 1.0, attitude: own.attitude, omega: own.omega }; 3];
        let n: &[Neighbor<$t>] = opaque(&msg[..]);
        let j: Matrix3<$t> = opaque(Matrix3::identity());
        let mut acc: $t = 0.0;
        $( acc += $adaptive(&opaque($law_a), &own, &j, n).command.x; )*
        $( acc += $known(&opaque($law_k), &own, n).command.x; )*
        acc
    }};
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
    let (sync, adaptation, inertia, robust, sign) = laws!(f32);
    let b = drive!(f32,
        trace_adaptive_f32: TraceAdaptive { sync, adaptation },
        trace_robust_smooth_f32: TraceRobustSmooth { sync, adaptation, robust },
        trace_robust_sign_f32: TraceRobustSign { sync, adaptation, sign },
        half_angle_adaptive_f32: HalfAngleAdaptive { sync, adaptation, policy: Printed },
        half_angle_robust_sign_f32: HalfAngleRobustSign { sync, adaptation, sign, policy: Printed };
        half_angle_known_f32: HalfAngleKnownInertia { sync, inertia, policy: Printed },
        half_angle_robust_smooth_f32: HalfAngleRobustSmooth { sync, inertia, robust, policy: Printed }
    );
    // Synchronized agents: every torque is zero.
    std::process::exit(i32::from(a != 0.0 || b != 0.0));
}
