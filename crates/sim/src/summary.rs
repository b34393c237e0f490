//! The summary of a run: what converged, when, and the final state. Deterministic: a
//! pure function of the run log and the scenario, no wall-clock in it.

use serde::Serialize;

use crate::runner::Run;
use crate::sample::{AgentSample, NetworkSample};
use crate::scenario::Scenario;
use crate::tracking::TrackingReference;

/// The network metrics at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Time \[s\].
    pub time: f64,
    /// Disagreement (the observer's function); for a tracking law the attitude
    /// tracking error `Ψ = ½ tr(K_p(I − R_rᵀR))` (3.101).
    pub disagreement: f64,
    /// Lyapunov value of the law.
    pub lyapunov: f64,
    /// `max_k ‖Ω_k − Ω_d‖`, for a tracking law `max_k ‖e_ω,k‖` (3.100) \[rad/s\].
    pub rate_error: f64,
}

impl From<&NetworkSample> for Metrics {
    fn from(s: &NetworkSample) -> Self {
        Self {
            time: s.time,
            disagreement: s.disagreement,
            lyapunov: s.lyapunov,
            rate_error: s.rate_error,
        }
    }
}

/// Worst values over the tail window `t ≥ from`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tail {
    /// Start of the window \[s\].
    pub from: f64,
    /// Largest rate error in the window \[rad/s\].
    pub max_rate_error: f64,
    /// Largest disagreement in the window.
    pub max_disagreement: f64,
    /// Largest `|Ω_k,i − Ω_d,i|` over agents `k` and axes `i` in the window; for a
    /// tracking law the components of `e_ω = ω − RᵀR_r ω_r` (3.100) against the
    /// scenario's reference \[rad/s\].
    pub max_component_error: f64,
    /// Per body axis `i`, the largest `|Ω_k,i − Ω_d,i|` (tracking: `|e_ω,i|`) over
    /// agents `k` in the window \[rad/s\].
    pub max_axis_error: [f64; 3],
}

/// The attitude tracking error `e_R` (3.104) of a tracking run against its reference
/// `R_r(t)` (the rate error `e_ω` (3.100) is in [`Metrics::rate_error`] and
/// [`Tail::max_axis_error`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrackingErrors {
    /// `max_k ‖e_R,k‖` at `t = 0`.
    pub initial_attitude_error: f64,
    /// `max_k ‖e_R,k‖` at the end.
    pub final_attitude_error: f64,
    /// Largest `‖e_R,k‖` over agents `k` in the tail window.
    pub tail_max_attitude_error: f64,
    /// Per body axis `i`, the largest `|e_R,k,i|` over agents `k` in the tail window.
    pub tail_max_attitude_axis_error: [f64; 3],
}

/// When the metrics entered their tolerance for good (first sample after which they
/// stay below it), `None` if they had not by the end.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Convergence {
    /// Tolerance on the rate error \[rad/s\].
    pub rate_tolerance: f64,
    /// Time the rate error settled below its tolerance \[s\].
    pub rate_time: Option<f64>,
    /// Tolerance on the disagreement.
    pub disagreement_tolerance: f64,
    /// Time the disagreement settled below its tolerance \[s\].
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
    pub samples: usize,
    /// Events logged.
    pub events: usize,
    /// Neighbour messages missing when needed.
    pub missed_messages: u64,
}

/// One agent at the end of the run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AgentFinal {
    /// Index.
    pub agent: u32,
    /// Final body rate `Ω` \[rad/s\].
    pub omega: [f64; 3],
    /// Final attitude `(w, x, y, z)`.
    pub attitude: [f64; 4],
    /// Final estimates (flattened; empty for laws without).
    pub estimates: Vec<f64>,
}

/// What a run showed, as written to `--summary FILE.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Law name.
    pub law: String,
    /// Master seed.
    pub seed: u64,
    /// Step \[s\].
    pub step: f64,
    /// Duration asked for \[s\].
    pub duration: f64,
    /// Whether the run stopped early.
    pub interrupted: bool,
    /// Counts.
    pub counts: Counts,
    /// Metrics at `t = 0`.
    pub initial: Metrics,
    /// Metrics at the end.
    #[serde(rename = "final")]
    pub last: Metrics,
    /// Largest disagreement over the run.
    pub max_disagreement: f64,
    /// Largest increase of the Lyapunov value between consecutive samples (≤ 0 up
    /// to integration error where the theorem says it is non-increasing).
    pub max_lyapunov_increase: f64,
    /// The tail window.
    pub tail: Tail,
    /// Settling times.
    pub convergence: Convergence,
    /// Metrics at the scenario's checkpoints (the first sample at or after each).
    pub checkpoints: Vec<Metrics>,
    /// Every agent's final state.
    pub agents: Vec<AgentFinal>,
    /// The attitude tracking error, for a run of the tracking law (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracking: Option<TrackingErrors>,
}

