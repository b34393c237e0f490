//! The kind `camouflage`: motion camouflage (Section 4.6), a chaser (agent 0) closing
//! on an evader (agent 1) while keeping the line of sight's direction, in the plane
//! (unicycles (4.130)) or in space (the natural-frame vehicle of
//! [`formation_extremum::spatial`]).
//!
//! ```toml
//! [agents]
//! kind = "camouflage"
//! dimension = 2                     # 2 (unicycles) or 3 (vehicles in space)
//! capture_radius = 0.05             # [m] (default 0.05)
//! chaser = { speed = 0.2, position = [0.0, 0.0], heading = 0.5 }
//! evader = { speed = 0.1, position = [120.0, 90.0], heading = 1.5707963267948966, turn = [{ amplitude = 1.0, frequency = 0.001 }] }
//!
//! [graph]                           # the chaser sees the evader
//! kind = "line"
//!
//! [law]                             # the chaser's law
//! kind = "seeking"                  # extremum seeking on the index (Fig. 4.18, 4.22)
//! amplitude = 0.3                   # a [rad] ([a₁, a₂] in space)
//! frequency = 10.0                  # ω [rad/s] ([ω₁, ω₂], distinct, in space)
//! gain = 60.0                       # k
//! high_pass = 1.0                   # h [rad/s]
//! cost = "index"                    # I = 1 − P² (4.131), or "approach": 1 + P
//! ```
//! In space the vehicles take `attitude = [roll, pitch, yaw]` \[rad\] in place of
//! `heading`, and the evader's `turn` has two entries (its rates `u`, `v`). Each turn
//! entry is `u(t) = bias + amplitude sin(frequency t + phase)` \[rad/s\] (every key
//! defaults to 0): the evader's plan, unknown to the chaser. In the plane the chaser
//! may also run the analytic laws: `kind = "analytic"`, `gain` (`k₁` \[1/m\]) and
//! `robustness = { kind = "none" }`, `{ kind = "sign", gain = k₂, bound = ū }` (4.139)
//! or `{ kind = "smooth", bound = ū, epsilon = ε }` (4.142)–(4.143), knowing the evader's
//! speed.
//!
//! The chaser measures the evader by its broadcast: position, velocity and the time of
//! the message (the previous exchange); between messages it dead-reckons the position
//! along the velocity. Without a message its command is zero (it holds its course).
//!
//! The run ends at capture: after the first step at whose end the chaser is within
//! `capture_radius` of the evader (as it knows it, the broadcast dead-reckoned), it
//! records a `captured` event at that time and the pair carries out one step more,
//! agreed on in their messages (see [`crate::stop`]), whatever the transport; the
//! summary names the event ([`crate::summary::Summary::ended`]).
//!
//! Words: state `x, y, theta` (plane) or `x, y, z, q_w, q_x, q_y, q_z` (space);
//! command `omega` or `u, v` \[rad/s\]; estimates `cost_low` (the seeker's low-passed
//! cost; 0 for the evader; none for the analytic laws). The wire message is
//! `(position, velocity, time)` in ℝ³ (z = 0 in the plane). Metrics: `distance` =
//! `‖r_c − r_e‖`, `index` = `I` (4.131) (0 at capture, 1 without relative motion),
//! `lyapunov` = the chaser's cost (`I`, or `1 + P` for the approach cost and the
//! analytic laws (4.141)), `captured` = 1 from the first instant the distance is below
//! the capture radius on.

mod models;

use formation_extremum::camouflage::{
    CamouflageChaser, CamouflageCost, CamouflageSeeker, Pursuit, Robustness,
    SpatialCamouflageSeeker, SpatialPursuit, Target,
};
use formation_extremum::spatial::{SpatialVehicle, heading as spatial_heading};
use formation_extremum::unicycle::Unicycle;
use formation_law::{Certificate, Circle};
use formation_so3::nalgebra::{UnitQuaternion, Vector2, Vector3};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::seeking::names;
use super::{
    Context, Kind, KindEntry, Layout, MessageSchema, Metric, NetworkObserver, Panel, Pose, Word,
    any_content,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};
