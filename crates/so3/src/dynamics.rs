//! Rigid-body rotational dynamics: constant inertia (3.4) and time-varying inertia (3.90).
//!
//! An inertia matrix is validated once, in [`Inertia::try_new`] (finite, symmetric,
//! positive definite), which also factors it (Cholesky), so the right-hand sides below
//! are infallible, allocation-free and never divide by a non-positive pivot.
//!
//! # NaN policy
//! [`Inertia`] is always finite. NaN in a rate, torque or inertia-rate argument
//! propagates to the returned acceleration (NaN in, NaN out); nothing panics.
//!
//! # Examples
//! ```
//! use formation_so3::dynamics::{Inertia, angular_acceleration};
//! use nalgebra::Vector3;
//!
//! let j = Inertia::try_from_principal(&Vector3::new(1.0, 2.0, 3.0_f64)).unwrap();
//! let omega = Vector3::new(0.1, 0.2, 0.3);
//! let omega_dot = angular_acceleration(&j, &omega, &Vector3::zeros());
//! // Torque-free motion keeps the kinetic energy: Ωᵀ J Ω̇ = 0.
//! assert!((j.angular_momentum(&omega).dot(&omega_dot)).abs() < 1e-16);
//! ```

use core::cmp::Ordering;
use core::fmt;

use nalgebra::{Matrix3, Vector3};

use crate::Real;

/// Why a matrix was not accepted as an inertia by [`Inertia::try_new`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum InertiaError {
    /// Entry `(row, col)` (0-based) is NaN or infinite.
    NonFinite {
        /// Row of the offending entry (0-based).
        row: usize,
        /// Column of the offending entry (0-based).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// `|J[row][col] − J[col][row]|` exceeds `√ε · max|Jᵢⱼ|`.
    NotSymmetric {
        /// Row of the upper entry (0-based).
        row: usize,
        /// Column of the upper entry (0-based).
        col: usize,
        /// The difference `J[row][col] − J[col][row]`.
        asymmetry: f64,
    },
    /// The Cholesky pivot `pivot` (1, 2 or 3) is not above `8ε · max|Jᵢᵢ|`: the matrix
    /// is not (numerically) positive definite.
    NotPositiveDefinite {
        /// Which pivot failed (1, 2 or 3: the leading minor of that order).
        pivot: usize,
        /// The value of the failed pivot.
        value: f64,
    },
}

impl fmt::Display for InertiaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { row, col, value } => {
                write!(f, "inertia entry ({row}, {col}) = {value} is not finite")
            }
            Self::NotSymmetric {
                row,
                col,
                asymmetry,
            } => write!(
                f,
                "inertia is not symmetric: J[{row}][{col}] − J[{col}][{row}] = {asymmetry:e}"
            ),
            Self::NotPositiveDefinite { pivot, value } => write!(
                f,
                "inertia is not positive definite: Cholesky pivot {pivot} = {value:e}"
            ),
        }
    }
}

impl core::error::Error for InertiaError {}

/// A validated inertia matrix `J` [kg·m²]: finite, symmetric, positive definite, with
/// its Cholesky factor `J = L Lᵀ` kept for solving.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T: Real> {
    matrix: Matrix3<T>,
    /// Lower Cholesky factor; its diagonal is stored inverted.
    chol: Matrix3<T>,
}

