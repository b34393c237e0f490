//! One assembly of a run for every runner and transport: the agents' records (samples,
//! events, their final counts) in, sampling instants with their network metrics and
//! the events in time order out, to the run's hooks.
//!
//! An instant is complete once every agent still running has delivered its sample of
//! that time; an agent whose loop ended (a scenario kill, a crash) is left out from
//! then on, and the network metrics are those of the survivors on the graph reduced to
//! them. Events are held until the instant at or after their time is complete and
//! then handed on sorted by (time, agent, kind, detail), so the order does not depend
//! on which thread or process delivered first: a run over threads or processes gives
//! its hooks exactly what the sequential run gives.

use std::collections::VecDeque;

use crate::agent::{Counts, Record};
use crate::graph::Graph;
use crate::kinds::{self, NetworkObserver};
use crate::runner::RunHooks;
use crate::sample::{AgentSample, Event, NetworkSample};

/// The observer: the global view, for metrics only (no law reads it).
#[derive(Debug)]
pub struct Observer {
    graph: Graph,
    /// Topology switches `(start time, graph)`, ascending.
    switches: Vec<(f64, Graph)>,
    inner: Box<dyn NetworkObserver>,
}

impl Observer {
    /// The observer of a kind on `graph`, switching to each `(time, graph)` from its time on.
    pub fn new(graph: Graph, switches: Vec<(f64, Graph)>, inner: Box<dyn NetworkObserver>) -> Self {
        Self {
            graph,
            switches,
            inner,
        }
    }

    /// The network sample at one instant from the agents' samples (index order).
    pub fn observe(&mut self, samples: &[AgentSample]) -> NetworkSample {
        let now = samples.first().map_or(0.0, |s| s.time);
        let graph = self
            .switches
            .iter()
            .rev()
            .find(|(t, _)| *t <= now)
            .map_or(&self.graph, |(_, g)| g);
        kinds::network_sample(&mut *self.inner, graph, samples)
    }
}

/// What an assembly counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Assembled {
    /// Sampling instants handed on.
    pub instants: u64,
    /// Events handed on.
    pub events: u64,
    /// The agents' counts, summed.
    pub counts: Counts,
    /// The step of the last instant handed on (by an assembly
    /// [`with_progress`](Assembler::with_progress); 0 otherwise).
    pub last_step: u64,
    /// Whether an agent's end condition held (an event of the kind
    /// [`Assembler::ending`] names arrived): the run ended by it.
    pub ended: bool,
}

/// Assembles the records of `n` agents into instants for `hooks`.
pub struct Assembler<'h> {
    observer: Observer,
    hooks: &'h mut dyn RunHooks,
    queues: Vec<VecDeque<AgentSample>>,
    done: Vec<bool>,
    events: Vec<Event>,
    scratch: Vec<AgentSample>,
    totals: Assembled,
    /// The step `h` and the number of steps, to report progress from sample times.
    clock: Option<(f64, u64)>,
    /// The kind of the events by which agents end the run.
    ending: Option<&'static str>,
}

impl std::fmt::Debug for Assembler<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Assembler")
            .field("agents", &self.queues.len())
            .field("totals", &self.totals)
            .finish_non_exhaustive()
    }
}

fn event_order(a: &Event, b: &Event) -> std::cmp::Ordering {
    a.time
        .total_cmp(&b.time)
        .then(a.agent.cmp(&b.agent))
        .then_with(|| a.kind.cmp(&b.kind))
        .then_with(|| a.detail.cmp(&b.detail))
}

impl<'h> Assembler<'h> {
    /// An assembly of `agents` agents' records, with the events known in advance (the
    /// scenario's topology switches).
    pub fn new(
        agents: usize,
        observer: Observer,
        hooks: &'h mut dyn RunHooks,
        known: Vec<Event>,
    ) -> Self {
        Self {
            observer,
            hooks,
            queues: (0..agents).map(|_| VecDeque::new()).collect(),
            done: vec![false; agents],
            events: known,
            scratch: Vec::with_capacity(agents),
            totals: Assembled::default(),
            clock: None,
            ending: None,
        }
    }

    /// Events of the kind `kind` mark an agent's end condition (the agents' kind's
    /// [`crate::kinds::Kind::ending`]): one of them ends the run
    /// ([`Assembled::ended`]).
    #[must_use]
    pub fn ending(mut self, kind: Option<&'static str>) -> Self {
        self.ending = kind;
        self
    }

