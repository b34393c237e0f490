//! One run stepped from outside, one step at a time: reset to the scenario's initial
//! state, then step with an action for one controlled agent while every other agent
//! runs its law — the loop a policy is trained in (Python's `formation.env`).
//!
//! The arithmetic is the sequential runner's ([`Runner::run`]): the same agents over
//! the same in-process transport, stepped in index order, the same kills. Stepping
//! with no action to the end therefore gives the run's final states bit for bit. An
//! action replaces the controlled agent's command (a torque, a velocity, a turning
//! rate: the kind's command words) over the next step, held constant over its four
//! RK4 stages (a zero-order hold, where the law's own command is evaluated at every
//! stage); the law's estimates still move by its own rates.
//!
//! # Examples
//! ```
//! use formation_sim::scenario::{Scenario, bundled};
//! use formation_sim::stepping::Stepper;
//!
//! let scenario = Scenario::from_toml(bundled("fig3_06_complete3_trace_adaptive").unwrap())?;
//! let mut stepper = Stepper::new(scenario, 0)?;
//! stepper.reset(None)?;
//! let first = stepper.step(Some(&[0.0, 0.0, 0.1]))?; // agent 0: a torque [N·m]
//! assert_eq!(first.steps, 1);
//! let next = stepper.step(None)?; // agent 0 under its law again
//! assert_eq!(next.steps, 2);
//! assert_eq!(stepper.states().len(), 3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::sync::Arc;

use crate::agent::{AgentRunner, Record};
use crate::assemble::Observer;
use crate::error::SimError;
use crate::runner::Runner;
use crate::sample::{AgentSample, Event, NetworkSample};
use crate::scenario::Scenario;
use crate::transport::faults::LinkFaults;
use crate::transport::inproc::{InprocBus, InprocEndpoint};

type Agent = AgentRunner<LinkFaults<InprocEndpoint>>;

/// What one step did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Step {
    /// Steps carried out since the reset (`k`).
    pub steps: u64,
    /// The time now, `t_k = k h` \[s\].
    pub time: f64,
    /// Every present agent's state at the start of the step with the command applied
    /// over it (the controlled agent's: the action, if one was given).
    pub applied: Vec<AgentSample>,
    /// The events of the step, in the order they happened.
    pub events: Vec<Event>,
    /// Whether the controlled agent is gone (killed by the scenario).
    pub controlled_gone: bool,
    /// Whether the kind's end condition ended the run (a capture): every live agent
    /// carried out the last step agreed on.
    pub ended: bool,
    /// Whether the scenario's duration is reached.
    pub truncated: bool,
}

/// A run stepped one step at a time, one agent commanded from outside. See the
/// [module docs](self).
pub struct Stepper {
    runner: Runner,
    controlled: u32,
    action_len: usize,
    agents: Vec<Agent>,
    alive: Vec<bool>,
    kills: Vec<Option<u64>>,
    observer: Observer,
    steps: u64,
    /// Set when a step failed half-way (a diverged agent): only a reset helps.
    broken: bool,
}

impl std::fmt::Debug for Stepper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Stepper")
            .field("scenario", &self.runner.scenario().name)
            .field("controlled", &self.controlled)
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

impl Stepper {
    /// A stepper of `scenario` commanding agent `controlled`, not yet reset.
    ///
    /// # Errors
    /// As [`Runner::new`]; [`SimError::Config`] naming `agent` and its value for an
    /// agent the scenario does not have, or naming the kind when it takes no action.
    pub fn new(scenario: Scenario, controlled: u32) -> Result<Self, SimError> {
        let runner = Runner::new(scenario)?;
        let s = runner.scenario();
        if controlled >= s.agent_count() {
            return Err(SimError::Config(format!(
                "agent = {controlled}: the scenario has {} agents (0 to {})",
                s.agent_count(),
                s.agent_count().saturating_sub(1)
            )));
        }
        let core = s.kind().core(controlled, s)?;
        let Some(action_len) = core.action_len() else {
            return Err(SimError::Config(format!(
                "agents.kind = {:?}: its agents take no external action (the kinds that do: \
                 rigid_body, time_varying_inertia, single_integrator, unicycle, \
                 unicycle_seeker, lagrangian)",
                s.kind().name()
            )));
        };
        let observer = runner.observer();
        Ok(Self {
            runner,
            controlled,
            action_len,
            agents: Vec::new(),
            alive: Vec::new(),
            kills: Vec::new(),
            observer,
            steps: 0,
            broken: true,
        })
    }

    /// The runner (its scenario, graph, layout).
    pub fn runner(&self) -> &Runner {
        &self.runner
    }

    /// The controlled agent.
    pub fn controlled(&self) -> u32 {
        self.controlled
    }

    /// The number of words of an action (the kind's command words).
    pub fn action_len(&self) -> usize {
        self.action_len
    }

