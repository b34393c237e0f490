//! Scenario files: the TOML schema, its parsing with key-path errors, and validation.
//!
//! A scenario has the sections every run has ([`common`]: timing, `[graph]`,
//! `[[topology]]` switches, `[faults]`, `[record]`, `[summary]`, `[limits]`: see
//! [`limits`]) and the sections its agent kind owns (`[agents]`, whose `kind` selects
//! it, `[law]`, and the kind's own:
//! `[observer]`, `[disturbance]`, `[reference]`, …; see [`crate::kinds`]). Every table is
//! `deny_unknown_fields`, every unknown top-level key is refused, and a value that is
//! out of range is reported with its key path, the value and what was expected — every
//! problem of a file at once.
//!
//! Validation happens once, when the scenario is read, by the core crates' own
//! validated constructors: a scenario that validates always builds.
//!
//! ```toml
//! name = "tree-13"
//! seed = 1
//! duration = 10.0
//! step = 0.001
//!
//! [agents]
//! kind = "rigid_body"
//! count = 13
//! inertia = { kind = "principal", values = [1.0, 1.2, 1.5] }
//! attitude = { kind = "uniform" }
//!
//! [graph]
//! kind = "tree"
//! branching = 3
//!
//! [law]
//! kind = "optimal_norm_adaptive"
//! mu = 5.0
//! alpha = 1.0
//! ```
//!
//! The bundled files under `scenarios/` and the simulator's tests show every section in
//! use.

mod bundled;
pub mod common;
mod dynamics;
mod keys;
pub mod limits;
pub mod overrides;
mod problems;
mod random;
pub mod reference;
pub mod schema;
pub mod suggest;

use std::collections::BTreeMap;
use std::sync::Arc;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use bundled::{ALIASES, BUNDLED, bundled};
pub use common::{
    FaultsSpec, GraphSpec, Integrator, KillSpec, LinkFaultSpec, RecordSpec, SummarySpec,
    TopologySpec,
};
pub use dynamics::{RK4_BOUND, is_path, laplacian_lambda_max};
pub use limits::Limits;
pub use overrides::{Override, OverrideError, parse_value};
pub use problems::Problems;
pub use random::{Purpose, in_ball, stream, uniform_so3, unit_vector};

use crate::error::ScenarioError;
use crate::graph::Graph;
use crate::kinds::{self, Context, Kind};

/// Largest number of agents a scenario may declare.
pub const MAX_AGENTS: u32 = 1_000_000;

/// The top-level keys every scenario may have; the kind's own come on top.
pub const COMMON_KEYS: &[&str] = &[
    "name",
    "description",
    "seed",
    "duration",
    "step",
    "integrator",
    "graph",
    "record",
    "summary",
    "faults",
    "topology",
    "limits",
];

/// The common sections as written (the kind's sections are read by the kind).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
struct Common {
    /// Short name of the scenario (used in reports and recordings).
    name: String,
    /// What the scenario reproduces.
    #[serde(default)]
    description: String,
    /// Master seed of every random stream (initial conditions, disturbances, random
    /// graphs, message loss).
    #[serde(default)]
    seed: u64,
    /// Duration of the run \[s\].
    #[schemars(extend("exclusiveMinimum" = 0))]
    duration: f64,
    /// Fixed integration step `h` \[s\]: at most `duration`, and short enough for the
    /// fastest rate of the closed loop.
    #[schemars(extend("exclusiveMinimum" = 0))]
    step: f64,
    /// The integrator.
    #[serde(default)]
    integrator: Integrator,
    /// The communication graph.
    graph: GraphSpec,
    /// What is sampled and recorded.
    #[serde(default)]
    record: RecordSpec,
    /// Thresholds of the summary.
    #[serde(default)]
    summary: SummarySpec,
    /// Link faults: message loss and delay, killed agents.
    #[serde(default)]
    faults: FaultsSpec,
    /// Topology switches (`[[topology]]`): from each entry's time on, its graph.
    #[serde(default)]
    topology: Vec<TopologySpec>,
    /// The size limits of the run: steps, agents, edges, samples, recording.
    #[serde(default)]
    limits: Limits,
}

