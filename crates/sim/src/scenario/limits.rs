//! The size limits of a run (`[limits]`): steps, agents, edges, samples and the size of
//! a recording, each with a documented default a scenario may raise.
//!
//! They are checked when the scenario is read, from the numbers alone, before anything
//! proportional to them is built: the number of steps from `duration / step` and the
//! number of agents from `agents.count` before the agent kind's sections are read, the
//! number of edges of every graph from its kind and size before a graph is built, the
//! samples and the recording from the agents, steps and sampling interval. A scenario
//! over a limit is refused naming the key that sets the size and the limit to raise:
//!
//! ```toml
//! [limits]
//! steps = 1_000_000_000   # default 10⁸
//! agents = 100_000        # default 10⁴, at most 10⁶
//! edges = 10_000_000      # default 10⁶, per graph
//! samples = 1_000_000_000 # default 10⁸
//! record_bytes = 68_719_476_736 # default 16 GiB
//! ```

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::common::GraphSpec;
use super::{MAX_AGENTS, Problems};
use crate::error::ScenarioError;

/// Default of [`Limits::steps`].
pub const DEFAULT_STEPS: u64 = 100_000_000;
/// Default of [`Limits::agents`].
pub const DEFAULT_AGENTS: u32 = 10_000;
/// Default of [`Limits::edges`].
pub const DEFAULT_EDGES: u64 = 1_000_000;
/// Default of [`Limits::samples`].
pub const DEFAULT_SAMPLES: u64 = 100_000_000;
/// Default of [`Limits::record_bytes`] (16 GiB).
pub const DEFAULT_RECORD_BYTES: u64 = 16 << 30;

/// Bytes a recording spends per sample besides its words (message and chunk headers,
/// index), in the estimate of [`Limits::record_bytes`].
pub const SAMPLE_OVERHEAD: u64 = 64;

/// The size limits of a run (`[limits]`); every key is optional, with the default
/// documented on it.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    /// Largest number of steps `round(duration / step)` (default 10⁸).
    #[schemars(range(min = 1))]
    pub steps: u64,
    /// Largest number of agents (default 10⁴; at most 10⁶).
    #[schemars(range(min = 1, max = 1_000_000))]
    pub agents: u32,
    /// Largest number of undirected edges of `[graph]` and of each `[[topology]]`
    /// graph (default 10⁶); a random graph counts its expected edges `p·n(n−1)/2`.
    #[schemars(range(min = 1))]
    pub edges: u64,
    /// Largest number of agent samples of a run, `agents × (steps / record.every + 2)`
    /// (default 10⁸).
    #[schemars(range(min = 1))]
    pub samples: u64,
    /// Largest estimated size of a recording of the run in bytes: every sample's
    /// words at 8 bytes plus 64 bytes of framing, whether or not the run is recorded
    /// (default 16 GiB).
    #[schemars(range(min = 1))]
    pub record_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            steps: DEFAULT_STEPS,
            agents: DEFAULT_AGENTS,
            edges: DEFAULT_EDGES,
            samples: DEFAULT_SAMPLES,
            record_bytes: DEFAULT_RECORD_BYTES,
        }
    }
}

impl Limits {
    /// Checks the limits themselves: each at least 1, `agents` at most
    /// [`MAX_AGENTS`].
    pub(crate) fn validate(&self, v: &mut Problems) {
        for (key, value) in [
            ("limits.steps", self.steps),
            ("limits.edges", self.edges),
            ("limits.samples", self.samples),
            ("limits.record_bytes", self.record_bytes),
        ] {
            if value == 0 {
                v.push(key, 0, "a limit of at least 1");
            }
        }
        if !(1..=MAX_AGENTS).contains(&self.agents) {
            v.push(
                "limits.agents",
                self.agents,
                format!("a limit between 1 and {MAX_AGENTS} agents"),
            );
        }
    }

