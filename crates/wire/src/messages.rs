//! The message structs. Only plain `u32`/`u64`/`f64` fields and arrays of them, so the
//! layout is fixed by `#[repr(C)]` and identical in every process.

#[cfg(feature = "iceoryx2")]
use iceoryx2_bb_derive_macros::ZeroCopySend;
#[cfg(feature = "iceoryx2")]
use iceoryx2_bb_elementary_traits::zero_copy_send::ZeroCopySend;

/// Capacity of [`StateMessage::words`] in `f64` words: what the largest agent kind
/// broadcasts (a rigid body: its quaternion and body rate, 7 words; a consensus
/// estimator: its estimate).
pub const WORDS: usize = 32;

/// What one agent broadcasts after each step: its kind's message words, stamped.
///
/// The words are the agent kind's message (a rigid body: `(w, x, y, z, Ω₁, Ω₂, Ω₃)`),
/// tagged with the kind ([`StateMessage::kind`]) and the version of its layout
/// ([`StateMessage::schema`]), so a receiver refuses a message of another kind or
/// another layout instead of reading it as its own.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "iceoryx2", derive(ZeroCopySend))]
#[cfg_attr(feature = "iceoryx2", type_name("formation::wire::StateMessage/v2"))]
pub struct StateMessage {
    /// Index of the sending agent in the scenario.
    pub agent: u32,
    /// The agent kind's tag (one per kind, see the simulator's kinds).
    pub kind: u32,
    /// The version of the kind's message layout.
    pub schema: u32,
    /// Number of meaningful words in [`StateMessage::words`].
    pub len: u32,
    /// Step index of the exchange this message belongs to.
    pub step: u64,
    /// Sequence number, strictly increasing per sender.
    pub sequence: u64,
    /// Simulation time of the state \[s\].
    pub time: f64,
    /// The kind's message, the first `len` words meaningful.
    pub words: [f64; WORDS],
}

impl StateMessage {
    /// The versioned type name under which the message travels over shared memory.
    pub const TYPE_NAME: &'static str = "formation::wire::StateMessage/v2";

    /// The meaningful words, `None` if `len` exceeds the capacity.
    pub fn payload(&self) -> Option<&[f64]> {
        usize::try_from(self.len)
            .ok()
            .and_then(|len| self.words.get(..len))
    }
}

impl Default for StateMessage {
    fn default() -> Self {
        Self {
            agent: 0,
            kind: 0,
            schema: 0,
            len: 0,
            step: 0,
            sequence: 0,
            time: 0.0,
            words: [0.0; WORDS],
        }
    }
}

/// What a [`StepCommand`] asks of the agents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum CommandKind {
    /// Run the steps up to [`StepCommand::step`] (exclusive).
    Run,
    /// Stop after finishing the current step and leave cleanly.
    Stop,
}

impl CommandKind {
    /// The code carried in [`StepCommand::kind`].
    pub const fn code(self) -> u32 {
        match self {
            Self::Run => 1,
            Self::Stop => 2,
        }
    }

    /// The kind for a code, `None` for an unknown code.
    pub const fn from_code(code: u32) -> Option<Self> {
        match code {
            1 => Some(Self::Run),
            2 => Some(Self::Stop),
            _ => None,
        }
    }
}

/// What a supervisor tells the agent processes of a run.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "iceoryx2", derive(ZeroCopySend))]
#[cfg_attr(feature = "iceoryx2", type_name("formation::wire::StepCommand/v1"))]
pub struct StepCommand {
    /// A [`CommandKind`] code ([`CommandKind::code`]).
    pub kind: u32,
    /// Reserved, zero.
    pub reserved: u32,
    /// The step the command refers to (for [`CommandKind::Run`]: run up to it).
    pub step: u64,
    /// Sequence number, strictly increasing per supervisor.
    pub sequence: u64,
}

impl StepCommand {
    /// The versioned type name under which the message travels over shared memory.
    pub const TYPE_NAME: &'static str = "formation::wire::StepCommand/v1";

    /// The command kind, `None` if [`StepCommand::kind`] is not a known code.
    pub const fn command(&self) -> Option<CommandKind> {
        CommandKind::from_code(self.kind)
    }
}

/// What a [`FaultNotice`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FaultKind {
    /// The subject agent was detected dead (node gone or deadline missed).
    AgentDead,
    /// A message of the subject agent was rejected by the reporter.
    MessageRejected,
    /// The reporter switched to another topology.
    TopologySwitch,
}

impl FaultKind {
    /// The code carried in [`FaultNotice::kind`].
    pub const fn code(self) -> u32 {
        match self {
            Self::AgentDead => 1,
            Self::MessageRejected => 2,
            Self::TopologySwitch => 3,
        }
    }

    /// The kind for a code, `None` for an unknown code.
    pub const fn from_code(code: u32) -> Option<Self> {
        match code {
            1 => Some(Self::AgentDead),
            2 => Some(Self::MessageRejected),
            3 => Some(Self::TopologySwitch),
            _ => None,
        }
    }
}

