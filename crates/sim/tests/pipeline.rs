//! The whole pipeline — scenario, agent slices, transport, observer, summary — driven
//! by the simplest honest law: (3.47) with known inertia, written here from the core's
//! half-angle error (test code only; the simulator's own kinds call the core's laws).
#![allow(clippy::unwrap_used, clippy::panic, clippy::unnecessary_wraps)] // test helpers

mod sections;
mod test_cores;

use formation_law::{AgentLaw, Neighbor, Output};
use formation_sim::agent::AgentCore;
use formation_sim::kinds::rigid_body::SyncSpec;
use formation_sim::runner::LogCollector;
use formation_sim::sample::AgentSample;
use formation_sim::session::{Exchange, Session};
use formation_sim::summary::SummaryBuilder;
use formation_sim::{Runner, Scenario, Summary};
use formation_so3::SO3;
use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error};
use formation_so3::nalgebra::{Matrix3, Vector3};
use formation_so3::rigid_body::RigidBodyState;
use test_cores::{Body, Drive, Start, body_core, run_cores};

/// (3.47): `u = −(JΩ)×Ω + J N + μ (M − Ω + Ω_d)` with `M = α Σ a e`, `N = α Σ a ė`.
#[derive(Debug)]
struct KnownInertia {
    j: Matrix3<f64>,
    mu: f64,
    alpha: f64,
    omega_d: Vector3<f64>,
}

type Heard = Neighbor<f64, RigidBodyState<f64>>;

impl KnownInertia {
    fn m_n(&self, own: &RigidBodyState<f64>, nb: &[Heard]) -> (Vector3<f64>, Vector3<f64>) {
        let (mut m, mut n) = (Vector3::zeros(), Vector3::zeros());
        for x in nb {
            let e = half_angle_error(
                &own.attitude,
                &x.message.attitude,
                &own.omega,
                &x.message.omega,
                AntipodalPolicy::Printed,
            );
            m += e.vector * (self.alpha * x.weight);
            n += e.rate * (self.alpha * x.weight);
        }
        (m, n)
    }
}

impl AgentLaw<f64> for KnownInertia {
    type State = RigidBodyState<f64>;
    type Input = ();
    type Estimate = Matrix3<f64>;
    type Message = RigidBodyState<f64>;
    type Command = Vector3<f64>;

    fn output(
        &self,
        _t: f64,
        own: &RigidBodyState<f64>,
        _input: &(),
        _estimate: &Matrix3<f64>,
        nb: &[Heard],
    ) -> Output<Vector3<f64>, Matrix3<f64>> {
        let (m, n) = self.m_n(own, nb);
        let w = own.omega;
        Output {
            command: -(self.j * w).cross(&w) + self.j * n + (m - w + self.omega_d) * self.mu,
            estimate_rate: Matrix3::zeros(),
        }
    }

    fn broadcast(
        &self,
        own: &RigidBodyState<f64>,
        _estimate: &Matrix3<f64>,
    ) -> RigidBodyState<f64> {
        *own
    }
}

/// A free body: no torque.
#[derive(Debug)]
struct Free;

impl AgentLaw<f64> for Free {
    type State = RigidBodyState<f64>;
    type Input = ();
    type Estimate = Matrix3<f64>;
    type Message = RigidBodyState<f64>;
    type Command = Vector3<f64>;

    fn output(
        &self,
        _t: f64,
        _own: &RigidBodyState<f64>,
        _input: &(),
        _estimate: &Matrix3<f64>,
        _nb: &[Heard],
    ) -> Output<Vector3<f64>, Matrix3<f64>> {
        Output {
            command: Vector3::zeros(),
            estimate_rate: Matrix3::zeros(),
        }
    }

    fn broadcast(
        &self,
        own: &RigidBodyState<f64>,
        _estimate: &Matrix3<f64>,
    ) -> RigidBodyState<f64> {
        *own
    }
}

/// Agent `k` of `scenario` under `law`: its inertia, initial attitude and rate and its
/// disturbance as the scenario gives them.
fn agent_core<L>(
    scenario: &Scenario,
    k: u32,
    law: impl Fn(Matrix3<f64>, &SyncSpec) -> L,
) -> Box<dyn AgentCore>
where
    L: AgentLaw<
            f64,
            State = RigidBodyState<f64>,
            Input = (),
            Estimate = Matrix3<f64>,
            Message = RigidBodyState<f64>,
            Command = Vector3<f64>,
        > + Send
        + Sync
        + std::fmt::Debug
        + 'static,
{
    let sections = sections::RigidBody::of(scenario);
    let agents = sections.agents();
    let seed = scenario.seed;
    let j = sections.inertia(scenario, k);
    let start = Start {
        inertia: j,
        attitude: agents.attitude.of(seed, k),
        rate: agents.rate.of(seed, k),
        estimate: Matrix3::zeros(),
    };
    body_core(
        Body::<L, SO3<f64>>::new(false, scenario.kind().message_schema()),
        law(j, &sections.law),
        &start,
        sections.disturbance.for_agent(seed, k),
    )
}

fn known_inertia(j: Matrix3<f64>, g: &SyncSpec) -> KnownInertia {
    KnownInertia {
        j,
        mu: g.mu,
        alpha: g.alpha,
        omega_d: Vector3::from(g.omega_d),
    }
}

const SCENARIO: &str = r#"
name = "pipeline"
seed = 42
duration = 6.0
step = 0.005
[agents]
kind = "rigid_body"
count = 5
inertia = { kind = "uniform", min = 1.0, max = 3.0 }
attitude = { kind = "uniform" }
rate = { kind = "uniform_ball", max = 0.5 }
[graph]
kind = "ring"
[law]
kind = "optimal_norm"
mu = 5.0
alpha = 1.0
[disturbance]
kind = "bounded_random"
bound = 0.01
[record]
every = 20
[summary]
rate_tolerance = 0.05
checkpoints = [1.0, 3.0]
"#;

