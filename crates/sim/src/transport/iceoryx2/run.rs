//! Whole runs over iceoryx2: every agent of a [`Runner`] as a thread of this process
//! ([`run_threads`]) or as its own process ([`run_processes`], each child calling
//! [`run_agent_process`]), each running the same [`AgentRunner::run`] loop a vehicle
//! would, over its own [`IceoryxTransport`].
//!
//! The result is a [`Run`] like the in-process runner's, bit-identical in lockstep; the
//! transports' events (rejected messages, deaths) and one `message_dropped` event per
//! agent whose links lost messages to drop faults (as in-process) are in its log. Network samples are
//! computed by the observer at every sampling instant, over the agents that have a
//! sample then: after a scenario kill (`[[faults.kill]]`), over the survivors. A
//! killed agent stops after its kill step; as a thread it closes its node, as a
//! process it exits at once without clean-up (status [`KILLED_EXIT`]), as a crash would.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use formation_wire::StateMessage;

use super::{Domain, IceoryxTransport, IpcOptions, Links, SyncMode, unique_token};
use crate::agent::AgentRunner;
use crate::error::SimError;
use crate::runner::{Run, Runner};
use crate::sample::{AgentSample, Event, RunLog};
use crate::supervisor::{AgentExit, AgentLog, Supervisor, merge_agent_logs};
use crate::transport::faults::LinkFaults;
use crate::transport::{Transport, TransportError};

/// Where and how a run over iceoryx2 takes place.
#[derive(Clone, Debug, PartialEq)]
pub struct IpcRun {
    /// The iceoryx2 domain.
    pub domain: Domain,
    /// The run's name (unique per run by default).
    pub run: String,
    /// Lockstep or free-running.
    pub mode: SyncMode,
    /// Deadline of the watchdog.
    pub deadline: Duration,
}

impl IpcRun {
    /// A lockstep run with a fresh name in `domain`, 500 ms watchdog deadline.
    pub fn new(domain: Domain) -> Self {
        Self {
            domain,
            run: format!("r{}", unique_token()),
            mode: SyncMode::Lockstep,
            deadline: Duration::from_millis(500),
        }
    }

    fn options(&self) -> IpcOptions {
        let mut o = IpcOptions::lockstep(self.domain.clone(), &self.run);
        o.mode = self.mode;
        o.deadline = self.deadline;
        o
    }
}

/// The links of a runner's graph.
///
/// # Errors
/// [`SimError`] if an agent's configuration cannot be built.
pub fn links_of(runner: &Runner) -> Result<Links, SimError> {
    let lists = (0..runner.scenario().agent_count())
        .map(|k| runner.agent_config(k).map(|c| c.listens_to()))
        .collect::<Result<Vec<Vec<u32>>, SimError>>()?;
    Ok(Links::new(lists)?)
}

/// Forwards to a transport and copies its events into a shared sink at every barrier
/// (the agent loop owns the transport, the caller keeps the sink).
pub struct EventTap<T> {
    inner: T,
    sink: Arc<Mutex<Vec<Event>>>,
}

impl<T: Transport> EventTap<T> {
    /// Wraps `inner`; events go to `sink`.
    pub fn new(inner: T, sink: Arc<Mutex<Vec<Event>>>) -> Self {
        Self { inner, sink }
    }

    /// The wrapped transport.
    pub fn inner(&self) -> &T {
        &self.inner
    }

    fn drain(&mut self) {
        let events = self.inner.take_events();
        if !events.is_empty()
            && let Ok(mut sink) = self.sink.lock()
        {
            sink.extend(events);
        }
    }
}

impl<T: Transport> Transport for EventTap<T> {
    fn agent(&self) -> u32 {
        self.inner.agent()
    }
    fn publish(&mut self, msg: &StateMessage) -> Result<(), TransportError> {
        self.inner.publish(msg)
    }
    fn latest(&mut self, neighbor: u32) -> Result<Option<StateMessage>, TransportError> {
        self.inner.latest(neighbor)
    }
    fn receive(
        &mut self,
        neighbor: u32,
        step: u64,
    ) -> Result<Option<StateMessage>, TransportError> {
        self.inner.receive(neighbor, step)
    }
    fn barrier(&mut self, step: u64) -> Result<(), TransportError> {
        let r = self.inner.barrier(step);
        self.drain();
        r
    }
    fn is_alive(&self, neighbor: u32) -> bool {
        self.inner.is_alive(neighbor)
    }
    fn take_events(&mut self) -> Vec<Event> {
        self.inner.take_events()
    }
}

