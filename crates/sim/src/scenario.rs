//! Scenario files: the TOML schema, its parsing with key-path errors, validation, and
//! the per-agent slices the runner builds agents from.
//!
//! Every table is `deny_unknown_fields`, and every kind of thing that will grow (agents,
//! laws, graphs, disturbances, initial conditions) is a `kind = "..."`-tagged enum, so
//! new agent and law kinds (vehicles, LTI agents, Lagrangian agents) are new variants
//! and old files keep parsing.
//!
//! ```toml
//! name = "tree-13"
//! seed = 1
//! duration = 10.0
//! step = 0.001
//!
//! [agents]
//! kind = "rigid_body"
//! count = 13
//! inertia = { kind = "principal", values = [1.0, 1.2, 1.5] }
//! attitude = { kind = "uniform" }
//!
//! [graph]
//! kind = "tree"
//! branching = 3
//!
//! [law]
//! kind = "optimal_norm_adaptive"
//! mu = 5.0
//! alpha = 1.0
//! ```
//!
//! Agent kinds: `rigid_body` (`count`, `inertia`, `attitude`, `rate`) for the
//! synchronization laws, and `time_varying_inertia` (`count`, `attitude`, `rate` and
//! one inertia model: `fuel_tank` (3.94)–(3.99) or `moving_mass` (3.93), see
//! [`FuelTankSpec`] and [`MovingMassSpec`]) for the tracking law `geometric_tracking`,
//! whose `adaptation` is `gradient` (3.116), `sigma` (3.137) or `projection` (3.154).
//!
//! Optional sections: `[disturbance]` (none, constant, sinusoidal, bounded random),
//! `[reference]` (the attitude reference of the tracking law), `[faults]` (default
//! link `drop` probability and `delay` in steps, `[[faults.link]]` overrides,
//! `[[faults.kill]]` agents killed at a time), `[[topology]]` (graphs switched in at
//! given times; connectivity is required of their union), and `[record]`,
//! `[observer]`, `[summary]` for what is recorded, measured and summarized. The
//! bundled files under `scenarios/` and the simulator's tests show them in use.

use std::f64::consts::PI;

use formation_so3::SO3;
use formation_so3::nalgebra::{Matrix3, Quaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::error::ScenarioError;
use crate::graph::Graph;

/// Largest number of agents a scenario may declare.
pub const MAX_AGENTS: u32 = 1_000_000;

/// What a seeded random stream is for: each purpose has its own stream, and each
/// agent its own sub-stream, so adding a disturbance never changes initial conditions
/// and agent `k`'s draws do not depend on the other agents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Initial attitudes and rates.
    InitialConditions = 0x1f3a_9c51_7e2b_0d01,
    /// Random inertias.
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

/// A scenario file, as written.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name.
    pub name: String,
    /// What the scenario reproduces.
    #[serde(default)]
    pub description: String,
    /// Master seed of every random stream.
    #[serde(default)]
    pub seed: u64,
    /// Duration of the run \[s\].
    pub duration: f64,
    /// Fixed integration step `h` \[s\].
    pub step: f64,
    /// The integrator.
    #[serde(default)]
    pub integrator: Integrator,
    /// The agents.
    pub agents: AgentsSpec,
    /// The communication graph.
    pub graph: GraphSpec,
    /// The law and its gains.
    pub law: LawSpec,
    /// The reference trajectory `R_r(t)` of a tracking law (none for synchronization).
    #[serde(default)]
    pub reference: Option<ReferenceSpec>,
    /// External torques.
    #[serde(default)]
    pub disturbance: DisturbanceSpec,
    /// What is sampled and recorded.
    #[serde(default)]
    pub record: RecordSpec,
    /// The observer's metrics.
    #[serde(default)]
    pub observer: ObserverSpec,
    /// Thresholds of the summary.
    #[serde(default)]
    pub summary: SummarySpec,
    /// Link faults: message loss and delay.
    #[serde(default)]
    pub faults: FaultsSpec,
    /// Topology switches (`[[topology]]`): from each entry's time on, its graph.
    #[serde(default)]
    pub topology: Vec<TopologySpec>,
}

/// A switch of the communication graph (a `[[topology]]` entry).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TopologySpec {
    /// From when \[s\] (rounded to a step): the steps starting then or later use `graph`.
    pub time: f64,
    /// The graph, as `[graph]`.
    pub graph: GraphSpec,
}

/// The faults of one directed link `from → to` (a `[[faults.link]]` entry).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinkFaultSpec {
    /// The sending agent.
    pub from: u32,
    /// The receiving agent.
    pub to: u32,
    /// Probability in `[0, 1]` that a message on this link is lost (default: `faults.drop`).
    #[serde(default)]
    pub drop: Option<f64>,
    /// Delay in steps (default: `faults.delay`).
    #[serde(default)]
    pub delay: Option<u64>,
}

/// Link faults (`[faults]`): by default every link is clean.
///
/// Whether a message is lost is a pure function of the scenario seed, the link and the
/// step ([`crate::transport::faults::FaultPlan::dropped`]), so a faulty scenario gives
/// the same trajectory over every transport.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FaultsSpec {
    /// Probability in `[0, 1]` that a message on any link is lost.
    #[serde(default)]
    pub drop: f64,
    /// Delay of every link in steps: the law of step `k` sees exchange `k − 1 − delay`.
    #[serde(default)]
    pub delay: u64,
    /// Per-link overrides.
    #[serde(default)]
    pub link: Vec<LinkFaultSpec>,
    /// Agents killed during the run.
    #[serde(default)]
    pub kill: Vec<KillSpec>,
}

/// An agent killed at a time (a `[[faults.kill]]` entry): from then on it publishes
/// nothing, and its neighbours carry on without it.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct KillSpec {
    /// The agent.
    pub agent: u32,
    /// When \[s\]: the agent's last message is that of the step nearest this time.
    pub time: f64,
}

/// The integrator (fixed step).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Runge–Kutta–Munthe-Kaas order 4: the Lie-group RK4 (see [`crate::agent`]).
    #[default]
    Rk4,
}

/// The agents of a scenario, by kind.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum AgentsSpec {
    /// Rigid bodies `J Ω̇ = (JΩ)×Ω + u + δ`, `Ṙ = R hat(Ω)` (3.4)–(3.5).
    RigidBody(RigidBodyAgents),
    /// Spacecraft whose inertia varies in time, `I ω̇ = M − İω − ω×Iω` (3.90) with
    /// `I = I₀ + ψ₁I₁` (3.92) of the fuel-tank model (3.94)–(3.99) or of a moving
    /// mass (3.93).
    TimeVaryingInertia(TimeVaryingInertiaAgents),
}

