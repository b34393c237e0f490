//! The summary of a run: what converged, when, and the final state, from running
//! statistics of the samples as they stream by (nothing is kept but one sample per
//! agent). Deterministic: a pure function of the run and the scenario, no wall-clock
//! in it.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::kinds::Layout;
use crate::runner::{RunHooks, RunOutcome};
use crate::sample::{AgentSample, Event, NetworkSample};
use crate::scenario::Scenario;

/// One network metric over a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MetricSummary {
    /// At the first sampling instant.
    pub initial: f64,
    /// At the last.
    #[serde(rename = "final")]
    pub last: f64,
    /// The largest value.
    pub max: f64,
    /// The smallest value.
    pub min: f64,
    /// The largest value in the tail window (`t ≥ tail_from`).
    pub tail_max: f64,
    /// The largest increase between consecutive instants (≤ 0 up to integration error
    /// for a Lyapunov function that the theorem says is non-increasing), 0 with fewer
    /// than two instants.
    pub max_increase: f64,
}

/// When the metrics entered their tolerance for good (first sample after which they
/// stay below it), `None` if they had not by the end (or the kind has no such metric).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Convergence {
    /// Tolerance on the metric `rate_error`.
    pub rate_tolerance: f64,
    /// Time it settled below its tolerance \[s\].
    pub rate_time: Option<f64>,
    /// Tolerance on the metric `disagreement`.
    pub disagreement_tolerance: f64,
    /// Time it settled below its tolerance \[s\].
    pub disagreement_time: Option<f64>,
}

/// Counts of the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Agents.
    pub agents: usize,
    /// Undirected edges.
    pub edges: usize,
    /// Steps carried out.
    pub steps: u64,
    /// Sampling instants.
    pub samples: u64,
    /// Events logged.
    pub events: u64,
    /// Neighbour messages missing when needed.
    pub missed_messages: u64,
    /// Neighbour messages refused (another kind, version or length).
    pub rejected_messages: u64,
}

/// The metrics at one of the scenario's checkpoints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Checkpoint {
    /// The time of the instant \[s\].
    pub time: f64,
    /// Every metric there.
    pub values: BTreeMap<String, f64>,
}

/// One agent at the end of the run (a killed agent: at its last sample).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AgentFinal {
    /// Index.
    pub agent: u32,
    /// Time of the sample \[s\].
    pub time: f64,
    /// Its state words, named by [`Summary::state_names`].
    pub state: Vec<f64>,
    /// Its estimate words, named by [`Summary::estimate_names`] (empty for laws
    /// without).
    pub estimates: Vec<f64>,
}

/// The end condition that ended a run before its duration (a capture): the event an
/// agent recorded when it first held.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ended {
    /// The event's kind (`"captured"`).
    pub kind: String,
    /// When it held \[s\].
    pub time: f64,
    /// The agent that saw it.
    pub agent: u32,
    /// What it saw.
    pub detail: String,
}

/// What a run showed, as written to `--summary FILE.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Agent kind.
    pub kind: String,
    /// Law name.
    pub law: String,
    /// Master seed.
    pub seed: u64,
    /// Step \[s\].
    pub step: f64,
    /// Duration asked for \[s\].
    pub duration: f64,
    /// Whether the run was stopped early (cancelled).
    pub interrupted: bool,
    /// The kind's end condition, if it held: the run then ended after the steps its
    /// agents agreed on after it ([`crate::stop`]), or at its duration if that came
    /// first.
    pub ended: Option<Ended>,
    /// Counts.
    pub counts: Counts,
    /// Time of the first sampling instant \[s\].
    pub start: f64,
    /// Time of the last \[s\].
    pub end: f64,
    /// Start of the tail window \[s\] (default: the last 20 % of the run).
    pub tail_from: f64,
    /// Every network metric over the run, by name.
    pub metrics: BTreeMap<String, MetricSummary>,
    /// Settling times.
    pub convergence: Convergence,
    /// Metrics at the scenario's checkpoints (the first sample at or after each).
    pub checkpoints: Vec<Checkpoint>,
    /// The names of the agents' state words.
    pub state_names: Vec<String>,
    /// The names of their estimate words.
    pub estimate_names: Vec<String>,
    /// Every agent's final state.
    pub agents: Vec<AgentFinal>,
}

