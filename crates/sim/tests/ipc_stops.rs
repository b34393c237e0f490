//! Stopping runs over iceoryx2 between steps: a cancelling hook, SIGINT to the
//! command, a terminal's Ctrl-C to the whole process group, a signal to one agent, the
//! supervisor killed. Every agent ends after the same step (the run is the sequential
//! one stopped there, bit for bit), the command exits 130 with a whole recording, and
//! no process or node is left.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;
use std::time::Duration;

use formation_sim::record;
use formation_sim::runner::{Fanout, LogCollector};
use formation_sim::transport::iceoryx2::Domain;
use formation_sim::transport::iceoryx2::run::{IpcRun, run_processes};
use formation_sim::{Runner, Scenario};

/// Every shared-memory object whose name holds the domain's prefix.
fn shm_leftovers(domain: &Domain) -> Vec<String> {
    iceoryx2_bb_posix::shared_memory::SharedMemory::list()
        .iter()
        .map(ToString::to_string)
        .filter(|name| name.contains(domain.prefix()))
        .collect()
}

/// Cancels the sequential run once `after` steps are done.
struct StopAfter {
    after: u64,
    stop: bool,
}

impl formation_sim::runner::RunHooks for StopAfter {
    fn progress(&mut self, done: u64, _total: u64) {
        self.stop |= done >= self.after;
    }

    fn cancelled(&mut self) -> bool {
        self.stop
    }
}

/// Counts the progress reports of a run.
#[derive(Default)]
struct Reports {
    last: u64,
    count: u64,
}

impl formation_sim::runner::RunHooks for Reports {
    fn progress(&mut self, done: u64, _total: u64) {
        assert!(
            done >= self.last,
            "progress went back from {} to {done}",
            self.last
        );
        self.last = done;
        self.count += 1;
    }
}

#[test]
fn a_cancelled_iceoryx2_thread_run_stops_every_agent_after_the_same_step() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let runner =
        Runner::new(Scenario::from_toml(include_str!("data/long_ring4.toml")).unwrap()).unwrap();
    let total = runner.scenario().steps();
    let domain = Domain::unique("fmt_rcancel").unwrap();
    // GIVEN a run over iceoryx2 threads, cancelled from another thread while it runs
    let cancel = AtomicBool::new(false);
    let (run, log, reports) = std::thread::scope(|scope| {
        let handle = scope.spawn(|| {
            let mut log = LogCollector::new(4);
            let mut reports = Reports::default();
            let run = formation_sim::transport::iceoryx2::run::run_threads_until(
                &runner,
                &IpcRun::new(domain.clone()),
                &cancel,
                &mut Fanout(vec![&mut log, &mut reports]),
            );
            (run, log.log, reports)
        });
        std::thread::sleep(Duration::from_millis(500));
        cancel.store(true, Ordering::SeqCst);
        handle.join().unwrap()
    });
    let run = run.unwrap();
    // THEN it stopped between steps, well before its end, every agent after the same
    // step, and reported its progress on the way
    assert!(run.interrupted);
    assert!(run.steps >= 1 && run.steps < total, "{} steps", run.steps);
    let n = log.network.len();
    assert!(log.agents.iter().all(|a| a.len() == n));
    assert!(
        reports.count > 1 && reports.last <= run.steps,
        "{} reports",
        reports.count
    );
    assert_eq!(shm_leftovers(&domain), Vec::<String>::new());
    // AND its log is the sequential run's stopped after the same step, bit for bit
    let mut stop = StopAfter {
        after: run.steps,
        stop: false,
    };
    let mut sequential_log = LogCollector::new(4);
    let sequential = runner
        .run(&mut Fanout(vec![&mut stop, &mut sequential_log]))
        .unwrap();
    assert_eq!(sequential.steps, run.steps);
    assert_eq!(sequential_log.log.agents, log.agents);
    assert_eq!(sequential_log.log.network, log.network);
}

/// Cancels a run once `after` has passed since its first question.
struct CancelAfter {
    after: Duration,
    since: Option<std::time::Instant>,
}

impl formation_sim::runner::RunHooks for CancelAfter {
    fn cancelled(&mut self) -> bool {
        self.since
            .get_or_insert_with(std::time::Instant::now)
            .elapsed()
            >= self.after
    }
}

