//! The averaged systems, checked by simulation: the rate and the bias of perturbation
//! seeking, the averaged rate of adaptive localization (4.96)–(4.100), the Bessel
//! averages (4.126) of the unicycle loop and its orbit (4.128).
#![allow(
    clippy::unwrap_used,
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss,
    clippy::cast_sign_loss,
    clippy::needless_range_loop
)] // test helpers outside #[test] functions; f64 constants narrowed for the f32 runs

use formation_consensus::linear::SingleIntegrator;
use formation_extremum::Goal;
use formation_extremum::adaptive::{AdaptiveSeeker, Measurement};
use formation_extremum::dither::{Dither, Tone};
use formation_extremum::field::{Field, FromFn, Quadratic};
use formation_extremum::gradient::GradientSeeker;
use formation_extremum::sensing::Sensed;
use formation_extremum::unicycle::orbit::OrbitParameters;
use formation_extremum::unicycle::{SourceSeeking, Unicycle, UnicycleState};
use formation_law::integrator::closed_loop_step;
use formation_law::{AgentLaw, Circle};
use nalgebra::{Vector1, Vector2};

/// Runs one holonomic gradient seeker on `field` from `θ̂(0) = theta0` for `periods`
/// dither periods of `2π/ω`, 64 steps each; returns `θ̂` averaged over each period.
fn gradient_period_means<T, F>(
    law: GradientSeeker<T, 1>,
    field: F,
    theta0: T,
    periods: usize,
) -> Vec<f64>
where
    T: formation_law::Real + formation_law::VectorSpace<T>,
    F: Field<T, 1>,
    f64: From<T>,
{
    let w = law.dither().tones()[0].map(|t| t.frequency()).unwrap();
    let h = T::two_pi() / w / <T as formation_law::Real>::lit(64.0);
    let theta = Vector1::new(theta0);
    let mut r = theta + law.dither().probe(T::zero());
    let mut e = law.initial_estimate(&r, field.value(&r), &theta);
    let agent = Sensed::new(law, field);
    let mut out = Vec::with_capacity(periods);
    let mut k = 0_u32;
    for _ in 0..periods {
        let mut sum = 0.0;
        for _ in 0..64 {
            let t = <T as formation_law::Real>::lit(<f64 as From<u32>>::from(k)) * h;
            let s = closed_loop_step(
                &SingleIntegrator::<1>,
                &agent,
                t,
                h,
                &r,
                &e,
                &[],
                |r| *r,
                |_| (),
                |_, u| *u,
            );
            (r, e) = (s.state, s.estimate);
            sum += f64::from(e.parameter.x);
            k += 1;
        }
        out.push(sum / 64.0);
    }
    out
}

macro_rules! classic_rate {
    ($name:ident, $t:ty, $tol:expr) => {
        /// GIVEN the classic one-parameter loop (demodulation sin ωt, gain k) on a
        /// quadratic J = ½ J'' θ², WHEN it runs, THEN θ̂ decays at k a J''/2 (times the
        /// high-pass filter's in-phase gain ω²/(ω² + ω_h²)).
        #[test]
        fn $name() {
            let (a, w, k, j2, wh) = (0.2, 50.0, 2.5, 2.0, 1.0);
            let dither = Dither::try_new([Some(Tone::sine(a as $t, w as $t).unwrap())]).unwrap();
            // K = k a / 2 in the normalization M = (2/a) sin ωt.
            let law = GradientSeeker::builder((k * a / 2.0) as $t, Goal::Minimize, dither)
                .high_pass(wh as $t)
                .build()
                .unwrap();
            let phi = w * w / (w * w + wh * wh);
            assert!((f64::from(law.averaged_gain().x) - phi).abs() < 1e-6);
            let field = FromFn(|p: &Vector1<$t>| 0.5 * (j2 as $t) * p.x * p.x);
            let means = gradient_period_means(law, field, 1.0, 60);
            // decay rate between periods 10 and 50 (8 s at T = 0.126 s... 40 periods)
            let period = 2.0 * core::f64::consts::PI / w;
            let measured = (means[10] / means[50]).ln() / (40.0 * period);
            let averaged = k * a * j2 / 2.0 * phi;
            assert!(
                (measured / averaged - 1.0).abs() < $tol,
                "measured rate {measured}, averaged {averaged}"
            );
        }
    };
}
classic_rate!(
    classic_es_converges_at_the_averaged_rate_k_a_h_over_2_f64,
    f64,
    0.02
);
classic_rate!(
    classic_es_converges_at_the_averaged_rate_k_a_h_over_2_f32,
    f32,
    0.03
);

