//! A sensing agent: the regressor filters ([`FilterState`](super::FilterState)) in front of any
//! estimator, integrated alongside it.

use formation_law::{
    AgentLaw, Certificate, Figures, Manifold, Neighbor, Output, Real, VectorSpace,
};
use nalgebra::SVector;

use super::filter::{FilterPole, FilterState};
use super::parametrization::Parametrization;
use super::regression::Regression;

/// The estimate of a [`Filtered`] agent: its filter states and the inner estimator's
/// estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilteredEstimate<T: Real, E, const P: usize> {
    /// The low-pass states `w_ψ`, `w_g`.
    pub filter: FilterState<T, P>,
    /// The inner estimator's estimate.
    pub inner: E,
}

/// An estimator fed by its own field measurements: the agent measures its position
/// `θᵢ` \[m\] (its `State`) and the field value `yᵢ = F(θᵢ)` \[u\] (its `Input`), and
/// the filters `s/(s + a)` build the regression (4.10)
/// ```text
/// φᵢ = ψ(θᵢ) − w_ψ,   zᵢ = g(θᵢ, yᵢ) − w_g,   ẇ_ψ = a φᵢ,   ẇ_g = a zᵢ
/// ```
/// that the inner estimator `L` reads. The filter states are part of the estimate,
/// integrated alongside the plant and the inner estimate; started with
/// [`Filtered::start`] they make `zᵢ = φᵢᵀη` exact from the first sample.
///
/// The agent broadcasts what `L` broadcasts; its certificate is `L`'s (the observer
/// gives it the inner estimates).
///
/// # Examples
/// One agent moving along `x`: its filtered regression satisfies `z = φᵀη` all along.
/// ```
/// use formation_consensus::estimation::{ConsensusEstimator, Filtered, FilterPole, Full, Parametrization, QuadraticField};
/// use formation_consensus::linear::SingleIntegrator;
/// use formation_law::integrator::closed_loop_step;
/// use nalgebra::{Matrix2, SVector, Vector2};
/// let field = QuadraticField::try_new(Matrix2::new(2.0, 0.5, 0.5, 1.0), Vector2::new(1.0, -1.0), 3.0)?;
/// let law = Filtered::new(Full::<2>, FilterPole::try_new(1.0)?, ConsensusEstimator::try_new(1.0)?);
/// let path = |t: f64| Vector2::new((2.0 * t).sin(), 0.0);
/// let (mut x, mut est) = (path(0.0), law.start(&path(0.0), field.value(&path(0.0)), SVector::zeros()));
/// let h = 1e-3;
/// for k in 0..1000 {
///     let t = f64::from(k) * h;
///     let step = closed_loop_step(&SingleIntegrator::<2>, &law, t, h, &x, &est, &[],
///         |x| *x, |t| field.value(&path(t)), |t, _| Vector2::new(2.0 * (2.0 * t).cos(), 0.0));
///     (x, est) = (step.state, step.estimate);
/// }
/// let eta = Full::<2>.parameters(&field)?;
/// let r = law.regression(&x, field.value(&x), &est);
/// assert!(r.error(&eta).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filtered<T: Real, Q, L, const N: usize, const P: usize> {
    parametrization: Q,
    pole: FilterPole<T>,
    inner: L,
}

