//! The spaces a state lives in: vector spaces, and manifolds reached through a
//! retraction (the unit quaternions of SO(3), the circle).
//!
//! [`crate::integrator::rk4`] moves a state by `x ⊕ σ` ([`Manifold::retract`]) with the
//! stage increments mapped through [`Manifold::dexp_inv`]: on a vector space that is
//! classical RK4, on a Lie group the Runge–Kutta–Munthe-Kaas method RKMK4. Products of
//! manifolds are tuples, so a rigid body with adaptive estimates is
//! `((UnitQuaternion, Vector3), Matrix3)`.

use nalgebra::{Quaternion, SMatrix, UnitQuaternion, Vector3};

use crate::Real;

/// A real vector space: the tangent space of a [`Manifold`], and a manifold itself.
///
/// `add` and `scale` are element by element, so every implementation (scalars,
/// nalgebra matrices, arrays and tuples of them) rounds the same way.
pub trait VectorSpace<T>: Copy {
    /// The zero vector.
    fn zeros() -> Self;
    /// `self + other`.
    #[must_use]
    fn add(&self, other: &Self) -> Self;
    /// `self · a`.
    #[must_use]
    fn scale(&self, a: T) -> Self;
    /// Whether every component is finite.
    fn all_finite(&self) -> bool;
}

/// A state space the integrator moves on: `x ⊕ σ` for a tangent vector `σ`.
///
/// # Examples
/// The circle: `retract` adds, `normalize` wraps to `[−π, π)`.
/// ```
/// use formation_law::{Circle, Manifold};
/// let theta = Circle(3.0_f64).retract(&0.5).normalize();
/// assert!((theta.0 - (3.5 - 2.0 * core::f64::consts::PI)).abs() < 1e-15);
/// ```
pub trait Manifold<T>: Copy {
    /// The tangent space.
    type Tangent: VectorSpace<T>;

    /// `x ⊕ σ`: `x + σ` on a vector space, `x · exp(σ)` on a Lie group (right
    /// trivialization, body coordinates).
    #[must_use]
    fn retract(&self, sigma: &Self::Tangent) -> Self;

    /// The rate of the chart coordinate `σ` of `x₀ ⊕ σ` moving with body velocity `w`:
    /// `dexp⁻¹_σ(w)`; the identity on a vector space (the default).
    fn dexp_inv(sigma: &Self::Tangent, w: &Self::Tangent) -> Self::Tangent {
        let _ = sigma;
        *w
    }

    /// The representative kept after a whole step (a unit quaternion renormalized, an
    /// angle wrapped); the default keeps the value.
    #[must_use]
    fn normalize(&self) -> Self {
        *self
    }

    /// Whether every component is finite.
    fn is_finite(&self) -> bool;
}

macro_rules! scalar {
    ($($t:ty),*) => {$(
        impl VectorSpace<$t> for $t {
            #[inline]
            fn zeros() -> Self {
                0.0
            }
            #[inline]
            fn add(&self, other: &Self) -> Self {
                self + other
            }
            #[inline]
            fn scale(&self, a: $t) -> Self {
                self * a
            }
            #[inline]
            fn all_finite(&self) -> bool {
                self.is_finite()
            }
        }

        impl Manifold<$t> for $t {
            type Tangent = $t;
            #[inline]
            fn retract(&self, sigma: &$t) -> Self {
                self + sigma
            }
            #[inline]
            fn is_finite(&self) -> bool {
                <$t>::is_finite(*self)
            }
        }
    )*};
}
scalar!(f32, f64);

impl<T: Real, const R: usize, const C: usize> VectorSpace<T> for SMatrix<T, R, C> {
    #[inline]
    fn zeros() -> Self {
        Self::zeros()
    }
    #[inline]
    fn add(&self, other: &Self) -> Self {
        self + other
    }
    #[inline]
    fn scale(&self, a: T) -> Self {
        self * a
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.iter().all(nalgebra::ComplexField::is_finite)
    }
}

impl<T: Real, const R: usize, const C: usize> Manifold<T> for SMatrix<T, R, C> {
    type Tangent = Self;
    #[inline]
    fn retract(&self, sigma: &Self) -> Self {
        self + sigma
    }
    #[inline]
    fn is_finite(&self) -> bool {
        VectorSpace::all_finite(self)
    }
}

impl<T: Copy, V: VectorSpace<T>, const N: usize> VectorSpace<T> for [V; N] {
    #[inline]
    fn zeros() -> Self {
        [V::zeros(); N]
    }
    #[inline]
    fn add(&self, other: &Self) -> Self {
        let mut out = *self;
        for (o, b) in out.iter_mut().zip(other) {
            *o = o.add(b);
        }
        out
    }
    #[inline]
    fn scale(&self, a: T) -> Self {
        let mut out = *self;
        for o in &mut out {
            *o = o.scale(a);
        }
        out
    }
    #[inline]
    fn all_finite(&self) -> bool {
        self.iter().all(VectorSpace::all_finite)
    }
}

