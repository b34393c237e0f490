//! First-order filters: the low-pass `ω/(s + ω)` and the high-pass `s/(s + ω)` of the
//! extremum-seeking loops, in continuous time (a state the integrator moves alongside
//! the plant) and exactly discretized for a step `h` (input held over the step).
//!
//! Both filters keep one state `x`, the low-passed input: `ẋ = ω (u − x)`. The
//! low-pass output is `x`, the high-pass output `u − x`. The thesis writes the same
//! filter with the state `z = x/ω` (4.86):
//! ```text
//! ż = −ω z + u,    y = −ω z + u = s/(s + ω) u
//! ```
//! so its `z` is this module's state divided by the cutoff.
//!
//! A filter that starts *at rest* on its first input (`x(0) = u(0)`, see
//! [`HighPass::at_rest`]) has no start-up transient for a constant input; the
//! high-pass output then starts at zero.
//!
//! Filters act on scalars, vectors and matrices (a Hessian estimate) alike, through
//! [`Signal`].
//!
//! # NaN policy
//! The cutoff and the step are validated when the filter is built; a non-finite input
//! propagates to the state and the output.

use formation_law::Real;

pub use crate::space::Signal;

use crate::ParameterError;
use crate::error::positive;

/// `u − x` in any vector space.
#[inline]
fn difference<T: Real, V: Signal<T>>(u: &V, x: &V) -> V {
    u.plus(&x.times(-T::one()))
}

/// The first-order low-pass filter `ω/(s + ω)` with cutoff `ω` \[rad/s\].
///
/// # Examples
/// The state after one step of the exact discretization equals the continuous
/// solution `u (1 − e^{−ωh})` of a step input:
/// ```
/// use formation_extremum::filter::LowPass;
/// let f = LowPass::try_new(2.0_f64).unwrap();
/// let d = f.discretize(0.1).unwrap();
/// let x = d.step(&0.0, &1.0);
/// assert!((x - (1.0 - (-0.2_f64).exp())).abs() < 1e-16);
/// assert_eq!(f.rate(&0.0, &1.0), 2.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowPass<T> {
    cutoff: T,
}

/// The first-order high-pass filter `s/(s + ω)` with cutoff `ω` \[rad/s\]: the input
/// minus its low-passed part.
///
/// # Examples
/// A constant input is removed once the filter has settled:
/// ```
/// use formation_extremum::filter::HighPass;
/// let f = HighPass::try_new(1.0_f64).unwrap();
/// let x = f.at_rest(&3.0);
/// assert_eq!(f.output(&x, &3.0), 0.0);
/// assert_eq!(f.rate(&x, &3.0), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HighPass<T> {
    cutoff: T,
}

macro_rules! continuous {
    ($ty:ident, $discrete:ident) => {
        impl<T: Real> $ty<T> {
            /// The filter with cutoff `ω > 0` \[rad/s\].
            ///
            /// # Errors
            /// [`ParameterError::NotPositive`] (`cutoff`) unless `ω` is finite and
            /// positive.
            pub fn try_new(cutoff: T) -> Result<Self, ParameterError> {
                Ok(Self {
                    cutoff: positive("cutoff", cutoff)?,
                })
            }

            /// The cutoff `ω` \[rad/s\].
            pub fn cutoff(&self) -> T {
                self.cutoff
            }

            /// The state's rate `ẋ = ω (u − x)` for the input `u`.
            #[inline]
            pub fn rate<V: Signal<T>>(&self, state: &V, input: &V) -> V {
                difference(input, state).times(self.cutoff)
            }

            /// The state of the filter at rest on the input `u` (`x = u`).
            #[inline]
            pub fn at_rest<V: Signal<T>>(&self, input: &V) -> V {
                *input
            }

            /// The filter exactly discretized for the step `h` \[s\], the input held
            /// over the step.
            ///
            /// # Errors
            /// [`ParameterError::NotPositive`] (`step`) unless `h` is finite and
            /// positive.
            pub fn discretize(&self, step: T) -> Result<$discrete<T>, ParameterError> {
                let h = positive("step", step)?;
                // 1 − e^{−ωh} without cancellation for small ωh.
                Ok($discrete {
                    gain: -(-self.cutoff * h).exp_m1(),
                })
            }
        }
    };
}
continuous!(LowPass, DiscreteLowPass);
continuous!(HighPass, DiscreteHighPass);

impl<T: Real> LowPass<T> {
    /// The output: the state.
    #[inline]
    pub fn output<V: Signal<T>>(&self, state: &V) -> V {
        *state
    }
}

impl<T: Real> HighPass<T> {
    /// The output `u − x`.
    #[inline]
    pub fn output<V: Signal<T>>(&self, state: &V, input: &V) -> V {
        difference(input, state)
    }
}

/// [`LowPass`] exactly discretized for a step `h`: `x⁺ = x + (1 − e^{−ωh})(u − x)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteLowPass<T> {
    gain: T,
}

