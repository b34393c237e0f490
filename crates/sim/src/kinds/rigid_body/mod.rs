//! The kind `rigid_body`: rigid bodies `J Ω̇ = (JΩ)×Ω + u + δ`, `Ṙ = R hat(Ω)`
//! (3.4)–(3.5), under one of the synchronization laws of Sections 3.2–3.3
//! ([`SyncLaw`]).
//!
//! ```toml
//! [agents]
//! kind = "rigid_body"
//! count = 13
//! inertia = { kind = "uniform", min = 0.5, max = 1.5 }   # principal, matrix, per_agent, uniform
//! attitude = { kind = "uniform" }                         # see AttitudeSpec
//! rate = { kind = "zero" }                                # see RateSpec
//!
//! [law]
//! kind = "optimal_norm_adaptive"  # trace, trace_adaptive, trace_robust_adaptive, trace_robust_sign,
//!                                 # optimal_norm, optimal_norm_adaptive,
//!                                 # optimal_norm_robust_adaptive, optimal_norm_robust
//! mu = 5.0
//! alpha = 1.0
//!
//! [disturbance]                   # optional torque δ [N·m]: constant, sinusoidal, bounded_random
//! kind = "sinusoidal"
//! amplitude = [10.0, 10.0, 10.0]
//! frequency = 1.0
//!
//! [observer]                      # optional
//! disagreement = "half_angle"     # or "trace"
//! pairs = "edges"                 # or "all"
//! lyapunov = true
//! ```
//!
//! Words: state `q_w, q_x, q_y, q_z` (the attitude as the integrator carries it,
//! `w ≥ 0`), `omega_x, omega_y, omega_z` \[rad/s\]; command `u_x, u_y, u_z` \[N·m\];
//! estimates `J_hat_11 … J_hat_33` (row by row) for the adaptive laws. The wire message
//! is `(q, Ω)`: 7 words, whose quaternion must be of unit norm.
//!
//! Metrics: `disagreement` (the observer's choice, (3.46) or (3.177)), `lyapunov` (the
//! law's (3.14), (3.48) or (3.68), through its certificate, `O(agents + edges)`),
//! `rate_error` = `max_k ‖Ω_k − Ω_d‖` and its components `rate_error_x/y/z`
//! = `max_k |Ω_k,i − Ω_d,i|`.

use serde::Deserialize;
use std::marker::PhantomData;
use std::sync::Arc;

use formation_law::Certificate;
use formation_so3::SO3;
use formation_so3::attitude_error::{AntipodalPolicy, half_angle_error};
use formation_so3::nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use formation_so3::plant::{BodyState, RigidBody};
use formation_so3::rigid_body::{Attitude, ObservedBody, RigidBodyState, WithAttitude};
use formation_so3::sync::{
    Adaptation, GainError, Inertia, SignRobust, SmoothRobust, SyncGains, SyncLaw, SyncLawKind,
    SyncParameters, SyncSums,
};

mod checks;
mod spec;

use spec::{Agents, Spec, rejected};
pub use spec::{
    Antipodal, DisagreementKind, EstimateSpec, InertiaSpec, ObserverSpec, PairSet, RigidBodyAgents,
    SyncSpec,
};