/// `agents.kind`, to pick the kind before its sections are read.
#[derive(Deserialize)]
struct Head {
    agents: HeadAgents,
}

#[derive(Deserialize)]
struct HeadAgents {
    kind: String,
}

/// A scenario: its common sections (public, adjustable before a run: seed, duration,
/// sampling, faults) and its validated agent kind.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Short name.
    pub name: String,
    /// What the scenario reproduces.
    pub description: String,
    /// Master seed of every random stream.
    pub seed: u64,
    /// Duration of the run \[s\].
    pub duration: f64,
    /// Fixed integration step `h` \[s\].
    pub step: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// The communication graph.
    pub graph: GraphSpec,
    /// What is sampled and recorded.
    pub record: RecordSpec,
    /// Thresholds of the summary.
    pub summary: SummarySpec,
    /// Link faults: message loss and delay, killed agents.
    pub faults: FaultsSpec,
    /// Topology switches (`[[topology]]`): from each entry's time on, its graph.
    pub topology: Vec<TopologySpec>,
    /// The size limits the scenario was validated against.
    pub limits: Limits,
    kind: Arc<dyn Kind>,
    text: Arc<str>,
}

impl Scenario {
    /// Parses and validates a scenario: every problem found, each with its key path.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the key path, the value and what was expected.
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        let table: toml::Table =
            toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
        // Unknown keys first, in every section: a misspelled `kind` would otherwise be
        // reported as a missing one.
        let named = table
            .get("agents")
            .and_then(|a| a.get("kind"))
            .and_then(toml::Value::as_str)
            .filter(|k| kinds::entry(k).is_some());
        let mut v = Problems::default();
        keys::unknown_keys(&table, named, &mut v);
        v.finish()?;
        let common: Common =
            toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
        if !table.contains_key("agents") {
            return Err(ScenarioError::invalid(
                "agents",
                "missing",
                "an [agents] table with its `kind`",
            ));
        }
        let head: Head = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
        let kind_name = head.agents.kind;
        let entry = kinds::entry(&kind_name).ok_or_else(|| ScenarioError::Unsupported {
            path: "agents.kind".to_owned(),
            value: kind_name.clone(),
            reason: format!(
                "expected one of {}",
                kinds::KINDS
                    .iter()
                    .map(|k| format!("\"{}\"", k.name))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            suggestion: suggest::closest(&kind_name, kinds::KINDS.iter().map(|k| k.name))
                .map(str::to_owned),
        })?;
        common
            .limits
            .check_before_kind(&table, common.duration, common.step)?;
        let steps = steps_of(common.duration, common.step);
        let kind = (entry.parse)(
            text,
            &Context {
                steps,
                step: common.step,
            },
        );
        let mut v = Problems::default();
        let kind = match kind {
            Ok(k) => Some(k),
            Err(e) => {
                v.absorb(e)?;
                None
            }
        };
        let mut scenario = Self {
            name: common.name,
            description: common.description,
            seed: common.seed,
            duration: common.duration,
            step: common.step,
            integrator: common.integrator,
            graph: common.graph,
            record: common.record,
            summary: common.summary,
            faults: common.faults,
            topology: common.topology,
            limits: common.limits,
            kind: Arc::new(Placeholder),
            text: Arc::from(text),
        };
        let n = kind.as_ref().map_or(0, |k| k.agent_count());
        scenario.validate_common(&mut v, n);
        if let Some(k) = &kind {
            let l = k.layout();
            let words = l.state.len() + l.command.len() + l.estimates.len();
            let every = scenario.record.every;
            let steps = scenario.steps();
            scenario
                .limits
                .check_samples(&mut v, n, steps, every, words as u64);
        }
        let Some(kind) = kind else {
            return Err(ScenarioError::Invalid(v.0));
        };
        scenario.kind = Arc::from(kind);
        v.finish()?;
        scenario.validate_graph()?;
        scenario.validate_dynamics()?;
        Ok(scenario)
    }

