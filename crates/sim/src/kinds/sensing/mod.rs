//! The kind `sensing`: holonomic sensing agents `θ̇ᵢ = uᵢ` in ℝ² or ℝ³ that measure the
//! quadratic field of a source (4.1), (4.3) and locate it together, each running one of
//! the estimators of Section 4.2 behind its regressor filters (4.10)
//! ([`Filtered`]).
//!
//! ```toml
//! [agents]
//! kind = "sensing"
//! count = 4
//! tracking = 1.0            # k of the path-tracking law u = ṗ(t) + k (p(t) − θ) [1/s]
//!
//! [[agents.motion]]         # one entry per agent: hold, line, circle or orbit
//! kind = "line"             # p(t) = origin + amplitude sin(ωt + phase) d
//! origin = [0.0, 0.0]
//! direction = [1.0, 0.0]
//! amplitude = 1.5
//! omega = 1.0
//!
//! [[agents.motion]]
//! kind = "circle"           # p(t) = centre + radius (cos(ωt + phase) e₁ + sin(ωt + phase) e₂)
//! centre = [2.0, 0.0]
//! radius = 1.0
//! omega = 0.7
//! # …
//!
//! [source]                  # F(θ) = (θ − θ*)ᵀ H (θ − θ*) + c₁
//! position = [1.0, -0.5]    # θ*(0) [m]; its length is the dimension (2 or 3)
//! hessian = [[2.0, 0.5], [0.5, 1.0]]
//! offset = 3.0
//! drift = { kind = "circle", speed = 0.02, omega = 0.05 }   # optional: none, linear, circle
//!
//! [law]
//! kind = "consensus"        # selfish, consensus, normalized, two_time_scale, recorded_data, drifting_source
//! gamma = 20.0
//! parametrization = "full"  # full (4.5)–(4.6), diagonal (4.8), isotropic (4.78)
//! pole = 1.0                # a of the filters s/(s + a) [1/s]
//! # normalized: kappa; two_time_scale: beta, epsilon; recorded_data: rho and
//! # memory = { duration, every } with one [[agents.survey]] path per agent
//! ```
//!
//! | `law.kind` | estimator | message (wire tag) |
//! |---|---|---|
//! | `selfish` | (4.11), each agent alone | `η̂ᵢ` (5), heard by no one |
//! | `consensus` | (4.14) | `η̂ᵢ` (5) |
//! | `normalized` | (4.19), `Γ = γI`, `mᵢ² = 1 + κφᵢᵀφᵢ` | `η̂ᵢ` (5) |
//! | `two_time_scale` | (4.70)–(4.73) | `(zᵢ, νᵢ)` (6) |
//! | `recorded_data` | (4.74)–(4.77), the memory from a survey before the run | `η̂ᵢ` (5) |
//! | `drifting_source` | (4.78)–(4.82): (4.14) on the isotropic field | `η̂ᵢ` (5) |
//!
//! The neighbours' messages take the simulator's message path (zero-order hold, link
//! faults), so a lost message leaves the receiver with the last one it got. The filters
//! start at each agent's first reading, so `zᵢ = φᵢᵀη` holds from `t = 0`.
//!
//! Words: state `x, y[, z]` \[m\]; command `u_x, u_y[, u_z]` \[m/s\]; estimates
//! `eta_<p>` for each parameter `p` of the parametrization (`h11, h12, …, xi1, …`; the
//! two-time-scale estimator's tracked average `xᵢ`, then its local `θ̂ᵢ` as
//! `local_<p>`), then the source the estimate describes, `source_x, …` \[m\], and the
//! upper triangle of its `H`, `hessian_11, hessian_12, …` (NaN while the estimated `H`
//! is singular). Metrics: `lyapunov` (the estimator's certificate: `½Σᵢ‖η̂ᵢ − η‖²`,
//! `Γ⁻¹`-weighted for (4.19), of the tracked averages for (4.70)), `disagreement`
//! `ΣᵢΣⱼaᵢⱼ‖η̂ᵢ − η̂ⱼ‖²`, `error` `maxᵢ‖η̂ᵢ − η‖`, `source_error` `maxᵢ‖θ̂ᵢ* − θ*‖`
//! \[m\], `hessian_error` `maxᵢ‖Ĥᵢ − H‖_F` (both NaN while some agent's estimated `H`
//! is singular) and the source position `source_x, …` (moving with a drift). The
//! recording draws each agent at its position.

