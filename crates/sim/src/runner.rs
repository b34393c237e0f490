//! The deterministic runner: builds each agent's slice of a scenario, drives the agents
//! in lockstep through their transport endpoints, and streams the samples, the
//! observer's network metrics and the events to the run's [`RunHooks`] (a recorder, a
//! summary, a plot buffer, a collector), keeping none of them itself.
//!
//! A run is a pure function of the scenario (and its seed): agents are stepped in
//! index order, sums run in neighbour-index order, random draws come from
//! per-purpose, per-agent streams ([`crate::scenario::stream`]), and no wall-clock
//! enters the results. The sequential and the threaded runner call the very same
//! [`AgentRunner::step`] and hand their records to the same [`Assembler`], so they
//! give bit-identical runs.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, mpsc};

use crate::agent::{AgentConfig, AgentRunner, Counts, Record};
use crate::assemble::{Assembled, Assembler, Observer};
use crate::error::SimError;
use crate::graph::Graph;
use crate::kinds::Layout;
use crate::sample::{AgentSample, Event, NetworkSample, RunLog};
use crate::scenario::Scenario;
use crate::stop::StopAgreement;
use crate::transport::Transport;
use crate::transport::faults::LinkFaults;
use crate::transport::inproc::{InprocBus, InprocEndpoint};

/// Hooks a caller may give a run: streaming samples and events (a recorder, a summary),
/// progress (a bar), cancellation (Ctrl-C). Every method has a do-nothing default.
pub trait RunHooks {
    /// All present agents' samples and the network sample at one sampling instant, in
    /// time order.
    fn instant(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        let _ = (agents, network);
    }

    /// An event, in time order.
    fn event(&mut self, event: &Event) {
        let _ = event;
    }

    /// `done` of `total` steps are complete.
    fn progress(&mut self, done: u64, total: u64) {
        let _ = (done, total);
    }

    /// Whether the run should stop early (checked once per step).
    fn cancelled(&mut self) -> bool {
        false
    }
}

/// Hooks that do nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoHooks;

impl RunHooks for NoHooks {}

/// Hooks that keep everything in a [`RunLog`] (tests, Python).
#[derive(Clone, Debug, Default)]
pub struct LogCollector {
    /// What was collected.
    pub log: RunLog,
}

impl LogCollector {
    /// A collector for `agents` agents.
    pub fn new(agents: usize) -> Self {
        Self {
            log: RunLog {
                agents: vec![Vec::new(); agents],
                ..RunLog::default()
            },
        }
    }
}

impl RunHooks for LogCollector {
    fn instant(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        for s in agents {
            if let Some(series) = self.log.agents.get_mut(s.agent as usize) {
                series.push(s.clone());
            }
        }
        self.log.network.push(network.clone());
    }

    fn event(&mut self, event: &Event) {
        self.log.events.push(event.clone());
    }
}

/// Several hooks at once, in order.
pub struct Fanout<'a>(pub Vec<&'a mut dyn RunHooks>);

impl RunHooks for Fanout<'_> {
    fn instant(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        for h in &mut self.0 {
            h.instant(agents, network);
        }
    }
    fn event(&mut self, event: &Event) {
        for h in &mut self.0 {
            h.event(event);
        }
    }
    fn progress(&mut self, done: u64, total: u64) {
        for h in &mut self.0 {
            h.progress(done, total);
        }
    }
    fn cancelled(&mut self) -> bool {
        self.0.iter_mut().any(|h| h.cancelled())
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOutcome {
    /// Steps carried out.
    pub steps: u64,
    /// Whether the run was stopped before its end (cancelled: Ctrl-C, a hook, a
    /// supervisor's request), not by its kind's end condition.
    pub interrupted: bool,
    /// Whether the kind's end condition ended the run (a capture, see
    /// [`crate::stop`]): its agents carried out the steps they agreed on after it held.
    pub ended: bool,
    /// Sampling instants handed to the hooks.
    pub instants: u64,
    /// Events handed to the hooks.
    pub events: u64,
    /// The agents' counts (missed and refused messages), summed.
    pub counts: Counts,
}

impl RunOutcome {
    /// The outcome of a run that carried out `steps` of `total` steps: interrupted if
    /// it stopped short of them but not by its kind's end condition.
    pub(crate) fn new(steps: u64, total: u64, a: Assembled) -> Self {
        Self {
            steps,
            interrupted: steps < total && !a.ended,
            ended: a.ended,
            instants: a.instants,
            events: a.events,
            counts: a.counts,
        }
    }
}

/// A run kept in memory ([`Runner::collect`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Run {
    /// Samples and events.
    pub log: RunLog,
    /// How it ended.
    pub outcome: RunOutcome,
}

