//! The shape every per-agent law of this workspace shares.
//!
//! A law is a pure function of what one vehicle knows: its own state and estimates,
//! the messages its neighbours broadcast, its gains and the time. It returns the
//! command and the time derivative of its estimates; integrating them is the
//! caller's business (firmware, the simulator, a test harness). No heap: the caller
//! owns the neighbour slice (a fixed array in firmware, a `Vec` in the simulator).

use nalgebra::{UnitQuaternion, Vector3};

use crate::attitude_error::AntipodalPolicy;
use crate::{Real, SO3};

/// What agent `k` holds about one neighbour `j`: the edge weight `a_kj` and `j`'s
/// broadcast attitude `R_j` and body rate `Ω_j` \[rad/s\].
///
/// The attitude is a rotation matrix ([`SO3`], the default) or, for the half-angle
/// laws of Section 3.3, the unit quaternion the wire carries
/// ([`UnitQuaternion`]); see [`Attitude`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Neighbor<T: Real, A = SO3<T>> {
    /// The adjacency weight `a_kj ≥ 0`.
    pub weight: T,
    /// The neighbour's attitude `R_j` (body to inertial).
    pub attitude: A,
    /// The neighbour's body rate `Ω_j` \[rad/s\].
    pub omega: Vector3<T>,
}

/// The measured state of one rigid-body agent: attitude `R` and body rate `Ω` \[rad/s\].
///
/// The attitude is a rotation matrix ([`SO3`], the default) or a unit quaternion, as
/// for [`Neighbor`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RigidBodyState<T: Real, A = SO3<T>> {
    /// Attitude `R` (body to inertial).
    pub attitude: A,
    /// Body rate `Ω` \[rad/s\].
    pub omega: Vector3<T>,
}

/// An attitude as the half-angle laws (3.47), (3.67), (3.77), (3.82) read it: a
/// rotation matrix [`SO3`] or a unit quaternion [`UnitQuaternion`] (Hamilton, body to
/// inertial). Both give the same error vector to rounding; the quaternion needs
/// neither a square root nor a division per pair, and is what the wire carries.
///
/// # Examples
/// ```
/// use formation_so3::law::Attitude;
/// use formation_so3::{SO3, attitude_error::AntipodalPolicy};
/// use nalgebra::{UnitQuaternion, Vector3};
/// let (a, b) = (SO3::exp(&Vector3::new(0.1, 0.2, 0.0)), SO3::exp(&Vector3::new(-0.3, 0.0, 0.4)));
/// let (wa, wb) = (Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.2, 0.0, 1.0));
/// let (v, rate) = a.half_angle_pair(&b, &wa, &wb, AntipodalPolicy::Printed);
/// let q = |r: &SO3<f64>| UnitQuaternion::new_unchecked(r.quaternion());
/// let (vq, rate_q) = q(&a).half_angle_pair(&q(&b), &wa, &wb, AntipodalPolicy::Printed);
/// assert!((v - vq).norm() < 1e-15 && (rate - rate_q).norm() < 1e-15);
/// ```
pub trait Attitude<T: Real>: Copy {
    /// The half-angle error vector `vₖⱼ` of (3.43)/(3.47) and its analytic rate for
    /// `self = Rₖ`, `other = Rⱼ` with body rates `own_omega = Ωₖ`, `other_omega = Ωⱼ`:
    /// `v` is the vector part of the unit quaternion `(w, v)`, `w ≥ 0`, of `RₖᵀRⱼ`,
    /// and at exactly `θ = π` the pair follows `policy`, as
    /// [`half_angle_error`](crate::attitude_error::half_angle_error).
    fn half_angle_pair(
        &self,
        other: &Self,
        own_omega: &Vector3<T>,
        other_omega: &Vector3<T>,
        policy: AntipodalPolicy,
    ) -> (Vector3<T>, Vector3<T>);

    /// The rotation as a matrix.
    fn to_so3(&self) -> SO3<T>;
}

impl<T: Real> Attitude<T> for SO3<T> {
    #[inline]
    fn half_angle_pair(
        &self,
        other: &Self,
        own_omega: &Vector3<T>,
        other_omega: &Vector3<T>,
        policy: AntipodalPolicy,
    ) -> (Vector3<T>, Vector3<T>) {
        crate::sync::half_angle_vector_rate(self, other, own_omega, other_omega, policy)
    }

    #[inline]
    fn to_so3(&self) -> SO3<T> {
        *self
    }
}

impl<T: Real> Attitude<T> for UnitQuaternion<T> {
    #[inline]
    fn half_angle_pair(
        &self,
        other: &Self,
        own_omega: &Vector3<T>,
        other_omega: &Vector3<T>,
        policy: AntipodalPolicy,
    ) -> (Vector3<T>, Vector3<T>) {
        crate::sync::half_angle_quaternion_rate(self, other, own_omega, other_omega, policy)
    }

    #[inline]
    fn to_so3(&self) -> SO3<T> {
        SO3::from_unit_quaternion_unchecked(self.quaternion())
    }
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
