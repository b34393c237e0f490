//! The known-inertia trace-error synchronization law: (3.13) with `Ĵ = J`.

use nalgebra::Vector3;

use formation_law::Output;

use super::{Inertia, SyncGains, backstepping, sliding, trace_coupling};
use crate::Real;
use crate::rigid_body::{Attitude, AttitudeLaw, AttitudeNeighbor, RigidBodyState};

/// Attitude synchronization with the trace error and the true inertia: control law
/// (3.13) with `Ĵ = J` (no adaptation), the law of the thesis's reference \[87\] that
/// Fig. 3.3 compares the optimal-norm law (3.47) against; Lyapunov function (3.14)
/// with `J̃ = 0` ([`trace_lyapunov`](super::trace_lyapunov) with the estimates set to the
/// inertias).
///
/// Implements (3.13) with `Ĵ = J`:
/// ```text
/// F = α Σⱼ aₖⱼ (RₖᵀRⱼ − RⱼᵀRₖ)^∨,   s = Ω − Ω_d − F
/// u = −(JΩ)×Ω + J Ḟ + μ (F − Ω + Ω_d)
/// ```
/// Body rates, `Rₖ` body-to-inertial, `aₖⱼ` symmetric,
/// `Ḟ` the analytic rate of `F` from the neighbours' broadcast `(Rⱼ, Ωⱼ)`. With
/// `μ l ≥ 1/(2α)`, `V̇ ≤ −(μl − 1/(2α))Σ‖s‖² − (1/(2α))Σ(‖Ωʳ‖² + ‖F‖²)` as for
/// [`TraceAdaptive`](super::TraceAdaptive) with `J̃ ≡ 0`. The trace error has no
/// preferred direction at `θ = π`: an exactly antipodal neighbour contributes `F = 0`.
///
/// # Examples
/// ```
/// use formation_so3::rigid_body::{RigidBodyState, neighbor};
/// use formation_so3::sync::{Inertia, SyncGains, TraceKnownInertia};
/// use formation_so3::SO3;
/// use nalgebra::{Matrix3, Vector3};
/// let law = TraceKnownInertia {
///     sync: SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap(),
///     inertia: Inertia::try_new(Matrix3::identity()).unwrap(),
/// };
/// let own = RigidBodyState { attitude: SO3::identity(), omega: Vector3::z() };
/// let n = [neighbor(1.0, SO3::exp(&Vector3::new(0.0, 1.0, 0.0)), Vector3::z())];
/// // the neighbour is rotated about +y: the torque turns the agent towards it
/// assert!(law.torque(&own, &n).command.y > 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TraceKnownInertia<T: Real> {
    /// `μ, α, l, Ω_d`.
    pub sync: SyncGains<T>,
    /// The agent's inertia `J`.
    pub inertia: Inertia<T>,
}

impl<T: Real> TraceKnownInertia<T> {
    /// Torque `u` \[N·m\] for agent `own`.
    #[inline]
    pub fn torque<A: Attitude<T>>(
        &self,
        own: &RigidBodyState<T, A>,
        neighbours: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, ()> {
        let c = trace_coupling(own, neighbours, self.sync.alpha());
        let s = sliding(own, &c, &self.sync);
        let u = backstepping(self.inertia.matrix(), &own.omega, &c, &s, self.sync.mu());
        Output {
            command: u,
            estimate_rate: (),
        }
    }
}

impl<T: Real> AttitudeLaw<T> for TraceKnownInertia<T> {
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

crate::rigid_body::impl_agent_law!(TraceKnownInertia);
