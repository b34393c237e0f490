//! The kind `lti`: linear agents `ẋᵢ = A(ρ) xᵢ + B uᵢ + B₁ f(xᵢ) + D ωᵢ` (5.1), (5.4)
//! under the consensus law (5.7) `uᵢ = k₂K Σⱼ aᵢⱼ (xᵢ − xⱼ)` ([`LtiConsensus`]), its
//! gain given or designed from the polytope when the scenario is read (feature
//! `synthesis`): robust consensus by the vertex LMIs (5.20) or H∞ consensus.
//!
//! ```toml
//! [agents]
//! kind = "lti"
//! count = 6
//! state = { kind = "uniform_box", min = [-2.0, -2.0, -2.0], max = [2.0, 2.0, 2.0] }
//! model = { kind = "random" }     # A(ρ) of every agent: vertex, weights or random
//!
//! [polytope]                      # see `polytope` for every key
//! vertices = [[[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.1, 0.2, -0.5]],
//!             [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-0.5, -1.0, -0.5]]]
//! b = [[0.0], [0.0], [1.0]]
//!
//! [law]
//! kind = "robust_design"          # or "hinf_design", or "lti_consensus" with a gain
//! coupling = 1.0                  # k₂ = coupling · k₃/λ₂ (≥ 1 keeps the certificate)
//!
//! [disturbance]                   # optional ω (its first w components)
//! kind = "none"
//! ```
//!
//! `law.kind = "lti_consensus"` takes `gain` (`k₂K`, `m × n`) and optionally
//! `lyapunov` (`P⁻¹` of (5.11), the identity if absent) — what `formation design`
//! writes. A design uses the Laplacian spectrum of `[graph]` (the smallest `λ₂` and
//! largest `λₙ` of the graphs when `[[topology]]` switches them); an infeasible design
//! is a scenario error, and no gain is used.
//!
//! Every agent has the same `A(ρ)` (the network of (5.1)); the synthesis knows only the
//! vertices. Up to [`polytope::MAX_STATES`] states.
//!
//! Words: state `x1 … xn`; command `u1 … um`; no estimates. The wire message is the
//! state. Metrics: `disagreement` = `Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²`, `lyapunov` = `V` (5.11)
//! `(1/n) Σᵢ (xᵢ − x̄)ᵀ P⁻¹ (xᵢ − x̄)`, `spread` = `maxᵢ ‖xᵢ − x̄‖`, `performance` =
//! `Σᵢ ‖C (xᵢ − x̄)‖²` (the squared output `z` of (5.6)). A recording draws agent `i` at
//! `(x1, x2, x3)`.

#[cfg(feature = "synthesis")]
pub mod design;
pub mod polytope;

use std::sync::Arc;

use formation_consensus::lti::LtiAgent;
use formation_consensus::lti_consensus::{LtiConsensus, LtiSums};
use formation_law::{AgentLaw, Certificate};
use formation_so3::nalgebra::{DMatrix, SMatrix, SVector, Vector3};
use rand::RngExt;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use self::polytope::{Matrices, Nonlinearity, PolytopeSpec, Rows};
use super::disturbance::DisturbanceSpec;
use super::points::PositionSpec;
use super::vehicle::{Model, Vehicle};
use super::{
    Context, Kind, KindEntry, Layout, MessageSchema, Metric, NetworkObserver, Panel, Pose, Present,
    Word, any_content,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Purpose, Scenario, stream};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "lti",
    keys: &["agents", "polytope", "law", "disturbance"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 12;

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
struct Spec {
    agents: Agents,
    polytope: PolytopeSpec,
    law: LtiLawSpec,
    #[serde(default)]
    disturbance: DisturbanceSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Agents {
    Lti(LtiAgents),
}

/// A group of linear agents (`[agents]`, `kind = "lti"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LtiAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// Initial states, `n` coordinates each.
    pub state: PositionSpec,
    /// Which model of the polytope the agents are.
    #[serde(default)]
    pub model: ModelPoint,
}

/// The agents' `A(ρ)`.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ModelPoint {
    /// The vertex `A_index`.
    Vertex {
        /// Its index (from 0).
        index: usize,
    },
    /// `Σₖ ρₖ Aₖ / Σₖ ρₖ`.
    Weights {
        /// `ρₖ ≥ 0`, one per vertex, not all zero.
        rho: Vec<f64>,
    },
    /// A point drawn uniformly from the simplex of weights (seeded by the scenario).
    Random,
}