    fn note(&mut self, e: &Event) {
        if self.ending.is_some_and(|k| k == e.kind) {
            self.totals.ended = true;
        }
    }

    /// Reports [`RunHooks::progress`] at every instant it assembles from queued
    /// records (runners whose agents step on their own threads or processes), as the
    /// step of the instant's time on a run of `total` steps of `h`.
    #[must_use]
    pub fn with_progress(mut self, h: f64, total: u64) -> Self {
        self.clock = Some((h, total));
        self
    }

    /// The run's hooks.
    pub fn hooks(&mut self) -> &mut dyn RunHooks {
        &mut *self.hooks
    }

    /// One record of agent `agent`, in the agent's own order; hands on every instant
    /// it completes.
    pub fn push(&mut self, agent: u32, record: Record) {
        let k = agent as usize;
        match record {
            Record::Sample(s) => {
                if let Some(q) = self.queues.get_mut(k) {
                    q.push_back(s);
                }
            }
            Record::Event(e) => {
                self.note(&e);
                self.events.push(e);
            }
            Record::Done(c) => {
                if let Some(d) = self.done.get_mut(k) {
                    *d = true;
                }
                self.totals.counts.missed += c.missed;
                self.totals.counts.rejected += c.rejected;
            }
        }
        self.emit_ready();
    }

    /// Marks `agent` ended without its counts (a process that died).
    pub fn end(&mut self, agent: u32) {
        if let Some(d) = self.done.get_mut(agent as usize) {
            *d = true;
        }
        self.emit_ready();
    }

    /// Whether `agent` has a sample waiting or has ended (a puller reads another
    /// agent's records then).
    pub fn satisfied(&self, agent: u32) -> bool {
        let k = agent as usize;
        self.done.get(k).copied().unwrap_or(true)
            || self.queues.get(k).is_some_and(|q| !q.is_empty())
    }

    fn emit_ready(&mut self) {
        loop {
            let waiting = self
                .queues
                .iter()
                .zip(&self.done)
                .any(|(q, d)| q.is_empty() && !*d);
            if waiting {
                return;
            }
            let Some(t) = self
                .queues
                .iter()
                .filter_map(|q| q.front().map(|s| s.time))
                .min_by(f64::total_cmp)
            else {
                return;
            };
            let mut samples = std::mem::take(&mut self.scratch);
            samples.clear();
            for q in &mut self.queues {
                if q.front().is_some_and(|s| s.time.total_cmp(&t).is_eq())
                    && let Some(s) = q.pop_front()
                {
                    samples.push(s);
                }
            }
            self.instant(&samples);
            self.scratch = samples;
            if let Some((h, total)) = self.clock {
                // Sample times are whole steps, so the quotient rounds to the step.
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let step = ((t / h).round().max(0.0) as u64).min(total);
                self.hooks.progress(step, total);
                self.totals.last_step = step;
            }
        }
    }

    /// Hands on one complete instant (the samples of every agent present, index order);
    /// for a runner that holds every agent (the sequential one), which need not queue.
    pub fn instant(&mut self, samples: &[AgentSample]) {
        let net = self.observer.observe(samples);
        self.hooks.instant(samples, &net);
        self.totals.instants += 1;
    }

    /// An event now (for a runner that holds every agent).
    pub fn event(&mut self, e: Event) {
        self.note(&e);
        self.events.push(e);
    }

    /// Adds an agent's final counts (for a runner that holds every agent).
    pub fn count(&mut self, c: Counts) {
        self.totals.counts.missed += c.missed;
        self.totals.counts.rejected += c.rejected;
    }

    ///
    /// Events are handed on once, at the end, in (time, agent, kind, detail) order: an
    /// event can reach the assembly after later instants (a death a neighbour notices a
    /// step late, the drops an agent reports when it finishes), and when it does depends
    /// on thread timing; held to the end, every transport and thread count gives the
    /// same sequence. They are few (faults, rejections), so holding them costs little.
    fn flush_events(&mut self) {
        let mut due = std::mem::take(&mut self.events);
        due.sort_by(event_order);
        for e in &due {
            self.hooks.event(e);
        }
        self.totals.events += due.len() as u64;
    }

    /// Hands on what is left: every remaining sample as its instants, then every event.
    pub fn finish(mut self) -> Assembled {
        for d in &mut self.done {
            *d = true;
        }
        self.emit_ready();
        self.flush_events();
        self.totals
    }
}
