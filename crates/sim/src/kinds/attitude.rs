//! Initial attitudes and body rates of the attitude kinds (`rigid_body`,
//! `time_varying_inertia`), each agent's from its own seeded stream.

use std::f64::consts::PI;

use formation_so3::SO3;
use formation_so3::nalgebra::{Quaternion, Vector3};
use rand::RngExt;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::scenario::{MAX_AGENTS, Problems, Purpose, in_ball, stream, uniform_so3, unit_vector};

/// Initial attitudes.
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum AttitudeSpec {
    /// Every agent at the identity.
    #[default]
    Identity,
    /// Unit quaternions `(w, x, y, z)`, one per agent (normalised).
    Quaternions {
        /// One quaternion per agent.
        values: Vec<[f64; 4]>,
    },
    /// Rotation vectors `θ a` \[rad\], one per agent (`R = exp(hat(θa))`).
    RotationVectors {
        /// One rotation vector per agent.
        values: Vec<[f64; 3]>,
    },
    /// Uniform (Haar) on SO(3), independently per agent.
    Uniform,
    /// Uniform on SO(3) conditioned on an angle of at least `min_angle` from agent 0
    /// (agent 0 itself uniform).
    MinAngleFromFirst {
        /// Least geodesic distance to agent 0 \[rad\], in `[0, π)`.
        min_angle: f64,
    },
    /// `R = exp(hat(θ a))` with `a` uniform on the sphere and `θ` uniform in
    /// `[0, max_angle]`: a spread around the identity.
    RandomAngle {
        /// Largest angle \[rad\], in `[0, π]`.
        max_angle: f64,
    },
}

/// Initial body rates \[rad/s\].
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RateSpec {
    /// Every agent at rest.
    #[default]
    Zero,
    /// The same rate for every agent.
    Same {
        /// `Ω(0)`.
        value: [f64; 3],
    },
    /// One rate per agent.
    Given {
        /// One `Ω(0)` per agent.
        values: Vec<[f64; 3]>,
    },
    /// Uniform in the ball `‖Ω(0)‖ ≤ max` (seeded).
    UniformBall {
        /// Radius \[rad/s\].
        max: f64,
    },
}

impl AttitudeSpec {
    /// Checks the values for `n` agents, keys under `agents.attitude`.
    pub fn validate(&self, v: &mut Problems, n: u32) {
        match self {
            Self::Quaternions { values } => {
                v.count("agents.attitude.values", values.len(), n);
                for (k, q) in values.iter().enumerate() {
                    let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if !(norm.is_finite() && norm > 0.0) {
                        v.push(
                            &format!("agents.attitude.values[{k}]"),
                            format!("{q:?}"),
                            "a non-zero finite quaternion",
                        );
                    }
                }
            }
            Self::RotationVectors { values } => {
                v.count("agents.attitude.values", values.len(), n);
                for (k, r) in values.iter().enumerate() {
                    v.finite3(&format!("agents.attitude.values[{k}]"), r);
                }
            }
            Self::MinAngleFromFirst { min_angle } => {
                if !(0.0..PI - 1e-6).contains(min_angle) {
                    v.push(
                        "agents.attitude.min_angle",
                        min_angle,
                        "an angle in [0, π) radians",
                    );
                }
            }
            Self::RandomAngle { max_angle } => {
                if !(0.0..=PI).contains(max_angle) {
                    v.push(
                        "agents.attitude.max_angle",
                        max_angle,
                        "an angle in [0, π] radians",
                    );
                }
            }
            Self::Identity | Self::Uniform => {}
        }
    }