mod agent;
mod estimator;
mod field;
mod motion;
mod observer;
mod spec;

use std::fmt::Debug;
use std::marker::PhantomData;
use std::sync::Arc;

use formation_consensus::estimation::{
    ConsensusEstimator, DataMemory, Diagonal, DiscreteFilter, FilterPole, Filtered, Full,
    Isotropic, NormalizedConsensus, Parametrization, RecordedData, SampledRegressor, Selfish,
    TwoTimeScale,
};
use formation_consensus::linear::SingleIntegrator;
use formation_so3::nalgebra::SVector;

pub use spec::{
    DriftSpec, EstimatorKind, LawSpec, MemorySpec, MotionSpec, ParametrizationKind, SensingAgents,
    SourceSpec,
};

use self::agent::{SensingModel, Sensor};
use self::estimator::{Estimator, Named};
use self::field::{SourceField, source_field};
use self::motion::{Motion, Path, motion};
use self::observer::SensingObserver;
use self::spec::{Agents, Spec};
use super::disturbance::Disturbance;
use super::vehicle::Vehicle;
use super::{Context, Kind, KindEntry, Layout, MessageSchema, NetworkObserver, Panel, Pose, Word};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "sensing",
    keys: &["agents", "source", "law"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's wire tag for the estimators that broadcast their estimate `η̂ᵢ`.
pub const TAG: u32 = estimator::ESTIMATE_TAG;

/// The kind's wire tag for the two-time-scale estimator, which broadcasts `(zᵢ, νᵢ)`.
pub const AVERAGE_TAG: u32 = estimator::AVERAGE_TAG;

fn parse(text: &str, context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    use ParametrizationKind as K;
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let drifting = spec.law.kind == EstimatorKind::DriftingSource;
    let q = spec.law.parametrization.unwrap_or(if drifting {
        ParametrizationKind::Isotropic
    } else {
        ParametrizationKind::Full
    });
    match (spec.source.position.len(), q) {
        (2, K::Full) => build::<Full<2>, 2, 5>(&spec, context),
        (3, K::Full) => build::<Full<3>, 3, 9>(&spec, context),
        (2, K::Diagonal) => build::<Diagonal<2>, 2, 4>(&spec, context),
        (3, K::Diagonal) => build::<Diagonal<3>, 3, 6>(&spec, context),
        (2, K::Isotropic) => build::<Isotropic<2>, 2, 2>(&spec, context),
        (3, K::Isotropic) => build::<Isotropic<3>, 3, 3>(&spec, context),
        _ => Err(ScenarioError::invalid(
            "source.position",
            format!("{:?}", spec.source.position),
            "2 or 3 coordinates (the dimension of the run)",
        )),
    }
}

/// The key of the gain a core constructor refused (its error names it first).
fn gain_key(e: &impl std::fmt::Display) -> String {
    let text = e.to_string();
    let name: String = text
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    format!("law.{name}")
}

/// Keys of `[law]` that only some estimators take.
fn check_law_keys(v: &mut Problems, law: &LawSpec) {
    use EstimatorKind as E;
    let only = |v: &mut Problems, key: &str, given: bool, kinds: &[E], name: &str| {
        if given && !kinds.contains(&law.kind) {
            v.push(
                &format!("law.{key}"),
                "given",
                format!("no {key} for law kind {:?} (only for {name})", law.kind),
            );
        }
    };
    only(
        v,
        "kappa",
        law.kappa.is_some(),
        &[E::Normalized],
        "normalized",
    );
    only(
        v,
        "beta",
        law.beta.is_some(),
        &[E::TwoTimeScale],
        "two_time_scale",
    );
    only(
        v,
        "epsilon",
        law.epsilon.is_some(),
        &[E::TwoTimeScale],
        "two_time_scale",
    );
    only(
        v,
        "rho",
        law.rho.is_some(),
        &[E::RecordedData],
        "recorded_data",
    );
    only(
        v,
        "memory",
        law.memory.is_some(),
        &[E::RecordedData],
        "recorded_data",
    );
}

/// What every estimator's kind shares, validated.
struct Parts<Q, const N: usize, const P: usize> {
    count: u32,
    motions: Vec<Motion<N>>,
    field: Arc<SourceField<N>>,
    parametrization: Q,
    pole: FilterPole<f64>,
    initial: SVector<f64, P>,
}

#[allow(clippy::too_many_lines)] // one flat list of checks reads best
fn build<Q, const N: usize, const P: usize>(
    spec: &Spec,
    context: &Context,
) -> Result<Box<dyn Kind>, ScenarioError>
where
    Q: Parametrization<f64, N, P> + Named + Default + Send + Sync + Debug + 'static,
{
    let Agents::Sensing(agents) = &spec.agents;
    let law = &spec.law;
    let mut v = Problems::default();
    if agents.count == 0 {
        v.push("agents.count", 0, "at least 1 agent");
    }
    v.count("agents.motion", agents.motion.len(), agents.count);
    v.non_negative("agents.tracking", agents.tracking, "a gain ≥ 0 in 1/s");
    let motions: Vec<Option<Motion<N>>> = agents
        .motion
        .iter()
        .enumerate()
        .map(|(k, m)| motion::<N>(&mut v, &format!("agents.motion[{k}]"), m, agents.tracking))
        .collect();
    let field = source_field::<N>(&mut v, &spec.source);
    let q = Q::default();
    if let Some(f) = &field
        && let Err(e) = q.parameters(&f.field)
    {
        v.push(
            "source.hessian",
            format!("{:?}", spec.source.hessian),
            format!("{e} (law.parametrization = \"{}\")", Q::NAME),
        );
    }
    if law.kind == EstimatorKind::DriftingSource && Q::NAME != "isotropic" {
        v.push(
            "law.parametrization",
            Q::NAME,
            "\"isotropic\" for the drifting source (4.78), whose H = I",
        );
    }
    let pole = FilterPole::try_new(law.pole);
    if let Err(e) = &pole {
        v.push("law.pole", law.pole, e.to_string());
    }
    let initial = match &law.initial {
        None => Some(SVector::zeros()),
        Some(x) => motion::point::<P>(&mut v, "law.initial", x),
    };
    check_law_keys(&mut v, law);
    if !agents.survey.is_empty() && law.kind != EstimatorKind::RecordedData {
        v.push(
            "agents.survey",
            "given",
            "no survey paths unless law.kind = \"recorded_data\"",
        );
    }
    let (Some(field), Ok(pole), Some(initial)) = (field, pole, initial) else {
        v.finish()?;
        return Err(ScenarioError::invalid("source", "…", "a valid field"));
    };
    let parts = Parts {
        count: agents.count,
        motions: motions.into_iter().flatten().collect(),
        field: Arc::new(field),
        parametrization: q,
        pole,
        initial,
    };
    let gamma = law.gamma;
    let required = |v: &mut Problems, key: &str, x: Option<f64>| {
        if x.is_none() {
            v.push(
                &format!("law.{key}"),
                "missing",
                format!("law kind {:?} needs {key}", law.kind),
            );
        }
        x.unwrap_or(f64::NAN)
    };
    match law.kind {
        EstimatorKind::Selfish => {
            finish(v, parts, Selfish::try_new(gamma), false, "(4.11) selfish")
        }
        EstimatorKind::Consensus => finish(
            v,
            parts,
            ConsensusEstimator::try_new(gamma),
            true,
            "(4.14) consensus",
        ),
        EstimatorKind::DriftingSource => finish(
            v,
            parts,
            ConsensusEstimator::try_new(gamma),
            true,
            "(4.78)–(4.82) drifting source",
        ),
        EstimatorKind::Normalized => {
            let kappa = required(&mut v, "kappa", law.kappa);
            finish(
                v,
                parts,
                NormalizedConsensus::with_scalar_gain(gamma, kappa),
                true,
                "(4.19) normalized consensus",
            )
        }
        EstimatorKind::TwoTimeScale => {
            let beta = required(&mut v, "beta", law.beta);
            let epsilon = required(&mut v, "epsilon", law.epsilon);
            finish(
                v,
                parts,
                TwoTimeScale::try_new(gamma, beta, epsilon),
                true,
                "(4.70)–(4.73) two-time-scale",
            )
        }
        EstimatorKind::RecordedData => {
            let rho = required(&mut v, "rho", law.rho);
            let memories = memories(&mut v, agents, law, &parts, context);
            let proto = RecordedData::try_new(gamma, rho, DataMemory::new());
            let laws = memories
                .into_iter()
                .map(|m| RecordedData::try_new(gamma, rho, m))
                .collect::<Result<Vec<_>, _>>();
            finish_each(v, parts, proto, laws, true, "(4.74)–(4.77) recorded data")
        }
    }
}

/// Each agent's memory: its survey path over `[0, duration]`, read by the exactly
/// discretized filters at the scenario step, a sample kept every `every` seconds.
fn memories<Q, const N: usize, const P: usize>(
    v: &mut Problems,
    agents: &SensingAgents,
    law: &LawSpec,
    parts: &Parts<Q, N, P>,
    context: &Context,
) -> Vec<DataMemory<f64, P>>
where
    Q: Parametrization<f64, N, P>,
{
    let Some(memory) = law.memory else {
        v.push(
            "law.memory",
            "missing",
            "memory = { duration, every } for recorded data",
        );
        return Vec::new();
    };
    v.positive(
        "law.memory.duration",
        memory.duration,
        "a positive duration in s",
    );
    v.positive("law.memory.every", memory.every, "a positive interval in s");
    v.count("agents.survey", agents.survey.len(), agents.count);
    let Ok(filter) = DiscreteFilter::try_new(parts.pole, context.step) else {
        return Vec::new();
    };
    let h = context.step;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let (steps, every) = (
        (memory.duration / h).round().max(0.0) as u64,
        ((memory.every / h).round() as u64).max(1),
    );
    let mut out = Vec::new();
    for (k, s) in agents.survey.iter().enumerate() {
        let key = format!("agents.survey[{k}]");
        let path = match motion::<N>(v, &key, s, 0.0) {
            Some(Motion::Track { path, .. }) => path,
            Some(Motion::Orbit { .. }) => {
                v.push(
                    &format!("{key}.kind"),
                    "orbit",
                    "a path: hold, line or circle",
                );
                continue;
            }
            None => continue,
        };
        out.push(survey(
            &parts.field,
            parts.parametrization,
            filter,
            &path,
            h,
            steps,
            every,
        ));
    }
    out
}

/// The memory of one survey along `path`.
fn survey<Q, const N: usize, const P: usize>(
    field: &SourceField<N>,
    q: Q,
    filter: DiscreteFilter<f64>,
    path: &Path<N>,
    h: f64,
    steps: u64,
    every: u64,
) -> DataMemory<f64, P>
where
    Q: Parametrization<f64, N, P>,
{
    let reading = |k: u64| {
        #[allow(clippy::cast_precision_loss)]
        let p = path.position(k as f64 * h);
        (p, field.value(0.0, &p))
    };
    let (p0, y0) = reading(0);
    let mut sensor = SampledRegressor::start(q, filter, &p0, y0);
    let mut memory = DataMemory::new();
    for k in 1..=steps {
        let (p, y) = reading(k);
        let r = sensor.update(&p, y);
        if k % every == 0 {
            // a non-finite sample never enters the memory
            let _ = memory.record(&r);
        }
    }
    memory
}

fn finish<Q, L, const N: usize, const P: usize, E: std::fmt::Display>(
    v: Problems,
    parts: Parts<Q, N, P>,
    law: Result<L, E>,
    connected: bool,
    name: &str,
) -> Result<Box<dyn Kind>, ScenarioError>
where
    Q: Parametrization<f64, N, P> + Named + Send + Sync + Debug + 'static,
    L: Estimator<P>,
{
    let laws = law
        .as_ref()
        .map(|l| vec![*l; parts.count as usize])
        .map_err(ToString::to_string);
    finish_each(v, parts, law, laws, connected, name)
}

fn finish_each<Q, L, const N: usize, const P: usize, E: std::fmt::Display, F: std::fmt::Display>(
    mut v: Problems,
    parts: Parts<Q, N, P>,
    law: Result<L, E>,
    laws: Result<Vec<L>, F>,
    connected: bool,
    name: &str,
) -> Result<Box<dyn Kind>, ScenarioError>
where
    Q: Parametrization<f64, N, P> + Named + Send + Sync + Debug + 'static,
    L: Estimator<P>,
{
    if let Err(e) = &law {
        v.push(&gain_key(e), "…", e.to_string());
    }
    v.finish()?;
    let (Ok(law), Ok(laws)) = (law, laws) else {
        return Err(ScenarioError::invalid("law", "…", "valid gains"));
    };
    let layout = layout::<Q, L, N, P>();
    Ok(Box::new(SensingKind {
        count: parts.count,
        motions: parts.motions,
        laws,
        law,
        parametrization: parts.parametrization,
        pole: parts.pole,
        field: parts.field,
        initial: parts.initial,
        layout,
        law_name: format!("{name}, {} parametrization", Q::NAME),
        connected,
    }))
}

fn layout<Q: Named, L: Estimator<P>, const N: usize, const P: usize>() -> Layout {
    let axes = ["x", "y", "z"];
    let params = Q::parameter_names();
    let mut estimates: Vec<String> = params.iter().map(|p| format!("eta_{p}")).collect();
    if let Some(extra) = L::EXTRA {
        estimates.extend(params.iter().map(|p| format!("{extra}_{p}")));
    }
    let recovered = estimates.len();
    estimates.extend(axes.iter().take(N).map(|a| format!("source_{a}")));
    for r in 1..=N {
        for c in r..=N {
            estimates.push(format!("hessian_{r}{c}"));
        }
    }
    let metrics = observer::metrics::<N>();
    Layout {
        state: axes.iter().take(N).map(|a| (*a).to_owned()).collect(),
        command: axes.iter().take(N).map(|a| format!("u_{a}")).collect(),
        estimates,
        metrics,
        panels: vec![
            Panel::Plane {
                title: "Paths in the (x, y) plane".to_owned(),
                x: Word::State(0),
                y: Word::State(1),
                label: "[m]".to_owned(),
            },
            Panel::Agents {
                title: "Recovered source θ̂ᵢ*_x".to_owned(),
                label: "[m]".to_owned(),
                word: Word::Estimate(recovered),
            },
            Panel::Agents {
                title: "Recovered source θ̂ᵢ*_y".to_owned(),
                label: "[m]".to_owned(),
                word: Word::Estimate(recovered + 1),
            },
            Panel::Metric(2),
            Panel::Metric(0),
        ],
    }
}

/// The validated kind, for the parametrization `Q` and the estimator `L`.
struct SensingKind<Q, L, const N: usize, const P: usize> {
    count: u32,
    motions: Vec<Motion<N>>,
    /// Each agent's estimator (they differ in their memories for recorded data).
    laws: Vec<L>,
    /// The estimator's gains, for the observer's certificate.
    law: L,
    parametrization: Q,
    pole: FilterPole<f64>,
    field: Arc<SourceField<N>>,
    initial: SVector<f64, P>,
    layout: Layout,
    law_name: String,
    connected: bool,
}

impl<Q: Debug, L: Debug, const N: usize, const P: usize> Debug for SensingKind<Q, L, N, P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SensingKind")
            .field("count", &self.count)
            .field("law", &self.law)
            .field("parametrization", &self.parametrization)
            .field("field", &self.field)
            .finish_non_exhaustive()
    }
}

