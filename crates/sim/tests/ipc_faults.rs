//! Link faults from the scenario file (`[faults]`): the same faulty scenario gives the
//! same trajectory in-process and over iceoryx2, and synchronization survives them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use formation_sim::runner::NoHooks;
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

fn final_disagreement(run: &formation_sim::runner::Run) -> f64 {
    run.log.network.last().unwrap().disagreement
}

#[test]
fn twenty_percent_drop_still_synchronizes_and_changes_the_trajectory() {
    let clean = Runner::new(ring6("")).unwrap().run(&mut NoHooks).unwrap();
    let lossy = Runner::new(ring6("[faults]\ndrop = 0.2\n"))
        .unwrap()
        .run(&mut NoHooks)
        .unwrap();
    assert_ne!(clean.log.agents, lossy.log.agents, "drops must matter");
    let start = lossy.log.network.first().unwrap().disagreement;
    let end = final_disagreement(&lossy);
    let clean_end = final_disagreement(&clean);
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
    let inproc = runner.run(&mut NoHooks).unwrap();
    let threaded = runner.run_threaded(3).unwrap();
    assert_eq!(threaded.log.agents, inproc.log.agents);
    let ipc = run_threads(&runner, &IpcRun::new(Domain::unique("fmt_fault").unwrap())).unwrap();
    assert_eq!(ipc.log.agents, inproc.log.agents);
    assert_eq!(ipc.log.network, inproc.log.network);
    let end = final_disagreement(&inproc);
    assert!(end < 1e-2, "{end}");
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
