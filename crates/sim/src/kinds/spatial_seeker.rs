//! The kind `spatial_seeker`: constant-speed vehicles in space seeking the extremum of
//! a field together (the 3-D runs of Fig. 4.14–4.15), by the cooperative extremum
//! seeking of (4.118)–(4.120) with two heading dithers at distinct frequencies
//! ([`SpatialSourceSeeking`]).
//!
//! The vehicle ([`SpatialVehicle`]) is the kinematics of a curve in its natural
//! (rotation-minimizing) frame at the constant speed `U`: `ṙ = U x`, `ẋ = u y + v z`,
//! `ẏ = −u x`, `ż = −v x`, steered by the turning rates `(u, v)` (the thesis points the
//! 3-D vehicle at equations that are not vehicle equations; see
//! [`formation_extremum::spatial`]).
//!
//! ```toml
//! [agents]
//! kind = "spatial_seeker"
//! count = 3
//! speed = 0.1                        # U [m/s]
//! position = { kind = "given", values = [[-1.0, -1.0, 0.0], [-0.3, -1.5, 0.3], [0.4, -2.0, 0.6]] }
//! attitude = { kind = "identity" }   # the attitudes of the rigid-body kinds; x is the heading
//! blind = []                         # agents without a field sensor (default none)
//!
//! [field]                            # in space: 3 coordinates
//! kind = "quadratic"
//! value = 1.0
//! centre = [1.0, 1.0, 1.0]
//! hessian = [[-2.0, 0.0, 0.0], [0.0, -2.4, 0.0], [0.0, 0.0, -2.0]]
//!
//! [law]
//! kind = "source_seeking"
//! amplitude = [1.0, 1.0]             # a₁, a₂ [rad] of the dithers on u and v
//! frequency = [60.0, 73.0]           # ω₁ ≠ ω₂ [rad/s]
//! steering = 20.0                    # c
//! sensor_offset = 0.1                # q [m] ahead along the heading
//! filter = { kind = "high_pass", cutoff = 1.0 }
//! formation = { kind = "distance", weight = 5.0, distance = 1.0 }
//! ```
//! The remaining keys of `[law]` (`damping`, `cost_point`, `goal`, `turn_limit`) are
//! those of the `unicycle_seeker` kind.
//!
//! Words: state `x, y, z` \[m\], `q_w, q_x, q_y, q_z` (the attitude); command `u, v`
//! \[rad/s\]; estimates `w_field`, `w_formation`. The wire message is the formation point
//! and the field innovation. Metrics: those of `unicycle_seeker`. The figure shows the
//! paths in the `(x, y)` and `(x, z)` planes over slices of the field through its
//! extremum.

use std::sync::Arc;

