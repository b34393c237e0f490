//! What the cooperative seeking kinds (`unicycle_seeker` in the plane,
//! `spatial_seeker` in space) share: the gains of their `[law]` table
//! ([`CooperativeSpec`]) and the laws they build, the validation of a group of seekers
//! with its field, the neighbours' first messages and the observer ([`Cooperative`]).
//! The two differ only in the vehicle, its orientation and its dithers (one heading
//! dither in the plane, one per turning rate in space).

use std::fmt::Display;
use std::sync::Arc;

use formation_extremum::Goal;
use formation_extremum::sensing::Sensed;
use formation_extremum::spatial::SpatialSourceSeeking;
use formation_extremum::unicycle::{SeekingMessage, SeekingView, SourceSeeking};
use formation_law::{Certificate, Neighbor};
use formation_so3::nalgebra::SVector;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::NetworkObserver;
use super::field::{FieldSpec, SimField};
use super::points::PositionSpec;
use super::seeking::{
    CooperativeObserver, CostPointSpec, FilterSpec, FormationSpec, GoalSpec, graph_of,
    validate_indices,
};
use crate::error::{ScenarioError, SimError};
use crate::scenario::{Problems, Scenario};

/// The gains of cooperative source seeking (`[law]`, `kind = "source_seeking"`):
/// `D` is one dither parameter, `f64` on a unicycle (its heading dither), `[f64; 2]`
/// in space (a dither on each turning rate).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CooperativeSpec<D> {
    /// The dither's amplitude `a > 0` \[rad\] (`[a₁, a₂]` in space).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub amplitude: D,
    /// Its frequency `ω > 0` \[rad/s\] (`[ω₁, ω₂]`, distinct, in space).
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub frequency: D,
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
    /// `|ω| ≤ turn_limit` (`|u|, |v| ≤ turn_limit` in space) \[rad/s\].
    #[serde(default)]
    pub turn_limit: Option<f64>,
}

/// A `[law]` table that builds each agent's law.
pub trait LawSpec {
    /// The law.
    type Law;

    /// Agent `k`'s law (`blind`: without a sensor).
    ///
    /// # Errors
    /// The core's message naming the first bad parameter.
    fn law(&self, k: u32, blind: bool) -> Result<Self::Law, String>;
}

