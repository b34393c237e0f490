//! Agents as separate processes: the per-agent loop, process launch and supervision,
//! and the per-agent output files the supervisor merges into one recording.
//!
//! The supervisor starts one process per agent (the `formation` binary re-executes
//! itself with a hidden `agent` subcommand; tests re-execute their own binary), watches
//! them, kills them on request or when they overrun, and reports how each ended. Each
//! agent process runs [`run_agent_loop`] — the loop a vehicle would run — and writes its
//! samples and events to its own file with an [`AgentLog`]; [`read_agent_log`] reads it
//! back, a truncated last line (an agent killed mid-write) ignored.

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant};

use formation_wire::StateMessage;

use crate::agent::{Counts, Record};
use crate::sample::{AgentSample, Event};
use crate::transport::{Transport, TransportError};

/// A supervision failure.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SupervisorError {
    /// An agent process could not be started.
    #[error("cannot start the process of agent {agent}: {source}")]
    Spawn {
        /// The agent.
        agent: u32,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// Waiting for or signalling a process failed.
    #[error("supervising agent {agent}: {source}")]
    Wait {
        /// The agent.
        agent: u32,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// No process runs the given agent.
    #[error("no process runs agent {agent}")]
    UnknownAgent {
        /// The agent.
        agent: u32,
    },
    /// An agent log could not be written or read.
    #[error("agent log {path}: {source}")]
    Log {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
}

/// How one agent process ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AgentExit {
    /// The agent.
    pub agent: u32,
    /// The exit status; `None` if it had to be killed at the deadline.
    pub status: Option<ExitStatus>,
    /// Whether the supervisor killed it ([`Supervisor::kill`] or the deadline).
    pub killed: bool,
    /// Wall-clock time from launch to exit.
    pub elapsed: Duration,
}

impl AgentExit {
    /// Whether the process exited by itself with status 0.
    pub fn succeeded(&self) -> bool {
        !self.killed && self.status.is_some_and(|s| s.success())
    }
}

struct Supervised {
    agent: u32,
    child: Child,
    killed: bool,
    exit: Option<AgentExit>,
}

/// Launches and supervises one process per agent.
pub struct Supervisor {
    started: Instant,
    children: Vec<Supervised>,
}

impl Supervisor {
    /// Starts every `(agent, command)`; on a failure the already started ones are
    /// killed.
    ///
    /// # Errors
    /// [`SupervisorError::Spawn`] if a process cannot be started.
    pub fn launch(commands: Vec<(u32, Command)>) -> Result<Self, SupervisorError> {
        let mut this = Self {
            started: Instant::now(),
            children: Vec::with_capacity(commands.len()),
        };
        for (agent, mut command) in commands {
            match command.spawn() {
                Ok(child) => this.children.push(Supervised {
                    agent,
                    child,
                    killed: false,
                    exit: None,
                }),
                Err(source) => {
                    this.kill_all();
                    return Err(SupervisorError::Spawn { agent, source });
                }
            }
        }
        Ok(this)
    }

    /// The operating-system process id of `agent`'s process.
    pub fn pid(&self, agent: u32) -> Option<u32> {
        self.children
            .iter()
            .find(|c| c.agent == agent)
            .map(|c| c.child.id())
    }

    /// Kills `agent`'s process (SIGKILL on Unix: no cleanup runs in it).
    ///
    /// # Errors
    /// [`SupervisorError::UnknownAgent`] or [`SupervisorError::Wait`].
    pub fn kill(&mut self, agent: u32) -> Result<(), SupervisorError> {
        let c = self
            .children
            .iter_mut()
            .find(|c| c.agent == agent)
            .ok_or(SupervisorError::UnknownAgent { agent })?;
        if c.exit.is_none() {
            c.child
                .kill()
                .map_err(|source| SupervisorError::Wait { agent, source })?;
            c.killed = true;
        }
        Ok(())
    }

    fn kill_all(&mut self) {
        for c in &mut self.children {
            if c.exit.is_none() && c.child.kill().is_ok() {
                c.killed = true;
                let _ = c.child.wait();
            }
        }
    }

    /// Collects the processes that have ended since the last call, without blocking.
    ///
    /// # Errors
    /// [`SupervisorError::Wait`] if a process cannot be queried.
    pub fn poll(&mut self) -> Result<Vec<AgentExit>, SupervisorError> {
        let started = self.started;
        let mut ended = Vec::new();
        for c in &mut self.children {
            if c.exit.is_some() {
                continue;
            }
            let status = c.child.try_wait().map_err(|source| SupervisorError::Wait {
                agent: c.agent,
                source,
            })?;
            if let Some(status) = status {
                let exit = AgentExit {
                    agent: c.agent,
                    status: Some(status),
                    killed: c.killed,
                    elapsed: started.elapsed(),
                };
                c.exit = Some(exit.clone());
                ended.push(exit);
            }
        }
        Ok(ended)
    }

    /// Whether every process has ended.
    pub fn all_ended(&self) -> bool {
        self.children.iter().all(|c| c.exit.is_some())
    }

    /// Waits until every process has ended or `timeout` has passed, then kills the
    /// remaining ones; returns how each ended, in launch order.
    ///
    /// # Errors
    /// [`SupervisorError::Wait`] if a process cannot be queried or killed.
    pub fn wait(mut self, timeout: Duration) -> Result<Vec<AgentExit>, SupervisorError> {
        let deadline = Instant::now() + timeout;
        while !self.all_ended() && Instant::now() < deadline {
            self.poll()?;
            std::thread::sleep(Duration::from_millis(2));
        }
        let started = self.started;
        for c in &mut self.children {
            if c.exit.is_none() {
                let _ = c.child.kill();
                let _ = c.child.wait();
                c.exit = Some(AgentExit {
                    agent: c.agent,
                    status: None,
                    killed: true,
                    elapsed: started.elapsed(),
                });
            }
        }
        Ok(self
            .children
            .iter()
            .filter_map(|c| c.exit.clone())
            .collect())
    }
}

impl Drop for Supervisor {
    fn drop(&mut self) {
        self.kill_all();
    }
}

/// What the per-agent loop needs from an agent: its first message, and one step.
pub trait StepAgent {
    /// The message of exchange 0 (initial state), stamped with this agent's index.
    fn initial(&self) -> StateMessage;

    /// Advances from `own` (exchange `step − 1`) to exchange `step`, given the
    /// neighbours' messages of the exchange the transport delivers; returns the new
    /// message (with `step` set) and the sample to record.
    fn step(
        &mut self,
        step: u64,
        own: &StateMessage,
        neighbours: &[StateMessage],
    ) -> (StateMessage, AgentSample);
}

/// The loop every agent runs, in-process, as a thread or as a process: publish the
/// initial message, then per exchange `k = 1..=steps`: read the neighbours' latest
/// messages, step, publish, barrier `k`. `record` sees each sample and the transport's
/// events. Returns the last message.
///
/// # Errors
/// The first [`TransportError`].
pub fn run_agent_loop<T, A, F>(
    transport: &mut T,
    agent: &mut A,
    neighbours: &[u32],
    steps: u64,
    mut record: F,
) -> Result<StateMessage, TransportError>
where
    T: Transport + ?Sized,
    A: StepAgent,
    F: FnMut(&AgentSample, Vec<Event>),
{
    let mut own = agent.initial();
    transport.publish(&own)?;
    transport.barrier(0)?;
    let mut heard = Vec::with_capacity(neighbours.len());
    for k in 1..=steps {
        heard.clear();
        for &j in neighbours {
            if let Some(m) = transport.latest(j)? {
                heard.push(m);
            }
        }
        let (next, sample) = agent.step(k, &own, &heard);
        own = next;
        transport.publish(&own)?;
        transport.barrier(k)?;
        record(&sample, transport.take_events());
    }
    Ok(own)
}

/// Writes one agent's samples and events, one line each, floats as exact bit patterns
/// (so a process run is bit-identical to a threaded one after reading back).
pub struct AgentLog {
    path: PathBuf,
    out: BufWriter<File>,
}

fn bits(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('\n', "\\n")
        .replace('\t', " ")
}

fn unescape(s: &str) -> String {
    s.replace("\\n", "\n").replace("\\\\", "\\")
}

impl AgentLog {
    /// Creates (truncates) the log file.
    ///
    /// # Errors
    /// [`SupervisorError::Log`] if the file cannot be created.
    pub fn create(path: &Path) -> Result<Self, SupervisorError> {
        let file = File::create(path).map_err(|source| SupervisorError::Log {
            path: path.to_owned(),
            source,
        })?;
        Ok(Self {
            path: path.to_owned(),
            out: BufWriter::new(file),
        })
    }

    fn io(&self, source: std::io::Error) -> SupervisorError {
        SupervisorError::Log {
            path: self.path.clone(),
            source,
        }
    }

    /// Appends a sample: `S agent time n_state n_command n_estimates words…`.
    ///
    /// # Errors
    /// [`SupervisorError::Log`] on a write failure.
    pub fn sample(&mut self, s: &AgentSample) -> Result<(), SupervisorError> {
        let mut line = format!(
            "S\t{}\t{}\t{}\t{}\t{}",
            s.agent,
            bits(s.time),
            s.state.len(),
            s.command.len(),
            s.estimates.len()
        );
        for x in s.state.iter().chain(&s.command).chain(&s.estimates) {
            line.push('\t');
            line.push_str(&bits(*x));
        }
        line.push('\n');
        self.out.write_all(line.as_bytes()).map_err(|e| self.io(e))
    }

    /// Appends an event.
    ///
    /// # Errors
    /// [`SupervisorError::Log`] on a write failure.
    pub fn event(&mut self, e: &Event) -> Result<(), SupervisorError> {
        let line = format!(
            "E\t{}\t{}\t{}\t{}\n",
            bits(e.time),
            e.agent,
            escape(&e.kind),
            escape(&e.detail)
        );
        self.out
            .write_all(line.as_bytes())
            .map_err(|err| self.io(err))
    }

    /// Appends one of the agent loop's records (the end of the loop with its counts:
    /// `D missed rejected`).
    ///
    /// # Errors
    /// [`SupervisorError::Log`] on a write failure.
    pub fn record(&mut self, r: &Record) -> Result<(), SupervisorError> {
        match r {
            Record::Sample(s) => self.sample(s),
            Record::Event(e) => self.event(e),
            Record::Done(c) => {
                let line = format!("D\t{}\t{}\n", c.missed, c.rejected);
                self.out.write_all(line.as_bytes()).map_err(|e| self.io(e))
            }
        }
    }

    /// Pushes buffered lines to the file (call at least once per recorded step, so a
    /// killed agent leaves everything before its death).
    ///
    /// # Errors
    /// [`SupervisorError::Log`] on a write failure.
    pub fn flush(&mut self) -> Result<(), SupervisorError> {
        self.out.flush().map_err(|e| self.io(e))
    }
}

fn parse_bits(s: &str) -> Option<f64> {
    u64::from_str_radix(s, 16).ok().map(f64::from_bits)
}

fn parse_sample<'a>(mut fields: impl Iterator<Item = &'a str>) -> Option<AgentSample> {
    let agent = fields.next()?.parse().ok()?;
    let time = parse_bits(fields.next()?)?;
    let ns: usize = fields.next()?.parse().ok()?;
    let nc: usize = fields.next()?.parse().ok()?;
    let ne: usize = fields.next()?.parse().ok()?;
    let values: Option<Vec<f64>> = fields.map(parse_bits).collect();
    let values = values?;
    if values.len() != ns + nc + ne {
        return None;
    }
    let (state, rest) = values.split_at(ns);
    let (command, estimates) = rest.split_at(nc);
    Some(AgentSample {
        agent,
        time,
        state: state.to_vec(),
        command: command.to_vec(),
        estimates: estimates.to_vec(),
    })
}

