//! The kind `lagrangian`: agents `M(r) r̈ + C(r, ṙ) ṙ = f + ω` (5.37) in ℝ³ under the
//! two-time-scale formation laws of Chapter 5.2: the balanced-graph law (5.76)
//! ([`BalancedFormation`]) or the centre-and-offset law (5.65) of the complete graph
//! ([`CentreFormation`]).
//!
//! ```toml
//! [agents]
//! kind = "lagrangian"
//! count = 6
//! position = { kind = "uniform_box", min = [0.0, 0.0, 0.0], max = [30.0, 30.0, 30.0] }
//! inertia = { kind = "periodic", mass = 1.0, variation = 0.2, damping = 0.1 }
//!
//! [law]
//! kind = "balanced_formation"     # or "centre_formation" (complete graph)
//! k1 = 1.0
//! k2 = 1.0
//! k3 = 0.3
//! k4 = 0.3
//! epsilon = 0.1
//! hold = "first_order"           # or "zero_order" (default)
//! offsets = [[1.0, 1.0, 3.0], [5.0, 1.0, 3.0], [5.0, 5.0, 3.0],
//!            [1.0, 5.0, 3.0], [3.0, 3.0, -2.0], [3.0, 3.0, 8.0]]
//!
//! [reference]                     # R_r(t): fixed, line or helix
//! kind = "helix"
//! centre = [15.0, 15.0, 0.0]
//! radius = 10.0
//! rate = 0.1
//! climb = 0.2
//!
//! [disturbance]                   # optional force ω [N]
//! kind = "none"
//! ```
//!
//! The shape (every `rᵢ − dᵢ` equal) forms on the fast time scale, of order `ε`; the
//! centre `x̄ = (1/n) Σᵢ (rᵢ − dᵢ)` tracks `R_r` on the slow one, set by `k₃`, `k₄`.
//! The two decouple exactly for identical constant inertias: the relative forces of
//! (5.76) sum to zero on a balanced graph, and so do the accelerations they cause only
//! when the masses are equal. Under a configuration-dependent `M(r)` the fast phase,
//! with velocities of order `1/ε`, brings Coriolis forces of order `1/ε²` that do not
//! cancel, and the centre's path then depends on `ε` too (the thesis's transformation
//! (5.71)–(5.80) treats `M` as constant).
//!
//! `law.hold` says how the neighbours' messages are used between exchanges:
//! `"zero_order"` (default, as sent) or `"first_order"` (the position extrapolated by
//! the broadcast velocity); see [`hold`] for the lag a zero-order hold leaves behind a
//! moving reference.
//!
//! Words: state `x, y, z` \[m\], `v_x, v_y, v_z` \[m/s\]; command `f_x, f_y, f_z` \[N\];
//! no estimates. The wire message is what the law broadcasts, `(rᵢ − dᵢ, ṙᵢ)` for
//! (5.76), `(rᵢ, ṙᵢ)` for (5.65), and the time it was sent. Metrics: `disagreement` =
//! `Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²` with `xᵢ = rᵢ − dᵢ`, `shape` = the largest `‖xᵢ − xⱼ‖` over
//! the edges, `centre_error` = `‖x̄ − R_r(t)‖`, and `centre_x`, `centre_y`, `centre_z`.
//! The figure draws the paths in space with the desired shape `R_r(T) + dᵢ` at the end
//! of the run (the graph's edges between the offsets).

pub mod hold;
pub mod spec;

use std::marker::PhantomData;
use std::sync::Arc;

