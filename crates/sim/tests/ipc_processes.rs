//! Agents as separate processes over iceoryx2, launched and supervised like
//! `formation run --transport iceoryx2 --processes` does.
//!
//! The agent processes are this test binary itself, re-executed with
//! `--exact agent_process_entry` and the agent's parameters in an environment variable;
//! without that variable the entry test returns at once.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::cast_possible_truncation,
    clippy::cast_precision_loss
)]

mod ipc_common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use formation_sim::sample::AgentSample;
use formation_sim::supervisor::{AgentLog, Supervisor, merge_agent_logs, run_agent_loop};
use formation_sim::transport::iceoryx2::{Domain, IceoryxTransport, Links};
use ipc_common::{
    ConsensusAgent, Shared, TestDomain, disagreement, lockstep, neighbour_lists, ring,
    sample_attitude, tree13,
};

const ENV: &str = "FORMATION_IPC_TEST_AGENT";
const SEED: u64 = 0x5eed;

fn graph(name: &str) -> (usize, Vec<(u32, u32)>) {
    match name {
        "tree13" => (13, tree13()),
        "ring6" => (6, ring(6)),
        other => panic!("unknown graph {other}"),
    }
}

fn unix_nanos() -> u128 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap()
        .as_nanos()
}

/// The agent process: connects, runs the per-agent loop, writes its log.
#[test]
fn agent_process_entry() {
    let Ok(spec) = std::env::var(ENV) else {
        return;
    };
    let f: Vec<&str> = spec.split(';').collect();
    let [
        prefix,
        run,
        agent,
        graph_name,
        steps,
        log_path,
        deadline_ms,
        death_path,
    ] = f[..]
    else {
        panic!("bad spec {spec}");
    };
    let agent: u32 = agent.parse().unwrap();
    let steps: u64 = steps.parse().unwrap();
    let (n, edges) = graph(graph_name);
    let links = Links::undirected(n, &edges).unwrap();
    let lists = neighbour_lists(n, &edges);
    let mut options = lockstep(Domain::new(prefix).unwrap(), run);
    options.deadline = Duration::from_millis(deadline_ms.parse().unwrap());
    let mut transport = IceoryxTransport::connect(options, &links, agent).unwrap();
    let mut log = AgentLog::create(Path::new(log_path)).unwrap();
    let mut consensus = ConsensusAgent::new(agent, SEED);
    run_agent_loop(
        &mut transport,
        &mut consensus,
        &lists[agent as usize],
        steps,
        |sample, events| {
            log.sample(sample).unwrap();
            for e in &events {
                log.event(e).unwrap();
                if e.kind == "agent_dead" {
                    let mut f = std::fs::OpenOptions::new()
                        .create(true)
                        .append(true)
                        .open(death_path)
                        .unwrap();
                    // One write of the whole line: both neighbours append to the
                    // file at about the same time, and a formatted write would be
                    // several system calls that interleave.
                    let line = format!("{} {}\n", e.agent, unix_nanos());
                    f.write_all(line.as_bytes()).unwrap();
                }
            }
            log.flush().unwrap();
        },
    )
    .unwrap();
    log.flush().unwrap();
}

struct ProcessRun {
    supervisor: Supervisor,
    logs: Vec<PathBuf>,
    deaths: PathBuf,
}

fn launch(domain: &Domain, run: &str, graph_name: &str, steps: u64, dir: &Path) -> ProcessRun {
    launch_with_deadline(domain, run, graph_name, steps, dir, 5000)
}

fn launch_with_deadline(
    domain: &Domain,
    run: &str,
    graph_name: &str,
    steps: u64,
    dir: &Path,
    deadline_ms: u64,
) -> ProcessRun {
    let (n, _) = graph(graph_name);
    let exe = std::env::current_exe().unwrap();
    let deaths = dir.join(format!("{run}-deaths.txt"));
    let mut commands = Vec::new();
    let mut logs = Vec::new();
    for k in 0..n as u32 {
        let log = dir.join(format!("{run}-agent-{k}.log"));
        let spec = format!(
            "{};{run};{k};{graph_name};{steps};{};{};{}",
            domain.prefix(),
            log.display(),
            deadline_ms,
            deaths.display()
        );
        let mut c = Command::new(&exe);
        c.args([
            "--exact",
            "agent_process_entry",
            "--nocapture",
            "--test-threads",
            "1",
        ])
        .env(ENV, spec)
        .stdout(Stdio::null())
        .stderr(Stdio::null());
        commands.push((k, c));
        logs.push(log);
    }
    ProcessRun {
        supervisor: Supervisor::launch(commands).unwrap(),
        logs,
        deaths,
    }
}

