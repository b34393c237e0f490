//! Why a set of synchronization gains was rejected.

use core::fmt;

use crate::dynamics::InertiaError;

/// Why [`SyncGains`](super::SyncGains), [`Inertia`](super::Inertia),
/// [`Adaptation`](super::Adaptation), [`SmoothRobust`](super::SmoothRobust),
/// [`SignRobust`](super::SignRobust) or [`UltimateBound`](super::UltimateBound)
/// refused a value. Every variant names the gain and carries the offending value.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum GainError {
    /// The gain is NaN or infinite.
    NotFinite {
        /// The gain's name as in the thesis (`"mu"`, `"alpha"`, …).
        gain: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The gain must be strictly positive.
    NotPositive {
        /// The gain's name.
        gain: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The gain must be non-negative.
    Negative {
        /// The gain's name.
        gain: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The condition `μ l ≥ 1/(2α)` of Theorems 3.1–3.3 fails.
    TheoremCondition {
        /// The product `μ l`.
        mu_l: f64,
        /// The required lower bound `1/(2α)`.
        required: f64,
    },
    /// The inertia matrix is not symmetric (from
    /// [`InertiaError::NotSymmetric`]): beyond `√ε · max|Jᵢⱼ|`.
    InertiaNotSymmetric {
        /// The largest offending difference `J[row][col] − J[col][row]`.
        asymmetry: f64,
    },
    /// The inertia matrix is not positive definite (from
    /// [`InertiaError::NotPositiveDefinite`]): a Cholesky pivot, the ratio of two
    /// consecutive leading principal minors, is not positive.
    InertiaNotPositiveDefinite {
        /// The order (1, 2 or 3) of the leading principal minor whose pivot failed.
        order: u8,
        /// The failed Cholesky pivot.
        minor: f64,
    },
    /// The decay rate `β` of the ultimate bound (3.87) is not positive: it needs
    /// `μ l > 1/(2α)` strictly.
    NoDecay {
        /// The computed `β`.
        beta: f64,
    },
    /// A gain block the law needs was not given (a [`SyncLaw`](super::SyncLaw) built
    /// from [`SyncParameters`](super::SyncParameters)).
    Missing {
        /// The missing gain (`"inertia"`, `"delta"`, `"epsilon"`).
        gain: &'static str,
        /// The law that needs it (its scenario name).
        law: &'static str,
    },
}

impl fmt::Display for GainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite { gain, value } => write!(f, "gain `{gain}` = {value} is not finite"),
            Self::NotPositive { gain, value } => {
                write!(f, "gain `{gain}` = {value} must be strictly positive")
            }
            Self::Negative { gain, value } => {
                write!(f, "gain `{gain}` = {value} must be non-negative")
            }
            Self::TheoremCondition { mu_l, required } => write!(
                f,
                "gains `mu`·`l` = {mu_l} break the condition μ l ≥ 1/(2α) = {required} of Theorems 3.1–3.3"
            ),
            Self::InertiaNotSymmetric { asymmetry } => write!(
                f,
                "gain `inertia` is not symmetric: J[i][j] − J[j][i] = {asymmetry:e}"
            ),
            Self::InertiaNotPositiveDefinite { order, minor } => write!(
                f,
                "gain `inertia` is not positive definite: Cholesky pivot {order} = {minor:e}"
            ),
            Self::NoDecay { beta } => write!(
                f,
                "ultimate bound (3.87) has decay rate β = {beta} ≤ 0: it needs μ l > 1/(2α)"
            ),
            Self::Missing { gain, law } => {
                write!(f, "gain `{gain}` is missing: law \"{law}\" needs it")
            }
        }
    }
}

impl core::error::Error for GainError {}

/// An inertia rejected by [`Inertia::try_new`](crate::dynamics::Inertia::try_new), as a
/// gain error naming `"inertia"`.
impl From<InertiaError> for GainError {
    fn from(e: InertiaError) -> Self {
        match e {
            InertiaError::NonFinite { value, .. } => Self::NotFinite {
                gain: "inertia",
                value,
            },
            InertiaError::NotSymmetric { asymmetry, .. } => Self::InertiaNotSymmetric { asymmetry },
            InertiaError::NotPositiveDefinite { pivot, value } => {
                Self::InertiaNotPositiveDefinite {
                    order: u8::try_from(pivot).unwrap_or(u8::MAX),
                    minor: value,
                }
            }
        }
    }
}
