//! Gains of the tracking law (3.108) and the choice of `b₂`, Eqs. (3.122)–(3.126).

// Negated comparisons below reject NaN on purpose (`!(x > 0)` is true for NaN).
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use core::fmt;

use crate::Real;
use crate::tracking::PerTerm;
use crate::weighted_error::{ErrorWeight, to_f64};

/// Why a set of tracking gains was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum TrackingGainError {
    /// A gain is NaN, infinite or not positive.
    NotPositive {
        /// The field, e.g. `"b1"`, `"k"`, `"sigma0"`, `"epsilon"`.
        field: &'static str,
        /// For per-term fields: `0` for the rigid part, `i` for `ψᵢ`.
        index: Option<usize>,
        /// The rejected value.
        value: f64,
    },
    /// The inertia bounds do not satisfy `0 < σ_min ≤ σ_max`.
    InertiaBounds {
        /// `σ_min` \[kg·m²\].
        sigma_min: f64,
        /// `σ_max` \[kg·m²\].
        sigma_max: f64,
    },
    /// (3.124) fails: `Q` is not positive definite for this `b₂`.
    QNotPositiveDefinite {
        /// The offered `b₂`.
        b2: f64,
        /// The smaller leading-minor margin of `Q` (`Q₂₂` or `det Q`), ≤ 0.
        margin: f64,
    },
    /// The last condition of (3.125) (positivity of `W` in (3.107)) fails.
    WNotPositiveDefinite {
        /// The offered `b₂`.
        b2: f64,
        /// `c₁(b₁ + b₂d₁)σ_min/2 − b₂²σ_max²/4`, < 0.
        margin: f64,
    },
}

impl fmt::Display for TrackingGainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive {
                field,
                index: Some(i),
                value,
            } => {
                write!(f, "gain {field}[{i}] = {value} must be finite and positive")
            }
            Self::NotPositive {
                field,
                index: None,
                value,
            } => {
                write!(f, "gain {field} = {value} must be finite and positive")
            }
            Self::InertiaBounds {
                sigma_min,
                sigma_max,
            } => write!(
                f,
                "inertia bounds need 0 < sigma_min ≤ sigma_max, got sigma_min = {sigma_min}, sigma_max = {sigma_max}"
            ),
            Self::QNotPositiveDefinite { b2, margin } => write!(
                f,
                "b2 = {b2} violates (3.124): Q is not positive definite (margin {margin:e})"
            ),
            Self::WNotPositiveDefinite { b2, margin } => write!(
                f,
                "b2 = {b2} violates (3.125): W of (3.107) is not positive definite (margin {margin:e})"
            ),
        }
    }
}

impl core::error::Error for TrackingGainError {}

/// Known bounds `σ_min I ≤ I(t) ≤ σ_max I` on the true inertia \[kg·m²\], used by
/// (3.107) and (3.123)–(3.126).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct InertiaBounds<T: Real> {
    /// Lower eigenvalue bound `σ_min` \[kg·m²\].
    pub sigma_min: T,
    /// Upper eigenvalue bound `σ_max` \[kg·m²\].
    pub sigma_max: T,
}

impl<T: Real> InertiaBounds<T> {
    fn validate(&self) -> Result<(), TrackingGainError> {
        let ok = self.sigma_min.is_finite()
            && self.sigma_max.is_finite()
            && self.sigma_min > T::zero()
            && self.sigma_min <= self.sigma_max;
        if ok {
            Ok(())
        } else {
            Err(TrackingGainError::InertiaBounds {
                sigma_min: to_f64(self.sigma_min),
                sigma_max: to_f64(self.sigma_max),
            })
        }
    }
}

/// The constant `b₃ = 9/4` of (3.122).
///
/// The thesis bounds `λ(RᵀR_r + R_rᵀR) ∈ [−3, 3]`; the tight range is `[−2, 2]`
/// (eigenvalues `2` and `2cos θ`), which would allow `b₃ = 1`. The printed constant
/// is conservative, not wrong, and is kept. (Lemma 3.2 (3.118) also swaps its
/// eigenvalue labels: with `λᵢ` the `i`-th *largest*, the lower bound takes `λ_n`.)
pub fn b3<T: Real>() -> T {
    T::lit(2.25)
}

