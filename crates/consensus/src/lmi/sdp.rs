//! A small semidefinite-program builder over Clarabel.
//!
//! Every LMI of this module is written as affine symmetric matrices
//! `F(x) = F₀ + Σᵢ xᵢ Fᵢ ≽ 0` in a vector of decision variables `x`, plus linear
//! equalities and non-negativity constraints, and a linear objective `min cᵀx`.
//!
//! Clarabel solves `min ½xᵀPx + qᵀx` subject to `Ax + s = b`, `s ∈ K`. A block
//! `F(x) ≽ 0` becomes `s = svec(F(x)) = svec(F₀) + Σᵢ xᵢ svec(Fᵢ)` in its
//! positive-semidefinite triangle cone: `b = svec(F₀)` and column `i` of `A` is
//! `−svec(Fᵢ)`. Clarabel's `svec` stacks the **upper** triangle **by columns**,
//! `(0,0), (0,1), (1,1), (0,2), (1,2), (2,2), …`, with every off-diagonal entry
//! multiplied by `√2` (so that `svec(X)ᵀsvec(Y) = tr(XY)`); see [`svec`].

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;

/// The position of entry `(row, col)`, `row ≤ col`, of an `n × n` symmetric matrix in
/// Clarabel's vectorized upper triangle (column by column).
///
/// # Examples
/// ```
/// use formation_consensus::lmi::sdp::svec_index;
/// assert_eq!(svec_index(0, 0), 0);
/// assert_eq!(svec_index(0, 1), 1);
/// assert_eq!(svec_index(1, 1), 2);
/// assert_eq!(svec_index(0, 2), 3);
/// ```
pub fn svec_index(row: usize, col: usize) -> usize {
    col * (col + 1) / 2 + row
}

/// The vectorized upper triangle of a symmetric matrix, by columns, off-diagonal
/// entries times `√2`: the layout of Clarabel's positive-semidefinite triangle cone.
/// Reads the upper triangle only.
///
/// # Examples
/// ```
/// use formation_consensus::lmi::sdp::svec;
/// use nalgebra::dmatrix;
/// let s = svec(&dmatrix![1.0, 2.0; 2.0, 3.0]);
/// assert_eq!(s, vec![1.0, 2.0 * 2f64.sqrt(), 3.0]);
/// ```
pub fn svec(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows().min(m.ncols());
    let mut out = Vec::with_capacity(n * (n + 1) / 2);
    for col in 0..n {
        for row in 0..=col {
            let v = m[(row, col)];
            out.push(if row == col {
                v
            } else {
                v * core::f64::consts::SQRT_2
            });
        }
    }
    out
}

/// An affine symmetric matrix `F₀ + Σᵢ xᵢ Fᵢ` of one size (only the upper triangle of
/// each term is read).
#[derive(Clone, Debug, PartialEq)]
pub struct AffineMatrix {
    constant: DMatrix<f64>,
    terms: Vec<(usize, DMatrix<f64>)>,
}

impl AffineMatrix {
    /// The zero matrix of size `n`.
    pub fn zeros(n: usize) -> Self {
        Self {
            constant: DMatrix::zeros(n, n),
            terms: Vec::new(),
        }
    }

    /// The size `n` of the `n × n` matrix.
    pub fn size(&self) -> usize {
        self.constant.nrows()
    }

    /// Adds `m` at block offset `(row, col)` of the constant part (and its transpose at
    /// `(col, row)` when the block is off the diagonal).
    pub fn add_constant(&mut self, row: usize, col: usize, m: &DMatrix<f64>) {
        add_block(&mut self.constant, row, col, m);
    }

    /// Adds `x_var · m` at block offset `(row, col)` (and the transpose at `(col, row)`
    /// off the diagonal).
    pub fn add_term(&mut self, var: usize, row: usize, col: usize, m: &DMatrix<f64>) {
        let n = self.size();
        let pos = if let Some(p) = self.terms.iter().position(|(v, _)| *v == var) {
            p
        } else {
            self.terms.push((var, DMatrix::zeros(n, n)));
            self.terms.len() - 1
        };
        add_block(&mut self.terms[pos].1, row, col, m);
    }

    /// Adds `Σ_{a ≤ b} P_ab E_ab` at block offset `(row, col)` for a symmetric matrix
    /// variable `P` stored from variable `first` on (upper triangle by columns, see
    /// [`SymmetricVariable`]), multiplied on the left by `left` and on the right by
    /// `right`: the term `left · P · right`.
    pub fn add_symmetric(
        &mut self,
        p: &SymmetricVariable,
        row: usize,
        col: usize,
        left: &DMatrix<f64>,
        right: &DMatrix<f64>,
    ) {
        let n = p.size;
        for b in 0..n {
            for a in 0..=b {
                // E_ab = e_a e_bᵀ + e_b e_aᵀ (a ≠ b), e_a e_aᵀ (a = b).
                let mut e = DMatrix::zeros(n, n);
                e[(a, b)] = 1.0;
                e[(b, a)] = 1.0;
                let term = left * e * right;
                if term.iter().any(|v| *v != 0.0) {
                    self.add_term(p.var(a, b), row, col, &term);
                }
            }
        }
    }

