//! The scalar bound shared by every geometry and control function of the workspace.

/// Scalar for all geometry and control code: `f32` or `f64`.
///
/// Every law, plant and integrator of the workspace is generic over it, so the same law
/// compiles for an `f32` flight computer and an `f64` simulation.
///
/// # Examples
/// ```
/// use formation_law::Real;
/// fn half<T: Real>(x: T) -> T { x * T::lit(0.5) }
/// assert_eq!(half(3.0_f32), 1.5);
/// assert_eq!(f64::eps(), f64::EPSILON);
/// ```
pub trait Real: nalgebra::RealField + Copy + Default {
    /// Machine epsilon of the type (`2⁻⁵²` for `f64`, `2⁻²³` for `f32`).
    fn eps() -> Self {
        Self::default_epsilon()
    }

    /// `x` converted from an `f64` literal (rounded to nearest for `f32`).
    fn lit(x: f64) -> Self {
        nalgebra::convert(x)
    }
}

impl<T: nalgebra::RealField + Copy + Default> Real for T {}
