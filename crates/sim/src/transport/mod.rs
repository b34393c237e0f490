//! How agents exchange their messages.
//!
//! One [`Transport`] endpoint belongs to one agent: it publishes that agent's message
//! and reads the latest messages of its neighbours. The runner drives every endpoint
//! through the same sequence each step (read neighbours of the previous exchange →
//! law → integrate own state → publish → barrier), so an in-process transport and a
//! shared-memory one produce bit-identical runs in lockstep.

use formation_wire::StateMessage;

#[cfg(feature = "iceoryx2")]
pub mod iceoryx2;

/// A transport failure.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TransportError {
    /// The underlying middleware failed.
    #[error("transport: {0}")]
    Backend(String),
    /// A lockstep barrier did not complete within its deadline.
    #[error("barrier for step {step} timed out waiting for agent(s) {missing:?}")]
    BarrierTimeout {
        /// The exchange that did not complete.
        step: u64,
        /// The agents whose message did not arrive.
        missing: Vec<u32>,
    },
}

/// One agent's link to the network.
pub trait Transport: Send {
    /// The agent this endpoint belongs to.
    fn agent(&self) -> u32;

    /// Broadcasts this agent's message for the exchange `msg.step`.
    ///
    /// # Errors
    /// [`TransportError`] when the message cannot be sent.
    fn publish(&mut self, msg: &StateMessage) -> Result<(), TransportError>;

    /// The latest message received from `neighbor`, or `None` if none has arrived
    /// (or the neighbour is known dead).
    ///
    /// # Errors
    /// [`TransportError`] when the middleware fails.
    fn latest(&mut self, neighbor: u32) -> Result<Option<StateMessage>, TransportError>;

    /// Lockstep: returns once every live neighbour has published exchange `step`.
    ///
    /// # Errors
    /// [`TransportError::BarrierTimeout`] if a neighbour stays silent past the deadline.
    fn barrier(&mut self, step: u64) -> Result<(), TransportError>;

    /// Whether `neighbor` is believed alive.
    fn is_alive(&self, neighbor: u32) -> bool;

    /// Events the endpoint saw since the last call (rejected messages, neighbours
    /// declared dead), oldest first, for the recording. Endpoints that see none keep
    /// the default, which returns nothing.
    fn take_events(&mut self) -> Vec<crate::sample::Event> {
        Vec::new()
    }
}
