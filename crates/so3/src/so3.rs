//! The rotation group SO(3): the type, its construction and its group operations.

use core::ops::Mul;

use nalgebra::{Matrix3, Quaternion, Vector3};

use crate::{Real, SO3Error};

/// A rotation, stored as its 3×3 matrix `R` (body to inertial, `Ṙ = R hat(Ω)` (3.5)).
///
/// The invariant `RᵀR = I, det R = 1` holds to rounding for every value built through
/// [`SO3::exp`], [`SO3::from_quaternion`], [`SO3::try_from_matrix`] and
/// [`SO3::from_matrix`]; [`SO3::from_matrix_unchecked`] trusts the caller.
///
/// # Examples
/// ```
/// use formation_so3::SO3;
/// use nalgebra::Vector3;
/// let r = SO3::exp(&Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2));
/// let x = r * Vector3::x();
/// assert!((x - Vector3::y()).norm() < 1e-15);
/// assert!((r.log() - Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2)).norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SO3<T: Real> {
    matrix: Matrix3<T>,
}

/// # Construction
impl<T: Real> SO3<T> {
    /// The identity rotation.
    #[inline]
    pub fn identity() -> Self {
        Self {
            matrix: Matrix3::identity(),
        }
    }

    /// Wraps `matrix` without any check.
    ///
    /// The caller guarantees `matrixᵀ matrix = I` and `det = 1` to rounding. Functions
    /// of this crate never panic on a matrix that breaks this invariant, but their
    /// results are then only as meaningful as the input.
    #[inline]
    pub const fn from_matrix_unchecked(matrix: Matrix3<T>) -> Self {
        Self { matrix }
    }

    /// Checks that `matrix` is a rotation: finite, `‖RᵀR − I‖_F ≤ tol` and `det > 0`.
    ///
    /// A default tolerance for measured data is [`SO3::default_tolerance`].
    ///
    /// # Errors
    /// [`SO3Error::NonFinite`], [`SO3Error::NotOrthogonal`] or [`SO3Error::Reflection`].
    pub fn try_from_matrix_with_tolerance(matrix: Matrix3<T>, tol: T) -> Result<Self, SO3Error> {
        if !matrix.iter().all(|x| x.is_finite()) {
            return Err(SO3Error::NonFinite);
        }
        let deviation = (matrix.transpose() * matrix - Matrix3::identity()).norm();
        if !(deviation <= tol) {
            return Err(SO3Error::NotOrthogonal {
                deviation: to_f64(deviation),
            });
        }
        let determinant = matrix.determinant();
        if determinant <= T::zero() {
            return Err(SO3Error::Reflection {
                determinant: to_f64(determinant),
            });
        }
        Ok(Self { matrix })
    }

    /// [`SO3::try_from_matrix_with_tolerance`] with [`SO3::default_tolerance`].
    ///
    /// # Errors
    /// As [`SO3::try_from_matrix_with_tolerance`].
    ///
    /// # Examples
    /// ```
    /// use formation_so3::{SO3, SO3Error};
    /// use nalgebra::Matrix3;
    /// assert!(SO3::try_from_matrix(Matrix3::<f64>::identity()).is_ok());
    /// let scaled = Matrix3::<f64>::identity() * 2.0;
    /// assert!(matches!(SO3::try_from_matrix(scaled), Err(SO3Error::NotOrthogonal { .. })));
    /// ```
    pub fn try_from_matrix(matrix: Matrix3<T>) -> Result<Self, SO3Error> {
        Self::try_from_matrix_with_tolerance(matrix, Self::default_tolerance())
    }

    /// Tolerance on `‖RᵀR − I‖_F` used by [`SO3::try_from_matrix`]: `√ε` of the type
    /// (about `1.5e-8` for `f64`, `3.5e-4` for `f32`).
    pub fn default_tolerance() -> T {
        T::eps().sqrt()
    }

    /// The rotation nearest to a finite, nearly orthogonal `matrix` (re-orthonormalization).
    ///
    /// The matrix goes through its unit quaternion (Shepperd's largest-pivot
    /// extraction, then normalization), which for a matrix within a few percent of a
    /// rotation agrees with the orthogonal polar factor to second order.
    ///
    /// # Errors
    /// [`SO3Error::NonFinite`] for NaN/inf entries, [`SO3Error::NotOrthogonal`] for a
    /// matrix farther than `‖RᵀR − I‖_F = 0.1` from orthogonal (for example the zero
    /// matrix), [`SO3Error::Reflection`] for `det ≤ 0`.
    pub fn from_matrix(matrix: &Matrix3<T>) -> Result<Self, SO3Error> {
        Self::try_from_matrix_with_tolerance(*matrix, T::lit(0.1))?;
        let q = shepperd(matrix);
        Self::from_quaternion(&q)
    }