    /// The scenario's text as it was read.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The agent kind, validated and built.
    pub fn kind(&self) -> &dyn Kind {
        &*self.kind
    }

    /// Number of agents.
    pub fn agent_count(&self) -> u32 {
        self.kind.agent_count()
    }

    /// Number of steps, `round(duration / step)`.
    pub fn steps(&self) -> u64 {
        steps_of(self.duration, self.step)
    }

    /// Checks the common sections (for `n` agents), adding every problem to `v`.
    #[allow(clippy::too_many_lines)] // one flat list of checks reads best
    fn validate_common(&self, v: &mut Problems, n: u32) {
        v.positive("duration", self.duration, "a positive duration in seconds");
        v.positive("step", self.step, "a positive step in seconds");
        if self.step.is_finite()
            && self.duration.is_finite()
            && self.step > self.duration
            && self.duration > 0.0
        {
            v.push(
                "step",
                self.step,
                format!("a step no longer than duration = {}", self.duration),
            );
        }
        if self.record.every == 0 {
            v.push("record.every", 0, "a sampling interval of at least 1 step");
        }
        self.limits.check_agents(v, "agents.count", u64::from(n));
        Self::validate_graph_spec(v, &self.graph, "graph", n);
        self.limits.check_edges(v, "graph", &self.graph, n);
        for (k, t) in self.topology.iter().enumerate() {
            let path = format!("topology[{k}].graph");
            Self::validate_graph_spec(v, &t.graph, &path, n);
            self.limits.check_edges(v, &path, &t.graph, n);
        }
        v.positive(
            "summary.rate_tolerance",
            self.summary.rate_tolerance,
            "a positive tolerance",
        );
        v.positive(
            "summary.disagreement_tolerance",
            self.summary.disagreement_tolerance,
            "a positive tolerance",
        );
        if let Some(t) = self.summary.tail_from
            && !(t.is_finite() && t >= 0.0 && t <= self.duration)
        {
            v.push(
                "summary.tail_from",
                t,
                format!("a time in [0, duration = {}]", self.duration),
            );
        }
        for (k, t) in self.summary.checkpoints.iter().enumerate() {
            if !(t.is_finite() && *t >= 0.0 && *t <= self.duration) {
                v.push(
                    &format!("summary.checkpoints[{k}]"),
                    t,
                    format!("a time in [0, duration = {}]", self.duration),
                );
            }
        }
        self.validate_faults(v, n);
        let mut previous = 0.0;
        for (k, t) in self.topology.iter().enumerate() {
            if t.time.is_finite() && t.time >= previous && t.time <= self.duration {
                previous = t.time;
            } else {
                v.push(
                    &format!("topology[{k}].time"),
                    t.time,
                    format!(
                        "a time in [{previous}, duration = {}] (entries in time order)",
                        self.duration
                    ),
                );
            }
        }
    }

    fn validate_graph_spec(v: &mut Problems, spec: &GraphSpec, path: &str, n: u32) {
        match spec {
            GraphSpec::Tree { branching } if *branching == 0 => {
                v.push(&format!("{path}.branching"), 0, "a branching factor ≥ 1");
            }
            GraphSpec::Diamond if n != 6 => {
                v.push("agents.count", n, "6 agents for graph kind \"diamond\"");
            }
            GraphSpec::Cube if n != 8 => {
                v.push("agents.count", n, "8 agents for graph kind \"cube\"");
            }
            GraphSpec::Edges { edges, weights } => {
                let list = edge_list(edges, weights.as_deref());
                if let Some(w) = weights {
                    v.count(
                        &format!("{path}.weights"),
                        w.len(),
                        u32::try_from(edges.len()).unwrap_or(u32::MAX),
                    );
                }
                if let Err(e) = Graph::check_edges(n as usize, &list) {
                    v.push(&format!("{path}.edges"), "…", e);
                }
            }
            GraphSpec::Random { p, .. } if !(0.0..=1.0).contains(p) => {
                v.push(&format!("{path}.p"), p, "a probability in [0, 1]");
            }
            _ => {}
        }
    }

