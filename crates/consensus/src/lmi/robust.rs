//! Robust consensus over a polytope of agent models: the vertex LMIs (5.20).

use clarabel::solver::SolverStatus;
use nalgebra::DMatrix;

use super::error::{DesignError, SolverFailure};
use super::linalg::symmetric_eigenvalues;
use super::polytope::Polytope;
use super::sdp::{AffineMatrix, Sdp, SdpSolution, SymmetricVariable};
use super::spectrum::LaplacianSpectrum;

/// The search region and tolerances of the margin program (MATLAB `feasp`'s device:
/// maximize the margin `t` of strict LMIs `F(X) ≼ −tI` over a bounded region, so that
/// the program always has an optimum and an infeasible instance ends with `t* ≤ 0`
/// rather than in a numerical error).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustOptions {
    /// Lower bound `ε` of `P ≽ εI`. Default `10⁻⁶`.
    pub p_min: f64,
    /// Upper bound of `tr P`. Default `10⁴`.
    pub trace_max: f64,
    /// Upper bound of `k₃`. Default `10⁴`.
    pub k3_max: f64,
    /// The margin `t*` a solution must exceed to be accepted. Default `10⁻⁸`.
    pub margin_min: f64,
    /// The weight `μ` of the gain size in the objective `t − μ(k₃ + tr Y)`,
    /// `Y ≽ P⁻¹`. Default `10⁻³`.
    pub gain_weight: f64,
    /// Clarabel's iteration limit. Default 200.
    pub max_iter: u32,
}

impl Default for RobustOptions {
    fn default() -> Self {
        Self {
            p_min: 1e-6,
            trace_max: 1e4,
            k3_max: 1e4,
            margin_min: 1e-8,
            gain_weight: 1e-3,
            max_iter: 200,
        }
    }
}

impl RobustOptions {
    pub(crate) fn validate(&self, n: usize) -> Result<(), DesignError> {
        let positive = |name, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(DesignError::Option { name, value })
            }
        };
        positive("p_min", self.p_min)?;
        positive("trace_max", self.trace_max)?;
        positive("k3_max", self.k3_max)?;
        positive("margin_min", self.margin_min)?;
        positive("gain_weight", self.gain_weight)?;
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

/// A gain for the consensus law (5.7) certified by the vertex LMIs (5.20).
#[derive(Clone, Debug, PartialEq)]
pub struct RobustDesign {
    /// `P ≻ 0` of the Lyapunov function `V = (1/n) Σᵢ eᵢᵀ P⁻¹ eᵢ` (5.11).
    pub p: DMatrix<f64>,
    /// `P⁻¹`.
    pub p_inv: DMatrix<f64>,
    /// `k₃ ≥ 0` of (5.20).
    pub k3: f64,
    /// `k₂ = k₃ / λ₂`, the smallest coupling gain (5.20) allows; any larger `k₂` is
    /// certified too.
    pub k2: f64,
    /// `K = −½ Bᵀ P⁻¹` (`m × n`).
    pub k: DMatrix<f64>,
    /// The verified margin: `min_k −λ_max(F_k(P, k₃))` (> 0).
    pub margin: f64,
    /// The certified decay rate `α` of `V̇ ≤ −αV` for `V` (5.11) at every model of the
    /// polytope (with `k₂ = k₃/λ₂`) \[1/s\]: the disagreement decays at least as
    /// `e^{−αt/2}`.
    pub decay_rate: f64,
    /// The `λ₂` the design used.
    pub lambda2: f64,
    /// Interior-point iterations of the program that gave the gain.
    pub iterations: u32,
}

impl RobustDesign {
    /// The matrix `k₂ K` of the law `uᵢ = k₂ K Σⱼ aᵢⱼ (xᵢ − xⱼ)` (5.7).
    pub fn law_gain(&self) -> DMatrix<f64> {
        &self.k * self.k2
    }
}

