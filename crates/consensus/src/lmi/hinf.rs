//! H∞ consensus over a polytope of agent models (Problem 5.2), with a derived vertex
//! LMI in place of the garbled (5.35)–(5.36).

use nalgebra::DMatrix;

use super::error::DesignError;
use super::polytope::Polytope;
use super::robust::{largest, smallest, solve};
use super::sdp::{AffineMatrix, Sdp};
use super::spectrum::LaplacianSpectrum;

/// The search region and tolerances of the H∞ synthesis.
///
/// `γ` is minimized over the region, and a smaller `γ` is bought with a larger gain: the
/// bounds `P ≽ εI` (so `‖K‖ ≤ ‖B‖/2ε`) and `k₃ ≤ κ` (so `k₂ ≤ κ/λ₂`) are the design's
/// gain budget. The defaults (`ε = 0.1`, `κ = 10`) keep gains of the order of the
/// model's own rates for a model scaled to rates of order one; widen them for a lower
/// `γ` with a stiffer law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HinfOptions {
    /// Lower bound `ε` of `P ≽ εI`. Default `0.1`.
    pub p_min: f64,
    /// Upper bound of `tr P`. Default `10⁴`.
    pub trace_max: f64,
    /// Upper bound of `k₃`. Default `10`.
    pub k3_max: f64,
    /// Upper bound of `γ²` in the feasibility phase. Default `10⁸`.
    pub gamma2_max: f64,
    /// Upper bound of the Young scalings `sₖ`. Default `10⁶`.
    pub scaling_max: f64,
    /// The strictness `δ` of `Hₖ ≼ −δI` in the `γ`-minimization (capped at half the
    /// feasibility margin). Default `10⁻⁷`.
    pub strictness: f64,
    /// Clarabel's iteration limit per phase. Default 200.
    pub max_iter: u32,
}

impl Default for HinfOptions {
    fn default() -> Self {
        Self {
            p_min: 0.1,
            trace_max: 1e4,
            k3_max: 10.0,
            gamma2_max: 1e8,
            scaling_max: 1e6,
            strictness: 1e-7,
            max_iter: 200,
        }
    }
}

impl HinfOptions {
    fn validate(&self, n: usize) -> Result<(), DesignError> {
        for (name, value) in [
            ("p_min", self.p_min),
            ("trace_max", self.trace_max),
            ("k3_max", self.k3_max),
            ("gamma2_max", self.gamma2_max),
            ("scaling_max", self.scaling_max),
            ("strictness", self.strictness),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(DesignError::Option { name, value });
            }
        }
        #[allow(clippy::cast_precision_loss)]
        if self.p_min * n as f64 >= self.trace_max {
            return Err(DesignError::Option {
                name: "trace_max",
                value: self.trace_max,
            });
        }
        if self.max_iter == 0 {
            return Err(DesignError::Option {
                name: "max_iter",
                value: 0.0,
            });
        }
        Ok(())
    }
}

/// An H∞ consensus gain and its certified level `γ`.
#[derive(Clone, Debug, PartialEq)]
pub struct HinfDesign {
    /// `P ≻ 0` of the storage function `V = Σᵢ eᵢᵀ P⁻¹ eᵢ`.
    pub p: DMatrix<f64>,
    /// `P⁻¹`.
    pub p_inv: DMatrix<f64>,
    /// `k₃ = k₂ λ₂`.
    pub k3: f64,
    /// `k₂ = k₃ / λ₂` (any larger `k₂` keeps the certificate).
    pub k2: f64,
    /// `K = −½ Bᵀ P⁻¹`.
    pub k: DMatrix<f64>,
    /// The certified level: `∫ZᵀZ ≤ γ² ∫ΩᵀΩ` from rest (5.23), for every model of the
    /// polytope and every `f` with Lipschitz constant `k₁`.
    pub gamma: f64,
    /// The Young (S-procedure) scalings `sₖ`, one per vertex (empty without a
    /// nonlinearity).
    pub scalings: Vec<f64>,
    /// The `λ₂` the design used.
    pub lambda2: f64,
}

impl HinfDesign {
    /// The matrix `k₂ K` of the law (5.7).
    pub fn law_gain(&self) -> DMatrix<f64> {
        &self.k * self.k2
    }
}

/// Whether the model has a nonlinearity to bound (`k₁ > 0` and `B₁ ≠ 0`).
fn has_nonlinearity(model: &Polytope) -> bool {
    model.lipschitz() > 0.0 && model.b1().iter().any(|v| *v != 0.0)
}

