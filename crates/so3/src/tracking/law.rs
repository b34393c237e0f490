//! The tracking law (3.108) with the adaptive laws (3.114)/(3.161), (3.116), (3.137),
//! (3.154), and the Lyapunov function (3.106).
//!
//! # Derivation (the signs the code uses)
//! With `Ĩ = Î − I`, `s = e_ω + b₂e_R`, `a = RᵀR_r ω̇_r − ω × RᵀR_r ω_r` and
//! `I ω̇ = M − İω − ω × Iω` (3.90), the error dynamics are
//! `I ė_ω = M − İω − ω×Iω − I a` and `V` of (3.106) is
//! `V = ½ sᵀIs + (b₁ + b₂d₁)Ψ + Σ (1/2kᵢ)‖Ĩᵢ‖²_F`. Then
//! ```text
//! V̇ = sᵀ(I ṡ) + ½ sᵀİs + (b₁+b₂d₁) e_R·e_ω + Σ (1/kᵢ) tr(Ĩᵢ Î̇ᵢ)
//!   = −d₁‖e_ω‖² − b₁b₂‖e_R‖² + b₂ sᵀ I ė_R
//!     + sᵀĨa + sᵀ(ω×Ĩω) + sᵀν − sᵀİω + ½ sᵀİs + Σ (1/kᵢ) tr(Ĩᵢ Î̇ᵢ)
//! ```
//! and `ν = Σψ̇ᵢÎᵢ(ω − ½s)` turns the last line into `Σ tr(Ĩᵢ Λᵢ) + Σ (1/kᵢ)tr(ĨᵢÎ̇ᵢ)`
//! with `sᵀ(ω×Ĩω) = (s×ω)ᵀĨω`:
//! ```text
//! Λ₀ = a sᵀ + ω (s×ω)ᵀ,     Λᵢ = ψᵢ Λ₀ + ψ̇ᵢ (ω − ½s) sᵀ
//! ```
//! so `Î̇ᵢ = −(kᵢ/2)(Λᵢ + Λᵢᵀ)` leaves (3.117), `V̇ = −d₁‖e_ω‖² − b₁b₂‖e_R‖² + b₂sᵀIė_R`.
//!
//! Misprints (each checked by a closed-loop `V̇ ≤ 0` test):
//! - (3.114) prints `ν = ½(Σψ̇ᵢÎᵢ)s − Σψ̇ᵢÎᵢω`, the negative of the cancelling term;
//!   (3.161) prints the right one, `Σψ̇ᵢÎᵢ(ω − ½s)`.
//! - (3.116) prints `Λᵢ` (`i ≥ 1`) with the opposite sign on every term
//!   (`ω sᵀ hat(ω) = ω(s×ω)ᵀ`), which makes the adaptation positive feedback.
//! - (3.109) prints `−½ e_ωᵀ(Σψ̇ᵢIᵢ)e_ω`; `d/dt(½eᵀIe) = eᵀIė + ½eᵀİe` (so `+`).
//! - (3.113) mixes conventions: its `Ĩ a` terms use `Ĩ = Î − I`, its `ψ̇` terms
//!   `Ĩ = I − Î`.
//! - (3.115) cites `a·(b×c) = c·(a×c)`; the identity is `a·(b×c) = c·(a×b)`.
//! - (3.128) should read `I ė_ω = −b₁e_R − d₁e_ω + ω×Ĩω + Ĩa + Σψ̇ᵢĨᵢω − ½Σψ̇ᵢÎᵢs`.
//! - (3.138) writes `b₂² ė_RᵀIė_R` for `b₂² e_RᵀIė_R`.
//! - (3.111) differentiates `Σ(1/2kᵢ)tr(ĨᵢᵀĨ̇ᵢ)` on its left side; the term of (3.106)
//!   is `Σ(1/2kᵢ)tr(ĨᵢᵀĨᵢ)`.
//! - (3.102) cites `ω̇_rᵀ = −ω̇_r`; it is the hat matrix that is skew, `hat(ω_r)ᵀ = −hat(ω_r)`.

use nalgebra::{Matrix3, Vector3};

use crate::Real;
use formation_law::Output;

use crate::rigid_body::RigidBodyState;
use crate::tracking::{PerTerm, TrackingAdaptation, TrackingGains};
use crate::weighted_error::{WeightedErrorEval, weighted_error};

/// The reference trajectory at one instant: `R_r` (3.91), `ω_r` \[rad/s\], `ω̇_r` \[rad/s²\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Reference<T: Real> {
    /// `R_r` (reference frame to inertial).
    pub attitude: crate::SO3<T>,
    /// `ω_r` in the reference frame \[rad/s\].
    pub omega: Vector3<T>,
    /// `ω̇_r` in the reference frame \[rad/s²\].
    pub omega_dot: Vector3<T>,
}

