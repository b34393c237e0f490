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
/// broadcast attitude `R_j` and body rate `Ω_j` [rad/s].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Neighbor<T: Real> {
    /// The adjacency weight `a_kj ≥ 0`.
    pub weight: T,
    /// The neighbour's attitude `R_j` (body to inertial).
    pub attitude: SO3<T>,
    /// The neighbour's body rate `Ω_j` [rad/s].
    pub omega: Vector3<T>,
}

/// The measured state of one rigid-body agent: attitude `R` and body rate `Ω` [rad/s].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RigidBodyState<T: Real> {
    /// Attitude `R` (body to inertial).
    pub attitude: SO3<T>,
    /// Body rate `Ω` [rad/s].
    pub omega: Vector3<T>,
}

/// What a law returns: the command and the time derivative of the agent's estimates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output<C, D> {
    /// The command, for the attitude laws the control torque `u` [N·m] in body axes.
    pub command: C,
    /// The time derivative of the estimates (`()` for laws without adaptation).
    pub estimate_rate: D,
}
