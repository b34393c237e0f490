//! The thesis's 13-agent tree scenario through the simulator's runner: in-process,
//! as iceoryx2 threads and as iceoryx2 processes (the `formation` binary's hidden
//! `agent` subcommand), bit-identical; the process run's recording is complete.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;
use std::time::Duration;

use formation_sim::record::{self, RecordOptions, Recorder};
use formation_sim::runner::{Fanout, LogCollector};
use formation_sim::scenario::bundled;
use formation_sim::transport::iceoryx2::Domain;
use formation_sim::transport::iceoryx2::run::{IpcRun, run_processes, run_threads};
use formation_sim::{Runner, Scenario};

const TREE: &str = "fig3_11_tree13_optimal_adaptive";

/// Every shared-memory object whose name holds the domain's prefix.
fn shm_leftovers(domain: &Domain) -> Vec<String> {
    iceoryx2_bb_posix::shared_memory::SharedMemory::list()
        .iter()
        .map(ToString::to_string)
        .filter(|name| name.contains(domain.prefix()))
        .collect()
}

#[test]
fn tree13_scenario_is_bit_identical_in_process_threads_and_processes() {
    let scenario = Scenario::from_toml(bundled(TREE).unwrap()).unwrap();
    let runner = Runner::new(scenario).unwrap();
    let inproc = runner.collect().unwrap();

    let threads_domain = Domain::unique("fmt_rthr").unwrap();
    let mut threads = LogCollector::new(13);
    let outcome = run_threads(&runner, &IpcRun::new(threads_domain.clone()), &mut threads).unwrap();
    assert!(threads.log.events.is_empty(), "{:?}", threads.log.events);
    assert_eq!(threads.log.agents, inproc.log.agents);
    assert_eq!(threads.log.network, inproc.log.network);
    assert_eq!(outcome, inproc.outcome);
    assert_eq!(shm_leftovers(&threads_domain), Vec::<String>::new());

    // The process run, recorded as it is assembled.
    let ipc = IpcRun::new(Domain::unique("fmt_rproc").unwrap());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let mut recorder =
        Recorder::for_scenario(&path, runner.scenario(), &RecordOptions::default()).unwrap();
    let mut processes = LogCollector::new(13);
    let (outcome, exits) = run_processes(
        &runner,
        &ipc,
        dir.path(),
        Duration::from_secs(600),
        |k, log| {
            let mut c = Command::new(env!("CARGO_BIN_EXE_formation"));
            c.arg("agent")
                .arg(TREE)
                .args(["--agent", &k.to_string()])
                .args(["--domain", ipc.domain.prefix()])
                .args(["--run", &ipc.run])
                .arg("--log")
                .arg(log);
            c
        },
        &mut Fanout(vec![&mut processes, &mut recorder]),
    )
    .unwrap();
    assert!(
        exits
            .iter()
            .all(formation_sim::supervisor::AgentExit::succeeded),
        "{exits:?}"
    );
    assert!(
        processes.log.events.is_empty(),
        "{:?}",
        processes.log.events
    );
    assert_eq!(processes.log.agents, inproc.log.agents);
    assert_eq!(shm_leftovers(&ipc.domain), Vec::<String>::new());
    assert_eq!(processes.log.network, inproc.log.network);
    assert_eq!(outcome, inproc.outcome);
    assert_eq!(ipc.domain.node_counts().unwrap(), (0, 0));

    // The recording of the process run reads back whole.
    recorder.finish().unwrap();
    let back = record::read(&path).unwrap();
    assert_eq!(back.agents.len(), 13);
    assert_eq!(back, inproc.log);
}

#[test]
fn a_process_run_whose_every_agent_fails_to_start_is_an_error_with_the_reason() {
    use formation_sim::SimError;
    use formation_sim::session::{Exchange, Session};
    let scenario = Scenario::from_toml(bundled(TREE).unwrap()).unwrap();
    let ipc = IpcRun::new(Domain::unique("fmt_rfail").unwrap());
    let dir = tempfile::tempdir().unwrap();
    let (prefix, run) = (ipc.domain.prefix().to_owned(), ipc.run.clone());
    // Every agent is started with a scenario it cannot load: each exits at once.
    let exchange = Exchange::Iceoryx2Processes {
        ipc,
        dir: dir.path().to_path_buf(),
        timeout: Duration::from_secs(60),
        command: Box::new(move |k, log| {
            let mut c = Command::new(env!("CARGO_BIN_EXE_formation"));
            c.arg("agent")
                .arg("no_such_scenario")
                .args(["--agent", &k.to_string()])
                .args(["--domain", &prefix])
                .args(["--run", &run])
                .arg("--log")
                .arg(log);
            c
        }),
    };
    let err = Session::new(scenario).unwrap().run(&exchange).unwrap_err();
    let SimError::AgentsFailed { agents, reason } = &err else {
        panic!("{err:?}");
    };
    assert_eq!(*agents, 13);
    let text = err.to_string();
    assert!(text.contains("all 13 agents failed"), "{text}");
    assert!(reason.contains("exit status: 2"), "{reason}");
    assert!(reason.contains("no_such_scenario"), "{reason}");
    // Nothing is left in the directory of the agents' logs.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