impl Default for ModelPoint {
    fn default() -> Self {
        Self::Vertex { index: 0 }
    }
}

/// The law section (`[law]`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum LtiLawSpec {
    /// (5.7) with a given gain.
    LtiConsensus {
        /// `k₂K`, `m × n`.
        gain: Rows,
        /// `P⁻¹` of the Lyapunov function (5.11), `n × n` (the identity if absent).
        #[serde(default)]
        lyapunov: Option<Rows>,
    },
    /// (5.7) with the robust gain of the vertex LMIs (5.20), designed at start-up.
    RobustDesign {
        /// `k₂ = coupling · k₃/λ₂`, `coupling ≥ 1`.
        #[serde(default = "one")]
        #[schemars(range(min = 1))]
        coupling: f64,
    },
    /// (5.7) with the H∞ gain of the vertex LMI, designed at start-up.
    HinfDesign {
        /// `k₂ = coupling · k₃/λ₂`, `coupling ≥ 1`.
        #[serde(default = "one")]
        #[schemars(range(min = 1))]
        coupling: f64,
    },
}

fn one() -> f64 {
    1.0
}

#[derive(Debug)]
struct LtiKind {
    agents: LtiAgents,
    matrices: Matrices,
    /// The agents' `A(ρ)`.
    a: DMatrix<f64>,
    /// `k₂K`, `m × n`.
    gain: DMatrix<f64>,
    /// `P⁻¹`.
    lyapunov: DMatrix<f64>,
    law_name: String,
    disturbance: DisturbanceSpec,
    layout: Layout,
}

/// The common keys the kind reads: the seed (for `model = random`) and, for a design,
/// the graphs.
#[derive(Deserialize)]
struct Common {
    #[serde(default)]
    seed: u64,
    #[cfg(feature = "synthesis")]
    graph: crate::scenario::GraphSpec,
    #[cfg(feature = "synthesis")]
    #[serde(default)]
    topology: Vec<crate::scenario::TopologySpec>,
}

fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let common: Common = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::Lti(agents) = spec.agents;
    let mut v = Problems::default();
    if agents.count == 0 {
        v.push("agents.count", 0, "at least 1 agent");
    }
    spec.disturbance.validate(&mut v);
    let matrices = spec.polytope.build(&mut v, "polytope");
    let Some(matrices) = matrices else {
        return Err(ScenarioError::Invalid(v.0));
    };
    let (n, m) = (matrices.states(), matrices.inputs());
    agents
        .state
        .validate(&mut v, "agents.state", agents.count, n);
    let a = model_point(&mut v, &agents.model, &matrices, common.seed);
    let (gain, lyapunov, law_name) = law(&mut v, &spec.law, &matrices, &common, agents.count);
    v.finish()?;
    let (Some(a), Some(gain), Some(lyapunov)) = (a, gain, lyapunov) else {
        return Err(ScenarioError::invalid("law", "…", "a gain"));
    };
    let names = |prefix: &str, k: usize| (1..=k).map(|i| format!("{prefix}{i}")).collect();
    let mut panels: Vec<Panel> = (0..n.min(3))
        .map(|i| Panel::Agents {
            title: format!("State x{}", i + 1),
            label: format!("x{}", i + 1),
            word: Word::State(i),
        })
        .collect();
    panels.extend([Panel::Metric(0), Panel::Metric(1)]);
    let layout = Layout {
        state: names("x", n),
        command: names("u", m),
        estimates: Vec::new(),
        metrics: vec![
            Metric::new("disagreement", "Disagreement ΣΣ aᵢⱼ‖xᵢ − xⱼ‖²", ""),
            Metric::new("lyapunov", "Lyapunov function (5.11) (1/n)Σ eᵢᵀP⁻¹eᵢ", "V"),
            Metric::new("spread", "Spread maxᵢ‖xᵢ − x̄‖", ""),
            Metric::new("performance", "Output Σᵢ‖C(xᵢ − x̄)‖² (5.6)", "‖z‖²"),
        ],
        panels,
    };
    Ok(Box::new(LtiKind {
        agents,
        matrices,
        a,
        gain,
        lyapunov,
        law_name,
        disturbance: spec.disturbance,
        layout,
    }))
}

