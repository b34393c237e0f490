//! The sections of the kind `lagrangian`: the agents' inertia, the formation law with
//! its offsets, and the reference trajectory of the formation's centre.

use formation_consensus::formation::balanced::BalancedGains;
use formation_consensus::formation::centre::CentreGains;
use formation_consensus::formation::lagrangian::{ConstantInertia, PeriodicInertia};
use formation_consensus::formation::{FormationError, Reference};
use formation_so3::nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::hold::Hold;
use crate::kinds::points::PositionSpec;
use crate::scenario::Problems;

/// A group of Lagrangian agents (`[agents]`, `kind = "lagrangian"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LagrangianAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// Initial positions `rᵢ(0)` \[m\].
    pub position: PositionSpec,
    /// Initial velocities `ṙᵢ(0)` \[m/s\] (at rest if absent).
    #[serde(default)]
    pub velocity: Option<PositionSpec>,
    /// The inertia `M(r)` and Coriolis-and-damping matrix `C(r, ṙ)` of every agent.
    pub inertia: InertiaSpec,
}

/// The inertia model of (5.37), one for every agent.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum InertiaSpec {
    /// `M = m I`, `C = c I`.
    Constant {
        /// `m > 0` \[kg\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        mass: f64,
        /// `c ≥ 0` \[kg/s\].
        #[serde(default)]
        #[schemars(range(min = 0))]
        damping: f64,
    },
    /// `M(r) = diag(m + μ sin² r_y, m + μ sin² r_z, m + μ sin² r_x)` with its
    /// Christoffel Coriolis matrix plus `c I`.
    Periodic {
        /// `m > 0` \[kg\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        mass: f64,
        /// `μ ≥ 0` \[kg\].
        #[schemars(range(min = 0))]
        variation: f64,
        /// `c ≥ 0` \[kg/s\].
        #[serde(default)]
        #[schemars(range(min = 0))]
        damping: f64,
    },
}

/// The inertia model, built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Inertia {
    /// See [`InertiaSpec::Constant`].
    Constant(ConstantInertia<f64>),
    /// See [`InertiaSpec::Periodic`].
    Periodic(PeriodicInertia<f64>),
}

impl InertiaSpec {
    /// The model, or the problem under `agents.inertia`.
    pub fn build(&self, v: &mut Problems) -> Option<Inertia> {
        let built = match *self {
            Self::Constant { mass, damping } => {
                ConstantInertia::try_new(mass, damping).map(Inertia::Constant)
            }
            Self::Periodic {
                mass,
                variation,
                damping,
            } => PeriodicInertia::try_new(mass, variation, damping).map(Inertia::Periodic),
        };
        built
            .map_err(|e| v.push("agents.inertia", format!("{self:?}"), e.to_string()))
            .ok()
    }
}

/// The formation law (`[law]`) and every agent's offset in the shape.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FormationLawSpec {
    /// The law (5.76) of a balanced graph.
    BalancedFormation {
        /// `k₁ > 0`, relative damping \[N·s/m\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        k1: f64,
        /// `k₂ > 0`, relative stiffness \[N/m\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        k2: f64,
        /// `k₃ > 0`, tracking damping \[1/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        k3: f64,
        /// `k₄ > 0`, tracking stiffness \[1/s²\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        k4: f64,
        /// `ε > 0`, the ratio of the time scales.
        #[schemars(extend("exclusiveMinimum" = 0))]
        epsilon: f64,
        /// The offsets `dᵢ` \[m\], one per agent: the shape is formed when every
        /// `rᵢ − dᵢ` agrees.
        offsets: Vec<[f64; 3]>,
        /// How the neighbours' messages are held between exchanges.
        #[serde(default)]
        hold: Hold,
    },
    /// The centre-and-offset law (5.65) of the complete graph.
    CentreFormation {
        /// `k_r1 > 0`, centre stiffness \[1/s²\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        k_r1: f64,
        /// `k_r2 > 0`, centre damping \[1/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        k_r2: f64,
        /// `k_e1 > 0`, shape stiffness (over `ε²`).
        #[schemars(extend("exclusiveMinimum" = 0))]
        k_e1: f64,
        /// `k_e2 > 0`, shape damping (over `ε`).
        #[schemars(extend("exclusiveMinimum" = 0))]
        k_e2: f64,
        /// `ε > 0`, the ratio of the time scales.
        #[schemars(extend("exclusiveMinimum" = 0))]
        epsilon: f64,
        /// The offsets `dᵢ` from the centre \[m\], one per agent (summing to zero).
        offsets: Vec<[f64; 3]>,
        /// How the neighbours' messages are held between exchanges.
        #[serde(default)]
        hold: Hold,
    },
}

/// The formation law's gains, built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FormationGains {
    /// (5.76).
    Balanced(BalancedGains<f64>),
    /// (5.65).
    Centre(CentreGains<f64>),
}