impl<T: Copy, V: Manifold<T>, const N: usize> Manifold<T> for [V; N] {
    type Tangent = [V::Tangent; N];
    #[inline]
    fn retract(&self, sigma: &Self::Tangent) -> Self {
        let mut out = *self;
        for (o, s) in out.iter_mut().zip(sigma) {
            *o = o.retract(s);
        }
        out
    }
    #[inline]
    fn dexp_inv(sigma: &Self::Tangent, w: &Self::Tangent) -> Self::Tangent {
        let mut out = *w;
        for (o, s) in out.iter_mut().zip(sigma) {
            *o = V::dexp_inv(s, o);
        }
        out
    }
    #[inline]
    fn normalize(&self) -> Self {
        let mut out = *self;
        for o in &mut out {
            *o = o.normalize();
        }
        out
    }
    #[inline]
    fn is_finite(&self) -> bool {
        self.iter().all(Manifold::is_finite)
    }
}

impl<T> VectorSpace<T> for () {
    #[inline]
    fn zeros() -> Self {}
    #[inline]
    fn add(&self, _other: &Self) -> Self {}
    #[inline]
    fn scale(&self, _a: T) -> Self {}
    #[inline]
    fn all_finite(&self) -> bool {
        true
    }
}

impl<T> Manifold<T> for () {
    type Tangent = ();
    #[inline]
    fn retract(&self, _sigma: &()) -> Self {}
    #[inline]
    fn is_finite(&self) -> bool {
        true
    }
}

macro_rules! tuple {
    ($($name:ident $idx:tt),+) => {
        impl<T: Copy, $($name: VectorSpace<T>),+> VectorSpace<T> for ($($name,)+) {
            #[inline]
            fn zeros() -> Self {
                ($($name::zeros(),)+)
            }
            #[inline]
            fn add(&self, other: &Self) -> Self {
                ($(self.$idx.add(&other.$idx),)+)
            }
            #[inline]
            fn scale(&self, a: T) -> Self {
                ($(self.$idx.scale(a),)+)
            }
            #[inline]
            fn all_finite(&self) -> bool {
                $(self.$idx.all_finite())&&+
            }
        }

        impl<T: Copy, $($name: Manifold<T>),+> Manifold<T> for ($($name,)+) {
            type Tangent = ($($name::Tangent,)+);
            #[inline]
            fn retract(&self, sigma: &Self::Tangent) -> Self {
                ($(self.$idx.retract(&sigma.$idx),)+)
            }
            #[inline]
            fn dexp_inv(sigma: &Self::Tangent, w: &Self::Tangent) -> Self::Tangent {
                ($($name::dexp_inv(&sigma.$idx, &w.$idx),)+)
            }
            #[inline]
            fn normalize(&self) -> Self {
                ($(self.$idx.normalize(),)+)
            }
            #[inline]
            fn is_finite(&self) -> bool {
                $(Manifold::is_finite(&self.$idx))&&+
            }
        }
    };
}
tuple!(A 0);
tuple!(A 0, B 1);
tuple!(A 0, B 1, C 2);
tuple!(A 0, B 1, C 2, D 3);

/// The unit quaternion of the rotation `exp(hat(ω))`: `(cos(θ/2), sin(θ/2) ω/θ)`,
/// `θ = ‖ω‖` \[rad\].
///
/// Below `θ = 0.1` the even series in `θ²` (no sine, square root or division; the first
/// omitted terms below `3.4e-19`), the trigonometric form above; `ω` of any finite size
/// gives a unit quaternion, NaN gives NaN.
///
/// # Examples
/// ```
/// use formation_law::space::quaternion_exp;
/// use nalgebra::Vector3;
/// let q = quaternion_exp(&Vector3::new(0.0, 0.0, 1.0_f64));
/// assert!((q.w - 0.5_f64.cos()).abs() < 1e-16 && (q.k - 0.5_f64.sin()).abs() < 1e-16);
/// ```
pub fn quaternion_exp<T: Real>(omega: &Vector3<T>) -> Quaternion<T> {
    let one = T::one();
    let t = omega.norm_squared();
    // cos(θ/2) = Σ (−t/4)ᵏ/(2k)!, sin(θ/2)/θ = ½ Σ (−t/4)ᵏ/(2k+1)!.
    let (w, s) = if t < T::lit(2.5e-5) {
        // θ < 0.005: first omitted terms t³/46080 < 3.4e-19, t³/645120 < 2.5e-20.
        (
            one - t * T::lit(1.0 / 8.0) + t * t * T::lit(1.0 / 384.0),
            T::lit(0.5) - t * T::lit(1.0 / 48.0) + t * t * T::lit(1.0 / 3840.0),
        )
    } else if t < T::lit(0.01) {
        // θ < 0.1, Horner form: first omitted terms t⁵/3.7e9 < 2.7e-20 and smaller.
        let u = t * T::lit(0.25);
        (
            one - u
                * T::lit(1.0 / 2.0)
                * (one
                    - u * T::lit(1.0 / 12.0)
                        * (one - u * T::lit(1.0 / 30.0) * (one - u * T::lit(1.0 / 56.0)))),
            T::lit(0.5)
                * (one
                    - u * T::lit(1.0 / 6.0)
                        * (one
                            - u * T::lit(1.0 / 20.0)
                                * (one - u * T::lit(1.0 / 42.0) * (one - u * T::lit(1.0 / 72.0))))),
        )
    } else {
        let theta = if t.is_finite() {
            t.sqrt()
        } else {
            let m = omega.amax();
            (omega / m).norm() * m
        };
        let half = theta * T::lit(0.5);
        (half.cos(), half.sin() / theta)
    };
    Quaternion::new(w, omega.x * s, omega.y * s, omega.z * s)
}

