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
use crate::kinds::{Layout, Pose};
use crate::runner::RunHooks;
use crate::sample::{AgentSample, Event, NetworkSample, RunLog};
use crate::scenario::Scenario;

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
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            compression: Compression::Zstd,
            chunk_size: 1024 * 1024,
        }
    }
}

/// What a recording declares: the agent kind, the names of its words and metrics, and
/// the agents' names.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecordLayout {
    /// The agent kind (`"rigid_body"`, …).
    pub kind: String,
    /// The names of the words and metrics.
    pub layout: Layout,
    /// Agent `k`'s display name (in its channel's metadata).
    pub agents: Vec<String>,
}

impl RecordLayout {
    /// The layout of a run of `scenario`, agent `k` named `agent_<k>`.
    pub fn of(scenario: &Scenario) -> Self {
        let kind = scenario.kind();
        Self {
            kind: kind.name().to_owned(),
            layout: kind.layout().clone(),
            agents: (0..kind.agent_count()).map(agent_frame).collect(),
        }
    }
}

/// Where agent `k` is drawn at a sample (its frame in `world`).
pub type PoseFn = Box<dyn Fn(u32, &AgentSample) -> Pose + Send>;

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
    frame: String,
}

type McapWriter = mcap::Writer<BufWriter<File>>;

/// Writes a run to an MCAP file as it goes. See the [module docs](super).
pub struct Recorder {
    path: PathBuf,
    writer: Option<McapWriter>,
    layout: Layout,
    pose: PoseFn,
    error: Option<RecordError>,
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

/// Checks the names a recorder is created with.
fn validate(layout: &RecordLayout) -> Result<(), RecordErrorKind> {
    const MAX_AGENTS: usize = 65_000;
    if layout.agents.len() > MAX_AGENTS {
        return Err(RecordErrorKind::TooManyAgents {
            count: layout.agents.len(),
            max: MAX_AGENTS,
        });
    }
    let l = &layout.layout;
    let metrics = l.metric_names();
    for (part, names) in [
        ("state", &l.state),
        ("command", &l.command),
        ("estimate", &l.estimates),
        ("metric", &metrics),
    ] {
        let mut seen = BTreeSet::new();
        for name in names {
            let reserved = part == "metric" && (name == "time" || name == "timestamp");
            if name.is_empty() || reserved || !seen.insert(name.as_str()) {
                return Err(RecordErrorKind::BadName {
                    part,
                    name: name.clone(),
                });
            }
        }
    }
    Ok(())
}

impl Recorder {
    /// Creates (truncates) the file at `path` and writes the schemas and channels of
    /// `layout`; `pose` places each agent's frame.
    ///
    /// # Errors
    /// [`RecordErrorKind::Io`] if the file cannot be created, [`RecordErrorKind::Mcap`] if
    /// the header cannot be written, [`RecordErrorKind::BadName`] for an empty or
    /// repeated name, [`RecordErrorKind::TooManyAgents`] past 65 000 agents.
    pub fn create(
        path: impl AsRef<Path>,
        layout: &RecordLayout,
        pose: PoseFn,
        options: &RecordOptions,
    ) -> Result<Self> {
        let path = path.as_ref();
        Self::create_inner(path, layout, pose, options).map_err(|kind| RecordError::new(path, kind))
    }

    /// A recorder of a run of `scenario`: its kind's names, its kind's poses.
    ///
    /// # Errors
    /// As [`Recorder::create`].
    pub fn for_scenario(
        path: impl AsRef<Path>,
        scenario: &Scenario,
        options: &RecordOptions,
    ) -> Result<Self> {
        let s = scenario.clone();
        Self::create(
            path,
            &RecordLayout::of(scenario),
            Box::new(move |k, sample| s.kind().pose(k, sample)),
            options,
        )
    }

