//! The rigid body as a [`Plant`]: attitude as a unit quaternion and body rate,
//! `q̇ = ½ q ⊗ Ω` (3.5), `J Ω̇ = (JΩ)×Ω + u` (3.4); and the body with a time-varying
//! inertia `I(ψ) = I₀ + Σψᵢ Iᵢ` (3.92), `d/dt(Iω) = M` (3.90), whose signals `ψ` are
//! states of their own.
//!
//! The attitude is integrated on the group ([`formation_law::integrator::rk4`] is RKMK4
//! on the unit quaternions), so it stays a rotation to rounding whatever the step.

use formation_law::{Manifold, Plant, VectorSpace};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::Real;
use crate::dynamics::Inertia;
use crate::tracking::{FuelTank, InertiaModel, MovingMass, PerTerm};

/// A rigid body's state as the integrator carries it: attitude `q` (body to inertial,
/// `w ≥ 0` after each step) and body rate `Ω` \[rad/s\].
pub type BodyState<T> = (UnitQuaternion<T>, Vector3<T>);

/// A rigid body `J Ω̇ = (JΩ)×Ω + u` (3.4), `q̇ = ½ q ⊗ Ω` (3.5), driven by the body
/// torque `u` \[N·m\] (control plus disturbance).
///
/// # Examples
/// A free body conserves its angular momentum `R J Ω` in inertial axes:
/// ```
/// use formation_law::{Plant, integrator::rk4};
/// use formation_so3::plant::RigidBody;
/// use formation_so3::dynamics::Inertia;
/// use nalgebra::{UnitQuaternion, Vector3};
/// let body = RigidBody::new(&Inertia::try_from_principal(&Vector3::new(1.0, 2.0, 3.0)).unwrap());
/// let mut x = (UnitQuaternion::identity(), Vector3::new(0.1, 1.0, 0.1));
/// let h0 = x.0 * (body.inertia() * x.1);
/// for n in 0..1000 {
///     x = rk4(&x, f64::from(n) * 1e-2, 1e-2, |t, x| body.derivative(t, x, &Vector3::zeros()));
/// }
/// assert!((x.0 * (body.inertia() * x.1) - h0).norm() < 1e-9);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody<T: Real> {
    inertia: Matrix3<T>,
    inertia_inv: Matrix3<T>,
}

impl<T: Real> RigidBody<T> {
    /// The body of a validated inertia `J`.
    pub fn new(inertia: &Inertia<T>) -> Self {
        let j = *inertia.matrix();
        // A validated inertia is positive definite, so invertible; the Cholesky solve
        // is the fallback should the explicit inverse ever fail to form.
        let inv = j.try_inverse().unwrap_or_else(|| {
            Matrix3::from_columns(&[
                inertia.solve(&Vector3::x()),
                inertia.solve(&Vector3::y()),
                inertia.solve(&Vector3::z()),
            ])
        });
        Self {
            inertia: j,
            inertia_inv: inv,
        }
    }

    /// `J` \[kg·m²\].
    pub fn inertia(&self) -> &Matrix3<T> {
        &self.inertia
    }
}

impl<T: Real> Plant<T> for RigidBody<T> {
    type State = BodyState<T>;
    type Input = Vector3<T>;

    #[inline]
    fn derivative(
        &self,
        _t: T,
        (_, omega): &BodyState<T>,
        torque: &Vector3<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        (
            *omega,
            self.inertia_inv * ((self.inertia * omega).cross(omega) + torque),
        )
    }
}

/// How the signals `ψ` of a time-varying inertia (3.92) evolve: the rates `ψ̇` at time
/// `t` \[s\] with the signals `psi` under the control moment `moment` \[N·m\].
pub trait SignalDynamics<T: Real, const N: usize> {
    /// `ψ̇`.
    fn psi_dot(&self, t: T, psi: &[T; N], moment: &Vector3<T>) -> [T; N];
}

/// Fuel depletion (3.94)–(3.99): `ψ̇ᵢ = ‖M‖ⁱ` while fuel remains, zero once the tank
/// is empty.
impl<T: Real, const N: usize> SignalDynamics<T, N> for FuelTank<T, N> {
    #[inline]
    fn psi_dot(&self, _t: T, psi: &[T; N], moment: &Vector3<T>) -> [T; N] {
        self.psi_rate(moment.norm(), psi)
    }
}

