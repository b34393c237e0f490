//! The attitude synchronization laws of Chapter 3 (Sections 3.2–3.3), per agent.
//!
//! Agent `k` knows its attitude `Rₖ`, body rate `Ωₖ` \[rad/s\], its inertia `Jₖ` or an
//! estimate `Ĵₖ`, and from each neighbour `j` the message `(aₖⱼ, Rⱼ, Ωⱼ)`
//! ([`AttitudeNeighbor`]). Every law is a pure function of these: no
//! heap, no panic, `f32` and `f64`, gains validated once in blocks ([`SyncGains`],
//! [`Inertia`], [`Adaptation`], [`SmoothRobust`], [`SignRobust`]).
//!
//! All laws are backstepping designs on a virtual rate. With `Ωʳ = Ω − Ω_d`:
//!
//! | law | virtual rate | torque | estimate |
//! |---|---|---|---|
//! | [`TraceAdaptive`] (3.13)+(3.20) | `F = α Σ a (RₖᵀRⱼ − RⱼᵀRₖ)^∨` | `−(ĴΩ)×Ω + ĴḞ − μ s` | `Ĵ̇ = −d l [sḞᵀ + (s×Ω)Ωᵀ] − dσĴ` |
//! | [`TraceRobustSmooth`] (3.24)+(3.25) | `F` | + `−Δ² s/(Δ‖s‖+ε)` | same, `σ > 0` |
//! | [`TraceRobustSign`] (3.32)–(3.34) | `F` | + `−Δᵢ sign(sᵢ)` | same |
//! | [`HalfAngleKnownInertia`] (3.47) | `G = α Σ a v` (half-angle) | `−(JΩ)×Ω + JN − μ s` | — |
//! | [`HalfAngleAdaptive`] (3.67)+(3.73) | `G` | `−(ĴΩ)×Ω + ĴN − μ s` | symmetric (3.73) |
//! | [`HalfAngleRobustSign`] (3.77)–(3.79) | `G` | + `−Δᵢ sign(sᵢ)` | `Ĵ̇ = −d l [sNᵀ + (s×Ω)Ωᵀ]` |
//! | [`HalfAngleRobustSmooth`] (3.82) | `G` | + `−Δ² s/(Δ‖s‖+ε)` | — |
//!
//! with `s = Ωʳ − F` or `s = Ωʳ − G`. The derivative terms `Ḟ` and `N` (the `N_k` of
//! (3.47), equal to `Ġ` away from half-turns) are computed analytically from the
//! neighbours' rates through [`ErrorEval::rate`](crate::attitude_error::ErrorEval),
//! never by finite differences. The half-angle vector `v` is the vector part of the
//! unit quaternion `(w, v)`, `w ≥ 0`, of `Qₖⱼ = RₖᵀRⱼ`, which equals the printed
//! `(Q − Qᵀ)^∨/(2√(1 + tr Q))` of (3.42)/(3.47) and stays exact near `θ = π`.
//!
//! # No panic, no heap
//! Every torque function is checked at link time with `#[no_panic]` for `f32` and
//! `f64` by the separate crate `ci/nopanic` (`cargo build --release
//! --manifest-path ci/nopanic/Cargo.toml`; its `deliberate-panic`
//! feature adds a slice index and makes that build fail). Non-finite inputs are not
//! rejected on the control path: they propagate to a non-finite command, which the
//! caller detects with `is_finite`.
//!
//! # Estimates and their sign
//! The thesis adapts `J̃ = J − Ĵ`; the code integrates the estimate `Ĵ` itself and
//! returns `Ĵ̇ = −J̃̇`.
//!
//! # Misprints (the mathematics is implemented)
//! * (3.15)–(3.16): the potential term of `V̇` is `−(1/α)Σ FₖᵀΩₖ`, not `−(2/α)…`
//!   (differentiate `−½ΣΣ a tr(RₖᵀRⱼ)` with `Q̇ = −Ω̂ₖQ + QΩ̂ⱼ` and (3.3)); hence the
//!   condition is `μ l ≥ 1/(2α)` as in Theorem 3.1, the printed `μ l ≥ 1/α` being
//!   sufficient only. (3.21) also has a doubled minus sign.
//! * (3.20), (3.33), (3.72), (3.78): the gradient of `l sᵀ[(J̃Ω)×Ω − J̃ρ]` with respect
//!   to `J̃` in the Frobenius inner product is `−l[sρᵀ + (s×Ω)Ωᵀ]` (`ρ = Ḟ` or `N`):
//!   the printed `ρsᵀ + Ω(s×Ω)ᵀ` is its transpose, which cancels the cross terms
//!   only while `J̃` is symmetric, and the printed update itself does not keep `J̃`
//!   symmetric. The factor `l` of (3.14) belongs in the update. (3.33) also prints
//!   the update for `Ĵ̇` with the sign of `J̃̇`.
//! * (3.25): a `+` is missing between the two terms and the σ term has the wrong
//!   sign; the bound (3.26)–(3.30) needs `+σ tr(J̃ᵀĴ)` in `V̇`, i.e.
//!   `Ĵ̇ = −d l [sḞᵀ + (s×Ω)Ωᵀ] − d σ Ĵ`.
//! * (3.32)/(3.34) and (3.77)/(3.79): `−P` with `Pᵢ = −Δᵢ sign(sᵢ)` adds
//!   `+Δᵢ sign(sᵢ)`; the proofs need `u ∋ −Δᵢ sign(sᵢ)`.
//! * (3.48) uses the potential (3.46) without the factor `½` that (3.68) has; the
//!   derivation (3.49)–(3.56) (which starts with `½ΣΣ`) holds with the `½`. This crate
//!   uses `½ΣΣ a(2 − √(1 + tr))` in both.
//! * (3.76)–(3.80) cite "the Lyapunov function (3.67)": it is (3.68).
//! * (3.82)–(3.87): `V̇` has the `l` in front of the robust term, so the residual is
//!   `l Σ εₖ`; and `β = 1/(2α)` in (3.87) is only right for `α = 1`, `l λ_max(J)`
//!   small enough: see [`UltimateBound`].

