//! The cooperative source-seeking runs of Section 4.5 (Fig. 4.8–4.15), closed loop:
//! unicycles at 0.1 m/s with the heading dither sin(60t), sensors 0.1 m ahead, the
//! high-pass filters' constants 1, in the field z = 1 − (x−1)² − 1.2(y−1)². The thesis
//! does not state the steering gain, the formation weight or the initial conditions:
//! c = 20, β = 5, d = 0 and the starts below are this suite's.
#![allow(
    clippy::unwrap_used,
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss,
    clippy::cast_sign_loss,
    clippy::needless_range_loop
)] // test helpers outside #[test] functions

use formation_consensus::graph::Graph;
use formation_extremum::field::{Field, Quadratic};
use formation_extremum::sensing::Sensed;
use formation_extremum::spatial::{SpatialSourceSeeking, SpatialState, SpatialVehicle};
use formation_extremum::testing::Network;
use formation_extremum::unicycle::{
    FormationCost, SeekingFilters, SeekingView, SourceSeeking, SourceSeekingBuilder, Unicycle,
    UnicycleState,
};
use formation_law::{AgentLaw, Circle};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

const SPEED: f64 = 0.1;
const FREQUENCY: f64 = 60.0;
const STEP: f64 = 2e-3;

fn builder() -> SourceSeekingBuilder<f64> {
    SourceSeeking::builder(1.0, FREQUENCY, 20.0, 1.0).sensor_offset(0.1)
}

type Planar = Network<f64, Unicycle<f64>, Sensed<SourceSeeking<f64>, Quadratic<f64, 2>, 2>>;

/// A planar network in the field of Section 4.5, every filter at rest.
fn planar(laws: Vec<SourceSeeking<f64>>, starts: &[UnicycleState<f64>], graph: Graph) -> Planar {
    let field = Quadratic::<f64, 2>::thesis_example();
    let agents: Vec<_> = laws.into_iter().map(|l| Sensed::new(l, field)).collect();
    let rest = SeekingFilters {
        field: 0.0,
        formation: 0.0,
    };
    // At rest every innovation is zero: the first messages are the reading-free ones.
    let messages: Vec<_> = agents
        .iter()
        .zip(starts)
        .map(|(a, x)| a.law.broadcast(x, &rest))
        .collect();
    let mut net = Network::new(
        vec![Unicycle::try_new(SPEED).unwrap(); starts.len()],
        agents,
        starts.to_vec(),
        vec![rest; starts.len()],
        graph,
        STEP,
    )
    .unwrap();
    for i in 0..net.len() {
        let heard = net.neighbours_of(i, &messages);
        let a = &net.laws[i];
        net.estimates[i] = a
            .law
            .initial_estimate(&starts[i], a.reading(&starts[i]), &heard);
    }
    net
}

/// Runs `seconds`; records the centres once per second.
fn record(net: &mut Planar, seconds: usize) -> Vec<Vec<Vector2<f64>>> {
    let per_second = (1.0 / STEP).round() as usize;
    let mut out = Vec::with_capacity(seconds);
    for _ in 0..seconds {
        for _ in 0..per_second {
            net.step();
        }
        out.push(net.states.iter().map(|x| x.0).collect());
    }
    out
}

fn source() -> Vector2<f64> {
    Vector2::new(1.0, 1.0)
}

fn mean(x: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = x.fold((0.0, 0.0), |(s, n), v| (s + v, n + 1.0));
    s / n
}

fn starts2() -> [UnicycleState<f64>; 2] {
    [
        (Vector2::new(-1.5, 0.0), Circle(0.0)),
        (Vector2::new(0.5, -1.5), Circle(1.5)),
    ]
}