/// `F_k(P, k₃)`, the left-hand side of the vertex LMI (5.20) at vertex `A`:
///
/// ```text
/// ⎡ A P + P Aᵀ + k₁² B₁ B₁ᵀ − k₃ B Bᵀ    P ⎤
/// ⎣ P                                   −I ⎦
/// ```
pub fn robust_vertex_matrix(
    model: &Polytope,
    a: &DMatrix<f64>,
    p: &DMatrix<f64>,
    k3: f64,
) -> DMatrix<f64> {
    let n = model.states();
    let (b, b1, k1) = (model.b(), model.b1(), model.lipschitz());
    let mut f = DMatrix::zeros(2 * n, 2 * n);
    let top = a * p + p * a.transpose() + b1 * b1.transpose() * (k1 * k1) - b * b.transpose() * k3;
    f.view_mut((0, 0), (n, n)).copy_from(&top);
    f.view_mut((0, n), (n, n)).copy_from(p);
    f.view_mut((n, 0), (n, n)).copy_from(p);
    f.view_mut((n, n), (n, n))
        .copy_from(&(-DMatrix::<f64>::identity(n, n)));
    f
}

/// Designs the robust consensus law (5.7) for every model of the polytope: one LMI per
/// vertex, independent of the number of agents.
///
/// Implements (5.7)–(5.20). With `eᵢ = xᵢ − x̄`, `V = (1/n) Σᵢ eᵢᵀP⁻¹eᵢ` (5.11) and
/// `K = −½BᵀP⁻¹`, the Lipschitz term bounded by Young's inequality (5.16) and the
/// coupling by `L ≽ λ₂` on the disagreement subspace (5.18), `V̇ < 0` whenever
///
/// ```text
/// ⎡ Aₖ P + P Aₖᵀ + k₁² B₁ B₁ᵀ − k₃ B Bᵀ    P ⎤
/// ⎣ P                                     −I ⎦ ≺ 0,   k = 1 … p,   k₂ ≥ k₃ / λ₂    (5.20)
/// ```
///
/// (the Schur complement of `A P + P Aᵀ + k₁² B₁B₁ᵀ + P² − k₃ BBᵀ ≺ 0`; the matrix is
/// affine in `A`, so the vertices cover the polytope). The program solved is the margin
/// form: maximize `t` subject to `Fₖ(P, k₃) ≼ −tI`, `P ≽ εI`, `tr P ≤ τ`,
/// `0 ≤ k₃ ≤ κ` ([`RobustOptions`]), less `μ(k₃ + tr Y)` with `Y ≽ P⁻¹` so that the
/// gain `k₂K = −(k₃/2λ₂)BᵀP⁻¹`, which grows with both, stays moderate (the margin alone
/// leaves the solver indifferent to gains of any size). If that optimum has `t ≤ 0`,
/// the pure margin program decides: `t* ≤ 0` certifies infeasibility; otherwise the
/// smallest `k₃ + tr Y` with margin `t*/2` is taken. A gain is returned only if the
/// eigenvalues of every `Fₖ` at the solution confirm the LMIs.
///
/// # Misprints
/// (5.19) prints its block matrix with a stray row (`P` twice, `−I` on a third row); the
/// derivation (5.18) gives the 2 × 2 block form above. The sentence after (5.19) cites
/// "(5.16)" for the condition; it is (5.19).
///
/// # Errors
/// [`DesignError::Option`] for an out-of-range option; [`DesignError::Infeasible`]
/// when the best margin is not positive (no `P, k₃` in the region works: never a
/// gain); [`DesignError::Solver`] when Clarabel stops without an optimum.
///
/// # Examples
/// A double integrator whose damping is only known to lie in `[−0.5, 0.5]`:
/// ```
/// use formation_consensus::graph::Graph;
/// use formation_consensus::lmi::{design_robust_consensus, LaplacianSpectrum, Polytope, RobustOptions};
/// use nalgebra::dmatrix;
/// let model = Polytope::builder(
///     vec![dmatrix![0.0, 1.0; 0.0, -0.5], dmatrix![0.0, 1.0; 0.0, 0.5]],
///     dmatrix![0.0; 1.0],
/// )
/// .build()?;
/// let network = LaplacianSpectrum::from_graph(&Graph::ring(6))?;
/// let design = design_robust_consensus(&model, &network, &RobustOptions::default())?;
/// assert!(design.margin > 0.0 && design.k2 > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn design_robust_consensus(
    model: &Polytope,
    network: &LaplacianSpectrum,
    options: &RobustOptions,
) -> Result<RobustDesign, DesignError> {
    let n = model.states();
    options.validate(n)?;
    let lambda2 = network.lambda2();
    let b = model.b();
    // One program in the common case: the margin less the gain size.
    let (sdp, vars) = robust_program(model, options, Mode::Weighted(options.gain_weight));
    let mut solution = solve(&sdp, options.max_iter)?;
    let mut margin_opt = solution.x.get(vars.t).copied().unwrap_or(f64::NAN);
    let mut gap = (solution.objective - solution.dual_objective).abs();
    if !(margin_opt.is_finite() && margin_opt > options.margin_min) {
        // The weight may have traded a small margin away: the pure margin program
        // decides, and certifies an infeasibility.
        let (sdp, pure) = robust_program(model, options, Mode::Margin);
        let first = solve(&sdp, options.max_iter)?;
        margin_opt = first.x.get(pure.t).copied().unwrap_or(f64::NAN);
        gap = (first.objective - first.dual_objective).abs();
        if !(margin_opt.is_finite() && margin_opt > options.margin_min) {
            return Err(DesignError::Infeasible {
                margin: margin_opt,
                gap,
            });
        }
        // Feasible with a small margin: the smallest gains that keep half of it.
        // (P and k₃ keep their places in every mode.)
        let (sdp, _) = robust_program(model, options, Mode::Floor(0.5 * margin_opt));
        solution = solve(&sdp, options.max_iter)?;
    }
    let x = &solution.x;
    let pm = vars.p.value(x);
    let k3v = x.get(vars.k3).copied().unwrap_or(f64::NAN).max(0.0);
    let verified = model
        .vertices()
        .iter()
        .map(|a| -largest(&robust_vertex_matrix(model, a, &pm, k3v)))
        .fold(f64::INFINITY, f64::min)
        .min(smallest(&pm));
    if !(margin_opt.is_finite() && margin_opt > options.margin_min && verified > 0.0) {
        return Err(DesignError::Infeasible {
            margin: margin_opt,
            gap,
        });
    }
    let p_inv = pm
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .ok_or(DesignError::Infeasible {
            margin: margin_opt,
            gap,
        })?;
    let k = b.transpose() * &p_inv * -0.5;
    let decay_rate = model
        .vertices()
        .iter()
        .map(|a| decay_rate(model, a, &pm, &p_inv, k3v))
        .fold(f64::INFINITY, f64::min);
    Ok(RobustDesign {
        p: pm,
        p_inv,
        k3: k3v,
        k2: k3v / lambda2,
        k,
        margin: verified,
        decay_rate,
        lambda2,
        iterations: solution.iterations,
    })
}

