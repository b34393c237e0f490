//! Verification of a consensus gain: the closed-loop disagreement dynamics at every
//! vertex and every Laplacian eigenvalue, and the exact H∞ norm of their linear part.
//!
//! With `uᵢ = G Σⱼ aᵢⱼ (xᵢ − xⱼ)` (5.7), `G = k₂K`, the linear part of the disagreement
//! dynamics (5.10) splits in the Laplacian's eigenbasis into the modes
//! `ẽ̇ₖ = (A + λₖ B G) ẽₖ + D ω̃ₖ`, `z̃ₖ = C ẽₖ`, `k = 2 … n`: the network is Hurwitz iff
//! every mode is, and its H∞ norm from `Ω` to `Z` is the largest of the modes' norms.

use nalgebra::DMatrix;

use super::linalg::{Complex, eigenvalues, frequency_gain, spectral_abscissa};
use super::polytope::Polytope;
use super::spectrum::LaplacianSpectrum;

/// `A + λ B G`: the matrix of the disagreement mode of Laplacian eigenvalue `λ`.
pub fn disagreement_matrix(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    law_gain: &DMatrix<f64>,
    lambda: f64,
) -> DMatrix<f64> {
    a + b * law_gain * lambda
}

/// The spectral abscissa of one disagreement mode at one vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeCheck {
    /// The vertex.
    pub vertex: usize,
    /// The Laplacian eigenvalue `λₖ`.
    pub lambda: f64,
    /// `max Re eig(Aᵥ + λₖ B G)` (< 0: the mode decays).
    pub abscissa: f64,
}

/// The spectral abscissa of every disagreement mode `A_v + λₖ B G` for every vertex
/// `v` and every `λₖ` of `network`.
///
/// # Examples
/// ```
/// use formation_consensus::lmi::{verify::disagreement_abscissae, LaplacianSpectrum, Polytope};
/// use nalgebra::dmatrix;
/// let model = Polytope::builder(vec![dmatrix![1.0]], dmatrix![1.0]).build()?;
/// let network = LaplacianSpectrum::from_bounds(1.0, 3.0)?;
/// let checks = disagreement_abscissae(&model, &dmatrix![-2.0], &network);
/// assert!(checks.iter().all(|c| c.abscissa < 0.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn disagreement_abscissae(
    model: &Polytope,
    law_gain: &DMatrix<f64>,
    network: &LaplacianSpectrum,
) -> Vec<ModeCheck> {
    let mut out = Vec::new();
    for (vertex, a) in model.vertices().iter().enumerate() {
        for &lambda in network.nonzero() {
            out.push(ModeCheck {
                vertex,
                lambda,
                abscissa: spectral_abscissa(&disagreement_matrix(a, model.b(), law_gain, lambda)),
            });
        }
    }
    out
}

/// Why an H∞ norm could not be computed.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum NormError {
    /// `A` is not Hurwitz (the norm is infinite).
    NotHurwitz {
        /// Its spectral abscissa.
        abscissa: f64,
    },
    /// Mismatched shapes or non-finite entries.
    Shape,
    /// An eigenvalue computation failed.
    Eigenvalues,
}

impl core::fmt::Display for NormError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Self::NotHurwitz { abscissa } => {
                write!(
                    f,
                    "A is not Hurwitz (spectral abscissa {abscissa}): the H∞ norm is infinite"
                )
            }
            Self::Shape => write!(f, "A, D, C have mismatched shapes or a non-finite entry"),
            Self::Eigenvalues => write!(f, "an eigenvalue computation failed"),
        }
    }
}

impl core::error::Error for NormError {}

/// The H∞ norm of `G(s) = C (sI − A)⁻¹ D` and where it peaks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HinfNorm {
    /// `σ_max(G(jω*))`: a gain attained at `ω*`, within the relative tolerance of the
    /// norm (a lower bound of it).
    pub value: f64,
    /// An upper bound: the Hamiltonian at this level has no imaginary eigenvalue.
    pub upper: f64,
    /// The peak frequency `ω*` \[rad/s\].
    pub frequency: f64,
}

