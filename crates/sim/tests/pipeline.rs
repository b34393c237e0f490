//! The whole pipeline — scenario, runner, transport, observer, summary — driven by the
//! simplest honest law: (3.47) with known inertia, written here from the core's
//! half-angle error (test code only; the simulator's own law kinds call the core's laws).
#![allow(clippy::unwrap_used, clippy::panic, clippy::unnecessary_wraps)] // test helpers

use std::sync::Arc;

use formation_sim::agent::AttitudeLaw;
use formation_sim::runner::NoHooks;
use formation_sim::{Runner, Scenario, SimError, Summary};
use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error};
use formation_so3::law::{Neighbor, RigidBodyState};
use formation_so3::nalgebra::{Matrix3, Vector3};

/// (3.47): `u = −(JΩ)×Ω + J N + μ (M − Ω + Ω_d)` with `M = α Σ a e`, `N = α Σ a ė`.
#[derive(Debug)]
struct KnownInertia {
    j: Matrix3<f64>,
    mu: f64,
    alpha: f64,
    omega_d: Vector3<f64>,
}

impl KnownInertia {
    fn m_n(
        &self,
        own: &RigidBodyState<f64>,
        nb: &[Neighbor<f64>],
    ) -> (Vector3<f64>, Vector3<f64>, f64) {
        let (mut m, mut n, mut psi) = (Vector3::zeros(), Vector3::zeros(), 0.0);
        for x in nb {
            let e = half_angle_error(
                &own.attitude,
                &x.attitude,
                &own.omega,
                &x.omega,
                AntipodalPolicy::Printed,
            );
            m += e.vector * (self.alpha * x.weight);
            n += e.rate * (self.alpha * x.weight);
            psi += x.weight * e.value;
        }
        (m, n, psi)
    }
}

impl AttitudeLaw for KnownInertia {
    fn name(&self) -> &'static str {
        "test (3.47)"
    }
    fn estimate_len(&self) -> usize {
        0
    }
    fn torque(
        &self,
        _t: f64,
        own: &RigidBodyState<f64>,
        _e: &[f64],
        nb: &[Neighbor<f64>],
        _r: &mut [f64],
    ) -> Vector3<f64> {
        let (m, n, _) = self.m_n(own, nb);
        let w = own.omega;
        -(self.j * w).cross(&w) + self.j * n + (m - w + self.omega_d) * self.mu
    }
    fn lyapunov(
        &self,
        states: &[RigidBodyState<f64>],
        inertias: &[Matrix3<f64>],
        _e: &[Matrix3<f64>],
        weight: &dyn Fn(usize, usize) -> f64,
    ) -> f64 {
        // (3.48) with the ½ on the potential: Σₖ [½ Σⱼ aₖⱼ Ψₖⱼ + ½ sₖᵀ Jₖ sₖ]
        let mut v = 0.0;
        for (k, own) in states.iter().enumerate() {
            let nb: Vec<_> = states
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k && weight(k, *j) != 0.0)
                .map(|(j, s)| Neighbor {
                    weight: weight(k, j),
                    attitude: s.attitude,
                    omega: s.omega,
                })
                .collect();
            let (m, _, psi) = self.m_n(own, &nb);
            let s = own.omega - self.omega_d - m;
            v += 0.5 * psi + 0.5 * s.dot(&(inertias[k] * s));
        }
        v
    }
}