    /// The rotation of the quaternion `q = w + xi + yj + zk` (normalized first; `q` and
    /// `−q` give the same rotation).
    ///
    /// # Errors
    /// [`SO3Error::ZeroQuaternion`] if `‖q‖` is zero or not finite.
    pub fn from_quaternion(q: &Quaternion<T>) -> Result<Self, SO3Error> {
        let n = q.norm();
        if !(n.is_finite() && n > T::zero()) {
            return Err(SO3Error::ZeroQuaternion);
        }
        let q = q / n;
        Ok(Self::from_unit_quaternion_unchecked(&q))
    }

    /// The rotation of a quaternion the caller guarantees to be of unit norm.
    #[inline]
    pub fn from_unit_quaternion_unchecked(q: &Quaternion<T>) -> Self {
        let (w, x, y, z) = (q.w, q.i, q.j, q.k);
        let two = T::lit(2.0);
        let one = T::one();
        Self {
            matrix: Matrix3::new(
                one - two * (y * y + z * z),
                two * (x * y - w * z),
                two * (x * z + w * y),
                two * (x * y + w * z),
                one - two * (x * x + z * z),
                two * (y * z - w * x),
                two * (x * z - w * y),
                two * (y * z + w * x),
                one - two * (x * x + y * y),
            ),
        }
    }

    /// The exponential map `exp(hat(ω))` (Rodrigues' formula), accurate for every angle.
    ///
    /// `‖ω‖` is the rotation angle [rad] and `ω/‖ω‖` its axis. Below an angle of
    /// `ε^{1/4}` the coefficients use their Taylor series, so `exp` is exact to
    /// rounding at `θ = 0`, `1e-8` and every angle above.
    ///
    /// # Examples
    /// ```
    /// use formation_so3::SO3;
    /// use nalgebra::Vector3;
    /// let r = SO3::exp(&Vector3::new(1e-8_f64, 0.0, 0.0));
    /// assert!((r.log() - Vector3::new(1e-8, 0.0, 0.0)).norm() < 1e-22);
    /// ```
    pub fn exp(omega: &Vector3<T>) -> Self {
        let theta2 = omega.norm_squared();
        let theta = theta2.sqrt();
        let one = T::one();
        // a = sin θ / θ, b = (1 − cos θ) / θ² = 2 sin²(θ/2) / θ²
        let (a, b) = if theta < T::eps().sqrt().sqrt() {
            (
                one - theta2 / T::lit(6.0) + theta2 * theta2 / T::lit(120.0),
                T::lit(0.5) - theta2 / T::lit(24.0) + theta2 * theta2 / T::lit(720.0),
            )
        } else {
            let s = (theta * T::lit(0.5)).sin();
            (theta.sin() / theta, T::lit(2.0) * s * s / theta2)
        };
        let k = crate::hat(omega);
        Self {
            matrix: Matrix3::identity() + k * a + k * k * b,
        }
    }

    /// The rotation vector `ω` with `exp(ω) = self` and `‖ω‖ = θ ∈ [0, π]`.
    ///
    /// Computed from the unit quaternion (Shepperd's extraction) as
    /// `ω = 2 atan2(‖v‖, w) v/‖v‖`, so it keeps full precision near `θ = 0` and near
    /// `θ = π`. At exactly `θ = π` both `ω` and `−ω` are logarithms; which one is
    /// returned follows the quaternion's sign choice (`w ≥ 0`, then the largest
    /// component positive) and is never zero.
    ///
    /// A matrix that is not exactly orthogonal (for example a half-turn rounded to
    /// `f32`) is treated as its nearest rotation.
    pub fn log(&self) -> Vector3<T> {
        let q = self.quaternion();
        let v = q.vector().into_owned();
        let s = v.norm();
        let w = q.w;
        if s < T::eps().sqrt().sqrt() * w {
            // 2 atan2(s, w)/s = (2/w)(1 − s²/(3w²) + s⁴/(5w⁴) − …)
            let r2 = (s / w) * (s / w);
            v * (T::lit(2.0) / w * (T::one() - r2 / T::lit(3.0) + r2 * r2 / T::lit(5.0)))
        } else {
            v * (T::lit(2.0) * s.atan2(w) / s)
        }
    }