    /// The initial attitude of agent `k`, from `k`'s own stream (and agent 0's for
    /// [`AttitudeSpec::MinAngleFromFirst`]) only.
    pub fn of(&self, seed: u64, k: u32) -> SO3<f64> {
        let mut rng = stream(seed, Purpose::InitialConditions, k);
        match self {
            Self::Identity => SO3::identity(),
            Self::Quaternions { values } => {
                let [w, x, y, z] = values
                    .get(k as usize)
                    .copied()
                    .unwrap_or([1.0, 0.0, 0.0, 0.0]);
                SO3::from_quaternion(&Quaternion::new(w, x, y, z)).unwrap_or_default()
            }
            Self::RotationVectors { values } => SO3::exp(&Vector3::from(
                values.get(k as usize).copied().unwrap_or([0.0; 3]),
            )),
            Self::Uniform => uniform_so3(&mut rng),
            Self::MinAngleFromFirst { min_angle } => {
                let first = uniform_so3(&mut stream(seed, Purpose::InitialConditions, 0));
                if k == 0 {
                    return first;
                }
                // Haar measure conditioned on θ ≥ min_angle: axis uniform, angle with
                // density ∝ 1 − cos θ on [min_angle, π] (rejection against 2).
                let axis = unit_vector(&mut rng);
                loop {
                    let theta = min_angle + (PI - min_angle) * rng.random::<f64>();
                    if 2.0 * rng.random::<f64>() <= 1.0 - theta.cos() {
                        return first * SO3::exp(&(axis * theta));
                    }
                }
            }
            Self::RandomAngle { max_angle } => {
                let axis = unit_vector(&mut rng);
                SO3::exp(&(axis * (max_angle * rng.random::<f64>())))
            }
        }
    }
}

impl RateSpec {
    /// Checks the values for `n` agents, keys under `agents.rate`.
    pub fn validate(&self, v: &mut Problems, n: u32) {
        match self {
            Self::Zero => {}
            Self::Same { value } => v.finite3("agents.rate.value", value),
            Self::Given { values } => {
                v.count("agents.rate.values", values.len(), n);
                for (k, r) in values.iter().enumerate() {
                    v.finite3(&format!("agents.rate.values[{k}]"), r);
                }
            }
            Self::UniformBall { max } => {
                if !(max.is_finite() && *max >= 0.0) {
                    v.push("agents.rate.max", max, "a finite radius ≥ 0 in rad/s");
                }
            }
        }
    }

    /// The largest initial rate `‖Ω(0)‖` of any agent \[rad/s\].
    pub fn max_norm(&self) -> f64 {
        let norm = |v: &[f64; 3]| Vector3::from(*v).norm();
        match self {
            Self::Zero => 0.0,
            Self::Same { value } => norm(value),
            Self::Given { values } => values.iter().map(norm).fold(0.0, f64::max),
            Self::UniformBall { max } => *max,
        }
    }

    /// The initial body rate of agent `k` \[rad/s\].
    pub fn of(&self, seed: u64, k: u32) -> Vector3<f64> {
        match self {
            Self::Zero => Vector3::zeros(),
            Self::Same { value } => Vector3::from(*value),
            Self::Given { values } => {
                Vector3::from(values.get(k as usize).copied().unwrap_or([0.0; 3]))
            }
            Self::UniformBall { max } => {
                // A separate sub-stream from the attitude's (offset by the agent count cap).
                let mut rng = stream(
                    seed,
                    Purpose::InitialConditions,
                    k.wrapping_add(MAX_AGENTS + 1),
                );
                in_ball(&mut rng, *max)
            }
        }
    }
}

/// Whether the first four words are a unit quaternion to within `1e-6`: the content
/// check of the attitude kinds' messages (generous compared with rounding, ≈ 1e-15 per
/// step, but far below any meaningful attitude error).
///
/// # Errors
/// The reason, if the norm is off or there are fewer than four words.
pub fn unit_quaternion_first(words: &[f64]) -> Result<(), &'static str> {
    let norm = words.iter().take(4).map(|x| x * x).sum::<f64>().sqrt();
    if (norm - 1.0).abs() <= 1e-6 {
        Ok(())
    } else {
        Err("attitude is not a unit quaternion (‖q‖ more than 1e-6 from 1)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_angle_from_first_holds() {
        let spec = AttitudeSpec::MinAngleFromFirst { min_angle: 2.8 };
        let r0 = spec.of(3, 0);
        for k in 1..20 {
            assert!(r0.angle_to(&spec.of(3, k)) >= 2.8 - 1e-12);
        }
    }

    #[test]
    fn a_non_unit_quaternion_is_refused() {
        assert!(unit_quaternion_first(&[1.0, 0.0, 0.0, 0.0, 5.0]).is_ok());
        assert!(unit_quaternion_first(&[1.0, 1.0, 0.0, 0.0]).is_err());
        assert!(unit_quaternion_first(&[0.0; 4]).is_err());
        assert!(unit_quaternion_first(&[1.0 + 1e-9, 0.0, 0.0, 0.0]).is_ok());
    }
}
