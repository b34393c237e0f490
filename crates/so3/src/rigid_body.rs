//! A rigid body as the attitude laws see it: its state, what it broadcasts, and the two
//! forms of an attitude (rotation matrix, unit quaternion).
//!
//! Every law of this crate is an [`AgentLaw`]: a pure function
//! of what one vehicle knows (its own state and estimates, the messages its neighbours
//! broadcast, its gains and the time) that returns the command and the time derivative
//! of its estimates; integrating them is the caller's business (firmware, the
//! simulator, a test harness). No heap: the caller owns the neighbour slice (a fixed
//! array in firmware, a `Vec` in the simulator).

use core::marker::PhantomData;

pub use formation_law::{AgentLaw, Neighbor, Output};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use crate::attitude_error::AntipodalPolicy;
use crate::{Real, SO3};

/// The measured state of one rigid-body agent, and what it broadcasts: attitude `R`
/// (body to inertial) and body rate `Ω` \[rad/s\].
///
/// The attitude is a rotation matrix ([`SO3`], the default) or, for the half-angle laws
/// of Section 3.3, the unit quaternion the wire carries ([`UnitQuaternion`]); see
/// [`Attitude`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RigidBodyState<T: Real, A = SO3<T>> {
    /// Attitude `R` (body to inertial).
    pub attitude: A,
    /// Body rate `Ω` \[rad/s\].
    pub omega: Vector3<T>,
}

/// What agent `k` holds about one neighbour `j`: the weight `a_kj` and `j`'s broadcast
/// attitude `R_j` and body rate `Ω_j`.
pub type AttitudeNeighbor<T, A = SO3<T>> = Neighbor<T, RigidBodyState<T, A>>;

/// The neighbour `(a_kj, R_j, Ω_j)`.
///
/// # Examples
/// ```
/// use formation_so3::{SO3, rigid_body::neighbor};
/// use nalgebra::Vector3;
/// let n = neighbor(1.0, SO3::<f64>::identity(), Vector3::z());
/// assert_eq!(n.message.omega, Vector3::z());
/// ```
#[inline]
pub fn neighbor<T: Real, A>(weight: T, attitude: A, omega: Vector3<T>) -> AttitudeNeighbor<T, A> {
    Neighbor {
        weight,
        message: RigidBodyState { attitude, omega },
    }
}

/// An attitude as the laws read it: a rotation matrix [`SO3`] or a unit quaternion
/// [`UnitQuaternion`] (Hamilton, body to inertial). Both give the same error vectors to
/// rounding; the quaternion needs neither a square root nor a division per pair of the
/// half-angle laws, and is what the wire carries.
///
/// # Examples
/// ```
/// use formation_so3::rigid_body::Attitude;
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

    /// The attitude of the unit quaternion `q` (`w ≥ 0` not required), unchecked.
    fn from_unit_quaternion(q: &Quaternion<T>) -> Self;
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

    #[inline]
    fn from_unit_quaternion(q: &Quaternion<T>) -> Self {
        SO3::from_unit_quaternion_unchecked(q)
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

    #[inline]
    fn from_unit_quaternion(q: &Quaternion<T>) -> Self {
        UnitQuaternion::new_unchecked(*q)
    }
}

/// A law of this crate that reads attitudes in either form ([`Attitude`]): the
/// synchronization laws. Its [`AgentLaw`] implementation reads matrices;
/// [`WithAttitude`] makes it read another form.
pub trait AttitudeLaw<T: Real> {
    /// The estimates (`()` without adaptation, `Ĵ` with).
    type Estimate;

