//! The scenario's law kinds, each a law of `formation-so3` driven as an
//! [`AttitudeLaw`]. The wrappers only convert (flat estimate words ↔ `Ĵ`, gains from
//! the scenario): gains are validated by the core's `try_new`, the torque is the
//! core's function, and the Lyapunov value the core's network function.

use std::sync::Arc;

use formation_so3::attitude_error::AntipodalPolicy;
use formation_so3::law::{Neighbor, RigidBodyState};
use formation_so3::nalgebra::{Matrix3, UnitQuaternion, Vector3};
use formation_so3::sync::{
    Adaptation, GainError, HalfAngleAdaptive, HalfAngleKnownInertia, HalfAngleRobustSign,
    HalfAngleRobustSmooth, Inertia, SignRobust, SmoothRobust, SyncGains, TraceAdaptive,
    TraceKnownInertia, TraceRobustSign, TraceRobustSmooth, lyapunov_3_14, lyapunov_3_48,
    lyapunov_3_68,
};

use crate::agent::{AttitudeLaw, QuaternionNeighbor, torque_through_matrices};
use crate::error::{ScenarioError, SimError};
use crate::scenario::{Antipodal, LawSpec, Scenario};

/// One of the core's synchronization laws, with its validated gains.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    TraceKnown(TraceKnownInertia<f64>),
    TraceAdaptive(TraceAdaptive<f64>),
    TraceRobustSmooth(TraceRobustSmooth<f64>),
    TraceRobustSign(TraceRobustSign<f64>),
    HalfAngleKnown(HalfAngleKnownInertia<f64>),
    HalfAngleAdaptive(HalfAngleAdaptive<f64>),
    HalfAngleRobustSign(HalfAngleRobustSign<f64>),
    HalfAngleRobustSmooth(HalfAngleRobustSmooth<f64>),
}

/// A Chapter 3 synchronization law of `formation-so3` as the simulator drives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SyncLaw {
    kind: Kind,
    sync: SyncGains<f64>,
    adaptation: Adaptation<f64>,
    policy: AntipodalPolicy,
}

/// `m` into its first 9 words, row by row.
#[inline]
fn flat(m: &Matrix3<f64>, out: &mut [f64]) {
    if let Some(out) = out.get_mut(..9) {
        // The storage is column-major: the transpose's columns are `m`'s rows.
        out.copy_from_slice(m.transpose().as_slice());
    }
}

/// The torque of an adaptive law's output, its `Ĵ̇` written row by row into `rate`.
#[inline]
fn adaptive(
    out: formation_so3::law::Output<Vector3<f64>, Matrix3<f64>>,
    rate: &mut [f64],
) -> Vector3<f64> {
    flat(&out.estimate_rate, rate);
    out.command
}

/// The matrix of the first 9 words, row by row (zero for fewer words).
#[inline]
fn matrix(words: &[f64]) -> Matrix3<f64> {
    match words.first_chunk::<9>() {
        Some(&[a, b, c, d, e, f, g, h, i]) => Matrix3::new(a, b, c, d, e, f, g, h, i),
        None => Matrix3::zeros(),
    }
}

