//! The iceoryx2 shared-memory [`Transport`]: every agent is an iceoryx2 node.
//!
//! # Services of one run
//! For a run `R` in a domain (an iceoryx2 file prefix, see [`Domain`]):
//! - `formation/R/agent/k/state` — publish-subscribe of [`StateMessage`]: agent `k` is
//!   the only publisher, each agent reading `k` (and an optional observer) subscribes.
//! - `formation/R/agent/k/wake` — event: every agent that `k` reads notifies it after
//!   publishing, so that `k`, waiting in [`Transport::barrier`], wakes. A barrier first
//!   polls while yielding the processor ([`IpcOptions::yield_for`]) and blocks on the
//!   event only after that; iceoryx2 sends a notification through the kernel only to a
//!   listener that has consumed the previous one, so a neighbour that is never blocked
//!   costs its notifiers no system call.
//!
//! Service limits are computed from the graph ([`Links`]), never the small defaults:
//! subscribers per state service = the largest out-degree + observers, notifiers per wake
//! service = the largest in-degree, history and subscriber buffer = the largest link
//! delay + 2, nodes = subscribers + publishers.
//!
//! # Exchange timing
//! In lockstep ([`SyncMode::Lockstep`]) [`Transport::latest`] returns the newest message
//! of a step no later than the last completed barrier, even when a fast neighbour has
//! already published the next exchange. That is what the in-process transport returns,
//! so lockstep runs are bit-identical. In free-running mode ([`SyncMode::FreeRunning`])
//! the barrier paces the agent on its own clock and `latest` returns the newest sample.
//!
//! # Faults
//! Every received message passes [`validate::validate`] with the agent kind's schema
//! ([`IpcOptions::schema`]); a rejection is counted and
//! reported as an event ([`Transport::take_events`]), the message never stored. A
//! neighbour is declared dead when its iceoryx2 node is dead or gone (checked while a
//! barrier waits, every [`IpcOptions::liveness_poll`]) or when it stays silent past
//! [`IpcOptions::deadline`]; the dead node's stale resources are removed at once.
//! Per-link drop and delay live in [`faults::LinkFaults`], a wrapper for any transport.

pub use crate::transport::faults;
mod domain;
pub mod run;
mod stats;

pub use crate::transport::validate;
pub use domain::{Domain, Links, unique_token};
pub use stats::{LinkStats, WaitStats};

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use formation_wire::StateMessage;
use iceoryx2::node::NodeView;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;

use super::{Transport, TransportError};
use crate::kinds::MessageSchema;
use crate::sample::Event;
use crate::transport::validate::{Expectation, validate};

/// The iceoryx2 service flavour used: ports are `Send`, so an endpoint can move to the
/// thread that runs its agent.
pub type Ipc = ipc_threadsafe::Service;

/// How agents keep time with each other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SyncMode {
    /// Every agent waits for its live neighbours' message of each exchange; trajectories
    /// equal the in-process transport's bit for bit.
    Lockstep,
    /// Every agent runs on its own clock, one step per `period`, using the newest
    /// sample it has; neighbours are never waited for.
    FreeRunning {
        /// Wall-clock duration of one step.
        period: Duration,
    },
}

/// Options of an iceoryx2 endpoint. All agents of a run must use equal values.
#[derive(Clone, Debug, PartialEq)]
pub struct IpcOptions {
    /// The iceoryx2 domain (file prefix).
    pub domain: Domain,
    /// The run's name inside the domain (part of every service name).
    pub run: String,
    /// Lockstep or free-running.
    pub mode: SyncMode,
    /// A live neighbour silent for this long while a barrier waits is declared dead.
    pub deadline: Duration,
    /// While a barrier waits, node liveness is checked this often.
    pub liveness_poll: Duration,
    /// Busy-poll this long before the yield phase (0: no spinning; only worth it when
    /// every agent has a core of its own).
    pub spin: Duration,
    /// After the spin, yield the processor (poll, `sched_yield`, poll, …) this long
    /// before blocking on the wake event (0: block right after the spin).
    pub yield_for: Duration,
    /// How long [`IceoryxTransport::connect`] waits for the neighbours to appear.
    pub connect_timeout: Duration,
    /// Observers (recorders) that subscribe to every state service besides the agents.
    pub observers: usize,
    /// Largest link delay in steps the run uses (sizes history and buffers).
    pub max_delay: usize,
    /// In free-running mode: how many steps ahead of this agent a neighbour may be
    /// before its messages are rejected as from the future.
    pub max_lead: u64,
    /// The agent kind's messages: tag, layout version, length and content check.
    pub schema: MessageSchema,
}

