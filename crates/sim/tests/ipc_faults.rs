//! Link faults from the scenario file (`[faults]`): the same faulty scenario gives the
//! same trajectory in-process and over iceoryx2, and synchronization survives them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use formation_sim::runner::{LogCollector, Run};
use formation_sim::sample::{Event, NetworkSample, RunLog};
use formation_sim::transport::iceoryx2::Domain;
use formation_sim::transport::iceoryx2::run::{IpcRun, run_threads};
use formation_sim::{Runner, Scenario};

fn ring6(faults: &str) -> Scenario {
    Scenario::from_toml(&ring6_text(faults)).unwrap()
}

fn ring6_text(faults: &str) -> String {
    format!(
        r#"
name = "ring6_faults"
seed = 3
duration = 15.0
step = 0.005

[agents]
kind = "rigid_body"
count = 6
inertia = {{ kind = "principal", values = [1.0, 1.5, 2.0] }}
attitude = {{ kind = "uniform" }}

[graph]
kind = "ring"

[law]
kind = "optimal_norm"
mu = 5.0
alpha = 1.0

{faults}
"#
    )
}

/// The ring with `faults` through the real `formation run --transport iceoryx2
/// --processes --record` in a fresh domain `prefix`: the recording read back, and the
/// domain (to inspect what it left in shared memory).
fn run_processes_cli(faults: &str, prefix: &str) -> (formation_sim::sample::RunLog, Domain) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("ring6.toml");
    std::fs::write(&file, ring6_text(faults)).unwrap();
    let rec = dir.path().join("run.mcap");
    let domain = Domain::unique(prefix).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_formation"))
        .arg("run")
        .arg(&file)
        .args(["--transport", "iceoryx2", "--processes"])
        .args(["--domain", domain.prefix()])
        .arg("--record")
        .arg(&rec)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (formation_sim::record::read(&rec).unwrap(), domain)
}

/// The network disagreement of one instant.
fn disagreement(n: &NetworkSample) -> f64 {
    let i = ring6("").kind().layout().metric("disagreement").unwrap();
    n.values[i]
}

fn final_disagreement(log: &RunLog) -> f64 {
    disagreement(log.network.last().unwrap())
}

/// `events` in one order (time, agent, kind, detail), whatever the order of the run.
fn sorted(events: &[Event]) -> Vec<Event> {
    let mut v = events.to_vec();
    v.sort_by(|a, b| {
        a.time
            .total_cmp(&b.time)
            .then(a.agent.cmp(&b.agent))
            .then_with(|| a.kind.cmp(&b.kind))
            .then_with(|| a.detail.cmp(&b.detail))
    });
    v
}

/// The whole run of `scenario` in process, in turn on one thread.
fn run(scenario: Scenario) -> Run {
    Runner::new(scenario).unwrap().collect().unwrap()
}

/// The run of `runner` on `threads` in-process threads.
fn threaded(runner: &Runner, threads: usize) -> RunLog {
    let mut log = LogCollector::new(runner.scenario().agent_count() as usize);
    runner.run_threaded(threads, &mut log).unwrap();
    log.log
}

/// The run of `runner` over iceoryx2 threads in a fresh domain `prefix`.
fn ipc_threads(runner: &Runner, prefix: &str) -> RunLog {
    let mut log = LogCollector::new(runner.scenario().agent_count() as usize);
    run_threads(
        runner,
        &IpcRun::new(Domain::unique(prefix).unwrap()),
        &mut log,
    )
    .unwrap();
    log.log
}

#[test]
fn twenty_percent_drop_still_synchronizes_and_changes_the_trajectory() {
    let clean = run(ring6(""));
    let lossy = run(ring6("[faults]\ndrop = 0.2\n"));
    assert_ne!(clean.log.agents, lossy.log.agents, "drops must matter");
    let start = disagreement(lossy.log.network.first().unwrap());
    let end = final_disagreement(&lossy.log);
    let clean_end = final_disagreement(&clean.log);
    assert!(
        end < 1e-3 && end < start * 1e-4,
        "{start} -> {end} (clean {clean_end})"
    );
    assert!(clean_end < 1e-3, "{clean_end}");
}

