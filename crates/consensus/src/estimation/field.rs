//! The quadratic field of (4.1) that the sensing agents measure.
//!
//! Every agent measures `yᵢ = F(θᵢ)` at its own position `θᵢ ∈ ℝᴺ` \[m\]:
//! ```text
//! F(θ) = (θ − θ*)ᵀ H (θ − θ*) + c₁                                   (4.1), (4.3)
//! ```
//! with the source at `θ*` \[m\], the symmetric matrix `H` \[u/m²\] and the offset
//! `c₁` \[u\] (`u` is the unit of the measured quantity).

use core::fmt;

use formation_law::Real;
use nalgebra::{SMatrix, SVector};

use super::error::to_f64;

/// Why a [`QuadraticField`] (or the parameters of one, see
/// [`Parametrization::parameters`](super::Parametrization::parameters)) was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum FieldError {
    /// An entry of `H`, of `θ*` or the offset `c₁` is NaN or infinite.
    NotFinite {
        /// `"hessian"`, `"source"` or `"offset"`.
        name: &'static str,
        /// The entry's row (0 for the offset).
        row: usize,
        /// The entry's column (0 for vectors and the offset).
        col: usize,
        /// The rejected value.
        value: f64,
    },
    /// `H` is not symmetric: `H[row][col] ≠ H[col][row]` beyond rounding (`8 ε`
    /// relative).
    NotSymmetric {
        /// The entry's row.
        row: usize,
        /// The entry's column.
        col: usize,
        /// `H[row][col]`.
        value: f64,
        /// `H[col][row]`.
        mirror: f64,
    },
    /// The parametrization assumes a diagonal `H` (4.8), and `H[row][col] ≠ 0`.
    NotDiagonal {
        /// The entry's row.
        row: usize,
        /// The entry's column.
        col: usize,
        /// The off-diagonal value.
        value: f64,
    },
    /// The parametrization assumes `H = I` (4.78), and `H[row][col]` differs.
    NotIdentity {
        /// The entry's row.
        row: usize,
        /// The entry's column.
        col: usize,
        /// The entry's value.
        value: f64,
    },
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite {
                name,
                row,
                col,
                value,
            } => write!(f, "{name}[{row}][{col}] = {value}, expected a finite value"),
            Self::NotSymmetric {
                row,
                col,
                value,
                mirror,
            } => write!(
                f,
                "hessian is not symmetric: H[{row}][{col}] = {value} but H[{col}][{row}] = {mirror}"
            ),
            Self::NotDiagonal { row, col, value } => write!(
                f,
                "hessian H[{row}][{col}] = {value}, but the diagonal parametrization (4.8) needs 0"
            ),
            Self::NotIdentity { row, col, value } => write!(
                f,
                "hessian H[{row}][{col}] = {value}, but the isotropic field (4.78) has H = I"
            ),
        }
    }
}

impl core::error::Error for FieldError {}

/// The quadratic field `F(θ) = (θ − θ*)ᵀH(θ − θ*) + c₁` of (4.1) on ℝᴺ.
///
/// `H` is symmetric (checked); it need not be definite (a source, a sink or a saddle).
///
/// # Examples
/// The field of (4.10) with `a = 2, b = 1, c = 0.5` and the source at `(1, −1)`:
/// ```
/// use formation_consensus::estimation::QuadraticField;
/// use nalgebra::{Matrix2, Vector2};
/// let field = QuadraticField::try_new(
///     Matrix2::new(2.0, 0.5, 0.5, 1.0),
///     Vector2::new(1.0, -1.0),
///     3.0,
/// )?;
/// assert_eq!(field.value(&Vector2::new(1.0, -1.0)), 3.0); // c₁ at the source
/// assert_eq!(field.value(&Vector2::new(2.0, -1.0)), 5.0); // a·1² + c₁
/// # Ok::<(), formation_consensus::estimation::FieldError>(())
/// ```
///
/// # Misprints
/// * (4.3) writes the measurement as `Dᵢ = F(θᵢ)` and (4.4) then differentiates
///   `Dᵢ²` as if `Dᵢ` were a distance, so that `2DᵢḊᵢ = 2θ̃̇ᵢᵀHθ̃ᵢ` holds only for
///   `Dᵢ² = F(θᵢ)`. The model implemented is the one (4.5)–(4.10) use:
///   `yᵢ = F(θᵢ)` and `ẏᵢ = ΦᵢᵀΞ`, the constant `c₁` (and `θ*ᵀHθ*`) removed by the
///   high-pass filter `s/(s + a)`.
/// * The text calls `H` "the Hessian matrix of the field (`∇²F = H`)"; with (4.1) the
///   second derivative of `F` is `2H`. This crate keeps the thesis' name: the
///   *Hessian* of a field is its `H`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticField<T: Real, const N: usize> {
    hessian: SMatrix<T, N, N>,
    source: SVector<T, N>,
    offset: T,
}

