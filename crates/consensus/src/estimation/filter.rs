//! The filters that build the regression `z = φᵀη` from measured field values without
//! differentiating anything (4.7), (4.10).
//!
//! Each agent passes its static regressor `ψ(θ)` and its measured signal `g(θ, y)` (see
//! [`Parametrization`]) through the same first-order filters: the low-pass
//! `a/(s + a)`, with state `w`, `ẇ = a(u − w)`, and the high-pass
//! `s/(s + a) u = u − w`:
//! ```text
//! φ = s/(s+a) ψ = ψ − w_ψ,      z = s/(s+a) g = g − w_g,      a > 0 [1/s]
//! ```
//! Since `g − ψᵀη` is a constant `c`, the residual `r = w_g − w_ψᵀη` obeys
//! `ṙ = a(c − r)`; started at the first sample (`w_ψ(0) = ψ(θ(0))`, `w_g(0) = g(0)`,
//! [`FilterState::start`]) it is `r ≡ c`, so **`z = φᵀη` holds exactly from `t = 0`**
//! (any other start adds the transient `(c − r(0)) e^{−at}`). The same holds at every
//! sample of the discretization below, whose recursion is linear and exact for a
//! constant input.
//!
//! In continuous time the states `w` are integrated alongside the plant (they are part
//! of the estimate of [`Filtered`](super::Filtered), with the rate
//! [`FilterState::rate`]). For a sampled sensor, [`DiscreteFilter`] is the exact
//! discretization for a step `h`, and [`SampledRegressor`] runs it.

use formation_law::{Manifold, Real, VectorSpace};
use nalgebra::SVector;

use super::error::{FilterError, to_f64};
use super::parametrization::Parametrization;
use super::regression::Regression;

/// The filter pole `a > 0` \[1/s\] of `s/(s + a)` and `a/(s + a)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterPole<T> {
    pole: T,
}

impl<T: Real> FilterPole<T> {
    /// The pole `a` \[1/s\].
    ///
    /// # Errors
    /// [`FilterError::NotPositive`] unless `a` is finite and positive.
    pub fn try_new(pole: T) -> Result<Self, FilterError> {
        if pole.is_finite() && pole > T::zero() {
            Ok(Self { pole })
        } else {
            Err(FilterError::NotPositive {
                name: "pole",
                value: to_f64(pole),
            })
        }
    }

    /// `a` \[1/s\].
    pub fn pole(&self) -> T {
        self.pole
    }
}

/// The low-pass states of one agent's filters: `w_ψ` (of the regressor) and `w_g` (of
/// the measured signal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterState<T: Real, const P: usize> {
    /// `w_ψ`.
    pub regressor: SVector<T, P>,
    /// `w_g` \[u\].
    pub measurement: T,
}

impl<T: Real, const P: usize> Default for FilterState<T, P> {
    fn default() -> Self {
        Self {
            regressor: SVector::zeros(),
            measurement: T::zero(),
        }
    }
}

impl<T: Real, const P: usize> FilterState<T, P> {
    /// The states at the first sample `(ψ₀, g₀)`: `φ(0) = 0`, `z(0) = 0`, and
    /// `z = φᵀη` exactly from then on.
    pub fn start(regressor: SVector<T, P>, measurement: T) -> Self {
        Self {
            regressor,
            measurement,
        }
    }

    /// The states at the first position `θ₀` \[m\] and field value `y₀` \[u\].
    pub fn start_at<Q, const N: usize>(q: &Q, position: &SVector<T, N>, value: T) -> Self
    where
        Q: Parametrization<T, N, P>,
    {
        Self::start(q.regressor(position), q.measurement(position, value))
    }

    /// The high-pass outputs `φ = ψ − w_ψ`, `z = g − w_g`.
    #[inline]
    pub fn regression(&self, regressor: &SVector<T, P>, measurement: T) -> Regression<T, P> {
        Regression {
            regressor: regressor - self.regressor,
            measurement: measurement - self.measurement,
        }
    }

