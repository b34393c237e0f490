//! The kind `unicycle_seeker`: unicycles at constant speed seeking the extremum of a
//! field together, by the cooperative extremum seeking of Section 4.4 (4.118)–(4.120)
//! ([`SourceSeeking`]): a heading dither, a field sensor `q` ahead of the centre, a
//! distributed high-pass filter and a formation cost.
//!
//! ```toml
//! [agents]
//! kind = "unicycle_seeker"
//! count = 2
//! speed = 0.1                        # U [m/s]
//! position = { kind = "given", values = [[-1.5, 0.0], [0.5, -1.5]] }
//! heading = { kind = "given", values = [0.0, 1.5] }
//! blind = [1]                        # agents without a field sensor (default none)
//!
//! [field]                            # see the `field` module
//! kind = "quadratic"
//! value = 1.0
//! centre = [1.0, 1.0]
//! hessian = [[-2.0, 0.0], [0.0, -2.4]]
//!
//! [law]
//! kind = "source_seeking"
//! amplitude = 1.0                    # a [rad] of the heading dither a sin(ωt)
//! frequency = 60.0                   # ω [rad/s]
//! steering = 20.0                    # c
//! damping = 0.0                      # d ≥ 0 (default 0)
//! sensor_offset = 0.1                # q ≥ 0 [m] (default 0)
//! filter = { kind = "high_pass", cutoff = 1.0 }          # or derivative, bandwidth
//! formation = { kind = "distance", weight = 5.0, distance = 1.0 }   # none, distance, offset
//! cost_point = "sensor"              # or "centre"
//! goal = "maximize"                  # or "minimize"
//! # turn_limit = 100.0               # |ω| ≤ limit [rad/s] (default none)
//! ```
//!
//! Words: state `x, y` \[m\], `theta` \[rad\]; command `omega` \[rad/s\]; estimates
//! `w_field`, `w_formation` (the low-passed field reading and formation cost). The wire
//! message is the formation point and the field innovation `(x − oₓ, y − o_y, ξ)`.
//! Metrics (the observer knows the field's extremum `r*`): `distance` =
//! `maxᵢ ‖rᵢ − r*‖`, `centroid_distance` = `‖r̄ − r*‖`, `max_gap` = the longest edge
//! `maxᵢⱼ ‖rᵢ − rⱼ‖`, `disagreement` = the formation error `Σᵢ Σⱼ aᵢⱼ φᵢⱼ`,
//! `lyapunov` = the network cost `Σᵢ |f* − f(rᵢ)| + (β/2) Σᵢ Σⱼ aᵢⱼ φᵢⱼ`, `value` =
//! the mean field value at the centres. A recording draws each vehicle at its centre,
//! heading along `θ`.

use std::sync::Arc;

use formation_extremum::Goal;
use formation_extremum::sensing::Sensed;
use formation_extremum::unicycle::{SeekingMessage, SourceSeeking, Unicycle, UnicycleState};
use formation_law::{AgentLaw, Circle, Manifold};
use formation_so3::nalgebra::{Vector2, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::cooperative::{Cooperative, CooperativeSpec, Group};
use super::field::{FieldSpec, SimField};
use super::points::{HeadingSpec, PositionSpec};
use super::seeking::{backdrop, cooperative_metrics, names};
use super::vehicle::{Model, Vehicle};
use super::{
    Context, Kind, KindEntry, Layout, MessageSchema, NetworkObserver, Panel, Pose, Word,
    any_content,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::kinds::disturbance::Disturbance;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "unicycle_seeker",
    keys: &["agents", "field", "law"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 9;

/// The wire layout: the formation point `(x − oₓ, y − o_y)` and the field innovation `ξ`.
pub const SCHEMA: MessageSchema = MessageSchema {
    kind: TAG,
    version: 1,
    len: 3,
    check: any_content,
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
    UnicycleSeeker(SeekerAgents),
}

/// A group of seeking unicycles (`[agents]`, `kind = "unicycle_seeker"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SeekerAgents {
    /// Number of agents.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub count: u32,
    /// The forward speed `U > 0` \[m/s\].
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub speed: f64,
    /// Initial positions \[m\].
    pub position: PositionSpec,
    /// Initial headings.
    #[serde(default)]
    pub heading: HeadingSpec,
    /// The agents without a field sensor.
    #[serde(default)]
    pub blind: Vec<u32>,
}

/// The law section (`[law]`, `kind = "source_seeking"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Law {
    /// Cooperative source seeking (4.118)–(4.120).
    SourceSeeking(SeekingSpec),
}

/// The gains of [`SourceSeeking`]: one heading dither.
pub type SeekingSpec = CooperativeSpec<f64>;

type Agent = Sensed<SourceSeeking<f64>, SimField<2>, 2>;

#[derive(Debug)]
struct SeekerKind {
    agents: SeekerAgents,
    net: Cooperative<SourceSeeking<f64>, Unicycle<f64>, 2>,
    layout: Layout,
}

fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::UnicycleSeeker(agents) = spec.agents;
    let Law::SourceSeeking(gains) = spec.law;
    let group = Group {
        count: agents.count,
        speed: agents.speed,
        position: &agents.position,
        blind: &agents.blind,
    };
    let heading = |v: &mut Problems| {
        agents.heading.validate(v, "agents.heading", agents.count);
    };
    let net = Cooperative::parse(
        &group,
        heading,
        &gains,
        &spec.field,
        Unicycle::try_new(agents.speed),
    )?;
    let layout = layout(&net.field(), net.goal, agents.count);
    Ok(Box::new(SeekerKind {
        agents,
        net,
        layout,
    }))
}