impl<Q, L, const N: usize, const P: usize> Kind for SensingKind<Q, L, N, P>
where
    Q: Parametrization<f64, N, P> + Named + Send + Sync + Debug + 'static,
    L: Estimator<P>,
{
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        self.law_name.clone()
    }

    fn agent_count(&self) -> u32 {
        self.count
    }

    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn message_schema(&self) -> MessageSchema {
        agent::schema::<L, P>()
    }

    fn needs_connected_graph(&self) -> bool {
        self.connected
    }

    fn core(&self, k: u32, _scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        let (Some(motion), Some(law)) = (self.motions.get(k as usize), self.laws.get(k as usize))
        else {
            return Err(SimError::Config(format!("no agent {k}")));
        };
        let estimator = Filtered::new(self.parametrization, self.pole, *law);
        let x0 = motion.start();
        let estimate = estimator.start(&x0, self.field.value(0.0, &x0), law.start(self.initial));
        let model = SensingModel::<Q, L, N, P> {
            field: Arc::clone(&self.field),
            parametrization: self.parametrization,
            law: PhantomData,
        };
        Ok(Box::new(Vehicle::new(
            Arc::new(model),
            SingleIntegrator::<N>,
            Arc::new(Sensor {
                estimator,
                motion: *motion,
            }),
            (),
            Disturbance::None,
            x0,
            estimate,
            motion.velocity(0.0, &x0),
            4,
        )))
    }

    fn observer(&self, _scenario: &Scenario) -> Box<dyn NetworkObserver> {
        Box::new(SensingObserver::<Q, L, N, P> {
            law: self.law,
            parametrization: self.parametrization,
            field: Arc::clone(&self.field),
            observed: Vec::new(),
            marker: PhantomData,
        })
    }

    fn pose(&self, _k: u32, sample: &AgentSample) -> Pose {
        let c = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        Pose {
            translation: [c(0), c(1), if N > 2 { c(2) } else { 0.0 }],
            rotation: [1.0, 0.0, 0.0, 0.0],
        }
    }
}
