//! The polytopic agent model (5.1)–(5.6) as the synthesis sees it.

use nalgebra::DMatrix;

use super::error::PolytopeError;
use super::linalg::{eigenvalues, pbh_margin};

/// The model of one agent, identical for every agent of the network:
///
/// ```text
/// ẋᵢ = A(ρ) xᵢ + B uᵢ + B₁ f(xᵢ) + D ωᵢ,   zᵢ = C (xᵢ − x̄)             (5.1), (5.4), (5.6)
/// A(ρ) = Σₖ ρₖ Aₖ,  ρₖ ≥ 0,  Σₖ ρₖ = 1                                  (5.3)
/// ‖f(x) − f(y)‖ ≤ k₁ ‖x − y‖                                             (5.2)
/// ```
///
/// with `xᵢ ∈ ℝⁿ`, `uᵢ ∈ ℝᵐ`, `f: ℝⁿ → ℝ^q`, `ωᵢ ∈ ℝʷ`, `zᵢ ∈ ℝᵖ`; `x̄` is the
/// network average. Validated once by [`PolytopeBuilder::build`]: shapes, finite
/// entries, `k₁ ≥ 0`, and every pair `(Aₖ, B)` stabilizable (no gain can stabilize a
/// vertex whose unstable mode `B` cannot move).
///
/// # Examples
/// ```
/// use formation_consensus::lmi::Polytope;
/// use nalgebra::dmatrix;
/// let model = Polytope::builder(
///     vec![dmatrix![0.0, 1.0; 0.0, 0.0], dmatrix![0.0, 1.0; -1.0, 0.5]],
///     dmatrix![0.0; 1.0],
/// )
/// .nonlinearity(dmatrix![0.0; 1.0], 0.2)
/// .build()?;
/// assert_eq!((model.states(), model.inputs(), model.vertices().len()), (2, 1, 2));
/// # Ok::<(), formation_consensus::lmi::PolytopeError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Polytope {
    vertices: Vec<DMatrix<f64>>,
    b: DMatrix<f64>,
    b1: DMatrix<f64>,
    lipschitz: f64,
    d: DMatrix<f64>,
    c: DMatrix<f64>,
}

/// Collects the matrices of a [`Polytope`]; [`PolytopeBuilder::build`] validates them.
#[derive(Clone, Debug, PartialEq)]
pub struct PolytopeBuilder {
    vertices: Vec<DMatrix<f64>>,
    b: DMatrix<f64>,
    b1: Option<DMatrix<f64>>,
    lipschitz: f64,
    d: Option<DMatrix<f64>>,
    c: Option<DMatrix<f64>>,
}

impl Polytope {
    /// Starts a model from the vertices `A₁ … A_p` (each `n × n`) and the input matrix
    /// `B` (`n × m`). Without further calls: no nonlinearity (`k₁ = 0`), no disturbance
    /// (`D = 0`, one channel), performance output `z = x − x̄` (`C = I`).
    pub fn builder(vertices: Vec<DMatrix<f64>>, b: DMatrix<f64>) -> PolytopeBuilder {
        PolytopeBuilder {
            vertices,
            b,
            b1: None,
            lipschitz: 0.0,
            d: None,
            c: None,
        }
    }

    /// The state dimension `n`.
    pub fn states(&self) -> usize {
        self.b.nrows()
    }

    /// The input dimension `m`.
    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }

    /// The vertices `Aₖ`.
    pub fn vertices(&self) -> &[DMatrix<f64>] {
        &self.vertices
    }

    /// `B`.
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// `B₁`, the input matrix of the nonlinearity.
    pub fn b1(&self) -> &DMatrix<f64> {
        &self.b1
    }

    /// The Lipschitz constant `k₁` of `f` (5.2).
    pub fn lipschitz(&self) -> f64 {
        self.lipschitz
    }

    /// `D`, the disturbance input matrix (5.4).
    pub fn d(&self) -> &DMatrix<f64> {
        &self.d
    }

    /// `C`, the performance output matrix (5.6).
    pub fn c(&self) -> &DMatrix<f64> {
        &self.c
    }

    /// `A(ρ) = Σₖ ρₖ Aₖ` for weights `ρₖ ≥ 0` (normalized to sum 1 here); `None` if
    /// `rho` has the wrong length, a negative or non-finite entry, or sums to zero.
    pub fn interior(&self, rho: &[f64]) -> Option<DMatrix<f64>> {
        if rho.len() != self.vertices.len() || rho.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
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
}