mod any;
mod error;
mod gains;
mod half_angle;
mod lyapunov;
mod trace;
mod trace_known;

/// The known inertia `J` of (3.47) and (3.68): the crate's one validated inertia type,
/// re-exported here so that the laws' blocks sit in one place. Its `try_new` reports an
/// [`InertiaError`](crate::dynamics::InertiaError), which converts into [`GainError`] with `?`
/// or `GainError::from`.
pub use crate::dynamics::Inertia;
pub use any::{SyncLaw, SyncLawKind, SyncParameters};
pub use error::GainError;
pub use gains::{Adaptation, SignRobust, SmoothRobust, SyncGains};
pub use half_angle::{
    HalfAngleAdaptive, HalfAngleKnownInertia, HalfAngleRobustSign, HalfAngleRobustSmooth,
};
pub use lyapunov::{
    Potential, SyncSums, UltimateBound, accumulate, half_angle_adaptive_lyapunov,
    half_angle_disagreement, half_angle_lyapunov, lyapunov_of, trace_disagreement, trace_lyapunov,
    trace_robust_bound, trace_robust_measure,
};
pub use trace::{TraceAdaptive, TraceRobustSign, TraceRobustSmooth};
pub use trace_known::TraceKnownInertia;

use core::borrow::Borrow;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::attitude_error::{AntipodalPolicy, half_angle_error};
use crate::rigid_body::{Attitude, AttitudeNeighbor, RigidBodyState};
use crate::{Real, SO3};

/// A virtual rate (`F` or `G`) and its analytic time derivative (`Ḟ` or `N`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Coupling<T: Real> {
    pub(crate) value: Vector3<T>,
    pub(crate) rate: Vector3<T>,
}

/// `F = α Σ a (RₖᵀRⱼ − RⱼᵀRₖ)^∨ = 2α Σ a e` and `Ḟ` with `e` the trace error vector
/// (attitudes in either form, read as matrices).
#[inline]
pub(crate) fn trace_coupling<T, A, B, I>(
    own: &RigidBodyState<T, A>,
    neighbours: I,
    alpha: T,
) -> Coupling<T>
where
    T: Real,
    A: Attitude<T>,
    B: Borrow<AttitudeNeighbor<T, A>>,
    I: IntoIterator<Item = B>,
{
    let mut value = Vector3::zeros();
    let mut rate = Vector3::zeros();
    let half = T::lit(0.5);
    let own_r = own.attitude.to_so3();
    for n in neighbours {
        let n = n.borrow();
        let (weight, other) = (n.weight, &n.message);
        // The vector and rate of `trace_error`, term for term (so bit-identical), without
        // the potential's value, which the laws do not need.
        let q = own_r.matrix().tr_mul(other.attitude.to_so3().matrix());
        let om = other.omega - q.tr_mul(&own.omega);
        let v = Vector3::new(
            (q.m32 - q.m23) * half,
            (q.m13 - q.m31) * half,
            (q.m21 - q.m12) * half,
        );
        let r = (Matrix3::identity() * q.trace() - q.transpose()) * om * half;
        add_weighted(&mut value, &v, weight);
        add_weighted(&mut rate, &r, weight);
    }
    let k = alpha * T::lit(2.0);
    Coupling {
        value: scaled(value, k),
        rate: scaled(rate, k),
    }
}

