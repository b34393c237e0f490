//! Reading a recording back into a [`RunLog`].

use std::path::Path;

use std::collections::BTreeMap;

use super::message::{self, AGENT_STATE_SCHEMA, EVENT_SCHEMA, NETWORK_SCHEMA};
use super::{RecordError, RecordErrorKind, RecordLayout};
use crate::kinds::{Layout, Metric};
use crate::sample::{AgentSample, Event, NetworkSample, RunLog};

/// A recording read back: what it declares (kind, names, agents) and the samples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// The kind, the word and metric names (metric titles are the names; no panels),
    /// and the agents' names.
    pub layout: RecordLayout,
    /// The samples, per agent, network and events, in file order.
    pub log: RunLog,
}

/// Reads a recording written by [`Recorder`](super::Recorder) back into a [`RunLog`]
/// equal to what was recorded (non-finite numbers come back as NaN).
///
/// # Errors
/// [`RecordErrorKind::Io`] if the file cannot be read, [`RecordErrorKind::NotFinished`]
/// if it has no summary, [`RecordErrorKind::Mcap`] if it is not valid MCAP,
/// [`RecordErrorKind::Json`] or [`RecordErrorKind::Malformed`] if its channels are not
/// the ones the recorder writes.
pub fn read(path: impl AsRef<Path>) -> Result<RunLog, RecordError> {
    read_recording(path).map(|r| r.log)
}

/// Reads a recording with its agent declarations; see [`read`].
///
/// # Errors
/// As [`read`].
pub fn read_recording(path: impl AsRef<Path>) -> Result<Recording, RecordError> {
    let path = path.as_ref();
    read_inner(path).map_err(|kind| RecordError::new(path, kind))
}

fn malformed(topic: &str, detail: impl Into<String>) -> RecordErrorKind {
    RecordErrorKind::Malformed {
        topic: topic.to_owned(),
        detail: detail.into(),
    }
}

/// The agent state channels of a summary, sorted by agent index: (agent, channel id,
/// name), with the kind and the names they declare; the indices must be `0..n`.
#[allow(clippy::type_complexity)]
fn declared_agents(
    summary: &mcap::Summary,
) -> Result<(Vec<(u32, u16, String)>, String, Layout), RecordErrorKind> {
    let mut declared: Vec<(u32, u16, String)> = Vec::new();
    let mut kind = String::new();
    let mut layout = Layout::default();
    for channel in summary.channels.values() {
        let topic = &channel.topic;
        let meta = |key: &str| {
            channel
                .metadata
                .get(key)
                .ok_or_else(|| malformed(topic, format!("no `{key}` in the channel metadata")))
        };
        match channel.schema.as_ref().map(|s| s.name.as_str()) {
            Some(AGENT_STATE_SCHEMA) => {
                let agent: u32 = meta("agent")?
                    .parse()
                    .map_err(|_| malformed(topic, "`agent` is not an index"))?;
                kind.clone_from(meta("kind")?);
                layout.state = serde_json::from_str(meta("state_names")?)?;
                layout.command = serde_json::from_str(meta("command_names")?)?;
                layout.estimates = serde_json::from_str(meta("estimate_names")?)?;
                declared.push((agent, channel.id, meta("name")?.clone()));
            }
            Some(NETWORK_SCHEMA) => {
                let names: Vec<String> = serde_json::from_str(meta("metric_names")?)?;
                layout.metrics = names.iter().map(|n| Metric::new(n, n, "")).collect();
            }
            _ => {}
        }
    }
    declared.sort_by_key(|d| d.0);
    for (k, d) in (0u32..).zip(&declared) {
        if d.0 != k {
            return Err(malformed(
                &super::agent_topic(d.0),
                format!("agent indices are not 0..{}", declared.len()),
            ));
        }
    }
    Ok((declared, kind, layout))
}

/// The named words `names` of `map`, in order.
fn words(
    map: &BTreeMap<String, Option<f64>>,
    names: &[String],
    topic: &str,
) -> Result<Vec<f64>, RecordErrorKind> {
    names
        .iter()
        .map(|name| match map.get(name) {
            Some(v) => Ok(v.unwrap_or(f64::NAN)),
            None => Err(malformed(topic, format!("word `{name}` missing"))),
        })
        .collect()
}

fn read_inner(path: &Path) -> Result<Recording, RecordErrorKind> {
    let bytes = std::fs::read(path)?;
    let summary = mcap::Summary::read(&bytes)?.ok_or(RecordErrorKind::NotFinished)?;
    let (declared, kind, layout) = declared_agents(&summary)?;
    let metric_names = layout.metric_names();
    let mut log = RunLog {
        agents: vec![Vec::new(); declared.len()],
        ..RunLog::default()
    };
    for message in mcap::MessageStream::new(&bytes)? {
        let message = message?;
        let topic = &message.channel.topic;
        let Some(schema) = message.channel.schema.as_ref() else {
            continue;
        };
        match schema.name.as_str() {
            AGENT_STATE_SCHEMA => {
                let state: message::AgentState = serde_json::from_slice(&message.data)?;
                let (agent, slot) = declared
                    .iter()
                    .zip(log.agents.iter_mut())
                    .find(|((_, id, _), _)| *id == message.channel.id)
                    .map(|((k, _, _), slot)| (*k, slot))
                    .ok_or_else(|| malformed(topic, "channel missing from the summary"))?;
                if state.agent != agent {
                    return Err(malformed(
                        topic,
                        format!(
                            "message for agent {} on agent {agent}'s channel",
                            state.agent
                        ),
                    ));
                }
                slot.push(AgentSample {
                    agent,
                    time: state.time,
                    state: words(&state.state, &layout.state, topic)?,
                    command: words(&state.command, &layout.command, topic)?,
                    estimates: words(&state.estimates, &layout.estimates, topic)?,
                });
            }
            NETWORK_SCHEMA => {
                let n: message::Network = serde_json::from_slice(&message.data)?;
                log.network.push(NetworkSample {
                    time: n.time,
                    values: words(&n.values, &metric_names, topic)?,
                });
            }
            EVENT_SCHEMA => {
                let e: message::EventMessage = serde_json::from_slice(&message.data)?;
                log.events.push(Event {
                    time: e.time,
                    agent: e.agent,
                    kind: e.kind,
                    detail: e.detail,
                });
            }
            _ => {}
        }
    }
    Ok(Recording {
        layout: RecordLayout {
            kind,
            layout,
            agents: declared.into_iter().map(|d| d.2).collect(),
        },
        log,
    })
}
