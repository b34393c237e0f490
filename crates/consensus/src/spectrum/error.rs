//! The errors of the spectral computations, one enum per operation.

use core::fmt;

/// Options [`EigenOptions::try_new`](super::EigenOptions::try_new) refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum EigenOptionsError {
    /// The tolerance is NaN, not positive, or not below 1.
    Tolerance {
        /// The value given.
        value: f64,
    },
    /// The Krylov basis is smaller than 3 vectors.
    Basis {
        /// The value given.
        value: usize,
    },
    /// The budget allows no operator application.
    MaxApplications {
        /// The value given.
        value: usize,
    },
}

impl fmt::Display for EigenOptionsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Tolerance { value } => {
                write!(f, "tolerance = {value}, expected 0 < tolerance < 1")
            }
            Self::Basis { value } => write!(f, "basis = {value}, expected at least 3"),
            Self::MaxApplications { value } => {
                write!(f, "max_applications = {value}, expected at least 1")
            }
        }
    }
}

impl core::error::Error for EigenOptionsError {}

/// Why [`laplacian_eigenvalues`](super::laplacian_eigenvalues) gave no spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum DenseSpectrumError {
    /// Too many agents for a dense matrix.
    TooLarge {
        /// The number of agents.
        agents: usize,
        /// The most accepted.
        max: usize,
    },
    /// The dense eigensolver did not converge.
    NoConvergence,
}

impl fmt::Display for DenseSpectrumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooLarge { agents, max } => write!(
                f,
                "agents = {agents}, expected at most {max} for a dense eigensolver"
            ),
            Self::NoConvergence => write!(f, "the dense eigensolver did not converge"),
        }
    }
}

impl core::error::Error for DenseSpectrumError {}

/// Why [`fiedler`](super::fiedler) or
/// [`algebraic_connectivity`](super::algebraic_connectivity) gave no `λ₂`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum FiedlerError {
    /// Fewer than two agents: `λ₂` does not exist.
    TooFewAgents {
        /// The number of agents.
        agents: usize,
    },
    /// An edge weight is NaN, infinite, zero or negative.
    BadWeight {
        /// One end of the edge.
        i: u32,
        /// The other end.
        j: u32,
        /// Its weight.
        weight: f64,
    },
    /// The graph is not connected, so `λ₂ = 0` (0 has one eigenvector per component).
    Disconnected {
        /// The number of connected components.
        components: usize,
    },
    /// The Cholesky factorization of the grounded Laplacian failed in rounding.
    NotPositiveDefinite,
    /// The budget of solves ran out before the tolerance was met.
    NoConvergence {
        /// The relative residual reached.
        relative_residual: f64,
        /// The solves used.
        solves: usize,
    },
}

impl fmt::Display for FiedlerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooFewAgents { agents } => {
                write!(f, "agents = {agents}, expected at least 2 for λ₂")
            }
            Self::BadWeight { i, j, weight } => write!(
                f,
                "edge ({i}, {j}) has weight = {weight}, expected a finite weight > 0"
            ),
            Self::Disconnected { components } => write!(
                f,
                "components = {components}, expected a connected graph (λ₂ = 0 otherwise)"
            ),
            Self::NotPositiveDefinite => write!(
                f,
                "the grounded Laplacian is not positive definite in floating point"
            ),
            Self::NoConvergence {
                relative_residual,
                solves,
            } => write!(
                f,
                "no convergence: relative residual = {relative_residual:e} after {solves} solves"
            ),
        }
    }
}

impl core::error::Error for FiedlerError {}

/// Why [`largest_eigenvalue`](super::largest_eigenvalue) gave no `λₙ`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum LargestEigenvalueError {
    /// The graph has no agents.
    NoAgents,
    /// An edge weight is NaN, infinite, zero or negative.
    BadWeight {
        /// One end of the edge.
        i: u32,
        /// The other end.
        j: u32,
        /// Its weight.
        weight: f64,
    },
    /// The budget of operator applications ran out before the tolerance was met.
    NoConvergence {
        /// The relative residual reached.
        relative_residual: f64,
        /// The applications used.
        applications: usize,
    },
}

impl fmt::Display for LargestEigenvalueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoAgents => write!(f, "agents = 0, expected at least one"),
            Self::BadWeight { i, j, weight } => write!(
                f,
                "edge ({i}, {j}) has weight = {weight}, expected a finite weight > 0"
            ),
            Self::NoConvergence {
                relative_residual,
                applications,
            } => write!(
                f,
                "no convergence: relative residual = {relative_residual:e} after {applications} applications"
            ),
        }
    }
}

impl core::error::Error for LargestEigenvalueError {}

/// A vector [`laplacian_residual`](super::laplacian_residual) refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ResidualError {
    /// The vector does not have one entry per agent.
    SizeMismatch {
        /// The number of agents.
        expected: usize,
        /// The vector's length.
        found: usize,
    },
    /// The vector is zero or not finite.
    ZeroVector,
}

impl fmt::Display for ResidualError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::SizeMismatch { expected, found } => write!(
                f,
                "vector length = {found}, expected one entry per agent ({expected})"
            ),
            Self::ZeroVector => write!(f, "the vector is zero or not finite"),
        }
    }
}

impl core::error::Error for ResidualError {}