/// `G = α Σ a v` (half-angle error vectors) and `N` (their analytic rates).
#[inline]
pub(crate) fn half_angle_coupling<T, A, B, I>(
    own: &RigidBodyState<T, A>,
    neighbours: I,
    alpha: T,
    policy: AntipodalPolicy,
) -> Coupling<T>
where
    T: Real,
    A: Attitude<T>,
    B: Borrow<AttitudeNeighbor<T, A>>,
    I: IntoIterator<Item = B>,
{
    let mut value = Vector3::zeros();
    let mut rate = Vector3::zeros();
    for n in neighbours {
        let n = n.borrow();
        let (v, r) =
            own.attitude
                .half_angle_pair(&n.message.attitude, &own.omega, &n.message.omega, policy);
        add_weighted(&mut value, &v, n.weight);
        add_weighted(&mut rate, &r, n.weight);
    }
    Coupling {
        value: scaled(value, alpha),
        rate: scaled(rate, alpha),
    }
}

/// `acc += a x`; the product is skipped for the usual unit weight (`x · 1 = x` exactly,
/// so the result is the same bits).
#[inline]
fn add_weighted<T: Real>(acc: &mut Vector3<T>, x: &Vector3<T>, a: T) {
    if a == T::one() {
        *acc += x;
    } else {
        *acc += x * a;
    }
}

/// `a x`, with the product skipped for `a = 1` (the same bits).
#[inline]
fn scaled<T: Real>(x: Vector3<T>, a: T) -> Vector3<T> {
    if a == T::one() { x } else { x * a }
}

/// The half-angle error vector `v` and its rate `v̇` of
/// [`half_angle_error`](crate::attitude_error::half_angle_error), with a fast path.
///
/// When `1 + tr Q ≥ ¼` (`w ≥ ¼`, `θ ≤ 151°`), Shepperd's `w` row is accurate without
/// pivoting or the final normalization: `4w = 2√(1 + tr Q)`, `v = (Q − Qᵀ)^∨ / (4w)`
/// (one square root, one division; the rounding of `(Q − Qᵀ)^∨` is divided by
/// `4w ≥ 1`, and that of `1 + tr Q ≈ ¼` enters `w`: within 4e-15 of the exact `v` in
/// `f64` over the whole range, against 2.5e-16 for the general function). Only
/// `tr Q` and `(Q − Qᵀ)^∨` of `Q = RₖᵀRⱼ` are needed, not the whole product: with
/// `αᵢ`, `βᵢ` the rows of `Rₖ`, `Rⱼ`, `tr Q = Σᵢ αᵢ·βᵢ` and `(Q − Qᵀ)^∨ = Σᵢ βᵢ × αᵢ`. The rate follows from the
/// quaternion kinematics of `q = q̄ₖ ⊗ qⱼ`, `q̇ = ½(q ⊗ Ωⱼ − Ωₖ ⊗ q)`:
/// `v̇ = ½[w(Ωⱼ − Ωₖ) + v × (Ωₖ + Ωⱼ)]`, equal for a unit `(w, v)` to the
/// `½(w ω + v × ω)`, `ω = Ωⱼ − QᵀΩₖ`, of the general function (the rotation `QᵀΩₖ`
/// drops out). Elsewhere, including near and at `θ = π`, the general function
/// decides (tested against each other and against the exact `sin(θ/2)` axis).
// Measured: inlined into the coupling loop, a simulator step is ≈ 6 % faster than with
// a call per neighbour (the general branch stays out of line).
#[allow(clippy::inline_always)]
#[inline(always)]
pub(crate) fn half_angle_vector_rate<T: Real>(
    own: &SO3<T>,
    other: &SO3<T>,
    own_omega: &Vector3<T>,
    other_omega: &Vector3<T>,
    policy: AntipodalPolicy,
) -> (Vector3<T>, Vector3<T>) {
    let (a, b) = (own.matrix(), other.matrix());
    // tr Q = Σᵢ αᵢ·βᵢ, summed as a tree (this sits on the critical path of a step).
    let tr = ((a.m11 * b.m11 + a.m12 * b.m12) + (a.m13 * b.m13 + a.m21 * b.m21))
        + ((a.m22 * b.m22 + a.m23 * b.m23) + (a.m31 * b.m31 + (a.m32 * b.m32 + a.m33 * b.m33)));
    let one_tr = T::one() + tr;
    if one_tr >= T::lit(0.25) {
        // c = (Q − Qᵀ)^∨ = 4w v = Σᵢ βᵢ × αᵢ over the rows i.
        let x = (b.m12 * a.m13 - b.m13 * a.m12)
            + ((b.m22 * a.m23 - b.m23 * a.m22) + (b.m32 * a.m33 - b.m33 * a.m32));
        let y = (b.m13 * a.m11 - b.m11 * a.m13)
            + ((b.m23 * a.m21 - b.m21 * a.m23) + (b.m33 * a.m31 - b.m31 * a.m33));
        let z = (b.m11 * a.m12 - b.m12 * a.m11)
            + ((b.m21 * a.m22 - b.m22 * a.m21) + (b.m31 * a.m32 - b.m32 * a.m31));
        let c = Vector3::new(x, y, z);
        // 2w = √(1 + tr Q) and 1/(4w) = √(1 + tr Q) / (2(1 + tr Q)): the square root
        // and the division start together instead of one after the other.
        let root = one_tr.sqrt();
        let recip = T::one() / one_tr;
        let inv = root * recip * T::lit(0.5);
        let half = T::lit(0.5);
        let v = c * inv;
        // v̇ = ½[w(Ωⱼ − Ωₖ) + v × (Ωₖ + Ωⱼ)], with v × σ = (c × σ)/(4w).
        let sum = own_omega + other_omega;
        let rate = ((other_omega - own_omega) * (root * half) + c.cross(&sum) * inv) * half;
        (v, rate)
    } else {
        half_angle_general(own, other, own_omega, other_omega, policy)
    }
}

