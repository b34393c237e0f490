//! Scenarios, the deterministic runner, transports, recordings and plots.
pub mod plot;
pub mod record;
pub mod sample;
pub mod transport;
