//! Input-dependent inertia, Section 3.4.5: when `ψ̇ᵢ = ‖M‖ⁱ` (fuel depletion
//! (3.94)–(3.99)), the law (3.161) is an implicit equation for `M`.

// Negated comparisons below reject NaN on purpose (`!(x > 0)` is true for NaN).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use core::fmt;

use nalgebra::Vector3;

use crate::Real;
use formation_law::Output;

use crate::rigid_body::RigidBodyState;
use crate::tracking::{
    Estimates, InertiaSignals, Reference, TrackingGains, estimate_rate, tracking_terms,
};
use crate::weighted_error::to_f64;

/// Why the implicit moment equation (3.161) was not solved.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum MomentError {
    /// `‖α₃‖ ≥ 1`: the feasibility condition below (3.162) fails.
    Infeasible {
        /// The offending `‖α₃‖`.
        alpha3_norm: f64,
    },
    /// The Newton refinement of a higher-order model left a residual
    /// `|‖M(m)‖ − m|` above tolerance.
    NotConverged {
        /// The remaining residual \[N·m\].
        residual: f64,
    },
    /// An input was NaN or infinite.
    NonFinite,
}

impl fmt::Display for MomentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Infeasible { alpha3_norm } => write!(
                f,
                "input-dependent inertia: ‖alpha3‖ = {alpha3_norm} ≥ 1, (3.162) has no guaranteed solution"
            ),
            Self::NotConverged { residual } => {
                write!(
                    f,
                    "moment-norm refinement did not converge (residual {residual:e})"
                )
            }
            Self::NonFinite => f.write_str("moment equation has a NaN or infinite input"),
        }
    }
}

impl core::error::Error for MomentError {}

/// The non-negative root `‖M‖` of (3.162) for `M = α₂ + ‖M‖α₃` (linear fuel model
/// (3.94)):
/// ```text
/// ‖M‖²(1 − ‖α₃‖²) − 2α₂ᵀα₃‖M‖ − ‖α₂‖² = 0
/// ```
/// For `‖α₃‖ < 1` the product of the roots is `≤ 0`, so exactly one root is `≥ 0`;
/// it is computed without cancellation (`c/(√D − b)` when `b < 0`).
///
/// Here `α₂` is the whole moment without the `ψ̇` term, `−b₁e_R − d₁e_ω + Îa + ω×Îω`.
/// Misprint: (3.161) puts `ω × Îω` outside the brace labelled `α₂` and then drops it
/// in the second line `M = α₂ + Σψ̇ᵢÎᵢ(…)`. Also, with `ψ̇₁ = ‖M‖` (see
/// [`FuelTank`](crate::tracking::FuelTank)) `α₃ = Î₁(ω − ½s)`; the extra factor `α₁`
/// printed in `α₃` is already inside `I₁ = −c₁α₁`.
///
/// The thesis's condition `‖α₃‖ < 1` is sufficient; for `‖α₃‖ ≥ 1` roots may still
/// exist but need not be unique or continuous in time, so they are refused.
///
/// # Errors
/// [`MomentError::Infeasible`] for `‖α₃‖ ≥ 1`, [`MomentError::NonFinite`].
///
/// # Examples
/// ```
/// use formation_so3::tracking::solve_linear;
/// use nalgebra::Vector3;
/// let a2 = Vector3::new(1.0_f64, 2.0, -0.5);
/// let a3 = Vector3::new(0.2, -0.1, 0.3);
/// let m = solve_linear(&a2, &a3).unwrap();
/// assert!(((a2 + a3 * m).norm() - m).abs() < 1e-12);
/// ```
pub fn solve_linear<T: Real>(alpha2: &Vector3<T>, alpha3: &Vector3<T>) -> Result<T, MomentError> {
    if !(alpha2
        .iter()
        .chain(alpha3.iter())
        .all(nalgebra::ComplexField::is_finite))
    {
        return Err(MomentError::NonFinite);
    }
    let n3 = alpha3.norm_squared();
    if !(n3 < T::one()) {
        return Err(MomentError::Infeasible {
            alpha3_norm: to_f64(n3.sqrt()),
        });
    }
    let a = T::one() - n3;
    let b = alpha2.dot(alpha3);
    let c = alpha2.norm_squared();
    let root = (b * b + a * c).sqrt();
    let m = if b >= T::zero() {
        (b + root) / a
    } else if root - b > T::zero() {
        c / (root - b)
    } else {
        T::zero()
    };
    Ok(m)
}

/// The solutions of the second-order fuel model (3.172)–(3.176).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SecondOrderSolution<T: Real> {
    /// `M₀`, the root of the first line of (3.175) (= [`solve_linear`]).
    pub zeroth: T,
    /// `M₀ + εM₁` of (3.176).
    pub perturbed: T,
    /// The exact root of (3.173) near `M₀ + εM₁`, by Newton's method.
    pub refined: T,
}