impl IpcOptions {
    /// Lockstep options with a 500 ms deadline, 50 ms liveness poll, no spin, 1 ms of
    /// yielding before blocking, and a 10 s connect timeout.
    ///
    /// Why yield and not spin or block at once: with fewer cores than agents, a
    /// spinning agent holds the core the neighbour it waits for needs, and an agent
    /// that blocks at once pays a wake-up through the kernel (a datagram, a context
    /// switch, on a virtual machine an inter-processor interrupt) for every exchange.
    /// Yielding lets the neighbours run, and the waiter sees their message on its next
    /// turn without being woken; only a wait longer than [`IpcOptions::yield_for`]
    /// blocks. Raise [`IpcOptions::spin`] only when every agent has a core of its own.
    pub fn lockstep(domain: Domain, run: &str, schema: MessageSchema) -> Self {
        Self {
            schema,
            domain,
            run: run.to_owned(),
            mode: SyncMode::Lockstep,
            deadline: Duration::from_millis(500),
            liveness_poll: Duration::from_millis(50),
            spin: Duration::ZERO,
            yield_for: Duration::from_millis(1),
            connect_timeout: Duration::from_secs(10),
            observers: 0,
            max_delay: 0,
            max_lead: 1_000_000,
        }
    }

    fn state_service(&self, agent: u32) -> String {
        format!("formation/{}/agent/{agent}/state", self.run)
    }

    fn wake_service(&self, agent: u32) -> String {
        format!("formation/{}/agent/{agent}/wake", self.run)
    }

    /// The iceoryx2 node name of `agent` in this run.
    pub fn node_name(&self, agent: u32) -> String {
        format!("formation/{}/agent/{agent}", self.run)
    }
}

struct Inbound {
    agent: u32,
    subscriber: Subscriber<Ipc, StateMessage, ()>,
    history: VecDeque<StateMessage>,
    last_sequence: Option<u64>,
    /// Rejected messages not yet matched to a barrier (each stands in for one
    /// exchange of a misbehaving neighbour); reset by every accepted message.
    pending_rejected: u32,
    /// When the last message arrived; `None` before the first (the deadline
    /// watchdog arms only then, so a slow start is no death).
    last_heard: Option<Instant>,
    alive: bool,
    seen_node: bool,
    stats: LinkStats,
}

impl Inbound {
    fn newest_step(&self) -> Option<u64> {
        self.history.back().map(|m| m.step)
    }
}

/// One agent's iceoryx2 endpoint. See the [module docs](self).
pub struct IceoryxTransport {
    agent: u32,
    options: IpcOptions,
    config: Config,
    inbound: Vec<Inbound>,
    publisher: Publisher<Ipc, StateMessage, ()>,
    notifiers: Vec<Notifier<Ipc>>,
    listener: Listener<Ipc>,
    history_len: usize,
    /// The step of the last own publication.
    own_step: Option<u64>,
    own_time: f64,
    /// The step of the last completed barrier.
    done_step: Option<u64>,
    clock_start: Option<Instant>,
    events: Vec<Event>,
    waits: WaitStats,
    last_heartbeat: Instant,
    woken_by: Vec<usize>,
    missing: Vec<usize>,
    sequence: u64,
    // The node owns every port's resources; it is dropped last.
    node: Node<Ipc>,
}

pub(crate) fn backend<E: core::fmt::Debug>(e: E) -> TransportError {
    TransportError::Backend(format!("{e:?}"))
}

fn service_name(name: &str) -> Result<ServiceName, TransportError> {
    ServiceName::new(name).map_err(backend)
}

type StateFactory =
    iceoryx2::service::port_factory::publish_subscribe::PortFactory<Ipc, StateMessage, ()>;

/// Waits until `readers` agents subscribed to `own` and every neighbour publishes.
fn rendezvous(
    own: &StateFactory,
    neighbours: &[StateFactory],
    readers: usize,
    options: &IpcOptions,
    agent: u32,
) -> Result<(), TransportError> {
    let deadline = Instant::now() + options.connect_timeout;
    loop {
        let subscribed = own.dynamic_config().number_of_subscribers() >= readers;
        let published = neighbours
            .iter()
            .all(|s| s.dynamic_config().number_of_publishers() >= 1);
        if subscribed && published {
            return Ok(());
        }
        if Instant::now() > deadline {
            return Err(TransportError::Backend(format!(
                "agent {agent}: neighbours of run {:?} did not appear within {:?}",
                options.run, options.connect_timeout
            )));
        }
        std::thread::sleep(Duration::from_micros(500));
    }
}

