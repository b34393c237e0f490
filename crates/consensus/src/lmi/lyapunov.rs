//! A common quadratic Lyapunov function of a set of matrices.

use nalgebra::DMatrix;

use super::error::{DesignError, PolytopeError};
use super::robust::{largest, smallest, solve};
use super::sdp::{AffineMatrix, Sdp};

/// `P ≻ 0` with `AₖᵀP + PAₖ ≺ 0` for every `Aₖ`, normalized to `tr P = 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct CommonLyapunov {
    /// `P`, `tr P = 1`.
    pub p: DMatrix<f64>,
    /// The verified margin `min(λ_min(P), minₖ −λ_max(AₖᵀP + PAₖ))` (> 0).
    pub margin: f64,
}

/// Finds a common quadratic Lyapunov function `V = xᵀPx` of `ẋ = Aₖx` for every `k`
/// (so of every `ẋ = A(ρ)x`, `A(ρ)` in their convex hull).
///
/// The strict LMIs are homogeneous in `P`, so the margin program normalizes the scale:
/// maximize `t` subject to `AₖᵀP + PAₖ ≼ −tI`, `P ≽ tI`, `tr P = 1`. It always has an
/// optimum; the LMIs are feasible iff `t* > 0` (`margin_min` is the threshold).
///
/// # Errors
/// [`DesignError::Polytope`] for no matrix, a non-square one, mismatched sizes or a NaN
/// entry; [`DesignError::Infeasible`] if no common `P` exists; [`DesignError::Solver`]
/// if Clarabel stops without an optimum.
///
/// # Examples
/// The example of MATLAB's `feasp`:
/// ```
/// use formation_consensus::lmi::common_lyapunov;
/// use nalgebra::dmatrix;
/// let a = [
///     dmatrix![-1.0, 2.0; 1.0, -3.0],
///     dmatrix![-0.8, 1.5; 1.3, -2.7],
///     dmatrix![-1.4, 0.9; 0.7, -2.0],
/// ];
/// let v = common_lyapunov(&a, 1e-9)?;
/// assert!(v.margin > 0.0);
/// # Ok::<(), formation_consensus::lmi::DesignError>(())
/// ```
pub fn common_lyapunov(
    matrices: &[DMatrix<f64>],
    margin_min: f64,
) -> Result<CommonLyapunov, DesignError> {
    let n = matrices.first().map_or(0, DMatrix::nrows);
    if n == 0 {
        return Err(PolytopeError::NoVertex.into());
    }
    for (k, a) in matrices.iter().enumerate() {
        if a.nrows() != n || a.ncols() != n {
            return Err(PolytopeError::Shape {
                matrix: "A",
                index: k,
                expected_rows: n,
                expected_cols: n,
                rows: a.nrows(),
                cols: a.ncols(),
            }
            .into());
        }
        if a.iter().any(|v| !v.is_finite()) {
            return Err(PolytopeError::NotFinite {
                matrix: "A",
                index: k,
            }
            .into());
        }
    }
    if !(margin_min.is_finite() && margin_min > 0.0) {
        return Err(DesignError::Option {
            name: "margin_min",
            value: margin_min,
        });
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let mut sdp = Sdp::new();
    let p = sdp.add_symmetric(n);
    let t = sdp.add_variables(1);
    for a in matrices {
        // −(AᵀP + PA) − tI ≽ 0.
        let mut g = AffineMatrix::zeros(n);
        g.add_symmetric(&p, 0, 0, &(-a.transpose()), &eye);
        g.add_symmetric(&p, 0, 0, &(-&eye), a);
        g.add_term(t, 0, 0, &(-&eye));
        sdp.psd(g);
    }
    let mut positive = AffineMatrix::zeros(n);
    positive.add_symmetric(&p, 0, 0, &eye, &eye);
    positive.add_term(t, 0, 0, &(-&eye));
    sdp.psd(positive);
    sdp.equal((0..n).map(|i| (p.var(i, i), 1.0)).collect(), 1.0);
    sdp.minimize(t, -1.0);
    let solution = solve(&sdp, 200)?;
    let margin_opt = solution.x.get(t).copied().unwrap_or(f64::NAN);
    let gap = (solution.objective - solution.dual_objective).abs();
    let pm = p.value(&solution.x);
    let verified = matrices
        .iter()
        .map(|a| -largest(&(a.transpose() * &pm + &pm * a)))
        .fold(smallest(&pm), f64::min);
    if margin_opt > margin_min && verified > 0.0 {
        Ok(CommonLyapunov {
            p: pm,
            margin: verified,
        })
    } else {
        Err(DesignError::Infeasible {
            margin: margin_opt,
            gap,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    fn feasp_example() -> Vec<DMatrix<f64>> {
        vec![
            dmatrix![-1.0, 2.0; 1.0, -3.0],
            dmatrix![-0.8, 1.5; 1.3, -2.7],
            dmatrix![-1.4, 0.9; 0.7, -2.0],
        ]
    }

    #[test]
    fn the_feasp_example_has_a_common_lyapunov_matrix() {
        let v = common_lyapunov(&feasp_example(), 1e-9).unwrap();
        for a in feasp_example() {
            assert!(largest(&(a.transpose() * &v.p + &v.p * a)) < 0.0);
        }
        assert!(smallest(&v.p) > 0.0);
        assert!((v.p.trace() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn an_unstable_vertex_makes_the_feasp_example_infeasible() {
        // A₃ perturbed to an unstable matrix: no P can make AᵀP + PA ≺ 0 at it.
        let mut a = feasp_example();
        a[2] = dmatrix![0.2, 0.9; 0.7, -2.0];
        assert!(largest(&(&a[2] + a[2].transpose())) > 0.0);
        let e = common_lyapunov(&a, 1e-9).unwrap_err();
        let DesignError::Infeasible { margin, .. } = e else {
            panic!("expected infeasibility, got {e}");
        };
        assert!(margin <= 1e-9, "{margin}");
    }

    #[test]
    fn two_stable_matrices_without_a_common_lyapunov_function_are_infeasible() {
        // Each Hurwitz, but a convex combination is not: no common P can exist.
        let a1 = dmatrix![-0.1, 1.0; -10.0, -0.1];
        let a2 = dmatrix![-0.1, 10.0; -1.0, -0.1];
        let mid = (&a1 + &a2) * 0.5;
        assert!(super::super::linalg::spectral_abscissa(&a1) < 0.0);
        assert!(super::super::linalg::spectral_abscissa(&a2) < 0.0);
        assert!(
            super::super::linalg::spectral_abscissa(&mid) < 0.0,
            "the midpoint is stable; the switching combination is what breaks it"
        );
        assert!(matches!(
            common_lyapunov(&[a1, a2], 1e-9),
            Err(DesignError::Infeasible { .. })
        ));
    }
}
