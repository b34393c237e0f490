//! The kind `single_integrator`: holonomic points `ẋᵢ = uᵢ` in ℝ³ under the linear
//! consensus law `uᵢ = −k Σⱼ aᵢⱼ(xᵢ − xⱼ)` ([`LinearConsensus`]).
//!
//! ```toml
//! [agents]
//! kind = "single_integrator"
//! count = 6
//! position = { kind = "uniform_box", min = [-5.0, -5.0, -5.0], max = [5.0, 5.0, 5.0] }
//!
//! [law]
//! kind = "linear_consensus"
//! gain = 1.0
//!
//! [disturbance]   # optional velocity disturbance [m/s]
//! kind = "constant"
//! value = [0.0, 0.0, 0.1]
//! ```
//!
//! On a connected graph the agents meet at the average of their initial positions, and
//! the disagreement decays as `e^{−2kλ₂t}` (the squared distances; `λ₂` the algebraic
//! connectivity).
//!
//! Words: state `x, y, z` \[m\]; command `u_x, u_y, u_z` \[m/s\]; no estimates. The wire
//! message is the position. Metrics: `disagreement` = `Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²`,
//! `lyapunov` = `¼` of it, `spread` = `maxᵢ ‖xᵢ − x̄‖` and the average `mean_x`,
//! `mean_y`, `mean_z` (invariant on an undirected graph).

use std::sync::Arc;

use formation_consensus::linear::{LinearConsensus, SingleIntegrator};
use formation_law::Certificate;
use formation_so3::nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::disturbance::DisturbanceSpec;
use super::points::PositionSpec;
use super::vehicle::{Model, Vehicle};
use super::{
    Context, Envelope, Kind, KindEntry, Layout, MessageSchema, Metric, NetworkObserver, Panel,
    Pose, Present, Word, WordBound, any_content,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "single_integrator",
    keys: &["agents", "law", "disturbance"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 3;

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
struct Spec {
    agents: Agents,
    law: Law,
    #[serde(default)]
    disturbance: DisturbanceSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Agents {
    SingleIntegrator(IntegratorAgents),
}

/// A group of single integrators in ℝ³ (`[agents]`, `kind = "single_integrator"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct IntegratorAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// Their initial positions \[m\].
    pub position: PositionSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Law {
    LinearConsensus {
        /// The gain `k > 0` \[1/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        gain: f64,
    },
}

#[derive(Debug)]
struct IntegratorKind {
    agents: IntegratorAgents,
    disturbance: DisturbanceSpec,
    law: LinearConsensus<f64, 3>,
    /// The gain `k` of the law.
    gain: f64,
    layout: Layout,
}

fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::SingleIntegrator(agents) = spec.agents;
    let Law::LinearConsensus { gain } = spec.law;
    let mut v = Problems::default();
    if agents.count == 0 {
        v.push("agents.count", 0, "at least 1 agent");
    }
    agents
        .position
        .validate(&mut v, "agents.position", agents.count, 3);
    spec.disturbance.validate(&mut v);
    let law = LinearConsensus::try_new(gain);
    if let Err(e) = &law {
        v.push("law.gain", gain, e.to_string());
    }
    v.finish()?;
    let Ok(law) = law else {
        return Err(ScenarioError::invalid(
            "law.gain",
            gain,
            "a finite gain > 0",
        ));
    };
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    let coordinate = |i: usize, name: &str| Panel::Agents {
        title: format!("Position {name}"),
        label: format!("{name} [m]"),
        word: Word::State(i),
    };
    let layout = Layout {
        state: names(&["x", "y", "z"]),
        command: names(&["u_x", "u_y", "u_z"]),
        estimates: Vec::new(),
        metrics: vec![
            Metric::new("disagreement", "Disagreement ΣΣ aᵢⱼ‖xᵢ − xⱼ‖²", "[m²]"),
            Metric::new("lyapunov", "Laplacian potential ½ xᵀLx", "V [m²]"),
            Metric::new("spread", "Spread maxᵢ‖xᵢ − x̄‖", "[m]"),
            Metric::new("mean_x", "Average x̄₁", "[m]"),
            Metric::new("mean_y", "Average x̄₂", "[m]"),
            Metric::new("mean_z", "Average x̄₃", "[m]"),
        ],
        panels: vec![
            Panel::Plane {
                title: "Paths in the (x, y) plane".to_owned(),
                x: Word::State(0),
                y: Word::State(1),
                label: "[m]".to_owned(),
            },
            coordinate(0, "x"),
            coordinate(1, "y"),
            coordinate(2, "z"),
            Panel::Metric(0),
        ],
    };
    Ok(Box::new(IntegratorKind {
        agents,
        disturbance: spec.disturbance,
        law,
        gain,
        layout,
    }))
}

/// The wire layout: the position `(x₁, x₂, x₃)`.
pub const SCHEMA: MessageSchema = MessageSchema {
    kind: TAG,
    version: 1,
    len: 3,
    check: any_content,
};

impl Kind for IntegratorKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        "linear consensus".to_owned()
    }

    fn agent_count(&self) -> u32 {
        self.agents.count
    }

    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn message_schema(&self) -> MessageSchema {
        SCHEMA
    }

    fn needs_connected_graph(&self) -> bool {
        true
    }

    /// `ẋ = −k L x` (in each coordinate): the fastest rate is `k λ_max(L)`.
    fn fastest_rate(&self, graph: &Graph) -> Option<super::Rate> {
        let lambda = crate::scenario::laplacian_lambda_max(graph);
        Some(super::Rate {
            rate: self.gain * lambda,
            formula: format!(
                "k λ_max(L) with k = {}, λ_max(L) = {}",
                crate::number::rounded(self.gain, 4),
                crate::number::rounded(lambda, 4)
            ),
            key: "law.gain",
        })
    }

    fn core(&self, k: u32, scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        if k >= self.agents.count {
            return Err(SimError::Config(format!("no agent {k}")));
        }
        let p = self.agents.position.of(scenario.seed, k, 3);
        let x = Vector3::from_iterator(p.into_iter().chain(std::iter::repeat(0.0)).take(3));
        Ok(Box::new(Vehicle::new(
            Arc::new(IntegratorModel),
            SingleIntegrator::<3>,
            Arc::new(self.law),
            (),
            self.disturbance.for_agent(scenario.seed, k),
            x,
            (),
            Vector3::zeros(),
            4,
        )))
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        Box::new(IntegratorObserver { law: self.law })
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        Pose {
            translation: [c(0), c(1), c(2)],
            rotation: [1.0, 0.0, 0.0, 0.0],
        }
    }
    /// Positions within 100 times the reach of the scenario's data: consensus keeps
    /// every point in the convex hull of the initial ones, which the disturbance can
    /// only shift by `‖δ‖max · duration`, so `|xᵢ| ≤ 100 (1 m + extent + ‖δ‖max T)`.
    fn envelope(&self, scenario: &Scenario) -> Envelope {
        let reach =
            1.0 + self.agents.position.extent() + self.disturbance.max_norm() * scenario.duration;
        Envelope {
            words: vec![WordBound::magnitude(100.0 * reach); 3],
        }
    }
}

