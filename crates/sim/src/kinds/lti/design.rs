//! Consensus gains by LMI for the kind `lti` (feature `synthesis`): the design a
//! scenario asks for at start-up, and the design file of `formation design`.
//!
//! A design file holds the agent model and the network, by its Laplacian's ends or by a
//! graph (a scenario of the kind `lti` is a design file too: its `[polytope]`, `[graph]`
//! and `agents.count` are read):
//!
//! ```toml
//! [polytope]
//! vertices = [[[0.0, 1.0], [0.0, -0.5]], [[0.0, 1.0], [0.0, 0.5]]]
//! b = [[0.0], [1.0]]
//!
//! [network]
//! lambda2 = 0.5          # or: agents = 6 and graph = { kind = "ring" }
//! lambda_max = 4.0       # optional (the verification checks λ₂ and λₙ)
//! ```

use std::fmt::Write as _;

use formation_consensus::lmi::verify::{disagreement_abscissae, disagreement_hinf_norms};
use formation_consensus::lmi::{
    DesignError, HinfOptions, LaplacianSpectrum, Polytope, PolytopeError, RobustOptions,
    SpectrumError, design_hinf_consensus, design_robust_consensus,
};
use formation_so3::nalgebra::DMatrix;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::polytope::{Matrices, PolytopeSpec};
use crate::error::ScenarioError;
use crate::graph::Graph;
use crate::scenario::{GraphSpec, Problems, Scenario, TopologySpec, graph_from_spec};

/// Which synthesis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Robust consensus: the vertex LMIs (5.20), the decay rate maximized.
    Robust,
    /// H∞ consensus: the derived vertex LMI, `γ` minimized.
    Hinf,
}

impl Method {
    /// The name in scenarios and on the command line (`"robust"`, `"hinf"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Robust => "robust",
            Self::Hinf => "hinf",
        }
    }
}

/// A designed gain with its certificate and its verification.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    /// The synthesis.
    pub method: Method,
    /// The law's gain `G = k₂K` of (5.7), `m × n`, with `k₂` the design's times
    /// `coupling`.
    pub law_gain: DMatrix<f64>,
    /// `K = −½ Bᵀ P⁻¹`.
    pub k: DMatrix<f64>,
    /// `k₂` of the law (the design's `k₃/λ₂` times `coupling ≥ 1`).
    pub k2: f64,
    /// `k₃` of the LMIs.
    pub k3: f64,
    /// `P ≻ 0` of the certificate.
    pub p: DMatrix<f64>,
    /// `P⁻¹`, the matrix of the Lyapunov function (5.11).
    pub p_inv: DMatrix<f64>,
    /// The network's `λ₂` and `λₙ` the design used.
    pub lambda: (f64, f64),
    /// Robust: the verified LMI margin.
    pub margin: Option<f64>,
    /// Robust: the certified decay rate of `V` (5.11) \[1/s\].
    pub decay_rate: Option<f64>,
    /// H∞: the certified level `γ`.
    pub gamma: Option<f64>,
    /// The largest real part of the closed-loop disagreement eigenvalues over every
    /// vertex and every `λₖ` known (< 0: Hurwitz).
    pub max_abscissa: f64,
    /// The exact H∞ norm of the linear disagreement dynamics, largest over the
    /// vertices and `λₖ` (`None` without a disturbance input or if a mode is not
    /// Hurwitz).
    pub exact_norm: Option<f64>,
}

/// Why no gain was designed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum DesignFailure {
    /// The file, its model or its network was refused.
    Input(ScenarioError),
    /// The LMIs are infeasible (certified): there is no gain, and none is given.
    Infeasible(DesignError),
    /// The solver stopped without an answer.
    Solver(DesignError),
}

impl std::fmt::Display for DesignFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Input(e) => write!(f, "{e}"),
            Self::Infeasible(e) | Self::Solver(e) => write!(f, "no gain: {e}"),
        }
    }
}

impl std::error::Error for DesignFailure {}

impl From<ScenarioError> for DesignFailure {
    fn from(e: ScenarioError) -> Self {
        Self::Input(e)
    }
}

/// The polytope of `matrices`, or the problem under `polytope`.
///
/// # Errors
/// [`ScenarioError::Invalid`] naming the key and the builder's reason (such as a vertex
/// whose `(Aₖ, B)` is not stabilizable).
pub fn polytope_of(matrices: &Matrices) -> Result<Polytope, ScenarioError> {
    matrices.polytope().map_err(|e| {
        let key = match e {
            PolytopeError::NotStabilizable { vertex, .. } => format!("polytope.vertices[{vertex}]"),
            _ => "polytope".to_owned(),
        };
        ScenarioError::invalid(&key, "…", e.to_string())
    })
}