/// What a drain of the subscribers checks the messages against, and when.
#[derive(Clone, Copy)]
struct Drain {
    /// Messages kept per link.
    history_len: usize,
    /// The latest step a message may carry.
    max_step: u64,
    /// The kind's layout.
    schema: MessageSchema,
    /// The instant of the drain (a message's arrival).
    now: Instant,
    /// The receiving agent.
    agent: u32,
    /// Its simulation time (the time of a rejection event).
    own_time: f64,
}

/// Drains one subscriber, validating each message: accepted ones go to the link's
/// history, rejected ones are counted and reported in `events`.
fn drain(link: &mut Inbound, d: Drain, events: &mut Vec<Event>) -> Result<(), TransportError> {
    let Drain {
        history_len,
        max_step,
        schema,
        now,
        agent,
        own_time,
    } = d;
    while let Some(sample) = link.subscriber.receive().map_err(backend)? {
        let msg = *sample.payload();
        drop(sample);
        if !link.alive {
            continue;
        }
        let expect = Expectation {
            sender: link.agent,
            last_sequence: link.last_sequence,
            max_step,
            schema,
        };
        link.last_heard = Some(now);
        match validate(&msg, &expect) {
            Ok(()) => {
                link.last_sequence = Some(msg.sequence);
                link.pending_rejected = 0;
                link.stats.accepted += 1;
                if link.history.len() >= history_len {
                    link.history.pop_front();
                }
                link.history.push_back(msg);
            }
            Err(rejection) => {
                link.stats.rejected += 1;
                link.pending_rejected = link.pending_rejected.saturating_add(1);
                events.push(Event {
                    time: own_time,
                    agent: link.agent,
                    kind: "message_rejected".to_owned(),
                    detail: format!(
                        "agent {agent} rejected a message of agent {} ({}): {rejection}; {} rejected so far",
                        link.agent,
                        rejection.kind(),
                        link.stats.rejected
                    ),
                });
            }
        }
    }
    Ok(())
}

impl IceoryxTransport {
    /// Creates agent `agent`'s node, its publisher, its subscribers to every neighbour
    /// in `links` and its wake event, then waits (up to
    /// [`IpcOptions::connect_timeout`]) until every reader has subscribed and every
    /// neighbour publishes, so that no message of the first exchange is lost.
    ///
    /// # Errors
    /// [`TransportError::Backend`] if iceoryx2 fails or the neighbours do not appear
    /// in time.
    pub fn connect(options: IpcOptions, links: &Links, agent: u32) -> Result<Self, TransportError> {
        let config = options.domain.config()?;
        let node = NodeBuilder::new()
            .name(&NodeName::new(&options.node_name(agent)).map_err(backend)?)
            .config(&config)
            .signal_handling_mode(SignalHandlingMode::Disabled)
            .create::<Ipc>()
            .map_err(backend)?;

        let history_len = options.max_delay + 2;
        let subscribers = links.max_out_degree() + options.observers + 1;
        let open_state = |owner: u32| {
            node.service_builder(&service_name(&options.state_service(owner))?)
                .publish_subscribe::<StateMessage>()
                .max_publishers(1)
                .max_subscribers(subscribers)
                .max_nodes(subscribers + 1)
                .history_size(history_len)
                .subscriber_max_buffer_size(history_len + 2)
                .enable_safe_overflow(true)
                .open_or_create()
                .map_err(backend)
        };
        let notifiers_max = links.max_in_degree().max(1);
        let open_wake = |owner: u32| {
            node.service_builder(&service_name(&options.wake_service(owner))?)
                .event()
                .event_id_max_value(links.agents() + 1)
                .max_listeners(1)
                .max_notifiers(notifiers_max)
                .max_nodes(notifiers_max + 1)
                .open_or_create()
                .map_err(backend)
        };

        let own_state = open_state(agent)?;
        let publisher = own_state.publisher_builder().create().map_err(backend)?;
        let own_wake = open_wake(agent)?;
        let listener = own_wake.listener_builder().create().map_err(backend)?;

        let mut inbound = Vec::new();
        let mut neighbour_services = Vec::new();
        for &j in links.neighbors(agent) {
            let service = open_state(j)?;
            let subscriber = service
                .subscriber_builder()
                .buffer_size(history_len + 2)
                .create()
                .map_err(backend)?;
            neighbour_services.push(service);
            inbound.push(Inbound {
                agent: j,
                subscriber,
                history: VecDeque::with_capacity(history_len + 1),
                last_sequence: None,
                pending_rejected: 0,
                last_heard: None,
                alive: true,
                seen_node: false,
                stats: LinkStats::default(),
            });
        }
        let mut notifiers = Vec::new();
        let mut reader_wakes = Vec::new();
        for &i in links.readers(agent) {
            let wake = open_wake(i)?;
            notifiers.push(wake.notifier_builder().create().map_err(backend)?);
            reader_wakes.push(wake);
        }

        rendezvous(
            &own_state,
            &neighbour_services,
            links.readers(agent).len(),
            &options,
            agent,
        )?;

        Ok(Self {
            agent,
            options,
            config,
            inbound,
            publisher,
            notifiers,
            listener,
            history_len,
            own_step: None,
            own_time: 0.0,
            done_step: None,
            clock_start: None,
            events: Vec::new(),
            waits: WaitStats::default(),
            last_heartbeat: Instant::now(),
            woken_by: Vec::new(),
            missing: Vec::new(),
            sequence: 0,
            node,
        })
    }

