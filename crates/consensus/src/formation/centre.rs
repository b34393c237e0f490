//! The centre-and-offset formation law: two agents (5.42)–(5.43) and the complete
//! graph (5.63)–(5.65).

use formation_law::{AgentLaw, Neighbor, Output, Real};
use nalgebra::Vector3;

use super::lagrangian::{InertiaModel, LagrangianState};
use super::{FormationError, Reference, finite_vector, positive};

/// The gains of the centre-and-offset law, with the linear choices
/// `f_r1(e) = −k_r1 e`, `f_r2(ė) = −k_r2 ė` (slow, (5.52)–(5.54)) and
/// `f_e1(e) = −k_e1 e`, `f_e2(ė) = −k_e2 ė` (fast; homogeneous as (5.47) requires, and
/// `f_e2` meets the sector condition (5.50) with `a₁ = a₁' = k_e2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CentreGains<T> {
    k_r1: T,
    k_r2: T,
    k_e1: T,
    k_e2: T,
    epsilon: T,
}

impl<T: Real> CentreGains<T> {
    /// `k_r1` \[1/s²\], `k_r2` \[1/s\] (centre), `k_e1` \[1/s²\], `k_e2` \[1/s\] (shape, on
    /// the fast time `t/ε`) and the time-scale ratio `ε`, all finite and positive.
    ///
    /// # Errors
    /// [`FormationError::NotPositive`] naming the first bad gain.
    pub fn try_new(k_r1: T, k_r2: T, k_e1: T, k_e2: T, epsilon: T) -> Result<Self, FormationError> {
        Ok(Self {
            k_r1: positive("k_r1", k_r1)?,
            k_r2: positive("k_r2", k_r2)?,
            k_e1: positive("k_e1", k_e1)?,
            k_e2: positive("k_e2", k_e2)?,
            epsilon: positive("epsilon", epsilon)?,
        })
    }

    /// `(k_r1, k_r2)`.
    pub fn centre(&self) -> (T, T) {
        (self.k_r1, self.k_r2)
    }

    /// `(k_e1, k_e2)`.
    pub fn shape(&self) -> (T, T) {
        (self.k_e1, self.k_e2)
    }

    /// `ε`.
    pub fn epsilon(&self) -> T {
        self.epsilon
    }
}

/// The formation law of the complete graph (5.65), which is (5.43) for two agents:
/// agent `j` steers the centre `R = (1/n) Σᵢ rᵢ` onto the reference `R_r` on the slow
/// time scale and its own offset `E_j = r_j − R` onto `d_j` on the fast one:
///
/// ```text
/// f_j = C_j Ṙ_r + M_j ( R̈_r + f_r1(e_R) + f_r2(ė_R) + ε⁻² f_e1(e_Ej) + ε⁻¹ f_e2(ė_Ej) )
/// e_R = R − R_r,   e_Ej = E_j − d_j                                     (5.43), (5.65)
/// ```
///
/// (with `u_j = M_j⁻¹ f_j`: `f_R = (1/n)Σ uᵢ` and `f_Ej = u_j − f_R` are the thesis's
/// (5.42)/(5.65); for `n = 2`, `E₁ = (r₁ − r₂)/2 = E` and `E₂ = −E`, which is (5.43)).
/// With identical agents the closed loop splits exactly into
/// `ë_R = −(k_r2 + a) ė_R − k_r1 e_R` and `ë_Ej = −(k_e1/ε²) e_Ej − (k_e2/ε + a) ė_Ej`
/// (`a` the damping rate `M⁻¹C`), the two time scales of (5.47).
///
/// # Information
/// The law needs the centre `R` and its rate: agent `j` computes them from its own state
/// and every other agent's broadcast `(rᵢ, ṙᵢ)`, so it must hear all `n − 1` others (the
/// complete graph; the weights are not used). It also needs the reference `R_r(t)` and
/// its two derivatives, and its own inertia `M_j, C_j`. The offsets must sum to zero
/// (they are measured from the centre); otherwise the centre settles at `R_r − mean(d)`.
///
/// # Misprints
/// (5.40) writes `M₁⁻¹C₂` in `M_a` of the `R̈` row (it is `M₁⁻¹C₁`, as in the `Ë` row);
/// (5.44) drops `f_e2`: its last term is `ε⁻¹ f_e2(ė_E)`, not `ε⁻¹ ė_E`; (5.65)'s `f_R`
/// lacks the `R̈_r` of (5.42) (without it the centre lags an accelerating reference);
/// (5.68) prints the boundary-layer matrix as `[0 0; 0 I]` where (5.48) has the right
/// `[0 I; 0 0]`. The Lyapunov function `V = ½X_EᵀX_E` of (5.49) is not one for (5.48)
/// (`V̇` has no `−‖X_E1‖²` term; (5.49) adds cross terms that belong to
/// `½‖X_E1 + X_E2‖²`, which is only semidefinite); the tests use
/// `V = ½(k + δc)‖x‖² + δ xᵀv + ½‖v‖²`, `V̇ = −(c − δ)‖v‖² − δk‖x‖²`, the shape of (5.90).
///
/// # Examples
/// ```
/// use formation_consensus::formation::Reference;
/// use formation_consensus::formation::centre::{CentreFormation, CentreGains};
/// use formation_consensus::formation::lagrangian::ConstantInertia;
/// use formation_law::{AgentLaw, Neighbor};
/// use nalgebra::Vector3;
/// let gains = CentreGains::try_new(1.0, 2.0, 1.0, 2.0, 0.1)?;
/// let law = CentreFormation::try_new(gains, ConstantInertia::try_new(1.0, 0.0)?, Vector3::x())?;
/// // Two agents at ±x, at rest, on a reference at rest at the origin: agent 0 is at
/// // its offset, so the force is zero.
/// let heard = [Neighbor { weight: 1.0, message: (-Vector3::x(), Vector3::zeros()) }];
/// let f = law.output(0.0, &(Vector3::x(), Vector3::zeros()), &Reference::default(), &(), &heard);
/// assert!(f.command.norm() < 1e-12);
/// # Ok::<(), formation_consensus::formation::FormationError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CentreFormation<T, I> {
    gains: CentreGains<T>,
    model: I,
    offset: Vector3<T>,
}