/// GIVEN the classic loop on a cubic J = ½J''θ² + J'''θ³/6 WHEN it has settled THEN
/// its mean estimate sits at −a²J'''/(8J'') (to first order in a²: the exact averaged
/// equilibrium solves J'(θ) = −a²J'''/8, 0.6 % away for a = 0.1).
#[test]
fn classic_es_bias_on_a_cubic_is_minus_a2_j3_over_8_j2() {
    let (a, w, j2, j3) = (0.1, 50.0, 2.0, 6.0);
    let dither = Dither::try_new([Some(Tone::sine(a, w).unwrap())]).unwrap();
    let law = GradientSeeker::builder(1.0, Goal::Minimize, dither)
        .high_pass(1.0)
        .build()
        .unwrap();
    let field = FromFn(|p: &Vector1<f64>| 0.5 * j2 * p.x * p.x + j3 * p.x * p.x * p.x / 6.0);
    let means = gradient_period_means(law, field, 0.3, 400);
    let settled = means[300..].iter().sum::<f64>() / 100.0;
    let bias = -a * a * j3 / (8.0 * j2);
    assert!(
        (settled / bias - 1.0).abs() < 0.02,
        "settled at {settled}, predicted {bias}"
    );
    // the exact averaged equilibrium: J''θ + J'''θ²/2 = −a²J'''/8
    let exact = (-j2 + (j2 * j2 - 2.0 * j3 * a * a * j3 / 8.0).sqrt()) / j3;
    assert!(
        (settled / exact - 1.0).abs() < 0.01,
        "settled at {settled}, exact {exact}"
    );
}

/// GIVEN the single vehicle of (4.88) with the sine/cosine velocity dither WHEN its
/// estimate starts near the source THEN the estimation error decays at the averaged
/// rate γ a²ω²/(2(k² + ω²)(α² + ω²)) derived from (4.96), (4.99).
#[test]
fn adaptive_es_error_decays_at_the_averaged_rate_of_its_filtered_dither() {
    let (a, w, gamma, alpha, k): (f64, f64, f64, f64, f64) = (2.0, 20.0, 200.0, 1.0, 1.0);
    let source = Vector2::new(1.0, -0.5);
    let dither = Dither::try_new([
        Some(Tone::sine(a, w).unwrap()),
        Some(Tone::cosine(a, w).unwrap()),
    ])
    .unwrap();
    let law = AdaptiveSeeker::builder(
        gamma,
        alpha,
        Vector2::repeat(k),
        dither,
        Measurement::SquaredDistance,
    )
    .build()
    .unwrap();
    let rate = law.averaged_rate();
    let derived = gamma * a * a * w * w / (2.0 * (k * k + w * w) * (alpha * alpha + w * w));
    assert!((rate.x - derived).abs() < 1e-12 && (rate.y - derived).abs() < 1e-12);
    let estimate0 = source + Vector2::new(0.05, -0.03);
    let mut r = estimate0;
    let d2 = FromFn(move |r: &Vector2<f64>| (r - source).norm_squared());
    let mut e = law.initial_estimate(&r, d2.value(&r), &estimate0);
    let agent = Sensed::new(law, d2);
    let period = 2.0 * core::f64::consts::PI / w;
    let h = period / 64.0;
    let mut errors = Vec::new();
    for k in 0..64 * 50 {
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
        if (k + 1) % 64 == 0 {
            errors.push((e.source - source).norm());
        }
    }
    // the first 30 periods: the position settles onto the estimate
    // after 10 periods the position has settled onto the estimate; 30 periods later the
    // error is down by e^{−9}, above rounding
    let measured = (errors[10] / errors[40]).ln() / (30.0 * period);
    assert!(
        (measured / derived - 1.0).abs() < 0.05,
        "measured {measured}, derived {derived}"
    );
}