/// The agents' `A(ρ)`.
fn model_point(
    v: &mut Problems,
    point: &ModelPoint,
    matrices: &Matrices,
    seed: u64,
) -> Option<DMatrix<f64>> {
    let p = matrices.vertices.len();
    let rho: Vec<f64> = match point {
        ModelPoint::Vertex { index } => (0..p).map(|k| f64::from(u8::from(k == *index))).collect(),
        ModelPoint::Weights { rho } => rho.clone(),
        ModelPoint::Random => {
            // Uniform on the simplex: normalized exponential draws.
            let mut rng = stream(seed, Purpose::Inertia, 0);
            (0..p).map(|_| -(1.0 - rng.random::<f64>()).ln()).collect()
        }
    };
    let a = matrices.interior(&rho);
    if a.is_none() {
        v.push(
            "agents.model",
            format!("{point:?}"),
            format!("a vertex index below {p}, or {p} weights ≥ 0 not all zero"),
        );
    }
    a
}

/// The law's gain, `P⁻¹` and name, or the problems under `law`.
fn law(
    v: &mut Problems,
    spec: &LtiLawSpec,
    matrices: &Matrices,
    common: &Common,
    agents: u32,
) -> (Option<DMatrix<f64>>, Option<DMatrix<f64>>, String) {
    let (n, m) = (matrices.states(), matrices.inputs());
    match spec {
        LtiLawSpec::LtiConsensus { gain, lyapunov } => {
            let g = to_matrix(v, "law.gain", gain, m, n);
            let p_inv = match lyapunov {
                None => Some(DMatrix::identity(n, n)),
                Some(rows) => to_matrix(v, "law.lyapunov", rows, n, n).filter(|p| {
                    let ok = (p - p.transpose()).amax() <= 1e-9 * p.amax()
                        && p.clone().cholesky().is_some();
                    if !ok {
                        v.push(
                            "law.lyapunov",
                            format!("{rows:?}"),
                            "a symmetric positive-definite matrix",
                        );
                    }
                    ok
                }),
            };
            (g, p_inv, "(5.7) with a given gain".to_owned())
        }
        LtiLawSpec::RobustDesign { coupling } | LtiLawSpec::HinfDesign { coupling } => {
            designed(v, spec, *coupling, matrices, common, agents)
        }
    }
}

#[cfg(feature = "synthesis")]
fn designed(
    v: &mut Problems,
    spec: &LtiLawSpec,
    coupling: f64,
    matrices: &Matrices,
    common: &Common,
    agents: u32,
) -> (Option<DMatrix<f64>>, Option<DMatrix<f64>>, String) {
    use self::design::{DesignFailure, Method, design, polytope_of, spectrum_of};
    use crate::scenario::graph_from_spec;
    let method = if matches!(spec, LtiLawSpec::HinfDesign { .. }) {
        Method::Hinf
    } else {
        Method::Robust
    };
    let none = (None, None, String::new());
    if !v.is_empty() {
        return none;
    }
    let n = agents as usize;
    let graphs = std::iter::once(graph_from_spec(
        &common.graph,
        n,
        common.seed,
        "graph.edges",
    ))
    .chain(common.topology.iter().enumerate().map(|(k, t)| {
        graph_from_spec(
            &t.graph,
            n,
            common.seed,
            &format!("topology[{k}].graph.edges"),
        )
    }))
    .collect::<Result<Vec<_>, _>>();
    let inputs = graphs
        .and_then(|g| spectrum_of(&g, "graph"))
        .and_then(|s| polytope_of(matrices).map(|p| (p, s)));
    let result = inputs
        .map_err(DesignFailure::Input)
        .and_then(|(p, s)| design(&p, &s, method, coupling));
    match result {
        Ok(d) => {
            let name = match method {
                Method::Robust => format!("(5.7), gain by LMI (5.20), k₂ = {:.3}", d.k2),
                Method::Hinf => format!(
                    "(5.7), H∞ gain by LMI, γ = {:.3}",
                    d.gamma.unwrap_or(f64::NAN)
                ),
            };
            (Some(d.law_gain), Some(d.p_inv), name)
        }
        Err(DesignFailure::Input(e)) => {
            // The problems keep their own key paths.
            if let ScenarioError::Invalid(p) = e {
                v.0.extend(p);
            } else {
                v.push("law", "…", e.to_string());
            }
            none
        }
        Err(e) => {
            v.push("law.kind", method.name(), e.to_string());
            none
        }
    }
}

