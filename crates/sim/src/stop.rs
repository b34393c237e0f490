//! Stopping a lockstep run between steps: every agent carries out the same last step.
//!
//! In lockstep an agent that stops early leaves its neighbours waiting for its next
//! exchange, so a cancelled run must end with every agent after one agreed step `P`
//! that none has passed. Two agreements reach it:
//! - **Threads of one process** (in-process threads, agents as threads over
//!   iceoryx2): [`StopAgreement`], over shared atomics, decides `P` at once, without a
//!   barrier per step.
//! - **Agent processes** (over iceoryx2): nothing is shared but the messages, so the
//!   agreement travels in them. An agent that learns of the stop (its own Ctrl-C, or
//!   its supervisor's request file) before step `k` proposes `P = k + margin`; every
//!   message carries the smallest `P` its sender has proposed or heard
//!   ([`StateMessage::stop`](formation_wire::StateMessage::stop)), and every agent
//!   ends after the smallest it knows. The margin (the iceoryx2 transport's
//!   `flood_margin`) exceeds the steps a proposal needs to reach the whole graph, so
//!   the smallest proposal reaches every agent before any passes it.
//!
//! Either way the agents then end as a finished run ends (final samples, counts), and
//! the run is the sequential run stopped after `P`, bit for bit.
//!
//! # A run that ends at its kind's condition
//! A kind may end its runs itself (a chaser within the capture radius of the evader,
//! [`crate::agent::AgentCore::ending`]). The condition is the agent's own, a function
//! of its state and the messages it heard, so it holds after the same step `k` over
//! every transport; the agent records the event and proposes `P = k + m` in the
//! message of that very step, with the margin `m` of [`ending_margin`], a function of
//! the scenario alone. The proposal travels in the messages as above, and the margin
//! covers its way through the graph, so every agent knows `P` before it passes it and
//! every runner — sequential, threaded, over iceoryx2 — ends after the same step
//! `P`: the run is the same, bit for bit, and ends `m` steps after the condition held
//! (one step for the two agents of a pursuit). Such a run is not
//! [`interrupted`](crate::runner::RunOutcome::interrupted): it is
//! [`ended`](crate::runner::RunOutcome::ended).

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use crate::scenario::Scenario;

/// Steps past the one after which an agent's end condition held that it proposes as
/// the run's last: enough for the proposal to reach every agent before any passes it.
///
/// A proposal in the message of exchange `k` is read at the step that reads exchange
/// `k`, step `k + 1 + d` under a link delay of `d` steps, after that step's check,
/// so each hop costs `1 + d` steps; over at most `n − 1` hops that is
/// `(n − 1)(1 + d)`. Where messages may be dropped, each hop gets 8 steps more, for
/// a proposal that a lost message holds up (every later message carries it again).
pub fn ending_margin(scenario: &Scenario) -> u64 {
    let hops = u64::from(scenario.agent_count()).saturating_sub(1).max(1);
    let faults = &scenario.faults;
    let delay = faults
        .link
        .iter()
        .filter_map(|l| l.delay)
        .fold(faults.delay, u64::max);
    let drops = faults.drop > 0.0 || faults.link.iter().any(|l| l.drop.is_some_and(|p| p > 0.0));
    hops * (1 + delay) + if drops { 8 * hops } else { 0 }
}

/// How the threads of a lockstep run agree on the last step of a cancelled run without
/// a barrier per step (in-process threads, and agents as threads over iceoryx2).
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
pub struct StopAgreement<'a> {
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
    /// An agreement of `threads` threads, triggered by `cancel`.
    pub fn new(cancel: &'a AtomicBool, threads: usize) -> Self {
        Self {
            cancel,
            frozen: AtomicBool::new(false),
            last: AtomicU64::new(u64::MAX),
            started: (0..threads).map(|_| Slot(AtomicU64::new(0))).collect(),
        }
    }

    /// Whether thread `thread` may carry out step `k`.
    pub fn allows(&self, thread: usize, k: u64) -> bool {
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
    pub fn last(&self) -> Option<u64> {
        let last = self.last.load(Ordering::SeqCst);
        (last != u64::MAX).then_some(last)
    }
}
