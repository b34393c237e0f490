//! The convergence conditions of the analytic camouflage laws (4.145)–(4.151).
//!
//! Outside the radius `r̄`, the gain (4.146) makes the bracket of (4.145) at least
//! `c̄` \[1/m\], so (4.147), in physical time (`v_c` the chaser's speed; the thesis sets
//! `v_c = 1`):
//! ```text
//! Ṗ ≤ −C (1 − P²) + ε,   C = v_c c̄  [1/s]
//! ```
//! and by comparison (4.148)–(4.149), for `|P₀| < κ = √(1 − ε/C)`:
//! ```text
//! P(t) ≤ κ tanh(atanh(P₀/κ) − √(C(C − ε)) t)
//! ```
//! The chaser stays outside `r̄` at least `T₁ = (‖r̂(0)‖ − r̄)/(v_c + v_e)` (4.150), and
//! the bound reaches `−1 + ε₁` at
//! ```text
//! T* = (atanh(P₀/κ) − atanh((ε₁ − 1)/κ)) / √(C(C − ε))        (4.151)
//! ```
//! which needs `1 − ε₁ < κ`; camouflage to within `ε₁` is guaranteed if `T* ≤ T₁`.

use core::fmt;

use formation_law::Real;

use crate::ParameterError;
use crate::error::{positive, to_f64};

/// A bound refused its arguments.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum BoundError {
    /// A scalar argument.
    Parameter(ParameterError),
    /// `ε ≥ C`: the comparison bound does not decrease.
    NotDecreasing {
        /// `ε` \[1/s\].
        epsilon: f64,
        /// `C` \[1/s\].
        rate: f64,
    },
    /// `|P₀| ≥ κ = √(1 − ε/C)`: outside the bound's basin (it grows from there).
    OutsideBasin {
        /// `P₀`.
        alignment: f64,
        /// `κ`.
        limit: f64,
    },
    /// `1 − ε₁ ≥ κ`: the bound never comes within `ε₁` of `−1`.
    Unreachable {
        /// `ε₁`.
        tolerance: f64,
        /// `κ`.
        limit: f64,
    },
    /// `‖r̂(0)‖ ≤ r̄`: the chaser starts inside the radius.
    InsideRadius,
}

impl fmt::Display for BoundError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter(e) => e.fmt(f),
            Self::NotDecreasing { epsilon, rate } => {
                write!(f, "epsilon = {epsilon}, expected < rate = {rate}")
            }
            Self::OutsideBasin { alignment, limit } => {
                write!(f, "alignment = {alignment}, expected |P0| < {limit}")
            }
            Self::Unreachable { tolerance, limit } => {
                write!(
                    f,
                    "tolerance = {tolerance}, expected 1 − tolerance < {limit}"
                )
            }
            Self::InsideRadius => write!(f, "initial distance ≤ radius"),
        }
    }
}

impl core::error::Error for BoundError {}

impl From<ParameterError> for BoundError {
    fn from(e: ParameterError) -> Self {
        Self::Parameter(e)
    }
}

/// The gain (4.146) `k₁ = ((1 + ν)/(1 − ν)) ((1 + ν)/r̄ + c̄)` \[1/m\] for the speed
/// ratio `ν = v_e/v_c`, the radius `r̄` \[m\] and the margin `c̄` \[1/m\].
///
/// # Errors
/// [`BoundError::Parameter`] unless `0 ≤ ν < 1`, `r̄ > 0`, `c̄ > 0`.
///
/// # Examples
/// ```
/// use formation_extremum::camouflage::bound::camouflage_gain;
/// assert!((camouflage_gain(0.5_f64, 1.0, 1.0)? - 3.0 * 2.5).abs() < 1e-15);
/// # Ok::<(), formation_extremum::camouflage::bound::BoundError>(())
/// ```
pub fn camouflage_gain<T: Real>(ratio: T, radius: T, margin: T) -> Result<T, BoundError> {
    if !(ratio >= T::zero() && ratio < T::one()) {
        return Err(ParameterError::OutOfRange {
            name: "ratio",
            value: to_f64(ratio),
            low: 0.0,
            high: 1.0,
        }
        .into());
    }
    let r = positive("radius", radius)?;
    let c = positive("margin", margin)?;
    let one = T::one();
    Ok((one + ratio) / (one - ratio) * ((one + ratio) / r + c))
}