/// The measured inertia signals `ψᵢ` and `ψ̇ᵢ` of (3.92).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize",
        deserialize = "T: serde::Deserialize<'de>"
    ))
)]
pub struct InertiaSignals<T: Real, const N: usize> {
    /// `ψᵢ`.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub psi: [T; N],
    /// `ψ̇ᵢ`.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub psi_dot: [T; N],
}

/// The inertia estimates `Î₀, Î₁, …, Î_N` (symmetric; kept so by the laws).
pub type Estimates<T, const N: usize> = PerTerm<Matrix3<T>, N>;

/// Everything of (3.108) and (3.116) that does not depend on `ψ̇`.
///
/// Split out so that the input-dependent case (3.161), where `ψ̇` depends on `‖M‖`,
/// can solve for `‖M‖` first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingTerms<T: Real, const N: usize> {
    /// `Ψ, e_R, e_ω, ė_R` (3.100)–(3.104), (3.120).
    pub error: WeightedErrorEval<T>,
    /// `s = e_ω + b₂ e_R`.
    pub s: Vector3<T>,
    /// `a = RᵀR_r ω̇_r − ω × RᵀR_r ω_r` \[rad/s²\].
    pub feedforward: Vector3<T>,
    /// `−b₁e_R − d₁e_ω + Î a + ω × Îω`, the moment (3.108) without `ν` \[N·m\].
    pub base_moment: Vector3<T>,
    /// `Îᵢ(ω − ½s)`, so that `ν = Σ ψ̇ᵢ Îᵢ(ω − ½s)` (3.161) \[kg·m²/s\].
    pub rate_directions: [Vector3<T>; N],
    /// `Λ₀ = a sᵀ + ω (s×ω)ᵀ` (3.116).
    pub lambda0: Matrix3<T>,
    /// `(ω − ½s) sᵀ`, the `ψ̇ᵢ` factor of `Λᵢ`.
    pub rate_regressor: Matrix3<T>,
}

impl<T: Real, const N: usize> TrackingTerms<T, N> {
    /// The moment `M = base + Σ ψ̇ᵢ Îᵢ(ω − ½s)` of (3.108) with `ν` of (3.161) \[N·m\].
    pub fn moment(&self, psi_dot: &[T; N]) -> Vector3<T> {
        let mut m = self.base_moment;
        for (p, d) in psi_dot.iter().zip(self.rate_directions.iter()) {
            m += d * *p;
        }
        m
    }

    /// `Λᵢ = ψᵢΛ₀ + ψ̇ᵢ(ω − ½s)sᵀ` (3.116, sign-corrected) for the term `i ≥ 1`
    /// with signals `ψᵢ`, `ψ̇ᵢ`.
    ///
    /// Misprint: (3.116) prints the negative of this (`−ψᵢΛ₀ − ψ̇ᵢ(ωsᵀ − ½ssᵀ)`, using
    /// `ω sᵀ hat(ω) = ω(s×ω)ᵀ`); the `Ĩᵢ` terms of `V̇` are `tr(ĨᵢΛᵢ)` with the sign
    /// used here, so only this sign is cancelled by `Î̇ᵢ = −(kᵢ/2)(Λᵢ + Λᵢᵀ)`.
    pub fn lambda(&self, psi: T, psi_dot: T) -> Matrix3<T> {
        self.lambda0 * psi + self.rate_regressor * psi_dot
    }
}

/// The `ψ̇`-independent terms of the tracking law, see [`TrackingTerms`].
pub fn tracking_terms<T: Real, const N: usize>(
    gains: &TrackingGains<T, N>,
    state: &RigidBodyState<T>,
    reference: &Reference<T>,
    psi: &[T; N],
    estimates: &Estimates<T, N>,
) -> TrackingTerms<T, N> {
    let error = weighted_error(
        &gains.weight,
        &state.attitude,
        &state.omega,
        &reference.attitude,
        &reference.omega,
    );
    let p = error.body_from_reference;
    let w = state.omega;
    let s = error.e_omega + error.e_r * gains.b2;
    let feedforward = p * reference.omega_dot - w.cross(&(p * reference.omega));
    let mut i_hat = estimates.rigid;
    for (x, e) in psi.iter().zip(estimates.terms.iter()) {
        i_hat += e * *x;
    }
    let base_moment = -error.e_r * gains.b1 - error.e_omega * gains.d1
        + i_hat * feedforward
        + w.cross(&(i_hat * w));
    let v = w - s * T::lit(0.5);
    let rate_directions = estimates.terms.map(|e| e * v);
    let lambda0 = feedforward * s.transpose() + w * s.cross(&w).transpose();
    let rate_regressor = v * s.transpose();
    TrackingTerms {
        error,
        s,
        feedforward,
        base_moment,
        rate_directions,
        lambda0,
        rate_regressor,
    }
}