use models::{Body, CAPTURED, Planar, Spatial, chaser, evader};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "camouflage",
    keys: &["agents", "law"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 11;

/// The wire layout: position (3), velocity (3), the message's time \[s\].
pub const SCHEMA: MessageSchema = MessageSchema {
    kind: TAG,
    version: 1,
    len: 7,
    check: any_content,
};

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
struct Spec {
    agents: Agents,
    law: Law,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Agents {
    Camouflage(Pair),
}

fn two() -> usize {
    2
}

fn capture() -> f64 {
    0.05
}

/// The chaser and the evader (`[agents]`, `kind = "camouflage"`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Pair {
    /// 2 (the plane) or 3 (space).
    #[serde(default = "two")]
    #[schemars(range(min = 2, max = 3))]
    pub dimension: usize,
    /// The distance counted as capture \[m\].
    #[serde(default = "capture")]
    pub capture_radius: f64,
    /// Agent 0.
    pub chaser: VehicleSpec,
    /// Agent 1.
    pub evader: VehicleSpec,
}

/// One vehicle of the pair.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Its speed \[m/s\].
    pub speed: f64,
    /// Its initial position \[m\].
    pub position: Vec<f64>,
    /// Its initial heading \[rad\] (plane).
    #[serde(default)]
    pub heading: Option<f64>,
    /// Its initial attitude `[roll, pitch, yaw]` \[rad\] (space).
    #[serde(default)]
    pub attitude: Option<[f64; 3]>,
    /// The evader's turning rates (one per rate); none for the chaser.
    #[serde(default)]
    pub turn: Vec<TurnSpec>,
}

/// One turning rate of the evader's plan, `u(t) = bias + amplitude sin(frequency t + phase)`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TurnSpec {
    /// \[rad/s\].
    #[serde(default)]
    pub amplitude: f64,
    /// \[rad/s\].
    #[serde(default)]
    pub frequency: f64,
    /// \[rad\].
    #[serde(default)]
    pub phase: f64,
    /// \[rad/s\].
    #[serde(default)]
    pub bias: f64,
}

impl TurnSpec {
    /// The rate at time `t`.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        self.bias + self.amplitude * (self.frequency * t + self.phase).sin()
    }
}

/// One value, or one per dither (space).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(untagged)]
pub enum OneOrTwo {
    /// One value.
    One(f64),
    /// Two values.
    Two([f64; 2]),
}

/// The chaser's robust term of the analytic laws.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RobustnessSpec {
    /// None.
    None,
    /// The sign term of (4.139).
    Sign {
        /// `k₂ ≥ 1/(1 − ν)`.
        gain: f64,
        /// `ū` \[rad/s\].
        bound: f64,
    },
    /// The smooth term of (4.142)–(4.143).
    Smooth {
        /// `ū` \[rad/s\].
        bound: f64,
        /// `ε` \[1/s\].
        epsilon: f64,
    },
}

/// The chaser's law.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Law {
    /// Extremum seeking on the camouflage cost.
    Seeking {
        /// `a` \[rad\] (`[a₁, a₂]` in space).
        amplitude: OneOrTwo,
        /// `ω` \[rad/s\] (`[ω₁, ω₂]` in space).
        frequency: OneOrTwo,
        /// `k > 0`.
        #[schemars(extend("exclusiveMinimum" = 0))]
        gain: f64,
        /// `h > 0` \[rad/s\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        high_pass: f64,
        /// The cost (default: `index` in the plane, `approach` in space).
        #[serde(default)]
        cost: Option<CostSpec>,
    },
    /// The analytic laws (4.139), (4.142) (plane only).
    Analytic {
        /// `k₁ > 0` \[1/m\].
        #[schemars(extend("exclusiveMinimum" = 0))]
        gain: f64,
        /// The robust term.
        robustness: RobustnessSpec,
    },
}