/// A scenario ready to run: its graph and its topology switches built and checked.
#[derive(Debug)]
pub struct Runner {
    scenario: Scenario,
    graph: Graph,
    switches: Vec<(u64, Graph)>,
    envelope: crate::kinds::Envelope,
}

impl Runner {
    /// Prepares a run.
    ///
    /// # Errors
    /// [`SimError::Scenario`] for a bad explicit edge list, [`SimError::Config`] for a
    /// law that needs a connected graph on a disconnected one.
    pub fn new(scenario: Scenario) -> Result<Self, SimError> {
        let graph = scenario.graph()?;
        let switches = scenario.topology_switches()?;
        let union = scenario.union_graph()?;
        let kind = scenario.kind();
        if kind.needs_connected_graph() && !union.is_connected() {
            return Err(SimError::Config(format!(
                "graph: law {} needs a connected graph",
                kind.law_name()
            )));
        }
        let envelope = kind.envelope(&scenario);
        Ok(Self {
            scenario,
            graph,
            switches,
            envelope,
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

    /// The law's name for reports.
    pub fn law_name(&self) -> String {
        self.scenario.kind().law_name()
    }

    /// What the run records.
    pub fn layout(&self) -> &Layout {
        self.scenario.kind().layout()
    }

    /// One `topology_switch` event per `[[topology]]` entry (agent 0 stands for the
    /// network).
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
        Observer::new(self.graph.clone(), switches, s.kind().observer(s))
    }

    /// An assembly of this run's records for `hooks`.
    pub fn assembler<'h>(&self, hooks: &'h mut dyn RunHooks) -> Assembler<'h> {
        Assembler::new(
            self.scenario.agent_count() as usize,
            self.observer(),
            hooks,
            self.switch_events(),
        )
        .ending(self.scenario.kind().ending())
    }

