//! All Laplacian eigenvalues of a small graph, by a dense symmetric eigensolver.

use faer::{Mat, Side};

use super::DenseSpectrumError;
use crate::graph::Graph;

/// Most agents [`laplacian_eigenvalues`] accepts: the dense matrix takes `8 n²`
/// bytes (512 MiB here) and the solver `O(n³)` time.
pub const DENSE_MAX_AGENTS: usize = 8192;

/// Every eigenvalue `0 = λ₁ ≤ λ₂ ≤ … ≤ λₙ` of the Laplacian `L = D − A`, sorted
/// ascending, by faer's dense self-adjoint eigensolver (tridiagonalization, then
/// divide and conquer): `O(n³)` time, `O(n²)` memory; a few seconds for 3000 agents.
/// Absolute accuracy about `n ε λₙ` on each eigenvalue.
///
/// `λ₁` comes out as a rounding-level number, not exactly 0. For large sparse graphs
/// use [`fiedler`](super::fiedler) and [`largest_eigenvalue`](super::largest_eigenvalue).
///
/// # Errors
/// [`DenseSpectrumError::TooLarge`] above [`DENSE_MAX_AGENTS`] agents,
/// [`DenseSpectrumError::NoConvergence`] if the eigensolver's iteration fails.
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::spectrum::laplacian_eigenvalues;
/// // The star on 5 agents: 0, 1, 1, 1, 5.
/// let l = laplacian_eigenvalues(&Graph::star(5)).unwrap();
/// for (got, want) in l.iter().zip([0.0, 1.0, 1.0, 1.0, 5.0]) {
///     assert!((got - want).abs() < 1e-12);
/// }
/// ```
pub fn laplacian_eigenvalues(g: &Graph) -> Result<Vec<f64>, DenseSpectrumError> {
    let n = g.len();
    if n > DENSE_MAX_AGENTS {
        return Err(DenseSpectrumError::TooLarge {
            agents: n,
            max: DENSE_MAX_AGENTS,
        });
    }
    let mut l = Mat::<f64>::zeros(n, n);
    for i in 0..n {
        for link in g.neighbors(i) {
            let j = link.agent as usize;
            if j != i {
                l[(i, j)] -= link.weight;
                l[(i, i)] += link.weight;
            }
        }
    }
    l.self_adjoint_eigenvalues(Side::Lower)
        .map_err(|_| DenseSpectrumError::NoConvergence)
}
