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

use formation_extremum::sensing::Sensed;
use formation_extremum::spatial::{SpatialSourceSeeking, SpatialState, SpatialVehicle};
use formation_extremum::unicycle::SeekingMessage;
use formation_law::AgentLaw;
use formation_so3::nalgebra::{UnitQuaternion, Vector2, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::attitude::AttitudeSpec;
use super::cooperative::{Cooperative, CooperativeSpec, Group};
use super::field::{FieldSpec, SimField};
use super::points::PositionSpec;
use super::seeking::{backdrop, cooperative_metrics, names};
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

/// The gains of [`SpatialSourceSeeking`]: a dither on each turning rate.
pub type SpatialSeekingSpec = CooperativeSpec<[f64; 2]>;

type Agent = Sensed<SpatialSourceSeeking<f64>, SimField<3>, 3>;

#[derive(Debug)]
struct SpatialKind {
    agents: SpatialAgents,
    net: Cooperative<SpatialSourceSeeking<f64>, SpatialVehicle<f64>, 3>,
    layout: Layout,
}

fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::SpatialSeeker(agents) = spec.agents;
    let Law::SourceSeeking(gains) = spec.law;
    let group = Group {
        count: agents.count,
        speed: agents.speed,
        position: &agents.position,
        blind: &agents.blind,
    };
    let attitude = |v: &mut Problems| agents.attitude.validate(v, agents.count);
    let net = Cooperative::parse(
        &group,
        attitude,
        &gains,
        &spec.field,
        SpatialVehicle::try_new(agents.speed),
    )?;
    let (field, goal) = (net.field(), net.goal);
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
        net,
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
        let (agent, heard) = self
            .net
            .first_messages(scenario, k, |j| self.start(scenario.seed, j).0)?;
        let state = self.start(scenario.seed, k);
        let estimate = agent
            .law
            .initial_estimate(&state, agent.reading(&state), &heard);
        Ok(Box::new(Vehicle::new(
            Arc::new(SpatialModel),
            self.net.plant,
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
        self.net.observer()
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
