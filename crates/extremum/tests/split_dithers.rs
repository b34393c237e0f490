//! Dithers split across agents: a network identifies the source although no agent is
//! persistently exciting alone (Σᵢ χᵢ > 0 (4.112), Σᵢ Πᵢ > 0 (4.117)), and fails to
//! when the condition fails. Each run also checks its certificate: the estimation
//! Lyapunov function V = ½ Σᵢ ‖θ̂ᵢ − θ*‖² does not increase (exactly for adaptive
//! localization, sampled once per common dither period for gradient seeking).
#![allow(
    clippy::unwrap_used,
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss,
    clippy::cast_sign_loss,
    clippy::needless_range_loop
)] // test helpers outside #[test] functions; f64 constants narrowed for the f32 runs

use formation_consensus::graph::Graph;
use formation_consensus::linear::SingleIntegrator;
use formation_extremum::adaptive::{AdaptiveSeeker, Measurement};
use formation_extremum::dither::{Dither, Tone, network_excitation};
use formation_extremum::field::{Field, FromFn, Quadratic};
use formation_extremum::gradient::GradientSeeker;
use formation_extremum::sensing::Sensed;
use formation_extremum::testing::Network;
use formation_extremum::{Estimated, Goal};
use formation_law::Real;
use nalgebra::Vector2;

/// Which coordinates each of two adaptive agents dithers.
#[derive(Clone, Copy)]
enum Split {
    /// Agent 0 dithers x, agent 1 dithers y.
    Complementary,
    /// Both dither x only: Σχ has a zero in y.
    BothX,
}

/// Two adaptive seekers on one edge, measuring d² to the source; returns each agent's
/// final estimation error per coordinate and the V of every step.
fn adaptive_pair<T>(split: Split, consensus: f64, seconds: f64) -> ([Vector2<f64>; 2], Vec<f64>)
where
    T: Real + formation_law::VectorSpace<T>,
    f64: From<T>,
{
    let lit = |x: f64| T::lit(x);
    let source = Vector2::new(lit(1.0), lit(-0.5));
    let tone = |k: usize| Dither::single(k, Tone::sine(lit(2.0), lit(20.0)).unwrap()).unwrap();
    let dithers = match split {
        Split::Complementary => [tone(0), tone(1)],
        Split::BothX => [tone(0), tone(0)],
    };
    let field = FromFn(move |r: &Vector2<T>| (r - source).norm_squared());
    // With both agents dithering x only, they start level in y on their estimates, so
    // nothing moves them in y; otherwise they start apart.
    let starts = match split {
        Split::Complementary => [
            Vector2::new(lit(0.0), lit(0.0)),
            Vector2::new(lit(0.5), lit(0.5)),
        ],
        Split::BothX => [
            Vector2::new(lit(0.0), lit(0.5)),
            Vector2::new(lit(0.5), lit(0.5)),
        ],
    };
    let laws: Vec<_> = dithers
        .iter()
        .map(|d| {
            let law = AdaptiveSeeker::builder(
                lit(200.0),
                lit(1.0),
                Vector2::repeat(lit(1.0)),
                *d,
                Measurement::SquaredDistance,
            )
            .consensus(lit(consensus))
            .build()
            .unwrap();
            Sensed::new(law, field)
        })
        .collect();
    let estimates = laws
        .iter()
        .zip(&starts)
        .map(|(l, r)| l.law.initial_estimate(r, field.value(r), r))
        .collect();
    let mut net = Network::new(
        vec![SingleIntegrator::<2>; 2],
        laws,
        starts.to_vec(),
        estimates,
        Graph::line(2),
        0.005,
    )
    .unwrap();
    let certificate = net.laws[0].law;
    let mut lyapunov = Vec::new();
    for _ in 0..(seconds / 0.005) as usize {
        let v = net.figures(&certificate, |i| Estimated {
            estimate: net.estimates[i].source,
            source,
        });
        lyapunov.push(f64::from(v.lyapunov));
        net.step();
    }
    let error = |i: usize| (net.estimates[i].source - source).map(f64::from);
    ([error(0), error(1)], lyapunov)
}