    /// `F(x)` at `x`.
    pub fn evaluate(&self, x: &[f64]) -> DMatrix<f64> {
        let mut m = self.constant.clone();
        for (var, f) in &self.terms {
            m += f * x.get(*var).copied().unwrap_or(0.0);
        }
        m
    }
}

fn add_block(target: &mut DMatrix<f64>, row: usize, col: usize, m: &DMatrix<f64>) {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let v = m[(i, j)];
            if v == 0.0 {
                continue;
            }
            target[(row + i, col + j)] += v;
            if row != col {
                target[(col + j, row + i)] += v;
            }
        }
    }
}

/// A symmetric `n × n` matrix variable stored in `n(n+1)/2` consecutive decision
/// variables, upper triangle by columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SymmetricVariable {
    /// Index of its first decision variable.
    pub first: usize,
    /// Its size `n`.
    pub size: usize,
}

impl SymmetricVariable {
    /// The decision variable holding entry `(a, b)` (either order).
    pub fn var(&self, a: usize, b: usize) -> usize {
        self.first + svec_index(a.min(b), a.max(b))
    }

    /// The matrix from a solution vector.
    pub fn value(&self, x: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(self.size, self.size, |a, b| {
            x.get(self.var(a, b)).copied().unwrap_or(f64::NAN)
        })
    }
}

/// A semidefinite program `min cᵀx` subject to affine LMIs `Fₖ(x) ≽ 0`, affine
/// equalities and inequalities `aᵀx ≤ β`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sdp {
    vars: usize,
    objective: Vec<(usize, f64)>,
    equalities: Vec<(Vec<(usize, f64)>, f64)>,
    inequalities: Vec<(Vec<(usize, f64)>, f64)>,
    blocks: Vec<AffineMatrix>,
}

/// What Clarabel returned.
#[derive(Clone, Debug, PartialEq)]
pub struct SdpSolution {
    /// The solver status.
    pub status: SolverStatus,
    /// The primal solution `x`.
    pub x: Vec<f64>,
    /// The primal objective `cᵀx`.
    pub objective: f64,
    /// The dual objective (equal to the primal one at an exact optimum).
    pub dual_objective: f64,
    /// Interior-point iterations.
    pub iterations: u32,
}

impl Sdp {
    /// An empty program.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds `n` scalar decision variables; returns the index of the first.
    pub fn add_variables(&mut self, n: usize) -> usize {
        let first = self.vars;
        self.vars += n;
        first
    }

    /// Adds a symmetric `n × n` matrix variable.
    pub fn add_symmetric(&mut self, n: usize) -> SymmetricVariable {
        SymmetricVariable {
            first: self.add_variables(n * (n + 1) / 2),
            size: n,
        }
    }

    /// Number of decision variables.
    pub fn variables(&self) -> usize {
        self.vars
    }

    /// Adds `coeff · x_var` to the objective (minimized).
    pub fn minimize(&mut self, var: usize, coeff: f64) {
        self.objective.push((var, coeff));
    }

    /// Adds the equality `Σ aᵢ xᵢ = β`.
    pub fn equal(&mut self, terms: Vec<(usize, f64)>, beta: f64) {
        self.equalities.push((terms, beta));
    }

    /// Adds the inequality `Σ aᵢ xᵢ ≤ β`.
    pub fn at_most(&mut self, terms: Vec<(usize, f64)>, beta: f64) {
        self.inequalities.push((terms, beta));
    }

    /// Adds the LMI `F(x) ≽ 0`.
    pub fn psd(&mut self, block: AffineMatrix) {
        self.blocks.push(block);
    }