/// The camouflage cost a seeker descends.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CostSpec {
    /// `I = 1 − P²`.
    Index,
    /// `1 + P`.
    Approach,
}

impl From<CostSpec> for CamouflageCost {
    fn from(c: CostSpec) -> Self {
        match c {
            CostSpec::Index => Self::Index,
            CostSpec::Approach => Self::Approach,
        }
    }
}

/// The chaser's law, built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ChaserLaw {
    /// Extremum seeking in the plane.
    Seeker(CamouflageSeeker<f64>),
    /// The analytic laws (plane).
    Analytic(CamouflageChaser<f64>),
    /// Extremum seeking in space.
    Spatial(SpatialCamouflageSeeker<f64>),
}

impl Law {
    /// The chaser's law in `ℝ^dimension` for the chaser's and the evader's speeds.
    ///
    /// # Errors
    /// The core's message naming the first bad parameter (or the dimension).
    pub fn chaser(
        &self,
        dimension: usize,
        chaser_speed: f64,
        evader_speed: f64,
    ) -> Result<ChaserLaw, String> {
        let vehicle = |speed| VehicleSpec {
            speed,
            position: Vec::new(),
            heading: None,
            attitude: None,
            turn: Vec::new(),
        };
        let pair = Pair {
            dimension,
            capture_radius: capture(),
            chaser: vehicle(chaser_speed),
            evader: vehicle(evader_speed),
        };
        build_law(&pair, self)
    }
}

#[derive(Debug)]
struct CamouflageKind {
    pair: Pair,
    law: ChaserLaw,
    layout: Layout,
}

fn vehicle_problems(v: &mut Problems, path: &str, s: &VehicleSpec, dim: usize, turns: usize) {
    v.positive(
        &format!("{path}.speed"),
        s.speed,
        "a finite speed > 0 in m/s",
    );
    if s.position.len() != dim || !s.position.iter().all(|x| x.is_finite()) {
        v.push(
            &format!("{path}.position"),
            format!("{:?}", s.position),
            format!("{dim} finite coordinates"),
        );
    }
    match (dim, s.heading, s.attitude) {
        (2, _, Some(a)) => v.push(
            &format!("{path}.attitude"),
            format!("{a:?}"),
            "`heading` in the plane",
        ),
        (3, Some(h), _) => v.push(&format!("{path}.heading"), h, "`attitude` in space"),
        (2, Some(h), None) => v.finite(&format!("{path}.heading"), h, "a finite heading in rad"),
        (3, None, Some(a)) => v.finite3(&format!("{path}.attitude"), &a),
        _ => {}
    }
    if s.turn.len() != turns {
        v.push(
            &format!("{path}.turn"),
            format!("{} entries", s.turn.len()),
            if turns == 0 {
                "none for the chaser (its law steers it)".to_owned()
            } else {
                format!("{turns} turning rates in ℝ{dim}")
            },
        );
    }
    for (k, t) in s.turn.iter().enumerate() {
        for (name, x) in [
            ("amplitude", t.amplitude),
            ("frequency", t.frequency),
            ("phase", t.phase),
            ("bias", t.bias),
        ] {
            v.finite(&format!("{path}.turn[{k}].{name}"), x, "a finite number");
        }
    }
}

fn law_key(message: &str) -> String {
    if message.starts_with("both heading dithers") {
        return "law.frequency".to_owned();
    }
    if message.starts_with("evader_speed") {
        return "agents.evader.speed".to_owned();
    }
    if message.starts_with("robust gain") {
        return "law.robustness.gain".to_owned();
    }
    let name = message.split(' ').next().unwrap_or("");
    match name {
        "chaser_speed" => "agents.chaser.speed".to_owned(),
        "robust_gain" => "law.robustness.gain".to_owned(),
        "bound" | "epsilon" => format!("law.robustness.{name}"),
        other => format!("law.{other}"),
    }
}