impl Summary {
    /// Summarises `run` of `scenario` (law named `law`, graph of `edges` edges).
    pub fn new(scenario: &Scenario, law: &str, edges: usize, run: &Run) -> Self {
        let net = &run.log.network;
        let zero = Metrics {
            time: 0.0,
            disagreement: 0.0,
            lyapunov: 0.0,
            rate_error: 0.0,
        };
        let initial = net.first().map_or(zero, Metrics::from);
        let last = net.last().map_or(zero, Metrics::from);
        let tail_from = scenario
            .summary
            .tail_from
            .unwrap_or(0.8 * scenario.duration);
        let reference = TrackingReference::of(scenario);
        let max_axis_error = max_rate_axis_error(
            reference.as_ref(),
            scenario.law.gains().omega_d,
            &run.log.agents,
            tail_from,
        );
        let tracking = reference
            .as_ref()
            .map(|r| tracking_errors(r, &run.log.agents, tail_from));
        let max_component_error = max_axis_error.iter().copied().fold(0.0, f64::max);
        let in_tail = || net.iter().filter(|s| s.time >= tail_from);
        let tail = Tail {
            from: tail_from,
            max_rate_error: in_tail().map(|s| s.rate_error).fold(0.0, f64::max),
            max_disagreement: in_tail().map(|s| s.disagreement).fold(0.0, f64::max),
            max_component_error,
            max_axis_error,
        };
        let settle = |tol: f64, f: fn(&NetworkSample) -> f64| -> Option<f64> {
            let mut t = None;
            for s in net.iter().rev() {
                if f(s) <= tol {
                    t = Some(s.time);
                } else {
                    break;
                }
            }
            t
        };
        let convergence = Convergence {
            rate_tolerance: scenario.summary.rate_tolerance,
            rate_time: settle(scenario.summary.rate_tolerance, |s| s.rate_error),
            disagreement_tolerance: scenario.summary.disagreement_tolerance,
            disagreement_time: settle(scenario.summary.disagreement_tolerance, |s| s.disagreement),
        };
        let checkpoints = scenario
            .summary
            .checkpoints
            .iter()
            .filter_map(|&t| net.iter().find(|s| s.time >= t - 1e-9).map(Metrics::from))
            .collect();
        let agents = run
            .log
            .agents
            .iter()
            .filter_map(|series| series.last())
            .map(|s| AgentFinal {
                agent: s.agent,
                omega: s.omega,
                attitude: s.attitude,
                estimates: s.estimates.clone(),
            })
            .collect();
        Self {
            scenario: scenario.name.clone(),
            law: law.to_owned(),
            seed: scenario.seed,
            step: scenario.step,
            duration: scenario.duration,
            interrupted: run.interrupted,
            counts: Counts {
                agents: run.log.agents.len(),
                edges,
                steps: run.steps,
                samples: net.len(),
                events: run.log.events.len(),
                missed_messages: run.missed_messages,
            },
            initial,
            last,
            max_disagreement: net.iter().map(|s| s.disagreement).fold(0.0, f64::max),
            max_lyapunov_increase: net
                .windows(2)
                .map(|w| w[1].lyapunov - w[0].lyapunov)
                .reduce(f64::max)
                .unwrap_or(0.0),
            tail,
            convergence,
            checkpoints,
            agents,
            tracking,
        }
    }

    /// The summary as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// Per body axis, the largest rate error over the agents' samples at `t ≥ tail_from`:
/// `|Ω_i − Ω_d,i|`, or `|e_ω,i|` (3.100) against the reference of a tracking run.
fn max_rate_axis_error(
    reference: Option<&TrackingReference>,
    omega_d: [f64; 3],
    agents: &[Vec<AgentSample>],
    tail_from: f64,
) -> [f64; 3] {
    let mut max = [0.0_f64; 3];
    for s in agents.iter().flatten().filter(|s| s.time >= tail_from) {
        let e: [f64; 3] = match reference {
            Some(r) => r.errors(s).1.into(),
            None => [0, 1, 2].map(|i| s.omega[i] - omega_d[i]),
        };
        for (m, e) in max.iter_mut().zip(e) {
            *m = m.max(e.abs());
        }
    }
    max
}

/// `e_R` (3.104) of every agent's samples against the reference.
fn tracking_errors(
    reference: &TrackingReference,
    agents: &[Vec<AgentSample>],
    tail_from: f64,
) -> TrackingErrors {
    let norm_at = |pick: fn(&[AgentSample]) -> Option<&AgentSample>| {
        agents
            .iter()
            .filter_map(|series| pick(series))
            .map(|s| reference.errors(s).0.norm())
            .fold(0.0, f64::max)
    };
    let mut tail_max = 0.0_f64;
    let mut axes = [0.0_f64; 3];
    for s in agents.iter().flatten().filter(|s| s.time >= tail_from) {
        let e_r = reference.errors(s).0;
        tail_max = tail_max.max(e_r.norm());
        for (m, e) in axes.iter_mut().zip(e_r.iter()) {
            *m = m.max(e.abs());
        }
    }
    TrackingErrors {
        initial_attitude_error: norm_at(<[AgentSample]>::first),
        final_attitude_error: norm_at(<[AgentSample]>::last),
        tail_max_attitude_error: tail_max,
        tail_max_attitude_axis_error: axes,
    }
}