impl<T: Real, const N: usize> QuadraticField<T, N> {
    /// The field with matrix `H` \[u/m²\], source `θ*` \[m\] and offset `c₁` \[u\]; the
    /// symmetric part `½(H + Hᵀ)` is kept.
    ///
    /// # Errors
    /// [`FieldError::NotFinite`] for a NaN or infinite entry;
    /// [`FieldError::NotSymmetric`] if `H` is not symmetric to rounding.
    pub fn try_new(
        hessian: SMatrix<T, N, N>,
        source: SVector<T, N>,
        offset: T,
    ) -> Result<Self, FieldError> {
        check_matrix(&hessian)?;
        for (row, &s) in source.iter().enumerate() {
            if !s.is_finite() {
                return Err(FieldError::NotFinite {
                    name: "source",
                    row,
                    col: 0,
                    value: to_f64(s),
                });
            }
        }
        if !offset.is_finite() {
            return Err(FieldError::NotFinite {
                name: "offset",
                row: 0,
                col: 0,
                value: to_f64(offset),
            });
        }
        Ok(Self {
            hessian: (hessian + hessian.transpose()) * T::lit(0.5),
            source,
            offset,
        })
    }

    /// `F(θ)` \[u\] at the position `θ` \[m\].
    #[inline]
    pub fn value(&self, position: &SVector<T, N>) -> T {
        let d = position - self.source;
        d.dot(&(self.hessian * d)) + self.offset
    }

    /// `∇F(θ) = 2H(θ − θ*)` \[u/m\].
    #[inline]
    pub fn gradient(&self, position: &SVector<T, N>) -> SVector<T, N> {
        self.hessian * (position - self.source) * T::lit(2.0)
    }

    /// The matrix `H` \[u/m²\] (symmetric).
    pub fn hessian(&self) -> &SMatrix<T, N, N> {
        &self.hessian
    }

    /// The source position `θ*` \[m\].
    pub fn source(&self) -> &SVector<T, N> {
        &self.source
    }

    /// The offset `c₁` \[u\].
    pub fn offset(&self) -> T {
        self.offset
    }

    /// The same field with its source moved to `source` \[m\] (a drifting source,
    /// (4.78)–(4.82)).
    ///
    /// # Errors
    /// [`FieldError::NotFinite`] for a NaN or infinite coordinate.
    pub fn with_source(&self, source: SVector<T, N>) -> Result<Self, FieldError> {
        Self::try_new(self.hessian, source, self.offset)
    }
}

/// Finite and symmetric to rounding.
fn check_matrix<T: Real, const N: usize>(h: &SMatrix<T, N, N>) -> Result<(), FieldError> {
    let tol = T::eps() * T::lit(8.0);
    for row in 0..N {
        for col in 0..N {
            let (v, m) = (h[(row, col)], h[(col, row)]);
            if !v.is_finite() {
                return Err(FieldError::NotFinite {
                    name: "hessian",
                    row,
                    col,
                    value: to_f64(v),
                });
            }
            if (v - m).abs() > tol * (v.abs() + m.abs()) {
                return Err(FieldError::NotSymmetric {
                    row,
                    col,
                    value: to_f64(v),
                    mirror: to_f64(m),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

    #[test]
    fn value_and_gradient_match_the_quadratic_form() {
        let h = Matrix3::<f64>::new(2.0, 0.3, -0.1, 0.3, 1.0, 0.2, -0.1, 0.2, 0.5);
        let f = QuadraticField::try_new(h, Vector3::new(1.0, 2.0, -1.0), 0.7).unwrap();
        let x = Vector3::new(0.5, -0.3, 2.0);
        let d = x - Vector3::new(1.0, 2.0, -1.0);
        assert!((f.value(&x) - ((d.transpose() * h * d)[0] + 0.7)).abs() < 1e-12);
        // central differences of the value
        let e = 1e-6;
        for k in 0..3 {
            let dx = Vector3::ith(k, e);
            let fd = (f.value(&(x + dx)) - f.value(&(x - dx))) / (2.0 * e);
            assert!((fd - f.gradient(&x)[k]).abs() < 1e-8);
        }
    }

    #[test]
    fn bad_fields_are_refused_naming_the_entry() {
        let e = QuadraticField::try_new(Matrix2::new(1.0, 0.5, 0.4, 1.0), Vector2::zeros(), 0.0)
            .unwrap_err();
        assert_eq!(
            e,
            FieldError::NotSymmetric {
                row: 0,
                col: 1,
                value: 0.5,
                mirror: 0.4
            }
        );
        let e = QuadraticField::try_new(Matrix2::identity(), Vector2::new(0.0, f64::NAN), 0.0)
            .unwrap_err();
        assert!(e.to_string().starts_with("source[1][0] = NaN"), "{e}");
        let e =
            QuadraticField::<f32, 2>::try_new(Matrix2::identity(), Vector2::zeros(), f32::INFINITY)
                .unwrap_err();
        assert!(matches!(e, FieldError::NotFinite { name: "offset", .. }));
    }
}