/// The summary of `text` run under the test's (3.47).
fn summary_of(text: &str, drive: Drive) -> Summary {
    let runner = Runner::new(Scenario::from_toml(text).unwrap()).unwrap();
    let s = runner.scenario();
    let mut summary = SummaryBuilder::new(s, runner.graph().edge_count());
    let core = |k| agent_core(s, k, known_inertia);
    let outcome = run_cores(&runner, drive, &core, &mut summary);
    summary.finish(&outcome)
}

#[test]
fn ring_synchronizes_under_the_known_inertia_law() {
    // GIVEN five rigid bodies with random attitudes on a ring, (3.47) with μ = 5, α = 1
    // WHEN run for 6 s
    let s = summary_of(SCENARIO, Drive::InTurn);
    let m = |name: &str| *s.metric(name).unwrap();
    // THEN the disagreement falls by orders of magnitude and Ω → Ω_d
    let d = m("disagreement");
    assert!(d.initial > 1.0, "{}", d.initial);
    assert!(d.last < 1e-3 * d.initial, "{d:?}");
    assert!(m("rate_error").last < 0.05, "{:?}", m("rate_error"));
    assert!(s.convergence.rate_time.is_some());
    assert_eq!(s.counts.agents, 5);
    assert_eq!(s.counts.edges, 5);
    assert_eq!(s.counts.steps, 1200);
    assert_eq!(s.counts.missed_messages, 0);
    assert_eq!(s.checkpoints.len(), 2);
    assert_eq!(s.counts.samples, 61);
    // the Lyapunov function (3.48) decays overall
    let v = m("lyapunov");
    assert!(v.last < 0.01 * v.initial, "{v:?}");
}

#[test]
fn same_seed_gives_identical_summaries() {
    let a = summary_of(SCENARIO, Drive::InTurn);
    let b = summary_of(SCENARIO, Drive::InTurn);
    assert_eq!(a.to_json(), b.to_json());
    let c = summary_of(&SCENARIO.replace("seed = 42", "seed = 43"), Drive::InTurn);
    assert_ne!(a.to_json(), c.to_json());
}

#[test]
fn threads_give_the_same_bits_as_one_thread() {
    // the test's law, each agent on its own thread against all in turn
    let a = summary_of(SCENARIO, Drive::InTurn);
    assert_eq!(a.to_json(), summary_of(SCENARIO, Drive::Threads).to_json());
    // the kind's own law, on the runner's threads
    let scenario = Scenario::from_toml(SCENARIO).unwrap();
    let one = Session::new(scenario.clone())
        .unwrap()
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap()
        .summary;
    for threads in [2, 5] {
        let many = Session::new(scenario.clone())
            .unwrap()
            .run(&Exchange::Inproc { threads })
            .unwrap()
            .summary;
        assert_eq!(one.to_json(), many.to_json(), "threads = {threads}");
    }
}

#[test]
fn lie_group_rk4_is_fourth_order_on_a_free_rigid_body() {
    // A free asymmetric body (no neighbours, zero torque): compare h and h/2 against h/4.
    let text = |h: f64| {
        format!(
            "name = \"free\"\nduration = 2.0\nstep = {h}\n[agents]\nkind = \"rigid_body\"\ncount = 1\n\
             inertia = {{ kind = \"principal\", values = [1.0, 2.0, 3.0] }}\nrate = {{ kind = \"same\", value = [1.0, 0.5, -0.7] }}\n\
             [graph]\nkind = \"line\"\n[law]\nkind = \"optimal_norm\"\nmu = 1.0\nalpha = 1.0\n[record]\nevery = 1000000\n"
        )
    };
    let end = |h: f64| {
        let runner = Runner::new(Scenario::from_toml(&text(h)).unwrap()).unwrap();
        let s = runner.scenario();
        let mut log = LogCollector::new(1);
        let core = |k| agent_core(s, k, |_, _| Free);
        run_cores(&runner, Drive::InTurn, &core, &mut log);
        log.log.agents[0].last().unwrap().clone()
    };
    let (a, b, c) = (end(0.02), end(0.01), end(0.005));
    let dist = |x: &AgentSample, y: &AgentSample| {
        x.state
            .iter()
            .zip(&y.state)
            .map(|(p, q)| (p - q).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let ratio = dist(&a, &c) / dist(&b, &c);
    // error(h)/error(h/2) → (2⁴ − 1)/(1 − 2⁻⁴)·… ≈ 17 for order 4 against h/4
    assert!(ratio > 12.0 && ratio < 22.0, "ratio {ratio}");
}

#[test]
fn the_known_inertia_law_written_here_is_the_kinds_optimal_norm_law() {
    // The same scenario under the kind's own (3.47): the same run to rounding.
    let runner = Runner::new(Scenario::from_toml(SCENARIO).unwrap()).unwrap();
    let s = runner.scenario();
    let mut ours = LogCollector::new(5);
    let core = |k| agent_core(s, k, known_inertia);
    run_cores(&runner, Drive::InTurn, &core, &mut ours);
    let kinds = runner.collect().unwrap();
    for (a, b) in ours.log.agents.iter().zip(&kinds.log.agents) {
        let (x, y) = (a.last().unwrap(), b.last().unwrap());
        let d = x
            .state
            .iter()
            .zip(&y.state)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(d < 1e-9, "agent {}: {d:e}", x.agent);
    }
}
