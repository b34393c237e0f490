//! Linear agents with a Lipschitz nonlinearity and a disturbance input (5.1), (5.4):
//! `ẋ = A x + B u + B₁ f(x) + D ω`.

use core::fmt;

use formation_law::{Plant, Real};
use nalgebra::{SMatrix, SVector};

/// A model matrix the constructor refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ModelError {
    /// The matrix has a NaN or infinite entry.
    NotFinite {
        /// The matrix: `"A"`, `"B"`, `"B1"` or `"D"`.
        matrix: &'static str,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite { matrix } => write!(f, "{matrix} has a NaN or infinite entry"),
        }
    }
}

impl core::error::Error for ModelError {}

/// One agent `ẋ = A x + B u + B₁ f(x) + D ω` (5.4), with state `x ∈ ℝᴺ`, input
/// `u ∈ ℝᴹ`, nonlinearity `f: ℝᴺ → ℝ^Q` and disturbance `ω ∈ ℝᵂ`.
///
/// `A` is the agent's actual matrix: one point `A(ρ)` of the polytope (5.3) that the
/// synthesis only knows by its vertices. The plant's input is the pair `(u, ω)`.
///
/// # NaN policy
/// The matrices are checked once by [`LtiAgent::try_new`]; a NaN in the state, the
/// input or `f` propagates to the derivative.
///
/// # Examples
/// A double integrator with a saturating spring `f(x) = sin(x₁)`:
/// ```
/// use formation_consensus::lti::LtiAgent;
/// use formation_law::Plant;
/// use nalgebra::{Matrix2, Vector1, Vector2};
/// let agent = LtiAgent::try_new(
///     Matrix2::new(0.0, 1.0, 0.0, 0.0),
///     Vector2::new(0.0, 1.0),
///     Vector2::new(0.0, 1.0),
///     Vector2::new(0.0, 1.0),
///     |x: &Vector2<f64>| Vector1::new(x.x.sin()),
/// )?;
/// let dx = agent.derivative(0.0, &Vector2::new(0.0, 2.0), &(Vector1::new(1.0), Vector1::new(0.5)));
/// assert_eq!(dx, Vector2::new(2.0, 1.5));
/// # Ok::<(), formation_consensus::lti::ModelError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LtiAgent<T, F, const N: usize, const M: usize, const Q: usize, const W: usize> {
    a: SMatrix<T, N, N>,
    b: SMatrix<T, N, M>,
    b1: SMatrix<T, N, Q>,
    d: SMatrix<T, N, W>,
    f: F,
}

fn finite<T: Real, const R: usize, const C: usize>(
    matrix: &'static str,
    m: &SMatrix<T, R, C>,
) -> Result<(), ModelError> {
    if m.iter().all(nalgebra::ComplexField::is_finite) {
        Ok(())
    } else {
        Err(ModelError::NotFinite { matrix })
    }
}

impl<T, F, const N: usize, const M: usize, const Q: usize, const W: usize>
    LtiAgent<T, F, N, M, Q, W>
where
    T: Real,
    F: Fn(&SVector<T, N>) -> SVector<T, Q>,
{
    /// The agent with the matrices `A`, `B`, `B₁`, `D` and the nonlinearity `f`.
    ///
    /// # Errors
    /// [`ModelError::NotFinite`] for a matrix with a NaN or infinite entry.
    pub fn try_new(
        a: SMatrix<T, N, N>,
        b: SMatrix<T, N, M>,
        b1: SMatrix<T, N, Q>,
        d: SMatrix<T, N, W>,
        f: F,
    ) -> Result<Self, ModelError> {
        finite("A", &a)?;
        finite("B", &b)?;
        finite("B1", &b1)?;
        finite("D", &d)?;
        Ok(Self { a, b, b1, d, f })
    }

    /// `A`.
    pub fn a(&self) -> &SMatrix<T, N, N> {
        &self.a
    }

    /// `B`.
    pub fn b(&self) -> &SMatrix<T, N, M> {
        &self.b
    }
}

impl<T, F, const N: usize, const M: usize, const Q: usize, const W: usize> Plant<T>
    for LtiAgent<T, F, N, M, Q, W>
where
    T: Real,
    F: Fn(&SVector<T, N>) -> SVector<T, Q>,
{
    type State = SVector<T, N>;
    type Input = (SVector<T, M>, SVector<T, W>);

    #[inline]
    fn derivative(
        &self,
        _t: T,
        x: &SVector<T, N>,
        (u, omega): &(SVector<T, M>, SVector<T, W>),
    ) -> SVector<T, N> {
        self.a * x + self.b * u + self.b1 * (self.f)(x) + self.d * omega
    }
}