/// A group of spacecraft whose inertia varies in time, by one of two models (exactly
/// one of `fuel_tank` and `moving_mass`).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeVaryingInertiaAgents {
    /// Number of agents.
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
#[derive(Clone, Debug, Deserialize, PartialEq)]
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
#[derive(Clone, Debug, Deserialize, PartialEq)]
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

impl MovingMassSpec {
    /// `(ρ(t), ρ̇(t))` [m, m/s].
    pub fn position(&self, t: f64) -> (f64, f64) {
        let angle = self.frequency * t + self.phase;
        (
            self.offset + self.amplitude * angle.sin(),
            self.amplitude * self.frequency * angle.cos(),
        )
    }
}

/// A reference trajectory: `R_r(0)` and a smooth `ω_r(t)`, `Ṙ_r = R_r hat(ω_r)` (3.91).
#[derive(Clone, Debug, Deserialize, PartialEq)]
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
}

/// The adaptation of the tracking law, per term `[Î₀, Î₁]`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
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
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TrackingSpec {
    /// Eigenvalues of the error weight `K_p` (distinct, positive).
    pub weight: [f64; 3],
    /// Rotation vector `u` of its eigenvectors, `K_p = exp(u) diag(weight) exp(u)ᵀ`
    /// \[rad\] (default 0).
    #[serde(default)]
    pub weight_rotation: [f64; 3],
    /// `b₁ > 0`.
    pub b1: f64,
    /// `d₁ > 0`.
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

/// Neutral synchronization gains reported by [`LawSpec::gains`] for a tracking law.
static NO_SYNC: SyncGains = SyncGains {
    mu: 0.0,
    alpha: 0.0,
    omega_d: [0.0; 3],
    l: 1.0,
    adaptation: 1.0,
    delta: None,
    epsilon: None,
    sigma: None,
    boundary_layer: None,
    estimate: EstimateSpec::True,
    antipodal: Antipodal::Printed,
};

/// A group of rigid-body agents.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RigidBodyAgents {
    /// Number of agents.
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
#[derive(Clone, Debug, Deserialize, PartialEq)]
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

/// Initial attitudes.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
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
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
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

/// The communication graph.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum GraphSpec {
    /// The path `0 – 1 – … – n−1`.
    Line,
    /// The cycle.
    Ring,
    /// The star with centre `0`.
    Star,
    /// The complete graph.
    Complete,
    /// A rooted tree filled breadth-first with the given branching factor.
    Tree {
        /// Children per node.
        branching: u32,
    },
    /// The 6-agent diamond (octahedron) graph.
    Diamond,
    /// The 8-agent cube graph.
    Cube,
    /// An explicit undirected edge list.
    Edges {
        /// Pairs `[i, j]`.
        edges: Vec<[u32; 2]>,
        /// Weights `a_ij > 0`, one per edge (all 1 if absent).
        #[serde(default)]
        weights: Option<Vec<f64>>,
    },
    /// Erdős–Rényi `G(n, p)` from the graph stream of `seed` (the scenario's seed if absent).
    Random {
        /// Probability of each edge, in `[0, 1]`.
        p: f64,
        /// Seed of the graph (defaults to the scenario's seed).
        #[serde(default)]
        seed: Option<u64>,
    },
}

/// Initial inertia estimates `Ĵ(0)` of an adaptive law.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum EstimateSpec {
    /// `Ĵ(0) = J` (no initial error).
    True,
    /// `Ĵ(0) = factor · J`.
    Scaled {
        /// The factor (> 0).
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

fn default_omega_d() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

fn one() -> f64 {
    1.0
}

/// Gains shared by the synchronization laws of Chapter 3.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SyncGains {
    /// `μ > 0`.
    pub mu: f64,
    /// `α > 0`.
    pub alpha: f64,
    /// `Ω_d` \[rad/s\], default `[0, 0, 1]`.
    #[serde(default = "default_omega_d")]
    pub omega_d: [f64; 3],
    /// Backstepping weight `l > 0` of the Lyapunov function (default 1).
    #[serde(default = "one")]
    pub l: f64,
    /// Adaptation gain `d_k > 0` (adaptive laws; default 1).
    #[serde(default = "one")]
    pub adaptation: f64,
    /// Disturbance bound `Δ` \[N·m\] (robust laws).
    #[serde(default)]
    pub delta: Option<f64>,
    /// Smoothing `ε > 0` (robust smooth laws).
    #[serde(default)]
    pub epsilon: Option<f64>,
    /// σ-modification `σ ≥ 0` (robust adaptive laws).
    #[serde(default)]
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

/// The policy at exactly `θ = π` of the half-angle laws.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Antipodal {
    /// The printed "otherwise" branch of (3.47): no torque from an exact half-turn.
    #[default]
    Printed,
    /// The unit axis of the half-turn.
    Axis,
}

/// The law every agent runs, by kind (thesis equation in the doc of each variant).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum LawSpec {
    /// Synchronization with the trace error and the true inertia, (3.13) with `Ĵ = J`
    /// (the comparison law of Fig. 3.3).
    Trace(SyncGains),
    /// Adaptive synchronization with the trace error, (3.13) + (3.20).
    TraceAdaptive(SyncGains),
    /// Robust adaptive, smooth term and σ-modification, (3.24) + (3.25).
    TraceRobustAdaptive(SyncGains),
    /// Robust, element-wise sign term, (3.32)–(3.34).
    TraceRobustSign(SyncGains),
    /// Optimal-norm synchronization, known inertia, (3.47).
    OptimalNorm(SyncGains),
    /// Adaptive optimal-norm synchronization, (3.67) + (3.73).
    OptimalNormAdaptive(SyncGains),
    /// Robust adaptive optimal-norm, sign term, (3.77)–(3.79).
    OptimalNormRobustAdaptive(SyncGains),
    /// Robust optimal-norm, smooth term, line graph, (3.82).
    OptimalNormRobust(SyncGains),
    /// Geometric adaptive tracking with time-varying inertia, (3.108) with (3.161)
    /// and adaptation (3.116), (3.137) or (3.154).
    GeometricTracking(TrackingSpec),
}

impl LawSpec {
    /// The gains, whatever the kind.
    pub fn gains(&self) -> &SyncGains {
        match self {
            Self::Trace(g)
            | Self::TraceAdaptive(g)
            | Self::TraceRobustAdaptive(g)
            | Self::TraceRobustSign(g)
            | Self::OptimalNorm(g)
            | Self::OptimalNormAdaptive(g)
            | Self::OptimalNormRobustAdaptive(g)
            | Self::OptimalNormRobust(g) => g,
            Self::GeometricTracking(_) => &NO_SYNC,
        }
    }