impl AttitudeLaw for SyncLaw {
    fn name(&self) -> &'static str {
        match self.kind {
            Kind::TraceKnown(_) => "(3.13)",
            Kind::TraceAdaptive(_) => "(3.13)+(3.20)",
            Kind::TraceRobustSmooth(_) => "(3.24)+(3.25)",
            Kind::TraceRobustSign(_) => "(3.32)-(3.34)",
            Kind::HalfAngleKnown(_) => "(3.47)",
            Kind::HalfAngleAdaptive(_) => "(3.67)+(3.73)",
            Kind::HalfAngleRobustSign(_) => "(3.77)-(3.79)",
            Kind::HalfAngleRobustSmooth(_) => "(3.82)",
        }
    }

    fn estimate_len(&self) -> usize {
        match self.kind {
            Kind::TraceKnown(_) | Kind::HalfAngleKnown(_) | Kind::HalfAngleRobustSmooth(_) => 0,
            _ => 9,
        }
    }

    fn torque(
        &self,
        _time: f64,
        own: &RigidBodyState<f64>,
        estimates: &[f64],
        neighbors: &[Neighbor<f64>],
        estimate_rate: &mut [f64],
    ) -> Vector3<f64> {
        match &self.kind {
            Kind::TraceAdaptive(l) => {
                adaptive(l.torque(own, &matrix(estimates), neighbors), estimate_rate)
            }
            Kind::TraceRobustSmooth(l) => {
                adaptive(l.torque(own, &matrix(estimates), neighbors), estimate_rate)
            }
            Kind::TraceRobustSign(l) => {
                adaptive(l.torque(own, &matrix(estimates), neighbors), estimate_rate)
            }
            Kind::HalfAngleAdaptive(l) => {
                adaptive(l.torque(own, &matrix(estimates), neighbors), estimate_rate)
            }
            Kind::HalfAngleRobustSign(l) => {
                adaptive(l.torque(own, &matrix(estimates), neighbors), estimate_rate)
            }
            Kind::TraceKnown(l) => l.torque(own, neighbors).command,
            Kind::HalfAngleKnown(l) => l.torque(own, neighbors).command,
            Kind::HalfAngleRobustSmooth(l) => l.torque(own, neighbors).command,
        }
    }

    /// The half-angle laws read the quaternions as they come (no matrix per stage or
    /// per neighbour); the trace laws read matrices.
    fn reads_quaternions(&self) -> bool {
        matches!(
            self.kind,
            Kind::HalfAngleKnown(_)
                | Kind::HalfAngleAdaptive(_)
                | Kind::HalfAngleRobustSign(_)
                | Kind::HalfAngleRobustSmooth(_)
        )
    }

    fn torque_quaternion(
        &self,
        time: f64,
        own: &RigidBodyState<f64, UnitQuaternion<f64>>,
        estimates: &[f64],
        neighbors: &[QuaternionNeighbor],
        estimate_rate: &mut [f64],
    ) -> Vector3<f64> {
        match &self.kind {
            Kind::HalfAngleAdaptive(l) => {
                adaptive(l.torque(own, &matrix(estimates), neighbors), estimate_rate)
            }
            Kind::HalfAngleRobustSign(l) => {
                adaptive(l.torque(own, &matrix(estimates), neighbors), estimate_rate)
            }
            Kind::HalfAngleKnown(l) => l.torque(own, neighbors).command,
            Kind::HalfAngleRobustSmooth(l) => l.torque(own, neighbors).command,
            _ => torque_through_matrices(self, time, own, estimates, neighbors, estimate_rate),
        }
    }

    fn lyapunov(
        &self,
        states: &[RigidBodyState<f64>],
        inertias: &[Matrix3<f64>],
        estimates: &[Matrix3<f64>],
        weight: &dyn Fn(usize, usize) -> f64,
    ) -> f64 {
        match self.kind {
            // (3.14) with J̃ = 0: the estimates are the true inertias.
            Kind::TraceKnown(_) => lyapunov_3_14(
                states,
                inertias,
                inertias,
                weight,
                &self.sync,
                &self.adaptation,
            ),
            Kind::TraceAdaptive(_) | Kind::TraceRobustSmooth(_) | Kind::TraceRobustSign(_) => {
                lyapunov_3_14(
                    states,
                    inertias,
                    estimates,
                    weight,
                    &self.sync,
                    &self.adaptation,
                )
            }
            Kind::HalfAngleKnown(_) | Kind::HalfAngleRobustSmooth(_) => {
                lyapunov_3_48(states, inertias, weight, &self.sync, self.policy)
            }
            Kind::HalfAngleAdaptive(_) | Kind::HalfAngleRobustSign(_) => lyapunov_3_68(
                states,
                inertias,
                estimates,
                weight,
                &self.sync,
                &self.adaptation,
                self.policy,
            ),
        }
    }
}

