//! The rotation group SO(3): the type, its construction and its group operations.
//!
//! # NaN policy
//! The checked constructors ([`SO3::try_from_matrix`], [`SO3::from_matrix`],
//! [`SO3::from_quaternion`], [`SO3::try_exp`]) reject NaN and infinite input with
//! [`SO3Error::NonFinite`] (or [`SO3Error::ZeroQuaternion`]), so every value they build
//! is finite. The infallible paths ([`SO3::exp`], [`SO3::from_matrix_unchecked`],
//! [`SO3::from_unit_quaternion_unchecked`]) propagate NaN: NaN in, NaN out, never a
//! panic. Every finite input to [`SO3::exp`] gives a finite rotation.

use core::cmp::Ordering;
use core::ops::Mul;

use nalgebra::{Matrix3, Quaternion, Unit, Vector3};

use crate::{Real, SO3Error};

/// A rotation, stored as its 3×3 matrix `R` (body to inertial, `Ṙ = R hat(Ω)` (3.5)).
///
/// The invariant `RᵀR = I, det R = 1` holds to rounding for every value built through
/// [`SO3::exp`], [`SO3::from_quaternion`], [`SO3::try_from_matrix`] and
/// [`SO3::from_matrix`]; [`SO3::from_matrix_unchecked`] trusts the caller. Products of
/// many rotations drift from orthogonality by rounding; [`SO3::renormalize`] pulls a
/// drifted value back cheaply.
///
/// With the `serde` feature the type serializes as its matrix and deserializes through
/// [`SO3::try_from_matrix`], so a non-rotation is rejected on input.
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
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "Matrix3<T>",
        into = "Matrix3<T>",
        bound(
            serialize = "T: serde::Serialize",
            deserialize = "T: serde::Deserialize<'de>"
        )
    )
)]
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
    /// results are then only as meaningful as the input (NaN entries give NaN results).
    #[inline]
    pub const fn from_matrix_unchecked(matrix: Matrix3<T>) -> Self {
        Self { matrix }
    }

    /// Checks that `matrix` is a rotation: finite, `‖RᵀR − I‖_F ≤ tol` and `det > 0`.
    ///
    /// A default tolerance for measured data is [`SO3::default_tolerance`]. The matrix
    /// is stored as given (not re-orthonormalized); use [`SO3::from_matrix`] for that.
    ///
    /// # Errors
    /// [`SO3Error::NonFinite`], [`SO3Error::NotOrthogonal`] or [`SO3Error::Reflection`].
    pub fn try_from_matrix_with_tolerance(matrix: Matrix3<T>, tol: T) -> Result<Self, SO3Error> {
        if !matrix.iter().all(T::is_finite) {
            return Err(SO3Error::NonFinite);
        }
        let deviation = (matrix.tr_mul(&matrix) - Matrix3::identity()).norm();
        if !matches!(
            deviation.partial_cmp(&tol),
            Some(Ordering::Less | Ordering::Equal)
        ) {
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

    /// The rotation nearest to a finite, nearly orthogonal `matrix` in the Frobenius
    /// norm (re-orthonormalization of a drifted matrix).
    ///
    /// This is the orthogonal polar factor `M (MᵀM)^{-1/2}`, computed by Newton's
    /// iteration `X ← ½ (X + X⁻ᵀ)` (quadratically convergent; a few iterations for
    /// the accepted inputs), so the result is orthogonal to rounding and, unlike a
    /// projection through one quaternion pivot, independent of how the drift is
    /// distributed over the entries.
    ///
    /// # Errors
    /// [`SO3Error::NonFinite`] for NaN/inf entries, [`SO3Error::NotOrthogonal`] for a
    /// matrix farther than `‖MᵀM − I‖_F = 0.1` from orthogonal (for example the zero
    /// matrix), [`SO3Error::Reflection`] for `det ≤ 0`.
    ///
    /// # Examples
    /// ```
    /// use formation_so3::SO3;
    /// use nalgebra::{Matrix3, Vector3};
    /// let r = SO3::exp(&Vector3::new(0.4, -1.0, 2.0));
    /// let drifted = r.matrix() + Matrix3::new(1e-3, 0.0, 0.0, 0.0, 0.0, 2e-3, 0.0, 0.0, 0.0);
    /// let fixed = SO3::from_matrix(&drifted).unwrap();
    /// assert!(fixed.orthogonality_error() < 1e-14);
    /// assert!(fixed.angle_to(&r) < 3e-3);
    /// ```
    pub fn from_matrix(matrix: &Matrix3<T>) -> Result<Self, SO3Error> {
        Self::try_from_matrix_with_tolerance(*matrix, T::lit(0.1))?;
        Ok(Self {
            matrix: polar_factor(matrix),
        })
    }

    /// The rotation of the quaternion `q = w + xi + yj + zk` (normalized first; `q` and
    /// `−q` give the same rotation).
    ///
    /// Any finite, nonzero `q` is accepted, also one whose squared norm would overflow
    /// or underflow (it is rescaled by its largest component first).
    ///
    /// # Errors
    /// [`SO3Error::ZeroQuaternion`] if `q` is zero or has a NaN or infinite component.
    pub fn from_quaternion(q: &Quaternion<T>) -> Result<Self, SO3Error> {
        if !q.coords.iter().all(T::is_finite) {
            return Err(SO3Error::ZeroQuaternion);
        }
        let mut q = *q;
        let mut n = q.norm();
        if !(n.is_finite() && n > T::eps()) {
            let m = q.coords.amax();
            if m <= T::zero() {
                return Err(SO3Error::ZeroQuaternion);
            }
            q /= m;
            n = q.norm();
        }
        Ok(Self::from_unit_quaternion_unchecked(&(q / n)))
    }

    /// The rotation of a quaternion the caller guarantees to be of unit norm.
    ///
    /// A quaternion of norm `n ≠ 1` gives `n²` times a rotation plus `(1 − n²) I`; NaN
    /// propagates.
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

    /// The rotation by `angle` \[rad\] about the unit `axis` (right-hand rule):
    /// `exp(angle · axis)`.
    #[inline]
    pub fn from_axis_angle(axis: &Unit<Vector3<T>>, angle: T) -> Self {
        Self::exp(&(axis.as_ref() * angle))
    }

    /// The exponential map `exp(hat(ω))` (Rodrigues' formula), accurate for every angle.
    ///
    /// `‖ω‖` is the rotation angle \[rad\] and `ω/‖ω‖` its axis. Below an angle of
    /// 0.1 rad the coefficients use their Taylor series (to `θ⁴` below 0.005 rad, to
    /// `θ⁸` above; truncation below the type's rounding), so `exp` is exact to rounding
    /// at `θ = 0`, `1e-8` and every angle above, and an integrator's small steps need
    /// no trigonometric call. Every finite `ω` gives a
    /// finite rotation (also `‖ω‖` beyond `√max`); NaN or infinite entries give a NaN
    /// matrix — use [`SO3::try_exp`] to have them rejected.
    ///
    /// # Examples
    /// ```
    /// use formation_so3::SO3;
    /// use nalgebra::Vector3;
    /// let r = SO3::exp(&Vector3::new(1e-8_f64, 0.0, 0.0));
    /// assert!((r.log() - Vector3::new(1e-8, 0.0, 0.0)).norm() < 1e-22);
    /// ```
    #[inline]
    pub fn exp(omega: &Vector3<T>) -> Self {
        let one = T::one();
        let theta2 = omega.norm_squared();
        if theta2 < T::lit(2.5e-5) {
            // θ < 0.005 (an integrator's step at any sane rate): a = sin θ / θ and
            // b = (1 − cos θ) / θ² by their Taylor series to θ⁴; the first omitted
            // terms, θ⁶/5040 < 3.2e-18 and θ⁶/40320 < 4e-19, are below the rounding of
            // either type. Short dependency chains: no sine, square root or division.
            // Inlined into the caller (an integrator's stage); larger angles are not.
            let t = theta2;
            let a = one - t * T::lit(1.0 / 6.0) + t * t * T::lit(1.0 / 120.0);
            let b = T::lit(0.5) - t * T::lit(1.0 / 24.0) + t * t * T::lit(1.0 / 720.0);
            return Self {
                matrix: rodrigues(omega, a, b),
            };
        }
        Self::exp_wide(omega, theta2)
    }

    /// [`SO3::exp`] from `θ = 0.005` on, given `θ² = ‖ω‖²`.
    #[inline(never)]
    fn exp_wide(omega: &Vector3<T>, theta2: T) -> Self {
        let one = T::one();
        if theta2 < T::lit(0.01) {
            // θ < 0.1: the same series to θ⁸ in Horner form; the first omitted terms,
            // θ¹⁰/11! < 2.6e-18 and θ¹⁰/12! < 2.1e-19, are below rounding.
            let t = theta2;
            let a = one
                - t * T::lit(1.0 / 6.0)
                    * (one
                        - t * T::lit(1.0 / 20.0)
                            * (one - t * T::lit(1.0 / 42.0) * (one - t * T::lit(1.0 / 72.0))));
            let b = T::lit(0.5)
                * (one
                    - t * T::lit(1.0 / 12.0)
                        * (one
                            - t * T::lit(1.0 / 30.0)
                                * (one - t * T::lit(1.0 / 56.0) * (one - t * T::lit(1.0 / 90.0)))));
            return Self {
                matrix: rodrigues(omega, a, b),
            };
        }
        // Unit axis, with a scaled norm so that ‖ω‖² may overflow without harm.
        let theta = if theta2.is_finite() {
            theta2.sqrt()
        } else {
            let m = omega.amax();
            (omega / m).norm() * m
        };
        let n = omega / theta;
        let s = (theta * T::lit(0.5)).sin();
        // 1 − cos θ = 2 sin²(θ/2), without cancellation at small θ.
        Self {
            matrix: rodrigues(&n, theta.sin(), T::lit(2.0) * s * s),
        }
    }

    /// The unit quaternion `(cos(θ/2), sin(θ/2) ω/θ)`, `θ = ‖ω‖`, of [`SO3::exp`]`(ω)`
    /// (Hamilton convention, `w, x, y, z`): for an integrator that carries the attitude
    /// as a quaternion, `q ⊗ exp_quaternion(Θ)` is the quaternion of `R exp(Θ)`.
    ///
    /// Below 0.1 rad by the Taylor series of both coefficients in `θ²` (to `θ⁴` below
    /// 0.005 rad, to `θ⁸` above; truncation below the rounding of `f32` and `f64`): no
    /// sine, square root or division. `w < 0` for `θ > π` (the same rotation as the
    /// opposite quaternion). NaN or infinite entries give NaN.
    ///
    /// # Examples
    /// ```
    /// use formation_so3::SO3;
    /// use nalgebra::Vector3;
    /// let w = Vector3::new(0.3, -0.2, 0.1_f64);
    /// let q = SO3::exp_quaternion(&w);
    /// assert!((q.norm() - 1.0).abs() < 1e-15);
    /// assert!((SO3::from_unit_quaternion_unchecked(&q).matrix() - SO3::exp(&w).matrix()).amax() < 1e-15);
    /// ```
    #[inline]
    pub fn exp_quaternion(omega: &Vector3<T>) -> Quaternion<T> {
        formation_law::space::quaternion_exp(omega)
    }

    /// [`SO3::exp`] for input that may be corrupt.
    ///
    /// # Errors
    /// [`SO3Error::NonFinite`] if an entry of `omega` is NaN or infinite.
    pub fn try_exp(omega: &Vector3<T>) -> Result<Self, SO3Error> {
        if omega.iter().all(T::is_finite) {
            Ok(Self::exp(omega))
        } else {
            Err(SO3Error::NonFinite)
        }
    }

    /// The rotation vector `ω` with `exp(ω) = self` and `‖ω‖ = θ ∈ [0, π]`.
    ///
    /// Computed from the unit quaternion (Shepperd's extraction) as
    /// `ω = 2 atan2(‖v‖, w) v/‖v‖`, so it keeps full precision near `θ = 0` and near
    /// `θ = π`. At exactly `θ = π` both `ω` and `−ω` are logarithms; which one is
    /// returned follows the quaternion's sign choice (`w ≥ 0`, then the largest
    /// component positive) and is never zero. Within rounding of `θ = π` the sign of
    /// `w`, hence of `ω`, is decided by rounding noise: both are correct logarithms.
    ///
    /// A matrix that is not exactly orthogonal (for example a half-turn rounded to
    /// `f32`) is read through its normalized Shepperd quaternion, which for a matrix
    /// within `δ` of orthogonal is within `O(δ)` of the nearest rotation; a half-turn
    /// stays a half-turn. A NaN matrix (only possible through the unchecked
    /// constructors or a NaN [`SO3::exp`]) gives a NaN vector.
    pub fn log(&self) -> Vector3<T> {
        // `ω = 2 atan2(‖v‖, w) v/‖v‖` is invariant under positive scaling of `(w, v)`,
        // so it is read straight off the Shepperd row `p ∝ q` without normalizing.
        let p = shepperd_row(&self.matrix);
        let (pw, pv) = (p.w, p.vector().into_owned());
        let s = pv.norm();
        if pw == T::zero() || !s.is_finite() {
            // Half-turn (sign convention of the quaternion) or absurd unchecked input.
            return log_of_unit(&shepperd(&self.matrix));
        }
        // Negative `w`: use `−q`, so that `‖ω‖ ≤ π`.
        let w = pw.abs();
        let k = if s < T::eps().sqrt().sqrt() * w {
            // 2 atan2(s, w)/s = (2/w)(1 − r²/3 + r⁴/5 − …), r = s/w; also covers s = 0.
            let r2 = (s / w) * (s / w);
            T::lit(2.0) / w * (T::one() - r2 / T::lit(3.0) + r2 * r2 / T::lit(5.0))
        } else {
            T::lit(2.0) * s.atan2(w) / s
        };
        pv * k.copysign(pw)
    }

    /// The unit quaternion `(w, x, y, z)` of this rotation with `w ≥ 0`, extracted by
    /// Shepperd's largest-pivot method (stable near `θ = π`) and normalized.
    ///
    /// At `w = 0` exactly (half-turns) the sign is fixed so that the largest
    /// component of the vector part is positive (the first of equal ones). Within
    /// rounding of a half-turn the computed `w` may come out on either side of zero,
    /// so the sign of the whole quaternion is then rounding noise; `q` and `−q` are the
    /// same rotation.
    pub fn quaternion(&self) -> Quaternion<T> {
        shepperd(&self.matrix)
    }

    /// The rotation angle `θ = ‖log R‖ ∈ [0, π]` \[rad\], the geodesic distance to the identity.
    ///
    /// Computed as `2 atan2(‖v‖, w)` from the unit quaternion: full relative precision
    /// at small angles, full absolute precision near `π` (where `acos((tr R − 1)/2)`
    /// loses half the digits).
    pub fn angle(&self) -> T {
        // Scale-invariant, so read off the unnormalized Shepperd row (`|w|` is the
        // `w` of the sign-fixed quaternion).
        let p = shepperd_row(&self.matrix);
        let s = p.vector().norm();
        if s.is_finite() {
            T::lit(2.0) * s.atan2(p.w.abs())
        } else {
            let q = self.quaternion();
            T::lit(2.0) * q.vector().norm().atan2(q.w)
        }
    }

    /// The geodesic distance `θ(RᵢᵀRⱼ) ∈ [0, π]` \[rad\] between two attitudes
    /// (`self = Rᵢ`, `other = Rⱼ`); symmetric in its arguments.
    pub fn angle_to(&self, other: &Self) -> T {
        self.between(other).angle()
    }

    /// `‖RᵀR − I‖_F`, the distance of the stored matrix from orthogonality.
    pub fn orthogonality_error(&self) -> T {
        (self.matrix.tr_mul(&self.matrix) - Matrix3::identity()).norm()
    }

    /// One cheap re-orthonormalization step `R ← R (3I − RᵀR)/2` (Newton–Schulz).
    ///
    /// Takes a value with orthogonality error `δ = ‖RᵀR − I‖` to one with error
    /// `≈ ¾δ²` plus rounding, at the cost of two 3×3 products; meant to be applied after
    /// every step of a long product (as [`crate::integrator`] does) where `δ` is a few
    /// ulps. For a badly drifted matrix use [`SO3::from_matrix`].
    #[must_use]
    pub fn renormalize(&self) -> Self {
        let g = self.matrix.tr_mul(&self.matrix);
        let c = Matrix3::identity() * T::lit(1.5) - g * T::lit(0.5);
        Self {
            matrix: self.matrix * c,
        }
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

    /// `R hat(Ω)`, the attitude rate of the kinematics (3.5) for the body rate `Ω` \[rad/s\].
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

impl<T: Real> AsRef<Matrix3<T>> for SO3<T> {
    fn as_ref(&self) -> &Matrix3<T> {
        &self.matrix
    }
}

/// Shepperd's quaternion extraction with normalization and the sign convention of
/// [`SO3::quaternion`].
///
/// For every finite matrix (rotation or not) the chosen pivot `p = 1 + tr` or
/// `1 + 2Mᵢᵢ − tr` satisfies `p ≥ 1`, so the divisor `2√p` is at least 2: no
/// division by zero, no NaN from finite input.
pub(crate) fn shepperd<T: Real>(m: &Matrix3<T>) -> Quaternion<T> {
    let p = shepperd_row(m);
    let n = p.norm();
    let mut q = if n.is_finite() {
        // One division, four products (within an ulp of four divisions).
        p * (T::one() / n)
    } else {
        // Entries beyond √max (unchecked input only): rescale by the pivot first.
        let pivot = p.coords.amax();
        let q = p / pivot;
        q / q.norm()
    };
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
    if flip {
        q = -q;
    }
    q
}

/// The row of Shepperd's largest pivot: `4 q_k q` for the component `q_k` with the
/// largest `4q_k²` (`1 + tr` for `w`, `1 + 2Mᵢᵢ − tr` for the vector part), so the
/// returned quaternion is parallel to the rotation's unit quaternion with `q_k > 0`.
///
/// For every finite matrix the pivot entry is at least 1, so the row is never zero.
/// The pivot is chosen by two pairwise comparisons and one between their winners,
/// written as selects rather than a chain of branches (each choice is close to a coin
/// flip on random rotations, which a branch predictor cannot learn); ties go to the
/// first of `w, x, y, z`.
#[inline]
fn shepperd_row<T: Real>(m: &Matrix3<T>) -> Quaternion<T> {
    let one = T::one();
    let tr = m.m11 + m.m22 + m.m33;
    let t0 = one + tr;
    let t1 = one + m.m11 - m.m22 - m.m33;
    let t2 = one - m.m11 + m.m22 - m.m33;
    let t3 = one - m.m11 - m.m22 + m.m33;
    let a = m.m32 - m.m23; // 4wx
    let b = m.m13 - m.m31; // 4wy
    let c = m.m21 - m.m12; // 4wz
    let d = m.m12 + m.m21; // 4xy
    let e = m.m13 + m.m31; // 4xz
    let f = m.m23 + m.m32; // 4yz
    // w against x (`tr ≥ m11`), y against z (`m22 ≥ m33`), then the winners.
    let first = tr >= m.m11;
    let (d01, r01) = if first {
        (tr, [t0, a, b, c])
    } else {
        (m.m11, [a, t1, d, e])
    };
    let second = m.m22 >= m.m33;
    let (d23, r23) = if second {
        (m.m22, [b, d, t2, f])
    } else {
        (m.m33, [c, e, f, t3])
    };
    let [w, x, y, z] = if d01 >= d23 { r01 } else { r23 };
    Quaternion::new(w, x, y, z)
}

/// `log` of a unit quaternion with `w ≥ 0`.
fn log_of_unit<T: Real>(q: &Quaternion<T>) -> Vector3<T> {
    let v = q.vector().into_owned();
    let s = v.norm();
    let w = q.w;
    if s < T::eps().sqrt().sqrt() * w {
        let r2 = (s / w) * (s / w);
        v * (T::lit(2.0) / w * (T::one() - r2 / T::lit(3.0) + r2 * r2 / T::lit(5.0)))
    } else {
        v * (T::lit(2.0) * s.atan2(w) / s)
    }
}

/// `I + a hat(v) + b hat(v)²`, written out entry by entry (`hat(v)² = vvᵀ − ‖v‖² I`,
/// with the diagonal `−(v_j² + v_k²)` formed without cancellation).
#[inline]
fn rodrigues<T: Real>(v: &Vector3<T>, a: T, b: T) -> Matrix3<T> {
    let one = T::one();
    let (x, y, z) = (v.x, v.y, v.z);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (bxy, bxz, byz) = (b * (x * y), b * (x * z), b * (y * z));
    let (ax, ay, az) = (a * x, a * y, a * z);
    Matrix3::new(
        one - b * (yy + zz),
        bxy - az,
        bxz + ay,
        bxy + az,
        one - b * (xx + zz),
        byz - ax,
        bxz - ay,
        byz + ax,
        one - b * (xx + yy),
    )
}

/// The orthogonal polar factor of a nonsingular matrix with `det > 0`, by Newton's
/// iteration `X ← ½(X + X⁻ᵀ)`, `X⁻ᵀ = cof(X)/det X`.
fn polar_factor<T: Real>(m: &Matrix3<T>) -> Matrix3<T> {
    let mut x = *m;
    let tol = T::eps() * T::lit(8.0);
    for _ in 0..16 {
        let c1 = Vector3::new(x.m11, x.m21, x.m31);
        let c2 = Vector3::new(x.m12, x.m22, x.m32);
        let c3 = Vector3::new(x.m13, x.m23, x.m33);
        let k1 = c2.cross(&c3);
        let det = c1.dot(&k1);
        let (k2, k3) = (c3.cross(&c1), c1.cross(&c2));
        let cof = Matrix3::new(k1.x, k2.x, k3.x, k1.y, k2.y, k3.y, k1.z, k2.z, k3.z);
        if det.partial_cmp(&T::zero()) != Some(Ordering::Greater) {
            break;
        }
        let next = (x + cof / det) * T::lit(0.5);
        let step = (next - x).norm();
        x = next;
        if step <= tol {
            break;
        }
    }
    x
}

fn to_f64<T: Real>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rodrigues with the trigonometric coefficients, the reference for the series.
    fn trig_exp(w: &Vector3<f64>) -> Matrix3<f64> {
        let theta = w.norm();
        let s = (theta * 0.5).sin();
        rodrigues(&(w / theta), theta.sin(), 2.0 * s * s)
    }

    #[test]
    fn taylor_branches_of_exp_agree_with_the_trigonometric_formula_across_their_bounds() {
        let axis = Vector3::new(0.48, -0.6, 0.64);
        // both sides of 0.005 and 0.1 rad, and the ranges between
        let mut angles = vec![1e-6, 1e-4, 1e-3, 0.0049999, 0.005, 0.0050001, 0.03];
        angles.extend([0.07, 0.0999999, 0.1, 0.1000001, 0.3]);
        for theta in angles {
            let w = axis * theta;
            let series = SO3::exp(&w);
            let reference = trig_exp(&w);
            let err = (series.matrix() - reference).amax();
            assert!(err <= 4.0 * f64::EPSILON, "θ = {theta}: {err:e}");
            assert!(
                series.orthogonality_error() <= 4.0 * f64::EPSILON,
                "θ = {theta}"
            );
            let wf = w.cast::<f32>();
            let e32 = (SO3::exp(&wf).matrix().cast::<f64>() - reference).amax();
            assert!(
                e32 <= 4.0 * f64::from(f32::EPSILON),
                "f32 θ = {theta}: {e32:e}"
            );
        }
    }

    #[test]
    fn quaternion_exponential_is_the_quaternion_of_exp_across_its_bounds() {
        let axis = Vector3::new(0.48, -0.6, 0.64);
        let mut angles = vec![0.0, 1e-6, 1e-4, 1e-3, 0.0049999, 0.005, 0.0050001, 0.03];
        angles.extend([0.07, 0.0999999, 0.1, 0.1000001, 0.3, 2.0, 3.1]);
        for theta in angles {
            let w = axis * theta;
            let half: f64 = theta / 2.0;
            let exact = Quaternion::new(half.cos(), 0.0, 0.0, 0.0)
                + Quaternion::from_imag(axis * half.sin());
            let q = SO3::exp_quaternion(&w);
            let err = (q - exact).coords.amax();
            assert!(err <= 2.0 * f64::EPSILON, "θ = {theta}: {err:e}");
            let r = SO3::from_unit_quaternion_unchecked(&q);
            let e = (r.matrix() - SO3::exp(&w).matrix()).amax();
            assert!(e <= 4.0 * f64::EPSILON, "θ = {theta}: {e:e}");
            let q32 = SO3::exp_quaternion(&w.cast::<f32>()).cast::<f64>();
            let e32 = (q32 - exact).coords.amax();
            assert!(
                e32 <= 2.0 * f64::from(f32::EPSILON),
                "f32 θ = {theta}: {e32:e}"
            );
        }
        // past π the quaternion turns negative but is the same rotation
        let w = axis * 4.0;
        let r = SO3::from_unit_quaternion_unchecked(&SO3::exp_quaternion(&w));
        assert!((r.matrix() - SO3::exp(&w).matrix()).amax() <= 4.0 * f64::EPSILON);
        assert!(
            SO3::exp_quaternion(&Vector3::new(f64::NAN, 0.0, 0.0))
                .w
                .is_nan()
        );
    }

    #[test]
    fn shepperd_pivot_is_at_least_one_for_any_finite_matrix() {
        // A matrix with all-negative diagonal still yields a finite quaternion.
        let m = Matrix3::new(-5.0, 1.0, 2.0, 3.0, -7.0, 0.5, 0.0, 0.0, -9.0_f64);
        let q = shepperd(&m);
        assert!(q.coords.iter().all(|c| c.is_finite()));
        assert!((q.norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn polar_factor_of_a_stretched_identity_is_the_identity() {
        let m = Matrix3::from_diagonal(&Vector3::new(1.05, 0.97, 1.01_f64));
        let r = polar_factor(&m);
        assert!((r - Matrix3::identity()).norm() < 1e-15);
    }

    #[test]
    fn exp_of_a_huge_finite_vector_is_a_finite_rotation() {
        let r = SO3::exp(&Vector3::new(1e200, -3e200, 2e200_f64));
        assert!(r.matrix().iter().all(|x| x.is_finite()));
        assert!(r.orthogonality_error() < 1e-14);
        let r32 = SO3::exp(&Vector3::new(1e30_f32, 1e30, 0.0));
        assert!(r32.matrix().iter().all(|x| x.is_finite()));
    }
}
