//! One agent: its dynamics ([`AgentCore`], built by its kind) and its per-agent step
//! loop over one [`Transport`] endpoint ([`AgentRunner`]).
//!
//! [`AgentRunner`] is everything one vehicle runs, and nothing more: its own slice of the
//! scenario ([`AgentConfig`]) and one endpoint. The sequential runner drives many of
//! them in turn on one thread; the threaded runner gives each its own thread; a
//! shared-memory transport can give each its own process. The arithmetic is the same in
//! all three, so the results are bit-identical.
//!
//! # One agent per thread or per process
//! A process that runs only agent `k` builds the same slice from the scenario and `k`
//! ([`crate::runner::Runner::agent_config`]) and drives it through its own endpoint:
//! ```
//! use formation_sim::agent::{AgentRunner, Record};
//! use formation_sim::scenario::bundled;
//! use formation_sim::transport::inproc::InprocBus;
//! use formation_sim::{Runner, Scenario};
//!
//! let mut scenario = Scenario::from_toml(bundled("tree13").unwrap()).unwrap();
//! scenario.duration = 0.05;
//! let runner = Runner::new(scenario).unwrap();
//! let bus = InprocBus::new(13);
//! let finals: Vec<_> = std::thread::scope(|s| {
//!     let handles: Vec<_> = (0..13)
//!         .map(|k| {
//!             let cfg = runner.agent_config(k).unwrap();
//!             let endpoint = bus.endpoint(k, cfg.listens_to());
//!             s.spawn(move || {
//!                 let mut agent = AgentRunner::new(cfg, endpoint).unwrap();
//!                 let mut last = None;
//!                 agent.run(10, None, |r| if let Record::Sample(s) = r { last = Some(s) }).unwrap();
//!                 last.unwrap()
//!             })
//!         })
//!         .collect();
//!     handles.into_iter().map(|h| h.join().unwrap()).collect()
//! });
//! // the same bits as the sequential runner
//! let seq = runner.collect().unwrap();
//! for (k, f) in finals.iter().enumerate() {
//!     assert_eq!(seq.log.agents[k].last(), Some(f));
//! }
//! ```

use std::fmt::Debug;

use formation_wire::{StateMessage, WORDS};

use crate::error::SimError;
use crate::graph::Link;
use crate::kinds::{Envelope, MessageSchema};
use crate::sample::{AgentSample, Event};
use crate::transport::Transport;
use crate::transport::validate::Rejection;

/// One agent's dynamics as its kind built them: plant, law, state and what it heard.
///
/// The runner never looks inside: it hands the core its neighbours' message words,
/// asks it to step, and reads its message and its samples as words.
pub trait AgentCore: Send + Debug {
    /// The wire layout of its messages.
    fn schema(&self) -> MessageSchema;

    /// Writes the message of its current state at time `t` into `words` (the first
    /// [`MessageSchema::len`] words).
    fn write_message(&self, t: f64, words: &mut [f64; WORDS]);

    /// Forgets the neighbours heard for the last step.
    fn forget_neighbours(&mut self);

    /// Hears one neighbour with weight `weight` (words of the schema's length, checked).
    fn hear(&mut self, weight: f64, words: &[f64]);

    /// One step from `t0` over `h` \[s\] with the neighbours heard held; `false` if the
    /// new state is not finite.
    fn step(&mut self, t0: f64, h: f64) -> bool;

    /// Evaluates the law at the current state at time `t` with the neighbours heard
    /// (no integration): the command of the final sample.
    fn evaluate(&mut self, t: f64);

    /// Writes a sample at `time`: the state at the start of the last step with the
    /// command applied there (`previous`), or the current state with the command of the
    /// last [`AgentCore::evaluate`].
    fn sample(&self, previous: bool, time: f64, out: &mut AgentSample);

    /// Whether the kind's end condition holds at the current state, time `t`, from
    /// what the agent knows (its state and the neighbours heard for the last step):
    /// a chaser within the capture radius of the evader it hears. Asked after every
    /// step until it first holds; the run then ends shortly after (see
    /// [`crate::stop`]). Never, by default.
    fn ending(&self, t: f64) -> Option<Ending> {
        let _ = t;
        None
    }

