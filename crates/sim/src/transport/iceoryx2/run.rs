//! Whole runs over iceoryx2: every agent of a [`Runner`] as a thread of this process
//! ([`run_threads`]) or as its own process ([`run_processes`], each child calling
//! [`run_agent_process`]), each running the same [`AgentRunner::run`] loop a vehicle
//! would, over its own [`IceoryxTransport`].
//!
//! The agents' records go through the same assembly as the in-process runners'
//! ([`crate::assemble`]), so the run's hooks (recorder, summary, plots) see what they
//! see in-process, bit for bit in lockstep: the samples, the network metrics of the
//! agents present at each instant, and the events (rejected messages, deaths, drops,
//! scenario kills). A killed agent stops after its kill step; as a thread it closes
//! its node, as a process it exits at once without clean-up (status [`KILLED_EXIT`]),
//! as a crash would.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::mpsc;
use std::time::Duration;

use super::{Domain, IceoryxTransport, IpcOptions, Links, SyncMode, unique_token};
use crate::agent::{AgentRunner, Record};
use crate::error::SimError;
use crate::runner::{RunHooks, RunOutcome, Runner};
use crate::sample::Event;
use crate::supervisor::{AgentExit, AgentLog, AgentLogReader, Supervisor};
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

    /// The endpoint options of a run of `runner`'s scenario.
    pub fn options(&self, runner: &Runner) -> IpcOptions {
        let mut o = IpcOptions::lockstep(
            self.domain.clone(),
            &self.run,
            runner.scenario().kind().message_schema(),
        );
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

/// Agent `k`'s transport under the scenario's link faults.
fn faulty<T: Transport>(runner: &Runner, transport: T, k: u32) -> Result<LinkFaults<T>, SimError> {
    let neighbors = runner.agent_config(k)?.listens_to();
    Ok(LinkFaults::new(
        transport,
        &neighbors,
        runner.scenario().fault_plan(),
    ))
}

/// Runs every agent as a thread of this process, each over its own iceoryx2 node,
/// streaming to `hooks` as the in-process runners do; at the end, [`Domain::release`]
/// leaves nothing of the domain in shared memory unless another run still uses it.
///
/// # Errors
/// [`SimError`] from an agent or its transport, [`SimError::AgentThread`] if an agent
/// thread panicked.
pub fn run_threads(
    runner: &Runner,
    ipc: &IpcRun,
    hooks: &mut dyn RunHooks,
) -> Result<RunOutcome, SimError> {
    let links = links_of(runner)?;
    let n = runner.scenario().agent_count();
    let every = runner.scenario().record.every.max(1);
    let (tx, rx) = mpsc::sync_channel::<(u32, Record)>(4 * n as usize + 64);
    let mut assembler = runner.assembler(hooks);
    let result = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..n)
            .map(|k| {
                let (links, tx) = (&links, tx.clone());
                let options = ipc.options(runner);
                let handle = scope.spawn(move || -> Result<(), SimError> {
                    let transport =
                        faulty(runner, IceoryxTransport::connect(options, links, k)?, k)?;
                    let mut agent = AgentRunner::new(runner.agent_config(k)?, transport)?;
                    let kill = runner.scenario().kill_step(k);
                    agent.run(every, kill, |r| {
                        let _ = tx.send((k, r));
                    })?;
                    // Dropping the agent closes its node: its neighbours see it gone.
                    Ok(())
                });
                (k, handle)
            })
            .collect();
        drop(tx);
        for (k, r) in rx {
            assembler.push(k, r);
        }
        let mut first = Ok(());
        for (k, h) in handles {
            let r = h
                .join()
                .map_err(|_| SimError::AgentThread(k))
                .and_then(|r| r);
            if first.is_ok() {
                first = r;
            }
        }
        first
    });
    // Every node is closed now: nothing of the run stays in shared memory (best
    // effort; a failure here does not spoil the run).
    let _ = ipc.domain.release();
    result?;
    Ok(RunOutcome {
        steps: runner.scenario().steps(),
        interrupted: false,
        ..outcome(assembler.finish())
    })
}

