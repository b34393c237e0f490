//! The normalized consensus estimator (4.19) with a gain matrix `Γ`.

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output, Real};
use nalgebra::{SMatrix, SVector};

use super::error::{GainError, non_negative, positive, positive_definite};
use super::regression::{EstimationSums, Observed, Regression, laplacian_row};

/// The normalized consensus estimator of one agent.
///
/// Implements (4.19):
/// ```text
/// η̂̇ᵢ = −Γ [ φᵢ (φᵢᵀη̂ᵢ − zᵢ) / mᵢ² + Σⱼ aᵢⱼ (η̂ᵢ − η̂ⱼ) ],    mᵢ² = 1 + κ φᵢᵀφᵢ
/// ```
/// with `Γ` symmetric positive definite and the normalization gain `κ ≥ 0` (`κ = 0`:
/// no normalization). The errors obey `η̃̇ = −(I ⊗ Γ)(Ψₘ + L ⊗ I) η̃` with
/// `Ψₘ = blockdiag(φᵢφᵢᵀ/mᵢ²)`. Each agent broadcasts `η̂ᵢ`.
///
/// Certificate (4.20)–(4.21): `V = ½ Σᵢ η̃ᵢᵀ Γ⁻¹ η̃ᵢ`,
/// `V̇ = −Σᵢ (φᵢᵀη̃ᵢ)²/mᵢ² − ½ Σᵢ Σⱼ aᵢⱼ ‖η̃ᵢ − η̃ⱼ‖² ≤ 0` (for the `Γ` every agent
/// shares). Theorem 4.1 turns this into the guaranteed rate of
/// [`RateBound`](crate::estimation::analysis::RateBound) under the collective PE
/// condition (4.22).
///
/// # Misprints
/// * The thesis uses `mᵢ ≥ 1` and `mᵢ² ≤ m'` without defining `mᵢ`; the standard
///   normalization `mᵢ² = 1 + κφᵢᵀφᵢ` is adopted, so `m' = 1 + κβ²` for
///   `‖φᵢ‖ ≤ β` ([`NormalizedConsensus::normalization_bound`]).
/// * (4.35) and (4.39) drop the `Γ` in front of the consensus term of (4.19); the
///   bound of [`RateBound`](crate::estimation::analysis::RateBound) keeps it.
///
/// # NaN policy
/// A non-finite regression, estimate or message gives a non-finite rate; nothing
/// panics.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{NormalizedConsensus, Regression};
/// use formation_law::AgentLaw;
/// use nalgebra::{Matrix2, Vector2};
/// let law = NormalizedConsensus::try_new(Matrix2::new(2.0, 0.0, 0.0, 1.0), 1.0)?;
/// let r = Regression::exact(Vector2::new(1.0, 0.0), &Vector2::new(3.0, 4.0));
/// // m² = 2, ε = −3: η̂̇ = −Γ φ ε / m² = (3, 0)
/// let rate = law.output(0.0, &(), &r, &Vector2::zeros(), &[]).estimate_rate;
/// assert_eq!(rate, Vector2::new(3.0, 0.0));
/// # Ok::<(), formation_consensus::estimation::GainError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalizedConsensus<T: Real, const P: usize> {
    gain: SMatrix<T, P, P>,
    inverse: SMatrix<T, P, P>,
    normalization: T,
}

impl<T: Real, const P: usize> NormalizedConsensus<T, P> {
    /// The estimator with the gain matrix `Γ` (symmetric positive definite) and the
    /// normalization gain `κ ≥ 0`.
    ///
    /// # Errors
    /// [`GainError::NotFinite`], [`GainError::NotSymmetric`] or
    /// [`GainError::NotPositiveDefinite`] for `Γ` (`"gamma"`);
    /// [`GainError::Negative`] for `κ` (`"kappa"`).
    pub fn try_new(gain: SMatrix<T, P, P>, normalization: T) -> Result<Self, GainError> {
        let (gain, inverse) = positive_definite("gamma", &gain)?;
        Ok(Self {
            gain,
            inverse,
            normalization: non_negative("kappa", normalization)?,
        })
    }