use formation_consensus::formation::Reference;
use formation_consensus::formation::balanced::BalancedFormation;
use formation_consensus::formation::centre::CentreFormation;
use formation_consensus::formation::lagrangian::{InertiaModel, LagrangianAgent, LagrangianState};
use formation_law::AgentLaw;
use formation_so3::nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use self::hold::{Held, Hold, Timed};
use self::spec::{FormationGains, FormationLawSpec, Inertia, LagrangianAgents, ReferenceSpec};
use super::disturbance::DisturbanceSpec;
use super::vehicle::{Model, Vehicle};
use super::{
    Context, Kind, KindEntry, Layout, MessageSchema, Metric, NetworkObserver, Panel, Pose, Present,
    Word, any_content,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::sample::AgentSample;
use crate::scenario::{GraphSpec, Problems, Scenario, graph_from_spec};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "lagrangian",
    keys: &["agents", "law", "reference", "disturbance"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 13;

/// The wire layout: the law's broadcast `(x, y, z, v_x, v_y, v_z)` and the time it was
/// sent \[s\].
pub const SCHEMA: MessageSchema = MessageSchema {
    kind: TAG,
    version: 1,
    len: 7,
    check: any_content,
};

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
struct Spec {
    agents: Agents,
    law: FormationLawSpec,
    reference: ReferenceSpec,
    #[serde(default)]
    disturbance: DisturbanceSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum Agents {
    Lagrangian(LagrangianAgents),
}

/// What the kind needs of the common sections: the graph (for the shape drawn in the
/// figure, and the complete graph (5.65) needs) and the seed.
#[derive(Deserialize)]
struct GraphOnly {
    graph: GraphSpec,
    #[serde(default)]
    seed: u64,
}

#[derive(Debug)]
struct LagrangianKind {
    agents: LagrangianAgents,
    inertia: Inertia,
    gains: FormationGains,
    offsets: Vec<Vector3<f64>>,
    hold: Hold,
    reference: ReferenceSpec,
    disturbance: DisturbanceSpec,
    layout: Layout,
}

fn parse(text: &str, context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let common: GraphOnly = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::Lagrangian(agents) = spec.agents;
    let n = agents.count;
    let mut v = Problems::default();
    if n == 0 {
        v.push("agents.count", 0, "at least 1 agent");
    }
    agents.position.validate(&mut v, "agents.position", n, 3);
    if let Some(velocity) = &agents.velocity {
        velocity.validate(&mut v, "agents.velocity", n, 3);
    }
    let inertia = agents.inertia.build(&mut v);
    let gains = spec.law.build(&mut v, n);
    if matches!(spec.law, FormationLawSpec::CentreFormation { .. })
        && !matches!(common.graph, GraphSpec::Complete)
    {
        v.push(
            "graph.kind",
            "not complete",
            "the complete graph for law \"centre_formation\" (each agent needs every other's state)",
        );
    }
    spec.reference.validate(&mut v);
    spec.disturbance.validate(&mut v);
    v.finish()?;
    let (Some(inertia), Some(gains)) = (inertia, gains) else {
        return Err(ScenarioError::invalid("law", "…", "valid parameters"));
    };
    let offsets: Vec<Vector3<f64>> = spec.law.offsets().iter().map(|d| (*d).into()).collect();
    // The desired shape at the end of the run, along the graph's edges.
    #[allow(clippy::cast_precision_loss)]
    let end = spec
        .reference
        .at(context.steps as f64 * context.step)
        .position;
    let shape = graph_from_spec(&common.graph, n as usize, common.seed, "graph.edges")
        .map(|g| {
            g.edges()
                .filter_map(|(i, j, _)| {
                    let (a, b) = (offsets.get(i as usize)?, offsets.get(j as usize)?);
                    Some([(end + a).into(), (end + b).into()])
                })
                .collect()
        })
        .unwrap_or_default();
    let layout = layout(shape);
    Ok(Box::new(LagrangianKind {
        agents,
        inertia,
        gains,
        offsets,
        hold: spec.law.hold(),
        reference: spec.reference,
        disturbance: spec.disturbance,
        layout,
    }))
}

fn layout(shape: Vec<[[f64; 3]; 2]>) -> Layout {
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    Layout {
        state: names(&["x", "y", "z", "v_x", "v_y", "v_z"]),
        command: names(&["f_x", "f_y", "f_z"]),
        estimates: Vec::new(),
        metrics: vec![
            Metric::new(
                "disagreement",
                "Shape disagreement ΣΣ aᵢⱼ‖xᵢ − xⱼ‖², xᵢ = rᵢ − dᵢ",
                "[m²]",
            ),
            Metric::new("shape", "Shape error max over edges ‖xᵢ − xⱼ‖", "[m]"),
            Metric::new("centre_error", "Centre error ‖x̄ − R_r‖", "[m]"),
            Metric::new("centre_x", "Centre x̄₁", "[m]"),
            Metric::new("centre_y", "Centre x̄₂", "[m]"),
            Metric::new("centre_z", "Centre x̄₃", "[m]"),
        ],
        panels: vec![
            Panel::Space {
                title: "Paths in space, the desired shape at the end (dashed)".to_owned(),
                x: Word::State(0),
                y: Word::State(1),
                z: Word::State(2),
                label: "[m]".to_owned(),
                shape,
            },
            Panel::Plane {
                title: "Paths in the (x, y) plane".to_owned(),
                x: Word::State(0),
                y: Word::State(1),
                label: "[m]".to_owned(),
            },
            Panel::Metric(1),
            Panel::Metric(2),
        ],
    }
}

impl Kind for LagrangianKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        match self.gains {
            FormationGains::Balanced(_) => "(5.76)".to_owned(),
            FormationGains::Centre(_) => "(5.65)".to_owned(),
        }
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

    fn core(&self, k: u32, scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        if k >= self.agents.count {
            return Err(SimError::Config(format!("no agent {k}")));
        }
        let point = |p: &[f64]| Vector3::from_iterator(p.iter().copied().chain([0.0; 3]).take(3));
        let r = point(&self.agents.position.of(scenario.seed, k, 3));
        let v = self
            .agents
            .velocity
            .as_ref()
            .map_or_else(Vector3::zeros, |s| point(&s.of(scenario.seed, k, 3)));
        let offset = self.offsets.get(k as usize).copied().unwrap_or_default();
        let start = Start {
            state: (r, v),
            hold: self.hold,
            reference: self.reference,
            disturbance: self.disturbance.for_agent(scenario.seed, k),
        };
        let bad = |e: formation_consensus::formation::FormationError| {
            SimError::Config(format!("agent {k}: {e}"))
        };
        Ok(match (self.inertia, self.gains) {
            (Inertia::Constant(m), FormationGains::Balanced(g)) => {
                start.vehicle(m, BalancedFormation::try_new(g, m, offset).map_err(bad)?)
            }
            (Inertia::Periodic(m), FormationGains::Balanced(g)) => {
                start.vehicle(m, BalancedFormation::try_new(g, m, offset).map_err(bad)?)
            }
            (Inertia::Constant(m), FormationGains::Centre(g)) => {
                start.vehicle(m, CentreFormation::try_new(g, m, offset).map_err(bad)?)
            }
            (Inertia::Periodic(m), FormationGains::Centre(g)) => {
                start.vehicle(m, CentreFormation::try_new(g, m, offset).map_err(bad)?)
            }
        })
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        Box::new(FormationObserver {
            offsets: self.offsets.clone(),
            reference: self.reference,
        })
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        Pose {
            translation: [c(0), c(1), c(2)],
            rotation: [1.0, 0.0, 0.0, 0.0],
        }
    }
}

/// One agent's start: its state, reference and disturbance.
struct Start {
    state: LagrangianState<f64>,
    hold: Hold,
    reference: ReferenceSpec,
    disturbance: super::disturbance::Disturbance,
}

impl Start {
    fn vehicle<I, L>(self, model: I, law: L) -> Box<dyn AgentCore>
    where
        I: InertiaModel<f64> + Copy + Send + Sync + std::fmt::Debug + 'static,
        L: FormationLaw,
    {
        Box::new(Vehicle::new(
            Arc::new(FormationModel::<I, L>(PhantomData)),
            LagrangianAgent { model },
            Arc::new(Held {
                law,
                hold: self.hold,
            }),
            self.reference,
            self.disturbance,
            self.state,
            (),
            Vector3::zeros(),
            8,
        ))
    }
}

/// The formation laws of this kind, as the vehicle sees them.
trait FormationLaw:
    AgentLaw<
        f64,
        State = LagrangianState<f64>,
        Input = Reference<f64>,
        Estimate = (),
        Message = LagrangianState<f64>,
        Command = Vector3<f64>,
    > + Send
    + Sync
    + std::fmt::Debug
    + 'static
{
}

impl<L> FormationLaw for L where
    L: AgentLaw<
            f64,
            State = LagrangianState<f64>,
            Input = Reference<f64>,
            Estimate = (),
            Message = LagrangianState<f64>,
            Command = Vector3<f64>,
        > + Send
        + Sync
        + std::fmt::Debug
        + 'static
{
}

/// The glue of a Lagrangian agent (inertia `I`) and its formation law `L`.
struct FormationModel<I, L>(PhantomData<fn() -> (I, L)>);

impl<I, L> std::fmt::Debug for FormationModel<I, L> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("FormationModel")
    }
}

