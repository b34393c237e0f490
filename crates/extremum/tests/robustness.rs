//! Bad gains give typed errors naming the field and its value; non-finite readings,
//! agents at the source and degenerate camouflage geometry give documented values,
//! never NaN; estimate boxes hold.
#![allow(clippy::unwrap_used, clippy::float_cmp, clippy::too_many_lines)] // test helpers; exact values are the claim; one test per law family

use formation_consensus::linear::SingleIntegrator;
use formation_extremum::adaptive::{AdaptiveSeeker, Measurement};
use formation_extremum::camouflage::bound::{
    BoundError, alignment_bound, time_outside, time_to_camouflage,
};
use formation_extremum::camouflage::{
    CamouflageChaser, CamouflageError, CamouflageIndexError, CamouflageSeeker, Robustness,
    SpatialCamouflageSeeker, Target, camouflage_index,
};
use formation_extremum::dither::{Dither, DitherError, Tone};
use formation_extremum::field::{Field, FromFn, Quadratic};
use formation_extremum::gradient::GradientSeeker;
use formation_extremum::newton::NewtonSeeker;
use formation_extremum::saturation::EstimateBox;
use formation_extremum::sensing::Sensed;
use formation_extremum::spatial::SpatialSourceSeeking;
use formation_extremum::unicycle::orbit::{OrbitError, OrbitParameters};
use formation_extremum::unicycle::{FormationCost, SourceSeeking, SourceSeekingError};
use formation_extremum::{Goal, ParameterError, SeekerError};
use formation_law::integrator::closed_loop_step;
use formation_law::{AgentLaw, Circle, Real};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

#[test]
fn bad_gains_are_refused_with_the_field_and_its_value() {
    let d = Dither::<f64, 2>::none();
    let e = GradientSeeker::builder(-1.0, Goal::Maximize, d)
        .build()
        .unwrap_err();
    assert_eq!(
        e,
        SeekerError::Parameter(ParameterError::NotPositive {
            name: "gain",
            value: -1.0
        })
    );
    assert_eq!(e.to_string(), "gain = -1, expected a finite value > 0");
    let e = GradientSeeker::builder(1.0, Goal::Maximize, d)
        .consensus(f64::NAN)
        .build()
        .unwrap_err();
    assert!(e.to_string().starts_with("consensus = NaN"), "{e}");
    let e = AdaptiveSeeker::builder(
        1.0,
        0.0,
        Vector2::repeat(1.0),
        d,
        Measurement::SquaredDistance,
    )
    .build()
    .unwrap_err();
    assert!(e.to_string().starts_with("cutoff = 0"), "{e}");
    let e = AdaptiveSeeker::builder(
        1.0,
        1.0,
        Vector2::new(1.0, -2.0),
        d,
        Measurement::SquaredDistance,
    )
    .build()
    .unwrap_err();
    assert!(e.to_string().starts_with("position_gain = -2"), "{e}");
    let e = AdaptiveSeeker::builder(
        1.0,
        1.0,
        Vector2::repeat(1.0),
        d,
        Measurement::Isotropic { curvature: 0.0 },
    )
    .build()
    .unwrap_err();
    assert!(e.to_string().starts_with("curvature = 0"), "{e}");
    // Newton needs a sine on every coordinate, and no resonance
    let one = Dither::<f64, 2>::single(0, Tone::sine(0.1, 10.0).unwrap()).unwrap();
    let e = NewtonSeeker::builder(1.0, Goal::Minimize, one, 1.0, 1.0)
        .build()
        .unwrap_err();
    assert_eq!(
        e,
        SeekerError::Dither(DitherError::Undithered { coordinate: 1 })
    );
    let harmonic = Dither::try_new([
        Some(Tone::sine(0.1, 10.0).unwrap()),
        Some(Tone::sine(0.1, 30.0).unwrap()),
    ])
    .unwrap();
    let e = NewtonSeeker::builder(1.0, Goal::Minimize, harmonic, 1.0, 1.0)
        .build()
        .unwrap_err();
    assert!(
        matches!(
            e,
            SeekerError::Dither(DitherError::HessianResonance { order: 4, .. })
        ),
        "{e}"
    );
    let e = SourceSeeking::<f64>::builder(1.0, 60.0, 20.0, 1.0)
        .sensor_offset(-0.1)
        .build()
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "sensor_offset = -0.1, expected a finite value ≥ 0"
    );
    let e = SourceSeeking::<f64>::builder(1.0, 60.0, 20.0, 1.0)
        .formation(FormationCost::Distance {
            weight: 1.0,
            distance: f64::INFINITY,
        })
        .build()
        .unwrap_err();
    assert!(e.to_string().starts_with("formation_distance = inf"), "{e}");
    let e = SpatialSourceSeeking::<f64>::builder([1.0, 1.0], [60.0, 60.0], 20.0, 1.0)
        .build()
        .unwrap_err();
    assert!(matches!(e, SourceSeekingError::SameFrequency { .. }), "{e}");
    let e = CamouflageChaser::try_new(1.0, 0.1, 0.2, Robustness::None).unwrap_err();
    assert_eq!(
        e,
        CamouflageError::SpeedRatio {
            chaser: 0.1,
            evader: 0.2
        }
    );
    let e = CamouflageChaser::try_new(
        1.0,
        0.2,
        0.1,
        Robustness::Sign {
            gain: 1.5,
            bound: 1.0,
        },
    )
    .unwrap_err();
    assert_eq!(
        e,
        CamouflageError::RobustGain {
            gain: 1.5,
            minimum: 2.0
        }
    );
    assert_eq!(e.to_string(), "robust gain = 1.5, expected ≥ 1/(1 − ν) = 2");
    let e = CamouflageSeeker::<f64>::builder(0.3, 10.0, 60.0, -1.0, 0.2)
        .build()
        .unwrap_err();
    assert!(e.to_string().starts_with("high_pass = -1"), "{e}");
    assert!(
        SpatialCamouflageSeeker::<f64>::builder([0.1, 0.1], [10.0, 10.0], 1.0, 1.0, 0.2)
            .build()
            .is_err()
    );
}

