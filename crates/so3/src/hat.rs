//! The hat and vee maps of (3.1).

use nalgebra::{Matrix3, Vector3};

use crate::Real;

/// The skew-symmetric matrix of `x`, Eq. (3.1): `hat(a) b = a × b` (3.2).
///
/// ```text
///          ⎡  0  −x₃   x₂ ⎤
/// hat(x) = ⎢  x₃   0  −x₁ ⎥
///          ⎣ −x₂   x₁   0 ⎦
/// ```
///
/// # Examples
/// ```
/// use formation_so3::hat;
/// use nalgebra::Vector3;
/// let a = Vector3::new(1.0, 2.0, 3.0);
/// let b = Vector3::new(-1.0, 0.5, 2.0);
/// assert!((hat(&a) * b - a.cross(&b)).norm() < 1e-15);
/// ```
#[inline]
pub fn hat<T: Real>(x: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -x.z, x.y, x.z, z, -x.x, -x.y, x.x, z)
}

/// The inverse of [`hat`] on skew-symmetric matrices, Eq. (3.1).
///
/// For a matrix that is not skew-symmetric it returns the vee of its skew part,
/// `vee(M) = vee(½(M − Mᵀ))`, which is what every law of Chapter 3 needs from
/// expressions such as `(RᵢᵀRⱼ − RⱼᵀRᵢ)^∨`.
///
/// # Examples
/// ```
/// use formation_so3::{hat, vee};
/// use nalgebra::Vector3;
/// let x = Vector3::new(0.1_f32, -0.2, 0.3);
/// assert_eq!(vee(&hat(&x)), x);
/// ```
#[inline]
pub fn vee<T: Real>(m: &Matrix3<T>) -> Vector3<T> {
    let half = T::lit(0.5);
    Vector3::new(
        (m.m32 - m.m23) * half,
        (m.m13 - m.m31) * half,
        (m.m21 - m.m12) * half,
    )
}
