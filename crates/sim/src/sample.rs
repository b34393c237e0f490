//! What a run produces: one sample per agent and sampling instant, one network sample
//! per instant, and events. Every value is a named vector; the names come from the
//! agent kind's [`Layout`](crate::kinds::Layout).

/// One agent's state at one instant, as recorded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentSample {
    /// Index of the agent in the scenario.
    pub agent: u32,
    /// Simulation time \[s\].
    pub time: f64,
    /// The plant's state words (a rigid body: `q_w, q_x, q_y, q_z, omega_x, …`).
    pub state: Vec<f64>,
    /// The command applied at that instant (a rigid body: the torque `u`).
    pub command: Vec<f64>,
    /// The law's estimates (for example `Ĵ` row by row), empty if none.
    pub estimates: Vec<f64>,
}

/// Network-wide metrics at one instant, computed by the observer (never read by a law),
/// in the order of the kind's [`Layout::metrics`](crate::kinds::Layout::metrics).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NetworkSample {
    /// Simulation time \[s\].
    pub time: f64,
    /// One value per metric.
    pub values: Vec<f64>,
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

/// Everything a run produced, in memory: per-agent series and network series at the
/// sampling instants, and the events (time order). Collected only on request
/// ([`crate::runner::LogCollector`]): a run streams its samples to its hooks and keeps
/// none of them itself.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunLog {
    /// Per agent, its samples in time order (a killed agent's series ends early).
    pub agents: Vec<Vec<AgentSample>>,
    /// Network samples in time order.
    pub network: Vec<NetworkSample>,
    /// Events in time order.
    pub events: Vec<Event>,
}
