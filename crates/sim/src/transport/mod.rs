//! How agents exchange their messages.
//!
//! One [`Transport`] endpoint belongs to one agent: it publishes that agent's message
//! and reads the messages of its neighbours. The per-agent loop
//! ([`crate::agent::AgentRunner`]) drives its endpoint through the same sequence every
//! step `k = 1, 2, …`:
//!
//! 1. [`Transport::barrier`]`(k − 1)`: wait until every live neighbour has published
//!    exchange `k − 1` (exchange 0 carries the initial states);
//! 2. [`Transport::receive`]`(j, k − 1)` for each neighbour `j`: the messages of the
//!    *previous* exchange, held constant over the step (zero-order hold);
//! 3. law and integration of the agent's own state over the step;
//! 4. [`Transport::publish`] of exchange `k`.
//!
//! Because a law only ever sees exchange `k − 1` while computing step `k`, the result
//! does not depend on which agent runs first, on threads, or on processes: an
//! in-process transport and a shared-memory one give bit-identical runs.
//!
//! An implementation must therefore hold, per sender, at least its last **two**
//! exchanges: a fast neighbour may already have published `k` while a slow agent still
//! reads that neighbour's `k − 1` (it cannot get further ahead, because its own barrier
//! for `k` waits for the slow agent's exchange `k`).
//!
//! Endpoints are `Send`: one thread per agent, or one process per agent with a
//! shared-memory implementation, each owning only its own endpoint.

pub mod faults;
pub mod inproc;
pub mod validate;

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

    /// The message of `neighbor` that this agent uses for the step following
    /// [`Transport::barrier`]`(step)`: in lockstep, the one `neighbor` published for
    /// exchange `step` (an older one if a fault delays the link), never a newer one —
    /// so a neighbour running ahead cannot leak its newer state into this agent's
    /// step. `None` if nothing usable has arrived (or the neighbour is dead).
    ///
    /// The default returns [`Transport::latest`], which is right for implementations
    /// whose `latest` already holds back messages newer than the last completed
    /// barrier (the shared-memory transport does). An implementation whose `latest` is
    /// simply the newest message must override this and keep, per sender, at least
    /// its last two exchanges (see the module docs), as the in-process one does.
    ///
    /// # Errors
    /// [`TransportError`] when the middleware fails.
    fn receive(
        &mut self,
        neighbor: u32,
        step: u64,
    ) -> Result<Option<StateMessage>, TransportError> {
        let _ = step;
        self.latest(neighbor)
    }

    /// [`Transport::receive`], handing the message to `read` in place instead of
    /// returning a copy; returns whether there was one. The default calls `receive`;
    /// an implementation that holds its messages in memory overrides it to save the
    /// copies (a law reads a few words of each message, several times a step).
    ///
    /// # Errors
    /// As [`Transport::receive`].
    fn receive_with(
        &mut self,
        neighbor: u32,
        step: u64,
        read: &mut dyn FnMut(&StateMessage),
    ) -> Result<bool, TransportError> {
        Ok(self.receive(neighbor, step)?.map(|m| read(&m)).is_some())
    }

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

    /// Stops this agent for good (its scenario kill): it publishes nothing more, and
    /// its neighbours see it gone. The default does nothing (an endpoint whose agent
    /// stops by leaving: a thread or a process).
    fn die(&mut self) {}

    /// Messages lost so far to the scenario's drop faults on this agent's incoming
    /// links (0 for an endpoint without faults).
    fn dropped_total(&self) -> u64 {
        0
    }
}
