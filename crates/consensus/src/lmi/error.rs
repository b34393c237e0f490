//! The errors of the model validation and of the synthesis.

use core::fmt;

/// A polytopic agent model that [`crate::lmi::PolytopeBuilder::build`] refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum PolytopeError {
    /// The polytope has no vertex.
    NoVertex,
    /// A matrix has the wrong shape.
    Shape {
        /// The matrix: `"A"` (a vertex), `"B"`, `"B1"`, `"D"` or `"C"`.
        matrix: &'static str,
        /// Its index (the vertex number for `"A"`, else 0).
        index: usize,
        /// Expected rows.
        expected_rows: usize,
        /// Expected columns (`usize::MAX` where any number is allowed).
        expected_cols: usize,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// A matrix has a NaN or infinite entry.
    NotFinite {
        /// The matrix.
        matrix: &'static str,
        /// Its index (the vertex number for `"A"`, else 0).
        index: usize,
    },
    /// The Lipschitz constant `k₁` of (5.2) is NaN, infinite or negative.
    Lipschitz {
        /// Its value.
        value: f64,
    },
    /// The pair `(A_k, B)` of a vertex is not stabilizable: a mode with `Re λ ≥ 0` that
    /// `B` cannot move (PBH test). No gain of the form (5.7) can stabilize the
    /// disagreement at that vertex.
    NotStabilizable {
        /// The vertex.
        vertex: usize,
        /// Real part of the uncontrollable eigenvalue.
        re: f64,
        /// Its imaginary part.
        im: f64,
    },
}

impl fmt::Display for PolytopeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NoVertex => write!(f, "the polytope has no vertex A_k"),
            Self::Shape {
                matrix,
                index,
                expected_rows,
                expected_cols,
                rows,
                cols,
            } => {
                let name = if matrix == "A" {
                    format!("A_{index}")
                } else {
                    matrix.to_string()
                };
                if expected_cols == usize::MAX {
                    write!(
                        f,
                        "{name} is {rows} × {cols}, expected {expected_rows} rows"
                    )
                } else {
                    write!(
                        f,
                        "{name} is {rows} × {cols}, expected {expected_rows} × {expected_cols}"
                    )
                }
            }
            Self::NotFinite { matrix, index } => {
                if matrix == "A" {
                    write!(f, "A_{index} has a NaN or infinite entry")
                } else {
                    write!(f, "{matrix} has a NaN or infinite entry")
                }
            }
            Self::Lipschitz { value } => write!(
                f,
                "Lipschitz constant k1 = {value}, expected a finite value ≥ 0"
            ),
            Self::NotStabilizable { vertex, re, im } => write!(
                f,
                "(A_{vertex}, B) is not stabilizable: the mode {re} + {im}j cannot be moved by B"
            ),
        }
    }
}

impl core::error::Error for PolytopeError {}

/// Why a Laplacian spectrum was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SpectrumError {
    /// The graph has fewer than two agents.
    TooFewAgents {
        /// Its number of agents.
        agents: usize,
    },
    /// `λ₂ ≤ 0` (within rounding): the graph is not connected.
    NotConnected {
        /// The computed `λ₂`.
        lambda2: f64,
    },
    /// `λ₂` or `λₙ` is NaN or infinite, or `λₙ < λ₂`.
    Invalid {
        /// `λ₂`.
        lambda2: f64,
        /// `λₙ`.
        lambda_max: f64,
    },
    /// The eigenvalue iteration failed.
    Eigenvalues,
}

impl fmt::Display for SpectrumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::TooFewAgents { agents } => {
                write!(f, "the graph has {agents} agent(s), expected at least 2")
            }
            Self::NotConnected { lambda2 } => write!(
                f,
                "lambda2 = {lambda2}: the graph is not connected (expected lambda2 > 0)"
            ),
            Self::Invalid {
                lambda2,
                lambda_max,
            } => write!(
                f,
                "lambda2 = {lambda2}, lambda_max = {lambda_max}: expected 0 < lambda2 ≤ lambda_max, finite"
            ),
            Self::Eigenvalues => write!(f, "the Laplacian eigenvalues could not be computed"),
        }
    }
}

impl core::error::Error for SpectrumError {}

/// How Clarabel stopped when it did not solve the program.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SolverFailure {
    /// Iteration or time limit.
    Limit,
    /// Numerical error or insufficient progress.
    Numerical,
    /// The program itself was reported infeasible or unbounded (the margin form is
    /// always feasible and bounded, so this is a numerical failure too).
    Certificate,
    /// The program could not be set up (a dimension mismatch).
    Setup,
}

impl fmt::Display for SolverFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Limit => "iteration limit",
            Self::Numerical => "numerical error",
            Self::Certificate => "infeasibility certificate on an always-feasible program",
            Self::Setup => "setup error",
        })
    }
}

/// A synthesis that returned no gain.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum DesignError {
    /// The agent model was refused.
    Polytope(PolytopeError),
    /// The network was refused.
    Spectrum(SpectrumError),
    /// An option is out of range.
    Option {
        /// The option's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The LMIs have no solution in the search region: the best margin `t*` of
    /// `F_k(X) ≼ −t I` over the region is not positive. Clarabel solved the margin
    /// program to optimality (the duality gap is below `gap`), so no decision variable in
    /// the region satisfies the strict LMIs: a certified infeasibility, not a gain.
    Infeasible {
        /// The optimal margin `t*` (≤ the acceptance threshold).
        margin: f64,
        /// The final duality gap `|primal − dual|` of the margin program.
        gap: f64,
    },
    /// Clarabel stopped without an optimum.
    Solver {
        /// How it stopped.
        failure: SolverFailure,
        /// Iterations done.
        iterations: u32,
    },
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Polytope(e) => write!(f, "agent model: {e}"),
            Self::Spectrum(e) => write!(f, "network: {e}"),
            Self::Option { name, value } => write!(f, "option {name} = {value} is out of range"),
            Self::Infeasible { margin, gap } => write!(
                f,
                "the LMIs are infeasible in the search region: best margin t* = {margin:e} (duality gap {gap:e})"
            ),
            Self::Solver {
                failure,
                iterations,
            } => write!(
                f,
                "the SDP solver stopped after {iterations} iterations: {failure}"
            ),
        }
    }
}

impl core::error::Error for DesignError {}

impl From<PolytopeError> for DesignError {
    fn from(e: PolytopeError) -> Self {
        Self::Polytope(e)
    }
}

impl From<SpectrumError> for DesignError {
    fn from(e: SpectrumError) -> Self {
        Self::Spectrum(e)
    }
}
