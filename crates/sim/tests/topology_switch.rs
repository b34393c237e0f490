//! Switching topologies (`[[topology]]`): two graphs, each disconnected alone but
//! jointly connected, still synchronize the network; the law sees only the neighbours
//! of the current graph; the same result in-process and over iceoryx2 threads.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::fmt::Write;

use formation_sim::runner::LogCollector;
use formation_sim::sample::RunLog;
#[cfg(feature = "iceoryx2")]
use formation_sim::transport::iceoryx2::Domain;
#[cfg(feature = "iceoryx2")]
use formation_sim::transport::iceoryx2::run::{IpcRun, run_threads};
use formation_sim::{Runner, Scenario};
use formation_so3::SO3;
use formation_so3::nalgebra::Quaternion;

const A: &str = "{ kind = \"edges\", edges = [[0, 1], [2, 3], [4, 5]] }";
const B: &str = "{ kind = \"edges\", edges = [[1, 2], [3, 4], [5, 0]] }";

fn text(switches: bool) -> String {
    with(switches, "{ kind = \"random_angle\", max_angle = 1.5 }", 20)
}

fn with(switches: bool, attitude: &str, seconds: u32) -> String {
    let duration = f64::from(seconds);
    let mut t = format!(
        r#"
name = "ring6_switching"
seed = 5
duration = {duration:?}
step = 0.005

[agents]
kind = "rigid_body"
count = 6
inertia = {{ kind = "principal", values = [1.0, 1.5, 2.0] }}
attitude = {attitude}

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
        for k in 1..2 * seconds {
            let g = if k % 2 == 1 { B } else { A };
            let time = f64::from(k) * 0.5;
            write!(t, "\n[[topology]]\ntime = {time:?}\ngraph = {g}\n").unwrap();
        }
    }
    t
}

/// The network disagreement at the first and the last instant of `log`.
fn disagreement(runner: &Runner, log: &RunLog) -> (f64, f64) {
    let i = runner.layout().metric("disagreement").unwrap();
    let at = |n: Option<&formation_sim::sample::NetworkSample>| n.unwrap().values[i];
    (at(log.network.first()), at(log.network.last()))
}

/// The attitude of a rigid body's sample (its first four state words).
fn attitude_of(s: &formation_sim::sample::AgentSample) -> SO3<f64> {
    SO3::from_unit_quaternion_unchecked(&Quaternion::new(
        s.state[0], s.state[1], s.state[2], s.state[3],
    ))
}

#[test]
fn each_graph_alone_is_rejected_as_disconnected() {
    let err = Scenario::from_toml(&text(false)).unwrap_err().to_string();
    assert!(err.contains("graph"), "{err}");
}

#[test]
fn jointly_connected_switching_graphs_synchronize() {
    let runner = Runner::new(Scenario::from_toml(&text(true)).unwrap()).unwrap();
    let run = runner.collect().unwrap();
    let (start, end) = disagreement(&runner, &run.log);
    assert!(end < 1e-3 && end < start * 1e-3, "{start} -> {end}");

    // Only the current neighbours act: without the switches (graph A all along, the
    // validation bypassed by keeping one far-future switch) the pairs {0,1}, {2,3},
    // {4,5} never agree.
    let frozen = text(false) + &format!("\n[[topology]]\ntime = 20.0\ngraph = {B}\n");
    let frozen = Runner::new(Scenario::from_toml(&frozen).unwrap()).unwrap();
    let (_, stuck) = disagreement(&frozen, &frozen.collect().unwrap().log);
    assert!(stuck > 1e-1, "{stuck}");

    let switches = run
        .log
        .events
        .iter()
        .filter(|e| e.kind == "topology_switch")
        .count();
    assert_eq!(switches, 39);
    assert_eq!(run.outcome.events, 39);

    let mut threaded = LogCollector::new(6);
    runner.run_threaded(3, &mut threaded).unwrap();
    assert_eq!(threaded.log, run.log);
    #[cfg(feature = "iceoryx2")]
    {
        let domain = Domain::unique("fmt_topo").unwrap();
        let mut ipc = LogCollector::new(6);
        run_threads(&runner, &IpcRun::new(domain), &mut ipc).unwrap();
        assert_eq!(ipc.log.agents, run.log.agents);
        assert_eq!(ipc.log.network, run.log.network);
        assert_eq!(ipc.log.events, run.log.events);
    }
}

/// Uniform attitudes on the same switching ring (its union graph is the 6-cycle) may
/// settle instead in the 1-twisted equilibrium of the cycle: neighbours about 60°
/// apart about one common inertial axis, once around the ring. Every agent's two
/// couplings cancel there, so it lies in the set `V̇ = 0` of the LaSalle argument and
/// the theorems do not exclude it: they guarantee synchronization only from their
/// region of attraction (the test above starts within 1.5 rad). The all-pairs
/// disagreement of the twisted state is `6·(2(2 − √3) + 2·1 + 2) = 27.215`.
#[test]
fn uniform_attitudes_on_the_switching_cycle_can_settle_in_the_twisted_equilibrium() {
    let s = Scenario::from_toml(&with(true, "{ kind = \"uniform\" }", 40)).unwrap();
    let runner = Runner::new(s).unwrap();
    let run = runner.collect().unwrap();
    let twisted = 6.0 * (2.0 * (2.0 - 3f64.sqrt()) + 2.0 + 2.0);
    let (_, end) = disagreement(&runner, &run.log);
    assert!((end - twisted).abs() < 0.05 * twisted, "{end} vs {twisted}");
    let attitudes: Vec<_> = run
        .log
        .agents
        .iter()
        .map(|a| attitude_of(a.last().unwrap()))
        .collect();
    let mut axes = Vec::new();
    let mut total = 0.0;
    for i in 0..6 {
        let (a, b) = (&attitudes[i], &attitudes[(i + 1) % 6]);
        let angle = a.angle_to(b).to_degrees();
        assert!(
            (angle - 60.0).abs() < 5.0,
            "agents {i}, {}: {angle}°",
            (i + 1) % 6
        );
        total += angle;
        // the relative rotation's axis in the inertial frame
        axes.push((*a * a.between(b).log()).normalize());
    }
    assert!((total - 360.0).abs() < 1.0, "once around: {total}°");
    for ax in &axes {
        assert!(
            ax.dot(&axes[0]) > 0.99,
            "one common axis: {ax} vs {}",
            axes[0]
        );
    }
}
