//! The per-agent law: what one vehicle's computer runs.
//!
//! A law is a pure function of what one vehicle knows: its own measured state, what it
//! measures from outside the network (its exogenous input: a tracking reference, a field
//! value, a dither phase), its estimates, the messages its neighbours broadcast, its
//! gains and the time. It returns the command and the time derivative of its estimates;
//! integrating them is the caller's business (firmware, the simulator, a test harness).
//! No heap: the caller owns the neighbour slice (a fixed array in firmware, a `Vec` in the
//! simulator).

/// What a law returns: the command and the time derivative of the agent's estimates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<C, D> {
    /// The command: a torque, a velocity, a turning rate, a force.
    pub command: C,
    /// The time derivative of the estimates (`()` for laws without adaptation).
    pub estimate_rate: D,
}

/// What agent `k` holds about one neighbour `j`: the edge weight `a_kj ≥ 0` as `k`
/// knows it, and the message `j` broadcast ([`AgentLaw::broadcast`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Neighbor<T, M> {
    /// The adjacency weight `a_kj ≥ 0`.
    pub weight: T,
    /// What the neighbour broadcast.
    pub message: M,
}

/// A per-agent law: one vehicle's own state, exogenous input, estimates and its
/// neighbours' messages in; the command and the estimates' time derivative out.
///
/// The implementing value holds the validated gains (checked once by its `try_new`), so
/// [`AgentLaw::output`] is infallible: pure, no heap, no clock, no panic. Non-finite
/// inputs propagate to a non-finite command, which the caller detects.
///
/// # Examples
/// A scalar consensus law `u = −Σⱼ aⱼ (x − xⱼ)` with a constant bias as its input:
/// ```
/// use formation_law::{AgentLaw, Neighbor, Output};
///
/// struct Consensus;
/// impl AgentLaw<f64> for Consensus {
///     type State = f64;
///     type Input = f64;
///     type Estimate = ();
///     type Message = f64;
///     type Command = f64;
///     fn output(&self, _t: f64, x: &f64, bias: &f64, _: &(), n: &[Neighbor<f64, f64>]) -> Output<f64, ()> {
///         let u = n.iter().map(|n| -n.weight * (x - n.message)).sum::<f64>() + bias;
///         Output { command: u, estimate_rate: () }
///     }
///     fn broadcast(&self, x: &f64, _: &()) -> f64 { *x }
/// }
///
/// let law = Consensus;
/// let heard = [Neighbor { weight: 1.0, message: law.broadcast(&3.0, &()) }];
/// assert_eq!(law.output(0.0, &1.0, &0.0, &(), &heard).command, 2.0);
/// ```
pub trait AgentLaw<T> {
    /// The agent's own measured state.
    type State;
    /// What the agent measures from outside the network (`()` if nothing).
    type Input;
    /// The agent's estimates, integrated by the caller (`()` for laws without).
    type Estimate;
    /// What the agent broadcasts to its neighbours.
    type Message;
    /// The command.
    type Command;

    /// The command and the estimate rate at time `t` \[s\].
    fn output(
        &self,
        t: T,
        own: &Self::State,
        input: &Self::Input,
        estimate: &Self::Estimate,
        neighbours: &[Neighbor<T, Self::Message>],
    ) -> Output<Self::Command, Self::Estimate>;

    /// What the agent broadcasts, from its state and estimates.
    fn broadcast(&self, own: &Self::State, estimate: &Self::Estimate) -> Self::Message;

    /// Puts the estimates back on their admissible set after an integration step (a
    /// projection law's set, against the step's truncation error). The default leaves
    /// them as they are.
    fn constrain(&self, estimate: &mut Self::Estimate) {
        let _ = estimate;
    }
}
