//! Extremum seeking and motion camouflage: nanoseconds per seeking step of one agent
//! (every law, f64; target < 100 ns; heading consensus as the peer), a 2000 s
//! motion-camouflage run end to end at its step (target < 1 s), and agent-steps per
//! second of a unicycle source-seeking ring beside two peers measured in the same run:
//! a heading-consensus ring through the same harness, and the attitude ring (the
//! adaptive optimal-norm law (3.67)+(3.73)) through the simulator.
//!
//! Run: `cargo bench -p formation-benches --bench extremum`.
#![allow(clippy::unwrap_used, missing_docs)]

use core::hint::black_box;
use core::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use formation_consensus::graph::Graph;
use formation_extremum::Goal;
use formation_extremum::adaptive::{AdaptiveSeeker, Measurement};
use formation_extremum::camouflage::{
    CamouflageChaser, CamouflageSeeker, Robustness, SpatialCamouflageSeeker, Target,
};
use formation_extremum::dither::{Dither, Tone};
use formation_extremum::field::Quadratic;
use formation_extremum::gradient::GradientSeeker;
use formation_extremum::newton::NewtonSeeker;
use formation_extremum::sensing::Sensed;
use formation_extremum::spatial::{SpatialSourceSeeking, SpatialState};
use formation_extremum::testing::{Network, Pursuit};
use formation_extremum::unicycle::{
    FormationCost, HeadingConsensus, SeekingFilters, SeekingMessage, SourceSeeking, Unicycle,
    UnicycleState,
};
use formation_law::{AgentLaw, Circle, Neighbor};
use formation_sim::runner::NoHooks;
use formation_sim::{Runner, Scenario};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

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

