//! The tracking law kind `geometric_tracking`: the geometric adaptive tracking law of
//! Section 3.4 for a spacecraft with time-varying inertia, driven as an [`AttitudeLaw`].
//!
//! The law is the core's, with the adaptation (3.116), (3.137) or (3.154) and its gains
//! validated by the core's `try_new` (`b₂` from (3.126)): for a fuel tank
//! [`torque_input_dependent`] ((3.108) with `ν` of (3.161), `ψ̇₁ = ‖M‖` solved by
//! (3.162)), for a moving mass [`torque`] ((3.108) with the prescribed `ψ₁ = ρ²`,
//! `ψ̇₁ = 2ρρ̇` of (3.93)). This wrapper adds the plant the agent kind
//! `time_varying_inertia` names — `I ω̇ = M − İω − ω×Iω` (3.90) with `I = I₀ + ψ₁I₁`
//! (3.92) of the fuel tank (3.94)–(3.99) or the moving mass (3.93) — because `ψ₁` is
//! both the plant's state and the law's measured signal (3.92): the agent integrates
//! it as the last of the law's words (for the moving mass, `ψ̇₁(t)` is a function of
//! time alone and the word follows `ρ(t)²` to the integrator's accuracy).
//!
//! Estimate words (19): `Î₀` row-major (9), `Î₁` row-major (9), `ψ₁` (1).
//!
//! Network metrics (one entry per agent, summed or maximized): disagreement = the
//! attitude tracking error `Ψ = ½ tr(K_p(I − R_rᵀR))` (3.101), Lyapunov = (3.106) with
//! the true `I(ψ)`, `I₀`, `I₁`, rate error = `‖e_ω‖`, `e_ω = ω − RᵀR_r ω_r` (3.100).
//! [`TrackingReference`] measures `e_R` (3.104) and `e_ω` of recorded samples.

use std::sync::Arc;

use formation_so3::SO3;
use formation_so3::law::{Neighbor, RigidBodyState};
use formation_so3::nalgebra::{Matrix3, Vector3};
use formation_so3::tracking::{
    Adaptation, Estimates, FuelTank, InertiaBounds, InertiaModel, InertiaSignals, MovingMass,
    PerTerm, Reference, TrackingGains, clamp_to_ball, lyapunov, torque, torque_input_dependent,
    tracking_terms,
};
use formation_so3::weighted_error::{ErrorWeight, weighted_error};

use crate::agent::{AttitudeLaw, attitude_of};
use crate::error::{ScenarioError, SimError};
use crate::sample::AgentSample;
use crate::scenario::{
    AgentsSpec, LawSpec, MovingMassSpec, ReferenceSpec, Scenario, TrackingAdaptationSpec,
    TrackingSpec,
};

/// Number of estimate words of the tracking law.
pub const WORDS: usize = 19;
const PSI: usize = 18;

/// The reference `R_r` on the grid of half steps `t = i h/2`, integrated once.
#[derive(Debug)]
struct ReferenceTable {
    half_step: f64,
    attitudes: Vec<SO3<f64>>,
    spec: ReferenceSpec,
}

impl ReferenceTable {
    /// RKMK4 with 4 sub-steps per half step of `Ṙ_r = R_r hat(ω_r(t))` (3.91).
    fn new(spec: &ReferenceSpec, step: f64, steps: u64) -> Self {
        let half_step = 0.5 * step;
        let count = usize::try_from(2 * steps + 3).unwrap_or(usize::MAX);
        let mut attitudes = Vec::with_capacity(count);
        let mut r = spec.initial_attitude();
        attitudes.push(r);
        let sub = half_step / 4.0;
        let dexpinv = |th: &Vector3<f64>, w: &Vector3<f64>| {
            let tw = th.cross(w);
            w + tw * 0.5 + th.cross(&tw) * (1.0 / 12.0)
        };
        for i in 1..count {
            #[allow(clippy::cast_precision_loss)]
            let t_start = (i - 1) as f64 * half_step;
            for j in 0..4 {
                let t = t_start + f64::from(j) * sub;
                let k1 = spec.rate(t).0;
                let k2 = dexpinv(&(k1 * (0.5 * sub)), &spec.rate(t + 0.5 * sub).0);
                let k3 = dexpinv(&(k2 * (0.5 * sub)), &spec.rate(t + 0.5 * sub).0);
                let k4 = dexpinv(&(k3 * sub), &spec.rate(t + sub).0);
                r = r * SO3::exp(&((k1 + (k2 + k3) * 2.0 + k4) * (sub / 6.0)));
            }
            attitudes.push(r);
        }
        Self {
            half_step,
            attitudes,
            spec: spec.clone(),
        }
    }