fn layout(field: &SimField<2>, goal: Goal, count: u32) -> Layout {
    let coordinate = |i: usize, name: &str| Panel::Agents {
        title: format!("Position {name}"),
        label: format!("{name} [m]"),
        word: Word::State(i),
    };
    let mut panels = vec![
        Panel::Map {
            title: "Paths over the field".to_owned(),
            x: Word::State(0),
            y: Word::State(1),
            labels: ["x [m]".to_owned(), "y [m]".to_owned()],
            backdrop: Some(backdrop(field, goal, [0, 1])),
        },
        coordinate(0, "x"),
        coordinate(1, "y"),
        Panel::Metric(0),
    ];
    if count > 1 {
        panels.push(Panel::Metric(2));
    }
    panels.push(Panel::Metric(4));
    Layout {
        state: names(&["x", "y", "theta"]),
        command: names(&["omega"]),
        estimates: names(&["w_field", "w_formation"]),
        metrics: cooperative_metrics(),
        panels,
    }
}

impl Kind for SeekerKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        "cooperative source seeking (4.118)-(4.120)".to_owned()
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
        let start = |j: u32| -> UnicycleState<f64> {
            let p = self.agents.position.of(scenario.seed, j, 2);
            let c = |i: usize| p.get(i).copied().unwrap_or(0.0);
            (
                Vector2::new(c(0), c(1)),
                Manifold::normalize(&Circle(self.agents.heading.of(scenario.seed, j))),
            )
        };
        // The filters start at rest on the first reading and the formation cost with
        // the neighbours' first messages (whose innovations are zero at rest).
        let (agent, heard) = self.net.first_messages(scenario, k, |j| start(j).0)?;
        let state = start(k);
        let estimate = agent
            .law
            .initial_estimate(&state, agent.reading(&state), &heard);
        Ok(Box::new(Vehicle::new(
            Arc::new(SeekerModel),
            self.net.plant,
            Arc::new(agent.clone()),
            (),
            Disturbance::None,
            state,
            estimate,
            0.0,
            heard.len(),
        )))
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        self.net.observer()
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        let half = 0.5 * c(2);
        Pose {
            translation: [c(0), c(1), 0.0],
            rotation: [half.cos(), 0.0, 0.0, half.sin()],
        }
    }
}

#[derive(Debug)]
struct SeekerModel;

impl Model for SeekerModel {
    type Plant = Unicycle<f64>;
    type Law = Agent;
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

    fn encode(
        &self,
        law: &Agent,
        _t: f64,
        x: &UnicycleState<f64>,
        e: &<Agent as AgentLaw<f64>>::Estimate,
        words: &mut [f64],
    ) {
        let m = law.broadcast(x, e);
        for (w, c) in words.iter_mut().zip([m.point.x, m.point.y, m.innovation]) {
            *w = c;
        }
    }

    fn decode(&self, words: &[f64]) -> SeekingMessage<f64, 2> {
        let w = |i: usize| words.get(i).copied().unwrap_or(0.0);
        SeekingMessage {
            point: Vector2::new(w(0), w(1)),
            innovation: w(2),
        }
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

    fn estimate_words(&self, e: &<Agent as AgentLaw<f64>>::Estimate, out: &mut Vec<f64>) {
        out.extend_from_slice(&[e.field, e.formation]);
    }
}
