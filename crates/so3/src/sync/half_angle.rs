//! The synchronization laws with the half-angle ("optimal") norm of Section 3.3:
//! (3.47), (3.67)+(3.73), (3.77)–(3.79) and (3.82).

use nalgebra::{Matrix3, Vector3};

use formation_law::Output;

use super::trace::impl_adaptive_law;
use super::{
    Adaptation, Inertia, SignRobust, SmoothRobust, SyncGains, adaptive_output, backstepping,
    half_angle_coupling, sliding,
};
use crate::Real;
use crate::attitude_error::AntipodalPolicy;
use crate::rigid_body::{Attitude, AttitudeLaw, AttitudeNeighbor, RigidBodyState};

/// Attitude synchronization with the optimal norm and known inertia: control law
/// (3.47), Theorem 3.1, Lyapunov function (3.48).
///
/// Implements (3.47):
/// ```text
/// G = Mₖ = α Σⱼ aₖⱼ vₖⱼ,   vₖⱼ = (Q − Qᵀ)^∨ / (2√(1 + tr Q)),   Q = RₖᵀRⱼ
/// N = α Σⱼ aₖⱼ v̇ₖⱼ   (v̇ analytic: ½(w ω + v×ω), ω = Ωⱼ − QᵀΩₖ)
/// u = −(JΩ)×Ω + J N + μ (G − Ω + Ω_d)
/// ```
/// `vₖⱼ` is the vector part of the unit quaternion of `Q` (`‖v‖ = sin(θ/2)`), computed
/// stably up to `θ = π`. At exactly `θ = π` the pair's term follows `policy`
/// ([`AntipodalPolicy`]): `Printed` takes the "otherwise" branch of (3.47), which is
/// zero there — an exactly antipodal pair exerts no coupling torque on each other and
/// stays antipodal (an unstable equilibrium). `Axis` gives both agents of the pair the
/// same unit axis (at a half-turn `Qₖⱼ = Qⱼₖ`, so the sign convention cannot make
/// them opposite): the pair turns together and its relative attitude is unchanged by
/// this term.
///
/// With `μ l ≥ 1/(2α)` (any `μ, α > 0` for a suitable `l`),
/// `V̇ ≤ −(μl − 1/(2α))Σ‖s‖² − (1/(2α))Σ(‖Ωʳ‖² + ‖G‖²)` (3.56).
///
/// # Examples
/// ```
/// use formation_so3::rigid_body::{RigidBodyState, neighbor};
/// use formation_so3::sync::{HalfAngleKnownInertia, Inertia, SyncGains};
/// use formation_so3::{SO3, attitude_error::AntipodalPolicy};
/// use nalgebra::{Matrix3, Vector3};
/// let law = HalfAngleKnownInertia {
///     sync: SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap(),
///     inertia: Inertia::try_new(Matrix3::identity()).unwrap(),
///     policy: AntipodalPolicy::Printed,
/// };
/// let own = RigidBodyState { attitude: SO3::identity(), omega: Vector3::z() };
/// let n = [neighbor(1.0, SO3::exp(&Vector3::new(0.0, 3.0, 0.0)), Vector3::z())];
/// let u = law.torque(&own, &n).command;
/// assert!(u.y > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfAngleKnownInertia<T: Real> {
    /// `μ, α, l, Ω_d`.
    pub sync: SyncGains<T>,
    /// The agent's inertia `J`.
    pub inertia: Inertia<T>,
    /// What an exactly antipodal neighbour contributes.
    pub policy: AntipodalPolicy,
}

impl<T: Real> HalfAngleKnownInertia<T> {
    /// Torque `u` \[N·m\].
    #[inline]
    pub fn torque<A: Attitude<T>>(
        &self,
        own: &RigidBodyState<T, A>,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, ()> {
        let c = half_angle_coupling(own, neighbours, self.sync.alpha(), self.policy);
        let s = sliding(own, &c, &self.sync);
        let u = backstepping(self.inertia.matrix(), &own.omega, &c, &s, self.sync.mu());
        Output {
            command: u,
            estimate_rate: (),
        }
    }
}

/// Adaptive synchronization with the optimal norm: control law (3.67) with the
/// symmetric adaptation law (3.73), Theorem 3.2, Lyapunov function (3.68).
///
/// Implements (3.67) and (3.73):
/// ```text
/// u = −(ĴΩ)×Ω + Ĵ N + μ (G − Ω + Ω_d)
/// Ĵ̇ = −(d l / 2) [N sᵀ + Ω(s×Ω)ᵀ + s Nᵀ + (s×Ω)Ωᵀ] − d σ Ĵ,   s = Ω − Ω_d − G
/// ```
/// `Ĵ̇` is symmetric, so a symmetric `Ĵ(0)` stays symmetric; for symmetric `J̃` the
/// skew part of the gradient is orthogonal to `J̃`, which is why the symmetrized law
/// keeps `V̇` of (3.74). (3.73) as printed has no `l` (it is `l = 1`); `σ > 0` is an
/// optional σ-modification as in (3.25), not in the thesis for this law.
///
/// Near and at `θ = π` see [`HalfAngleKnownInertia`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfAngleAdaptive<T: Real> {
    /// `μ, α, l, Ω_d`.
    pub sync: SyncGains<T>,
    /// `d, σ`.
    pub adaptation: Adaptation<T>,
    /// What an exactly antipodal neighbour contributes.
    pub policy: AntipodalPolicy,
}

