//! The MCAP writer of a run.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;

use super::message::{
    self, AGENT_STATE_SCHEMA, EVENT_SCHEMA, FRAME_TRANSFORM_SCHEMA, LOG_SCHEMA, NETWORK_SCHEMA,
};
use super::{
    EVENTS_TOPIC, LOG_TOPIC, NETWORK_TOPIC, RecordError, RecordErrorKind, Result, TF_TOPIC,
    WORLD_FRAME, agent_frame, agent_topic,
};
use crate::sample::{AgentSample, Event, NetworkSample, RunLog};

/// Compression of the recording's chunks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Compression {
    /// No compression.
    None,
    /// Zstandard (single-threaded, so the bytes do not depend on the machine).
    #[default]
    Zstd,
}

/// How a [`Recorder`] writes.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordOptions {
    /// Chunk compression.
    pub compression: Compression,
    /// Target uncompressed chunk size \[bytes\].
    pub chunk_size: u64,
    /// Distance between neighbouring agents' frames when they have no
    /// [`AgentChannel::position`]: agent `k` sits at `(k · spacing, 0, 0)` \[m\].
    pub frame_spacing: f64,
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            compression: Compression::Zstd,
            chunk_size: 1024 * 1024,
            frame_spacing: 2.0,
        }
    }
}

/// What the recording says about one agent: its name, its estimates' names, where its
/// frame is drawn.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentChannel {
    /// Display name (in the channel metadata).
    pub name: String,
    /// Names of the entries of [`AgentSample::estimates`], in order.
    pub estimate_names: Vec<String>,
    /// Where the agent's frame is drawn in `world` \[m\]; `None` lays the agents out along
    /// `x` at [`RecordOptions::frame_spacing`].
    pub position: Option<[f64; 3]>,
}

impl AgentChannel {
    /// An agent with no estimates.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            ..Self::default()
        }
    }

    /// Agent `k` named `agent_<k>` with `count` estimates named `e0`, `e1`, ….
    pub fn numbered(agent: u32, count: usize) -> Self {
        Self::new(agent_frame(agent)).with_estimates((0..count).map(|i| format!("e{i}")))
    }

    /// Sets the estimate names.
    #[must_use]
    pub fn with_estimates<S: Into<String>>(mut self, names: impl IntoIterator<Item = S>) -> Self {
        self.estimate_names = names.into_iter().map(Into::into).collect();
        self
    }

    /// Sets where the frame is drawn \[m\].
    #[must_use]
    pub fn with_position(mut self, position: [f64; 3]) -> Self {
        self.position = Some(position);
        self
    }
}

/// Messages written, per kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RecordStats {
    /// All messages.
    pub messages: u64,
    /// Agent state messages.
    pub agent_states: u64,
    /// Frame transforms.
    pub frame_transforms: u64,
    /// Network samples.
    pub network: u64,
    /// Events (each also written as a Foxglove log line).
    pub events: u64,
    /// Foxglove log lines.
    pub log_lines: u64,
}

struct AgentOut {
    channel: u16,
    sequence: u32,
    estimate_names: Vec<String>,
    frame: String,
    translation: [f64; 3],
}

type McapWriter = mcap::Writer<BufWriter<File>>;

/// Writes a run to an MCAP file as it goes. See the [module docs](super).
pub struct Recorder {
    path: PathBuf,
    writer: Option<McapWriter>,
    agents: Vec<AgentOut>,
    network: (u16, u32),
    events: (u16, u32),
    log: (u16, u32),
    tf: (u16, u32),
    stats: RecordStats,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("path", &self.path)
            .field("agents", &self.agents.len())
            .field("open", &self.writer.is_some())
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

/// Log time \[ns\] of a simulation time \[s\].
fn log_time(time: f64) -> Result<u64, RecordErrorKind> {
    // u32 seconds of the Foxglove time stamp.
    const MAX_SECONDS: f64 = 4_294_967_296.0;
    if !(0.0..MAX_SECONDS).contains(&time) {
        return Err(RecordErrorKind::InvalidTime { time });
    }
    #[allow(
        clippy::cast_possible_truncation,
        clippy::cast_sign_loss,
        reason = "time is checked finite, non-negative and below 2^32 s, so ns < 2^63"
    )]
    Ok((time * 1e9).round() as u64)
}