/// SO(3) as unit quaternions (Hamilton, `w ≥ 0` kept after each step), the chart of
/// a rigid body's attitude: `q ⊕ Θ = q ⊗ exp(Θ)` with `Θ` in body axes \[rad\], so
/// `q̇ = ½ q ⊗ Ω` (3.5) integrates with the body rate `Ω` as the tangent.
///
/// `dexp⁻¹_Θ(w) = w + ½ Θ×w + (1/12) Θ×(Θ×w)`: the inverse right Jacobian truncated
/// after the `Θ²` term, which is what order 4 needs (the stage increments are
/// `O(h)`). After a whole step `q` is put back on the unit sphere by one Newton step
/// for `1/‖q‖` (its norm is off by rounding only, so that is exact to rounding) and
/// its sign chosen so that `w ≥ 0`.
impl<T: Real> Manifold<T> for UnitQuaternion<T> {
    type Tangent = Vector3<T>;

    #[inline]
    fn retract(&self, sigma: &Vector3<T>) -> Self {
        UnitQuaternion::new_unchecked(self.quaternion() * quaternion_exp(sigma))
    }

    #[inline]
    fn dexp_inv(sigma: &Vector3<T>, w: &Vector3<T>) -> Vector3<T> {
        let tw = sigma.cross(w);
        w + tw * T::lit(0.5) + sigma.cross(&tw) * T::lit(1.0 / 12.0)
    }

    #[inline]
    fn normalize(&self) -> Self {
        let q = self.quaternion();
        let q = q * ((T::lit(3.0) - q.norm_squared()) * T::lit(0.5));
        UnitQuaternion::new_unchecked(if q.w < T::zero() { -q } else { q })
    }

    #[inline]
    fn is_finite(&self) -> bool {
        self.coords.iter().all(nalgebra::ComplexField::is_finite)
    }
}

/// A point of the circle SO(2) as its angle `θ` \[rad\], kept in `[−π, π)` after each step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Circle<T>(pub T);

impl<T: Real + VectorSpace<T>> Manifold<T> for Circle<T> {
    type Tangent = T;

    #[inline]
    fn retract(&self, sigma: &T) -> Self {
        Self(self.0 + *sigma)
    }

    #[inline]
    fn normalize(&self) -> Self {
        let pi = T::pi();
        let two_pi = T::two_pi();
        let x = self.0;
        if x >= -pi && x < pi {
            *self
        } else {
            let wrapped = x - two_pi * ((x + pi) / two_pi).floor();
            // Rounding may land exactly on π.
            Self(if wrapped >= pi {
                wrapped - two_pi
            } else {
                wrapped
            })
        }
    }

    #[inline]
    fn is_finite(&self) -> bool {
        self.0.is_finite()
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_retraction_renormalizes_with_a_non_negative_scalar_part() {
        let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.1, -3.0, 0.2_f64));
        let r = q.retract(&Vector3::new(0.0, -0.4, 0.0)).normalize();
        assert!(r.w >= 0.0);
        assert!((r.quaternion().norm() - 1.0).abs() < 1e-15);
        let direct = q * UnitQuaternion::from_scaled_axis(Vector3::new(0.0, -0.4, 0.0));
        assert!(r.angle_to(&direct) < 1e-14);
    }

    #[test]
    fn circle_wraps_into_its_half_open_interval() {
        let pi = core::f64::consts::PI;
        for x in [-pi, pi, 3.0 * pi, -7.5, 100.0, -1e-17] {
            let y = Circle(x).normalize().0;
            assert!((-pi..pi).contains(&y), "{x} → {y}");
            assert!(
                ((x - y) / (2.0 * pi)).fract().abs() < 1e-12
                    || ((x - y) / (2.0 * pi)).fract().abs() > 1.0 - 1e-12
            );
        }
        assert_eq!(Circle(0.5).normalize().0, 0.5);
    }

    #[test]
    fn tuples_and_arrays_act_componentwise() {
        let a = (Vector3::new(1.0, 2.0, 3.0_f64), 4.0_f64);
        let b = a.add(&a).scale(0.5);
        assert_eq!(b, a);
        assert!(VectorSpace::all_finite(&a) && Manifold::is_finite(&a));
        assert!(!Manifold::is_finite(&(
            Vector3::new(f64::NAN, 0.0, 0.0),
            1.0
        )));
        let arr = [1.0_f64, 2.0].retract(&[0.5, 0.5]);
        assert_eq!(arr, [1.5, 2.5]);
    }
}
