//! The two-time-scale estimator (4.70)–(4.73): consensus first, on a fast time scale,
//! through a dynamic average consensus; estimation on the slow one.

use formation_law::{
    AgentLaw, Certificate, Figures, Manifold, Neighbor, Output, Real, VectorSpace,
};
use nalgebra::SVector;

use super::error::{GainError, positive};
use super::regression::{EstimationSums, Observed, Regression};

/// One agent's states of the two-time-scale estimator.
///
/// Names against (4.70)–(4.71): `estimate` is the local estimate `θ̂ᵢ` (the input
/// `uᵢ` of the average consensus), `proportional` and `integral` are the consensus
/// states `zᵢ`, `νᵢ`, and `average` is `xᵢ`, the agent's copy of the network average
/// `(1/n) Σⱼ θ̂ⱼ` — the estimate of `η` the agent uses and reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AverageTracking<T: Real, const P: usize> {
    /// `θ̂ᵢ`.
    pub estimate: SVector<T, P>,
    /// `zᵢ`.
    pub proportional: SVector<T, P>,
    /// `νᵢ`.
    pub integral: SVector<T, P>,
    /// `xᵢ`, the tracked network average: the agent's estimate of `η`.
    pub average: SVector<T, P>,
}

/// What an agent of the two-time-scale estimator broadcasts: its consensus states
/// `(zⱼ, νⱼ)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AverageMessage<T: Real, const P: usize> {
    /// `zⱼ`.
    pub proportional: SVector<T, P>,
    /// `νⱼ`.
    pub integral: SVector<T, P>,
}

impl<T: Real, const P: usize> Default for AverageMessage<T, P> {
    fn default() -> Self {
        Self {
            proportional: SVector::zeros(),
            integral: SVector::zeros(),
        }
    }
}

/// The two-time-scale (dynamic average) consensus estimator of one agent.
///
/// Implements (4.70)–(4.71), Lemma 4.2 of the thesis with the input `uᵢ = θ̂ᵢ`:
/// ```text
/// θ̂̇ᵢ = −γ φᵢ (φᵢᵀxᵢ − zᵢᵐ)                                   (4.71)
/// ε żᵢ = −(zᵢ + β θ̂ᵢ + θ̂̇ᵢ) − Σⱼ aᵢⱼ ((zᵢ + νᵢ) − (zⱼ + νⱼ))     (4.70)
/// ε ν̇ᵢ = Σⱼ aᵢⱼ (zᵢ − zⱼ)
/// ẋᵢ  = −β xᵢ − zᵢ
/// ```
/// (`zᵢᵐ` the measured regression output of (4.10)), with `γ, β, ε > 0`. On the fast
/// time scale `xᵢ` tracks the average `(1/n) Σⱼ θ̂ⱼ` to `O(ε)`; on the slow one the
/// mean error `S = (1/n) Σᵢ (θ̂ᵢ − η)` obeys
/// ```text
/// Ṡ = −(γ/n) (Σᵢ φᵢφᵢᵀ) S + O(ε)                             (4.72)–(4.73)
/// ```
/// which is exponentially stable under the collective PE condition (4.22). The local
/// estimates `θ̂ᵢ` move only along their own regressors; the agents' estimates of `η`
/// are the tracked averages `xᵢ`. Each agent broadcasts `(zᵢ, νᵢ)`.
///
/// Certificate: `V = ½ Σᵢ ‖xᵢ − η‖²`, the Lyapunov function `(n/2)‖S‖²` of the
/// reduced model (4.73) extended off the slow manifold `xᵢ = (1/n)Σⱼθ̂ⱼ`. The thesis
/// argues by singular perturbation and gives no Lyapunov function of the full system:
/// away from the slow manifold (agents started far apart, `ε` not small) `V` can rise
/// by `O(ε)`; from a start on it ([`TwoTimeScale::start`]) it does not, which the
/// tests check. The disagreement is `Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²`.
///
/// # Misprints
/// * (4.71) uses `β` both for the filter of (4.70) and for the estimator gain; they
///   are independent here (`β` and `γ`).
/// * (4.73) sums (4.72) over the agents but keeps `S` the mean: the slow dynamics is
///   `Ṡ = −(β/n)(Σφᵢφᵢᵀ)S + Gε`, with the factor `1/n` the print drops.
/// * (4.71) writes `εᵢ = φᵢ(θ* − xᵢ)` for `φᵢᵀ(θ* − xᵢ)`.
///
/// # Integration
/// The consensus states are stiff (time constant `ε/(1 + 2dᵢ)` for the degree `dᵢ`);
/// an explicit step needs `h` well below `ε`.
///
/// # NaN policy
/// A non-finite regression, state or message gives non-finite rates; nothing panics.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{Regression, TwoTimeScale};
/// use formation_law::AgentLaw;
/// use nalgebra::Vector2;
/// let law = TwoTimeScale::<f64, 2>::try_new(1.0, 1.0, 0.01)?;
/// let start = law.start(Vector2::zeros());
/// let r = Regression::exact(Vector2::new(1.0, 0.0), &Vector2::new(3.0, 4.0));
/// let rate = law.output(0.0, &(), &r, &start, &[]).estimate_rate;
/// assert_eq!(rate.estimate, Vector2::new(3.0, 0.0));
/// # Ok::<(), formation_consensus::estimation::GainError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoTimeScale<T, const P: usize> {
    gain: T,
    beta: T,
    epsilon: T,
}

