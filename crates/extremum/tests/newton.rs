//! Newton seeking: the averaged error decays at the chosen rate whatever the Hessian,
//! the Hessian estimate and its filtered inverse converge, and the estimation
//! Lyapunov function does not increase; gradient seeking, by contrast, is as slow as
//! the Hessian's smallest eigenvalue, and the wrong goal drives it away.
#![allow(
    clippy::unwrap_used,
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss,
    clippy::cast_sign_loss,
    clippy::needless_range_loop
)] // test helpers outside #[test] functions; f64 constants narrowed for the f32 runs

use formation_consensus::linear::SingleIntegrator;
use formation_extremum::dither::{Dither, Tone};
use formation_extremum::field::Quadratic;
use formation_extremum::gradient::GradientSeeker;
use formation_extremum::newton::NewtonSeeker;
use formation_extremum::sensing::Sensed;
use formation_extremum::{Estimated, Goal};
use formation_law::integrator::closed_loop_step;
use formation_law::{Certificate, Real};
use nalgebra::{Matrix2, Vector2};

/// The common period of the dither frequencies 50 and 70 rad/s: 2π/10 s.
const PERIOD: f64 = 2.0 * core::f64::consts::PI / 10.0;
const STEPS_PER_PERIOD: usize = 256;

/// The maximum 1 at (1, 1) with the Hessian `diag(hx, hy)`.
fn peak<T: Real>(hx: f64, hy: f64) -> Quadratic<T, 2> {
    Quadratic::try_new(
        T::one(),
        Vector2::repeat(T::one()),
        Matrix2::new(hx, 0.0, 0.0, hy).map(T::lit),
    )
    .unwrap()
}

fn dither<T: Real>() -> Dither<T, 2> {
    Dither::try_new([
        Some(Tone::sine(T::lit(0.1), T::lit(50.0)).unwrap()),
        Some(Tone::sine(T::lit(0.1), T::lit(70.0)).unwrap()),
    ])
    .unwrap()
}

/// The parameter of either law's estimate.
trait Parameter<T> {
    fn parameter(&self) -> Vector2<T>;
}
impl<T: Real> Parameter<T> for formation_extremum::gradient::GradientEstimate<T, 2> {
    fn parameter(&self) -> Vector2<T> {
        self.parameter
    }
}
impl<T: Real> Parameter<T> for formation_extremum::newton::NewtonEstimate<T, 2> {
    fn parameter(&self) -> Vector2<T> {
        self.parameter
    }
}