/// `v` never rises by more than `slack` relative plus `floor` times its first value
/// (the rounding floor of the type).
fn assert_non_increasing(v: &[f64], slack: f64, floor: f64) {
    let floor = floor * v[0];
    for (k, w) in v.windows(2).enumerate() {
        assert!(
            w[1] <= w[0] * (1.0 + slack) + floor,
            "V rose at sample {k}: {} → {}",
            w[0],
            w[1]
        );
    }
}

macro_rules! adaptive_split {
    ($name:ident, $lyapunov:ident, $t:ty, $tol:expr, $floor:expr) => {
        /// GIVEN two adaptive seekers, one dithering x and the other y, with consensus
        /// WHEN they run THEN both estimates converge to the source (Σχᵢ > 0, (4.112))
        /// although neither agent alone is persistently exciting.
        #[test]
        fn $name() {
            assert!(
                network_excitation(&[
                    Dither::<f64, 2>::single(0, Tone::sine(2.0, 20.0).unwrap()).unwrap(),
                    Dither::<f64, 2>::single(1, Tone::sine(2.0, 20.0).unwrap()).unwrap(),
                ])
                .is_ok()
            );
            let ([e0, e1], _) = adaptive_pair::<$t>(Split::Complementary, 1.0, 60.0);
            assert!(e0.norm() < $tol && e1.norm() < $tol, "errors {e0}, {e1}");
        }

        /// The estimation Lyapunov function V = ½Σ‖r̂ᵢ − r*‖² never increases, exactly
        /// (not only on average), along the closed loop with split dithers.
        #[test]
        fn $lyapunov() {
            let (_, v) = adaptive_pair::<$t>(Split::Complementary, 1.0, 20.0);
            assert_non_increasing(&v, 0.0, $floor);
            assert!(v[v.len() - 1] < 1e-3 * v[0]);
        }
    };
}
adaptive_split!(
    split_adaptive_dithers_identify_the_source_with_consensus_f64,
    adaptive_estimation_lyapunov_function_never_increases_f64,
    f64,
    1e-6,
    1e-15
);
adaptive_split!(
    split_adaptive_dithers_identify_the_source_with_consensus_f32,
    adaptive_estimation_lyapunov_function_never_increases_f32,
    f32,
    2e-3,
    1e-7
);

/// GIVEN the same agents without consensus WHEN they run THEN each keeps an error in
/// the coordinate it does not dither: the blending is what makes the network
/// identifiable.
#[test]
fn without_consensus_each_agent_keeps_the_error_it_cannot_excite() {
    let ([e0, e1], v) = adaptive_pair::<f64>(Split::Complementary, 0.0, 60.0);
    assert!(e0.x.abs() < 1e-6 && e1.y.abs() < 1e-6, "{e0} {e1}");
    assert!(e0.y.abs() > 0.05 && e1.x.abs() > 0.05, "{e0} {e1}");
    assert_non_increasing(&v, 0.0, 1e-15);
}

/// GIVEN two agents that both dither x only (Σχᵢ singular in y), level in y WHEN they
/// run THEN their y estimates do not move from the wrong value, and the network check
/// says why.
#[test]
fn when_no_agent_dithers_a_coordinate_its_estimate_does_not_converge() {
    let x = Dither::<f64, 2>::single(0, Tone::sine(2.0, 20.0).unwrap()).unwrap();
    assert_eq!(
        network_excitation(&[x, x]),
        Err(formation_extremum::dither::DitherError::Undithered { coordinate: 1 })
    );
    let ([e0, e1], _) = adaptive_pair::<f64>(Split::BothX, 1.0, 60.0);
    assert!(e0.x.abs() < 1e-6 && e1.x.abs() < 1e-6);
    assert!(
        (e0.y - 1.0).abs() < 1e-9 && (e1.y - 1.0).abs() < 1e-9,
        "{e0} {e1}"
    );
}

