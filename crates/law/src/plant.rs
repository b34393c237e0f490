//! What moves: a plant's state, its input and its dynamics.

use crate::Manifold;

/// A plant `ẋ = f(t, x, u)` on a [`Manifold`]: a rigid body on SO(3) × ℝ³, a point in
/// ℝ³, a unicycle on ℝ² × S¹, a linear system on ℝⁿ.
///
/// The derivative is expressed in the tangent space the manifold's retraction uses (body
/// axes for an attitude: `q̇ = ½ q ⊗ Ω` has the tangent `Ω`).
///
/// # Examples
/// ```
/// use formation_law::{Plant, integrator::rk4};
/// use nalgebra::Vector3;
/// /// `ẋ = u`.
/// struct Point;
/// impl Plant<f64> for Point {
///     type State = Vector3<f64>;
///     type Input = Vector3<f64>;
///     fn derivative(&self, _t: f64, _x: &Vector3<f64>, u: &Vector3<f64>) -> Vector3<f64> { *u }
/// }
/// let x = rk4(&Vector3::zeros(), 0.0, 0.5, |t, x| Point.derivative(t, x, &Vector3::x()));
/// assert_eq!(x, Vector3::new(0.5, 0.0, 0.0));
/// ```
pub trait Plant<T> {
    /// The state.
    type State: Manifold<T>;
    /// What drives it: a torque, a velocity, a turning rate.
    type Input;

    /// `ẋ` at time `t` \[s\] under `input`, in the tangent space of the state.
    fn derivative(
        &self,
        t: T,
        state: &Self::State,
        input: &Self::Input,
    ) -> <Self::State as Manifold<T>>::Tangent;
}
