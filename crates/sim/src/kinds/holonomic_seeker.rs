//! The kind `holonomic_seeker`: points `ṙᵢ = uᵢ` in the plane or in space that seek the
//! extremum of a field, alone or in a network that blends their estimates and splits
//! their dithers across agents, by one of three laws:
//!
//! | `law.kind` | law | estimates |
//! |---|---|---|
//! | `gradient` | perturbation extremum seeking (4.113)–(4.117) ([`GradientSeeker`]) | `θ̂`, the high-pass state, the low-passed gradient |
//! | `newton` | Newton-based extremum seeking (Remark 4.6) ([`NewtonSeeker`]) | `θ̂`, the high-pass state, `Ĥ`, `Γ ≈ Ĥ⁻¹` |
//! | `adaptive` | adaptive localization (4.83)–(4.112) ([`AdaptiveSeeker`]) | the filters `η`, `m`, `V`, the source estimate `r̂` |
//!
//! ```toml
//! [agents]
//! kind = "holonomic_seeker"
//! count = 2
//! dimension = 2                     # 2 or 3 (default 2)
//! position = { kind = "given", values = [[0.0, 0.0], [0.5, 0.5]] }
//! estimate = { kind = "given", values = [[0.0, 0.0], [0.5, 0.5]] }   # θ̂(0) (default: the position)
//!
//! [field]                           # d² to the source (1, −0.5): ‖r − r*‖²
//! kind = "quadratic"
//! centre = [1.0, -0.5]
//! hessian = [[2.0, 0.0], [0.0, 2.0]]
//!
//! [law]
//! kind = "adaptive"
//! adaptation = 200.0                # γ
//! cutoff = 1.0                      # α [rad/s] of the filters s/(s + α)
//! position_gain = [1.0, 1.0]        # K [1/s]
//! measurement = { kind = "squared_distance" }   # or { kind = "isotropic", curvature = -2.0 }
//! consensus = 1.0                   # κ ≥ 0 [1/s]
//! dither = [                        # one per agent (or one for all): x, y, z tones, each optional
//!     { x = { amplitude = 2.0, frequency = 20.0 } },
//!     { y = { amplitude = 2.0, frequency = 20.0 } },
//! ]
//! ```
//! `gradient` takes `gain` (`K > 0`), `goal`, `high_pass`, `low_pass` (cutoffs, optional),
//! `consensus`, `tracking` (`k_p ≥ 0`), `speed_limit` and `dither`; `newton` the same
//! without `low_pass`, with `hessian_cutoff` (`ω_H`), `riccati_rate` (`ω_R`) and
//! `inverse_scale` (`γ₀` of `Γ(0) = ±γ₀ I`, default 1). A tone is
//! `{ waveform, amplitude, frequency, phase }`, the waveform `"sine"` (default),
//! `"cosine"` or `"square"`; an agent that does not dither has `{}`.
//!
//! Words: state `x, y[, z]` \[m\]; command `u_x, u_y[, u_z]` \[m/s\]; the estimates of the
//! table (`theta_x, …` the estimate of the extremum). The wire message is the estimate
//! `θ̂`. Metrics (the observer knows the extremum `θ*`): `estimate_error` =
//! `maxᵢ ‖θ̂ᵢ − θ*‖`, `error_x`, `error_y`[, `error_z`] = `maxᵢ |θ̂ᵢₖ − θ*ₖ|`,
//! `lyapunov` = `½ Σᵢ ‖θ̂ᵢ − θ*‖²` (the laws' certificate), `disagreement` =
//! `Σᵢ Σⱼ aᵢⱼ ‖θ̂ᵢ − θ̂ⱼ‖²`, `distance` = `maxᵢ ‖rᵢ − θ*‖`.

use std::marker::PhantomData;
use std::sync::Arc;

use formation_extremum::adaptive::{AdaptiveEstimate, AdaptiveSeeker};
use formation_extremum::gradient::{GradientEstimate, GradientSeeker};
use formation_extremum::newton::{NewtonEstimate, NewtonSeeker};
use formation_extremum::sensing::{Sensed, SensingLaw};
use formation_extremum::{Estimated, Goal};
use formation_law::{AgentLaw, Certificate, Manifold};
use formation_so3::nalgebra::{SVector, Vector3};

