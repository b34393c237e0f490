//! The in-process transport: every agent's last two exchanges in shared memory of the
//! process, one lock per sender.
//!
//! Endpoints from one [`InprocBus`] may be driven from one thread in turn (the
//! sequential runner) or from one thread each (the threaded runner); a waiting barrier
//! yields the processor for up to 1 ms, then blocks on a condition variable, so
//! waiting agents never spin on a core another agent needs.

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::{Duration, Instant};

use formation_wire::StateMessage;

use super::{Transport, TransportError};
use crate::sample::Event;

/// One sender's mailbox: its messages of the last two exchanges, by step parity.
#[derive(Debug, Default)]
struct Mailbox {
    slots: Mutex<[Option<StateMessage>; 2]>,
    /// `1 + ` the last exchange published, `0` before the first.
    published: AtomicU64,
    /// Set (after its last publish) when the agent is killed.
    dead: AtomicBool,
}

/// The shared state behind every endpoint of one in-process network.
///
/// # Examples
/// ```
/// use formation_sim::transport::{Transport, inproc::InprocBus};
/// use formation_wire::StateMessage;
/// let bus = InprocBus::new(2);
/// let mut a = bus.endpoint(0, vec![1]);
/// let mut b = bus.endpoint(1, vec![0]);
/// b.publish(&StateMessage { agent: 1, step: 0, ..StateMessage::default() }).unwrap();
/// a.barrier(0).unwrap();
/// assert_eq!(a.receive(1, 0).unwrap().map(|m| m.agent), Some(1));
/// ```
#[derive(Debug)]
pub struct InprocBus {
    boxes: Vec<Mailbox>,
    wake: Mutex<u64>,
    cond: Condvar,
    waiters: AtomicUsize,
    /// Deaths announced so far (at least the number of dead agents): a barrier looks
    /// for dead neighbours only once there is one.
    deaths: AtomicUsize,
    timeout: Duration,
}

impl InprocBus {
    /// A bus for `agents` agents, with a barrier deadline of 60 s.
    pub fn new(agents: usize) -> Arc<Self> {
        Self::with_timeout(agents, Duration::from_secs(60))
    }

    /// A bus whose barrier gives up after `timeout` with [`TransportError::BarrierTimeout`].
    pub fn with_timeout(agents: usize, timeout: Duration) -> Arc<Self> {
        Arc::new(Self {
            boxes: (0..agents).map(|_| Mailbox::default()).collect(),
            wake: Mutex::new(0),
            cond: Condvar::new(),
            waiters: AtomicUsize::new(0),
            deaths: AtomicUsize::new(0),
            timeout,
        })
    }

    /// The endpoint of `agent`, which listens to `neighbors`.
    pub fn endpoint(self: &Arc<Self>, agent: u32, neighbors: Vec<u32>) -> InprocEndpoint {
        InprocEndpoint {
            bus: Arc::clone(self),
            agent,
            neighbors,
            sequence: 0,
            reported: Vec::new(),
            events: Vec::new(),
        }
    }

    fn mailbox(&self, agent: u32) -> Result<&Mailbox, TransportError> {
        self.boxes.get(agent as usize).ok_or_else(|| {
            TransportError::Backend(format!(
                "no agent {agent} on this bus of {}",
                self.boxes.len()
            ))
        })
    }
}

/// One agent's endpoint on an [`InprocBus`].
#[derive(Debug)]
pub struct InprocEndpoint {
    bus: Arc<InprocBus>,
    agent: u32,
    neighbors: Vec<u32>,
    sequence: u64,
    /// Dead neighbours already reported.
    reported: Vec<u32>,
    events: Vec<Event>,
}

impl InprocEndpoint {
    /// Kills this endpoint's agent: it publishes nothing more, and the barriers of its
    /// neighbours stop waiting for it (they see it dead, as after a crash). Its
    /// messages already published stay readable, so when a neighbour learns of the
    /// death does not depend on thread timing.
    pub fn die(&self) {
        if let Ok(mailbox) = self.bus.mailbox(self.agent) {
            // Counted before the flag is raised, so whoever sees the flag sees a count.
            self.bus.deaths.fetch_add(1, Ordering::SeqCst);
            mailbox.dead.store(true, Ordering::SeqCst);
        }
        if self.bus.waiters.load(Ordering::SeqCst) > 0 {
            let mut generation = self.bus.wake.lock().unwrap_or_else(PoisonError::into_inner);
            *generation = generation.wrapping_add(1);
            self.bus.cond.notify_all();
        }
    }