impl<T: Real, Q, L, const N: usize, const P: usize> Filtered<T, Q, L, N, P>
where
    Q: Parametrization<T, N, P>,
    L: AgentLaw<T, State = (), Input = Regression<T, P>>,
{
    /// The filters of pole `a` in front of the estimator `inner` (both validated by
    /// their own constructors).
    pub fn new(parametrization: Q, pole: FilterPole<T>, inner: L) -> Self {
        Self {
            parametrization,
            pole,
            inner,
        }
    }

    /// The estimate at the first sample: filters started at the position `θ₀` \[m\]
    /// and field value `y₀` \[u\], the inner estimate `inner`.
    pub fn start(
        &self,
        position: &SVector<T, N>,
        value: T,
        inner: L::Estimate,
    ) -> FilteredEstimate<T, L::Estimate, P> {
        FilteredEstimate {
            filter: FilterState::start_at(&self.parametrization, position, value),
            inner,
        }
    }

    /// The regression `(φᵢ, zᵢ)` the inner estimator reads at the position `θ` and
    /// field value `y`.
    #[inline]
    pub fn regression(
        &self,
        position: &SVector<T, N>,
        value: T,
        estimate: &FilteredEstimate<T, L::Estimate, P>,
    ) -> Regression<T, P> {
        estimate.filter.regression(
            &self.parametrization.regressor(position),
            self.parametrization.measurement(position, value),
        )
    }

    /// The parametrization.
    pub fn parametrization(&self) -> &Q {
        &self.parametrization
    }

    /// The filter pole.
    pub fn pole(&self) -> FilterPole<T> {
        self.pole
    }

    /// The inner estimator.
    pub fn inner(&self) -> &L {
        &self.inner
    }
}

impl<T: Real, Q, L, const N: usize, const P: usize> AgentLaw<T> for Filtered<T, Q, L, N, P>
where
    Q: Parametrization<T, N, P>,
    L: AgentLaw<T, State = (), Input = Regression<T, P>>,
{
    type State = SVector<T, N>;
    type Input = T;
    type Estimate = FilteredEstimate<T, L::Estimate, P>;
    type Message = L::Message;
    type Command = L::Command;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &SVector<T, N>,
        input: &T,
        estimate: &Self::Estimate,
        neighbours: &[Neighbor<T, L::Message>],
    ) -> Output<L::Command, Self::Estimate> {
        let regression = self.regression(own, *input, estimate);
        let out = self
            .inner
            .output(t, &(), &regression, &estimate.inner, neighbours);
        Output {
            command: out.command,
            estimate_rate: FilteredEstimate {
                filter: FilterState::rate(&self.pole, &regression),
                inner: out.estimate_rate,
            },
        }
    }

    #[inline]
    fn broadcast(&self, _own: &SVector<T, N>, estimate: &Self::Estimate) -> L::Message {
        self.inner.broadcast(&(), &estimate.inner)
    }

    fn constrain(&self, estimate: &mut Self::Estimate) {
        self.inner.constrain(&mut estimate.inner);
    }
}

impl<T: Real, Q, L, const N: usize, const P: usize> Certificate<T> for Filtered<T, Q, L, N, P>
where
    L: Certificate<T>,
{
    type Agent = L::Agent;
    type Sums = L::Sums;

    fn accumulate<'a, I>(&self, sums: &mut L::Sums, own: &'a L::Agent, neighbours: I)
    where
        I: Iterator<Item = (T, &'a L::Agent)> + Clone,
        L::Agent: 'a,
    {
        self.inner.accumulate(sums, own, neighbours);
    }

    fn figures(&self, sums: &L::Sums) -> Figures<T> {
        self.inner.figures(sums)
    }
}

impl<T: Real, E: VectorSpace<T>, const P: usize> VectorSpace<T> for FilteredEstimate<T, E, P> {
    #[inline]
    fn zeros() -> Self {
        Self {
            filter: FilterState::zeros(),
            inner: E::zeros(),
        }
    }
    #[inline]
    fn add(&self, o: &Self) -> Self {
        Self {
            filter: self.filter.add(&o.filter),
            inner: self.inner.add(&o.inner),
        }
    }
    #[inline]
    fn scale(&self, a: T) -> Self {
        Self {
            filter: self.filter.scale(a),
            inner: self.inner.scale(a),
        }
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.filter.all_finite() && self.inner.all_finite()
    }
}

impl<T: Real, E, const P: usize> Manifold<T> for FilteredEstimate<T, E, P>
where
    E: VectorSpace<T> + Manifold<T, Tangent = E>,
{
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
