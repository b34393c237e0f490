//! The consensus estimator with recorded data (concurrent learning), (4.74)–(4.77).

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output, Real};
use nalgebra::{SMatrix, SVector};

use super::error::{GainError, RegressionError, non_negative, positive};
use super::regression::{EstimationSums, Observed, Regression, laplacian_row};

/// One agent's recorded regression samples `(φₖ, zₖ)`, kept as the sums the estimator
/// needs: the data Gramian `Gᵢ = Σₖ φₖφₖᵀ` and the moment `bᵢ = Σₖ φₖ zₖ`, so that
/// `Σₖ φₖ εₖ = Gᵢ η̂ᵢ − bᵢ` costs `O(P²)` whatever the number of samples.
///
/// The rank condition (4.77), `rank Z = P` for the matrix `Z` of every agent's
/// samples, is `Σᵢ Gᵢ ≻ 0` (see
/// [`recorded_rank`](crate::estimation::analysis::recorded_rank)).
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{DataMemory, Regression};
/// use nalgebra::Vector2;
/// let eta = Vector2::new(3.0, 4.0);
/// let mut memory = DataMemory::<f64, 2>::new();
/// memory.record(&Regression::exact(Vector2::new(1.0, 1.0), &eta))?;
/// assert_eq!(memory.count(), 1);
/// assert_eq!(memory.error_direction(&eta), Vector2::zeros()); // exact data: G η − b = 0
/// # Ok::<(), formation_consensus::estimation::RegressionError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DataMemory<T: Real, const P: usize> {
    gramian: SMatrix<T, P, P>,
    moment: SVector<T, P>,
    count: u32,
}

impl<T: Real, const P: usize> Default for DataMemory<T, P> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const P: usize> DataMemory<T, P> {
    /// An empty memory.
    pub fn new() -> Self {
        Self {
            gramian: SMatrix::zeros(),
            moment: SVector::zeros(),
            count: 0,
        }
    }

    /// Adds the sample `(φₖ, zₖ)`.
    ///
    /// # Errors
    /// [`RegressionError::RegressorNotFinite`] or
    /// [`RegressionError::MeasurementNotFinite`] for a non-finite sample (the memory
    /// is unchanged); [`RegressionError::MemoryFull`] after `u32::MAX` samples.
    pub fn record(&mut self, sample: &Regression<T, P>) -> Result<(), RegressionError> {
        let checked = Regression::try_new(sample.regressor, sample.measurement)?;
        let count = self
            .count
            .checked_add(1)
            .ok_or(RegressionError::MemoryFull)?;
        let phi = checked.regressor;
        self.gramian += phi * phi.transpose();
        self.moment += phi * checked.measurement;
        self.count = count;
        Ok(())
    }

    /// `Gᵢ = Σₖ φₖφₖᵀ`.
    pub fn gramian(&self) -> &SMatrix<T, P, P> {
        &self.gramian
    }

    /// `bᵢ = Σₖ φₖ zₖ`.
    pub fn moment(&self) -> &SVector<T, P> {
        &self.moment
    }

    /// The number of samples recorded.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// `Σₖ φₖ (φₖᵀη̂ − zₖ) = Gᵢ η̂ − bᵢ`.
    #[inline]
    pub fn error_direction(&self, estimate: &SVector<T, P>) -> SVector<T, P> {
        self.gramian * estimate - self.moment
    }
}

/// The consensus estimator of one agent with its recorded data.
///
/// Implements (4.74), with the sign of its live term re-derived:
/// ```text
/// η̂̇ᵢ = −γ φᵢ εᵢ − ρ Σₖ φᵢₖ εᵢₖ − Σⱼ aᵢⱼ (η̂ᵢ − η̂ⱼ)
/// εᵢ = φᵢᵀη̂ᵢ − zᵢ,   εᵢₖ = φᵢₖᵀη̂ᵢ − zᵢₖ,    γ ≥ 0, ρ > 0
/// ```
/// (the thesis has `γ = ρ = 1`). With `η̃ᵢ = η̂ᵢ − η` and exact data,
/// `Σₖ φᵢₖ εᵢₖ = Gᵢ η̃ᵢ`, so
/// ```text
/// V = ½ Σᵢ ‖η̃ᵢ‖²,   V̇ = −γ Σᵢ εᵢ² − ρ Σᵢ η̃ᵢᵀ Gᵢ η̃ᵢ − ½ Σᵢ Σⱼ aᵢⱼ ‖η̃ᵢ − η̃ⱼ‖²
///                     ≤ −λ_min(ρ blockdiag(Gᵢ) + L ⊗ I) · 2V
/// ```
/// The bound is a constant, independent of the live signals: the errors decay at
/// least at the rate `λ_min(ρ blockdiag(Gᵢ) + L ⊗ I)`, positive on a connected graph
/// exactly when the recorded samples of all agents together have rank `P` (Lemma 4.3,
/// (4.77)) — no live excitation needed. Each agent broadcasts `η̂ᵢ`.
///
/// # Misprints
/// * (4.74) prints the live term as `+φᵢεᵢ` with `εᵢ = φᵢᵀ(η̂ᵢ − η*)`: it adds `+εᵢ²`
///   to `V̇`, so live excitation makes the error grow. The stable form subtracts it,
///   like the recorded sum.
/// * (4.75)–(4.76) restate the rate of (4.61) for the recorded case; since the
///   recorded term is constant, the sharper bound above holds and is what
///   [`block_laplacian_rate`](crate::estimation::analysis::block_laplacian_rate)
///   evaluates. (4.76) also adds `‖φᵢ‖²` where `φᵢφᵢᵀ` is meant.
/// * Lemma 4.3 refers to "a network of estimators as in (4.73)": it is (4.74); and
///   its "`m` linearly independent vectors" are `P`, the number of parameters.
///
/// # NaN policy
/// A non-finite regression, estimate or message gives a non-finite rate; non-finite
/// samples never enter the memory ([`DataMemory::record`]).
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{DataMemory, RecordedData, Regression};
/// use formation_law::AgentLaw;
/// use nalgebra::Vector2;
/// let eta = Vector2::new(3.0, 4.0);
/// let mut memory = DataMemory::new();
/// memory.record(&Regression::exact(Vector2::new(1.0, 0.0), &eta))?;
/// memory.record(&Regression::exact(Vector2::new(0.0, 1.0), &eta))?;
/// let law = RecordedData::try_new(0.0, 1.0, memory)?;
/// // no live excitation: the memory alone pulls η̂ = 0 towards η
/// let rate = law.output(0.0, &(), &Regression::default(), &Vector2::zeros(), &[]).estimate_rate;
/// assert_eq!(rate, eta);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordedData<T: Real, const P: usize> {
    gain: T,
    memory_gain: T,
    memory: DataMemory<T, P>,
}

