//! Seeded random streams: one per purpose, one sub-stream per agent.

use std::f64::consts::PI;

use formation_so3::SO3;
use formation_so3::nalgebra::{Quaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What a seeded random stream is for: each purpose has its own stream, and each
/// agent its own sub-stream, so adding a disturbance never changes initial conditions
/// and agent `k`'s draws do not depend on the other agents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Initial states.
    InitialConditions = 0x1f3a_9c51_7e2b_0d01,
    /// Random inertias and other per-agent parameters.
    Inertia = 0x2b7d_04e6_c1a8_5f02,
    /// Random graphs.
    Graph = 0x3c91_e2f7_5a06_b803,
    /// Random disturbances.
    Disturbance = 0x4d05_b7c3_9e1f_6a04,
}

/// The seeded stream of `purpose` for `agent`.
pub fn stream(seed: u64, purpose: Purpose, agent: u32) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ purpose as u64);
    rng.set_stream(u64::from(agent));
    rng
}

/// Uniform (Haar) rotation from three uniforms (Shoemake's subgroup algorithm).
pub fn uniform_so3(rng: &mut ChaCha8Rng) -> SO3<f64> {
    let (u1, u2, u3) = (
        rng.random::<f64>(),
        rng.random::<f64>(),
        rng.random::<f64>(),
    );
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (t2, t3) = (2.0 * PI * u2, 2.0 * PI * u3);
    let q = Quaternion::new(b * t3.cos(), a * t2.sin(), a * t2.cos(), b * t3.sin());
    SO3::from_unit_quaternion_unchecked(&q)
}

/// Uniform unit vector (`z` uniform in `[−1, 1]`, azimuth uniform).
pub fn unit_vector(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let z = 2.0 * rng.random::<f64>() - 1.0;
    let phi = 2.0 * PI * rng.random::<f64>();
    let r = (1.0 - z * z).max(0.0).sqrt();
    Vector3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Uniform in the ball of radius `radius` (rejection from the cube).
pub fn in_ball(rng: &mut ChaCha8Rng, radius: f64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random::<f64>() * 2.0 - 1.0,
            rng.random::<f64>() * 2.0 - 1.0,
            rng.random::<f64>() * 2.0 - 1.0,
        );
        if v.norm_squared() <= 1.0 {
            return v * radius;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_per_agent_and_per_purpose() {
        let a = stream(1, Purpose::InitialConditions, 0).random::<u64>();
        let b = stream(1, Purpose::InitialConditions, 1).random::<u64>();
        let c = stream(1, Purpose::Disturbance, 0).random::<u64>();
        assert!(a != b && a != c && b != c);
        assert_eq!(a, stream(1, Purpose::InitialConditions, 0).random::<u64>());
    }
}
