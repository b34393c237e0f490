//! Test support (feature `test-util`): example rotations that exercise every branch of
//! the geometry, the corner matrices of known bugs, group-axiom checks, and (feature
//! `proptest`) proptest strategies.
//!
//! The checks return a typed [`AxiomViolation`] instead of panicking, so they can be
//! used from any test harness (`assert_eq!(check(...), Ok(()))`).
//!
//! # Examples
//! ```
//! use formation_so3::testing::{check_examples, default_tolerance};
//! assert_eq!(check_examples::<f64>(default_tolerance()), Ok(()));
//! assert_eq!(check_examples::<f32>(default_tolerance()), Ok(()));
//! ```

use core::f64::consts::PI;
use core::fmt;

use nalgebra::{Matrix3, Quaternion, Vector3};

use crate::{Real, SO3, hat, vee};

/// Number of rotations returned by [`examples`].
pub const EXAMPLE_COUNT: usize = 12;

/// Example rotations covering every branch of `exp`, `log` and Shepperd's extraction:
/// the identity, tiny angles (`1e-8`, `1e-4`), generic angles, angles within `1e-6`
/// and `1e-8` of `±π`, an exact half-turn about a generic axis, and the three corner
/// half-turns of [`corner_matrices`] (the exact ones).
pub fn examples<T: Real>() -> [SO3<T>; EXAMPLE_COUNT] {
    let lit = T::lit;
    let axis = Vector3::new(lit(1.0), lit(2.0), lit(3.0)).normalize();
    let other = Vector3::new(lit(-0.6), lit(0.0), lit(0.8));
    let [c1, c2, c3, _] = corner_matrices::<T>();
    [
        SO3::identity(),
        SO3::exp(&(axis * lit(1e-8))),
        SO3::exp(&(other * lit(1e-4))),
        SO3::exp(&Vector3::new(lit(0.3), lit(-0.5), lit(0.9))),
        SO3::exp(&(other * lit(2.5))),
        SO3::exp(&(axis * lit(PI - 1e-6))),
        SO3::exp(&(axis * lit(-(PI - 1e-6)))),
        SO3::exp(&(other * lit(PI - 1e-8))),
        SO3::from_unit_quaternion_unchecked(&Quaternion::new(T::zero(), axis.x, axis.y, axis.z)),
        SO3::from_matrix_unchecked(c1),
        SO3::from_matrix_unchecked(c2),
        SO3::from_matrix_unchecked(c3),
    ]
}

/// The corner matrices that broke public rotation libraries, kept in every suite:
/// `diag(1, −1, −1)`, `[[0, −1, 0], [−1, 0, 0], [0, 0, −1]]`,
/// `[[0, 0, 1], [0, −1, 0], [1, 0, 0]]` (exact half-turns about `x`, `(1, −1, 0)/√2`
/// and `(1, 0, 1)/√2`) and [`f32_half_turn`], a half-turn whose entries are rounded to
/// `f32` (orthogonal and unimodular only to about `1e-7`).
pub fn corner_matrices<T: Real>() -> [Matrix3<T>; 4] {
    let (o, z, m) = (T::one(), T::zero(), -T::one());
    [
        Matrix3::new(o, z, z, z, m, z, z, z, m),
        Matrix3::new(z, m, z, m, z, z, z, z, m),
        Matrix3::new(z, z, o, z, m, z, o, z, z),
        f32_half_turn(),
    ]
}

/// The unit axes of the half-turns of [`corner_matrices`], in the same order (each up
/// to sign).
pub fn corner_axes<T: Real>() -> [Vector3<T>; 4] {
    let lit = T::lit;
    let r = lit(core::f64::consts::FRAC_1_SQRT_2);
    [
        Vector3::x(),
        Vector3::new(r, -r, T::zero()),
        Vector3::new(r, T::zero(), r),
        f32_half_turn_axis(),
    ]
}

/// The axis `(1, −2, 2)/3` of [`f32_half_turn`].
pub fn f32_half_turn_axis<T: Real>() -> Vector3<T> {
    let lit = T::lit;
    Vector3::new(lit(1.0 / 3.0), lit(-2.0 / 3.0), lit(2.0 / 3.0))
}