/// The unicycle loop of (4.118) for one vehicle at the distance ρ from the source of
/// `−α‖p‖²`, heading error θ̃ and filter error e, frozen: the law's turning rate and
/// filter rate, with the bearing's motion, averaged over one dither period.
fn law_period_average(
    p: &OrbitParameters<f64>,
    frequency: f64,
    rho: f64,
    heading: f64,
    filter: f64,
) -> (f64, f64, f64) {
    let law = SourceSeeking::builder(p.amplitude, frequency, p.steering, p.high_pass)
        .damping(p.damping)
        .sensor_offset(p.offset)
        .build()
        .unwrap();
    let field = Quadratic::isotropic(0.0, Vector2::zeros(), -2.0 * p.curvature).unwrap();
    // the vehicle on the x axis, the source (origin) at bearing π
    let centre = Vector2::new(rho, 0.0);
    let bearing = core::f64::consts::PI;
    let n = 4096;
    let (mut rho_rate, mut heading_rate, mut filter_rate) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let t = f64::from(k) * 2.0 * core::f64::consts::PI / frequency / f64::from(n);
        let theta = bearing + heading + p.amplitude * (frequency * t).sin();
        let own: UnicycleState<f64> = (centre, Circle(theta));
        let reading = field.value(&law.sensor_point(&own));
        let out = law.output(
            t,
            &own,
            &reading,
            &formation_extremum::unicycle::SeekingFilters {
                field: filter,
                formation: 0.0,
            },
            &[],
        );
        // θ̂̇ = θ̇ − aω cos ωt; θ̃̇ = θ̂̇ − (bearing rate) = θ̂̇ + (U/ρ) sin(θ − θ*)
        let dither_rate = p.amplitude * frequency * (frequency * t).cos();
        heading_rate += out.command - dither_rate + p.speed / rho * (theta - bearing).sin();
        rho_rate += -p.speed * (theta - bearing).cos();
        filter_rate += out.estimate_rate.field;
    }
    let n = f64::from(n);
    (rho_rate / n, heading_rate / n, filter_rate / n)
}

/// GIVEN the unicycle loop frozen at (ρ, θ̃, e) WHEN its rates are averaged over a
/// dither period THEN they equal the Bessel-function averages (4.126)–(4.127) as
/// corrected (to quadrature accuracy).
#[test]
fn steering_averages_reduce_to_the_bessel_j0_j1_terms() {
    let p = OrbitParameters {
        speed: 0.1,
        amplitude: 1.3,
        steering: 20.0,
        damping: 40.0,
        high_pass: 1.0,
        curvature: 1.2,
        offset: 0.1,
    };
    for (rho, heading, filter) in [(0.3, 0.4, -0.2), (1.5, 2.0, -3.0), (0.05, -1.0, 0.1)] {
        let averaged = p.averaged_rates(rho, heading, filter).unwrap();
        let from_law = law_period_average(&p, 60.0, rho, heading, filter);
        for (a, b) in [
            (averaged.0, from_law.0),
            (averaged.1, from_law.1),
            (averaged.2, from_law.2),
        ] {
            assert!(
                (a - b).abs() < 1e-10 * (1.0 + a.abs()),
                "averaged {averaged:?}, law {from_law:?}"
            );
        }
    }
}