impl<T: Real, I: InertiaModel<T>> CentreFormation<T, I> {
    /// The law of the agent with inertia `model` and offset `d_j` from the centre \[m\].
    ///
    /// # Errors
    /// [`FormationError::NotFinite`] for a non-finite offset.
    pub fn try_new(
        gains: CentreGains<T>,
        model: I,
        offset: Vector3<T>,
    ) -> Result<Self, FormationError> {
        Ok(Self {
            gains,
            model,
            offset: finite_vector("offset", offset)?,
        })
    }

    /// The agent's offset `d_j` \[m\].
    pub fn offset(&self) -> &Vector3<T> {
        &self.offset
    }

    /// The gains.
    pub fn gains(&self) -> &CentreGains<T> {
        &self.gains
    }
}

impl<T: Real, I: InertiaModel<T>> AgentLaw<T> for CentreFormation<T, I> {
    type State = LagrangianState<T>;
    type Input = Reference<T>;
    type Estimate = ();
    type Message = LagrangianState<T>;
    type Command = Vector3<T>;

    #[inline]
    fn output(
        &self,
        _t: T,
        (r, v): &LagrangianState<T>,
        reference: &Reference<T>,
        _estimate: &(),
        neighbours: &[Neighbor<T, LagrangianState<T>>],
    ) -> Output<Vector3<T>, ()> {
        let (mut sum_r, mut sum_v, mut count) = (*r, *v, T::one());
        for n in neighbours {
            sum_r += n.message.0;
            sum_v += n.message.1;
            count += T::one();
        }
        let (centre, centre_rate) = (sum_r / count, sum_v / count);
        let g = &self.gains;
        let e_r = centre - reference.position;
        let e_r_dot = centre_rate - reference.velocity;
        let e_e = r - centre - self.offset;
        let e_e_dot = v - centre_rate;
        let eps = g.epsilon;
        let acceleration = reference.acceleration
            - e_r * g.k_r1
            - e_r_dot * g.k_r2
            - e_e * (g.k_e1 / (eps * eps))
            - e_e_dot * (g.k_e2 / eps);
        let command =
            self.model.coriolis(r, v) * reference.velocity + self.model.mass(r) * acceleration;
        Output {
            command,
            estimate_rate: (),
        }
    }

    #[inline]
    fn broadcast(&self, own: &LagrangianState<T>, _estimate: &()) -> LagrangianState<T> {
        *own
    }
}