/// The Laplacian spectrum of `graphs` for a design: every eigenvalue of a single graph,
/// the smallest `λ₂` and largest `λₙ` of several (a common Lyapunov function covers
/// switching among them).
///
/// # Errors
/// [`ScenarioError::Invalid`] at `path` for a graph that is not connected.
pub fn spectrum_of(graphs: &[Graph], path: &str) -> Result<LaplacianSpectrum, ScenarioError> {
    let bad = |e: SpectrumError| ScenarioError::invalid(path, "…", e.to_string());
    let spectra = graphs
        .iter()
        .map(|g| LaplacianSpectrum::from_graph(g).map_err(bad))
        .collect::<Result<Vec<_>, _>>()?;
    match spectra.as_slice() {
        [one] => Ok(one.clone()),
        many => {
            let low = many
                .iter()
                .map(LaplacianSpectrum::lambda2)
                .fold(f64::INFINITY, f64::min);
            let high = many
                .iter()
                .map(LaplacianSpectrum::lambda_max)
                .fold(0.0, f64::max);
            LaplacianSpectrum::from_bounds(low, high).map_err(bad)
        }
    }
}

/// Designs the gain for `model` on `network` and verifies it.
///
/// # Errors
/// [`DesignFailure::Infeasible`] with the certified margin, [`DesignFailure::Solver`]
/// when the solver stops without an answer, [`DesignFailure::Input`] for a coupling
/// below 1.
pub fn design(
    model: &Polytope,
    network: &LaplacianSpectrum,
    method: Method,
    coupling: f64,
) -> Result<Design, DesignFailure> {
    if !(coupling.is_finite() && coupling >= 1.0) {
        return Err(ScenarioError::invalid(
            "law.coupling",
            coupling,
            "a finite factor ≥ 1 on k₂ = k₃/λ₂",
        )
        .into());
    }
    let sort = |e: DesignError| match e {
        DesignError::Infeasible { .. } => DesignFailure::Infeasible(e),
        other => DesignFailure::Solver(other),
    };
    let mut d = match method {
        Method::Robust => {
            let r =
                design_robust_consensus(model, network, &RobustOptions::default()).map_err(sort)?;
            Design {
                method,
                law_gain: r.law_gain(),
                k: r.k,
                k2: r.k2,
                k3: r.k3,
                p: r.p,
                p_inv: r.p_inv,
                lambda: (network.lambda2(), network.lambda_max()),
                margin: Some(r.margin),
                decay_rate: Some(r.decay_rate),
                gamma: None,
                max_abscissa: f64::NAN,
                exact_norm: None,
            }
        }
        Method::Hinf => {
            let h = design_hinf_consensus(model, network, &HinfOptions::default()).map_err(sort)?;
            Design {
                method,
                law_gain: h.law_gain(),
                k: h.k,
                k2: h.k2,
                k3: h.k3,
                p: h.p,
                p_inv: h.p_inv,
                lambda: (network.lambda2(), network.lambda_max()),
                margin: None,
                decay_rate: None,
                gamma: Some(h.gamma),
                max_abscissa: f64::NAN,
                exact_norm: None,
            }
        }
    };
    d.k2 *= coupling;
    d.law_gain = &d.k * d.k2;
    d.max_abscissa = disagreement_abscissae(model, &d.law_gain, network)
        .iter()
        .map(|c| c.abscissa)
        .fold(f64::NEG_INFINITY, f64::max);
    if model.d().iter().any(|x| *x != 0.0) {
        d.exact_norm = disagreement_hinf_norms(model, &d.law_gain, network)
            .ok()
            .map(|v| v.iter().map(|m| m.norm.value).fold(0.0, f64::max));
    }
    Ok(d)
}

fn rows(m: &DMatrix<f64>) -> String {
    let row = |i: usize| {
        let cells: Vec<String> = (0..m.ncols()).map(|j| format!("{:e}", m[(i, j)])).collect();
        format!("[{}]", cells.join(", "))
    };
    let all: Vec<String> = (0..m.nrows()).map(row).collect();
    format!("[{}]", all.join(", "))
}

impl Design {
    /// A short description for the law's name in reports.
    pub fn brief(&self) -> String {
        match self.method {
            Method::Robust => format!(
                "gain by the vertex LMIs (5.20): k₃ = {:.4}, k₂ = {:.4}, certified decay {:.4}/s",
                self.k3,
                self.k2,
                self.decay_rate.unwrap_or(f64::NAN)
            ),
            Method::Hinf => format!(
                "H∞ gain by LMI: γ = {:.4}, k₃ = {:.4}, k₂ = {:.4}",
                self.gamma.unwrap_or(f64::NAN),
                self.k3,
                self.k2
            ),
        }
    }