impl<T: Real, const P: usize> TwoTimeScale<T, P> {
    /// The estimator with the estimation gain `γ > 0`, the tracking filter `β > 0`
    /// \[1/s\] and the time-scale ratio `ε > 0` \[s\].
    ///
    /// # Errors
    /// [`GainError::NotPositive`] naming `"gamma"`, `"beta"` or `"epsilon"`.
    pub fn try_new(gain: T, beta: T, epsilon: T) -> Result<Self, GainError> {
        Ok(Self {
            gain: positive("gamma", gain)?,
            beta: positive("beta", beta)?,
            epsilon: positive("epsilon", epsilon)?,
        })
    }

    /// `γ`.
    pub fn gain(&self) -> T {
        self.gain
    }

    /// `β` \[1/s\].
    pub fn beta(&self) -> T {
        self.beta
    }

    /// `ε` \[s\].
    pub fn epsilon(&self) -> T {
        self.epsilon
    }

    /// The states of an agent starting from the estimate `θ̂ᵢ(0)`: `xᵢ = θ̂ᵢ`,
    /// `zᵢ = −β θ̂ᵢ`, `νᵢ = 0` — on the slow manifold when every agent starts from the
    /// same estimate and its regressor is not yet excited.
    pub fn start(&self, estimate: SVector<T, P>) -> AverageTracking<T, P> {
        AverageTracking {
            estimate,
            proportional: estimate * -self.beta,
            integral: SVector::zeros(),
            average: estimate,
        }
    }
}

impl<T: Real, const P: usize> AgentLaw<T> for TwoTimeScale<T, P> {
    type State = ();
    type Input = Regression<T, P>;
    type Estimate = AverageTracking<T, P>;
    type Message = AverageMessage<T, P>;
    type Command = ();

    #[inline]
    fn output(
        &self,
        _t: T,
        _own: &(),
        input: &Regression<T, P>,
        s: &AverageTracking<T, P>,
        neighbours: &[Neighbor<T, AverageMessage<T, P>>],
    ) -> Output<(), AverageTracking<T, P>> {
        let estimate_rate = input.regressor * (-self.gain * input.error(&s.average));
        let own_sum = s.proportional + s.integral;
        let mut lap_z = SVector::<T, P>::zeros();
        let mut lap_sum = SVector::<T, P>::zeros();
        for n in neighbours {
            lap_z += (s.proportional - n.message.proportional) * n.weight;
            lap_sum += (own_sum - (n.message.proportional + n.message.integral)) * n.weight;
        }
        let inv = T::one() / self.epsilon;
        let drive = s.proportional + s.estimate * self.beta + estimate_rate;
        Output {
            command: (),
            estimate_rate: AverageTracking {
                estimate: estimate_rate,
                proportional: -(drive + lap_sum) * inv,
                integral: lap_z * inv,
                average: -(s.average * self.beta + s.proportional),
            },
        }
    }

