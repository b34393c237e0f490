//! The in-process transport: every agent's last two exchanges in memory shared by the
//! process, without locks.
//!
//! Endpoints from one [`InprocBus`] may be driven from one thread in turn (the
//! sequential runner) or from one thread each (the threaded runner); a waiting barrier
//! yields the processor for up to 1 ms, then blocks on a condition variable, so
//! waiting agents never spin on a core another agent needs.
//!
//! Each sender's two slots (by step parity) are sequence locks over atomic words: the
//! sender marks a slot as being written, writes its words and marks it written; a
//! reader takes a copy and keeps it only if the mark was the same, and even, before
//! and after. In lockstep a slot is never rewritten while it is read (a sender two
//! exchanges ahead would have passed a barrier that waits for the reader), so a read
//! takes no retry there; [`Transport::latest`] from a free-running reader may retry.
//! No mutex and no read-modify-write on the path of a step: one sequentially
//! consistent store per publish, for the barrier's wake-up protocol.

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering, fence};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::{Duration, Instant};

use formation_wire::{StateMessage, WORDS as MESSAGE_WORDS};

use super::{Transport, TransportError};
use crate::sample::Event;

/// Words of a slot: agent and kind, schema and length, step, sequence, time, the last
/// step its sender will carry out (the stop agreement of [`crate::stop`]), then the
/// message words.
const HEADER: usize = 6;
const WORDS: usize = HEADER + MESSAGE_WORDS;

/// One message in atomic words under a sequence lock: `seq` is 0 before the first
/// write, odd while a write is under way, even once it is done.
#[derive(Debug)]
struct Slot {
    seq: AtomicU64,
    words: [AtomicU64; WORDS],
}

impl Default for Slot {
    fn default() -> Self {
        Self {
            seq: AtomicU64::new(0),
            words: std::array::from_fn(|_| AtomicU64::new(0)),
        }
    }
}

impl Slot {
    /// Writes `msg`, stamped with `agent` and `sequence` (only its `len` words; a reader
    /// sees zeros after them).
    fn write(&self, msg: &StateMessage, agent: u32, sequence: u64) {
        let seq = self.seq.load(Ordering::Relaxed);
        self.seq.store(seq.wrapping_add(1), Ordering::Relaxed);
        fence(Ordering::Release);
        let head = [
            u64::from(agent) | u64::from(msg.kind) << 32,
            u64::from(msg.schema) | u64::from(msg.len) << 32,
            msg.step,
            sequence,
            msg.time.to_bits(),
            msg.stop,
        ];
        let (head_words, payload_words) = self.words.split_at(HEADER);
        for (word, value) in head_words.iter().zip(head) {
            word.store(value, Ordering::Relaxed);
        }
        let payload = msg.words.get(..words_of(msg.len)).unwrap_or(&[]);
        for (word, x) in payload_words.iter().zip(payload) {
            word.store(x.to_bits(), Ordering::Relaxed);
        }
        self.seq.store(seq.wrapping_add(2), Ordering::Release);
    }

    /// A consistent copy of the slot's message into `out` (whose payload words past
    /// the new `payload_len` end up zero); `false`, with `out` unspecified, if the
    /// slot was never written.
    #[inline]
    fn read_into(&self, out: &mut StateMessage) -> bool {
        loop {
            let before = self.seq.load(Ordering::Acquire);
            if before == 0 {
                return false;
            }
            if before.is_multiple_of(2) {
                self.decode_into(out);
                fence(Ordering::Acquire);
                if self.seq.load(Ordering::Relaxed) == before {
                    return true;
                }
            }
            std::hint::spin_loop();
        }
    }

    /// A consistent copy of the slot's message, `None` if it was never written.
    fn read(&self) -> Option<StateMessage> {
        let mut msg = StateMessage::default();
        self.read_into(&mut msg).then_some(msg)
    }

    /// Whether the slot holds a complete message of exchange `step`.
    #[inline]
    fn holds(&self, step: u64) -> bool {
        let seq = self.seq.load(Ordering::Acquire);
        let found = self.word(2);
        fence(Ordering::Acquire);
        seq != 0
            && seq.is_multiple_of(2)
            && self.seq.load(Ordering::Relaxed) == seq
            && found == step
    }

    #[inline]
    fn word(&self, i: usize) -> u64 {
        self.words.get(i).map_or(0, |w| w.load(Ordering::Relaxed))
    }

    #[inline]
    fn real(&self, i: usize) -> f64 {
        f64::from_bits(self.word(i))
    }

    #[inline]
    fn decode_into(&self, msg: &mut StateMessage) {
        #[allow(clippy::cast_possible_truncation)] // the two halves of one word
        let split = |w: u64| (w as u32, (w >> 32) as u32);
        let (agent, kind) = split(self.word(0));
        let (schema, len) = split(self.word(1));
        let (old, new) = (words_of(msg.len), words_of(len));
        msg.agent = agent;
        msg.kind = kind;
        msg.schema = schema;
        msg.len = len;
        msg.step = self.word(2);
        msg.sequence = self.word(3);
        msg.time = self.real(4);
        msg.stop = self.word(5);
        let words = self.words.get(HEADER..HEADER + new).unwrap_or(&[]);
        for (x, w) in msg.words.iter_mut().zip(words) {
            *x = f64::from_bits(w.load(Ordering::Relaxed));
        }
        if let Some(stale) = msg.words.get_mut(new..old) {
            stale.fill(0.0);
        }
    }
}