    /// The reference at `t` (a multiple of `h/2`, as every RK4 stage time is).
    fn at(&self, t: f64) -> Reference<f64> {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let i = (t / self.half_step).round().max(0.0) as usize;
        let attitude = self
            .attitudes
            .get(i)
            .or(self.attitudes.last())
            .copied()
            .unwrap_or_default();
        let (omega, omega_dot) = self.spec.rate(t);
        Reference {
            attitude,
            omega,
            omega_dot,
        }
    }
}

/// What makes the inertia vary, and so how `ψ̇₁` is found.
#[derive(Debug)]
enum Plant {
    /// A fuel tank (3.94)–(3.99): `ψ̇₁ = ‖M‖`, solved with the moment by (3.162).
    FuelTank(FuelTank<f64, 1>),
    /// A moving mass (3.93): `ψ₁ = ρ(t)²` prescribed.
    MovingMass(MovingMassSpec),
}

/// The geometric adaptive tracking law (3.108) on a spacecraft with time-varying inertia.
#[derive(Debug)]
pub struct TrackingLaw {
    gains: TrackingGains<f64, 1>,
    plant: Plant,
    model: InertiaModel<f64, 1>,
    clamp: Option<PerTerm<f64, 1>>,
    reference: Arc<ReferenceTable>,
}

fn words_to_estimates(words: &[f64]) -> (Estimates<f64, 1>, f64) {
    let m = |o: usize| Matrix3::from_fn(|r, c| words.get(o + 3 * r + c).copied().unwrap_or(0.0));
    (
        PerTerm {
            rigid: m(0),
            terms: [m(9)],
        },
        words.get(PSI).copied().unwrap_or(0.0),
    )
}

fn write_matrix(m: &Matrix3<f64>, out: &mut [f64], offset: usize) {
    for k in 0..9 {
        if let Some(o) = out.get_mut(offset + k) {
            *o = m[(k / 3, k % 3)];
        }
    }
}

impl TrackingLaw {
    /// `(M, ψ̇₁)` and the estimate rates at one state: the core's input-dependent law;
    /// if `‖α₃‖ ≥ 1` makes (3.162) infeasible, the moment without `ν` with
    /// `ψ̇₁ = ‖M‖` (never reached in the bundled scenario).
    fn evaluate(
        &self,
        time: f64,
        own: &RigidBodyState<f64>,
        est: &Estimates<f64, 1>,
        psi: f64,
    ) -> (Vector3<f64>, f64, Estimates<f64, 1>) {
        let reference = self.reference.at(time);
        let tank = match &self.plant {
            Plant::FuelTank(tank) => tank,
            Plant::MovingMass(spec) => {
                let (rho, rho_dot) = spec.position(time);
                let signals = InertiaSignals {
                    psi: [psi],
                    psi_dot: [MovingMass::signal(rho, rho_dot).1],
                };
                let out = torque(&self.gains, own, &reference, &signals, est);
                return (out.command, signals.psi_dot[0], out.estimate_rate);
            }
        };
        if let Ok(out) = torque_input_dependent(&self.gains, own, &reference, &[psi], est) {
            return (
                out.output.command,
                tank.psi_rate(out.moment_norm, &[psi])[0],
                out.output.estimate_rate,
            );
        }
        let terms = tracking_terms(&self.gains, own, &reference, &[psi], est);
        let m = terms.base_moment;
        let psi_dot = tank.psi_rate(m.norm(), &[psi])[0];
        let signals = formation_so3::tracking::InertiaSignals {
            psi: [psi],
            psi_dot: [psi_dot],
        };
        let rate = formation_so3::tracking::estimate_rate(&self.gains, &terms, &signals, est);
        (m, psi_dot, rate)
    }
}