    /// The graph-level check that needs the graph itself: connectivity of the union of
    /// the topologies, where the kind's law needs it.
    fn validate_graph(&self) -> Result<(), ScenarioError> {
        let graph = self.union_graph()?;
        if self.kind.needs_connected_graph() && !graph.is_connected() {
            return Err(ScenarioError::invalid(
                "graph",
                self.graph_kind(),
                format!(
                    "a connected graph for law {} (its theorem needs one)",
                    self.kind.law_name()
                ),
            ));
        }
        Ok(())
    }

    fn validate_faults(&self, v: &mut Problems, n: u32) {
        let f = &self.faults;
        let probability = |v: &mut Problems, path: &str, p: f64| {
            if !(p.is_finite() && (0.0..=1.0).contains(&p)) {
                v.push(path, p, "a probability in [0, 1]");
            }
        };
        probability(v, "faults.drop", f.drop);
        for (k, l) in f.link.iter().enumerate() {
            if l.from >= n {
                v.push(
                    &format!("faults.link[{k}].from"),
                    l.from,
                    format!("an agent index below {n}"),
                );
            }
            if l.to >= n {
                v.push(
                    &format!("faults.link[{k}].to"),
                    l.to,
                    format!("an agent index below {n}"),
                );
            }
            if l.from == l.to {
                v.push(
                    &format!("faults.link[{k}].to"),
                    l.to,
                    "an agent other than `from`",
                );
            }
            if let Some(p) = l.drop {
                probability(v, &format!("faults.link[{k}].drop"), p);
            }
        }
        for (k, x) in f.kill.iter().enumerate() {
            if x.agent >= n {
                v.push(
                    &format!("faults.kill[{k}].agent"),
                    x.agent,
                    format!("an agent index below {n}"),
                );
            }
            if !(x.time.is_finite() && x.time >= 0.0 && x.time <= self.duration) {
                v.push(
                    &format!("faults.kill[{k}].time"),
                    x.time,
                    format!("a time in [0, duration = {}]", self.duration),
                );
            }
        }
        if !f.kill.is_empty()
            && f.kill
                .iter()
                .map(|x| x.agent)
                .collect::<std::collections::BTreeSet<_>>()
                .len()
                == n as usize
        {
            v.push(
                "faults.kill",
                format!("{} entries", f.kill.len()),
                "at least one agent that survives",
            );
        }
    }

    /// The number of steps agent `k` completes before it is killed (`None`: never).
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    pub fn kill_step(&self, k: u32) -> Option<u64> {
        self.faults
            .kill
            .iter()
            .filter(|x| x.agent == k)
            .map(|x| ((x.time / self.step).round().max(0.0) as u64).min(self.steps()))
            .min()
    }

    /// The link faults of this scenario, for [`crate::transport::faults::LinkFaults`].
    pub fn fault_plan(&self) -> crate::transport::faults::FaultPlan {
        use crate::transport::faults::{FaultPlan, LinkFault};
        let f = &self.faults;
        let default = LinkFault {
            drop: f.drop,
            delay: f.delay,
        };
        FaultPlan {
            seed: self.seed,
            default,
            links: f
                .link
                .iter()
                .map(|l| {
                    (
                        (l.from, l.to),
                        LinkFault {
                            drop: l.drop.unwrap_or(default.drop),
                            delay: l.delay.unwrap_or(default.delay),
                        },
                    )
                })
                .collect(),
        }
    }

