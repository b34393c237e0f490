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

use std::os::unix::process::parent_id;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use super::{Domain, IceoryxTransport, IpcOptions, Links, SyncMode, unique_token};
use crate::agent::{AgentRunner, Record};
use crate::error::SimError;
use crate::runner::{RunHooks, RunOutcome, Runner};
use crate::sample::Event;
use crate::stop::StopAgreement;
use crate::supervisor::{AgentExit, AgentLog, AgentLogReader, Supervisor};
use crate::transport::faults::LinkFaults;
use crate::transport::{Transport, TransportError};
use formation_wire::StateMessage;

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
    run_threads_until(runner, ipc, &AtomicBool::new(false), hooks)
}

/// [`run_threads`], stopping between steps once `cancel` is set (Ctrl-C) or `hooks`
/// cancel: the agents agree on a last step none has passed
/// ([`StopAgreement`]), each carries it out and ends as a finished run ends, and the
/// outcome says [`RunOutcome::interrupted`] — the hooks saw what they see from the
/// sequential run stopped after the same step.
///
/// # Errors
/// As [`run_threads`].
pub fn run_threads_until(
    runner: &Runner,
    ipc: &IpcRun,
    cancel: &AtomicBool,
    hooks: &mut dyn RunHooks,
) -> Result<RunOutcome, SimError> {
    let links = links_of(runner)?;
    let n = runner.scenario().agent_count();
    let total = runner.scenario().steps();
    let every = runner.scenario().record.every.max(1);
    let (tx, rx) = mpsc::sync_channel::<(u32, Record)>(4 * n as usize + 64);
    let stop = StopAgreement::new(cancel, n as usize);
    let stop = &stop;
    let mut assembler = runner.assembler_with_progress(hooks);
    let result = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..n)
            .map(|k| {
                let (links, tx) = (&links, tx.clone());
                let options = ipc.options(runner);
                let handle = scope.spawn(move || -> Result<u64, SimError> {
                    let transport =
                        faulty(runner, IceoryxTransport::connect(options, links, k)?, k)?;
                    let mut agent = AgentRunner::new(runner.agent_config(k)?, transport)?;
                    let kill = runner.scenario().kill_step(k);
                    agent.run_until(
                        every,
                        kill,
                        |step, _| stop.allows(k as usize, step),
                        |r| {
                            let _ = tx.send((k, r));
                        },
                    )?;
                    // Dropping the agent closes its node: its neighbours see it gone.
                    Ok(agent.stop_at())
                });
                (k, handle)
            })
            .collect();
        drop(tx);
        for (k, r) in rx {
            assembler.push(k, r);
            if assembler.hooks().cancelled() {
                cancel.store(true, Ordering::Relaxed);
            }
        }
        let mut first = Ok(u64::MAX);
        for (k, h) in handles {
            let r = h
                .join()
                .map_err(|_| SimError::AgentThread(k))
                .and_then(|r| r);
            first = match (first, r) {
                (Ok(a), Ok(b)) => Ok(a.min(b)),
                (Err(e), _) | (_, Err(e)) => Err(e),
            };
        }
        first
    });
    // Every node is closed now: nothing of the run stays in shared memory (best
    // effort; a failure here does not spoil the run).
    let _ = ipc.domain.release();
    // The last step agreed on: by a cancellation, or after an end condition.
    let agreed = result?;
    let steps = stop
        .last()
        .map_or(total, |last| last.min(total))
        .min(agreed);
    Ok(RunOutcome::new(steps, total, assembler.finish()))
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
    run_agent_process_until(runner, ipc, k, log, &AtomicBool::new(false))
}