fn build_law(pair: &Pair, law: &Law) -> Result<ChaserLaw, String> {
    let (vc, ve) = (pair.chaser.speed, pair.evader.speed);
    match (pair.dimension, law) {
        (
            2,
            Law::Seeking {
                amplitude: OneOrTwo::One(a),
                frequency: OneOrTwo::One(w),
                gain,
                high_pass,
                cost,
            },
        ) => CamouflageSeeker::builder(*a, *w, *gain, *high_pass, vc)
            .cost(cost.unwrap_or(CostSpec::Index).into())
            .build()
            .map(ChaserLaw::Seeker)
            .map_err(|e| e.to_string()),
        (
            3,
            Law::Seeking {
                amplitude: OneOrTwo::Two(a),
                frequency: OneOrTwo::Two(w),
                gain,
                high_pass,
                cost,
            },
        ) => SpatialCamouflageSeeker::builder(*a, *w, *gain, *high_pass, vc)
            .cost(cost.unwrap_or(CostSpec::Approach).into())
            .build()
            .map(ChaserLaw::Spatial)
            .map_err(|e| e.to_string()),
        (2, Law::Analytic { gain, robustness }) => {
            let r = match *robustness {
                RobustnessSpec::None => Robustness::None,
                RobustnessSpec::Sign { gain, bound } => Robustness::Sign { gain, bound },
                RobustnessSpec::Smooth { bound, epsilon } => Robustness::Smooth { bound, epsilon },
            };
            CamouflageChaser::try_new(*gain, vc, ve, r)
                .map(ChaserLaw::Analytic)
                .map_err(|e| e.to_string())
        }
        (3, Law::Analytic { .. }) => Err("kind = \"analytic\" is a law of the plane: \
             in space use kind = \"seeking\""
            .to_owned()),
        (d, Law::Seeking { .. }) => Err(format!(
            "amplitude and frequency one value each in the plane, two values each in space (dimension {d})"
        )),
        (d, _) => Err(format!("dimension = {d}, expected 2 or 3")),
    }
}

fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::Camouflage(pair) = spec.agents;
    let mut v = Problems::default();
    let dim = pair.dimension;
    if dim == 2 || dim == 3 {
        vehicle_problems(&mut v, "agents.chaser", &pair.chaser, dim, 0);
        vehicle_problems(&mut v, "agents.evader", &pair.evader, dim, dim - 1);
    } else {
        v.push("agents.dimension", dim, "2 (the plane) or 3 (space)");
    }
    v.positive(
        "agents.capture_radius",
        pair.capture_radius,
        "a finite radius > 0 in m",
    );
    v.finish()?;
    let law = build_law(&pair, &spec.law).map_err(|e| {
        let key = if e.starts_with("amplitude and frequency") {
            "law.amplitude".to_owned()
        } else if e.starts_with("kind = ") {
            "law.kind".to_owned()
        } else {
            law_key(&e)
        };
        ScenarioError::invalid(&key, "…", e)
    })?;
    let layout = layout(dim, &law);
    Ok(Box::new(CamouflageKind { pair, law, layout }))
}

