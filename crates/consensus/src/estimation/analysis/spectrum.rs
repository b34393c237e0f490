//! Decay rates of the estimation networks for constant regressors and recorded data,
//! from the smallest eigenvalue of `blockdiag(Bᵢ) + L ⊗ I`, and the rank condition
//! (4.77).
//!
//! The matrices are small and dense (`nP × nP`): nalgebra's symmetric
//! eigendecomposition computes their spectra.

use nalgebra::{DMatrix, SMatrix, SVector};

use super::error::SpectrumError;
use crate::estimation::{DataMemory, NormalizedConsensus};
use crate::graph::Graph;

/// The algebraic connectivity `λ₂` and the largest eigenvalue `λₙ` of a graph's
/// Laplacian.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaplacianExtremes {
    /// `λ₂`: positive if and only if the graph is connected.
    pub lambda2: f64,
    /// `λₙ`.
    pub lambda_max: f64,
}

/// `λ₂` and `λₙ` of the Laplacian (`λ₂ = 0` for a single agent).
///
/// # Errors
/// [`SpectrumError::Empty`] for a graph without agents.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::analysis::laplacian_extremes;
/// use formation_consensus::graph::Graph;
/// let e = laplacian_extremes(&Graph::complete(4))?;
/// assert!((e.lambda2 - 4.0).abs() < 1e-12 && (e.lambda_max - 4.0).abs() < 1e-12);
/// # Ok::<(), formation_consensus::estimation::analysis::SpectrumError>(())
/// ```
pub fn laplacian_extremes(graph: &Graph) -> Result<LaplacianExtremes, SpectrumError> {
    let n = graph.len();
    if n == 0 {
        return Err(SpectrumError::Empty);
    }
    let mut eig: Vec<f64> = graph
        .laplacian()
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .collect();
    eig.sort_by(f64::total_cmp);
    Ok(LaplacianExtremes {
        lambda2: eig.get(1).copied().unwrap_or(0.0).max(0.0),
        lambda_max: eig.last().copied().unwrap_or(0.0),
    })
}

/// `λ_min(blockdiag(B₁, …, Bₙ) + L ⊗ I_P)` for symmetric positive semidefinite blocks
/// `Bᵢ`: the decay rate of `ė = −(blockdiag(Bᵢ) + L ⊗ I) e`, the error dynamics of the
/// consensus estimator (4.16) (`Bᵢ = γφᵢφᵢᵀ`) and the bound of the recorded-data
/// estimator (`Bᵢ = ρGᵢ`). It is positive if and only if, on every connected component,
/// `Σᵢ Bᵢ ≻ 0`.
///
/// # Errors
/// [`SpectrumError::LengthMismatch`] unless there is one block per agent;
/// [`SpectrumError::NotFinite`] or [`SpectrumError::NotSymmetric`] for a bad block.
pub fn block_laplacian_rate<const P: usize>(
    graph: &Graph,
    blocks: &[SMatrix<f64, P, P>],
) -> Result<f64, SpectrumError> {
    let m = block_laplacian(graph, blocks)?;
    Ok(m.symmetric_eigenvalues().min())
}

/// `blockdiag(Bᵢ) + L ⊗ I`, checked.
fn block_laplacian<const P: usize>(
    graph: &Graph,
    blocks: &[SMatrix<f64, P, P>],
) -> Result<DMatrix<f64>, SpectrumError> {
    let n = graph.len();
    if n == 0 {
        return Err(SpectrumError::Empty);
    }
    if blocks.len() != n {
        return Err(SpectrumError::LengthMismatch {
            what: "blocks",
            expected: n,
            found: blocks.len(),
        });
    }
    for (agent, b) in blocks.iter().enumerate() {
        if let Some((index, &value)) = b
            .transpose()
            .iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(SpectrumError::NotFinite {
                agent,
                index,
                value,
            });
        }
        let asymmetry = (b - b.transpose()).amax();
        if asymmetry > 1e-12 * b.amax().max(1.0) {
            return Err(SpectrumError::NotSymmetric { agent, asymmetry });
        }
    }
    let l = graph.laplacian();
    let mut m = DMatrix::<f64>::zeros(n * P, n * P);
    for (i, b) in blocks.iter().enumerate() {
        m.view_mut((i * P, i * P), (P, P)).copy_from(b);
        for j in 0..n {
            let lij = l[(i, j)];
            if lij != 0.0 {
                for k in 0..P {
                    m[(i * P + k, j * P + k)] += lij;
                }
            }
        }
    }
    Ok(m)
}