/// `S = tr K_p² + b₃ (tr K_p)²` of (3.124), with `‖ė_R‖ ≤ ½√S ‖e_ω‖` (3.122).
pub fn s_constant<T: Real>(weight: &ErrorWeight<T>) -> T {
    let k = weight.matrix();
    let tr = k.trace();
    (k * k).trace() + b3::<T>() * tr * tr
}

/// Checks (3.124), `Q > 0`, and the last condition of (3.125), `W > 0` of (3.107).
///
/// ```text
/// Q = ⎡ b₁b₂            −b₂²σ_max√S/4  ⎤
///     ⎣ −b₂²σ_max√S/4   d₁ − b₂σ_max√S/2 ⎦
/// ```
/// (The thesis writes `z = [‖e_ω‖, ‖e_R‖]` in (3.123) and `z = [‖e_R‖, ‖e_ω‖]`
/// after (3.126); the second is the one that matches `Q` — `b₁b₂` weighs `‖e_R‖²`.)
///
/// # Errors
/// [`TrackingGainError::QNotPositiveDefinite`] or [`TrackingGainError::WNotPositiveDefinite`]; a
/// [`TrackingGainError::NotPositive`] or [`TrackingGainError::InertiaBounds`] for invalid inputs.
pub fn check_b2<T: Real>(
    weight: &ErrorWeight<T>,
    b1: T,
    d1: T,
    b2: T,
    bounds: &InertiaBounds<T>,
) -> Result<(), TrackingGainError> {
    positive("b1", None, b1)?;
    positive("d1", None, d1)?;
    positive("b2", None, b2)?;
    bounds.validate()?;
    let root_s = s_constant(weight).sqrt();
    let sm = bounds.sigma_max;
    let off = b2 * b2 * sm * root_s * T::lit(0.25);
    let q11 = b1 * b2;
    let q22 = d1 - b2 * sm * root_s * T::lit(0.5);
    let det = q11 * q22 - off * off;
    // Relative rounding guard: a determinant that is zero to rounding is not > 0.
    let guard = T::eps() * T::lit(16.0) * (q11 * d1).abs();
    if !(q22 > T::zero() && det > guard) {
        let margin = if q22 <= T::zero() { q22 } else { det };
        return Err(TrackingGainError::QNotPositiveDefinite {
            b2: to_f64(b2),
            margin: to_f64(margin),
        });
    }
    let gain = weight.c1() * (b1 + b2 * d1) * bounds.sigma_min * T::lit(0.5);
    let w = gain - b2 * b2 * sm * sm * T::lit(0.25);
    // The fourth bound of (3.126) is the root of `w(b₂) = 0`: there `w` is zero to
    // rounding and may come out a few ulps of `gain` below it, which is not a failure.
    let w_guard = T::eps() * T::lit(16.0) * gain.abs();
    if !(w >= -w_guard) {
        return Err(TrackingGainError::WNotPositiveDefinite {
            b2: to_f64(b2),
            margin: to_f64(w),
        });
    }
    Ok(())
}

