//! Reading a recording back into a [`RunLog`].

use std::path::Path;

use super::message::{self, AGENT_STATE_SCHEMA, EVENT_SCHEMA, NETWORK_SCHEMA};
use super::{AgentChannel, RecordError, RecordErrorKind};
use crate::sample::{AgentSample, Event, NetworkSample, RunLog};

/// A recording read back: the agents it declares and the samples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// Agent `k`'s declaration (name, estimate names); `position` is `None`.
    pub agents: Vec<AgentChannel>,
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
/// declaration); the indices must be `0..n`.
fn declared_agents(
    summary: &mcap::Summary,
) -> Result<Vec<(u32, u16, AgentChannel)>, RecordErrorKind> {
    let mut declared: Vec<(u32, u16, AgentChannel)> = Vec::new();
    for channel in summary.channels.values() {
        if channel.schema.as_ref().map(|s| s.name.as_str()) != Some(AGENT_STATE_SCHEMA) {
            continue;
        }
        let topic = &channel.topic;
        let meta = |key: &str| {
            channel
                .metadata
                .get(key)
                .ok_or_else(|| malformed(topic, format!("no `{key}` in the channel metadata")))
        };
        let agent: u32 = meta("agent")?
            .parse()
            .map_err(|_| malformed(topic, "`agent` is not an index"))?;
        let estimate_names: Vec<String> = serde_json::from_str(meta("estimate_names")?)?;
        declared.push((
            agent,
            channel.id,
            AgentChannel {
                name: meta("name")?.clone(),
                estimate_names,
                position: None,
            },
        ));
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
    Ok(declared)
}

fn read_inner(path: &Path) -> Result<Recording, RecordErrorKind> {
    let bytes = std::fs::read(path)?;
    let summary = mcap::Summary::read(&bytes)?.ok_or(RecordErrorKind::NotFinished)?;
    let declared = declared_agents(&summary)?;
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
                let (k, slot) = declared
                    .iter()
                    .zip(log.agents.iter_mut())
                    .find(|((_, id, _), _)| *id == message.channel.id)
                    .map(|((k, _, decl), slot)| ((*k, decl), slot))
                    .ok_or_else(|| malformed(topic, "channel missing from the summary"))?;
                let (agent, decl) = k;
                if state.agent != agent {
                    return Err(malformed(
                        topic,
                        format!(
                            "message for agent {} on agent {agent}'s channel",
                            state.agent
                        ),
                    ));
                }
                let estimates = decl
                    .estimate_names
                    .iter()
                    .map(|name| match state.estimates.get(name) {
                        Some(v) => Ok(v.unwrap_or(f64::NAN)),
                        None => Err(malformed(topic, format!("estimate `{name}` missing"))),
                    })
                    .collect::<Result<Vec<f64>, _>>()?;
                slot.push(AgentSample {
                    agent,
                    time: state.time,
                    attitude: state.attitude.to_wxyz(),
                    omega: state.omega.into(),
                    torque: state.torque.into(),
                    estimates,
                });
            }
            NETWORK_SCHEMA => {
                let n: message::Network = serde_json::from_slice(&message.data)?;
                log.network.push(NetworkSample {
                    time: n.time,
                    disagreement: n.disagreement,
                    lyapunov: n.lyapunov,
                    rate_error: n.rate_error,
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
        agents: declared.into_iter().map(|d| d.2).collect(),
        log,
    })
}
