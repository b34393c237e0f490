//! Wire messages of formation agents: fixed-size, `Copy`, `#[repr(C)]`, the same bytes
//! whether they travel in-process or through shared memory.
//!
//! Three messages exist:
//! - [`StateMessage`]: what one agent broadcasts after each step: its kind's message
//!   words, with the kind's tag and layout version.
//! - [`StepCommand`]: what a supervisor tells the agent processes (start, stop).
//! - [`FaultNotice`]: what an agent reports about a fault it saw (a dead neighbour, a
//!   rejected message).
//!
//! With the feature `iceoryx2` every message derives iceoryx2's `ZeroCopySend` with a
//! versioned type name ([`StateMessage::TYPE_NAME`], ...): a sender and a receiver built
//! from different layouts refuse to connect instead of reading garbage. Bump the
//! version suffix whenever a layout changes; the layout tests pin size, alignment and
//! field offsets.
//!
//! # Examples
//! ```
//! use formation_wire::StateMessage;
//! let msg = StateMessage { agent: 3, step: 7, sequence: 8, len: 7, ..StateMessage::default() };
//! assert_eq!(core::mem::size_of::<StateMessage>(), 304);
//! assert_eq!(msg.payload().map(<[f64]>::len), Some(7));
//! ```
#![no_std]
#![cfg_attr(not(feature = "iceoryx2"), forbid(unsafe_code))]

// The `ZeroCopySend` derive expands to an `unsafe impl` (the layout promise); the lint
// is allowed for the module holding the derives only, which contains no hand-written
// unsafe code.
#[cfg_attr(feature = "iceoryx2", allow(unsafe_code))]
mod messages;

pub use messages::*;

/// The README's examples, run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