/// # Construction
impl<T: Real> Inertia<T> {
    /// Validates and factors `matrix`.
    ///
    /// Accepts a matrix whose transposed entries differ by at most `√ε · max|Jᵢⱼ|`
    /// (rounding from rotating an inertia, `R J Rᵀ`) and stores its symmetric part.
    /// Physical realizability (the triangle inequality of the principal moments) is not
    /// required: the equations are well posed without it.
    ///
    /// # Errors
    /// [`InertiaError::NonFinite`], [`InertiaError::NotSymmetric`] or
    /// [`InertiaError::NotPositiveDefinite`].
    pub fn try_new(matrix: Matrix3<T>) -> Result<Self, InertiaError> {
        let mut scale = T::zero();
        for (idx, v) in matrix.iter().enumerate() {
            if !v.is_finite() {
                return Err(InertiaError::NonFinite {
                    row: idx % 3,
                    col: idx / 3,
                    value: to_f64(*v),
                });
            }
            scale = scale.max(v.abs());
        }
        let sym_tol = T::eps().sqrt() * scale;
        for (row, col, a, b) in [
            (0, 1, matrix.m12, matrix.m21),
            (0, 2, matrix.m13, matrix.m31),
            (1, 2, matrix.m23, matrix.m32),
        ] {
            if (a - b).abs().partial_cmp(&sym_tol) == Some(Ordering::Greater) {
                return Err(InertiaError::NotSymmetric {
                    row,
                    col,
                    asymmetry: to_f64(a - b),
                });
            }
        }
        let m = (matrix + matrix.transpose()) * T::lit(0.5);
        let diag_scale = m.m11.abs().max(m.m22.abs()).max(m.m33.abs());
        let floor = T::eps() * T::lit(8.0) * diag_scale;
        let check = |pivot: usize, d: T| {
            if d > floor && d > T::zero() {
                Ok(d)
            } else {
                Err(InertiaError::NotPositiveDefinite {
                    pivot,
                    value: to_f64(d),
                })
            }
        };
        let d1 = check(1, m.m11)?;
        let l11 = d1.sqrt();
        let l21 = m.m21 / l11;
        let l31 = m.m31 / l11;
        let d2 = check(2, m.m22 - l21 * l21)?;
        let l22 = d2.sqrt();
        let l32 = (m.m32 - l31 * l21) / l22;
        let d3 = check(3, m.m33 - l31 * l31 - l32 * l32)?;
        let l33 = d3.sqrt();
        let z = T::zero();
        let one = T::one();
        let chol = Matrix3::new(one / l11, z, z, l21, one / l22, z, l31, l32, one / l33);
        Ok(Self { matrix: m, chol })
    }

    /// The diagonal inertia `diag(J₁, J₂, J₃)` of the principal moments [kg·m²].
    ///
    /// # Errors
    /// As [`Inertia::try_new`]: every moment must be finite and positive.
    pub fn try_from_principal(moments: &Vector3<T>) -> Result<Self, InertiaError> {
        Self::try_new(Matrix3::from_diagonal(moments))
    }

    /// The (symmetrized) matrix `J`.
    #[inline]
    pub fn matrix(&self) -> &Matrix3<T> {
        &self.matrix
    }

    /// `J⁻¹ b` by forward and back substitution with the Cholesky factor.
    pub fn solve(&self, b: &Vector3<T>) -> Vector3<T> {
        let l = &self.chol;
        // L y = b (the diagonal of `chol` holds 1/Lᵢᵢ)
        let y1 = b.x * l.m11;
        let y2 = (b.y - l.m21 * y1) * l.m22;
        let y3 = (b.z - l.m31 * y1 - l.m32 * y2) * l.m33;
        // Lᵀ x = y
        let x3 = y3 * l.m33;
        let x2 = (y2 - l.m32 * x3) * l.m22;
        let x1 = (y1 - l.m21 * x2 - l.m31 * x3) * l.m11;
        Vector3::new(x1, x2, x3)
    }

    /// The angular momentum `J Ω` [kg·m²/s] in body axes.
    #[inline]
    pub fn angular_momentum(&self, omega: &Vector3<T>) -> Vector3<T> {
        self.matrix * omega
    }

    /// The rotational kinetic energy `½ Ωᵀ J Ω` \[J\].
    #[inline]
    pub fn kinetic_energy(&self, omega: &Vector3<T>) -> T {
        omega.dot(&(self.matrix * omega)) * T::lit(0.5)
    }
}