/// [`HighPass`] exactly discretized for a step `h`: the state moves as the
/// [`DiscreteLowPass`]'s, the output is `u − x`.
///
/// # Examples
/// ```
/// use formation_extremum::filter::HighPass;
/// let d = HighPass::try_new(1.0_f64).unwrap().discretize(0.01).unwrap();
/// let (x, y) = d.step(&0.0, &1.0);
/// assert_eq!(y, 1.0); // the output at the start of the step
/// assert!((x - (1.0 - (-0.01_f64).exp())).abs() < 1e-16);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteHighPass<T> {
    gain: T,
}

impl<T: Real> DiscreteLowPass<T> {
    /// `1 − e^{−ωh}`, the fraction of the gap to the input closed in one step.
    pub fn gain(&self) -> T {
        self.gain
    }

    /// The state after one step with the input `u` held over it.
    #[inline]
    pub fn step<V: Signal<T>>(&self, state: &V, input: &V) -> V {
        state.plus(&difference(input, state).times(self.gain))
    }
}

impl<T: Real> DiscreteHighPass<T> {
    /// `1 − e^{−ωh}`, the fraction of the gap to the input closed in one step.
    pub fn gain(&self) -> T {
        self.gain
    }

    /// The state after one step with the input `u` held over it, and the output
    /// `u − x` at the start of the step.
    #[inline]
    pub fn step<V: Signal<T>>(&self, state: &V, input: &V) -> (V, V) {
        let out = difference(input, state);
        (state.plus(&out.times(self.gain)), out)
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the claim
mod tests {
    use super::*;
    use formation_law::integrator::rk4;
    use nalgebra::Vector2;

    macro_rules! filters {
        ($name:ident, $rk:ident, $t:ty, $tol:expr, $rk_tol:expr) => {
            #[test]
            fn $name() {
                // A held input over 100 steps: the discrete filter is the exact solution
                // x(t) = u + (x₀ − u) e^{−ωt} at every step.
                let f = LowPass::<$t>::try_new(3.0).unwrap();
                let h: $t = 0.05;
                let d = f.discretize(h).unwrap();
                let (u, x0) = (Vector2::new(1.0, -2.0), Vector2::new(0.5, 0.5));
                let mut x = x0;
                for k in 1..=100_u8 {
                    x = d.step(&x, &u);
                    let exact = u + (x0 - u) * (-3.0 * h * <$t>::from(k)).exp();
                    assert!((x - exact).amax() < $tol, "step {k}: {x} vs {exact}");
                }
            }

            #[test]
            fn $rk() {
                // RK4 on the continuous rate agrees with the exact step to O(h⁵).
                let f = HighPass::<$t>::try_new(2.0).unwrap();
                let h: $t = 0.01;
                let d = f.discretize(h).unwrap();
                let x = rk4(&0.25, 0.0, h, |_, x: &$t| f.rate(x, &1.0));
                let (y, out) = d.step(&0.25, &1.0);
                // local error (ωh)⁵/5! · 0.75 ≈ 2e-11
                assert!((x - y).abs() < $rk_tol, "{x} vs {y}");
                assert_eq!(out, f.output(&0.25, &1.0));
            }
        };
    }
    filters!(
        discrete_low_pass_is_the_exact_solution_for_a_held_input_f64,
        continuous_high_pass_integrated_matches_its_discretization_f64,
        f64,
        1e-14,
        5e-11
    );
    filters!(
        discrete_low_pass_is_the_exact_solution_for_a_held_input_f32,
        continuous_high_pass_integrated_matches_its_discretization_f32,
        f32,
        2e-6,
        2e-6
    );

    #[test]
    fn bad_cutoffs_and_steps_are_refused_by_name() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(
                HighPass::try_new(bad)
                    .unwrap_err()
                    .to_string()
                    .split(' ')
                    .next(),
                Some("cutoff")
            );
            let e = LowPass::try_new(1.0).unwrap().discretize(bad).unwrap_err();
            assert!(e.to_string().starts_with("step = "), "{e}");
        }
    }

    #[test]
    fn high_pass_passes_a_fast_sine_with_the_first_order_gain_and_phase() {
        // Steady state of s/(s+ω_h) on sin(ωt): gain ω/√(ω² + ω_h²), phase lead atan(ω_h/ω).
        let (wh, w) = (1.0_f64, 10.0_f64);
        let f = HighPass::try_new(wh).unwrap();
        let h = 1e-3;
        let mut x = 0.0;
        let mut peak: f64 = 0.0;
        for k in 0..20_000_u32 {
            let t = f64::from(k) * h;
            x = rk4(&x, t, h, |t, x| f.rate(x, &(w * t).sin()));
            if t > 15.0 {
                peak = peak.max(f.output(&x, &(w * (t + h)).sin()));
            }
        }
        let gain = w / (w * w + wh * wh).sqrt();
        assert!((peak - gain).abs() < 1e-4, "{peak} vs {gain}");
    }
}