fn stamp(ns: u64) -> Result<message::Stamp, RecordErrorKind> {
    #[allow(clippy::cast_precision_loss, reason = "only for the error message")]
    message::Stamp::from_nanos(ns).ok_or(RecordErrorKind::InvalidTime {
        time: ns as f64 * 1e-9,
    })
}

/// Checks the agent declarations a recorder is created with.
fn validate(agents: &[AgentChannel]) -> Result<(), RecordErrorKind> {
    const MAX_AGENTS: usize = 65_000;
    if agents.len() > MAX_AGENTS {
        return Err(RecordErrorKind::TooManyAgents {
            count: agents.len(),
            max: MAX_AGENTS,
        });
    }
    for (k, agent) in (0u32..).zip(agents) {
        let mut seen = BTreeSet::new();
        for name in &agent.estimate_names {
            if name.is_empty() || !seen.insert(name.as_str()) {
                return Err(RecordErrorKind::BadEstimateName {
                    agent: k,
                    name: name.clone(),
                });
            }
        }
    }
    Ok(())
}

impl Recorder {
    /// Creates (truncates) the file at `path` and writes the schemas and channels for
    /// `agents` (agent `k` is `agents[k]`).
    ///
    /// # Errors
    /// [`RecordErrorKind::Io`] if the file cannot be created, [`RecordErrorKind::Mcap`] if
    /// the header cannot be written, [`RecordErrorKind::BadEstimateName`] for an empty or
    /// repeated estimate name, [`RecordErrorKind::TooManyAgents`] past 65 000 agents.
    pub fn create(
        path: impl AsRef<Path>,
        agents: &[AgentChannel],
        options: &RecordOptions,
    ) -> Result<Self> {
        let path = path.as_ref();
        Self::create_inner(path, agents, options).map_err(|kind| RecordError::new(path, kind))
    }

