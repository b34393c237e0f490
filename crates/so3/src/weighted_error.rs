//! The weighted attitude tracking error of Section 3.4: (3.100)–(3.105), (3.120), (3.131).
//!
//! With `Q = R_rᵀR` (the attitude seen from the reference) the configuration error
//! `Ψ = ½ tr(K_p(I − Q))` (3.101) has the derivative `Ψ̇ = e_R · e_ω` (3.103) along
//! `Ṙ = R hat(ω)`, `Ṙ_r = R_r hat(ω_r)`, since `Q̇ = Q hat(e_ω)`.
//!
//! # Lemma 3.1, re-derived
//! Write `Q = exp(θ hat(n))`, `A = tr(K_p) I − K_p` (eigenvalues `tr K_p − λ_j > 0`)
//! and `s = sin(θ/2)`. Then
//! ```text
//! Ψ = s² nᵀAn,        ‖e_R‖² = s² (‖An‖² − s² (nᵀAn)²)
//! ```
//! so `Ψ ≥ c₁ ‖e_R‖²` everywhere with `c₁ = 1/(tr K_p − λ_min(K_p))`, and
//! `Ψ ≤ c₂ ‖e_R‖²` with `c₂ = 1/(tr K_p − λ_max(K_p) − ψ)` on the sub-level set
//! `Ψ ≤ ψ < tr K_p − λ_max(K_p)`.
//!
//! Misprint: Lemma 3.1 (3) states the upper bound `Ψ ≤ c₂‖e_R‖²` without a
//! sub-level set; it cannot hold globally, because `e_R = 0` at the three undesired
//! equilibria (3.130)–(3.131) where `Ψ = tr K_p − λ_j > 0`.

// Negated comparisons below reject NaN on purpose (`!(x > 0)` is true for NaN).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use core::fmt;

use nalgebra::{Matrix3, Vector3};

use crate::{Real, SO3, vee};

/// Why a matrix was refused as the weight `K_p` of (3.101).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum WeightError {
    /// The entry `K_p[row][col]` is NaN or infinite.
    NonFinite {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
    },
    /// `K_p[row][col] ≠ K_p[col][row]` beyond rounding (`√ε · max|K_p|`).
    NotSymmetric {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// `K_p[row][col] − K_p[col][row]`.
        difference: f64,
    },
    /// The smallest eigenvalue of `K_p` is not positive.
    NotPositiveDefinite {
        /// The smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// Two eigenvalues closer than `√ε · λ_max`: the undesired equilibria of
    /// (3.130) are then not isolated, and (3.101) needs distinct eigenvalues.
    RepeatedEigenvalues {
        /// The lower of the two eigenvalues.
        lower: f64,
        /// The upper of the two eigenvalues.
        upper: f64,
    },
    /// The symmetric eigen-solver did not converge (only for non-finite-like input).
    EigenSolverFailed,
}

impl fmt::Display for WeightError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { row, col } => write!(f, "K_p[{row}][{col}] is NaN or infinite"),
            Self::NotSymmetric {
                row,
                col,
                difference,
            } => write!(
                f,
                "K_p is not symmetric: K_p[{row}][{col}] − K_p[{col}][{row}] = {difference:e}"
            ),
            Self::NotPositiveDefinite { min_eigenvalue } => write!(
                f,
                "K_p is not positive definite: smallest eigenvalue {min_eigenvalue}"
            ),
            Self::RepeatedEigenvalues { lower, upper } => write!(
                f,
                "K_p needs three distinct eigenvalues, got {lower} and {upper}"
            ),
            Self::EigenSolverFailed => {
                f.write_str("K_p: the symmetric eigen-solver did not converge")
            }
        }
    }
}

impl core::error::Error for WeightError {}

/// Why [`ErrorWeight::quadratic_bounds`] has no upper constant for a level `ψ`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum LevelError {
    /// `ψ` is negative, NaN, or not below `tr K_p − λ_max(K_p)`.
    OutOfRange {
        /// The requested level `ψ`.
        level: f64,
        /// The supremum `tr K_p − λ_max(K_p)` of admissible levels.
        supremum: f64,
    },
}

