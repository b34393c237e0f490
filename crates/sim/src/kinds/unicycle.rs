//! The kind `unicycle`: unicycles at the constant forward speed `U`,
//! `ẋ = U cos θ`, `ẏ = U sin θ`, `θ̇ = ω`, under heading consensus at a common turning
//! rate `ωᵢ = ω₀ + k Σⱼ aᵢⱼ sin(θⱼ − θᵢ)` ([`HeadingConsensus`]).
//!
//! ```toml
//! [agents]
//! kind = "unicycle"
//! count = 4
//! speed = 0.5                     # U [m/s]
//! position = { kind = "given", values = [[0.0, 0.0], [3.0, 0.0], [0.0, 3.0], [3.0, 3.0]] }
//! heading = { kind = "uniform" }  # zero, given, uniform
//!
//! [law]
//! kind = "heading_consensus"
//! omega0 = 0.25                   # ω₀ [rad/s]
//! gain = 0.5                      # k ≥ 0 [1/s]
//! ```
//!
//! With a constant turning rate each vehicle runs round a circle of radius `U/|ω₀|`;
//! with `k > 0` the headings synchronize and the circles are run in step.
//!
//! Words: state `x, y` \[m\], `theta` \[rad\] (wrapped to `[−π, π)`); command `omega`
//! \[rad/s\]; no estimates. The wire message is `(x, y, θ)`. Metrics: `disagreement` =
//! `Σᵢ Σⱼ aᵢⱼ (1 − cos(θᵢ − θⱼ))`, `lyapunov` = half of it.

use std::sync::Arc;