/// [`half_angle_vector_rate`] from unit quaternions `qₖ`, `qⱼ`: `(w, v) = q̄ₖ ⊗ qⱼ`
/// (the quaternion of `RₖᵀRⱼ`; 16 products, no square root or division), its sign
/// taken so that `w ≥ 0`, and the same rate `v̇ = ½[w(Ωⱼ − Ωₖ) + v × (Ωₖ + Ωⱼ)]`.
/// The product has no cancellation anywhere, so this holds up to the half-turn; at
/// exactly `w = 0` (`θ = π`) the general function on the rotation matrices applies
/// `policy`. Within rounding of the half-turn the two forms may take opposite signs
/// (each is the vector of one of the two quaternions of `RₖᵀRⱼ`).
#[allow(clippy::inline_always)]
#[inline(always)] // as `half_angle_vector_rate`
pub(crate) fn half_angle_quaternion_rate<T: Real>(
    own: &UnitQuaternion<T>,
    other: &UnitQuaternion<T>,
    own_omega: &Vector3<T>,
    other_omega: &Vector3<T>,
    policy: AntipodalPolicy,
) -> (Vector3<T>, Vector3<T>) {
    let (a, b) = (own.quaternion(), other.quaternion());
    // q̄ₖ ⊗ qⱼ, each component a tree of four products.
    let w = (a.w * b.w + a.i * b.i) + (a.j * b.j + a.k * b.k);
    let x = (a.w * b.i - a.i * b.w) - (a.j * b.k - a.k * b.j);
    let y = (a.w * b.j - a.j * b.w) - (a.k * b.i - a.i * b.k);
    let z = (a.w * b.k - a.k * b.w) - (a.i * b.j - a.j * b.i);
    let (w, v) = if w < T::zero() {
        (-w, Vector3::new(-x, -y, -z))
    } else {
        (w, Vector3::new(x, y, z))
    };
    if w > T::zero() {
        let half = T::lit(0.5);
        let rate = ((other_omega - own_omega) * w + v.cross(&(own_omega + other_omega))) * half;
        (v, rate)
    } else {
        half_angle_general(
            &SO3::from_unit_quaternion_unchecked(a),
            &SO3::from_unit_quaternion_unchecked(b),
            own_omega,
            other_omega,
            policy,
        )
    }
}

