//! Validation of neighbour messages before they can reach a law.
//!
//! A message from shared memory is only bytes someone else wrote: a crashed, buggy or
//! hostile neighbour can write anything. [`validate`] is the single gate every
//! message received over shared memory passes; a rejected message is counted and
//! recorded, never stored. The agent itself refuses a message of another kind, another
//! schema version or another length over every transport ([`Rejection::WrongKind`],
//! [`Rejection::WrongSchema`], [`Rejection::Length`]), and a message with a non-finite
//! word or outside its kind's envelope of the scenario ([`Rejection::Envelope`],
//! [`crate::kinds::Envelope`]): finite garbage never reaches a law either.

use formation_wire::{StateMessage, WORDS};

use crate::kinds::{Breach, MessageSchema};

/// Why a message was rejected.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Rejection {
    /// The message claims another sender than the link it arrived on.
    WrongSender {
        /// The agent the link belongs to.
        expected: u32,
        /// The value of `agent` in the message.
        got: u32,
    },
    /// The message is of another agent kind.
    WrongKind {
        /// The receiver's kind tag.
        expected: u32,
        /// The message's.
        got: u32,
    },
    /// The message's layout is of another version of the kind.
    WrongSchema {
        /// The receiver's version.
        expected: u32,
        /// The message's.
        got: u32,
    },
    /// `len` is not the kind's message length (or exceeds the capacity).
    Length {
        /// The kind's length.
        expected: u32,
        /// The value of `len` in the message.
        got: u32,
    },
    /// A field holds NaN or an infinity.
    NonFinite {
        /// The name of the field.
        field: &'static str,
    },
    /// The words break the kind's own check (for an attitude: not a unit quaternion).
    Content {
        /// The kind's reason.
        reason: &'static str,
    },
    /// The sequence number does not increase.
    StaleSequence {
        /// The sequence number of the message.
        got: u64,
        /// The last accepted sequence number of the sender.
        last: u64,
    },
    /// The step index lies further ahead than a neighbour can be.
    FutureStep {
        /// The step of the message.
        got: u64,
        /// The largest step accepted.
        max: u64,
    },
    /// A word lies outside the kind's envelope of the scenario (a rate far beyond any
    /// agent's, a position out of reach, a jump no vehicle can make).
    Envelope(Breach),
}

impl Rejection {
    /// A stable numeric reason code (carried in `FaultNotice::detail`).
    pub const fn code(&self) -> u32 {
        match self {
            Self::WrongSender { .. } => 1,
            Self::Length { .. } => 2,
            Self::NonFinite { .. } => 3,
            Self::Content { .. } => 4,
            Self::StaleSequence { .. } => 5,
            Self::FutureStep { .. } => 6,
            Self::WrongKind { .. } => 7,
            Self::WrongSchema { .. } => 8,
            Self::Envelope(_) => 9,
        }
    }

    /// A short machine-readable name of the reason.
    pub const fn kind(&self) -> &'static str {
        match self {
            Self::WrongSender { .. } => "wrong_sender",
            Self::Length { .. } => "length",
            Self::NonFinite { .. } => "non_finite",
            Self::Content { .. } => "content",
            Self::StaleSequence { .. } => "stale_sequence",
            Self::FutureStep { .. } => "future_step",
            Self::WrongKind { .. } => "wrong_kind",
            Self::WrongSchema { .. } => "wrong_schema",
            Self::Envelope(_) => "envelope",
        }
    }
}

impl core::fmt::Display for Rejection {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::WrongSender { expected, got } => {
                write!(f, "agent = {got}, but the link belongs to agent {expected}")
            }
            Self::WrongKind { expected, got } => {
                write!(f, "kind = {got}, but this agent's kind is {expected}")
            }
            Self::WrongSchema { expected, got } => {
                write!(f, "schema = {got}, but this agent reads version {expected}")
            }
            Self::Length { expected, got } => {
                write!(
                    f,
                    "len = {got}, the kind's messages have {expected} words (capacity {WORDS})"
                )
            }
            Self::NonFinite { field } => write!(f, "{field} is not finite"),
            Self::Content { reason } => f.write_str(reason),
            Self::StaleSequence { got, last } => write!(
                f,
                "sequence = {got} does not exceed the last accepted sequence {last}"
            ),
            Self::FutureStep { got, max } => {
                write!(
                    f,
                    "step = {got} lies beyond the largest acceptable step {max}"
                )
            }
            Self::Envelope(breach) => write!(f, "{breach}"),
        }
    }
}

