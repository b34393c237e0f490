//! The one per-agent dynamics every kind uses: a [`Plant`] under an [`AgentLaw`],
//! glued by the kind's [`Model`], integrated by the workspace's one integrator.
//!
//! # Exchange timing (zero-order hold)
//! Step `k` (from `t_{k−1} = (k−1)h` to `t_k = kh`) reads the neighbours' messages of
//! exchange `k − 1` (their states at `t_{k−1}`) and holds them constant over all four
//! RK4 stages; only the agent's own state moves within the step. This is what a
//! vehicle broadcasting at `1/h` Hz sees.
//!
//! # Integrator
//! [`formation_law::integrator::rk4`] on the product of the plant's state space and
//! the law's estimates: classical RK4 on vector spaces, RKMK4 on the unit quaternions of
//! an attitude (which stays on the group to rounding). The law's exogenous input is
//! asked for at every stage time (`t`, `t + h/2` twice, `t + h`), a disturbance held
//! over the step (or evaluated at the stage times, for a sinusoid) is added to the
//! plant's input.

use std::fmt::Debug;
use std::sync::Arc;

use formation_law::integrator::rk4_with;
use formation_law::{AgentLaw, Manifold, Neighbor, Plant};
use formation_so3::nalgebra::Vector3;
use formation_wire::WORDS;

use super::MessageSchema;
use super::disturbance::Disturbance;
use crate::agent::{AgentCore, Ending};
use crate::sample::AgentSample;

/// The plant's state.
pub type StateOf<M> = <<M as Model>::Plant as Plant<f64>>::State;
/// The plant's input.
pub type PlantInputOf<M> = <<M as Model>::Plant as Plant<f64>>::Input;
/// What the law measures.
pub type MeasuredOf<M> = <<M as Model>::Law as AgentLaw<f64>>::State;
/// The law's exogenous input.
pub type InputOf<M> = <<M as Model>::Law as AgentLaw<f64>>::Input;
/// The law's estimates.
pub type EstimateOf<M> = <<M as Model>::Law as AgentLaw<f64>>::Estimate;
/// The law's command.
pub type CommandOf<M> = <<M as Model>::Law as AgentLaw<f64>>::Command;
/// The law's neighbour message.
pub type MessageOf<M> = <<M as Model>::Law as AgentLaw<f64>>::Message;

/// How a kind glues its plant and its law: what the law measures of the plant, where its
/// exogenous input comes from, how its command drives the plant, how its messages look
/// on the wire and which words a sample records.
pub trait Model: Send + Sync + Debug + 'static {
    /// The plant.
    type Plant: Plant<f64> + Send + Sync + Debug;
    /// The law.
    type Law: AgentLaw<f64> + Send + Sync + Debug;
    /// Where one agent's exogenous input comes from (`()` if it has none): asked at
    /// non-decreasing times.
    type Source: Send + Debug;

    /// What the law measures of the plant state `x` at time `t`.
    fn measure(&self, t: f64, x: &StateOf<Self>) -> MeasuredOf<Self>;

    /// The law's exogenous input at time `t`.
    fn input(&self, source: &mut Self::Source, t: f64) -> InputOf<Self>;

    /// The plant's input under `command` and the disturbance `disturbance` at time `t`.
    fn actuate(
        &self,
        t: f64,
        command: &CommandOf<Self>,
        disturbance: &Vector3<f64>,
    ) -> PlantInputOf<Self>;

    /// The wire layout of the messages.
    fn schema(&self) -> MessageSchema;

    /// Writes what the agent broadcasts at time `t` (the law's
    /// [`AgentLaw::broadcast`] of its measured state, or the same words read off the
    /// plant directly) into the first [`MessageSchema::len`] words.
    fn encode(
        &self,
        law: &Self::Law,
        t: f64,
        x: &StateOf<Self>,
        estimate: &EstimateOf<Self>,
        words: &mut [f64],
    );

    /// A neighbour's message from its words (of the schema's length, checked).
    fn decode(&self, words: &[f64]) -> MessageOf<Self>;

    /// Appends the state words of `x` at time `t`.
    fn state_words(&self, t: f64, x: &StateOf<Self>, out: &mut Vec<f64>);

    /// Appends the command words.
    fn command_words(&self, command: &CommandOf<Self>, out: &mut Vec<f64>);

    /// Appends the estimate words.
    fn estimate_words(&self, estimate: &EstimateOf<Self>, out: &mut Vec<f64>);

    /// The kind's end condition at the state `x` at time `t`, from the neighbours'
    /// messages `heard` for the last step ([`AgentCore::ending`]). Never, by default.
    fn ending(
        &self,
        t: f64,
        x: &StateOf<Self>,
        heard: &[Neighbor<f64, MessageOf<Self>>],
    ) -> Option<Ending> {
        let _ = (t, x, heard);
        None
    }

    /// How many words an external action has ([`AgentCore::action_len`]); `None`, by
    /// default, for a kind that takes none.
    fn action_len(&self) -> Option<usize> {
        None
    }

    /// The command of an external action's words (of [`Model::action_len`] words);
    /// `None` for another length or a kind that takes no action.
    fn command_from_words(&self, words: &[f64]) -> Option<CommandOf<Self>> {
        let _ = words;
        None
    }
}

/// The command of a three-word action (a torque, a velocity, a force), for
/// [`Model::command_from_words`]; `None` for another number of words.
pub(crate) fn vector3_of(words: &[f64]) -> Option<nalgebra::Vector3<f64>> {
    match words {
        [x, y, z] => Some(nalgebra::Vector3::new(*x, *y, *z)),
        _ => None,
    }
}

