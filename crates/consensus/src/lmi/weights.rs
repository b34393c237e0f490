//! Edge weights chosen by semidefinite programming on a fixed graph (the design freedom
//! behind the rates of Chapter 4.1): the weights that maximize the algebraic
//! connectivity `λ₂` under a total budget, and the fastest-mixing weights.

use nalgebra::DMatrix;

use super::error::{DesignError, SpectrumError};
use super::linalg::symmetric_eigenvalues;
use super::robust::solve;
use super::sdp::{AffineMatrix, Sdp};
use crate::graph::Graph;

/// Edge weights for the graph's edges, in the order of [`Graph::edges`].
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeWeights {
    /// `(i, j, wᵢⱼ)`, `i < j`, one per edge of the graph, `wᵢⱼ ≥ 0`.
    pub edges: Vec<(u32, u32, f64)>,
    /// The figure optimized: `λ₂(L(w))` for [`max_connectivity_weights`], the second
    /// largest eigenvalue modulus of `I − L(w)` for [`fastest_mixing_weights`]
    /// (recomputed from the weights, not the solver's objective).
    pub value: f64,
}

impl EdgeWeights {
    /// The graph with these weights (edges whose weight is below `10⁻⁹` left out).
    pub fn graph(&self, agents: usize) -> Graph {
        let kept: Vec<_> = self.edges.iter().copied().filter(|e| e.2 > 1e-9).collect();
        Graph::from_edges(agents, &kept)
    }
}

/// `L(w)` for the graph's edges with weights `w`.
fn weighted_laplacian(agents: usize, edges: &[(u32, u32, f64)]) -> DMatrix<f64> {
    let mut l = DMatrix::zeros(agents, agents);
    for &(i, j, w) in edges {
        let (i, j) = (i as usize, j as usize);
        l[(i, i)] += w;
        l[(j, j)] += w;
        l[(i, j)] -= w;
        l[(j, i)] -= w;
    }
    l
}

/// `Lₑ = (eᵢ − eⱼ)(eᵢ − eⱼ)ᵀ`, the Laplacian of edge `e = (i, j)` with unit weight.
fn edge_laplacian(agents: usize, i: u32, j: u32) -> DMatrix<f64> {
    weighted_laplacian(agents, &[(i, j, 1.0)])
}

/// An edge `(i, j, wᵢⱼ)`.
type Edge = (u32, u32, f64);

fn check(graph: &Graph) -> Result<(usize, Vec<Edge>), DesignError> {
    let n = graph.len();
    if n < 2 {
        return Err(SpectrumError::TooFewAgents { agents: n }.into());
    }
    if !graph.is_connected() {
        return Err(SpectrumError::NotConnected { lambda2: 0.0 }.into());
    }
    Ok((n, graph.edges().collect()))
}

