//! The sensing kind's scenario sections as written: `[agents]` with one motion per
//! agent, `[source]` (the quadratic field and its drift) and `[law]` (the estimator).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The kind's sections as written.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
pub(super) struct Spec {
    pub(super) agents: Agents,
    pub(super) source: SourceSpec,
    pub(super) law: LawSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum Agents {
    Sensing(SensingAgents),
}

fn one() -> f64 {
    1.0
}

/// A group of holonomic sensing agents `θ̇ᵢ = uᵢ` in ℝ² or ℝ³ (`[agents]`,
/// `kind = "sensing"`; the dimension is that of `source.position`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SensingAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// How each agent moves (`[[agents.motion]]`, one entry per agent, in order).
    pub motion: Vec<MotionSpec>,
    /// The gain `k ≥ 0` \[1/s\] of the path-tracking law `u = ṗ(t) + k (p(t) − θ)`
    /// (default 1).
    #[serde(default = "one")]
    #[schemars(range(min = 0))]
    pub tracking: f64,
    /// The survey paths whose readings a recorded-data estimator remembers
    /// (`[[agents.survey]]`, one per agent; only with `law.kind = "recorded_data"`).
    #[serde(default)]
    pub survey: Vec<MotionSpec>,
}

/// How one agent moves: along a path `p(t)` (followed by the tracking law), or under the
/// orbit law.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum MotionSpec {
    /// Standing still at `position` \[m\].
    Hold {
        /// Where \[m\].
        position: Vec<f64>,
    },
    /// Back and forth on a line: `p(t) = origin + amplitude · sin(ω t + phase) · d`,
    /// `d` the unit vector along `direction`.
    Line {
        /// The centre of the stroke \[m\].
        origin: Vec<f64>,
        /// Its direction (normalized).
        direction: Vec<f64>,
        /// Half the stroke \[m\].
        amplitude: f64,
        /// `ω` \[rad/s\].
        omega: f64,
        /// \[rad\] (default 0).
        #[serde(default)]
        phase: f64,
    },
    /// Round a circle: `p(t) = centre + radius (cos(ωt + phase) e₁ + sin(ωt + phase) e₂)`,
    /// `(e₁, e₂)` the plane (in ℝ³ the plane normal to `normal`).
    Circle {
        /// Its centre \[m\].
        centre: Vec<f64>,
        /// Its radius \[m\].
        radius: f64,
        /// `ω` \[rad/s\] (negative: clockwise).
        omega: f64,
        /// \[rad\] (default 0).
        #[serde(default)]
        phase: f64,
        /// In ℝ³ the normal of its plane (default `[0, 0, 1]`); not in ℝ².
        #[serde(default)]
        normal: Option<Vec<f64>>,
    },
    /// The orbit law: from `start`, `u = ω(⟨e₁, d⟩e₂ − ⟨e₂, d⟩e₁) + gain (1 − ‖d_∥‖²/r²) d_∥
    /// − gain d_⊥` with `d = θ − centre` (`d_∥` its part in the plane, `d_⊥` the rest): a
    /// stable limit cycle, the circle of radius `r` run at `ω`.
    Orbit {
        /// Its centre \[m\].
        centre: Vec<f64>,
        /// Its radius `r` \[m\].
        radius: f64,
        /// `ω` \[rad/s\].
        omega: f64,
        /// The gain \[1/s\] pulling the agent onto the circle.
        gain: f64,
        /// The initial position \[m\] (not the centre).
        start: Vec<f64>,
        /// In ℝ³ the normal of the plane (default `[0, 0, 1]`); not in ℝ².
        #[serde(default)]
        normal: Option<Vec<f64>>,
    },
}

/// The field the agents measure (`[source]`): `F(θ) = (θ − θ*(t))ᵀ H (θ − θ*(t)) + c₁`
/// (4.1), (4.3), the source at `θ*(t)`.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SourceSpec {
    /// `θ*(0)` \[m\]: 2 or 3 coordinates, the dimension of the run.
    pub position: Vec<f64>,
    /// `H` \[u/m²\], row by row (symmetric).
    pub hessian: Vec<Vec<f64>>,
    /// `c₁` \[u\] (default 0).
    #[serde(default)]
    pub offset: f64,
    /// How the source moves (default: it does not).
    #[serde(default)]
    pub drift: DriftSpec,
}

/// The motion of the source.
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DriftSpec {
    /// A fixed source.
    #[default]
    None,
    /// `θ*(t) = θ*(0) + v t`.
    Linear {
        /// `v` \[m/s\].
        velocity: Vec<f64>,
    },
    /// `θ*(t) = θ*(0) + (ε/ω)(sin ωt, 1 − cos ωt, 0)`: speed exactly `ε`, bounded.
    Circle {
        /// `ε` \[m/s\].
        speed: f64,
        /// `ω` \[rad/s\].
        omega: f64,
    },
}

/// The estimator each agent runs (`[law]`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LawSpec {
    /// Which estimator.
    pub kind: EstimatorKind,
    /// The estimation gain `γ` (`> 0`; `≥ 0` for recorded data).
    #[schemars(range(min = 0))]
    pub gamma: f64,
    /// The parametrization of the field (default `"full"`; `"isotropic"` for
    /// `drifting_source`).
    #[serde(default)]
    pub parametrization: Option<ParametrizationKind>,
    /// The pole `a > 0` \[1/s\] of the regressor filters `s/(s + a)` (default 1).
    #[serde(default = "one")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub pole: f64,
    /// The initial estimate `η̂ᵢ(0)` of every agent (default 0).
    #[serde(default)]
    pub initial: Option<Vec<f64>>,
    /// `normalized`: the normalization gain `κ ≥ 0` of `mᵢ² = 1 + κ φᵢᵀφᵢ`.
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub kappa: Option<f64>,
    /// `two_time_scale`: the tracking filter `β > 0` \[1/s\].
    #[serde(default)]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub beta: Option<f64>,
    /// `two_time_scale`: the time-scale ratio `ε > 0` \[s\].
    #[serde(default)]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub epsilon: Option<f64>,
    /// `recorded_data`: the memory gain `ρ > 0`.
    #[serde(default)]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub rho: Option<f64>,
    /// `recorded_data`: how the survey is sampled.
    #[serde(default)]
    pub memory: Option<MemorySpec>,
}

/// The estimators.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorKind {
    /// (4.11).
    Selfish,
    /// (4.14).
    Consensus,
    /// (4.19).
    Normalized,
    /// (4.70)–(4.73).
    TwoTimeScale,
    /// (4.74)–(4.77).
    RecordedData,
    /// (4.78)–(4.82).
    DriftingSource,
}

/// The parametrizations of the field.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ParametrizationKind {
    /// Any symmetric `H`, (4.5)–(4.6).
    Full,
    /// A diagonal `H`, (4.8).
    Diagonal,
    /// `H = I`, (4.78).
    Isotropic,
}

/// What a recorded-data agent remembers: the survey of its `[[agents.survey]]` path
/// over `[0, duration]` before the run, its filters' regression `(φ, z)` (exactly
/// discretized at the scenario step) kept every `every` seconds.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MemorySpec {
    /// How long the survey lasted \[s\].
    pub duration: f64,
    /// The sampling interval of the memory \[s\].
    pub every: f64,
}