    fn graph_kind(&self) -> &'static str {
        match &self.graph {
            GraphSpec::Line => "line",
            GraphSpec::Ring => "ring",
            GraphSpec::Star => "star",
            GraphSpec::Complete => "complete",
            GraphSpec::Tree { .. } => "tree",
            GraphSpec::Diamond => "diamond",
            GraphSpec::Cube => "cube",
            GraphSpec::Edges { .. } => "edges",
            GraphSpec::Random { .. } => "random",
        }
    }

    /// The communication graph.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad explicit edge list.
    pub fn graph(&self) -> Result<Graph, ScenarioError> {
        self.graph_of(&self.graph, "graph.edges")
    }

    fn graph_of(&self, spec: &GraphSpec, path: &str) -> Result<Graph, ScenarioError> {
        graph_from_spec(spec, self.agent_count() as usize, self.seed, path)
    }

    /// The topology switches: `(first step, graph)`, ascending.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad explicit edge list.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    pub fn topology_switches(&self) -> Result<Vec<(u64, Graph)>, ScenarioError> {
        self.topology
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let step = ((t.time / self.step).round().max(0.0) as u64).min(self.steps());
                Ok((
                    step,
                    self.graph_of(&t.graph, &format!("topology[{k}].graph.edges"))?,
                ))
            })
            .collect()
    }

    /// The union of `[graph]` and every `[[topology]]` graph (what connectivity is
    /// asked of when the graph switches: joint connectivity).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad explicit edge list.
    pub fn union_graph(&self) -> Result<Graph, ScenarioError> {
        let mut edges = BTreeMap::new();
        let first = self.graph()?;
        let rest = self.topology_switches()?;
        for g in std::iter::once(&first).chain(rest.iter().map(|(_, g)| g)) {
            for (i, j, w) in g.edges() {
                edges.entry((i.min(j), i.max(j))).or_insert(w);
            }
        }
        let list: Vec<_> = edges.into_iter().map(|((i, j), w)| (i, j, w)).collect();
        Ok(Graph::from_edges(self.agent_count() as usize, &list))
    }
}

/// The graph `spec` describes for `n` agents (`scenario_seed` for a random graph
/// without a seed of its own), as a run builds it; `path` names the edge list in errors.
///
/// # Errors
/// [`ScenarioError::Invalid`] for a bad explicit edge list.
pub fn graph_from_spec(
    spec: &GraphSpec,
    n: usize,
    scenario_seed: u64,
    path: &str,
) -> Result<Graph, ScenarioError> {
    Ok(match spec {
        GraphSpec::Line => Graph::line(n),
        GraphSpec::Ring => Graph::ring(n),
        GraphSpec::Star => Graph::star(n),
        GraphSpec::Complete => Graph::complete(n),
        GraphSpec::Tree { branching } => Graph::tree(n, *branching as usize),
        GraphSpec::Diamond => Graph::diamond(),
        GraphSpec::Cube => Graph::cube(),
        GraphSpec::Edges { edges, weights } => {
            let list = edge_list(edges, weights.as_deref());
            Graph::check_edges(n, &list).map_err(|e| ScenarioError::invalid(path, "…", e))?;
            Graph::from_edges(n, &list)
        }
        GraphSpec::Random { p, seed } => Graph::random(
            n,
            *p,
            &mut stream(seed.unwrap_or(scenario_seed), Purpose::Graph, 0),
        ),
    })
}

/// `round(duration / step)`, 0 for an unusable pair.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn steps_of(duration: f64, step: f64) -> u64 {
    let n = (duration / step).round();
    if n.is_finite() && n >= 0.0 {
        n as u64
    } else {
        0
    }
}

fn edge_list(edges: &[[u32; 2]], weights: Option<&[f64]>) -> Vec<(u32, u32, f64)> {
    edges
        .iter()
        .enumerate()
        .map(|(k, [i, j])| {
            (
                *i,
                *j,
                weights.and_then(|w| w.get(k)).copied().unwrap_or(1.0),
            )
        })
        .collect()
}

/// Stands in for the kind while the common sections are checked.
#[derive(Debug)]
struct Placeholder;