struct Vars {
    p: SymmetricVariable,
    k3: usize,
    t: usize,
}

/// Which program [`robust_program`] builds.
#[derive(Clone, Copy)]
enum Mode {
    /// Maximize `t` with `Fₖ ≼ −tI`.
    Margin,
    /// Maximize `t − μ(k₃ + tr Y)` with `Fₖ ≼ −tI`, `Y ≽ P⁻¹`.
    Weighted(f64),
    /// Minimize `k₃ + tr Y` with `Fₖ ≼ −δI`, `Y ≽ P⁻¹`.
    Floor(f64),
}

/// The programs of the design; the gain size `k₃ + tr Y`, `Y ≽ P⁻¹`, keeps
/// `K = −½BᵀP⁻¹` and `k₂` moderate.
fn robust_program(model: &Polytope, options: &RobustOptions, mode: Mode) -> (Sdp, Vars) {
    let floor = match mode {
        Mode::Floor(delta) => Some(delta),
        Mode::Margin | Mode::Weighted(_) => None,
    };
    let n = model.states();
    let (b, b1, k1) = (model.b(), model.b1(), model.lipschitz());
    let eye = DMatrix::<f64>::identity(n, n);
    let mut sdp = Sdp::new();
    let p = sdp.add_symmetric(n);
    let k3 = sdp.add_variables(1);
    let t = if floor.is_none() {
        sdp.add_variables(1)
    } else {
        usize::MAX
    };
    let bbt = b * b.transpose();
    let nonlinear = b1 * b1.transpose() * (k1 * k1);
    for a in model.vertices() {
        // −Fₖ − tI ≽ 0 (or −Fₖ − δI ≽ 0).
        let mut g = AffineMatrix::zeros(2 * n);
        g.add_symmetric(&p, 0, 0, &(-a), &eye);
        g.add_symmetric(&p, 0, 0, &(-&eye), &a.transpose());
        g.add_constant(0, 0, &(-&nonlinear));
        g.add_term(k3, 0, 0, &bbt);
        g.add_symmetric(&p, 0, n, &(-&eye), &eye);
        g.add_constant(n, n, &eye);
        let whole = DMatrix::<f64>::identity(2 * n, 2 * n);
        match floor {
            None => g.add_term(t, 0, 0, &(-whole)),
            Some(delta) => g.add_constant(0, 0, &(-whole * delta)),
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
    let weight = match mode {
        Mode::Margin => {
            sdp.minimize(t, -1.0);
            return (sdp, Vars { p, k3, t });
        }
        Mode::Weighted(mu) => {
            sdp.minimize(t, -1.0);
            mu
        }
        Mode::Floor(_) => 1.0,
    };
    // [[Y, I], [I, P]] ≽ 0 ⇔ Y ≽ P⁻¹.
    let y = sdp.add_symmetric(n);
    let mut inverse = AffineMatrix::zeros(2 * n);
    inverse.add_symmetric(&y, 0, 0, &eye, &eye);
    inverse.add_constant(0, n, &eye);
    inverse.add_symmetric(&p, n, n, &eye, &eye);
    sdp.psd(inverse);
    sdp.minimize(k3, weight);
    for i in 0..n {
        sdp.minimize(y.var(i, i), weight);
    }
    (sdp, Vars { p, k3, t })
}

/// The decay rate `α = λ_min(P^{-½} (−Φ) P^{-½})` of `V̇ ≤ −αV` at vertex `A`, with
/// `Φ = AP + PAᵀ + k₁²B₁B₁ᵀ + P² − k₃BBᵀ` the bound (5.18) of `V̇` in `Y = P⁻¹E`.
fn decay_rate(
    model: &Polytope,
    a: &DMatrix<f64>,
    p: &DMatrix<f64>,
    p_inv: &DMatrix<f64>,
    k3: f64,
) -> f64 {
    let (b, b1, k1) = (model.b(), model.b1(), model.lipschitz());
    let phi = a * p + p * a.transpose() + b1 * b1.transpose() * (k1 * k1) + p * p
        - b * b.transpose() * k3;
    // λ(P^{-½}(−Φ)P^{-½}) = λ(P⁻¹(−Φ)) for P ≻ 0: use the symmetric form via Cholesky.
    match p_inv.clone().cholesky() {
        Some(c) => {
            let l = c.l();
            smallest(&(l.transpose() * (-phi) * &l))
        }
        None => f64::NAN,
    }
}

/// The largest eigenvalue of a symmetric matrix (NaN on failure).
pub(crate) fn largest(m: &DMatrix<f64>) -> f64 {
    symmetric_eigenvalues(m).last().copied().unwrap_or(f64::NAN)
}

/// The smallest eigenvalue of a symmetric matrix (NaN on failure).
pub(crate) fn smallest(m: &DMatrix<f64>) -> f64 {
    symmetric_eigenvalues(m)
        .first()
        .copied()
        .unwrap_or(f64::NAN)
}

/// Solves and maps Clarabel's statuses: an optimum (full or reduced accuracy) or a
/// [`DesignError::Solver`].
pub(crate) fn solve(sdp: &Sdp, max_iter: u32) -> Result<SdpSolution, DesignError> {
    let solution = sdp.solve(max_iter).map_err(|_| DesignError::Solver {
        failure: SolverFailure::Setup,
        iterations: 0,
    })?;
    let failure = match solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => return Ok(solution),
        SolverStatus::MaxIterations | SolverStatus::MaxTime => SolverFailure::Limit,
        SolverStatus::PrimalInfeasible
        | SolverStatus::DualInfeasible
        | SolverStatus::AlmostPrimalInfeasible
        | SolverStatus::AlmostDualInfeasible => SolverFailure::Certificate,
        _ => SolverFailure::Numerical,
    };
    Err(DesignError::Solver {
        failure,
        iterations: solution.iterations,
    })
}