/// The choice (3.126) of `b₂`, checked against (3.124)–(3.125).
///
/// ```text
/// b₂ = min( b₁d₁/(2γ), ∛(b₁d₁/(2γ)), 2d₁/(σ_max√S),
///           (c₁d₁σ_min + √(c₁²d₁²σ_min² + 2c₁b₁σ_minσ_max²)) / σ_max² )
/// γ  = max( b₁σ_max√S / 2,  Sσ_max² / 16 )
/// ```
/// with `c₁ = 1/(tr K_p − λ_min(K_p))` of Lemma 3.1 (see [`ErrorWeight::c1`]).
///
/// Misprint: (3.126) prints `γ = max(3b₁σ_max/√2, 9σ_max²/8)`, which is the
/// expression above at `S = 18`. The determinant condition of (3.125),
/// `b₁d₁ − b₁b₂σ_max√S/2 − Sb₂³σ_max²/16 > 0`, holds when each negative term is
/// below `b₁d₁/2`; with `b₂ ≤ b₁d₁/(2γ)` and `b₂³ ≤ b₁d₁/(2γ)` that needs
/// `γ ≥ b₁σ_max√S/2` and `γ ≥ Sσ_max²/16` — so the printed `γ` guarantees
/// `Q > 0` only when `S < 18`.
///
/// # Errors
/// Invalid inputs, or (3.124)/(3.125) failing for the result (possible only in the
/// degenerate case where both bounds are tight, `b₁d₁/(2γ) = 1`).
///
/// # Examples
/// ```
/// use formation_so3::tracking::{InertiaBounds, thesis_b2, check_b2};
/// use formation_so3::weighted_error::ErrorWeight;
/// use nalgebra::Matrix3;
/// let k = ErrorWeight::try_new(Matrix3::from_diagonal(&[1.0, 1.5, 2.0].into())).unwrap();
/// let bounds = InertiaBounds { sigma_min: 5.0, sigma_max: 12.0 };
/// let b2 = thesis_b2(&k, 2.0, 8.0, &bounds).unwrap();
/// assert!(b2 > 0.0 && check_b2(&k, 2.0, 8.0, b2, &bounds).is_ok());
/// ```
pub fn thesis_b2<T: Real>(
    weight: &ErrorWeight<T>,
    b1: T,
    d1: T,
    bounds: &InertiaBounds<T>,
) -> Result<T, TrackingGainError> {
    positive("b1", None, b1)?;
    positive("d1", None, d1)?;
    bounds.validate()?;
    let s = s_constant(weight);
    let root_s = s.sqrt();
    let sm = bounds.sigma_max;
    let smin = bounds.sigma_min;
    let c1 = weight.c1();
    let gamma = (b1 * sm * root_s * T::lit(0.5)).max(s * sm * sm / T::lit(16.0));
    let x = b1 * d1 / (T::lit(2.0) * gamma);
    let third = T::lit(2.0) * d1 / (sm * root_s);
    let fourth = (c1 * d1 * smin
        + (c1 * c1 * d1 * d1 * smin * smin + T::lit(2.0) * c1 * b1 * smin * sm * sm).sqrt())
        / (sm * sm);
    let b2 = x.min(x.cbrt()).min(third).min(fourth);
    check_b2(weight, b1, d1, b2, bounds)?;
    Ok(b2)
}

/// How the inertia estimates adapt.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum TrackingAdaptation<T: Real, const N: usize> {
    /// The gradient law (3.116): `Î̇ᵢ = −(kᵢ/2)(Λᵢ + Λᵢᵀ)`.
    Gradient,
    /// The switching σ-modification (3.137), with `M₀ᵢ ≥ ‖Iᵢ‖_F` (a known bound).
    ///
    /// Notes on the ultimate bound (3.143)–(3.147), which is not implemented: (3.143)
    /// bounds `½σ₀ᵢ‖Iᵢ‖²_F` by `(3/2)σ₀ᵢσ_max²`, but `σ_max` bounds the total inertia,
    /// not the terms `Iᵢ` (`i ≥ 1`); the known bound is `‖Iᵢ‖_F ≤ M₀ᵢ`, giving
    /// `½σ₀ᵢM₀ᵢ²`. And the upper bound (3.145) `V ≤ xᵀW'x` needs `c₂` of Lemma 3.1
    /// (on a sub-level set), not `c₁`, in `W'₁₁`.
    SigmaModification {
        /// `σ₀ᵢ > 0`.
        sigma0: PerTerm<T, N>,
        /// `M₀ᵢ > 0` \[kg·m²\].
        m0: PerTerm<T, N>,
    },
    /// The Frobenius-norm projection (3.154) onto `‖Îᵢ‖²_F ≤ εᵢ`, with
    /// `‖Iᵢ‖²_F ≤ εᵢ` for the true parameters.
    Projection {
        /// `εᵢ > 0` \[(kg·m²)²\].
        epsilon: PerTerm<T, N>,
    },
}