    fn note_deaths(&mut self) {
        if self.bus.deaths.load(Ordering::SeqCst) == 0 {
            return;
        }
        for &n in &self.neighbors {
            let Some(mailbox) = self.bus.boxes.get(n as usize) else {
                continue;
            };
            if mailbox.dead.load(Ordering::SeqCst) && !self.reported.contains(&n) {
                self.reported.push(n);
                let last = mailbox.published.load(Ordering::SeqCst);
                let time = mailbox
                    .slots
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .iter()
                    .flatten()
                    .filter(|m| m.step + 1 == last)
                    .map(|m| m.time)
                    .next()
                    .unwrap_or(0.0);
                self.events.push(Event {
                    time,
                    agent: n,
                    kind: "agent_dead".to_owned(),
                    detail: format!(
                        "agent {} declared agent {n} dead: no exchange after {}",
                        self.agent,
                        last.saturating_sub(1)
                    ),
                });
            }
        }
    }
}

/// Decrements the waiter count when a barrier returns, whichever way.
struct Leave<'a>(&'a AtomicUsize);

impl Drop for Leave<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// How long a barrier yields the processor before it blocks on the condition variable.
const YIELD_FOR: Duration = Duration::from_millis(1);

fn parity(step: u64) -> usize {
    usize::from(step % 2 == 1)
}

impl Transport for InprocEndpoint {
    fn agent(&self) -> u32 {
        self.agent
    }

    fn publish(&mut self, msg: &StateMessage) -> Result<(), TransportError> {
        let mailbox = self.bus.mailbox(self.agent)?;
        self.sequence += 1;
        {
            let mut slots = mailbox.slots.lock().unwrap_or_else(PoisonError::into_inner);
            if let Some(slot) = slots.get_mut(parity(msg.step)) {
                let stamped = slot.insert(*msg);
                stamped.agent = self.agent;
                stamped.sequence = self.sequence;
            }
        }
        mailbox.published.store(msg.step + 1, Ordering::SeqCst);
        // Wake barrier waiters only if there are any (SeqCst on both sides: either the
        // waiter sees this store, or this load sees the waiter).
        if self.bus.waiters.load(Ordering::SeqCst) > 0 {
            let mut generation = self.bus.wake.lock().unwrap_or_else(PoisonError::into_inner);
            *generation = generation.wrapping_add(1);
            self.bus.cond.notify_all();
        }
        Ok(())
    }

    fn latest(&mut self, neighbor: u32) -> Result<Option<StateMessage>, TransportError> {
        let mailbox = self.bus.mailbox(neighbor)?;
        let last = mailbox.published.load(Ordering::Acquire);
        if last == 0 {
            return Ok(None);
        }
        self.receive(neighbor, last - 1)
    }

    fn receive(
        &mut self,
        neighbor: u32,
        step: u64,
    ) -> Result<Option<StateMessage>, TransportError> {
        let mailbox = self.bus.mailbox(neighbor)?;
        let slots = mailbox.slots.lock().unwrap_or_else(PoisonError::into_inner);
        Ok(match slots.get(parity(step)) {
            Some(Some(m)) if m.step == step => Some(*m),
            _ => None,
        })
    }

    fn receive_with(
        &mut self,
        neighbor: u32,
        step: u64,
        read: &mut dyn FnMut(&StateMessage),
    ) -> Result<bool, TransportError> {
        let mailbox = self.bus.mailbox(neighbor)?;
        let slots = mailbox.slots.lock().unwrap_or_else(PoisonError::into_inner);
        Ok(match slots.get(parity(step)) {
            Some(Some(m)) if m.step == step => {
                read(m);
                true
            }
            _ => false,
        })
    }

