//! Saturation and anti-windup for the seeking estimators: a box the estimate must stay
//! in, enforced by conditional integration (no windup past a bound) and by projection
//! after each step; and the norm saturation of a command.
//!
//! Conditional integration: at or beyond a bound, the component of the estimate's rate
//! that points further out is set to zero, so the integrator never accumulates past the
//! bound and leaves it as soon as the gradient turns back (the windup a clamped
//! integrator would have to unwind never builds up).
//!
//! # NaN policy
//! The bounds are validated when the box is built; a NaN estimate component is left
//! NaN by the projection (`clamp` keeps NaN) and its rate is left as it is.

use core::fmt;

use formation_law::Real;
use nalgebra::SVector;

use crate::error::to_f64;

/// A box `lower ≤ θ̂ ≤ upper` (per component; `±∞` leaves a side open).
///
/// # Examples
/// ```
/// use formation_extremum::saturation::EstimateBox;
/// use nalgebra::Vector2;
/// let b = EstimateBox::try_new(Vector2::new(-1.0, f64::NEG_INFINITY), Vector2::new(1.0, 0.0))?;
/// assert_eq!(b.project(&Vector2::new(2.0, 3.0)), Vector2::new(1.0, 0.0));
/// // at the upper bound, a rate pushing out is stopped, one pulling in is kept
/// let at = Vector2::new(1.0, -5.0);
/// assert_eq!(b.clamp_rate(&at, &Vector2::new(0.5, 0.5)), Vector2::new(0.0, 0.5));
/// assert_eq!(b.clamp_rate(&at, &Vector2::new(-0.5, 0.5)), Vector2::new(-0.5, 0.5));
/// # Ok::<(), formation_extremum::saturation::BoxError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimateBox<T, const N: usize> {
    lower: SVector<T, N>,
    upper: SVector<T, N>,
}

/// A box the constructor refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum BoxError {
    /// A bound is NaN.
    NotANumber {
        /// The component.
        component: usize,
    },
    /// `lower > upper` in a component.
    Empty {
        /// The component.
        component: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
}

impl fmt::Display for BoxError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotANumber { component } => {
                write!(f, "bound of component {component} is NaN")
            }
            Self::Empty {
                component,
                lower,
                upper,
            } => write!(
                f,
                "component {component}: lower = {lower} > upper = {upper}, expected lower ≤ upper"
            ),
        }
    }
}

impl core::error::Error for BoxError {}

impl<T: Real, const N: usize> EstimateBox<T, N> {
    /// The box `lower ≤ θ̂ ≤ upper`.
    ///
    /// # Errors
    /// [`BoxError::NotANumber`] for a NaN bound, [`BoxError::Empty`] if
    /// `lower > upper` in some component.
    pub fn try_new(lower: SVector<T, N>, upper: SVector<T, N>) -> Result<Self, BoxError> {
        for (component, (l, u)) in lower.iter().zip(upper.iter()).enumerate() {
            #[allow(clippy::eq_op)]
            if l != l || u != u {
                return Err(BoxError::NotANumber { component });
            }
            if l > u {
                return Err(BoxError::Empty {
                    component,
                    lower: to_f64(*l),
                    upper: to_f64(*u),
                });
            }
        }
        Ok(Self { lower, upper })
    }

    /// The lower bounds.
    pub fn lower(&self) -> &SVector<T, N> {
        &self.lower
    }

    /// The upper bounds.
    pub fn upper(&self) -> &SVector<T, N> {
        &self.upper
    }

    /// `θ̂` clamped into the box.
    #[inline]
    pub fn project(&self, estimate: &SVector<T, N>) -> SVector<T, N> {
        let mut out = *estimate;
        for ((o, l), u) in out.iter_mut().zip(self.lower.iter()).zip(self.upper.iter()) {
            if *o < *l {
                *o = *l;
            } else if *o > *u {
                *o = *u;
            }
        }
        out
    }

    /// The rate with its outward components zeroed where `θ̂` is at or beyond a bound
    /// (conditional integration).
    #[inline]
    pub fn clamp_rate(&self, estimate: &SVector<T, N>, rate: &SVector<T, N>) -> SVector<T, N> {
        let mut out = *rate;
        for (((r, x), l), u) in out
            .iter_mut()
            .zip(estimate.iter())
            .zip(self.lower.iter())
            .zip(self.upper.iter())
        {
            if (*x <= *l && *r < T::zero()) || (*x >= *u && *r > T::zero()) {
                *r = T::zero();
            }
        }
        out
    }
}

/// `v` scaled down to the norm `limit` if it is longer (the direction kept); a
/// non-finite or non-positive `limit` leaves `v` as it is.
///
/// # Examples
/// ```
/// use formation_extremum::saturation::saturate_norm;
/// use nalgebra::Vector2;
/// assert!((saturate_norm(&Vector2::new(3.0, 4.0_f64), 1.0) - Vector2::new(0.6, 0.8)).norm() < 1e-15);
/// assert_eq!(saturate_norm(&Vector2::new(0.3, 0.4_f64), 1.0), Vector2::new(0.3, 0.4));
/// ```
#[inline]
pub fn saturate_norm<T: Real, const N: usize>(v: &SVector<T, N>, limit: T) -> SVector<T, N> {
    let n = v.norm();
    if limit.is_finite() && limit > T::zero() && n > limit {
        v * (limit / n)
    } else {
        *v
    }
}

/// `x` clamped to `[−limit, limit]` (NaN stays NaN); a non-finite or non-positive
/// `limit` leaves `x`.
#[inline]
pub fn saturate<T: Real>(x: T, limit: T) -> T {
    if !(limit.is_finite() && limit > T::zero()) {
        x
    } else if x > limit {
        limit
    } else if x < -limit {
        -limit
    } else {
        x
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the claim
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn empty_and_nan_boxes_are_refused() {
        let e = EstimateBox::try_new(Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0_f64));
        assert!(matches!(e, Err(BoxError::Empty { component: 0, .. })));
        let e = EstimateBox::try_new(Vector2::new(0.0, f64::NAN), Vector2::new(1.0, 1.0));
        assert_eq!(e, Err(BoxError::NotANumber { component: 1 }));
    }

    #[test]
    fn saturation_keeps_the_sign_and_ignores_a_bad_limit() {
        assert_eq!(saturate(-3.0_f32, 2.0), -2.0);
        assert_eq!(saturate(3.0_f64, f64::NAN), 3.0);
        assert_eq!(
            saturate_norm(&Vector2::new(3.0, 4.0_f64), 0.0),
            Vector2::new(3.0, 4.0)
        );
    }
}