/// The scenario key of a gain the core names.
fn key_of(gain: &str) -> String {
    match gain {
        "d" => "law.adaptation".to_owned(),
        "inertia" => "agents.inertia".to_owned(),
        g => format!("law.{g}"),
    }
}

fn rejected(e: GainError) -> SimError {
    let path = match e {
        GainError::NotFinite { gain, .. }
        | GainError::NotPositive { gain, .. }
        | GainError::Negative { gain, .. } => key_of(gain),
        GainError::InertiaNotSymmetric { .. } | GainError::InertiaNotPositiveDefinite { .. } => {
            key_of("inertia")
        }
        _ => "law.mu".to_owned(),
    };
    ScenarioError::Rejected {
        path,
        reason: e.to_string(),
    }
    .into()
}

fn needs(path: &str, kind: &str, value: Option<f64>) -> Result<f64, SimError> {
    value.ok_or_else(|| {
        ScenarioError::Rejected {
            path: path.to_owned(),
            reason: format!("missing, law \"{kind}\" needs it"),
        }
        .into()
    })
}

/// The scenario's laws, one per agent: [`build`] for each, except that agents whose
/// law does not depend on the agent (the adaptive and robust-adaptive laws, which know
/// no inertia, and the tracking laws) share one instance, so a large network reads
/// one set of gains rather than one per agent.
///
/// # Errors
/// As [`build`].
pub fn build_all(scenario: &Scenario) -> Result<Vec<Arc<dyn AttitudeLaw>>, SimError> {
    let per_agent = matches!(
        scenario.law,
        LawSpec::Trace(_) | LawSpec::OptimalNorm(_) | LawSpec::OptimalNormRobust(_)
    ) && crate::tracking::spec_of(scenario).is_none();
    if per_agent {
        return (0..scenario.agent_count())
            .map(|k| build(scenario, k))
            .collect();
    }
    let law = build(scenario, 0)?;
    Ok((0..scenario.agent_count())
        .map(|_| Arc::clone(&law))
        .collect())
}

/// The law of agent `k` as the scenario names it (the same for every agent except for
/// its own inertia in the known-inertia laws).
///
/// # Errors
/// [`ScenarioError::Rejected`] for gains the core's `try_new` rejects (naming the
/// scenario key), or for a gain the law needs and the scenario does not give.
pub fn build(scenario: &Scenario, k: u32) -> Result<Arc<dyn AttitudeLaw>, SimError> {
    if let Some(spec) = crate::tracking::spec_of(scenario) {
        return crate::tracking::build(scenario, spec);
    }
    let g = scenario.law.gains();
    let kind_name = scenario.law.kind();
    let sync =
        SyncGains::try_new(g.mu, g.alpha, g.l, Vector3::from(g.omega_d)).map_err(rejected)?;
    let adaptation = Adaptation::try_new(g.adaptation, g.sigma.unwrap_or(0.0)).map_err(rejected)?;
    let policy = match g.antipodal {
        Antipodal::Printed => AntipodalPolicy::Printed,
        Antipodal::Axis => AntipodalPolicy::Axis,
    };
    let inertia = || Inertia::try_new(scenario.inertia(k)).map_err(|e| rejected(e.into()));
    let smooth = || -> Result<SmoothRobust<f64>, SimError> {
        SmoothRobust::try_new(
            needs("law.delta", kind_name, g.delta)?,
            needs("law.epsilon", kind_name, g.epsilon)?,
        )
        .map_err(rejected)
    };
    let sign = || -> Result<SignRobust<f64>, SimError> {
        let d = needs("law.delta", kind_name, g.delta)?;
        SignRobust::try_new(Vector3::repeat(d), g.boundary_layer.unwrap_or(0.0)).map_err(rejected)
    };
    let kind = match &scenario.law {
        LawSpec::Trace(_) => Kind::TraceKnown(TraceKnownInertia {
            sync,
            inertia: inertia()?,
        }),
        LawSpec::GeometricTracking(_) => {
            return Err(SimError::Config(
                "geometric_tracking is not a synchronization law".to_owned(),
            ));
        }
        LawSpec::TraceAdaptive(_) => Kind::TraceAdaptive(TraceAdaptive { sync, adaptation }),
        LawSpec::TraceRobustAdaptive(_) => Kind::TraceRobustSmooth(TraceRobustSmooth {
            sync,
            adaptation,
            robust: smooth()?,
        }),
        LawSpec::TraceRobustSign(_) => Kind::TraceRobustSign(TraceRobustSign {
            sync,
            adaptation,
            sign: sign()?,
        }),
        LawSpec::OptimalNorm(_) => Kind::HalfAngleKnown(HalfAngleKnownInertia {
            sync,
            inertia: inertia()?,
            policy,
        }),
        LawSpec::OptimalNormAdaptive(_) => Kind::HalfAngleAdaptive(HalfAngleAdaptive {
            sync,
            adaptation,
            policy,
        }),
        LawSpec::OptimalNormRobustAdaptive(_) => Kind::HalfAngleRobustSign(HalfAngleRobustSign {
            sync,
            adaptation,
            sign: sign()?,
            policy,
        }),
        LawSpec::OptimalNormRobust(_) => Kind::HalfAngleRobustSmooth(HalfAngleRobustSmooth {
            sync,
            inertia: inertia()?,
            robust: smooth()?,
            policy,
        }),
    };
    Ok(Arc::new(SyncLaw {
        kind,
        sync,
        adaptation,
        policy,
    }))
}

