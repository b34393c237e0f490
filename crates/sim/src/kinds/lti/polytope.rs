//! The `[polytope]` section: the agent model (5.1)–(5.6) as written in a scenario or a
//! design file, with its validation.
//!
//! ```toml
//! [polytope]
//! # The vertices A₁ … A_p of A(ρ) (5.3), each n × n, as rows.
//! vertices = [
//!     [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.1, 0.2, -0.5]],
//!     [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-0.5, -1.0, -0.5]],
//! ]
//! b = [[0.0], [0.0], [1.0]]                  # n × m
//! d = [[0.0], [1.0], [0.5]]                  # optional disturbance input, n × w (w ≤ 3)
//! c = [[1.0, 0.0, 0.0]]                      # optional performance output, p × n
//!
//! [polytope.nonlinearity]                    # optional B₁ f(x), ‖f(x) − f(y)‖ ≤ k₁‖x − y‖
//! b1 = [[0.0], [0.0], [1.0]]                 # n × q (q ≤ n)
//! lipschitz = 0.3                            # k₁
//! function = "sin"                           # fⱼ(x) = k₁ sin(xⱼ); or "tanh"
//! ```

use formation_so3::nalgebra::DMatrix;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::scenario::Problems;

/// The largest state dimension `n` the simulator builds agents for.
pub const MAX_STATES: usize = 6;

/// The most disturbance channels `w` (the simulator's disturbances are 3-vectors).
pub const MAX_DISTURBANCES: usize = 3;

/// A matrix written as its rows.
pub type Rows = Vec<Vec<f64>>;

/// The `[polytope]` section as written.
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PolytopeSpec {
    /// The vertices `Aₖ`, each `n × n`.
    pub vertices: Vec<Rows>,
    /// `B`, `n × m`.
    pub b: Rows,
    /// The Lipschitz nonlinearity `B₁ f(x)` (none if absent).
    #[serde(default)]
    pub nonlinearity: Option<NonlinearitySpec>,
    /// `D`, `n × w` (no disturbance input if absent).
    #[serde(default)]
    pub d: Option<Rows>,
    /// `C`, `p × n` (`z = x − x̄` if absent).
    #[serde(default)]
    pub c: Option<Rows>,
}

/// `B₁ f(x)` with `f` Lipschitz with constant `k₁` (5.2).
#[derive(Clone, Debug, Deserialize, Serialize, JsonSchema, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NonlinearitySpec {
    /// `B₁`, `n × q`.
    pub b1: Rows,
    /// `k₁ ≥ 0`.
    #[schemars(range(min = 0))]
    pub lipschitz: f64,
    /// The function the agents have (the synthesis knows only `k₁`).
    #[serde(default)]
    pub function: Nonlinearity,
}

/// The nonlinearity `f: ℝⁿ → ℝ^q` of the simulated agents: componentwise on the first
/// `q` states, scaled by `k₁`, so its Lipschitz constant is `k₁`.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Nonlinearity {
    /// `fⱼ(x) = k₁ sin(xⱼ)`.
    #[default]
    Sin,
    /// `fⱼ(x) = k₁ tanh(xⱼ)`.
    Tanh,
}

/// The model's matrices, checked: shapes, finite entries, `k₁ ≥ 0`, and the sizes the
/// simulator supports.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrices {
    /// `Aₖ`.
    pub vertices: Vec<DMatrix<f64>>,
    /// `B`.
    pub b: DMatrix<f64>,
    /// `B₁` (`n × 1` zero without a nonlinearity).
    pub b1: DMatrix<f64>,
    /// `k₁`.
    pub lipschitz: f64,
    /// The simulated `f`.
    pub function: Nonlinearity,
    /// `D` (`n × 1` zero without a disturbance input).
    pub d: DMatrix<f64>,
    /// `C`.
    pub c: DMatrix<f64>,
}

impl Matrices {
    /// The state dimension `n`.
    pub fn states(&self) -> usize {
        self.b.nrows()
    }

    /// The input dimension `m`.
    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }

    /// `A(ρ) = Σₖ ρₖ Aₖ / Σₖ ρₖ`; `None` for weights of the wrong length, negative or
    /// not finite, or summing to zero.
    pub fn interior(&self, rho: &[f64]) -> Option<DMatrix<f64>> {
        if rho.len() != self.vertices.len() || !rho.iter().all(|r| r.is_finite() && *r >= 0.0) {
            return None;
        }
        let total: f64 = rho.iter().sum();
        if total <= 0.0 {
            return None;
        }
        let n = self.states();
        Some(
            self.vertices
                .iter()
                .zip(rho)
                .fold(DMatrix::zeros(n, n), |acc, (a, r)| acc + a * (r / total)),
        )
    }

    /// The model for the synthesis; its validation adds the stabilizability of every
    /// `(Aₖ, B)`.
    ///
    /// # Errors
    /// The [`PolytopeError`](formation_consensus::lmi::PolytopeError) of the builder.
    #[cfg(feature = "synthesis")]
    pub fn polytope(
        &self,
    ) -> Result<formation_consensus::lmi::Polytope, formation_consensus::lmi::PolytopeError> {
        formation_consensus::lmi::Polytope::builder(self.vertices.clone(), self.b.clone())
            .nonlinearity(self.b1.clone(), self.lipschitz)
            .disturbance(self.d.clone())
            .performance(self.c.clone())
            .build()
    }
}