impl AttitudeLaw for TrackingLaw {
    fn name(&self) -> &'static str {
        match self.plant {
            Plant::FuelTank(_) => "(3.108)+(3.161)",
            Plant::MovingMass(_) => "(3.108)",
        }
    }

    fn estimate_len(&self) -> usize {
        WORDS
    }

    fn torque(
        &self,
        time: f64,
        own: &RigidBodyState<f64>,
        estimates: &[f64],
        _neighbors: &[Neighbor<f64>],
        estimate_rate: &mut [f64],
    ) -> Vector3<f64> {
        let (est, psi) = words_to_estimates(estimates);
        let (m, psi_dot, rate) = self.evaluate(time, own, &est, psi);
        write_matrix(&rate.rigid, estimate_rate, 0);
        write_matrix(&rate.terms[0], estimate_rate, 9);
        if let Some(p) = estimate_rate.get_mut(PSI) {
            *p = psi_dot;
        }
        m
    }

    fn lyapunov(
        &self,
        _states: &[RigidBodyState<f64>],
        _inertias: &[Matrix3<f64>],
        _estimates: &[Matrix3<f64>],
        _weight: &dyn Fn(usize, usize) -> f64,
    ) -> f64 {
        // The tracking law's (3.106) needs the reference and ψ: see `network_metrics`.
        0.0
    }

    fn needs_connected_graph(&self) -> bool {
        false
    }

    /// (3.90): `I ω̇ = M + δ − İω − ω×Iω` with `I = I(ψ₁)`, `İ = ψ̇₁I₁`.
    fn body_acceleration(
        &self,
        _inertia: &Matrix3<f64>,
        _inertia_inv: &Matrix3<f64>,
        omega: &Vector3<f64>,
        torque: &Vector3<f64>,
        estimates: &[f64],
        estimate_rate: &[f64],
    ) -> Vector3<f64> {
        let psi = estimates.get(PSI).copied().unwrap_or(0.0);
        let psi_dot = estimate_rate.get(PSI).copied().unwrap_or(0.0);
        let i = self.model.inertia(&[psi]);
        let i_dot = self.model.rate(&[psi_dot]);
        let rhs = torque - i_dot * omega - omega.cross(&(i * omega));
        // I(ψ) stays positive definite: while fuel remains (I_dry + m_T α₁), and for
        // a moving mass always (I₀ + ρ²I₁ with I₁ ⪰ 0).
        i.cholesky()
            .map_or_else(|| Vector3::repeat(f64::NAN), |c| c.solve(&rhs))
    }

    fn after_step(&self, estimates: &mut [f64]) {
        let Some(eps) = self.clamp else {
            return;
        };
        let (est, _) = words_to_estimates(estimates);
        write_matrix(&clamp_to_ball(&est.rigid, eps.rigid), estimates, 0);
        write_matrix(&clamp_to_ball(&est.terms[0], eps.terms[0]), estimates, 9);
    }

    fn network_metrics(&self, samples: &[AgentSample]) -> Option<(f64, f64, f64)> {
        let (mut psi_sum, mut v_sum, mut rate) = (0.0, 0.0, 0.0_f64);
        for s in samples {
            let reference = self.reference.at(s.time);
            let omega = Vector3::from(s.omega);
            let e = weighted_error(
                self.gains.weight(),
                &attitude_of(s),
                &omega,
                &reference.attitude,
                &reference.omega,
            );
            let (est, psi) = words_to_estimates(&s.estimates);
            let i = self.model.inertia(&[psi]);
            psi_sum += e.psi;
            v_sum += lyapunov(&self.gains, &e, &i, &est, &self.model.parameters);
            rate = rate.max(e.e_omega.norm());
        }
        Some((psi_sum, v_sum, rate))
    }
}

fn rejected(path: &str, reason: impl core::fmt::Display) -> SimError {
    ScenarioError::Rejected {
        path: path.to_owned(),
        reason: reason.to_string(),
    }
    .into()
}

/// `K_p = exp(u) diag(weight) exp(u)ᵀ`, checked by the core.
fn weight_of(spec: &TrackingSpec) -> Result<ErrorWeight<f64>, SimError> {
    let u = SO3::exp(&Vector3::from(spec.weight_rotation));
    let kp =
        u.matrix() * Matrix3::from_diagonal(&Vector3::from(spec.weight)) * u.matrix().transpose();
    ErrorWeight::try_new((kp + kp.transpose()) * 0.5).map_err(|e| rejected("law.weight", e))
}

/// The reference of a tracking scenario with its error weight `K_p`: what the
/// summary measures a tracking run's samples against, after the run (the same table of
/// `R_r(t)`, bit for bit, as the law used).
#[derive(Debug)]
pub struct TrackingReference {
    weight: ErrorWeight<f64>,
    table: ReferenceTable,
}

impl TrackingReference {
    /// The reference of `scenario`, `None` unless its law is `geometric_tracking` with
    /// a `[reference]` and a valid weight.
    pub fn of(scenario: &Scenario) -> Option<Self> {
        let spec = spec_of(scenario)?;
        let reference = scenario.reference.as_ref()?;
        Some(Self {
            weight: weight_of(spec).ok()?,
            table: ReferenceTable::new(reference, scenario.step, scenario.steps()),
        })
    }