/// The sequential run of `runner` stopped after `steps` steps.
fn sequential_stopped(runner: &Runner, steps: u64) -> formation_sim::sample::RunLog {
    let mut stop = StopAfter {
        after: steps,
        stop: false,
    };
    let mut log = LogCollector::new(runner.scenario().agent_count() as usize);
    let outcome = runner.run(&mut Fanout(vec![&mut stop, &mut log])).unwrap();
    assert_eq!(outcome.steps, steps);
    log.log
}

#[test]
fn a_cancelled_iceoryx2_process_run_stops_every_agent_after_the_same_step() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("long.toml");
    std::fs::write(&file, include_str!("data/long_ring4.toml")).unwrap();
    let runner =
        Runner::new(Scenario::from_toml(include_str!("data/long_ring4.toml")).unwrap()).unwrap();
    let total = runner.scenario().steps();
    let ipc = IpcRun::new(Domain::unique("fmt_pcancel").unwrap());
    // GIVEN agent processes of a run far longer than the test, cancelled after 1.5 s
    let mut cancel = CancelAfter {
        after: Duration::from_millis(1500),
        since: None,
    };
    let mut log = LogCollector::new(4);
    let (outcome, exits) = run_processes(
        &runner,
        &ipc,
        dir.path(),
        Duration::from_secs(120),
        |k, log| {
            let mut c = Command::new(env!("CARGO_BIN_EXE_formation"));
            c.arg("agent")
                .arg(&file)
                .args(["--agent", &k.to_string()])
                .args(["--domain", ipc.domain.prefix()])
                .args(["--run", &ipc.run])
                .arg("--log")
                .arg(log);
            c
        },
        &mut Fanout(vec![&mut log, &mut cancel]),
    )
    .unwrap();
    // THEN every process ended cleanly, after the same step, well before the end
    assert!(
        exits
            .iter()
            .all(formation_sim::supervisor::AgentExit::succeeded),
        "{exits:?}"
    );
    assert!(outcome.interrupted);
    assert!(
        outcome.steps > 1 && outcome.steps < total,
        "{}",
        outcome.steps
    );
    assert!(log.log.events.is_empty(), "{:?}", log.log.events);
    let n = log.log.network.len();
    assert!(log.log.agents.iter().all(|a| a.len() == n));
    assert_eq!(ipc.domain.node_counts().unwrap(), (0, 0));
    // AND the log is the sequential run's stopped after that step, bit for bit
    let expected = sequential_stopped(&runner, outcome.steps);
    assert_eq!(log.log.agents, expected.agents);
    assert_eq!(log.log.network, expected.network);
}

/// `formation run long.toml --transport iceoryx2 [--processes] --record …`, sent SIGINT
/// after a second (to the command alone, or to its whole process group as a terminal's
/// Ctrl-C does): exit status, the recording, and whether any process is left.
fn interrupt_cli(
    group: bool,
    processes: bool,
    prefix: &str,
) -> (Option<i32>, formation_sim::sample::RunLog) {
    use std::os::unix::process::CommandExt;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("long.toml");
    std::fs::write(&file, include_str!("data/long_ring4.toml")).unwrap();
    let rec = dir.path().join("run.mcap");
    let domain = Domain::unique(prefix).unwrap();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_formation"));
    cmd.arg("run")
        .arg(&file)
        .args(["--transport", "iceoryx2"])
        .args(if processes { &["--processes"][..] } else { &[] })
        .args(["--domain", domain.prefix()])
        .arg("--record")
        .arg(&rec)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null());
    if group {
        cmd.process_group(0);
    }
    let mut child = cmd.spawn().unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let target = if group {
        format!("-{}", child.id())
    } else {
        child.id().to_string()
    };
    let sent = Command::new("kill")
        .args(["-INT", "--", &target])
        .status()
        .unwrap();
    assert!(sent.success());
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "no exit 20 s after SIGINT"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(
        started.elapsed() < Duration::from_secs(5),
        "{:?} to stop",
        started.elapsed()
    );
    assert_eq!(domain.node_counts().unwrap(), (0, 0), "agents left running");
    (status.code(), record::read(&rec).unwrap())
}

fn check_interrupted_recording(log: &formation_sim::sample::RunLog) {
    let runner =
        Runner::new(Scenario::from_toml(include_str!("data/long_ring4.toml")).unwrap()).unwrap();
    let n = log.network.len();
    assert!(n > 1);
    assert!(log.agents.iter().all(|a| a.len() == n));
    let last = log.network.last().unwrap().time;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let steps = (last / runner.scenario().step).round() as u64;
    let expected = sequential_stopped(&runner, steps);
    assert_eq!(log.agents, expected.agents);
    assert_eq!(log.network, expected.network);
}