/// `Hₖ(P, k₃, γ², sₖ)`, the left-hand side of the H∞ vertex LMI at vertex `A` (see
/// [`design_hinf_consensus`]); without a nonlinearity the third block row and column
/// are absent.
pub fn hinf_vertex_matrix(
    model: &Polytope,
    a: &DMatrix<f64>,
    p: &DMatrix<f64>,
    k3: f64,
    gamma2: f64,
    scaling: f64,
) -> DMatrix<f64> {
    let n = model.states();
    let w = model.d().ncols();
    let z = model.c().nrows();
    let lip = has_nonlinearity(model);
    let size = n + w + if lip { n } else { 0 } + z;
    let (b, b1, k1, d, c) = (
        model.b(),
        model.b1(),
        model.lipschitz(),
        model.d(),
        model.c(),
    );
    let mut h = DMatrix::zeros(size, size);
    let mut top = a * p + p * a.transpose() - b * b.transpose() * k3;
    if lip {
        top += b1 * b1.transpose() * (scaling * k1 * k1);
    }
    h.view_mut((0, 0), (n, n)).copy_from(&top);
    h.view_mut((0, n), (n, w)).copy_from(d);
    h.view_mut((n, 0), (w, n)).copy_from(&d.transpose());
    h.view_mut((n, n), (w, w))
        .copy_from(&(-DMatrix::<f64>::identity(w, w) * gamma2));
    let mut at = n + w;
    if lip {
        h.view_mut((0, at), (n, n)).copy_from(p);
        h.view_mut((at, 0), (n, n)).copy_from(p);
        h.view_mut((at, at), (n, n))
            .copy_from(&(-DMatrix::<f64>::identity(n, n) * scaling));
        at += n;
    }
    let cp = c * p;
    h.view_mut((at, 0), (z, n)).copy_from(&cp);
    h.view_mut((0, at), (n, z)).copy_from(&cp.transpose());
    h.view_mut((at, at), (z, z))
        .copy_from(&(-DMatrix::<f64>::identity(z, z)));
    h
}

