//! A slowly drifting source (4.78)–(4.82): the consensus estimator fed by the isotropic
//! regression tracks the source with an error of the order of the drift rate `ε`.
#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)] // step counts

mod common;

use common::Network;
use formation_consensus::estimation::analysis::{RateBound, collective_excitation};
use formation_consensus::estimation::{
    ConsensusEstimator, DriftingSource, FilterPole, Filtered, Isotropic, drift_perturbation_bound,
    drift_residual_bound, drift_tracking_bound,
};
use formation_consensus::graph::Graph;
use nalgebra::{SVector, Vector2};

const AGENTS: usize = 4;
const POLE: f64 = 1.0;
const GAIN: f64 = 2.0;

/// The source: `θ₀ + (ε/ω)(sin ωt, 1 − cos ωt)`, moving at exactly `ε` [m/s].
fn source(drift: f64, t: f64) -> Vector2<f64> {
    let w = 0.05;
    Vector2::new(1.0, -0.5) + Vector2::new((w * t).sin(), 1.0 - (w * t).cos()) * (drift / w)
}

/// Agent `i` circles its own centre.
fn position(i: usize, t: f64) -> Vector2<f64> {
    let c = [
        Vector2::new(0.0, 0.0),
        Vector2::new(2.0, 0.0),
        Vector2::new(2.0, -2.0),
        Vector2::new(0.0, -2.0),
    ][i];
    let w = 0.6 + 0.15 * i as f64;
    c + Vector2::new((w * t).cos(), (w * t).sin())
}

fn velocity(i: usize, t: f64) -> Vector2<f64> {
    let w = 0.6 + 0.15 * i as f64;
    Vector2::new(-(w * t).sin(), (w * t).cos()) * w
}

struct Run {
    /// `sup_{t ≥ 100 s} maxᵢ ‖η̂ᵢ − θ*(t)‖` [m]
    tracking: f64,
    /// `sup_t maxᵢ |zᵢ − φᵢᵀθ*(t)|`
    residual: f64,
    /// `sup_t maxᵢ ‖φᵢ‖` and the regressors seen, for the bounds
    beta: f64,
    record: Vec<Vec<SVector<f64, 2>>>,
}

fn run(drift: f64) -> Run {
    let h = 0.01;
    let law: DriftingSource<f64, 2> = Filtered::new(
        Isotropic::<2>,
        FilterPole::try_new(POLE).unwrap(),
        ConsensusEstimator::try_new(GAIN).unwrap(),
    );
    let value = |i: usize, t: f64| (position(i, t) - source(drift, t)).norm_squared() + 0.3;
    let positions: Vec<_> = (0..AGENTS).map(|i| position(i, 0.0)).collect();
    let estimates: Vec<_> = (0..AGENTS)
        .map(|i| law.start(&positions[i], value(i, 0.0), SVector::zeros()))
        .collect();
    let mut net = Network::new(
        Graph::ring(AGENTS),
        vec![law; AGENTS],
        positions,
        estimates,
        |x| *x,
    );
    let mut out = Run {
        tracking: 0.0,
        residual: 0.0,
        beta: 0.0,
        record: vec![Vec::new(); AGENTS],
    };
    for _ in 0..40_000 {
        let theta = source(drift, net.t);
        for i in 0..AGENTS {
            let p = net.positions[i];
            let r = law.regression(&p, (p - theta).norm_squared() + 0.3, &net.estimates[i]);
            out.residual = out.residual.max(r.error(&theta).abs());
            out.beta = out.beta.max(r.regressor.norm());
            out.record[i].push(r.regressor);
            if net.t >= 100.0 {
                out.tracking = out.tracking.max((net.estimates[i].inner - theta).norm());
            }
        }
        net.step(h, velocity, value, |_, _| false);
    }
    out
}

#[test]
fn drifting_source_is_tracked_within_order_epsilon() {
    let runs: Vec<(f64, Run)> = [0.02, 0.01, 0.005]
        .into_iter()
        .map(|e| (e, run(e)))
        .collect();
    for w in runs.windows(2) {
        let ratio = w[1].1.tracking / w[0].1.tracking;
        assert!(
            (0.4..0.6).contains(&ratio),
            "ε {} → {}: error {} → {}",
            w[0].0,
            w[1].0,
            w[0].1.tracking,
            w[1].1.tracking
        );
    }
    for (drift, r) in &runs {
        // the filtered residual obeys its bound 2(δ + M)ε/a
        let delta = (0..=40_000)
            .map(|k| source(*drift, f64::from(k) * 0.01).norm())
            .fold(0.0, f64::max);
        let m = (0..AGENTS)
            .flat_map(|i| (0..=4000).map(move |k| position(i, f64::from(k) * 0.1).norm()))
            .fold(0.0, f64::max);
        let residual_bound = drift_residual_bound(*drift, delta, m, POLE);
        assert!(
            r.residual <= residual_bound,
            "ε = {drift}: residual {} above {residual_bound}",
            r.residual
        );
        // and the tracking error its (loose) ultimate bound from Theorem 4.1
        let tail: Vec<_> = r.record.iter().map(|s| s[10_000..].to_vec()).collect();
        let excitation = collective_excitation(&tail, 0.01, 20.0).unwrap();
        let law = ConsensusEstimator::<f64, 2>::try_new(GAIN).unwrap();
        let bound =
            RateBound::for_consensus(&Graph::ring(AGENTS), &excitation, r.beta, &law).unwrap();
        let p = drift_perturbation_bound(GAIN, r.beta, residual_bound, *drift);
        let tracking_bound =
            drift_tracking_bound(bound.contraction(), excitation.window, AGENTS, p);
        assert!(
            r.tracking <= tracking_bound,
            "ε = {drift}: error {} above {tracking_bound}",
            r.tracking
        );
    }
}