#[derive(Debug)]
struct IntegratorModel;

impl Model for IntegratorModel {
    type Plant = SingleIntegrator<3>;
    type Law = LinearConsensus<f64, 3>;
    type Source = ();

    #[inline]
    fn measure(&self, _t: f64, x: &Vector3<f64>) -> Vector3<f64> {
        *x
    }

    #[inline]
    fn input(&self, _source: &mut (), _t: f64) {}

    #[inline]
    fn actuate(&self, _t: f64, u: &Vector3<f64>, disturbance: &Vector3<f64>) -> Vector3<f64> {
        u + disturbance
    }

    fn schema(&self) -> MessageSchema {
        SCHEMA
    }

    fn encode(&self, law: &Self::Law, _t: f64, x: &Vector3<f64>, e: &(), words: &mut [f64]) {
        use formation_law::AgentLaw;
        for (w, c) in words.iter_mut().zip(law.broadcast(x, e).iter()) {
            *w = *c;
        }
    }

    fn decode(&self, words: &[f64]) -> Vector3<f64> {
        let w = |i: usize| words.get(i).copied().unwrap_or(0.0);
        Vector3::new(w(0), w(1), w(2))
    }

    fn state_words(&self, _t: f64, x: &Vector3<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(x.as_slice());
    }

    fn command_words(&self, u: &Vector3<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(u.as_slice());
    }

    fn action_len(&self) -> Option<usize> {
        Some(3)
    }

    fn command_from_words(&self, words: &[f64]) -> Option<Vector3<f64>> {
        crate::kinds::vehicle::vector3_of(words)
    }

    fn estimate_words(&self, _e: &(), _out: &mut Vec<f64>) {}
}

#[derive(Debug)]
struct IntegratorObserver {
    law: LinearConsensus<f64, 3>,
}

fn position(s: &AgentSample) -> Vector3<f64> {
    let c = |i: usize| s.state.get(i).copied().unwrap_or(0.0);
    Vector3::new(c(0), c(1), c(2))
}

impl NetworkObserver for IntegratorObserver {
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let present = Present::new(graph, samples);
        let points: Vec<Vector3<f64>> = samples.iter().map(position).collect();
        let mut sums = 0.0;
        for (s, x) in samples.iter().zip(&points) {
            let heard = present
                .neighbours(s.agent)
                .filter_map(|(w, j)| points.get(j).map(|p| (w, p)));
            self.law.accumulate(&mut sums, x, heard);
        }
        let figures = self.law.figures(&sums);
        #[allow(clippy::cast_precision_loss)]
        let mean = points.iter().sum::<Vector3<f64>>() / (points.len().max(1) as f64);
        let spread = points.iter().map(|p| (p - mean).norm()).fold(0.0, f64::max);
        out.clear();
        out.extend_from_slice(&[
            figures.disagreement,
            figures.lyapunov,
            spread,
            mean.x,
            mean.y,
            mean.z,
        ]);
    }
}