fn check_regressors<const P: usize>(
    graph: &Graph,
    regressors: &[SVector<f64, P>],
) -> Result<(), SpectrumError> {
    if regressors.len() != graph.len() {
        return Err(SpectrumError::LengthMismatch {
            what: "regressors",
            expected: graph.len(),
            found: regressors.len(),
        });
    }
    for (agent, phi) in regressors.iter().enumerate() {
        if let Some((index, &value)) = phi.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SpectrumError::NotFinite {
                agent,
                index,
                value,
            });
        }
    }
    Ok(())
}

/// The decay rate `λ_min(Ψ + L ⊗ I)`, `Ψ = blockdiag(γ φᵢφᵢᵀ)`, of the consensus
/// estimator (4.14) with constant regressors `φᵢ`: the error obeys
/// `η̃̇ = −(Ψ + L ⊗ I) η̃` (4.16) and decays as `e^{−λ_min t}`.
///
/// # Errors
/// [`SpectrumError::LengthMismatch`] unless there is one regressor per agent,
/// [`SpectrumError::NotFinite`] for a NaN regressor, [`SpectrumError::NotPositive`]
/// for `γ`.
///
/// # Examples
/// A line of three agents, each regressor one axis of ℝ²: no agent is excited in
/// every direction, the network is.
/// ```
/// use formation_consensus::estimation::analysis::constant_regressor_rate;
/// use formation_consensus::graph::Graph;
/// use nalgebra::Vector2;
/// let phi = [Vector2::x(), Vector2::y(), Vector2::x()];
/// assert!(constant_regressor_rate(&Graph::line(3), &phi, 1.0)? > 0.1);
/// let split = Graph::from_edges(3, &[(0, 2, 1.0)]); // agent 1 alone
/// assert!(constant_regressor_rate(&split, &phi, 1.0)?.abs() < 1e-12);
/// # Ok::<(), formation_consensus::estimation::analysis::SpectrumError>(())
/// ```
pub fn constant_regressor_rate<const P: usize>(
    graph: &Graph,
    regressors: &[SVector<f64, P>],
    gain: f64,
) -> Result<f64, SpectrumError> {
    if !(gain.is_finite() && gain > 0.0) {
        return Err(SpectrumError::NotPositive {
            name: "gamma",
            value: gain,
        });
    }
    check_regressors(graph, regressors)?;
    let blocks: Vec<_> = regressors
        .iter()
        .map(|p| p * p.transpose() * gain)
        .collect();
    block_laplacian_rate(graph, &blocks)
}