    /// `ẇ = a(u − w)` for both states, from the high-pass outputs of
    /// [`FilterState::regression`] (`ẇ = a φ`, `ẇ_g = a z`).
    #[inline]
    pub fn rate(pole: &FilterPole<T>, outputs: &Regression<T, P>) -> Self {
        Self {
            regressor: outputs.regressor * pole.pole,
            measurement: outputs.measurement * pole.pole,
        }
    }
}

impl<T: Real, const P: usize> VectorSpace<T> for FilterState<T, P> {
    #[inline]
    fn zeros() -> Self {
        Self::default()
    }
    #[inline]
    fn add(&self, other: &Self) -> Self {
        Self {
            regressor: self.regressor + other.regressor,
            measurement: self.measurement + other.measurement,
        }
    }
    #[inline]
    fn scale(&self, a: T) -> Self {
        Self {
            regressor: self.regressor * a,
            measurement: self.measurement * a,
        }
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.measurement.is_finite() && self.regressor.iter().all(T::is_finite)
    }
}

impl<T: Real, const P: usize> Manifold<T> for FilterState<T, P> {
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

/// The exact discretization of the low-pass `ẇ = a(u − w)` for the step `h` \[s\],
/// with the input linear between samples (first-order hold):
/// ```text
/// w_{k+1} = e^{−ah} w_k + (1 − e^{−ah} − c) u_k + c u_{k+1},   c = 1 − (1 − e^{−ah})/(ah)
/// ```
/// (`∫₀ʰ a e^{−a(h−s)} (u_k + (u_{k+1} − u_k)s/h) ds`). For a constant input it is
/// the zero-order hold; as `ah → 0`, `c → ah/2` and the step becomes the trapezoidal
/// rule. The high-pass output is `u_k − w_k`.
///
/// # Examples
/// A ramp `u = t` is filtered exactly: `w(t) = t − (1 − e^{−at})/a` from `w(0) = 0`.
/// ```
/// use formation_consensus::estimation::{DiscreteFilter, FilterPole};
/// let a = 2.0_f64;
/// let f = DiscreteFilter::try_new(FilterPole::try_new(a)?, 0.1)?;
/// let mut w = 0.0;
/// for k in 0..50 {
///     w = f.step(w, f64::from(k) * 0.1, f64::from(k + 1) * 0.1);
/// }
/// assert!((w - (5.0 - (1.0 - (-a * 5.0).exp()) / a)).abs() < 1e-14);
/// # Ok::<(), formation_consensus::estimation::FilterError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteFilter<T> {
    decay: T,
    previous: T,
    next: T,
}

impl<T: Real> DiscreteFilter<T> {
    /// The discretization of the pole `a` for the step `h` \[s\].
    ///
    /// # Errors
    /// [`FilterError::NotPositive`] unless `h` is finite and positive.
    pub fn try_new(pole: FilterPole<T>, step: T) -> Result<Self, FilterError> {
        if !(step.is_finite() && step > T::zero()) {
            return Err(FilterError::NotPositive {
                name: "step",
                value: to_f64(step),
            });
        }
        let x = pole.pole * step;
        // 1 − e^{−x} without cancellation, and c by its series where 1 − (1 − e^{−x})/x
        // would cancel.
        let gain = -(-x).exp_m1();
        let next = if x < T::lit(1e-3) {
            x * (T::lit(0.5) - x * (T::one() / T::lit(6.0) - x / T::lit(24.0)))
        } else {
            T::one() - gain / x
        };
        Ok(Self {
            decay: T::one() - gain,
            previous: gain - next,
            next,
        })
    }

    /// `e^{−ah}`.
    pub fn decay(&self) -> T {
        self.decay
    }

    /// One step of the low-pass from `w_k` with the inputs `u_k`, `u_{k+1}`.
    #[inline]
    pub fn step<V: VectorSpace<T>>(&self, state: V, previous: V, next: V) -> V {
        state
            .scale(self.decay)
            .add(&previous.scale(self.previous))
            .add(&next.scale(self.next))
    }
}