/// Designs the consensus law (5.7) with the smallest certified H∞ level `γ` from the
/// disturbances `Ω` to the disagreement outputs `Z` (5.5)–(5.6), for every model of the
/// polytope.
///
/// # Derivation
/// The printed LMIs (5.35)–(5.36) cannot be used: their block matrices have rows of
/// different lengths, `Q` and `Qᵢ` mix, and the `ε`-expansion (5.34) is not an
/// identity. The derivation below replaces them.
///
/// With `eᵢ = xᵢ − x̄` the disagreement obeys (5.21)
/// `Ė = (I ⊗ A + k₂ L ⊗ BK) E + ν + (F ⊗ D) Ω`, `F = I − 𝟙𝟙ᵀ/n`, `Z = (I ⊗ C) E`, with
/// `νᵢ = B₁(f(xᵢ) − (1/n)Σⱼ f(xⱼ))`. Take `V = Σᵢ eᵢᵀ P⁻¹ eᵢ` and `K = −½BᵀP⁻¹` (so
/// `BKP = −½BBᵀ`). Since `Σᵢ eᵢ = 0`, (5.15) gives `Σᵢ eᵢᵀP⁻¹νᵢ = Σᵢ eᵢᵀP⁻¹B₁φᵢ`
/// with `φᵢ = f(xᵢ) − f(x̄)`, `‖φᵢ‖ ≤ k₁‖eᵢ‖`; Young's inequality with a free weight
/// `s > 0` (the S-procedure for this one quadratic constraint) bounds
/// `2eᵢᵀP⁻¹B₁φᵢ ≤ s k₁² eᵢᵀP⁻¹B₁B₁ᵀP⁻¹eᵢ + s⁻¹‖eᵢ‖²`. An orthogonal `U` with first
/// column `𝟙/√n` diagonalizes `L` and `F` together (`UᵀLU = diag(0, λ₂ … λₙ)`,
/// `UᵀFU = diag(0, I)`); in `ẽ = (Uᵀ ⊗ I)E`, `ω̃ = (Uᵀ ⊗ I)Ω` the linear part splits
/// into the modes `ẽ̇ₖ = (A − ½k₂λₖBBᵀP⁻¹)ẽₖ + Dω̃ₖ`, `k ≥ 2`, the bound above is
/// block-diagonal in either basis, `‖Z‖ = Σₖ‖Cẽₖ‖²` and `‖Ω‖² ≥ Σ_{k≥2}‖ω̃ₖ‖²`. So
/// `V̇ + ZᵀZ − γ²ΩᵀΩ < 0` for all `E ≠ 0, Ω` if, for every mode `k ≥ 2`,
///
/// ```text
/// ⎡ He(P⁻¹A) − k₂λₖ P⁻¹BBᵀP⁻¹ + s k₁² P⁻¹B₁B₁ᵀP⁻¹ + s⁻¹ I + CᵀC    P⁻¹D ⎤
/// ⎣ DᵀP⁻¹                                                          −γ² I ⎦ ≺ 0 .
/// ```
///
/// The congruence `diag(P, I)` and two Schur complements (of `s⁻¹P²` and `PCᵀCP`) make
/// it linear in `(P, k₃ = k₂λ₂, γ², s)`: at every vertex `Aₖ`, with its own `sₖ`,
///
/// ```text
/// ⎡ Aₖ P + P Aₖᵀ − k₃ BBᵀ + sₖ k₁² B₁B₁ᵀ    D      P      P Cᵀ ⎤
/// ⎢ Dᵀ                                    −γ² I   0       0   ⎥
/// ⎢ P                                      0     −sₖ I    0   ⎥ ≺ 0 .
/// ⎣ C P                                    0      0      −I   ⎦
/// ```
///
/// It is affine in `(Aₖ, sₖ)` jointly, so a convex combination of the vertex LMIs is the
/// LMI at `A(ρ)` with `s(ρ) = Σ ρₖ sₖ`: the vertices cover the polytope. The Laplacian
/// enters only through `−k₂λ BBᵀ`, which decreases as `λ` grows (`k₂ ≥ 0`), so the LMI at
/// `λ₂` implies it at `λ₃ … λₙ`: one LMI per vertex, independent of the network size.
/// With `f = 0` it is the bounded-real lemma of each mode, so `γ` bounds the exact H∞
/// norm of the linear disagreement dynamics at every vertex and every `λₖ`.
///
/// The program has two phases: the margin form (maximize `t` with `Hₖ ≼ −tI`,
/// `P ≽ εI`, `tr P`, `k₃`, `γ²`, `sₖ` bounded) decides feasibility; then `γ²` is
/// minimized subject to `Hₖ ≼ −δI`.
///
/// # Misprints
/// (5.35)–(5.36) are garbled (see above); (5.33) places `Q²` outside the Kronecker
/// product (`I ⊗ (k₁²B₁B₁ᵀ) + Q²`), where the derivation (5.27) has `I ⊗ (k₁²B₁B₁ᵀ + Q²)`;
/// (5.36) writes `Bᵢ` for the vertex-independent `B`.
///
/// # Errors
/// As [`super::design_robust_consensus`]: [`DesignError::Option`],
/// [`DesignError::Infeasible`] (never a gain), [`DesignError::Solver`].
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::lmi::{design_hinf_consensus, HinfOptions, LaplacianSpectrum, Polytope};
/// use nalgebra::dmatrix;
/// let model = Polytope::builder(vec![dmatrix![0.0, 1.0; 0.0, -0.2]], dmatrix![0.0; 1.0])
///     .disturbance(dmatrix![0.0; 1.0])
///     .performance(dmatrix![1.0, 0.0])
///     .build()?;
/// let network = LaplacianSpectrum::from_graph(&Graph::line(4))?;
/// let design = design_hinf_consensus(&model, &network, &HinfOptions::default())?;
/// assert!(design.gamma > 0.0 && design.gamma.is_finite());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn design_hinf_consensus(
    model: &Polytope,
    network: &LaplacianSpectrum,
    options: &HinfOptions,
) -> Result<HinfDesign, DesignError> {
    let n = model.states();
    options.validate(n)?;
    let lambda2 = network.lambda2();
    let lip = has_nonlinearity(model);
    let vertices = model.vertices().len();

    // Phase 1: the margin.
    let (sdp, vars) = program(model, options, true, 0.0);
    let first = solve(&sdp, options.max_iter)?;
    let t = first.x.get(vars.t).copied().unwrap_or(f64::NAN);
    if !(t.is_finite() && t > 0.0) {
        return Err(DesignError::Infeasible {
            margin: t,
            gap: (first.objective - first.dual_objective).abs(),
        });
    }
    // Phase 2: the smallest γ² with a margin δ.
    let delta = options.strictness.min(0.5 * t);
    let (sdp, vars) = program(model, options, false, delta);
    let second = solve(&sdp, options.max_iter)?;
    let x = &second.x;
    let p = vars.p.value(x);
    let k3 = x.get(vars.k3).copied().unwrap_or(f64::NAN).max(0.0);
    let gamma2 = x.get(vars.gamma2).copied().unwrap_or(f64::NAN);
    let scalings: Vec<f64> = if lip {
        (0..vertices)
            .map(|k| x.get(vars.s + k).copied().unwrap_or(f64::NAN))
            .collect()
    } else {
        Vec::new()
    };
    // The level certified by the matrices actually returned: the smallest γ² for which
    // every Hₖ is negative definite, found by raising γ² until it is (the γ² block is
    // −γ²I, so Hₖ decreases in γ²).
    let certify = |g2: f64| {
        model.vertices().iter().enumerate().all(|(k, a)| {
            let s = scalings.get(k).copied().unwrap_or(1.0);
            largest(&hinf_vertex_matrix(model, a, &p, k3, g2, s)) < 0.0
        })
    };
    let mut g2 = gamma2.max(0.0);
    let mut tries = 0;
    while !certify(g2) {
        g2 = g2 * 1.000_001 + 1e-12;
        tries += 1;
        if tries > 60 || !g2.is_finite() || smallest(&p) <= 0.0 {
            return Err(DesignError::Infeasible {
                margin: t,
                gap: (second.objective - second.dual_objective).abs(),
            });
        }
    }
    let p_inv = p
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .ok_or(DesignError::Infeasible {
            margin: t,
            gap: 0.0,
        })?;
    let k = model.b().transpose() * &p_inv * -0.5;
    Ok(HinfDesign {
        p,
        p_inv,
        k3,
        k2: k3 / lambda2,
        k,
        gamma: g2.sqrt(),
        scalings,
        lambda2,
    })
}