    /// The torque `u` \[N·m\] and the estimate rate, attitudes in the form `A`.
    fn output_with<A: Attitude<T>>(
        &self,
        t: T,
        own: &RigidBodyState<T, A>,
        estimate: &Self::Estimate,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, Self::Estimate>;
}

/// An [`AttitudeLaw`] driven through [`AgentLaw`] with attitudes in the form `A`: for
/// example [`UnitQuaternion`] for a vehicle (or a simulator) that integrates and
/// broadcasts quaternions.
///
/// # Examples
/// ```
/// use formation_so3::rigid_body::{RigidBodyState, WithAttitude, neighbor};
/// use formation_so3::sync::{HalfAngleAdaptive, Adaptation, SyncGains};
/// use formation_so3::attitude_error::AntipodalPolicy;
/// use formation_law::AgentLaw;
/// use nalgebra::{Matrix3, UnitQuaternion, Vector3};
/// let law = WithAttitude::<_, UnitQuaternion<f64>>::new(HalfAngleAdaptive {
///     sync: SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap(),
///     adaptation: Adaptation::try_new(1.0, 0.0).unwrap(),
///     policy: AntipodalPolicy::Printed,
/// });
/// let own = RigidBodyState { attitude: UnitQuaternion::identity(), omega: Vector3::z() };
/// let heard = [neighbor(1.0, UnitQuaternion::from_scaled_axis(Vector3::x() * 0.3), Vector3::z())];
/// assert!(law.output(0.0, &own, &(), &Matrix3::identity(), &heard).command.x > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WithAttitude<L, A> {
    /// The law.
    pub law: L,
    form: PhantomData<A>,
}

impl<L, A> WithAttitude<L, A> {
    /// `law`, reading attitudes as `A`.
    pub const fn new(law: L) -> Self {
        Self {
            law,
            form: PhantomData,
        }
    }
}

impl<T: Real, A: Attitude<T>, L: AttitudeLaw<T>> AgentLaw<T> for WithAttitude<L, A> {
    type State = RigidBodyState<T, A>;
    type Input = ();
    type Estimate = L::Estimate;
    type Message = RigidBodyState<T, A>;
    type Command = Vector3<T>;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &RigidBodyState<T, A>,
        _input: &(),
        estimate: &L::Estimate,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, L::Estimate> {
        self.law.output_with(t, own, estimate, neighbours)
    }

    #[inline]
    fn broadcast(
        &self,
        own: &RigidBodyState<T, A>,
        _estimate: &L::Estimate,
    ) -> RigidBodyState<T, A> {
        *own
    }
}

/// Implements [`AgentLaw`] (matrix attitudes) for [`AttitudeLaw`]s.
macro_rules! impl_agent_law {
    ($($ty:ident),*) => {$(
        impl<T: Real> formation_law::AgentLaw<T> for $ty<T> {
            type State = $crate::rigid_body::RigidBodyState<T>;
            type Input = ();
            type Estimate = <Self as $crate::rigid_body::AttitudeLaw<T>>::Estimate;
            type Message = $crate::rigid_body::RigidBodyState<T>;
            type Command = nalgebra::Vector3<T>;
            #[inline]
            fn output(
                &self,
                t: T,
                own: &$crate::rigid_body::RigidBodyState<T>,
                _input: &(),
                estimate: &Self::Estimate,
                neighbours: &[$crate::rigid_body::AttitudeNeighbor<T>],
            ) -> formation_law::Output<nalgebra::Vector3<T>, Self::Estimate> {
                $crate::rigid_body::AttitudeLaw::output_with(self, t, own, estimate, neighbours)
            }
            #[inline]
            fn broadcast(
                &self,
                own: &$crate::rigid_body::RigidBodyState<T>,
                _estimate: &Self::Estimate,
            ) -> $crate::rigid_body::RigidBodyState<T> {
                *own
            }
        }
    )*};
}
pub(crate) use impl_agent_law;

/// What the observer knows of one rigid-body agent, for the certificates of the
/// synchronization laws: its state, its true inertia `J` and its estimate `Ĵ` (the
/// true inertia for the known-inertia laws).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObservedBody<T: Real> {
    /// Attitude and body rate.
    pub state: RigidBodyState<T>,
    /// The true inertia `J` \[kg·m²\].
    pub inertia: Matrix3<T>,
    /// The agent's estimate `Ĵ` \[kg·m²\].
    pub estimate: Matrix3<T>,
}