impl<T: Real, const P: usize> RecordedData<T, P> {
    /// The estimator with the live gain `γ ≥ 0`, the memory gain `ρ > 0` and the
    /// agent's recorded data.
    ///
    /// # Errors
    /// [`GainError::Negative`] for `γ` (`"gamma"`), [`GainError::NotPositive`] for `ρ`
    /// (`"rho"`).
    pub fn try_new(gain: T, memory_gain: T, memory: DataMemory<T, P>) -> Result<Self, GainError> {
        Ok(Self {
            gain: non_negative("gamma", gain)?,
            memory_gain: positive("rho", memory_gain)?,
            memory,
        })
    }

    /// `γ`.
    pub fn gain(&self) -> T {
        self.gain
    }

    /// `ρ`.
    pub fn memory_gain(&self) -> T {
        self.memory_gain
    }

    /// The recorded data.
    pub fn memory(&self) -> &DataMemory<T, P> {
        &self.memory
    }

    /// The recorded data, to record more between steps.
    pub fn memory_mut(&mut self) -> &mut DataMemory<T, P> {
        &mut self.memory
    }
}

impl<T: Real, const P: usize> AgentLaw<T> for RecordedData<T, P> {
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
        let live = input.regressor * (self.gain * input.error(estimate));
        let recorded = self.memory.error_direction(estimate) * self.memory_gain;
        Output {
            command: (),
            estimate_rate: -(live + recorded + laplacian_row(estimate, neighbours)),
        }
    }

    #[inline]
    fn broadcast(&self, _own: &(), estimate: &SVector<T, P>) -> SVector<T, P> {
        *estimate
    }
}

impl<T: Real, const P: usize> Certificate<T> for RecordedData<T, P> {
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
    fn non_finite_samples_never_enter_the_memory() {
        let mut m = DataMemory::<f64, 2>::new();
        let e = m
            .record(&Regression {
                regressor: Vector2::new(1.0, f64::NAN),
                measurement: 0.0,
            })
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "regressor φ[1] = NaN, expected a finite value"
        );
        let e = m
            .record(&Regression {
                regressor: Vector2::new(1.0, 0.0),
                measurement: f64::INFINITY,
            })
            .unwrap_err();
        assert_eq!(
            e,
            RegressionError::MeasurementNotFinite {
                value: f64::INFINITY
            }
        );
        assert_eq!(m, DataMemory::new());
    }

    #[test]
    fn bad_gains_are_refused_naming_the_gain() {
        let e = RecordedData::<f64, 2>::try_new(1.0, 0.0, DataMemory::new()).unwrap_err();
        assert_eq!(e.to_string(), "rho = 0, expected a finite value > 0");
        let e = RecordedData::<f64, 2>::try_new(-1.0, 1.0, DataMemory::new()).unwrap_err();
        assert!(matches!(e, GainError::Negative { gain: "gamma", .. }));
    }

    #[test]
    fn printed_live_sign_makes_the_error_grow_where_the_derived_one_shrinks() {
        // d/dt ½‖η̃‖² along the live term alone: printed +φε gives +ε² > 0.
        let eta = Vector2::new(1.0, 2.0);
        let r = Regression::exact(Vector2::new(1.0, 1.0), &eta);
        let est = Vector2::zeros();
        let law = RecordedData::try_new(1.0, 1.0, DataMemory::new()).unwrap();
        let rate = law.output(0.0, &(), &r, &est, &[]).estimate_rate;
        let printed = r.regressor * r.error(&est);
        assert!((est - eta).dot(&rate) < 0.0);
        assert!((est - eta).dot(&printed) > 0.0);
    }
}