impl<I, L> Model for FormationModel<I, L>
where
    I: InertiaModel<f64> + Copy + Send + Sync + std::fmt::Debug + 'static,
    L: FormationLaw,
{
    type Plant = LagrangianAgent<I>;
    type Law = Held<L>;
    type Source = ReferenceSpec;

    #[inline]
    fn measure(&self, _t: f64, x: &LagrangianState<f64>) -> LagrangianState<f64> {
        *x
    }

    #[inline]
    fn input(&self, source: &mut ReferenceSpec, t: f64) -> Reference<f64> {
        source.at(t)
    }

    #[inline]
    fn actuate(&self, _t: f64, f: &Vector3<f64>, disturbance: &Vector3<f64>) -> Vector3<f64> {
        f + disturbance
    }

    fn schema(&self) -> MessageSchema {
        SCHEMA
    }

    fn encode(&self, law: &Held<L>, t: f64, x: &LagrangianState<f64>, e: &(), words: &mut [f64]) {
        let ((p, v), _) = law.broadcast(x, e);
        for (w, c) in words.iter_mut().zip(p.iter().chain(v.iter()).chain([&t])) {
            *w = *c;
        }
    }

    fn decode(&self, words: &[f64]) -> Timed {
        let w = |i: usize| words.get(i).copied().unwrap_or(0.0);
        (
            (
                Vector3::new(w(0), w(1), w(2)),
                Vector3::new(w(3), w(4), w(5)),
            ),
            w(6),
        )
    }

    fn state_words(&self, _t: f64, (r, v): &LagrangianState<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(r.as_slice());
        out.extend_from_slice(v.as_slice());
    }

    fn command_words(&self, f: &Vector3<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(f.as_slice());
    }

    fn action_len(&self) -> Option<usize> {
        Some(3)
    }

    fn command_from_words(&self, words: &[f64]) -> Option<Vector3<f64>> {
        crate::kinds::vehicle::vector3_of(words)
    }

    fn estimate_words(&self, _e: &(), _out: &mut Vec<f64>) {}
}