use super::field::SimField;
use super::points::PositionSpec;
use super::seeking::backdrop;

mod spec;

use super::vehicle::{Model, Vehicle};
use super::{
    Context, Kind, KindEntry, Layout, MessageSchema, Metric, NetworkObserver, Panel, Pose, Present,
    Word, any_content,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::kinds::disturbance::Disturbance;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};
use spec::{Agents, Spec, build};
pub use spec::{DitherSpec, HolonomicAgents, HolonomicLaw, Law, MeasurementSpec};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "holonomic_seeker",
    keys: &["agents", "field", "law"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 8;

/// The wire layout in `ℝᴺ`: the estimate `θ̂` (`N` words).
pub const fn schema(dimension: u32) -> MessageSchema {
    MessageSchema {
        kind: TAG,
        version: 1,
        len: dimension,
        check: any_content,
    }
}

/// One agent's law, built, with the field it reads.
#[derive(Clone, Debug)]
enum Built<const N: usize> {
    Gradient(Sensed<GradientSeeker<f64, N>, SimField<N>, N>),
    Newton(Sensed<NewtonSeeker<f64, N>, SimField<N>, N>, f64),
    Adaptive(Sensed<AdaptiveSeeker<f64, N>, SimField<N>, N>),
}

impl<const N: usize> Built<N> {
    fn new(law: HolonomicLaw<N>, field: &SimField<N>) -> Self {
        match law {
            HolonomicLaw::Gradient(l) => Self::Gradient(Sensed::new(l, field.clone())),
            HolonomicLaw::Newton(l, s) => Self::Newton(Sensed::new(l, field.clone()), s),
            HolonomicLaw::Adaptive(l) => Self::Adaptive(Sensed::new(l, field.clone())),
        }
    }
}

impl<const N: usize> Built<N> {
    /// Adds one agent's terms to the law's certificate sums.
    fn accumulate<'a, I>(&self, sums: &mut (f64, f64), own: &'a Estimated<f64, N>, heard: I)
    where
        I: Iterator<Item = (f64, &'a Estimated<f64, N>)> + Clone,
    {
        match self {
            Self::Gradient(a) => a.law.accumulate(sums, own, heard),
            Self::Newton(a, _) => a.law.accumulate(sums, own, heard),
            Self::Adaptive(a) => a.law.accumulate(sums, own, heard),
        }
    }

    /// The certificate's figures from its sums.
    fn figures(&self, sums: &(f64, f64)) -> formation_law::Figures<f64> {
        match self {
            Self::Gradient(a) => a.law.figures(sums),
            Self::Newton(a, _) => a.law.figures(sums),
            Self::Adaptive(a) => a.law.figures(sums),
        }
    }
}

/// An observer of no agents.
#[derive(Debug)]
struct Silent;

impl NetworkObserver for Silent {
    fn observe(&mut self, _graph: &Graph, _samples: &[AgentSample], out: &mut Vec<f64>) {
        out.clear();
    }
}

#[derive(Debug)]
struct HolonomicKind<const N: usize> {
    agents: HolonomicAgents,
    laws: Vec<Built<N>>,
    field: SimField<N>,
    goal: Goal,
    name: &'static str,
    layout: Layout,
}

fn parse(text: &str, context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::HolonomicSeeker(agents) = &spec.agents;
    match agents.dimension {
        2 => parse_in::<2>(spec, context),
        3 => parse_in::<3>(spec, context),
        d => Err(ScenarioError::invalid(
            "agents.dimension",
            d,
            "2 (the plane) or 3 (space)",
        )),
    }
}

fn parse_in<const N: usize>(
    spec: Spec,
    _context: &Context,
) -> Result<Box<dyn Kind>, ScenarioError> {
    let Agents::HolonomicSeeker(agents) = spec.agents;
    let law = spec.law;
    let mut v = Problems::default();
    if agents.count == 0 {
        v.push("agents.count", 0, "at least 1 agent");
    }
    agents
        .position
        .validate(&mut v, "agents.position", agents.count, N);
    if let Some(e) = &agents.estimate {
        e.validate(&mut v, "agents.estimate", agents.count, N);
    }
    let dithers = law.dithers().len();
    if dithers != 1 && dithers != agents.count as usize {
        v.push(
            "law.dither",
            format!("{dithers} entries"),
            format!("one dither per agent ({}), or one for all", agents.count),
        );
    }
    let field = spec.field.build::<N>("field");
    let field = match field {
        Ok(f) => Some(f),
        Err((key, value, expected)) => {
            v.push(&key, value, expected);
            None
        }
    };
    let mut laws = Vec::new();
    if let Some(field) = &field
        && (dithers == 1 || dithers == agents.count as usize)
    {
        for k in 0..agents.count {
            match build::<N>(&law, k) {
                Ok(l) => laws.push(Built::new(l, field)),
                Err((key, e)) => {
                    v.push(&key, "…", e);
                    break;
                }
            }
        }
    }
    v.finish()?;
    let Some(field) = field else {
        return Err(ScenarioError::invalid("field", "…", "a valid field"));
    };
    let goal = law.goal();
    let layout = layout::<N>(&law, &field, goal);
    Ok(Box::new(HolonomicKind {
        agents,
        laws,
        field,
        goal,
        name: law.name(),
        layout,
    }))
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn layout<const N: usize>(law: &Law, field: &SimField<N>, goal: Goal) -> Layout {
    let axes = &AXES[..N];
    let per_axis = |prefix: &str| {
        axes.iter()
            .map(|a| format!("{prefix}_{a}"))
            .collect::<Vec<_>>()
    };
    let matrix = |prefix: &str| {
        axes.iter()
            .flat_map(|a| axes.iter().map(move |b| format!("{prefix}_{a}{b}")))
            .collect::<Vec<_>>()
    };
    let estimates = match law {
        Law::Gradient { .. } => {
            [per_axis("theta"), vec!["y_low".to_owned()], per_axis("g")].concat()
        }
        Law::Newton { .. } => [
            per_axis("theta"),
            vec!["y_low".to_owned()],
            matrix("h"),
            matrix("gamma"),
        ]
        .concat(),
        Law::Adaptive { .. } => [
            vec!["eta_low".to_owned(), "m_low".to_owned()],
            per_axis("v"),
            per_axis("theta"),
        ]
        .concat(),
    };
    let theta = theta_offset::<N>(law);
    let mut metrics = vec![Metric::new(
        "estimate_error",
        "Estimation error maxᵢ‖θ̂ᵢ − θ*‖",
        "[m]",
    )];
    for a in axes {
        metrics.push(Metric::new(
            &format!("error_{a}"),
            &format!("Estimation error in {a}, maxᵢ|θ̂ᵢ − θ*|"),
            "[m]",
        ));
    }
    metrics.extend([
        Metric::new("lyapunov", "V = ½Σ‖θ̂ᵢ − θ*‖²", "V [m²]"),
        Metric::new("disagreement", "Disagreement ΣΣ aᵢⱼ‖θ̂ᵢ − θ̂ⱼ‖²", "[m²]"),
        Metric::new("distance", "Distance to the extremum maxᵢ‖rᵢ − θ*‖", "[m]"),
    ]);
    let mut panels = vec![Panel::Map {
        title: "Paths over the field".to_owned(),
        x: Word::State(0),
        y: Word::State(1),
        labels: ["x [m]".to_owned(), "y [m]".to_owned()],
        backdrop: Some(backdrop(field, goal, [0, 1])),
    }];
    for (k, a) in axes.iter().enumerate() {
        panels.push(Panel::Agents {
            title: format!("Estimate θ̂ in {a}"),
            label: format!("θ̂_{a} [m]"),
            word: Word::Estimate(theta + k),
        });
    }
    panels.push(Panel::Metric(0));
    panels.push(Panel::Metric(N + 1));
    Layout {
        state: axes.iter().map(|a| (*a).to_owned()).collect(),
        command: per_axis("u"),
        estimates,
        metrics,
        panels,
    }
}

/// Where `θ̂` starts among the estimate words.
fn theta_offset<const N: usize>(law: &Law) -> usize {
    match law {
        Law::Gradient { .. } | Law::Newton { .. } => 0,
        Law::Adaptive { .. } => 2 + N,
    }
}

impl<const N: usize> HolonomicKind<N> {
    fn point(spec: &PositionSpec, seed: u64, k: u32) -> SVector<f64, N> {
        let p = spec.of(seed, k, N);
        SVector::from_fn(|i, _| p.get(i).copied().unwrap_or(0.0))
    }

    fn vehicle<L, E>(
        agent: &Sensed<L, SimField<N>, N>,
        position: SVector<f64, N>,
        estimate: E,
        neighbours: usize,
    ) -> Box<dyn AgentCore>
    where
        L: SensingLaw<f64, N, State = SVector<f64, N>, Estimate = E, Message = SVector<f64, N>>
            + AgentLaw<f64, Command = SVector<f64, N>>
            + Clone
            + Send
            + Sync
            + std::fmt::Debug
            + 'static,
        E: EstimateWords + Manifold<f64, Tangent = E> + Send + std::fmt::Debug + 'static,
    {
        Box::new(Vehicle::new(
            Arc::new(HolonomicModel::<L, N>(PhantomData)),
            formation_consensus::linear::SingleIntegrator::<N>,
            Arc::new(agent.clone()),
            (),
            Disturbance::None,
            position,
            estimate,
            SVector::zeros(),
            neighbours,
        ))
    }
}

impl<const N: usize> Kind for HolonomicKind<N> {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        self.name.to_owned()
    }

    fn agent_count(&self) -> u32 {
        self.agents.count
    }

    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn message_schema(&self) -> MessageSchema {
        #[allow(clippy::cast_possible_truncation)]
        schema(N as u32)
    }

    fn needs_connected_graph(&self) -> bool {
        false
    }

    fn core(&self, k: u32, scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        let Some(law) = self.laws.get(k as usize) else {
            return Err(SimError::Config(format!("no agent {k}")));
        };
        let r = Self::point(&self.agents.position, scenario.seed, k);
        let theta = self
            .agents
            .estimate
            .as_ref()
            .map_or(r, |e| Self::point(e, scenario.seed, k));
        let neighbours = scenario
            .graph()
            .map_or(0, |g| g.neighbors(k as usize).len());
        let reading = |a: &dyn Fn(&SVector<f64, N>) -> f64| a(&r);
        Ok(match law {
            Built::Gradient(a) => {
                let y = reading(&|p| a.reading(p));
                Self::vehicle(a, r, a.law.initial_estimate(&r, y, &theta), neighbours)
            }
            Built::Newton(a, scale) => {
                let y = reading(&|p| a.reading(p));
                let e = a.law.initial_estimate(&r, y, &theta, *scale);
                Self::vehicle(a, r, e, neighbours)
            }
            Built::Adaptive(a) => {
                let y = reading(&|p| a.reading(p));
                Self::vehicle(a, r, a.law.initial_estimate(&r, y, &theta), neighbours)
            }
        })
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        let theta = self
            .layout
            .estimates
            .iter()
            .position(|n| n == "theta_x")
            .unwrap_or(0);
        match self.laws.first() {
            Some(law) => Box::new(HolonomicObserver::<N> {
                law: law.clone(),
                source: self.field.extremum(self.goal).0,
                theta,
            }),
            None => Box::new(Silent),
        }
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        Pose {
            translation: [c(0), c(1), if N > 2 { c(2) } else { 0.0 }],
            rotation: [1.0, 0.0, 0.0, 0.0],
        }
    }
}

/// How a law's estimates are written as words.
trait EstimateWords {
    fn words(&self, out: &mut Vec<f64>);
}

impl<const N: usize> EstimateWords for GradientEstimate<f64, N> {
    fn words(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.parameter.as_slice());
        out.push(self.measurement);
        out.extend_from_slice(self.gradient.as_slice());
    }
}

