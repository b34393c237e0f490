//! The trace-error synchronization laws of Section 3.2: (3.13)+(3.20),
//! (3.24)+(3.25) and (3.32)–(3.34).

use nalgebra::{Matrix3, Vector3};

use formation_law::Output;

use super::{Adaptation, SignRobust, SmoothRobust, SyncGains, adaptive_output, trace_coupling};
use crate::Real;
use crate::rigid_body::{Attitude, AttitudeLaw, AttitudeNeighbor, RigidBodyState};

/// Adaptive attitude synchronization with the trace error: control law (3.13) with
/// adaptation law (3.20), Lyapunov function (3.14).
///
/// Implements (3.13) and (3.20):
/// ```text
/// F = α Σⱼ aₖⱼ (RₖᵀRⱼ − RⱼᵀRₖ)^∨,   s = Ω − Ω_d − F
/// u = −(ĴΩ)×Ω + Ĵ Ḟ + μ (F − Ω + Ω_d)
/// Ĵ̇ = −d l [s Ḟᵀ + (s×Ω) Ωᵀ] − d σ Ĵ
/// ```
/// Misprint: (3.20) prints `J̃̇ = d[Ḟsᵀ + Ω(s×Ω)ᵀ]` — without the `l` of (3.14) and
/// transposed; the exact Frobenius gradient, valid for a non-symmetric `Ĵ` too, is
/// the one above (see the [module docs](super)). `σ = 0` is (3.20); `σ > 0` adds the
/// σ-modification of (3.25).
///
/// With `μ l ≥ 1/(2α)` and `σ = 0`, `V̇ ≤ −(μl − 1/(2α))Σ‖s‖² − (1/(2α))Σ(‖Ωʳ‖² + ‖F‖²)`.
///
/// # Examples
/// ```
/// use formation_so3::rigid_body::{RigidBodyState, neighbor};
/// use formation_so3::sync::{Adaptation, SyncGains, TraceAdaptive};
/// use formation_so3::SO3;
/// use nalgebra::{Matrix3, Vector3};
/// let law = TraceAdaptive {
///     sync: SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap(),
///     adaptation: Adaptation::try_new(1.0, 0.0).unwrap(),
/// };
/// let own = RigidBodyState { attitude: SO3::identity(), omega: Vector3::z() };
/// let n = [neighbor(1.0, SO3::identity(), Vector3::z())];
/// let out = law.torque(&own, &Matrix3::identity(), &n);
/// assert!(out.command.norm() < 1e-15 && out.estimate_rate.norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceAdaptive<T: Real> {
    /// `μ, α, l, Ω_d`.
    pub sync: SyncGains<T>,
    /// `d, σ`.
    pub adaptation: Adaptation<T>,
}

impl<T: Real> TraceAdaptive<T> {
    /// Torque `u` \[N·m\] and `Ĵ̇` for agent `own` with inertia estimate `j_hat`.
    #[inline]
    pub fn torque<A: Attitude<T>>(
        &self,
        own: &RigidBodyState<T, A>,
        j_hat: &Matrix3<T>,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, Matrix3<T>> {
        let c = trace_coupling(own, neighbours, self.sync.alpha());
        adaptive_output(own, j_hat, &c, &self.sync, &self.adaptation, false, |_| {
            Vector3::zeros()
        })
    }
}

/// Robust adaptive synchronization with the smooth term: control law (3.24) with
/// adaptation law (3.25), Lyapunov function (3.14).
///
/// Implements (3.24)–(3.25):
/// ```text
/// u = −(ĴΩ)×Ω + Ĵ Ḟ + μ (F − Ω + Ω_d) − Δ² s / (Δ‖s‖ + ε)
/// Ĵ̇ = −d l [s Ḟᵀ + (s×Ω) Ωᵀ] − d σ Ĵ
/// ```
/// for `‖δ‖ ≤ Δ`. Misprint: (3.25) is missing a `+` and its σ term has the wrong sign
/// (as printed the estimate is pushed to grow); the bound (3.26)–(3.30) needs the
/// update above. Then
/// `V̇ ≤ −W + Σ(3σλ_max²/2 + l ε)` with `W` of [`trace_robust_measure`](super::trace_robust_measure),
/// the ultimate set (3.178)–(3.180) ([`trace_robust_bound`](super::trace_robust_bound)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceRobustSmooth<T: Real> {
    /// `μ, α, l, Ω_d`.
    pub sync: SyncGains<T>,
    /// `d, σ`.
    pub adaptation: Adaptation<T>,
    /// `Δ, ε`.
    pub robust: SmoothRobust<T>,
}