#[test]
fn correlated_and_resonant_dithers_are_refused() {
    let s = |w| Some(Tone::sine(0.1_f64, w).unwrap());
    assert!(matches!(
        Dither::try_new([s(10.0), s(10.0)]),
        Err(DitherError::Correlated {
            first: 0,
            second: 1,
            ..
        })
    ));
    // a square wave's third harmonic on the other tone
    let sq = Some(Tone::square(0.1_f64, 10.0).unwrap());
    assert!(matches!(
        Dither::try_new([sq, s(30.0)]),
        Err(DitherError::Correlated { .. })
    ));
    // ω₂ = ω₀ + ω₁ with phases that do not cancel
    let c = |w| Some(Tone::cosine(0.1_f64, w).unwrap());
    assert!(matches!(
        Dither::try_new([s(10.0), s(13.0), c(23.0)]),
        Err(DitherError::Resonant { coordinate: 2, .. })
    ));
    // with all-sine phases the resonant product averages to zero: accepted
    assert!(Dither::try_new([s(10.0), s(13.0), s(23.0)]).is_ok());
    assert!(matches!(
        Dither::<f64, 2>::single(2, Tone::sine(0.1, 1.0).unwrap()),
        Err(DitherError::NoSuchCoordinate {
            coordinate: 2,
            dimension: 2
        })
    ));
}

