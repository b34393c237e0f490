//! The consensus estimator (4.14): the selfish gradient law plus a consensus term, so
//! that agents share what each one's regressor excites.

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output, Real};
use nalgebra::SVector;

use super::error::{GainError, positive};
use super::regression::{EstimationSums, Observed, Regression, laplacian_row};

/// The distributed consensus estimator of one agent.
///
/// Implements (4.14):
/// ```text
/// η̂̇ᵢ = −γ φᵢ (φᵢᵀη̂ᵢ − zᵢ) + Σⱼ aᵢⱼ (η̂ⱼ − η̂ᵢ),     γ > 0
/// ```
/// so that the errors `η̃ = η̂ − η` of the network obey (4.15)–(4.17)
/// ```text
/// η̃̇ = −(Ψ + L ⊗ I) η̃,     Ψ = blockdiag(γ φᵢφᵢᵀ)
/// ```
/// For constant regressors the error decays as `e^{−λ t}` with
/// `λ = λ_min(Ψ + L ⊗ I)`, positive if and only if every connected component's
/// `Σᵢ φᵢφᵢᵀ` is positive definite (see
/// [`constant_regressor_rate`](crate::estimation::analysis::constant_regressor_rate)):
/// no agent needs to be excited alone. Each agent broadcasts its estimate `η̂ᵢ`.
///
/// Certificate (4.18): `V = ½ Σᵢ ‖η̃ᵢ‖²`,
/// `V̇ = −γ Σᵢ (φᵢᵀη̃ᵢ)² − ½ Σᵢ Σⱼ aᵢⱼ ‖η̃ᵢ − η̃ⱼ‖² ≤ 0` for symmetric weights.
///
/// (4.14) is (4.19) with `Γ = I`, `mᵢ = 1` and the regressor `√γ φᵢ`, so the rate
/// bound of [`RateBound`](crate::estimation::analysis::RateBound) applies to it too.
///
/// # NaN policy
/// A non-finite regression, estimate or message gives a non-finite rate; nothing
/// panics.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{ConsensusEstimator, Regression};
/// use formation_law::{AgentLaw, Neighbor};
/// use nalgebra::Vector2;
/// let law = ConsensusEstimator::<f64, 2>::try_new(1.0)?;
/// let eta = Vector2::new(3.0, 4.0);
/// let r = Regression::exact(Vector2::new(1.0, 0.0), &eta);
/// // a neighbour that already knows the second parameter
/// let heard = [Neighbor { weight: 1.0, message: Vector2::new(0.0, 4.0) }];
/// let rate = law.output(0.0, &(), &r, &Vector2::zeros(), &heard).estimate_rate;
/// assert_eq!(rate, Vector2::new(3.0, 4.0));
/// # Ok::<(), formation_consensus::estimation::GainError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConsensusEstimator<T, const P: usize> {
    gain: T,
}

impl<T: Real, const P: usize> ConsensusEstimator<T, P> {
    /// The estimator with the adaptation gain `γ > 0` (the consensus gain is the
    /// edge weight `aᵢⱼ`).
    ///
    /// # Errors
    /// [`GainError::NotPositive`] unless `γ` is finite and positive.
    pub fn try_new(gain: T) -> Result<Self, GainError> {
        Ok(Self {
            gain: positive("gamma", gain)?,
        })
    }

    /// `γ`.
    pub fn gain(&self) -> T {
        self.gain
    }
}

impl<T: Real, const P: usize> AgentLaw<T> for ConsensusEstimator<T, P> {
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
        let data = input.regressor * (self.gain * input.error(estimate));
        Output {
            command: (),
            estimate_rate: -(data + laplacian_row(estimate, neighbours)),
        }
    }

    #[inline]
    fn broadcast(&self, _own: &(), estimate: &SVector<T, P>) -> SVector<T, P> {
        *estimate
    }
}

impl<T: Real, const P: usize> Certificate<T> for ConsensusEstimator<T, P> {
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
        sums.error += (own.estimate - own.truth).norm_squared();
        sums.add_disagreement(&own.estimate, neighbours.map(|(a, o)| (a, &o.estimate)));
    }

    fn figures(&self, sums: &EstimationSums<T>) -> Figures<T> {
        sums.figures()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn bad_gains_are_refused_with_their_value() {
        let e = ConsensusEstimator::<f64, 2>::try_new(-1.0).unwrap_err();
        assert_eq!(
            e,
            GainError::NotPositive {
                gain: "gamma",
                value: -1.0
            }
        );
    }

    #[test]
    fn the_rate_is_the_negative_gradient_of_the_network_potential() {
        // −∂/∂η̂ᵢ [½γ(φᵀη̂ᵢ − z)² + ½Σⱼ aᵢⱼ‖η̂ᵢ − η̂ⱼ‖²] at a random point.
        let law = ConsensusEstimator::<f64, 2>::try_new(0.7).unwrap();
        let r = Regression::exact(Vector2::new(0.3, -1.2), &Vector2::new(1.0, 2.0));
        let est = Vector2::new(-0.4, 0.9);
        let heard = [
            Neighbor {
                weight: 2.0,
                message: Vector2::new(1.0, 1.0),
            },
            Neighbor {
                weight: 0.5,
                message: Vector2::new(-3.0, 0.0),
            },
        ];
        let potential = |e: Vector2<f64>| {
            0.5 * 0.7 * r.error(&e).powi(2)
                + heard
                    .iter()
                    .map(|n| 0.5 * n.weight * (e - n.message).norm_squared())
                    .sum::<f64>()
        };
        let rate = law.output(0.0, &(), &r, &est, &heard).estimate_rate;
        for k in 0..2 {
            let d = Vector2::ith(k, 1e-6);
            let g = (potential(est + d) - potential(est - d)) / 2e-6;
            assert!((rate[k] + g).abs() < 1e-8, "{k}: {} vs {}", rate[k], -g);
        }
    }
}
