//! The proportional-integral average consensus of Lemma 4.1 (4.69): every agent's state
//! converges to the average of constant inputs. The two-time-scale estimator
//! ([`TwoTimeScale`](super::TwoTimeScale)) runs its input-derivative form (4.70).

use core::marker::PhantomData;

use formation_law::{
    AgentLaw, Certificate, Figures, Manifold, Neighbor, Output, Real, VectorSpace,
};
use nalgebra::SVector;

use super::two_time_scale::AverageMessage;

/// One agent's states `(zᵢ, νᵢ)` of (4.69).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiState<T: Real, const P: usize> {
    /// `zᵢ`: the agent's estimate of the average.
    pub proportional: SVector<T, P>,
    /// `νᵢ`: the integral state.
    pub integral: SVector<T, P>,
}

impl<T: Real, const P: usize> Default for PiState<T, P> {
    fn default() -> Self {
        Self {
            proportional: SVector::zeros(),
            integral: SVector::zeros(),
        }
    }
}

/// The PI average consensus of one agent with the constant input `uᵢ`.
///
/// Implements (4.69):
/// ```text
/// żᵢ = −(zᵢ − uᵢ) − Σⱼ aᵢⱼ ((zᵢ + νᵢ) − (zⱼ + νⱼ))
/// ν̇ᵢ = Σⱼ aᵢⱼ (zᵢ − zⱼ)
/// ```
/// On a connected graph every `zᵢ` converges to `ū = (1/n) Σⱼ uⱼ` (Lemma 4.1). Each agent
/// broadcasts `(zᵢ, νᵢ)`.
///
/// Certificate: at the equilibrium `z* = ū 1`, `ν*` solves `L ν* = u − ū 1` (with the
/// mean of `ν(0)`, which (4.69) keeps); with `z̃ = z − z*`, `ν̃ = ν − ν*`,
/// ```text
/// W = ½ Σᵢ (‖z̃ᵢ‖² + ‖ν̃ᵢ‖²),   Ẇ = −z̃ᵀ((I + L) ⊗ I) z̃ ≤ 0
/// ```
/// (the cross terms `∓z̃ᵀ(L ⊗ I)ν̃` cancel since `L` is symmetric). The observer supplies
/// `ū` and `ν*ᵢ` in [`PiObserved`]
/// ([`pi_average_equilibrium`](crate::estimation::analysis::pi_average_equilibrium)
/// computes them). Messages held over an integration step keep the mean of `ν` only to
/// `O(h²)` per step: evaluate `ν*` with the current mean.
///
/// # NaN policy
/// A non-finite input, state or message gives non-finite rates; nothing panics.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{PiAverage, PiState};
/// use formation_law::AgentLaw;
/// use nalgebra::Vector2;
/// let law = PiAverage::<f64, 2>::new();
/// let rate = law.output(0.0, &(), &Vector2::new(1.0, 2.0), &PiState::default(), &[]).estimate_rate;
/// assert_eq!(rate.proportional, Vector2::new(1.0, 2.0)); // alone, z tracks its own input
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PiAverage<T, const P: usize> {
    scalar: PhantomData<T>,
}

impl<T: Real, const P: usize> PiAverage<T, P> {
    /// The law (4.69) has no gains.
    pub fn new() -> Self {
        Self {
            scalar: PhantomData,
        }
    }
}

impl<T: Real, const P: usize> AgentLaw<T> for PiAverage<T, P> {
    type State = ();
    type Input = SVector<T, P>;
    type Estimate = PiState<T, P>;
    type Message = AverageMessage<T, P>;
    type Command = ();

    #[inline]
    fn output(
        &self,
        _t: T,
        _own: &(),
        input: &SVector<T, P>,
        s: &PiState<T, P>,
        neighbours: &[Neighbor<T, AverageMessage<T, P>>],
    ) -> Output<(), PiState<T, P>> {
        let own_sum = s.proportional + s.integral;
        let mut lap_z = SVector::<T, P>::zeros();
        let mut lap_sum = SVector::<T, P>::zeros();
        for n in neighbours {
            lap_z += (s.proportional - n.message.proportional) * n.weight;
            lap_sum += (own_sum - (n.message.proportional + n.message.integral)) * n.weight;
        }
        Output {
            command: (),
            estimate_rate: PiState {
                proportional: -(s.proportional - input) - lap_sum,
                integral: lap_z,
            },
        }
    }

    #[inline]
    fn broadcast(&self, _own: &(), s: &PiState<T, P>) -> AverageMessage<T, P> {
        AverageMessage {
            proportional: s.proportional,
            integral: s.integral,
        }
    }
}

/// What the observer knows of one agent of [`PiAverage`]: its states, the average `ū`
/// and the agent's equilibrium integral state `ν*ᵢ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiObserved<T: Real, const P: usize> {
    /// The agent's states.
    pub state: PiState<T, P>,
    /// `ū = (1/n) Σⱼ uⱼ`.
    pub average: SVector<T, P>,
    /// `ν*ᵢ`.
    pub integral_equilibrium: SVector<T, P>,
}

/// Running sums of the [`PiAverage`] certificate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PiSums<T> {
    /// `Σᵢ ‖z̃ᵢ‖² + ‖ν̃ᵢ‖²`.
    pub energy: T,
    /// `Σᵢ Σⱼ aᵢⱼ ‖zᵢ − zⱼ‖²`.
    pub disagreement: T,
}

impl<T: Real, const P: usize> Certificate<T> for PiAverage<T, P> {
    type Agent = PiObserved<T, P>;
    type Sums = PiSums<T>;

    fn accumulate<'a, I>(&self, sums: &mut PiSums<T>, own: &'a PiObserved<T, P>, neighbours: I)
    where
        I: Iterator<Item = (T, &'a PiObserved<T, P>)> + Clone,
    {
        sums.energy += (own.state.proportional - own.average).norm_squared()
            + (own.state.integral - own.integral_equilibrium).norm_squared();
        for (a, o) in neighbours {
            sums.disagreement += a * (own.state.proportional - o.state.proportional).norm_squared();
        }
    }

    fn figures(&self, sums: &PiSums<T>) -> Figures<T> {
        Figures {
            lyapunov: sums.energy * T::lit(0.5),
            disagreement: sums.disagreement,
        }
    }
}

impl<T: Real, const P: usize> VectorSpace<T> for PiState<T, P> {
    #[inline]
    fn zeros() -> Self {
        Self::default()
    }
    #[inline]
    fn add(&self, o: &Self) -> Self {
        Self {
            proportional: self.proportional + o.proportional,
            integral: self.integral + o.integral,
        }
    }
    #[inline]
    fn scale(&self, a: T) -> Self {
        Self {
            proportional: self.proportional * a,
            integral: self.integral * a,
        }
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.proportional
            .iter()
            .chain(self.integral.iter())
            .all(T::is_finite)
    }
}

impl<T: Real, const P: usize> Manifold<T> for PiState<T, P> {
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
