//! Scenarios, the deterministic runner, transports, recordings and plots.
pub mod sample;
pub mod supervisor;
pub mod transport;