/// GIVEN two unicycles with the rendezvous cost (desired distance 0) WHEN they seek
/// the source THEN they first meet, then reach a neighbourhood of (1, 1) together
/// (Fig. 4.8, 4.10), and the network cost averaged over 5 s falls during the approach.
#[test]
fn two_unicycles_meet_then_seek_the_source_together() {
    let law = builder()
        .formation(FormationCost::Distance {
            weight: 5.0,
            distance: 0.0,
        })
        .build()
        .unwrap();
    let mut net = planar(vec![law, law], &starts2(), Graph::line(2));
    let field = Quadratic::<f64, 2>::thesis_example();
    let per_second = (1.0 / STEP).round() as usize;
    let mut track = Vec::new();
    let mut cost = Vec::new();
    for _ in 0..150 {
        let mut c = 0.0;
        for _ in 0..per_second {
            net.step();
            c += net
                .figures(&law, |i| SeekingView {
                    point: net.states[i].0,
                    suboptimality: field.peak() - field.value(&net.states[i].0),
                })
                .lyapunov;
        }
        cost.push(c / per_second as f64);
        track.push(net.states.iter().map(|x| x.0).collect::<Vec<_>>());
    }
    let gap = |r: &Vec<Vector2<f64>>| (r[0] - r[1]).norm();
    let near = |r: &Vec<Vector2<f64>>| r.iter().map(|r| (r - source()).norm()).fold(0.0, f64::max);
    let met = track.iter().position(|r| gap(r) < 0.1).unwrap();
    let arrived = track.iter().position(|r| near(r) < 0.5).unwrap();
    assert!(met < arrived, "met at {met} s, arrived at {arrived} s");
    assert!(
        track[met..].iter().all(|r| gap(r) < 0.1),
        "they stay together"
    );
    let late = &track[100..];
    assert!(mean(late.iter().map(near)) < 0.5 && late.iter().all(|r| near(r) < 0.8));
    // the 5 s means of the network cost Σ(f* − f(rᵢ)) + (β/2)Σaᵢⱼ‖rᵢ − rⱼ‖² fall until arrival
    let windows: Vec<f64> = cost[..arrived]
        .chunks(5)
        .map(|w| mean(w.iter().copied()))
        .collect();
    for w in windows.windows(2) {
        assert!(w[1] < w[0], "cost rose: {windows:?}");
    }
}

/// GIVEN two unicycles 1 m apart, one without a field sensor WHEN they seek THEN the
/// blind one reaches the source's neighbourhood too, through the shared cost (Fig. 4.9).
#[test]
fn the_blind_agent_reaches_the_source_through_the_shared_cost() {
    let cost = FormationCost::Distance {
        weight: 5.0,
        distance: 1.0,
    };
    let sighted = builder().formation(cost).build().unwrap();
    let blind = builder().formation(cost).blind().build().unwrap();
    let mut net = planar(vec![sighted, blind], &starts2(), Graph::line(2));
    let track = record(&mut net, 200);
    let late = &track[100..];
    let blind_distance = mean(late.iter().map(|r| (r[1] - source()).norm()));
    assert!((starts2()[1].0 - source()).norm() > 2.5);
    assert!(
        blind_distance < 1.5,
        "the blind agent stays {blind_distance} m away on average"
    );
    let gap = mean(late.iter().map(|r| (r[0] - r[1]).norm()));
    assert!((gap - 1.0).abs() < 0.1, "formation distance {gap}");
}

/// GIVEN sensors at the centres and the derivative in place of the high-pass filter
/// WHEN the pair seeks THEN it converges to a neighbourhood of the source (Fig. 4.11).
#[test]
fn sensors_at_the_centre_converge_with_the_derivative_filter() {
    let law = SourceSeeking::builder(1.0, FREQUENCY, 20.0, 1.0)
        .derivative(600.0)
        .formation(FormationCost::Distance {
            weight: 5.0,
            distance: 0.0,
        })
        .build()
        .unwrap();
    let mut net = planar(vec![law, law], &starts2(), Graph::line(2));
    let track = record(&mut net, 200);
    let late = &track[100..];
    for i in 0..2 {
        let d = mean(late.iter().map(|r| (r[i] - source()).norm()));
        assert!(d < 0.6, "agent {i} stays {d} m away on average");
    }
}