impl Kind for Placeholder {
    fn name(&self) -> &'static str {
        ""
    }
    fn law_name(&self) -> String {
        String::new()
    }
    fn agent_count(&self) -> u32 {
        0
    }
    fn layout(&self) -> &kinds::Layout {
        static EMPTY: std::sync::OnceLock<kinds::Layout> = std::sync::OnceLock::new();
        EMPTY.get_or_init(kinds::Layout::default)
    }
    fn message_schema(&self) -> kinds::MessageSchema {
        kinds::MessageSchema {
            kind: 0,
            version: 0,
            len: 0,
            check: kinds::any_content,
        }
    }
    fn needs_connected_graph(&self) -> bool {
        false
    }
    fn core(
        &self,
        k: u32,
        _scenario: &Scenario,
    ) -> Result<Box<dyn crate::agent::AgentCore>, crate::SimError> {
        Err(crate::SimError::Config(format!("no agent {k}")))
    }
    fn observer(&self, _scenario: &Scenario) -> Box<dyn kinds::NetworkObserver> {
        #[derive(Debug)]
        struct Nothing;
        impl kinds::NetworkObserver for Nothing {
            fn observe(&mut self, _: &Graph, _: &[crate::sample::AgentSample], out: &mut Vec<f64>) {
                out.clear();
            }
        }
        Box::new(Nothing)
    }
    fn pose(&self, _k: u32, _sample: &crate::sample::AgentSample) -> kinds::Pose {
        kinds::Pose {
            translation: [0.0; 3],
            rotation: [1.0, 0.0, 0.0, 0.0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"
name = "t"
duration = 1.0
step = 0.01
[agents]
kind = "rigid_body"
count = 3
inertia = { kind = "principal", values = [1.0, 2.0, 3.0] }
[graph]
kind = "line"
[law]
kind = "optimal_norm"
mu = 5.0
alpha = 1.0
"#;

    #[test]
    fn base_parses() {
        let s = Scenario::from_toml(BASE).unwrap();
        assert_eq!(s.agent_count(), 3);
        assert_eq!(s.steps(), 100);
        assert_eq!(s.kind().name(), "rigid_body");
        assert_eq!(s.kind().law_name(), "(3.47)");
    }

    #[test]
    fn unknown_key_names_its_path() {
        let text = BASE.replace("alpha = 1.0", "alpha = 1.0\nalpah = 2.0");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.starts_with("law"), "{e}");
        assert!(e.contains("alpah"), "{e}");
    }

    #[test]
    fn an_unknown_top_level_key_is_refused() {
        let text = format!("{BASE}\n[refrence]\nkind = \"x\"\n");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.starts_with("refrence: unknown key"), "{e}");
    }

    #[test]
    fn an_unknown_kind_names_the_known_ones() {
        let text = BASE.replace("kind = \"rigid_body\"", "kind = \"blimp\"");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(
            e.contains("agents.kind") && e.contains("blimp") && e.contains("\"unicycle\""),
            "{e}"
        );
    }

    #[test]
    fn wrong_type_names_path_value_and_expectation() {
        let text = BASE.replace("count = 3", "count = \"three\"");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("agents.count"), "{e}");
        assert!(e.contains("three"), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }

    #[test]
    fn negative_step_is_rejected() {
        let text = BASE.replace("step = 0.01", "step = -0.01");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.starts_with("step: -0.01"), "{e}");
    }

    #[test]
    fn problems_of_the_common_and_the_kinds_sections_are_reported_together() {
        let text = BASE
            .replace("step = 0.01", "step = -0.01")
            .replace("mu = 5.0", "mu = -5.0");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("step: -0.01") && e.contains("law.mu"), "{e}");
    }

    #[test]
    fn disconnected_graph_is_rejected() {
        let text = BASE.replace("kind = \"line\"", "kind = \"edges\"\nedges = [[0, 1]]");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("connected"), "{e}");
    }
}
