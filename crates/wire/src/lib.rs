//! Wire messages of formation agents: fixed-size, `Copy`, `#[repr(C)]`, the same bytes
//! whether they travel in-process or through shared memory.
#![no_std]
#![forbid(unsafe_code)]

/// Capacity of [`StateMessage::payload`]: law-specific data (adaptive estimates,
/// positions, consensus estimates) in `f64` words.
pub const PAYLOAD_LEN: usize = 24;

/// What one agent broadcasts after each step: its state, stamped.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateMessage {
    /// Index of the sending agent in the scenario.
    pub agent: u32,
    /// Number of meaningful words in [`StateMessage::payload`].
    pub payload_len: u32,
    /// Step index of the exchange this message belongs to.
    pub step: u64,
    /// Sequence number, strictly increasing per sender.
    pub sequence: u64,
    /// Simulation time of the state [s].
    pub time: f64,
    /// Attitude as a unit quaternion `(w, x, y, z)`.
    pub attitude: [f64; 4],
    /// Body rate `Ω` [rad/s].
    pub omega: [f64; 3],
    /// Law-specific data, the first `payload_len` words meaningful.
    pub payload: [f64; PAYLOAD_LEN],
}

impl Default for StateMessage {
    fn default() -> Self {
        Self {
            agent: 0,
            payload_len: 0,
            step: 0,
            sequence: 0,
            time: 0.0,
            attitude: [1.0, 0.0, 0.0, 0.0],
            omega: [0.0; 3],
            payload: [0.0; PAYLOAD_LEN],
        }
    }
}
