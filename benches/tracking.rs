//! ns per call of the Section 3.4 tracking law (3.108) with adaptation, f32 and f64:
//! the measured-`ψ̇` form (`torque`) and the input-dependent fuel form
//! (`torque_input_dependent`, which also solves (3.162)).

// Setup failures are bugs of the benchmark itself.
#![allow(clippy::expect_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use formation_so3::rigid_body::RigidBodyState;
use formation_so3::tracking::{
    InertiaBounds, InertiaSignals, PerTerm, Reference, TrackingAdaptation, TrackingGains, torque,
    torque_input_dependent,
};
use formation_so3::weighted_error::ErrorWeight;
use formation_so3::{Real, SO3};
use nalgebra::{Matrix3, Vector3};

struct Case<T: Real> {
    gains: TrackingGains<T, 1>,
    state: RigidBodyState<T>,
    reference: Reference<T>,
    est: PerTerm<Matrix3<T>, 1>,
}

fn case<T: Real>(adaptation: TrackingAdaptation<T, 1>) -> Case<T> {
    let l = T::lit;
    let k = ErrorWeight::try_new(Matrix3::from_diagonal(&Vector3::new(
        l(1.0),
        l(1.5),
        l(2.0),
    )))
    .expect("valid K_p");
    let gains = TrackingGains::with_thesis_b2(
        k,
        l(100.0),
        l(200.0),
        InertiaBounds {
            sigma_min: l(30.0),
            sigma_max: l(65.0),
        },
        PerTerm::splat(l(1.0)),
        adaptation,
    )
    .expect("valid gains");
    Case {
        gains,
        state: RigidBodyState {
            attitude: SO3::exp(&Vector3::new(l(0.4), l(-0.3), l(0.2))),
            omega: Vector3::new(l(0.1), l(-0.2), l(0.3)),
        },
        reference: Reference {
            attitude: SO3::exp(&Vector3::new(l(0.1), l(0.2), l(-0.1))),
            omega: Vector3::new(l(0.0), l(0.1), l(0.05)),
            omega_dot: Vector3::new(l(0.01), l(0.0), l(-0.02)),
        },
        est: PerTerm {
            rigid: Matrix3::from_diagonal(&Vector3::new(l(50.0), l(55.0), l(60.0))),
            terms: [Matrix3::identity() * l(-0.02)],
        },
    }
}

fn bench_type<T: Real>(c: &mut Criterion, name: &str) {
    let signals = InertiaSignals {
        psi: [T::lit(10.0)],
        psi_dot: [T::lit(3.0)],
    };
    let variants = [
        ("gradient", TrackingAdaptation::Gradient),
        (
            "sigma",
            TrackingAdaptation::SigmaModification {
                sigma0: PerTerm::splat(T::lit(0.5)),
                m0: PerTerm::splat(T::lit(60.0)),
            },
        ),
        (
            "projection",
            TrackingAdaptation::Projection {
                epsilon: PerTerm::splat(T::lit(5000.0)),
            },
        ),
    ];
    for (label, adaptation) in variants {
        let x = case::<T>(adaptation);
        c.bench_function(&format!("tracking/{name}/torque/{label}"), |b| {
            b.iter(|| {
                torque(
                    black_box(&x.gains),
                    black_box(&x.state),
                    black_box(&x.reference),
                    black_box(&signals),
                    black_box(&x.est),
                )
            });
        });
    }
    let x = case::<T>(TrackingAdaptation::Gradient);
    c.bench_function(
        &format!("tracking/{name}/torque_input_dependent/gradient"),
        |b| {
            b.iter(|| {
                torque_input_dependent(
                    black_box(&x.gains),
                    black_box(&x.state),
                    black_box(&x.reference),
                    black_box(&[T::lit(10.0)]),
                    black_box(&x.est),
                )
            });
        },
    );
}

fn benches(c: &mut Criterion) {
    bench_type::<f64>(c, "f64");
    bench_type::<f32>(c, "f32");
}

criterion_group!(tracking, benches);
criterion_main!(tracking);