/// The exact H∞ norm of `C (sI − A)⁻¹ D` for a Hurwitz `A`, by the Hamiltonian test of
/// Boyd–Balakrishnan with the level update of Bruinsma–Steinbuch.
///
/// `γ` exceeds the norm iff the Hamiltonian
/// ```text
/// H(γ) = ⎡ A        D Dᵀ / γ² ⎤
///        ⎣ −CᵀC     −Aᵀ       ⎦
/// ```
/// has no eigenvalue on the imaginary axis. Starting from the largest gain at `0` and at
/// the moduli of the eigenvalues of `A`, each round tests `γ = (1 + 2 tol) γ_lo`; if
/// `H(γ)` has imaginary eigenvalues `jωᵢ`, the gain at each `ωᵢ` and at the midpoints
/// between them raises `γ_lo`, else `γ` is an upper bound and the search stops. The
/// convergence is quadratic.
///
/// # Errors
/// [`NormError::NotHurwitz`], [`NormError::Shape`], [`NormError::Eigenvalues`].
///
/// # Examples
/// `1/(s² + 0.2 s + 1)` peaks at `ω = √0.98` with gain `1/(0.2 √0.99)`:
/// ```
/// use formation_consensus::lmi::verify::hinf_norm;
/// use nalgebra::dmatrix;
/// let a = dmatrix![0.0, 1.0; -1.0, -0.2];
/// let n = hinf_norm(&a, &dmatrix![0.0; 1.0], &dmatrix![1.0, 0.0], 1e-9)?;
/// assert!((n.value - 1.0 / (0.2 * 0.99_f64.sqrt())).abs() < 1e-6);
/// assert!((n.frequency - 0.98_f64.sqrt()).abs() < 1e-3);
/// # Ok::<(), formation_consensus::lmi::verify::NormError>(())
/// ```
pub fn hinf_norm(
    a: &DMatrix<f64>,
    d: &DMatrix<f64>,
    c: &DMatrix<f64>,
    tol: f64,
) -> Result<HinfNorm, NormError> {
    let n = a.nrows();
    if !a.is_square()
        || d.nrows() != n
        || c.ncols() != n
        || [a, d, c].iter().any(|m| m.iter().any(|v| !v.is_finite()))
    {
        return Err(NormError::Shape);
    }
    let ev = eigenvalues(a);
    if ev.len() != n {
        return Err(NormError::Eigenvalues);
    }
    let abscissa = ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if !(abscissa.is_finite() && abscissa < 0.0) {
        return Err(NormError::NotHurwitz { abscissa });
    }
    let tol = tol.clamp(1e-12, 1e-2);
    let gain = |w: f64| frequency_gain(a, d, c, w);
    let (mut lo, mut peak) = (gain(0.0), 0.0);
    for z in &ev {
        let w = z.im.abs().max(z.re.abs().hypot(z.im));
        let g = gain(w);
        if g > lo {
            lo = g;
            peak = w;
        }
    }
    if !(lo.is_finite() && lo > 0.0) {
        return Ok(HinfNorm {
            value: 0.0,
            upper: 0.0,
            frequency: 0.0,
        });
    }
    let ddt = d * d.transpose();
    let ctc = c.transpose() * c;
    for _ in 0..60 {
        let level = (1.0 + 2.0 * tol) * lo;
        let mut h = DMatrix::zeros(2 * n, 2 * n);
        h.view_mut((0, 0), (n, n)).copy_from(a);
        h.view_mut((0, n), (n, n))
            .copy_from(&(&ddt / (level * level)));
        h.view_mut((n, 0), (n, n)).copy_from(&(-&ctc));
        h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
        let scale = 1.0 + h.norm();
        let hev = eigenvalues(&h);
        if hev.len() != 2 * n {
            return Err(NormError::Eigenvalues);
        }
        let mut omegas: Vec<f64> = hev
            .iter()
            .filter(|z: &&Complex| z.re.abs() <= 1e-8 * scale && z.im >= 0.0)
            .map(|z| z.im)
            .collect();
        if omegas.is_empty() {
            return Ok(HinfNorm {
                value: lo,
                upper: level,
                frequency: peak,
            });
        }
        omegas.sort_by(f64::total_cmp);
        let mut candidates = omegas.clone();
        candidates.extend(omegas.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        let mut raised = false;
        for w in candidates {
            let g = gain(w);
            if g > lo {
                raised |= g > lo * (1.0 + tol);
                lo = g;
                peak = w;
            }
        }
        if !raised {
            return Ok(HinfNorm {
                value: lo,
                upper: level,
                frequency: peak,
            });
        }
    }
    Ok(HinfNorm {
        value: lo,
        upper: f64::INFINITY,
        frequency: peak,
    })
}

/// The H∞ norm of one disagreement mode at one vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeNorm {
    /// The vertex.
    pub vertex: usize,
    /// The Laplacian eigenvalue `λₖ`.
    pub lambda: f64,
    /// The norm of `C (sI − Aᵥ − λₖ BG)⁻¹ D`.
    pub norm: HinfNorm,
}

/// The exact H∞ norm of the linear disagreement dynamics, mode by mode, at every vertex:
/// the network's norm at vertex `v` is the largest over `λₖ`.
///
/// # Errors
/// The first mode whose norm fails ([`NormError::NotHurwitz`] for an unstable mode).
pub fn disagreement_hinf_norms(
    model: &Polytope,
    law_gain: &DMatrix<f64>,
    network: &LaplacianSpectrum,
) -> Result<Vec<ModeNorm>, NormError> {
    let mut out = Vec::new();
    for (vertex, a) in model.vertices().iter().enumerate() {
        for &lambda in network.nonzero() {
            let m = disagreement_matrix(a, model.b(), law_gain, lambda);
            out.push(ModeNorm {
                vertex,
                lambda,
                norm: hinf_norm(&m, model.d(), model.c(), 1e-9)?,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::dmatrix;

    #[test]
    fn hinf_norm_of_a_first_order_lag_is_its_dc_gain() {
        let n = hinf_norm(&dmatrix![-2.0], &dmatrix![3.0], &dmatrix![1.0], 1e-10).unwrap();
        assert!((n.value - 1.5).abs() < 1e-9, "{n:?}");
        assert!(n.upper >= n.value && n.upper < 1.5 * (1.0 + 1e-8));
    }

    #[test]
    fn hinf_norm_matches_a_dense_frequency_sweep() {
        let a = dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; -1.0, -1.5, -0.8];
        let d = dmatrix![0.0, 1.0; 1.0, 0.0; 0.0, 1.0];
        let c = dmatrix![1.0, 0.5, 0.0];
        let n = hinf_norm(&a, &d, &c, 1e-10).unwrap();
        let sweep = (0..200_000)
            .map(|k| frequency_gain(&a, &d, &c, f64::from(k) * 5e-5))
            .fold(0.0, f64::max);
        assert!(n.value >= sweep * (1.0 - 1e-9), "{} < {sweep}", n.value);
        assert!(n.value <= sweep * (1.0 + 1e-6), "{} ≫ {sweep}", n.value);
    }

    #[test]
    fn an_unstable_matrix_has_no_hinf_norm() {
        assert!(matches!(
            hinf_norm(&dmatrix![0.5], &dmatrix![1.0], &dmatrix![1.0], 1e-9),
            Err(NormError::NotHurwitz { .. })
        ));
    }
}
