//! Lie-group integrators for the kinematics `Ṙ = R hat(Ω)` (3.5) with rotation
//! matrices, alone or coupled to rate dynamics such as (3.4): the Lie–Euler step, and
//! RKMK4 through the workspace's one integrator [`formation_law::integrator::rk4`] (with
//! unit quaternions see [`crate::plant`]).
//!
//! Both steps move `R` by right-multiplying the exponential of a rotation vector, so the
//! result is a rotation whatever the step size; the accumulated rounding of long
//! products (a random walk of a few ulps per step) is removed after every step by one
//! [`SO3::renormalize`] sweep, so `‖RᵀR − I‖` stays at rounding level indefinitely
//! (10⁶ steps: below `1e-14` in `f64`).
//!
//! # NaN policy
//! NaN in a rate, a step size or a right-hand side propagates to the result; nothing
//! panics.

use nalgebra::Vector3;

use formation_law::Manifold;
use formation_law::integrator::rk4;

use crate::{Real, SO3, hat};

/// One Lie–Euler (exponential) step of `Ṙ = R hat(Ω)` with `Ω` \[rad/s\] held constant
/// over the step `h` \[s\]:
///
/// ```text
/// R_{n+1} = R_n exp(h Ω)
/// ```
///
/// Exact for a constant body rate, first order otherwise.
///
/// # Examples
/// ```
/// use formation_so3::{SO3, integrator::exp_step};
/// use nalgebra::Vector3;
/// let omega = Vector3::new(0.0, 0.0, 1.0_f64);
/// let mut r = SO3::identity();
/// for _ in 0..1000 {
///     r = exp_step(&r, &omega, 1e-3);
/// }
/// assert!((r.angle() - 1.0).abs() < 1e-12);
/// ```
pub fn exp_step<T: Real>(r: &SO3<T>, omega: &Vector3<T>, h: T) -> SO3<T> {
    (*r * SO3::exp(&(omega * h))).renormalize()
}

/// SO(3) as rotation matrices, for [`formation_law::integrator::rk4`] (RKMK4):
/// `R ⊕ σ = R exp(σ)`, `dexp⁻¹_σ(w) = w + ½ σ×w + (1/12) σ×(σ×w)` (the inverse right
/// Jacobian truncated after the `σ²` term, which order 4 needs). Products of many steps
/// drift from orthogonality by rounding (a few ulps per step): call
/// [`SO3::renormalize`] now and then, as [`rkmk4_step`] does after every step.
impl<T: Real> Manifold<T> for SO3<T> {
    type Tangent = Vector3<T>;

    #[inline]
    fn retract(&self, sigma: &Vector3<T>) -> Self {
        *self * SO3::exp(sigma)
    }

    #[inline]
    fn dexp_inv(sigma: &Vector3<T>, w: &Vector3<T>) -> Vector3<T> {
        let tw = sigma.cross(w);
        w + tw * T::lit(0.5) + sigma.cross(&tw) * T::lit(1.0 / 12.0)
    }

    #[inline]
    fn is_finite(&self) -> bool {
        self.matrix().iter().all(nalgebra::ComplexField::is_finite)
    }
}