impl Summary {
    /// A metric by name.
    pub fn metric(&self, name: &str) -> Option<&MetricSummary> {
        self.metrics.get(name)
    }

    /// Agent `k`'s final state word `name`.
    pub fn final_state(&self, k: usize, name: &str) -> Option<f64> {
        let i = self.state_names.iter().position(|n| n == name)?;
        self.agents.get(k)?.state.get(i).copied()
    }

    /// The summary as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// A metric's running statistics.
#[derive(Clone, Copy, Debug)]
struct Running {
    initial: Option<f64>,
    last: f64,
    max: f64,
    min: f64,
    tail_max: f64,
    max_increase: Option<f64>,
    /// Since when it has stayed within its tolerance.
    settled: Option<f64>,
}

impl Running {
    fn new() -> Self {
        Self {
            initial: None,
            last: 0.0,
            max: f64::NEG_INFINITY,
            min: f64::INFINITY,
            tail_max: f64::NEG_INFINITY,
            max_increase: None,
            settled: None,
        }
    }

    fn add(&mut self, t: f64, x: f64, tail: bool, tolerance: Option<f64>) {
        if self.initial.is_some() {
            let d = x - self.last;
            self.max_increase = Some(self.max_increase.map_or(d, |m| m.max(d)));
        } else {
            self.initial = Some(x);
        }
        self.last = x;
        self.max = self.max.max(x);
        self.min = self.min.min(x);
        if tail {
            self.tail_max = self.tail_max.max(x);
        }
        if let Some(tol) = tolerance {
            if x <= tol {
                self.settled.get_or_insert(t);
            } else {
                self.settled = None;
            }
        }
    }

    fn finish(&self) -> MetricSummary {
        let or0 = |x: f64| if x.is_finite() { x } else { 0.0 };
        MetricSummary {
            initial: self.initial.unwrap_or(0.0),
            last: self.last,
            max: or0(self.max),
            min: or0(self.min),
            tail_max: or0(self.tail_max),
            max_increase: self.max_increase.unwrap_or(0.0),
        }
    }
}

/// The running statistics of a run, fed as a [`RunHooks`]; [`SummaryBuilder::finish`]
/// gives the [`Summary`].
#[derive(Debug)]
pub struct SummaryBuilder {
    names: Vec<String>,
    running: Vec<Running>,
    tolerances: Vec<Option<f64>>,
    tail_from: f64,
    checkpoints: Vec<(f64, Option<Checkpoint>)>,
    last: Vec<Option<AgentSample>>,
    start: Option<f64>,
    end: f64,
    layout: Layout,
    head: Head,
    /// The kind of the events of the end condition, and the first of them.
    ending: Option<&'static str>,
    ended: Option<Ended>,
}

#[derive(Debug)]
struct Head {
    scenario: String,
    kind: String,
    law: String,
    seed: u64,
    step: f64,
    duration: f64,
    edges: usize,
    rate_tolerance: f64,
    disagreement_tolerance: f64,
}

impl SummaryBuilder {
    /// The summary of a run of `scenario` on a graph of `edges` edges.
    pub fn new(scenario: &Scenario, edges: usize) -> Self {
        let layout = scenario.kind().layout().clone();
        let names = layout.metric_names();
        let s = &scenario.summary;
        let tolerances = names
            .iter()
            .map(|n| match n.as_str() {
                "rate_error" => Some(s.rate_tolerance),
                "disagreement" => Some(s.disagreement_tolerance),
                _ => None,
            })
            .collect();
        Self {
            running: vec![Running::new(); names.len()],
            names,
            tolerances,
            tail_from: s.tail_from.unwrap_or(0.8 * scenario.duration),
            checkpoints: s.checkpoints.iter().map(|t| (*t, None)).collect(),
            last: vec![None; scenario.agent_count() as usize],
            start: None,
            end: 0.0,
            layout,
            ending: scenario.kind().ending(),
            ended: None,
            head: Head {
                scenario: scenario.name.clone(),
                kind: scenario.kind().name().to_owned(),
                law: scenario.kind().law_name(),
                seed: scenario.seed,
                step: scenario.step,
                duration: scenario.duration,
                edges,
                rate_tolerance: s.rate_tolerance,
                disagreement_tolerance: s.disagreement_tolerance,
            },
        }
    }

