//! Motion camouflage, closed loop: the analytic laws (4.139), (4.142) and their
//! certificate (4.141), the bounds (4.146)–(4.151), and camouflage by extremum seeking
//! in the plane (Fig. 4.18–4.21) and in space (Fig. 4.22–4.25). The evader turns at
//! u_e = sin(0.001 t) rad/s, unknown to the chaser; speeds 0.2 m/s (chaser) and
//! 0.1 m/s (evader), as the 3-D runs of the thesis (the planar runs do not state
//! theirs). The seeking constants are this suite's.
#![allow(
    clippy::unwrap_used,
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss,
    clippy::cast_sign_loss,
    clippy::needless_range_loop
)] // test helpers outside #[test] functions

use formation_extremum::camouflage::bound::{alignment_bound, camouflage_gain};
use formation_extremum::camouflage::{
    CamouflageChaser, CamouflageCost, CamouflageSeeker, Pursuit as PursuitView, Robustness,
    SpatialCamouflageSeeker, SpatialPursuit, Target, camouflage_index,
};
use formation_extremum::spatial::{SpatialState, SpatialVehicle, heading};
use formation_extremum::testing::Pursuit;
use formation_extremum::unicycle::{Unicycle, UnicycleState};
use formation_law::{AgentLaw, Certificate, Circle};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

const CHASER: f64 = 0.2;
const EVADER: f64 = 0.1;
const CAPTURE: f64 = 0.05;

fn plan(t: f64) -> f64 {
    (0.001 * t).sin()
}

fn planar_target(_t: f64, x: &UnicycleState<f64>) -> Target<f64, 2> {
    Target {
        position: x.0,
        velocity: Vector2::new(x.1.0.cos(), x.1.0.sin()) * EVADER,
    }
}

/// One planar pursuit run until capture or `seconds`: the distance and (1 + P, I) of
/// the certificate every 0.1 s, and the capture time.
fn planar_run<L>(
    law: L,
    estimate: L::Estimate,
    chaser: UnicycleState<f64>,
    evader: UnicycleState<f64>,
    step: f64,
    seconds: f64,
) -> (Vec<f64>, Vec<(f64, f64)>, Option<f64>)
where
    L: AgentLaw<
            f64,
            State = UnicycleState<f64>,
            Input = Target<f64, 2>,
            Command = f64,
            Message = (),
        > + Certificate<f64, Agent = PursuitView<f64>, Sums = (f64, f64)>,
    L::Estimate: formation_law::Manifold<f64, Tangent = L::Estimate>,
{
    let mut run = Pursuit::new(
        Unicycle::try_new(CHASER).unwrap(),
        law,
        chaser,
        estimate,
        Unicycle::try_new(EVADER).unwrap(),
        evader,
        plan,
        planar_target,
        step,
    )
    .unwrap();
    let every = (0.1 / step).round() as usize;
    let (mut distance, mut figures) = (Vec::new(), Vec::new());
    for k in 0..(seconds / step) as usize {
        if k % every == 0 {
            let d = (run.chaser.0 - run.evader.0).norm();
            distance.push(d);
            let mut sums = (0.0, 0.0);
            let view = PursuitView {
                chaser: run.chaser,
                target: run.observation(),
            };
            run.law.accumulate(&mut sums, &view, core::iter::empty());
            let f = run.law.figures(&sums);
            figures.push((f.lyapunov, f.disagreement));
            if d < CAPTURE {
                return (distance, figures, Some(k as f64 * step));
            }
        }
        run.step();
    }
    (distance, figures, None)
}

fn start() -> (UnicycleState<f64>, UnicycleState<f64>) {
    (
        (Vector2::zeros(), Circle(0.5)),
        (
            Vector2::new(24.0, 18.0),
            Circle(core::f64::consts::FRAC_PI_2),
        ),
    )
}