/// A mass moving on a line through the centre of mass along a prescribed sinusoid,
/// `ρ(t) = offset + amplitude · sin(frequency · t + phase)` \[m\]: the signal of (3.93)
/// is `ψ = ρ²`, `ψ̇ = 2ρρ̇` ([`MovingMass::signal`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MassMotion<T> {
    /// Mean position \[m\].
    pub offset: T,
    /// Amplitude \[m\].
    pub amplitude: T,
    /// Angular frequency \[rad/s\].
    pub frequency: T,
    /// Phase \[rad\].
    pub phase: T,
}

impl<T: Real> MassMotion<T> {
    /// `(ρ(t), ρ̇(t))` [m, m/s].
    pub fn position(&self, t: T) -> (T, T) {
        let angle = self.frequency * t + self.phase;
        (
            self.offset + self.amplitude * angle.sin(),
            self.amplitude * self.frequency * angle.cos(),
        )
    }

    /// `(ψ(t), ψ̇(t)) = (ρ², 2ρρ̇)`.
    pub fn signal(&self, t: T) -> (T, T) {
        let (rho, rho_dot) = self.position(t);
        MovingMass::signal(rho, rho_dot)
    }
}

impl<T: Real> SignalDynamics<T, 1> for MassMotion<T> {
    #[inline]
    fn psi_dot(&self, t: T, _psi: &[T; 1], _moment: &Vector3<T>) -> [T; 1] {
        [self.signal(t).1]
    }
}

/// What drives a body with a time-varying inertia: the control moment (what its
/// actuators produce, and what fuel depletion follows) and the disturbance \[N·m\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyInput<T: Real> {
    /// The control moment `M`.
    pub control: Vector3<T>,
    /// The external disturbance `δ`.
    pub disturbance: Vector3<T>,
}

/// A body with the time-varying inertia `I(ψ) = I₀ + Σψᵢ Iᵢ` (3.92):
/// `I ω̇ = M + δ − İω − ω×Iω` (3.90), `İ = Σψ̇ᵢ Iᵢ`, the signals `ψ` integrated with
/// their dynamics `S` (a [`FuelTank`] or a [`MassMotion`]).
///
/// The state is `((q, ω), ψ)`. Where `I(ψ)` is no longer positive definite (a model
/// driven outside its range) the acceleration is NaN, which the caller sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VaryingBody<T: Real, const N: usize, S> {
    /// The inertia model `I₀, I₁ … I_N`.
    pub model: InertiaModel<T, N>,
    /// The signals' dynamics.
    pub signals: S,
}

impl<T, const N: usize, S> Plant<T> for VaryingBody<T, N, S>
where
    T: Real,
    [T; N]: Manifold<T, Tangent = [T; N]> + VectorSpace<T>,
    S: SignalDynamics<T, N>,
{
    type State = (BodyState<T>, [T; N]);
    type Input = BodyInput<T>;

    #[inline]
    fn derivative(
        &self,
        t: T,
        ((_, omega), psi): &(BodyState<T>, [T; N]),
        input: &BodyInput<T>,
    ) -> ((Vector3<T>, Vector3<T>), [T; N]) {
        let psi_dot = self.signals.psi_dot(t, psi, &input.control);
        let i = self.model.inertia(psi);
        let i_dot = self.model.rate(&psi_dot);
        let rhs = input.control + input.disturbance - i_dot * omega - omega.cross(&(i * omega));
        let accel = i
            .cholesky()
            .map_or_else(|| Vector3::repeat(T::zero() / T::zero()), |c| c.solve(&rhs));
        ((*omega, accel), psi_dot)
    }
}

impl<T: Real, const N: usize> VectorSpace<T> for PerTerm<Matrix3<T>, N> {
    #[inline]
    fn zeros() -> Self {
        PerTerm::splat(Matrix3::zeros())
    }
    #[inline]
    fn add(&self, other: &Self) -> Self {
        let mut out = *self;
        out.rigid += other.rigid;
        for (o, b) in out.terms.iter_mut().zip(other.terms.iter()) {
            *o += b;
        }
        out
    }
    #[inline]
    fn scale(&self, a: T) -> Self {
        self.map(|m| m * a)
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.rigid.iter().all(nalgebra::ComplexField::is_finite)
            && self
                .terms
                .iter()
                .all(|m| m.iter().all(nalgebra::ComplexField::is_finite))
    }
}

impl<T: Real, const N: usize> Manifold<T> for PerTerm<Matrix3<T>, N> {
    type Tangent = Self;
    #[inline]
    fn retract(&self, sigma: &Self) -> Self {
        self.add(sigma)
    }
    #[inline]
    fn is_finite(&self) -> bool {
        self.all_finite()
    }
}
