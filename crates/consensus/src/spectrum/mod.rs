//! Laplacian spectra: every eigenvalue of a small graph, and for large sparse graphs
//! the algebraic connectivity `λ₂` with its Fiedler vector and the largest
//! eigenvalue `λₙ`.
//!
//! These are the graph quantities of Chapter 4.2: on a connected undirected graph
//! `L 1 = 0` and `0 < λ₂ ≤ … ≤ λₙ` (the properties before (4.13)), so every `x`
//! splits as `x = (μ/√n) 1 + Σⱼ νⱼ vⱼ` (4.13); `λ₂` bounds the consensus part of
//! `V̇` in (4.55) and the rates (4.23)–(4.24) use `λ₂` and `λₙ`; (5.19)–(5.20) ask
//! for `k₂ ≥ k₃/λ₂`.
//!
//! | function | method | cost |
//! |---|---|---|
//! | [`laplacian_eigenvalues`] | dense symmetric eigensolver | `O(n³)`, n ≤ 8192 |
//! | [`fiedler`], [`algebraic_connectivity`] | Lanczos on the grounded pseudo-inverse `L⁺` | one sparse Cholesky + two triangular solves per step |
//! | [`largest_eigenvalue`] | Lanczos on `L`, then shift-invert if needed | products with `L`, then solves |
//! | [`laplacian_residual`] | `‖Lv − λv‖/‖v‖` | `O(agents + edges)` |
//!
//! Everything is sequential and deterministic: the same graph gives the same bits.
//!
//! # Misprints
//! After (4.24) the thesis calls `λₙ` "the n-th largest eigenvalue of the Laplacian",
//! which would be the smallest, `λ₁ = 0`. The bound (4.41),
//! `η̃ᵀ(L ⊗ I)²η̃ ≤ λₙ η̃ᵀ(L ⊗ I)η̃`, needs the largest: here `λₙ = λ_max(L)`.

mod dense;
mod error;
mod krylov;
mod sparse;

pub use dense::{DENSE_MAX_AGENTS, laplacian_eigenvalues};
pub use error::{
    DenseSpectrumError, EigenOptionsError, FiedlerError, LargestEigenvalueError, ResidualError,
};
pub use sparse::{
    Fiedler, Largest, algebraic_connectivity, fiedler, laplacian_residual, largest_eigenvalue,
};

/// Accuracy and budget of the sparse eigensolvers ([`fiedler`],
/// [`largest_eigenvalue`]), validated once by [`EigenOptions::try_new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EigenOptions {
    tolerance: f64,
    basis: usize,
    max_applications: usize,
}

impl Default for EigenOptions {
    /// Relative tolerance 10⁻¹⁰, a Krylov basis of 24 vectors, at most 3000
    /// operator applications.
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            basis: 24,
            max_applications: 3000,
        }
    }
}

impl EigenOptions {
    /// Options with relative `tolerance` (stop when the Lanczos residual of the
    /// operator is at most `tolerance` times its Ritz value, which bounds the relative
    /// error of the eigenvalue), a Krylov `basis` of that many vectors before each
    /// restart (memory `basis + 1` vectors of length `n`), and at most
    /// `max_applications` operator applications (solves or products).
    ///
    /// # Errors
    /// [`EigenOptionsError::Tolerance`] unless `0 < tolerance < 1` (NaN refused),
    /// [`EigenOptionsError::Basis`] below 3, [`EigenOptionsError::MaxApplications`]
    /// for 0.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::spectrum::EigenOptions;
    /// assert!(EigenOptions::try_new(1e-12, 32, 5000).is_ok());
    /// assert!(EigenOptions::try_new(f64::NAN, 32, 5000).is_err());
    /// ```
    pub fn try_new(
        tolerance: f64,
        basis: usize,
        max_applications: usize,
    ) -> Result<Self, EigenOptionsError> {
        if !(tolerance > 0.0 && tolerance < 1.0) {
            return Err(EigenOptionsError::Tolerance { value: tolerance });
        }
        if basis < 3 {
            return Err(EigenOptionsError::Basis { value: basis });
        }
        if max_applications == 0 {
            return Err(EigenOptionsError::MaxApplications {
                value: max_applications,
            });
        }
        Ok(Self {
            tolerance,
            basis,
            max_applications,
        })
    }

    /// The relative tolerance.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The Krylov basis size.
    pub fn basis(&self) -> usize {
        self.basis
    }

    /// The budget of operator applications.
    pub fn max_applications(&self) -> usize {
        self.max_applications
    }

    pub(crate) fn settings(&self) -> krylov::Settings {
        krylov::Settings {
            basis: self.basis,
            tolerance: self.tolerance,
            max_applications: self.max_applications,
        }
    }
}