impl<const N: usize> EstimateWords for NewtonEstimate<f64, N> {
    fn words(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(self.parameter.as_slice());
        out.push(self.measurement);
        // row by row (the matrices are symmetric, so the order is moot)
        out.extend(self.hessian.transpose().iter());
        out.extend(self.inverse.transpose().iter());
    }
}

impl<const N: usize> EstimateWords for AdaptiveEstimate<f64, N> {
    fn words(&self, out: &mut Vec<f64>) {
        out.push(self.measurement);
        out.push(self.norm);
        out.extend_from_slice(self.position.as_slice());
        out.extend_from_slice(self.source.as_slice());
    }
}

/// The glue of a holonomic seeker: the single integrator driven by the law's velocity.
struct HolonomicModel<L, const N: usize>(PhantomData<fn() -> L>);

impl<L, const N: usize> std::fmt::Debug for HolonomicModel<L, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("HolonomicModel")
    }
}

impl<L, const N: usize> Model for HolonomicModel<L, N>
where
    L: SensingLaw<f64, N, State = SVector<f64, N>, Message = SVector<f64, N>>
        + AgentLaw<f64, Command = SVector<f64, N>>
        + Send
        + Sync
        + std::fmt::Debug
        + 'static,
    L::Estimate: EstimateWords,
{
    type Plant = formation_consensus::linear::SingleIntegrator<N>;
    type Law = Sensed<L, SimField<N>, N>;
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
        _disturbance: &Vector3<f64>,
    ) -> SVector<f64, N> {
        *u
    }

    fn schema(&self) -> MessageSchema {
        #[allow(clippy::cast_possible_truncation)]
        schema(N as u32)
    }

    fn encode(
        &self,
        law: &Self::Law,
        _t: f64,
        x: &SVector<f64, N>,
        e: &L::Estimate,
        words: &mut [f64],
    ) {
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
        out.extend_from_slice(u.as_slice());
    }

    fn estimate_words(&self, e: &L::Estimate, out: &mut Vec<f64>) {
        e.words(out);
    }
}

