//! The scalar bound shared by every geometry and control function.

/// Scalar for all geometry and control code: `f32` or `f64`.
///
/// Every function of this crate is generic over it, so the same law compiles for an
/// `f32` flight computer and an `f64` simulation.
pub trait Real: nalgebra::RealField + Copy {
    /// Machine epsilon of the type (`2⁻⁵²` for `f64`, `2⁻²³` for `f32`).
    fn eps() -> Self {
        Self::default_epsilon()
    }

    /// `x` converted from an `f64` literal (rounded to nearest for `f32`).
    fn lit(x: f64) -> Self {
        nalgebra::convert(x)
    }
}

impl<T: nalgebra::RealField + Copy> Real for T {}