/// The nonnegative edge weights with `Σₑ wₑ = budget` that maximize `λ₂(L(w))`.
///
/// The SDP: maximize `t` subject to `L(w) − t (I − 𝟙𝟙ᵀ/n) ≽ 0`, `w ≥ 0`,
/// `Σ w = budget` (the `𝟙𝟙ᵀ/n` term lifts the zero eigenvalue out of the way, so the
/// constraint says `λ₂(L(w)) ≥ t`). On the complete graph the optimum is uniform with
/// `λ₂ = 2·budget/(n − 1)`; on the star, `λ₂ = budget/(n − 1)`.
///
/// # Errors
/// [`DesignError::Spectrum`] for fewer than two agents or a disconnected graph,
/// [`DesignError::Option`] for a non-positive budget, [`DesignError::Solver`].
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::lmi::weights::max_connectivity_weights;
/// let w = max_connectivity_weights(&Graph::complete(5), 1.0)?;
/// assert!((w.value - 0.5).abs() < 1e-6);
/// # Ok::<(), formation_consensus::lmi::DesignError>(())
/// ```
pub fn max_connectivity_weights(graph: &Graph, budget: f64) -> Result<EdgeWeights, DesignError> {
    let (n, edges) = check(graph)?;
    if !(budget.is_finite() && budget > 0.0) {
        return Err(DesignError::Option {
            name: "budget",
            value: budget,
        });
    }
    let mut sdp = Sdp::new();
    let w = sdp.add_variables(edges.len());
    let t = sdp.add_variables(1);
    let mut block = AffineMatrix::zeros(n);
    for (k, &(i, j, _)) in edges.iter().enumerate() {
        block.add_term(w + k, 0, 0, &edge_laplacian(n, i, j));
        sdp.at_most(vec![(w + k, -1.0)], 0.0);
    }
    #[allow(clippy::cast_precision_loss)]
    let projector = DMatrix::<f64>::identity(n, n) - DMatrix::from_element(n, n, 1.0 / n as f64);
    block.add_term(t, 0, 0, &(-projector));
    sdp.psd(block);
    sdp.equal((0..edges.len()).map(|k| (w + k, 1.0)).collect(), budget);
    sdp.minimize(t, -1.0);
    let s = solve(&sdp, 200)?;
    let weighted: Vec<_> = edges
        .iter()
        .enumerate()
        .map(|(k, &(i, j, _))| (i, j, s.x.get(w + k).copied().unwrap_or(0.0).max(0.0)))
        .collect();
    let value = symmetric_eigenvalues(&weighted_laplacian(n, &weighted))
        .get(1)
        .copied()
        .unwrap_or(f64::NAN);
    Ok(EdgeWeights {
        edges: weighted,
        value,
    })
}

