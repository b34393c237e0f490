//! `λ₂` with its Fiedler vector, and `λₙ`, for large sparse graphs.
//!
//! Both run the thick-restart Lanczos method on an operator whose largest eigenvalue
//! is the one wanted, applied through a sparse Cholesky factor, never a dense matrix:
//!
//! * `λ₂`: the pseudo-inverse `L⁺` on `1⊥`. For `x ⊥ 1`, `L y = x` is solved exactly
//!   by grounding one agent `g`: `L_g y_g = x_g`, `y_g‾ = 0`, and the equation of row
//!   `g` then holds by itself because the columns of `L` sum to zero. Subtracting the
//!   mean of `y` gives `L⁺x`. Its eigenvalues on `1⊥` are `1/λ₂ ≥ 1/λ₃ ≥ …`: a
//!   shift-invert with shift 0 and the constant vector deflated, so convergence goes
//!   with `λ₂/λ₃` however small `λ₂` is (on the 10⁴-ring `λ₂ ≈ 3.9·10⁻⁷`).
//! * `λₙ`: first Lanczos on `L` itself; if the top of the spectrum is too crowded for
//!   it (a ring's `λₙ − λₙ₋₁` is `O(1/n²)`), shift-invert `(σI − L)⁻¹` with a shift
//!   `σ > λₙ` that a successful Cholesky factorization certifies.
//!
//! The eigenvalue returned is the Rayleigh quotient `yᵀLy / yᵀy = Σ_edges aᵢⱼ(yᵢ −
//! yⱼ)² / ‖y‖²` of the Ritz vector: a sum of positive terms (no cancellation, however
//! small `λ₂`), and second-order accurate in the vector's error.

use faer::MatMut;
use faer::Side;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;

use super::krylov::{RitzPair, axpy, dot, largest_eigenpair, norm};
use super::{EigenOptions, FiedlerError, LargestEigenvalueError, ResidualError};
use crate::graph::Graph;

/// `λ₂` and a unit Fiedler vector, with the evidence of convergence.
#[derive(Clone, Debug, PartialEq)]
pub struct Fiedler {
    /// The algebraic connectivity `λ₂ > 0`.
    pub lambda_2: f64,
    /// A unit eigenvector of `λ₂`, orthogonal to `1`, its largest-magnitude entry
    /// positive. When `λ₂` is multiple (a ring, a square grid) it is one vector of the
    /// eigenspace.
    pub vector: Vec<f64>,
    /// A bound on the relative error of `lambda_2`: the Lanczos residual of the
    /// inverted operator over its Ritz value, `‖L⁺y − θy‖ / θ`.
    pub relative_error_bound: f64,
    /// Linear solves (operator applications) used.
    pub solves: usize,
}

/// `λₙ` with its eigenvector and the evidence of convergence.
#[derive(Clone, Debug, PartialEq)]
pub struct Largest {
    /// The largest Laplacian eigenvalue `λₙ`.
    pub lambda_n: f64,
    /// A unit eigenvector, its largest-magnitude entry positive.
    pub vector: Vec<f64>,
    /// A bound on the relative error of `lambda_n`.
    pub relative_error_bound: f64,
    /// The shift `σ > λₙ` of the shift-invert stage, if it ran.
    pub shift: Option<f64>,
    /// Operator applications (products with `L`, then solves) used.
    pub applications: usize,
}

/// The algebraic connectivity `λ₂` of a connected graph, with default
/// [`EigenOptions`] (relative accuracy 10⁻¹⁰): see [`fiedler`].
///
/// # Errors
/// As [`fiedler`].
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::spectrum::algebraic_connectivity;
/// let n = 1000;
/// let exact = 2.0 - 2.0 * (2.0 * std::f64::consts::PI / n as f64).cos();
/// let l2 = algebraic_connectivity(&Graph::ring(n)).unwrap();
/// assert!((l2 - exact).abs() < 1e-9 * exact);
/// ```
pub fn algebraic_connectivity(g: &Graph) -> Result<f64, FiedlerError> {
    fiedler(g, &EigenOptions::default()).map(|f| f.lambda_2)
}

