//! The kind `time_varying_inertia`: spacecraft whose inertia varies in time,
//! `I ω̇ = M + δ − İω − ω×Iω` (3.90) with `I = I₀ + ψ₁I₁` (3.92) of a depleting fuel tank
//! (3.94)–(3.99) or of a moving mass (3.93), tracking an attitude reference `R_r(t)`
//! under the geometric adaptive law (3.108) ([`TrackingLaw`]) with the adaptation
//! (3.116), (3.137) or (3.154).
//!
//! ```toml
//! [agents]
//! kind = "time_varying_inertia"
//! count = 1
//! attitude = { kind = "rotation_vectors", values = [[1.2, -0.8, 0.6]] }
//! rate = { kind = "given", values = [[0.1, -0.1, 0.2]] }
//! fuel_tank = { dry_inertia = [30.0, 35.0, 40.0], initial_mass = 20.0, tank_position = [0.8, -0.6, 0.4], tank_radius = 0.4, depletion = 0.02 }
//! # or: moving_mass = { rigid_inertia = [30.0, 35.0, 40.0], mass = 5.0, direction = [0.0, 0.6, 0.8], offset = 1.0, amplitude = 0.5, frequency = 0.3 }
//!
//! [reference]
//! kind = "sinusoidal"
//! amplitude = [0.2, 0.15, 0.1]
//! frequency = [0.4, 0.3, 0.2]
//!
//! [law]
//! kind = "geometric_tracking"
//! weight = [1.0, 1.5, 2.0]
//! b1 = 100.0
//! d1 = 200.0
//! sigma_min = 30.0
//! sigma_max = 65.0
//! k = [500.0, 1e-3]
//! adaptation = { kind = "gradient" }   # or sigma, projection
//! initial_estimate = [64.0, 64.0, 64.0]
//! ```
//!
//! The plant integrates the inertia signal `ψ₁` with the attitude: for a fuel tank
//! `ψ̇₁ = ‖M‖` of the applied control moment while fuel remains (the law solves the same
//! quantity from (3.162) for its own `ν`), for a moving mass `ψ₁ = ρ(t)²` with the
//! prescribed `ρ(t)`.
//!
//! Words: state `q_w … q_z`, `omega_x … omega_z` \[rad/s\], `psi_1`; command
//! `M_x, M_y, M_z` \[N·m\]; estimates `I0_hat_11 … I0_hat_33`, `I1_hat_11 … I1_hat_33`
//! (row by row). Metrics (summed or maximised over the spacecraft): `disagreement` =
//! `Ψ = ½ tr(K_p(I − R_rᵀR))` (3.101), `lyapunov` = (3.106) with the true `I(ψ)`, `I₀`,
//! `I₁`, `rate_error` = `‖e_ω‖`, `e_ω = ω − RᵀR_r ω_r` (3.100), its components
//! `rate_error_x/y/z`, and `attitude_error` = `‖e_R‖` (3.104) with its components.
//!
//! The reference `R_r(t)`, `Ṙ_r = R_r hat(ω_r(t))` (3.91), is integrated as the run goes
//! (RKMK4, four sub-steps per half step, the grid every RK4 stage time lies on), by each
//! agent and by the observer alike, so nothing proportional to the run's length is kept.

use std::sync::Arc;

use formation_law::Certificate;
use formation_law::integrator::rk4;
use formation_so3::SO3;
use formation_so3::nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use formation_so3::plant::{BodyInput, BodyState, MassMotion, SignalDynamics, VaryingBody};
use formation_so3::rigid_body::RigidBodyState;
use formation_so3::tracking::{
    Estimates, FuelTank, InertiaBounds, InertiaModel, InertiaSignals, MovingMass, ObservedTracking,
    PerTerm, Reference, SignalRates, TrackedBody, TrackingAdaptation, TrackingGains, TrackingLaw,
    TrackingSums,
};
use formation_so3::weighted_error::{ErrorWeight, weighted_error};

mod spec;

use spec::{Agents, Law, Signals, Spec};
pub use spec::{
    FuelTankSpec, MovingMassSpec, ReferenceSpec, TimeVaryingInertiaAgents, TrackingAdaptationSpec,
    TrackingSpec,
};