/// Runs one unicycle under the source-seeking law around the source at the origin
/// of `−α‖p‖²`; returns the distances of the centre to the source, one per step.
fn single_unicycle_distances(
    p: &OrbitParameters<f64>,
    frequency: f64,
    seconds: f64,
    h: f64,
) -> Vec<f64> {
    let law = SourceSeeking::builder(p.amplitude, frequency, p.steering, p.high_pass)
        .damping(p.damping)
        .sensor_offset(p.offset)
        .build()
        .unwrap();
    let field = Quadratic::isotropic(0.0, Vector2::zeros(), -2.0 * p.curvature).unwrap();
    let plant = Unicycle::try_new(p.speed).unwrap();
    let mut x: UnicycleState<f64> = (Vector2::new(1.0, 0.5), Circle(2.0));
    let mut e = law.initial_estimate(&x, field.value(&law.sensor_point(&x)), &[]);
    let agent = Sensed::new(law, field);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let steps = (seconds / h) as u32;
    let mut out = Vec::with_capacity(steps as usize);
    for k in 0..steps {
        let s = closed_loop_step(
            &plant,
            &agent,
            f64::from(k) * h,
            h,
            &x,
            &e,
            &[],
            |x| *x,
            |_| (),
            |_, u| *u,
        );
        (x, e) = (s.state, s.estimate);
        out.push(x.0.norm());
    }
    out
}

/// GIVEN one unicycle in an isotropic field with the damping d > 0 WHEN it has
/// settled THEN it circles the source at √(U J₀(a)/(2cαq J₁(a))) (4.128) within 2 %,
/// for two steering gains c.
///
/// The damping: with d = 0 the linearized averaged system is a centre; its damping
/// rate grows with d (≈ 2dα²q²ρ²J₁(2a) for the oscillatory pair while it is
/// underdamped). d = 300 (c = 10) and d = 1000 (c = 50) put the slowest eigenvalue's
/// real part at −0.30 s⁻¹ and −0.20 s⁻¹, so the orbit settles well within the 400 s
/// run, while d ξ² stays well below the dither frequency on the orbit
/// (ξ ≈ 2αqρ ≤ 0.06). Far from the orbit a large d reverses the steering (c − dξ < 0
/// for ξ > c/d), so the runs start 1.1 m from the source.
#[test]
fn single_unicycle_orbit_radius_matches_the_averaged_orbit_within_2_percent() {
    for (c, d) in [(10.0, 300.0), (50.0, 1000.0)] {
        let p = OrbitParameters {
            speed: 0.1,
            amplitude: 1.0,
            steering: c,
            damping: d,
            high_pass: 1.0,
            curvature: 1.0,
            offset: 0.1,
        };
        assert!(p.is_stable().unwrap(), "c = {c}, d = {d}");
        let slowest = p
            .jacobian()
            .unwrap()
            .complex_eigenvalues()
            .iter()
            .map(|l| l.re)
            .fold(f64::MIN, f64::max);
        assert!(slowest < -0.05, "c = {c}, d = {d}: slowest {slowest}");
        let radius = p.equilibrium().unwrap().radius;
        let distances = single_unicycle_distances(&p, 60.0, 400.0, 2e-3);
        let tail = &distances[distances.len() - 50_000..];
        let mean = tail.iter().sum::<f64>() / tail.len() as f64;
        assert!(
            (mean / radius - 1.0).abs() < 0.02,
            "c = {c}: orbit {mean}, (4.128) {radius}"
        );
    }
}

/// GIVEN the same vehicle with d = 0 WHEN it runs THEN the averaged system is only a
/// centre (a₂a₁ = a₀) and the distance keeps oscillating far more than with d > 0.
#[test]
fn without_damping_the_orbit_is_a_centre_and_the_radius_keeps_oscillating() {
    let p = |d: f64| OrbitParameters::<f64> {
        speed: 0.1,
        amplitude: 1.0,
        steering: 10.0,
        damping: d,
        high_pass: 1.0,
        curvature: 1.0,
        offset: 0.1,
    };
    let (a2, a1, a0) = p(0.0).characteristic().unwrap();
    assert!((a2 * a1 - a0).abs() < 1e-12 * a0.abs());
    assert!(!p(0.0).is_stable().unwrap());
    let spread = |d: f64| {
        let x = single_unicycle_distances(&p(d), 60.0, 400.0, 2e-3);
        let tail = &x[x.len() - 50_000..];
        tail.iter().copied().fold(f64::MIN, f64::max)
            - tail.iter().copied().fold(f64::MAX, f64::min)
    };
    let (undamped, damped) = (spread(0.0), spread(300.0));
    assert!(
        undamped > 5.0 * damped,
        "spread without damping {undamped}, with {damped}"
    );
}