fn factory(s: &Scenario, k: u32) -> Result<Arc<dyn AttitudeLaw>, SimError> {
    let g = s.law.gains();
    Ok(Arc::new(KnownInertia {
        j: s.inertia(k),
        mu: g.mu,
        alpha: g.alpha,
        omega_d: Vector3::from(g.omega_d),
    }))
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

fn summary_of(text: &str, threads: Option<usize>) -> Summary {
    let scenario = Scenario::from_toml(text).unwrap();
    let runner = Runner::with_laws(scenario, &factory).unwrap();
    let run = match threads {
        None => runner.run(&mut NoHooks).unwrap(),
        Some(t) => runner.run_threaded(t).unwrap(),
    };
    Summary::new(
        runner.scenario(),
        runner.law_name(),
        runner.graph().edge_count(),
        &run,
    )
}

#[test]
fn ring_synchronizes_under_the_known_inertia_law() {
    // GIVEN five rigid bodies with random attitudes on a ring, (3.47) with μ = 5, α = 1
    // WHEN run for 6 s
    let s = summary_of(SCENARIO, None);
    // THEN the disagreement falls by orders of magnitude and Ω → Ω_d
    assert!(s.initial.disagreement > 1.0, "{}", s.initial.disagreement);
    assert!(
        s.last.disagreement < 1e-3 * s.initial.disagreement,
        "{:?}",
        s.last
    );
    assert!(s.last.rate_error < 0.05, "{:?}", s.last);
    assert!(s.convergence.rate_time.is_some());
    assert_eq!(s.counts.agents, 5);
    assert_eq!(s.counts.edges, 5);
    assert_eq!(s.counts.steps, 1200);
    assert_eq!(s.counts.missed_messages, 0);
    assert_eq!(s.checkpoints.len(), 2);
    assert_eq!(s.counts.samples, 61);
    // the Lyapunov function (3.48) decays overall
    assert!(s.last.lyapunov < 0.01 * s.initial.lyapunov);
}

#[test]
fn same_seed_gives_identical_summaries() {
    let a = summary_of(SCENARIO, None);
    let b = summary_of(SCENARIO, None);
    assert_eq!(a.to_json(), b.to_json());
    let c = summary_of(&SCENARIO.replace("seed = 42", "seed = 43"), None);
    assert_ne!(a.to_json(), c.to_json());
}

#[test]
fn threads_give_the_same_bits_as_one_thread() {
    let a = summary_of(SCENARIO, None);
    for t in [2, 5] {
        assert_eq!(
            a.to_json(),
            summary_of(SCENARIO, Some(t)).to_json(),
            "threads = {t}"
        );
    }
}

#[test]
fn lie_group_rk4_is_fourth_order_on_a_free_rigid_body() {
    // A free asymmetric body (no neighbours, zero torque): compare h and h/2 against h/4.
    #[derive(Debug)]
    struct Free;
    impl AttitudeLaw for Free {
        fn name(&self) -> &'static str {
            "free"
        }
        fn estimate_len(&self) -> usize {
            0
        }
        fn torque(
            &self,
            _: f64,
            _: &RigidBodyState<f64>,
            _: &[f64],
            _: &[Neighbor<f64>],
            _: &mut [f64],
        ) -> Vector3<f64> {
            Vector3::zeros()
        }
        fn lyapunov(
            &self,
            _: &[RigidBodyState<f64>],
            _: &[Matrix3<f64>],
            _: &[Matrix3<f64>],
            _: &dyn Fn(usize, usize) -> f64,
        ) -> f64 {
            0.0
        }
        fn needs_connected_graph(&self) -> bool {
            false
        }
    }
    let free =
        |_: &Scenario, _: u32| -> Result<Arc<dyn AttitudeLaw>, SimError> { Ok(Arc::new(Free)) };
    let text = |h: f64| {
        format!(
            "name = \"free\"\nduration = 2.0\nstep = {h}\n[agents]\nkind = \"rigid_body\"\ncount = 1\n\
             inertia = {{ kind = \"principal\", values = [1.0, 2.0, 3.0] }}\nrate = {{ kind = \"same\", value = [1.0, 0.5, -0.7] }}\n\
             [graph]\nkind = \"line\"\n[law]\nkind = \"optimal_norm\"\nmu = 1.0\nalpha = 1.0\n[record]\nevery = 1000000\n"
        )
    };
    let end = |h: f64| {
        let r = Runner::with_laws(Scenario::from_toml(&text(h)).unwrap(), &free).unwrap();
        let run = r.run(&mut NoHooks).unwrap();
        run.log.agents[0].last().unwrap().clone()
    };
    let (a, b, c) = (end(0.02), end(0.01), end(0.005));
    let dist = |x: &formation_sim::sample::AgentSample, y: &formation_sim::sample::AgentSample| {
        let q: f64 = x
            .attitude
            .iter()
            .zip(y.attitude)
            .map(|(p, q)| (p - q).powi(2))
            .sum();
        let w: f64 = x
            .omega
            .iter()
            .zip(y.omega)
            .map(|(p, q)| (p - q).powi(2))
            .sum();
        (q + w).sqrt()
    };
    let ratio = dist(&a, &c) / dist(&b, &c);
    // error(h)/error(h/2) → (2⁴ − 1)/(1 − 2⁻⁴)·… ≈ 17 for order 4 against h/4
    assert!(ratio > 12.0 && ratio < 22.0, "ratio {ratio}");
}