#[cfg(not(feature = "synthesis"))]
fn designed(
    v: &mut Problems,
    spec: &LtiLawSpec,
    _coupling: f64,
    _matrices: &Matrices,
    _common: &Common,
    _agents: u32,
) -> (Option<DMatrix<f64>>, Option<DMatrix<f64>>, String) {
    v.push(
        "law.kind",
        format!("{spec:?}"),
        "\"lti_consensus\" (a design needs a build with the `synthesis` feature)",
    );
    (None, None, String::new())
}

/// `rows` as a `r × c` matrix.
fn to_matrix(
    v: &mut Problems,
    path: &str,
    rows: &Rows,
    r: usize,
    c: usize,
) -> Option<DMatrix<f64>> {
    let ok = rows.len() == r
        && rows.iter().all(|row| row.len() == c)
        && rows.iter().flatten().all(|x| x.is_finite());
    if !ok {
        v.push(
            path,
            format!("{rows:?}"),
            format!("a {r} × {c} matrix of finite entries"),
        );
        return None;
    }
    Some(DMatrix::from_fn(r, c, |i, j| rows[i][j]))
}

/// The wire layout: the state, `n` words.
fn schema(n: usize) -> MessageSchema {
    MessageSchema {
        kind: TAG,
        version: 1,
        len: u32::try_from(n).unwrap_or(u32::MAX),
        check: any_content,
    }
}

/// Runs `$f::<N>(…)` for the state dimension `$n` (validated: 1 … 6).
macro_rules! with_states {
    ($n:expr, $f:ident($($arg:expr),*)) => {
        match $n {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            _ => $f::<6>($($arg),*),
        }
    };
}

impl Kind for LtiKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        self.law_name.clone()
    }

    fn agent_count(&self) -> u32 {
        self.agents.count
    }

    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn message_schema(&self) -> MessageSchema {
        schema(self.matrices.states())
    }

    fn needs_connected_graph(&self) -> bool {
        true
    }

    fn core(&self, k: u32, scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        if k >= self.agents.count {
            return Err(SimError::Config(format!("no agent {k}")));
        }
        with_states!(self.matrices.states(), agent_core(self, k, scenario))
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        with_states!(self.matrices.states(), observer(self))
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        Pose {
            translation: [c(0), c(1), c(2)],
            rotation: [1.0, 0.0, 0.0, 0.0],
        }
    }
}

/// `m` in the top-left corner of an `R × C` matrix of zeros.
fn pad<const R: usize, const C: usize>(m: &DMatrix<f64>) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|i, j| m.get((i, j)).copied().unwrap_or(0.0))
}

/// The agents' `f`, before the `k₁` that scales `B₁`.
type Function<const N: usize> = fn(&SVector<f64, N>) -> SVector<f64, N>;

fn sine<const N: usize>(x: &SVector<f64, N>) -> SVector<f64, N> {
    x.map(f64::sin)
}

fn tanh<const N: usize>(x: &SVector<f64, N>) -> SVector<f64, N> {
    x.map(f64::tanh)
}

/// The plant with `n = N` states: `B`, `B₁` padded with zero columns to `N` inputs and
/// nonlinearities, `D` to three disturbance channels (the padding never moves the
/// state).
type Plant<const N: usize> = LtiAgent<f64, Function<N>, N, N, N, 3>;

fn law_of<const N: usize>(kind: &LtiKind) -> Result<LtiConsensus<f64, N, N>, SimError> {
    LtiConsensus::try_new(pad(&kind.gain), pad(&kind.lyapunov))
        .map_err(|e| SimError::Config(format!("law: {e}")))
}