fn parse_event<'a>(mut fields: impl Iterator<Item = &'a str>) -> Option<Event> {
    let time = parse_bits(fields.next()?)?;
    let agent = fields.next()?.parse().ok()?;
    let kind = unescape(fields.next()?);
    let detail = unescape(fields.next()?);
    Some(Event {
        time,
        agent,
        kind,
        detail,
    })
}

fn parse_done<'a>(mut fields: impl Iterator<Item = &'a str>) -> Option<Counts> {
    Some(Counts {
        missed: fields.next()?.parse().ok()?,
        rejected: fields.next()?.parse().ok()?,
    })
}

/// Reads an agent log record by record, as it was written. A malformed or unterminated
/// line (a process killed mid-write) ends the reading.
pub struct AgentLogReader {
    path: PathBuf,
    reader: BufReader<File>,
    line: String,
    ended: bool,
}

impl AgentLogReader {
    /// Opens the log at `path`.
    ///
    /// # Errors
    /// [`SupervisorError::Log`] if the file cannot be opened.
    pub fn open(path: &Path) -> Result<Self, SupervisorError> {
        let file = File::open(path).map_err(|source| SupervisorError::Log {
            path: path.to_owned(),
            source,
        })?;
        Ok(Self {
            path: path.to_owned(),
            reader: BufReader::new(file),
            line: String::new(),
            ended: false,
        })
    }