fn layout(dim: usize, law: &ChaserLaw) -> Layout {
    let plane = |title: &str, y: usize| Panel::Map {
        title: title.to_owned(),
        x: Word::State(0),
        y: Word::State(y),
        labels: [
            "x [m]".to_owned(),
            format!("{} [m]", if y == 1 { "y" } else { "z" }),
        ],
        backdrop: None,
    };
    let mut panels = vec![plane("Paths of the chaser (agent 0) and the evader", 1)];
    if dim == 3 {
        panels.push(plane("Paths, side view (x, z)", 2));
    }
    panels.extend([Panel::Metric(0), Panel::Metric(1), Panel::Metric(2)]);
    Layout {
        state: if dim == 3 {
            names(&["x", "y", "z", "q_w", "q_x", "q_y", "q_z"])
        } else {
            names(&["x", "y", "theta"])
        },
        command: if dim == 3 {
            names(&["u", "v"])
        } else {
            names(&["omega"])
        },
        estimates: match law {
            ChaserLaw::Analytic(_) => Vec::new(),
            _ => names(&["cost_low"]),
        },
        metrics: vec![
            Metric::new("distance", "Distance between the agents ‖r_c − r_e‖", "[m]"),
            Metric::new("index", "Camouflage index I = 1 − P² (4.131)", "I"),
            Metric::new("lyapunov", "The chaser's cost", ""),
            Metric::new("captured", "Captured", ""),
        ],
        panels,
    }
}

impl CamouflageKind {
    fn start2(s: &VehicleSpec) -> (Vector2<f64>, Circle<f64>) {
        let c = |i: usize| s.position.get(i).copied().unwrap_or(0.0);
        (
            Vector2::new(c(0), c(1)),
            formation_law::Manifold::normalize(&Circle(s.heading.unwrap_or(0.0))),
        )
    }

    fn start3(s: &VehicleSpec) -> (Vector3<f64>, UnitQuaternion<f64>) {
        let c = |i: usize| s.position.get(i).copied().unwrap_or(0.0);
        let [roll, pitch, yaw] = s.attitude.unwrap_or([0.0; 3]);
        (
            Vector3::new(c(0), c(1), c(2)),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        )
    }
}

impl Kind for CamouflageKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        match self.law {
            ChaserLaw::Seeker(_) => "motion camouflage by extremum seeking (Fig. 4.18)",
            ChaserLaw::Spatial(_) => {
                "motion camouflage by extremum seeking in space, two dithers (Fig. 4.22)"
            }
            ChaserLaw::Analytic(_) => "motion camouflage (4.139)/(4.142)",
        }
        .to_owned()
    }

    fn agent_count(&self) -> u32 {
        2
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

    fn core(&self, k: u32, _scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        let (c, e) = (&self.pair.chaser, &self.pair.evader);
        let turn = |i: usize| e.turn.get(i).copied().unwrap_or_default();
        let planar_evader = Self::start2(e);
        let spatial_evader = Self::start3(e);
        let filters = !matches!(self.law, ChaserLaw::Analytic(_));
        let chase = (c.speed, self.pair.capture_radius);
        let config = |what: &str| SimError::Config(format!("{what}: {}", self.pair.dimension));
        match (k, self.law) {
            (0, ChaserLaw::Seeker(law)) => {
                let own = Self::start2(c);
                let target = Planar::target(&planar_evader, e.speed);
                let filter = law.initial_estimate(&own, &target);
                let plant = Unicycle::try_new(c.speed).map_err(|e| config(&e.to_string()))?;
                Ok(chaser::<Planar, _, 2>(plant, law, chase, own, filter))
            }
            (0, ChaserLaw::Analytic(law)) => {
                let plant = Unicycle::try_new(c.speed).map_err(|e| config(&e.to_string()))?;
                Ok(chaser::<Planar, _, 2>(
                    plant,
                    law,
                    chase,
                    Self::start2(c),
                    (),
                ))
            }
            (0, ChaserLaw::Spatial(law)) => {
                let own = Self::start3(c);
                let target = Spatial::target(&spatial_evader, e.speed);
                let filter = law.initial_estimate(&own, &target);
                let plant = SpatialVehicle::try_new(c.speed).map_err(|e| config(&e.to_string()))?;
                Ok(chaser::<Spatial, _, 3>(plant, law, chase, own, filter))
            }
            (1, ChaserLaw::Spatial(_)) => {
                let plant = SpatialVehicle::try_new(e.speed).map_err(|e| config(&e.to_string()))?;
                Ok(evader::<Spatial, 3>(
                    plant,
                    e.speed,
                    [turn(0), turn(1)],
                    spatial_evader,
                    filters,
                ))
            }
            (1, _) => {
                let plant = Unicycle::try_new(e.speed).map_err(|e| config(&e.to_string()))?;
                Ok(evader::<Planar, 2>(
                    plant,
                    e.speed,
                    [turn(0), TurnSpec::default()],
                    planar_evader,
                    filters,
                ))
            }
            _ => Err(SimError::Config(format!("no agent {k}"))),
        }
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        Box::new(CamouflageObserver {
            law: self.law,
            evader_speed: self.pair.evader.speed,
            capture_radius: self.pair.capture_radius,
            captured: false,
        })
    }

    fn ending(&self) -> Option<&'static str> {
        Some(CAPTURED)
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        if self.pair.dimension == 3 {
            Pose {
                translation: [c(0), c(1), c(2)],
                rotation: [c(3), c(4), c(5), c(6)],
            }
        } else {
            let half = 0.5 * c(2);
            Pose {
                translation: [c(0), c(1), 0.0],
                rotation: [half.cos(), 0.0, 0.0, half.sin()],
            }
        }
    }
}

