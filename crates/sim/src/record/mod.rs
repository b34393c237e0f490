//! MCAP recordings of a run, readable by Foxglove and the `mcap` readers.
//!
//! [`RunHooks`]: crate::runner::RunHooks
//!
//! A [`Recorder`] writes, as the run produces them (it is the run's [`RunHooks`]):
//!
//! | topic | schema | one message per |
//! |---|---|---|
//! | `/agent_<k>/state` | `formation.AgentState` | agent and sample: its state, command and estimates, by name |
//! | `/network` | `formation.NetworkMetrics` | sample: the kind's metrics, by name |
//! | `/events` | `formation.Event` | event |
//! | `/tf` | `foxglove.FrameTransform` | agent and sample: frame `agent_<k>` in `world`, placed by its kind |
//! | `/log` | `foxglove.Log` | event, as a warning line for Foxglove's log panel |
//!
//! Messages are JSON (`message_encoding = "json"`) with their JSON schema embedded
//! (`schema encoding = "jsonschema"`). The log time and publish time of a message are the
//! simulation time in nanoseconds; the exact simulation time \[s\] is also in its `time`
//! field. Each state channel's metadata holds the agent's index (`agent`), its name
//! (`name`), the kind (`kind`) and the names of its words in order (`state_names`,
//! `command_names`, `estimate_names`, JSON arrays); the network channel's, the metric
//! names (`metric_names`).
//!
//! The file is finished (summary, indexes, statistics) by [`Recorder::finish`] or, if
//! that is never called, when the recorder is dropped — also while unwinding from a
//! panic or after an early stop on Ctrl-C (see [`interrupt_flag`]).
//!
//! [`read`] turns a recording back into a [`RunLog`](crate::sample::RunLog); [`recover`]
//! rewrites a recording cut short (a killed process, a power loss) into a finished one.
//!
//! # Examples
//! ```
//! use formation_sim::record::{self, RecordOptions, Recorder};
//! use formation_sim::runner::Runner;
//! use formation_sim::scenario::{Scenario, bundled};
//!
//! let mut scenario = Scenario::from_toml(bundled("tree13").unwrap())?;
//! scenario.duration = 0.1;
//! let runner = Runner::new(scenario)?;
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("run.mcap");
//! let mut recorder = Recorder::for_scenario(&path, runner.scenario(), &RecordOptions::default())?;
//! let outcome = runner.run(&mut recorder)?;
//! let stats = recorder.finish()?;
//! assert_eq!(stats.network, outcome.instants);
//!
//! let log = record::read(&path)?;
//! assert_eq!(log.agents.len(), 13);
//! assert_eq!(log.network.len() as u64, outcome.instants);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod interrupt;
mod message;
mod read;
mod recorder;
mod recover;

pub use error::{RecordError, RecordErrorKind, Result};
pub use interrupt::interrupt_flag;
pub use message::{
    AGENT_STATE_SCHEMA, EVENT_SCHEMA, FRAME_TRANSFORM_SCHEMA, LOG_SCHEMA, NETWORK_SCHEMA,
};
pub use read::{Recording, read, read_recording};
pub use recorder::{
    Compression, PoseFn, RecordLayout, RecordOptions, RecordStats, Recorder, write,
};
pub use recover::{Recovered, recover};

/// Topic of the network metrics.
pub const NETWORK_TOPIC: &str = "/network";
/// Topic of the events.
pub const EVENTS_TOPIC: &str = "/events";
/// Topic of the events as Foxglove log lines.
pub const LOG_TOPIC: &str = "/log";
/// Topic of the frame transforms.
pub const TF_TOPIC: &str = "/tf";
/// Name of the fixed frame the agents' frames hang from.
pub const WORLD_FRAME: &str = "world";

/// Topic of agent `k`'s state: `/agent_<k>/state`.
pub fn agent_topic(agent: u32) -> String {
    format!("/agent_{agent}/state")
}

/// Name of agent `k`'s frame: `agent_<k>`.
pub fn agent_frame(agent: u32) -> String {
    format!("agent_{agent}")
}