impl FormationLawSpec {
    /// The offsets `dᵢ`.
    pub fn offsets(&self) -> &[[f64; 3]] {
        match self {
            Self::BalancedFormation { offsets, .. } | Self::CentreFormation { offsets, .. } => {
                offsets
            }
        }
    }

    /// The hold of the neighbours' messages.
    pub fn hold(&self) -> Hold {
        match self {
            Self::BalancedFormation { hold, .. } | Self::CentreFormation { hold, .. } => *hold,
        }
    }

    /// `ε`.
    pub fn epsilon(&self) -> f64 {
        match self {
            Self::BalancedFormation { epsilon, .. } | Self::CentreFormation { epsilon, .. } => {
                *epsilon
            }
        }
    }

    /// The gains, with every problem of the section (`n` agents) pushed to `v`.
    pub fn build(&self, v: &mut Problems, n: u32) -> Option<FormationGains> {
        v.count("law.offsets", self.offsets().len(), n);
        for (k, d) in self.offsets().iter().enumerate() {
            v.finite3(&format!("law.offsets[{k}]"), d);
        }
        let gains = match *self {
            Self::BalancedFormation {
                k1,
                k2,
                k3,
                k4,
                epsilon,
                ..
            } => BalancedGains::try_new(k1, k2, k3, k4, epsilon).map(FormationGains::Balanced),
            Self::CentreFormation {
                k_r1,
                k_r2,
                k_e1,
                k_e2,
                epsilon,
                ..
            } => CentreGains::try_new(k_r1, k_r2, k_e1, k_e2, epsilon).map(FormationGains::Centre),
        };
        gains
            .map_err(|e| match e {
                FormationError::NotPositive { name, value } => {
                    v.push(&format!("law.{name}"), value, "a finite value > 0");
                }
                other => v.push("law", "…", other.to_string()),
            })
            .ok()
    }
}

/// The reference trajectory `R_r(t)` of the formation's centre (`[reference]`).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ReferenceSpec {
    /// At rest at `position`.
    Fixed {
        /// `R_r` \[m\].
        position: [f64; 3],
    },
    /// `R_r = start + velocity · t`.
    Line {
        /// `R_r(0)` \[m\].
        start: [f64; 3],
        /// `Ṙ_r` \[m/s\].
        velocity: [f64; 3],
    },
    /// A helix about the vertical through `centre`:
    /// `R_r = centre + (ρ cos ωt, ρ sin ωt, v_z t)`.
    Helix {
        /// The axis' point at `t = 0` \[m\].
        centre: [f64; 3],
        /// `ρ` \[m\].
        radius: f64,
        /// `ω` \[rad/s\].
        rate: f64,
        /// `v_z` \[m/s\].
        climb: f64,
    },
}

impl ReferenceSpec {
    /// Checks the values, keys under `reference.`.
    pub fn validate(&self, v: &mut Problems) {
        match self {
            Self::Fixed { position } => v.finite3("reference.position", position),
            Self::Line { start, velocity } => {
                v.finite3("reference.start", start);
                v.finite3("reference.velocity", velocity);
            }
            Self::Helix {
                centre,
                radius,
                rate,
                climb,
            } => {
                v.finite3("reference.centre", centre);
                v.non_negative("reference.radius", *radius, "a finite radius ≥ 0 in m");
                v.finite("reference.rate", *rate, "a finite rate in rad/s");
                v.finite("reference.climb", *climb, "a finite climb rate in m/s");
            }
        }
    }

    /// `R_r(t)`, `Ṙ_r(t)`, `R̈_r(t)`.
    pub fn at(&self, t: f64) -> Reference<f64> {
        match *self {
            Self::Fixed { position } => Reference {
                position: Vector3::from(position),
                ..Reference::default()
            },
            Self::Line { start, velocity } => {
                let v = Vector3::from(velocity);
                Reference {
                    position: Vector3::from(start) + v * t,
                    velocity: v,
                    acceleration: Vector3::zeros(),
                }
            }
            Self::Helix {
                centre,
                radius,
                rate,
                climb,
            } => {
                let (s, c) = (rate * t).sin_cos();
                let w2 = rate * rate;
                Reference {
                    position: Vector3::from(centre)
                        + Vector3::new(radius * c, radius * s, climb * t),
                    velocity: Vector3::new(-radius * rate * s, radius * rate * c, climb),
                    acceleration: Vector3::new(-radius * w2 * c, -radius * w2 * s, 0.0),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_helix_derivatives_are_consistent() {
        let r = ReferenceSpec::Helix {
            centre: [15.0, 15.0, 0.0],
            radius: 10.0,
            rate: 0.1,
            climb: 0.2,
        };
        let (t, h) = (3.7, 1e-5);
        let d = (r.at(t + h).position - r.at(t - h).position) / (2.0 * h);
        let dd = (r.at(t + h).velocity - r.at(t - h).velocity) / (2.0 * h);
        assert!((d - r.at(t).velocity).norm() < 1e-8);
        assert!((dd - r.at(t).acceleration).norm() < 1e-8);
    }
}