    /// The counters of the link from `neighbor`, `None` if it is not a neighbour.
    pub fn link_stats(&self, neighbor: u32) -> Option<LinkStats> {
        self.inbound
            .iter()
            .find(|l| l.agent == neighbor)
            .map(|l| l.stats)
    }

    /// Total messages rejected by validation over all links.
    pub fn rejected_total(&self) -> u64 {
        self.inbound.iter().map(|l| l.stats.rejected).sum()
    }

    /// How often this endpoint blocked in barriers.
    pub fn wait_stats(&self) -> WaitStats {
        self.waits
    }

    /// The iceoryx2 node of this endpoint.
    pub fn node(&self) -> &Node<Ipc> {
        &self.node
    }

    fn max_step(&self) -> u64 {
        let own = self.own_step.unwrap_or(0);
        match self.options.mode {
            SyncMode::Lockstep => own.saturating_add(1),
            SyncMode::FreeRunning { .. } => own.saturating_add(self.options.max_lead),
        }
    }

    /// What a drain starting now checks against.
    fn drain_now(&self) -> Drain {
        Drain {
            history_len: self.history_len,
            max_step: self.max_step(),
            schema: self.options.schema,
            now: Instant::now(),
            agent: self.agent,
            own_time: self.own_time,
        }
    }

    /// Drains every subscriber, validating each message.
    fn pump(&mut self) -> Result<(), TransportError> {
        let d = self.drain_now();
        for link in &mut self.inbound {
            drain(link, d, &mut self.events)?;
        }
        Ok(())
    }

    /// Drains the subscribers of the links `indices` only (a barrier polling the
    /// neighbours it still waits for).
    fn pump_some(&mut self, indices: &[usize]) -> Result<(), TransportError> {
        let d = self.drain_now();
        for &i in indices {
            if let Some(link) = self.inbound.get_mut(i) {
                drain(link, d, &mut self.events)?;
            }
        }
        Ok(())
    }

    fn declare_dead(&mut self, index: usize, why: &str) {
        let Some(link) = self.inbound.get_mut(index) else {
            return;
        };
        if !link.alive {
            return;
        }
        link.alive = false;
        link.history.clear();
        self.events.push(Event {
            time: self.own_time,
            agent: link.agent,
            kind: "agent_dead".to_owned(),
            detail: format!(
                "agent {} declared agent {} dead: {why}",
                self.agent, link.agent
            ),
        });
    }