/// The one builder chain of both cooperative laws (the core has a builder of each).
macro_rules! law_spec {
    ($dither:ty, $law:ident, $n:literal) => {
        impl LawSpec for CooperativeSpec<$dither> {
            type Law = $law<f64>;

            fn law(&self, k: u32, blind: bool) -> Result<$law<f64>, String> {
                let high_pass = match self.filter {
                    FilterSpec::HighPass { cutoff } => cutoff,
                    FilterSpec::Derivative { .. } => 1.0,
                };
                let mut b = $law::builder(self.amplitude, self.frequency, self.steering, high_pass)
                    .damping(self.damping)
                    .sensor_offset(self.sensor_offset)
                    .goal(self.goal.into())
                    .formation(self.formation.for_agent::<$n>(k))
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
    };
}
law_spec!(f64, SourceSeeking, 2);
law_spec!([f64; 2], SpatialSourceSeeking, 3);

/// The key path of a law parameter named in a core error message.
pub fn law_key(message: &str) -> String {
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

/// The keys of a kind's `[agents]` table the seekers share.
#[derive(Clone, Copy, Debug)]
pub struct Group<'a> {
    /// Number of agents.
    pub count: u32,
    /// The speed `U` \[m/s\].
    pub speed: f64,
    /// Initial positions.
    pub position: &'a PositionSpec,
    /// The agents without a field sensor.
    pub blind: &'a [u32],
}

/// A group of cooperative seekers in `ℝᴺ`, validated and built: the vehicle, every
/// agent's law with the field it reads, the formation and the goal.
#[derive(Debug)]
pub struct Cooperative<L, P, const N: usize> {
    /// The vehicle.
    pub plant: P,
    /// Agent `k`'s law and field.
    pub laws: Vec<Sensed<L, SimField<N>, N>>,
    /// The formation cost.
    pub formation: FormationSpec,
    /// Which extremum they seek.
    pub goal: Goal,
}

impl<L, P, const N: usize> Cooperative<L, P, N> {
    /// Validates the group, its field and its gains (every problem found, in the
    /// order of the keys: `agents.count`, `agents.position`, those `orientation`
    /// pushes, `agents.blind`, `agents.speed`, `law.formation`, `field`, the law) and
    /// builds the agents' laws; `plant` is the vehicle built from `agents.speed`.
    ///
    /// # Errors
    /// [`ScenarioError`] with every problem found.
    pub fn parse<D, E: Display>(
        group: &Group<'_>,
        orientation: impl FnOnce(&mut Problems),
        gains: &CooperativeSpec<D>,
        field: &FieldSpec,
        plant: Result<P, E>,
    ) -> Result<Self, ScenarioError>
    where
        CooperativeSpec<D>: LawSpec<Law = L>,
    {
        let mut v = Problems::default();
        if group.count == 0 {
            v.push("agents.count", 0, "at least 1 agent");
        }
        group
            .position
            .validate(&mut v, "agents.position", group.count, N);
        orientation(&mut v);
        validate_indices(&mut v, "agents.blind", group.blind, group.count);
        if let Err(e) = &plant {
            v.push("agents.speed", group.speed, e.to_string());
        }
        gains.formation.validate(&mut v, group.count, N);
        let field = field.build::<N>("field");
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
        for k in 0..group.count {
            let law = gains
                .law(k, group.blind.contains(&k))
                .map_err(|e| ScenarioError::invalid(&law_key(&e), "…", e))?;
            laws.push(Sensed::new(law, field.clone()));
        }
        Ok(Self {
            plant,
            laws,
            formation: gains.formation.clone(),
            goal: gains.goal.into(),
        })
    }

    /// The field the agents read.
    pub fn field(&self) -> SimField<N> {
        self.laws
            .first()
            .map_or_else(|| SimField::Sum(Arc::from(Vec::new())), |a| a.field.clone())
    }

    /// Agent `k`'s law, and the first messages of its neighbours on the scenario's
    /// graph, agent `j` starting at `position(j)`: its formation point, the innovation
    /// zero (the filters start at rest).
    ///
    /// # Errors
    /// [`SimError::Config`] for an unknown agent or a graph that cannot be built.
    #[allow(clippy::type_complexity)]
    pub fn first_messages(
        &self,
        scenario: &Scenario,
        k: u32,
        position: impl Fn(u32) -> SVector<f64, N>,
    ) -> Result<
        (
            &Sensed<L, SimField<N>, N>,
            Vec<Neighbor<f64, SeekingMessage<f64, N>>>,
        ),
        SimError,
    > {
        let Some(agent) = self.laws.get(k as usize) else {
            return Err(SimError::Config(format!("no agent {k}")));
        };
        let graph = graph_of(scenario)?;
        let heard = graph
            .neighbors(k as usize)
            .iter()
            .map(|l| Neighbor {
                weight: l.weight,
                message: SeekingMessage {
                    point: position(l.agent) - self.formation.offset::<N>(l.agent),
                    innovation: 0.0,
                },
            })
            .collect();
        Ok((agent, heard))
    }

    /// The observer of the network.
    pub fn observer(&self) -> Box<dyn NetworkObserver>
    where
        L: Certificate<f64, Agent = SeekingView<f64, N>, Sums = (f64, f64)>
            + Copy
            + Send
            + std::fmt::Debug
            + 'static,
    {
        Box::new(CooperativeObserver::new(
            self.laws.iter().map(|a| a.law).collect(),
            self.field(),
            self.formation.clone(),
            self.goal,
        ))
    }
}
