//! The scalar bound shared by every geometry and control function: `f32` or `f64`,
//! defined once in `formation-law` for the whole workspace.

pub use formation_law::Real;
