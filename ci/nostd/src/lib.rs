//! Links the core crates into a `#![no_std]` static library, as firmware would.
//!
//! Every law (the eight synchronization laws, also through the `SyncLaw` dispatch of
//! `SyncLawKind::ALL`, the tracking law, plain, input-dependent and through `AgentLaw`,
//! linear consensus, the distributed estimators of Section 4.2 with their filters and
//! parametrizations, the extremum-seeking and camouflage laws, and the Chapter 5
//! consensus law of linear agents and the two formation laws with both inertia models,
//! with the plants they drive) is called in `f32` and `f64`, so the build monomorphizes
//! them all without std.
#![no_std]

mod consensus;
mod extremum;
mod formation;

use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error, trace_error};
use formation_so3::nalgebra::{Matrix3, Vector3};
use formation_so3::rigid_body::AgentLaw;
use formation_so3::rigid_body::{RigidBodyState, neighbor};
use formation_so3::sync::{
    Adaptation, HalfAngleAdaptive, HalfAngleKnownInertia, HalfAngleRobustSign,
    HalfAngleRobustSmooth, Inertia, SignRobust, SmoothRobust, SyncGains, SyncLaw, SyncLawKind,
    SyncParameters, TraceAdaptive, TraceKnownInertia, TraceRobustSign, TraceRobustSmooth,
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
    let n = [neighbor(T::one(), r, -w); 2];
    let j_hat = Matrix3::identity();
    acc += TraceKnownInertia { sync, inertia }
        .torque(&own, &n)
        .command
        .norm();
    let params = SyncParameters {
        sync,
        adaptation,
        inertia: Some(inertia),
        smooth: Some(robust),
        sign: Some(sign),
        policy,
    };
    for kind in SyncLawKind::ALL {
        if let Ok(law) = SyncLaw::try_new(kind, &params) {
            acc += law.output(T::zero(), &own, &(), &j_hat, &n).command.norm();
        }
    }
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
    let adaptations: [tracking::TrackingAdaptation<T, 1>; 3] = [
        tracking::TrackingAdaptation::Gradient,
        tracking::TrackingAdaptation::SigmaModification {
            sigma0: PerTerm::splat(lit(0.1)),
            m0: PerTerm::splat(lit(10.0)),
        },
        tracking::TrackingAdaptation::Projection {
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
        for rates in [
            tracking::SignalRates::Measured,
            tracking::SignalRates::FromMoment,
        ] {
            let law = tracking::TrackingLaw { gains, rates };
            let body = tracking::TrackedBody { body: own, signals };
            acc += law
                .output(T::zero(), &body, &reference, &est, &[])
                .command
                .norm();
        }
    }
    acc
}

/// Every estimator of `formation_consensus::estimation` at a position `θ` and field
/// value `y`, through the filters and the parametrizations, and the recovery of the
/// source; a checksum.
fn estimators<T: formation_law::Real>(theta: Vector3<T>, y: T) -> T {
    use formation_consensus::estimation::{
        ConsensusEstimator, DataMemory, Diagonal, DiscreteFilter, FilterPole, Filtered, Full,
        Isotropic, NormalizedConsensus, Parametrization, PiAverage, PiState, QuadraticField,
        RecordedData, Regression, SampledRegressor, Selfish, TwoTimeScale,
    };
    use formation_law::{AgentLaw, Neighbor};
    use formation_so3::nalgebra::{SMatrix, SVector, Vector2};
    let lit = T::lit;
    let p2 = Vector2::new(theta.x, theta.y);
    let (Ok(pole), Ok(selfish), Ok(consensus), Ok(normalized), Ok(two)) = (
        FilterPole::try_new(lit(1.0)),
        Selfish::<T, 5>::try_new(lit(1.0)),
        ConsensusEstimator::<T, 5>::try_new(lit(1.0)),
        NormalizedConsensus::<T, 9>::try_new(SMatrix::identity(), lit(0.5)),
        TwoTimeScale::<T, 6>::try_new(lit(1.0), lit(1.0), lit(0.01)),
    ) else {
        return T::zero();
    };
    let eta = SVector::<T, 5>::repeat(lit(0.5));
    let mut memory = DataMemory::new();
    let _ = memory.record(&Regression::exact(SVector::repeat(lit(1.0)), &eta));
    let (Ok(recorded), Ok(inner2), Ok(sampling)) = (
        RecordedData::try_new(lit(1.0), lit(1.0), memory),
        ConsensusEstimator::<T, 2>::try_new(lit(1.0)),
        DiscreteFilter::try_new(pole, lit(0.01)),
    ) else {
        return T::zero();
    };
    let r = Regression::exact(Full::<2>.regressor(&p2), &eta);
    let n5 = [Neighbor {
        weight: T::one(),
        message: eta,
    }; 2];
    let mut acc = selfish
        .output(T::zero(), &(), &r, &eta, &[])
        .estimate_rate
        .sum()
        + recorded
            .output(T::zero(), &(), &r, &eta, &n5)
            .estimate_rate
            .sum();
    let planar = Filtered::new(Full::<2>, pole, consensus);
    let e = planar.start(&p2, y, SVector::zeros());
    acc += planar
        .output(T::zero(), &p2, &y, &e, &n5)
        .estimate_rate
        .inner
        .sum();
    let spatial = Filtered::new(Full::<3>, pole, normalized);
    let e = spatial.start(&theta, y, SVector::zeros());
    let n9 = [Neighbor {
        weight: T::one(),
        message: SVector::<T, 9>::zeros(),
    }; 2];
    acc += spatial
        .output(T::zero(), &theta, &y, &e, &n9)
        .estimate_rate
        .inner
        .sum();
    let diagonal = Filtered::new(Diagonal::<3>, pole, two);
    let e = diagonal.start(&theta, y, two.start(SVector::zeros()));
    let n6 = [Neighbor {
        weight: T::one(),
        message: two.broadcast(&(), &e.inner),
    }; 2];
    acc += diagonal
        .output(T::zero(), &theta, &y, &e, &n6)
        .estimate_rate
        .inner
        .average
        .sum();
    let drifting = Filtered::new(Isotropic::<2>, pole, inner2);
    let e = drifting.start(&p2, y, SVector::zeros());
    let n2 = [Neighbor {
        weight: T::one(),
        message: p2,
    }; 2];
    acc += drifting
        .output(T::zero(), &p2, &y, &e, &n2)
        .estimate_rate
        .inner
        .sum();
    let pi = PiAverage::<T, 5>::new();
    let ps = PiState::default();
    let np = [Neighbor {
        weight: T::one(),
        message: pi.broadcast(&(), &ps),
    }; 2];
    acc += pi
        .output(T::zero(), &(), &eta, &ps, &np)
        .estimate_rate
        .proportional
        .sum();
    let mut sensor = SampledRegressor::start(Full::<3>, sampling, &theta, y);
    acc += sensor.update(&(theta * lit(1.1)), y * lit(0.9)).measurement;
    if let Ok(field) = QuadraticField::try_new(SMatrix::identity(), theta, y) {
        acc += field.value(&(theta * lit(2.0)));
        if let Ok(eta) = Full::<3>.parameters(&field)
            && let Ok(source) = Full::<3>.recover(&eta)
        {
            acc += source.position.sum();
        }
    }
    acc
}

/// Exercises the geometry and every law in `f32` and returns a checksum.
#[unsafe(no_mangle)]
pub extern "C" fn formation_nostd_check_f32(x: f32, y: f32, z: f32) -> f32 {
    let w = Vector3::new(x, y, z);
    check(w) + consensus::check(w) + estimators(w, x * y) + extremum::check(x) + formation::check(w)
}

/// The same in `f64`.
#[unsafe(no_mangle)]
pub extern "C" fn formation_nostd_check_f64(x: f64, y: f64, z: f64) -> f64 {
    let w = Vector3::new(x, y, z);
    check(w) + consensus::check(w) + estimators(w, x * y) + extremum::check(x) + formation::check(w)
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}
