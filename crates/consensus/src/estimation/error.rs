//! Why a gain, a filter, a field or a regression sample was refused.
//!
//! One `Copy` enum per operation; every variant names the offending quantity and carries
//! its value (converted to `f64`, so that `f32` and `f64` laws report alike).

use core::fmt;

use formation_law::Real;

/// `x` as an `f64` for an error report (NaN if it has no `f64` value).
pub(crate) fn to_f64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert(x).unwrap_or(f64::NAN)
}

/// Why an estimator's `try_new` refused a gain.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum GainError {
    /// A scalar gain is NaN, infinite, zero or negative.
    NotPositive {
        /// The gain's name (`"gamma"`, `"epsilon"`, …).
        gain: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A scalar gain is NaN, infinite or negative (zero is allowed).
    Negative {
        /// The gain's name.
        gain: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// An entry of a gain matrix is NaN or infinite.
    NotFinite {
        /// The matrix's name.
        gain: &'static str,
        /// The entry's row.
        row: usize,
        /// The entry's column.
        col: usize,
        /// The rejected value.
        value: f64,
    },
    /// A gain matrix is not symmetric: `G[row][col] ≠ G[col][row]` beyond rounding
    /// (`8 ε` relative).
    NotSymmetric {
        /// The matrix's name.
        gain: &'static str,
        /// The entry's row.
        row: usize,
        /// The entry's column.
        col: usize,
        /// `G[row][col]`.
        value: f64,
        /// `G[col][row]`.
        mirror: f64,
    },
    /// A gain matrix is not positive definite: pivot `pivot` (from 0) of its Cholesky
    /// factorization, the ratio of two consecutive leading principal minors, is
    /// `value ≤ 0`.
    NotPositiveDefinite {
        /// The matrix's name.
        gain: &'static str,
        /// The index of the failed pivot.
        pivot: usize,
        /// The failed pivot.
        value: f64,
    },
}

impl fmt::Display for GainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotPositive { gain, value } => {
                write!(f, "{gain} = {value}, expected a finite value > 0")
            }
            Self::Negative { gain, value } => {
                write!(f, "{gain} = {value}, expected a finite value ≥ 0")
            }
            Self::NotFinite {
                gain,
                row,
                col,
                value,
            } => write!(f, "{gain}[{row}][{col}] = {value}, expected a finite value"),
            Self::NotSymmetric {
                gain,
                row,
                col,
                value,
                mirror,
            } => write!(
                f,
                "{gain} is not symmetric: {gain}[{row}][{col}] = {value} but {gain}[{col}][{row}] = {mirror}"
            ),
            Self::NotPositiveDefinite { gain, pivot, value } => write!(
                f,
                "{gain} is not positive definite: Cholesky pivot {pivot} is {value}"
            ),
        }
    }
}

impl core::error::Error for GainError {}

/// Why a regression sample `(φ, z)` was refused
/// ([`Regression::try_new`](super::Regression::try_new),
/// [`DataMemory::record`](super::DataMemory::record)).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum RegressionError {
    /// An entry of the regressor `φ` is NaN or infinite.
    RegressorNotFinite {
        /// The entry's index.
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// The measurement `z` is NaN or infinite.
    MeasurementNotFinite {
        /// The rejected value.
        value: f64,
    },
    /// The memory already holds `u32::MAX` samples.
    MemoryFull,
}

impl fmt::Display for RegressionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::RegressorNotFinite { index, value } => {
                write!(f, "regressor φ[{index}] = {value}, expected a finite value")
            }
            Self::MeasurementNotFinite { value } => {
                write!(f, "measurement z = {value}, expected a finite value")
            }
            Self::MemoryFull => write!(f, "the data memory already holds u32::MAX samples"),
        }
    }
}

impl core::error::Error for RegressionError {}

/// Why a filter pole or sampling step was refused
/// ([`FilterPole::try_new`](super::FilterPole::try_new),
/// [`DiscreteFilter::try_new`](super::DiscreteFilter::try_new)).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum FilterError {
    /// The pole `a` \[1/s\] or the step `h` \[s\] is NaN, infinite, zero or negative.
    NotPositive {
        /// `"pole"` or `"step"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
}

impl fmt::Display for FilterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotPositive { name, value } => {
                write!(f, "{name} = {value}, expected a finite value > 0")
            }
        }
    }
}

impl core::error::Error for FilterError {}

/// A symmetric positive definite gain matrix, checked (finite, symmetric to `8 ε`
/// relative, every Cholesky pivot positive), and its inverse.
pub(crate) fn positive_definite<T: Real, const P: usize>(
    gain: &'static str,
    m: &nalgebra::SMatrix<T, P, P>,
) -> Result<(nalgebra::SMatrix<T, P, P>, nalgebra::SMatrix<T, P, P>), GainError> {
    let tol = T::eps() * T::lit(8.0);
    for row in 0..P {
        for col in 0..P {
            let (v, w) = (m[(row, col)], m[(col, row)]);
            if !v.is_finite() {
                return Err(GainError::NotFinite {
                    gain,
                    row,
                    col,
                    value: to_f64(v),
                });
            }
            if (v - w).abs() > tol * (v.abs() + w.abs()) {
                return Err(GainError::NotSymmetric {
                    gain,
                    row,
                    col,
                    value: to_f64(v),
                    mirror: to_f64(w),
                });
            }
        }
    }
    let sym = (m + m.transpose()) * T::lit(0.5);
    // The pivots, for the error report; nalgebra's factorization gives the inverse.
    let mut l = nalgebra::SMatrix::<T, P, P>::zeros();
    for j in 0..P {
        let mut d = sym[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        let dj = if d > T::zero() {
            d.sqrt()
        } else {
            return Err(GainError::NotPositiveDefinite {
                gain,
                pivot: j,
                value: to_f64(d),
            });
        };
        l[(j, j)] = dj;
        for i in j + 1..P {
            let mut s = sym[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / dj;
        }
    }
    let inverse = nalgebra::Cholesky::new(sym).map(|c| c.inverse()).ok_or(
        GainError::NotPositiveDefinite {
            gain,
            pivot: 0,
            value: f64::NAN,
        },
    )?;
    Ok((sym, inverse))
}

/// Positive-gain check shared by the constructors.
pub(crate) fn positive<T: Real>(gain: &'static str, value: T) -> Result<T, GainError> {
    if value.is_finite() && value > T::zero() {
        Ok(value)
    } else {
        Err(GainError::NotPositive {
            gain,
            value: to_f64(value),
        })
    }
}

/// Non-negative-gain check shared by the constructors.
pub(crate) fn non_negative<T: Real>(gain: &'static str, value: T) -> Result<T, GainError> {
    if value.is_finite() && value >= T::zero() {
        Ok(value)
    } else {
        Err(GainError::Negative {
            gain,
            value: to_f64(value),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_quantity_and_its_value() {
        let e = positive("gamma", -2.0_f64).unwrap_err();
        assert_eq!(e.to_string(), "gamma = -2, expected a finite value > 0");
        let e = non_negative("kappa", f32::NAN).unwrap_err();
        assert!(e.to_string().starts_with("kappa = NaN"), "{e}");
        let e = RegressionError::RegressorNotFinite {
            index: 3,
            value: f64::INFINITY,
        };
        assert_eq!(
            e.to_string(),
            "regressor φ[3] = inf, expected a finite value"
        );
        assert!(non_negative("kappa", 0.0_f64).is_ok());
    }
}
