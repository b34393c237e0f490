//! Thick-restart Lanczos (the symmetric Krylov–Schur method) for the largest
//! eigenvalue of a symmetric operator given only by its action.
//!
//! After `p` steps `A V = V H + β v_p eₚᵀ` with `V` orthonormal (reorthogonalized
//! twice against every basis vector, so no spurious copies appear) and `H = VᵀAV`. At
//! a restart the basis is contracted to the Ritz vectors of the `keep` largest Ritz
//! values plus the residual direction; `H` becomes diagonal plus one row and column
//! (an arrowhead), which the next expansion step recomputes explicitly. A Ritz pair
//! `(θ, y = V s)` has residual `‖A y − θ y‖ = β |s_last|`: this is the stopping test.

use nalgebra::{DMatrix, SymmetricEigen};

/// A converged Ritz pair.
pub(crate) struct RitzPair {
    /// The Ritz value `θ`.
    pub value: f64,
    /// The unit Ritz vector.
    pub vector: Vec<f64>,
    /// `‖A y − θ y‖`.
    pub residual: f64,
    /// Operator applications used.
    pub applications: usize,
}

/// The run ended before the residual test passed.
pub(crate) struct Unconverged {
    /// The best `‖A y − θ y‖ / |θ|` reached.
    pub relative_residual: f64,
    /// Operator applications used.
    pub applications: usize,
    /// The best Ritz value at the end.
    pub value: f64,
    /// Its Ritz vector.
    pub vector: Vec<f64>,
    /// Its absolute residual.
    pub residual: f64,
}

impl From<RitzPair> for Unconverged {
    fn from(p: RitzPair) -> Self {
        Self {
            relative_residual: p.residual / p.value.abs(),
            applications: p.applications,
            value: p.value,
            vector: p.vector,
            residual: p.residual,
        }
    }
}

/// The Krylov dimension, restart size, tolerance and budget of one run.
pub(crate) struct Settings {
    /// Krylov dimension before a restart (≥ 2).
    pub basis: usize,
    /// Stop when `‖A y − θ y‖ ≤ tolerance · |θ|`.
    pub tolerance: f64,
    /// Most operator applications.
    pub max_applications: usize,
}

/// The largest eigenvalue of the symmetric operator `apply` (`y ← A x`) on `ℝⁿ`, from
/// `start` (any nonzero vector; its component along the wanted eigenvector must not
/// vanish). Deterministic: the same inputs give the same bits.
pub(crate) fn largest_eigenpair(
    start: &[f64],
    settings: &Settings,
    mut apply: impl FnMut(&[f64], &mut [f64]),
) -> Result<RitzPair, Unconverged> {
    let n = start.len();
    let m = settings.basis.min(n).max(1);
    let keep = (m / 2).max(1);
    // Basis vectors v_0 … v_m, column-major.
    let mut v = vec![0.0; (m + 1) * n];
    let mut h = DMatrix::<f64>::zeros(m, m);
    let mut w = vec![0.0; n];
    let mut coef = vec![0.0; m + 1];
    let start_norm = norm(start);
    if start_norm == 0.0 || !start_norm.is_finite() {
        let vector = start.to_vec();
        let residual = f64::INFINITY;
        return Err(RitzPair {
            value: 0.0,
            vector,
            residual,
            applications: 0,
        }
        .into());
    }
    for (vi, s) in v.iter_mut().zip(start) {
        *vi = s / start_norm;
    }
    let mut kept = 0;
    let mut applications = 0;
    loop {
        // Expand from column `kept` to `m` (or to an invariant subspace).
        let mut columns = m;
        let mut beta = 0.0;
        let mut invariant = false;
        for p in kept..m {
            apply(&v[p * n..(p + 1) * n], &mut w);
            applications += 1;
            let coeffs = &mut coef[..=p];
            orthogonalize(&v[..(p + 1) * n], &mut w, coeffs);
            for (i, &c) in coeffs.iter().enumerate() {
                h[(i, p)] = c;
                h[(p, i)] = c;
            }
            beta = norm(&w);
            let scale = h.column(p).amax().max(f64::MIN_POSITIVE);
            if beta <= 64.0 * f64::EPSILON * scale || !beta.is_finite() {
                // The Krylov space is invariant: its Ritz pairs are exact.
                columns = p + 1;
                invariant = beta.is_finite();
                beta = if invariant { 0.0 } else { beta };
                break;
            }
            let next = &mut v[(p + 1) * n..(p + 2) * n];
            for (x, y) in next.iter_mut().zip(&w) {
                *x = y / beta;
            }
            if applications >= settings.max_applications {
                columns = p + 1;
                break;
            }
        }
        let sub = h.view((0, 0), (columns, columns)).into_owned();
        let eig = SymmetricEigen::new(sub);
        // Ritz values, largest first (ties by index: deterministic).
        let mut order: Vec<usize> = (0..columns).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let best = order[0];
        let theta = eig.eigenvalues[best];
        let residual = beta * eig.eigenvectors[(columns - 1, best)].abs();
        let converged = residual <= settings.tolerance * theta.abs();
        let exhausted = applications >= settings.max_applications || invariant;
        if converged || exhausted {
            let mut vector = vec![0.0; n];
            combine(
                &v[..columns * n],
                eig.eigenvectors.column(best).as_slice(),
                &mut vector,
            );
            let ny = norm(&vector);
            for x in &mut vector {
                *x /= ny;
            }
            let pair = RitzPair {
                value: theta,
                vector,
                residual,
                applications,
            };
            return if converged {
                Ok(pair)
            } else {
                Err(Unconverged::from(pair))
            };
        }
        // Restart on the `keep` largest Ritz vectors and the residual direction.
        let k = keep.min(columns - 1);
        restart(&mut v, &mut h, &eig, &order[..k], columns, n);
        kept = k;
    }
}