    /// The next record, `None` at the end (or at a torn line).
    ///
    /// # Errors
    /// [`SupervisorError::Log`] if the file cannot be read.
    pub fn next_record(&mut self) -> Result<Option<Record>, SupervisorError> {
        if self.ended {
            return Ok(None);
        }
        self.line.clear();
        let n = self
            .reader
            .read_line(&mut self.line)
            .map_err(|source| SupervisorError::Log {
                path: self.path.clone(),
                source,
            })?;
        if n == 0 || !self.line.ends_with('\n') {
            self.ended = true;
            return Ok(None);
        }
        let mut fields = self.line.trim_end_matches('\n').split('\t');
        let parsed = match fields.next() {
            Some("S") => parse_sample(fields).map(Record::Sample),
            Some("E") => parse_event(fields).map(Record::Event),
            Some("D") => parse_done(fields).map(Record::Done),
            _ => None,
        };
        if parsed.is_none() {
            self.ended = true;
        }
        Ok(parsed)
    }
}

/// Reads an agent log back: its samples and events in file order. A malformed or
/// unterminated line (a process killed mid-write) ends the reading.
///
/// # Errors
/// [`SupervisorError::Log`] if the file cannot be read.
pub fn read_agent_log(path: &Path) -> Result<(Vec<AgentSample>, Vec<Event>), SupervisorError> {
    let mut reader = AgentLogReader::open(path)?;
    let (mut samples, mut events) = (Vec::new(), Vec::new());
    while let Some(r) = reader.next_record()? {
        match r {
            Record::Sample(s) => samples.push(s),
            Record::Event(e) => events.push(e),
            Record::Done(_) => {}
        }
    }
    Ok((samples, events))
}

