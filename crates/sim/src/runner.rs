//! The deterministic runner: builds each agent's slice of a scenario, drives the agents
//! in lockstep through their transport endpoints, and lets the observer turn the
//! samples into network metrics.
//!
//! A run is a pure function of the scenario (and its seed): agents are stepped in
//! index order, sums run in neighbour-index order, random draws come from
//! per-purpose, per-agent streams ([`crate::scenario::stream`]), and no wall-clock
//! enters the results. The sequential and the threaded runner call the very same
//! [`AgentRunner::step`], so they give bit-identical logs.

use std::sync::Arc;

use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error};
use formation_so3::law::RigidBodyState;
use formation_so3::nalgebra::{Matrix3, Vector3};

use crate::agent::{AgentConfig, AgentRunner, AttitudeLaw, Disturbance, attitude_of};
use crate::error::SimError;
use crate::graph::Graph;
use crate::sample::{AgentSample, NetworkSample, RunLog};
use crate::scenario::{DisagreementKind, DisturbanceSpec, PairSet, Scenario};
use crate::transport::inproc::InprocBus;

/// Hooks a caller may give a run: streaming samples (a recorder), progress (a bar),
/// cancellation (Ctrl-C). Every method has a do-nothing default.
pub trait RunHooks {
    /// All agents' samples and the network sample at one sampling instant, in time order.
    fn sample(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        let _ = (agents, network);
    }

    /// `done` of `total` steps are complete.
    fn progress(&mut self, done: u64, total: u64) {
        let _ = (done, total);
    }

    /// Whether the run should stop early (checked once per step).
    fn cancelled(&self) -> bool {
        false
    }
}

/// Hooks that do nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoHooks;

impl RunHooks for NoHooks {}

/// What a run produced.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Run {
    /// Samples and events.
    pub log: RunLog,
    /// Steps carried out.
    pub steps: u64,
    /// Neighbour messages missing when a step needed them (0 in lockstep).
    pub missed_messages: u64,
    /// Whether the run was stopped before its end.
    pub interrupted: bool,
}

/// The observer: the global view, for metrics only (no law reads it).
#[derive(Debug)]
pub struct Observer {
    graph: Graph,
    laws: Vec<Arc<dyn AttitudeLaw>>,
    inertias: Vec<Matrix3<f64>>,
    omega_d: Vector3<f64>,
    kind: DisagreementKind,
    pairs: PairSet,
    lyapunov: bool,
}

impl Observer {
    /// The network sample at one instant from every agent's sample (index order).
    pub fn observe(&self, samples: &[AgentSample]) -> NetworkSample {
        let attitudes: Vec<_> = samples.iter().map(attitude_of).collect();
        let omegas: Vec<_> = samples.iter().map(|s| Vector3::from(s.omega)).collect();
        let zero = Vector3::zeros();
        let psi = |i: usize, j: usize| match self.kind {
            DisagreementKind::HalfAngle => {
                half_angle_error(
                    &attitudes[i],
                    &attitudes[j],
                    &zero,
                    &zero,
                    AntipodalPolicy::Printed,
                )
                .value
            }
            DisagreementKind::Trace => {
                3.0 - attitudes[i].matrix().tr_mul(attitudes[j].matrix()).trace()
            }
        };
        let n = samples.len();
        let mut disagreement = 0.0;
        match self.pairs {
            PairSet::Edges => {
                for i in 0..n {
                    for l in self.graph.neighbors(i) {
                        disagreement += l.weight * psi(i, l.agent as usize);
                    }
                }
            }
            PairSet::All => {
                for i in 0..n {
                    for j in 0..n {
                        if i != j {
                            disagreement += psi(i, j);
                        }
                    }
                }
            }
        }
        let lyapunov = if self.lyapunov {
            let states: Vec<_> = attitudes
                .iter()
                .zip(&omegas)
                .map(|(r, w)| RigidBodyState {
                    attitude: *r,
                    omega: *w,
                })
                .collect();
            let estimates: Vec<_> = samples
                .iter()
                .filter(|s| s.estimates.len() == 9)
                .map(|s| Matrix3::from_row_slice(&s.estimates))
                .collect();
            let weight = |k: usize, j: usize| {
                self.graph
                    .neighbors(k)
                    .binary_search_by_key(&j, |l| l.agent as usize)
                    .ok()
                    .and_then(|i| self.graph.neighbors(k).get(i))
                    .map_or(0.0, |l| l.weight)
            };
            self.laws.first().map_or(0.0, |law| {
                law.lyapunov(&states, &self.inertias, &estimates, &weight)
            })
        } else {
            0.0
        };
        let rate_error = omegas
            .iter()
            .map(|w| (w - self.omega_d).norm())
            .fold(0.0, f64::max);
        NetworkSample {
            time: samples.first().map_or(0.0, |s| s.time),
            disagreement,
            lyapunov,
            rate_error,
        }
    }
}

