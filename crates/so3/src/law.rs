//! The shape every per-agent law of this workspace shares.
//!
//! A law is a pure function of what one vehicle knows: its own state and estimates,
//! the messages its neighbours broadcast, its gains and the time. It returns the
//! command and the time derivative of its estimates; integrating them is the
//! caller's business (firmware, the simulator, a test harness). No heap: the caller
//! owns the neighbour slice (a fixed array in firmware, a `Vec` in the simulator).

use nalgebra::Vector3;

use crate::{Real, SO3};

/// What agent `k` holds about one neighbour `j`: the edge weight `a_kj` and `j`'s
/// broadcast attitude `R_j` and body rate `Ω_j` \[rad/s\].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Neighbor<T: Real> {
    /// The adjacency weight `a_kj ≥ 0`.
    pub weight: T,
    /// The neighbour's attitude `R_j` (body to inertial).
    pub attitude: SO3<T>,
    /// The neighbour's body rate `Ω_j` \[rad/s\].
    pub omega: Vector3<T>,
}

/// The measured state of one rigid-body agent: attitude `R` and body rate `Ω` \[rad/s\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RigidBodyState<T: Real> {
    /// Attitude `R` (body to inertial).
    pub attitude: SO3<T>,
    /// Body rate `Ω` \[rad/s\].
    pub omega: Vector3<T>,
}

/// What a law returns: the command and the time derivative of the agent's estimates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<C, D> {
    /// The command, for the attitude laws the control torque `u` \[N·m\] in body axes.
    pub command: C,
    /// The time derivative of the estimates (`()` for laws without adaptation).
    pub estimate_rate: D,
}

/// A per-agent law: one vehicle's own state, estimates and its neighbours' messages in;
/// the command and the estimates' time derivative out.
///
/// Every law of this workspace that runs on a vehicle implements it, so the simulator,
/// the benchmarks and the Python bindings can drive each one the same way. The
/// implementing value holds the validated gains; `output` is pure (no heap, no clock,
/// no panic) and the caller integrates [`Output::estimate_rate`].
///
/// # Examples
/// ```
/// use formation_so3::law::{AgentLaw, Neighbor, RigidBodyState};
/// use formation_so3::sync::{HalfAngleKnownInertia, Inertia, SyncGains};
/// use formation_so3::{SO3, attitude_error::AntipodalPolicy};
/// use nalgebra::{Matrix3, Vector3};
///
/// let sync = SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap();
/// let inertia = Inertia::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, 1.5, 2.0))).unwrap();
/// let law = HalfAngleKnownInertia { sync, inertia, policy: AntipodalPolicy::Printed };
/// let own = RigidBodyState { attitude: SO3::identity(), omega: Vector3::z() };
/// let msg = [Neighbor { weight: 1.0, attitude: SO3::exp(&Vector3::new(0.3, 0.0, 0.0)), omega: Vector3::z() }];
/// let out = law.output(0.0, &own, &(), &msg);
/// assert!(out.command.x > 0.0); // turns towards the neighbour
/// ```
pub trait AgentLaw<T: Real> {
    /// The agent's own measured state.
    type State;
    /// What one neighbour broadcasts (with the edge weight as the receiver knows it).
    type Message;
    /// The agent's estimates (`()` for laws without adaptation).
    type Estimate;
    /// The command (for the attitude laws the torque in body axes \[N·m\]).
    type Command;

    /// The command and the estimate rate at time `t` \[s\].
    fn output(
        &self,
        t: T,
        own: &Self::State,
        estimate: &Self::Estimate,
        neighbours: &[Self::Message],
    ) -> Output<Self::Command, Self::Estimate>;
}
