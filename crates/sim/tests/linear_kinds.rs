//! The two non-attitude kinds through the simulator: linear consensus of single
//! integrators decays at the algebraic connectivity and meets at the average, and a
//! unicycle at a constant turning rate drives the circle of radius `U/ω`.
//!
//! # What the zero-order-hold exchange allows
//! Step `k` holds the neighbours' positions of `t_{k−1}` over the step while the agent's
//! own position moves, so agent `i` integrates `ẋᵢ = −k dᵢ xᵢ + k Σⱼ aᵢⱼ xⱼ(t_{k−1})`
//! exactly (to RK4's `(khdᵢ)⁵/120`) and one step of the network is the linear map
//! `M = E + (I − E) D⁻¹ A` with `E = diag(e^{−k h dᵢ})`. It is similar to a symmetric
//! matrix (scale by `((I − E)D⁻¹)^{1/2}`), so its spectrum is real:
//! - the disagreement `Σᵢ Σⱼ aᵢⱼ‖xᵢ − xⱼ‖²` decays as `ρ₂(M)^{2k}` per step, at the rate
//!   `−ln ρ₂(M)/h` per second, which differs from `kλ₂` by at most the relative
//!   `k h d_max` (the first-order term of `1 − e^{−khd}`); a run is compared with both;
//! - the conserved quantity is the average weighted by `wᵢ = dᵢ/(1 − e^{−khdᵢ})`, which
//!   is the plain average on a regular graph (ring, complete) and otherwise differs from
//!   it by at most `k h (d_max − d_min)/2` times the initial spread.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation
)]

use formation_consensus::spectrum::laplacian_eigenvalues;
use formation_sim::Scenario;
use formation_sim::kinds::Word;
use formation_sim::sample::RunLog;
use formation_sim::session::{Exchange, Session};
use nalgebra::{DMatrix, SymmetricEigen};

const GAIN: f64 = 0.5;
const STEP: f64 = 0.01;

fn integrators(count: u32, graph: &str, duration: f64) -> Scenario {
    let text = format!(
        r#"
name = "linear_consensus"
seed = 11
duration = {duration}
step = {STEP}

[agents]
kind = "single_integrator"
count = {count}
position = {{ kind = "uniform_box", min = [-5.0, -5.0, -5.0], max = [5.0, 5.0, 5.0] }}

[graph]
{graph}

[law]
kind = "linear_consensus"
gain = {GAIN}
"#
    );
    Scenario::from_toml(&text).unwrap()
}

fn run(scenario: &Scenario) -> RunLog {
    let result = Session::new(scenario.clone())
        .unwrap()
        .collect(true)
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    assert!(!result.outcome.interrupted);
    result.log.unwrap()
}

/// The step map `M` of the zero-order-hold exchange (see the module docs), in its
/// symmetric form, and the weights of its conserved average.
fn zoh_map(scenario: &Scenario) -> (DMatrix<f64>, Vec<f64>) {
    let g = scenario.graph().unwrap();
    let n = g.len();
    let d: Vec<f64> = (0..n).map(|i| g.degree(i)).collect();
    let e: Vec<f64> = d.iter().map(|&di| (-GAIN * STEP * di).exp()).collect();
    let s: Vec<f64> = (0..n).map(|i| (1.0 - e[i]) / d[i]).collect();
    let a = DMatrix::from_fn(n, n, |i, j| if i == j { 0.0 } else { g.weight(i, j) });
    let sym = DMatrix::from_fn(n, n, |i, j| {
        let diag = if i == j { e[i] } else { 0.0 };
        diag + s[i].sqrt() * a[(i, j)] * s[j].sqrt()
    });
    (sym, s.iter().map(|si| 1.0 / si).collect())
}