/// The shape and the centre, from the agents' positions and their offsets.
#[derive(Debug)]
struct FormationObserver {
    offsets: Vec<Vector3<f64>>,
    reference: ReferenceSpec,
}

impl NetworkObserver for FormationObserver {
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let present = Present::new(graph, samples);
        let x: Vec<Vector3<f64>> = samples
            .iter()
            .map(|s| {
                let c = |i: usize| s.state.get(i).copied().unwrap_or(f64::NAN);
                let d = self
                    .offsets
                    .get(s.agent as usize)
                    .copied()
                    .unwrap_or_default();
                Vector3::new(c(0), c(1), c(2)) - d
            })
            .collect();
        let (mut disagreement, mut shape) = (0.0, 0.0_f64);
        for (s, xi) in samples.iter().zip(&x) {
            for (w, j) in present.neighbours(s.agent) {
                if let Some(xj) = x.get(j) {
                    let d = (xi - xj).norm();
                    disagreement += w * d * d;
                    shape = shape.max(d);
                }
            }
        }
        #[allow(clippy::cast_precision_loss)]
        let centre = x.iter().sum::<Vector3<f64>>() / (x.len().max(1) as f64);
        let time = samples.first().map_or(0.0, |s| s.time);
        let error = (centre - self.reference.at(time).position).norm();
        out.clear();
        out.extend_from_slice(&[disagreement, shape, error, centre.x, centre.y, centre.z]);
    }
}