    /// `(e_R, e_ω)` of one sample: the attitude error (3.104) and the angular-velocity
    /// error `e_ω = ω − RᵀR_r ω_r` (3.100), both in body axes.
    pub fn errors(&self, sample: &AgentSample) -> (Vector3<f64>, Vector3<f64>) {
        let reference = self.table.at(sample.time);
        let e = weighted_error(
            &self.weight,
            &attitude_of(sample),
            &Vector3::from(sample.omega),
            &reference.attitude,
            &reference.omega,
        );
        (e.e_r, e.e_omega)
    }
}

/// The tracking law of every agent, for a scenario whose law is `geometric_tracking`.
///
/// # Errors
/// [`ScenarioError::Rejected`] naming the key when the core rejects the weight, the
/// gains, the tank or the reference is missing.
pub fn build(scenario: &Scenario, spec: &TrackingSpec) -> Result<Arc<dyn AttitudeLaw>, SimError> {
    let AgentsSpec::TimeVaryingInertia(agents) = &scenario.agents else {
        return Err(rejected(
            "agents.kind",
            "geometric_tracking needs agents of kind \"time_varying_inertia\"",
        ));
    };
    let reference = scenario
        .reference
        .as_ref()
        .ok_or_else(|| rejected("reference", "missing, geometric_tracking needs it"))?;
    let (plant, model) = match (&agents.fuel_tank, &agents.moving_mass) {
        (Some(t), None) => {
            let tank = FuelTank::try_new(
                Matrix3::from_diagonal(&Vector3::from(t.dry_inertia)),
                t.initial_mass,
                Vector3::from(t.tank_position),
                FuelTank::<f64, 1>::spherical_shape(t.tank_radius),
                [t.depletion],
            )
            .map_err(|e| rejected("agents.fuel_tank", e))?;
            (Plant::FuelTank(tank), tank.model())
        }
        (None, Some(m)) => {
            let body = MovingMass {
                mass: m.mass,
                direction: Vector3::from(m.direction),
            };
            let model = InertiaModel {
                parameters: PerTerm {
                    rigid: Matrix3::from_diagonal(&Vector3::from(m.rigid_inertia)),
                    terms: [body.parameter()],
                },
            };
            (Plant::MovingMass(m.clone()), model)
        }
        _ => {
            return Err(rejected(
                "agents",
                "exactly one of fuel_tank and moving_mass is needed",
            ));
        }
    };
    let weight = weight_of(spec)?;
    let per = |a: [f64; 2]| PerTerm {
        rigid: a[0],
        terms: [a[1]],
    };
    let (adaptation, clamp) = match &spec.adaptation {
        TrackingAdaptationSpec::Gradient => (Adaptation::Gradient, None),
        TrackingAdaptationSpec::Sigma { sigma0, m0 } => (
            Adaptation::SigmaModification {
                sigma0: per(*sigma0),
                m0: per(*m0),
            },
            None,
        ),
        TrackingAdaptationSpec::Projection { epsilon } => (
            Adaptation::Projection {
                epsilon: per(*epsilon),
            },
            Some(per(*epsilon)),
        ),
    };
    let gains = TrackingGains::with_thesis_b2(
        weight,
        spec.b1,
        spec.d1,
        InertiaBounds {
            sigma_min: spec.sigma_min,
            sigma_max: spec.sigma_max,
        },
        per(spec.k),
        adaptation,
    )
    .map_err(|e| rejected("law", e))?;
    Ok(Arc::new(TrackingLaw {
        gains,
        model,
        plant,
        clamp,
        reference: Arc::new(ReferenceTable::new(
            reference,
            scenario.step,
            scenario.steps(),
        )),
    }))
}

/// The initial words of agent `k`: `Î₀(0) = diag(initial_estimate)`, `Î₁(0) = 0`,
/// `ψ₁(0)` of the tank, or `ρ(0)²` of the moving mass.
pub fn initial_words(scenario: &Scenario, spec: &TrackingSpec) -> Vec<f64> {
    let mut v = vec![0.0; WORDS];
    write_matrix(
        &Matrix3::from_diagonal(&Vector3::from(spec.initial_estimate)),
        &mut v,
        0,
    );
    if let AgentsSpec::TimeVaryingInertia(a) = &scenario.agents {
        if let Some(t) = &a.fuel_tank {
            v[PSI] = t.initial_psi;
        } else if let Some(m) = &a.moving_mass {
            v[PSI] = MovingMass::signal(m.position(0.0).0, 0.0).0;
        }
    }
    v
}

/// The law kind of a scenario, if it is the tracking law.
pub fn spec_of(scenario: &Scenario) -> Option<&TrackingSpec> {
    match &scenario.law {
        LawSpec::GeometricTracking(s) => Some(s),
        _ => None,
    }
}