    /// Checks the nodes of the missing neighbours; removes dead nodes' resources.
    fn check_liveness(&mut self, missing: &[usize]) -> Result<(), TransportError> {
        self.waits.liveness_checks += 1;
        let mut alive_names = Vec::new();
        let mut dead = Vec::new();
        Node::<Ipc>::list(&self.config, |state| {
            match state {
                NodeState::Alive(view) => {
                    if let Some(d) = view.details() {
                        alive_names.push(d.name().as_str().to_owned());
                    }
                }
                NodeState::Dead(view) => {
                    if let Some(d) = view.details() {
                        dead.push((d.name().as_str().to_owned(), view));
                    } else {
                        dead.push((String::new(), view));
                    }
                }
                _ => {}
            }
            CallbackProgression::Continue
        })
        .map_err(backend)?;
        for &index in missing {
            let Some(link) = self.inbound.get_mut(index) else {
                continue;
            };
            let name = self.options.node_name(link.agent);
            if alive_names.contains(&name) {
                link.seen_node = true;
            } else if dead.iter().any(|(n, _)| *n == name) {
                self.declare_dead(index, "its iceoryx2 node is dead");
            } else {
                self.declare_dead(index, "its iceoryx2 node is gone");
            }
        }
        for (_, view) in dead {
            // Another survivor may be cleaning up concurrently; either way is fine.
            let _ = view.try_remove_stale_resources();
        }
        Ok(())
    }

    /// While waiting, tells the readers "alive, waiting" (event id `1 + agent`), so the
    /// deadline watchdog of a reader blames only an agent that is really stuck, not
    /// one that waits for a stuck neighbour of its own.
    fn heartbeat(&mut self, now: Instant) -> Result<(), TransportError> {
        if now.duration_since(self.last_heartbeat) < self.options.deadline / 4 {
            return Ok(());
        }
        self.last_heartbeat = now;
        let id = EventId::new(self.agent as usize + 1);
        for notifier in &self.notifiers {
            notifier.notify_with_custom_event_id(id).map_err(backend)?;
        }
        Ok(())
    }

    /// Blocks on the wake event for at most `timeout`; heartbeats refresh their
    /// sender's link.
    fn wait_wake(&mut self, timeout: Duration) -> Result<(), TransportError> {
        self.woken_by.clear();
        let ids = &mut self.woken_by;
        let woken = self
            .listener
            .timed_wait(|a| ids.push(a.id.as_value()), timeout)
            .map_err(backend)?;
        self.waits.waits += 1;
        if woken == 0 {
            self.waits.timeouts += 1;
        }
        let now = Instant::now();
        for &id in &self.woken_by {
            if let Some(sender) = id.checked_sub(1)
                && let Some(link) = self.inbound.iter_mut().find(|l| l.agent as usize == sender)
            {
                link.last_heard = Some(now);
            }
        }
        Ok(())
    }

    fn lockstep_barrier(&mut self, step: u64) -> Result<(), TransportError> {
        let start = Instant::now();
        let mut last_check = start;
        // Reused across barriers: a waiting barrier allocates nothing.
        let mut missing = std::mem::take(&mut self.missing);
        missing.clear();
        self.pump()?;
        loop {
            missing.clear();
            for (index, link) in self.inbound.iter().enumerate() {
                let arrived =
                    link.pending_rejected > 0 || link.newest_step().is_some_and(|s| s >= step);
                if link.alive && !arrived {
                    missing.push(index);
                }
            }
            if missing.is_empty() {
                for link in &mut self.inbound {
                    if link.newest_step().is_none_or(|s| s < step) {
                        link.pending_rejected = link.pending_rejected.saturating_sub(1);
                    }
                }
                self.done_step = Some(step);
                self.missing = missing;
                return Ok(());
            }
            let now = Instant::now();
            self.heartbeat(now)?;
            // Deadline watchdog.
            let deadline = self.options.deadline;
            let silent: Vec<usize> = missing
                .iter()
                .copied()
                .filter(|&i| {
                    self.inbound
                        .get(i)
                        .and_then(|l| l.last_heard)
                        .is_some_and(|t| now.duration_since(t) > deadline)
                })
                .collect();
            for index in silent {
                self.declare_dead(index, "silent past the deadline");
            }
            let poll = self.options.liveness_poll;
            if now.duration_since(last_check) >= poll {
                last_check = now;
                // Only neighbours quiet for a whole poll interval are looked up: listing
                // the nodes costs file operations, a healthy fast run never pays them.
                let quiet: Vec<usize> = missing
                    .iter()
                    .copied()
                    .filter(|&i| {
                        self.inbound.get(i).is_some_and(|l| {
                            now.duration_since(l.last_heard.unwrap_or(start)) >= poll
                        })
                    })
                    .collect();
                if !quiet.is_empty() {
                    self.check_liveness(&quiet)?;
                    self.pump_some(&missing)?;
                    continue;
                }
            }
            let waited = now.duration_since(start);
            if waited < self.options.spin {
                core::hint::spin_loop();
            } else if waited < self.options.spin + self.options.yield_for {
                std::thread::yield_now();
            } else {
                let wait = self
                    .options
                    .liveness_poll
                    .saturating_sub(now.duration_since(last_check))
                    .max(Duration::from_micros(100));
                self.wait_wake(wait)?;
            }
            // Only the links still awaited: the others' news can wait for the
            // next drain.
            self.pump_some(&missing)?;
        }
    }