impl core::error::Error for Rejection {}

/// What the receiver knows when it checks a message.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Expectation {
    /// The agent the link belongs to.
    pub sender: u32,
    /// The last accepted sequence number of the sender, `None` before the first.
    pub last_sequence: Option<u64>,
    /// The largest step index a neighbour can legitimately be at.
    pub max_step: u64,
    /// The kind's message layout and content check.
    pub schema: MessageSchema,
}

/// Checks one received message; `Ok` means it may reach a law.
///
/// The checks, in order: the sender matches the link; kind, schema version and length
/// are the receiver's kind's; every float (time, the meaningful words) is finite; the
/// words pass the kind's own check; the sequence number is strictly larger than the
/// last accepted one; the step is not beyond `expect.max_step`.
///
/// # Errors
/// The first [`Rejection`] found.
///
/// # Examples
/// ```
/// use formation_sim::kinds::{MessageSchema, any_content};
/// use formation_sim::transport::validate::{validate, Expectation, Rejection};
/// use formation_wire::StateMessage;
/// let schema = MessageSchema { kind: 1, version: 1, len: 3, check: any_content };
/// let expect = Expectation { sender: 2, last_sequence: Some(4), max_step: 10, schema };
/// let good = StateMessage { agent: 2, kind: 1, schema: 1, len: 3, sequence: 5, step: 5, ..StateMessage::default() };
/// assert_eq!(validate(&good, &expect), Ok(()));
/// let nan = StateMessage { time: f64::NAN, ..good };
/// assert_eq!(validate(&nan, &expect), Err(Rejection::NonFinite { field: "time" }));
/// ```
pub fn validate(msg: &StateMessage, expect: &Expectation) -> Result<(), Rejection> {
    if msg.agent != expect.sender {
        return Err(Rejection::WrongSender {
            expected: expect.sender,
            got: msg.agent,
        });
    }
    let schema = &expect.schema;
    if msg.kind != schema.kind {
        return Err(Rejection::WrongKind {
            expected: schema.kind,
            got: msg.kind,
        });
    }
    if msg.schema != schema.version {
        return Err(Rejection::WrongSchema {
            expected: schema.version,
            got: msg.schema,
        });
    }
    let words = match msg.payload() {
        Some(w) if msg.len == schema.len => w,
        _ => {
            return Err(Rejection::Length {
                expected: schema.len,
                got: msg.len,
            });
        }
    };
    if !msg.time.is_finite() {
        return Err(Rejection::NonFinite { field: "time" });
    }
    if !words.iter().all(|x| x.is_finite()) {
        return Err(Rejection::NonFinite { field: "words" });
    }
    (schema.check)(words).map_err(|reason| Rejection::Content { reason })?;
    if let Some(last) = expect.last_sequence
        && msg.sequence <= last
    {
        return Err(Rejection::StaleSequence {
            got: msg.sequence,
            last,
        });
    }
    if msg.step > expect.max_step {
        return Err(Rejection::FutureStep {
            got: msg.step,
            max: expect.max_step,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_first_four(w: &[f64]) -> Result<(), &'static str> {
        let n = w.iter().take(4).map(|x| x * x).sum::<f64>().sqrt();
        if (n - 1.0).abs() <= 1e-6 {
            Ok(())
        } else {
            Err("not a unit quaternion")
        }
    }

    fn good() -> (StateMessage, Expectation) {
        let mut msg = StateMessage {
            agent: 3,
            kind: 1,
            schema: 1,
            len: 7,
            step: 7,
            sequence: 8,
            time: 0.7,
            ..StateMessage::default()
        };
        msg.words[..7].copy_from_slice(&[0.5, 0.5, 0.5, 0.5, 0.1, 0.2, 0.3]);
        let expect = Expectation {
            sender: 3,
            last_sequence: Some(7),
            max_step: 8,
            schema: MessageSchema {
                kind: 1,
                version: 1,
                len: 7,
                check: unit_first_four,
            },
        };
        (msg, expect)
    }

    #[test]
    fn a_well_formed_message_passes() {
        let (msg, expect) = good();
        assert_eq!(validate(&msg, &expect), Ok(()));
        let first = Expectation {
            last_sequence: None,
            ..expect
        };
        assert_eq!(validate(&msg, &first), Ok(()));
    }

    #[test]
    fn every_non_finite_field_is_rejected() {
        let (msg, expect) = good();
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let m = StateMessage { time: bad, ..msg };
            assert_eq!(
                validate(&m, &expect),
                Err(Rejection::NonFinite { field: "time" })
            );
            for i in 0..7 {
                let mut m = msg;
                m.words[i] = bad;
                assert_eq!(
                    validate(&m, &expect),
                    Err(Rejection::NonFinite { field: "words" })
                );
            }
        }
    }

    #[test]
    fn garbage_beyond_len_is_ignored() {
        let (mut msg, expect) = good();
        msg.words[9] = f64::NAN;
        assert_eq!(validate(&msg, &expect), Ok(()));
    }

    #[test]
    fn the_kinds_own_check_rejects_a_non_unit_quaternion() {
        let (mut msg, expect) = good();
        msg.words[..4].copy_from_slice(&[1.0, 1.0, 0.0, 0.0]);
        assert_eq!(
            validate(&msg, &expect),
            Err(Rejection::Content {
                reason: "not a unit quaternion"
            })
        );
    }

    #[test]
    fn another_kind_schema_or_length_is_rejected() {
        let (msg, expect) = good();
        let m = StateMessage { kind: 2, ..msg };
        assert_eq!(
            validate(&m, &expect),
            Err(Rejection::WrongKind {
                expected: 1,
                got: 2
            })
        );
        let m = StateMessage { schema: 9, ..msg };
        assert_eq!(
            validate(&m, &expect),
            Err(Rejection::WrongSchema {
                expected: 1,
                got: 9
            })
        );
        for len in [6, 8, u32::MAX] {
            let m = StateMessage { len, ..msg };
            assert_eq!(
                validate(&m, &expect),
                Err(Rejection::Length {
                    expected: 7,
                    got: len
                })
            );
        }
    }

    #[test]
    fn stale_and_repeated_sequences_are_rejected() {
        let (msg, expect) = good();
        for seq in [0, 6, 7] {
            let m = StateMessage {
                sequence: seq,
                ..msg
            };
            assert_eq!(
                validate(&m, &expect),
                Err(Rejection::StaleSequence { got: seq, last: 7 })
            );
        }
    }

    #[test]
    fn a_step_from_the_future_is_rejected() {
        let (msg, expect) = good();
        let m = StateMessage { step: 9, ..msg };
        assert_eq!(
            validate(&m, &expect),
            Err(Rejection::FutureStep { got: 9, max: 8 })
        );
    }

    #[test]
    fn a_wrong_sender_is_rejected() {
        let (msg, expect) = good();
        let m = StateMessage { agent: 4, ..msg };
        assert_eq!(
            validate(&m, &expect),
            Err(Rejection::WrongSender {
                expected: 3,
                got: 4
            })
        );
    }

    #[test]
    fn codes_and_messages_are_distinct() {
        let all = [
            Rejection::WrongSender {
                expected: 1,
                got: 2,
            },
            Rejection::Length {
                expected: 7,
                got: 99,
            },
            Rejection::NonFinite { field: "time" },
            Rejection::Content { reason: "bad" },
            Rejection::StaleSequence { got: 1, last: 1 },
            Rejection::FutureStep { got: 9, max: 8 },
            Rejection::WrongKind {
                expected: 1,
                got: 2,
            },
            Rejection::WrongSchema {
                expected: 1,
                got: 2,
            },
            Rejection::Envelope(Breach::Magnitude {
                word: 4,
                value: 1e6,
                bound: 100.0,
            }),
        ];
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                assert_ne!(a.code(), b.code());
                assert_ne!(a.kind(), b.kind());
            }
            assert!(!a.to_string().is_empty());
        }
    }
}