fn limit<T: Real>(rate: T, epsilon: T) -> Result<T, BoundError> {
    let c = positive("rate", rate)?;
    if !(epsilon.is_finite() && epsilon >= T::zero()) {
        return Err(ParameterError::Negative {
            name: "epsilon",
            value: to_f64(epsilon),
        }
        .into());
    }
    if epsilon >= c {
        return Err(BoundError::NotDecreasing {
            epsilon: to_f64(epsilon),
            rate: to_f64(c),
        });
    }
    Ok((T::one() - epsilon / c).sqrt())
}

/// The comparison bound (4.149) on `P(t)` from `P(0) = P₀`, with the rate
/// `C = v_c c̄` \[1/s\] and `ε` \[1/s\], at time `t ≥ 0` \[s\].
///
/// # Errors
/// [`BoundError::NotDecreasing`] if `ε ≥ C`; [`BoundError::OutsideBasin`] if
/// `|P₀| ≥ √(1 − ε/C)`; [`BoundError::Parameter`] for a non-positive `C` or a negative
/// `ε`.
///
/// # Examples
/// ```
/// use formation_extremum::camouflage::bound::alignment_bound;
/// // ε = 0: P(t) ≤ tanh(atanh(P₀) − C t)
/// let p = alignment_bound(0.5_f64, 2.0, 0.0, 1.0)?;
/// assert!((p - (0.5_f64.atanh() - 2.0).tanh()).abs() < 1e-15);
/// # Ok::<(), formation_extremum::camouflage::bound::BoundError>(())
/// ```
pub fn alignment_bound<T: Real>(alignment: T, rate: T, epsilon: T, t: T) -> Result<T, BoundError> {
    let k = limit(rate, epsilon)?;
    if alignment.abs() >= k || !alignment.is_finite() {
        return Err(BoundError::OutsideBasin {
            alignment: to_f64(alignment),
            limit: to_f64(k),
        });
    }
    Ok(k * ((alignment / k).atanh() - (rate * (rate - epsilon)).sqrt() * t).tanh())
}

/// `T₁ = (‖r̂(0)‖ − r̄)/(v_c + v_e)` \[s\] (4.150): the least time the chaser stays
/// outside `r̄`.
///
/// # Errors
/// [`BoundError::InsideRadius`] if `‖r̂(0)‖ ≤ r̄`; [`BoundError::Parameter`] for
/// non-positive speeds or radius.
pub fn time_outside<T: Real>(
    distance: T,
    radius: T,
    chaser_speed: T,
    evader_speed: T,
) -> Result<T, BoundError> {
    let r = positive("radius", radius)?;
    let vc = positive("chaser_speed", chaser_speed)?;
    if !(evader_speed.is_finite() && evader_speed >= T::zero()) {
        return Err(ParameterError::Negative {
            name: "evader_speed",
            value: to_f64(evader_speed),
        }
        .into());
    }
    if !(distance.is_finite() && distance > r) {
        return Err(BoundError::InsideRadius);
    }
    Ok((distance - r) / (vc + evader_speed))
}

/// `T*` of (4.151): when the bound (4.149) reaches `−1 + ε₁`.
///
/// # Errors
/// As [`alignment_bound`]; [`BoundError::Unreachable`] if `1 − ε₁ ≥ √(1 − ε/C)`;
/// [`BoundError::Parameter`] unless `ε₁ > 0`. Zero if `P₀ ≤ −1 + ε₁` already.
///
/// # Examples
/// ```
/// use formation_extremum::camouflage::bound::{alignment_bound, time_to_camouflage};
/// let t = time_to_camouflage(0.2_f64, 1.0, 0.01, 0.1)?;
/// assert!((alignment_bound(0.2, 1.0, 0.01, t)? - (-0.9)).abs() < 1e-12);
/// # Ok::<(), formation_extremum::camouflage::bound::BoundError>(())
/// ```
pub fn time_to_camouflage<T: Real>(
    alignment: T,
    rate: T,
    epsilon: T,
    tolerance: T,
) -> Result<T, BoundError> {
    let k = limit(rate, epsilon)?;
    if alignment.abs() >= k || !alignment.is_finite() {
        return Err(BoundError::OutsideBasin {
            alignment: to_f64(alignment),
            limit: to_f64(k),
        });
    }
    let tolerance = positive("tolerance", tolerance)?;
    if T::one() - tolerance >= k {
        return Err(BoundError::Unreachable {
            tolerance: to_f64(tolerance),
            limit: to_f64(k),
        });
    }
    let target = tolerance - T::one();
    if target >= alignment {
        return Ok(T::zero());
    }
    Ok(((alignment / k).atanh() - (target / k).atanh()) / (rate * (rate - epsilon)).sqrt())
}
