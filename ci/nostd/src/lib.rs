//! Links the core crates into a `#![no_std]` static library, as firmware would.
//!
//! Every law (the seven synchronization laws and the tracking law, plain and
//! input-dependent; the Chapter 5 consensus law of linear agents and the two formation
//! laws with both inertia models, and the plants they drive) is called in `f32` and
//! `f64`, so the build monomorphizes them all without std.
#![no_std]

use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error, trace_error};
use formation_so3::law::{Neighbor, RigidBodyState};
use formation_so3::nalgebra::{Matrix3, Vector3};
use formation_so3::sync::{
    Adaptation, HalfAngleAdaptive, HalfAngleKnownInertia, HalfAngleRobustSign,
    HalfAngleRobustSmooth, Inertia, SignRobust, SmoothRobust, SyncGains, TraceAdaptive,
    TraceRobustSign, TraceRobustSmooth,
};
use formation_so3::tracking::{
    self, InertiaBounds, InertiaSignals, PerTerm, Reference, TrackingGains,
};
use formation_so3::weighted_error::ErrorWeight;
use formation_so3::{Real, SO3, hat, vee};

/// The geometry, every synchronization law and the tracking law at the attitude
/// `exp(w)` against the identity; a checksum, so nothing is optimized away.
fn check<T: Real>(w: Vector3<T>) -> T {
    let lit = T::lit;
    let r = SO3::exp(&w);
    let e = half_angle_error(&SO3::identity(), &r, &w, &w, AntipodalPolicy::Printed);
    let t = trace_error(&SO3::identity(), &r, &w, &w);
    let mut acc = r.log().norm() + vee(&hat(&w)).norm() + e.value + t.value + r.quaternion().w;

    let (Ok(sync), Ok(adaptation), Ok(inertia), Ok(robust), Ok(sign)) = (
        SyncGains::try_new(lit(5.0), lit(1.0), lit(1.0), Vector3::z()),
        Adaptation::try_new(lit(1.0), lit(0.1)),
        Inertia::try_new(Matrix3::from_diagonal(&Vector3::new(
            lit(1.0),
            lit(2.0),
            lit(3.0),
        ))),
        SmoothRobust::try_new(lit(1.0), lit(1.0)),
        SignRobust::try_new(Vector3::repeat(lit(1.0)), lit(0.0)),
    ) else {
        return T::zero();
    };
    let policy = AntipodalPolicy::Printed;
    let own = RigidBodyState {
        attitude: SO3::identity(),
        omega: w,
    };
    let n = [Neighbor {
        weight: T::one(),
        attitude: r,
        omega: -w,
    }; 2];
    let j_hat = Matrix3::identity();
    acc += TraceAdaptive { sync, adaptation }
        .torque(&own, &j_hat, &n)
        .command
        .norm();
    acc += TraceRobustSmooth {
        sync,
        adaptation,
        robust,
    }
    .torque(&own, &j_hat, &n)
    .command
    .norm();
    acc += TraceRobustSign {
        sync,
        adaptation,
        sign,
    }
    .torque(&own, &j_hat, &n)
    .command
    .norm();
    acc += HalfAngleKnownInertia {
        sync,
        inertia,
        policy,
    }
    .torque(&own, &n)
    .command
    .norm();
    acc += HalfAngleAdaptive {
        sync,
        adaptation,
        policy,
    }
    .torque(&own, &j_hat, &n)
    .command
    .norm();
    acc += HalfAngleRobustSign {
        sync,
        adaptation,
        sign,
        policy,
    }
    .torque(&own, &j_hat, &n)
    .command
    .norm();
    acc += HalfAngleRobustSmooth {
        sync,
        inertia,
        robust,
        policy,
    }
    .torque(&own, &n)
    .command
    .norm();

    let (Ok(weight),) = (ErrorWeight::try_new(Matrix3::from_diagonal(&Vector3::new(
        lit(1.0),
        lit(1.5),
        lit(2.0),
    ))),) else {
        return T::zero();
    };
    let bounds = InertiaBounds {
        sigma_min: lit(5.0),
        sigma_max: lit(12.0),
    };
    let adaptations: [tracking::Adaptation<T, 1>; 3] = [
        tracking::Adaptation::Gradient,
        tracking::Adaptation::SigmaModification {
            sigma0: PerTerm::splat(lit(0.1)),
            m0: PerTerm::splat(lit(10.0)),
        },
        tracking::Adaptation::Projection {
            epsilon: PerTerm::splat(lit(100.0)),
        },
    ];
    let reference = Reference {
        attitude: SO3::exp(&(w * lit(0.5))),
        omega: w,
        omega_dot: Vector3::zeros(),
    };
    let psi = [lit(0.1)];
    let signals = InertiaSignals { psi, psi_dot: psi };
    let est = PerTerm::splat(Matrix3::identity() * lit(8.0));
    for adaptation in adaptations {
        let Ok(gains) = TrackingGains::with_thesis_b2(
            weight,
            lit(2.0),
            lit(8.0),
            bounds,
            PerTerm::splat(lit(1.0)),
            adaptation,
        ) else {
            return T::zero();
        };
        acc += tracking::torque(&gains, &own, &reference, &signals, &est)
            .command
            .norm();
        if let Ok(out) = tracking::torque_input_dependent(&gains, &own, &reference, &psi, &est) {
            acc += out.output.command.norm();
        }
    }
    acc
}