/// The switching σ of (3.137): `0` below `M₀`, `σ₀(‖Î‖_F/M₀ − 1)` on `[M₀, 2M₀]`,
/// `σ₀` above.
pub fn switching_sigma<T: Real>(norm: T, m0: T, sigma0: T) -> T {
    if norm < m0 {
        T::zero()
    } else if norm <= T::lit(2.0) * m0 {
        sigma0 * (norm / m0 - T::one())
    } else {
        sigma0
    }
}

/// The Frobenius-norm projection (3.154) of the update `τ` at the estimate `Î` onto
/// the ball `‖Î‖²_F ≤ ε`:
/// `τ − Î tr(Îᵀτ)/tr(ÎᵀÎ)` if `‖Î‖²_F ≥ ε` and `tr(Îᵀτ) > 0`, else `τ`.
///
/// Misprint: (3.154) tests `‖Î‖²_F − ε > 0` (strict); on the boundary the strict
/// test lets the raw update push the estimate out of the set, contradicting the
/// invariance argument (3.159), which itself uses `≥`. The code uses `≥`.
///
/// In discrete time an integration step can still cross the boundary by its
/// truncation error; [`clamp_to_ball`] is the companion a fixed-step integrator
/// applies after each step.
pub fn project<T: Real>(estimate: &Matrix3<T>, update: &Matrix3<T>, epsilon: T) -> Matrix3<T> {
    let n2 = estimate.norm_squared();
    let inner = estimate.dot(update);
    if n2 >= epsilon && inner > T::zero() && n2 > T::zero() {
        update - estimate * (inner / n2)
    } else {
        *update
    }
}

/// Scales `estimate` back onto `‖Î‖²_F ≤ ε` if it lies outside (radial projection,
/// the Euclidean nearest point of the ball).
pub fn clamp_to_ball<T: Real>(estimate: &Matrix3<T>, epsilon: T) -> Matrix3<T> {
    let n2 = estimate.norm_squared();
    if n2 > epsilon && n2 > T::zero() {
        estimate * (epsilon / n2).sqrt()
    } else {
        *estimate
    }
}

/// The estimate rates for the signals `ψ`, `ψ̇`: (3.116), (3.137) or (3.154),
/// according to [`TrackingGains::adaptation`]. Each rate is symmetric.
pub fn estimate_rate<T: Real, const N: usize>(
    gains: &TrackingGains<T, N>,
    terms: &TrackingTerms<T, N>,
    signals: &InertiaSignals<T, N>,
    estimates: &Estimates<T, N>,
) -> Estimates<T, N> {
    let raw = |k: T, l: Matrix3<T>| (l + l.transpose()) * (-k * T::lit(0.5));
    let mut out = Estimates {
        rigid: raw(gains.k.rigid, terms.lambda0),
        terms: [Matrix3::zeros(); N],
    };
    for i in 0..N {
        let (Some(o), Some(k), Some(p), Some(pd)) = (
            out.terms.get_mut(i),
            gains.k.terms.get(i),
            signals.psi.get(i),
            signals.psi_dot.get(i),
        ) else {
            continue;
        };
        *o = raw(*k, terms.lambda(*p, *pd));
    }
    match &gains.adaptation {
        TrackingAdaptation::Gradient => {}
        TrackingAdaptation::SigmaModification { sigma0, m0 } => {
            let modify = |rate: &mut Matrix3<T>, e: &Matrix3<T>, k: T, s0: T, m: T| {
                *rate -= e * (k * switching_sigma(e.norm(), m, s0));
            };
            modify(
                &mut out.rigid,
                &estimates.rigid,
                gains.k.rigid,
                sigma0.rigid,
                m0.rigid,
            );
            for (i, rate) in out.terms.iter_mut().enumerate() {
                if let (Some(e), Some(k), Some(s0), Some(m)) = (
                    estimates.terms.get(i),
                    gains.k.terms.get(i),
                    sigma0.terms.get(i),
                    m0.terms.get(i),
                ) {
                    modify(rate, e, *k, *s0, *m);
                }
            }
        }
        TrackingAdaptation::Projection { epsilon } => {
            out.rigid = project(&estimates.rigid, &out.rigid, epsilon.rigid);
            for (i, rate) in out.terms.iter_mut().enumerate() {
                if let (Some(e), Some(eps)) = (estimates.terms.get(i), epsilon.terms.get(i)) {
                    *rate = project(e, rate, *eps);
                }
            }
        }
    }
    out
}