impl fmt::Display for LevelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::OutOfRange { level, supremum } => write!(
                f,
                "level ψ = {level} must satisfy 0 ≤ ψ < tr K_p − λ_max(K_p) = {supremum}"
            ),
        }
    }
}

impl core::error::Error for LevelError {}

/// A validated weight `K_p` of (3.101): symmetric positive definite with three
/// distinct eigenvalues, stored with its eigen-decomposition.
///
/// # Examples
/// ```
/// use formation_so3::weighted_error::{ErrorWeight, WeightError};
/// use nalgebra::Matrix3;
/// let k = ErrorWeight::try_new(Matrix3::from_diagonal(&[1.0, 2.0, 3.0].into())).unwrap();
/// assert_eq!(k.undesired_values(), [5.0, 4.0, 3.0]);
/// let bad = ErrorWeight::try_new(Matrix3::<f64>::identity());
/// assert!(matches!(bad, Err(WeightError::RepeatedEigenvalues { .. })));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorWeight<T: Real> {
    k_p: Matrix3<T>,
    eigenvalues: [T; 3],
    eigenvectors: [Vector3<T>; 3],
}

/// # Construction
impl<T: Real> ErrorWeight<T> {
    /// Validates `k_p`: finite, symmetric to rounding, positive definite, three
    /// distinct eigenvalues. The stored matrix is the exact symmetric part.
    ///
    /// # Errors
    /// A [`WeightError`] naming the offending entry or eigenvalues.
    pub fn try_new(k_p: Matrix3<T>) -> Result<Self, WeightError> {
        for row in 0..3 {
            for col in 0..3 {
                if !k_p[(row, col)].is_finite() {
                    return Err(WeightError::NonFinite { row, col });
                }
            }
        }
        let scale = k_p.amax();
        let tol = T::eps().sqrt() * scale;
        for row in 0..3 {
            for col in (row + 1)..3 {
                let d = k_p[(row, col)] - k_p[(col, row)];
                if d.abs() > tol {
                    return Err(WeightError::NotSymmetric {
                        row,
                        col,
                        difference: to_f64(d),
                    });
                }
            }
        }
        let sym = (k_p + k_p.transpose()) * T::lit(0.5);
        let eig = nalgebra::linalg::SymmetricEigen::try_new(sym, T::eps(), 1000)
            .ok_or(WeightError::EigenSolverFailed)?;
        let mut idx = [0_usize, 1, 2];
        idx.sort_unstable_by(|&a, &b| {
            eig.eigenvalues[a]
                .partial_cmp(&eig.eigenvalues[b])
                .unwrap_or(core::cmp::Ordering::Equal)
        });
        let eigenvalues = idx.map(|i| eig.eigenvalues[i]);
        let eigenvectors = idx.map(|i| eig.eigenvectors.column(i).into_owned());
        let [l0, l1, l2] = eigenvalues;
        if !(l0 > T::zero()) {
            return Err(WeightError::NotPositiveDefinite {
                min_eigenvalue: to_f64(l0),
            });
        }
        let gap = T::eps().sqrt() * l2;
        for (lower, upper) in [(l0, l1), (l1, l2)] {
            if upper - lower <= gap {
                return Err(WeightError::RepeatedEigenvalues {
                    lower: to_f64(lower),
                    upper: to_f64(upper),
                });
            }
        }
        Ok(Self {
            k_p: sym,
            eigenvalues,
            eigenvectors,
        })
    }
}

/// # Properties
impl<T: Real> ErrorWeight<T> {
    /// The matrix `K_p`.
    #[inline]
    pub fn matrix(&self) -> &Matrix3<T> {
        &self.k_p
    }

    /// The eigenvalues `λ₁ < λ₂ < λ₃` of `K_p`, ascending.
    #[inline]
    pub fn eigenvalues(&self) -> [T; 3] {
        self.eigenvalues
    }