/// The disagreement decay rate `−ln ρ₂(M)/h` the exchange allows.
fn zoh_rate(scenario: &Scenario) -> f64 {
    let (sym, _) = zoh_map(scenario);
    let mut ev: Vec<f64> = SymmetricEigen::new(sym)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    ev.sort_by(|a, b| b.abs().total_cmp(&a.abs()));
    // ev[0] = 1 (consensus); the next modulus decides the rate.
    assert!((ev[0] - 1.0).abs() < 1e-12, "{ev:?}");
    -ev[1].abs().ln() / STEP
}

fn position(log: &RunLog, agent: usize, sample: usize) -> [f64; 3] {
    let s = &log.agents[agent][sample];
    [s.state[0], s.state[1], s.state[2]]
}

/// The disagreement series `(t, Σ aᵢⱼ‖xᵢ − xⱼ‖²)` from the network samples.
fn disagreement(scenario: &Scenario, log: &RunLog) -> Vec<(f64, f64)> {
    let i = scenario.kind().layout().metric("disagreement").unwrap();
    log.network.iter().map(|n| (n.time, n.values[i])).collect()
}

/// The decay rate of `√disagreement` by least squares on `ln` over the samples where
/// the disagreement lies between `1e-8` and `1e-20` of its start (past the faster modes,
/// above rounding).
fn measured_rate(series: &[(f64, f64)]) -> f64 {
    let d0 = series[0].1;
    let pts: Vec<(f64, f64)> = series
        .iter()
        .filter(|(_, d)| *d < 1e-8 * d0 && *d > 1e-20 * d0)
        .map(|&(t, d)| (t, 0.5 * d.ln()))
        .collect();
    assert!(pts.len() > 20, "{} samples in the fit window", pts.len());
    let n = pts.len() as f64;
    let (mt, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| {
        (a + (t - mt) * (y - my), b + (t - mt) * (t - mt))
    });
    -sxy / sxx
}

fn check_rate(graph: &str, count: u32, duration: f64) {
    let scenario = integrators(count, graph, duration);
    let g = scenario.graph().unwrap();
    let lambda = laplacian_eigenvalues(&g).unwrap();
    let (l2, ln) = (lambda[1], lambda[count as usize - 1]);
    assert!(l2 > 1e-9, "{graph}: disconnected ({lambda:?})");
    let log = run(&scenario);
    let measured = measured_rate(&disagreement(&scenario, &log));
    let zoh = zoh_rate(&scenario);
    let dmax = (0..g.len()).map(|i| g.degree(i)).fold(0.0, f64::max);
    // The run decays at the rate its exchange allows (to the fit) …
    assert!(
        (measured - zoh).abs() <= 1e-3 * zoh,
        "{graph}: measured {measured}, zero-order hold {zoh}"
    );
    // … which is kλ₂ to within the relative k h d_max of the hold.
    let tol = GAIN * STEP * dmax;
    assert!(
        (measured - GAIN * l2).abs() <= tol * GAIN * l2,
        "{graph}: measured {measured} against kλ₂ = {} (λ₂ = {l2}, λₙ = {ln}, tol {tol})",
        GAIN * l2
    );
}

#[test]
fn disagreement_decays_at_k_lambda2_on_a_line() {
    check_rate("kind = \"line\"", 6, 200.0);
}

#[test]
fn disagreement_decays_at_k_lambda2_on_a_ring() {
    check_rate("kind = \"ring\"", 8, 90.0);
}

#[test]
fn disagreement_decays_at_k_lambda2_on_a_complete_graph() {
    check_rate("kind = \"complete\"", 7, 15.0);
}

#[test]
fn disagreement_decays_at_k_lambda2_on_a_random_graph() {
    check_rate("kind = \"random\"\np = 0.4\nseed = 5", 10, 50.0);
}