    /// The design as text for a terminal.
    pub fn report(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "method: {}", self.method.name());
        let _ = writeln!(
            s,
            "network: λ₂ = {:.6}, λₙ = {:.6}",
            self.lambda.0, self.lambda.1
        );
        let _ = writeln!(s, "{}", self.brief());
        let _ = writeln!(
            s,
            "law gain k₂K (uᵢ = k₂K Σⱼ aᵢⱼ(xᵢ − xⱼ)): {}",
            rows(&self.law_gain)
        );
        let _ = writeln!(s, "K = −½BᵀP⁻¹: {}", rows(&self.k));
        let _ = writeln!(s, "P: {}", rows(&self.p));
        if let Some(m) = self.margin {
            let _ = writeln!(s, "LMI margin: {m:e}");
        }
        let _ = writeln!(
            s,
            "largest Re λ of A_v + λₖ B k₂K over the vertices and λₖ: {:.6}",
            self.max_abscissa
        );
        if let Some(n) = self.exact_norm {
            let _ = writeln!(
                s,
                "exact H∞ norm of the linear disagreement dynamics: {n:.6}"
            );
        }
        s
    }

    /// The design as TOML: a `[law]` table to paste into a scenario of the kind `lti`
    /// and the `[certificate]` behind it.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# {}", self.brief());
        let _ = writeln!(s, "[law]\nkind = \"lti_consensus\"");
        let _ = writeln!(s, "gain = {}", rows(&self.law_gain));
        let _ = writeln!(s, "lyapunov = {}", rows(&self.p_inv));
        let _ = writeln!(s, "\n[certificate]\nmethod = \"{}\"", self.method.name());
        let _ = writeln!(
            s,
            "lambda2 = {:e}\nlambda_max = {:e}",
            self.lambda.0, self.lambda.1
        );
        let _ = writeln!(s, "k2 = {:e}\nk3 = {:e}", self.k2, self.k3);
        let _ = writeln!(s, "p = {}\nk = {}", rows(&self.p), rows(&self.k));
        for (name, value) in [
            ("margin", self.margin),
            ("decay_rate", self.decay_rate),
            ("gamma", self.gamma),
            ("exact_norm", self.exact_norm),
        ] {
            if let Some(v) = value {
                let _ = writeln!(s, "{name} = {v:e}");
            }
        }
        let _ = writeln!(s, "max_abscissa = {:e}", self.max_abscissa);
        s
    }
}

/// The `[network]` of a design file.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
struct NetworkSpec {
    #[serde(default)]
    lambda2: Option<f64>,
    #[serde(default)]
    lambda_max: Option<f64>,
    #[serde(default)]
    agents: Option<u32>,
    #[serde(default)]
    graph: Option<GraphSpec>,
    #[serde(default)]
    seed: u64,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
struct DesignFile {
    polytope: PolytopeSpec,
    network: NetworkSpec,
}

/// What a scenario of the kind `lti` contributes to a design.
#[derive(Deserialize, Serialize, JsonSchema)]
struct ScenarioParts {
    polytope: PolytopeSpec,
    graph: GraphSpec,
    #[serde(default)]
    topology: Vec<TopologySpec>,
    #[serde(default)]
    seed: u64,
}

/// The model and the network of a design file (or of a scenario of the kind `lti`).
///
/// # Errors
/// [`ScenarioError`] naming the key path.
pub fn read_design_file(text: &str) -> Result<(Polytope, LaplacianSpectrum), ScenarioError> {
    let table: toml::Table =
        toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    if table.contains_key("agents") {
        let scenario = Scenario::from_toml(text)?;
        let parts: ScenarioParts =
            toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
        let mut v = Problems::default();
        let matrices = parts.polytope.build(&mut v, "polytope");
        v.finish()?;
        let matrices =
            matrices.ok_or_else(|| ScenarioError::invalid("polytope", "…", "a model"))?;
        let n = scenario.agent_count() as usize;
        let mut graphs = vec![graph_from_spec(&parts.graph, n, parts.seed, "graph.edges")?];
        for (k, t) in parts.topology.iter().enumerate() {
            graphs.push(graph_from_spec(
                &t.graph,
                n,
                parts.seed,
                &format!("topology[{k}].graph.edges"),
            )?);
        }
        return Ok((polytope_of(&matrices)?, spectrum_of(&graphs, "graph")?));
    }
    let file: DesignFile = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let mut v = Problems::default();
    let matrices = file.polytope.build(&mut v, "polytope");
    v.finish()?;
    let matrices = matrices.ok_or_else(|| ScenarioError::invalid("polytope", "…", "a model"))?;
    let net = &file.network;
    let spectrum = match (net.lambda2, &net.graph, net.agents) {
        (Some(l2), None, None) => LaplacianSpectrum::from_bounds(l2, net.lambda_max.unwrap_or(l2))
            .map_err(|e| ScenarioError::invalid("network.lambda2", l2, e.to_string()))?,
        (None, Some(graph), Some(n)) if net.lambda_max.is_none() => {
            let g = graph_from_spec(graph, n as usize, net.seed, "network.graph.edges")?;
            spectrum_of(&[g], "network.graph")?
        }
        _ => {
            return Err(ScenarioError::invalid(
                "network",
                "…",
                "either lambda2 (and lambda_max) or agents and graph",
            ));
        }
    };
    Ok((polytope_of(&matrices)?, spectrum))
}