/// A fault an agent saw, reported to whoever records the run.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[cfg_attr(feature = "iceoryx2", derive(ZeroCopySend))]
#[cfg_attr(feature = "iceoryx2", type_name("formation::wire::FaultNotice/v1"))]
pub struct FaultNotice {
    /// The agent that saw the fault.
    pub reporter: u32,
    /// The agent the fault concerns.
    pub subject: u32,
    /// A [`FaultKind`] code ([`FaultKind::code`]).
    pub kind: u32,
    /// Kind-specific detail code (for rejections: the reason code).
    pub detail: u32,
    /// Step of the reporter when it saw the fault.
    pub step: u64,
    /// Simulation time of the reporter when it saw the fault \[s\].
    pub time: f64,
    /// Running count of such faults of `subject` seen by `reporter`.
    pub count: u64,
}

impl FaultNotice {
    /// The versioned type name under which the message travels over shared memory.
    pub const TYPE_NAME: &'static str = "formation::wire::FaultNotice/v1";

    /// The fault kind, `None` if [`FaultNotice::kind`] is not a known code.
    pub const fn fault(&self) -> Option<FaultKind> {
        FaultKind::from_code(self.kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::mem::{align_of, offset_of, size_of};

    #[test]
    fn state_message_layout_is_pinned() {
        assert_eq!(size_of::<StateMessage>(), 296);
        assert_eq!(align_of::<StateMessage>(), 8);
        assert_eq!(offset_of!(StateMessage, agent), 0);
        assert_eq!(offset_of!(StateMessage, kind), 4);
        assert_eq!(offset_of!(StateMessage, schema), 8);
        assert_eq!(offset_of!(StateMessage, len), 12);
        assert_eq!(offset_of!(StateMessage, step), 16);
        assert_eq!(offset_of!(StateMessage, sequence), 24);
        assert_eq!(offset_of!(StateMessage, time), 32);
        assert_eq!(offset_of!(StateMessage, words), 40);
    }

    #[test]
    fn payload_is_the_meaningful_words_or_none() {
        let mut m = StateMessage {
            len: 2,
            ..StateMessage::default()
        };
        m.words[1] = 3.0;
        assert_eq!(m.payload(), Some(&[0.0, 3.0][..]));
        m.len = u32::try_from(WORDS).unwrap() + 1;
        assert_eq!(m.payload(), None);
    }

    #[test]
    fn step_command_layout_is_pinned() {
        assert_eq!(size_of::<StepCommand>(), 24);
        assert_eq!(align_of::<StepCommand>(), 8);
        assert_eq!(offset_of!(StepCommand, kind), 0);
        assert_eq!(offset_of!(StepCommand, reserved), 4);
        assert_eq!(offset_of!(StepCommand, step), 8);
        assert_eq!(offset_of!(StepCommand, sequence), 16);
    }

    #[test]
    fn fault_notice_layout_is_pinned() {
        assert_eq!(size_of::<FaultNotice>(), 40);
        assert_eq!(align_of::<FaultNotice>(), 8);
        assert_eq!(offset_of!(FaultNotice, reporter), 0);
        assert_eq!(offset_of!(FaultNotice, subject), 4);
        assert_eq!(offset_of!(FaultNotice, kind), 8);
        assert_eq!(offset_of!(FaultNotice, detail), 12);
        assert_eq!(offset_of!(FaultNotice, step), 16);
        assert_eq!(offset_of!(FaultNotice, time), 24);
        assert_eq!(offset_of!(FaultNotice, count), 32);
    }

    #[test]
    fn codes_round_trip_and_unknown_codes_are_none() {
        for kind in [CommandKind::Run, CommandKind::Stop] {
            assert_eq!(CommandKind::from_code(kind.code()), Some(kind));
        }
        for kind in [
            FaultKind::AgentDead,
            FaultKind::MessageRejected,
            FaultKind::TopologySwitch,
        ] {
            assert_eq!(FaultKind::from_code(kind.code()), Some(kind));
        }
        assert_eq!(CommandKind::from_code(0), None);
        assert_eq!(FaultKind::from_code(99), None);
        let cmd = StepCommand {
            kind: 7,
            ..StepCommand::default()
        };
        assert_eq!(cmd.command(), None);
    }

    #[cfg(feature = "iceoryx2")]
    #[test]
    #[allow(unsafe_code)]
    fn type_names_are_versioned() {
        // SAFETY: `type_name` only returns the string given to the derive.
        let names = unsafe {
            [
                <StateMessage as ZeroCopySend>::type_name(),
                <StepCommand as ZeroCopySend>::type_name(),
                <FaultNotice as ZeroCopySend>::type_name(),
            ]
        };
        assert_eq!(
            names,
            [
                StateMessage::TYPE_NAME,
                StepCommand::TYPE_NAME,
                FaultNotice::TYPE_NAME
            ]
        );
        assert!(names[0].ends_with("/v2"), "{}", names[0]);
        for name in &names[1..] {
            assert!(name.ends_with("/v1"), "{name}");
        }
    }
}