use formation_extremum::unicycle::{HeadingConsensus, Unicycle, UnicycleState};
use formation_law::{AgentLaw, Certificate, Circle};
use formation_so3::nalgebra::{Vector2, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::points::{HeadingSpec, PositionSpec};
use super::vehicle::{Model, Vehicle};
use super::{
    Context, Envelope, Kind, KindEntry, Layout, MessageSchema, Metric, NetworkObserver, Panel,
    Pose, Present, Word, WordBound, any_content,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::kinds::disturbance::Disturbance;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "unicycle",
    keys: &["agents", "law"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 4;

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
struct Spec {
    agents: Agents,
    law: Law,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Agents {
    Unicycle(UnicycleAgents),
}

/// A group of unicycles (`[agents]`, `kind = "unicycle"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct UnicycleAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// The forward speed `U > 0` \[m/s\].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub speed: f64,
    /// Initial positions in the plane \[m\].
    pub position: PositionSpec,
    /// Initial headings.
    #[serde(default)]
    pub heading: HeadingSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Law {
    HeadingConsensus {
        /// `ω₀` \[rad/s\].
        omega0: f64,
        /// `k ≥ 0` \[1/s\] (default 0: every vehicle turns at `ω₀`).
        #[serde(default)]
        #[schemars(range(min = 0))]
        gain: f64,
    },
}

#[derive(Debug)]
struct UnicycleKind {
    agents: UnicycleAgents,
    plant: Unicycle<f64>,
    law: HeadingConsensus<f64>,
    layout: Layout,
}

fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::Unicycle(agents) = spec.agents;
    let Law::HeadingConsensus { omega0, gain } = spec.law;
    let mut v = Problems::default();
    if agents.count == 0 {
        v.push("agents.count", 0, "at least 1 agent");
    }
    agents
        .position
        .validate(&mut v, "agents.position", agents.count, 2);
    agents
        .heading
        .validate(&mut v, "agents.heading", agents.count);
    let plant = Unicycle::try_new(agents.speed);
    if let Err(e) = &plant {
        v.push("agents.speed", agents.speed, e.to_string());
    }
    let law = HeadingConsensus::try_new(omega0, gain);
    if let Err(e) = &law {
        let key = if omega0.is_finite() {
            "law.gain"
        } else {
            "law.omega0"
        };
        v.push(
            key,
            if omega0.is_finite() { gain } else { omega0 },
            e.to_string(),
        );
    }
    v.finish()?;
    let (Ok(plant), Ok(law)) = (plant, law) else {
        return Err(ScenarioError::invalid("law", "…", "valid parameters"));
    };
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    let layout = Layout {
        state: names(&["x", "y", "theta"]),
        command: names(&["omega"]),
        estimates: Vec::new(),
        metrics: vec![
            Metric::new(
                "disagreement",
                "Heading disagreement ΣΣ aᵢⱼ(1 − cos(θᵢ − θⱼ))",
                "",
            ),
            Metric::new("lyapunov", "Potential V", "V"),
        ],
        panels: vec![
            Panel::Plane {
                title: "Paths in the plane".to_owned(),
                x: Word::State(0),
                y: Word::State(1),
                label: "[m]".to_owned(),
            },
            Panel::Agents {
                title: "Heading θ".to_owned(),
                label: "θ [rad]".to_owned(),
                word: Word::State(2),
            },
            Panel::Metric(0),
        ],
    };
    Ok(Box::new(UnicycleKind {
        agents,
        plant,
        law,
        layout,
    }))
}

/// The wire layout: `(x, y, θ)` (position in the plane, heading).
pub const SCHEMA: MessageSchema = MessageSchema {
    kind: TAG,
    version: 1,
    len: 3,
    check: any_content,
};

impl Kind for UnicycleKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        "heading consensus".to_owned()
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
        false
    }

    fn core(&self, k: u32, scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        if k >= self.agents.count {
            return Err(SimError::Config(format!("no agent {k}")));
        }
        let p = self.agents.position.of(scenario.seed, k, 2);
        let c = |i: usize| p.get(i).copied().unwrap_or(0.0);
        let state = (
            Vector2::new(c(0), c(1)),
            Circle(self.agents.heading.of(scenario.seed, k)).normalize_angle(),
        );
        Ok(Box::new(Vehicle::new(
            Arc::new(UnicycleModel),
            self.plant,
            Arc::new(self.law),
            (),
            Disturbance::None,
            state,
            (),
            0.0,
            4,
        )))
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        Box::new(UnicycleObserver { law: self.law })
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        let half = 0.5 * c(2);
        Pose {
            translation: [c(0), c(1), 0.0],
            rotation: [half.cos(), 0.0, 0.0, half.sin()],
        }
    }

    /// Positions within 10 times the reach of a vehicle at constant speed `U` over the
    /// run, `|x| ≤ 10 (1 m + extent + U T)`, and a step-to-step move of at most 10 times
    /// `U h` per step (a unicycle moves exactly `U h`). The heading is not bounded.
    fn envelope(&self, scenario: &Scenario) -> Envelope {
        let speed = self.agents.speed;
        let reach = 1.0 + self.agents.position.extent() + speed * scenario.duration;
        let position = WordBound {
            max_abs: 10.0 * reach,
            max_step_change: 10.0 * speed * scenario.step,
        };
        Envelope {
            words: vec![position, position, WordBound::ANY],
        }
    }
}

/// `Circle::normalize` under a name that does not need the trait in scope.
trait NormalizeAngle {
    fn normalize_angle(self) -> Self;
}

impl NormalizeAngle for Circle<f64> {
    fn normalize_angle(self) -> Self {
        formation_law::Manifold::normalize(&self)
    }
}

#[derive(Debug)]
struct UnicycleModel;

impl Model for UnicycleModel {
    type Plant = Unicycle<f64>;
    type Law = HeadingConsensus<f64>;
    type Source = ();

    #[inline]
    fn measure(&self, _t: f64, x: &UnicycleState<f64>) -> UnicycleState<f64> {
        *x
    }

    #[inline]
    fn input(&self, _source: &mut (), _t: f64) {}

    #[inline]
    fn actuate(&self, _t: f64, omega: &f64, _disturbance: &Vector3<f64>) -> f64 {
        *omega
    }

    fn schema(&self) -> MessageSchema {
        SCHEMA
    }

    fn encode(&self, law: &Self::Law, _t: f64, x: &UnicycleState<f64>, e: &(), words: &mut [f64]) {
        let (p, theta) = law.broadcast(x, e);
        for (w, c) in words.iter_mut().zip([p.x, p.y, theta.0]) {
            *w = c;
        }
    }

    fn decode(&self, words: &[f64]) -> UnicycleState<f64> {
        let w = |i: usize| words.get(i).copied().unwrap_or(0.0);
        (Vector2::new(w(0), w(1)), Circle(w(2)))
    }

    fn state_words(&self, _t: f64, (p, theta): &UnicycleState<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(&[p.x, p.y, theta.0]);
    }

    fn command_words(&self, omega: &f64, out: &mut Vec<f64>) {
        out.push(*omega);
    }

    fn action_len(&self) -> Option<usize> {
        Some(1)
    }

    fn command_from_words(&self, words: &[f64]) -> Option<f64> {
        crate::kinds::vehicle::scalar_of(words)
    }

    fn estimate_words(&self, _e: &(), _out: &mut Vec<f64>) {}
}

#[derive(Debug)]
struct UnicycleObserver {
    law: HeadingConsensus<f64>,
}

impl NetworkObserver for UnicycleObserver {
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let present = Present::new(graph, samples);
        let states: Vec<UnicycleState<f64>> = samples
            .iter()
            .map(|s| {
                let c = |i: usize| s.state.get(i).copied().unwrap_or(0.0);
                (Vector2::new(c(0), c(1)), Circle(c(2)))
            })
            .collect();
        let mut sums = 0.0;
        for (s, x) in samples.iter().zip(&states) {
            let heard = present
                .neighbours(s.agent)
                .filter_map(|(w, j)| states.get(j).map(|p| (w, p)));
            self.law.accumulate(&mut sums, x, heard);
        }
        let f = self.law.figures(&sums);
        out.clear();
        out.extend_from_slice(&[f.disagreement, f.lyapunov]);
    }
}