/// Merges the agent logs of a run (`paths[k]` is agent `k`'s) into one [`RunLog`](crate::sample::RunLog):
/// per-agent samples as written, events of all agents ordered by time (stable). A
/// missing file (an agent that never started) gives an empty series.
///
/// # Errors
/// [`SupervisorError::Log`] if an existing file cannot be read.
pub fn merge_agent_logs(paths: &[PathBuf]) -> Result<crate::sample::RunLog, SupervisorError> {
    let mut log = crate::sample::RunLog::default();
    for path in paths {
        if path.exists() {
            let (samples, events) = read_agent_log(path)?;
            log.agents.push(samples);
            log.events.extend(events);
        } else {
            log.agents.push(Vec::new());
        }
    }
    log.events.sort_by(|a, b| a.time.total_cmp(&b.time));
    Ok(log)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_agent_log_round_trips_bit_exactly_and_survives_truncation() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("agent-3.log");
        let sample = AgentSample {
            agent: 3,
            time: 0.1 + 0.2,
            state: vec![0.5, -0.5, 0.5, f64::MIN_POSITIVE, 1e-300, -0.0, 3.0],
            command: vec![f64::MAX, 0.0, -1.0],
            estimates: vec![1.0 / 3.0, 2.0],
        };
        let event = Event {
            time: 1.5,
            agent: 2,
            kind: "agent_dead".into(),
            detail: "line one\nline \\two".into(),
        };
        let mut log = AgentLog::create(&path).unwrap();
        log.sample(&sample).unwrap();
        log.event(&event).unwrap();
        log.sample(&sample).unwrap();
        log.flush().unwrap();
        drop(log);
        let (samples, events) = read_agent_log(&path).unwrap();
        assert_eq!(samples, vec![sample.clone(), sample.clone()]);
        assert_eq!(events, vec![event]);

        // A truncated last line is ignored.
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, &text[..text.len() - 5]).unwrap();
        let (samples, _) = read_agent_log(&path).unwrap();
        assert_eq!(samples, vec![sample]);
    }

    #[test]
    fn a_supervisor_reports_exits_and_kills() {
        let ok = Command::new("true");
        let mut sleeper = Command::new("sleep");
        sleeper.arg("30");
        let mut sup = Supervisor::launch(vec![(0, ok), (1, sleeper)]).unwrap();
        assert!(sup.pid(1).is_some());
        sup.kill(1).unwrap();
        let exits = sup.wait(Duration::from_secs(10)).unwrap();
        assert_eq!(exits.len(), 2);
        assert!(exits[0].succeeded());
        assert!(exits[1].killed);
        assert!(!exits[1].succeeded());
    }
}