/// [`run_agent_process`], stopping the run between steps when `cancel` is raised (the
/// process's own Ctrl-C), the supervisor asks for it (its [`stop_request`] file) or
/// the supervisor is gone (the process's parent changed), both looked for every
/// [`REQUEST_EVERY`] steps: the agent proposes a last step
/// [`flood_margin`] steps ahead, floods it to its neighbours in its messages, and
/// every agent ends after the smallest step proposed (see [`crate::stop`]).
///
/// # Errors
/// As [`run_agent_process`].
pub fn run_agent_process_until(
    runner: &Runner,
    ipc: &IpcRun,
    k: u32,
    log: &Path,
    cancel: &AtomicBool,
) -> Result<(), SimError> {
    let request = stop_request(log.parent().unwrap_or(Path::new(".")), &ipc.run);
    let margin = flood_margin(runner.scenario());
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
    // An agent whose supervisor is gone (killed, say) ends the run with its neighbours
    // as if asked to: nobody is left to read what it writes.
    let supervisor = parent_id();
    let asks = |step: u64, stop: &mut u64| {
        if *stop == StateMessage::NO_STOP
            && (cancel.load(Ordering::Relaxed)
                || (step % REQUEST_EVERY == 1 && (request.exists() || parent_id() != supervisor)))
        {
            *stop = step.saturating_add(margin);
        }
        true
    };
    let killed = agent.run_until(every, kill, asks, |r| {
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

/// The file by which the supervisor of run `run`, whose logs are in `dir`, asks its
/// agent processes to stop.
pub fn stop_request(dir: &Path, run: &str) -> PathBuf {
    dir.join(format!("{run}.stop"))
}

/// How often (in steps) an agent process looks for its [`stop_request`].
pub const REQUEST_EVERY: u64 = 8;

/// How far ahead of its current step an agent proposes to stop, so that the proposal
/// reaches every agent before any passes it. In lockstep an agent is at most
/// `1 + delay` steps ahead of a neighbour and a proposal travels one hop per
/// `1 + delay` steps, so over any path of the graph (at most `n − 1` hops, whatever
/// the topology switches and deaths make of it) both the skew and the travel are
/// bounded by `(n − 1)(1 + delay)`; twice that, plus the [`REQUEST_EVERY`] the agents
/// may be apart in seeing the request and a few steps for dropped messages, is the
/// margin.
pub fn flood_margin(scenario: &crate::Scenario) -> u64 {
    let n = u64::from(scenario.agent_count());
    let delay = scenario
        .faults
        .link
        .iter()
        .filter_map(|l| l.delay)
        .fold(scenario.faults.delay, u64::max);
    2 * n.saturating_sub(1) * (1 + delay) + 2 * REQUEST_EVERY + 8
}

/// Exit status of an agent process killed by its scenario.
pub const KILLED_EXIT: i32 = 86;

#[allow(clippy::needless_pass_by_value)] // used as `map_err(log_error)`
fn log_error(e: crate::supervisor::SupervisorError) -> SimError {
    SimError::Transport(TransportError::Backend(e.to_string()))
}

/// The agent processes that failed, each with how ([`failure_of`]); the error files are
/// removed. Every agent failed: [`SimError::AgentsFailed`] (the logs are removed too).
fn failures(
    exits: &[AgentExit],
    errors: &[PathBuf],
    logs: &[PathBuf],
) -> Result<Vec<(u32, String)>, SimError> {
    let failures: Vec<(u32, String)> = exits
        .iter()
        .filter(|e| !e.succeeded() && e.status.and_then(|s| s.code()) != Some(KILLED_EXIT))
        .map(|e| (e.agent, failure_of(e, errors.get(e.agent as usize))))
        .collect();
    for err in errors {
        let _ = std::fs::remove_file(err);
    }
    if let Some((agent, why)) = failures.first()
        && failures.len() == exits.len()
    {
        for log in logs {
            let _ = std::fs::remove_file(log);
        }
        return Err(SimError::AgentsFailed {
            agents: u32::try_from(exits.len()).unwrap_or(u32::MAX),
            reason: format!("agent {agent}: {why}"),
        });
    }
    Ok(failures)
}

/// How an agent process failed: its status, its run time and the last line of its
/// error output (`err`), if it wrote any.
fn failure_of(e: &AgentExit, err: Option<&PathBuf>) -> String {
    let status = e
        .status
        .map_or_else(|| "killed".to_owned(), |s| s.to_string());
    let said = err
        .and_then(|p| std::fs::read(p).ok())
        .map(|bytes| {
            // The last line is the error; the file may hold a long log before it.
            let tail = &bytes[bytes.len().saturating_sub(4096)..];
            String::from_utf8_lossy(tail)
                .lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .map(|l| l.trim().to_owned())
                .unwrap_or_default()
        })
        .unwrap_or_default();
    if said.is_empty() {
        format!("{status} after {:?}", e.elapsed)
    } else {
        format!("{status} after {:?}: {said}", e.elapsed)
    }
}

/// Launches one process per agent (`command(k, log)` builds agent `k`'s command line,
/// which must end up in [`run_agent_process`] with the same [`IpcRun`]), supervises
/// them (at most `timeout`), then hands their logs, read as they were written, to the
/// run's assembly and `hooks`. Dead nodes left in the domain by an earlier killed run
/// are cleaned up first; at the end, [`Domain::release`] leaves nothing of the domain
/// in shared memory unless another run still uses it.
///
/// # Errors
/// [`SimError::Transport`] if a process cannot be started or a log not read,
/// [`SimError::AgentsFailed`] if every agent process failed (the reason of the first:
/// its exit status and its last line of error output). A run in which only some fail
/// goes on without them, each failure an `agent_exit` event.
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
    // Each agent's error output goes to a file beside its log, so that a failure can
    // say why.
    let errors: Vec<PathBuf> = logs.iter().map(|l| l.with_extension("err")).collect();
    let commands = logs
        .iter()
        .zip(&errors)
        .zip(0..n)
        .map(|((log, err), k)| {
            let mut c = command(k, log);
            if let Ok(f) = std::fs::File::create(err) {
                c.stderr(f);
            }
            (k, c)
        })
        .collect();
    let request = stop_request(dir, &ipc.run);
    let _ = std::fs::remove_file(&request);
    let supervisor = Supervisor::launch(commands).map_err(log_error)?;
    let mut requested = false;
    let mut failed = None;
    let exits = supervisor
        .wait_with(timeout, || {
            if !requested && hooks.cancelled() {
                requested = true;
                if let Err(e) = std::fs::write(&request, b"stop\n") {
                    failed = Some(e);
                }
            }
        })
        .map_err(log_error)?;
    let _ = std::fs::remove_file(&request);
    if let Some(e) = failed {
        return Err(SimError::Transport(TransportError::Backend(format!(
            "cannot ask the agents to stop ({}): {e}",
            request.display()
        ))));
    }
    // Removes killed agents' stale nodes and, the domain then empty, its management
    // segment (best effort; a failure here does not spoil the run).
    let _ = ipc.domain.release();
    let failures = failures(&exits, &errors, &logs)?;
    let mut assembler = runner.assembler_with_progress(hooks);
    let mut readers: Vec<Option<AgentLogReader>> =
        logs.iter().map(|p| AgentLogReader::open(p).ok()).collect();
    for (agent, why) in failures {
        assembler.event(Event {
            time: 0.0,
            agent,
            kind: "agent_exit".to_owned(),
            detail: format!("the process of agent {agent} ended abnormally: {why}"),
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
    let total = runner.scenario().steps();
    let assembled = assembler.finish();
    // The agents ended after the last step they agreed on (all of them, if no stop was
    // asked for, by the supervisor or by an agent's own signal): the last instant's.
    let steps = assembled.last_step.min(total);
    Ok((RunOutcome::new(steps, total, assembled), exits))
}