/// GIVEN two (Fig. 4.12) and three agents on a line (Fig. 4.13) with the desired
/// distance 1 m WHEN they seek THEN they hold the formation and its centre reaches the
/// source.
#[test]
fn formation_and_seeking_with_two_and_three_agents_on_a_line() {
    let law = builder()
        .formation(FormationCost::Distance {
            weight: 5.0,
            distance: 1.0,
        })
        .build()
        .unwrap();
    let three = [
        starts2()[0],
        starts2()[1],
        (Vector2::new(-1.0, -2.0), Circle(0.7)),
    ];
    for n in [2, 3] {
        let mut net = planar(vec![law; n], &three[..n], Graph::line(n));
        let track = record(&mut net, 250);
        let late = &track[150..];
        for i in 0..n - 1 {
            let gap = mean(late.iter().map(|r| (r[i] - r[i + 1]).norm()));
            assert!((gap - 1.0).abs() < 0.15, "{n} agents: edge {i} at {gap} m");
        }
        let centre = mean(
            late.iter()
                .map(|r| (r.iter().sum::<Vector2<f64>>() / n as f64 - source()).norm()),
        );
        assert!(
            centre < 0.6,
            "{n} agents: centre {centre} m from the source"
        );
    }
}

/// GIVEN three spatial vehicles on a line, two heading dithers (60 and 73 rad/s),
/// desired distance 1 m, in z = 1 − (x−1)² − 1.2(y−1)² − (z−1)² WHEN they seek THEN
/// they hold the formation in 3-D and its centre reaches the source (Fig. 4.14–4.15).
#[test]
fn formation_and_seeking_in_three_dimensions() {
    let field = Quadratic::<f64, 3>::thesis_example();
    let law = SpatialSourceSeeking::builder([1.0, 1.0], [FREQUENCY, 73.0], 20.0, 1.0)
        .sensor_offset(0.1)
        .formation(FormationCost::Distance {
            weight: 5.0,
            distance: 1.0,
        })
        .build()
        .unwrap();
    let starts: Vec<SpatialState<f64>> = (0..3)
        .map(|i| {
            let i = f64::from(i);
            (
                Vector3::new(-1.0 + 0.7 * i, -1.0 - 0.5 * i, 0.3 * i),
                UnitQuaternion::from_euler_angles(0.1 * i, -0.2, 0.5 * i),
            )
        })
        .collect();
    let agents: Vec<_> = (0..3).map(|_| Sensed::new(law, field)).collect();
    let rest = SeekingFilters {
        field: 0.0,
        formation: 0.0,
    };
    let messages: Vec<_> = starts.iter().map(|x| law.broadcast(x, &rest)).collect();
    let mut net = Network::new(
        vec![SpatialVehicle::try_new(SPEED).unwrap(); 3],
        agents,
        starts.clone(),
        vec![rest; 3],
        Graph::line(3),
        STEP,
    )
    .unwrap();
    for i in 0..3 {
        let heard = net.neighbours_of(i, &messages);
        net.estimates[i] =
            law.initial_estimate(&starts[i], net.laws[i].reading(&starts[i]), &heard);
    }
    let per_second = (1.0 / STEP).round() as usize;
    let mut track = Vec::new();
    let mut cost = Vec::new();
    for _ in 0..300 {
        for _ in 0..per_second {
            net.step();
        }
        track.push(net.states.iter().map(|x| x.0).collect::<Vec<_>>());
        let view = |i: usize| SeekingView {
            point: net.states[i].0,
            suboptimality: field.peak() - field.value(&net.states[i].0),
        };
        cost.push(net.figures(&law, view).lyapunov);
    }
    // the 10 s means of the network cost fall until the formation is within 1 m of the source
    let target = Vector3::repeat(1.0);
    let arrived = track
        .iter()
        .position(|r| (r.iter().sum::<Vector3<f64>>() / 3.0 - target).norm() < 1.0)
        .unwrap();
    let windows: Vec<f64> = cost[..arrived]
        .chunks(10)
        .map(|w| mean(w.iter().copied()))
        .collect();
    for w in windows.windows(2) {
        assert!(w[1] < w[0], "cost rose: {windows:?}");
    }
    let late = &track[150..];
    for i in 0..2 {
        let gap = mean(late.iter().map(|r| (r[i] - r[i + 1]).norm()));
        assert!((gap - 1.0).abs() < 0.15, "edge {i} at {gap} m");
    }
    let centre = mean(
        late.iter()
            .map(|r| (r.iter().sum::<Vector3<f64>>() / 3.0 - target).norm()),
    );
    assert!(centre < 0.6, "centre {centre} m from the source");
    let start = (starts.iter().map(|x| x.0).sum::<Vector3<f64>>() / 3.0 - target).norm();
    assert!(start > 2.5);
}

