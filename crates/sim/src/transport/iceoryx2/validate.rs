//! Validation of neighbour messages before they can reach a law.
//!
//! A message from shared memory is only bytes someone else wrote: a crashed, buggy or
//! hostile neighbour can write anything. [`validate`] is the single gate every received
//! [`StateMessage`] passes; a rejected message is counted and recorded, never stored.

use formation_wire::{PAYLOAD_LEN, StateMessage};

/// How far `‖q‖` may be from 1 before a quaternion is rejected. Generous compared with
/// rounding (≈ 1e-15 per step) but far below any meaningful attitude error.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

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
    /// `payload_len` exceeds the payload capacity.
    PayloadLength {
        /// The value of `payload_len` in the message.
        got: u32,
    },
    /// A field holds NaN or an infinity.
    NonFinite {
        /// The name of the field.
        field: &'static str,
    },
    /// The attitude quaternion is not of unit norm.
    QuaternionNorm {
        /// `‖q‖` of the message.
        norm: f64,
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
}

impl Rejection {
    /// A stable numeric reason code (carried in `FaultNotice::detail`).
    pub const fn code(&self) -> u32 {
        match self {
            Self::WrongSender { .. } => 1,
            Self::PayloadLength { .. } => 2,
            Self::NonFinite { .. } => 3,
            Self::QuaternionNorm { .. } => 4,
            Self::StaleSequence { .. } => 5,
            Self::FutureStep { .. } => 6,
        }
    }

    /// A short machine-readable name of the reason.
    pub const fn kind(&self) -> &'static str {
        match self {
            Self::WrongSender { .. } => "wrong_sender",
            Self::PayloadLength { .. } => "payload_length",
            Self::NonFinite { .. } => "non_finite",
            Self::QuaternionNorm { .. } => "quaternion_norm",
            Self::StaleSequence { .. } => "stale_sequence",
            Self::FutureStep { .. } => "future_step",
        }
    }
}

impl core::fmt::Display for Rejection {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::WrongSender { expected, got } => {
                write!(f, "agent = {got}, but the link belongs to agent {expected}")
            }
            Self::PayloadLength { got } => {
                write!(f, "payload_len = {got} exceeds the capacity {PAYLOAD_LEN}")
            }
            Self::NonFinite { field } => write!(f, "{field} is not finite"),
            Self::QuaternionNorm { norm } => write!(
                f,
                "attitude has norm {norm}, more than {QUATERNION_NORM_TOLERANCE} from 1"
            ),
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
        }
    }
}

impl core::error::Error for Rejection {}

/// What the receiver knows when it checks a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Expectation {
    /// The agent the link belongs to.
    pub sender: u32,
    /// The last accepted sequence number of the sender, `None` before the first.
    pub last_sequence: Option<u64>,
    /// The largest step index a neighbour can legitimately be at.
    pub max_step: u64,
}

/// Checks one received message; `Ok` means it may reach a law.
///
/// The checks, in order: the sender matches the link, `payload_len` fits, every float
/// (time, attitude, rate, the meaningful payload words) is finite, the attitude is a
/// unit quaternion within [`QUATERNION_NORM_TOLERANCE`], the sequence number is
/// strictly larger than the last accepted one, the step is not beyond
/// `expect.max_step`.
///
/// # Errors
/// The first [`Rejection`] found.
///
/// # Examples
/// ```
/// use formation_sim::transport::iceoryx2::validate::{validate, Expectation, Rejection};
/// use formation_wire::StateMessage;
/// let expect = Expectation { sender: 2, last_sequence: Some(4), max_step: 10 };
/// let good = StateMessage { agent: 2, sequence: 5, step: 5, ..StateMessage::default() };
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
    let Some(payload) = usize::try_from(msg.payload_len)
        .ok()
        .and_then(|len| msg.payload.get(..len))
    else {
        return Err(Rejection::PayloadLength {
            got: msg.payload_len,
        });
    };
    if !msg.time.is_finite() {
        return Err(Rejection::NonFinite { field: "time" });
    }
    if !msg.attitude.iter().all(|x| x.is_finite()) {
        return Err(Rejection::NonFinite { field: "attitude" });
    }
    if !msg.omega.iter().all(|x| x.is_finite()) {
        return Err(Rejection::NonFinite { field: "omega" });
    }
    if !payload.iter().all(|x| x.is_finite()) {
        return Err(Rejection::NonFinite { field: "payload" });
    }
    let norm = msg.attitude.iter().map(|x| x * x).sum::<f64>().sqrt();
    if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(Rejection::QuaternionNorm { norm });
    }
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

    fn good() -> (StateMessage, Expectation) {
        let msg = StateMessage {
            agent: 3,
            payload_len: 2,
            step: 7,
            sequence: 8,
            time: 0.7,
            attitude: [0.5, 0.5, 0.5, 0.5],
            omega: [0.1, 0.2, 0.3],
            ..StateMessage::default()
        };
        let expect = Expectation {
            sender: 3,
            last_sequence: Some(7),
            max_step: 8,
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
            let mut m = msg;
            m.attitude[2] = bad;
            assert_eq!(
                validate(&m, &expect),
                Err(Rejection::NonFinite { field: "attitude" })
            );
            let mut m = msg;
            m.omega[0] = bad;
            assert_eq!(
                validate(&m, &expect),
                Err(Rejection::NonFinite { field: "omega" })
            );
            let mut m = msg;
            m.payload[1] = bad;
            assert_eq!(
                validate(&m, &expect),
                Err(Rejection::NonFinite { field: "payload" })
            );
        }
    }

    #[test]
    fn garbage_beyond_payload_len_is_ignored() {
        let (mut msg, expect) = good();
        msg.payload[5] = f64::NAN;
        assert_eq!(validate(&msg, &expect), Ok(()));
    }

    #[test]
    fn a_non_unit_quaternion_is_rejected() {
        let (msg, expect) = good();
        let m = StateMessage {
            attitude: [1.0, 1.0, 0.0, 0.0],
            ..msg
        };
        assert!(matches!(
            validate(&m, &expect),
            Err(Rejection::QuaternionNorm { .. })
        ));
        let m = StateMessage {
            attitude: [0.0; 4],
            ..msg
        };
        assert_eq!(
            validate(&m, &expect),
            Err(Rejection::QuaternionNorm { norm: 0.0 })
        );
        let m = StateMessage {
            attitude: [1.0 + 1e-9, 0.0, 0.0, 0.0],
            ..msg
        };
        assert_eq!(validate(&m, &expect), Ok(()));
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
        let m = StateMessage {
            step: u64::MAX,
            ..msg
        };
        assert!(validate(&m, &expect).is_err());
    }

    #[test]
    fn wrong_sender_and_oversized_payload_are_rejected() {
        let (msg, expect) = good();
        let m = StateMessage { agent: 4, ..msg };
        assert_eq!(
            validate(&m, &expect),
            Err(Rejection::WrongSender {
                expected: 3,
                got: 4
            })
        );
        let m = StateMessage {
            payload_len: u32::MAX,
            ..msg
        };
        assert_eq!(
            validate(&m, &expect),
            Err(Rejection::PayloadLength { got: u32::MAX })
        );
    }

    #[test]
    fn codes_and_messages_are_distinct() {
        let all = [
            Rejection::WrongSender {
                expected: 1,
                got: 2,
            },
            Rejection::PayloadLength { got: 99 },
            Rejection::NonFinite { field: "time" },
            Rejection::QuaternionNorm { norm: 2.0 },
            Rejection::StaleSequence { got: 1, last: 1 },
            Rejection::FutureStep { got: 9, max: 8 },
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
