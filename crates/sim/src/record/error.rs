//! Recording errors: each names the file.

use std::path::{Path, PathBuf};

/// A recording failure, naming the file.
#[derive(Debug, thiserror::Error)]
#[error("{}: {kind}", path.display())]
pub struct RecordError {
    /// The recording concerned.
    pub path: PathBuf,
    /// What went wrong.
    pub kind: RecordErrorKind,
}

impl RecordError {
    pub(crate) fn new(path: &Path, kind: impl Into<RecordErrorKind>) -> Self {
        Self {
            path: path.to_path_buf(),
            kind: kind.into(),
        }
    }
}

/// What went wrong in a [`RecordError`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordErrorKind {
    /// The MCAP library failed (writing, or a malformed file when reading).
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// Creating, writing or reading the file failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A message could not be encoded or decoded as JSON.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// A sample names an agent the recorder was not created with.
    #[error("sample for agent {agent}, but the recording has {count} agent(s)")]
    UnknownAgent {
        /// The agent index in the sample.
        agent: u32,
        /// Number of agents the recorder was created with.
        count: usize,
    },
    /// A sample's words do not match the layout's names.
    #[error("agent {agent}: sample has {got} {part} word(s), expected {expected} (one per name)")]
    WordCount {
        /// The agent.
        agent: u32,
        /// `"state"`, `"command"`, `"estimate"` or `"metric"`.
        part: &'static str,
        /// Words in the sample.
        got: usize,
        /// Names in the layout.
        expected: usize,
    },
    /// The layout names a word twice, or with an empty name.
    #[error("{part} name {name:?} is empty or repeated")]
    BadName {
        /// `"state"`, `"command"`, `"estimate"` or `"metric"`.
        part: &'static str,
        /// The offending name.
        name: String,
    },
    /// A sample's time cannot be a log time.
    #[error("time = {time} s: expected a finite time in [0, 4.29e9) s")]
    InvalidTime {
        /// The offending time \[s\].
        time: f64,
    },
    /// Too many agents for MCAP's 16-bit channel ids.
    #[error("{count} agents: a recording holds at most {max}")]
    TooManyAgents {
        /// Requested agents.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// The file has no summary section: it was not finished.
    #[error("no summary section: the recording was not finished")]
    NotFinished,
    /// A channel does not look like one this recorder writes.
    #[error("channel {topic}: {detail}")]
    Malformed {
        /// Topic of the channel.
        topic: String,
        /// What is wrong.
        detail: String,
    },
}

/// Result of the recording functions.
pub type Result<T, E = RecordError> = std::result::Result<T, E>;
