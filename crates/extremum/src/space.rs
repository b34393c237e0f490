//! The estimate structs of the laws as vector spaces, so the integrator moves them
//! alongside the plant ([`formation_law::Manifold`] with the struct as its own tangent).

use formation_law::Real;
use nalgebra::SMatrix;

/// What a filter acts on and an estimate struct is made of: a scalar or a fixed-size
/// matrix, added and scaled element by element (the scalar type itself included,
/// which `VectorSpace` covers only for the concrete `f32` and `f64`).
pub trait Signal<T>: Copy {
    /// Zero.
    fn zero() -> Self;
    /// `self + other`.
    #[must_use]
    fn plus(&self, other: &Self) -> Self;
    /// `self · a`.
    #[must_use]
    fn times(&self, a: T) -> Self;
    /// Whether every component is finite.
    fn finite(&self) -> bool;
}

impl<T: Real> Signal<T> for T {
    #[inline]
    fn zero() -> Self {
        T::zero()
    }
    #[inline]
    fn plus(&self, other: &Self) -> Self {
        *self + *other
    }
    #[inline]
    fn times(&self, a: T) -> Self {
        *self * a
    }
    #[inline]
    fn finite(&self) -> bool {
        self.is_finite()
    }
}

impl<T: Real, const R: usize, const C: usize> Signal<T> for SMatrix<T, R, C> {
    #[inline]
    fn zero() -> Self {
        Self::zeros()
    }
    #[inline]
    fn plus(&self, other: &Self) -> Self {
        self + other
    }
    #[inline]
    fn times(&self, a: T) -> Self {
        self * a
    }
    #[inline]
    fn finite(&self) -> bool {
        self.iter().all(nalgebra::ComplexField::is_finite)
    }
}

/// Implements `VectorSpace<T>` and `Manifold<T>` (its own tangent) for a struct whose
/// fields are all `Signal<T>`s.
macro_rules! linear_space {
    ($ty:ident < T $(, const $n:ident : usize)* > { $($field:ident),+ $(,)? }) => {
        impl<T: formation_law::Real $(, const $n: usize)*> formation_law::VectorSpace<T>
            for $ty<T $(, $n)*>
        {
            #[inline]
            fn zeros() -> Self {
                Self { $($field: $crate::space::Signal::zero()),+ }
            }
            #[inline]
            fn add(&self, other: &Self) -> Self {
                Self { $($field: $crate::space::Signal::plus(&self.$field, &other.$field)),+ }
            }
            #[inline]
            fn scale(&self, a: T) -> Self {
                Self { $($field: $crate::space::Signal::times(&self.$field, a)),+ }
            }
            #[inline]
            fn all_finite(&self) -> bool {
                $($crate::space::Signal::finite(&self.$field))&&+
            }
        }

        impl<T: formation_law::Real $(, const $n: usize)*> formation_law::Manifold<T>
            for $ty<T $(, $n)*>
        {
            type Tangent = Self;
            #[inline]
            fn retract(&self, sigma: &Self) -> Self {
                formation_law::VectorSpace::add(self, sigma)
            }
            #[inline]
            fn is_finite(&self) -> bool {
                formation_law::VectorSpace::all_finite(self)
            }
        }
    };
}
pub(crate) use linear_space;
