//! Conversions between [`SO3`] and nalgebra's `Rotation3`, `Matrix3` and `UnitQuaternion`.
//!
//! Going into nalgebra is always exact (the same matrix, or the Shepperd quaternion).
//! Coming from nalgebra, `Rotation3` and `UnitQuaternion` carry the same invariant as
//! [`SO3`] and convert infallibly; a bare `Matrix3` goes through
//! [`SO3::try_from_matrix`]. None of these conversions uses nalgebra's own
//! `Rotation3::from_matrix` or `scaled_axis`, which fail at half-turns (they return the
//! identity or a zero rotation vector for `diag(1, −1, −1)`).
//!
//! # Examples
//! ```
//! use formation_so3::SO3;
//! use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
//!
//! let half_turn = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0_f64);
//! let r = SO3::try_from(half_turn).unwrap();
//! let rot: Rotation3<f64> = r.into();
//! let q: UnitQuaternion<f64> = r.into();
//! assert!((q.i - 1.0).abs() < 1e-15);
//! assert_eq!(SO3::from(rot), r);
//! assert!((r.log() - Vector3::new(core::f64::consts::PI, 0.0, 0.0)).norm() < 1e-15);
//! ```

use nalgebra::{Matrix3, Rotation3, UnitQuaternion};

use crate::{Real, SO3, SO3Error};

impl<T: Real> From<SO3<T>> for Matrix3<T> {
    #[inline]
    fn from(r: SO3<T>) -> Self {
        *r.matrix()
    }
}

impl<T: Real> TryFrom<Matrix3<T>> for SO3<T> {
    type Error = SO3Error;

    /// [`SO3::try_from_matrix`]: finite, orthogonal within [`SO3::default_tolerance`],
    /// `det > 0`.
    #[inline]
    fn try_from(m: Matrix3<T>) -> Result<Self, SO3Error> {
        Self::try_from_matrix(m)
    }
}

impl<T: Real> From<SO3<T>> for Rotation3<T> {
    #[inline]
    fn from(r: SO3<T>) -> Self {
        Rotation3::from_matrix_unchecked(*r.matrix())
    }
}

impl<T: Real> From<Rotation3<T>> for SO3<T> {
    /// Takes the matrix as it is: `Rotation3` promises the same invariant as [`SO3`].
    #[inline]
    fn from(r: Rotation3<T>) -> Self {
        Self::from_matrix_unchecked(r.into_inner())
    }
}

impl<T: Real> From<SO3<T>> for UnitQuaternion<T> {
    /// The Shepperd quaternion of [`SO3::quaternion`] (`w ≥ 0`).
    #[inline]
    fn from(r: SO3<T>) -> Self {
        UnitQuaternion::new_unchecked(r.quaternion())
    }
}

impl<T: Real> From<UnitQuaternion<T>> for SO3<T> {
    /// The rotation matrix of the quaternion (nalgebra keeps it of unit norm).
    #[inline]
    fn from(q: UnitQuaternion<T>) -> Self {
        Self::from_unit_quaternion_unchecked(q.quaternion())
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::*;

    #[test]
    fn round_trips_through_nalgebra_types_are_exact_or_rounding() {
        let r = SO3::exp(&Vector3::new(0.3, -2.0, 1.1_f64));
        assert_eq!(SO3::from(Rotation3::from(r)), r);
        assert_eq!(SO3::try_from(Matrix3::from(r)), Ok(r));
        let back = SO3::from(UnitQuaternion::from(r));
        assert!((back.matrix() - r.matrix()).norm() < 1e-15);
    }
}