/// The initial estimate words of agent `k` for a law integrating `len` of them:
/// `Ĵ(0)` row-major for the inertia-adaptive laws (9 words), nothing for the others.
pub fn initial_estimates(scenario: &Scenario, k: u32, len: usize) -> Vec<f64> {
    if let Some(spec) = crate::tracking::spec_of(scenario) {
        return crate::tracking::initial_words(scenario, spec);
    }
    if len == 9 {
        let mut v = vec![0.0; 9];
        flat(&scenario.initial_estimate(k), &mut v);
        v
    } else {
        vec![0.0; len]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::bundled;

    fn laws_of(name: &str) -> (Scenario, Vec<Arc<dyn AttitudeLaw>>) {
        let scenario = bundled(name)
            .and_then(|t| Scenario::from_toml(t).ok())
            .unwrap_or_else(|| panic!("bundled scenario {name}"));
        let laws = build_all(&scenario).unwrap_or_else(|e| panic!("{name}: {e}"));
        (scenario, laws)
    }

    #[test]
    fn agents_share_a_law_that_does_not_depend_on_them_and_keep_their_own_otherwise() {
        // (3.67)+(3.73) knows no inertia: one instance for all 13 agents
        let (_, laws) = laws_of("fig3_11_tree13_optimal_adaptive");
        assert_eq!(laws.len(), 13);
        assert!(laws.iter().all(|l| Arc::ptr_eq(l, &laws[0])));
        // (3.47) holds each agent's own inertia: one each, equal to `build`'s
        let (scenario, laws) = laws_of("fig3_03a_line4_antipodal_optimal");
        assert!(!Arc::ptr_eq(&laws[0], &laws[1]));
        let own = RigidBodyState {
            attitude: formation_so3::SO3::exp(&Vector3::new(0.2, 0.0, 0.1)),
            omega: Vector3::new(0.3, -0.1, 0.2),
        };
        for (k, law) in (0u32..).zip(&laws) {
            let single = build(&scenario, k).unwrap_or_else(|e| panic!("{e}"));
            let u = law.torque(0.0, &own, &[], &[], &mut []);
            assert_eq!(u, single.torque(0.0, &own, &[], &[], &mut []), "agent {k}");
        }
    }
}