    /// Solves with Clarabel (quiet, default tolerances, at most `max_iter` iterations).
    ///
    /// # Errors
    /// The solver's setup error as text (a dimension mismatch: a bug of the caller).
    pub fn solve(&self, max_iter: u32) -> Result<SdpSolution, String> {
        let n = self.vars;
        let mut q = vec![0.0; n];
        for &(v, c) in &self.objective {
            if let Some(slot) = q.get_mut(v) {
                *slot += c;
            }
        }
        let (mut rows, mut cols, mut vals, mut b) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut cones = Vec::new();
        let mut row = 0;
        for (group, cone) in [(&self.equalities, 0_u8), (&self.inequalities, 1)] {
            if group.is_empty() {
                continue;
            }
            for (terms, beta) in group {
                for &(v, a) in terms {
                    rows.push(row);
                    cols.push(v);
                    vals.push(a);
                }
                b.push(*beta);
                row += 1;
            }
            cones.push(if cone == 0 {
                SupportedConeT::ZeroConeT(group.len())
            } else {
                SupportedConeT::NonnegativeConeT(group.len())
            });
        }
        for block in &self.blocks {
            let d = block.size();
            b.extend(svec(&block.constant));
            for (var, f) in &block.terms {
                for (k, v) in svec(f).into_iter().enumerate() {
                    if v != 0.0 {
                        rows.push(row + k);
                        cols.push(*var);
                        vals.push(-v);
                    }
                }
            }
            row += d * (d + 1) / 2;
            cones.push(SupportedConeT::PSDTriangleConeT(d));
        }
        let a = CscMatrix::new_from_triplets(row, n, rows, cols, vals);
        let p = CscMatrix::zeros((n, n));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(max_iter)
            .build()
            .map_err(|e| e.to_string())?;
        let mut solver =
            DefaultSolver::new(&p, &q, &a, &b, &cones, settings).map_err(|e| e.to_string())?;
        solver.solve();
        let s = &solver.solution;
        Ok(SdpSolution {
            status: s.status,
            x: s.x.clone(),
            objective: s.obj_val,
            dual_objective: s.obj_val_dual,
            iterations: s.iterations,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    /// `min t` subject to `tI − C ≽ 0` (optimum `λ_max(C)`), with the cone data laid
    /// out by `layout`, straight through Clarabel.
    fn largest_eigenvalue_through(
        layout: fn(&DMatrix<f64>) -> Vec<f64>,
        c: &DMatrix<f64>,
    ) -> (SolverStatus, f64) {
        let n = c.nrows();
        let b: Vec<f64> = layout(&(-c));
        let col: Vec<f64> = layout(&DMatrix::identity(n, n))
            .iter()
            .map(|v| -v)
            .collect();
        let rows: Vec<usize> = (0..col.len()).filter(|&k| col[k] != 0.0).collect();
        let vals: Vec<f64> = rows.iter().map(|&k| col[k]).collect();
        let a = CscMatrix::new(col.len(), 1, vec![0, rows.len()], rows, vals);
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .build()
            .unwrap();
        let cones = [SupportedConeT::PSDTriangleConeT(n)];
        let p = CscMatrix::zeros((1, 1));
        let mut solver = DefaultSolver::new(&p, &[1.0], &a, &b, &cones, settings).unwrap();
        solver.solve();
        (solver.solution.status, solver.solution.x[0])
    }

    /// The lower triangle stacked by columns (off-diagonals × √2): the wrong layout.
    fn lower_by_columns(m: &DMatrix<f64>) -> Vec<f64> {
        let n = m.nrows();
        let mut out = Vec::new();
        for col in 0..n {
            for row in col..n {
                let v = m[(row, col)];
                out.push(if row == col {
                    v
                } else {
                    v * core::f64::consts::SQRT_2
                });
            }
        }
        out
    }

    #[test]
    fn clarabel_reads_svec_as_the_upper_triangle_by_columns() {
        // λ_max = 5. Read in the lower-by-columns order, the identity's (1, 1) lands on
        // the off-diagonal (0, 2) and the cone sees a zero diagonal next to an entry
        // −1: no optimum at 5.
        let c = dmatrix![2.0, 1.0, 0.0; 1.0, 2.0, 0.0; 0.0, 0.0, 5.0];
        let (status, t) = largest_eigenvalue_through(svec, &c);
        assert_eq!(status, SolverStatus::Solved);
        assert!((t - 5.0).abs() < 1e-6, "{t}");
        let (status, t) = largest_eigenvalue_through(lower_by_columns, &c);
        assert!(
            status != SolverStatus::Solved || (t - 5.0).abs() > 1e-3,
            "the lower layout gave the same answer: {status:?} {t}"
        );
    }

    #[test]
    fn an_sdp_with_an_off_diagonal_block_has_the_known_optimum() {
        // min t s.t. [[t, 1, 0], [1, t, 2], [0, 2, t]] ≽ 0 ⇔ t ≥ ‖(1, 2)‖ = √5.
        let mut sdp = Sdp::new();
        let t = sdp.add_variables(1);
        let mut f = AffineMatrix::zeros(3);
        f.add_term(t, 0, 0, &DMatrix::identity(3, 3));
        f.add_constant(0, 1, &dmatrix![1.0]);
        f.add_constant(1, 2, &dmatrix![2.0]);
        sdp.psd(f);
        sdp.minimize(t, 1.0);
        let s = sdp.solve(200).unwrap();
        assert_eq!(s.status, SolverStatus::Solved);
        assert!((s.x[0] - 5f64.sqrt()).abs() < 1e-6, "{}", s.x[0]);
    }

    #[test]
    fn a_symmetric_variable_enters_as_left_p_right() {
        // min tr P s.t. P − I ≽ 0 (2 × 2): P = I, tr = 2; the term L P R with L = R = I.
        let mut sdp = Sdp::new();
        let p = sdp.add_symmetric(2);
        let mut f = AffineMatrix::zeros(2);
        let i2 = DMatrix::identity(2, 2);
        f.add_symmetric(&p, 0, 0, &i2, &i2);
        f.add_constant(0, 0, &(-&i2));
        sdp.psd(f);
        sdp.minimize(p.var(0, 0), 1.0);
        sdp.minimize(p.var(1, 1), 1.0);
        let s = sdp.solve(200).unwrap();
        assert_eq!(s.status, SolverStatus::Solved);
        assert!((p.value(&s.x) - i2).norm() < 1e-6);
    }
}
