//! What a run produces per step: one sample per agent, one for the network, and events.
//!
//! The runner fills these; the recorder writes them to MCAP as they come and the
//! plots and summary read them back from a [`RunLog`].

/// One agent's state at one instant, as recorded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentSample {
    /// Index of the agent in the scenario.
    pub agent: u32,
    /// Simulation time \[s\].
    pub time: f64,
    /// Attitude as a unit quaternion `(w, x, y, z)`, `w ≥ 0`.
    pub attitude: [f64; 4],
    /// Body rate `Ω` \[rad/s\].
    pub omega: [f64; 3],
    /// Applied control torque `u` \[N·m\], body axes.
    pub torque: [f64; 3],
    /// The law's estimates, flattened (for example `Ĵ` row-major), empty if none.
    pub estimates: Vec<f64>,
}

/// Network-wide metrics at one instant, computed by the observer (never read by a law).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NetworkSample {
    /// Simulation time \[s\].
    pub time: f64,
    /// Attitude disagreement of the network (the law's potential, e.g. (3.46) or
    /// (3.177)); for a tracking law the attitude tracking error `Ψ` (3.101).
    pub disagreement: f64,
    /// Value of the law's Lyapunov function.
    pub lyapunov: f64,
    /// Largest `‖Ω_k − Ω_d‖` over the agents (tracking: `‖e_ω‖` (3.100)) \[rad/s\].
    pub rate_error: f64,
}

/// Something that happened during a run: a fault, a detected death, a rejected message.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Simulation time \[s\].
    pub time: f64,
    /// The agent concerned.
    pub agent: u32,
    /// Short machine-readable kind, e.g. `"agent_dead"`, `"message_rejected"`, `"topology_switch"`.
    pub kind: String,
    /// Human-readable detail.
    pub detail: String,
}

/// Everything a run produced, in memory: per-agent series and network series, sampled
/// at the recording interval.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunLog {
    /// Per agent, its samples in time order.
    pub agents: Vec<Vec<AgentSample>>,
    /// Network samples in time order.
    pub network: Vec<NetworkSample>,
    /// Events in time order.
    pub events: Vec<Event>,
}