    /// Unit eigenvectors `ν_j` of `K_p`, in the order of [`ErrorWeight::eigenvalues`].
    #[inline]
    pub fn eigenvectors(&self) -> [Vector3<T>; 3] {
        self.eigenvectors
    }

    /// `tr K_p`.
    #[inline]
    pub fn trace(&self) -> T {
        self.k_p.trace()
    }

    /// The values `Ψ = tr(K_p) − λ_j(K_p)` of (3.101) at the three undesired
    /// equilibria `R = R_r exp(π hat(ν_j))`, Eq. (3.131), in the order of
    /// [`ErrorWeight::eigenvalues`] (so descending).
    pub fn undesired_values(&self) -> [T; 3] {
        let tr = self.trace();
        self.eigenvalues.map(|l| tr - l)
    }

    /// The three undesired equilibria `R_r exp(π hat(ν_j))` of (3.129)–(3.130), where
    /// `e_R = 0` but `R ≠ R_r`.
    pub fn undesired_equilibria(&self, reference: &SO3<T>) -> [SO3<T>; 3] {
        self.eigenvectors
            .map(|v| *reference * SO3::exp(&(v * T::pi())))
    }

    /// The constants of Lemma 3.1 (3.105): `c₁ ‖e_R‖² ≤ Ψ ≤ c₂ ‖e_R‖²`.
    ///
    /// `c₁ = 1/(tr K_p − λ_min)` holds everywhere; `c₂ = 1/(tr K_p − λ_max − ψ)` holds
    /// on the sub-level set `Ψ ≤ ψ` (see the module documentation for the
    /// derivation, and the misprint it corrects).
    ///
    /// # Errors
    /// [`LevelError::OutOfRange`] unless `0 ≤ ψ < tr K_p − λ_max`.
    pub fn quadratic_bounds(&self, level: T) -> Result<(T, T), LevelError> {
        let tr = self.trace();
        let [l0, _, l2] = self.eigenvalues;
        let supremum = tr - l2;
        if !(level >= T::zero() && level < supremum) {
            return Err(LevelError::OutOfRange {
                level: to_f64(level),
                supremum: to_f64(supremum),
            });
        }
        Ok((T::one() / (tr - l0), T::one() / (supremum - level)))
    }

    /// The global lower constant `c₁ = 1/(tr K_p − λ_min(K_p))` of (3.105).
    pub fn c1(&self) -> T {
        T::one() / (self.trace() - self.eigenvalues[0])
    }
}

/// The weighted tracking error evaluated along the flow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightedErrorEval<T: Real> {
    /// `Ψ = ½ tr(K_p(I − R_rᵀR))` (3.101), ≥ 0.
    pub psi: T,
    /// `e_R = ½ (K_p R_rᵀR − RᵀR_r K_p)^∨` (3.104), body frame.
    pub e_r: Vector3<T>,
    /// `e_ω = ω − RᵀR_r ω_r` (3.100) \[rad/s\], body frame.
    pub e_omega: Vector3<T>,
    /// `E = ½ [tr(RᵀR_r K_p) I − RᵀR_r K_p]`, with `ė_R = E e_ω` (3.120).
    pub rate_matrix: Matrix3<T>,
    /// `ė_R = E e_ω` (3.120).
    pub e_r_dot: Vector3<T>,
    /// `RᵀR_r`, the reference seen from the body (shared by the tracking law).
    pub body_from_reference: Matrix3<T>,
}