    /// How many command words an external action gives this agent
    /// ([`AgentCore::set_action`]); `None` if its kind takes no action.
    fn action_len(&self) -> Option<usize> {
        None
    }

    /// From the next step on, applies the command `words` (of [`AgentCore::action_len`]
    /// words, in the layout's command order) instead of the law's; `None` gives the
    /// command back to the law. The law's estimates still move by its own rates.
    /// Returns `false` (and changes nothing) if the kind takes no action or the words
    /// have another length.
    fn set_action(&mut self, words: Option<&[f64]>) -> bool {
        words.is_none()
    }
}

/// An agent's end condition, met ([`AgentCore::ending`]): recorded as an event of
/// this kind and detail at the time it was met.
#[derive(Clone, Debug, PartialEq)]
pub struct Ending {
    /// The event's kind (`"captured"`), the kind's [`crate::kinds::Kind::ending`].
    pub kind: &'static str,
    /// What was seen.
    pub detail: String,
}

/// One agent's slice of a scenario: everything its step loop needs, nothing global.
#[derive(Debug)]
pub struct AgentConfig {
    /// Index of the agent.
    pub index: u32,
    /// Its dynamics.
    pub core: Box<dyn AgentCore>,
    /// The agent's neighbours and weights (from the start).
    pub neighbors: Vec<Link>,
    /// Topology switches: from the step starting at exchange `.0` on, the agent's
    /// neighbours are `.1` (ascending in `.0`; empty for a fixed graph).
    pub switches: Vec<(u64, Vec<Link>)>,
    /// Step `h` \[s\].
    pub step: f64,
    /// Number of steps of the run.
    pub steps: u64,
    /// How many steps past the one after which its end condition holds an agent
    /// proposes as the run's last ([`crate::stop::ending_margin`]).
    pub ending_margin: u64,
    /// The bounds a neighbour's message must lie in ([`crate::kinds::Kind::envelope`]):
    /// a message outside them is refused like one of another kind.
    pub envelope: Envelope,
}

impl AgentConfig {
    /// Every agent this one ever reads (the union over its topologies), ascending: the
    /// set its transport endpoint must listen to.
    pub fn listens_to(&self) -> Vec<u32> {
        let mut all: Vec<u32> = self
            .neighbors
            .iter()
            .chain(self.switches.iter().flat_map(|(_, l)| l))
            .map(|l| l.agent)
            .collect();
        all.sort_unstable();
        all.dedup();
        all
    }

    /// The neighbours of the step that starts at exchange `step`.
    pub fn neighbors_at(&self, step: u64) -> &[Link] {
        self.switches
            .iter()
            .rev()
            .find(|(s, _)| *s <= step)
            .map_or(&self.neighbors, |(_, l)| l)
    }
}

/// What an agent's loop hands its runner: samples and events as they happen, and its
/// counts when it ends.
#[derive(Clone, Debug, PartialEq)]
pub enum Record {
    /// A sample at a sampling instant.
    Sample(AgentSample),
    /// An event the agent or its endpoint saw.
    Event(Event),
    /// The agent's loop ended (normally or by its scenario kill).
    Done(Counts),
}

/// What one agent counted over its run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Neighbour messages that had not arrived when a step needed them.
    pub missed: u64,
    /// Neighbour messages refused (wrong kind, schema version or length, or outside
    /// the scenario's envelope).
    pub rejected: u64,
}

/// A sender's last accepted message, for the envelope's step-to-step bounds.
#[derive(Debug)]
struct Last {
    agent: u32,
    step: Option<u64>,
    words: [f64; WORDS],
}

/// An agent's step loop: its config, its dynamics, and its transport endpoint.
#[derive(Debug)]
pub struct AgentRunner<T: Transport> {
    config: AgentConfig,
    schema: MessageSchema,
    transport: T,
    step: u64,
    counts: Counts,
    events: Vec<Event>,
    /// The last step to carry out, as far as this agent knows ([`StateMessage::stop`]).
    stop_at: u64,
    /// Whether its end condition has held ([`AgentCore::ending`]).
    ended: bool,
    /// Per neighbour (ascending), its last accepted message, when the envelope bounds
    /// step-to-step changes (empty otherwise).
    last: Vec<Last>,
}