    /// [`Runner::assembler`] reporting progress from the instants it assembles (for
    /// runners whose agents step elsewhere: threads, processes).
    pub fn assembler_with_progress<'h>(&self, hooks: &'h mut dyn RunHooks) -> Assembler<'h> {
        self.assembler(hooks)
            .with_progress(self.scenario.step, self.scenario.steps())
    }

    /// Agent `k`'s slice of the scenario: all that its step loop needs, computed from
    /// the scenario and `k` alone (so a process running only agent `k` builds it too).
    ///
    /// # Errors
    /// [`SimError::Config`] for an unknown agent.
    pub fn agent_config(&self, k: u32) -> Result<AgentConfig, SimError> {
        let s = &self.scenario;
        Ok(AgentConfig {
            index: k,
            core: s.kind().core(k, s)?,
            neighbors: self.graph.neighbors(k as usize).to_vec(),
            switches: self
                .switches
                .iter()
                .map(|(step, g)| (*step, g.neighbors(k as usize).to_vec()))
                .collect(),
            step: s.step,
            steps: s.steps(),
            ending_margin: crate::stop::ending_margin(s),
            envelope: self.envelope.clone(),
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

    /// Runs the scenario to the end (or until `hooks` cancel) in memory and keeps
    /// everything.
    ///
    /// # Errors
    /// As [`Runner::run`].
    pub fn collect(&self) -> Result<Run, SimError> {
        let mut collector = LogCollector::new(self.scenario.agent_count() as usize);
        let outcome = self.run(&mut collector)?;
        Ok(Run {
            log: collector.log,
            outcome,
        })
    }

    /// Runs every agent in turn on this thread, over the in-process transport,
    /// streaming to `hooks`.
    ///
    /// # Errors
    /// [`SimError`] from the agents or the transport.
    pub fn run(&self, hooks: &mut dyn RunHooks) -> Result<RunOutcome, SimError> {
        let n = self.scenario.agent_count() as usize;
        let total = self.scenario.steps();
        let every = self.scenario.record.every.max(1);
        let bus = InprocBus::sequential(n);
        let mut agents = self.agents(&bus)?;
        for a in &mut agents {
            a.start()?;
        }
        let kills: Vec<Option<u64>> = (0..self.scenario.agent_count())
            .map(|k| self.scenario.kill_step(k))
            .collect();
        let mut alive = vec![true; n];
        let mut samples: Vec<AgentSample> = Vec::with_capacity(n);
        let mut done = 0;
        let mut assembler = self.assembler(hooks);
        for k in 1..=total {
            if assembler.hooks().cancelled() {
                break;
            }
            // Every live agent carried out the last step agreed on after an end
            // condition.
            let mut live = agents.iter().zip(&alive).filter(|(_, l)| **l);
            if live.clone().next().is_some() && live.all(|(a, _)| a.stopped()) {
                break;
            }
            for ((a, live), kill) in agents.iter_mut().zip(&mut alive).zip(&kills) {
                if !*live || a.stopped() {
                    continue;
                }
                if *kill == Some(a.steps_done()) {
                    let killed = a.kill();
                    a.finish(Some(killed), &mut |r| match r {
                        Record::Event(e) => assembler.event(e),
                        Record::Done(c) => assembler.count(c),
                        Record::Sample(_) => {}
                    });
                    *live = false;
                    continue;
                }
                a.step()?;
                // Collected while the agent is in cache (a second sweep over a large
                // network costs a cache miss per agent).
                for e in a.take_events() {
                    assembler.event(e);
                }
            }
            done = k;
            if (k - 1).is_multiple_of(every) {
                fill(&mut samples, agents.iter().zip(&alive), |a, s| {
                    a.last_sample_into(s);
                });
                assembler.instant(&samples);
            }
            assembler.hooks().progress(k, total);
        }
        samples.clear();
        for (a, live) in agents.iter_mut().zip(&alive) {
            if *live {
                samples.push(a.final_sample()?);
                for e in a.take_events() {
                    assembler.event(e);
                }
            }
        }
        assembler.instant(&samples);
        for (a, live) in agents.iter_mut().zip(&alive) {
            if *live {
                a.finish(None, &mut |r| match r {
                    Record::Event(e) => assembler.event(e),
                    Record::Done(c) => assembler.count(c),
                    Record::Sample(_) => {}
                });
            }
        }
        Ok(RunOutcome::new(done, total, assembler.finish()))
    }

    /// Runs the agents on `threads` threads (agents dealt round-robin), each agent in
    /// its own lockstep loop over the in-process transport. Same arithmetic as
    /// [`Runner::run`], hence the same hooks' calls, bit for bit.
    ///
    /// # Errors
    /// [`SimError`] from the agents or the transport, [`SimError::AgentThread`] if an
    /// agent thread panicked.
    pub fn run_threaded(
        &self,
        threads: usize,
        hooks: &mut dyn RunHooks,
    ) -> Result<RunOutcome, SimError> {
        self.run_threaded_until(threads, &AtomicBool::new(false), hooks)
    }

    /// [`Runner::run_threaded`], stopping between steps once `cancel` is set (Ctrl-C)
    /// or `hooks` cancel: the threads agree on a last step that none has passed
    /// (without a barrier per step), every agent completes exactly that many, and the
    /// run ends as [`Runner::run`] ends when its hooks cancel — final samples taken,
    /// [`RunOutcome::interrupted`] set; the hooks then saw what they see from the
    /// sequential run stopped after the same step, bit for bit.
    ///
    /// # Errors
    /// As [`Runner::run_threaded`].
    #[allow(clippy::too_many_lines)] // the thread body and the assembly read best together
    pub fn run_threaded_until(
        &self,
        threads: usize,
        cancel: &AtomicBool,
        hooks: &mut dyn RunHooks,
    ) -> Result<RunOutcome, SimError> {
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
        let (tx, rx) = mpsc::sync_channel::<(u32, Record)>(4 * n + 64);
        let mut assembler = self.assembler_with_progress(hooks);
        let result = std::thread::scope(|scope| {
            let handles: Vec<_> = groups
                .into_iter()
                .enumerate()
                .map(|(t, mut group)| {
                    let tx = tx.clone();
                    scope.spawn(move || -> Result<u64, SimError> {
                        let send = |k: u32, r: Record| {
                            let _ = tx.send((k, r));
                        };
                        let mut alive = vec![true; group.len()];
                        for a in &mut group {
                            a.start()?;
                        }
                        for k in 1..=total {
                            if !stop.allows(t, k) {
                                break;
                            }
                            let mut live = group.iter().zip(&alive).filter(|(_, l)| **l);
                            if live.clone().next().is_some() && live.all(|(a, _)| a.stopped()) {
                                break;
                            }
                            for (a, live) in group.iter_mut().zip(alive.iter_mut()) {
                                if !*live || a.stopped() {
                                    continue;
                                }
                                let me = a.index();
                                if scenario.kill_step(me) == Some(a.steps_done()) {
                                    let killed = a.kill();
                                    a.finish(Some(killed), &mut |r| send(me, r));
                                    *live = false;
                                    continue;
                                }
                                a.step()?;
                                for e in a.take_events() {
                                    send(me, Record::Event(e));
                                }
                                if (a.steps_done() - 1).is_multiple_of(every) {
                                    send(me, Record::Sample(a.last_sample()));
                                }
                            }
                        }
                        for (a, live) in group.iter_mut().zip(&alive) {
                            if *live {
                                let me = a.index();
                                let last = a.final_sample()?;
                                for e in a.take_events() {
                                    send(me, Record::Event(e));
                                }
                                send(me, Record::Sample(last));
                                a.finish(None, &mut |r| send(me, r));
                            }
                        }
                        Ok(group
                            .iter()
                            .map(AgentRunner::stop_at)
                            .min()
                            .unwrap_or(u64::MAX))
                    })
                })
                .collect();
            drop(tx);
            for (k, record) in rx {
                assembler.push(k, record);
                if assembler.hooks().cancelled() {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
            let mut first = Ok(u64::MAX);
            for (t, h) in handles.into_iter().enumerate() {
                let r = h
                    .join()
                    .map_err(|_| SimError::AgentThread(u32::try_from(t).unwrap_or(u32::MAX)))
                    .and_then(|r| r);
                first = match (first, r) {
                    (Ok(a), Ok(b)) => Ok(a.min(b)),
                    (Err(e), _) | (_, Err(e)) => Err(e),
                };
            }
            first
        });
        // The last step agreed on: by a cancellation, or after an end condition.
        let agreed = result?;
        let steps = stop
            .last()
            .map_or(total, |last| last.min(total))
            .min(agreed);
        Ok(RunOutcome::new(steps, total, assembler.finish()))
    }
}

/// `out` refilled with one sample per live agent, written by `write` into the buffers
/// already there.
fn fill<'a, T: Transport + 'a>(
    out: &mut Vec<AgentSample>,
    agents: impl Iterator<Item = (&'a AgentRunner<T>, &'a bool)>,
    write: impl Fn(&AgentRunner<T>, &mut AgentSample),
) {
    let mut used = 0;
    for (a, live) in agents {
        if !*live {
            continue;
        }
        if out.len() <= used {
            out.push(AgentSample::default());
        }
        if let Some(s) = out.get_mut(used) {
            write(a, s);
        }
        used += 1;
    }
    out.truncate(used);
}