    /// The summary, with the outcome's counts.
    pub fn finish(&self, outcome: &RunOutcome) -> Summary {
        let metrics: BTreeMap<String, MetricSummary> = self
            .names
            .iter()
            .zip(&self.running)
            .map(|(n, r)| (n.clone(), r.finish()))
            .collect();
        let settled = |name: &str| {
            self.names
                .iter()
                .position(|n| n == name)
                .and_then(|i| self.running.get(i))
                .and_then(|r| r.settled)
        };
        let agents = self
            .last
            .iter()
            .flatten()
            .map(|s| AgentFinal {
                agent: s.agent,
                time: s.time,
                state: s.state.clone(),
                estimates: s.estimates.clone(),
            })
            .collect();
        let h = &self.head;
        Summary {
            scenario: h.scenario.clone(),
            kind: h.kind.clone(),
            law: h.law.clone(),
            seed: h.seed,
            step: h.step,
            duration: h.duration,
            interrupted: outcome.interrupted,
            ended: self.ended.clone().filter(|_| outcome.ended),
            counts: Counts {
                agents: self.last.len(),
                edges: h.edges,
                steps: outcome.steps,
                samples: outcome.instants,
                events: outcome.events,
                missed_messages: outcome.counts.missed,
                rejected_messages: outcome.counts.rejected,
            },
            start: self.start.unwrap_or(0.0),
            end: self.end,
            tail_from: self.tail_from,
            metrics,
            convergence: Convergence {
                rate_tolerance: h.rate_tolerance,
                rate_time: settled("rate_error"),
                disagreement_tolerance: h.disagreement_tolerance,
                disagreement_time: settled("disagreement"),
            },
            checkpoints: self
                .checkpoints
                .iter()
                .filter_map(|(_, c)| c.clone())
                .collect(),
            state_names: self.layout.state.clone(),
            estimate_names: self.layout.estimates.clone(),
            agents,
        }
    }
}

impl RunHooks for SummaryBuilder {
    fn instant(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        let t = network.time;
        self.start.get_or_insert(t);
        self.end = t;
        let tail = t >= self.tail_from;
        for ((r, x), tol) in self
            .running
            .iter_mut()
            .zip(&network.values)
            .zip(&self.tolerances)
        {
            r.add(t, *x, tail, *tol);
        }
        for (at, c) in &mut self.checkpoints {
            if c.is_none() && t >= *at - 1e-9 {
                *c = Some(Checkpoint {
                    time: t,
                    values: self
                        .names
                        .iter()
                        .zip(&network.values)
                        .map(|(n, v)| (n.clone(), *v))
                        .collect(),
                });
            }
        }
        for s in agents {
            if let Some(slot) = self.last.get_mut(s.agent as usize) {
                match slot {
                    Some(old) => old.clone_from(s),
                    None => *slot = Some(s.clone()),
                }
            }
        }
    }

    fn event(&mut self, event: &Event) {
        if self.ended.is_none() && self.ending.is_some_and(|k| k == event.kind) {
            self.ended = Some(Ended {
                kind: event.kind.clone(),
                time: event.time,
                agent: event.agent,
                detail: event.detail.clone(),
            });
        }
    }
}