macro_rules! dropouts {
    ($name:ident, $t:ty) => {
        /// A NaN or infinite reading is a dropout for every seeking law: finite command,
        /// finite estimate rates.
        #[test]
        fn $name() {
            let lit = <$t as Real>::lit;
            let d = Dither::try_new([
                Some(Tone::sine(lit(0.1), lit(20.0)).unwrap()),
                Some(Tone::cosine(lit(0.1), lit(20.0)).unwrap()),
            ])
            .unwrap();
            let r = Vector2::new(lit(0.3), lit(-0.2));
            for bad in [<$t>::NAN, <$t>::INFINITY, <$t>::NEG_INFINITY] {
                let g = GradientSeeker::builder(lit(1.0), Goal::Maximize, d)
                    .high_pass(lit(1.0))
                    .low_pass(lit(5.0))
                    .build()
                    .unwrap();
                let out = g.output(lit(0.1), &r, &bad, &g.initial_estimate(&r, bad, &r), &[]);
                assert!(out.command.iter().all(|x| x.is_finite()));
                assert!(formation_law::VectorSpace::all_finite(&out.estimate_rate));
                let n = NewtonSeeker::builder(
                    lit(1.0),
                    Goal::Maximize,
                    Dither::try_new([
                        Some(Tone::sine(lit(0.1), lit(13.0)).unwrap()),
                        Some(Tone::sine(lit(0.1), lit(19.0)).unwrap()),
                    ])
                    .unwrap(),
                    lit(1.0),
                    lit(1.0),
                )
                .build()
                .unwrap();
                let out = n.output(
                    lit(0.1),
                    &r,
                    &bad,
                    &n.initial_estimate(&r, bad, &r, lit(1.0)),
                    &[],
                );
                assert!(out.command.iter().all(|x| x.is_finite()));
                assert!(formation_law::VectorSpace::all_finite(&out.estimate_rate));
                let a = AdaptiveSeeker::builder(
                    lit(1.0),
                    lit(1.0),
                    Vector2::repeat(lit(1.0)),
                    d,
                    Measurement::SquaredDistance,
                )
                .build()
                .unwrap();
                let out = a.output(lit(0.1), &r, &bad, &a.initial_estimate(&r, bad, &r), &[]);
                assert!(out.command.iter().all(|x| x.is_finite()));
                assert!(formation_law::VectorSpace::all_finite(&out.estimate_rate));
                let u = SourceSeeking::builder(lit(1.0), lit(60.0), lit(20.0), lit(1.0))
                    .sensor_offset(lit(0.1))
                    .damping(lit(5.0))
                    .build()
                    .unwrap();
                let own = (r, Circle(lit(0.4)));
                let est = u.initial_estimate(&own, bad, &[]);
                let out = u.output(lit(0.1), &own, &bad, &est, &[]);
                assert!(
                    out.command.is_finite()
                        && formation_law::VectorSpace::all_finite(&out.estimate_rate)
                );
                assert!(
                    formation_extremum::sensing::SensingLaw::broadcast_measured(
                        &u, &own, &bad, &est
                    )
                    .innovation
                        == lit(0.0)
                );
                let s = SpatialSourceSeeking::builder(
                    [lit(1.0), lit(1.0)],
                    [lit(60.0), lit(73.0)],
                    lit(20.0),
                    lit(1.0),
                )
                .build()
                .unwrap();
                let own3 = (
                    Vector3::new(lit(0.3), lit(0.0), lit(1.0)),
                    UnitQuaternion::identity(),
                );
                let out = s.output(
                    lit(0.1),
                    &own3,
                    &bad,
                    &s.initial_estimate(&own3, bad, &[]),
                    &[],
                );
                assert!(out.command.iter().all(|x| x.is_finite()));
            }
            // a field that fails where the agent is, read through the adapter
            let hole = FromFn(|_: &Vector2<$t>| <$t>::NAN);
            let g = GradientSeeker::builder(lit(1.0), Goal::Maximize, d)
                .high_pass(lit(1.0))
                .build()
                .unwrap();
            let agent = Sensed::new(g, hole);
            let step = closed_loop_step(
                &SingleIntegrator::<2>,
                &agent,
                lit(0.0),
                lit(0.01),
                &r,
                &g.initial_estimate(&r, <$t>::NAN, &r),
                &[],
                |r| *r,
                |_| (),
                |_, u| *u,
            );
            assert!(
                step.state.iter().all(|x| x.is_finite())
                    && formation_law::VectorSpace::all_finite(&step.estimate)
            );
        }
    };
}
dropouts!(
    non_finite_readings_are_dropouts_with_finite_commands_f64,
    f64
);
dropouts!(
    non_finite_readings_are_dropouts_with_finite_commands_f32,
    f32
);

#[test]
fn a_blind_agent_reads_nan_and_acts_on_its_formation_cost_only() {
    let law = SourceSeeking::<f64>::builder(1.0, 60.0, 20.0, 1.0)
        .blind()
        .formation(FormationCost::Distance {
            weight: 1.0,
            distance: 0.0,
        })
        .build()
        .unwrap();
    let agent = Sensed::new(law, Quadratic::<f64, 2>::thesis_example());
    let own = (Vector2::zeros(), Circle(0.0));
    assert!(agent.reading(&own).is_nan());
    let out = agent.output(
        0.3,
        &own,
        &(),
        &law.initial_estimate(&own, f64::NAN, &[]),
        &[],
    );
    assert!(out.command.is_finite());
    assert_eq!(out.estimate_rate.field, 0.0);
}

