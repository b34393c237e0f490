//! One integrator for every plant: the classical fourth-order Runge–Kutta method on
//! vector spaces, the Runge–Kutta–Munthe-Kaas method (RKMK4) through the retraction on
//! manifolds such as SO(3).
//!
//! The state moves as `x₀ ⊕ σ` ([`Manifold::retract`]) with the classical RK4 tableau
//! applied to `σ̇ = dexp⁻¹_σ(f(x₀ ⊕ σ))` ([`Manifold::dexp_inv`]): on a vector space
//! that is RK4 itself; on a Lie group the state stays on the group to rounding whatever
//! the step, and the global error is `O(h⁴)`. After the step [`Manifold::normalize`]
//! picks the kept representative (a unit quaternion renormalized, an angle wrapped).
//!
//! # NaN policy
//! NaN in the state, the step or the right-hand side propagates to the result
//! ([`Manifold::is_finite`] tells); nothing panics.

use crate::{AgentLaw, Manifold, Neighbor, Output, Plant, Real, VectorSpace};

/// One step of RK4 (RKMK4 on a group) of `ẋ = f(t, x)` from `x0` at time `t` over `h`
/// \[s\]; four evaluations of `f`.
///
/// The stages are `Kᵢ = dexp⁻¹_{σᵢ}(f(tᵢ, x₀ ⊕ σᵢ))` with `σ₁ = 0` (so `K₁ = f(t, x₀)`),
/// `σ₂ = σ₃' = (h/2)K₁`, `σ₃ = (h/2)K₂`, `σ₄ = hK₃`, and the step is
/// `x₀ ⊕ (K₁ + 2(K₂ + K₃) + K₄)·h/6`.
///
/// # Examples
/// A harmonic oscillator on `ℝ²`, one period:
/// ```
/// use formation_law::integrator::rk4;
/// use nalgebra::Vector2;
/// let mut x = Vector2::new(1.0, 0.0_f64);
/// let h = 2.0 * core::f64::consts::PI / 1000.0;
/// for n in 0..1000 {
///     x = rk4(&x, f64::from(n) * h, h, |_, x| Vector2::new(x.y, -x.x));
/// }
/// assert!((x - Vector2::new(1.0, 0.0)).norm() < 1e-10);
/// ```
/// A rigid body spinning about `z` at 1 rad/s, as a unit quaternion:
/// ```
/// use formation_law::integrator::rk4;
/// use nalgebra::{UnitQuaternion, Vector3};
/// let mut q = UnitQuaternion::identity();
/// for n in 0..1000 {
///     q = rk4(&q, f64::from(n) * 1e-3, 1e-3, |_, _| Vector3::z());
/// }
/// assert!((q.angle() - 1.0).abs() < 1e-12);
/// ```
#[inline]
pub fn rk4<T, X, F>(x0: &X, t: T, h: T, mut f: F) -> X
where
    T: Real,
    X: Manifold<T>,
    F: FnMut(T, &X) -> X::Tangent,
{
    rk4_with(x0, t, h, |t, x| (f(t, x), ())).0
}

/// [`rk4`] for a right-hand side that also returns something of its own at each stage
/// (the command a law computed there, say): returns the new state and what the first
/// stage, at `(t, x0)`, returned.
#[inline]
pub fn rk4_with<T, X, S, F>(x0: &X, t: T, h: T, mut f: F) -> (X, S)
where
    T: Real,
    X: Manifold<T>,
    F: FnMut(T, &X) -> (X::Tangent, S),
{
    let half = h * T::lit(0.5);
    let sixth = h / T::lit(6.0);
    let th = t + half;
    let (k1, first) = f(t, x0);
    let s2 = k1.scale(half);
    let k2 = X::dexp_inv(&s2, &f(th, &x0.retract(&s2)).0);
    let s3 = k2.scale(half);
    let k3 = X::dexp_inv(&s3, &f(th, &x0.retract(&s3)).0);
    let s4 = k3.scale(h);
    let k4 = X::dexp_inv(&s4, &f(t + h, &x0.retract(&s4)).0);
    let sigma = k1
        .add(&k2.add(&k3).scale(T::lit(2.0)))
        .add(&k4)
        .scale(sixth);
    (x0.retract(&sigma).normalize(), first)
}

