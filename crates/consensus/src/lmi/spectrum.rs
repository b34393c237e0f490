//! The Laplacian eigenvalues the synthesis and its verification need.

use super::error::SpectrumError;
use super::linalg::symmetric_eigenvalues;
use crate::graph::Graph;

/// The nonzero Laplacian eigenvalues `λ₂ ≤ … ≤ λₙ` of a connected undirected graph.
///
/// The synthesis needs `λ₂` only (the decoupling (5.18)), so a large network can pass
/// its `λ₂` and `λₙ` directly ([`LaplacianSpectrum::from_bounds`]); the verification
/// checks every eigenvalue it is given.
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::lmi::LaplacianSpectrum;
/// let s = LaplacianSpectrum::from_graph(&Graph::complete(4))?;
/// assert!((s.lambda2() - 4.0).abs() < 1e-12 && (s.lambda_max() - 4.0).abs() < 1e-12);
/// # Ok::<(), formation_consensus::lmi::SpectrumError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct LaplacianSpectrum {
    nonzero: Vec<f64>,
}

impl LaplacianSpectrum {
    /// The spectrum of the graph's Laplacian (dense eigenvalues: `O(n³)`).
    ///
    /// # Errors
    /// [`SpectrumError::TooFewAgents`], [`SpectrumError::NotConnected`] (`λ₂` below
    /// `10⁻⁹ · λₙ`), [`SpectrumError::Eigenvalues`].
    pub fn from_graph(graph: &Graph) -> Result<Self, SpectrumError> {
        let n = graph.len();
        if n < 2 {
            return Err(SpectrumError::TooFewAgents { agents: n });
        }
        let ev = symmetric_eigenvalues(&graph.laplacian());
        if ev.len() != n {
            return Err(SpectrumError::Eigenvalues);
        }
        let lambda_max = ev.last().copied().unwrap_or(0.0);
        let lambda2 = ev.get(1).copied().unwrap_or(0.0);
        if !(lambda2.is_finite() && lambda2 > 1e-9 * lambda_max.max(1e-300)) {
            return Err(SpectrumError::NotConnected { lambda2 });
        }
        Ok(Self {
            nonzero: ev.into_iter().skip(1).collect(),
        })
    }

    /// The spectrum known only by its ends `λ₂` and `λₙ`.
    ///
    /// # Errors
    /// [`SpectrumError::NotConnected`] for `λ₂ ≤ 0`; [`SpectrumError::Invalid`] for a
    /// non-finite value or `λₙ < λ₂`.
    pub fn from_bounds(lambda2: f64, lambda_max: f64) -> Result<Self, SpectrumError> {
        if !(lambda2.is_finite() && lambda_max.is_finite() && lambda_max >= lambda2) {
            return Err(SpectrumError::Invalid {
                lambda2,
                lambda_max,
            });
        }
        if lambda2 <= 0.0 {
            return Err(SpectrumError::NotConnected { lambda2 });
        }
        Ok(Self {
            nonzero: vec![lambda2, lambda_max],
        })
    }

    /// `λ₂`, the algebraic connectivity.
    pub fn lambda2(&self) -> f64 {
        self.nonzero.first().copied().unwrap_or(f64::NAN)
    }

    /// `λₙ`, the largest eigenvalue.
    pub fn lambda_max(&self) -> f64 {
        self.nonzero.last().copied().unwrap_or(f64::NAN)
    }

    /// The nonzero eigenvalues known, in non-decreasing order.
    pub fn nonzero(&self) -> &[f64] {
        &self.nonzero
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disconnected_graph_has_no_spectrum() {
        let g = Graph::from_edges(4, &[(0, 1, 1.0), (2, 3, 1.0)]);
        assert!(matches!(
            LaplacianSpectrum::from_graph(&g),
            Err(SpectrumError::NotConnected { .. })
        ));
        assert!(LaplacianSpectrum::from_bounds(0.0, 1.0).is_err());
        assert!(LaplacianSpectrum::from_bounds(2.0, 1.0).is_err());
    }

    #[test]
    fn the_path_has_lambda2_two_minus_two_cos_pi_over_n() {
        let s = LaplacianSpectrum::from_graph(&Graph::line(5)).unwrap();
        let expected = 2.0 - 2.0 * (core::f64::consts::PI / 5.0).cos();
        assert!((s.lambda2() - expected).abs() < 1e-12);
        assert_eq!(s.nonzero().len(), 4);
    }
}