/// GIVEN the chaser under (4.139), k₁ from (4.146) (r̄ = 1 m, c̄ = 1/m) and k₂ = 1/(1 − ν),
/// WHEN it pursues the turning evader THEN 1 + P never increases while ‖r̂‖ > ρ*
/// (4.141), the distance falls monotonically and the evader is captured.
#[test]
fn sign_law_keeps_the_alignment_non_increasing_and_captures() {
    let nu = EVADER / CHASER;
    let k1 = camouflage_gain(nu, 1.0, 1.0).unwrap();
    let law = CamouflageChaser::try_new(
        k1,
        CHASER,
        EVADER,
        Robustness::Sign {
            gain: 1.0 / (1.0 - nu),
            bound: 1.0,
        },
    )
    .unwrap();
    let (chaser, evader) = start();
    let (distance, figures, captured) = planar_run(law, (), chaser, evader, 0.005, 2000.0);
    let captured = captured.expect("captured");
    let rho = law.decrease_radius();
    // 1 + P falls to the sliding surface s = 0, then stays on it (the sign term's
    // switching, integrated, chatters there at 1e-7)
    let sliding = figures.iter().position(|f| f.0 < 1e-4).unwrap();
    for (k, w) in figures[..=sliding].windows(2).enumerate() {
        assert!(
            w[1].0 <= w[0].0,
            "1 + P rose at {k}: {} → {}",
            w[0].0,
            w[1].0
        );
    }
    for (f, d) in figures[sliding..].iter().zip(&distance[sliding..]) {
        assert!(
            *d <= rho || f.0 < 1e-4,
            "left the surface at {d} m: 1 + P = {}",
            f.0
        );
    }
    let approach = figures.iter().position(|f| f.0 < 1e-3).unwrap();
    for (k, w) in distance[approach..].windows(2).enumerate() {
        assert!(w[1] < w[0], "distance rose at {}", k + approach);
    }
    assert!(captured < 400.0, "captured at {captured} s");
}

/// GIVEN the smooth law (4.142)–(4.143) with ε = 0.01/s WHEN it pursues THEN P stays
/// below the comparison bound (4.149) with C = v_c c̄ while ‖r̂‖ > r̄, and it captures.
#[test]
fn smooth_law_stays_below_the_comparison_bound_and_captures() {
    let nu = EVADER / CHASER;
    let (radius, margin, epsilon) = (1.0, 1.0, 0.01);
    let law = CamouflageChaser::try_new(
        camouflage_gain(nu, radius, margin).unwrap(),
        CHASER,
        EVADER,
        Robustness::Smooth {
            bound: 1.0,
            epsilon,
        },
    )
    .unwrap();
    let (chaser, evader) = start();
    let (distance, figures, captured) = planar_run(law, (), chaser, evader, 0.005, 2000.0);
    assert!(captured.is_some());
    let p0 = figures[0].0 - 1.0;
    for (k, (f, d)) in figures.iter().zip(&distance).enumerate() {
        if *d <= radius {
            break;
        }
        let bound = alignment_bound(p0, CHASER * margin, epsilon, k as f64 * 0.1).unwrap();
        assert!(
            f.0 - 1.0 <= bound + 1e-9,
            "P = {} above the bound {bound} at {k}",
            f.0 - 1.0
        );
    }
}

/// GIVEN the chaser seeking on the index I of (4.131) with its heading dither WHEN it
/// pursues the evader, not knowing its plan, THEN the distance decreases monotonically
/// and the evader is captured (Fig. 4.19–4.21; ≈ 900 s in the thesis from its start).
#[test]
fn seeking_on_the_index_captures_with_the_distance_falling_monotonically() {
    let law = CamouflageSeeker::builder(0.3, 10.0, 60.0, 1.0, CHASER)
        .build()
        .unwrap();
    let chaser: UnicycleState<f64> = (Vector2::zeros(), Circle(0.5));
    let evader: UnicycleState<f64> = (
        Vector2::new(120.0, 90.0),
        Circle(core::f64::consts::FRAC_PI_2),
    );
    let estimate = law.initial_estimate(&chaser, &planar_target(0.0, &evader));
    let (distance, figures, captured) = planar_run(law, estimate, chaser, evader, 0.01, 2000.0);
    let captured = captured.expect("captured within 2000 s");
    for (k, w) in distance.windows(2).enumerate() {
        assert!(w[1] < w[0], "distance rose at {k}: {} → {}", w[0], w[1]);
    }
    // the index, averaged over the pursuit after the first 100 s, is small (the dither
    // keeps it from 0)
    let n = figures.len();
    let late = &figures[1000..n - 100];
    let mean = late.iter().map(|f| f.1).sum::<f64>() / late.len() as f64;
    assert!(mean < 0.05, "mean index {mean}");
    assert!(
        (500.0..1500.0).contains(&captured),
        "captured at {captured} s"
    );
}