/// One `output` call of every per-agent law, f64, two neighbours where the law has any.
fn seeking_step(c: &mut Criterion) {
    let mut g = group(c, "extremum_step_f64");
    let dither = Dither::try_new([
        Some(Tone::sine(0.1, 50.0).unwrap()),
        Some(Tone::sine(0.1, 70.0).unwrap()),
    ])
    .unwrap();
    let own = Vector2::new(0.2, -0.1);
    let heard = [Neighbor {
        weight: 1.0,
        message: Vector2::new(0.5, 0.5),
    }; 2];
    let gradient = GradientSeeker::builder(1.0, Goal::Maximize, dither)
        .high_pass(1.0)
        .low_pass(5.0)
        .consensus(1.0)
        .tracking(2.0)
        .build()
        .unwrap();
    let e = gradient.initial_estimate(&own, 0.7, &own);
    g.bench_function("gradient", |b| {
        b.iter(|| {
            black_box(&gradient).output(
                black_box(0.3),
                black_box(&own),
                black_box(&0.7),
                black_box(&e),
                black_box(&heard),
            )
        })
    });
    let newton = NewtonSeeker::builder(0.5, Goal::Maximize, dither, 1.0, 2.0)
        .high_pass(0.5)
        .consensus(1.0)
        .build()
        .unwrap();
    let e = newton.initial_estimate(&own, 0.7, &own, 0.5);
    g.bench_function("newton", |b| {
        b.iter(|| {
            black_box(&newton).output(
                black_box(0.3),
                black_box(&own),
                black_box(&0.7),
                black_box(&e),
                black_box(&heard),
            )
        })
    });
    let adaptive = AdaptiveSeeker::builder(
        10.0,
        1.0,
        Vector2::repeat(1.0),
        dither,
        Measurement::SquaredDistance,
    )
    .consensus(1.0)
    .build()
    .unwrap();
    let e = adaptive.initial_estimate(&own, 0.7, &own);
    g.bench_function("adaptive", |b| {
        b.iter(|| {
            black_box(&adaptive).output(
                black_box(0.3),
                black_box(&own),
                black_box(&0.7),
                black_box(&e),
                black_box(&heard),
            )
        })
    });
    let pose: UnicycleState<f64> = (own, Circle(0.4));
    let messages = [Neighbor {
        weight: 1.0,
        message: SeekingMessage {
            point: Vector2::new(1.0, 0.0),
            innovation: 0.1,
        },
    }; 2];
    let source = SourceSeeking::builder(1.0, 60.0, 20.0, 1.0)
        .sensor_offset(0.1)
        .damping(5.0)
        .formation(FormationCost::Distance {
            weight: 5.0,
            distance: 1.0,
        })
        .build()
        .unwrap();
    let e = source.initial_estimate(&pose, 0.7, &messages);
    g.bench_function("unicycle_source", |b| {
        b.iter(|| {
            black_box(&source).output(
                black_box(0.3),
                black_box(&pose),
                black_box(&0.7),
                black_box(&e),
                black_box(&messages),
            )
        })
    });
    let sensed = Sensed::new(source, Quadratic::<f64, 2>::thesis_example());
    g.bench_function("unicycle_source_with_field", |b| {
        b.iter(|| {
            black_box(&sensed).output(
                black_box(0.3),
                black_box(&pose),
                &(),
                black_box(&e),
                black_box(&messages),
            )
        })
    });
    let spatial: SpatialState<f64> = (
        Vector3::new(0.1, 0.2, 0.3),
        UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
    );
    let messages3 = [Neighbor {
        weight: 1.0,
        message: SeekingMessage {
            point: Vector3::new(1.0, 0.0, 0.5),
            innovation: 0.1,
        },
    }; 2];
    let spatial_source = SpatialSourceSeeking::builder([1.0, 1.0], [60.0, 73.0], 20.0, 1.0)
        .sensor_offset(0.1)
        .formation(FormationCost::Distance {
            weight: 5.0,
            distance: 1.0,
        })
        .build()
        .unwrap();
    let e = spatial_source.initial_estimate(&spatial, 0.7, &messages3);
    g.bench_function("spatial_source", |b| {
        b.iter(|| {
            black_box(&spatial_source).output(
                black_box(0.3),
                black_box(&spatial),
                black_box(&0.7),
                black_box(&e),
                black_box(&messages3),
            )
        })
    });
    // the peer: the crate's simplest unicycle law, two neighbours
    let consensus = HeadingConsensus::try_new(0.2, 1.0).unwrap();
    let poses = [Neighbor {
        weight: 1.0,
        message: pose,
    }; 2];
    g.bench_function("peer_heading_consensus", |b| {
        b.iter(|| {
            black_box(&consensus).output(
                black_box(0.3),
                black_box(&pose),
                &(),
                &(),
                black_box(&poses),
            )
        })
    });
    let target = Target {
        position: Vector2::new(3.0, 4.0),
        velocity: Vector2::new(0.0, 0.1),
    };
    let chaser = CamouflageChaser::try_new(
        7.5,
        0.2,
        0.1,
        Robustness::Smooth {
            bound: 1.0,
            epsilon: 0.01,
        },
    )
    .unwrap();
    g.bench_function("camouflage_smooth", |b| {
        b.iter(|| {
            black_box(&chaser).output(
                black_box(0.3),
                black_box(&pose),
                black_box(&target),
                &(),
                &[],
            )
        })
    });
    let seeker = CamouflageSeeker::builder(0.3, 10.0, 60.0, 1.0, 0.2)
        .build()
        .unwrap();
    let e = seeker.initial_estimate(&pose, &target);
    g.bench_function("camouflage_seeker", |b| {
        b.iter(|| {
            black_box(&seeker).output(
                black_box(0.3),
                black_box(&pose),
                black_box(&target),
                black_box(&e),
                &[],
            )
        })
    });
    let target3 = Target {
        position: Vector3::new(3.0, 4.0, 1.0),
        velocity: Vector3::new(0.0, 0.1, 0.0),
    };
    let seeker3 = SpatialCamouflageSeeker::builder([0.1, 0.1], [20.0, 26.0], 800.0, 5.0, 0.2)
        .build()
        .unwrap();
    let e = seeker3.initial_estimate(&spatial, &target3);
    g.bench_function("spatial_camouflage_seeker", |b| {
        b.iter(|| {
            black_box(&seeker3).output(
                black_box(0.3),
                black_box(&spatial),
                black_box(&target3),
                black_box(&e),
                &[],
            )
        })
    });
    g.finish();
}

fn planar_target(_t: f64, x: &UnicycleState<f64>) -> Target<f64, 2> {
    Target {
        position: x.0,
        velocity: Vector2::new(x.1.0.cos(), x.1.0.sin()) * 0.1,
    }
}

