//! The known-inertia trace-error synchronization law: (3.13) with `Ĵ = J`.

use nalgebra::Vector3;

use super::{Inertia, SyncGains, backstepping, sliding, trace_coupling};
use crate::Real;
use crate::law::{AgentLaw, Neighbor, Output, RigidBodyState};

/// Attitude synchronization with the trace error and the true inertia: control law
/// (3.13) with `Ĵ = J` (no adaptation), the law of the thesis's reference \[87\] that
/// Fig. 3.3 compares the optimal-norm law (3.47) against; Lyapunov function (3.14)
/// with `J̃ = 0` ([`lyapunov_3_14`](super::lyapunov_3_14) with the estimates set to the
/// inertias).
///
/// Implements (3.13) with `Ĵ = J`:
/// ```text
/// F = α Σⱼ aₖⱼ (RₖᵀRⱼ − RⱼᵀRₖ)^∨,   s = Ω − Ω_d − F
/// u = −(JΩ)×Ω + J Ḟ + μ (F − Ω + Ω_d)
/// ```
/// Conventions as in LAWS.md: body rates, `Rₖ` body-to-inertial, `aₖⱼ` symmetric,
/// `Ḟ` the analytic rate of `F` from the neighbours' broadcast `(Rⱼ, Ωⱼ)`. With
/// `μ l ≥ 1/(2α)`, `V̇ ≤ −(μl − 1/(2α))Σ‖s‖² − (1/(2α))Σ(‖Ωʳ‖² + ‖F‖²)` as for
/// [`TraceAdaptive`](super::TraceAdaptive) with `J̃ ≡ 0`. The trace error has no
/// preferred direction at `θ = π`: an exactly antipodal neighbour contributes `F = 0`.
///
/// # Examples
/// ```
/// use formation_so3::law::{Neighbor, RigidBodyState};
/// use formation_so3::sync::{Inertia, SyncGains, TraceKnownInertia};
/// use formation_so3::SO3;
/// use nalgebra::{Matrix3, Vector3};
/// let law = TraceKnownInertia {
///     sync: SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap(),
///     inertia: Inertia::try_new(Matrix3::identity()).unwrap(),
/// };
/// let own = RigidBodyState { attitude: SO3::identity(), omega: Vector3::z() };
/// let n = [Neighbor { weight: 1.0, attitude: SO3::exp(&Vector3::new(0.0, 1.0, 0.0)), omega: Vector3::z() }];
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
    pub fn torque(
        &self,
        own: &RigidBodyState<T>,
        neighbours: &[Neighbor<T>],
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

impl<T: Real> AgentLaw<T> for TraceKnownInertia<T> {
    type State = RigidBodyState<T>;
    type Message = Neighbor<T>;
    type Estimate = ();
    type Command = Vector3<T>;
    #[inline]
    fn output(
        &self,
        _t: T,
        own: &RigidBodyState<T>,
        _estimate: &(),
        neighbours: &[Neighbor<T>],
    ) -> Output<Vector3<T>, ()> {
        self.torque(own, neighbours)
    }
}
