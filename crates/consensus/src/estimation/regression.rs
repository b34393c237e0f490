//! What every estimator reads, and what its observer knows.

use formation_law::{Figures, Real};
use nalgebra::SVector;

use super::error::{RegressionError, to_f64};

/// One agent's regression sample: the filtered regressor `φ` and the filtered
/// measurement `z`, with `z = φᵀη` for the true parameters `η` (4.10).
///
/// The estimators read it as their `Input`: it is what an agent measures of the field
/// (through the filters of [`FilterState`](super::FilterState) or [`SampledRegressor`](super::SampledRegressor), or directly when the regressor is known).
///
/// # Examples
/// ```
/// use formation_consensus::estimation::Regression;
/// use nalgebra::Vector2;
/// let r = Regression::exact(Vector2::new(1.0, 2.0), &Vector2::new(0.5, -1.0));
/// assert_eq!(r.measurement, -1.5);
/// assert_eq!(r.error(&Vector2::new(0.5, -1.0)), 0.0);
/// assert!(Regression::try_new(Vector2::new(f64::NAN, 0.0), 1.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Regression<T: Real, const P: usize> {
    /// The regressor `φ`.
    pub regressor: SVector<T, P>,
    /// The measurement `z` \[u\].
    pub measurement: T,
}

impl<T: Real, const P: usize> Default for Regression<T, P> {
    fn default() -> Self {
        Self {
            regressor: SVector::zeros(),
            measurement: T::zero(),
        }
    }
}

impl<T: Real, const P: usize> Regression<T, P> {
    /// A sample, checked.
    ///
    /// # Errors
    /// [`RegressionError::RegressorNotFinite`] or
    /// [`RegressionError::MeasurementNotFinite`] for a NaN or infinite value.
    pub fn try_new(regressor: SVector<T, P>, measurement: T) -> Result<Self, RegressionError> {
        if let Some((index, &v)) = regressor.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(RegressionError::RegressorNotFinite {
                index,
                value: to_f64(v),
            });
        }
        if !measurement.is_finite() {
            return Err(RegressionError::MeasurementNotFinite {
                value: to_f64(measurement),
            });
        }
        Ok(Self {
            regressor,
            measurement,
        })
    }

    /// The noise-free sample `z = φᵀη` of the parameters `η`.
    pub fn exact(regressor: SVector<T, P>, parameters: &SVector<T, P>) -> Self {
        Self {
            regressor,
            measurement: regressor.dot(parameters),
        }
    }

    /// The prediction error `ε = φᵀη̂ − z` of the estimate `η̂` (`= φᵀη̃` with
    /// `η̃ = η̂ − η`).
    #[inline]
    pub fn error(&self, estimate: &SVector<T, P>) -> T {
        self.regressor.dot(estimate) - self.measurement
    }
}

/// What an observer knows of one agent: its estimates and the true parameters `η`
/// (the observer's global view; no law reads `truth`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observed<T: Real, const P: usize, E = SVector<T, P>> {
    /// The agent's estimate state.
    pub estimate: E,
    /// The true parameters `η` at this time.
    pub truth: SVector<T, P>,
}

/// Running sums of an estimator certificate: the Lyapunov sum and the disagreement
/// `Σᵢ Σⱼ aᵢⱼ ‖η̂ᵢ − η̂ⱼ‖²` (each edge counted twice).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EstimationSums<T> {
    /// `Σᵢ η̃ᵢᵀ W η̃ᵢ` (`W = I` or `Γ⁻¹`).
    pub error: T,
    /// `Σᵢ Σⱼ aᵢⱼ ‖η̂ᵢ − η̂ⱼ‖²`.
    pub disagreement: T,
}

impl<T: Real> EstimationSums<T> {
    /// `V = ½ Σᵢ η̃ᵢᵀ W η̃ᵢ` and the disagreement.
    pub(crate) fn figures(&self) -> Figures<T> {
        Figures {
            lyapunov: self.error * T::lit(0.5),
            disagreement: self.disagreement,
        }
    }

    /// Adds `Σⱼ aᵢⱼ ‖η̂ᵢ − η̂ⱼ‖²` of one agent.
    pub(crate) fn add_disagreement<'a, const P: usize, I>(
        &mut self,
        own: &SVector<T, P>,
        neighbours: I,
    ) where
        I: Iterator<Item = (T, &'a SVector<T, P>)>,
        T: 'a,
    {
        for (a, other) in neighbours {
            self.disagreement += a * (own - other).norm_squared();
        }
    }
}

/// `Σⱼ aᵢⱼ (xᵢ − xⱼ)` over the neighbour messages: agent `i`'s row of `(L ⊗ I) x`.
#[inline]
pub(crate) fn laplacian_row<T: Real, const P: usize>(
    own: &SVector<T, P>,
    neighbours: &[formation_law::Neighbor<T, SVector<T, P>>],
) -> SVector<T, P> {
    let mut sum = SVector::<T, P>::zeros();
    for n in neighbours {
        sum += (own - n.message) * n.weight;
    }
    sum
}