fn agent_core<const N: usize>(
    kind: &LtiKind,
    k: u32,
    scenario: &Scenario,
) -> Result<Box<dyn AgentCore>, SimError> {
    let m = &kind.matrices;
    let f: Function<N> = match m.function {
        Nonlinearity::Sin => sine::<N>,
        Nonlinearity::Tanh => tanh::<N>,
    };
    let plant: Plant<N> = LtiAgent::try_new(
        pad(&kind.a),
        pad(&m.b),
        pad(&(&m.b1 * m.lipschitz)),
        pad(&m.d),
        f,
    )
    .map_err(|e| SimError::Config(format!("agent {k}: {e}")))?;
    let x = SVector::<f64, N>::from_iterator(
        kind.agents
            .state
            .of(scenario.seed, k, N)
            .into_iter()
            .chain(std::iter::repeat(0.0)),
    );
    Ok(Box::new(Vehicle::new(
        Arc::new(LtiModel::<N> { inputs: m.inputs() }),
        plant,
        Arc::new(law_of::<N>(kind)?),
        (),
        kind.disturbance.for_agent(scenario.seed, k),
        x,
        (),
        SVector::zeros(),
        8,
    )))
}

#[derive(Debug)]
struct LtiModel<const N: usize> {
    /// `m`: the command words recorded (the rest is padding).
    inputs: usize,
}

impl<const N: usize> Model for LtiModel<N> {
    type Plant = Plant<N>;
    type Law = LtiConsensus<f64, N, N>;
    type Source = ();

    #[inline]
    fn measure(&self, _t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        *x
    }

    #[inline]
    fn input(&self, _source: &mut (), _t: f64) {}

    #[inline]
    fn actuate(
        &self,
        _t: f64,
        u: &SVector<f64, N>,
        disturbance: &Vector3<f64>,
    ) -> (SVector<f64, N>, SVector<f64, 3>) {
        (*u, *disturbance)
    }

    fn schema(&self) -> MessageSchema {
        schema(N)
    }

    fn encode(&self, law: &Self::Law, _t: f64, x: &SVector<f64, N>, e: &(), words: &mut [f64]) {
        for (w, c) in words.iter_mut().zip(law.broadcast(x, e).iter()) {
            *w = *c;
        }
    }

    fn decode(&self, words: &[f64]) -> SVector<f64, N> {
        SVector::from_fn(|i, _| words.get(i).copied().unwrap_or(0.0))
    }

    fn state_words(&self, _t: f64, x: &SVector<f64, N>, out: &mut Vec<f64>) {
        out.extend_from_slice(x.as_slice());
    }

    fn command_words(&self, u: &SVector<f64, N>, out: &mut Vec<f64>) {
        out.extend(u.iter().take(self.inputs));
    }

    fn estimate_words(&self, _e: &(), _out: &mut Vec<f64>) {}
}

fn observer<const N: usize>(kind: &LtiKind) -> Box<dyn NetworkObserver> {
    match law_of::<N>(kind) {
        Ok(law) => Box::new(LtiObserver {
            law,
            c: kind.matrices.c.clone(),
        }),
        // Validated when the scenario was read; an observer without a law reports NaN.
        Err(_) => Box::new(NoLaw),
    }
}

#[derive(Debug)]
struct NoLaw;

impl NetworkObserver for NoLaw {
    fn observe(&mut self, _graph: &Graph, _samples: &[AgentSample], out: &mut Vec<f64>) {
        out.clear();
        out.extend([f64::NAN; 4]);
    }
}

#[derive(Debug)]
struct LtiObserver<const N: usize> {
    law: LtiConsensus<f64, N, N>,
    c: DMatrix<f64>,
}

impl<const N: usize> NetworkObserver for LtiObserver<N> {
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let present = Present::new(graph, samples);
        let states: Vec<SVector<f64, N>> = samples
            .iter()
            .map(|s| SVector::from_fn(|i, _| s.state.get(i).copied().unwrap_or(f64::NAN)))
            .collect();
        let mut sums = LtiSums::default();
        for (s, x) in samples.iter().zip(&states) {
            let heard = present
                .neighbours(s.agent)
                .filter_map(|(w, j)| states.get(j).map(|p| (w, p)));
            self.law.accumulate(&mut sums, x, heard);
        }
        let figures = self.law.figures(&sums);
        #[allow(clippy::cast_precision_loss)]
        let mean = states.iter().sum::<SVector<f64, N>>() / (states.len().max(1) as f64);
        let spread = states.iter().map(|x| (x - mean).norm()).fold(0.0, f64::max);
        let performance: f64 = states
            .iter()
            .map(|x| {
                let e = DMatrix::from_iterator(N, 1, (x - mean).iter().copied());
                (&self.c * e).norm_squared()
            })
            .sum();
        out.clear();
        out.extend_from_slice(&[figures.disagreement, figures.lyapunov, spread, performance]);
    }
}
