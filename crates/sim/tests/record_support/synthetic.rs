//! A synthetic run for the recording and plot tests: three rigid bodies of an adaptive
//! law spinning up to a common rate about `z`, their disagreement decaying, in the words
//! of the kind `rigid_body` (state `q, Ω`, command `u`, estimates `Ĵ`).

use formation_sim::Scenario;
use formation_sim::kinds::Layout;
use formation_sim::plot::PlotBuffer;
use formation_sim::sample::{AgentSample, Event, NetworkSample, RunLog};

/// Agents in [`synthetic_log`].
pub const AGENTS: u32 = 3;
/// Samples per series in [`synthetic_log`].
pub const SAMPLES: u32 = 100;
/// Sample interval of [`synthetic_log`] \[s\].
pub const DT: f64 = 0.05;

/// The scenario whose kind names the words of [`synthetic_log`]: [`AGENTS`] rigid bodies
/// under (3.67)+(3.73), whose estimates are `J_hat_11 … J_hat_33`.
pub const SCENARIO: &str = r#"
name = "synthetic"
description = "Three rigid bodies spinning up to a common rate (recording and plot tests)"
duration = 4.95
step = 0.05
[agents]
kind = "rigid_body"
count = 3
inertia = { kind = "principal", values = [1.0, 1.5, 2.0] }
[graph]
kind = "line"
[law]
kind = "optimal_norm_adaptive"
mu = 5.0
alpha = 1.0
"#;

/// The scenario of [`SCENARIO`].
#[allow(clippy::expect_used, reason = "a test helper may fail loudly")]
pub fn synthetic_scenario() -> Scenario {
    Scenario::from_toml(SCENARIO).expect("the synthetic scenario is valid")
}

/// The kind's layout: the names of the words and metrics, the figure's panels.
pub fn synthetic_layout() -> Layout {
    synthetic_scenario().kind().layout().clone()
}

/// The words of [`synthetic_log`] ready to plot.
pub fn synthetic_plot(log: &RunLog) -> PlotBuffer {
    PlotBuffer::from_log(&synthetic_layout(), log)
}

/// Estimates per agent (`Ĵ` row by row).
pub const ESTIMATES: usize = 9;

/// Agent `k`'s sample number `i` (at `i · DT`).
pub fn agent_sample(k: u32, i: u32) -> AgentSample {
    let t = f64::from(i) * DT;
    let kf = f64::from(k);
    let decay = (-0.6 * t).exp();
    let angle = 0.4 * t + (1.0 + kf) * 0.5 * decay;
    let (s, c) = (0.5 * angle).sin_cos();
    let axis = [0.3 * kf, 0.2, 1.0];
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    AgentSample {
        agent: k,
        time: t,
        state: vec![
            c,
            s * axis[0] / n,
            s * axis[1] / n,
            s * axis[2] / n,
            (0.8 - 0.3 * kf) * decay * (2.0 * t).cos(),
            (0.2 * kf - 0.4) * decay * (1.5 * t + kf).sin(),
            1.0 + (0.5 - 0.4 * kf) * decay,
        ],
        command: vec![-0.1 * kf * decay, 0.05 * decay, 0.2 * decay],
        estimates: (0..ESTIMATES)
            .map(|e| {
                let diagonal = if e % 4 == 0 { 1.0 } else { 0.0 };
                diagonal + 0.1 * f64::from(u32::try_from(e).unwrap_or(0)) * kf * decay
            })
            .collect(),
    }
}

/// The network sample number `i` (at `i · DT`), in the layout's metric order.
pub fn network_sample(i: u32) -> NetworkSample {
    let t = f64::from(i) * DT;
    let decay = (-0.6 * t).exp();
    let values = synthetic_layout()
        .metric_names()
        .iter()
        .map(|name| match name.as_str() {
            "disagreement" => 2.5 * (-0.8 * t).exp(),
            "lyapunov" => 4.0 * (-0.5 * t).exp() + 0.01,
            "rate_error" => 0.9 * decay,
            "rate_error_x" => 0.6 * decay,
            "rate_error_y" => 0.4 * decay,
            "rate_error_z" => 0.5 * decay,
            _ => 0.0,
        })
        .collect();
    NetworkSample { time: t, values }
}

/// `samples` samples per agent, every [`DT`], with `agents` agents, and two events.
pub fn synthetic_log_sized(agents: u32, samples: u32) -> RunLog {
    let agent_series = (0..agents)
        .map(|k| (0..samples).map(|i| agent_sample(k, i)).collect())
        .collect();
    let network = (0..samples).map(network_sample).collect();
    let events = vec![
        Event {
            time: 1.0,
            agent: 1,
            kind: "message_rejected".to_owned(),
            detail: "stale sequence number".to_owned(),
        },
        Event {
            time: 2.5,
            agent: 2,
            kind: "topology_switch".to_owned(),
            detail: "edge (1, 2) dropped".to_owned(),
        },
    ];
    RunLog {
        agents: agent_series,
        network,
        events,
    }
}

/// [`AGENTS`] agents, [`SAMPLES`] samples each.
pub fn synthetic_log() -> RunLog {
    synthetic_log_sized(AGENTS, SAMPLES)
}