    /// Checks the number of steps `duration / step` (computed in floating point, so
    /// that `1e300 / 1e-300` is refused rather than saturated).
    pub(crate) fn check_steps(&self, v: &mut Problems, duration: f64, step: f64) {
        if !(duration.is_finite() && step.is_finite() && duration > 0.0 && step > 0.0) {
            return; // refused by the checks of `duration` and `step` themselves
        }
        let steps = (duration / step).round();
        #[allow(clippy::cast_precision_loss)]
        let limit = self.steps as f64;
        if steps.is_nan() || steps > limit {
            v.push(
                "duration",
                duration,
                format!(
                    "a duration of at most limits.steps = {} steps of step = {step} s \
                     (duration / step = {steps:e}; raise limits.steps or the step)",
                    self.steps
                ),
            );
        }
    }

    /// The checks that come before the agent kind's sections are read: the limits
    /// themselves, the number of steps, and `agents.count` as written.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming every key over its limit.
    pub(crate) fn check_before_kind(
        &self,
        table: &toml::Table,
        duration: f64,
        step: f64,
    ) -> Result<(), ScenarioError> {
        let mut v = Problems::default();
        self.validate(&mut v);
        self.check_steps(&mut v, duration, step);
        if let Some(n) = table
            .get("agents")
            .and_then(toml::Value::as_table)
            .and_then(|a| a.get("count"))
            .and_then(toml::Value::as_integer)
            .and_then(|n| u64::try_from(n).ok())
        {
            self.check_agents(&mut v, "agents.count", n);
        }
        v.finish()
    }

    /// Checks a number of agents, `path` naming the key that sets it.
    pub(crate) fn check_agents(&self, v: &mut Problems, path: &str, n: u64) {
        if n > u64::from(self.agents.min(MAX_AGENTS)) {
            v.push(
                path,
                n,
                format!(
                    "at most limits.agents = {} agents (raise limits.agents, up to {MAX_AGENTS})",
                    self.agents.min(MAX_AGENTS)
                ),
            );
        }
    }

    /// Checks the edges of the graph `spec` on `n` agents, before it is built.
    pub(crate) fn check_edges(&self, v: &mut Problems, path: &str, spec: &GraphSpec, n: u32) {
        let edges = edge_count(spec, n);
        if edges > u128::from(self.edges) {
            v.push(
                path,
                format!("{edges} edges"),
                format!(
                    "a graph of at most limits.edges = {} edges (raise limits.edges)",
                    self.edges
                ),
            );
        }
    }

    /// Checks the samples and the recording of `n` agents over `steps`, sampled every
    /// `every` steps, of `words` words each.
    pub(crate) fn check_samples(
        &self,
        v: &mut Problems,
        n: u32,
        steps: u64,
        every: u64,
        words: u64,
    ) {
        let samples = u128::from(n) * (u128::from(steps / every.max(1)) + 2);
        if samples > u128::from(self.samples) {
            v.push(
                "record.every",
                every,
                format!(
                    "a sampling interval giving at most limits.samples = {} samples \
                     ({n} agents × {steps} steps / {every} = {samples}; raise record.every or limits.samples)",
                    self.samples
                ),
            );
            return;
        }
        let bytes = samples * (u128::from(words) * 8 + u128::from(SAMPLE_OVERHEAD));
        if bytes > u128::from(self.record_bytes) {
            v.push(
                "record.every",
                every,
                format!(
                    "a sampling interval giving a recording of at most limits.record_bytes = {} bytes \
                     ({samples} samples of {words} words ≈ {bytes} bytes; raise record.every or limits.record_bytes)",
                    self.record_bytes
                ),
            );
        }
    }
}

/// The number of undirected edges of the graph `spec` on `n` agents (the expected
/// number for a random graph), computed without building it.
pub fn edge_count(spec: &GraphSpec, n: u32) -> u128 {
    let n = u128::from(n);
    let pairs = n * n.saturating_sub(1) / 2;
    match spec {
        GraphSpec::Line | GraphSpec::Star | GraphSpec::Tree { .. } => n.saturating_sub(1),
        GraphSpec::Ring => n,
        GraphSpec::Complete => pairs,
        GraphSpec::Diamond | GraphSpec::Cube => 12,
        GraphSpec::Edges { edges, .. } => edges.len() as u128,
        #[allow(
            clippy::cast_precision_loss,
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss
        )]
        GraphSpec::Random { p, .. } => (p.clamp(0.0, 1.0) * pairs as f64).ceil() as u128,
    }
}