#[derive(Debug)]
struct CamouflageObserver {
    law: ChaserLaw,
    evader_speed: f64,
    capture_radius: f64,
    captured: bool,
}

fn planar_state(s: &AgentSample) -> (Vector2<f64>, Circle<f64>) {
    let c = |i: usize| s.state.get(i).copied().unwrap_or(f64::NAN);
    (Vector2::new(c(0), c(1)), Circle(c(2)))
}

fn spatial_state(s: &AgentSample) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let c = |i: usize| s.state.get(i).copied().unwrap_or(f64::NAN);
    (
        Vector3::new(c(0), c(1), c(2)),
        UnitQuaternion::new_unchecked(formation_so3::nalgebra::Quaternion::new(
            c(3),
            c(4),
            c(5),
            c(6),
        )),
    )
}

impl NetworkObserver for CamouflageObserver {
    fn observe(&mut self, _graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        out.clear();
        let (Some(c), Some(e)) = (
            samples.iter().find(|s| s.agent == 0),
            samples.iter().find(|s| s.agent == 1),
        ) else {
            out.extend_from_slice(&[
                f64::NAN,
                f64::NAN,
                f64::NAN,
                f64::from(u8::from(self.captured)),
            ]);
            return;
        };
        let mut sums = (0.0, 0.0);
        let (distance, figures) = match self.law {
            ChaserLaw::Seeker(_) | ChaserLaw::Analytic(_) => {
                let (chaser, evader) = (planar_state(c), planar_state(e));
                let target: Target<f64, 2> = Planar::target(&evader, self.evader_speed);
                let view = Pursuit { chaser, target };
                let figures = match self.law {
                    ChaserLaw::Seeker(l) => {
                        l.accumulate(&mut sums, &view, std::iter::empty());
                        l.figures(&sums)
                    }
                    ChaserLaw::Analytic(l) => {
                        l.accumulate(&mut sums, &view, std::iter::empty());
                        l.figures(&sums)
                    }
                    ChaserLaw::Spatial(_) => formation_law::Figures::default(),
                };
                ((chaser.0 - evader.0).norm(), figures)
            }
            ChaserLaw::Spatial(l) => {
                let (chaser, evader) = (spatial_state(c), spatial_state(e));
                let target = Target {
                    position: evader.0,
                    velocity: spatial_heading(&evader.1) * self.evader_speed,
                };
                l.accumulate(
                    &mut sums,
                    &SpatialPursuit { chaser, target },
                    std::iter::empty(),
                );
                ((chaser.0 - evader.0).norm(), l.figures(&sums))
            }
        };
        self.captured |= distance < self.capture_radius;
        out.extend_from_slice(&[
            distance,
            figures.disagreement,
            figures.lyapunov,
            f64::from(u8::from(self.captured)),
        ]);
    }
}