fn spatial_target(_t: f64, x: &SpatialState<f64>) -> Target<f64, 3> {
    Target {
        position: x.0,
        velocity: heading(&x.1) * EVADER,
    }
}

/// GIVEN the spatial chaser seeking with two dither frequencies (20 and 26 rad/s) on
/// 1 + P WHEN it pursues an evader turning at (sin(0.001 t), 0.02) rad/s THEN the index
/// I goes to 0 (to the dither's floor) within 20 s and stays there but for a short
/// excursion at each turn of the evader (whose turning grows), and the evader is
/// captured (Fig. 4.22–4.25).
#[test]
fn spatial_seeking_with_two_frequencies_drives_the_index_to_zero() {
    let law = SpatialCamouflageSeeker::builder([0.1, 0.1], [20.0, 26.0], 800.0, 5.0, CHASER)
        .build()
        .unwrap();
    let chaser: SpatialState<f64> = (Vector3::zeros(), UnitQuaternion::identity());
    let evader: SpatialState<f64> = (
        Vector3::new(30.0, 20.0, 10.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, core::f64::consts::FRAC_PI_2),
    );
    let estimate = law.initial_estimate(&chaser, &spatial_target(0.0, &evader));
    let step = 0.0025;
    let mut run = Pursuit::new(
        SpatialVehicle::try_new(CHASER).unwrap(),
        law,
        chaser,
        estimate,
        SpatialVehicle::try_new(EVADER).unwrap(),
        evader,
        |t: f64| Vector2::new(plan(t), 0.02),
        spatial_target,
        step,
    )
    .unwrap();
    let mut index = Vec::new();
    let mut captured = None;
    for k in 0..400_000_u32 {
        if k % 400 == 0 {
            let d = (run.chaser.0 - run.evader.0).norm();
            let mut sums = (0.0, 0.0);
            let view = SpatialPursuit {
                chaser: run.chaser,
                target: run.observation(),
            };
            law.accumulate(&mut sums, &view, core::iter::empty());
            index.push(law.figures(&sums).disagreement);
            if d < CAPTURE {
                captured = Some(f64::from(k) * step);
                break;
            }
        }
        run.step();
    }
    let captured = captured.expect("captured");
    assert!(index[0] > 0.7, "I(0) = {}", index[0]);
    // 10 s means of I, after the first 10 s
    let means: Vec<f64> = index[10..]
        .chunks(10)
        .map(|w| w.iter().sum::<f64>() / w.len() as f64)
        .collect();
    let mut sorted = means.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let mean = means.iter().sum::<f64>() / means.len() as f64;
    assert!(means[0] < 0.05 && median < 0.02 && mean < 0.06, "{means:?}");
    assert!(captured < 400.0, "captured at {captured} s");
}

/// The planar seeker on 1 + P captures too, and the index at the start is what
/// (4.131) gives.
#[test]
fn the_approach_cost_also_captures_in_the_plane() {
    let law = CamouflageSeeker::builder(0.3, 10.0, 60.0, 1.0, CHASER)
        .cost(CamouflageCost::Approach)
        .build()
        .unwrap();
    let (chaser, evader) = start();
    let target = planar_target(0.0, &evader);
    let m = camouflage_index(
        &(chaser.0 - target.position),
        &(law.velocity(&chaser) - target.velocity),
    )
    .unwrap();
    let estimate = law.initial_estimate(&chaser, &target);
    assert!((estimate.cost - (1.0 + m.alignment)).abs() < 1e-15);
    let (_, _, captured) = planar_run(law, estimate, chaser, evader, 0.01, 2000.0);
    assert!(captured.is_some());
}