    fn barrier(&mut self, step: u64) -> Result<(), TransportError> {
        let ready = |bus: &InprocBus, n: &u32| {
            bus.boxes.get(*n as usize).is_none_or(|m| {
                m.published.load(Ordering::SeqCst) > step || m.dead.load(Ordering::SeqCst)
            })
        };
        // Ready at once in the sequential runner; otherwise yield the processor for a
        // while before sleeping: a neighbour one exchange behind usually publishes
        // within microseconds, and a kernel wake-up per exchange costs more than that
        // (the iceoryx2 transport waits the same way).
        let mut yield_until = None;
        loop {
            if self.neighbors.iter().all(|n| ready(&self.bus, n)) {
                self.note_deaths();
                return Ok(());
            }
            let now = Instant::now();
            if now >= *yield_until.get_or_insert(now + YIELD_FOR) {
                break;
            }
            std::thread::yield_now();
        }
        let shared = Arc::clone(&self.bus);
        let bus = &*shared;
        let deadline = Instant::now() + bus.timeout;
        let mut generation = bus.wake.lock().unwrap_or_else(PoisonError::into_inner);
        bus.waiters.fetch_add(1, Ordering::SeqCst);
        let leave = Leave(&bus.waiters);
        loop {
            if self.neighbors.iter().all(|n| ready(bus, n)) {
                drop(generation);
                drop(leave);
                self.note_deaths();
                return Ok(());
            }
            let now = Instant::now();
            if now >= deadline {
                let missing = self
                    .neighbors
                    .iter()
                    .copied()
                    .filter(|n| !ready(bus, n))
                    .collect();
                return Err(TransportError::BarrierTimeout { step, missing });
            }
            generation = self
                .bus
                .cond
                .wait_timeout(generation, deadline - now)
                .unwrap_or_else(PoisonError::into_inner)
                .0;
        }
    }

    fn is_alive(&self, neighbor: u32) -> bool {
        self.bus
            .boxes
            .get(neighbor as usize)
            .is_some_and(|m| !m.dead.load(Ordering::SeqCst))
    }

    fn take_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn msg(agent: u32, step: u64) -> StateMessage {
        StateMessage {
            agent,
            step,
            time: 0.5,
            ..StateMessage::default()
        }
    }

    #[test]
    fn holds_two_exchanges_per_sender() {
        let bus = InprocBus::new(2);
        let mut a = bus.endpoint(0, vec![1]);
        let mut b = bus.endpoint(1, vec![0]);
        b.publish(&msg(1, 4)).unwrap();
        b.publish(&msg(1, 5)).unwrap();
        assert_eq!(a.receive(1, 4).unwrap().map(|m| m.step), Some(4));
        assert_eq!(a.receive(1, 5).unwrap().map(|m| m.step), Some(5));
        assert_eq!(a.latest(1).unwrap().map(|m| m.step), Some(5));
        b.publish(&msg(1, 6)).unwrap();
        assert_eq!(a.receive(1, 4).unwrap(), None);
        assert_eq!(a.receive(1, 6).unwrap().map(|m| m.sequence), Some(3));
    }

    #[test]
    fn barrier_times_out_naming_the_silent_neighbour() {
        let bus = InprocBus::with_timeout(3, Duration::from_millis(20));
        let mut a = bus.endpoint(0, vec![1, 2]);
        let mut b = bus.endpoint(1, vec![0]);
        b.publish(&msg(1, 0)).unwrap();
        match a.barrier(0) {
            Err(TransportError::BarrierTimeout { step: 0, missing }) => {
                assert_eq!(missing, vec![2]);
            }
            other => panic!("expected a timeout, got {other:?}"),
        }
    }

    #[test]
    fn barrier_releases_across_threads() {
        let bus = InprocBus::new(2);
        let mut a = bus.endpoint(0, vec![1]);
        let mut b = bus.endpoint(1, vec![0]);
        let t = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(10));
            b.publish(&msg(1, 0)).unwrap();
        });
        a.barrier(0).unwrap();
        assert!(a.receive(1, 0).unwrap().is_some());
        t.join().unwrap();
    }

    #[test]
    fn unknown_agent_is_an_error() {
        let bus = InprocBus::new(1);
        let mut a = bus.endpoint(0, vec![]);
        assert!(a.receive(7, 0).is_err());
    }
}