/// `‖M‖` for `M = α₂ + α₃‖M‖ + α₄‖M‖²` (3.172), `α₄ = εα₄'` small.
///
/// First order (3.176):
/// `εM₁ = (M₀²α₂ᵀα₄ + M₀³α₃ᵀα₄)/(M₀ − α₂ᵀα₃ − M₀‖α₃‖²)`, whose denominator equals
/// the discriminant root `√D` of (3.162) and so is positive for `α₂ ≠ 0`.
///
/// Misprint: (3.173) omits the factors `ε` (and `ε²`) on the `α₄'` terms
/// (`‖M‖²(2εα₂ᵀα₄' + ‖α₃‖²) + 2ε‖M‖³α₃ᵀα₄' + ε²‖M‖⁴‖α₄'‖²`); (3.175) uses them.
///
/// # Errors
/// As [`solve_linear`], or [`MomentError::NotConverged`] if Newton's refinement of
/// the quartic (3.173) does not settle (large `α₄`).
pub fn solve_second_order<T: Real>(
    alpha2: &Vector3<T>,
    alpha3: &Vector3<T>,
    alpha4: &Vector3<T>,
) -> Result<SecondOrderSolution<T>, MomentError> {
    if !alpha4.iter().all(nalgebra::ComplexField::is_finite) {
        return Err(MomentError::NonFinite);
    }
    let m0 = solve_linear(alpha2, alpha3)?;
    let den = m0 * (T::one() - alpha3.norm_squared()) - alpha2.dot(alpha3);
    let m1 = if den > T::zero() {
        (m0 * m0 * alpha2.dot(alpha4) + m0 * m0 * m0 * alpha3.dot(alpha4)) / den
    } else {
        T::zero()
    };
    let perturbed = m0 + m1;
    let refined = refine(alpha2, &[*alpha3, *alpha4], perturbed)?;
    Ok(SecondOrderSolution {
        zeroth: m0,
        perturbed,
        refined,
    })
}

/// Newton's method on `g(m) = ‖F(m)‖² − m²`, `F(m) = α₂ + Σ mⁱ dᵢ`.
fn refine<T: Real, const N: usize>(
    base: &Vector3<T>,
    dirs: &[Vector3<T>; N],
    start: T,
) -> Result<T, MomentError> {
    let eval = |m: T| {
        let mut f = *base;
        let mut df = Vector3::zeros();
        let mut p = T::one();
        let mut order = T::zero();
        for d in dirs {
            // term j = order: f += mʲ d, df += j mʲ⁻¹ d
            order += T::one();
            df += d * (p * order);
            p *= m;
            f += d * p;
        }
        (f, df)
    };
    let mut m = start.max(T::zero());
    for _ in 0..16 {
        let (f, df) = eval(m);
        let g = f.norm_squared() - m * m;
        let dg = T::lit(2.0) * (f.dot(&df) - m);
        if !(dg.abs() > T::zero()) || !g.is_finite() {
            break;
        }
        let next = m - g / dg;
        if !next.is_finite() {
            break;
        }
        m = next.max(T::zero());
    }
    let (f, _) = eval(m);
    let residual = (f.norm() - m).abs();
    let tol = T::eps().sqrt() * (T::one() + m);
    if residual <= tol && m.is_finite() {
        Ok(m)
    } else {
        Err(MomentError::NotConverged {
            residual: to_f64(residual),
        })
    }
}

/// What [`torque_input_dependent`] returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputDependentOutput<T: Real, const N: usize> {
    /// The moment `M` \[N·m\] and the estimate rates.
    pub output: Output<Vector3<T>, Estimates<T, N>>,
    /// `‖M‖` \[N·m\].
    pub moment_norm: T,
    /// `ψ̇ᵢ = ‖M‖ⁱ` as used by the law (the caller integrates `ψ` with them).
    pub psi_dot: [T; N],
}

/// The tracking law (3.161) for the input-dependent inertia of fuel depletion,
/// `ψ̇ᵢ = ‖M‖ⁱ` (3.99): solves for `‖M‖` ((3.162) for `N = 1`, (3.176) refined by
/// Newton's method for `N ≥ 2`), then evaluates (3.108) and the adaptation with those
/// `ψ̇`.
///
/// Misprint: the sufficient condition (3.164) for `‖α₃‖ < 1` reads
/// `‖e_ω‖ ≤ 2/√ε − 2ω̄_r + b₂√(λ_max/c₁)`; from (3.163),
/// `√ε(‖e_ω‖/2 + ω̄_r + (b₂/2)‖e_R‖) < 1` gives `‖e_ω‖ < 2/√ε − 2ω̄_r − b₂‖e_R‖`,
/// a minus sign on the last term. The lower bound on `V(0)` before (3.165) also
/// writes `b₂σ_min/2 ‖e_R‖²` for `b₂²σ_min/2 ‖e_R‖²` and drops the `1/(2kᵢ)` of the
/// estimate terms.
///
/// # Errors
/// [`MomentError::Infeasible`] when `‖α₃‖ = ‖Î₁(ω − ½s)‖ ≥ 1`; the caller must then
/// fall back (for example to a saturated command) — the law never returns NaN.
pub fn torque_input_dependent<T: Real, const N: usize>(
    gains: &TrackingGains<T, N>,
    state: &RigidBodyState<T>,
    reference: &Reference<T>,
    psi: &[T; N],
    estimates: &Estimates<T, N>,
) -> Result<InputDependentOutput<T, N>, MomentError> {
    let terms = tracking_terms(gains, state, reference, psi, estimates);
    let base = terms.base_moment;
    let moment_norm = match terms.rate_directions.first() {
        None => base.norm(),
        Some(a3) => {
            let m0 = solve_linear(&base, a3)?;
            if N == 1 {
                m0
            } else {
                refine(&base, &terms.rate_directions, m0)?
            }
        }
    };
    let mut psi_dot = [T::zero(); N];
    let mut p = T::one();
    for x in &mut psi_dot {
        p *= moment_norm;
        *x = p;
    }
    let signals = InertiaSignals { psi: *psi, psi_dot };
    let command = terms.moment(&psi_dot);
    let estimate_rate = estimate_rate(gains, &terms, &signals, estimates);
    Ok(InputDependentOutput {
        output: Output {
            command,
            estimate_rate,
        },
        moment_norm,
        psi_dot,
    })
}