    /// The estimator with `Γ = γ I`.
    ///
    /// # Errors
    /// [`GainError::NotPositive`] for `γ`, [`GainError::Negative`] for `κ`.
    pub fn with_scalar_gain(gain: T, normalization: T) -> Result<Self, GainError> {
        let g = positive("gamma", gain)?;
        Self::try_new(SMatrix::identity() * g, normalization)
    }

    /// `Γ`.
    pub fn gain(&self) -> &SMatrix<T, P, P> {
        &self.gain
    }

    /// `κ`.
    pub fn normalization(&self) -> T {
        self.normalization
    }

    /// `m' = 1 + κβ²`, the bound on `mᵢ²` for regressors with `‖φᵢ‖ ≤ β`.
    pub fn normalization_bound(&self, beta: T) -> T {
        T::one() + self.normalization * beta * beta
    }
}

impl<T: Real, const P: usize> AgentLaw<T> for NormalizedConsensus<T, P> {
    type State = ();
    type Input = Regression<T, P>;
    type Estimate = SVector<T, P>;
    type Message = SVector<T, P>;
    type Command = ();

    #[inline]
    fn output(
        &self,
        _t: T,
        _own: &(),
        input: &Regression<T, P>,
        estimate: &SVector<T, P>,
        neighbours: &[Neighbor<T, SVector<T, P>>],
    ) -> Output<(), SVector<T, P>> {
        let phi = &input.regressor;
        let m2 = T::one() + self.normalization * phi.norm_squared();
        let data = phi * (input.error(estimate) / m2);
        Output {
            command: (),
            estimate_rate: -(self.gain * (data + laplacian_row(estimate, neighbours))),
        }
    }

    #[inline]
    fn broadcast(&self, _own: &(), estimate: &SVector<T, P>) -> SVector<T, P> {
        *estimate
    }
}

impl<T: Real, const P: usize> Certificate<T> for NormalizedConsensus<T, P> {
    type Agent = Observed<T, P>;
    type Sums = EstimationSums<T>;

    fn accumulate<'a, I>(
        &self,
        sums: &mut EstimationSums<T>,
        own: &'a Observed<T, P>,
        neighbours: I,
    ) where
        I: Iterator<Item = (T, &'a Observed<T, P>)> + Clone,
    {
        let e = own.estimate - own.truth;
        sums.error += e.dot(&(self.inverse * e));
        sums.add_disagreement(&own.estimate, neighbours.map(|(a, o)| (a, &o.estimate)));
    }

    fn figures(&self, sums: &EstimationSums<T>) -> Figures<T> {
        sums.figures()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn bad_gain_matrices_are_refused_naming_the_entry() {
        let e = NormalizedConsensus::try_new(Matrix2::new(1.0, 0.2, 0.3, 1.0), 0.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "gamma is not symmetric: gamma[0][1] = 0.2 but gamma[1][0] = 0.3"
        );
        let e = NormalizedConsensus::try_new(Matrix2::new(1.0, 2.0, 2.0, 1.0), 0.0).unwrap_err();
        assert_eq!(
            e,
            GainError::NotPositiveDefinite {
                gain: "gamma",
                pivot: 1,
                value: -3.0
            }
        );
        let e =
            NormalizedConsensus::try_new(Matrix2::new(1.0, 0.0, 0.0, f64::NAN), 0.0).unwrap_err();
        assert!(matches!(e, GainError::NotFinite { row: 1, col: 1, .. }));
        let e = NormalizedConsensus::<f32, 2>::with_scalar_gain(1.0, -0.5).unwrap_err();
        assert_eq!(e.to_string(), "kappa = -0.5, expected a finite value ≥ 0");
    }

    #[test]
    fn certificate_weights_the_error_by_the_inverse_gain() {
        let law =
            NormalizedConsensus::try_new(Matrix2::<f64>::new(2.0, 0.0, 0.0, 4.0), 0.0).unwrap();
        let o = Observed {
            estimate: Vector2::new(1.0, 1.0),
            truth: Vector2::zeros(),
        };
        let mut sums = EstimationSums::default();
        law.accumulate(&mut sums, &o, core::iter::empty());
        assert!((law.figures(&sums).lyapunov - 0.5 * (0.5 + 0.25)).abs() < 1e-15);
    }
}