/// Three gradient seekers on a line in the field of Section 4.5; agent 0 probes
/// `tones[0]`, agent 2 `tones[1]` (coordinate, frequency), agent 1 nothing. Returns
/// the final estimates and V sampled once per common period 2π/5 s.
fn gradient_line<T>(tones: [(usize, f64); 2], seconds: f64) -> (Vec<Vector2<f64>>, Vec<f64>)
where
    T: Real + formation_law::VectorSpace<T>,
    f64: From<T>,
{
    let lit = |x: f64| T::lit(x);
    let field = Quadratic::<T, 2>::thesis_example();
    let dither =
        |(k, w): (usize, f64)| Dither::single(k, Tone::sine(lit(0.1), lit(w)).unwrap()).unwrap();
    let dithers = [dither(tones[0]), Dither::none(), dither(tones[1])];
    let starts = [
        Vector2::new(0.0, 0.0),
        Vector2::new(0.5, 0.0),
        Vector2::new(0.0, 0.5),
    ]
    .map(|v: Vector2<f64>| v.map(lit));
    let laws: Vec<_> = dithers
        .iter()
        .map(|d| {
            let law = GradientSeeker::builder(lit(1.0), Goal::Maximize, *d)
                .high_pass(lit(1.0))
                .consensus(lit(1.0))
                .tracking(lit(5.0))
                .build()
                .unwrap();
            Sensed::new(law, field)
        })
        .collect();
    let states: Vec<_> = starts
        .iter()
        .zip(&dithers)
        .map(|(s, d)| s + d.probe(T::zero()))
        .collect();
    let estimates = laws
        .iter()
        .zip(&states)
        .zip(&starts)
        .map(|((l, r), s)| l.law.initial_estimate(r, field.value(r), s))
        .collect();
    let h = 2.0 * core::f64::consts::PI / 5.0 / 256.0;
    let mut net = Network::new(
        vec![SingleIntegrator::<2>; 3],
        laws,
        states,
        estimates,
        Graph::line(3),
        h,
    )
    .unwrap();
    let certificate = net.laws[0].law;
    let mut lyapunov = Vec::new();
    let steps = (seconds / h) as usize;
    let mut means = vec![Vector2::zeros(); 3];
    for k in 0..steps {
        if k % 256 == 0 {
            let v = net.figures(&certificate, |i| Estimated {
                estimate: net.estimates[i].parameter,
                source: *field.centre(),
            });
            lyapunov.push(f64::from(v.lyapunov));
        }
        net.step();
        if k + 256 >= steps {
            for (m, e) in means.iter_mut().zip(&net.estimates) {
                *m += e.parameter.map(f64::from) / 256.0;
            }
        }
    }
    // the estimates averaged over the last common period (they ripple at the dither)
    (means, lyapunov)
}

macro_rules! gradient_split {
    ($name:ident, $t:ty, $tol:expr) => {
        /// GIVEN three gradient seekers on a line, only the end agents dithering, one
        /// coordinate each (Σ Πᵢ > 0, (4.117)) WHEN they run THEN every estimate reaches
        /// the maximum (1, 1), and V sampled once per common dither period does not
        /// increase.
        #[test]
        fn $name() {
            let (estimates, v) = gradient_line::<$t>([(0, 20.0), (1, 25.0)], 60.0);
            for e in &estimates {
                assert!((e - Vector2::new(1.0, 1.0)).norm() < $tol, "estimate {e}");
            }
            // until the estimates sit within the dither's ripple (V ≈ 4e-6 there)
            let settled = v.iter().position(|v| *v < 1e-4).unwrap_or(v.len());
            assert!(settled > 5);
            assert_non_increasing(&v[..settled], 0.0, 0.0);
        }
    };
}
gradient_split!(
    split_gradient_dithers_reach_the_maximum_on_a_line_f64,
    f64,
    1e-3
);
gradient_split!(
    split_gradient_dithers_reach_the_maximum_on_a_line_f32,
    f32,
    2e-3
);

/// GIVEN the same line with both dithering agents on x (Σ Πᵢ singular in y) WHEN it
/// runs THEN the y estimates stay at their initial consensus, far from the maximum.
#[test]
fn when_no_agent_probes_a_coordinate_the_gradient_network_cannot_climb_it() {
    let (estimates, _) = gradient_line::<f64>([(0, 20.0), (0, 25.0)], 60.0);
    for e in &estimates {
        assert!((e.x - 1.0).abs() < 1e-3, "x {e}");
        assert!(
            (e.y - 0.5 / 3.0).abs() < 1e-3,
            "y stays at the initial average: {e}"
        );
    }
}
