//! Per-link message drop and delay, for any [`Transport`].
//!
//! [`LinkFaults`] wraps an endpoint and changes only what [`Transport::latest`] returns:
//! after the barrier of exchange `k`, the message delivered from neighbour `j` is the
//! newest one of a step `s ≤ k − d` that the link did not drop, where `d` is the link's
//! delay in steps; if every such message was dropped the previous delivery is held
//! (zero-order hold). Whether the message of step `s` on link `j → i` is dropped is a
//! pure function of the seed, `j`, `i` and `s` ([`FaultPlan::dropped`]), so a faulty run
//! is as reproducible as a clean one and identical over every transport.

use std::collections::VecDeque;

use formation_wire::StateMessage;

use crate::sample::Event;
use crate::transport::{Transport, TransportError};

/// The faults of one directed link.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LinkFault {
    /// Probability in `[0, 1]` that a message is lost.
    pub drop: f64,
    /// Delay in exchanges (0: the message of the last exchange).
    pub delay: u64,
}

/// The link faults of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaultPlan {
    /// Seed of the drop decisions.
    pub seed: u64,
    /// The faults of every link not listed in [`FaultPlan::links`].
    pub default: LinkFault,
    /// Faults of particular links `(from, to)`.
    pub links: Vec<((u32, u32), LinkFault)>,
}