/// `rows` as a matrix if every row has the same length and every entry is finite.
fn matrix(v: &mut Problems, path: &str, rows: &Rows) -> Option<DMatrix<f64>> {
    let cols = rows.first().map_or(0, Vec::len);
    if rows.is_empty() || cols == 0 || rows.iter().any(|r| r.len() != cols) {
        v.push(
            path,
            format!("{rows:?}"),
            "a matrix as a non-empty list of rows of one length",
        );
        return None;
    }
    if !rows.iter().flatten().all(|x| x.is_finite()) {
        v.push(path, format!("{rows:?}"), "finite entries");
        return None;
    }
    Some(DMatrix::from_fn(rows.len(), cols, |i, j| rows[i][j]))
}

/// Checks that `m` is `rows × cols` (`None`: any number of that side).
fn shape(
    v: &mut Problems,
    path: &str,
    m: &DMatrix<f64>,
    rows: Option<usize>,
    cols: Option<usize>,
) -> bool {
    let ok = rows.is_none_or(|r| m.nrows() == r) && cols.is_none_or(|c| m.ncols() == c);
    if !ok {
        let side = |s: Option<usize>| s.map_or_else(|| "any".to_owned(), |s| s.to_string());
        v.push(
            path,
            format!("{} × {}", m.nrows(), m.ncols()),
            format!("a {} × {} matrix", side(rows), side(cols)),
        );
    }
    ok
}

impl PolytopeSpec {
    /// The checked matrices, every problem pushed to `v` under `path` (`"polytope"`).
    pub fn build(&self, v: &mut Problems, path: &str) -> Option<Matrices> {
        let before = v.0.len();
        let b = matrix(v, &format!("{path}.b"), &self.b)?;
        let (n, m) = (b.nrows(), b.ncols());
        if n > MAX_STATES {
            v.push(
                &format!("{path}.b"),
                format!("{n} rows"),
                format!("at most {MAX_STATES} states"),
            );
        }
        if m > n {
            v.push(
                &format!("{path}.b"),
                format!("{n} × {m}"),
                "no more inputs than states",
            );
        }
        if self.vertices.is_empty() {
            v.push(&format!("{path}.vertices"), "[]", "at least one vertex");
        }
        let mut vertices = Vec::new();
        for (k, a) in self.vertices.iter().enumerate() {
            let key = format!("{path}.vertices[{k}]");
            if let Some(a) = matrix(v, &key, a)
                && shape(v, &key, &a, Some(n), Some(n))
            {
                vertices.push(a);
            }
        }
        let (b1, lipschitz, function) = match &self.nonlinearity {
            None => (DMatrix::zeros(n, 1), 0.0, Nonlinearity::Sin),
            Some(f) => {
                let key = format!("{path}.nonlinearity.b1");
                let b1 = matrix(v, &key, &f.b1).filter(|b1| shape(v, &key, b1, Some(n), None));
                if let Some(b1) = &b1
                    && b1.ncols() > n
                {
                    v.push(
                        &key,
                        format!("{n} × {}", b1.ncols()),
                        "no more columns than states (fⱼ acts on xⱼ)",
                    );
                }
                v.non_negative(
                    &format!("{path}.nonlinearity.lipschitz"),
                    f.lipschitz,
                    "a finite Lipschitz constant ≥ 0",
                );
                (b1?, f.lipschitz, f.function)
            }
        };
        let d = match &self.d {
            None => DMatrix::zeros(n, 1),
            Some(d) => {
                let key = format!("{path}.d");
                let d = matrix(v, &key, d).filter(|d| shape(v, &key, d, Some(n), None))?;
                if d.ncols() > MAX_DISTURBANCES {
                    v.push(
                        &key,
                        format!("{n} × {}", d.ncols()),
                        format!("at most {MAX_DISTURBANCES} disturbance channels"),
                    );
                }
                d
            }
        };
        let c = match &self.c {
            None => DMatrix::identity(n, n),
            Some(c) => {
                let key = format!("{path}.c");
                matrix(v, &key, c).filter(|c| shape(v, &key, c, None, Some(n)))?
            }
        };
        (v.0.len() == before).then_some(Matrices {
            vertices,
            b,
            b1,
            lipschitz,
            function,
            d,
            c,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> PolytopeSpec {
        toml::from_str(text).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn every_bad_matrix_is_named_by_its_key() {
        let s = spec(
            "vertices = [[[1.0, 0.0], [0.0, 1.0]], [[1.0]]]\nb = [[0.0], [1.0]]\n\
             d = [[0.0, 1.0, 2.0, 3.0], [1.0, 0.0, 0.0, 0.0]]\nc = [[1.0, 0.0, 0.0]]",
        );
        let mut v = Problems::default();
        assert!(s.build(&mut v, "polytope").is_none());
        let keys: Vec<&str> = v.0.iter().map(|p| p.path.as_str()).collect();
        assert_eq!(keys, ["polytope.vertices[1]", "polytope.d", "polytope.c"]);
    }

    #[test]
    fn ragged_and_non_finite_rows_are_refused() {
        let mut v = Problems::default();
        assert!(matrix(&mut v, "m", &vec![vec![1.0, 2.0], vec![3.0]]).is_none());
        assert!(matrix(&mut v, "m", &vec![vec![f64::NAN]]).is_none());
        assert_eq!(v.0.len(), 2);
    }
}
