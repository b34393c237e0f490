//! The "selfish" gradient estimator (4.11): each agent identifies the field alone.

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output, Real};
use nalgebra::SVector;

use super::error::{GainError, positive};
use super::regression::{EstimationSums, Observed, Regression};

/// The classical gradient estimator of one agent, without neighbours.
///
/// Implements (4.11):
/// ```text
/// η̂̇ᵢ = −γ φᵢ (φᵢᵀη̂ᵢ − zᵢ) = −γ φᵢφᵢᵀ η̃ᵢ,     η̃ᵢ = η̂ᵢ − η,   γ > 0
/// ```
/// with the regression `(φᵢ, zᵢ)` ([`Regression`]) as its input and the estimate `η̂ᵢ`
/// as its state. It converges to `η` only if `φᵢ` alone is persistently exciting
/// (4.12); otherwise the error stays in the directions `φᵢ` never excites. It
/// broadcasts nothing (`Message = ()`).
///
/// Certificate: `V = ½ Σᵢ ‖η̃ᵢ‖²`, `V̇ = −γ Σᵢ (φᵢᵀη̃ᵢ)² ≤ 0`; the disagreement is
/// `Σᵢ Σⱼ aᵢⱼ ‖η̂ᵢ − η̂ⱼ‖²` over the graph the observer gives.
///
/// The thesis writes the error as `η − η̂`; the code integrates `η̂` and uses
/// `η̃ = η̂ − η`, the convention of (4.19) onwards.
///
/// # NaN policy
/// A non-finite regression or estimate gives a non-finite rate; nothing panics.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{Regression, Selfish};
/// use formation_law::AgentLaw;
/// use nalgebra::Vector2;
/// let law = Selfish::<f64, 2>::try_new(2.0)?;
/// let r = Regression::exact(Vector2::new(1.0, 0.0), &Vector2::new(3.0, 4.0));
/// let rate = law.output(0.0, &(), &r, &Vector2::zeros(), &[]).estimate_rate;
/// assert_eq!(rate, Vector2::new(6.0, 0.0)); // only along φ
/// # Ok::<(), formation_consensus::estimation::GainError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Selfish<T, const P: usize> {
    gain: T,
}

impl<T: Real, const P: usize> Selfish<T, P> {
    /// The estimator with the adaptation gain `γ > 0`.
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

impl<T: Real, const P: usize> AgentLaw<T> for Selfish<T, P> {
    type State = ();
    type Input = Regression<T, P>;
    type Estimate = SVector<T, P>;
    type Message = ();
    type Command = ();

    #[inline]
    fn output(
        &self,
        _t: T,
        _own: &(),
        input: &Regression<T, P>,
        estimate: &SVector<T, P>,
        _neighbours: &[Neighbor<T, ()>],
    ) -> Output<(), SVector<T, P>> {
        Output {
            command: (),
            estimate_rate: input.regressor * (-self.gain * input.error(estimate)),
        }
    }

    #[inline]
    fn broadcast(&self, _own: &(), _estimate: &SVector<T, P>) {}
}

impl<T: Real, const P: usize> Certificate<T> for Selfish<T, P> {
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
    use nalgebra::Vector3;

    #[test]
    fn bad_gains_are_refused_with_their_value() {
        let e = Selfish::<f64, 3>::try_new(0.0).unwrap_err();
        assert_eq!(e.to_string(), "gamma = 0, expected a finite value > 0");
        assert!(Selfish::<f32, 3>::try_new(f32::NAN).is_err());
    }

    macro_rules! stays_in_the_unexcited_directions {
        ($name:ident, $t:ty, $tol:expr) => {
            #[test]
            fn $name() {
                // φ = e₁ forever: the error along e₂, e₃ never moves; V never rises.
                let law = Selfish::<$t, 3>::try_new(1.0).unwrap();
                let eta = Vector3::<$t>::new(1.0, 2.0, 3.0);
                let r = Regression::exact(Vector3::x(), &eta);
                let mut est = Vector3::<$t>::zeros();
                let mut last = <$t>::INFINITY;
                for _ in 0..2000 {
                    let mut sums = EstimationSums::default();
                    let o = Observed {
                        estimate: est,
                        truth: eta,
                    };
                    law.accumulate(&mut sums, &o, core::iter::empty());
                    let v = law.figures(&sums).lyapunov;
                    assert!(v <= last, "V rose: {last} → {v}");
                    last = v;
                    est += law.output(0.0, &(), &r, &est, &[]).estimate_rate * 0.01;
                }
                assert!((est.x - 1.0).abs() < $tol);
                assert_eq!((est.y, est.z), (0.0, 0.0));
            }
        };
    }
    stays_in_the_unexcited_directions!(
        selfish_estimate_moves_only_along_its_regressor_f64,
        f64,
        1e-6
    );
    stays_in_the_unexcited_directions!(
        selfish_estimate_moves_only_along_its_regressor_f32,
        f32,
        1e-5
    );
}