use super::attitude::unit_quaternion_first;
use super::vehicle::{Model, Vehicle};
use super::{
    Context, Kind, KindEntry, Layout, MessageSchema, Metric, NetworkObserver, Panel, Pose, Word,
};
use crate::agent::AgentCore;
use crate::error::{ScenarioError, SimError};
use crate::graph::Graph;
use crate::sample::AgentSample;
use crate::scenario::{Problems, Scenario};

/// The registry entry of the kind.
pub const ENTRY: KindEntry = KindEntry {
    name: "time_varying_inertia",
    keys: &["agents", "law", "reference", "disturbance"],
    schema: super::schema_of::<Spec>,
    parse,
};

/// The kind's tag on the wire.
pub const TAG: u32 = 2;

/// The validated kind.
#[derive(Debug)]
struct TrackingKind {
    spec: Spec,
    law: TrackingLaw<f64, 1>,
    model: InertiaModel<f64, 1>,
    signals: Signals,
    layout: Layout,
}

fn rejected(v: &mut Problems, path: &str, reason: impl std::fmt::Display) {
    v.push(path, "…", reason.to_string());
}

/// `K_p = exp(u) diag(weight) exp(u)ᵀ`, checked by the core.
fn weight_of(spec: &TrackingSpec) -> Result<ErrorWeight<f64>, String> {
    let u = SO3::exp(&Vector3::from(spec.weight_rotation));
    let kp =
        u.matrix() * Matrix3::from_diagonal(&Vector3::from(spec.weight)) * u.matrix().transpose();
    ErrorWeight::try_new((kp + kp.transpose()) * 0.5).map_err(|e| e.to_string())
}