/// The half-turn `2nnᵀ − I` about the axis `n` of [`f32_half_turn_axis`] with every
/// entry rounded to `f32` first: `det ≠ 1` and
/// `‖RᵀR − I‖ ≈ 1e-7`, as a half-turn read from a single-precision file or sensor.
pub fn f32_half_turn<T: Real>() -> Matrix3<T> {
    let n = f32_half_turn_axis::<f64>();
    let m = n * n.transpose() * 2.0 - Matrix3::identity();
    // `as` is the rounding to f32 this matrix stands for.
    #[allow(clippy::cast_possible_truncation)]
    m.map(|x| T::lit(f64::from(x as f32)))
}

/// Default tolerance of the axiom checks: `64 ε` of the type.
pub fn default_tolerance<T: Real>() -> T {
    T::eps() * T::lit(64.0)
}

/// A group axiom or invariant that failed, with the measured deviation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxiomViolation {
    /// Which property failed, e.g. `"associativity"`.
    pub axiom: &'static str,
    /// The measured deviation (Frobenius or Euclidean norm).
    pub deviation: f64,
    /// The tolerance it exceeded.
    pub tolerance: f64,
}

impl fmt::Display for AxiomViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "axiom `{}` violated: deviation {:e} exceeds tolerance {:e}",
            self.axiom, self.deviation, self.tolerance
        )
    }
}

impl core::error::Error for AxiomViolation {}

fn within<T: Real>(axiom: &'static str, deviation: T, tol: T) -> Result<(), AxiomViolation> {
    if deviation <= tol {
        Ok(())
    } else {
        Err(AxiomViolation {
            axiom,
            deviation: deviation.to_subset().unwrap_or(f64::NAN),
            tolerance: tol.to_subset().unwrap_or(f64::NAN),
        })
    }
}

/// Checks the invariants of one element: `RᵀR = I`, `det R = 1`, `R R⁻¹ = I`,
/// `exp(log R) = R`, `vee(hat(log R)) = log R`, `‖log R‖ ≤ π`, a unit quaternion with
/// `w ≥ 0` that reproduces `R`.
///
/// # Errors
/// The first [`AxiomViolation`] found.
pub fn check_element<T: Real>(r: &SO3<T>, tol: T) -> Result<(), AxiomViolation> {
    let id = Matrix3::<T>::identity();
    within("orthogonality RᵀR = I", r.orthogonality_error(), tol)?;
    within(
        "det R = 1",
        (r.matrix().determinant() - T::one()).abs(),
        tol,
    )?;
    within(
        "inverse R R⁻¹ = I",
        (r.matrix() * r.inverse().matrix() - id).norm(),
        tol,
    )?;
    let w = r.log();
    within("exp∘log", (SO3::exp(&w).matrix() - r.matrix()).norm(), tol)?;
    within("vee∘hat", (vee(&hat(&w)) - w).norm(), tol)?;
    within("‖log R‖ ≤ π", (w.norm() - T::pi()).max(T::zero()), tol)?;
    let q = r.quaternion();
    within("unit quaternion", (q.norm() - T::one()).abs(), tol)?;
    within("quaternion w ≥ 0", (-q.w).max(T::zero()), T::zero())?;
    within(
        "quaternion reproduces R",
        (SO3::from_unit_quaternion_unchecked(&q).matrix() - r.matrix()).norm(),
        tol,
    )
}

/// Checks associativity `(ab)c = a(bc)`, the inverse of a product
/// `(ab)⁻¹ = b⁻¹a⁻¹`, `between(a, b) = a⁻¹b` and the identity `a·I = a`.
///
/// # Errors
/// The first [`AxiomViolation`] found.
pub fn check_group<T: Real>(
    a: &SO3<T>,
    b: &SO3<T>,
    c: &SO3<T>,
    tol: T,
) -> Result<(), AxiomViolation> {
    let lhs = (*a * *b) * *c;
    let rhs = *a * (*b * *c);
    within("associativity", (lhs.matrix() - rhs.matrix()).norm(), tol)?;
    let inv = (*a * *b).inverse();
    let inv2 = b.inverse() * a.inverse();
    within(
        "inverse of a product",
        (inv.matrix() - inv2.matrix()).norm(),
        tol,
    )?;
    within(
        "between",
        (a.between(b).matrix() - (a.inverse() * *b).matrix()).norm(),
        tol,
    )?;
    within(
        "identity",
        ((*a * SO3::identity()).matrix() - a.matrix()).norm(),
        T::zero(),
    )
}