macro_rules! single_vehicle {
    ($name:ident, $t:ty) => {
        /// One unicycle (and one spatial vehicle) in both widths closes on the source of
        /// Section 4.5 from 2.5 m to its neighbourhood within 100 s.
        #[test]
        fn $name() {
            use formation_law::integrator::closed_loop_step;
            let lit = <$t as formation_law::Real>::lit;
            let field = Quadratic::<$t, 2>::thesis_example();
            let law = SourceSeeking::builder(lit(1.0), lit(FREQUENCY), lit(20.0), lit(1.0))
                .sensor_offset(lit(0.1))
                .build()
                .unwrap();
            let mut x: UnicycleState<$t> = (Vector2::new(lit(-1.5), lit(0.0)), Circle(lit(0.0)));
            let mut e = law.initial_estimate(&x, field.value(&law.sensor_point(&x)), &[]);
            let agent = Sensed::new(law, field);
            let plant = Unicycle::try_new(lit(SPEED)).unwrap();
            let h = lit(STEP);
            let mut late = lit(0.0);
            for k in 0..50_000_u32 {
                let s = closed_loop_step(
                    &plant,
                    &agent,
                    lit(f64::from(k) * STEP),
                    h,
                    &x,
                    &e,
                    &[],
                    |x| *x,
                    |_| (),
                    |_, u| *u,
                );
                (x, e) = (s.state, s.estimate);
                if k >= 40_000 {
                    late += (x.0 - Vector2::repeat(lit(1.0))).norm() / lit(10_000.0);
                }
            }
            assert!(late < lit(0.6), "mean distance {late}");
            let field3 = Quadratic::<$t, 3>::thesis_example();
            let law3 = SpatialSourceSeeking::builder(
                [lit(1.0), lit(1.0)],
                [lit(FREQUENCY), lit(73.0)],
                lit(20.0),
                lit(1.0),
            )
            .sensor_offset(lit(0.1))
            .build()
            .unwrap();
            let mut y: SpatialState<$t> = (
                Vector3::new(lit(-1.0), lit(-1.0), lit(0.0)),
                UnitQuaternion::identity(),
            );
            let mut f = law3.initial_estimate(&y, field3.value(&law3.sensor_point(&y)), &[]);
            let agent3 = Sensed::new(law3, field3);
            let plant3 = SpatialVehicle::try_new(lit(SPEED)).unwrap();
            for k in 0..50_000_u32 {
                let s = closed_loop_step(
                    &plant3,
                    &agent3,
                    lit(f64::from(k) * STEP),
                    h,
                    &y,
                    &f,
                    &[],
                    |x| *x,
                    |_| (),
                    |_, u| *u,
                );
                (y, f) = (s.state, s.estimate);
            }
            assert!(
                (y.0 - Vector3::repeat(lit(1.0))).norm() < lit(0.8),
                "{}",
                y.0
            );
        }
    };
}
single_vehicle!(one_vehicle_reaches_the_source_in_both_widths_f64, f64);
single_vehicle!(one_vehicle_reaches_the_source_in_both_widths_f32, f32);
