//! External disturbances on an agent's plant input (a torque, a force): none, constant,
//! sinusoidal, or bounded random from the agent's own seeded stream.

use formation_so3::nalgebra::Vector3;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::scenario::{Problems, Purpose, stream};

/// A disturbance section (`[disturbance]`) as written.
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DisturbanceSpec {
    /// None.
    #[default]
    None,
    /// `δ = value` on every agent.
    Constant {
        /// The value.
        value: [f64; 3],
    },
    /// `δ = amplitude · sin(frequency · t + phase)` on every agent.
    Sinusoidal {
        /// Amplitude per axis.
        amplitude: [f64; 3],
        /// Angular frequency \[rad/s\].
        frequency: f64,
        /// Phase \[rad\].
        #[serde(default)]
        phase: f64,
    },
    /// Uniform in the ball `‖δ‖ ≤ bound`, redrawn every step, per-agent seeded streams.
    BoundedRandom {
        /// The bound.
        bound: f64,
    },
}

impl DisturbanceSpec {
    /// The largest magnitude `‖δ‖` the disturbance takes (0 for none).
    pub fn max_norm(&self) -> f64 {
        match self {
            Self::None => 0.0,
            Self::Constant { value } => Vector3::from(*value).norm(),
            Self::Sinusoidal { amplitude, .. } => Vector3::from(*amplitude).norm(),
            Self::BoundedRandom { bound } => bound.abs(),
        }
    }

    /// Checks every value (finite, bound ≥ 0), keys under `disturbance.`.
    pub fn validate(&self, v: &mut Problems) {
        match self {
            Self::None => {}
            Self::Constant { value } => v.finite3("disturbance.value", value),
            Self::Sinusoidal {
                amplitude,
                frequency,
                phase,
            } => {
                v.finite3("disturbance.amplitude", amplitude);
                if !frequency.is_finite() {
                    v.push(
                        "disturbance.frequency",
                        frequency,
                        "a finite angular frequency in rad/s",
                    );
                }
                if !phase.is_finite() {
                    v.push("disturbance.phase", phase, "a finite phase in rad");
                }
            }
            Self::BoundedRandom { bound } => {
                if !(bound.is_finite() && *bound >= 0.0) {
                    v.push("disturbance.bound", bound, "a finite bound ≥ 0");
                }
            }
        }
    }

    /// Agent `agent`'s disturbance under `seed`.
    pub fn for_agent(&self, seed: u64, agent: u32) -> Disturbance {
        match self {
            Self::None => Disturbance::None,
            Self::Constant { value } => Disturbance::Constant(Vector3::from(*value)),
            Self::Sinusoidal {
                amplitude,
                frequency,
                phase,
            } => Disturbance::Sinusoidal {
                amplitude: Vector3::from(*amplitude),
                frequency: *frequency,
                phase: *phase,
            },
            Self::BoundedRandom { bound } => Disturbance::BoundedRandom {
                bound: *bound,
                rng: Box::new(stream(seed, Purpose::Disturbance, agent)),
            },
        }
    }
}

/// An external input `δ(t)` on one agent, added to its plant's input.
#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance {
    /// None.
    None,
    /// `δ = c`.
    Constant(Vector3<f64>),
    /// `δ = a sin(ω t + φ)` per component.
    Sinusoidal {
        /// Amplitude `a` per axis.
        amplitude: Vector3<f64>,
        /// Angular frequency `ω` \[rad/s\].
        frequency: f64,
        /// Phase `φ` \[rad\].
        phase: f64,
    },
    /// Uniform in the ball `‖δ‖ ≤ bound`, redrawn at the start of every step and held
    /// over the step, from this agent's own seeded stream.
    BoundedRandom {
        /// Radius of the ball.
        bound: f64,
        /// The agent's disturbance stream.
        rng: Box<ChaCha8Rng>,
    },
}

impl Disturbance {
    /// The value held over the step starting at `time` (advances the random stream).
    pub fn for_step(&mut self, time: f64) -> Vector3<f64> {
        match self {
            Self::None | Self::Sinusoidal { .. } => Vector3::zeros(),
            Self::Constant(c) => *c,
            Self::BoundedRandom { bound, rng } => {
                let _ = time;
                // Rejection from the cube: uniform in the unit ball, ≈1.9 draws per value.
                loop {
                    let v = Vector3::new(
                        rng.random::<f64>() * 2.0 - 1.0,
                        rng.random::<f64>() * 2.0 - 1.0,
                        rng.random::<f64>() * 2.0 - 1.0,
                    );
                    if v.norm_squared() <= 1.0 {
                        return v * *bound;
                    }
                }
            }
        }
    }

    /// The disturbance at stage time `t`, given the held per-step value.
    #[inline]
    pub fn at(&self, held: &Vector3<f64>, t: f64) -> Vector3<f64> {
        match self {
            Self::Sinusoidal {
                amplitude,
                frequency,
                phase,
            } => amplitude * (frequency * t + phase).sin(),
            _ => *held,
        }
    }

    /// Whether there is none.
    pub fn is_none(&self) -> bool {
        matches!(self, Self::None)
    }
}