/// The general branch of [`half_angle_vector_rate`], out of line (rarely taken).
#[cold]
#[inline(never)]
fn half_angle_general<T: Real>(
    own: &SO3<T>,
    other: &SO3<T>,
    own_omega: &Vector3<T>,
    other_omega: &Vector3<T>,
    policy: AntipodalPolicy,
) -> (Vector3<T>, Vector3<T>) {
    let e = half_angle_error(own, other, own_omega, other_omega, policy);
    (e.vector, e.rate)
}

/// `s = Ω − Ω_d − F`.
#[inline]
pub(crate) fn sliding<T: Real, A>(
    own: &RigidBodyState<T, A>,
    c: &Coupling<T>,
    sync: &SyncGains<T>,
) -> Vector3<T> {
    own.omega - sync.omega_d() - c.value
}

/// `−(JΩ)×Ω + J ρ − μ s`, the backstepping torque (`μ(F − Ω + Ω_d) = −μ s`).
#[inline]
pub(crate) fn backstepping<T: Real>(
    j: &Matrix3<T>,
    omega: &Vector3<T>,
    c: &Coupling<T>,
    s: &Vector3<T>,
    mu: T,
) -> Vector3<T> {
    -(j * omega).cross(omega) + j * c.rate - s * mu
}

/// The adaptive laws' common step: sliding variable `s`, backstepping torque with the
/// estimate `Ĵ` plus the law's robust term `robust(s)`, and the adaptation rate.
#[inline]
pub(crate) fn adaptive_output<T: Real, A>(
    own: &RigidBodyState<T, A>,
    j_hat: &Matrix3<T>,
    c: &Coupling<T>,
    sync: &SyncGains<T>,
    adaptation: &Adaptation<T>,
    symmetric: bool,
    robust: impl FnOnce(&Vector3<T>) -> Vector3<T>,
) -> formation_law::Output<Vector3<T>, Matrix3<T>> {
    let s = sliding(own, c, sync);
    let u = backstepping(j_hat, &own.omega, c, &s, sync.mu()) + robust(&s);
    let rate = adaptation_rate(
        &s,
        &c.rate,
        &own.omega,
        j_hat,
        adaptation,
        sync.l(),
        symmetric,
    );
    formation_law::Output {
        command: u,
        estimate_rate: rate,
    }
}