impl<T: Real> TraceRobustSmooth<T> {
    /// Torque `u` \[N·m\] and `Ĵ̇`.
    #[inline]
    pub fn torque<A: Attitude<T>>(
        &self,
        own: &RigidBodyState<T, A>,
        j_hat: &Matrix3<T>,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, Matrix3<T>> {
        let c = trace_coupling(own, neighbours, self.sync.alpha());
        adaptive_output(own, j_hat, &c, &self.sync, &self.adaptation, false, |s| {
            self.robust.term(s)
        })
    }
}

/// Robust adaptive synchronization with the element-wise sign term: (3.32)–(3.34),
/// Lyapunov function (3.14).
///
/// Implements (3.32)–(3.34) with the signs corrected:
/// ```text
/// u = −(ĴΩ)×Ω + Ĵ Ḟ + μ (F − Ω + Ω_d) − (Δᵢ sign(sᵢ))ᵢ
/// Ĵ̇ = −d l [s Ḟᵀ + (s×Ω) Ωᵀ] − d σ Ĵ
/// ```
/// for `|δᵢ| ≤ Δᵢ`; then (3.35) holds. Misprints: see [`SignRobust`] for the sign of
/// the robust term; (3.33) prints `Ĵ̇ = +d[…]`, the sign of `J̃̇`. With a boundary
/// layer `φ > 0` the residual is `l φ ΣΔᵢ/4` per agent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceRobustSign<T: Real> {
    /// `μ, α, l, Ω_d`.
    pub sync: SyncGains<T>,
    /// `d, σ`.
    pub adaptation: Adaptation<T>,
    /// `Δᵢ, φ`.
    pub sign: SignRobust<T>,
}

impl<T: Real> TraceRobustSign<T> {
    /// Torque `u` \[N·m\] and `Ĵ̇`.
    #[inline]
    pub fn torque<A: Attitude<T>>(
        &self,
        own: &RigidBodyState<T, A>,
        j_hat: &Matrix3<T>,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, Matrix3<T>> {
        let c = trace_coupling(own, neighbours, self.sync.alpha());
        adaptive_output(own, j_hat, &c, &self.sync, &self.adaptation, false, |s| {
            self.sign.term(s)
        })
    }
}

/// Implements [`AttitudeLaw`] (and so [`AgentLaw`](formation_law::AgentLaw)) for the
/// adaptive laws: the estimate is `Ĵ`.
macro_rules! impl_adaptive_law {
    ($($ty:ident),*) => {$(
        impl<T: Real> AttitudeLaw<T> for $ty<T> {
            type Estimate = Matrix3<T>;
            #[inline]
            fn output_with<A: Attitude<T>>(
                &self,
                _t: T,
                own: &RigidBodyState<T, A>,
                estimate: &Matrix3<T>,
                neighbours: &[AttitudeNeighbor<T, A>],
            ) -> Output<Vector3<T>, Matrix3<T>> {
                self.torque(own, estimate, neighbours)
            }
        }
        crate::rigid_body::impl_agent_law!($ty);
    )*};
}
pub(crate) use impl_adaptive_law;

impl_adaptive_law!(TraceAdaptive, TraceRobustSmooth, TraceRobustSign);