/// The command of a one-word action (a turning rate), for
/// [`Model::command_from_words`]; `None` for another number of words.
pub(crate) fn scalar_of(words: &[f64]) -> Option<f64> {
    match words {
        [w] => Some(*w),
        _ => None,
    }
}

/// One agent: its plant, its law, its two state slots and what it heard.
pub struct Vehicle<M: Model> {
    model: Arc<M>,
    plant: M::Plant,
    law: Arc<M::Law>,
    source: M::Source,
    disturbance: Disturbance,
    /// The state at the start of the last step (`slots[1 − current]`) and the current
    /// one (`slots[current]`): a step writes the other slot and flips, so the sampled
    /// state is never copied.
    slots: [(StateOf<M>, EstimateOf<M>); 2],
    current: usize,
    /// The command at the start of the last step (`commands[0]`) and the one last
    /// evaluated at the current state (`commands[1]`, for the final sample).
    commands: [CommandOf<M>; 2],
    heard: Vec<Neighbor<f64, MessageOf<M>>>,
    /// An external command applied instead of the law's ([`AgentCore::set_action`]).
    action: Option<CommandOf<M>>,
}

impl<M: Model> Debug for Vehicle<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Vehicle")
            .field("model", &self.model)
            .field("plant", &self.plant)
            .field("law", &self.law)
            .field("heard", &self.heard.len())
            .finish_non_exhaustive()
    }
}

impl<M: Model> Vehicle<M>
where
    StateOf<M>: Manifold<f64>,
    EstimateOf<M>: Manifold<f64, Tangent = EstimateOf<M>>,
    CommandOf<M>: Copy,
{
    /// An agent at `(state, estimate)` with `command` as its command before any step.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: Arc<M>,
        plant: M::Plant,
        law: Arc<M::Law>,
        source: M::Source,
        disturbance: Disturbance,
        state: StateOf<M>,
        estimate: EstimateOf<M>,
        command: CommandOf<M>,
        neighbours: usize,
    ) -> Self {
        Self {
            model,
            plant,
            law,
            source,
            disturbance,
            slots: [(state, estimate); 2],
            current: 0,
            commands: [command; 2],
            heard: Vec::with_capacity(neighbours),
            action: None,
        }
    }
}

impl<M: Model> AgentCore for Vehicle<M>
where
    StateOf<M>: Manifold<f64> + Send + Debug,
    EstimateOf<M>: Manifold<f64, Tangent = EstimateOf<M>> + Send + Debug,
    <StateOf<M> as Manifold<f64>>::Tangent: Send,
    CommandOf<M>: Copy + Send + Debug,
    MessageOf<M>: Send + Debug,
{
    fn schema(&self) -> MessageSchema {
        self.model.schema()
    }

    fn write_message(&self, t: f64, words: &mut [f64; WORDS]) {
        let (x, e) = &self.slots[self.current & 1];
        self.model.encode(&self.law, t, x, e, words);
    }

    fn forget_neighbours(&mut self) {
        self.heard.clear();
    }

    #[inline]
    fn hear(&mut self, weight: f64, words: &[f64]) {
        self.heard.push(Neighbor {
            weight,
            message: self.model.decode(words),
        });
    }

    #[inline]
    fn step(&mut self, t0: f64, h: f64) -> bool {
        let Self {
            model,
            plant,
            law,
            source,
            disturbance,
            slots,
            current,
            commands,
            heard,
            action,
        } = self;
        let action = *action;
        let held = disturbance.for_step(t0);
        let disturbance = &*disturbance;
        let (model, law, heard) = (&**model, &**law, &heard[..]);
        let [first, second] = slots;
        let (from, to) = if *current & 1 == 0 {
            (&*first, second)
        } else {
            (&*second, first)
        };
        let (mut next, command) = rk4_with(from, t0, h, |t, (x, e)| {
            let input = model.input(source, t);
            let out = law.output(t, &model.measure(t, x), &input, e, heard);
            let command = action.unwrap_or(out.command);
            let u = model.actuate(t, &command, &disturbance.at(&held, t));
            ((plant.derivative(t, x, &u), out.estimate_rate), command)
        });
        law.constrain(&mut next.1);
        let finite = Manifold::is_finite(&next);
        *to = next;
        *current = (*current + 1) & 1;
        commands[0] = command;
        finite
    }

    fn evaluate(&mut self, t: f64) {
        let (x, e) = &self.slots[self.current & 1];
        let input = self.model.input(&mut self.source, t);
        let out = self
            .law
            .output(t, &self.model.measure(t, x), &input, e, &self.heard);
        self.commands[1] = out.command;
    }

    fn sample(&self, previous: bool, time: f64, out: &mut AgentSample) {
        let (slot, command) = if previous {
            (&self.slots[(self.current + 1) & 1], &self.commands[0])
        } else {
            (&self.slots[self.current & 1], &self.commands[1])
        };
        out.time = time;
        out.state.clear();
        out.command.clear();
        out.estimates.clear();
        self.model.state_words(time, &slot.0, &mut out.state);
        self.model.command_words(command, &mut out.command);
        self.model.estimate_words(&slot.1, &mut out.estimates);
    }

    fn ending(&self, t: f64) -> Option<Ending> {
        let (x, _) = &self.slots[self.current & 1];
        self.model.ending(t, x, &self.heard)
    }

    fn action_len(&self) -> Option<usize> {
        self.model.action_len()
    }

    fn set_action(&mut self, words: Option<&[f64]>) -> bool {
        match words.map(|w| self.model.command_from_words(w)) {
            None => self.action = None,
            Some(Some(c)) => self.action = Some(c),
            Some(None) => return false,
        }
        true
    }
}
