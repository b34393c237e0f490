//! The time-varying-inertia kind's scenario sections as written: agents, law,
//! reference, observer.

use formation_so3::SO3;
use formation_so3::nalgebra::Vector3;
use formation_so3::plant::MassMotion;
use formation_so3::tracking::FuelTank;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::super::attitude::{AttitudeSpec, RateSpec};
use super::super::disturbance::DisturbanceSpec;
use crate::scenario::Problems;

/// The kind's sections as written.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
pub(super) struct Spec {
    pub(super) agents: Agents,
    pub(super) law: Law,
    pub(super) reference: ReferenceSpec,
    #[serde(default)]
    pub(super) disturbance: DisturbanceSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum Agents {
    TimeVaryingInertia(TimeVaryingInertiaAgents),
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum Law {
    GeometricTracking(TrackingSpec),
}

/// A group of spacecraft whose inertia varies in time, by one of two models (exactly
/// one of `fuel_tank` and `moving_mass`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeVaryingInertiaAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// A depleting fuel tank (3.94)–(3.99), the same on every agent.
    #[serde(default)]
    pub fuel_tank: Option<FuelTankSpec>,
    /// A mass moving on a line through the centre of mass (3.93), the same on every agent.
    #[serde(default)]
    pub moving_mass: Option<MovingMassSpec>,
    /// Their initial attitudes.
    #[serde(default)]
    pub attitude: AttitudeSpec,
    /// Their initial body rates.
    #[serde(default)]
    pub rate: RateSpec,
}

/// The fuel-tank inertia model (3.94)–(3.99): `I(ψ) = I_dry + (m₀ − c₁ψ₁)α₁`,
/// `ψ̇₁ = ‖M‖` while fuel remains.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FuelTankSpec {
    /// Principal moments of the dry spacecraft \[kg·m²\].
    pub dry_inertia: [f64; 3],
    /// Initial fuel mass `m₀` \[kg\].
    pub initial_mass: f64,
    /// Tank centre from the centre of mass `r_T` \[m\].
    pub tank_position: [f64; 3],
    /// Radius of the spherical tank \[m\].
    pub tank_radius: f64,
    /// Depletion coefficient `c₁` [kg/(N·m·s)].
    pub depletion: f64,
    /// `ψ₁(0)`, the integrated moment norm already spent \[N·m·s\] (default 0).
    #[serde(default)]
    pub initial_psi: f64,
}

/// A body of mass `m` moving along the line `r(t) = ρ(t) d` through the centre of
/// mass, the case of (3.93) that fits the linear model (3.92): `I = I₀ + ψ₁I₁` with
/// `I₁ = m(dᵀd I − d dᵀ)`, the measured signal `ψ₁ = ρ²`, `ψ̇₁ = 2ρρ̇`, and the
/// prescribed position `ρ(t) = offset + amplitude · sin(frequency · t + phase)`.
///
/// (3.93) assumes that the centre of mass does not move (`Σ rᵢmᵢ = 0`): read the mass
/// as one of a balanced pair, or as a body small against the spacecraft.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MovingMassSpec {
    /// Principal moments of `I₀ = I_main + I_m`, the spacecraft with the moving body's
    /// own inertia about its centre \[kg·m²\].
    pub rigid_inertia: [f64; 3],
    /// The moving mass `m` \[kg\].
    pub mass: f64,
    /// The direction `d` of its line in body axes (not necessarily unit: `r = ρ d`).
    pub direction: [f64; 3],
    /// Mean position `offset` along the line \[m\].
    pub offset: f64,
    /// Amplitude of its oscillation \[m\] (default 0: at rest).
    #[serde(default)]
    pub amplitude: f64,
    /// Angular frequency \[rad/s\] (default 0).
    #[serde(default)]
    pub frequency: f64,
    /// Phase \[rad\] (default 0).
    #[serde(default)]
    pub phase: f64,
}