fn mix(mut z: u64) -> u64 {
    // splitmix64 finalizer
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl FaultPlan {
    /// The faults of link `from → to`.
    pub fn link(&self, from: u32, to: u32) -> LinkFault {
        self.links
            .iter()
            .find(|(l, _)| *l == (from, to))
            .map_or(self.default, |(_, f)| *f)
    }

    /// Whether the message of exchange `step` on link `from → to` is lost.
    pub fn dropped(&self, from: u32, to: u32, step: u64) -> bool {
        let p = self.link(from, to).drop;
        if p <= 0.0 {
            return false;
        }
        let h = mix(mix(mix(mix(self.seed) ^ u64::from(from)) ^ u64::from(to)) ^ step);
        // 53 random bits → uniform in [0, 1).
        #[allow(clippy::cast_precision_loss)]
        let u = (h >> 11) as f64 / (1_u64 << 53) as f64;
        u < p
    }

    /// Whether no link drops or delays anything.
    pub fn is_clean(&self) -> bool {
        self.links
            .iter()
            .map(|(_, f)| f)
            .chain(core::iter::once(&self.default))
            .all(|f| f.drop <= 0.0 && f.delay == 0)
    }

    /// The largest delay of any link.
    pub fn max_delay(&self) -> u64 {
        self.links
            .iter()
            .map(|(_, f)| f.delay)
            .chain(core::iter::once(self.default.delay))
            .max()
            .unwrap_or(0)
    }
}

struct Held {
    agent: u32,
    history: VecDeque<StateMessage>,
    delivered: Option<StateMessage>,
    dropped: u64,
}

/// A transport endpoint whose incoming links drop and delay messages per a
/// [`FaultPlan`]. See the [module docs](self).
pub struct LinkFaults<T> {
    inner: T,
    plan: FaultPlan,
    links: Vec<Held>,
    clean: bool,
}

impl<T: Transport> LinkFaults<T> {
    /// Wraps `inner`, whose agent reads `neighbors`.
    pub fn new(inner: T, neighbors: &[u32], plan: FaultPlan) -> Self {
        let links = neighbors
            .iter()
            .map(|&agent| Held {
                agent,
                history: VecDeque::new(),
                delivered: None,
                dropped: 0,
            })
            .collect();
        let clean = plan.is_clean();
        Self {
            inner,
            plan,
            links,
            clean,
        }
    }

    /// The wrapped endpoint.
    pub fn inner(&self) -> &T {
        &self.inner
    }

    /// Messages lost on the link from `neighbor` so far.
    pub fn dropped(&self, neighbor: u32) -> u64 {
        self.links
            .iter()
            .find(|l| l.agent == neighbor)
            .map_or(0, |l| l.dropped)
    }
}

impl<T: Transport> Transport for LinkFaults<T> {
    fn agent(&self) -> u32 {
        self.inner.agent()
    }

    fn die(&mut self) {
        self.inner.die();
    }

    /// Messages lost on every incoming link so far.
    fn dropped_total(&self) -> u64 {
        self.links.iter().map(|l| l.dropped).sum()
    }

    fn publish(&mut self, msg: &StateMessage) -> Result<(), TransportError> {
        self.inner.publish(msg)
    }

    fn latest(&mut self, neighbor: u32) -> Result<Option<StateMessage>, TransportError> {
        if self.clean {
            return self.inner.latest(neighbor);
        }
        Ok(self
            .links
            .iter()
            .find(|l| l.agent == neighbor)
            .and_then(|l| l.delivered))
    }

    /// The message delivered on the link after the last barrier — under delay or loss
    /// an older exchange than `step`, by design.
    fn receive(
        &mut self,
        neighbor: u32,
        step: u64,
    ) -> Result<Option<StateMessage>, TransportError> {
        if self.clean {
            return self.inner.receive(neighbor, step);
        }
        self.latest(neighbor)
    }

    #[inline]
    fn receive_with(
        &mut self,
        neighbor: u32,
        step: u64,
        read: &mut dyn FnMut(&StateMessage),
    ) -> Result<bool, TransportError> {
        if self.clean {
            return self.inner.receive_with(neighbor, step, read);
        }
        Ok(self.receive(neighbor, step)?.map(|m| read(&m)).is_some())
    }

    #[inline]
    fn barrier(&mut self, step: u64) -> Result<(), TransportError> {
        self.inner.barrier(step)?;
        if self.clean {
            return Ok(());
        }
        let me = self.inner.agent();
        for link in &mut self.links {
            let fault = self.plan.link(link.agent, me);
            let got = self.inner.receive(link.agent, step)?;
            if got.is_none() && !self.inner.is_alive(link.agent) {
                // Dead: nothing more arrives, nothing held is used.
                link.history.clear();
                link.delivered = None;
                continue;
            }
            if let Some(msg) = got {
                let newer = link.history.back().is_none_or(|m| m.step < msg.step);
                if newer {
                    if self.plan.dropped(link.agent, me, msg.step) {
                        link.dropped += 1;
                    } else {
                        link.history.push_back(msg);
                    }
                }
            }
            let due = step.checked_sub(fault.delay);
            if let Some(due) = due {
                while link.history.front().is_some_and(|m| m.step <= due) {
                    link.delivered = link.history.pop_front();
                }
            }
        }
        Ok(())
    }

    fn is_alive(&self, neighbor: u32) -> bool {
        self.inner.is_alive(neighbor)
    }

    fn take_events(&mut self) -> Vec<Event> {
        self.inner.take_events()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drop_decisions_are_reproducible_and_near_the_rate() {
        let plan = FaultPlan {
            seed: 7,
            default: LinkFault {
                drop: 0.2,
                delay: 0,
            },
            links: vec![],
        };
        let lost = (0..10_000).filter(|&s| plan.dropped(1, 2, s)).count();
        assert!((1_800..2_200).contains(&lost), "{lost}");
        let again = (0..10_000).filter(|&s| plan.dropped(1, 2, s)).count();
        assert_eq!(lost, again);
        let other = (0..10_000)
            .filter(|&s| plan.dropped(1, 2, s) != plan.dropped(2, 1, s))
            .count();
        assert!(other > 1_000, "links must draw independently");
    }

    #[test]
    fn a_clean_link_never_drops_and_per_link_faults_override_the_default() {
        let plan = FaultPlan {
            seed: 1,
            default: LinkFault::default(),
            links: vec![(
                (0, 1),
                LinkFault {
                    drop: 1.0,
                    delay: 3,
                },
            )],
        };
        assert!((0..1000).all(|s| !plan.dropped(1, 0, s)));
        assert!((0..1000).all(|s| plan.dropped(0, 1, s)));
        assert_eq!(plan.max_delay(), 3);
    }
}
