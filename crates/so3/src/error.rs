//! Error types of the geometry core.

use core::fmt;

/// Why a matrix was not accepted as a rotation by [`SO3::try_from_matrix`](crate::SO3::try_from_matrix).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SO3Error {
    /// An entry of the input (matrix or rotation vector) is NaN or infinite.
    NonFinite,
    /// `‖RᵀR − I‖_F` exceeds the tolerance; the measured deviation is given.
    NotOrthogonal {
        /// The Frobenius norm `‖RᵀR − I‖_F` of the rejected matrix.
        deviation: f64,
    },
    /// The matrix is orthogonal but a reflection (`det R < 0`).
    Reflection {
        /// The determinant of the rejected matrix.
        determinant: f64,
    },
    /// A quaternion that is zero or has a NaN or infinite component cannot be normalized.
    ZeroQuaternion,
}

impl fmt::Display for SO3Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite => f.write_str("input has a NaN or infinite entry"),
            Self::NotOrthogonal { deviation } => write!(
                f,
                "matrix is not orthogonal: ‖RᵀR − I‖_F = {deviation:e} exceeds the tolerance"
            ),
            Self::Reflection { determinant } => write!(
                f,
                "matrix is a reflection, not a rotation: det = {determinant}"
            ),
            Self::ZeroQuaternion => {
                f.write_str("quaternion has zero or non-finite norm and cannot be normalized")
            }
        }
    }
}

impl core::error::Error for SO3Error {}
