//! What an endpoint counts: its waits and, per neighbour, the messages it took and refused.

/// How often an endpoint blocked in a barrier.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WaitStats {
    /// Blocking waits on the wake event.
    pub waits: u64,
    /// Blocking waits that ended by their timeout, not by a notification.
    pub timeouts: u64,
    /// Node-list lookups (liveness checks).
    pub liveness_checks: u64,
}

/// Per-neighbour counters of an endpoint.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Messages accepted.
    pub accepted: u64,
    /// Messages rejected by validation.
    pub rejected: u64,
}