use formation_extremum::Goal;
use formation_extremum::sensing::Sensed;
use formation_extremum::spatial::{SpatialSourceSeeking, SpatialState, SpatialVehicle};
use formation_extremum::unicycle::SeekingMessage;
use formation_law::{AgentLaw, Neighbor};
use formation_so3::nalgebra::{UnitQuaternion, Vector2, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::attitude::AttitudeSpec;
use super::field::{FieldSpec, SimField};
use super::points::PositionSpec;
use super::seeking::{
    CooperativeObserver, CostPointSpec, FilterSpec, FormationSpec, GoalSpec, backdrop,
    cooperative_metrics, graph_of, names, validate_indices,
};
use super::vehicle::{Model, Vehicle};
use super::{Context, Kind, KindEntry, Layout, MessageSchema, NetworkObserver, Panel, Pose, Word};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::kinds::disturbance::Disturbance;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "spatial_seeker",
    keys: &["agents", "field", "law"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 10;

/// The wire layout: the formation point `r − o` (3 words) and the field innovation `ξ`.
pub const SCHEMA: MessageSchema = MessageSchema {
    kind: TAG,
    version: 1,
    len: 4,
    check: super::any_content,
};

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
struct Spec {
    agents: Agents,
    field: FieldSpec,
    law: Law,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Agents {
    SpatialSeeker(SpatialAgents),
}

/// A group of seeking vehicles in space (`[agents]`, `kind = "spatial_seeker"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SpatialAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// The speed `U > 0` \[m/s\].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub speed: f64,
    /// Initial positions \[m\].
    pub position: PositionSpec,
    /// Initial attitudes (body `x` the heading).
    #[serde(default)]
    pub attitude: AttitudeSpec,
    /// The agents without a field sensor.
    #[serde(default)]
    pub blind: Vec<u32>,
}

/// The law section (`[law]`, `kind = "source_seeking"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Law {
    /// Cooperative source seeking with two heading dithers.
    SourceSeeking(SpatialSeekingSpec),
}

/// The gains of [`SpatialSourceSeeking`].
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SpatialSeekingSpec {
    /// The dithers' amplitudes `a₁, a₂ > 0` \[rad\].
    pub amplitude: [f64; 2],
    /// Their frequencies `ω₁ ≠ ω₂` \[rad/s\].
    pub frequency: [f64; 2],
    /// The steering gain `c > 0`.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub steering: f64,
    /// The damping gain `d ≥ 0`.
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub damping: f64,
    /// The sensor's offset `q ≥ 0` \[m\].
    #[serde(default)]
    #[schemars(range(min = 0))]
    pub sensor_offset: f64,
    /// The signal filter.
    pub filter: FilterSpec,
    /// The formation cost.
    #[serde(default)]
    pub formation: FormationSpec,
    /// Where the formation cost is evaluated.
    #[serde(default)]
    pub cost_point: CostPointSpec,
    /// Maximize or minimize.
    #[serde(default)]
    pub goal: GoalSpec,
    /// `|u|, |v| ≤ turn_limit` \[rad/s\].
    #[serde(default)]
    pub turn_limit: Option<f64>,
}

impl SpatialSeekingSpec {
    /// Agent `k`'s law (`blind`: without a sensor).
    ///
    /// # Errors
    /// The core's message naming the first bad parameter.
    pub fn law(&self, k: u32, blind: bool) -> Result<SpatialSourceSeeking<f64>, String> {
        let high_pass = match self.filter {
            FilterSpec::HighPass { cutoff } => cutoff,
            FilterSpec::Derivative { .. } => 1.0,
        };
        let mut b =
            SpatialSourceSeeking::builder(self.amplitude, self.frequency, self.steering, high_pass)
                .damping(self.damping)
                .sensor_offset(self.sensor_offset)
                .goal(self.goal.into())
                .formation(self.formation.for_agent::<3>(k))
                .cost_point(self.cost_point.into());
        if let FilterSpec::Derivative { bandwidth } = self.filter {
            b = b.derivative(bandwidth);
        }
        if blind {
            b = b.blind();
        }
        if let Some(l) = self.turn_limit {
            b = b.turn_limit(l);
        }
        b.build().map_err(|e| e.to_string())
    }
}

type Agent = Sensed<SpatialSourceSeeking<f64>, SimField<3>, 3>;

#[derive(Debug)]
struct SpatialKind {
    agents: SpatialAgents,
    plant: SpatialVehicle<f64>,
    laws: Vec<Agent>,
    formation: FormationSpec,
    goal: Goal,
    layout: Layout,
}

fn law_key(message: &str) -> String {
    if message.starts_with("both heading dithers") {
        return "law.frequency".to_owned();
    }
    let name = message.split(' ').next().unwrap_or("");
    let key = match name {
        "high_pass" => "filter.cutoff",
        "bandwidth" => "filter.bandwidth",
        "formation_weight" => "formation.weight",
        "formation_distance" => "formation.distance",
        "formation_offset" => "formation.offsets",
        other => other,
    };
    format!("law.{key}")
}

fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::SpatialSeeker(agents) = spec.agents;
    let Law::SourceSeeking(gains) = spec.law;
    let mut v = Problems::default();
    if agents.count == 0 {
        v.push("agents.count", 0, "at least 1 agent");
    }
    agents
        .position
        .validate(&mut v, "agents.position", agents.count, 3);
    agents.attitude.validate(&mut v, agents.count);
    validate_indices(&mut v, "agents.blind", &agents.blind, agents.count);
    let plant = SpatialVehicle::try_new(agents.speed);
    if let Err(e) = &plant {
        v.push("agents.speed", agents.speed, e.to_string());
    }
    gains.formation.validate(&mut v, agents.count, 3);
    let field = spec.field.build::<3>("field");
    if let Err((key, value, expected)) = &field {
        v.push(key, value, expected.clone());
    }
    if let Err(e) = gains.law(0, false) {
        v.push(&law_key(&e), "…", e);
    }
    v.finish()?;
    let (Ok(plant), Ok(field)) = (plant, field) else {
        return Err(ScenarioError::invalid("agents", "…", "valid parameters"));
    };
    let mut laws = Vec::new();
    for k in 0..agents.count {
        let law = gains
            .law(k, agents.blind.contains(&k))
            .map_err(|e| ScenarioError::invalid(&law_key(&e), "…", e))?;
        laws.push(Sensed::new(law, field.clone()));
    }
    let goal: Goal = gains.goal.into();
    let coordinate = |i: usize, name: &str| Panel::Agents {
        title: format!("Position {name}"),
        label: format!("{name} [m]"),
        word: Word::State(i),
    };
    let plane = |title: &str, y: usize| Panel::Map {
        title: title.to_owned(),
        x: Word::State(0),
        y: Word::State(y),
        labels: [
            "x [m]".to_owned(),
            format!("{} [m]", if y == 1 { "y" } else { "z" }),
        ],
        backdrop: Some(backdrop(&field, goal, [0, y])),
    };
    let mut panels = vec![
        plane("Paths over the field, (x, y) at the source's z", 1),
        plane(
            "Paths over the field, (x, z) at the source's y (side view)",
            2,
        ),
        coordinate(0, "x"),
        coordinate(1, "y"),
        coordinate(2, "z"),
        Panel::Metric(0),
    ];
    if agents.count > 1 {
        panels.push(Panel::Metric(2));
    }
    let layout = Layout {
        state: names(&["x", "y", "z", "q_w", "q_x", "q_y", "q_z"]),
        command: names(&["u", "v"]),
        estimates: names(&["w_field", "w_formation"]),
        metrics: cooperative_metrics(),
        panels,
    };
    Ok(Box::new(SpatialKind {
        agents,
        plant,
        laws,
        formation: gains.formation,
        goal,
        layout,
    }))
}

