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
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error};
use formation_so3::law::RigidBodyState;
use formation_so3::nalgebra::{Matrix3, Vector3};

use crate::agent::{AgentConfig, AgentRunner, AttitudeLaw, Disturbance, attitude_of};
use crate::error::SimError;
use crate::graph::Graph;
use crate::sample::{AgentSample, Event, NetworkSample, RunLog};
use crate::scenario::{DisagreementKind, DisturbanceSpec, PairSet, Scenario};
use crate::transport::Transport;
use crate::transport::faults::LinkFaults;
use crate::transport::inproc::{InprocBus, InprocEndpoint};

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

/// One agent's samples, missed messages and events of a threaded run.
type PerAgent = (u32, Vec<AgentSample>, u64, Vec<Event>);

/// The observer: the global view, for metrics only (no law reads it).
#[derive(Debug)]
pub struct Observer {
    graph: Graph,
    /// Topology switches `(start time, graph)`, ascending.
    switches: Vec<(f64, Graph)>,
    laws: Vec<Arc<dyn AttitudeLaw>>,
    inertias: Vec<Matrix3<f64>>,
    omega_d: Vector3<f64>,
    kind: DisagreementKind,
    pairs: PairSet,
    lyapunov: bool,
}

impl Observer {
    /// The network sample at one instant from the agents' samples (index order); an
    /// agent without a sample (killed) is left out, and the metrics are those of the
    /// survivors on the graph reduced to them.
    #[allow(clippy::too_many_lines)] // one metric after the other
    pub fn observe(&self, samples: &[AgentSample]) -> NetworkSample {
        let now = samples.first().map_or(0.0, |s| s.time);
        let graph = self
            .switches
            .iter()
            .rev()
            .find(|(t, _)| *t <= now)
            .map_or(&self.graph, |(_, g)| g);
        if let Some((disagreement, lyapunov, rate_error)) = self
            .laws
            .first()
            .and_then(|law| law.network_metrics(samples))
        {
            return NetworkSample {
                time: samples.first().map_or(0.0, |s| s.time),
                disagreement,
                lyapunov,
                rate_error,
            };
        }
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
        // Agents missing from `samples` (killed) are left out: the metrics are those
        // of the survivors on the graph reduced to them.
        let mut pos = vec![None; graph.len()];
        for (p, s) in samples.iter().enumerate() {
            if let Some(slot) = pos.get_mut(s.agent as usize) {
                *slot = Some(p);
            }
        }
        let at = |agent: usize| pos.get(agent).copied().flatten();
        let n = samples.len();
        let mut disagreement = 0.0;
        match self.pairs {
            PairSet::Edges => {
                for (i, s) in samples.iter().enumerate() {
                    for l in graph.neighbors(s.agent as usize) {
                        if let Some(j) = at(l.agent as usize) {
                            disagreement += l.weight * psi(i, j);
                        }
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
            let inertias: Vec<_> = samples
                .iter()
                .filter_map(|s| self.inertias.get(s.agent as usize).copied())
                .collect();
            let weight = |k: usize, j: usize| {
                let (Some(a), Some(b)) = (samples.get(k), samples.get(j)) else {
                    return 0.0;
                };
                let row = graph.neighbors(a.agent as usize);
                row.binary_search_by_key(&b.agent, |l| l.agent)
                    .ok()
                    .and_then(|i| row.get(i))
                    .map_or(0.0, |l| l.weight)
            };
            self.laws.first().map_or(0.0, |law| {
                law.lyapunov(&states, &inertias, &estimates, &weight)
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
    switches: Vec<(u64, Graph)>,
    laws: Vec<Arc<dyn AttitudeLaw>>,
}

impl Runner {
    /// Prepares a run with the laws the scenario names ([`crate::laws::build_all`]).
    ///
    /// # Errors
    /// [`SimError::Scenario`] when a law cannot be built (gains rejected by the core's
    /// `try_new`, or a law kind this build does not have), or [`SimError::Config`]
    /// for a law that needs a connected graph on a disconnected one.
    pub fn new(scenario: Scenario) -> Result<Self, SimError> {
        let laws = crate::laws::build_all(&scenario)?;
        Self::with_built(scenario, laws)
    }

    /// Prepares a run with laws from `factory` (for laws defined outside this crate).
    ///
    /// # Errors
    /// Whatever `factory` returns, or [`SimError::Config`] for a law that needs a
    /// connected graph on a disconnected one.
    pub fn with_laws(scenario: Scenario, factory: &LawFactory<'_>) -> Result<Self, SimError> {
        let laws = (0..scenario.agent_count())
            .map(|k| factory(&scenario, k))
            .collect::<Result<Vec<_>, _>>()?;
        Self::with_built(scenario, laws)
    }

    fn with_built(scenario: Scenario, laws: Vec<Arc<dyn AttitudeLaw>>) -> Result<Self, SimError> {
        let graph = scenario.graph()?;
        let switches = scenario.topology_switches()?;
        let union = scenario.union_graph()?;
        if laws.iter().any(|l| l.needs_connected_graph()) && !union.is_connected() {
            return Err(SimError::Config(format!(
                "graph: law {} needs a connected graph",
                laws[0].name()
            )));
        }
        Ok(Self {
            scenario,
            graph,
            switches,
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

    /// Names of the estimate words of agent 0's law: `J_hat_rc` (row, column, 1-based)
    /// for the 9 words of an inertia estimate, `e0, e1, …` otherwise.
    pub fn estimate_names(&self) -> Vec<String> {
        let n = self.laws.first().map_or(0, |l| l.estimate_len());
        if n == 9 {
            (0..9)
                .map(|i| format!("J_hat_{}{}", i / 3 + 1, i % 3 + 1))
                .collect()
        } else {
            (0..n).map(|i| format!("e{i}")).collect()
        }
    }

    /// One `topology_switch` event per `[[topology]]` entry (agent 0 stands for the
    /// network), for the recording.
    #[allow(clippy::cast_precision_loss)]
    pub fn switch_events(&self) -> Vec<Event> {
        self.switches
            .iter()
            .enumerate()
            .map(|(k, (step, g))| Event {
                time: *step as f64 * self.scenario.step,
                agent: 0,
                kind: "topology_switch".to_owned(),
                detail: format!(
                    "graph of topology[{k}] from step {step} on ({} edges, {})",
                    g.edge_count(),
                    if g.is_connected() {
                        "connected"
                    } else {
                        "disconnected"
                    }
                ),
            })
            .collect()
    }

    /// The observer of this run.
    pub fn observer(&self) -> Observer {
        let s = &self.scenario;
        #[allow(clippy::cast_precision_loss)]
        let switches = self
            .switches
            .iter()
            .map(|(step, g)| (*step as f64 * s.step, g.clone()))
            .collect();
        Observer {
            graph: self.graph.clone(),
            switches,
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
            switches: self
                .switches
                .iter()
                .map(|(step, g)| (*step, g.neighbors(k as usize).to_vec()))
                .collect(),
            law,
            disturbance,
            step: s.step,
            steps: s.steps(),
        })
    }

    fn agents(
        &self,
        bus: &Arc<InprocBus>,
    ) -> Result<Vec<AgentRunner<LinkFaults<InprocEndpoint>>>, SimError> {
        let plan = self.scenario.fault_plan();
        (0..self.scenario.agent_count())
            .map(|k| {
                let cfg = self.agent_config(k)?;
                let neighbors = cfg.listens_to();
                let ep =
                    LinkFaults::new(bus.endpoint(k, neighbors.clone()), &neighbors, plan.clone());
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
        let bus = InprocBus::sequential(n);
        let mut agents = self.agents(&bus)?;
        let mut log = RunLog {
            agents: vec![Vec::new(); n],
            ..RunLog::default()
        };
        for a in &mut agents {
            a.start()?;
        }
        let kills: Vec<Option<u64>> = (0..self.scenario.agent_count())
            .map(|k| self.scenario.kill_step(k))
            .collect();
        let mut alive = vec![true; n];
        let mut samples = Vec::with_capacity(n);
        let mut heard = Vec::new();
        let mut interrupted = false;
        let mut done = 0;
        for k in 1..=total {
            if hooks.cancelled() {
                interrupted = true;
                break;
            }
            for ((a, live), kill) in agents.iter_mut().zip(&mut alive).zip(&kills) {
                if !*live {
                    continue;
                }
                if *kill == Some(a.steps_done()) {
                    kill_agent(a, &mut log);
                    *live = false;
                    continue;
                }
                a.step()?;
                // Collected while the agent is in cache (a second sweep over a large
                // network costs a cache miss per agent), recorded after this step's
                // kills as before.
                heard.extend(a.transport_mut().take_events());
            }
            log.events.append(&mut heard);
            done = k;
            if (k - 1).is_multiple_of(every) {
                samples.clear();
                samples.extend(
                    agents
                        .iter()
                        .zip(&alive)
                        .filter(|(_, l)| **l)
                        .map(|(a, _)| a.last_sample()),
                );
                record(&observer, &samples, &mut log, hooks);
            }
            hooks.progress(k, total);
        }
        samples.clear();
        for (a, live) in agents.iter_mut().zip(&alive) {
            if *live {
                samples.push(a.final_sample()?);
            }
        }
        record(&observer, &samples, &mut log, hooks);
        add_drop_events(&agents, &mut log);
        log.events.extend(self.switch_events());
        log.events.sort_by(|a, b| a.time.total_cmp(&b.time));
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
        self.run_threaded_until(threads, &AtomicBool::new(false))
    }

    /// [`Runner::run_threaded`], stopping between steps once `cancel` is set (Ctrl-C):
    /// the threads agree on a last step that none has passed (without a barrier per step),
    /// every agent completes exactly that many, and the run ends as
    /// [`Runner::run`] ends when its hooks cancel — final samples taken, the log
    /// consistent, [`Run::interrupted`] set. The log is then the one of the
    /// sequential run stopped after the same step, bit for bit.
    ///
    /// # Errors
    /// As [`Runner::run_threaded`].
    #[allow(clippy::too_many_lines)] // the thread body and the assembly read best together
    pub fn run_threaded_until(&self, threads: usize, cancel: &AtomicBool) -> Result<Run, SimError> {
        let n = self.scenario.agent_count() as usize;
        let total = self.scenario.steps();
        let every = self.scenario.record.every.max(1);
        let threads = threads.clamp(1, n.max(1));
        let bus = InprocBus::new(n);
        let mut groups: Vec<Vec<_>> = (0..threads).map(|_| Vec::new()).collect();
        for (k, a) in self.agents(&bus)?.into_iter().enumerate() {
            groups[k % threads].push(a);
        }
        let scenario = &self.scenario;
        let stop = StopAgreement::new(cancel, threads);
        let stop = &stop;
        let per_agent: Vec<PerAgent> = std::thread::scope(|scope| {
            let handles: Vec<_> = groups
                .into_iter()
                .enumerate()
                .map(|(t, mut group)| {
                    let h = scope.spawn(move || -> Result<Vec<PerAgent>, SimError> {
                        let mut out: Vec<Vec<AgentSample>> = vec![Vec::new(); group.len()];
                        let mut logs: Vec<RunLog> = vec![RunLog::default(); group.len()];
                        let mut alive = vec![true; group.len()];
                        for a in &mut group {
                            a.start()?;
                        }
                        for k in 1..=total {
                            if !stop.allows(t, k) {
                                break;
                            }
                            for (((a, o), l), live) in group
                                .iter_mut()
                                .zip(out.iter_mut())
                                .zip(logs.iter_mut())
                                .zip(alive.iter_mut())
                            {
                                if !*live {
                                    continue;
                                }
                                if scenario.kill_step(a.index()) == Some(a.steps_done()) {
                                    kill_agent(a, l);
                                    *live = false;
                                    continue;
                                }
                                a.step()?;
                                l.events.extend(a.transport_mut().take_events());
                                if (a.steps_done() - 1).is_multiple_of(every) {
                                    o.push(a.last_sample());
                                }
                            }
                        }
                        for (((a, o), l), live) in group
                            .iter_mut()
                            .zip(out.iter_mut())
                            .zip(logs.iter_mut())
                            .zip(&alive)
                        {
                            if *live {
                                o.push(a.final_sample()?);
                            }
                            add_drop_events(std::slice::from_ref(a), l);
                        }
                        Ok(group
                            .iter()
                            .zip(out)
                            .zip(logs)
                            .map(|((a, o), l)| (a.index(), o, a.missed_messages(), l.events))
                            .collect())
                    });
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
        per_agent.sort_by_key(|(k, _, _, _)| *k);
        let observer = self.observer();
        let count = per_agent
            .iter()
            .map(|(_, s, _, _)| s.len())
            .max()
            .unwrap_or(0);
        let mut log = RunLog {
            agents: vec![Vec::new(); n],
            ..RunLog::default()
        };
        let mut hooks = NoHooks;
        let mut samples = Vec::with_capacity(n);
        for i in 0..count {
            samples.clear();
            // Killed agents stop early; the last instant is everyone's final sample.
            let last = i + 1 == count;
            samples.extend(per_agent.iter().filter_map(|(_, s, _, _)| {
                if last && s.len() < count {
                    None
                } else {
                    s.get(i).cloned()
                }
            }));
            record(&observer, &samples, &mut log, &mut hooks);
        }
        log.events = per_agent
            .iter()
            .flat_map(|(_, _, _, e)| e.iter().cloned())
            .chain(self.switch_events())
            .collect();
        log.events.sort_by(|a, b| a.time.total_cmp(&b.time));
        let missed_messages = per_agent.iter().map(|(_, _, m, _)| m).sum();
        let steps = stop.last().map_or(total, |last| last.min(total));
        Ok(Run {
            log,
            steps,
            missed_messages,
            interrupted: steps < total,
        })
    }
}

/// How the agent threads of [`Runner::run_threaded_until`] agree on the last step of a
/// cancelled run without a barrier per step.
///
/// In lockstep a thread that stops early leaves its neighbours waiting for its next
/// exchange, so every thread must stop after the same step `P`, one that none has
/// passed yet. Before step `k` a thread records `k` in its own slot and then reads
/// `frozen`; the first thread to see `cancel` sets `frozen`, then reads every slot and
/// publishes their maximum as `P`. With sequentially consistent operations either a
/// thread read `frozen` before it was set — then its slot was written before it was
/// read, so `k ≤ P` — or it saw `frozen` and waits for `P`: no thread goes beyond
/// `P`, and every thread carries out all steps up to `P`, whose exchanges its
/// neighbours therefore publish.
struct StopAgreement<'a> {
    cancel: &'a AtomicBool,
    frozen: AtomicBool,
    /// `P`, `u64::MAX` until decided.
    last: AtomicU64,
    /// The step each thread started last.
    started: Vec<Slot>,
}

/// One thread's counter, alone on its cache line.
#[repr(align(128))]
struct Slot(AtomicU64);

impl<'a> StopAgreement<'a> {
    fn new(cancel: &'a AtomicBool, threads: usize) -> Self {
        Self {
            cancel,
            frozen: AtomicBool::new(false),
            last: AtomicU64::new(u64::MAX),
            started: (0..threads).map(|_| Slot(AtomicU64::new(0))).collect(),
        }
    }

    /// Whether thread `thread` may carry out step `k`.
    fn allows(&self, thread: usize, k: u64) -> bool {
        if let Some(slot) = self.started.get(thread) {
            slot.0.store(k, Ordering::SeqCst);
        }
        if !self.frozen.load(Ordering::SeqCst) {
            if !self.cancel.load(Ordering::Relaxed) {
                return true;
            }
            if self
                .frozen
                .compare_exchange(false, true, Ordering::SeqCst, Ordering::SeqCst)
                .is_ok()
            {
                let p = self
                    .started
                    .iter()
                    .map(|s| s.0.load(Ordering::SeqCst))
                    .max()
                    .unwrap_or(k);
                self.last.store(p, Ordering::SeqCst);
            }
        }
        loop {
            let last = self.last.load(Ordering::SeqCst);
            if last != u64::MAX {
                return k <= last;
            }
            std::thread::yield_now();
        }
    }

    /// `P`, if the run was cancelled.
    fn last(&self) -> Option<u64> {
        let last = self.last.load(Ordering::SeqCst);
        (last != u64::MAX).then_some(last)
    }
}

/// Kills agent `a` now (it publishes nothing more) and records it.
fn kill_agent(a: &mut AgentRunner<LinkFaults<InprocEndpoint>>, log: &mut RunLog) {
    a.transport().inner().die();
    let time = a.last_sample().time;
    log.events.push(Event {
        time,
        agent: a.index(),
        kind: "agent_killed".to_owned(),
        detail: format!(
            "agent {} killed by the scenario after {} steps",
            a.index(),
            a.steps_done()
        ),
    });
}

/// One `message_dropped` event per agent whose incoming links lost messages.
fn add_drop_events(agents: &[AgentRunner<LinkFaults<InprocEndpoint>>], log: &mut RunLog) {
    for a in agents {
        let lost = a.transport().dropped_total();
        if lost > 0 {
            log.events.push(Event {
                time: a.last_sample().time,
                agent: a.index(),
                kind: "message_dropped".to_owned(),
                detail: format!(
                    "{lost} incoming messages lost on the links of agent {}",
                    a.index()
                ),
            });
        }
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
    for s in samples {
        if let Some(series) = log.agents.get_mut(s.agent as usize) {
            series.push(s.clone());
        }
    }
    log.network.push(net);
}