fn assemble(runner: &Runner, per_agent: Vec<Vec<AgentSample>>, mut events: Vec<Event>) -> Run {
    let observer = runner.observer();
    let count = per_agent.iter().map(Vec::len).max().unwrap_or(0);
    let mut log = RunLog {
        agents: per_agent,
        ..RunLog::default()
    };
    let mut samples = Vec::with_capacity(log.agents.len());
    for i in 0..count {
        // Killed agents stop early (the observer then covers the survivors); the
        // last instant is the survivors' final sample.
        let last = i + 1 == count;
        samples.clear();
        samples.extend(log.agents.iter().filter_map(|s| {
            if last && s.len() < count {
                None
            } else {
                s.get(i).cloned()
            }
        }));
        log.network.push(observer.observe(&samples));
    }
    events.extend(runner.switch_events());
    events.sort_by(|a, b| a.time.total_cmp(&b.time));
    log.events = events;
    let steps = runner.scenario().steps();
    Run {
        log,
        steps,
        missed_messages: 0,
        interrupted: false,
    }
}

/// Agent `k`'s transport under the scenario's link faults.
fn faulty<T: Transport>(runner: &Runner, transport: T, k: u32) -> Result<LinkFaults<T>, SimError> {
    let neighbors = runner.agent_config(k)?.listens_to();
    Ok(LinkFaults::new(
        transport,
        &neighbors,
        runner.scenario().fault_plan(),
    ))
}

/// Runs every agent as a thread of this process, each over its own iceoryx2 node; at
/// the end, [`Domain::release`] leaves nothing of the domain in shared memory unless
/// another run still uses it.
///
/// # Errors
/// [`SimError`] from an agent or its transport, [`SimError::AgentThread`] if an agent
/// thread panicked.
pub fn run_threads(runner: &Runner, ipc: &IpcRun) -> Result<Run, SimError> {
    let links = links_of(runner)?;
    let n = runner.scenario().agent_count();
    let every = runner.scenario().record.every.max(1);
    let sink = Arc::new(Mutex::new(Vec::new()));
    let per_agent = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..n)
            .map(|k| {
                let (links, sink) = (&links, Arc::clone(&sink));
                let options = ipc.options();
                let handle = scope.spawn(move || -> Result<Vec<AgentSample>, SimError> {
                    let transport =
                        faulty(runner, IceoryxTransport::connect(options, links, k)?, k)?;
                    let mut agent = AgentRunner::new(
                        runner.agent_config(k)?,
                        EventTap::new(transport, Arc::clone(&sink)),
                    )?;
                    let mut out = Vec::new();
                    let kill = runner.scenario().kill_step(k);
                    let killed = agent.run_until(every, kill, |s| out.push(s))?;
                    if let Ok(mut sink) = sink.lock() {
                        if killed {
                            sink.push(killed_event(&agent));
                        }
                        sink.extend(dropped_event(&agent));
                    }
                    // Dropping the agent closes its node: its neighbours see it gone.
                    Ok(out)
                });
                (k, handle)
            })
            .collect();
        let mut all = Vec::with_capacity(n as usize);
        for (k, h) in handles {
            all.push(h.join().map_err(|_| SimError::AgentThread(k))??);
        }
        Ok::<_, SimError>(all)
    })?;
    // Every node is closed now: nothing of the run stays in shared memory (best
    // effort; a failure here does not spoil the run).
    let _ = ipc.domain.release();
    let events = sink
        .lock()
        .map(|mut e| std::mem::take(&mut *e))
        .unwrap_or_default();
    Ok(assemble(runner, per_agent, events))
}