    /// The controlled agent's neighbours at the start (ascending, as the graph lists
    /// them).
    pub fn neighbours(&self) -> Vec<u32> {
        self.runner
            .graph()
            .neighbors(self.controlled as usize)
            .iter()
            .map(|l| l.agent)
            .collect()
    }

    /// Steps carried out since the reset.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Back to the scenario's initial state (with `seed` as its master seed, if
    /// given: random initial conditions and faults are drawn anew).
    ///
    /// # Errors
    /// As [`Runner::new`] for the reseeded scenario; [`SimError::Transport`] when an
    /// agent cannot publish its initial state.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<(), SimError> {
        if let Some(seed) = seed
            && seed != self.runner.scenario().seed
        {
            let mut s = self.runner.scenario().clone();
            s.seed = seed;
            self.runner = Runner::new(s)?;
        }
        self.broken = true;
        let n = self.runner.scenario().agent_count();
        let bus = InprocBus::sequential(n as usize);
        let mut agents = self.build(&bus)?;
        for a in &mut agents {
            a.start()?;
        }
        self.agents = agents;
        self.alive = vec![true; n as usize];
        self.kills = (0..n)
            .map(|k| self.runner.scenario().kill_step(k))
            .collect();
        self.observer = self.runner.observer();
        self.steps = 0;
        self.broken = false;
        Ok(())
    }

    fn build(&self, bus: &Arc<InprocBus>) -> Result<Vec<Agent>, SimError> {
        let plan = self.runner.scenario().fault_plan();
        (0..self.runner.scenario().agent_count())
            .map(|k| {
                let cfg = self.runner.agent_config(k)?;
                let neighbors = cfg.listens_to();
                let ep =
                    LinkFaults::new(bus.endpoint(k, neighbors.clone()), &neighbors, plan.clone());
                AgentRunner::new(cfg, ep)
            })
            .collect()
    }

    /// Whether every live agent carried out the last step agreed on after an end
    /// condition.
    fn ended(&self) -> bool {
        let mut live = self.agents.iter().zip(&self.alive).filter(|(_, l)| **l);
        live.clone().next().is_some() && live.all(|(a, _)| a.stopped())
    }

    /// One step of every live agent, the controlled one under `action` (its command
    /// words; `None`: its own law).
    ///
    /// # Errors
    /// [`SimError::Config`] for an action of another length or with a non-finite word
    /// (naming it), a step past the end of the run or before a [`Stepper::reset`];
    /// [`SimError::Diverged`] when an agent's state stops being finite (the stepper
    /// then needs a reset); [`SimError::Transport`].
    pub fn step(&mut self, action: Option<&[f64]>) -> Result<Step, SimError> {
        if self.broken {
            return Err(SimError::Config(
                "step: reset the stepper first (it is new, or its last step failed)".into(),
            ));
        }
        let total = self.runner.scenario().steps();
        if self.steps >= total || self.ended() {
            return Err(SimError::Config(format!(
                "step: the run is over after {} steps; reset to start again",
                self.steps
            )));
        }
        if let Some(words) = action {
            if words.len() != self.action_len {
                return Err(SimError::Config(format!(
                    "action: {} words, a {} agent takes {} ({:?})",
                    words.len(),
                    self.runner.scenario().kind().name(),
                    self.action_len,
                    self.runner.layout().command
                )));
            }
            if let Some((i, w)) = words.iter().enumerate().find(|(_, w)| !w.is_finite()) {
                return Err(SimError::Config(format!("action[{i}] = {w}: not finite")));
            }
        }
        let controlled = self.controlled as usize;
        let mut events = Vec::new();
        self.broken = true;
        for (k, ((a, live), kill)) in self
            .agents
            .iter_mut()
            .zip(&mut self.alive)
            .zip(&self.kills)
            .enumerate()
        {
            if !*live || a.stopped() {
                continue;
            }
            if *kill == Some(a.steps_done()) {
                let killed = a.kill();
                a.finish(Some(killed), &mut |r| {
                    if let Record::Event(e) = r {
                        events.push(e);
                    }
                });
                *live = false;
                continue;
            }
            if k == controlled && !a.core_mut().set_action(action) {
                return Err(SimError::Config(format!(
                    "action: agent {k} refused {action:?}"
                )));
            }
            a.step()?;
            events.extend(a.take_events());
        }
        self.broken = false;
        self.steps += 1;
        let applied = self
            .agents
            .iter()
            .zip(&self.alive)
            .filter(|(_, l)| **l)
            .map(|(a, _)| a.last_sample())
            .collect();
        #[allow(clippy::cast_precision_loss)]
        let time = self.steps as f64 * self.runner.scenario().step;
        Ok(Step {
            steps: self.steps,
            time,
            applied,
            events,
            controlled_gone: !self.alive.get(controlled).copied().unwrap_or(false),
            ended: self.ended(),
            truncated: self.steps >= total,
        })
    }

    /// Every agent's state now (`None` for an agent that is gone), in index order. The
    /// command words are the law's last evaluation, not the command applied (see
    /// [`Step::applied`]).
    pub fn states(&self) -> Vec<Option<AgentSample>> {
        self.agents
            .iter()
            .zip(&self.alive)
            .map(|(a, live)| {
                live.then(|| {
                    let mut s = AgentSample::default();
                    a.current_sample_into(&mut s);
                    s
                })
            })
            .collect()
    }

    /// The kind's network metrics now, over the agents present (named by
    /// [`crate::kinds::Layout::metrics`]).
    pub fn network(&mut self) -> NetworkSample {
        let present: Vec<AgentSample> = self.states().into_iter().flatten().collect();
        self.observer.observe(&present)
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::float_cmp)]
mod tests {
    use super::*;
    use crate::scenario::bundled;