struct Vars {
    p: super::sdp::SymmetricVariable,
    k3: usize,
    gamma2: usize,
    s: usize,
    t: usize,
}

/// The SDP of one phase: the margin (`margin = true`, maximize `t`) or `γ²` (minimized
/// with `Hₖ ≼ −δI`).
fn program(model: &Polytope, options: &HinfOptions, margin: bool, delta: f64) -> (Sdp, Vars) {
    let n = model.states();
    let w = model.d().ncols();
    let z = model.c().nrows();
    let lip = has_nonlinearity(model);
    let (b, b1, k1, d, c) = (
        model.b(),
        model.b1(),
        model.lipschitz(),
        model.d(),
        model.c(),
    );
    let eye = DMatrix::<f64>::identity(n, n);
    let mut sdp = Sdp::new();
    let p = sdp.add_symmetric(n);
    let k3 = sdp.add_variables(1);
    let gamma2 = sdp.add_variables(1);
    let s = sdp.add_variables(if lip { model.vertices().len() } else { 0 });
    let t = sdp.add_variables(1);
    let size = n + w + if lip { n } else { 0 } + z;
    let bbt = b * b.transpose();
    let nonlinear = b1 * b1.transpose() * (k1 * k1);
    for (k, a) in model.vertices().iter().enumerate() {
        // −Hₖ − tI ≽ 0 (margin) or −Hₖ − δI ≽ 0.
        let mut g = AffineMatrix::zeros(size);
        g.add_symmetric(&p, 0, 0, &(-a), &eye);
        g.add_symmetric(&p, 0, 0, &(-&eye), &a.transpose());
        g.add_term(k3, 0, 0, &bbt);
        g.add_constant(0, n, &(-d));
        g.add_term(gamma2, n, n, &DMatrix::identity(w, w));
        let mut at = n + w;
        if lip {
            g.add_term(s + k, 0, 0, &(-&nonlinear));
            g.add_symmetric(&p, 0, at, &(-&eye), &eye);
            g.add_term(s + k, at, at, &eye);
            at += n;
        }
        g.add_symmetric(&p, 0, at, &(-&eye), &c.transpose());
        g.add_constant(at, at, &DMatrix::identity(z, z));
        if margin {
            g.add_term(t, 0, 0, &(-DMatrix::<f64>::identity(size, size)));
        } else {
            g.add_constant(0, 0, &(-DMatrix::<f64>::identity(size, size) * delta));
        }
        sdp.psd(g);
    }
    let mut lower = AffineMatrix::zeros(n);
    lower.add_symmetric(&p, 0, 0, &eye, &eye);
    lower.add_constant(0, 0, &(-&eye * options.p_min));
    sdp.psd(lower);
    sdp.at_most(
        (0..n).map(|i| (p.var(i, i), 1.0)).collect(),
        options.trace_max,
    );
    sdp.at_most(vec![(k3, -1.0)], 0.0);
    sdp.at_most(vec![(k3, 1.0)], options.k3_max);
    if margin {
        sdp.at_most(vec![(gamma2, 1.0)], options.gamma2_max);
        if lip {
            for k in 0..model.vertices().len() {
                sdp.at_most(vec![(s + k, 1.0)], options.scaling_max);
            }
        }
        sdp.minimize(t, -1.0);
    } else {
        sdp.minimize(gamma2, 1.0);
    }
    (
        sdp,
        Vars {
            p,
            k3,
            gamma2,
            s,
            t,
        },
    )
}