/// A reference trajectory: `R_r(0)` and a smooth `ω_r(t)`, `Ṙ_r = R_r hat(ω_r)` (3.91).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum ReferenceSpec {
    /// `ω_r,i(t) = amplitudeᵢ sin(frequencyᵢ t + phaseᵢ) + offsetᵢ` \[rad/s\].
    Sinusoidal {
        /// `R_r(0)` as a rotation vector \[rad\] (default identity).
        #[serde(default)]
        attitude: [f64; 3],
        /// Amplitudes \[rad/s\].
        amplitude: [f64; 3],
        /// Angular frequencies \[rad/s\].
        frequency: [f64; 3],
        /// Phases \[rad\] (default 0).
        #[serde(default)]
        phase: [f64; 3],
        /// Offsets \[rad/s\] (default 0).
        #[serde(default)]
        offset: [f64; 3],
    },
}

impl ReferenceSpec {
    /// `(ω_r(t), ω̇_r(t))` [rad/s, rad/s²].
    pub fn rate(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            Self::Sinusoidal {
                amplitude,
                frequency,
                phase,
                offset,
                ..
            } => {
                let w = Vector3::from_fn(|i, _| {
                    amplitude[i] * (frequency[i] * t + phase[i]).sin() + offset[i]
                });
                let wd = Vector3::from_fn(|i, _| {
                    amplitude[i] * frequency[i] * (frequency[i] * t + phase[i]).cos()
                });
                (w, wd)
            }
        }
    }

    /// `R_r(0)`.
    pub fn initial_attitude(&self) -> SO3<f64> {
        match self {
            Self::Sinusoidal { attitude, .. } => SO3::exp(&Vector3::from(*attitude)),
        }
    }

    pub(super) fn validate(&self, v: &mut Problems) {
        match self {
            Self::Sinusoidal {
                attitude,
                amplitude,
                frequency,
                phase,
                offset,
            } => {
                v.finite3("reference.attitude", attitude);
                v.finite3("reference.amplitude", amplitude);
                v.finite3("reference.frequency", frequency);
                v.finite3("reference.phase", phase);
                v.finite3("reference.offset", offset);
            }
        }
    }
}

/// The adaptation of the tracking law, per term `[Î₀, Î₁]`.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TrackingAdaptationSpec {
    /// The gradient law (3.116).
    Gradient,
    /// The switching σ-modification (3.137).
    Sigma {
        /// `σ₀` per term.
        sigma0: [f64; 2],
        /// `M₀` per term \[kg·m²\].
        m0: [f64; 2],
    },
    /// The Frobenius-norm projection (3.154) onto `‖Îᵢ‖²_F ≤ εᵢ`.
    Projection {
        /// `ε` per term [(kg·m²)²].
        epsilon: [f64; 2],
    },
}

/// Gains of the geometric adaptive tracking law (3.108), `b₂` from (3.126).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrackingSpec {
    /// Eigenvalues of the error weight `K_p` (distinct, positive).
    pub weight: [f64; 3],
    /// Rotation vector `u` of its eigenvectors, `K_p = exp(u) diag(weight) exp(u)ᵀ`
    /// \[rad\] (default 0).
    #[serde(default)]
    pub weight_rotation: [f64; 3],
    /// `b₁ > 0`.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub b1: f64,
    /// `d₁ > 0`.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub d1: f64,
    /// Lower bound `σ_min` on the eigenvalues of the inertia \[kg·m²\].
    pub sigma_min: f64,
    /// Upper bound `σ_max` \[kg·m²\].
    pub sigma_max: f64,
    /// Adaptation gains `[k₀, k₁]`.
    pub k: [f64; 2],
    /// The adaptation law.
    pub adaptation: TrackingAdaptationSpec,
    /// `Î₀(0) = diag(initial_estimate)`, `Î₁(0) = 0` \[kg·m²\].
    pub initial_estimate: [f64; 3],
}

/// The inertia model of the agents, and so how `ψ₁` evolves.
#[derive(Clone, Copy, Debug)]
pub(super) enum Signals {
    FuelTank(FuelTank<f64, 1>),
    MovingMass(MassMotion<f64>),
}
