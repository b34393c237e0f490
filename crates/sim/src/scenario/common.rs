//! The sections every scenario has, whatever its agents: timing, the graph and its
//! switches, link faults, sampling and the summary's thresholds.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A switch of the communication graph (a `[[topology]]` entry).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TopologySpec {
    /// From when \[s\] (rounded to a step): the steps starting then or later use `graph`.
    pub time: f64,
    /// The graph, as `[graph]`.
    pub graph: GraphSpec,
}

/// The faults of one directed link `from → to` (a `[[faults.link]]` entry).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinkFaultSpec {
    /// The sending agent.
    pub from: u32,
    /// The receiving agent.
    pub to: u32,
    /// Probability in `[0, 1]` that a message on this link is lost (default: `faults.drop`).
    #[serde(default)]
    #[schemars(range(min = 0, max = 1))]
    pub drop: Option<f64>,
    /// Delay in steps (default: `faults.delay`).
    #[serde(default)]
    pub delay: Option<u64>,
}

/// Link faults (`[faults]`): by default every link is clean.
///
/// Whether a message is lost is a pure function of the scenario seed, the link and the
/// step ([`crate::transport::faults::FaultPlan::dropped`]), so a faulty scenario gives
/// the same trajectory over every transport.
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FaultsSpec {
    /// Probability in `[0, 1]` that a message on any link is lost.
    #[serde(default)]
    #[schemars(range(min = 0, max = 1))]
    pub drop: f64,
    /// Delay of every link in steps: the law of step `k` sees exchange `k − 1 − delay`.
    #[serde(default)]
    pub delay: u64,
    /// Per-link overrides.
    #[serde(default)]
    pub link: Vec<LinkFaultSpec>,
    /// Agents killed during the run.
    #[serde(default)]
    pub kill: Vec<KillSpec>,
}

/// An agent killed at a time (a `[[faults.kill]]` entry): from then on it publishes
/// nothing, and its neighbours carry on without it.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct KillSpec {
    /// The agent.
    pub agent: u32,
    /// When \[s\]: the agent's last message is that of the step nearest this time.
    pub time: f64,
}

/// The integrator (fixed step).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// RK4 (Runge–Kutta–Munthe-Kaas on groups): see [`crate::kinds::vehicle`].
    #[default]
    Rk4,
}

/// The communication graph.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum GraphSpec {
    /// The path `0 – 1 – … – n−1`.
    Line,
    /// The cycle.
    Ring,
    /// The star with centre `0`.
    Star,
    /// The complete graph.
    Complete,
    /// A rooted tree filled breadth-first with the given branching factor.
    Tree {
        /// Children per node.
        #[schemars(range(min = 1))]
        branching: u32,
    },
    /// The 6-agent diamond (octahedron) graph.
    Diamond,
    /// The 8-agent cube graph.
    Cube,
    /// An explicit undirected edge list.
    Edges {
        /// Pairs `[i, j]`.
        edges: Vec<[u32; 2]>,
        /// Weights `a_ij > 0`, one per edge (all 1 if absent).
        #[serde(default)]
        weights: Option<Vec<f64>>,
    },
    /// Erdős–Rényi `G(n, p)` from the graph stream of `seed` (the scenario's seed if absent).
    Random {
        /// Probability of each edge, in `[0, 1]`.
        #[schemars(range(min = 0, max = 1))]
        p: f64,
        /// Seed of the graph (defaults to the scenario's seed).
        #[serde(default)]
        seed: Option<u64>,
    },
}

fn default_every() -> u64 {
    10
}

/// What is sampled (for the summary, the recording and the plots).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RecordSpec {
    /// Sample every this many steps (and always the final state).
    #[serde(default = "default_every")]
    #[schemars(range(min = 1))]
    pub every: u64,
}

impl Default for RecordSpec {
    fn default() -> Self {
        Self {
            every: default_every(),
        }
    }
}

fn default_rate_tol() -> f64 {
    0.05
}

fn default_dis_tol() -> f64 {
    1e-3
}

/// Thresholds of the summary.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SummarySpec {
    /// The metric `rate_error` of a kind that has one (for the attitude laws
    /// `max_k ‖Ω_k − Ω_d‖`, tracking `‖e_ω‖` (3.100), \[rad/s\]) counted as converged.
    #[serde(default = "default_rate_tol")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub rate_tolerance: f64,
    /// The metric `disagreement` (tracking: `Ψ` (3.101)) counted as converged.
    #[serde(default = "default_dis_tol")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub disagreement_tolerance: f64,
    /// Start of the "tail" window whose worst values the summary reports \[s\]
    /// (default: the last 20 % of the run).
    #[serde(default)]
    pub tail_from: Option<f64>,
    /// Times at which the summary reports the metrics \[s\].
    #[serde(default)]
    pub checkpoints: Vec<f64>,
}

impl Default for SummarySpec {
    fn default() -> Self {
        Self {
            rate_tolerance: default_rate_tol(),
            disagreement_tolerance: default_dis_tol(),
            tail_from: None,
            checkpoints: Vec::new(),
        }
    }
}