#[derive(Debug)]
struct HolonomicObserver<const N: usize> {
    /// Agent 0's law, for its certificate (the same for every agent).
    law: Built<N>,
    source: SVector<f64, N>,
    /// Where `θ̂` starts among the estimate words.
    theta: usize,
}

impl<const N: usize> NetworkObserver for HolonomicObserver<N> {
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let present = Present::new(graph, samples);
        let word = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        let views: Vec<Estimated<f64, N>> = samples
            .iter()
            .map(|s| Estimated {
                estimate: SVector::from_fn(|i, _| word(&s.estimates, self.theta + i)),
                source: self.source,
            })
            .collect();
        // The laws' certificate: V = ½ Σ‖θ̂ᵢ − θ*‖² and the estimates' disagreement.
        let mut sums = (0.0, 0.0);
        for (s, view) in samples.iter().zip(&views) {
            let heard = present
                .neighbours(s.agent)
                .filter_map(|(w, j)| views.get(j).map(|v| (w, v)));
            self.law.accumulate(&mut sums, view, heard);
        }
        let figures = self.law.figures(&sums);
        let mut axis_error = [0.0_f64; N];
        let mut error: f64 = 0.0;
        for v in &views {
            let d = v.estimate - v.source;
            error = error.max(d.norm());
            for (a, c) in axis_error.iter_mut().zip(d.iter()) {
                *a = a.max(c.abs());
            }
        }
        let distance = samples
            .iter()
            .map(|s| (SVector::<f64, N>::from_fn(|i, _| word(&s.state, i)) - self.source).norm())
            .fold(0.0, f64::max);
        out.clear();
        out.push(error);
        out.extend_from_slice(&axis_error);
        out.extend_from_slice(&[figures.lyapunov, figures.disagreement, distance]);
    }
}