/// `λ₂` and its Fiedler vector by Lanczos on the grounded pseudo-inverse `L⁺`.
///
/// One agent of largest degree is grounded and `L_g` factored once (sparse
/// Cholesky, fill-reducing ordering); every Lanczos step is then one pair of
/// triangular solves, `O(nnz(factor))`. Memory: the factor plus `basis + 1` vectors
/// of length `n`. Stops when the relative residual of the inverted operator is at
/// most `options.tolerance`, which bounds the relative error of `λ₂`.
///
/// # Errors
/// [`FiedlerError::TooFewAgents`] below two agents, [`FiedlerError::BadWeight`] for a
/// weight that is not finite and positive, [`FiedlerError::Disconnected`] (with the
/// number of components: `λ₂ = 0`), [`FiedlerError::NotPositiveDefinite`] if
/// rounding defeats the factorization, [`FiedlerError::NoConvergence`] (with the
/// residual reached) when the budget runs out.
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::spectrum::{EigenOptions, fiedler};
/// // The path splits at its middle: the Fiedler vector changes sign there.
/// let f = fiedler(&Graph::line(101), &EigenOptions::default()).unwrap();
/// assert!(f.vector[0] * f.vector[100] < 0.0);
/// assert!(f.vector[50].abs() < 1e-9);
/// ```
pub fn fiedler(g: &Graph, options: &EigenOptions) -> Result<Fiedler, FiedlerError> {
    let n = g.len();
    if n < 2 {
        return Err(FiedlerError::TooFewAgents { agents: n });
    }
    if let Some((i, j, weight)) = g.edges().find(|e| !(e.2.is_finite() && e.2 > 0.0)) {
        return Err(FiedlerError::BadWeight { i, j, weight });
    }
    let components = g.component_count();
    if components > 1 {
        return Err(FiedlerError::Disconnected { components });
    }
    // Ground an agent of largest degree (the first one): its row carries the most.
    let ground = (0..n).fold(0, |best, k| {
        if g.degree(k) > g.degree(best) {
            k
        } else {
            best
        }
    });
    let map = g
        .kept_indices(&[ground])
        .map_err(|_| FiedlerError::TooFewAgents { agents: n })?;
    let grounded = g.shifted_laplacian(&map, 1.0, 0.0, true);
    let llt = grounded
        .sp_cholesky(Side::Lower)
        .map_err(|_| FiedlerError::NotPositiveDefinite)?;
    let mut buffer = vec![0.0; n - 1];
    // P G P with P = I − 11ᵀ/n: projecting the input as well as the output keeps
    // the operator symmetric; without it the rounding-level mean of the basis vectors
    // is amplified by 1/β at every Lanczos step.
    let apply = |x: &[f64], y: &mut [f64]| {
        let mean = mean(x);
        for (k, slot) in map.iter().enumerate() {
            if let Some(r) = slot {
                buffer[*r] = x[k] - mean;
            }
        }
        solve(&llt, &mut buffer);
        for (k, slot) in map.iter().enumerate() {
            y[k] = slot.map_or(0.0, |r| buffer[r]);
        }
        remove_mean(y);
    };
    let mut start = start_vector(n);
    remove_mean(&mut start);
    let settings = options.settings();
    match largest_eigenpair(&start, &settings, apply) {
        Ok(RitzPair {
            value,
            mut vector,
            residual,
            applications,
        }) => {
            remove_mean(&mut vector);
            normalize_sign(&mut vector);
            Ok(Fiedler {
                lambda_2: rayleigh_quotient(g, &vector),
                vector,
                relative_error_bound: residual / value,
                solves: applications,
            })
        }
        Err(e) => Err(FiedlerError::NoConvergence {
            relative_residual: e.relative_residual,
            solves: e.applications,
        }),
    }
}

