//! Dense linear algebra for the analysis, through faer: eigenvalues of general and
//! symmetric matrices, singular values of complex matrices, frequency responses.

use faer::linalg::solvers::Solve;
use faer::{Mat, Side, c64};
use nalgebra::DMatrix;

/// A complex number `re + j·im`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// The eigenvalues of a square real matrix (empty if faer's iteration did not
/// converge, or for a non-square or non-finite matrix).
///
/// # Examples
/// ```
/// use formation_consensus::lmi::linalg::eigenvalues;
/// use nalgebra::dmatrix;
/// let ev = eigenvalues(&dmatrix![0.0, 1.0; -1.0, 0.0]);
/// assert_eq!(ev.len(), 2);
/// assert!(ev.iter().all(|z| z.re.abs() < 1e-12 && (z.im.abs() - 1.0).abs() < 1e-12));
/// ```
pub fn eigenvalues(m: &DMatrix<f64>) -> Vec<Complex> {
    if !m.is_square() || m.iter().any(|v| !v.is_finite()) {
        return Vec::new();
    }
    to_faer(m)
        .eigenvalues()
        .map(|ev| {
            ev.into_iter()
                .map(|z| Complex { re: z.re, im: z.im })
                .collect()
        })
        .unwrap_or_default()
}

/// The largest real part of the eigenvalues (the spectral abscissa); NaN if they could
/// not be computed.
pub fn spectral_abscissa(m: &DMatrix<f64>) -> f64 {
    let ev = eigenvalues(m);
    if ev.is_empty() {
        return f64::NAN;
    }
    ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The eigenvalues of a symmetric matrix in non-decreasing order (its lower triangle is
/// read; empty on failure).
pub fn symmetric_eigenvalues(m: &DMatrix<f64>) -> Vec<f64> {
    if !m.is_square() || m.iter().any(|v| !v.is_finite()) {
        return Vec::new();
    }
    to_faer(m)
        .self_adjoint_eigenvalues(Side::Lower)
        .unwrap_or_default()
}

/// The largest singular value of `C (jω I − A)⁻¹ D`: the gain of the transfer matrix at
/// the frequency `ω` \[rad/s\] (NaN if `jωI − A` is singular).
pub fn frequency_gain(a: &DMatrix<f64>, d: &DMatrix<f64>, c: &DMatrix<f64>, omega: f64) -> f64 {
    let n = a.nrows();
    let shifted = Mat::<c64>::from_fn(n, n, |i, j| {
        let diag = if i == j { omega } else { 0.0 };
        c64::new(-a[(i, j)], diag)
    });
    let mut x = Mat::<c64>::from_fn(n, d.ncols(), |i, j| c64::new(d[(i, j)], 0.0));
    shifted.partial_piv_lu().solve_in_place(&mut x);
    let cx = Mat::<c64>::from_fn(c.nrows(), d.ncols(), |i, j| {
        let mut s = c64::new(0.0, 0.0);
        for k in 0..n {
            s += x[(k, j)] * c[(i, k)];
        }
        s
    });
    if cx
        .col_iter()
        .flat_map(|c| c.iter().copied().collect::<Vec<_>>())
        .any(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        return f64::NAN;
    }
    cx.singular_values()
        .ok()
        .and_then(|s| s.first().copied())
        .unwrap_or(f64::NAN)
}

/// The smallest singular value of the complex matrix `[A − λI, B]` (the PBH test of
/// the pair `(A, B)` at `λ`: zero iff the mode `λ` is not controllable).
pub fn pbh_margin(a: &DMatrix<f64>, b: &DMatrix<f64>, lambda: Complex) -> f64 {
    let n = a.nrows();
    let m = b.ncols();
    let mat = Mat::<c64>::from_fn(n, n + m, |i, j| {
        if j < n {
            let diag = if i == j { lambda } else { Complex::default() };
            c64::new(a[(i, j)] - diag.re, -diag.im)
        } else {
            c64::new(b[(i, j - n)], 0.0)
        }
    });
    mat.singular_values()
        .ok()
        .and_then(|s| s.get(n.saturating_sub(1)).copied())
        .unwrap_or(f64::NAN)
}

/// The input direction `v` (unit, complex) that `C (jωI − A)⁻¹ D` amplifies most: its
/// top right singular vector, by power iteration on `GᴴG`. Returned as `(Re v, Im v)`.
pub fn worst_input_direction(
    a: &DMatrix<f64>,
    d: &DMatrix<f64>,
    c: &DMatrix<f64>,
    omega: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = a.nrows();
    let w = d.ncols();
    let shifted = Mat::<c64>::from_fn(n, n, |i, j| {
        let diag = if i == j { omega } else { 0.0 };
        c64::new(-a[(i, j)], diag)
    });
    let mut x = Mat::<c64>::from_fn(n, w, |i, j| c64::new(d[(i, j)], 0.0));
    shifted.partial_piv_lu().solve_in_place(&mut x);
    let cm = Mat::<c64>::from_fn(c.nrows(), n, |i, j| c64::new(c[(i, j)], 0.0));
    let g = &cm * &x;
    let gram = g.adjoint() * &g;
    let mut v = Mat::<c64>::from_fn(w, 1, |i, _| {
        #[allow(clippy::cast_precision_loss)]
        let k = i as f64;
        c64::new(1.0 + 0.1 * k, 0.01 * k)
    });
    for _ in 0..500 {
        let next = &gram * &v;
        let norm = next.norm_l2();
        if !(norm > 0.0 && norm.is_finite()) {
            break;
        }
        v = next * faer::Scale(c64::new(1.0 / norm, 0.0));
    }
    let norm = v.norm_l2();
    let scale = if norm > 0.0 { 1.0 / norm } else { 0.0 };
    (
        (0..w).map(|i| v[(i, 0)].re * scale).collect(),
        (0..w).map(|i| v[(i, 0)].im * scale).collect(),
    )
}

/// The unit eigenvectors of a symmetric matrix, as columns ordered like its eigenvalues
/// (non-decreasing); `None` on failure.
pub fn symmetric_eigenvectors(m: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    if !m.is_square() || m.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let evd = to_faer(m).self_adjoint_eigen(Side::Lower).ok()?;
    let u = evd.U();
    Some(DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| u[(i, j)]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn first_order_lag_has_gain_one_over_root_of_one_plus_omega_squared() {
        let (a, d, c) = (dmatrix![-1.0], dmatrix![1.0], dmatrix![1.0]);
        for w in [0.0, 0.5, 3.0] {
            let g = frequency_gain(&a, &d, &c, w);
            assert!(
                (g - 1.0 / (1.0_f64 + w * w).sqrt()).abs() < 1e-12,
                "{w}: {g}"
            );
        }
    }

    #[test]
    fn an_uncontrollable_mode_has_a_zero_pbh_margin() {
        let a = dmatrix![1.0, 0.0; 0.0, -2.0];
        let b = dmatrix![0.0; 1.0];
        assert!(pbh_margin(&a, &b, Complex { re: 1.0, im: 0.0 }) < 1e-12);
        assert!(pbh_margin(&a, &b, Complex { re: -2.0, im: 0.0 }) > 0.1);
    }

    #[test]
    fn symmetric_eigenvalues_come_sorted() {
        let ev = symmetric_eigenvalues(&dmatrix![2.0, 1.0; 1.0, 2.0]);
        assert!((ev[0] - 1.0).abs() < 1e-12 && (ev[1] - 3.0).abs() < 1e-12);
    }
}