    #[inline]
    fn broadcast(&self, _own: &(), s: &AverageTracking<T, P>) -> AverageMessage<T, P> {
        AverageMessage {
            proportional: s.proportional,
            integral: s.integral,
        }
    }
}

impl<T: Real, const P: usize> Certificate<T> for TwoTimeScale<T, P> {
    type Agent = Observed<T, P, AverageTracking<T, P>>;
    type Sums = EstimationSums<T>;

    fn accumulate<'a, I>(&self, sums: &mut EstimationSums<T>, own: &'a Self::Agent, neighbours: I)
    where
        I: Iterator<Item = (T, &'a Self::Agent)> + Clone,
    {
        sums.error += (own.estimate.average - own.truth).norm_squared();
        sums.add_disagreement(
            &own.estimate.average,
            neighbours.map(|(a, o)| (a, &o.estimate.average)),
        );
    }

    fn figures(&self, sums: &EstimationSums<T>) -> Figures<T> {
        sums.figures()
    }
}

impl<T: Real, const P: usize> Default for AverageTracking<T, P> {
    fn default() -> Self {
        Self {
            estimate: SVector::zeros(),
            proportional: SVector::zeros(),
            integral: SVector::zeros(),
            average: SVector::zeros(),
        }
    }
}

impl<T: Real, const P: usize> VectorSpace<T> for AverageTracking<T, P> {
    #[inline]
    fn zeros() -> Self {
        Self::default()
    }
    #[inline]
    fn add(&self, o: &Self) -> Self {
        Self {
            estimate: self.estimate + o.estimate,
            proportional: self.proportional + o.proportional,
            integral: self.integral + o.integral,
            average: self.average + o.average,
        }
    }
    #[inline]
    fn scale(&self, a: T) -> Self {
        Self {
            estimate: self.estimate * a,
            proportional: self.proportional * a,
            integral: self.integral * a,
            average: self.average * a,
        }
    }
    #[inline]
    fn all_finite(&self) -> bool {
        [
            self.estimate,
            self.proportional,
            self.integral,
            self.average,
        ]
        .iter()
        .all(|v| v.iter().all(T::is_finite))
    }
}

impl<T: Real, const P: usize> Manifold<T> for AverageTracking<T, P> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_gains_are_refused_naming_the_gain() {
        let e = TwoTimeScale::<f64, 2>::try_new(1.0, 1.0, 0.0).unwrap_err();
        assert_eq!(e.to_string(), "epsilon = 0, expected a finite value > 0");
        let e = TwoTimeScale::<f64, 2>::try_new(1.0, -1.0, 0.1).unwrap_err();
        assert!(e.to_string().starts_with("beta = -1"), "{e}");
    }

    #[test]
    fn a_lone_agent_tracks_its_own_estimate() {
        // n = 1: the average is θ̂ itself, so x → θ̂ whatever the input.
        let law = TwoTimeScale::<f64, 2>::try_new(1.0, 2.0, 0.05).unwrap();
        let mut s = law.start(SVector::<f64, 2>::new(1.0, -1.0));
        s.average = SVector::<f64, 2>::new(5.0, 5.0);
        let r = Regression::default();
        for _ in 0..20000 {
            let rate = law.output(0.0, &(), &r, &s, &[]).estimate_rate;
            s = s.add(&rate.scale(1e-3));
        }
        assert!((s.average - s.estimate).norm() < 1e-9, "{s:?}");
    }
}