/// The Chapter 5 laws and plants at the state `w` (positions) against neighbours at
/// `−w`; a checksum.
fn check_chapter5<T: formation_law::Real>(w: Vector3<T>) -> T {
    use formation_consensus::formation::Reference;
    use formation_consensus::formation::balanced::{BalancedFormation, BalancedGains};
    use formation_consensus::formation::centre::{CentreFormation, CentreGains};
    use formation_consensus::formation::lagrangian::{
        ConstantInertia, LagrangianAgent, PeriodicInertia,
    };
    use formation_consensus::lti::LtiAgent;
    use formation_consensus::lti_consensus::LtiConsensus;
    use formation_law::{AgentLaw, Neighbor as LawNeighbor, Plant};
    use formation_so3::nalgebra::{Matrix1x3, Vector1};

    let lit = |x: f64| <T as formation_law::Real>::lit(x);
    let mut acc = T::zero();
    let (Ok(law), Ok(plant)) = (
        LtiConsensus::<T, 3, 1>::try_new(
            Matrix1x3::new(lit(-1.0), lit(-2.0), lit(-1.5)),
            Matrix3::identity(),
        ),
        LtiAgent::try_new(
            Matrix3::identity(),
            Vector3::z(),
            Vector3::z(),
            Vector3::y(),
            |x: &Vector3<T>| Vector1::new(x.x.sin()),
        ),
    ) else {
        return T::zero();
    };
    let heard = [LawNeighbor { weight: T::one(), message: -w }; 2];
    let u = law.output(T::zero(), &w, &(), &(), &heard).command;
    acc += u.x + plant.derivative(T::zero(), &w, &(u, Vector1::zeros())).norm();

    let (Ok(cg), Ok(bg), Ok(constant), Ok(periodic)) = (
        CentreGains::try_new(lit(1.0), lit(2.0), lit(1.0), lit(2.0), lit(0.1)),
        BalancedGains::try_new(lit(1.0), lit(1.0), lit(0.3), lit(0.3), lit(0.1)),
        ConstantInertia::try_new(lit(1.0), lit(0.1)),
        PeriodicInertia::try_new(lit(1.0), lit(0.2), lit(0.1)),
    ) else {
        return T::zero();
    };
    let own = (w, -w);
    let reference = Reference {
        position: w * lit(0.5),
        velocity: w,
        acceleration: Vector3::zeros(),
    };
    let heard = [LawNeighbor { weight: T::one(), message: (-w, w) }; 2];
    if let (Ok(c1), Ok(c2), Ok(b1), Ok(b2)) = (
        CentreFormation::try_new(cg, constant, w),
        CentreFormation::try_new(cg, periodic, w),
        BalancedFormation::try_new(bg, constant, w),
        BalancedFormation::try_new(bg, periodic, w),
    ) {
        acc += c1.output(T::zero(), &own, &reference, &(), &heard).command.norm();
        acc += c2.output(T::zero(), &own, &reference, &(), &heard).command.norm();
        acc += b1.output(T::zero(), &own, &reference, &(), &heard).command.norm();
        acc += b2.output(T::zero(), &own, &reference, &(), &heard).command.norm();
    }
    acc += LagrangianAgent { model: constant }
        .derivative(T::zero(), &own, &w)
        .1
        .norm();
    acc += LagrangianAgent { model: periodic }
        .derivative(T::zero(), &own, &w)
        .1
        .norm();
    acc
}

/// Exercises the geometry and every law in `f32` and returns a checksum.
#[unsafe(no_mangle)]
pub extern "C" fn formation_nostd_check_f32(x: f32, y: f32, z: f32) -> f32 {
    check(Vector3::new(x, y, z)) + check_chapter5(Vector3::new(x, y, z))
}

/// The same in `f64`.
#[unsafe(no_mangle)]
pub extern "C" fn formation_nostd_check_f64(x: f64, y: f64, z: f64) -> f64 {
    check(Vector3::new(x, y, z)) + check_chapter5(Vector3::new(x, y, z))
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