/// The planar camouflage run of Fig. 4.19–4.21, 2000 s at h = 0.01 s (200 000 RK4
/// steps of the chaser with the evader integrated to every stage), end to end; and the
/// same with the smooth analytic law (4.142).
fn camouflage_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("camouflage_2000s_f64");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(8));
    let chaser: UnicycleState<f64> = (Vector2::zeros(), Circle(0.5));
    let evader: UnicycleState<f64> = (
        Vector2::new(120.0, 90.0),
        Circle(core::f64::consts::FRAC_PI_2),
    );
    let plan = |t: f64| (0.001 * t).sin();
    let seeker = CamouflageSeeker::builder(0.3, 10.0, 60.0, 1.0, 0.2)
        .build()
        .unwrap();
    g.bench_function("seeker_planar", |b| {
        b.iter(|| {
            let e = seeker.initial_estimate(&chaser, &planar_target(0.0, &evader));
            let mut run = Pursuit::new(
                Unicycle::try_new(0.2).unwrap(),
                seeker,
                chaser,
                e,
                Unicycle::try_new(0.1).unwrap(),
                evader,
                plan,
                planar_target,
                0.01,
            )
            .unwrap();
            for _ in 0..200_000 {
                run.step();
            }
            black_box(run.chaser)
        });
    });
    let law = CamouflageChaser::try_new(
        7.5,
        0.2,
        0.1,
        Robustness::Smooth {
            bound: 1.0,
            epsilon: 0.01,
        },
    )
    .unwrap();
    g.bench_function("smooth_law", |b| {
        b.iter(|| {
            let mut run = Pursuit::new(
                Unicycle::try_new(0.2).unwrap(),
                law,
                chaser,
                (),
                Unicycle::try_new(0.1).unwrap(),
                evader,
                plan,
                planar_target,
                0.01,
            )
            .unwrap();
            for _ in 0..200_000 {
                run.step();
            }
            black_box(run.chaser)
        });
    });
    g.finish();
}

const RING: usize = 100;
const STEPS: usize = 1000;

/// Agent-steps per second: a ring of 100 unicycles under cooperative source seeking
/// (field read at every stage, distance formation, messages exchanged every step), a
/// ring of 100 under heading consensus through the same harness, and the attitude ring
/// of 100 through the simulator (as `benches/sim.rs`'s `ring_100`).
fn network_rate(c: &mut Criterion) {
    let mut g = c.benchmark_group("network_agent_steps_f64");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    g.throughput(Throughput::Elements((RING * STEPS) as u64));
    let field = Quadratic::<f64, 2>::thesis_example();
    let law = SourceSeeking::builder(1.0, 60.0, 20.0, 1.0)
        .sensor_offset(0.1)
        .formation(FormationCost::Distance {
            weight: 5.0,
            distance: 1.0,
        })
        .build()
        .unwrap();
    #[allow(clippy::cast_precision_loss)]
    let starts: Vec<UnicycleState<f64>> = (0..RING)
        .map(|i| {
            let a = 2.0 * core::f64::consts::PI * i as f64 / RING as f64;
            (Vector2::new(5.0 * a.cos(), 5.0 * a.sin()), Circle(a + 1.5))
        })
        .collect();
    let rest = SeekingFilters {
        field: 0.0,
        formation: 0.0,
    };
    let seeking = Network::new(
        vec![Unicycle::try_new(0.1).unwrap(); RING],
        vec![Sensed::new(law, field); RING],
        starts.clone(),
        vec![rest; RING],
        Graph::ring(RING),
        2e-3,
    )
    .unwrap();
    g.bench_function("unicycle_source_seeking_ring_100", |b| {
        b.iter(|| {
            let mut net = seeking.clone();
            for _ in 0..STEPS {
                net.step();
            }
            black_box(net.states[0])
        });
    });
    let heading = Network::new(
        vec![Unicycle::try_new(0.1).unwrap(); RING],
        vec![HeadingConsensus::try_new(0.2, 1.0).unwrap(); RING],
        starts,
        vec![(); RING],
        Graph::ring(RING),
        2e-3,
    )
    .unwrap();
    g.bench_function("unicycle_heading_consensus_ring_100", |b| {
        b.iter(|| {
            let mut net = heading.clone();
            for _ in 0..STEPS {
                net.step();
            }
            black_box(net.states[0])
        });
    });
    let text = format!(
        r#"name = "bench"
seed = 1
duration = {duration}
step = 0.001
[agents]
kind = "rigid_body"
count = {RING}
inertia = {{ kind = "uniform", min = 0.5, max = 1.5 }}
attitude = {{ kind = "random_angle", max_angle = 2.5 }}
[graph]
kind = "ring"
[law]
kind = "optimal_norm_adaptive"
mu = 5.0
alpha = 1.0
[record]
every = {STEPS}
[observer]
lyapunov = false
"#,
        duration = STEPS as f64 * 0.001,
    );
    let runner = Runner::new(Scenario::from_toml(&text).unwrap()).unwrap();
    g.bench_function("attitude_optimal_norm_adaptive_ring_100_simulator", |b| {
        b.iter(|| black_box(runner.run(&mut NoHooks).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, seeking_step, camouflage_run, network_rate);
criterion_main!(benches);