/// One fourth-order Runge–Kutta–Munthe-Kaas (RKMK4) step of the coupled system
///
/// ```text
/// Ṙ = R hat(Ω),   Ω̇ = f(t, R, Ω)
/// ```
///
/// from `(r, omega)` at time `t` \[s\] over `h` \[s\]; `omega_dot` evaluates `f` (for
/// example [`crate::dynamics::angular_acceleration`] with a control torque). This is
/// [`formation_law::integrator::rk4`] on `SO(3) × ℝ³`, the rotation renormalized after
/// the step. Four evaluations of `f` per step; global error `O(h⁴)`.
///
/// # Examples
/// ```
/// use formation_so3::{SO3, dynamics::{Inertia, angular_acceleration}, integrator::rkmk4_step};
/// use nalgebra::Vector3;
/// let j = Inertia::try_from_principal(&Vector3::new(1.0, 2.0, 3.0_f64)).unwrap();
/// let (mut r, mut w) = (SO3::identity(), Vector3::new(0.1, 1.0, 0.1));
/// let h0 = r * j.angular_momentum(&w); // inertial angular momentum, conserved
/// for n in 0..1000 {
///     (r, w) = rkmk4_step(&r, &w, f64::from(n) * 1e-2, 1e-2, |_, _, w| {
///         angular_acceleration(&j, w, &Vector3::zeros())
///     });
/// }
/// assert!((r * j.angular_momentum(&w) - h0).norm() < 1e-9);
/// ```
pub fn rkmk4_step<T, F>(
    r: &SO3<T>,
    omega: &Vector3<T>,
    t: T,
    h: T,
    mut omega_dot: F,
) -> (SO3<T>, Vector3<T>)
where
    T: Real,
    F: FnMut(T, &SO3<T>, &Vector3<T>) -> Vector3<T>,
{
    let (r, w) = rk4(&(*r, *omega), t, h, |t, (r, w): &(SO3<T>, Vector3<T>)| {
        (*w, omega_dot(t, r, w))
    });
    (r.renormalize(), w)
}

/// `J_r(σ)⁻¹ ω`, the inverse right Jacobian of SO(3), in closed form:
/// `ω + ½ σ×ω + c(θ) σ×(σ×ω)`, `c = 1/θ² − cot(θ/2)/(2θ)`, `θ = ‖σ‖ < 2π`.
///
/// With `R = R₀ exp(σ)` and `Ṙ = R hat(Ω)` (3.5), `σ̇ = J_r(σ)⁻¹ Ω` is the rate of the
/// Lie-algebra coordinate. The integrator needs only its expansion to `σ²`
/// ([`Manifold::dexp_inv`] of [`SO3`]); the closed form is for Jacobians of larger
/// increments (linearizations, filters). Near `θ = 0` the series
/// `c = 1/12 + θ²/720 + θ⁴/30240` is used.
///
/// # Examples
/// ```
/// use formation_so3::integrator::right_jacobian_inv;
/// use nalgebra::Vector3;
/// let w = Vector3::new(0.7, 0.1, -0.4_f64);
/// assert_eq!(right_jacobian_inv(&Vector3::zeros(), &w), w);
/// // Along the rotation axis the Jacobian is the identity.
/// let axis = Vector3::new(0.0, 0.0, 1.3);
/// assert!((right_jacobian_inv(&axis, &axis) - axis).norm() < 1e-15);
/// ```
pub fn right_jacobian_inv<T: Real>(sigma: &Vector3<T>, omega: &Vector3<T>) -> Vector3<T> {
    let theta2 = sigma.norm_squared();
    let c = if theta2 < T::eps().sqrt() {
        // 1/12 + θ²/720 + θ⁴/30240
        T::one() / T::lit(12.0) + theta2 / T::lit(720.0) + theta2 * theta2 / T::lit(30240.0)
    } else {
        let theta = theta2.sqrt();
        let half = theta * T::lit(0.5);
        T::one() / theta2 - half.cos() / (half.sin() * T::lit(2.0) * theta)
    };
    let k = hat(sigma);
    let kw = k * omega;
    omega + kw * T::lit(0.5) + k * kw * c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_jacobian_inv_inverts_the_right_jacobian() {
        // J_r(σ) = I − (1 − cos θ)/θ² hat(σ) + (θ − sin θ)/θ³ hat(σ)²
        for sigma in [
            Vector3::new(0.3, -0.2, 0.9_f64),
            Vector3::new(1e-5, 2e-5, 0.0),
        ] {
            let t = sigma.norm();
            let k = hat(&sigma);
            let jr = nalgebra::Matrix3::identity() - k * (2.0 * (t / 2.0).sin().powi(2) / (t * t))
                + k * k * ((t - t.sin()) / (t * t * t));
            let w = Vector3::new(0.7, 0.1, -0.4);
            assert!((jr * right_jacobian_inv(&sigma, &w) - w).norm() < 1e-12);
        }
    }
}
