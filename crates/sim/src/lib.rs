//! Scenarios, the deterministic runner, transports, recordings and plots.
//!
//! A run: a [`scenario::Scenario`] (TOML, validated, its agent [`kinds`] built) → a
//! [`runner::Runner`] that builds one [`agent::AgentRunner`] per agent (its own
//! scenario slice + one [`transport::Transport`] endpoint) and steps them in lockstep
//! → the agents' samples, the observer's network metrics and the events, streamed to
//! the run's hooks ([`runner::RunHooks`]): the [`record::Recorder`] (MCAP), the
//! [`summary::SummaryBuilder`] (JSON), the [`plot::PlotBuffer`] (PNG/SVG).
//! [`session::Session`] is that whole flow, for the command line and Python alike.
#![deny(missing_docs)]

pub mod agent;
pub mod assemble;
pub mod error;
pub mod export;
pub mod kinds;
pub mod number;
pub mod output;
pub mod plot;
pub mod record;
pub mod runner;
pub mod sample;
pub mod scenario;
pub mod session;
pub mod stepping;
pub mod stop;
pub mod summary;
pub mod supervisor;
pub mod sweep;
pub mod table;
pub mod transport;

pub use error::{ScenarioError, SimError};
pub use formation_consensus::graph;
pub use runner::{Run, RunHooks, Runner};
pub use scenario::Scenario;
pub use session::{Exchange, Session};
pub use summary::Summary;

/// The README's examples, run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