impl<T: Transport> AgentRunner<T> {
    /// Builds the loop of one agent.
    ///
    /// # Errors
    /// None today; kept for endpoints whose set-up can fail.
    pub fn new(config: AgentConfig, transport: T) -> Result<Self, SimError> {
        let schema = config.core.schema();
        let last = if config.envelope.bounds_jumps() {
            config
                .listens_to()
                .into_iter()
                .map(|agent| Last {
                    agent,
                    step: None,
                    words: [0.0; WORDS],
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(Self {
            config,
            schema,
            transport,
            step: 0,
            counts: Counts::default(),
            events: Vec::new(),
            stop_at: StateMessage::NO_STOP,
            ended: false,
            last,
        })
    }

    /// The agent's transport endpoint.
    pub fn transport(&self) -> &T {
        &self.transport
    }

    /// The agent's transport endpoint, mutably (to collect its events).
    pub fn transport_mut(&mut self) -> &mut T {
        &mut self.transport
    }

    /// The agent's index.
    pub fn index(&self) -> u32 {
        self.config.index
    }

    /// The agent's config (its scenario slice).
    pub fn config(&self) -> &AgentConfig {
        &self.config
    }

    /// Steps done.
    pub fn steps_done(&self) -> u64 {
        self.step
    }

    /// The last step this agent will carry out, as far as it knows: proposed by its own
    /// end condition or heard from its neighbours ([`StateMessage::NO_STOP`] while
    /// there is none).
    pub fn stop_at(&self) -> u64 {
        self.stop_at
    }

    /// Whether the agent has carried out the last step it knows of ([`Self::stop_at`]).
    pub fn stopped(&self) -> bool {
        self.step >= self.stop_at
    }

    /// What the agent counted so far.
    pub fn counts(&self) -> Counts {
        self.counts
    }

    /// `t_k = k h` (computed, never accumulated).
    #[allow(clippy::cast_precision_loss)]
    fn time_of(&self, step: u64) -> f64 {
        step as f64 * self.config.step
    }

    /// Publishes the current state as exchange `self.step`.
    fn publish(&mut self) -> Result<(), SimError> {
        let t = self.time_of(self.step);
        // Built on the stack: hot in cache, where a buffer per agent of a large network
        // is not.
        let mut message = StateMessage {
            agent: self.config.index,
            kind: self.schema.kind,
            schema: self.schema.version,
            len: self.schema.len,
            step: self.step,
            stop: self.stop_at,
            time: t,
            ..StateMessage::default()
        };
        self.config.core.write_message(t, &mut message.words);
        self.transport.publish(&message)?;
        Ok(())
    }

    /// Publishes exchange 0 (the initial state). Call once before the first [`Self::step`].
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails.
    pub fn start(&mut self) -> Result<(), SimError> {
        self.publish()
    }

    /// Waits for and reads the neighbours' messages of the exchange `self.step`; a
    /// message of another kind, schema version or length, or outside the scenario's
    /// envelope, is refused, counted and recorded.
    fn gather(&mut self) -> Result<(), SimError> {
        let k = self.step;
        self.transport.barrier(k)?;
        let Self {
            config,
            schema,
            transport,
            counts,
            events,
            stop_at,
            last,
            ..
        } = self;
        let envelope = &config.envelope;
        let core = &mut config.core;
        core.forget_neighbours();
        let links = config
            .switches
            .iter()
            .rev()
            .find(|(s, _)| *s <= k)
            .map_or(&config.neighbors, |(_, l)| l);
        let mut got = 0;
        let mut stop = *stop_at;
        for link in links {
            let mut refused = None;
            let mut slot = last
                .binary_search_by_key(&link.agent, |l| l.agent)
                .ok()
                .and_then(|i| last.get_mut(i));
            let heard = transport.receive_with(link.agent, k, &mut |m| match admits(
                schema,
                envelope,
                slot.as_deref_mut(),
                m,
            ) {
                Ok(words) => {
                    stop = stop.min(m.stop);
                    core.hear(link.weight, words);
                }
                Err(r) => refused = Some(r),
            })?;
            if let Some(r) = refused {
                counts.rejected += 1;
                #[allow(clippy::cast_precision_loss)]
                events.push(Event {
                    time: k as f64 * config.step,
                    agent: config.index,
                    kind: "message_rejected".to_owned(),
                    detail: format!("message of agent {} refused: {r}", link.agent),
                });
            } else if heard {
                got += 1;
            }
        }
        counts.missed += links.len() as u64 - got;
        *stop_at = stop;
        Ok(())
    }

    /// One step: barrier on and read exchange `k − 1`, integrate the own state over `h`
    /// (neighbours held), publish exchange `k`. When the agent's end condition first
    /// holds after step `k`, it records the event and proposes `k` plus its
    /// [`AgentConfig::ending_margin`] as the run's last step, in this very message.
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails, [`SimError::Diverged`] when
    /// the new state is not finite (a step too large for the gains, for example).
    pub fn step(&mut self) -> Result<(), SimError> {
        self.gather()?;
        let t0 = self.time_of(self.step);
        if !self.config.core.step(t0, self.config.step) {
            return Err(SimError::Diverged {
                agent: self.config.index,
                time: self.time_of(self.step + 1),
            });
        }
        self.step += 1;
        if !self.ended
            && let Some(ending) = self.config.core.ending(self.time_of(self.step))
        {
            self.ended = true;
            self.stop_at = self
                .stop_at
                .min(self.step.saturating_add(self.config.ending_margin));
            self.events.push(Event {
                time: self.time_of(self.step),
                agent: self.config.index,
                kind: ending.kind.to_owned(),
                detail: ending.detail,
            });
        }
        self.publish()
    }

    /// The agent's dynamics (to hand it an external action, [`AgentCore::set_action`]).
    pub fn core_mut(&mut self) -> &mut dyn AgentCore {
        &mut *self.config.core
    }

    /// The state now, at `t_k` after `k` steps, into `out` (its command words are those
    /// of the law's last evaluation, not the command applied: see
    /// [`Self::last_sample`] for that).
    pub fn current_sample_into(&self, out: &mut AgentSample) {
        out.agent = self.config.index;
        self.config.core.sample(false, self.time_of(self.step), out);
    }

    /// The sample at the start of the last step: state at `t_{k−1}` and the command
    /// applied there (the initial state before any step).
    pub fn last_sample(&self) -> AgentSample {
        let mut out = AgentSample {
            agent: self.config.index,
            ..AgentSample::default()
        };
        self.last_sample_into(&mut out);
        out
    }

    /// [`Self::last_sample`] into `out`, reusing its buffers.
    pub fn last_sample_into(&self, out: &mut AgentSample) {
        out.agent = self.config.index;
        let previous = self.step > 0;
        let t = self.time_of(self.step.saturating_sub(1));
        self.config.core.sample(previous, t, out);
    }

    /// Reads the final exchange and evaluates the law once more, to sample the final
    /// state with its command (no integration).
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails.
    pub fn final_sample(&mut self) -> Result<AgentSample, SimError> {
        self.gather()?;
        let t = self.time_of(self.step);
        self.config.core.evaluate(t);
        let mut out = AgentSample {
            agent: self.config.index,
            ..AgentSample::default()
        };
        self.config.core.sample(false, t, &mut out);
        Ok(out)
    }

    /// The events seen since the last call: the agent's own (refused messages) and its
    /// endpoint's, oldest first.
    pub fn take_events(&mut self) -> Vec<Event> {
        let mut events = std::mem::take(&mut self.events);
        events.append(&mut self.transport.take_events());
        events
    }

    /// Stops the agent for good now (its scenario kill): it publishes nothing more.
    /// Returns the `agent_killed` event.
    pub fn kill(&mut self) -> Event {
        self.transport.die();
        Event {
            time: self.time_of(self.step.saturating_sub(1)),
            agent: self.config.index,
            kind: "agent_killed".to_owned(),
            detail: format!(
                "agent {} killed by the scenario after {} steps",
                self.config.index, self.step
            ),
        }
    }

    /// The `message_dropped` event of an agent whose incoming links lost messages to the
    /// scenario's drop faults, `None` if none were lost.
    pub fn dropped_event(&self) -> Option<Event> {
        let lost = self.transport.dropped_total();
        (lost > 0).then(|| Event {
            time: self.time_of(self.step.saturating_sub(1)),
            agent: self.config.index,
            kind: "message_dropped".to_owned(),
            detail: format!(
                "{lost} incoming messages lost on the links of agent {}",
                self.config.index
            ),
        })
    }

    /// Runs the whole loop of this agent alone (one thread or one process per agent):
    /// start, the scenario's steps, then the final sample; `record` receives the samples
    /// every `every` steps and the final one, the events as they happen, and
    /// [`Record::Done`] at the end. With `kill_after`, stops for good (no final sample)
    /// once that many steps are done — the scenario's killed agent. Returns whether it
    /// stopped so.
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails, [`SimError::Diverged`].
    pub fn run(
        &mut self,
        every: u64,
        kill_after: Option<u64>,
        record: impl FnMut(Record),
    ) -> Result<bool, SimError> {
        self.run_until(every, kill_after, |_, _| true, record)
    }

    /// [`AgentRunner::run`], asking `allows(k, stop)` before step `k` (the first is
    /// step 1) and ending the loop as a finished run ends (final sample, counts) at
    /// the first step it refuses: a cancelled run whose agents agreed on its last step.
    /// `stop` is the last step this agent will carry out as far as it knows (the
    /// smallest it has heard from its neighbours, [`StateMessage::NO_STOP`] while it
    /// has heard none); `allows` may lower it (propose a stop), and it goes out with
    /// every message ([`crate::stop`] explains both agreements).
    ///
    /// # Errors
    /// As [`AgentRunner::run`].
    pub fn run_until(
        &mut self,
        every: u64,
        kill_after: Option<u64>,
        mut allows: impl FnMut(u64, &mut u64) -> bool,
        mut record: impl FnMut(Record),
    ) -> Result<bool, SimError> {
        self.start()?;
        let every = every.max(1);
        for _ in 0..self.config.steps {
            if !allows(self.step + 1, &mut self.stop_at) || self.step >= self.stop_at {
                break;
            }
            if kill_after == Some(self.step) {
                let killed = self.kill();
                self.finish(Some(killed), &mut record);
                return Ok(true);
            }
            self.step()?;
            for e in self.take_events() {
                record(Record::Event(e));
            }
            if (self.step - 1).is_multiple_of(every) {
                record(Record::Sample(self.last_sample()));
            }
        }
        let last = self.final_sample()?;
        for e in self.take_events() {
            record(Record::Event(e));
        }
        record(Record::Sample(last));
        self.finish(None, &mut record);
        Ok(false)
    }

    /// The end of a loop: the kill event if any, the drop event, the counts.
    pub fn finish(&mut self, killed: Option<Event>, record: &mut impl FnMut(Record)) {
        for e in killed.into_iter().chain(self.dropped_event()) {
            record(Record::Event(e));
        }
        record(Record::Done(self.counts));
    }
}

/// The words of `m` if it is a message of `schema`'s kind, version and length inside
/// `envelope` (its jumps measured from `last`, the sender's last accepted message,
/// which an accepted message replaces).
#[inline]
fn admits<'m>(
    schema: &MessageSchema,
    envelope: &Envelope,
    last: Option<&mut Last>,
    m: &'m StateMessage,
) -> Result<&'m [f64], Rejection> {
    let words = accepts(schema, m)?;
    if envelope.words.is_empty() {
        return Ok(words);
    }
    let checked = match last {
        None => envelope.check(words, None, 1),
        Some(l) => {
            let steps = l.step.map_or(1, |s| m.step.abs_diff(s));
            let checked = envelope.check(words, l.step.map(|_| &l.words[..]), steps);
            if checked.is_ok() {
                l.step = Some(m.step);
                for (d, w) in l.words.iter_mut().zip(words) {
                    *d = *w;
                }
            }
            checked
        }
    };
    checked.map_err(Rejection::Envelope)?;
    Ok(words)
}

/// The words of `m` if it is a message of `schema`'s kind, version and length.
#[inline]
fn accepts<'m>(schema: &MessageSchema, m: &'m StateMessage) -> Result<&'m [f64], Rejection> {
    if m.kind != schema.kind {
        return Err(Rejection::WrongKind {
            expected: schema.kind,
            got: m.kind,
        });
    }
    if m.schema != schema.version {
        return Err(Rejection::WrongSchema {
            expected: schema.version,
            got: m.schema,
        });
    }
    match m.payload() {
        Some(words) if m.len == schema.len => Ok(words),
        _ => Err(Rejection::Length {
            expected: schema.len,
            got: m.len,
        }),
    }
}
