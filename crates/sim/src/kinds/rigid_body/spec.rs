//! The rigid-body kind's scenario sections as written: agents, law, observer.

use formation_so3::nalgebra::{Matrix3, Vector3};
use formation_so3::sync::{GainError, Inertia, SyncLawKind};
use rand::RngExt;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::super::attitude::{AttitudeSpec, RateSpec};
use super::super::disturbance::DisturbanceSpec;
use crate::scenario::{Problems, Purpose, stream};

/// The kind's sections as written.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
pub(super) struct Spec {
    pub(super) agents: Agents,
    pub(super) law: SyncSpec,
    #[serde(default)]
    pub(super) disturbance: DisturbanceSpec,
    #[serde(default)]
    pub(super) observer: ObserverSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum Agents {
    RigidBody(RigidBodyAgents),
}

/// A group of rigid-body agents (`[agents]`, `kind = "rigid_body"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RigidBodyAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// Their inertias.
    pub inertia: InertiaSpec,
    /// Their initial attitudes.
    #[serde(default)]
    pub attitude: AttitudeSpec,
    /// Their initial body rates.
    #[serde(default)]
    pub rate: RateSpec,
}

/// Inertia matrices `J` \[kg·m²\].
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum InertiaSpec {
    /// The same principal moments for every agent, `J = diag(values)`.
    Principal {
        /// `J₁, J₂, J₃`.
        values: [f64; 3],
    },
    /// The same full symmetric matrix for every agent (rows).
    Matrix {
        /// Rows of `J`.
        values: [[f64; 3]; 3],
    },
    /// Principal moments per agent.
    PerAgent {
        /// One `[J₁, J₂, J₃]` per agent.
        values: Vec<[f64; 3]>,
    },
    /// Principal moments drawn uniformly in `[min, max]` (seeded).
    Uniform {
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
}

impl InertiaSpec {
    /// The inertia of agent `k` under `seed`.
    pub fn of(&self, seed: u64, k: u32) -> Matrix3<f64> {
        match self {
            Self::Principal { values } => Matrix3::from_diagonal(&Vector3::from(*values)),
            Self::Matrix { values } => Matrix3::from_fn(|i, j| values[i][j]),
            Self::PerAgent { values } => Matrix3::from_diagonal(&Vector3::from(
                values.get(k as usize).copied().unwrap_or([1.0; 3]),
            )),
            Self::Uniform { min, max } => {
                let mut rng = stream(seed, Purpose::Inertia, k);
                let mut d = [0.0; 3];
                for x in &mut d {
                    *x = min + (max - min) * rng.random::<f64>();
                }
                Matrix3::from_diagonal(&Vector3::from(d))
            }
        }
    }

    pub(super) fn validate(&self, v: &mut Problems, n: u32) {
        match self {
            Self::Principal { values } => v.principal("agents.inertia.values", values),
            Self::Matrix { values } => {
                let m = Matrix3::from_fn(|i, j| values[i][j]);
                if let Err(e) = Inertia::try_new(m) {
                    v.push(
                        "agents.inertia.values",
                        format!("{values:?}"),
                        e.to_string(),
                    );
                }
            }
            Self::PerAgent { values } => {
                v.count("agents.inertia.values", values.len(), n);
                for (k, p) in values.iter().enumerate() {
                    v.principal(&format!("agents.inertia.values[{k}]"), p);
                }
            }
            Self::Uniform { min, max } => {
                v.positive("agents.inertia.min", *min, "a positive moment of inertia");
                if !(max >= min && max.is_finite()) {
                    v.push(
                        "agents.inertia.max",
                        max,
                        format!("a finite bound ≥ min = {min}"),
                    );
                }
            }
        }
    }
}

/// Initial inertia estimates `Ĵ(0)` of an adaptive law.
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum EstimateSpec {
    /// `Ĵ(0) = J` (no initial error).
    True,
    /// `Ĵ(0) = factor · J`.
    Scaled {
        /// The factor (> 0).
        #[schemars(extend("exclusiveMinimum" = 0))]
        factor: f64,
    },
    /// `Ĵ(0) = diag(values)` for every agent.
    Principal {
        /// Diagonal of `Ĵ(0)`.
        values: [f64; 3],
    },
    /// `Ĵ(0) = I`.
    #[default]
    Identity,
}

pub(super) fn default_omega_d() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

pub(super) fn one() -> f64 {
    1.0
}

/// The synchronization law and its gains (`[law]`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SyncSpec {
    /// The law: a name of [`SyncLawKind::name`](formation_so3::sync::SyncLawKind::name)
    /// (or of its type).
    #[schemars(schema_with = "law_names")]
    pub kind: String,
    /// `μ > 0`.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub mu: f64,
    /// `α > 0`.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub alpha: f64,
    /// `Ω_d` \[rad/s\], default `[0, 0, 1]`.
    #[serde(default = "default_omega_d")]
    pub omega_d: [f64; 3],
    /// Backstepping weight `l > 0` of the Lyapunov function (default 1).
    #[serde(default = "one")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub l: f64,
    /// Adaptation gain `d_k > 0` (adaptive laws; default 1).
    #[serde(default = "one")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub adaptation: f64,
    /// Disturbance bound `Δ` \[N·m\] (robust laws).
    #[serde(default)]
    pub delta: Option<f64>,
    /// Smoothing `ε > 0` (robust smooth laws).
    #[serde(default)]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub epsilon: Option<f64>,
    /// σ-modification `σ ≥ 0` (robust adaptive laws).
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub sigma: Option<f64>,
    /// Boundary layer of the sign term (0: the exact sign).
    #[serde(default)]
    pub boundary_layer: Option<f64>,
    /// Initial inertia estimates (adaptive laws).
    #[serde(default)]
    pub estimate: EstimateSpec,
    /// What an exactly antipodal neighbour contributes (see the core's `AntipodalPolicy`).
    #[serde(default)]
    pub antipodal: Antipodal,
}