#[test]
fn sigint_to_a_process_run_stops_it_between_steps_with_exit_130_and_a_whole_recording() {
    let (code, log) = interrupt_cli(false, true, "fmt_sigint");
    assert_eq!(code, Some(130));
    check_interrupted_recording(&log);
}

#[test]
fn a_terminal_ctrl_c_to_a_process_run_stops_every_agent_after_the_same_step() {
    let (code, log) = interrupt_cli(true, true, "fmt_sigpg");
    assert_eq!(code, Some(130));
    check_interrupted_recording(&log);
}

#[test]
fn sigint_to_a_thread_run_over_iceoryx2_stops_it_between_steps_with_exit_130() {
    let (code, log) = interrupt_cli(false, false, "fmt_sigthr");
    assert_eq!(code, Some(130));
    check_interrupted_recording(&log);
}

/// The agent processes of the running command `pid`, in launch order (agent 0 first).
fn agent_pids(pid: u32) -> Vec<String> {
    std::fs::read_to_string(format!("/proc/{pid}/task/{pid}/children"))
        .unwrap()
        .split_whitespace()
        .map(str::to_owned)
        .collect()
}

fn signal(name: &str, pid: &str) {
    assert!(
        Command::new("kill")
            .args([&format!("-{name}"), "--", pid])
            .status()
            .unwrap()
            .success()
    );
}

#[test]
fn a_signal_during_a_wait_is_no_failure_and_an_agent_may_ask_for_the_stop() {
    // GIVEN a process run of the long ring
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("long.toml");
    std::fs::write(&file, include_str!("data/long_ring4.toml")).unwrap();
    let rec = dir.path().join("run.mcap");
    let domain = Domain::unique("fmt_sigwait").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_formation"))
        .arg("run")
        .arg(&file)
        .args(["--transport", "iceoryx2", "--processes"])
        .args(["--domain", domain.prefix()])
        .arg("--record")
        .arg(&rec)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(800));
    let agents = agent_pids(child.id());
    assert_eq!(agents.len(), 4, "{agents:?}");
    // WHEN agent 0 is stopped (SIGSTOP), so that its neighbours block waiting for it,
    // its neighbour 1 gets a SIGTERM in that wait, and agent 0 is continued 150 ms on
    signal("STOP", &agents[0]);
    std::thread::sleep(Duration::from_millis(100));
    signal("TERM", &agents[1]);
    std::thread::sleep(Duration::from_millis(50));
    signal("CONT", &agents[0]);
    let status = child.wait().unwrap();
    // THEN the interrupted wait is no failure, and the agent's own stop request ends
    // the whole run between steps: exit 130, nobody dead, the recording whole
    assert_eq!(status.code(), Some(130));
    let log = record::read(&rec).unwrap();
    let deaths: Vec<_> = log
        .events
        .iter()
        .filter(|e| e.kind != "message_dropped")
        .collect();
    assert!(deaths.is_empty(), "{deaths:?}");
    check_interrupted_recording(&log);
    assert_eq!(domain.node_counts().unwrap(), (0, 0));
}

/// Whether process `pid` still runs (an ended one may stay a zombie until whoever
/// inherited it reaps it).
fn running(pid: &str) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat")).is_ok_and(|stat| {
        let state = stat
            .rsplit(')')
            .next()
            .and_then(|r| r.split_whitespace().next());
        !matches!(state, Some("Z" | "X"))
    })
}

#[test]
fn agent_processes_end_with_their_supervisor() {
    // GIVEN a process run of the long ring
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("long.toml");
    std::fs::write(&file, include_str!("data/long_ring4.toml")).unwrap();
    let domain = Domain::unique("fmt_orphan").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_formation"))
        .arg("run")
        .arg(&file)
        .args(["--transport", "iceoryx2", "--processes"])
        .args(["--domain", domain.prefix()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(800));
    let agents = agent_pids(child.id());
    assert_eq!(agents.len(), 4, "{agents:?}");
    // WHEN the supervisor is killed outright
    signal("KILL", &child.id().to_string());
    child.wait().unwrap();
    // THEN its agents end together within a second, leaving no node behind
    let started = std::time::Instant::now();
    while agents.iter().any(|p| running(p)) {
        assert!(
            started.elapsed() < Duration::from_secs(5),
            "agents still running {:?} after their supervisor died",
            started.elapsed()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        started.elapsed() < Duration::from_secs(1),
        "{:?}",
        started.elapsed()
    );
    assert_eq!(domain.node_counts().unwrap(), (0, 0));
}