/// Builds the law of one agent from the scenario.
pub type LawFactory<'a> =
    dyn Fn(&Scenario, u32) -> Result<Arc<dyn AttitudeLaw>, SimError> + Sync + 'a;

/// A scenario ready to run: its graph and its agents' laws built and checked.
#[derive(Debug)]
pub struct Runner {
    scenario: Scenario,
    graph: Graph,
    laws: Vec<Arc<dyn AttitudeLaw>>,
}

impl Runner {
    /// Prepares a run with the laws the scenario names ([`crate::laws::build`]).
    ///
    /// # Errors
    /// [`SimError::Scenario`] when a law cannot be built (gains rejected by the core's
    /// `try_new`, or a law kind this build does not have).
    pub fn new(scenario: Scenario) -> Result<Self, SimError> {
        Self::with_laws(scenario, &crate::laws::build)
    }

    /// Prepares a run with laws from `factory` (for laws defined outside this crate).
    ///
    /// # Errors
    /// Whatever `factory` returns, or [`SimError::Config`] for a law that needs a
    /// connected graph on a disconnected one.
    pub fn with_laws(scenario: Scenario, factory: &LawFactory<'_>) -> Result<Self, SimError> {
        let graph = scenario.graph()?;
        let laws = (0..scenario.agent_count())
            .map(|k| factory(&scenario, k))
            .collect::<Result<Vec<_>, _>>()?;
        if laws.iter().any(|l| l.needs_connected_graph()) && !graph.is_connected() {
            return Err(SimError::Config(format!(
                "graph: law {} needs a connected graph",
                laws[0].name()
            )));
        }
        Ok(Self {
            scenario,
            graph,
            laws,
        })
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The graph.
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The law of agent 0 (every bundled scenario runs one law on every agent).
    pub fn law_name(&self) -> &'static str {
        self.laws.first().map_or("", |l| l.name())
    }

    /// The observer of this run.
    pub fn observer(&self) -> Observer {
        let s = &self.scenario;
        Observer {
            graph: self.graph.clone(),
            laws: self.laws.clone(),
            inertias: (0..s.agent_count()).map(|k| s.inertia(k)).collect(),
            omega_d: Vector3::from(s.law.gains().omega_d),
            kind: s.observer.disagreement,
            pairs: s.observer.pairs,
            lyapunov: s.observer.lyapunov,
        }
    }

    /// Agent `k`'s slice of the scenario: all that its step loop needs, computed from
    /// the scenario and `k` alone (so a process running only agent `k` builds it too).
    ///
    /// # Errors
    /// [`SimError::Config`] for an unknown agent.
    pub fn agent_config(&self, k: u32) -> Result<AgentConfig, SimError> {
        let s = &self.scenario;
        let law = self
            .laws
            .get(k as usize)
            .cloned()
            .ok_or_else(|| SimError::Config(format!("no agent {k}")))?;
        let estimates = crate::laws::initial_estimates(s, k, law.estimate_len());
        let disturbance = match &s.disturbance {
            DisturbanceSpec::None => Disturbance::None,
            DisturbanceSpec::Constant { value } => Disturbance::Constant(Vector3::from(*value)),
            DisturbanceSpec::Sinusoidal {
                amplitude,
                frequency,
                phase,
            } => Disturbance::Sinusoidal {
                amplitude: Vector3::from(*amplitude),
                frequency: *frequency,
                phase: *phase,
            },
            DisturbanceSpec::BoundedRandom { bound } => {
                Disturbance::bounded_random(*bound, s.seed, k)
            }
        };
        Ok(AgentConfig {
            index: k,
            inertia: s.inertia(k),
            attitude: s.initial_attitude(k),
            omega: s.initial_rate(k),
            estimates,
            neighbors: self.graph.neighbors(k as usize).to_vec(),
            law,
            disturbance,
            step: s.step,
            steps: s.steps(),
        })
    }

    fn agents(
        &self,
        bus: &Arc<InprocBus>,
    ) -> Result<Vec<AgentRunner<crate::transport::inproc::InprocEndpoint>>, SimError> {
        (0..self.scenario.agent_count())
            .map(|k| {
                let cfg = self.agent_config(k)?;
                let ep = bus.endpoint(k, cfg.neighbors.iter().map(|l| l.agent).collect());
                AgentRunner::new(cfg, ep)
            })
            .collect()
    }