/// `Ĵ̇ = −d l [s ρᵀ + (s×Ω)Ωᵀ] − d σ Ĵ` (exact gradient form), or its symmetric part
/// (3.73) when `symmetric`.
#[inline]
pub(crate) fn adaptation_rate<T: Real>(
    s: &Vector3<T>,
    rho: &Vector3<T>,
    omega: &Vector3<T>,
    j_hat: &Matrix3<T>,
    a: &Adaptation<T>,
    l: T,
    symmetric: bool,
) -> Matrix3<T> {
    let c = s.cross(omega);
    let k = -(a.d() * l);
    let ds = a.d() * a.sigma();
    let j = j_hat;
    // g = s ρᵀ + c Ωᵀ, entry (r, q) = s_r ρ_q + c_r Ω_q.
    let (s1, s2, s3) = (s.x, s.y, s.z);
    let (r1, r2, r3) = (rho.x, rho.y, rho.z);
    let (c1, c2, c3) = (c.x, c.y, c.z);
    let (w1, w2, w3) = (omega.x, omega.y, omega.z);
    let (g11, g22, g33) = (s1 * r1 + c1 * w1, s2 * r2 + c2 * w2, s3 * r3 + c3 * w3);
    let (g12, g13, g23) = (s1 * r2 + c1 * w2, s1 * r3 + c1 * w3, s2 * r3 + c2 * w3);
    let (g21, g31, g32) = (s2 * r1 + c2 * w1, s3 * r1 + c3 * w1, s3 * r2 + c3 * w2);
    let gradient = if symmetric {
        // k (g + gᵀ)/2: six distinct entries, the ½ folded into the gain.
        let h = k * T::lit(0.5);
        let (d1, d2, d3) = (k * g11, k * g22, k * g33);
        let (o12, o13, o23) = (h * (g12 + g21), h * (g13 + g31), h * (g23 + g32));
        Matrix3::new(d1, o12, o13, o12, d2, o23, o13, o23, d3)
    } else {
        Matrix3::new(
            k * g11,
            k * g12,
            k * g13,
            k * g21,
            k * g22,
            k * g23,
            k * g31,
            k * g32,
            k * g33,
        )
    };
    // The σ-modification; without it (σ = 0) the update is the gradient alone.
    if ds == T::zero() {
        gradient
    } else {
        gradient - j * ds
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SO3;
    use crate::attitude_error::trace_error;

    /// The fast path's `(v, v̇)` and the general function's evaluation of one pair.
    fn fast_and_general(
        own: &RigidBodyState<f64>,
        n: &AttitudeNeighbor<f64>,
    ) -> (
        (Vector3<f64>, Vector3<f64>),
        crate::attitude_error::ErrorEval<f64>,
    ) {
        let p = AntipodalPolicy::Printed;
        let m = &n.message;
        (
            half_angle_vector_rate(&own.attitude, &m.attitude, &own.omega, &m.omega, p),
            half_angle_error(&own.attitude, &m.attitude, &own.omega, &m.omega, p),
        )
    }

    /// A seeded xorshift stream, uniform in [−2, 2).
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            #[allow(clippy::cast_precision_loss)]
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
            4.0 * u - 2.0
        }
    }

    #[test]
    fn trace_coupling_is_bit_identical_to_the_trace_error_function() {
        let own = RigidBodyState {
            attitude: SO3::exp(&Vector3::new(0.3, -0.2, 0.1)),
            omega: Vector3::new(0.1, 0.2, 1.0),
        };
        for (i, angle) in [0.0, 1e-8, 0.4, 1.5, 2.5, 3.1, core::f64::consts::PI]
            .into_iter()
            .enumerate()
        {
            #[allow(clippy::cast_precision_loss)]
            let axis = Vector3::new(1.0, -0.5 + i as f64 * 0.1, 0.25).normalize();
            let n = crate::rigid_body::neighbor(
                1.0,
                own.attitude * SO3::exp(&(axis * angle)),
                Vector3::new(-0.3, 0.4, 0.9),
            );
            let c = trace_coupling(&own, [n], 0.5);
            let m = &n.message;
            let e = trace_error(&own.attitude, &m.attitude, &own.omega, &m.omega);
            // F = 2α Σ a e with α = 0.5: exactly e and ė.
            assert_eq!(c.value, e.vector, "angle {angle}");
            assert_eq!(c.rate, e.rate, "angle {angle}");
        }
    }

    #[test]
    fn fast_half_angle_path_matches_the_general_error_function() {
        let mut next = uniform(0x9E37_79B9_7F4A_7C15_u64);
        let mut fast = 0;
        for _ in 0..2000 {
            let own = RigidBodyState {
                attitude: SO3::exp(&Vector3::new(next(), next(), next())),
                omega: Vector3::new(next(), next(), next()),
            };
            let n = crate::rigid_body::neighbor(
                1.0,
                SO3::exp(&Vector3::new(next(), next(), next())),
                Vector3::new(next(), next(), next()),
            );
            let ((v, r), e) = fast_and_general(&own, &n);
            assert!((v - e.vector).norm() <= 1e-14, "{v} vs {}", e.vector);
            assert!(
                (r - e.rate).norm() <= 1e-14 * (1.0 + e.rate.norm()),
                "{r} vs {}",
                e.rate
            );
            if own.attitude.angle_to(&n.message.attitude) < 2.0 {
                fast += 1;
            }
        }
        assert!(fast > 200, "the fast path must be exercised ({fast})");
    }

    #[test]
    fn quaternion_pairs_give_the_matrix_pairs_error_vector_and_rate() {
        use nalgebra::UnitQuaternion;
        let q = |r: &SO3<f64>| UnitQuaternion::new_unchecked(r.quaternion());
        let mut next = uniform(0x2545_F491_4F6C_DD1D_u64);
        let mut general = 0;
        for i in 0..3000 {
            let a = SO3::exp(&Vector3::new(next(), next(), next()));
            // every third pair near the half-turn (both sides of the matrices' fast-path
            // bound)
            let axis = Vector3::new(next(), next(), next()).normalize();
            // up to within 1e-9 of the half-turn
            let theta = 2.6 + (core::f64::consts::PI - 1e-9 - 2.6) * (next() + 2.0) / 4.0;
            let near_half_turn = i % 3 == 0;
            let b = if near_half_turn {
                a * SO3::exp(&(axis * theta))
            } else {
                SO3::exp(&Vector3::new(next(), next(), next()))
            };
            let (wa, wb) = (
                Vector3::new(next(), next(), next()),
                Vector3::new(next(), next(), next()),
            );
            for policy in [AntipodalPolicy::Printed, AntipodalPolicy::Axis] {
                let (v, r) = a.half_angle_pair(&b, &wa, &wb, policy);
                let (vq, rq) = q(&a).half_angle_pair(&q(&b), &wa, &wb, policy);
                // the matrices' fast path is within 4e-15 of the exact vector
                assert!((v - vq).norm() <= 8e-15, "{v} vs {vq}");
                if near_half_turn {
                    let exact = axis * (theta / 2.0).sin();
                    assert!((vq - exact).norm() <= 2e-15, "θ = {theta}: {vq} vs {exact}");
                }
                assert!((r - rq).norm() <= 1e-14 * (1.0 + r.norm()), "{r} vs {rq}");
            }
            if a.angle_to(&b) > 2.0 * 0.25_f64.acos() {
                general += 1;
            }
        }
        assert!(
            general > 100,
            "pairs past 151° must be exercised ({general})"
        );
        // exactly antipodal: the policy decides, as for matrices
        let a = SO3::exp(&Vector3::new(0.3, -0.2, 0.1));
        let b = a * SO3::exp(&Vector3::new(0.0, core::f64::consts::PI, 0.0));
        let z = Vector3::zeros();
        for policy in [AntipodalPolicy::Printed, AntipodalPolicy::Axis] {
            let (v, _) = a.half_angle_pair(&b, &z, &z, policy);
            let (vq, _) = q(&a).half_angle_pair(&q(&b), &z, &z, policy);
            assert!((v - vq).norm() <= 1e-15, "{policy:?}: {v} vs {vq}");
        }
        // w = 0 exactly (the pair above is only within rounding of it): the quaternion
        // form hands the pair to the policy, as the matrix form does. Printed: no
        // coupling; Axis: the unit axis.
        let (a, b) = (
            UnitQuaternion::identity(),
            UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, 0.0, 1.0, 0.0)),
        );
        let (ra, rb) = (a.to_so3(), b.to_so3());
        for (policy, expected) in [
            (AntipodalPolicy::Printed, Vector3::zeros()),
            (AntipodalPolicy::Axis, Vector3::y()),
        ] {
            let (vq, rq) = a.half_angle_pair(&b, &z, &z, policy);
            let (v, r) = ra.half_angle_pair(&rb, &z, &z, policy);
            assert!((vq - expected).norm() <= 1e-15, "{policy:?}: {vq}");
            assert!(
                (vq - v).norm() <= 1e-15 && (rq - r).norm() <= 1e-15,
                "{policy:?}"
            );
        }
    }

    #[test]
    fn fast_half_angle_path_is_accurate_up_to_its_bound_and_past_it() {
        // 1 + tr Q ≥ ¼ ⇔ cos(θ/2) ≥ ¼ ⇔ θ ≤ 2 acos(¼) ≈ 151.04°: sweep the band between
        // Shepperd's own w-pivot bound (120°) and past the fast path's bound. Against
        // the exact v = sin(θ/2) a of (3.43): the general function is within 2.5e-16
        // there, the fast path within 3.2e-15 (the rounding of 1 + tr Q ≈ ¼ enters w).
        let own = RigidBodyState {
            attitude: SO3::exp(&Vector3::new(0.3, -0.2, 0.1)),
            omega: Vector3::new(0.1, 0.2, 1.0),
        };
        let axis = Vector3::new(0.36, 0.48, 0.8);
        let bound = 2.0 * 0.25_f64.acos();
        for i in 0..=400 {
            let theta = 2.0 + f64::from(i) * (bound + 0.05 - 2.0) / 400.0;
            let n = crate::rigid_body::neighbor(
                1.0,
                own.attitude * SO3::exp(&(axis * theta)),
                Vector3::new(-0.3, 0.4, 0.9),
            );
            let ((v, r), e) = fast_and_general(&own, &n);
            let exact = axis * (theta / 2.0).sin();
            assert!((v - exact).norm() <= 4e-15, "θ = {theta}: {v} vs {exact}");
            assert!((e.vector - exact).norm() <= 1e-15, "θ = {theta}");
            assert!(
                (r - e.rate).norm() <= 4e-15,
                "θ = {theta}: {r} vs {}",
                e.rate
            );
        }
    }
}