/// What one closed-loop step gives back: the new plant state and estimates, and the
/// law's output at the start of the step (what a vehicle applied then).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedLoopStep<X, E, C> {
    /// The plant state at `t + h`.
    pub state: X,
    /// The estimates at `t + h`, after [`AgentLaw::constrain`].
    pub estimate: E,
    /// The law's output at `t`.
    pub first: Output<C, E>,
}

/// One RK4 / RKMK4 step of a plant under a per-agent law, with the neighbours' messages
/// held over the step (zero-order hold: what a vehicle that hears its neighbours once
/// per step sees), the estimates integrated alongside the plant.
///
/// `measure` turns the plant state into what the law measures; `input(t)` is the law's
/// exogenous input at stage time `t`; `actuate(t, command)` turns the command into the
/// plant's input (adding a disturbance, for example).
///
/// # Examples
/// A single integrator `ẋ = u` under `u = −(x − xⱼ)` towards a neighbour held at 1:
/// ```
/// use formation_law::integrator::closed_loop_step;
/// use formation_law::{AgentLaw, Neighbor, Output, Plant};
///
/// struct Integrator;
/// impl Plant<f64> for Integrator {
///     type State = f64;
///     type Input = f64;
///     fn derivative(&self, _t: f64, _x: &f64, u: &f64) -> f64 { *u }
/// }
/// struct Follow;
/// impl AgentLaw<f64> for Follow {
///     type State = f64;
///     type Input = ();
///     type Estimate = ();
///     type Message = f64;
///     type Command = f64;
///     fn output(&self, _t: f64, x: &f64, _: &(), _: &(), n: &[Neighbor<f64, f64>]) -> Output<f64, ()> {
///         Output { command: n.iter().map(|n| n.weight * (n.message - x)).sum(), estimate_rate: () }
///     }
///     fn broadcast(&self, x: &f64, _: &()) -> f64 { *x }
/// }
/// let heard = [Neighbor { weight: 1.0, message: 1.0 }];
/// let step = closed_loop_step(&Integrator, &Follow, 0.0, 0.1, &0.0, &(), &heard,
///     |x| *x, |_| (), |_, u| *u);
/// assert!((step.state - (1.0 - (-0.1_f64).exp())).abs() < 1e-7);
/// assert_eq!(step.first.command, 1.0);
/// ```
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn closed_loop_step<T, P, L, M, I, A>(
    plant: &P,
    law: &L,
    t: T,
    h: T,
    state: &P::State,
    estimate: &L::Estimate,
    neighbours: &[Neighbor<T, L::Message>],
    measure: M,
    mut input: I,
    actuate: A,
) -> ClosedLoopStep<P::State, L::Estimate, L::Command>
where
    T: Real,
    P: Plant<T>,
    L: AgentLaw<T>,
    L::Estimate: Manifold<T, Tangent = L::Estimate>,
    M: Fn(&P::State) -> L::State,
    I: FnMut(T) -> L::Input,
    A: Fn(T, &L::Command) -> P::Input,
{
    let ((state, mut estimate), first) = rk4_with(
        &(*state, *estimate),
        t,
        h,
        |t, (x, e): &(P::State, L::Estimate)| {
            let out = law.output(t, &measure(x), &input(t), e, neighbours);
            let dx = plant.derivative(t, x, &actuate(t, &out.command));
            ((dx, out.estimate_rate), out)
        },
    );
    law.constrain(&mut estimate);
    ClosedLoopStep {
        state,
        estimate,
        first,
    }
}
