//! Running the bundled seeking scenarios and reading their samples.
#![allow(dead_code, clippy::unwrap_used, clippy::panic)] // shared by several test files

use formation_sim::kinds::Layout;
use formation_sim::sample::{AgentSample, RunLog};
use formation_sim::scenario::bundled;
use formation_sim::session::{Exchange, Session};
use formation_sim::{Scenario, Summary};

/// A scenario run to its end in process: the summary, every sample, the kind's layout.
pub fn run_text(text: &str) -> (Summary, RunLog, Layout) {
    let scenario = Scenario::from_toml(text).unwrap();
    let layout = scenario.kind().layout().clone();
    let result = Session::new(scenario)
        .unwrap()
        .collect(true)
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    assert!(!result.outcome.interrupted);
    assert_eq!(result.outcome.counts.missed, 0);
    assert_eq!(result.outcome.counts.rejected, 0);
    (result.summary, result.log.unwrap(), layout)
}

pub fn text(name: &str) -> &'static str {
    bundled(name).unwrap_or_else(|| panic!("no bundled scenario {name}"))
}

pub fn run(name: &str) -> (Summary, RunLog, Layout) {
    run_text(text(name))
}

/// The first `dim` state words of agent `k` at every sampled instant.
pub fn track(log: &RunLog, k: usize, dim: usize) -> Vec<Vec<f64>> {
    log.agents[k]
        .iter()
        .map(|s: &AgentSample| s.state[..dim].to_vec())
        .collect()
}

pub fn times(log: &RunLog) -> Vec<f64> {
    log.agents[0].iter().map(|s| s.time).collect()
}

pub fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

pub fn mean(x: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = x.fold((0.0, 0.0), |(s, n), v| (s + v, n + 1.0));
    s / n
}

/// The values of the network metric `name` at every instant.
pub fn metric(log: &RunLog, layout: &Layout, name: &str) -> Vec<f64> {
    let i = layout
        .metric(name)
        .unwrap_or_else(|| panic!("no metric {name} in {:?}", layout.metric_names()));
    log.network.iter().map(|n| n.values[i]).collect()
}