/// The angular acceleration `Ω̇` [rad/s²] of a rigid body, Eq. (3.4):
///
/// ```text
/// J Ω̇ = (JΩ) × Ω + u
/// ```
///
/// for the body rate `Ω` [rad/s] and the body torque `u` [N·m]. The thesis writes
/// `[JΩ]^ Ω`, which is `(JΩ) × Ω = −Ω × JΩ` (Euler's equation).
///
/// # Examples
/// ```
/// use formation_so3::dynamics::{Inertia, angular_acceleration};
/// use nalgebra::Vector3;
/// let j = Inertia::try_from_principal(&Vector3::new(2.0, 2.0, 2.0_f64)).unwrap();
/// let a = angular_acceleration(&j, &Vector3::new(1.0, 0.0, 0.0), &Vector3::new(0.0, 4.0, 0.0));
/// assert!((a - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-15);
/// ```
pub fn angular_acceleration<T: Real>(
    inertia: &Inertia<T>,
    omega: &Vector3<T>,
    torque: &Vector3<T>,
) -> Vector3<T> {
    inertia.solve(&(inertia.angular_momentum(omega).cross(omega) + torque))
}

/// The angular acceleration `ω̇` [rad/s²] of a body whose inertia changes in time,
/// Eq. (3.90):
///
/// ```text
/// d/dt (I ω) = İ ω + I ω̇ + ω × I ω = M   ⇒   ω̇ = I⁻¹ (M − İ ω − ω × I ω)
/// ```
///
/// `inertia` is `I(t)` (validate it with [`Inertia::try_new`] when it changes),
/// `inertia_rate` is `İ(t)` [kg·m²/s] (any finite matrix), `moment` the external torque
/// `M` [N·m]; everything in body axes. With `İ = 0` this is (3.4).
///
/// # Examples
/// ```
/// use formation_so3::dynamics::{Inertia, angular_acceleration_time_varying};
/// use nalgebra::{Matrix3, Vector3};
/// let i = Inertia::try_from_principal(&Vector3::new(1.0, 1.0, 1.0_f64)).unwrap();
/// // Losing inertia at a rate İ = −0.5 I speeds the spin up: ω̇ = 0.5 ω.
/// let w = Vector3::new(0.0, 0.0, 2.0);
/// let a = angular_acceleration_time_varying(&i, &(Matrix3::identity() * -0.5), &w, &Vector3::zeros());
/// assert!((a - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
/// ```
pub fn angular_acceleration_time_varying<T: Real>(
    inertia: &Inertia<T>,
    inertia_rate: &Matrix3<T>,
    omega: &Vector3<T>,
    moment: &Vector3<T>,
) -> Vector3<T> {
    let h = inertia.angular_momentum(omega);
    inertia.solve(&(moment - inertia_rate * omega - omega.cross(&h)))
}

fn to_f64<T: Real>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve_inverts_a_full_spd_matrix() {
        let m = Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, -0.2, 0.5, -0.2, 2.0_f64);
        let j = Inertia::try_new(m).unwrap();
        let b = Vector3::new(1.0, -2.0, 0.5);
        assert!((m * j.solve(&b) - b).norm() < 1e-15);
    }

    #[test]
    fn indefinite_and_asymmetric_matrices_are_rejected() {
        let indefinite = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0_f64);
        assert!(matches!(
            Inertia::try_new(indefinite),
            Err(InertiaError::NotPositiveDefinite { pivot: 2, .. })
        ));
        let asym = Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0_f64);
        assert!(matches!(
            Inertia::try_new(asym),
            Err(InertiaError::NotSymmetric { row: 0, col: 1, .. })
        ));
        let nan = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, f64::NAN, 1.0_f64);
        assert!(matches!(
            Inertia::try_new(nan),
            Err(InertiaError::NonFinite { row: 2, col: 1, .. })
        ));
    }
}
