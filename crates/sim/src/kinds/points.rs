//! Initial positions (and headings) of point-like agents, each agent's from its own
//! seeded stream.

use rand::RngExt;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::scenario::{Problems, Purpose, stream};

/// Initial positions in ℝᴺ \[m\] (the kind fixes `N`).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PositionSpec {
    /// One point per agent.
    Given {
        /// One point per agent, `N` coordinates each.
        values: Vec<Vec<f64>>,
    },
    /// Uniform in the box `[min, max]` (seeded).
    UniformBox {
        /// The lower corner.
        min: Vec<f64>,
        /// The upper corner.
        max: Vec<f64>,
    },
}

impl PositionSpec {
    /// Checks the values for `n` agents in ℝᵈⁱᵐ, keys under `path`.
    pub fn validate(&self, v: &mut Problems, path: &str, n: u32, dim: usize) {
        let point = |v: &mut Problems, key: &str, p: &[f64]| {
            if p.len() != dim || !p.iter().all(|x| x.is_finite()) {
                v.push(key, format!("{p:?}"), format!("{dim} finite coordinates"));
            }
        };
        match self {
            Self::Given { values } => {
                v.count(&format!("{path}.values"), values.len(), n);
                for (k, p) in values.iter().enumerate() {
                    point(v, &format!("{path}.values[{k}]"), p);
                }
            }
            Self::UniformBox { min, max } => {
                point(v, &format!("{path}.min"), min);
                point(v, &format!("{path}.max"), max);
                if min.iter().zip(max).any(|(a, b)| a > b) {
                    v.push(
                        &format!("{path}.max"),
                        format!("{max:?}"),
                        format!("a corner ≥ min = {min:?} in every coordinate"),
                    );
                }
            }
        }
    }

    /// The largest coordinate magnitude of any agent's initial point (the box's
    /// corners bound those drawn in it).
    pub fn extent(&self) -> f64 {
        let max = |p: &[f64]| p.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        match self {
            Self::Given { values } => values.iter().map(|p| max(p)).fold(0.0, f64::max),
            Self::UniformBox { min, max: upper } => max(min).max(max(upper)),
        }
    }

    /// Coordinate `i` of agent `k`'s initial point under `seed`.
    pub fn of(&self, seed: u64, k: u32, dim: usize) -> Vec<f64> {
        match self {
            Self::Given { values } => values
                .get(k as usize)
                .cloned()
                .unwrap_or_else(|| vec![0.0; dim]),
            Self::UniformBox { min, max } => {
                let mut rng = stream(seed, Purpose::InitialConditions, k);
                min.iter()
                    .zip(max)
                    .map(|(a, b)| a + (b - a) * rng.random::<f64>())
                    .collect()
            }
        }
    }
}

/// Initial headings \[rad\].
#[derive(Clone, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum HeadingSpec {
    /// Every agent heading along `+x`.
    #[default]
    Zero,
    /// One heading per agent.
    Given {
        /// One heading per agent \[rad\].
        values: Vec<f64>,
    },
    /// Uniform in `[−π, π)` (seeded).
    Uniform,
}

impl HeadingSpec {
    /// Checks the values for `n` agents, keys under `path`.
    pub fn validate(&self, v: &mut Problems, path: &str, n: u32) {
        if let Self::Given { values } = self {
            v.count(&format!("{path}.values"), values.len(), n);
            for (k, x) in values.iter().enumerate() {
                v.finite(
                    &format!("{path}.values[{k}]"),
                    *x,
                    "a finite heading in rad",
                );
            }
        }
    }

    /// Agent `k`'s initial heading under `seed` (its own stream, apart from its position's).
    pub fn of(&self, seed: u64, k: u32) -> f64 {
        match self {
            Self::Zero => 0.0,
            Self::Given { values } => values.get(k as usize).copied().unwrap_or(0.0),
            Self::Uniform => {
                let mut rng = stream(
                    seed,
                    Purpose::InitialConditions,
                    k.wrapping_add(crate::scenario::MAX_AGENTS + 1),
                );
                std::f64::consts::PI * (2.0 * rng.random::<f64>() - 1.0)
            }
        }
    }
}