#[allow(clippy::too_many_lines)] // one flat list of checks reads best
fn parse(text: &str, _context: &Context) -> Result<Box<dyn Kind>, ScenarioError> {
    let spec: Spec = toml::from_str(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
    let Agents::TimeVaryingInertia(agents) = &spec.agents;
    let Law::GeometricTracking(law) = &spec.law;
    let mut v = Problems::default();
    let n = agents.count;
    if n == 0 {
        v.push(
            "agents.count",
            n,
            format!("between 1 and {} agents", crate::scenario::MAX_AGENTS),
        );
    }
    validate_inertia_model(&mut v, agents);
    agents.attitude.validate(&mut v, n);
    agents.rate.validate(&mut v, n);
    spec.reference.validate(&mut v);
    spec.disturbance.validate(&mut v);
    for (key, x) in [
        ("law.initial_estimate", law.initial_estimate),
        ("law.weight", law.weight),
        ("law.weight_rotation", law.weight_rotation),
    ] {
        v.finite3(key, &x);
    }
    let signals = match (&agents.fuel_tank, &agents.moving_mass) {
        (Some(t), None) => match FuelTank::try_new(
            Matrix3::from_diagonal(&Vector3::from(t.dry_inertia)),
            t.initial_mass,
            Vector3::from(t.tank_position),
            FuelTank::<f64, 1>::spherical_shape(t.tank_radius),
            [t.depletion],
        ) {
            Ok(tank) => Some(Signals::FuelTank(tank)),
            Err(e) => {
                rejected(&mut v, "agents.fuel_tank", e);
                None
            }
        },
        (None, Some(m)) => Some(Signals::MovingMass(MassMotion {
            offset: m.offset,
            amplitude: m.amplitude,
            frequency: m.frequency,
            phase: m.phase,
        })),
        _ => None,
    };
    let weight = weight_of(law);
    if let Err(e) = &weight {
        rejected(&mut v, "law.weight", e);
    }
    let per = |a: [f64; 2]| PerTerm {
        rigid: a[0],
        terms: [a[1]],
    };
    let adaptation = match &law.adaptation {
        TrackingAdaptationSpec::Gradient => TrackingAdaptation::Gradient,
        TrackingAdaptationSpec::Sigma { sigma0, m0 } => TrackingAdaptation::SigmaModification {
            sigma0: per(*sigma0),
            m0: per(*m0),
        },
        TrackingAdaptationSpec::Projection { epsilon } => TrackingAdaptation::Projection {
            epsilon: per(*epsilon),
        },
    };
    let gains = weight.as_ref().ok().map(|w| {
        TrackingGains::with_thesis_b2(
            *w,
            law.b1,
            law.d1,
            InertiaBounds {
                sigma_min: law.sigma_min,
                sigma_max: law.sigma_max,
            },
            per(law.k),
            adaptation,
        )
    });
    if let Some(Err(e)) = &gains {
        rejected(&mut v, "law", e);
    }
    let (Some(signals), Some(Ok(gains))) = (signals, gains) else {
        return Err(ScenarioError::Invalid(v.0));
    };
    v.finish()?;
    let (model, rates) = match &signals {
        Signals::FuelTank(tank) => (tank.model(), SignalRates::FromMoment),
        Signals::MovingMass(_) => {
            let m = agents.moving_mass.as_ref();
            let body = MovingMass {
                mass: m.map_or(0.0, |m| m.mass),
                direction: Vector3::from(m.map_or([0.0; 3], |m| m.direction)),
            };
            (
                InertiaModel {
                    parameters: PerTerm {
                        rigid: Matrix3::from_diagonal(&Vector3::from(
                            m.map_or([1.0; 3], |m| m.rigid_inertia),
                        )),
                        terms: [body.parameter()],
                    },
                },
                SignalRates::Measured,
            )
        }
    };
    let layout = layout_of();
    Ok(Box::new(TrackingKind {
        law: TrackingLaw { gains, rates },
        model,
        signals,
        layout,
        spec,
    }))
}

fn layout_of() -> Layout {
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    let matrix = |name: &str| {
        (0..9)
            .map(move |i| format!("{name}_{}{}", i / 3 + 1, i % 3 + 1))
            .collect::<Vec<_>>()
    };
    let rate = |axis: usize, name: &str| Panel::Agents {
        title: format!("Body rate {name}"),
        label: format!("{name} [rad/s]"),
        word: Word::State(4 + axis),
    };
    Layout {
        state: names(&[
            "q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z", "psi_1",
        ]),
        command: names(&["M_x", "M_y", "M_z"]),
        estimates: matrix("I0_hat")
            .into_iter()
            .chain(matrix("I1_hat"))
            .collect(),
        metrics: vec![
            Metric::new("disagreement", "Attitude tracking error Ψ (3.101)", "Ψ"),
            Metric::new("lyapunov", "Lyapunov function V (3.106)", "V"),
            Metric::new(
                "rate_error",
                "Angular velocity tracking error ‖e_ω‖ (3.100)",
                "‖e_ω‖ [rad/s]",
            ),
            Metric::new("rate_error_x", "max|e_ω,1|", "[rad/s]"),
            Metric::new("rate_error_y", "max|e_ω,2|", "[rad/s]"),
            Metric::new("rate_error_z", "max|e_ω,3|", "[rad/s]"),
            Metric::new("attitude_error", "Attitude error ‖e_R‖ (3.104)", "‖e_R‖"),
            Metric::new("attitude_error_x", "max|e_R,1|", ""),
            Metric::new("attitude_error_y", "max|e_R,2|", ""),
            Metric::new("attitude_error_z", "max|e_R,3|", ""),
        ],
        panels: vec![
            rate(0, "ω₁"),
            rate(1, "ω₂"),
            rate(2, "ω₃"),
            Panel::Metric(0),
            Panel::Metric(2),
            Panel::Metric(1),
        ],
    }
}

/// The reference `R_r(t)`, `ω_r(t)`, `ω̇_r(t)` as the run goes: `R_r` on the grid of
/// half steps `t = i h/2`, each from the last by RKMK4 with four sub-steps of
/// `Ṙ_r = R_r hat(ω_r(t))` (3.91).
#[derive(Clone, Debug)]
pub struct ReferenceStream {
    spec: ReferenceSpec,
    half_step: f64,
    index: usize,
    attitude: SO3<f64>,
}

impl ReferenceStream {
    /// The reference of `spec` for a run of step `step`.
    pub fn new(spec: &ReferenceSpec, step: f64) -> Self {
        Self {
            spec: spec.clone(),
            half_step: 0.5 * step,
            index: 0,
            attitude: spec.initial_attitude(),
        }
    }

    /// The reference at `t` (a multiple of `h/2`, as every RK4 stage time is), for
    /// non-decreasing `t` (an earlier time starts the integration over).
    pub fn at(&mut self, t: f64) -> Reference<f64> {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let target = (t / self.half_step).round().max(0.0) as usize;
        if target < self.index {
            *self = Self::new(&self.spec, 2.0 * self.half_step);
        }
        let sub = self.half_step / 4.0;
        while self.index < target {
            self.index += 1;
            #[allow(clippy::cast_precision_loss)]
            let t_start = (self.index - 1) as f64 * self.half_step;
            for j in 0..4 {
                let t = t_start + f64::from(j) * sub;
                let spec = &self.spec;
                self.attitude = rk4(&self.attitude, t, sub, |t, _| spec.rate(t).0);
            }
        }
        let (omega, omega_dot) = self.spec.rate(t);
        Reference {
            attitude: self.attitude,
            omega,
            omega_dot,
        }
    }
}

impl TrackingKind {
    fn agents(&self) -> &TimeVaryingInertiaAgents {
        let Agents::TimeVaryingInertia(a) = &self.spec.agents;
        a
    }

    fn spec(&self) -> &TrackingSpec {
        let Law::GeometricTracking(l) = &self.spec.law;
        l
    }

    fn core_with<S>(&self, k: u32, scenario: &Scenario, signals: S, psi0: f64) -> Box<dyn AgentCore>
    where
        S: SignalDynamics<f64, 1> + Copy + Send + Sync + std::fmt::Debug + 'static,
        TrackingModel<S>: Model<
                Plant = VaryingBody<f64, 1, S>,
                Law = TrackingLaw<f64, 1>,
                Source = ReferenceStream,
            >,
    {
        let agents = self.agents();
        let seed = scenario.seed;
        let attitude = agents.attitude.of(seed, k);
        let state = (
            (
                UnitQuaternion::new_unchecked(attitude.quaternion()),
                agents.rate.of(seed, k),
            ),
            [psi0],
        );
        let estimate = PerTerm {
            rigid: Matrix3::from_diagonal(&Vector3::from(self.spec().initial_estimate)),
            terms: [Matrix3::zeros()],
        };
        Box::new(Vehicle::new(
            Arc::new(TrackingModel { signals }),
            VaryingBody {
                model: self.model,
                signals,
            },
            Arc::new(self.law),
            ReferenceStream::new(&self.spec.reference, scenario.step),
            self.spec.disturbance.for_agent(seed, k),
            state,
            estimate,
            Vector3::zeros(),
            0,
        ))
    }
}

impl Kind for TrackingKind {
    fn name(&self) -> &'static str {
        ENTRY.name
    }

    fn law_name(&self) -> String {
        match self.signals {
            Signals::FuelTank(_) => "(3.108)+(3.161)",
            Signals::MovingMass(_) => "(3.108)",
        }
        .to_owned()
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

    fn needs_connected_graph(&self) -> bool {
        false
    }

    fn core(&self, k: u32, scenario: &Scenario) -> Result<Box<dyn AgentCore>, SimError> {
        if k >= self.agent_count() {
            return Err(SimError::Config(format!("no agent {k}")));
        }
        Ok(match self.signals {
            Signals::FuelTank(tank) => {
                let psi0 = self
                    .agents()
                    .fuel_tank
                    .as_ref()
                    .map_or(0.0, |t| t.initial_psi);
                self.core_with(k, scenario, tank, psi0)
            }
            Signals::MovingMass(motion) => {
                let psi0 = MovingMass::signal(motion.position(0.0).0, 0.0).0;
                self.core_with(k, scenario, motion, psi0)
            }
        })
    }

    fn observer(&self, scenario: &Scenario) -> Box<dyn NetworkObserver> {
        Box::new(TrackingObserver {
            law: self.law,
            truth: self.model.parameters,
            reference: ReferenceStream::new(&self.spec.reference, scenario.step),
        })
    }

    fn pose(&self, k: u32, sample: &AgentSample) -> Pose {
        let q = |i: usize| sample.state.get(i).copied().unwrap_or(0.0);
        Pose {
            translation: [f64::from(k) * 2.0, 0.0, 0.0],
            rotation: [q(0), q(1), q(2), q(3)],
        }
    }
}

/// The wire layout: `(q_w, q_x, q_y, q_z, ω₁, ω₂, ω₃)`.
pub const SCHEMA: MessageSchema = MessageSchema {
    kind: TAG,
    version: 1,
    len: 7,
    check: unit_quaternion_first,
};

/// The spacecraft under the tracking law, its signals' dynamics `S`.
#[derive(Debug)]
struct TrackingModel<S> {
    signals: S,
}

/// What the law measures of `ψ̇`: the prescribed rate of a moving mass; nothing for a
/// fuel tank (the law solves it with the moment).
trait MeasuredRate {
    fn measured_psi_dot(&self, t: f64) -> f64;
}

impl MeasuredRate for MassMotion<f64> {
    fn measured_psi_dot(&self, t: f64) -> f64 {
        self.signal(t).1
    }
}

impl MeasuredRate for FuelTank<f64, 1> {
    fn measured_psi_dot(&self, _t: f64) -> f64 {
        0.0
    }
}

type TrackedState = (BodyState<f64>, [f64; 1]);

impl<S> Model for TrackingModel<S>
where
    S: SignalDynamics<f64, 1> + MeasuredRate + Copy + Send + Sync + std::fmt::Debug + 'static,
{
    type Plant = VaryingBody<f64, 1, S>;
    type Law = TrackingLaw<f64, 1>;
    type Source = ReferenceStream;

    #[inline]
    fn measure(&self, t: f64, ((q, omega), psi): &TrackedState) -> TrackedBody<f64, 1> {
        TrackedBody {
            body: RigidBodyState {
                attitude: SO3::from_unit_quaternion_unchecked(q.quaternion()),
                omega: *omega,
            },
            signals: InertiaSignals {
                psi: *psi,
                psi_dot: [self.signals.measured_psi_dot(t)],
            },
        }
    }

    #[inline]
    fn input(&self, source: &mut ReferenceStream, t: f64) -> Reference<f64> {
        source.at(t)
    }

    #[inline]
    fn actuate(
        &self,
        _t: f64,
        moment: &Vector3<f64>,
        disturbance: &Vector3<f64>,
    ) -> BodyInput<f64> {
        BodyInput {
            control: *moment,
            disturbance: *disturbance,
        }
    }

    fn schema(&self) -> MessageSchema {
        SCHEMA
    }

    fn encode(
        &self,
        _law: &Self::Law,
        _t: f64,
        ((q, omega), _): &TrackedState,
        _estimate: &Estimates<f64, 1>,
        words: &mut [f64],
    ) {
        for (w, x) in words
            .iter_mut()
            .zip([q.w, q.i, q.j, q.k, omega.x, omega.y, omega.z])
        {
            *w = x;
        }
    }

    fn decode(&self, words: &[f64]) -> RigidBodyState<f64> {
        let w = |i: usize| words.get(i).copied().unwrap_or(0.0);
        RigidBodyState {
            attitude: SO3::from_unit_quaternion_unchecked(&Quaternion::new(w(0), w(1), w(2), w(3))),
            omega: Vector3::new(w(4), w(5), w(6)),
        }
    }

    fn state_words(&self, _t: f64, ((q, omega), psi): &TrackedState, out: &mut Vec<f64>) {
        out.extend_from_slice(&[q.w, q.i, q.j, q.k, omega.x, omega.y, omega.z, psi[0]]);
    }

    fn command_words(&self, m: &Vector3<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(m.as_slice());
    }

    fn action_len(&self) -> Option<usize> {
        Some(3)
    }

    fn command_from_words(&self, words: &[f64]) -> Option<Vector3<f64>> {
        crate::kinds::vehicle::vector3_of(words)
    }

    fn estimate_words(&self, e: &Estimates<f64, 1>, out: &mut Vec<f64>) {
        out.extend_from_slice(e.rigid.transpose().as_slice());
        for m in &e.terms {
            out.extend_from_slice(m.transpose().as_slice());
        }
    }
}

/// The tracking metrics of the spacecraft.
#[derive(Debug)]
struct TrackingObserver {
    law: TrackingLaw<f64, 1>,
    truth: PerTerm<Matrix3<f64>, 1>,
    reference: ReferenceStream,
}

impl NetworkObserver for TrackingObserver {
    fn observe(&mut self, _graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let time = samples.first().map_or(0.0, |s| s.time);
        let reference = self.reference.at(time);
        let word = |s: &AgentSample, i: usize| s.state.get(i).copied().unwrap_or(0.0);
        let mut sums = TrackingSums::default();
        let (mut rate, mut rate_axes) = (0.0_f64, [0.0_f64; 3]);
        let (mut att, mut att_axes) = (0.0_f64, [0.0_f64; 3]);
        for s in samples {
            let body = RigidBodyState {
                attitude: SO3::from_unit_quaternion_unchecked(&Quaternion::new(
                    word(s, 0),
                    word(s, 1),
                    word(s, 2),
                    word(s, 3),
                )),
                omega: Vector3::new(word(s, 4), word(s, 5), word(s, 6)),
            };
            let m = |o: usize| {
                Matrix3::from_fn(|r, c| s.estimates.get(o + 3 * r + c).copied().unwrap_or(0.0))
            };
            let observed = ObservedTracking {
                body,
                psi: [word(s, 7)],
                estimate: PerTerm {
                    rigid: m(0),
                    terms: [m(9)],
                },
                reference,
                truth: self.truth,
            };
            self.law.accumulate(
                &mut sums,
                &observed,
                std::iter::empty::<(f64, &ObservedTracking<f64, 1>)>(),
            );
            let e = weighted_error(
                self.law.gains.weight(),
                &body.attitude,
                &body.omega,
                &reference.attitude,
                &reference.omega,
            );
            rate = rate.max(e.e_omega.norm());
            att = att.max(e.e_r.norm());
            for (m, x) in rate_axes.iter_mut().zip(e.e_omega.iter()) {
                *m = m.max(x.abs());
            }
            for (m, x) in att_axes.iter_mut().zip(e.e_r.iter()) {
                *m = m.max(x.abs());
            }
        }
        let f = self.law.figures(&sums);
        out.clear();
        out.extend_from_slice(&[
            f.disagreement,
            f.lyapunov,
            rate,
            rate_axes[0],
            rate_axes[1],
            rate_axes[2],
            att,
            att_axes[0],
            att_axes[1],
            att_axes[2],
        ]);
    }
}

/// Checks the inertia model of time-varying inertia agents: exactly one of
/// `fuel_tank` and `moving_mass`, each field in range.
fn validate_inertia_model(v: &mut Problems, a: &TimeVaryingInertiaAgents) {
    match (&a.fuel_tank, &a.moving_mass) {
        (None, None) => v.push(
            "agents.fuel_tank",
            "none",
            "an inertia model: `fuel_tank` (3.94)–(3.99) or `moving_mass` (3.93)",
        ),
        (Some(_), Some(_)) => v.push(
            "agents.moving_mass",
            "given with agents.fuel_tank",
            "one inertia model: `fuel_tank` or `moving_mass`, not both",
        ),
        _ => {}
    }
    if let Some(t) = &a.fuel_tank {
        v.principal("agents.fuel_tank.dry_inertia", &t.dry_inertia);
        v.positive(
            "agents.fuel_tank.initial_mass",
            t.initial_mass,
            "a positive mass in kg",
        );
        v.finite3("agents.fuel_tank.tank_position", &t.tank_position);
        v.positive(
            "agents.fuel_tank.tank_radius",
            t.tank_radius,
            "a positive radius in m",
        );
        v.positive(
            "agents.fuel_tank.depletion",
            t.depletion,
            "a positive coefficient c₁",
        );
        if !(t.initial_psi.is_finite() && t.initial_psi >= 0.0) {
            v.push(
                "agents.fuel_tank.initial_psi",
                t.initial_psi,
                "a finite value ≥ 0",
            );
        }
    }
    if let Some(m) = &a.moving_mass {
        v.principal("agents.moving_mass.rigid_inertia", &m.rigid_inertia);
        v.positive("agents.moving_mass.mass", m.mass, "a positive mass in kg");
        let d = m.direction;
        if !(d.iter().all(|x| x.is_finite()) && d.iter().any(|x| *x != 0.0)) {
            v.push(
                "agents.moving_mass.direction",
                format!("{d:?}"),
                "a finite non-zero direction",
            );
        }
        for (key, x, expected) in [
            (
                "agents.moving_mass.offset",
                m.offset,
                "a finite position in m",
            ),
            (
                "agents.moving_mass.amplitude",
                m.amplitude,
                "a finite amplitude in m",
            ),
            (
                "agents.moving_mass.frequency",
                m.frequency,
                "a finite angular frequency in rad/s",
            ),
            ("agents.moving_mass.phase", m.phase, "a finite phase in rad"),
        ] {
            if !x.is_finite() {
                v.push(key, x, expected);
            }
        }
    }
}