/// The decay rate of the normalized estimator (4.19) with constant regressors: the
/// error obeys `η̃̇ = −(I ⊗ Γ)(Ψₘ + L ⊗ I) η̃` with `Ψₘ = blockdiag(φᵢφᵢᵀ/mᵢ²)`, whose
/// eigenvalues are those of the symmetric `(I ⊗ Γ^½)(Ψₘ + L ⊗ I)(I ⊗ Γ^½)`; the
/// slowest is returned.
///
/// # Errors
/// As [`constant_regressor_rate`].
pub fn normalized_constant_regressor_rate<const P: usize>(
    graph: &Graph,
    regressors: &[SVector<f64, P>],
    law: &NormalizedConsensus<f64, P>,
) -> Result<f64, SpectrumError> {
    check_regressors(graph, regressors)?;
    let kappa = law.normalization();
    let blocks: Vec<_> = regressors
        .iter()
        .map(|p| p * p.transpose() / (1.0 + kappa * p.norm_squared()))
        .collect();
    let m = block_laplacian(graph, &blocks)?;
    let g = DMatrix::from_column_slice(P, P, law.gain().as_slice());
    let eig = g.symmetric_eigen();
    let root = &eig.eigenvectors
        * DMatrix::from_diagonal(&eig.eigenvalues.map(|l| l.max(0.0).sqrt()))
        * eig.eigenvectors.transpose();
    let n = graph.len();
    let mut s = DMatrix::<f64>::zeros(n * P, n * P);
    for i in 0..n {
        s.view_mut((i * P, i * P), (P, P)).copy_from(&root);
    }
    let sym = &s * m * &s;
    Ok(((&sym + sym.transpose()) * 0.5)
        .symmetric_eigenvalues()
        .min())
}

/// The guaranteed decay rate `λ_min(ρ blockdiag(Gᵢ) + L ⊗ I)` of the recorded-data
/// estimator (4.74), from each agent's memory: `V = ½‖η̃‖²` decays at least as
/// `e^{−2λ t}` whatever the live signals.
///
/// # Errors
/// [`SpectrumError::LengthMismatch`] unless there is one memory per agent;
/// [`SpectrumError::NotPositive`] for `ρ`.
pub fn recorded_rate<const P: usize>(
    graph: &Graph,
    memories: &[DataMemory<f64, P>],
    memory_gain: f64,
) -> Result<f64, SpectrumError> {
    if !(memory_gain.is_finite() && memory_gain > 0.0) {
        return Err(SpectrumError::NotPositive {
            name: "rho",
            value: memory_gain,
        });
    }
    if memories.len() != graph.len() {
        return Err(SpectrumError::LengthMismatch {
            what: "memories",
            expected: graph.len(),
            found: memories.len(),
        });
    }
    let blocks: Vec<_> = memories.iter().map(|m| m.gramian() * memory_gain).collect();
    block_laplacian_rate(graph, &blocks)
}

/// `rank Z` of the recorded samples `Z = [φ(x₁₁), …, φ(xₙₚ)]` of (4.77): the number
/// of singular values above `max(P, K) ε σ_max`. Lemma 4.3 needs `rank Z = P`.
///
/// # Errors
/// [`SpectrumError::NotFinite`] for a NaN sample (its index as the agent).
///
/// # Examples
/// ```
/// use formation_consensus::estimation::analysis::recorded_rank;
/// use nalgebra::Vector3;
/// let z = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 0.0), Vector3::new(2.0, 1.0, 0.0)];
/// assert_eq!(recorded_rank(&z)?, 2);
/// # Ok::<(), formation_consensus::estimation::analysis::SpectrumError>(())
/// ```
pub fn recorded_rank<const P: usize>(samples: &[SVector<f64, P>]) -> Result<usize, SpectrumError> {
    for (agent, phi) in samples.iter().enumerate() {
        if let Some((index, &value)) = phi.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SpectrumError::NotFinite {
                agent,
                index,
                value,
            });
        }
    }
    if samples.is_empty() {
        return Ok(0);
    }
    let z = DMatrix::from_fn(P, samples.len(), |r, c| {
        samples.get(c).map_or(0.0, |s| s[r])
    });
    let sv = z.singular_values();
    let tol = sv.max() * f64::EPSILON * super::count(P.max(samples.len()));
    Ok(sv.iter().filter(|&&s| s > tol).count())
}