    fn create_inner(
        path: &Path,
        layout: &RecordLayout,
        pose: PoseFn,
        options: &RecordOptions,
    ) -> Result<Self, RecordErrorKind> {
        validate(layout)?;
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

        let l = &layout.layout;
        let names = |v: &[String]| serde_json::to_string(v);
        let state_schema = message::agent_state_schema(&l.state, &l.command, &l.estimates);
        let mut outs = Vec::with_capacity(layout.agents.len());
        for (k, name) in (0u32..).zip(&layout.agents) {
            let metadata = BTreeMap::from([
                ("agent".to_owned(), k.to_string()),
                ("name".to_owned(), name.clone()),
                ("kind".to_owned(), layout.kind.clone()),
                ("state_names".to_owned(), names(&l.state)?),
                ("command_names".to_owned(), names(&l.command)?),
                ("estimate_names".to_owned(), names(&l.estimates)?),
            ]);
            let channel = json_channel(
                &mut writer,
                AGENT_STATE_SCHEMA,
                &state_schema,
                &agent_topic(k),
                &metadata,
            )?;
            outs.push(AgentOut {
                channel,
                sequence: 0,
                frame: agent_frame(k),
            });
        }
        let none = BTreeMap::new();
        let metric_names = l.metric_names();
        let network = json_channel(
            &mut writer,
            NETWORK_SCHEMA,
            &message::network_schema(&metric_names),
            NETWORK_TOPIC,
            &BTreeMap::from([
                ("kind".to_owned(), layout.kind.clone()),
                ("metric_names".to_owned(), names(&metric_names)?),
            ]),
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
            layout: l.clone(),
            pose,
            error: None,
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
    /// [`RecordErrorKind::UnknownAgent`], [`RecordErrorKind::WordCount`],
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
        let l = &self.layout;
        for (part, got, names) in [
            ("state", sample.state.len(), &l.state),
            ("command", sample.command.len(), &l.command),
            ("estimate", sample.estimates.len(), &l.estimates),
        ] {
            if got != names.len() {
                return Err(RecordErrorKind::WordCount {
                    agent: sample.agent,
                    part,
                    got,
                    expected: names.len(),
                });
            }
        }
        let ns = log_time(sample.time)?;
        let timestamp = stamp(ns)?;
        let state = message::AgentStateOut {
            timestamp,
            time: sample.time,
            agent: sample.agent,
            state: message::NamedValues {
                names: &l.state,
                values: &sample.state,
            },
            command: message::NamedValues {
                names: &l.command,
                values: &sample.command,
            },
            estimates: message::NamedValues {
                names: &l.estimates,
                values: &sample.estimates,
            },
        };
        let pose = (self.pose)(sample.agent, sample);
        let transform = message::FrameTransform {
            timestamp,
            parent_frame_id: WORLD_FRAME.to_owned(),
            child_frame_id: out.frame.clone(),
            translation: pose.translation.into(),
            rotation: message::Quat::from_wxyz(pose.rotation),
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
        let names = self.layout.metric_names();
        let result = (|| {
            if sample.values.len() != names.len() {
                return Err(RecordErrorKind::WordCount {
                    agent: 0,
                    part: "metric",
                    got: sample.values.len(),
                    expected: names.len(),
                });
            }
            let ns = log_time(sample.time)?;
            let message = message::NetworkOut {
                timestamp: stamp(ns)?,
                time: sample.time,
                values: message::NamedValues {
                    names: &names,
                    values: &sample.values,
                },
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
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        Ok(self.stats)
    }

    /// The first error met while recording as the run's hooks (later samples are not
    /// written once one failed); [`Recorder::finish`] reports it too.
    pub fn error(&self) -> Option<&RecordError> {
        self.error.as_ref()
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

/// Writes a whole [`RunLog`] of a run of `scenario` to `path` (see
/// [`Recorder::record_log`]).
///
/// # Errors
/// As [`Recorder::create`], [`Recorder::record_log`] and [`Recorder::finish`].
pub fn write(
    path: impl AsRef<Path>,
    log: &RunLog,
    scenario: &Scenario,
    options: &RecordOptions,
) -> Result<RecordStats> {
    let mut recorder = Recorder::for_scenario(path, scenario, options)?;
    recorder.record_log(log)?;
    recorder.finish()
}

impl RunHooks for Recorder {
    fn instant(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        if self.error.is_none()
            && let Err(e) = self.record_instant(agents, network)
        {
            self.error = Some(e);
        }
    }

    fn event(&mut self, event: &Event) {
        if self.error.is_none()
            && let Err(e) = self.record_event(event)
        {
            self.error = Some(e);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout(estimates: &[&str]) -> RecordLayout {
        RecordLayout {
            kind: "test".to_owned(),
            layout: Layout {
                state: vec!["x".to_owned()],
                command: vec!["u".to_owned()],
                estimates: estimates.iter().map(|s| (*s).to_owned()).collect(),
                metrics: vec![crate::kinds::Metric::new("v", "v", "v")],
                panels: Vec::new(),
            },
            agents: vec!["a".to_owned()],
        }
    }

    fn origin() -> PoseFn {
        Box::new(|_, _| Pose {
            translation: [0.0; 3],
            rotation: [1.0, 0.0, 0.0, 0.0],
        })
    }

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
        let mut rec =
            Recorder::create(&path, &layout(&["e"]), origin(), &RecordOptions::default()).unwrap();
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
            RecordErrorKind::WordCount {
                part: "state",
                got: 0,
                expected: 1,
                ..
            }
        ));
        let e = rec
            .record_network(&NetworkSample {
                time: -1.0,
                values: vec![0.0],
            })
            .unwrap_err();
        assert!(e.to_string().contains("time = -1 s"), "{e}");
        assert_eq!(rec.finish().unwrap().messages, 0);
    }

    #[test]
    fn repeated_names_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let e = Recorder::create(
            dir.path().join("r.mcap"),
            &layout(&["x1", "x1"]),
            origin(),
            &RecordOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(e.kind, RecordErrorKind::BadName { .. }));
    }

    #[test]
    fn create_in_a_missing_directory_names_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing").join("r.mcap");
        let e =
            Recorder::create(&path, &layout(&[]), origin(), &RecordOptions::default()).unwrap_err();
        assert!(matches!(e.kind, RecordErrorKind::Io(_)));
        assert!(e.to_string().contains("missing"), "{e}");
    }
}