    fn free_running_barrier(&mut self, step: u64, period: Duration) -> Result<(), TransportError> {
        let start = *self.clock_start.get_or_insert_with(Instant::now);
        let factor = u32::try_from(step.saturating_add(1)).unwrap_or(u32::MAX);
        let due = start + period.saturating_mul(factor);
        let mut last_check = Instant::now();
        loop {
            self.pump()?;
            let now = Instant::now();
            self.heartbeat(now)?;
            let deadline = self.options.deadline;
            let silent: Vec<usize> = (0..self.inbound.len())
                .filter(|&i| {
                    self.inbound
                        .get(i)
                        .filter(|l| l.alive)
                        .and_then(|l| l.last_heard)
                        .is_some_and(|t| now.duration_since(t) > deadline)
                })
                .collect();
            for index in silent {
                self.declare_dead(index, "silent past the deadline");
            }
            let poll = self.options.liveness_poll;
            if now.duration_since(last_check) >= poll {
                last_check = now;
                // Only links quiet for a poll interval (a neighbour that just finished
                // its run is not suspected).
                let quiet: Vec<usize> = (0..self.inbound.len())
                    .filter(|&i| {
                        self.inbound.get(i).is_some_and(|l| {
                            l.alive && l.last_heard.is_none_or(|t| now.duration_since(t) >= poll)
                        })
                    })
                    .collect();
                if !quiet.is_empty() {
                    self.check_liveness(&quiet)?;
                }
            }
            if now >= due {
                self.done_step = Some(step);
                return Ok(());
            }
            let wait = (due - now).min(self.options.liveness_poll);
            self.wait_wake(wait)?;
        }
    }
}

impl Transport for IceoryxTransport {
    fn agent(&self) -> u32 {
        self.agent
    }

    /// Sends `msg` stamped with this endpoint's next sequence number (the transport,
    /// like a link layer, owns the numbering; the caller's value is ignored).
    fn publish(&mut self, msg: &StateMessage) -> Result<(), TransportError> {
        self.sequence += 1;
        let stamped = StateMessage {
            sequence: self.sequence,
            ..*msg
        };
        self.publisher.send_copy(stamped).map_err(backend)?;
        for notifier in &self.notifiers {
            notifier.notify().map_err(backend)?;
        }
        self.own_step = Some(msg.step);
        self.own_time = msg.time;
        Ok(())
    }

    fn latest(&mut self, neighbor: u32) -> Result<Option<StateMessage>, TransportError> {
        self.pump()?;
        let lockstep = self.options.mode == SyncMode::Lockstep;
        let done = self.done_step;
        let Some(link) = self.inbound.iter().find(|l| l.agent == neighbor) else {
            return Ok(None);
        };
        if !link.alive {
            return Ok(None);
        }
        if lockstep {
            let Some(done) = done else { return Ok(None) };
            Ok(link.history.iter().rev().find(|m| m.step <= done).copied())
        } else {
            Ok(link.history.back().copied())
        }
    }

    fn receive(
        &mut self,
        neighbor: u32,
        step: u64,
    ) -> Result<Option<StateMessage>, TransportError> {
        // In lockstep, a completed barrier for `step` has drained every message up to
        // `step` (nothing later is read); only otherwise is there news to drain.
        let drained = self.options.mode == SyncMode::Lockstep
            && self.done_step.is_some_and(|done| done >= step);
        if !drained {
            self.pump()?;
        }
        let Some(link) = self.inbound.iter().find(|l| l.agent == neighbor) else {
            return Ok(None);
        };
        if !link.alive {
            return Ok(None);
        }
        Ok(link.history.iter().rev().find(|m| m.step == step).copied())
    }

    fn barrier(&mut self, step: u64) -> Result<(), TransportError> {
        match self.options.mode {
            SyncMode::Lockstep => self.lockstep_barrier(step),
            SyncMode::FreeRunning { period } => self.free_running_barrier(step, period),
        }
    }

    fn is_alive(&self, neighbor: u32) -> bool {
        self.inbound
            .iter()
            .find(|l| l.agent == neighbor)
            .is_some_and(|l| l.alive)
    }

    fn take_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }
}
