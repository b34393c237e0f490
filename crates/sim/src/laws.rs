//! The scenario's law kinds, each wrapping a law of `formation-so3` as an
//! [`AttitudeLaw`]. The wrappers only convert: the gains are validated by the core's
//! `try_new`, the torque is the core's function.

use std::sync::Arc;

use crate::agent::AttitudeLaw;
use crate::error::{ScenarioError, SimError};
use crate::scenario::Scenario;

/// The law of agent `k` as the scenario names it.
///
/// # Errors
/// [`ScenarioError::Invalid`] for gains the core rejects, [`ScenarioError::Unsupported`]
/// for a law kind this build does not have.
pub fn build(scenario: &Scenario, k: u32) -> Result<Arc<dyn AttitudeLaw>, SimError> {
    let _ = k;
    Err(ScenarioError::Unsupported {
        path: "law.kind".into(),
        value: scenario.law.kind().into(),
        reason: "is not available in this build of formation-so3".into(),
    }
    .into())
}

/// The initial estimate words of agent `k` for a law integrating `len` of them:
/// `Ĵ(0)` row-major for the inertia-adaptive laws (9 words), nothing for the others.
pub fn initial_estimates(scenario: &Scenario, k: u32, len: usize) -> Vec<f64> {
    if len == 9 {
        let j = scenario.initial_estimate(k);
        let mut v = Vec::with_capacity(9);
        for r in 0..3 {
            for c in 0..3 {
                v.push(j[(r, c)]);
            }
        }
        v
    } else {
        vec![0.0; len]
    }
}