/// The geometric adaptive tracking law for a spacecraft with unknown time-varying
/// inertia `I = I₀ + Σψᵢ Iᵢ` (3.92), with measured `ψᵢ, ψ̇ᵢ`.
///
/// Implements (3.108) with `ν` of (3.114)/(3.161) and the adaptation of (3.116),
/// (3.137) or (3.154) (sign-corrected; see the module documentation):
/// ```text
/// M  = −b₁e_R − d₁e_ω + Î(RᵀR_rω̇_r − ω×RᵀR_rω_r) + ω×Îω + Σψ̇ᵢÎᵢ(ω − ½s)
/// Î̇ᵢ = −(kᵢ/2)(Λᵢ + Λᵢᵀ)   [+ σ-modification or projection]
/// ```
/// Returns the moment `M` \[N·m\] (body axes) and the estimate rates.
///
/// Misprints: (3.114) prints `ν` with both signs flipped and (3.116) prints `Λᵢ`
/// (`i ≥ 1`) with every sign flipped; either one makes `V` (3.106) grow along the
/// closed loop (see the module documentation for the derivation).
///
/// # Examples
/// ```
/// use formation_so3::{SO3, rigid_body::RigidBodyState};
/// use formation_so3::tracking::*;
/// use formation_so3::weighted_error::ErrorWeight;
/// use nalgebra::{Matrix3, Vector3};
/// let k = ErrorWeight::try_new(Matrix3::from_diagonal(&[1.0, 1.5, 2.0].into())).unwrap();
/// let gains = TrackingGains::<f64, 1>::with_thesis_b2(
///     k, 2.0, 8.0, InertiaBounds { sigma_min: 5.0, sigma_max: 12.0 },
///     PerTerm::splat(1.0), TrackingAdaptation::Gradient,
/// ).unwrap();
/// let state = RigidBodyState { attitude: SO3::exp(&Vector3::new(0.3, 0.0, 0.0)), omega: Vector3::zeros() };
/// let reference = Reference::default();
/// let signals = InertiaSignals { psi: [0.0], psi_dot: [0.0] };
/// let est = PerTerm::splat(Matrix3::identity() * 8.0);
/// let out = torque(&gains, &state, &reference, &signals, &est);
/// assert!(out.command.x < 0.0); // turns back towards the reference
/// ```
pub fn torque<T: Real, const N: usize>(
    gains: &TrackingGains<T, N>,
    state: &RigidBodyState<T>,
    reference: &Reference<T>,
    signals: &InertiaSignals<T, N>,
    estimates: &Estimates<T, N>,
) -> Output<Vector3<T>, Estimates<T, N>> {
    let terms = tracking_terms(gains, state, reference, &signals.psi, estimates);
    Output {
        command: terms.moment(&signals.psi_dot),
        estimate_rate: estimate_rate(gains, &terms, signals, estimates),
    }
}

/// The Lyapunov function (3.106), evaluated with the true inertia `I`
/// and true parameters `Iᵢ`:
/// ```text
/// V = ½e_ωᵀIe_ω + (b₁ + b₂d₁)Ψ + b₂(Ie_ω)ᵀe_R + ½b₂²e_RᵀIe_R + Σ (1/2kᵢ) tr(ĨᵢᵀĨᵢ)
/// ```
/// (equal to `½sᵀIs + (b₁ + b₂d₁)Ψ + Σ(1/2kᵢ)‖Ĩᵢ‖²_F`, so it is positive definite for
/// any `b₂` — the condition `W > 0` of (3.107) is sufficient, not necessary).
pub fn lyapunov<T: Real, const N: usize>(
    gains: &TrackingGains<T, N>,
    error: &WeightedErrorEval<T>,
    inertia: &Matrix3<T>,
    estimates: &Estimates<T, N>,
    truth: &PerTerm<Matrix3<T>, N>,
) -> T {
    let half = T::lit(0.5);
    let (b1, b2, d1) = (gains.b1, gains.b2, gains.d1);
    let ew = error.e_omega;
    let er = error.e_r;
    let iew = inertia * ew;
    let mut v = half * ew.dot(&iew)
        + (b1 + b2 * d1) * error.psi
        + b2 * iew.dot(&er)
        + half * b2 * b2 * er.dot(&(inertia * er));
    v += (estimates.rigid - truth.rigid).norm_squared() / (T::lit(2.0) * gains.k.rigid);
    for ((e, t), k) in estimates
        .terms
        .iter()
        .zip(truth.terms.iter())
        .zip(gains.k.terms.iter())
    {
        v += (e - t).norm_squared() / (T::lit(2.0) * *k);
    }
    v
}