impl PolytopeBuilder {
    /// The Lipschitz nonlinearity `B₁ f(x)` with `‖f(x) − f(y)‖ ≤ k₁‖x − y‖`
    /// (`B₁`: `n × q`).
    #[must_use]
    pub fn nonlinearity(mut self, b1: DMatrix<f64>, lipschitz: f64) -> Self {
        self.b1 = Some(b1);
        self.lipschitz = lipschitz;
        self
    }

    /// The disturbance input `D ωᵢ` (`D`: `n × w`).
    #[must_use]
    pub fn disturbance(mut self, d: DMatrix<f64>) -> Self {
        self.d = Some(d);
        self
    }

    /// The performance output `zᵢ = C (xᵢ − x̄)` (`C`: `p × n`).
    #[must_use]
    pub fn performance(mut self, c: DMatrix<f64>) -> Self {
        self.c = Some(c);
        self
    }

    /// Validates the model.
    ///
    /// # Errors
    /// [`PolytopeError::NoVertex`], [`PolytopeError::Shape`] (every `Aₖ` must be
    /// `n × n`, `B₁` and `D` must have `n` rows, `C` must have `n` columns, with `n` the
    /// rows of `B`), [`PolytopeError::NotFinite`], [`PolytopeError::Lipschitz`] and
    /// [`PolytopeError::NotStabilizable`].
    pub fn build(self) -> Result<Polytope, PolytopeError> {
        let n = self.b.nrows();
        if self.vertices.is_empty() {
            return Err(PolytopeError::NoVertex);
        }
        let b1 = self.b1.unwrap_or_else(|| DMatrix::zeros(n, 1));
        let d = self.d.unwrap_or_else(|| DMatrix::zeros(n, 1));
        let c = self.c.unwrap_or_else(|| DMatrix::identity(n, n));
        let shape = |matrix, index, m: &DMatrix<f64>, rows, cols| {
            let ok = m.nrows() == rows && (cols == usize::MAX || m.ncols() == cols);
            if ok && m.ncols() > 0 {
                Ok(())
            } else {
                Err(PolytopeError::Shape {
                    matrix,
                    index,
                    expected_rows: rows,
                    expected_cols: cols,
                    rows: m.nrows(),
                    cols: m.ncols(),
                })
            }
        };
        if n == 0 || self.b.ncols() == 0 {
            return Err(PolytopeError::Shape {
                matrix: "B",
                index: 0,
                expected_rows: n.max(1),
                expected_cols: usize::MAX,
                rows: self.b.nrows(),
                cols: self.b.ncols(),
            });
        }
        for (k, a) in self.vertices.iter().enumerate() {
            shape("A", k, a, n, n)?;
        }
        shape("B1", 0, &b1, n, usize::MAX)?;
        shape("D", 0, &d, n, usize::MAX)?;
        if c.ncols() != n || c.nrows() == 0 {
            return Err(PolytopeError::Shape {
                matrix: "C",
                index: 0,
                expected_rows: c.nrows().max(1),
                expected_cols: n,
                rows: c.nrows(),
                cols: c.ncols(),
            });
        }
        let finite = |m: &DMatrix<f64>| m.iter().all(|v| v.is_finite());
        for (k, a) in self.vertices.iter().enumerate() {
            if !finite(a) {
                return Err(PolytopeError::NotFinite {
                    matrix: "A",
                    index: k,
                });
            }
        }
        for (name, m) in [("B", &self.b), ("B1", &b1), ("D", &d), ("C", &c)] {
            if !finite(m) {
                return Err(PolytopeError::NotFinite {
                    matrix: name,
                    index: 0,
                });
            }
        }
        if !(self.lipschitz.is_finite() && self.lipschitz >= 0.0) {
            return Err(PolytopeError::Lipschitz {
                value: self.lipschitz,
            });
        }
        for (k, a) in self.vertices.iter().enumerate() {
            let scale = 1.0 + a.norm() + self.b.norm();
            for lambda in eigenvalues(a) {
                let margin = pbh_margin(a, &self.b, lambda);
                if lambda.re >= 0.0 && !(margin.is_finite() && margin > 1e-9 * scale) {
                    return Err(PolytopeError::NotStabilizable {
                        vertex: k,
                        re: lambda.re,
                        im: lambda.im,
                    });
                }
            }
        }
        Ok(Polytope {
            vertices: self.vertices,
            b: self.b,
            b1,
            lipschitz: self.lipschitz,
            d,
            c,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    fn b() -> DMatrix<f64> {
        dmatrix![0.0; 1.0]
    }

    #[test]
    fn mismatched_sizes_are_named() {
        let e = Polytope::builder(vec![dmatrix![0.0, 1.0; 0.0, 0.0], dmatrix![1.0]], b())
            .build()
            .unwrap_err();
        assert!(
            matches!(
                e,
                PolytopeError::Shape {
                    matrix: "A",
                    index: 1,
                    ..
                }
            ),
            "{e}"
        );
        assert_eq!(e.to_string(), "A_1 is 1 × 1, expected 2 × 2");
        let e = Polytope::builder(vec![dmatrix![0.0, 1.0; 0.0, 0.0]], b())
            .performance(dmatrix![1.0, 0.0, 0.0])
            .build()
            .unwrap_err();
        assert!(matches!(e, PolytopeError::Shape { matrix: "C", .. }), "{e}");
        assert_eq!(
            Polytope::builder(vec![], b()).build().unwrap_err(),
            PolytopeError::NoVertex
        );
    }

    #[test]
    fn nan_entries_and_bad_lipschitz_constants_are_refused() {
        let e = Polytope::builder(vec![dmatrix![0.0, f64::NAN; 0.0, 0.0]], b())
            .build()
            .unwrap_err();
        assert_eq!(
            e,
            PolytopeError::NotFinite {
                matrix: "A",
                index: 0
            }
        );
        let e = Polytope::builder(vec![dmatrix![0.0, 1.0; 0.0, 0.0]], b())
            .nonlinearity(dmatrix![1.0; 0.0], -1.0)
            .build()
            .unwrap_err();
        assert!(e.to_string().contains("k1 = -1"), "{e}");
    }

    #[test]
    fn a_non_stabilizable_vertex_is_refused() {
        // The first state is unstable (λ = 1) and not reached by B.
        let e = Polytope::builder(
            vec![dmatrix![0.0, 1.0; 0.0, 0.0], dmatrix![1.0, 0.0; 0.0, -1.0]],
            b(),
        )
        .build()
        .unwrap_err();
        assert!(
            matches!(e, PolytopeError::NotStabilizable { vertex: 1, .. }),
            "{e}"
        );
        // A stable uncontrollable mode is fine.
        assert!(
            Polytope::builder(vec![dmatrix![-1.0, 0.0; 0.0, 0.0]], b())
                .build()
                .is_ok()
        );
    }

    #[test]
    fn interior_points_are_convex_combinations() {
        let p = Polytope::builder(
            vec![dmatrix![0.0, 1.0; 0.0, 0.0], dmatrix![0.0, 1.0; -2.0, 0.0]],
            b(),
        )
        .build()
        .unwrap();
        let a = p.interior(&[1.0, 3.0]).unwrap();
        assert!((a - dmatrix![0.0, 1.0; -1.5, 0.0]).norm() < 1e-15);
        assert!(p.interior(&[1.0]).is_none());
        assert!(p.interior(&[-1.0, 2.0]).is_none());
    }
}
