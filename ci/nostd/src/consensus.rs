//! The consensus laws of `formation_consensus` without std.

use formation_consensus::linear::LinearConsensus;
use formation_law::{AgentLaw, Neighbor};
use formation_so3::Real;
use formation_so3::nalgebra::Vector3;

/// Linear consensus of single integrators in ℝ³ against three neighbours.
pub fn check<T: Real>(w: Vector3<T>) -> T {
    let Ok(law) = LinearConsensus::<T, 3>::try_new(T::lit(2.0)) else {
        return T::zero();
    };
    let n = [Neighbor {
        weight: T::one(),
        message: -w,
    }; 3];
    law.output(T::zero(), &w, &(), &(), &n).command.norm()
}