macro_rules! both_widths {
    ($name:ident, $t:ty) => {
        /// The analytic laws (4.139) and (4.142) and the planar seeker in both widths:
        /// each closes the distance from 10 m to capture, and (4.142) keeps P
        /// non-increasing until close.
        #[test]
        fn $name() {
            let lit = <$t as formation_law::Real>::lit;
            let evader_speed = lit(EVADER);
            let target = move |_t: $t, x: &UnicycleState<$t>| Target {
                position: x.0,
                velocity: Vector2::new(x.1.0.cos(), x.1.0.sin()) * evader_speed,
            };
            let chaser: UnicycleState<$t> = (Vector2::zeros(), Circle(lit(0.5)));
            let evader: UnicycleState<$t> = (Vector2::new(lit(8.0), lit(6.0)), Circle(lit(1.5)));
            let k1 = camouflage_gain(lit(0.5), lit(1.0), lit(1.0)).unwrap();
            let robust = [
                Robustness::Sign {
                    gain: lit(2.0),
                    bound: lit(1.0),
                },
                Robustness::Smooth {
                    bound: lit(1.0),
                    epsilon: lit(0.01),
                },
            ];
            for r in robust {
                let law = CamouflageChaser::try_new(k1, lit(CHASER), evader_speed, r).unwrap();
                let mut run = Pursuit::new(
                    Unicycle::try_new(lit(CHASER)).unwrap(),
                    law,
                    chaser,
                    (),
                    Unicycle::try_new(evader_speed).unwrap(),
                    evader,
                    |t: $t| (t * lit(0.001)).sin(),
                    target,
                    0.01,
                )
                .unwrap();
                let mut last = lit(2.0);
                let mut captured = false;
                for _ in 0..20_000 {
                    let d = (run.chaser.0 - run.evader.0).norm();
                    if d < lit(CAPTURE) {
                        captured = true;
                        break;
                    }
                    let mut sums = (lit(0.0), lit(0.0));
                    run.law.accumulate(
                        &mut sums,
                        &PursuitView {
                            chaser: run.chaser,
                            target: run.observation(),
                        },
                        core::iter::empty(),
                    );
                    let p = run.law.figures(&sums).lyapunov;
                    if d > lit(1.0) && p > lit(1e-3) {
                        assert!(p <= last * lit(1.0 + 1e-5), "1 + P rose: {last} → {p}");
                    }
                    last = p;
                    run.step();
                }
                assert!(captured, "{r:?}");
            }
            let law =
                CamouflageSeeker::builder(lit(0.3), lit(10.0), lit(60.0), lit(1.0), lit(CHASER))
                    .build()
                    .unwrap();
            let estimate = law.initial_estimate(&chaser, &target(lit(0.0), &evader));
            let mut run = Pursuit::new(
                Unicycle::try_new(lit(CHASER)).unwrap(),
                law,
                chaser,
                estimate,
                Unicycle::try_new(evader_speed).unwrap(),
                evader,
                |t: $t| (t * lit(0.001)).sin(),
                target,
                0.01,
            )
            .unwrap();
            let captured = (0..30_000).any(|_| {
                run.step();
                (run.chaser.0 - run.evader.0).norm() < lit(CAPTURE)
            });
            assert!(
                captured,
                "the seeker's chaser ends {} m away",
                (run.chaser.0 - run.evader.0).norm()
            );
        }
    };
}
both_widths!(camouflage_laws_capture_in_both_widths_f64, f64);
both_widths!(camouflage_laws_capture_in_both_widths_f32, f32);
