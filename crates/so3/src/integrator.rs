//! Lie-group integrators for the kinematics `Ṙ = R hat(Ω)` (3.5), alone or coupled to
//! rate dynamics such as (3.4).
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

use crate::{Real, SO3, hat};

/// One Lie–Euler (exponential) step of `Ṙ = R hat(Ω)` with `Ω` [rad/s] held constant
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

/// One fourth-order Runge–Kutta–Munthe-Kaas (RKMK4) step of the coupled system
///
/// ```text
/// Ṙ = R hat(Ω),   Ω̇ = f(t, R, Ω)
/// ```
///
/// from `(r, omega)` at time `t` \[s\] over `h` \[s\]; `omega_dot` evaluates `f` (for
/// example [`crate::dynamics::angular_acceleration`] with a control torque). The
/// attitude is written `R = R_n exp(σ)`, the classical RK4 tableau is applied to
/// `σ̇ = dexp⁻¹_σ(Ω)` (the inverse right Jacobian of SO(3), in closed form) and `Ω`, and
/// `R_{n+1} = R_n exp(σ_{n+1})`. Four evaluations of `f` per step; global error `O(h⁴)`.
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
    let half = h * T::lit(0.5);
    let sixth = h / T::lit(6.0);
    let two = T::lit(2.0);

    let ks1 = *omega;
    let kw1 = omega_dot(t, r, omega);

    let s2 = ks1 * half;
    let w2 = omega + kw1 * half;
    let r2 = *r * SO3::exp(&s2);
    let ks2 = dexp_inv(&s2, &w2);
    let kw2 = omega_dot(t + half, &r2, &w2);

    let s3 = ks2 * half;
    let w3 = omega + kw2 * half;
    let r3 = *r * SO3::exp(&s3);
    let ks3 = dexp_inv(&s3, &w3);
    let kw3 = omega_dot(t + half, &r3, &w3);

    let s4 = ks3 * h;
    let w4 = omega + kw3 * h;
    let r4 = *r * SO3::exp(&s4);
    let ks4 = dexp_inv(&s4, &w4);
    let kw4 = omega_dot(t + h, &r4, &w4);

    let sigma = (ks1 + (ks2 + ks3) * two + ks4) * sixth;
    let omega_next = omega + (kw1 + (kw2 + kw3) * two + kw4) * sixth;
    ((*r * SO3::exp(&sigma)).renormalize(), omega_next)
}

/// `J_r(σ)⁻¹ ω`, the inverse right Jacobian of SO(3):
/// `ω + ½ σ×ω + c(θ) σ×(σ×ω)`, `c = 1/θ² − cot(θ/2)/(2θ)`, `θ = ‖σ‖ < 2π`.
fn dexp_inv<T: Real>(sigma: &Vector3<T>, omega: &Vector3<T>) -> Vector3<T> {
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
    fn dexp_inv_inverts_the_right_jacobian() {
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
            assert!((jr * dexp_inv(&sigma, &w) - w).norm() < 1e-12);
        }
    }
}
