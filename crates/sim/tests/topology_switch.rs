//! Switching topologies (`[[topology]]`): two graphs, each disconnected alone but
//! jointly connected, still synchronize the network; the law sees only the neighbours
//! of the current graph; the same result in-process and over iceoryx2 threads.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::fmt::Write;

use formation_sim::runner::NoHooks;
#[cfg(feature = "iceoryx2")]
use formation_sim::transport::iceoryx2::Domain;
#[cfg(feature = "iceoryx2")]
use formation_sim::transport::iceoryx2::run::{IpcRun, run_threads};
use formation_sim::{Runner, Scenario};

const A: &str = "{ kind = \"edges\", edges = [[0, 1], [2, 3], [4, 5]] }";
const B: &str = "{ kind = \"edges\", edges = [[1, 2], [3, 4], [5, 0]] }";

fn text(switches: bool) -> String {
    let mut t = String::from(
        r#"
name = "ring6_switching"
seed = 5
duration = 20.0
step = 0.005

[agents]
kind = "rigid_body"
count = 6
inertia = { kind = "principal", values = [1.0, 1.5, 2.0] }
attitude = { kind = "random_angle", max_angle = 1.5 }

[graph]
kind = "edges"
edges = [[0, 1], [2, 3], [4, 5]]

[law]
kind = "optimal_norm"
mu = 5.0
alpha = 1.0

[observer]
pairs = "all"
"#,
    );
    if switches {
        for k in 1..40 {
            let g = if k % 2 == 1 { B } else { A };
            let time = f64::from(k) * 0.5;
            write!(t, "\n[[topology]]\ntime = {time:?}\ngraph = {g}\n").unwrap();
        }
    }
    t
}

#[test]
fn each_graph_alone_is_rejected_as_disconnected() {
    let err = Scenario::from_toml(&text(false)).unwrap_err().to_string();
    assert!(err.contains("graph"), "{err}");
}

#[test]
fn jointly_connected_switching_graphs_synchronize() {
    let runner = Runner::new(Scenario::from_toml(&text(true)).unwrap()).unwrap();
    let run = runner.run(&mut NoHooks).unwrap();
    let start = run.log.network.first().unwrap().disagreement;
    let end = run.log.network.last().unwrap().disagreement;
    assert!(end < 1e-3 && end < start * 1e-3, "{start} -> {end}");

    // Only the current neighbours act: without the switches (graph A all along, the
    // validation bypassed by keeping one far-future switch) the pairs {0,1}, {2,3},
    // {4,5} never agree.
    let frozen = text(false) + &format!("\n[[topology]]\ntime = 20.0\ngraph = {B}\n");
    let frozen = Runner::new(Scenario::from_toml(&frozen).unwrap())
        .unwrap()
        .run(&mut NoHooks)
        .unwrap();
    let stuck = frozen.log.network.last().unwrap().disagreement;
    assert!(stuck > 1e-1, "{stuck}");

    let switches = run
        .log
        .events
        .iter()
        .filter(|e| e.kind == "topology_switch")
        .count();
    assert_eq!(switches, 39);

    let threaded = runner.run_threaded(3).unwrap();
    assert_eq!(threaded.log.agents, run.log.agents);
    #[cfg(feature = "iceoryx2")]
    {
        let domain = Domain::unique("fmt_topo").unwrap();
        let ipc = run_threads(&runner, &IpcRun::new(domain)).unwrap();
        assert_eq!(ipc.log.agents, run.log.agents);
        assert_eq!(ipc.log.network, run.log.network);
    }
}
