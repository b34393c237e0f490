//! The neighbour envelope: a neighbour that broadcasts finite garbage (a body rate of
//! 10⁶ rad/s) is refused by every agent that hears it, counted and recorded, and the
//! rest of the network stays bounded — where, without the envelope, it diverges.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::float_cmp,
    clippy::needless_pass_by_value
)] // test helpers; bounds compared exactly

use formation_sim::agent::{AgentRunner, Counts, Record};
use formation_sim::kinds::{Envelope, WordBound};
use formation_sim::sample::{AgentSample, Event};
use formation_sim::scenario::bundled;
use formation_sim::transport::inproc::InprocBus;
use formation_sim::transport::{Transport, TransportError};
use formation_sim::{Runner, Scenario, SimError};
use formation_wire::StateMessage;

/// The garbage agent's rate words.
const GARBAGE: [f64; 3] = [1e6, -1e6, 1e6];

/// An endpoint whose agent broadcasts `GARBAGE` as its body rate from its first step
/// on (its attitude stays a unit quaternion, so only the envelope can tell).
struct Garbage<T>(T);

impl<T: Transport> Transport for Garbage<T> {
    fn agent(&self) -> u32 {
        self.0.agent()
    }
    fn publish(&mut self, msg: &StateMessage) -> Result<(), TransportError> {
        let mut m = *msg;
        if m.step > 0 {
            m.words[4..7].copy_from_slice(&GARBAGE);
        }
        self.0.publish(&m)
    }
    fn latest(&mut self, neighbor: u32) -> Result<Option<StateMessage>, TransportError> {
        self.0.latest(neighbor)
    }
    fn receive(
        &mut self,
        neighbor: u32,
        step: u64,
    ) -> Result<Option<StateMessage>, TransportError> {
        self.0.receive(neighbor, step)
    }
    fn receive_with(
        &mut self,
        neighbor: u32,
        step: u64,
        read: &mut dyn FnMut(&StateMessage),
    ) -> Result<bool, TransportError> {
        self.0.receive_with(neighbor, step, read)
    }
    fn barrier(&mut self, step: u64) -> Result<(), TransportError> {
        self.0.barrier(step)
    }
    fn is_alive(&self, neighbor: u32) -> bool {
        self.0.is_alive(neighbor)
    }
    fn die(&mut self) {
        self.0.die();
    }
}

/// Runs one agent's loop; an agent that fails dies, so that its neighbours' barriers
/// stop waiting for it.
fn drive<T: Transport>(
    mut agent: AgentRunner<T>,
    record: impl FnMut(Record),
) -> Result<bool, SimError> {
    let result = agent.run(10, None, record);
    if result.is_err() {
        agent.kill();
    }
    result
}

/// What one agent's loop gave: its samples, its events, its counts, or its error.
struct Outcome {
    samples: Vec<AgentSample>,
    events: Vec<Event>,
    counts: Counts,
    result: Result<bool, SimError>,
}