/// The largest Laplacian eigenvalue `λₙ` and its eigenvector.
///
/// Lanczos on `L` (one product with `L` per step, `O(agents + edges)`), with the
/// first half of the budget; if that does not meet the tolerance, shift-invert on
/// `(σI − L)⁻¹` from the vector reached, with `σ` just above the estimate and raised
/// until the Cholesky factorization of `σI − L` succeeds (which certifies `σ > λₙ`).
/// `λₙ ≤ 2 max dᵢ` (Gershgorin) bounds the search.
///
/// # Errors
/// [`LargestEigenvalueError::NoAgents`] for the empty graph,
/// [`LargestEigenvalueError::BadWeight`] for a weight that is not finite and
/// positive, [`LargestEigenvalueError::NoConvergence`] when the budget runs out.
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::spectrum::{EigenOptions, largest_eigenvalue};
/// // The star: λₙ = n.
/// let top = largest_eigenvalue(&Graph::star(50), &EigenOptions::default()).unwrap();
/// assert!((top.lambda_n - 50.0).abs() < 1e-9);
/// ```
pub fn largest_eigenvalue(
    g: &Graph,
    options: &EigenOptions,
) -> Result<Largest, LargestEigenvalueError> {
    let n = g.len();
    if n == 0 {
        return Err(LargestEigenvalueError::NoAgents);
    }
    if let Some((i, j, weight)) = g.edges().find(|e| !(e.2.is_finite() && e.2 > 0.0)) {
        return Err(LargestEigenvalueError::BadWeight { i, j, weight });
    }
    let dmax = (0..n).map(|k| g.degree(k)).fold(0.0, f64::max);
    if dmax == 0.0 {
        let mut vector = vec![0.0; n];
        vector[0] = 1.0;
        return Ok(Largest {
            lambda_n: 0.0,
            vector,
            relative_error_bound: 0.0,
            shift: None,
            applications: 0,
        });
    }
    let mut settings = options.settings();
    let budget = settings.max_applications;
    settings.max_applications = budget.div_ceil(2);
    let first = largest_eigenpair(&start_vector(n), &settings, |x, y| laplacian_apply(g, x, y));
    let (estimate, vector, residual, used) = match first {
        Ok(RitzPair {
            mut vector,
            applications,
            residual,
            value,
        }) => {
            normalize_sign(&mut vector);
            return Ok(Largest {
                lambda_n: rayleigh_quotient(g, &vector),
                vector,
                relative_error_bound: residual / value,
                shift: None,
                applications,
            });
        }
        Err(e) => (e.value, e.vector, e.residual, e.applications),
    };
    // Shift-invert: σ a little above the estimate, raised until σI − L is positive
    // definite; Gershgorin's 2 dmax is always above λₙ.
    let all: Vec<Option<usize>> = (0..n).map(Some).collect();
    let mut gap = residual.max(64.0 * f64::EPSILON * estimate);
    let mut factor = None;
    for _ in 0..64 {
        let sigma =
            (estimate + gap).min(2.0 * dmax * (1.0 + 4.0 * f64::EPSILON) + f64::MIN_POSITIVE);
        let m = g.shifted_laplacian(&all, -1.0, sigma, true);
        if let Ok(llt) = m.sp_cholesky(Side::Lower) {
            factor = Some((sigma, llt));
            break;
        }
        gap *= 4.0;
    }
    let Some((sigma, llt)) = factor else {
        return Err(LargestEigenvalueError::NoConvergence {
            relative_residual: residual / estimate,
            applications: used,
        });
    };
    settings.max_applications = budget.saturating_sub(used).max(1);
    let second = largest_eigenpair(&vector, &settings, |x, y| {
        y.copy_from_slice(x);
        solve(&llt, y);
    });
    match second {
        Ok(RitzPair {
            value,
            mut vector,
            residual,
            applications,
        }) => {
            normalize_sign(&mut vector);
            let lambda_n = rayleigh_quotient(g, &vector);
            Ok(Largest {
                lambda_n,
                vector,
                // |Δλ| = |Δ(1/θ)| ≤ r/θ².
                relative_error_bound: residual / (value * value * lambda_n),
                shift: Some(sigma),
                applications: used + applications,
            })
        }
        Err(e) => Err(LargestEigenvalueError::NoConvergence {
            relative_residual: e.relative_residual,
            applications: used + e.applications,
        }),
    }
}