impl<T: Real> HalfAngleAdaptive<T> {
    /// Torque `u` \[N·m\] and the symmetric `Ĵ̇`.
    #[inline]
    pub fn torque<A: Attitude<T>>(
        &self,
        own: &RigidBodyState<T, A>,
        j_hat: &Matrix3<T>,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, Matrix3<T>> {
        let c = half_angle_coupling(own, neighbours, self.sync.alpha(), self.policy);
        adaptive_output(own, j_hat, &c, &self.sync, &self.adaptation, true, |_| {
            Vector3::zeros()
        })
    }
}

/// Robust adaptive synchronization with the optimal norm and the element-wise sign
/// term: (3.77)–(3.79), Theorem 3.3, Lyapunov function (3.68).
///
/// Implements (3.77)–(3.79) with the sign corrected:
/// ```text
/// u = −(ĴΩ)×Ω + Ĵ N + μ (G − Ω + Ω_d) − (Δᵢ sign(sᵢ))ᵢ
/// Ĵ̇ = −d l [s Nᵀ + (s×Ω) Ωᵀ] − d σ Ĵ
/// ```
/// for `|δᵢ| ≤ Δᵢ`; then (3.81) holds. Misprints: the sign of `P` (see
/// [`SignRobust`]); the transposed gradient of (3.78) (see the [module docs](super));
/// "Lyapunov function (3.67)" in the text is (3.68).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfAngleRobustSign<T: Real> {
    /// `μ, α, l, Ω_d`.
    pub sync: SyncGains<T>,
    /// `d, σ`.
    pub adaptation: Adaptation<T>,
    /// `Δᵢ, φ`.
    pub sign: SignRobust<T>,
    /// What an exactly antipodal neighbour contributes.
    pub policy: AntipodalPolicy,
}

impl<T: Real> HalfAngleRobustSign<T> {
    /// Torque `u` \[N·m\] and `Ĵ̇`.
    #[inline]
    pub fn torque<A: Attitude<T>>(
        &self,
        own: &RigidBodyState<T, A>,
        j_hat: &Matrix3<T>,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, Matrix3<T>> {
        let c = half_angle_coupling(own, neighbours, self.sync.alpha(), self.policy);
        adaptive_output(own, j_hat, &c, &self.sync, &self.adaptation, false, |s| {
            self.sign.term(s)
        })
    }
}

/// Robust synchronization with the optimal norm, known inertia and the smooth term:
/// control law (3.82), Lyapunov function (3.48), ultimate bound (3.87).
///
/// Implements (3.82):
/// ```text
/// u = −(JΩ)×Ω + J N + μ (G − Ω + Ω_d) − Δ² s / (Δ‖s‖ + ε)
/// ```
/// for `‖δ‖ ≤ Δ`; `V̇ ≤ −βV + l Σ εₖ` on tree graphs, hence
/// `V(t) ≤ e^{−βt} V(0) + l Σεₖ / β` ([`UltimateBound`](super::UltimateBound)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfAngleRobustSmooth<T: Real> {
    /// `μ, α, l, Ω_d`.
    pub sync: SyncGains<T>,
    /// The agent's inertia `J`.
    pub inertia: Inertia<T>,
    /// `Δ, ε`.
    pub robust: SmoothRobust<T>,
    /// What an exactly antipodal neighbour contributes.
    pub policy: AntipodalPolicy,
}

impl<T: Real> HalfAngleRobustSmooth<T> {
    /// Torque `u` \[N·m\].
    #[inline]
    pub fn torque<A: Attitude<T>>(
        &self,
        own: &RigidBodyState<T, A>,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, ()> {
        let c = half_angle_coupling(own, neighbours, self.sync.alpha(), self.policy);
        let s = sliding(own, &c, &self.sync);
        let u = backstepping(self.inertia.matrix(), &own.omega, &c, &s, self.sync.mu())
            + self.robust.term(&s);
        Output {
            command: u,
            estimate_rate: (),
        }
    }
}

/// Implements [`AttitudeLaw`] (and so [`AgentLaw`](formation_law::AgentLaw)) for the
/// known-inertia laws: no estimate.
macro_rules! impl_known_law {
    ($($ty:ident),*) => {$(
        impl<T: Real> AttitudeLaw<T> for $ty<T> {
            type Estimate = ();
            #[inline]
            fn output_with<A: Attitude<T>>(
                &self,
                _t: T,
                own: &RigidBodyState<T, A>,
                _estimate: &(),
                neighbours: &[AttitudeNeighbor<T, A>],
            ) -> Output<Vector3<T>, ()> {
                self.torque(own, neighbours)
            }
        }
        crate::rigid_body::impl_agent_law!($ty);
    )*};
}

impl_known_law!(HalfAngleKnownInertia, HalfAngleRobustSmooth);
impl_adaptive_law!(HalfAngleAdaptive, HalfAngleRobustSign);