/// The weighted attitude error of Section 3.4 between the body `(R, ω)` and the
/// reference `(R_r, ω_r)`.
///
/// Implements (3.100), (3.101), (3.104) and (3.120):
/// ```text
/// e_ω = ω − RᵀR_r ω_r
/// Ψ   = ½ tr(K_p (I − R_rᵀR))
/// e_R = ½ (K_p R_rᵀR − RᵀR_r K_p)^∨
/// ė_R = ½ [tr(RᵀR_r K_p) I − RᵀR_r K_p] e_ω
/// ```
/// (3.120) follows from `Q̇ = Q hat(e_ω)` for `Q = R_rᵀR` and the identity
/// `hat(x) A + Aᵀ hat(x) = ((tr A) I − A) x)^` with `A = QᵀK_p`.
///
/// Misprint: (3.121) reads `‖tr(A)I − A‖_F = ½√(tr K_p² + (tr A)²)`; the norm itself is
/// `√(‖A‖_F² + (tr A)²)` (expand `‖tr(A)I − A‖_F² = 3tr²A − 2tr²A + ‖A‖_F²`, and
/// `‖RᵀR_rK_p‖_F² = tr K_p²`) — the ½ belongs to `E`, not to the norm.
///
/// # Examples
/// ```
/// use formation_so3::{SO3, weighted_error::{ErrorWeight, weighted_error}};
/// use nalgebra::{Matrix3, Vector3};
/// let k = ErrorWeight::try_new(Matrix3::from_diagonal(&Vector3::new(1.0_f64, 2.0, 3.0))).unwrap();
/// let r = SO3::exp(&Vector3::new(0.1, 0.2, -0.1));
/// let e = weighted_error(&k, &r, &Vector3::zeros(), &r, &Vector3::zeros());
/// assert!(e.psi.abs() < 1e-15 && e.e_r.norm() < 1e-15);
/// ```
pub fn weighted_error<T: Real>(
    weight: &ErrorWeight<T>,
    attitude: &SO3<T>,
    omega: &Vector3<T>,
    reference: &SO3<T>,
    reference_omega: &Vector3<T>,
) -> WeightedErrorEval<T> {
    let half = T::lit(0.5);
    let k = &weight.k_p;
    // Q = R_rᵀ R, P = Qᵀ = RᵀR_r
    let q = reference.matrix().tr_mul(attitude.matrix());
    let p = q.transpose();
    let kq = k * q;
    let tr_kq = kq.trace();
    let psi = half * (k.trace() - tr_kq);
    // vee takes the skew part: vee(K Q) = ½ (K Q − Qᵀ K)^∨
    let e_r = vee(&kq);
    let e_omega = omega - p * reference_omega;
    // RᵀR_r K_p = Qᵀ K_p = (K_p Q)ᵀ, K_p being stored exactly symmetric.
    let pk = kq.transpose();
    let rate_matrix = (Matrix3::identity() * tr_kq - pk) * half;
    let e_r_dot = rate_matrix * e_omega;
    WeightedErrorEval {
        psi,
        e_r,
        e_omega,
        rate_matrix,
        e_r_dot,
        body_from_reference: p,
    }
}

pub(crate) fn to_f64<T: Real>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn weight() -> ErrorWeight<f64> {
        ErrorWeight::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0))).unwrap()
    }

    #[test]
    fn psi_is_symmetric_in_its_argument() {
        let k = weight();
        let r = SO3::exp(&Vector3::new(0.4, -1.0, 0.3));
        let rr = SO3::exp(&Vector3::new(-0.2, 0.5, 1.1));
        let a = weighted_error(&k, &r, &Vector3::zeros(), &rr, &Vector3::zeros());
        let b = weighted_error(&k, &rr, &Vector3::zeros(), &r, &Vector3::zeros());
        assert!((a.psi - b.psi).abs() < 1e-14);
    }

    #[test]
    fn rejects_asymmetric_and_indefinite() {
        let mut m = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
        m[(0, 1)] = 0.1;
        assert!(matches!(
            ErrorWeight::try_new(m),
            Err(WeightError::NotSymmetric { row: 0, col: 1, .. })
        ));
        let m = Matrix3::from_diagonal(&Vector3::new(-1.0, 2.0, 3.0));
        assert!(matches!(
            ErrorWeight::try_new(m),
            Err(WeightError::NotPositiveDefinite { .. })
        ));
        let mut m = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
        m[(2, 2)] = f64::NAN;
        assert!(matches!(
            ErrorWeight::try_new(m),
            Err(WeightError::NonFinite { row: 2, col: 2 })
        ));
    }
}