/// Contracts the basis to the Ritz vectors of `eig` listed in `kept`, followed by the
/// residual direction `v_columns`, and `H` to their Ritz values (diagonal; the
/// arrowhead row is recomputed by the next expansion step).
fn restart(
    v: &mut [f64],
    h: &mut DMatrix<f64>,
    eig: &SymmetricEigen<f64, nalgebra::Dyn>,
    kept: &[usize],
    columns: usize,
    n: usize,
) {
    let k = kept.len();
    let mut contracted = vec![0.0; (k + 1) * n];
    for (target, &col) in contracted.chunks_exact_mut(n).zip(kept) {
        combine(
            &v[..columns * n],
            eig.eigenvectors.column(col).as_slice(),
            target,
        );
    }
    contracted[k * n..].copy_from_slice(&v[columns * n..(columns + 1) * n]);
    v[..(k + 1) * n].copy_from_slice(&contracted);
    h.fill(0.0);
    for (c, &col) in kept.iter().enumerate() {
        h[(c, c)] = eig.eigenvalues[col];
    }
}

/// Makes `w` orthogonal to the `coeffs.len()` basis vectors in `basis` (column-major,
/// each of `w.len()` entries) by two Gram–Schmidt sweeps, and returns in `coeffs` the
/// components removed (`Vᵀw` before the sweeps).
fn orthogonalize(basis: &[f64], w: &mut [f64], coeffs: &mut [f64]) {
    let n = w.len();
    coeffs.fill(0.0);
    for _ in 0..2 {
        for (c, vi) in coeffs.iter_mut().zip(basis.chunks_exact(n)) {
            let d = dot(vi, w);
            *c += d;
            axpy(-d, vi, w);
        }
    }
}

/// `y += V s` for the basis vectors in `basis` (column-major, each `y.len()` long).
fn combine(basis: &[f64], s: &[f64], y: &mut [f64]) {
    for (vi, &si) in basis.chunks_exact(y.len()).zip(s) {
        axpy(si, vi, y);
    }
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    // Four partial sums: a fixed order, and the additions pipeline.
    let mut s = [0.0; 4];
    let (ca, ra) = a.as_chunks::<4>();
    let (cb, rb) = b.as_chunks::<4>();
    for (x, y) in ca.iter().zip(cb) {
        for l in 0..4 {
            s[l] += x[l] * y[l];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

pub(crate) fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += alpha * xi;
    }
}

pub(crate) fn norm(x: &[f64]) -> f64 {
    dot(x, x).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagonal_operator_gives_its_largest_entry() {
        let d: Vec<f64> = (0..200).map(|k| 1.0 / f64::from(k + 1)).collect();
        let start: Vec<f64> = (0..200).map(|k| 1.0 + f64::from(k % 7)).collect();
        let s = Settings {
            basis: 12,
            tolerance: 1e-12,
            max_applications: 500,
        };
        let r = largest_eigenpair(&start, &s, |x, y| {
            for ((yi, xi), di) in y.iter_mut().zip(x).zip(&d) {
                *yi = di * xi;
            }
        })
        .ok()
        .unwrap();
        assert!((r.value - 1.0).abs() < 1e-12);
        assert!(r.vector[0].abs() > 1.0 - 1e-10);
    }

    #[test]
    fn small_space_is_solved_exactly_as_invariant() {
        let start = [1.0, 1.0, 1.0];
        let s = Settings {
            basis: 10,
            tolerance: 1e-14,
            max_applications: 50,
        };
        let r = largest_eigenpair(&start, &s, |x, y| {
            y[0] = 2.0 * x[0];
            y[1] = 3.0 * x[1];
            y[2] = 5.0 * x[2];
        })
        .ok()
        .unwrap();
        assert!((r.value - 5.0).abs() < 1e-13);
        assert!(r.applications <= 4);
    }
}
#[cfg(test)]
mod restart_tests {
    use super::*;

    #[test]
    fn restarts_converge_on_a_crowded_spectrum() {
        let d: Vec<f64> = (0..400).map(|k| 1.0 - f64::from(k) / 400.0).collect();
        let start: Vec<f64> = (0..400).map(|k| 1.0 + f64::from(k % 7)).collect();
        let s = Settings {
            basis: 8,
            tolerance: 1e-10,
            max_applications: 3000,
        };
        let r = largest_eigenpair(&start, &s, |x, y| {
            for ((yi, xi), di) in y.iter_mut().zip(x).zip(&d) {
                *yi = di * xi;
            }
        });
        let r = r.ok().unwrap();
        assert!((r.value - 1.0).abs() < 1e-10);
        assert!(r.applications > 8, "restarted");
    }
}