/// The fastest-mixing edge weights: the nonnegative weights with every weighted degree
/// `Σⱼ wᵢⱼ ≤ 1` (so `W = I − L(w)` is a symmetric stochastic matrix) that minimize the
/// second largest eigenvalue modulus `SLEM = max(λ₂(W), −λₙ(W)) = ‖W − 𝟙𝟙ᵀ/n‖₂`.
///
/// The SDP (Boyd, Diaconis and Xiao's fastest mixing Markov chain): minimize `s` subject
/// to `−sI ≼ I − L(w) − 𝟙𝟙ᵀ/n ≼ sI`, `w ≥ 0`, `Σⱼ wᵢⱼ ≤ 1`. The averaging iteration
/// `x ← W x` converges as `SLEMᵏ`. On the path of `n` agents the optimum is every weight
/// ½ with `SLEM = cos(π/n)`.
///
/// # Errors
/// As [`max_connectivity_weights`].
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::lmi::weights::fastest_mixing_weights;
/// let w = fastest_mixing_weights(&Graph::line(4))?;
/// assert!((w.value - (core::f64::consts::PI / 4.0).cos()).abs() < 1e-6);
/// # Ok::<(), formation_consensus::lmi::DesignError>(())
/// ```
pub fn fastest_mixing_weights(graph: &Graph) -> Result<EdgeWeights, DesignError> {
    let (n, edges) = check(graph)?;
    let mut sdp = Sdp::new();
    let w = sdp.add_variables(edges.len());
    let s = sdp.add_variables(1);
    #[allow(clippy::cast_precision_loss)]
    let centred = DMatrix::<f64>::identity(n, n) - DMatrix::from_element(n, n, 1.0 / n as f64);
    let eye = DMatrix::<f64>::identity(n, n);
    // sI − (I − L(w) − J/n) ≽ 0 and sI + (I − L(w) − J/n) ≽ 0.
    let mut upper = AffineMatrix::zeros(n);
    let mut lower = AffineMatrix::zeros(n);
    upper.add_term(s, 0, 0, &eye);
    upper.add_constant(0, 0, &(-&centred));
    lower.add_term(s, 0, 0, &eye);
    lower.add_constant(0, 0, &centred);
    let mut degree: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for (k, &(i, j, _)) in edges.iter().enumerate() {
        let le = edge_laplacian(n, i, j);
        upper.add_term(w + k, 0, 0, &le);
        lower.add_term(w + k, 0, 0, &(-le));
        sdp.at_most(vec![(w + k, -1.0)], 0.0);
        for a in [i, j] {
            if let Some(d) = degree.get_mut(a as usize) {
                d.push((w + k, 1.0));
            }
        }
    }
    for d in degree {
        sdp.at_most(d, 1.0);
    }
    sdp.psd(upper);
    sdp.psd(lower);
    sdp.minimize(s, 1.0);
    let sol = solve(&sdp, 200)?;
    let weighted: Vec<_> = edges
        .iter()
        .enumerate()
        .map(|(k, &(i, j, _))| (i, j, sol.x.get(w + k).copied().unwrap_or(0.0).max(0.0)))
        .collect();
    let ev = symmetric_eigenvalues(&(centred - weighted_laplacian(n, &weighted)));
    let value = ev.iter().map(|v| v.abs()).fold(f64::NAN, f64::max);
    Ok(EdgeWeights {
        edges: weighted,
        value,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_budget_on_the_complete_graph_gives_lambda2_two_over_n_minus_one() {
        for n in [3_u32, 5, 8] {
            let w = max_connectivity_weights(&Graph::complete(n as usize), 1.0).unwrap();
            let expected = 2.0 / f64::from(n - 1);
            assert!((w.value - expected).abs() < 1e-6, "n = {n}: {}", w.value);
            let per_edge = 2.0 / f64::from(n * (n - 1));
            for &(_, _, we) in &w.edges {
                assert!((we - per_edge).abs() < 1e-5, "n = {n}: weight {we}");
            }
        }
    }

    #[test]
    fn unit_budget_on_the_star_gives_lambda2_one_over_n_minus_one() {
        for n in [3_u32, 6] {
            let w = max_connectivity_weights(&Graph::star(n as usize), 1.0).unwrap();
            assert!(
                (w.value - 1.0 / f64::from(n - 1)).abs() < 1e-6,
                "n = {n}: {}",
                w.value
            );
        }
    }

    #[test]
    fn fastest_mixing_on_a_path_gives_slem_cos_pi_over_n() {
        for n in [3_u32, 5, 9] {
            let w = fastest_mixing_weights(&Graph::line(n as usize)).unwrap();
            let expected = (core::f64::consts::PI / f64::from(n)).cos();
            assert!((w.value - expected).abs() < 1e-6, "n = {n}: {}", w.value);
            for &(_, _, we) in &w.edges {
                assert!((we - 0.5).abs() < 1e-4, "n = {n}: weight {we}");
            }
        }
    }

    #[test]
    fn the_optimized_weights_beat_uniform_ones_on_an_irregular_graph() {
        // A path with a triangle at one end: uniform weights of the same budget give a
        // smaller λ₂ than the optimum.
        let g = Graph::from_edges(
            5,
            &[
                (0, 1, 1.0),
                (1, 2, 1.0),
                (2, 0, 1.0),
                (2, 3, 1.0),
                (3, 4, 1.0),
            ],
        );
        let w = max_connectivity_weights(&g, 5.0).unwrap();
        let uniform = symmetric_eigenvalues(&g.laplacian())[1];
        assert!(w.value > uniform * 1.01, "{} vs {uniform}", w.value);
        assert!((w.edges.iter().map(|e| e.2).sum::<f64>() - 5.0).abs() < 1e-6);
    }

    #[test]
    fn a_disconnected_graph_has_no_weights() {
        let g = Graph::from_edges(4, &[(0, 1, 1.0), (2, 3, 1.0)]);
        assert!(max_connectivity_weights(&g, 1.0).is_err());
        assert!(fastest_mixing_weights(&g).is_err());
        assert!(max_connectivity_weights(&Graph::line(3), 0.0).is_err());
    }
}