/// The agents meet at the conserved weighted average of the exchange; on a regular
/// graph that is the initial average, otherwise it is within the bound of the module
/// docs of it.
fn check_meeting(graph: &str, count: u32, duration: f64, regular: bool) {
    let scenario = integrators(count, graph, duration);
    let g = scenario.graph().unwrap();
    let log = run(&scenario);
    let n = count as usize;
    let (_, w) = zoh_map(&scenario);
    let wsum: f64 = w.iter().sum();
    let d: Vec<f64> = (0..n).map(|i| g.degree(i)).collect();
    let spread_bound = GAIN
        * STEP
        * (d.iter().fold(0.0, |a: f64, &b| a.max(b)) - d.iter().fold(f64::MAX, |a, &b| a.min(b)))
        / 2.0;
    for axis in 0..3 {
        let x0: Vec<f64> = (0..n).map(|k| position(&log, k, 0)[axis]).collect();
        let mean = x0.iter().sum::<f64>() / n as f64;
        let weighted = x0.iter().zip(&w).map(|(x, w)| x * w).sum::<f64>() / wsum;
        let spread = x0.iter().map(|x| (x - mean).abs()).fold(0.0, f64::max);
        for k in 0..n {
            let end = position(&log, k, log.agents[k].len() - 1)[axis];
            assert!(
                (end - weighted).abs() < 1e-9 * spread.max(1.0),
                "{graph} axis {axis} agent {k}: {end} against the conserved {weighted}"
            );
            if regular {
                assert!(
                    (end - mean).abs() < 1e-9 * spread.max(1.0),
                    "{end} vs {mean}"
                );
            } else {
                assert!(
                    (end - mean).abs() <= spread_bound * spread,
                    "{end} vs {mean} (bound {})",
                    spread_bound * spread
                );
            }
        }
    }
    // The recorded average metric is that same invariant on regular graphs.
    if regular {
        let i = scenario.kind().layout().metric("mean_x").unwrap();
        let first = log.network.first().unwrap().values[i];
        let last = log.network.last().unwrap().values[i];
        assert!(
            (first - last).abs() < 1e-9 * first.abs().max(1.0),
            "{first} {last}"
        );
    }
}

#[test]
fn integrators_meet_at_the_initial_average_on_regular_graphs() {
    check_meeting("kind = \"ring\"", 8, 120.0, true);
    check_meeting("kind = \"complete\"", 7, 20.0, true);
}

#[test]
fn integrators_meet_at_the_hold_weighted_average_near_the_initial_one_otherwise() {
    check_meeting("kind = \"line\"", 6, 200.0, false);
    check_meeting("kind = \"random\"\np = 0.4\nseed = 5", 10, 60.0, false);
}

#[test]
fn a_constant_turning_rate_drives_the_circle_of_radius_speed_over_rate() {
    let (speed, rate) = (1.5, 0.3);
    let text = format!(
        r#"
name = "one_circle"
duration = 40.0
step = 0.01

[agents]
kind = "unicycle"
count = 1
speed = {speed}
position = {{ kind = "given", values = [[0.0, 0.0]] }}
heading = {{ kind = "zero" }}

[graph]
kind = "complete"

[law]
kind = "heading_consensus"
omega0 = {rate}
gain = 1.0
"#
    );
    let scenario = Scenario::from_toml(&text).unwrap();
    let log = run(&scenario);
    let layout = scenario.kind().layout();
    let (wx, wy) = (layout.word("x").unwrap(), layout.word("y").unwrap());
    assert_eq!((wx, wy), (Word::State(0), Word::State(1)));
    let pts: Vec<(f64, f64)> = log.agents[0]
        .iter()
        .map(|s| (wx.of(s).unwrap(), wy.of(s).unwrap()))
        .collect();
    // Starting at the origin heading along x and turning left, the centre is (0, U/ω).
    let r = speed / rate;
    let worst = pts
        .iter()
        .map(|(x, y)| ((x * x + (y - r) * (y - r)).sqrt() - r).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6 * r, "radius off by {worst} (R = {r})");
    // More than one full turn (ωT = 12 rad), so the whole circle is covered.
    let ymax = pts.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    assert!((ymax - 2.0 * r).abs() < 1e-3 * r, "{ymax}");
}