impl SpatialKind {
    fn start(&self, seed: u64, k: u32) -> SpatialState<f64> {
        let p = self.agents.position.of(seed, k, 3);
        let c = |i: usize| p.get(i).copied().unwrap_or(0.0);
        let q = self.agents.attitude.of(seed, k).quaternion();
        (
            Vector3::new(c(0), c(1), c(2)),
            UnitQuaternion::new_normalize(q),
        )
    }
}

impl Kind for SpatialKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        "cooperative source seeking in space (4.118)-(4.120), two dithers".to_owned()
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
        let Some(agent) = self.laws.get(k as usize) else {
            return Err(SimError::Config(format!("no agent {k}")));
        };
        let graph = graph_of(scenario)?;
        let heard: Vec<Neighbor<f64, SeekingMessage<f64, 3>>> = graph
            .neighbors(k as usize)
            .iter()
            .map(|l| Neighbor {
                weight: l.weight,
                message: SeekingMessage {
                    point: self.start(scenario.seed, l.agent).0
                        - self.formation.offset::<3>(l.agent),
                    innovation: 0.0,
                },
            })
            .collect();
        let state = self.start(scenario.seed, k);
        let estimate = agent
            .law
            .initial_estimate(&state, agent.reading(&state), &heard);
        Ok(Box::new(Vehicle::new(
            Arc::new(SpatialModel),
            self.plant,
            Arc::new(agent.clone()),
            (),
            Disturbance::None,
            state,
            estimate,
            Vector2::zeros(),
            heard.len(),
        )))
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        let field = self
            .laws
            .first()
            .map_or_else(|| SimField::Sum(Arc::from(Vec::new())), |a| a.field.clone());
        Box::new(CooperativeObserver::new(
            self.laws.iter().map(|a| a.law).collect(),
            field,
            self.formation.clone(),
            self.goal,
        ))
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        Pose {
            translation: [c(0), c(1), c(2)],
            rotation: [c(3), c(4), c(5), c(6)],
        }
    }
}

#[derive(Debug)]
struct SpatialModel;

impl Model for SpatialModel {
    type Plant = SpatialVehicle<f64>;
    type Law = Agent;
    type Source = ();

    #[inline]
    fn measure(&self, _t: f64, x: &SpatialState<f64>) -> SpatialState<f64> {
        *x
    }

    #[inline]
    fn input(&self, _source: &mut (), _t: f64) {}

    #[inline]
    fn actuate(&self, _t: f64, turn: &Vector2<f64>, _disturbance: &Vector3<f64>) -> Vector2<f64> {
        *turn
    }

    fn schema(&self) -> MessageSchema {
        SCHEMA
    }

    fn encode(
        &self,
        law: &Agent,
        _t: f64,
        x: &SpatialState<f64>,
        e: &<Agent as AgentLaw<f64>>::Estimate,
        words: &mut [f64],
    ) {
        let m = law.broadcast(x, e);
        for (w, c) in words
            .iter_mut()
            .zip([m.point.x, m.point.y, m.point.z, m.innovation])
        {
            *w = c;
        }
    }

    fn decode(&self, words: &[f64]) -> SeekingMessage<f64, 3> {
        let w = |i: usize| words.get(i).copied().unwrap_or(0.0);
        SeekingMessage {
            point: Vector3::new(w(0), w(1), w(2)),
            innovation: w(3),
        }
    }

    fn state_words(&self, _t: f64, (p, q): &SpatialState<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(&[p.x, p.y, p.z, q.w, q.i, q.j, q.k]);
    }

    fn command_words(&self, turn: &Vector2<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(turn.as_slice());
    }

    fn estimate_words(&self, e: &<Agent as AgentLaw<f64>>::Estimate, out: &mut Vec<f64>) {
        out.extend_from_slice(&[e.field, e.formation]);
    }
}