/// The body of one agent process: connects agent `k`, runs its loop, writes its
/// samples and events to `log` (flushed at every sample, so a killed agent leaves
/// everything before its death).
///
/// # Errors
/// [`SimError`] from the agent, its transport or the log file.
pub fn run_agent_process(
    runner: &Runner,
    ipc: &IpcRun,
    k: u32,
    log: &Path,
) -> Result<(), SimError> {
    let links = links_of(runner)?;
    let every = runner.scenario().record.every.max(1);
    let mut file = AgentLog::create(log).map_err(log_error)?;
    let sink = Arc::new(Mutex::new(Vec::new()));
    let transport = faulty(
        runner,
        IceoryxTransport::connect(ipc.options(), &links, k)?,
        k,
    )?;
    let mut agent = AgentRunner::new(
        runner.agent_config(k)?,
        EventTap::new(transport, Arc::clone(&sink)),
    )?;
    let mut failure = None;
    let kill = runner.scenario().kill_step(k);
    let killed = agent.run_until(every, kill, |s| {
        let events = sink
            .lock()
            .map(|mut e| std::mem::take(&mut *e))
            .unwrap_or_default();
        let r = file
            .sample(&s)
            .and_then(|()| events.iter().try_for_each(|e| file.event(e)))
            .and_then(|()| file.flush());
        if let Err(e) = r {
            failure.get_or_insert(e);
        }
    })?;
    if let Some(e) = failure {
        return Err(log_error(e));
    }
    let dropped = dropped_event(&agent);
    if killed {
        file.event(&killed_event(&agent))
            .and_then(|()| dropped.iter().try_for_each(|e| file.event(e)))
            .and_then(|()| file.flush())
            .map_err(log_error)?;
        // Die abruptly, as a crash would: no node clean-up, no final sample.
        std::process::exit(KILLED_EXIT);
    }
    dropped
        .iter()
        .try_for_each(|e| file.event(e))
        .and_then(|()| file.flush())
        .map_err(log_error)?;
    Ok(())
}

/// Exit status of an agent process killed by its scenario.
pub const KILLED_EXIT: i32 = 86;

fn killed_event<T: Transport>(agent: &AgentRunner<T>) -> Event {
    Event {
        time: agent.last_sample().time,
        agent: agent.index(),
        kind: "agent_killed".to_owned(),
        detail: format!(
            "agent {} killed by the scenario after {} steps",
            agent.index(),
            agent.steps_done()
        ),
    }
}

/// The `message_dropped` event of an agent whose incoming links lost messages to the
/// scenario's drop faults (the in-process runner records the same one), `None` if none
/// were lost.
fn dropped_event<T: Transport>(agent: &AgentRunner<EventTap<LinkFaults<T>>>) -> Option<Event> {
    let lost = agent.transport().inner().dropped_total();
    (lost > 0).then(|| Event {
        time: agent.last_sample().time,
        agent: agent.index(),
        kind: "message_dropped".to_owned(),
        detail: format!(
            "{lost} incoming messages lost on the links of agent {}",
            agent.index()
        ),
    })
}

#[allow(clippy::needless_pass_by_value)] // used as `map_err(log_error)`
fn log_error(e: crate::supervisor::SupervisorError) -> SimError {
    SimError::Transport(TransportError::Backend(e.to_string()))
}

/// Launches one process per agent (`command(k, log)` builds agent `k`'s command line,
/// which must end up in [`run_agent_process`] with the same [`IpcRun`]), supervises
/// them (at most `timeout`), merges their logs. Dead nodes left in the domain by an
/// earlier killed run are cleaned up first; at the end, [`Domain::release`] leaves
/// nothing of the domain in shared memory unless another run still uses it.
///
/// # Errors
/// [`SimError::Transport`] if a process cannot be started or a log not read.
pub fn run_processes(
    runner: &Runner,
    ipc: &IpcRun,
    dir: &Path,
    timeout: Duration,
    command: impl Fn(u32, &Path) -> Command,
) -> Result<(Run, Vec<AgentExit>), SimError> {
    ipc.domain.cleanup_stale()?;
    let n = runner.scenario().agent_count();
    let logs: Vec<PathBuf> = (0..n)
        .map(|k| dir.join(format!("{}-agent-{k}.log", ipc.run)))
        .collect();
    let commands = logs
        .iter()
        .zip(0..n)
        .map(|(log, k)| (k, command(k, log)))
        .collect();
    let supervisor = Supervisor::launch(commands).map_err(log_error)?;
    let exits = supervisor.wait(timeout).map_err(log_error)?;
    // Removes killed agents' stale nodes and, the domain then empty, its management
    // segment (best effort; a failure here does not spoil the run).
    let _ = ipc.domain.release();
    let merged = merge_agent_logs(&logs).map_err(log_error)?;
    for log in &logs {
        let _ = std::fs::remove_file(log);
    }
    let mut run = assemble(runner, merged.agents, merged.events);
    for e in exits.iter().filter(|e| !e.succeeded()) {
        run.log.events.push(Event {
            time: run
                .log
                .agents
                .get(e.agent as usize)
                .and_then(|s| s.last())
                .map_or(0.0, |s| s.time),
            agent: e.agent,
            kind: "agent_exit".to_owned(),
            detail: format!(
                "the process of agent {} ended abnormally ({}) after {:?}",
                e.agent,
                e.status
                    .map_or_else(|| "killed".to_owned(), |s| s.to_string()),
                e.elapsed
            ),
        });
    }
    Ok((run, exits))
}
