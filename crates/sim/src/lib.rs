//! Scenarios, the deterministic runner, transports, recordings and plots.
//!
//! A run: a [`scenario::Scenario`] (TOML, validated) → a [`runner::Runner`] that builds
//! one [`agent::AgentRunner`] per agent (its own scenario slice + one
//! [`transport::Transport`] endpoint) and steps them in lockstep → a
//! [`sample::RunLog`] of samples and network metrics from the observer →
//! a [`summary::Summary`] (JSON), a recording and plots.
#![deny(missing_docs)]

pub mod agent;
pub use formation_consensus::graph;
pub mod error;
pub mod laws;
pub mod plot;
pub mod record;
pub mod runner;
pub mod sample;
pub mod scenario;
pub mod summary;
pub mod supervisor;
pub mod tracking;
pub mod transport;

pub use error::{ScenarioError, SimError};
pub use runner::{Run, RunHooks, Runner};
pub use scenario::Scenario;
pub use summary::Summary;
