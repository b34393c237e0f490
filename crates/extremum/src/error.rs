//! The parameter checks every constructor of the crate shares.
//!
//! Each constructor returns an error of its own operation (a filter's, a dither's, a
//! law's); the scalar checks they all make report through [`ParameterError`], which the
//! operation errors wrap with `From`.

use core::fmt;

use formation_law::Real;

/// A scalar parameter a constructor refused: its name and its value.
///
/// # Examples
/// ```
/// use formation_extremum::ParameterError;
/// use formation_extremum::filter::LowPass;
/// let e = LowPass::try_new(-1.0_f64).unwrap_err();
/// assert_eq!(e, ParameterError::NotPositive { name: "cutoff", value: -1.0 });
/// assert_eq!(e.to_string(), "cutoff = -1, expected a finite value > 0");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ParameterError {
    /// The value must be finite and positive.
    NotPositive {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The value must be finite.
    NotFinite {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The value must be finite and not negative.
    Negative {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The value must lie in the open interval `(low, high)`.
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The interval's lower end (excluded).
        low: f64,
        /// The interval's upper end (excluded).
        high: f64,
    },
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive { name, value } => {
                write!(f, "{name} = {value}, expected a finite value > 0")
            }
            Self::NotFinite { name, value } => {
                write!(f, "{name} = {value}, expected a finite value")
            }
            Self::Negative { name, value } => {
                write!(f, "{name} = {value}, expected a finite value ≥ 0")
            }
            Self::OutOfRange {
                name,
                value,
                low,
                high,
            } => write!(f, "{name} = {value}, expected a value in ({low}, {high})"),
        }
    }
}

impl core::error::Error for ParameterError {}

/// `x` as an `f64` for an error report (NaN if it has no `f64` value).
pub(crate) fn to_f64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert(x).unwrap_or(f64::NAN)
}

/// `x` if it is finite and positive.
pub(crate) fn positive<T: Real>(name: &'static str, x: T) -> Result<T, ParameterError> {
    if x.is_finite() && x > T::zero() {
        Ok(x)
    } else {
        Err(ParameterError::NotPositive {
            name,
            value: to_f64(x),
        })
    }
}

/// `x` if it is finite.
pub(crate) fn finite<T: Real>(name: &'static str, x: T) -> Result<T, ParameterError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ParameterError::NotFinite {
            name,
            value: to_f64(x),
        })
    }
}

/// `x` if it is finite and not negative.
pub(crate) fn non_negative<T: Real>(name: &'static str, x: T) -> Result<T, ParameterError> {
    if x.is_finite() && x >= T::zero() {
        Ok(x)
    } else {
        Err(ParameterError::Negative {
            name,
            value: to_f64(x),
        })
    }
}

/// Every component of `v` finite.
pub(crate) fn all_finite<T: Real, const R: usize, const C: usize>(
    name: &'static str,
    v: &nalgebra::SMatrix<T, R, C>,
) -> Result<(), ParameterError> {
    match v.iter().find(|x| !x.is_finite()) {
        None => Ok(()),
        Some(x) => Err(ParameterError::NotFinite {
            name,
            value: to_f64(*x),
        }),
    }
}

/// Every component of `v` finite and positive.
pub(crate) fn all_positive<T: Real, const R: usize, const C: usize>(
    name: &'static str,
    v: &nalgebra::SMatrix<T, R, C>,
) -> Result<(), ParameterError> {
    match v.iter().find(|x| !(x.is_finite() && **x > T::zero())) {
        None => Ok(()),
        Some(x) => Err(ParameterError::NotPositive {
            name,
            value: to_f64(*x),
        }),
    }
}
