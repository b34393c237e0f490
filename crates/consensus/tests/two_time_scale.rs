//! The two-time-scale estimator (4.70)–(4.73): each agent's tracked average stays within
//! `O(ε)` of the network average of the local estimates, and the estimates converge to
//! the true parameters although no agent alone is excited. And its building block, the
//! PI average consensus of Lemma 4.1 (4.69).
#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)] // step counts

mod common;

use common::{Network, still};
use formation_consensus::estimation::analysis::pi_average_equilibrium;
use formation_consensus::estimation::{
    AverageTracking, Observed, PiAverage, PiObserved, PiState, Regression, TwoTimeScale,
};
use formation_consensus::graph::Graph;
use formation_law::Real;
use nalgebra::SVector;

const P: usize = 3;
const N: usize = 4;

/// Agent `i`'s regressor: a rotation in the plane of `aᵢ, bᵢ` (two of three directions).
fn regressor<T: Real>(i: usize, t: T) -> SVector<T, P> {
    let v = |x: f64, y: f64, z: f64| SVector::<T, P>::new(T::lit(x), T::lit(y), T::lit(z));
    let (a, b) = [
        (v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)),
        (v(0.0, 1.0, 0.0), v(0.0, 0.0, 1.0)),
        (v(1.0, 0.0, 0.0), v(0.0, 0.0, 1.0)),
        (v(1.0, 1.0, 0.0), v(0.0, 1.0, 1.0)),
    ][i];
    let w = T::lit(0.7 + 0.2 * i as f64);
    a * (w * t).sin() + b * (w * t).cos()
}

struct Run<T> {
    /// `sup_{t ≥ 1} maxᵢ ‖xᵢ − (1/n)Σⱼθ̂ⱼ‖`
    tracking: T,
    /// `maxᵢ ‖xᵢ(T) − η‖`
    error: T,
    /// whether `V` ever rose (relative rounding allowed)
    rose: bool,
}

fn run<T: Real>(epsilon: T, time: T) -> Run<T> {
    let eta = SVector::<T, P>::new(T::lit(1.0), T::lit(-2.0), T::lit(0.5));
    let law = TwoTimeScale::<T, P>::try_new(T::one(), T::one(), epsilon).unwrap();
    let start = vec![law.start(SVector::zeros()); N];
    let mut net = Network::<T, _, 1>::new(
        Graph::ring(N),
        vec![law; N],
        vec![SVector::zeros(); N],
        start,
        |_| (),
    );
    let h = epsilon / T::lit(40.0);
    let steps = nalgebra::try_convert::<T, f64>(time / h).unwrap_or(0.0) as usize;
    let (mut tracking, mut last, mut rose) = (T::zero(), T::max_value().unwrap_or(T::one()), false);
    for _ in 0..steps {
        let v = net
            .figures(&law, |i| Observed::<T, P, AverageTracking<T, P>> {
                estimate: net.estimates[i],
                truth: eta,
            })
            .lyapunov;
        rose |= v > last * (T::one() + T::lit(64.0) * T::eps());
        last = v;
        if net.t >= T::one() {
            let mean = net
                .estimates
                .iter()
                .fold(SVector::<T, P>::zeros(), |m, s| m + s.estimate)
                / T::lit(N as f64);
            for s in &net.estimates {
                tracking = tracking.max((s.average - mean).norm());
            }
        }
        net.step(
            h,
            still,
            |i, t| Regression::exact(regressor(i, t), &eta),
            |_, _| false,
        );
    }
    let error = net
        .estimates
        .iter()
        .map(|s| (s.average - eta).norm())
        .fold(T::zero(), T::max);
    Run {
        tracking,
        error,
        rose,
    }
}

#[test]
fn tracked_averages_stay_within_order_epsilon_and_the_estimates_converge() {
    let runs: Vec<(f64, Run<f64>)> = [0.04, 0.02, 0.01]
        .into_iter()
        .map(|e| (e, run(e, 80.0)))
        .collect();
    for (e, r) in &runs {
        assert!(r.error < 1e-6, "ε = {e}: final error {}", r.error);
        assert!(!r.rose, "ε = {e}: V rose");
    }
    // halving ε halves the tracking error
    for w in runs.windows(2) {
        let ratio = w[1].1.tracking / w[0].1.tracking;
        assert!(
            (0.4..0.6).contains(&ratio),
            "ε {} → {}: tracking {} → {}",
            w[0].0,
            w[1].0,
            w[0].1.tracking,
            w[1].1.tracking
        );
    }
}

#[test]
fn two_time_scale_lyapunov_function_never_increases_from_the_slow_manifold_f32() {
    let r = run::<f32>(0.02, 30.0);
    assert!(!r.rose);
    assert!(r.error < 0.05, "{}", r.error);
}

macro_rules! pi_average_converges {
    ($name:ident, $t:ty, $tol:expr) => {
        #[test]
        fn $name() {
            // five agents on a ring, constant inputs: every z → ū, and W never rises
            // (beyond the held-message discretization while Ẇ = −z̃ᵀ(I + L)z̃ touches 0)
            let graph = Graph::ring(5);
            let inputs: Vec<SVector<$t, 2>> = (0..5)
                .map(|i| {
                    SVector::<$t, 2>::new(<$t>::from(i as u8), 1.0 - <$t>::from(i as u8) * 0.5)
                })
                .collect();
            let (mean, nu) = pi_average_equilibrium(
                &graph,
                &inputs.iter().map(|u| u.map(f64::from)).collect::<Vec<_>>(),
                &SVector::zeros(),
            )
            .unwrap();
            let law = PiAverage::<$t, 2>::new();
            let mut net = Network::<$t, _, 1>::new(
                graph,
                vec![law; 5],
                vec![SVector::zeros(); 5],
                vec![PiState::default(); 5],
                |_| (),
            );
            // ν* with the current mean of ν: (4.69) keeps it, the held-message exchange
            // only to O(h²) per step
            let observed = |net: &Network<$t, PiAverage<$t, 2>, 1>| {
                let nu_mean = net
                    .estimates
                    .iter()
                    .map(|s| s.integral)
                    .sum::<SVector<$t, 2>>()
                    / 5.0;
                net.figures(&law, |i| PiObserved {
                    state: net.estimates[i],
                    average: mean.map(|x| x as $t),
                    integral_equilibrium: nu[i].map(|x| x as $t) + nu_mean,
                })
                .lyapunov
            };
            let mut last = observed(&net);
            // the rounding floor of the states, relative to the start
            let floor = last * (64.0 * <$t>::eps()).powi(2);
            for _ in 0..6000 {
                net.step(0.01, still, |i, _| inputs[i], |_, _| false);
                let w = observed(&net);
                let slack = (64.0 * <$t>::eps()).max(1e-9);
                assert!(w <= last * (1.0 + slack) + floor, "W rose: {last} → {w}");
                last = w;
            }
            for s in &net.estimates {
                assert!(
                    (s.proportional - mean.map(|x| x as $t)).norm() < $tol,
                    "{}",
                    s.proportional
                );
            }
        }
    };
}
pi_average_converges!(
    pi_average_states_converge_to_the_average_of_the_inputs_f64,
    f64,
    1e-9
);
pi_average_converges!(
    pi_average_states_converge_to_the_average_of_the_inputs_f32,
    f32,
    1e-4
);
