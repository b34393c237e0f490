//! A synthetic run for the recording and plot tests: three agents spinning up to a
//! common rate about `z`, their disagreement decaying.

use formation_sim::record::AgentChannel;
use formation_sim::sample::{AgentSample, Event, NetworkSample, RunLog};

/// Agents in [`synthetic_log`].
pub const AGENTS: u32 = 3;
/// Samples per series in [`synthetic_log`].
pub const SAMPLES: u32 = 100;
/// Sample interval of [`synthetic_log`] \[s\].
pub const DT: f64 = 0.05;

/// Agent `k` has `k + 1` estimates, except agent 0, which has none.
pub fn estimate_count(agent: u32) -> usize {
    if agent == 0 { 0 } else { agent as usize + 1 }
}

/// The declarations matching [`synthetic_log`].
pub fn synthetic_agents() -> Vec<AgentChannel> {
    (0..AGENTS)
        .map(|k| {
            AgentChannel::new(format!("craft {k}"))
                .with_estimates((0..estimate_count(k)).map(|i| format!("J_hat_{i}")))
        })
        .collect()
}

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
        attitude: [c, s * axis[0] / n, s * axis[1] / n, s * axis[2] / n],
        omega: [
            (0.8 - 0.3 * kf) * decay * (2.0 * t).cos(),
            (0.2 * kf - 0.4) * decay * (1.5 * t + kf).sin(),
            1.0 + (0.5 - 0.4 * kf) * decay,
        ],
        torque: [-0.1 * kf * decay, 0.05 * decay, 0.2 * decay],
        estimates: (0..estimate_count(k))
            .map(|e| 1.0 + 0.1 * f64::from(u32::try_from(e).unwrap_or(0)) * decay)
            .collect(),
    }
}

/// The network sample number `i` (at `i · DT`).
pub fn network_sample(i: u32) -> NetworkSample {
    let t = f64::from(i) * DT;
    NetworkSample {
        time: t,
        disagreement: 2.5 * (-0.8 * t).exp(),
        lyapunov: 4.0 * (-0.5 * t).exp() + 0.01,
        rate_error: 0.9 * (-0.6 * t).exp(),
    }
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