#[test]
fn faulty_scenario_is_bit_identical_in_process_threaded_and_over_iceoryx2_threads() {
    let scenario = ring6(
        "[faults]\ndrop = 0.2\ndelay = 1\n\n[[faults.link]]\nfrom = 0\nto = 1\ndrop = 0.5\ndelay = 3\n",
    );
    let runner = Runner::new(scenario).unwrap();
    let inproc = runner.collect().unwrap();
    let threads = threaded(&runner, 3);
    assert_eq!(threads.agents, inproc.log.agents);
    assert_eq!(threads.network, inproc.log.network);
    assert_eq!(sorted(&threads.events), sorted(&inproc.log.events));
    let ipc = ipc_threads(&runner, "fmt_fault");
    assert_eq!(ipc.agents, inproc.log.agents);
    assert_eq!(ipc.network, inproc.log.network);
    assert_eq!(sorted(&ipc.events), sorted(&inproc.log.events));
    let end = final_disagreement(&inproc.log);
    assert!(end < 1e-2, "{end}");
}

#[test]
fn faulty_scenario_over_formation_run_processes_is_bit_identical_to_in_process() {
    let faults = "[faults]\ndrop = 0.2\ndelay = 1\n\n[[faults.link]]\nfrom = 0\nto = 1\ndrop = 0.5\ndelay = 3\n";
    let inproc = run(ring6(faults));
    let (back, _) = run_processes_cli(faults, "fmt_fproc");
    assert_eq!(back.agents, inproc.log.agents);
    assert_eq!(back.network, inproc.log.network);
    assert_eq!(drops(&back.events), drops(&inproc.log.events));
    assert_eq!(back.events, inproc.log.events);
}