/// The words of a message that are copied: its `len`, at most the array.
fn words_of(len: u32) -> usize {
    usize::try_from(len).map_or(MESSAGE_WORDS, |n| n.min(MESSAGE_WORDS))
}

/// One sender's mailbox: its messages of the last two exchanges, by step parity.
#[derive(Debug, Default)]
struct Mailbox {
    slots: [Slot; 2],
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
    /// Driven in turn from one thread: nobody ever waits (see [`InprocBus::sequential`]).
    sequential: bool,
}

impl InprocBus {
    /// A bus for `agents` agents, with a barrier deadline of 60 s.
    pub fn new(agents: usize) -> Arc<Self> {
        Self::with_timeout(agents, Duration::from_secs(60))
    }

    /// A bus whose barrier gives up after `timeout` with [`TransportError::BarrierTimeout`].
    pub fn with_timeout(agents: usize, timeout: Duration) -> Arc<Self> {
        Self::build(agents, timeout, false)
    }

    /// A bus whose endpoints are all driven in turn from one thread, each agent's
    /// step after its neighbours' previous one (the sequential runner): there is never
    /// a barrier to wait on, so a publish does not look for waiters (no sequentially
    /// consistent store, which on x86 is a full fence per publish), and a barrier that
    /// is not complete fails at once with [`TransportError::BarrierTimeout`] instead of
    /// waiting for a publish that could only come from this same thread.
    pub fn sequential(agents: usize) -> Arc<Self> {
        Self::build(agents, Duration::ZERO, true)
    }

    fn build(agents: usize, timeout: Duration, sequential: bool) -> Arc<Self> {
        Arc::new(Self {
            boxes: (0..agents).map(|_| Mailbox::default()).collect(),
            wake: Mutex::new(0),
            cond: Condvar::new(),
            waiters: AtomicUsize::new(0),
            deaths: AtomicUsize::new(0),
            timeout,
            sequential,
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

    /// The barrier of a [`InprocBus::sequential`] bus: complete at once or failed. A
    /// neighbour's exchange `step` is looked for in its slot of that parity, the line
    /// the read after the barrier needs anyway (in turn on one thread, that slot holds
    /// `step` once the neighbour has published it, `step − 2` before).
    fn barrier_in_turn(&mut self, step: u64) -> Result<(), TransportError> {
        let deaths = self.bus.deaths.load(Ordering::SeqCst) > 0;
        let ready = |bus: &InprocBus, n: u32| {
            bus.boxes.get(n as usize).is_none_or(|m| {
                m.slots.get(parity(step)).is_some_and(|s| s.holds(step))
                    || (deaths && m.dead.load(Ordering::SeqCst))
            })
        };
        if self.neighbors.iter().all(|&n| ready(&self.bus, n)) {
            self.note_deaths();
            return Ok(());
        }
        let missing = self
            .neighbors
            .iter()
            .copied()
            .filter(|&n| !ready(&self.bus, n))
            .collect();
        Err(TransportError::BarrierTimeout { step, missing })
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
                    .iter()
                    .filter_map(Slot::read)
                    .find(|m| m.step + 1 == last)
                    .map_or(0.0, |m| m.time);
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
        if let Some(slot) = mailbox.slots.get(parity(msg.step)) {
            slot.write(msg, self.agent, self.sequence);
        }
        if self.bus.sequential {
            mailbox.published.store(msg.step + 1, Ordering::Release);
            return Ok(());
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
        Ok(mailbox
            .slots
            .get(parity(step))
            .and_then(Slot::read)
            .filter(|m| m.step == step))
    }

    #[inline]
    fn receive_with(
        &mut self,
        neighbor: u32,
        step: u64,
        read: &mut dyn FnMut(&StateMessage),
    ) -> Result<bool, TransportError> {
        let mailbox = self.bus.mailbox(neighbor)?;
        // Decoded on the stack (hot in cache; only the header and the `len` words are
        // read from the slot).
        let msg = &mut StateMessage::default();
        let got = mailbox
            .slots
            .get(parity(step))
            .is_some_and(|slot| slot.read_into(msg))
            && msg.step == step;
        if got {
            read(msg);
        }
        Ok(got)
    }

    fn barrier(&mut self, step: u64) -> Result<(), TransportError> {
        if self.bus.sequential {
            return self.barrier_in_turn(step);
        }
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

    fn die(&mut self) {
        InprocEndpoint::die(self);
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
    fn a_sequential_bus_fails_an_incomplete_barrier_at_once() {
        let bus = InprocBus::sequential(3);
        let mut a = bus.endpoint(0, vec![1, 2]);
        let mut b = bus.endpoint(1, vec![0]);
        b.publish(&msg(1, 0)).unwrap();
        let start = Instant::now();
        match a.barrier(0) {
            Err(TransportError::BarrierTimeout { step: 0, missing }) => {
                assert_eq!(missing, vec![2]);
            }
            other => panic!("expected an incomplete barrier, got {other:?}"),
        }
        assert!(start.elapsed() < Duration::from_secs(1), "it must not wait");
        let mut c = bus.endpoint(2, vec![0]);
        c.publish(&msg(2, 0)).unwrap();
        a.barrier(0).unwrap();
        assert_eq!(a.receive(2, 0).unwrap().map(|m| m.agent), Some(2));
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
