//! Nanoseconds per torque evaluation of every Chapter 3 synchronization law, for an
//! agent with 1, 3 and 12 neighbours, in `f32` and `f64`; (3.67)+(3.73) also with the
//! attitudes as unit quaternions (`…_quaternion`, what the simulator hands it).
//!
//! Run: `cargo bench -p formation-benches --bench attitude_laws`.
#![allow(clippy::unwrap_used, missing_docs)]

use core::hint::black_box;
use core::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use formation_so3::attitude_error::AntipodalPolicy;
use formation_so3::nalgebra::{Matrix3, UnitQuaternion, Vector3};
use formation_so3::rigid_body::{AgentLaw, AttitudeNeighbor, RigidBodyState, neighbor};
use formation_so3::sync::{
    Adaptation, HalfAngleAdaptive, HalfAngleKnownInertia, HalfAngleRobustSign,
    HalfAngleRobustSmooth, Inertia, SignRobust, SmoothRobust, SyncGains, TraceAdaptive,
    TraceRobustSign, TraceRobustSmooth,
};
use formation_so3::{Real, SO3};

/// Seeded neighbour messages (xorshift64*): attitudes within ±0.5 rad per axis of the
/// identity and rates within ±0.5 rad/s — the operating regime of a synchronizing
/// network (relative angles below 2π/3 take the fast half-angle path).
fn messages<T: Real>(n: usize, seed: u64) -> Vec<AttitudeNeighbor<T>> {
    let mut s = seed;
    let mut next = move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        #[allow(clippy::cast_precision_loss)]
        let u = (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        T::lit(u - 0.5)
    };
    (0..n)
        .map(|_| {
            neighbor(
                T::one(),
                SO3::exp(&Vector3::new(next(), next(), next())),
                Vector3::new(next(), next(), next()),
            )
        })
        .collect()
}

fn bench_law<T, L, E>(c: &mut Criterion, name: &str, ty: &str, law: &L, est: E)
where
    T: Real,
    E: Copy,
    L: AgentLaw<
            T,
            State = RigidBodyState<T>,
            Message = RigidBodyState<T>,
            Estimate = E,
            Input = (),
            Command = Vector3<T>,
        >,
{
    let mut g = c.benchmark_group(format!("{name}/{ty}"));
    g.warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(600))
        .sample_size(20);
    let own = RigidBodyState {
        attitude: SO3::exp(&Vector3::new(T::lit(0.3), T::lit(-0.2), T::lit(0.1))),
        omega: Vector3::z(),
    };
    for n in [1usize, 3, 12] {
        let msgs = messages::<T>(n, 7 + n as u64);
        g.bench_with_input(BenchmarkId::from_parameter(n), &msgs, |b, msgs| {
            b.iter(|| {
                black_box(law).output(
                    T::zero(),
                    black_box(&own),
                    &(),
                    black_box(&est),
                    black_box(msgs),
                )
            });
        });
    }
    g.finish();
}

/// (3.67)+(3.73) on the same agent and messages as [`bench_law`], attitudes as unit
/// quaternions.
fn bench_quaternion<T: Real>(c: &mut Criterion, ty: &str, law: &HalfAngleAdaptive<T>) {
    let mut g = c.benchmark_group(format!("half_angle_adaptive_3_67_quaternion/{ty}"));
    g.warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(600))
        .sample_size(20);
    let q = |r: &SO3<T>| UnitQuaternion::new_unchecked(r.quaternion());
    let own = RigidBodyState {
        attitude: q(&SO3::exp(&Vector3::new(
            T::lit(0.3),
            T::lit(-0.2),
            T::lit(0.1),
        ))),
        omega: Vector3::z(),
    };
    let j_hat = Matrix3::identity() * T::lit(0.7);
    for n in [1usize, 3, 12] {
        let msgs: Vec<AttitudeNeighbor<T, UnitQuaternion<T>>> = messages::<T>(n, 7 + n as u64)
            .iter()
            .map(|m| neighbor(m.weight, q(&m.message.attitude), m.message.omega))
            .collect();
        g.bench_with_input(BenchmarkId::from_parameter(n), &msgs, |b, msgs| {
            b.iter(|| black_box(law).torque(black_box(&own), black_box(&j_hat), black_box(msgs)));
        });
    }
    g.finish();
}

fn all<T: Real>(c: &mut Criterion, ty: &str) {
    let sync = SyncGains::try_new(T::lit(5.0), T::lit(1.0), T::lit(1.0), Vector3::z()).unwrap();
    let adaptation = Adaptation::try_new(T::lit(1.0), T::lit(0.1)).unwrap();
    let inertia = Inertia::try_new(Matrix3::from_diagonal(&Vector3::new(
        T::lit(0.6),
        T::lit(0.8),
        T::lit(1.0),
    )))
    .unwrap();
    let robust = SmoothRobust::try_new(T::lit(20.0), T::lit(1.0)).unwrap();
    let sign = SignRobust::try_new(Vector3::repeat(T::lit(10.0)), T::lit(0.1)).unwrap();
    let policy = AntipodalPolicy::Printed;
    let j_hat = Matrix3::identity() * T::lit(0.7);
    bench_law(
        c,
        "trace_adaptive_3_13",
        ty,
        &TraceAdaptive { sync, adaptation },
        j_hat,
    );
    bench_law(
        c,
        "trace_robust_smooth_3_24",
        ty,
        &TraceRobustSmooth {
            sync,
            adaptation,
            robust,
        },
        j_hat,
    );
    bench_law(
        c,
        "trace_robust_sign_3_32",
        ty,
        &TraceRobustSign {
            sync,
            adaptation,
            sign,
        },
        j_hat,
    );
    bench_law(
        c,
        "half_angle_known_3_47",
        ty,
        &HalfAngleKnownInertia {
            sync,
            inertia,
            policy,
        },
        (),
    );
    bench_law(
        c,
        "half_angle_adaptive_3_67",
        ty,
        &HalfAngleAdaptive {
            sync,
            adaptation,
            policy,
        },
        j_hat,
    );
    bench_quaternion(
        c,
        ty,
        &HalfAngleAdaptive {
            sync,
            adaptation,
            policy,
        },
    );
    bench_law(
        c,
        "half_angle_robust_sign_3_77",
        ty,
        &HalfAngleRobustSign {
            sync,
            adaptation,
            sign,
            policy,
        },
        j_hat,
    );
    bench_law(
        c,
        "half_angle_robust_smooth_3_82",
        ty,
        &HalfAngleRobustSmooth {
            sync,
            inertia,
            robust,
            policy,
        },
        (),
    );
}

fn benches(c: &mut Criterion) {
    all::<f64>(c, "f64");
    all::<f32>(c, "f32");
}

criterion_group!(attitude_laws, benches);
criterion_main!(attitude_laws);