/// One agent's sampled regressor filter: feeds the samples `(θₖ, yₖ)` taken every `h`
/// through [`DiscreteFilter`] and returns the regression `(φₖ, zₖ)`.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{
///     DiscreteFilter, FilterPole, Full, Parametrization, QuadraticField, SampledRegressor,
/// };
/// use nalgebra::{Matrix2, Vector2};
/// let field = QuadraticField::try_new(Matrix2::new(2.0, 0.5, 0.5, 1.0), Vector2::new(1.0, -1.0), 3.0)?;
/// let eta = Full::<2>.parameters(&field)?;
/// let filter = DiscreteFilter::try_new(FilterPole::try_new(1.0)?, 0.01)?;
/// let path = |t: f64| Vector2::new(t.cos(), 0.5 * (2.0 * t).sin());
/// let mut sensor = SampledRegressor::start(Full::<2>, filter, &path(0.0), field.value(&path(0.0)));
/// for k in 1..=300 {
///     let p = path(f64::from(k) * 0.01);
///     let r = sensor.update(&p, field.value(&p));
///     assert!(r.error(&eta).abs() < 1e-12); // z = φᵀη at every sample
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampledRegressor<T: Real, Q, const N: usize, const P: usize> {
    parametrization: Q,
    filter: DiscreteFilter<T>,
    state: FilterState<T, P>,
    last: FilterState<T, P>,
}

impl<T: Real, Q, const N: usize, const P: usize> SampledRegressor<T, Q, N, P>
where
    Q: Parametrization<T, N, P>,
{
    /// The filter started at the first sample: position `θ₀` \[m\], field value `y₀`
    /// \[u\].
    pub fn start(
        parametrization: Q,
        filter: DiscreteFilter<T>,
        position: &SVector<T, N>,
        value: T,
    ) -> Self {
        let first = FilterState::start_at(&parametrization, position, value);
        Self {
            parametrization,
            filter,
            state: first,
            last: first,
        }
    }

    /// Takes the next sample `(θₖ, yₖ)` and returns `(φₖ, zₖ)`.
    #[inline]
    pub fn update(&mut self, position: &SVector<T, N>, value: T) -> Regression<T, P> {
        let input = FilterState::start_at(&self.parametrization, position, value);
        self.state = self.filter.step(self.state, self.last, input);
        self.last = input;
        self.regression()
    }

    /// The current `(φₖ, zₖ)`.
    #[inline]
    pub fn regression(&self) -> Regression<T, P> {
        self.state
            .regression(&self.last.regressor, self.last.measurement)
    }

    /// The low-pass states.
    pub fn state(&self) -> &FilterState<T, P> {
        &self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_poles_and_steps_are_refused() {
        assert!(FilterPole::try_new(0.0_f64).is_err());
        assert!(FilterPole::try_new(f64::NAN).is_err());
        let e = DiscreteFilter::try_new(FilterPole::try_new(1.0_f64).unwrap(), -0.1).unwrap_err();
        assert_eq!(e.to_string(), "step = -0.1, expected a finite value > 0");
    }

    macro_rules! exact_for_ramps {
        ($name:ident, $t:ty, $tol:expr) => {
            #[test]
            fn $name() {
                // A ramp u = 1 + 3t from w(0) = 0:
                // w(t) = (1 − e^{−at}) + 3(t − (1 − e^{−at})/a).
                for (a, h) in [(0.5, 0.2), (2.0, 0.01), (1e-3, 0.1), (50.0, 0.1)] {
                    let a: $t = a;
                    let h: $t = h;
                    let f = DiscreteFilter::try_new(FilterPole::try_new(a).unwrap(), h).unwrap();
                    let u = |t: $t| 1.0 + 3.0 * t;
                    let mut w: $t = 0.0;
                    for k in 0..40_u8 {
                        w = f.step(w, u(<$t>::from(k) * h), u(<$t>::from(k + 1) * h));
                    }
                    // the exact value in f64, written without cancellation for small a
                    let (a, t) = (f64::from(a), 40.0 * f64::from(h));
                    let g = -(-a * t).exp_m1();
                    let exact = g + 3.0 * (t - g / a);
                    let err = (f64::from(w) - exact).abs();
                    assert!(err < $tol * (1.0 + exact.abs()), "a = {a}: {w} vs {exact}");
                }
            }
        };
    }
    exact_for_ramps!(discrete_filter_is_exact_for_ramps_f64, f64, 1e-12);
    exact_for_ramps!(discrete_filter_is_exact_for_ramps_f32, f32, 2e-4);
}