fn outcome(a: crate::assemble::Assembled) -> RunOutcome {
    RunOutcome {
        instants: a.instants,
        events: a.events,
        counts: a.counts,
        ..RunOutcome::default()
    }
}

/// The body of one agent process: connects agent `k`, runs its loop, writes its
/// records to `log` (flushed at every sample, so a killed agent leaves everything
/// before its death).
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
    let transport = faulty(
        runner,
        IceoryxTransport::connect(ipc.options(runner), &links, k)?,
        k,
    )?;
    let mut agent = AgentRunner::new(runner.agent_config(k)?, transport)?;
    let mut failure = None;
    let kill = runner.scenario().kill_step(k);
    let killed = agent.run(every, kill, |r| {
        let flush = !matches!(r, Record::Event(_));
        let w = file
            .record(&r)
            .and_then(|()| if flush { file.flush() } else { Ok(()) });
        if let Err(e) = w {
            failure.get_or_insert(e);
        }
    })?;
    if let Some(e) = failure {
        return Err(log_error(e));
    }
    file.flush().map_err(log_error)?;
    if killed {
        // Die abruptly, as a crash would: no node clean-up, no final sample.
        std::process::exit(KILLED_EXIT);
    }
    Ok(())
}

/// Exit status of an agent process killed by its scenario.
pub const KILLED_EXIT: i32 = 86;

#[allow(clippy::needless_pass_by_value)] // used as `map_err(log_error)`
fn log_error(e: crate::supervisor::SupervisorError) -> SimError {
    SimError::Transport(TransportError::Backend(e.to_string()))
}

/// Launches one process per agent (`command(k, log)` builds agent `k`'s command line,
/// which must end up in [`run_agent_process`] with the same [`IpcRun`]), supervises
/// them (at most `timeout`), then hands their logs, read as they were written, to the
/// run's assembly and `hooks`. Dead nodes left in the domain by an earlier killed run
/// are cleaned up first; at the end, [`Domain::release`] leaves nothing of the domain
/// in shared memory unless another run still uses it.
///
/// # Errors
/// [`SimError::Transport`] if a process cannot be started or a log not read.
pub fn run_processes(
    runner: &Runner,
    ipc: &IpcRun,
    dir: &Path,
    timeout: Duration,
    command: impl Fn(u32, &Path) -> Command,
    hooks: &mut dyn RunHooks,
) -> Result<(RunOutcome, Vec<AgentExit>), SimError> {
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
    let mut assembler = runner.assembler(hooks);
    let mut readers: Vec<Option<AgentLogReader>> =
        logs.iter().map(|p| AgentLogReader::open(p).ok()).collect();
    for e in exits.iter().filter(|e| !e.succeeded()) {
        if e.status.and_then(|s| s.code()) == Some(KILLED_EXIT) {
            continue;
        }
        assembler.event(Event {
            time: 0.0,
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
    // Pull from each log until it has a sample waiting or has ended, then let the
    // assembly hand on every instant that is complete.
    loop {
        let mut progressed = false;
        for (k, reader) in (0u32..).zip(readers.iter_mut()) {
            if assembler.satisfied(k) {
                continue;
            }
            if let Ok(Some(Some(r))) = reader.as_mut().map(AgentLogReader::next_record).transpose()
            {
                assembler.push(k, r);
            } else {
                // The log ended (or cannot be read further): the agent's series ends.
                *reader = None;
                assembler.end(k);
            }
            progressed = true;
        }
        if !progressed {
            break;
        }
    }
    for log in &logs {
        let _ = std::fs::remove_file(log);
    }
    let run = RunOutcome {
        steps: runner.scenario().steps(),
        interrupted: false,
        ..outcome(assembler.finish())
    };
    Ok((run, exits))
}