    /// The synchronization gains, `None` for a tracking law.
    pub fn sync_gains(&self) -> Option<&SyncGains> {
        match self {
            Self::GeometricTracking(_) => None,
            g => Some(g.gains()),
        }
    }

    /// The `kind` string as written in a scenario.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Trace(_) => "trace",
            Self::TraceAdaptive(_) => "trace_adaptive",
            Self::TraceRobustAdaptive(_) => "trace_robust_adaptive",
            Self::TraceRobustSign(_) => "trace_robust_sign",
            Self::OptimalNorm(_) => "optimal_norm",
            Self::OptimalNormAdaptive(_) => "optimal_norm_adaptive",
            Self::OptimalNormRobustAdaptive(_) => "optimal_norm_robust_adaptive",
            Self::OptimalNormRobust(_) => "optimal_norm_robust",
            Self::GeometricTracking(_) => "geometric_tracking",
        }
    }
}

/// External torques `δ(t)` \[N·m\] on the agents.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DisturbanceSpec {
    /// None.
    #[default]
    None,
    /// `δ = value` on every agent.
    Constant {
        /// The torque.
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

fn default_every() -> u64 {
    10
}

/// What is sampled (for the summary, the recording and the plots).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RecordSpec {
    /// Sample every this many steps (and always the final state).
    #[serde(default = "default_every")]
    pub every: u64,
}

impl Default for RecordSpec {
    fn default() -> Self {
        Self {
            every: default_every(),
        }
    }
}

/// The disagreement function the observer reports.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DisagreementKind {
    /// `Σ (2 − √(1 + tr RᵢᵀRⱼ))`, the optimal norm (3.46).
    #[default]
    HalfAngle,
    /// `Σ tr(I − RᵢᵀRⱼ)`, (3.177).
    Trace,
}

/// Which pairs the disagreement sums over.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PairSet {
    /// `Σᵢ Σ_{j∈Nᵢ}`: each edge counted twice (as Ψ₂ of Fig. 3.12).
    #[default]
    Edges,
    /// `Σᵢ Σⱼ` over all ordered pairs (as (3.177)).
    All,
}

/// The observer's metrics.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObserverSpec {
    /// The disagreement function.
    #[serde(default)]
    pub disagreement: DisagreementKind,
    /// The pairs it sums over.
    #[serde(default)]
    pub pairs: PairSet,
    /// Whether to evaluate the law's Lyapunov function (the core's network function,
    /// `O(m²)` per sample; switch off for very large networks, then reported as 0).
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

fn yes() -> bool {
    true
}

fn default_rate_tol() -> f64 {
    0.05
}

fn default_dis_tol() -> f64 {
    1e-3
}

/// Thresholds of the summary.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SummarySpec {
    /// Rate error `max_k ‖Ω_k − Ω_d‖` (tracking: `‖e_ω‖` (3.100)) counted as
    /// converged \[rad/s\].
    #[serde(default = "default_rate_tol")]
    pub rate_tolerance: f64,
    /// Disagreement (tracking: `Ψ` (3.101)) counted as converged.
    #[serde(default = "default_dis_tol")]
    pub disagreement_tolerance: f64,
    /// Start of the "tail" window whose worst values the summary reports \[s\]
    /// (default: the last 20 % of the run).
    #[serde(default)]
    pub tail_from: Option<f64>,
    /// Times at which the summary reports the metrics \[s\].
    #[serde(default)]
    pub checkpoints: Vec<f64>,
}

impl Default for SummarySpec {
    fn default() -> Self {
        Self {
            rate_tolerance: default_rate_tol(),
            disagreement_tolerance: default_dis_tol(),
            tail_from: None,
            checkpoints: Vec::new(),
        }
    }
}

/// The scenarios shipped with the binary: `(name, TOML text)`.
pub const BUNDLED: &[(&str, &str)] = &[
    (
        "fig3_03a_line4_antipodal_optimal",
        include_str!("../../../scenarios/fig3_03a_line4_antipodal_optimal.toml"),
    ),
    (
        "fig3_03b_line4_antipodal_trace",
        include_str!("../../../scenarios/fig3_03b_line4_antipodal_trace.toml"),
    ),
    (
        "fig3_06_complete3_trace_adaptive",
        include_str!("../../../scenarios/fig3_06_complete3_trace_adaptive.toml"),
    ),
    (
        "fig3_08_line3_trace_robust",
        include_str!("../../../scenarios/fig3_08_line3_trace_robust.toml"),
    ),
    (
        "fig3_09_line3_trace_robust_tight",
        include_str!("../../../scenarios/fig3_09_line3_trace_robust_tight.toml"),
    ),
    (
        "fig3_10b_star13_optimal_adaptive",
        include_str!("../../../scenarios/fig3_10b_star13_optimal_adaptive.toml"),
    ),
    (
        "fig3_11_tree13_optimal_adaptive",
        include_str!("../../../scenarios/fig3_11_tree13_optimal_adaptive.toml"),
    ),
    (
        "fig3_13_tree13_robust_sign",
        include_str!("../../../scenarios/fig3_13_tree13_robust_sign.toml"),
    ),
    (
        "fig3_14a_line6_robust_smooth",
        include_str!("../../../scenarios/fig3_14a_line6_robust_smooth.toml"),
    ),
    (
        "fig3_14b_line6_robust_smooth_tight",
        include_str!("../../../scenarios/fig3_14b_line6_robust_smooth_tight.toml"),
    ),
    (
        "tracking_fuel_depletion",
        include_str!("../../../scenarios/tracking_fuel_depletion.toml"),
    ),
    (
        "tracking_fuel_depletion_gradient",
        include_str!("../../../scenarios/tracking_fuel_depletion_gradient.toml"),
    ),
    (
        "tracking_fuel_depletion_sigma",
        include_str!("../../../scenarios/tracking_fuel_depletion_sigma.toml"),
    ),
    (
        "tracking_moving_mass",
        include_str!("../../../scenarios/tracking_moving_mass.toml"),
    ),
];

/// Short names of bundled scenarios: `(alias, name)`.
pub const ALIASES: &[(&str, &str)] = &[
    ("tree13", "fig3_11_tree13_optimal_adaptive"),
    ("star13", "fig3_10b_star13_optimal_adaptive"),
];