    fn create_inner(
        path: &Path,
        agents: &[AgentChannel],
        options: &RecordOptions,
    ) -> Result<Self, RecordErrorKind> {
        validate(agents)?;
        let compression = match options.compression {
            Compression::None => None,
            Compression::Zstd => Some(mcap::Compression::Zstd),
        };
        let file = BufWriter::new(File::create(path)?);
        let mut writer = mcap::WriteOptions::new()
            .profile("")
            .library(concat!("formation-sim ", env!("CARGO_PKG_VERSION")))
            .compression(compression)
            .compression_threads(0)
            .chunk_size(Some(options.chunk_size.max(1)))
            .create(file)?;

        let json_channel = |writer: &mut McapWriter,
                            name: &str,
                            schema: &serde_json::Value,
                            topic: &str,
                            metadata: &BTreeMap<String, String>|
         -> Result<u16, RecordErrorKind> {
            let schema_id = writer.add_schema(name, "jsonschema", &serde_json::to_vec(schema)?)?;
            Ok(writer.add_channel(schema_id, topic, "json", metadata)?)
        };

        let mut outs = Vec::with_capacity(agents.len());
        for (k, agent) in (0u32..).zip(agents) {
            let metadata = BTreeMap::from([
                ("agent".to_owned(), k.to_string()),
                ("name".to_owned(), agent.name.clone()),
                (
                    "estimate_names".to_owned(),
                    serde_json::to_string(&agent.estimate_names)?,
                ),
            ]);
            let channel = json_channel(
                &mut writer,
                AGENT_STATE_SCHEMA,
                &message::agent_state_schema(&agent.estimate_names),
                &agent_topic(k),
                &metadata,
            )?;
            outs.push(AgentOut {
                channel,
                sequence: 0,
                estimate_names: agent.estimate_names.clone(),
                frame: agent_frame(k),
                translation: agent.position.unwrap_or([
                    f64::from(k) * options.frame_spacing,
                    0.0,
                    0.0,
                ]),
            });
        }
        let none = BTreeMap::new();
        let network = json_channel(
            &mut writer,
            NETWORK_SCHEMA,
            &message::network_schema(),
            NETWORK_TOPIC,
            &none,
        )?;
        let events = json_channel(
            &mut writer,
            EVENT_SCHEMA,
            &message::event_schema(),
            EVENTS_TOPIC,
            &none,
        )?;
        let log = json_channel(
            &mut writer,
            LOG_SCHEMA,
            &message::log_schema(),
            LOG_TOPIC,
            &none,
        )?;
        let tf = json_channel(
            &mut writer,
            FRAME_TRANSFORM_SCHEMA,
            &message::frame_transform_schema(),
            TF_TOPIC,
            &none,
        )?;
        Ok(Self {
            path: path.to_path_buf(),
            writer: Some(writer),
            agents: outs,
            network: (network, 0),
            events: (events, 0),
            log: (log, 0),
            tf: (tf, 0),
            stats: RecordStats::default(),
        })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Messages written so far.
    pub fn stats(&self) -> RecordStats {
        self.stats
    }

    fn err(&self, kind: impl Into<RecordErrorKind>) -> RecordError {
        RecordError::new(&self.path, kind)
    }

    fn write_json(
        writer: &mut Option<McapWriter>,
        (channel, sequence): &mut (u16, u32),
        log_time: u64,
        message: &impl serde::Serialize,
    ) -> Result<(), RecordErrorKind> {
        let data = serde_json::to_vec(message)?;
        let Some(writer) = writer.as_mut() else {
            return Err(std::io::Error::other("the recording is already finished").into());
        };
        writer.write_to_known_channel(
            &MessageHeader {
                channel_id: *channel,
                sequence: *sequence,
                log_time,
                publish_time: log_time,
            },
            &data,
        )?;
        *sequence = sequence.wrapping_add(1);
        Ok(())
    }

    /// Writes one agent's state and its frame transform.
    ///
    /// # Errors
    /// [`RecordErrorKind::UnknownAgent`], [`RecordErrorKind::EstimateCount`],
    /// [`RecordErrorKind::InvalidTime`] for bad samples (nothing is written then);
    /// [`RecordErrorKind::Mcap`] if writing fails.
    pub fn record_agent(&mut self, sample: &AgentSample) -> Result<()> {
        self.record_agent_inner(sample)
            .map_err(|kind| self.err(kind))
    }

    fn record_agent_inner(&mut self, sample: &AgentSample) -> Result<(), RecordErrorKind> {
        let count = self.agents.len();
        let out = usize::try_from(sample.agent)
            .ok()
            .and_then(|k| self.agents.get_mut(k))
            .ok_or(RecordErrorKind::UnknownAgent {
                agent: sample.agent,
                count,
            })?;
        if sample.estimates.len() != out.estimate_names.len() {
            return Err(RecordErrorKind::EstimateCount {
                agent: sample.agent,
                got: sample.estimates.len(),
                expected: out.estimate_names.len(),
            });
        }
        let ns = log_time(sample.time)?;
        let timestamp = stamp(ns)?;
        let attitude = message::Quat::from_wxyz(sample.attitude);
        let state = message::AgentStateOut {
            timestamp,
            time: sample.time,
            agent: sample.agent,
            attitude,
            omega: sample.omega.into(),
            torque: sample.torque.into(),
            estimates: message::NamedValues {
                names: &out.estimate_names,
                values: &sample.estimates,
            },
        };
        let transform = message::FrameTransform {
            timestamp,
            parent_frame_id: WORLD_FRAME.to_owned(),
            child_frame_id: out.frame.clone(),
            translation: out.translation.into(),
            rotation: attitude,
        };
        let mut channel = (out.channel, out.sequence);
        Self::write_json(&mut self.writer, &mut channel, ns, &state)?;
        out.sequence = channel.1;
        Self::write_json(&mut self.writer, &mut self.tf, ns, &transform)?;
        self.stats.agent_states += 1;
        self.stats.frame_transforms += 1;
        self.stats.messages += 2;
        Ok(())
    }

    /// Writes one network sample.
    ///
    /// # Errors
    /// [`RecordErrorKind::InvalidTime`] for a bad time, [`RecordErrorKind::Mcap`] if
    /// writing fails.
    pub fn record_network(&mut self, sample: &NetworkSample) -> Result<()> {
        let result = (|| {
            let ns = log_time(sample.time)?;
            let message = message::Network {
                timestamp: stamp(ns)?,
                time: sample.time,
                disagreement: sample.disagreement,
                lyapunov: sample.lyapunov,
                rate_error: sample.rate_error,
            };
            Self::write_json(&mut self.writer, &mut self.network, ns, &message)
        })();
        result.map_err(|kind| self.err(kind))?;
        self.stats.network += 1;
        self.stats.messages += 1;
        Ok(())
    }

    /// Writes one event.
    ///
    /// # Errors
    /// [`RecordErrorKind::InvalidTime`] for a bad time, [`RecordErrorKind::Mcap`] if
    /// writing fails.
    pub fn record_event(&mut self, event: &Event) -> Result<()> {
        let result = (|| {
            let ns = log_time(event.time)?;
            let message = message::EventMessage {
                timestamp: stamp(ns)?,
                time: event.time,
                agent: event.agent,
                kind: event.kind.clone(),
                detail: event.detail.clone(),
            };
            Self::write_json(&mut self.writer, &mut self.events, ns, &message)?;
            let frame = agent_frame(event.agent);
            let line = message::Log {
                timestamp: message.timestamp,
                level: message::LOG_WARNING,
                message: format!("{}: {}", event.kind, event.detail),
                name: &frame,
                file: "",
                line: 0,
            };
            Self::write_json(&mut self.writer, &mut self.log, ns, &line)
        })();
        result.map_err(|kind| self.err(kind))?;
        self.stats.events += 1;
        self.stats.log_lines += 1;
        self.stats.messages += 2;
        Ok(())
    }

    /// Writes one sampling instant: every agent's sample (with its frame transform), then
    /// the network sample.
    ///
    /// # Errors
    /// As [`record_agent`](Self::record_agent) and [`record_network`](Self::record_network);
    /// the samples before the failing one are written.
    pub fn record_instant(
        &mut self,
        agents: &[AgentSample],
        network: &NetworkSample,
    ) -> Result<()> {
        for sample in agents {
            self.record_agent(sample)?;
        }
        self.record_network(network)
    }

    /// Writes a whole [`RunLog`], merging its series in time order (agents before the
    /// network sample and events of the same instant).
    ///
    /// # Errors
    /// As [`record_agent`](Self::record_agent), [`record_network`](Self::record_network)
    /// and [`record_event`](Self::record_event).
    pub fn record_log(&mut self, log: &RunLog) -> Result<()> {
        enum Item<'a> {
            Agent(&'a AgentSample),
            Network(&'a NetworkSample),
            Event(&'a Event),
        }
        let mut items: Vec<(f64, u8, Item<'_>)> = log
            .agents
            .iter()
            .flatten()
            .map(|s| (s.time, 0, Item::Agent(s)))
            .chain(log.network.iter().map(|s| (s.time, 1, Item::Network(s))))
            .chain(log.events.iter().map(|e| (e.time, 2, Item::Event(e))))
            .collect();
        // Stable: equal keys keep the log's order.
        items.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (_, _, item) in items {
            match item {
                Item::Agent(s) => self.record_agent(s)?,
                Item::Network(s) => self.record_network(s)?,
                Item::Event(e) => self.record_event(e)?,
            }
        }
        Ok(())
    }

    /// Finishes the file: last chunk, summary, indexes, statistics, footer; flushes it to
    /// the disk.
    ///
    /// # Errors
    /// [`RecordErrorKind::Mcap`] or [`RecordErrorKind::Io`] if the tail cannot be written.
    pub fn finish(mut self) -> Result<RecordStats> {
        self.finish_inner().map_err(|kind| self.err(kind))?;
        Ok(self.stats)
    }

    fn finish_inner(&mut self) -> Result<(), RecordErrorKind> {
        if let Some(mut writer) = self.writer.take() {
            writer.finish()?;
            let mut file = writer.into_inner();
            file.flush()?;
            file.get_ref().sync_all()?;
        }
        Ok(())
    }
}

impl Drop for Recorder {
    /// Finishes the file if [`Recorder::finish`] was not called; errors are lost (call
    /// `finish` to see them).
    fn drop(&mut self) {
        let _ = self.finish_inner();
    }
}

/// Writes a whole [`RunLog`] to `path` (see [`Recorder::record_log`]). With `agents`
/// empty, agent `k` is [`AgentChannel::numbered`] with as many estimates as its first
/// sample.
///
/// # Errors
/// As [`Recorder::create`], [`Recorder::record_log`] and [`Recorder::finish`].
pub fn write(
    path: impl AsRef<Path>,
    log: &RunLog,
    agents: &[AgentChannel],
    options: &RecordOptions,
) -> Result<RecordStats> {
    let numbered: Vec<AgentChannel>;
    let agents = if agents.is_empty() {
        numbered = (0u32..)
            .zip(&log.agents)
            .map(|(k, samples)| {
                AgentChannel::numbered(k, samples.first().map_or(0, |s| s.estimates.len()))
            })
            .collect();
        &numbered
    } else {
        agents
    };
    let mut recorder = Recorder::create(path, agents, options)?;
    recorder.record_log(log)?;
    recorder.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_time_is_nanoseconds_and_rejects_bad_times() {
        assert_eq!(log_time(0.0).unwrap(), 0);
        assert_eq!(log_time(1.25).unwrap(), 1_250_000_000);
        assert_eq!(log_time(0.1).unwrap(), 100_000_000);
        for bad in [-1e-9, f64::NAN, f64::INFINITY, 5e9] {
            assert!(matches!(
                log_time(bad),
                Err(RecordErrorKind::InvalidTime { .. })
            ));
        }
    }

    #[test]
    fn bad_samples_name_the_file_and_the_problem() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.mcap");
        let agents = [AgentChannel::new("a").with_estimates(["x"])];
        let mut rec = Recorder::create(&path, &agents, &RecordOptions::default()).unwrap();
        let e = rec
            .record_agent(&AgentSample {
                agent: 3,
                ..AgentSample::default()
            })
            .unwrap_err();
        assert!(matches!(
            e.kind,
            RecordErrorKind::UnknownAgent { agent: 3, count: 1 }
        ));
        assert!(e.to_string().contains("bad.mcap"), "{e}");
        let e = rec.record_agent(&AgentSample::default()).unwrap_err();
        assert!(matches!(
            e.kind,
            RecordErrorKind::EstimateCount {
                got: 0,
                expected: 1,
                ..
            }
        ));
        let e = rec
            .record_network(&NetworkSample {
                time: -1.0,
                ..NetworkSample::default()
            })
            .unwrap_err();
        assert!(e.to_string().contains("time = -1 s"), "{e}");
        assert_eq!(rec.finish().unwrap().messages, 0);
    }

    #[test]
    fn repeated_estimate_names_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let agents = [AgentChannel::new("a").with_estimates(["x", "x"])];
        let e = Recorder::create(
            dir.path().join("r.mcap"),
            &agents,
            &RecordOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(e.kind, RecordErrorKind::BadEstimateName { .. }));
    }

    #[test]
    fn create_in_a_missing_directory_names_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing").join("r.mcap");
        let e = Recorder::create(&path, &[], &RecordOptions::default()).unwrap_err();
        assert!(matches!(e.kind, RecordErrorKind::Io(_)));
        assert!(e.to_string().contains("missing"), "{e}");
    }
}