/// `law.kind` in the schema: the laws' names in scenarios, and their type names.
fn law_names(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
    let names: Vec<&str> = SyncLawKind::ALL
        .iter()
        .map(|k| k.name())
        .chain(SyncLawKind::ALL.iter().map(|k| k.type_name()))
        .collect();
    schemars::json_schema!({ "type": "string", "enum": names })
}

/// The policy at exactly `θ = π` of the half-angle laws.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Antipodal {
    /// The printed "otherwise" branch of (3.47): no torque from an exact half-turn.
    #[default]
    Printed,
    /// The unit axis of the half-turn.
    Axis,
}

/// The disagreement function the observer reports.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DisagreementKind {
    /// `Σ (2 − √(1 + tr RᵢᵀRⱼ))`, the optimal norm (3.46).
    #[default]
    HalfAngle,
    /// `Σ tr(I − RᵢᵀRⱼ)`, (3.177).
    Trace,
}

/// Which pairs the disagreement sums over.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PairSet {
    /// `Σᵢ Σ_{j∈Nᵢ}`: each edge counted twice (as Ψ₂ of Fig. 3.12), `O(edges)`.
    #[default]
    Edges,
    /// `Σᵢ Σⱼ` over all ordered pairs (as (3.177)), `O(agents²)`.
    All,
}

pub(super) fn yes() -> bool {
    true
}

/// The observer's metrics (`[observer]`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObserverSpec {
    /// The disagreement function.
    #[serde(default)]
    pub disagreement: DisagreementKind,
    /// The pairs it sums over.
    #[serde(default)]
    pub pairs: PairSet,
    /// Whether to evaluate the law's Lyapunov function (reported as 0 otherwise).
    #[serde(default = "yes")]
    pub lyapunov: bool,
}

impl Default for ObserverSpec {
    fn default() -> Self {
        Self {
            disagreement: DisagreementKind::default(),
            pairs: PairSet::default(),
            lyapunov: true,
        }
    }
}

/// The scenario key of a gain the core names.
pub(super) fn key_of(gain: &str) -> String {
    match gain {
        "d" => "law.adaptation".to_owned(),
        "inertia" => "agents.inertia".to_owned(),
        g => format!("law.{g}"),
    }
}

/// The key path a core's gain error is about.
pub(super) fn path_of(e: &GainError) -> String {
    match e {
        GainError::NotFinite { gain, .. }
        | GainError::NotPositive { gain, .. }
        | GainError::Negative { gain, .. }
        | GainError::Missing { gain, .. } => key_of(gain),
        GainError::InertiaNotSymmetric { .. } | GainError::InertiaNotPositiveDefinite { .. } => {
            key_of("inertia")
        }
        _ => "law.mu".to_owned(),
    }
}

pub(super) fn rejected(v: &mut Problems, e: &GainError, value: impl std::fmt::Display) {
    v.push(&path_of(e), value, e.to_string());
}