/// A bundled scenario by name or alias, with or without a directory and `.toml`
/// (so `scenarios/fig3_11_tree13_optimal_adaptive.toml` resolves from any directory).
///
/// # Examples
/// ```
/// use formation_sim::scenario::bundled;
/// assert!(bundled("tree13").is_some());
/// assert_eq!(bundled("scenarios/tree13.toml"), bundled("fig3_11_tree13_optimal_adaptive"));
/// assert!(bundled("no-such").is_none());
/// ```
pub fn bundled(name: &str) -> Option<&'static str> {
    let file = name.rsplit(['/', '\\']).next().unwrap_or(name);
    let stem = file.strip_suffix(".toml").unwrap_or(file);
    let stem = ALIASES
        .iter()
        .find(|(a, _)| *a == stem)
        .map_or(stem, |(_, n)| *n);
    BUNDLED.iter().find(|(n, _)| *n == stem).map(|(_, t)| *t)
}

impl Scenario {
    /// Parses and validates a scenario.
    ///
    /// # Errors
    /// [`ScenarioError`] naming the key path, the value and what was expected.
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        let scenario: Self =
            toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Number of agents.
    pub fn agent_count(&self) -> u32 {
        match &self.agents {
            AgentsSpec::RigidBody(a) => a.count,
            AgentsSpec::TimeVaryingInertia(a) => a.count,
        }
    }

    /// The initial attitude and rate specs of the agents, whatever their kind.
    fn initial_specs(&self) -> (&AttitudeSpec, &RateSpec) {
        match &self.agents {
            AgentsSpec::RigidBody(a) => (&a.attitude, &a.rate),
            AgentsSpec::TimeVaryingInertia(a) => (&a.attitude, &a.rate),
        }
    }