fn reference(graph_name: &str, steps: u64) -> Vec<Vec<AgentSample>> {
    let (n, edges) = graph(graph_name);
    let lists = neighbour_lists(n, &edges);
    let shared = Shared::new(n);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..n as u32)
            .map(|k| {
                let mut t = shared.endpoint(k);
                let lists = &lists;
                scope.spawn(move || {
                    let mut agent = ConsensusAgent::new(k, SEED);
                    let mut out = Vec::new();
                    run_agent_loop(&mut t, &mut agent, &lists[k as usize], steps, |s, _| {
                        out.push(s.clone());
                    })
                    .unwrap();
                    out
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

fn assert_identical(a: &[Vec<AgentSample>], b: &[Vec<AgentSample>]) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.len(), y.len(), "agent {k}: sample counts differ");
        if let Some(i) = (0..x.len()).find(|&i| x[i] != y[i]) {
            panic!("agent {k}: first difference at sample {i}");
        }
    }
}

#[test]
fn tree13_as_processes_is_bit_identical_to_in_process_and_threads() {
    let steps = 300;
    let dir = tempfile::tempdir().unwrap();
    let domain = TestDomain::unique("fmt_ptree");
    let run = launch(&domain, "ptree", "tree13", steps, dir.path());
    let exits = run.supervisor.wait(Duration::from_secs(120)).unwrap();
    assert!(
        exits
            .iter()
            .all(formation_sim::supervisor::AgentExit::succeeded),
        "{exits:?}"
    );
    let log = merge_agent_logs(&run.logs).unwrap();
    assert!(log.events.is_empty(), "{:?}", log.events);
    let expected = reference("tree13", steps);
    assert_identical(&expected, &log.agents);

    // Threads over iceoryx2 agree too.
    let (n, edges) = graph("tree13");
    let links = Links::undirected(n, &edges).unwrap();
    let lists = neighbour_lists(n, &edges);
    let threads_domain = TestDomain::unique("fmt_ttree");
    let threads: Vec<Vec<AgentSample>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..n as u32)
            .map(|k| {
                let (links, lists, d) = (&links, &lists, &threads_domain);
                scope.spawn(move || {
                    let mut o = lockstep(Domain::clone(d), "ttree");
                    o.deadline = Duration::from_secs(5);
                    let mut t = IceoryxTransport::connect(o, links, k).unwrap();
                    let mut agent = ConsensusAgent::new(k, SEED);
                    let mut out = Vec::new();
                    run_agent_loop(&mut t, &mut agent, &lists[k as usize], steps, |s, _| {
                        out.push(s.clone());
                    })
                    .unwrap();
                    out
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_identical(&expected, &threads);
    // Every node of both runs left cleanly.
    assert_eq!(domain.node_counts().unwrap(), (0, 0));
    assert_eq!(threads_domain.node_counts().unwrap(), (0, 0));
}

fn count_lines(path: &Path) -> usize {
    std::fs::read_to_string(path).map_or(0, |s| s.lines().count())
}

#[test]
fn killing_one_agent_of_a_ring_leaves_the_survivors_synchronizing() {
    let steps = 6000;
    let victim = 3u32;
    let dir = tempfile::tempdir().unwrap();
    let domain = TestDomain::unique("fmt_kill");
    let mut run = launch(&domain, "kill", "ring6", steps, dir.path());

    // Kill mid-run: once the victim has recorded some steps.
    let started = Instant::now();
    while count_lines(&run.logs[victim as usize]) < 500 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "run did not start"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    let killed_at = unix_nanos();
    run.supervisor.kill(victim).unwrap();
    let exits = run.supervisor.wait(Duration::from_secs(120)).unwrap();
    for e in &exits {
        if e.agent == victim {
            assert!(e.killed);
        } else {
            assert!(e.succeeded(), "{e:?}");
        }
    }

    // The death was detected by both neighbours within 1 s of the kill.
    let deaths = std::fs::read_to_string(&run.deaths).unwrap();
    let detections: Vec<(u32, u128)> = deaths
        .lines()
        .map(|l| {
            let (a, t) = l.split_once(' ').unwrap();
            (a.parse().unwrap(), t.parse().unwrap())
        })
        .collect();
    assert_eq!(detections.len(), 2, "{deaths}");
    for (agent, at) in &detections {
        assert_eq!(*agent, victim);
        let latency = Duration::from_nanos((at - killed_at) as u64);
        assert!(
            latency < Duration::from_secs(1),
            "detected after {latency:?}"
        );
    }

    // The recording is complete: every survivor recorded every step, the victim a
    // prefix, and the death is an event.
    let log = merge_agent_logs(&run.logs).unwrap();
    for (k, samples) in log.agents.iter().enumerate() {
        if k == victim as usize {
            assert!(samples.len() >= 500 && samples.len() < steps as usize);
        } else {
            assert_eq!(samples.len(), steps as usize, "agent {k}");
        }
    }
    let dead: Vec<_> = log
        .events
        .iter()
        .filter(|e| e.kind == "agent_dead")
        .collect();
    assert_eq!(dead.len(), 2);
    assert!(dead.iter().all(|e| e.agent == victim));

    // The survivors (now a line) keep synchronizing.
    let last: Vec<[f64; 4]> = log
        .agents
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != victim as usize)
        .map(|(_, s)| sample_attitude(s.last().unwrap()))
        .collect();
    assert!(disagreement(&last) < 1e-6, "{}", disagreement(&last));

    // The next run in the same domain starts cleanly: no dead node is left, and a
    // fresh run completes with every agent.
    domain.cleanup_stale().unwrap();
    assert_eq!(domain.node_counts().unwrap(), (0, 0));
    let again = launch(&domain, "kill2", "ring6", 200, dir.path());
    let exits = again.supervisor.wait(Duration::from_secs(120)).unwrap();
    assert!(
        exits
            .iter()
            .all(formation_sim::supervisor::AgentExit::succeeded),
        "{exits:?}"
    );
    let log = merge_agent_logs(&again.logs).unwrap();
    assert!(log.events.is_empty(), "{:?}", log.events);
    assert_identical(&reference("ring6", 200), &log.agents);
}

#[test]
fn a_hung_agent_is_declared_dead_by_the_deadline_watchdog() {
    let steps = 6000;
    let victim = 1u32;
    let dir = tempfile::tempdir().unwrap();
    let domain = TestDomain::unique("fmt_hang");
    let mut run = launch_with_deadline(&domain, "hang", "ring6", steps, dir.path(), 300);
    let started = Instant::now();
    while count_lines(&run.logs[victim as usize]) < 300 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "run did not start"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    // Stop (not kill) the victim: its node stays alive, only the watchdog can tell.
    let pid = run.supervisor.pid(victim).unwrap();
    let stopped_at = unix_nanos();
    let status = Command::new("kill")
        .args(["-STOP", &pid.to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    // Wait for both neighbours to report, then kill the stopped process.
    while std::fs::read_to_string(&run.deaths).map_or(0, |s| s.lines().count()) < 2 {
        assert!(started.elapsed() < Duration::from_secs(60), "no detection");
        std::thread::sleep(Duration::from_millis(5));
    }
    run.supervisor.kill(victim).unwrap();
    let exits = run.supervisor.wait(Duration::from_secs(120)).unwrap();
    for e in exits.iter().filter(|e| e.agent != victim) {
        assert!(e.succeeded(), "{e:?}");
    }
    let deaths = std::fs::read_to_string(&run.deaths).unwrap();
    for line in deaths.lines() {
        let (agent, at) = line.split_once(' ').unwrap();
        assert_eq!(agent.parse::<u32>().unwrap(), victim);
        let latency = Duration::from_nanos((at.parse::<u128>().unwrap() - stopped_at) as u64);
        assert!(
            latency < Duration::from_secs(1),
            "detected after {latency:?}"
        );
    }
    let log = merge_agent_logs(&run.logs).unwrap();
    let dead: Vec<_> = log
        .events
        .iter()
        .filter(|e| e.kind == "agent_dead")
        .collect();
    assert!(
        dead.iter().all(|e| e.detail.contains("deadline")),
        "{dead:?}"
    );
    for (k, samples) in log.agents.iter().enumerate() {
        if k != victim as usize {
            assert_eq!(samples.len(), steps as usize, "agent {k}");
        }
    }
}

/// A process that only holds a node, for the stale-resource test.
#[test]
fn node_holder_entry() {
    let Ok(spec) = std::env::var("FORMATION_IPC_TEST_HOLDER") else {
        return;
    };
    let (prefix, ready) = spec.split_once(';').unwrap();
    let links = Links::undirected(1, &[]).unwrap();
    let _t = IceoryxTransport::connect(lockstep(Domain::new(prefix).unwrap(), "holder"), &links, 0)
        .unwrap();
    std::fs::write(ready, "ready").unwrap();
    std::thread::sleep(Duration::from_secs(60));
}

#[test]
fn stale_resources_of_a_killed_process_are_cleaned_at_the_next_start() {
    let domain = TestDomain::unique("fmt_stale");
    let dir = tempfile::tempdir().unwrap();
    let ready = dir.path().join("ready");
    let exe = std::env::current_exe().unwrap();
    let mut c = Command::new(exe);
    c.args(["--exact", "node_holder_entry", "--nocapture"])
        .env(
            "FORMATION_IPC_TEST_HOLDER",
            format!("{};{}", domain.prefix(), ready.display()),
        )
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    let mut sup = Supervisor::launch(vec![(0, c)]).unwrap();
    let started = Instant::now();
    // Kill it once its node and services are complete.
    while !ready.exists() {
        assert!(started.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(domain.node_counts().unwrap(), (1, 0));
    sup.kill(0).unwrap();
    sup.wait(Duration::from_secs(10)).unwrap();
    assert_eq!(
        domain.node_counts().unwrap(),
        (0, 1),
        "the killed node is dead"
    );
    assert_eq!(domain.cleanup_stale().unwrap(), 1);
    assert_eq!(domain.node_counts().unwrap(), (0, 0));
    // The same service can be created again.
    let links = Links::undirected(1, &[]).unwrap();
    let t = IceoryxTransport::connect(lockstep(domain.clone(), "holder"), &links, 0);
    assert!(t.is_ok());
}