    fn scenario(name: &str, duration: f64) -> Scenario {
        let mut s = Scenario::from_toml(bundled(name).unwrap()).unwrap();
        s.duration = duration;
        s
    }

    #[test]
    fn stepping_without_actions_is_the_run_bit_for_bit() {
        let s = scenario("tree13", 0.3);
        let run = Runner::new(s.clone()).unwrap().collect().unwrap();
        let mut stepper = Stepper::new(s, 4).unwrap();
        stepper.reset(None).unwrap();
        let mut last = Step::default();
        while !last.truncated {
            last = stepper.step(None).unwrap();
        }
        assert_eq!(last.steps, run.outcome.steps);
        for (k, state) in stepper.states().into_iter().enumerate() {
            let fin = run.log.agents[k].last().unwrap();
            assert_eq!(state.unwrap().state, fin.state, "agent {k}");
        }
        // and the samples of the first step are the run's first samples
        stepper.reset(None).unwrap();
        let first = stepper.step(None).unwrap();
        for (k, s) in first.applied.iter().enumerate() {
            assert_eq!(s, &run.log.agents[k][0]);
        }
    }

    #[test]
    fn an_action_drives_the_controlled_agent_only_for_its_step() {
        let s = scenario("fig3_06_complete3_trace_adaptive", 0.1);
        let mut stepper = Stepper::new(s, 1).unwrap();
        stepper.reset(None).unwrap();
        let free = stepper.step(None).unwrap();
        stepper.reset(None).unwrap();
        let pushed = stepper.step(Some(&[0.0, 0.0, 2.0])).unwrap();
        // the applied command is the action, the others' are their laws'
        assert_eq!(pushed.applied[1].command, vec![0.0, 0.0, 2.0]);
        assert_eq!(pushed.applied[0], free.applied[0]);
        let (a, b) = (stepper.states(), {
            let mut again =
                Stepper::new(scenario("fig3_06_complete3_trace_adaptive", 0.1), 1).unwrap();
            again.reset(None).unwrap();
            again.step(None).unwrap();
            again.states()
        });
        assert_ne!(a[1], b[1]);
        assert_eq!(a[0], b[0]);
        // the next step without an action is the law's again
        let next = stepper.step(None).unwrap();
        assert_ne!(next.applied[1].command, vec![0.0, 0.0, 2.0]);
    }

    #[test]
    fn bad_actions_and_agents_are_named() {
        let s = scenario("fig3_06_complete3_trace_adaptive", 0.1);
        let err = Stepper::new(s.clone(), 3).unwrap_err().to_string();
        assert!(
            err.contains("agent = 3") && err.contains("3 agents"),
            "{err}"
        );
        let mut stepper = Stepper::new(s, 0).unwrap();
        let err = stepper.step(None).unwrap_err().to_string();
        assert!(err.contains("reset"), "{err}");
        stepper.reset(None).unwrap();
        let err = stepper.step(Some(&[1.0])).unwrap_err().to_string();
        assert!(err.contains("1 words") && err.contains("takes 3"), "{err}");
        let err = stepper
            .step(Some(&[0.0, f64::NAN, 0.0]))
            .unwrap_err()
            .to_string();
        assert!(err.contains("action[1] = NaN"), "{err}");
        let err = Stepper::new(scenario("loc4_lines_consensus", 0.1), 0)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("agents.kind") && err.contains("no external action"),
            "{err}"
        );
    }

    #[test]
    fn the_run_ends_with_its_duration_and_a_reset_starts_it_again() {
        let s = scenario("unicycles_circle4", 0.05);
        let total = s.steps();
        let mut stepper = Stepper::new(s, 2).unwrap();
        assert_eq!(stepper.action_len(), 1);
        assert_eq!(stepper.neighbours().len(), 2);
        stepper.reset(None).unwrap();
        let start = stepper.states();
        for _ in 0..total {
            stepper.step(Some(&[0.5])).unwrap();
        }
        assert!(stepper.step(None).unwrap_err().to_string().contains("over"));
        assert_eq!(stepper.network().values.len(), 2);
        stepper.reset(None).unwrap();
        assert_eq!(stepper.states(), start);
        assert_eq!(stepper.steps(), 0);
    }
}