/// Validated gains of the tracking law (3.108) with adaptation (3.116), (3.137) or (3.154).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingGains<T: Real, const N: usize> {
    pub(crate) weight: ErrorWeight<T>,
    pub(crate) b1: T,
    pub(crate) d1: T,
    pub(crate) b2: T,
    pub(crate) k: PerTerm<T, N>,
    pub(crate) adaptation: TrackingAdaptation<T, N>,
    pub(crate) bounds: InertiaBounds<T>,
}

/// # Construction
impl<T: Real, const N: usize> TrackingGains<T, N> {
    /// Validates every gain: `b₁, d₁, b₂, kᵢ > 0`, the adaptation constants, the
    /// inertia bounds, and Theorem 3.4's conditions (3.124)–(3.125) for `b₂`.
    ///
    /// # Errors
    /// A [`TrackingGainError`] naming the field and its value.
    pub fn try_new(
        weight: ErrorWeight<T>,
        b1: T,
        d1: T,
        b2: T,
        bounds: InertiaBounds<T>,
        k: PerTerm<T, N>,
        adaptation: TrackingAdaptation<T, N>,
    ) -> Result<Self, TrackingGainError> {
        per_term("k", &k)?;
        match &adaptation {
            TrackingAdaptation::Gradient => {}
            TrackingAdaptation::SigmaModification { sigma0, m0 } => {
                per_term("sigma0", sigma0)?;
                per_term("m0", m0)?;
            }
            TrackingAdaptation::Projection { epsilon } => per_term("epsilon", epsilon)?,
        }
        check_b2(&weight, b1, d1, b2, &bounds)?;
        Ok(Self {
            weight,
            b1,
            d1,
            b2,
            k,
            adaptation,
            bounds,
        })
    }

    /// As [`TrackingGains::try_new`] with `b₂` from (3.126) ([`thesis_b2`]).
    ///
    /// # Errors
    /// As [`TrackingGains::try_new`].
    pub fn with_thesis_b2(
        weight: ErrorWeight<T>,
        b1: T,
        d1: T,
        bounds: InertiaBounds<T>,
        k: PerTerm<T, N>,
        adaptation: TrackingAdaptation<T, N>,
    ) -> Result<Self, TrackingGainError> {
        let b2 = thesis_b2(&weight, b1, d1, &bounds)?;
        Self::try_new(weight, b1, d1, b2, bounds, k, adaptation)
    }
}

/// # Access
impl<T: Real, const N: usize> TrackingGains<T, N> {
    /// The error weight `K_p`.
    pub fn weight(&self) -> &ErrorWeight<T> {
        &self.weight
    }
    /// `b₁` (proportional gain on `e_R`).
    pub fn b1(&self) -> T {
        self.b1
    }
    /// `d₁` (gain on `e_ω`).
    pub fn d1(&self) -> T {
        self.d1
    }
    /// `b₂` (weight of `e_R` in `s = e_ω + b₂e_R`).
    pub fn b2(&self) -> T {
        self.b2
    }
    /// The adaptation gains `kᵢ`.
    pub fn k(&self) -> &PerTerm<T, N> {
        &self.k
    }
    /// The adaptation variant.
    pub fn adaptation(&self) -> &TrackingAdaptation<T, N> {
        &self.adaptation
    }
    /// The inertia bounds.
    pub fn bounds(&self) -> &InertiaBounds<T> {
        &self.bounds
    }
}

fn positive<T: Real>(
    field: &'static str,
    index: Option<usize>,
    value: T,
) -> Result<(), TrackingGainError> {
    if value.is_finite() && value > T::zero() {
        Ok(())
    } else {
        Err(TrackingGainError::NotPositive {
            field,
            index,
            value: to_f64(value),
        })
    }
}

fn per_term<T: Real, const N: usize>(
    field: &'static str,
    v: &PerTerm<T, N>,
) -> Result<(), TrackingGainError> {
    positive(field, Some(0), v.rigid)?;
    for (i, x) in v.terms.iter().enumerate() {
        positive(field, Some(i + 1), *x)?;
    }
    Ok(())
}