    /// The unit quaternion `(w, x, y, z)` of this rotation with `w ≥ 0`, extracted by
    /// Shepperd's largest-pivot method (stable near `θ = π`) and normalized.
    ///
    /// At `w = 0` exactly (half-turns) the sign is fixed so that the largest
    /// component of the vector part is positive.
    pub fn quaternion(&self) -> Quaternion<T> {
        shepperd(&self.matrix)
    }

    /// The rotation angle `θ = ‖log R‖ ∈ [0, π]` [rad], the geodesic distance to the identity.
    pub fn angle(&self) -> T {
        let q = self.quaternion();
        T::lit(2.0) * q.vector().norm().atan2(q.w)
    }

    /// The geodesic distance `θ(RᵢᵀRⱼ) ∈ [0, π]` [rad] between two attitudes.
    pub fn angle_to(&self, other: &Self) -> T {
        (self.inverse() * *other).angle()
    }
}

/// # Group operations and views
impl<T: Real> SO3<T> {
    /// The matrix `R`.
    #[inline]
    pub fn matrix(&self) -> &Matrix3<T> {
        &self.matrix
    }

    /// The inverse `Rᵀ`.
    #[inline]
    #[must_use]
    pub fn inverse(&self) -> Self {
        Self {
            matrix: self.matrix.transpose(),
        }
    }

    /// `selfᵀ · other` without forming the transpose: the relative attitude `Q = RᵢᵀRⱼ`.
    #[inline]
    #[must_use]
    pub fn between(&self, other: &Self) -> Self {
        Self {
            matrix: self.matrix.tr_mul(&other.matrix),
        }
    }

    /// `R hat(Ω)`, the attitude rate of the kinematics (3.5).
    #[inline]
    pub fn kinematics(&self, omega: &Vector3<T>) -> Matrix3<T> {
        self.matrix * crate::hat(omega)
    }
}

impl<T: Real> Mul for SO3<T> {
    type Output = Self;
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        Self {
            matrix: self.matrix * rhs.matrix,
        }
    }
}

impl<T: Real> Mul<Vector3<T>> for SO3<T> {
    type Output = Vector3<T>;
    #[inline]
    fn mul(self, rhs: Vector3<T>) -> Vector3<T> {
        self.matrix * rhs
    }
}

impl<T: Real> Default for SO3<T> {
    fn default() -> Self {
        Self::identity()
    }
}

/// Shepperd's quaternion extraction with normalization and the sign convention of
/// [`SO3::quaternion`]. Never divides by a pivot smaller than `½`.
pub(crate) fn shepperd<T: Real>(m: &Matrix3<T>) -> Quaternion<T> {
    let one = T::one();
    let quarter = T::lit(0.25);
    let tr = m.m11 + m.m22 + m.m33;
    let (w, x, y, z);
    if tr >= m.m11 && tr >= m.m22 && tr >= m.m33 {
        let s = (one + tr).sqrt() * T::lit(2.0); // 4w
        w = quarter * s;
        x = (m.m32 - m.m23) / s;
        y = (m.m13 - m.m31) / s;
        z = (m.m21 - m.m12) / s;
    } else if m.m11 >= m.m22 && m.m11 >= m.m33 {
        let s = (one + m.m11 - m.m22 - m.m33).sqrt() * T::lit(2.0); // 4x
        w = (m.m32 - m.m23) / s;
        x = quarter * s;
        y = (m.m12 + m.m21) / s;
        z = (m.m13 + m.m31) / s;
    } else if m.m22 >= m.m33 {
        let s = (one - m.m11 + m.m22 - m.m33).sqrt() * T::lit(2.0); // 4y
        w = (m.m13 - m.m31) / s;
        x = (m.m12 + m.m21) / s;
        y = quarter * s;
        z = (m.m23 + m.m32) / s;
    } else {
        let s = (one - m.m11 - m.m22 + m.m33).sqrt() * T::lit(2.0); // 4z
        w = (m.m21 - m.m12) / s;
        x = (m.m13 + m.m31) / s;
        y = (m.m23 + m.m32) / s;
        z = quarter * s;
    }
    let mut q = Quaternion::new(w, x, y, z);
    let n = q.norm();
    if n > T::zero() {
        q /= n;
    }
    let flip = if q.w == T::zero() {
        // half-turn: make the largest vector component positive
        let (ax, ay, az) = (q.i.abs(), q.j.abs(), q.k.abs());
        let lead = if ax >= ay && ax >= az {
            q.i
        } else if ay >= az {
            q.j
        } else {
            q.k
        };
        lead < T::zero()
    } else {
        q.w < T::zero()
    };
    if flip { -q } else { q }
}

fn to_f64<T: Real>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}