/// The relative eigen-residual `‖L v − λ v‖ / ‖v‖` of a claimed Laplacian eigenpair,
/// `O(agents + edges)`.
///
/// # Errors
/// [`ResidualError::SizeMismatch`] unless `v` has one entry per agent,
/// [`ResidualError::ZeroVector`] if `v` is zero (or not finite).
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::spectrum::laplacian_residual;
/// // The star's leaves 1 and 2 in opposition: eigenvalue 1.
/// let r = laplacian_residual(&Graph::star(4), 1.0, &[0.0, 1.0, -1.0, 0.0]).unwrap();
/// assert_eq!(r, 0.0);
/// ```
pub fn laplacian_residual(g: &Graph, lambda: f64, v: &[f64]) -> Result<f64, ResidualError> {
    if v.len() != g.len() {
        return Err(ResidualError::SizeMismatch {
            expected: g.len(),
            found: v.len(),
        });
    }
    let nv = norm(v);
    if !(nv.is_finite() && nv > 0.0) {
        return Err(ResidualError::ZeroVector);
    }
    let mut y = vec![0.0; v.len()];
    laplacian_apply(g, v, &mut y);
    axpy(-lambda, v, &mut y);
    Ok(norm(&y) / nv)
}

/// `y ← L x` without allocating.
fn laplacian_apply(g: &Graph, x: &[f64], y: &mut [f64]) {
    for (i, (yi, &xi)) in y.iter_mut().zip(x).enumerate() {
        *yi = g
            .neighbors(i)
            .iter()
            .map(|l| l.weight * (xi - x.get(l.agent as usize).copied().unwrap_or(xi)))
            .sum();
    }
}

/// `yᵀ L y / yᵀ y` as a sum over edges of `aᵢⱼ (yᵢ − yⱼ)²`.
fn rayleigh_quotient(g: &Graph, y: &[f64]) -> f64 {
    let q: f64 = g
        .edges()
        .map(|(i, j, w)| {
            let d = y[i as usize] - y[j as usize];
            w * d * d
        })
        .sum();
    q / dot(y, y)
}

/// Solves in place with a sparse Cholesky factor.
fn solve(llt: &Llt<usize, f64>, x: &mut [f64]) {
    let rows = x.len();
    llt.solve_in_place(MatMut::from_column_major_slice_mut(x, rows, 1));
}

fn mean(y: &[f64]) -> f64 {
    #[allow(clippy::cast_precision_loss)]
    let n = y.len() as f64;
    y.iter().sum::<f64>() / n
}

fn remove_mean(y: &mut [f64]) {
    let mean = mean(y);
    for v in y {
        *v -= mean;
    }
}

/// Unit norm, largest-magnitude entry (the first of them) positive.
fn normalize_sign(y: &mut [f64]) {
    let nv = norm(y);
    let lead = y
        .iter()
        .fold(0.0_f64, |m, &v| if v.abs() > m.abs() { v } else { m });
    let s = if lead < 0.0 { -1.0 / nv } else { 1.0 / nv };
    for v in y {
        *v *= s;
    }
}

/// A fixed start vector with entries in `[−1, 1)` (SplitMix64 of the index): no
/// eigenvector of a graph Laplacian is orthogonal to it in practice, and every run
/// starts from the same bits.
fn start_vector(n: usize) -> Vec<f64> {
    (0..n as u64)
        .map(|k| {
            let mut z = k.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            #[allow(clippy::cast_precision_loss)]
            let u = (z >> 11) as f64 / (1_u64 << 53) as f64;
            2.0 * u - 1.0
        })
        .collect()
}