/// The equilibrium of the PI average consensus (4.69) for constant inputs `uᵢ`: the
/// average `ū` and each agent's integral state `ν*ᵢ`, the solution of `L ν* = u − ū 1`
/// with the mean `ν̄` of the initial integral states (which (4.69) keeps).
///
/// # Errors
/// [`SpectrumError::LengthMismatch`] unless there is one input per agent;
/// [`SpectrumError::NotFinite`] for a NaN input.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::analysis::pi_average_equilibrium;
/// use formation_consensus::graph::Graph;
/// use nalgebra::Vector1;
/// let (mean, nu) = pi_average_equilibrium(&Graph::line(2), &[Vector1::new(0.0), Vector1::new(2.0)], &Vector1::zeros())?;
/// assert!((mean.x - 1.0).abs() < 1e-12);
/// assert!((nu[1].x - nu[0].x - 1.0).abs() < 1e-12); // L ν* = u − ū 1 = (−1, 1)
/// # Ok::<(), formation_consensus::estimation::analysis::SpectrumError>(())
/// ```
pub fn pi_average_equilibrium<const P: usize>(
    graph: &Graph,
    inputs: &[SVector<f64, P>],
    integral_mean: &SVector<f64, P>,
) -> Result<(SVector<f64, P>, Vec<SVector<f64, P>>), SpectrumError> {
    check_regressors(graph, inputs).map_err(|e| match e {
        SpectrumError::LengthMismatch {
            expected, found, ..
        } => SpectrumError::LengthMismatch {
            what: "inputs",
            expected,
            found,
        },
        other => other,
    })?;
    let n = graph.len();
    if n == 0 {
        return Err(SpectrumError::Empty);
    }
    let mean = inputs.iter().sum::<SVector<f64, P>>() / super::count(n);
    let pinv = graph
        .laplacian()
        .pseudo_inverse(1e-12)
        .map_err(|_| SpectrumError::Empty)?;
    let nu = (0..n)
        .map(|i| {
            let mut v = *integral_mean;
            for (j, u) in inputs.iter().enumerate() {
                v += (u - mean) * pinv[(i, j)];
            }
            v
        })
        .collect();
    Ok((mean, nu))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn mismatched_sizes_and_nan_regressors_are_refused_naming_the_value() {
        let g = Graph::line(3);
        let e = constant_regressor_rate(&g, &[Vector2::<f64>::x(); 2], 1.0).unwrap_err();
        assert_eq!(e.to_string(), "2 regressors for a graph of 3 agents");
        let e = constant_regressor_rate(
            &g,
            &[Vector2::x(), Vector2::new(f64::NAN, 0.0), Vector2::y()],
            1.0,
        )
        .unwrap_err();
        assert!(
            matches!(e, SpectrumError::NotFinite { agent: 1, index: 0, value } if value.is_nan())
        );
        assert_eq!(
            e.to_string(),
            "agent 1: entry 0 = NaN, expected a finite value"
        );
        let e = constant_regressor_rate(&g, &[Vector2::x(); 3], 0.0).unwrap_err();
        assert!(matches!(
            e,
            SpectrumError::NotPositive { name: "gamma", .. }
        ));
    }

    #[test]
    fn the_rate_is_zero_when_the_network_together_is_not_excited() {
        // every regressor along x: the y-direction of the error never decays
        let phi = [Vector2::x(), Vector2::x() * 2.0, Vector2::x()];
        let r = constant_regressor_rate(&Graph::complete(3), &phi, 1.0).unwrap();
        assert!(r.abs() < 1e-12, "{r}");
    }

    #[test]
    fn normalized_rate_reduces_to_the_plain_one_for_unit_gain() {
        let g = Graph::ring(4);
        let phi = [
            Vector2::new(1.0, 0.5),
            Vector2::y(),
            Vector2::x(),
            Vector2::new(-1.0, 1.0),
        ];
        let law = NormalizedConsensus::with_scalar_gain(1.0, 0.0).unwrap();
        let a = normalized_constant_regressor_rate(&g, &phi, &law).unwrap();
        let b = constant_regressor_rate(&g, &phi, 1.0).unwrap();
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
}