#[test]
fn bad_faults_are_rejected_with_their_key_path() {
    for (faults, path) in [
        ("[faults]\ndrop = 1.5\n", "faults.drop"),
        ("[[faults.link]]\nfrom = 0\nto = 9\n", "faults.link[0].to"),
        (
            "[[faults.link]]\nfrom = 0\nto = 1\ndrop = -0.1\n",
            "faults.link[0].drop",
        ),
    ] {
        let err = Scenario::from_toml(&ring6_text(faults))
            .unwrap_err()
            .to_string();
        assert!(err.contains(path), "{faults}: {err}");
    }
    let err = Scenario::from_toml(&ring6_text("[faults]\nloss = 0.1\n"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("loss"), "{err}");
}

#[test]
fn a_killed_agent_stops_its_neighbours_see_it_dead_and_the_survivors_synchronize() {
    let runner = Runner::new(ring6(
        "[faults]\ndrop = 0.1\n\n[[faults.kill]]\nagent = 2\ntime = 3.0\n",
    ))
    .unwrap();
    let run = runner.collect().unwrap();
    let threaded = threaded(&runner, 2);
    assert_eq!(threaded.agents, run.log.agents);
    assert_eq!(threaded.network, run.log.network);

    let dead = &run.log.agents[2];
    let last = dead.last().unwrap().time;
    assert!((2.9..=3.0).contains(&last), "{last}");
    let full = run.log.agents[0].len();
    assert!(dead.len() < full);
    // The observer keeps going over the survivors to the end.
    assert_eq!(run.log.network.len(), full);
    assert!((run.log.network.last().unwrap().time - 15.0).abs() < 1e-9);

    let kinds = |kind: &str| {
        run.log
            .events
            .iter()
            .filter(|e| e.kind == kind)
            .map(|e| e.agent)
            .collect::<Vec<_>>()
    };
    assert_eq!(kinds("agent_killed"), vec![2]);
    // One report per neighbour that saw agent 2 die.
    let seen = kinds("agent_dead");
    assert_eq!(seen, vec![2, 2]);
    assert!(!kinds("message_dropped").is_empty());
    // The threads report the same events.
    assert_eq!(sorted(&threaded.events), sorted(&run.log.events));

    let at_kill = disagreement(run.log.network.iter().find(|s| s.time >= 3.0).unwrap());
    let end = final_disagreement(&run.log);
    assert!(end < 5e-3 && end < at_kill * 1e-2, "{at_kill} -> {end}");
}

#[test]
fn kills_are_validated() {
    for (faults, path) in [
        (
            "[[faults.kill]]\nagent = 6\ntime = 1.0\n",
            "faults.kill[0].agent",
        ),
        (
            "[[faults.kill]]\nagent = 1\ntime = 99.0\n",
            "faults.kill[0].time",
        ),
    ] {
        let err = Scenario::from_toml(&ring6_text(faults))
            .unwrap_err()
            .to_string();
        assert!(err.contains(path), "{faults}: {err}");
    }
}

fn kinds(events: &[formation_sim::sample::Event], kind: &str) -> Vec<u32> {
    let mut v: Vec<u32> = events
        .iter()
        .filter(|e| e.kind == kind)
        .map(|e| e.agent)
        .collect();
    v.sort_unstable();
    v
}

const KILL: &str = "[faults]\ndrop = 0.1\n\n[[faults.kill]]\nagent = 2\ntime = 3.0\n";

#[test]
fn a_scenario_kill_over_iceoryx2_threads_is_detected_and_the_survivors_synchronize() {
    let runner = Runner::new(ring6(KILL)).unwrap();
    let log = ipc_threads(&runner, "fmt_kthr");
    assert_eq!(kinds(&log.events, "agent_killed"), vec![2]);
    assert_eq!(kinds(&log.events, "agent_dead"), vec![2, 2]);
    let inproc = runner.collect().unwrap();
    assert_eq!(drops(&log.events), drops(&inproc.log.events));
    let full = log.agents[0].len();
    assert!(log.agents[2].len() < full);
    assert_eq!(log.network.len(), full);
    let end = final_disagreement(&log);
    assert!(end < 5e-3, "{end}");
}

#[test]
fn a_scenario_kill_under_formation_run_processes_is_recorded_and_survivors_synchronize() {
    let (back, domain) = run_processes_cli(KILL, "fmt_kproc");
    assert_eq!(kinds(&back.events, "agent_killed"), vec![2]);
    assert_eq!(kinds(&back.events, "agent_dead"), vec![2, 2]);
    assert!(!kinds(&back.events, "message_dropped").is_empty());
    // The killed agent's stale node and the domain's management segment are gone.
    assert_eq!(domain.node_counts().unwrap(), (0, 0));
    assert!(domain.management_segments().is_empty());
    let end = back.network.last().unwrap();
    assert!((end.time - 15.0).abs() < 1e-9, "{}", end.time);
    assert!(disagreement(end) < 5e-3, "{}", disagreement(end));
}

/// The `message_dropped` events of a run: (agent, time, detail), sorted.
fn drops(events: &[formation_sim::sample::Event]) -> Vec<(u32, u64, String)> {
    let mut v: Vec<_> = events
        .iter()
        .filter(|e| e.kind == "message_dropped")
        .map(|e| (e.agent, e.time.to_bits(), e.detail.clone()))
        .collect();
    v.sort();
    v
}

#[test]
fn message_drops_are_recorded_alike_in_process_over_iceoryx2_threads_and_processes() {
    let faults = "[faults]\ndrop = 0.2\n";
    let runner = Runner::new(ring6(faults)).unwrap();
    let inproc = drops(&runner.collect().unwrap().log.events);
    // Every agent of the ring loses some of its neighbours' messages.
    assert_eq!(
        inproc.iter().map(|d| d.0).collect::<Vec<_>>(),
        (0..6).collect::<Vec<_>>()
    );
    let threads = ipc_threads(&runner, "fmt_dthr");
    assert_eq!(drops(&threads.events), inproc);

    let (back, _) = run_processes_cli(faults, "fmt_dproc");
    assert_eq!(drops(&back.events), inproc);
}