/// `tree13` for `duration` seconds, one thread per agent in process, agent `bad`
/// broadcasting garbage; `envelope` replaces the kind's envelope when given.
fn run_with_garbage(duration: f64, bad: u32, envelope: Option<Envelope>) -> Vec<Outcome> {
    let mut scenario = Scenario::from_toml(bundled("tree13").unwrap()).unwrap();
    scenario.duration = duration;
    let runner = Runner::new(scenario).unwrap();
    let n = runner.scenario().agent_count();
    let bus = InprocBus::with_timeout(n as usize, std::time::Duration::from_secs(20));
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..n)
            .map(|k| {
                let mut cfg = runner.agent_config(k).unwrap();
                if let Some(e) = &envelope {
                    cfg.envelope = e.clone();
                }
                let endpoint = bus.endpoint(k, cfg.listens_to());
                s.spawn(move || {
                    let mut samples = Vec::new();
                    let mut events = Vec::new();
                    let mut counts = Counts::default();
                    let mut record = |r| match r {
                        Record::Sample(x) => samples.push(x),
                        Record::Event(e) => events.push(e),
                        Record::Done(c) => counts = c,
                    };
                    let result = if k == bad {
                        drive(
                            AgentRunner::new(cfg, Garbage(endpoint)).unwrap(),
                            &mut record,
                        )
                    } else {
                        drive(AgentRunner::new(cfg, endpoint).unwrap(), &mut record)
                    };
                    Outcome {
                        samples,
                        events,
                        counts,
                        result,
                    }
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

/// The largest body rate `max |Ωᵢ|` over the samples of the agents other than `bad`
/// (infinite if one is not finite).
fn largest_rate(outcomes: &[Outcome], bad: u32) -> f64 {
    outcomes
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != bad as usize)
        .flat_map(|(_, o)| &o.samples)
        .flat_map(|s| s.state[4..7].iter().copied())
        .map(|w| {
            if w.is_finite() {
                w.abs()
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

/// Agent 1 of the tree hears 0, 4, 5 and 6.
const BAD: u32 = 1;
const NEIGHBOURS: [u32; 4] = [0, 4, 5, 6];

#[test]
fn a_garbage_rate_is_refused_counted_and_recorded_and_the_network_stays_bounded() {
    let outcomes = run_with_garbage(1.0, BAD, None);
    for (k, o) in outcomes.iter().enumerate() {
        assert!(o.result.is_ok(), "agent {k}: {:?}", o.result);
        let refused: Vec<_> = o
            .events
            .iter()
            .filter(|e| e.kind == "message_rejected")
            .collect();
        #[allow(clippy::cast_possible_truncation)]
        if NEIGHBOURS.contains(&(k as u32)) {
            // Every message of the garbage agent after its initial one: 1000 steps.
            assert_eq!(o.counts.rejected, 1000, "agent {k}");
            assert_eq!(refused.len(), 1000, "agent {k}");
            assert!(
                refused[0].detail.contains("agent 1") && refused[0].detail.contains("envelope"),
                "{}",
                refused[0].detail
            );
        } else {
            assert_eq!(o.counts.rejected, 0, "agent {k}");
            assert!(refused.is_empty(), "agent {k}");
        }
    }
    let rate = largest_rate(&outcomes, BAD);
    assert!(rate < 5.0, "the others' rates reached {rate} rad/s");
}

#[test]
fn without_the_envelope_the_same_garbage_makes_the_network_diverge() {
    // What the envelope prevents: the message checks before it (finite, a unit
    // quaternion) let the garbage through, and the law of its neighbours blows up.
    let outcomes = run_with_garbage(1.0, BAD, Some(Envelope::none()));
    let diverged = outcomes
        .iter()
        .any(|o| matches!(o.result, Err(SimError::Diverged { .. })));
    let rate = largest_rate(&outcomes, BAD);
    assert!(diverged || rate > 1e3, "rate {rate}");
    assert!(outcomes.iter().all(|o| o.counts.rejected == 0));
}

#[test]
fn the_rigid_body_envelope_bounds_the_rates_only_and_a_clean_run_breaks_none_of_it() {
    let scenario = Scenario::from_toml(bundled("tree13").unwrap()).unwrap();
    let envelope = scenario.kind().envelope(&scenario);
    assert_eq!(envelope.words.len(), 7);
    assert!(envelope.words[..4].iter().all(|b| *b == WordBound::ANY));
    // The tree starts at rest with Ω_d = [0, 0, 1]: 100 × 1 rad/s.
    assert!(envelope.words[4..].iter().all(|b| b.max_abs == 100.0));
    // A clean run of every bundled scenario refuses nothing.
    for (name, text) in formation_sim::scenario::BUNDLED {
        let mut s = Scenario::from_toml(text).unwrap();
        s.duration = (s.step * 200.0).min(s.duration);
        let outcome = Runner::new(s).unwrap().collect().unwrap();
        let refused = outcome
            .log
            .events
            .iter()
            .filter(|e| e.kind == "message_rejected")
            .count();
        assert_eq!(refused, 0, "{name}");
    }
}

#[test]
fn a_unicycle_jumping_across_the_plane_is_refused() {
    let envelope = Envelope {
        words: vec![
            WordBound {
                max_abs: 100.0,
                max_step_change: 0.1,
            };
            2
        ],
    };
    // One step: 0.1 m at most; ten steps: 1 m.
    assert!(envelope.check(&[1.0, 1.0], Some(&[0.95, 1.0]), 1).is_ok());
    assert!(envelope.check(&[2.0, 1.0], Some(&[1.0, 1.0]), 1).is_err());
    assert!(envelope.check(&[2.0, 1.0], Some(&[1.0, 1.0]), 10).is_ok());
    assert!(envelope.check(&[f64::NAN, 1.0], None, 1).is_err());
    assert!(envelope.check(&[1e3, 1.0], None, 1).is_err());
}