#[test]
fn degenerate_geometry_gives_typed_errors_or_documented_values() {
    // the camouflage index at capture and without relative motion
    let r = Vector2::new(1.0, 2.0_f64);
    assert_eq!(
        camouflage_index(&Vector2::zeros(), &r),
        Err(CamouflageIndexError::Coincident)
    );
    assert_eq!(
        camouflage_index(&r, &Vector2::zeros()),
        Err(CamouflageIndexError::NoRelativeMotion)
    );
    assert_eq!(
        camouflage_index(&r, &Vector2::new(f64::NAN, 0.0)),
        Err(CamouflageIndexError::NotFinite)
    );
    // tiny and huge vectors: no underflow or overflow
    let m = camouflage_index(
        &Vector3::new(1e-300, 0.0, 0.0_f64),
        &Vector3::new(-1e300, 1e300, 0.0),
    )
    .unwrap();
    assert!(
        (m.alignment + core::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15
            && (m.index - 0.5).abs() < 1e-15
    );
    // the analytic law at capture commands no turn; the seeker's dropout keeps only the dither
    let law = CamouflageChaser::try_new(
        2.0,
        0.2,
        0.1,
        Robustness::Smooth {
            bound: 1.0,
            epsilon: 0.01,
        },
    )
    .unwrap();
    let own = (Vector2::new(3.0, 4.0), Circle(0.2));
    let at = Target {
        position: own.0,
        velocity: Vector2::new(0.2 * 0.2_f64.cos(), 0.2 * 0.2_f64.sin()),
    };
    assert_eq!(law.output(0.0, &own, &at, &(), &[]).command, 0.0);
    let seeker = CamouflageSeeker::builder(0.3, 10.0, 60.0, 1.0, 0.2)
        .build()
        .unwrap();
    let f = seeker.initial_estimate(&own, &at);
    assert_eq!(f.cost, 0.0);
    let out = seeker.output(0.0, &own, &at, &f, &[]);
    assert_eq!(out.command, 0.3 * 10.0);
    assert_eq!(out.estimate_rate.cost, 0.0);
    // the orbit analysis at the source, and for an amplitude with no orbit
    let p = OrbitParameters {
        speed: 0.1,
        amplitude: 1.0,
        steering: 10.0,
        damping: 0.0,
        high_pass: 1.0,
        curvature: 1.0,
        offset: 0.1,
    };
    assert_eq!(p.averaged_rates(0.0, 1.0, 0.0), Err(OrbitError::AtSource));
    assert!(matches!(
        OrbitParameters {
            amplitude: 3.0,
            ..p
        }
        .equilibrium(),
        Err(OrbitError::NoOrbit { .. })
    ));
    // the bounds outside their domains
    assert!(matches!(
        alignment_bound(0.99, 1.0, 0.1, 1.0),
        Err(BoundError::OutsideBasin { .. })
    ));
    assert!(matches!(
        alignment_bound(0.0, 1.0, 1.0, 1.0),
        Err(BoundError::NotDecreasing { .. })
    ));
    assert!(matches!(
        time_to_camouflage(0.0, 1.0, 0.5, 0.1),
        Err(BoundError::Unreachable { .. })
    ));
    assert_eq!(
        time_outside(1.0, 2.0, 0.2, 0.1),
        Err(BoundError::InsideRadius)
    );
    // gradient seeking with the agent exactly at the maximum: no motion but the dither
    let d = Dither::try_new([
        Some(Tone::sine(0.1, 20.0).unwrap()),
        Some(Tone::cosine(0.1, 20.0).unwrap()),
    ])
    .unwrap();
    let field = Quadratic::<f64, 2>::thesis_example();
    let g = GradientSeeker::builder(1.0, Goal::Maximize, d)
        .high_pass(1.0)
        .build()
        .unwrap();
    let top = *field.centre();
    let out = g.output(
        0.0,
        &top,
        &field.value(&top),
        &g.initial_estimate(&top, field.value(&top), &top),
        &[],
    );
    assert_eq!(out.estimate_rate.parameter, Vector2::zeros());
}

/// GIVEN a box that excludes the maximum WHEN gradient seeking climbs THEN the estimate
/// never leaves the box and settles on its face nearest the maximum, and it leaves the
/// face at once when the conditional integration lets go (no windup).
#[test]
fn the_estimate_box_holds_and_does_not_wind_up() {
    let d = Dither::try_new([
        Some(Tone::sine(0.1, 20.0).unwrap()),
        Some(Tone::cosine(0.1, 20.0).unwrap()),
    ])
    .unwrap();
    let field = Quadratic::<f64, 2>::thesis_example();
    let bounds = EstimateBox::try_new(Vector2::repeat(-5.0), Vector2::new(0.5, 5.0)).unwrap();
    let law = GradientSeeker::builder(1.0, Goal::Maximize, d)
        .high_pass(1.0)
        .tracking(5.0)
        .estimate_box(bounds)
        .build()
        .unwrap();
    let theta = Vector2::new(-1.0, -1.0);
    let mut r = theta + d.probe(0.0);
    let mut e = law.initial_estimate(&r, field.value(&r), &theta);
    let agent = Sensed::new(law, field);
    let h = 2.0 * core::f64::consts::PI / 20.0 / 64.0;
    let mut max_x = f64::MIN;
    for k in 0..64 * 200 {
        let s = closed_loop_step(
            &SingleIntegrator::<2>,
            &agent,
            f64::from(k) * h,
            h,
            &r,
            &e,
            &[],
            |r| *r,
            |_| (),
            |_, u| *u,
        );
        (r, e) = (s.state, s.estimate);
        max_x = max_x.max(e.parameter.x);
    }
    assert!(max_x <= 0.5, "left the box: {max_x}");
    assert!(
        (e.parameter - Vector2::new(0.5, 1.0)).norm() < 0.02,
        "{}",
        e.parameter
    );
    // at the face the rate pushing out is stopped, one pulling back passes at once
    assert_eq!(
        bounds.clamp_rate(&e.parameter, &Vector2::new(1.0, 0.0)).x,
        0.0
    );
    assert_eq!(
        bounds.clamp_rate(&e.parameter, &Vector2::new(-1.0, 0.0)).x,
        -1.0
    );
}