/// Runs one holonomic agent from θ̂(0) = `theta0`, its filters at rest on the first
/// reading (`start(θ̂₀, reading)`); returns the norms of the per-period mean errors, V at each
/// period end, and the final estimate.
fn simulate<T, L, S>(
    law: L,
    field: Quadratic<T, 2>,
    theta0: [f64; 2],
    start: S,
    periods: usize,
) -> (Vec<f64>, Vec<f64>, L::Estimate)
where
    S: Fn(&Vector2<T>, T) -> L::Estimate,
    T: Real + formation_law::VectorSpace<T>,
    L: formation_extremum::sensing::SensingLaw<T, 2, State = Vector2<T>, Command = Vector2<T>>
        + Certificate<T, Agent = Estimated<T, 2>>,
    L::Estimate: formation_law::Manifold<T, Tangent = L::Estimate> + Parameter<T>,
    f64: From<T>,
{
    let h = T::lit(PERIOD / STEPS_PER_PERIOD as f64);
    let source = *field.centre();
    let theta0 = Vector2::new(T::lit(theta0[0]), T::lit(theta0[1]));
    let mut r = theta0 + dither::<T>().probe(T::zero());
    let mut e = start(&theta0, formation_extremum::field::Field::value(&field, &r));
    let agent = Sensed::new(law, field);
    let (mut means, mut lyapunov) = (Vec::new(), Vec::new());
    let mut k = 0_u32;
    for _ in 0..periods {
        let mut mean = Vector2::<f64>::zeros();
        for _ in 0..STEPS_PER_PERIOD {
            let t = T::lit(<f64 as From<u32>>::from(k)) * h;
            let s = closed_loop_step(
                &SingleIntegrator::<2>,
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
            mean += (e.parameter() - source).map(f64::from) / STEPS_PER_PERIOD as f64;
            k += 1;
        }
        // the norm of the period-mean error (the estimate ripples at the dither)
        means.push(mean.norm());
        let mut sums = Default::default();
        let view = Estimated {
            estimate: e.parameter(),
            source,
        };
        agent.law.accumulate(&mut sums, &view, core::iter::empty());
        lyapunov.push(f64::from(agent.law.figures(&sums).lyapunov));
    }
    (means, lyapunov, e)
}

fn newton<T: Real>(gain: f64) -> NewtonSeeker<T, 2> {
    NewtonSeeker::builder(
        T::lit(gain),
        Goal::Maximize,
        dither(),
        T::lit(0.5),
        T::lit(2.0),
    )
    .high_pass(T::lit(0.5))
    .build()
    .unwrap()
}

/// The measured decay rate of the period means between periods `a` and `b`.
fn rate(means: &[f64], a: usize, b: usize) -> f64 {
    (means[a] / means[b]).ln() / ((b - a) as f64 * PERIOD)
}

macro_rules! newton_rate {
    ($name:ident, $t:ty) => {
        /// GIVEN Newton seeking with the rate K WHEN it climbs two maxima whose
        /// Hessians differ thirtyfold in conditioning THEN, once the Hessian estimate
        /// has settled, the error decays at K on both, its V never increases, and Ĥ, Γ
        /// converge to H, H⁻¹.
        #[test]
        fn $name() {
            let k = 0.25;
            for (hx, hy) in [(-2.0, -2.4), (-0.2, -6.0)] {
                let law = newton::<$t>(k);
                let start = |theta: &Vector2<$t>, y| law.initial_estimate(theta, y, theta, 0.5);
                let (means, v, e) = simulate(law, peak::<$t>(hx, hy), [0.7, 0.6], start, 60);
                // from t ≈ 6 s (Ĥ and Γ settled) over 19 s, above the f32 rounding floor
                let measured = rate(&means, 10, 40);
                assert!(
                    (measured / k - 1.0).abs() < 0.15,
                    "H = diag({hx}, {hy}): rate {measured}, K = {k}"
                );
                let stop = v.iter().position(|v| *v < 1e-6).unwrap_or(v.len());
                for w in v[..stop].windows(2) {
                    assert!(w[1] <= w[0], "V rose: {} → {}", w[0], w[1]);
                }
                let h = Matrix2::new(hx, 0.0, 0.0, hy);
                let h_hat = e.hessian.map(f64::from);
                assert!((h_hat - h).norm() < 0.05 * h.norm(), "Ĥ = {h_hat}");
                let inv = e.inverse.map(f64::from);
                assert!((inv * h - Matrix2::identity()).norm() < 0.1, "Γ = {inv}");
            }
        }
    };
}
newton_rate!(
    newton_seeking_decays_at_its_gain_whatever_the_hessian_f64,
    f64
);
newton_rate!(
    newton_seeking_decays_at_its_gain_whatever_the_hessian_f32,
    f32
);

/// GIVEN gradient seeking on the ill-conditioned maximum WHEN it runs THEN its slow
/// coordinate converges at K λ_min (here 0.2 K), far slower than Newton's K.
#[test]
fn gradient_seeking_is_as_slow_as_the_smallest_hessian_eigenvalue() {
    let k = 1.0;
    let law = GradientSeeker::builder(k, Goal::Maximize, dither())
        .high_pass(0.5)
        .build()
        .unwrap();
    let start = |theta: &Vector2<f64>, y| law.initial_estimate(theta, y, theta);
    let (means, _, _) = simulate(law, peak(-0.2, -6.0), [0.7, 0.6], start, 80);
    let measured = rate(&means, 20, 60);
    let gain = law.averaged_gain().x;
    assert!(
        (measured / (0.2 * k * gain) - 1.0).abs() < 0.1,
        "rate {measured}"
    );
}

/// GIVEN gradient seeking told to minimize WHEN it starts next to a maximum THEN it
/// runs away from it: V grows every period (the sign test; left alone, the quadratic's
/// growth makes the escape faster than exponential).
#[test]
fn the_wrong_goal_drives_gradient_seeking_away_from_the_maximum() {
    let law = GradientSeeker::builder(1.0, Goal::Minimize, dither())
        .high_pass(0.5)
        .build()
        .unwrap();
    let start = |theta: &Vector2<f64>, y| law.initial_estimate(theta, y, theta);
    let (_, v, _) = simulate(law, peak(-2.0, -2.4), [1.01, 0.995], start, 3);
    for w in v.windows(2) {
        assert!(
            w[1] > 2.0 * w[0] && w[1].is_finite(),
            "V {} → {}",
            w[0],
            w[1]
        );
    }
}