    /// Number of steps, `round(duration / step)`.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    pub fn steps(&self) -> u64 {
        (self.duration / self.step).round() as u64
    }

    /// Checks every value, returning every problem found.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] with one entry per problem.
    #[allow(clippy::too_many_lines)] // one flat list of checks reads best
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let mut v = Problems::default();
        v.positive("duration", self.duration, "a positive duration in seconds");
        v.positive("step", self.step, "a positive step in seconds");
        if self.step.is_finite()
            && self.duration.is_finite()
            && self.step > self.duration
            && self.duration > 0.0
        {
            v.push(
                "step",
                self.step,
                format!("a step no longer than duration = {}", self.duration),
            );
        }
        if self.record.every == 0 {
            v.push("record.every", 0, "a sampling interval of at least 1 step");
        }
        let n = self.agent_count();
        let (attitude_spec, rate_spec) = self.initial_specs();
        if n == 0 || n > MAX_AGENTS {
            v.push(
                "agents.count",
                n,
                format!("between 1 and {MAX_AGENTS} agents"),
            );
        }
        let no_inertia = InertiaSpec::Principal { values: [1.0; 3] };
        let inertia_spec = match &self.agents {
            AgentsSpec::RigidBody(a) => &a.inertia,
            AgentsSpec::TimeVaryingInertia(a) => {
                validate_inertia_model(&mut v, a);
                if !matches!(self.law, LawSpec::GeometricTracking(_)) {
                    v.push(
                        "law.kind",
                        self.law.kind(),
                        "\"geometric_tracking\" for time-varying inertia agents",
                    );
                }
                &no_inertia
            }
        };
        // The tracking law needs time-varying inertia agents and a reference; the
        // synchronization laws take neither.
        let tracking = matches!(self.law, LawSpec::GeometricTracking(_));
        let varying = matches!(self.agents, AgentsSpec::TimeVaryingInertia(_));
        if tracking && self.reference.is_none() {
            v.push(
                "reference",
                "none",
                "a [reference] trajectory for geometric_tracking",
            );
        }
        if tracking && !varying {
            v.push(
                "agents.kind",
                "rigid_body",
                "\"time_varying_inertia\" for geometric_tracking",
            );
        }
        if !tracking && self.reference.is_some() {
            v.push(
                "reference",
                "given",
                "no reference for a synchronization law",
            );
        }
        match inertia_spec {
            InertiaSpec::Principal { values } => v.principal("agents.inertia.values", values),
            InertiaSpec::Matrix { values } => {
                let m = Matrix3::from_fn(|i, j| values[i][j]);
                if !m.iter().all(|x| x.is_finite()) || (m - m.transpose()).norm() > 1e-12 * m.norm()
                {
                    v.push(
                        "agents.inertia.values",
                        format!("{values:?}"),
                        "a finite symmetric 3×3 matrix",
                    );
                } else if m.symmetric_eigenvalues().iter().any(|&e| e <= 0.0) {
                    v.push(
                        "agents.inertia.values",
                        format!("{values:?}"),
                        "a positive definite matrix",
                    );
                }
            }
            InertiaSpec::PerAgent { values } => {
                v.count("agents.inertia.values", values.len(), n);
                for (k, p) in values.iter().enumerate() {
                    v.principal(&format!("agents.inertia.values[{k}]"), p);
                }
            }
            InertiaSpec::Uniform { min, max } => {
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
        match attitude_spec {
            AttitudeSpec::Quaternions { values } => {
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
            AttitudeSpec::RotationVectors { values } => {
                v.count("agents.attitude.values", values.len(), n);
                for (k, r) in values.iter().enumerate() {
                    v.finite3(&format!("agents.attitude.values[{k}]"), r);
                }
            }
            AttitudeSpec::MinAngleFromFirst { min_angle } => {
                if !(0.0..PI - 1e-6).contains(min_angle) {
                    v.push(
                        "agents.attitude.min_angle",
                        min_angle,
                        "an angle in [0, π) radians",
                    );
                }
            }
            AttitudeSpec::RandomAngle { max_angle } => {
                if !(0.0..=PI).contains(max_angle) {
                    v.push(
                        "agents.attitude.max_angle",
                        max_angle,
                        "an angle in [0, π] radians",
                    );
                }
            }
            AttitudeSpec::Identity | AttitudeSpec::Uniform => {}
        }
        match rate_spec {
            RateSpec::Zero => {}
            RateSpec::Same { value } => v.finite3("agents.rate.value", value),
            RateSpec::Given { values } => {
                v.count("agents.rate.values", values.len(), n);
                for (k, r) in values.iter().enumerate() {
                    v.finite3(&format!("agents.rate.values[{k}]"), r);
                }
            }
            RateSpec::UniformBall { max } => {
                if !(max.is_finite() && *max >= 0.0) {
                    v.push("agents.rate.max", max, "a finite radius ≥ 0 in rad/s");
                }
            }
        }
        match &self.graph {
            GraphSpec::Tree { branching } if *branching == 0 => {
                v.push("graph.branching", 0, "a branching factor ≥ 1");
            }
            GraphSpec::Diamond if n != 6 => {
                v.push("agents.count", n, "6 agents for graph kind \"diamond\"");
            }
            GraphSpec::Cube if n != 8 => {
                v.push("agents.count", n, "8 agents for graph kind \"cube\"");
            }
            GraphSpec::Edges { edges, weights } => {
                let list = edge_list(edges, weights.as_deref());
                if let Some(w) = weights {
                    v.count(
                        "graph.weights",
                        w.len(),
                        u32::try_from(edges.len()).unwrap_or(u32::MAX),
                    );
                }
                if let Err(e) = Graph::check_edges(n as usize, &list) {
                    v.push("graph.edges", "…", e);
                }
            }
            GraphSpec::Random { p, .. } if !(0.0..=1.0).contains(p) => {
                v.push("graph.p", p, "a probability in [0, 1]");
            }
            _ => {}
        }
        let g = self.law.gains();
        if let Some(g) = self.law.sync_gains() {
            v.positive("law.mu", g.mu, "a positive gain μ");
            v.positive("law.alpha", g.alpha, "a positive gain α");
            v.positive("law.l", g.l, "a positive weight l");
            v.positive(
                "law.adaptation",
                g.adaptation,
                "a positive adaptation gain d_k",
            );
            v.finite3("law.omega_d", &g.omega_d);
            for (key, val) in [("law.delta", g.delta), ("law.epsilon", g.epsilon)] {
                if let Some(x) = val {
                    v.positive(key, x, "a positive value");
                }
            }
            for (key, val) in [
                ("law.sigma", g.sigma),
                ("law.boundary_layer", g.boundary_layer),
            ] {
                if let Some(x) = val
                    && !(x.is_finite() && x >= 0.0)
                {
                    v.push(key, x, "a finite value ≥ 0");
                }
            }
            if let EstimateSpec::Scaled { factor } = g.estimate {
                v.positive("law.estimate.factor", factor, "a positive factor");
            }
            if let EstimateSpec::Principal { values } = &g.estimate {
                v.principal("law.estimate.values", values);
            }
        }
        let _ = g;
        match &self.disturbance {
            DisturbanceSpec::None => {}
            DisturbanceSpec::Constant { value } => v.finite3("disturbance.value", value),
            DisturbanceSpec::Sinusoidal {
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
            DisturbanceSpec::BoundedRandom { bound } => {
                if !(bound.is_finite() && *bound >= 0.0) {
                    v.push("disturbance.bound", bound, "a finite bound ≥ 0 in N·m");
                }
            }
        }
        v.positive(
            "summary.rate_tolerance",
            self.summary.rate_tolerance,
            "a positive tolerance in rad/s",
        );
        v.positive(
            "summary.disagreement_tolerance",
            self.summary.disagreement_tolerance,
            "a positive tolerance",
        );
        if let Some(t) = self.summary.tail_from
            && !(t.is_finite() && t >= 0.0 && t <= self.duration)
        {
            v.push(
                "summary.tail_from",
                t,
                format!("a time in [0, duration = {}]", self.duration),
            );
        }
        for (k, t) in self.summary.checkpoints.iter().enumerate() {
            if !(t.is_finite() && *t >= 0.0 && *t <= self.duration) {
                v.push(
                    &format!("summary.checkpoints[{k}]"),
                    t,
                    format!("a time in [0, duration = {}]", self.duration),
                );
            }
        }
        self.validate_faults(&mut v, n);
        let mut previous = 0.0;
        for (k, t) in self.topology.iter().enumerate() {
            if t.time.is_finite() && t.time >= previous && t.time <= self.duration {
                previous = t.time;
            } else {
                v.push(
                    &format!("topology[{k}].time"),
                    t.time,
                    format!(
                        "a time in [{previous}, duration = {}] (entries in time order)",
                        self.duration
                    ),
                );
            }
        }
        if v.0.is_empty() {
            // Graph-level checks need the graph itself.
            if let Ok(graph) = self.union_graph()
                && !graph.is_connected()
                && self.law_needs_connected_graph()
            {
                let law = self.law.kind();
                v.push(
                    "graph",
                    self.graph_kind(),
                    format!("a connected graph for law \"{law}\" (synchronization needs one)"),
                );
            }
        }
        v.finish()
    }

    fn validate_faults(&self, v: &mut Problems, n: u32) {
        let f = &self.faults;
        let probability = |v: &mut Problems, path: &str, p: f64| {
            if !(p.is_finite() && (0.0..=1.0).contains(&p)) {
                v.push(path, p, "a probability in [0, 1]");
            }
        };
        probability(v, "faults.drop", f.drop);
        for (k, l) in f.link.iter().enumerate() {
            if l.from >= n {
                v.push(
                    &format!("faults.link[{k}].from"),
                    l.from,
                    format!("an agent index below {n}"),
                );
            }
            if l.to >= n {
                v.push(
                    &format!("faults.link[{k}].to"),
                    l.to,
                    format!("an agent index below {n}"),
                );
            }
            if l.from == l.to {
                v.push(
                    &format!("faults.link[{k}].to"),
                    l.to,
                    "an agent other than `from`",
                );
            }
            if let Some(p) = l.drop {
                probability(v, &format!("faults.link[{k}].drop"), p);
            }
        }
        for (k, x) in f.kill.iter().enumerate() {
            if x.agent >= n {
                v.push(
                    &format!("faults.kill[{k}].agent"),
                    x.agent,
                    format!("an agent index below {n}"),
                );
            }
            if !(x.time.is_finite() && x.time >= 0.0 && x.time <= self.duration) {
                v.push(
                    &format!("faults.kill[{k}].time"),
                    x.time,
                    format!("a time in [0, duration = {}]", self.duration),
                );
            }
        }
        if !f.kill.is_empty()
            && f.kill
                .iter()
                .map(|x| x.agent)
                .collect::<std::collections::BTreeSet<_>>()
                .len()
                == n as usize
        {
            v.push(
                "faults.kill",
                format!("{} entries", f.kill.len()),
                "at least one agent that survives",
            );
        }
    }

    /// The number of steps agent `k` completes before it is killed (`None`: never).
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    pub fn kill_step(&self, k: u32) -> Option<u64> {
        self.faults
            .kill
            .iter()
            .filter(|x| x.agent == k)
            .map(|x| ((x.time / self.step).round().max(0.0) as u64).min(self.steps()))
            .min()
    }

    /// The link faults of this scenario, for [`crate::transport::faults::LinkFaults`].
    pub fn fault_plan(&self) -> crate::transport::faults::FaultPlan {
        use crate::transport::faults::{FaultPlan, LinkFault};
        let f = &self.faults;
        let default = LinkFault {
            drop: f.drop,
            delay: f.delay,
        };
        FaultPlan {
            seed: self.seed,
            default,
            links: f
                .link
                .iter()
                .map(|l| {
                    (
                        (l.from, l.to),
                        LinkFault {
                            drop: l.drop.unwrap_or(default.drop),
                            delay: l.delay.unwrap_or(default.delay),
                        },
                    )
                })
                .collect(),
        }
    }

    /// Whether the law's theorem asks for a connected graph.
    pub fn law_needs_connected_graph(&self) -> bool {
        true
    }

    fn graph_kind(&self) -> &'static str {
        match &self.graph {
            GraphSpec::Line => "line",
            GraphSpec::Ring => "ring",
            GraphSpec::Star => "star",
            GraphSpec::Complete => "complete",
            GraphSpec::Tree { .. } => "tree",
            GraphSpec::Diamond => "diamond",
            GraphSpec::Cube => "cube",
            GraphSpec::Edges { .. } => "edges",
            GraphSpec::Random { .. } => "random",
        }
    }

    /// The communication graph.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad explicit edge list.
    pub fn graph(&self) -> Result<Graph, ScenarioError> {
        self.graph_of(&self.graph, "graph.edges")
    }

    fn graph_of(&self, spec: &GraphSpec, path: &str) -> Result<Graph, ScenarioError> {
        let n = self.agent_count() as usize;
        Ok(match spec {
            GraphSpec::Line => Graph::line(n),
            GraphSpec::Ring => Graph::ring(n),
            GraphSpec::Star => Graph::star(n),
            GraphSpec::Complete => Graph::complete(n),
            GraphSpec::Tree { branching } => Graph::tree(n, *branching as usize),
            GraphSpec::Diamond => Graph::diamond(),
            GraphSpec::Cube => Graph::cube(),
            GraphSpec::Edges { edges, weights } => {
                let list = edge_list(edges, weights.as_deref());
                Graph::check_edges(n, &list).map_err(|e| ScenarioError::invalid(path, "…", e))?;
                Graph::from_edges(n, &list)
            }
            GraphSpec::Random { p, seed } => Graph::random(
                n,
                *p,
                &mut stream(seed.unwrap_or(self.seed), Purpose::Graph, 0),
            ),
        })
    }

    /// The topology switches: `(first step, graph)`, ascending.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad explicit edge list.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    pub fn topology_switches(&self) -> Result<Vec<(u64, Graph)>, ScenarioError> {
        self.topology
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let step = ((t.time / self.step).round().max(0.0) as u64).min(self.steps());
                Ok((
                    step,
                    self.graph_of(&t.graph, &format!("topology[{k}].graph.edges"))?,
                ))
            })
            .collect()
    }

    /// The union of `[graph]` and every `[[topology]]` graph (what connectivity is
    /// asked of when the graph switches: joint connectivity).
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for a bad explicit edge list.
    pub fn union_graph(&self) -> Result<Graph, ScenarioError> {
        let mut edges = std::collections::BTreeMap::new();
        let first = self.graph()?;
        let rest = self.topology_switches()?;
        for g in std::iter::once(&first).chain(rest.iter().map(|(_, g)| g)) {
            for (i, j, w) in g.edges() {
                edges.entry((i.min(j), i.max(j))).or_insert(w);
            }
        }
        let list: Vec<_> = edges.into_iter().map(|((i, j), w)| (i, j, w)).collect();
        Ok(Graph::from_edges(self.agent_count() as usize, &list))
    }

    /// The true inertia of agent `k`.
    ///
    /// For time-varying inertia agents, the inertia at `t = 0`: with a fuel tank
    /// `I_dry + (m₀ − c₁ψ₁(0))α₁` (3.94)–(3.99), with a moving mass `I₀ + ρ(0)²I₁` (3.93).
    pub fn inertia(&self, k: u32) -> Matrix3<f64> {
        let a = match &self.agents {
            AgentsSpec::RigidBody(a) => a,
            AgentsSpec::TimeVaryingInertia(a) => {
                if let Some(m) = &a.moving_mass {
                    let d = Vector3::from(m.direction);
                    let rho = m.position(0.0).0;
                    let i1 = (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m.mass;
                    return Matrix3::from_diagonal(&Vector3::from(m.rigid_inertia))
                        + i1 * (rho * rho);
                }
                let Some(t) = &a.fuel_tank else {
                    return Matrix3::identity();
                };
                let r = Vector3::from(t.tank_position);
                let alpha1 =
                    Matrix3::from_diagonal(&Vector3::repeat(0.4 * t.tank_radius * t.tank_radius))
                        + Matrix3::identity() * r.norm_squared()
                        - r * r.transpose();
                return Matrix3::from_diagonal(&Vector3::from(t.dry_inertia))
                    + alpha1 * (t.initial_mass - t.depletion * t.initial_psi);
            }
        };
        match &a.inertia {
            InertiaSpec::Principal { values } => Matrix3::from_diagonal(&Vector3::from(*values)),
            InertiaSpec::Matrix { values } => Matrix3::from_fn(|i, j| values[i][j]),
            InertiaSpec::PerAgent { values } => Matrix3::from_diagonal(&Vector3::from(
                values.get(k as usize).copied().unwrap_or([1.0; 3]),
            )),
            InertiaSpec::Uniform { min, max } => {
                let mut rng = stream(self.seed, Purpose::Inertia, k);
                let mut d = [0.0; 3];
                for x in &mut d {
                    *x = min + (max - min) * rng.random::<f64>();
                }
                Matrix3::from_diagonal(&Vector3::from(d))
            }
        }
    }

    /// The initial attitude of agent `k`, computed from `k`'s own stream (and agent 0's
    /// for [`AttitudeSpec::MinAngleFromFirst`]) only.
    pub fn initial_attitude(&self, k: u32) -> SO3<f64> {
        let (attitude, _) = self.initial_specs();
        let mut rng = stream(self.seed, Purpose::InitialConditions, k);
        match attitude {
            AttitudeSpec::Identity => SO3::identity(),
            AttitudeSpec::Quaternions { values } => {
                let [w, x, y, z] = values
                    .get(k as usize)
                    .copied()
                    .unwrap_or([1.0, 0.0, 0.0, 0.0]);
                SO3::from_quaternion(&Quaternion::new(w, x, y, z)).unwrap_or_default()
            }
            AttitudeSpec::RotationVectors { values } => SO3::exp(&Vector3::from(
                values.get(k as usize).copied().unwrap_or([0.0; 3]),
            )),
            AttitudeSpec::Uniform => uniform_so3(&mut rng),
            AttitudeSpec::MinAngleFromFirst { min_angle } => {
                let first = uniform_so3(&mut stream(self.seed, Purpose::InitialConditions, 0));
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
            AttitudeSpec::RandomAngle { max_angle } => {
                let axis = unit_vector(&mut rng);
                SO3::exp(&(axis * (max_angle * rng.random::<f64>())))
            }
        }
    }

    /// The initial body rate of agent `k` \[rad/s\].
    pub fn initial_rate(&self, k: u32) -> Vector3<f64> {
        let (_, rate) = self.initial_specs();
        match rate {
            RateSpec::Zero => Vector3::zeros(),
            RateSpec::Same { value } => Vector3::from(*value),
            RateSpec::Given { values } => {
                Vector3::from(values.get(k as usize).copied().unwrap_or([0.0; 3]))
            }
            RateSpec::UniformBall { max } => {
                // A separate sub-stream from the attitude's (offset by the agent count cap).
                let mut rng = stream(
                    self.seed,
                    Purpose::InitialConditions,
                    k.wrapping_add(MAX_AGENTS + 1),
                );
                loop {
                    let v = Vector3::new(
                        rng.random::<f64>() * 2.0 - 1.0,
                        rng.random::<f64>() * 2.0 - 1.0,
                        rng.random::<f64>() * 2.0 - 1.0,
                    );
                    if v.norm_squared() <= 1.0 {
                        return v * *max;
                    }
                }
            }
        }
    }

    /// The initial inertia estimate `Ĵ_k(0)` of agent `k`.
    pub fn initial_estimate(&self, k: u32) -> Matrix3<f64> {
        match &self.law.gains().estimate {
            EstimateSpec::True => self.inertia(k),
            EstimateSpec::Scaled { factor } => self.inertia(k) * *factor,
            EstimateSpec::Principal { values } => Matrix3::from_diagonal(&Vector3::from(*values)),
            EstimateSpec::Identity => Matrix3::identity(),
        }
    }
}

/// Checks the inertia model of time-varying inertia agents: exactly one of
/// `fuel_tank` and `moving_mass`, each field in range.
fn validate_inertia_model(v: &mut Problems, a: &TimeVaryingInertiaAgents) {
    match (&a.fuel_tank, &a.moving_mass) {
        (None, None) => v.push(
            "agents.fuel_tank",
            "none",
            "an inertia model: `fuel_tank` (3.94)–(3.99) or `moving_mass` (3.93)",
        ),
        (Some(_), Some(_)) => v.push(
            "agents.moving_mass",
            "given with agents.fuel_tank",
            "one inertia model: `fuel_tank` or `moving_mass`, not both",
        ),
        _ => {}
    }
    if let Some(t) = &a.fuel_tank {
        v.principal("agents.fuel_tank.dry_inertia", &t.dry_inertia);
        v.positive(
            "agents.fuel_tank.initial_mass",
            t.initial_mass,
            "a positive mass in kg",
        );
        v.finite3("agents.fuel_tank.tank_position", &t.tank_position);
        v.positive(
            "agents.fuel_tank.tank_radius",
            t.tank_radius,
            "a positive radius in m",
        );
        v.positive(
            "agents.fuel_tank.depletion",
            t.depletion,
            "a positive coefficient c₁",
        );
        if !(t.initial_psi.is_finite() && t.initial_psi >= 0.0) {
            v.push(
                "agents.fuel_tank.initial_psi",
                t.initial_psi,
                "a finite value ≥ 0",
            );
        }
    }
    if let Some(m) = &a.moving_mass {
        v.principal("agents.moving_mass.rigid_inertia", &m.rigid_inertia);
        v.positive("agents.moving_mass.mass", m.mass, "a positive mass in kg");
        let d = m.direction;
        if !(d.iter().all(|x| x.is_finite()) && d.iter().any(|x| *x != 0.0)) {
            v.push(
                "agents.moving_mass.direction",
                format!("{d:?}"),
                "a finite non-zero direction",
            );
        }
        for (key, x, expected) in [
            (
                "agents.moving_mass.offset",
                m.offset,
                "a finite position in m",
            ),
            (
                "agents.moving_mass.amplitude",
                m.amplitude,
                "a finite amplitude in m",
            ),
            (
                "agents.moving_mass.frequency",
                m.frequency,
                "a finite angular frequency in rad/s",
            ),
            ("agents.moving_mass.phase", m.phase, "a finite phase in rad"),
        ] {
            if !x.is_finite() {
                v.push(key, x, expected);
            }
        }
    }
}

fn edge_list(edges: &[[u32; 2]], weights: Option<&[f64]>) -> Vec<(u32, u32, f64)> {
    edges
        .iter()
        .enumerate()
        .map(|(k, [i, j])| {
            (
                *i,
                *j,
                weights.and_then(|w| w.get(k)).copied().unwrap_or(1.0),
            )
        })
        .collect()
}

/// Uniform (Haar) rotation from three uniforms (Shoemake's subgroup algorithm).
fn uniform_so3(rng: &mut ChaCha8Rng) -> SO3<f64> {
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
fn unit_vector(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let z = 2.0 * rng.random::<f64>() - 1.0;
    let phi = 2.0 * PI * rng.random::<f64>();
    let r = (1.0 - z * z).max(0.0).sqrt();
    Vector3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Collects validation problems.
#[derive(Default)]
struct Problems(Vec<crate::error::Problem>);

impl Problems {
    fn push(&mut self, path: &str, value: impl core::fmt::Display, expected: impl Into<String>) {
        self.0.push(crate::error::Problem {
            path: path.to_owned(),
            value: value.to_string(),
            expected: expected.into(),
        });
    }

    fn positive(&mut self, path: &str, x: f64, expected: &str) {
        if !(x.is_finite() && x > 0.0) {
            self.push(path, x, expected);
        }
    }

    fn principal(&mut self, path: &str, p: &[f64; 3]) {
        if !p.iter().all(|x| x.is_finite() && *x > 0.0) {
            self.push(
                path,
                format!("{p:?}"),
                "three positive principal moments of inertia in kg·m²",
            );
        }
    }

    fn finite3(&mut self, path: &str, p: &[f64; 3]) {
        if !p.iter().all(|x| x.is_finite()) {
            self.push(path, format!("{p:?}"), "three finite numbers");
        }
    }

    fn count(&mut self, path: &str, got: usize, n: u32) {
        if got != n as usize {
            self.push(
                path,
                format!("{got} entries"),
                format!("one entry per agent ({n})"),
            );
        }
    }

    fn finish(self) -> Result<(), ScenarioError> {
        if self.0.is_empty() {
            Ok(())
        } else {
            Err(ScenarioError::Invalid(self.0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = r#"
name = "t"
duration = 1.0
step = 0.01
[agents]
kind = "rigid_body"
count = 3
inertia = { kind = "principal", values = [1.0, 2.0, 3.0] }
[graph]
kind = "line"
[law]
kind = "optimal_norm"
mu = 5.0
alpha = 1.0
"#;

    #[test]
    fn base_parses() {
        let s = Scenario::from_toml(BASE).unwrap();
        assert_eq!(s.agent_count(), 3);
        assert_eq!(s.steps(), 100);
        assert!(
            s.law
                .gains()
                .omega_d
                .iter()
                .zip([0.0, 0.0, 1.0])
                .all(|(a, b)| (a - b).abs() < 1e-15)
        );
    }

    #[test]
    fn unknown_key_names_its_path() {
        let text = BASE.replace("alpha = 1.0", "alpha = 1.0\nalpah = 2.0");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.starts_with("law"), "{e}");
        assert!(e.contains("alpah"), "{e}");
    }

    #[test]
    fn wrong_type_names_path_value_and_expectation() {
        let text = BASE.replace("count = 3", "count = \"three\"");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("agents.count"), "{e}");
        assert!(e.contains("three"), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }

    #[test]
    fn negative_step_is_rejected() {
        let text = BASE.replace("step = 0.01", "step = -0.01");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.starts_with("step: -0.01"), "{e}");
    }

    #[test]
    fn disconnected_graph_is_rejected() {
        let text = BASE.replace("kind = \"line\"", "kind = \"edges\"\nedges = [[0, 1]]");
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains("connected"), "{e}");
    }

    #[test]
    fn min_angle_from_first_holds() {
        let text = BASE.replace(
            "inertia = { kind = \"principal\", values = [1.0, 2.0, 3.0] }",
            "inertia = { kind = \"principal\", values = [1.0, 2.0, 3.0] }\nattitude = { kind = \"min_angle_from_first\", min_angle = 2.8 }",
        );
        let s = Scenario::from_toml(&text).unwrap();
        let r0 = s.initial_attitude(0);
        for k in 1..3 {
            assert!(r0.angle_to(&s.initial_attitude(k)) >= 2.8 - 1e-12);
        }
    }

    fn moving_mass_scenario(model: &str) -> String {
        let text = bundled("tracking_moving_mass").unwrap();
        let start = text.find("moving_mass = {").unwrap();
        let end = start + text[start..].find('\n').unwrap();
        format!("{}{model}{}", &text[..start], &text[end..])
    }

    #[test]
    fn moving_mass_parses_with_defaults() {
        let s = Scenario::from_toml(&moving_mass_scenario(
            "moving_mass = { rigid_inertia = [30.0, 35.0, 40.0], mass = 2.0, direction = [1.0, 0.0, 0.0], offset = 0.5 }",
        ))
        .unwrap();
        let AgentsSpec::TimeVaryingInertia(a) = &s.agents else {
            panic!("kind");
        };
        let m = a.moving_mass.as_ref().unwrap();
        assert_eq!((m.amplitude, m.frequency, m.phase), (0.0, 0.0, 0.0));
        assert_eq!(m.position(3.0), (0.5, 0.0));
        // I(0) = I₀ + ρ² m (dᵀd I − d dᵀ): the x axis is unchanged, y and z gain 0.5
        let i = s.inertia(0);
        assert!((i - Matrix3::from_diagonal(&Vector3::new(30.0, 35.5, 40.5))).norm() < 1e-12);
    }

    #[test]
    fn moving_mass_errors_name_key_and_value() {
        for (model, key, value) in [
            (
                "moving_mass = { rigid_inertia = [30.0, 35.0, 40.0], mass = -2.0, direction = [1.0, 0.0, 0.0], offset = 0.5 }",
                "agents.moving_mass.mass",
                "-2",
            ),
            (
                "moving_mass = { rigid_inertia = [30.0, 35.0, 40.0], mass = 2.0, direction = [0.0, 0.0, 0.0], offset = 0.5 }",
                "agents.moving_mass.direction",
                "[0.0, 0.0, 0.0]",
            ),
            (
                "moving_mass = { rigid_inertia = [30.0, 0.0, 40.0], mass = 2.0, direction = [1.0, 0.0, 0.0], offset = 0.5 }",
                "agents.moving_mass.rigid_inertia",
                "[30.0, 0.0, 40.0]",
            ),
            (
                "moving_mass = { rigid_inertia = [30.0, 35.0, 40.0], mass = 2.0, direction = [1.0, 0.0, 0.0], offset = nan }",
                "agents.moving_mass.offset",
                "NaN",
            ),
            (
                "moving_mass = { rigid_inertia = [30.0, 35.0, 40.0], mass = 2.0, direction = [1.0, 0.0, 0.0], offset = 0.5, speed = 1.0 }",
                "moving_mass",
                "speed",
            ),
            ("", "agents.fuel_tank", "none"),
            (
                "moving_mass = { rigid_inertia = [30.0, 35.0, 40.0], mass = 2.0, direction = [1.0, 0.0, 0.0], offset = 0.5 }\nfuel_tank = { dry_inertia = [30.0, 35.0, 40.0], initial_mass = 20.0, tank_position = [0.8, -0.6, 0.4], tank_radius = 0.4, depletion = 0.02 }",
                "agents.moving_mass",
                "not both",
            ),
        ] {
            let e = Scenario::from_toml(&moving_mass_scenario(model))
                .unwrap_err()
                .to_string();
            assert!(e.contains(key) && e.contains(value), "{model}: {e}");
            assert!(!e.contains('\n'), "{e}");
        }
    }

    #[test]
    fn streams_are_per_agent_and_per_purpose() {
        let a = stream(1, Purpose::InitialConditions, 0).random::<u64>();
        let b = stream(1, Purpose::InitialConditions, 1).random::<u64>();
        let c = stream(1, Purpose::Disturbance, 0).random::<u64>();
        assert!(a != b && a != c && b != c);
        assert_eq!(a, stream(1, Purpose::InitialConditions, 0).random::<u64>());
    }
}
