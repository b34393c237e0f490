//! What the seeking laws share: the choice between a maximum and a minimum, the error
//! their builders report, and the certificate of an estimated source.

use core::fmt;

use formation_law::{Figures, Real};
use nalgebra::SVector;

use crate::ParameterError;
use crate::dither::DitherError;

/// Whether a law climbs to a maximum or descends to a minimum of what it measures.
///
/// The thesis folds the choice into the sign of the gain (`K` in (4.113)–(4.115): the
/// averaged error moves as `K Π H θ̃`, stable for `K > 0` at a maximum, `H < 0`, and for
/// `K < 0` at a minimum). The laws here take a positive gain and this explicit goal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Goal {
    /// Climb to a maximum (a source of a concentration, the peak of a signal).
    Maximize,
    /// Descend to a minimum (a cost).
    Minimize,
}

impl Goal {
    /// `+1` to maximize, `−1` to minimize: the sign the gain takes in the update.
    #[inline]
    pub fn sign<T: Real>(self) -> T {
        match self {
            Self::Maximize => T::one(),
            Self::Minimize => -T::one(),
        }
    }
}

/// A seeking law's builder refused its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SeekerError {
    /// A scalar gain or parameter.
    Parameter(ParameterError),
    /// The dither.
    Dither(DitherError),
}

impl fmt::Display for SeekerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter(e) => e.fmt(f),
            Self::Dither(e) => write!(f, "dither: {e}"),
        }
    }
}

impl core::error::Error for SeekerError {}

impl From<ParameterError> for SeekerError {
    fn from(e: ParameterError) -> Self {
        Self::Parameter(e)
    }
}

impl From<DitherError> for SeekerError {
    fn from(e: DitherError) -> Self {
        Self::Dither(e)
    }
}

/// What an observer knows of one agent of a source-estimating network: its estimate
/// `θ̂ᵢ` and the true source `θ*`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimated<T, const N: usize> {
    /// The agent's estimate `θ̂ᵢ`.
    pub estimate: SVector<T, N>,
    /// The true source (or extremum) `θ*`.
    pub source: SVector<T, N>,
}

/// Running sums of the estimation certificate: `Σᵢ ‖θ̂ᵢ − θ*‖²` and
/// `Σᵢ Σⱼ aᵢⱼ ‖θ̂ᵢ − θ̂ⱼ‖²`.
pub type EstimateSums<T> = (T, T);

/// Adds agent `own`'s terms to the sums of the estimation Lyapunov function
/// `V = ½ Σᵢ ‖θ̂ᵢ − θ*‖²` and the disagreement `Σᵢ Σⱼ aᵢⱼ ‖θ̂ᵢ − θ̂ⱼ‖²`.
pub(crate) fn accumulate_estimates<'a, T: Real, const N: usize, I>(
    sums: &mut EstimateSums<T>,
    own: &'a Estimated<T, N>,
    neighbours: I,
) where
    I: Iterator<Item = (T, &'a Estimated<T, N>)>,
{
    sums.0 += (own.estimate - own.source).norm_squared();
    for (a, other) in neighbours {
        sums.1 += a * (own.estimate - other.estimate).norm_squared();
    }
}

/// The figures from the sums: `V = ½ Σᵢ ‖θ̂ᵢ − θ*‖²` and the disagreement.
pub(crate) fn estimate_figures<T: Real>(sums: &EstimateSums<T>) -> Figures<T> {
    Figures {
        lyapunov: sums.0 * T::lit(0.5),
        disagreement: sums.1,
    }
}

/// Implements `Certificate` on a law over [`Estimated`] agents.
macro_rules! estimate_certificate {
    ($ty:ident) => {
        impl<T: formation_law::Real, const N: usize> formation_law::Certificate<T> for $ty<T, N> {
            type Agent = $crate::seeker::Estimated<T, N>;
            type Sums = $crate::seeker::EstimateSums<T>;

            fn accumulate<'a, I>(&self, sums: &mut Self::Sums, own: &'a Self::Agent, neighbours: I)
            where
                I: Iterator<Item = (T, &'a Self::Agent)> + Clone,
            {
                $crate::seeker::accumulate_estimates(sums, own, neighbours);
            }

            fn figures(&self, sums: &Self::Sums) -> formation_law::Figures<T> {
                $crate::seeker::estimate_figures(sums)
            }
        }
    };
}
pub(crate) use estimate_certificate;