    /// Runs every agent in turn on this thread, over the in-process transport.
    ///
    /// # Errors
    /// [`SimError`] from the agents or the transport.
    pub fn run(&self, hooks: &mut dyn RunHooks) -> Result<Run, SimError> {
        let n = self.scenario.agent_count() as usize;
        let total = self.scenario.steps();
        let every = self.scenario.record.every.max(1);
        let observer = self.observer();
        let bus = InprocBus::new(n);
        let mut agents = self.agents(&bus)?;
        let mut log = RunLog {
            agents: vec![Vec::new(); n],
            ..RunLog::default()
        };
        for a in &mut agents {
            a.start()?;
        }
        let mut samples = Vec::with_capacity(n);
        let mut interrupted = false;
        let mut done = 0;
        for k in 1..=total {
            if hooks.cancelled() {
                interrupted = true;
                break;
            }
            for a in &mut agents {
                a.step()?;
            }
            done = k;
            if (k - 1).is_multiple_of(every) {
                samples.clear();
                samples.extend(agents.iter().map(AgentRunner::last_sample));
                record(&observer, &samples, &mut log, hooks);
            }
            hooks.progress(k, total);
        }
        samples.clear();
        for a in &mut agents {
            samples.push(a.final_sample()?);
        }
        record(&observer, &samples, &mut log, hooks);
        let missed_messages = agents.iter().map(AgentRunner::missed_messages).sum();
        Ok(Run {
            log,
            steps: done,
            missed_messages,
            interrupted,
        })
    }

    /// Runs the agents on `threads` threads (agents dealt round-robin), each agent in
    /// its own lockstep loop over the in-process transport. Same arithmetic as
    /// [`Runner::run`], hence the same log, bit for bit.
    ///
    /// # Errors
    /// [`SimError`] from the agents or the transport, [`SimError::AgentThread`] if an
    /// agent thread panicked.
    pub fn run_threaded(&self, threads: usize) -> Result<Run, SimError> {
        let n = self.scenario.agent_count() as usize;
        let total = self.scenario.steps();
        let every = self.scenario.record.every.max(1);
        let threads = threads.clamp(1, n.max(1));
        let bus = InprocBus::new(n);
        let mut groups: Vec<Vec<_>> = (0..threads).map(|_| Vec::new()).collect();
        for (k, a) in self.agents(&bus)?.into_iter().enumerate() {
            groups[k % threads].push(a);
        }
        let per_agent: Vec<(u32, Vec<AgentSample>, u64)> = std::thread::scope(|scope| {
            let handles: Vec<_> = groups
                .into_iter()
                .enumerate()
                .map(|(t, mut group)| {
                    let h = scope.spawn(
                        move || -> Result<Vec<(u32, Vec<AgentSample>, u64)>, SimError> {
                            let mut out: Vec<Vec<AgentSample>> = vec![Vec::new(); group.len()];
                            for a in &mut group {
                                a.start()?;
                            }
                            for _ in 0..total {
                                for (a, o) in group.iter_mut().zip(out.iter_mut()) {
                                    a.step()?;
                                    if (a.steps_done() - 1).is_multiple_of(every) {
                                        o.push(a.last_sample());
                                    }
                                }
                            }
                            for (a, o) in group.iter_mut().zip(out.iter_mut()) {
                                o.push(a.final_sample()?);
                            }
                            Ok(group
                                .iter()
                                .zip(out)
                                .map(|(a, o)| (a.index(), o, a.missed_messages()))
                                .collect())
                        },
                    );
                    (t, h)
                })
                .collect();
            let mut all = Vec::with_capacity(n);
            for (t, h) in handles {
                let r = h
                    .join()
                    .map_err(|_| SimError::AgentThread(u32::try_from(t).unwrap_or(u32::MAX)))?;
                all.extend(r?);
            }
            Ok::<_, SimError>(all)
        })?;
        let mut per_agent = per_agent;
        per_agent.sort_by_key(|(k, _, _)| *k);
        let observer = self.observer();
        let count = per_agent.first().map_or(0, |(_, s, _)| s.len());
        let mut log = RunLog {
            agents: vec![Vec::new(); n],
            ..RunLog::default()
        };
        let mut hooks = NoHooks;
        let mut samples = Vec::with_capacity(n);
        for i in 0..count {
            samples.clear();
            samples.extend(per_agent.iter().filter_map(|(_, s, _)| s.get(i).cloned()));
            record(&observer, &samples, &mut log, &mut hooks);
        }
        let missed_messages = per_agent.iter().map(|(_, _, m)| m).sum();
        Ok(Run {
            log,
            steps: total,
            missed_messages,
            interrupted: false,
        })
    }
}

fn record(
    observer: &Observer,
    samples: &[AgentSample],
    log: &mut RunLog,
    hooks: &mut dyn RunHooks,
) {
    let net = observer.observe(samples);
    hooks.sample(samples, &net);
    for (series, s) in log.agents.iter_mut().zip(samples) {
        series.push(s.clone());
    }
    log.network.push(net);
}