use super::attitude::unit_quaternion_first;
use super::vehicle::{Model, Vehicle};
use super::{
    Context, Envelope, Kind, KindEntry, Layout, MessageSchema, Metric, NetworkObserver, Panel,
    Pose, Present, Word, WordBound,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "rigid_body",
    keys: &["agents", "law", "disturbance", "observer"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 1;

/// The validated kind.
#[derive(Debug)]
struct RigidBodyKind {
    spec: Spec,
    kind: SyncLawKind,
    params: SyncParameters<f64>,
    /// The law every agent shares (the laws that do not know their agent's inertia),
    /// in both attitude forms: one copy of the gains for the whole network.
    shared: Option<SyncLaw<f64>>,
    shared_quaternion: Option<Arc<WithAttitude<SyncLaw<f64>, UnitQuaternion<f64>>>>,
    shared_matrix: Option<Arc<WithAttitude<SyncLaw<f64>, SO3<f64>>>>,
    model_quaternion: Arc<RigidModel<UnitQuaternion<f64>>>,
    model_matrix: Arc<RigidModel<SO3<f64>>>,
    layout: Layout,
}

/// What a kind holds once per attitude form `A`: the shared law and the model.
trait Form: Attitude<f64> + Send + Sync + std::fmt::Debug + 'static {
    fn shared(kind: &RigidBodyKind) -> Option<Arc<WithAttitude<SyncLaw<f64>, Self>>>;
    fn model(kind: &RigidBodyKind) -> Arc<RigidModel<Self>>;
}

impl Form for UnitQuaternion<f64> {
    fn shared(kind: &RigidBodyKind) -> Option<Arc<WithAttitude<SyncLaw<f64>, Self>>> {
        kind.shared_quaternion.clone()
    }
    fn model(kind: &RigidBodyKind) -> Arc<RigidModel<Self>> {
        Arc::clone(&kind.model_quaternion)
    }
}

impl Form for SO3<f64> {
    fn shared(kind: &RigidBodyKind) -> Option<Arc<WithAttitude<SyncLaw<f64>, Self>>> {
        kind.shared_matrix.clone()
    }
    fn model(kind: &RigidBodyKind) -> Arc<RigidModel<Self>> {
        Arc::clone(&kind.model_matrix)
    }
}

/// The law section through the core's validated constructors: the law's parameters,
/// or every problem found in `v`.
fn law_parameters(g: &SyncSpec, v: &mut Problems) -> Option<(SyncLawKind, SyncParameters<f64>)> {
    let kind = SyncLawKind::from_name(&g.kind);
    if kind.is_none() {
        v.unknown(
            "law.kind",
            format!("\"{}\"", g.kind),
            known_laws(),
            &g.kind,
            SyncLawKind::ALL.iter().map(|k| k.name()),
        );
    }
    if let EstimateSpec::Scaled { factor } = g.estimate {
        v.positive("law.estimate.factor", factor, "a positive factor");
    }
    if let EstimateSpec::Principal { values } = &g.estimate {
        v.principal("law.estimate.values", values);
    }
    let sync = SyncGains::try_new(g.mu, g.alpha, g.l, Vector3::from(g.omega_d));
    let adaptation = Adaptation::try_new(g.adaptation, g.sigma.unwrap_or(0.0));
    let smooth = match (g.delta, g.epsilon) {
        (Some(d), Some(e)) => Some(SmoothRobust::try_new(d, e)),
        _ => None,
    };
    let sign = g
        .delta
        .map(|d| SignRobust::try_new(Vector3::repeat(d), g.boundary_layer.unwrap_or(0.0)));
    for (e, value) in [
        (sync.as_ref().err(), format!("{}", g.mu)),
        (adaptation.as_ref().err(), format!("{}", g.adaptation)),
        (
            smooth.as_ref().and_then(|r| r.as_ref().err()),
            format!("{:?}", (g.delta, g.epsilon)),
        ),
        (
            sign.as_ref().and_then(|r| r.as_ref().err()),
            format!("{:?}", g.delta),
        ),
    ] {
        if let Some(e) = e {
            let value = match e {
                GainError::NotFinite { value, .. }
                | GainError::NotPositive { value, .. }
                | GainError::Negative { value, .. } => value.to_string(),
                _ => value,
            };
            rejected(v, e, value);
        }
    }
    let (Some(kind), Ok(sync), Ok(adaptation)) = (kind, sync, adaptation) else {
        return None;
    };
    let params = SyncParameters {
        sync,
        adaptation,
        inertia: None,
        smooth: smooth.and_then(Result::ok),
        sign: sign.and_then(Result::ok),
        policy: match g.antipodal {
            Antipodal::Printed => AntipodalPolicy::Printed,
            Antipodal::Axis => AntipodalPolicy::Axis,
        },
    };
    Some((kind, params))
}

/// What `law.kind` must be, for its error message.
fn known_laws() -> String {
    format!(
        "one of {} for agents of kind \"rigid_body\"",
        SyncLawKind::ALL
            .iter()
            .map(|k| format!("\"{}\"", k.name()))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Only the law's name, read before the whole law: another kind's law (the tracking
/// law, say) is refused by its name, not by the first of its fields that the
/// synchronization laws lack or type differently.
#[derive(Deserialize)]
struct LawName {
    law: Option<LawNameOnly>,
}

#[derive(Deserialize)]
struct LawNameOnly {
    kind: Option<String>,
}

fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    if let Ok(LawName {
        law: Some(LawNameOnly { kind: Some(kind) }),
    }) = toml::from_str::<LawName>(text)
        && SyncLawKind::from_name(&kind).is_none()
    {
        let mut v = Problems::default();
        v.unknown(
            "law.kind",
            format!("\"{kind}\""),
            known_laws(),
            &kind,
            SyncLawKind::ALL.iter().map(|k| k.name()),
        );
        return Err(ScenarioError::Invalid(v.0));
    }
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::RigidBody(agents) = &spec.agents;
    let n = agents.count;
    let mut v = Problems::default();
    if n == 0 {
        v.push(
            "agents.count",
            n,
            format!("between 1 and {} agents", crate::scenario::MAX_AGENTS),
        );
    }
    agents.inertia.validate(&mut v, n);
    agents.attitude.validate(&mut v, n);
    agents.rate.validate(&mut v, n);
    spec.disturbance.validate(&mut v);
    let Some((kind, params)) = law_parameters(&spec.law, &mut v) else {
        return Err(ScenarioError::Invalid(v.0));
    };
    checks::inapplicable_gains(text, kind, &mut v);
    // The law of every agent, built once here by the core's constructor: a law that
    // knows its agent's inertia is built with agent 0's, the others then only change
    // the inertia (validated per agent below).
    let probe = SyncParameters {
        inertia: Inertia::try_new(agents.inertia.of(0, 0)).ok(),
        ..params
    };
    if let Err(e) = SyncLaw::try_new(kind, &probe) {
        rejected(&mut v, &e, "missing");
    }
    if kind.knows_inertia() && v.is_empty() {
        // Every agent's inertia through the core's validation.
        for k in 0..n {
            if let Err(e) = Inertia::try_new(agents.inertia.of(0, k)) {
                v.push(&format!("agents.inertia (agent {k})"), "…", e.to_string());
                break;
            }
        }
    }
    v.finish()?;
    let shared = (!kind.knows_inertia())
        .then(|| SyncLaw::try_new(kind, &params).ok())
        .flatten();
    let layout = layout_of(kind);
    let adaptive = kind.adaptive();
    Ok(Box::new(RigidBodyKind {
        spec,
        kind,
        params,
        shared,
        shared_quaternion: shared.map(|l| Arc::new(WithAttitude::new(l))),
        shared_matrix: shared.map(|l| Arc::new(WithAttitude::new(l))),
        model_quaternion: Arc::new(RigidModel {
            adaptive,
            form: PhantomData,
        }),
        model_matrix: Arc::new(RigidModel {
            adaptive,
            form: PhantomData,
        }),
        layout,
    }))
}

/// Names of the words, the metrics and the panels.
fn layout_of(kind: SyncLawKind) -> Layout {
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    let estimates = if kind.adaptive() {
        (0..9)
            .map(|i| format!("J_hat_{}{}", i / 3 + 1, i % 3 + 1))
            .collect()
    } else {
        Vec::new()
    };
    let rate = |axis: usize, name: &str| Panel::Agents {
        title: format!("Body rate {name}"),
        label: format!("{name} [rad/s]"),
        word: Word::State(4 + axis),
    };
    Layout {
        state: names(&["q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z"]),
        command: names(&["u_x", "u_y", "u_z"]),
        estimates,
        metrics: vec![
            Metric::new("disagreement", "Attitude disagreement", "Disagreement"),
            Metric::new("lyapunov", "Lyapunov function", "V"),
            Metric::new(
                "rate_error",
                "Rate error max‖Ω − Ω_d‖",
                "Rate error [rad/s]",
            ),
            Metric::new("rate_error_x", "max|Ω₁ − Ω_d,₁|", "[rad/s]"),
            Metric::new("rate_error_y", "max|Ω₂ − Ω_d,₂|", "[rad/s]"),
            Metric::new("rate_error_z", "max|Ω₃ − Ω_d,₃|", "[rad/s]"),
        ],
        panels: vec![
            rate(0, "Ω₁"),
            rate(1, "Ω₂"),
            rate(2, "Ω₃"),
            Panel::Metric(0),
            Panel::Metric(1),
        ],
    }
}

impl RigidBodyKind {
    fn agents(&self) -> &RigidBodyAgents {
        let Agents::RigidBody(a) = &self.spec.agents;
        a
    }

    /// Agent `k`'s law: the shared one, or one with its own inertia.
    fn law(&self, inertia: &Inertia<f64>) -> Result<SyncLaw<f64>, SimError> {
        if let Some(l) = self.shared {
            return Ok(l);
        }
        let params = SyncParameters {
            inertia: Some(*inertia),
            ..self.params
        };
        SyncLaw::try_new(self.kind, &params).map_err(|e| SimError::Config(e.to_string()))
    }

    fn core_in<A: Form>(
        &self,
        k: u32,
        scenario: &Scenario,
    ) -> Result<Box<dyn AgentCore>, SimError> {
        let agents = self.agents();
        let seed = scenario.seed;
        let j = agents.inertia.of(seed, k);
        let inertia = Inertia::try_new(j)
            .map_err(|e| SimError::Config(format!("agent {k}: agents.inertia: {e}")))?;
        let law = match A::shared(self) {
            Some(l) => l,
            None => Arc::new(WithAttitude::<_, A>::new(self.law(&inertia)?)),
        };
        let estimate = if self.kind.adaptive() {
            match &self.spec.law.estimate {
                EstimateSpec::True => j,
                EstimateSpec::Scaled { factor } => j * *factor,
                EstimateSpec::Principal { values } => {
                    Matrix3::from_diagonal(&Vector3::from(*values))
                }
                EstimateSpec::Identity => Matrix3::identity(),
            }
        } else {
            Matrix3::zeros()
        };
        let attitude = agents.attitude.of(seed, k);
        let state = (
            UnitQuaternion::new_unchecked(attitude.quaternion()),
            agents.rate.of(seed, k),
        );
        Ok(Box::new(Vehicle::new(
            A::model(self),
            RigidBody::new(&inertia),
            law,
            (),
            self.spec.disturbance.for_agent(seed, k),
            state,
            estimate,
            Vector3::zeros(),
            4,
        )))
    }
}

impl Kind for RigidBodyKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        self.kind.equation().to_owned()
    }

    fn agent_count(&self) -> u32 {
        self.agents().count
    }

    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn message_schema(&self) -> MessageSchema {
        SCHEMA
    }

    fn check_graph(&self, graph: &Graph, path: &str, v: &mut Problems) {
        self.check_line_graph(graph, path, v);
    }

    fn fastest_rate(&self, graph: &Graph) -> Option<super::Rate> {
        Some(self.rate_on(graph))
    }

    fn needs_connected_graph(&self) -> bool {
        true
    }

    fn core(&self, k: u32, scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        if k >= self.agent_count() {
            return Err(SimError::Config(format!("no agent {k}")));
        }
        // The half-angle laws read the quaternions as they come (no matrix per stage
        // or per neighbour); the trace laws read matrices.
        if self.kind.half_angle() {
            self.core_in::<UnitQuaternion<f64>>(k, scenario)
        } else {
            self.core_in::<SO3<f64>>(k, scenario)
        }
    }

    fn observer(&self, scenario: &Scenario) -> Box<dyn NetworkObserver> {
        let o = &self.spec.observer;
        let n = self.agent_count();
        let seed = scenario.seed;
        let inertias = if o.lyapunov {
            (0..n).map(|k| self.agents().inertia.of(seed, k)).collect()
        } else {
            Vec::new()
        };
        let law = self.shared.or_else(|| {
            let first = Inertia::try_new(self.agents().inertia.of(seed, 0)).ok()?;
            self.law(&first).ok()
        });
        Box::new(RigidObserver {
            disagreement: o.disagreement,
            pairs: o.pairs,
            law: if o.lyapunov { law } else { None },
            inertias,
            omega_d: Vector3::from(self.spec.law.omega_d),
            adaptive: self.kind.adaptive(),
        })
    }

    fn pose(&self, k: u32, sample: &AgentSample) -> Pose {
        let q = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        Pose {
            translation: [f64::from(k) * 2.0, 0.0, 0.0],
            rotation: [q(0), q(1), q(2), q(3)],
        }
    }

    /// Body rates within [`RATE_MARGIN`] times the largest rate of the scenario's
    /// data: `max(1 rad/s, ‖Ω_d‖, maxᵢ ‖Ωᵢ(0)‖, ‖δ‖max)` (the last the disturbance's
    /// largest torque, read as a rate). The synchronization laws drive every
    /// rate towards `Ω_d` from its initial value (the Lyapunov functions of Sections
    /// 3.2–3.3 decrease), so no agent of the scenario comes near the bound; a rate beyond
    /// it is a broken neighbour. The quaternion words are held to unit norm by the
    /// kind's own check.
    fn envelope(&self, _scenario: &Scenario) -> Envelope {
        let omega_d = Vector3::from(self.spec.law.omega_d).norm();
        let rate = RATE_MARGIN
            * self
                .agents()
                .rate
                .max_norm()
                .max(omega_d)
                .max(self.spec.disturbance.max_norm())
                .max(1.0);
        let mut words = vec![WordBound::ANY; 4];
        words.extend([WordBound::magnitude(rate); 3]);
        Envelope { words }
    }
}

/// The margin of the rate envelope over the largest rate of the scenario's data.
pub const RATE_MARGIN: f64 = 100.0;

/// The wire layout: `(q_w, q_x, q_y, q_z, Ω₁, Ω₂, Ω₃)`.
pub const SCHEMA: MessageSchema = MessageSchema {
    kind: TAG,
    version: 1,
    len: 7,
    check: unit_quaternion_first,
};

/// The rigid body under a synchronization law, attitudes read in the form `A`.
#[derive(Debug)]
struct RigidModel<A> {
    adaptive: bool,
    form: PhantomData<fn() -> A>,
}

impl<A: Attitude<f64> + Send + Sync + std::fmt::Debug + 'static> Model for RigidModel<A> {
    type Plant = RigidBody<f64>;
    type Law = WithAttitude<SyncLaw<f64>, A>;
    type Source = ();

    #[inline]
    fn measure(&self, _t: f64, (q, omega): &BodyState<f64>) -> RigidBodyState<f64, A> {
        RigidBodyState {
            attitude: A::from_unit_quaternion(q.quaternion()),
            omega: *omega,
        }
    }

    #[inline]
    fn input(&self, _source: &mut (), _t: f64) {}

    #[inline]
    fn actuate(&self, _t: f64, torque: &Vector3<f64>, disturbance: &Vector3<f64>) -> Vector3<f64> {
        torque + disturbance
    }

    fn schema(&self) -> MessageSchema {
        SCHEMA
    }

    /// The law broadcasts its measured state; the words are read off the plant's
    /// quaternion and rate directly (the same attitude, with no conversion).
    #[inline]
    fn encode(
        &self,
        _law: &Self::Law,
        _t: f64,
        (q, omega): &BodyState<f64>,
        _estimate: &Matrix3<f64>,
        words: &mut [f64],
    ) {
        for (w, x) in words
            .iter_mut()
            .zip([q.w, q.i, q.j, q.k, omega.x, omega.y, omega.z])
        {
            *w = x;
        }
    }

    #[inline]
    fn decode(&self, words: &[f64]) -> RigidBodyState<f64, A> {
        let w = |i: usize| words.get(i).copied().unwrap_or(0.0);
        RigidBodyState {
            attitude: A::from_unit_quaternion(&Quaternion::new(w(0), w(1), w(2), w(3))),
            omega: Vector3::new(w(4), w(5), w(6)),
        }
    }

    fn state_words(&self, _t: f64, (q, omega): &BodyState<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(&[q.w, q.i, q.j, q.k, omega.x, omega.y, omega.z]);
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

    fn estimate_words(&self, j_hat: &Matrix3<f64>, out: &mut Vec<f64>) {
        if self.adaptive {
            // row by row: the storage is column-major, so the transpose's
            out.extend_from_slice(j_hat.transpose().as_slice());
        }
    }
}

/// The network metrics of rigid bodies.
#[derive(Debug)]
struct RigidObserver {
    disagreement: DisagreementKind,
    pairs: PairSet,
    /// The law whose certificate gives the Lyapunov value (`None`: not evaluated).
    law: Option<SyncLaw<f64>>,
    inertias: Vec<Matrix3<f64>>,
    omega_d: Vector3<f64>,
    adaptive: bool,
}

/// The attitude of a sample's first four state words.
fn attitude_of(s: &AgentSample) -> SO3<f64> {
    let q = |i: usize| s.state.get(i).copied().unwrap_or(0.0);
    SO3::from_unit_quaternion_unchecked(&Quaternion::new(q(0), q(1), q(2), q(3)))
}

fn omega_of(s: &AgentSample) -> Vector3<f64> {
    let w = |i: usize| s.state.get(i).copied().unwrap_or(0.0);
    Vector3::new(w(4), w(5), w(6))
}

impl NetworkObserver for RigidObserver {
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let present = Present::new(graph, samples);
        let attitudes: Vec<_> = samples.iter().map(attitude_of).collect();
        let zero = Vector3::zeros();
        let psi = |i: usize, j: usize| match (attitudes.get(i), attitudes.get(j)) {
            (Some(a), Some(b)) => match self.disagreement {
                DisagreementKind::HalfAngle => {
                    half_angle_error(a, b, &zero, &zero, AntipodalPolicy::Printed).value
                }
                DisagreementKind::Trace => 3.0 - a.matrix().tr_mul(b.matrix()).trace(),
            },
            _ => 0.0,
        };
        let n = samples.len();
        let mut disagreement = 0.0;
        match self.pairs {
            PairSet::Edges => {
                for (i, s) in samples.iter().enumerate() {
                    for (w, j) in present.neighbours(s.agent) {
                        disagreement += w * psi(i, j);
                    }
                }
            }
            PairSet::All => {
                for i in 0..n {
                    for j in 0..n {
                        if i != j {
                            disagreement += psi(i, j);
                        }
                    }
                }
            }
        }
        let lyapunov = match &self.law {
            Some(law) => {
                let bodies: Vec<ObservedBody<f64>> = samples
                    .iter()
                    .zip(&attitudes)
                    .map(|(s, r)| {
                        let inertia = self
                            .inertias
                            .get(s.agent as usize)
                            .copied()
                            .unwrap_or_else(Matrix3::identity);
                        let estimate = match s.estimates.first_chunk::<9>() {
                            Some(e) if self.adaptive => Matrix3::from_row_slice(e),
                            _ => inertia,
                        };
                        ObservedBody {
                            state: RigidBodyState {
                                attitude: *r,
                                omega: omega_of(s),
                            },
                            inertia,
                            estimate,
                        }
                    })
                    .collect();
                let mut sums = SyncSums::default();
                for (s, body) in samples.iter().zip(&bodies) {
                    let heard = present
                        .neighbours(s.agent)
                        .filter_map(|(w, j)| bodies.get(j).map(|b| (w, b)));
                    law.accumulate(&mut sums, body, heard);
                }
                law.figures(&sums).lyapunov
            }
            None => 0.0,
        };
        let mut rate_error = 0.0_f64;
        let mut axes = [0.0_f64; 3];
        for s in samples {
            let w = omega_of(s);
            rate_error = rate_error.max((w - self.omega_d).norm());
            for (m, e) in axes.iter_mut().zip((w - self.omega_d).iter()) {
                *m = m.max(e.abs());
            }
        }
        out.clear();
        out.extend_from_slice(&[
            disagreement,
            lyapunov,
            rate_error,
            axes[0],
            axes[1],
            axes[2],
        ]);
    }
}