/// Runs [`check_element`] on every [`examples`] element and [`check_group`] on every
/// ordered triple of them.
///
/// # Errors
/// The first [`AxiomViolation`] found.
pub fn check_examples<T: Real>(tol: T) -> Result<(), AxiomViolation> {
    let ex = examples::<T>();
    for a in &ex {
        check_element(a, tol)?;
        for b in &ex {
            for c in &ex {
                check_group(a, b, c, tol)?;
            }
        }
    }
    Ok(())
}

#[cfg(feature = "proptest")]
pub use strategies::{arb_angle, arb_rotation_vector, arb_so3, arb_unit_vector};

#[cfg(feature = "proptest")]
mod strategies {
    use core::f64::consts::PI;

    use nalgebra::Vector3;
    use proptest::prelude::*;

    use crate::{Real, SO3};

    /// A rotation angle in `[0, π]` \[rad\], weighted towards the hard cases: exactly
    /// `0`, `1e-8`, `π − 1e-8` and `π`, log-uniform tiny angles down to `1e-12`,
    /// log-uniform distances to `π` down to `1e-12`, and uniform angles.
    pub fn arb_angle() -> impl Strategy<Value = f64> {
        prop_oneof![
            1 => Just(0.0),
            1 => Just(1e-8),
            1 => Just(PI - 1e-8),
            1 => Just(PI),
            2 => (-12.0..-2.0_f64).prop_map(|e| 10f64.powf(e)),
            2 => (-12.0..-2.0_f64).prop_map(|e| PI - 10f64.powf(e)),
            4 => 0.0..=PI,
        ]
    }

    /// A unit vector, uniform on the sphere, in `f64`.
    pub fn arb_unit_vector() -> impl Strategy<Value = Vector3<f64>> {
        (-1.0..=1.0_f64, 0.0..(2.0 * PI)).prop_map(|(z, phi)| {
            let r = (1.0 - z * z).max(0.0).sqrt();
            Vector3::new(r * phi.cos(), r * phi.sin(), z)
        })
    }

    /// A rotation vector `θ n` with `θ` from [`arb_angle`] and `n` from
    /// [`arb_unit_vector`], converted to `T`.
    pub fn arb_rotation_vector<T: Real>() -> impl Strategy<Value = Vector3<T>> {
        (arb_angle(), arb_unit_vector()).prop_map(|(t, n)| (n * t).map(T::lit))
    }

    /// A rotation `exp(θ n)` over the full angle range (see [`arb_angle`]), or one of
    /// the exact [`super::examples`] (corner half-turns included).
    pub fn arb_so3<T: Real>() -> impl Strategy<Value = SO3<T>> {
        prop_oneof![
            6 => arb_rotation_vector::<T>().prop_map(|w| SO3::exp(&w)),
            1 => (0..super::EXAMPLE_COUNT).prop_map(|i| {
                super::examples::<T>().get(i).copied().unwrap_or_else(SO3::identity)
            }),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn there_are_at_least_three_examples_and_they_pass_the_axioms() {
        assert!(examples::<f64>().len() >= 3);
        assert_eq!(check_examples::<f64>(default_tolerance()), Ok(()));
        assert_eq!(check_examples::<f32>(default_tolerance()), Ok(()));
    }

    #[test]
    fn the_f32_half_turn_is_not_exactly_a_rotation() {
        let m = f32_half_turn::<f64>();
        assert!((m.determinant() - 1.0).abs() > 1e-12);
        assert!(SO3::try_from_matrix(m).is_err());
    }
}
