//! Nanoseconds per estimator step of one agent with 3 neighbours, `f64`, for a planar
//! field with a full Hessian (`m = 2`, `P = 5` parameters): the rate evaluation
//! (`output`) of every Section 4.2 estimator, and one RK4 closed-loop step (four
//! evaluations and the integration) of the consensus estimator (4.14) alone and behind
//! its regressor filters. The peer is the linear consensus law on the same 5-vectors.
//!
//! Run: `cargo bench -p formation-benches --bench estimation`.
#![allow(clippy::unwrap_used, missing_docs)]

use core::hint::black_box;
use core::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use formation_consensus::estimation::{
    ConsensusEstimator, DataMemory, FilterPole, Filtered, Full, NormalizedConsensus,
    QuadraticField, RecordedData, Regression, Selfish, TwoTimeScale,
};
use formation_consensus::linear::{LinearConsensus, SingleIntegrator};
use formation_law::integrator::closed_loop_step;
use formation_law::{AgentLaw, Neighbor};
use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

type V5 = SVector<f64, 5>;

/// Seeded values in `[−0.5, 0.5)` (xorshift64*).
fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        #[allow(clippy::cast_precision_loss)]
        let u = (s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        u - 0.5
    }
}

fn vector(next: &mut impl FnMut() -> f64) -> V5 {
    V5::from_fn(|_, _| next())
}

fn neighbours<M>(mut message: impl FnMut() -> M) -> [Neighbor<f64, M>; 3] {
    [(); 3].map(|()| Neighbor {
        weight: 1.0,
        message: message(),
    })
}

fn group<'a>(
    c: &'a mut Criterion,
    name: &str,
) -> criterion::BenchmarkGroup<'a, criterion::measurement::WallTime> {
    let mut g = c.benchmark_group(name);
    g.warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
        .sample_size(30);
    g
}

fn outputs(c: &mut Criterion) {
    let mut next = stream(11);
    let eta = vector(&mut next);
    let r = Regression::exact(vector(&mut next), &eta);
    let est = vector(&mut next);
    let heard = neighbours(|| vector(&mut next));
    let mut g = group(c, "estimation_output_f64_3_neighbours");

    let linear = LinearConsensus::<f64, 5>::try_new(1.0).unwrap();
    g.bench_function("linear_consensus_peer", |b| {
        b.iter(|| black_box(&linear).output(0.0, black_box(&est), &(), &(), black_box(&heard)));
    });
    let selfish = Selfish::<f64, 5>::try_new(1.0).unwrap();
    let none = [Neighbor {
        weight: 1.0,
        message: (),
    }; 3];
    g.bench_function("selfish_4_11", |b| {
        b.iter(|| {
            black_box(&selfish).output(0.0, &(), black_box(&r), black_box(&est), black_box(&none))
        });
    });
    let consensus = ConsensusEstimator::<f64, 5>::try_new(1.0).unwrap();
    g.bench_function("consensus_4_14", |b| {
        b.iter(|| {
            black_box(&consensus).output(
                0.0,
                &(),
                black_box(&r),
                black_box(&est),
                black_box(&heard),
            )
        });
    });
    let gamma = SMatrix::<f64, 5, 5>::from_fn(|i, j| if i == j { 2.0 } else { 0.1 });
    let normalized = NormalizedConsensus::try_new(gamma, 1.0).unwrap();
    g.bench_function("normalized_4_19", |b| {
        b.iter(|| {
            black_box(&normalized).output(
                0.0,
                &(),
                black_box(&r),
                black_box(&est),
                black_box(&heard),
            )
        });
    });
    let two = TwoTimeScale::<f64, 5>::try_new(1.0, 1.0, 0.01).unwrap();
    let s = two.start(est);
    let heard_two = neighbours(|| two.broadcast(&(), &two.start(vector(&mut next))));
    g.bench_function("two_time_scale_4_70", |b| {
        b.iter(|| {
            black_box(&two).output(
                0.0,
                &(),
                black_box(&r),
                black_box(&s),
                black_box(&heard_two),
            )
        });
    });
    let mut memory = DataMemory::new();
    for _ in 0..8 {
        memory
            .record(&Regression::exact(vector(&mut next), &eta))
            .unwrap();
    }
    let recorded = RecordedData::try_new(1.0, 1.0, memory).unwrap();
    g.bench_function("recorded_data_4_74", |b| {
        b.iter(|| {
            black_box(&recorded).output(0.0, &(), black_box(&r), black_box(&est), black_box(&heard))
        });
    });
    let field = QuadraticField::try_new(
        Matrix2::new(2.0, 0.5, 0.5, 1.0),
        Vector2::new(1.0, -0.5),
        3.0,
    )
    .unwrap();
    let filtered = Filtered::new(Full::<2>, FilterPole::try_new(1.0).unwrap(), consensus);
    let p = Vector2::new(0.3, -0.2);
    let fe = filtered.start(&Vector2::zeros(), field.value(&Vector2::zeros()), est);
    let y = field.value(&p);
    g.bench_function("filtered_consensus_4_10_4_14", |b| {
        b.iter(|| {
            black_box(&filtered).output(
                0.0,
                black_box(&p),
                black_box(&y),
                black_box(&fe),
                black_box(&heard),
            )
        });
    });
    g.finish();
}

fn steps(c: &mut Criterion) {
    let mut next = stream(23);
    let eta = vector(&mut next);
    let r = Regression::exact(vector(&mut next), &eta);
    let est = vector(&mut next);
    let heard = neighbours(|| vector(&mut next));
    let mut g = group(c, "estimation_rk4_step_f64_3_neighbours");
    let consensus = ConsensusEstimator::<f64, 5>::try_new(1.0).unwrap();
    g.bench_function("consensus_4_14", |b| {
        b.iter(|| {
            closed_loop_step(
                &SingleIntegrator::<1>,
                black_box(&consensus),
                0.0,
                1e-2,
                &SVector::<f64, 1>::zeros(),
                black_box(&est),
                black_box(&heard),
                |_| (),
                |_| r,
                |_, ()| SVector::<f64, 1>::zeros(),
            )
        });
    });
    let field = QuadraticField::try_new(
        Matrix2::new(2.0, 0.5, 0.5, 1.0),
        Vector2::new(1.0, -0.5),
        3.0,
    )
    .unwrap();
    let filtered = Filtered::new(Full::<2>, FilterPole::try_new(1.0).unwrap(), consensus);
    let p = Vector2::new(0.3, -0.2);
    let fe = filtered.start(&Vector2::zeros(), field.value(&Vector2::zeros()), est);
    g.bench_function("filtered_consensus_4_10_4_14", |b| {
        b.iter(|| {
            closed_loop_step(
                &SingleIntegrator::<2>,
                black_box(&filtered),
                0.0,
                1e-2,
                black_box(&p),
                black_box(&fe),
                black_box(&heard),
                |x| *x,
                |t| field.value(&Vector2::new(0.3 + t, -0.2)),
                |_, ()| Vector2::new(1.0, 0.0),
            )
        });
    });
    g.finish();
}

criterion_group!(benches, outputs, steps);
criterion_main!(benches);
