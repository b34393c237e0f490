//! The two-time-scale formation law (5.76) on a balanced graph.

use formation_law::{AgentLaw, Neighbor, Output, Real};
use nalgebra::Vector3;

use super::lagrangian::{InertiaModel, LagrangianState};
use super::{FormationError, Reference, finite_vector, positive};

/// The gains `k₁` (relative damping), `k₂` (relative stiffness), `k₃`, `k₄` (tracking)
/// and `ε` of (5.76).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalancedGains<T> {
    k1: T,
    k2: T,
    k3: T,
    k4: T,
    epsilon: T,
}

impl<T: Real> BalancedGains<T> {
    /// `k₁` \[N·s/m\], `k₂` \[N/m\], `k₃` \[1/s\], `k₄` \[1/s²\], `ε`, all finite and
    /// positive. Fig. 5.2–5.3 use `k₁ = k₂ = 1`, `ε = 0.1`, `k₃ = k₄ = 0.3`.
    ///
    /// # Errors
    /// [`FormationError::NotPositive`] naming the first bad gain.
    pub fn try_new(k1: T, k2: T, k3: T, k4: T, epsilon: T) -> Result<Self, FormationError> {
        Ok(Self {
            k1: positive("k1", k1)?,
            k2: positive("k2", k2)?,
            k3: positive("k3", k3)?,
            k4: positive("k4", k4)?,
            epsilon: positive("epsilon", epsilon)?,
        })
    }

    /// `(k₁, k₂, k₃, k₄)`.
    pub fn gains(&self) -> (T, T, T, T) {
        (self.k1, self.k2, self.k3, self.k4)
    }

    /// `ε`.
    pub fn epsilon(&self) -> T {
        self.epsilon
    }
}

/// The distributed formation law (5.76) for agent `i` with offset `dᵢ`, on its
/// formation coordinate `xᵢ = rᵢ − dᵢ` (so the shape is formed when all `xᵢ` agree):
///
/// ```text
/// fᵢ = −(k₁/ε) Σⱼ aᵢⱼ (ẋᵢ − ẋⱼ) − (k₂/ε²) Σⱼ aᵢⱼ (xᵢ − xⱼ) − bᵢ
/// bᵢ = Mᵢ ( k₃ (ẋᵢ − Ṙ_r) + k₄ (xᵢ − R_r) − R̈_r ) − K₁ Cᵢ Ṙ_r,   K₁ = 1      (5.76)
/// ```
///
/// The relative terms are the fast (shape) dynamics, scaled by `1/ε` and `1/ε²` like
/// the boundary layer (5.89); the tracking terms are slow. At consensus every agent
/// obeys `Mᵢ ë + (Cᵢ + k₃Mᵢ) ė + k₄Mᵢ e = 0`, `e = xᵢ − R_r`: the `K₁Cᵢ Ṙ_r` and
/// `MᵢR̈_r` terms make an accelerating reference trackable without lag (`K₁ = 1`
/// cancels the Coriolis-and-damping force of the reference velocity; the thesis leaves
/// `K₁` unnamed).
///
/// # Information
/// Agent `i` needs its neighbours' `(xⱼ, ẋⱼ)` (which each agent broadcasts), its own
/// inertia, and the reference `R_r(t)` with its two derivatives: the one piece of
/// information that is not local, shared by every agent (a broadcast trajectory).
/// Unlike (5.65) it needs no centre estimate. The graph must be balanced (undirected
/// here) for the relative terms to cancel in the centre's dynamics (5.83).
///
/// # Misprints
/// (5.77) writes `(k₁/ε)((L + C) ⊗ I)Ẋ`, but `C` enters with the plant's own `Ẋ`, not
/// scaled by `k₁/ε`; (5.83) and (5.87) use `k₁` for the `K₁` of (5.76). The slow block
/// of (5.87)–(5.88) prints `[0 1; k₄  k₃ + …]`, whose lower row must be negated,
/// `[0 1; −k₄  −k₃ − …]` (as written it is unstable for positive gains; (5.85) has the
/// right signs), and likewise the lower blocks of the `ζ` matrix of (5.87), which (5.89)
/// then prints with the right sign.
///
/// # Examples
/// ```
/// use formation_consensus::formation::Reference;
/// use formation_consensus::formation::balanced::{BalancedFormation, BalancedGains};
/// use formation_consensus::formation::lagrangian::ConstantInertia;
/// use formation_law::{AgentLaw, Neighbor};
/// use nalgebra::Vector3;
/// let gains = BalancedGains::try_new(1.0, 1.0, 0.3, 0.3, 0.1)?;
/// let law = BalancedFormation::try_new(gains, ConstantInertia::try_new(1.0, 0.0)?, Vector3::x())?;
/// let own = (Vector3::x(), Vector3::zeros());
/// // The neighbour sits at the same formation coordinate x = 0: only tracking acts.
/// let heard = [Neighbor { weight: 1.0, message: law.broadcast(&own, &()) }];
/// let f = law.output(0.0, &own, &Reference::default(), &(), &heard).command;
/// assert!(f.norm() < 1e-12);
/// # Ok::<(), formation_consensus::formation::FormationError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalancedFormation<T, I> {
    gains: BalancedGains<T>,
    model: I,
    offset: Vector3<T>,
}

impl<T: Real, I: InertiaModel<T>> BalancedFormation<T, I> {
    /// The law of the agent with inertia `model` and offset `dᵢ` \[m\].
    ///
    /// # Errors
    /// [`FormationError::NotFinite`] for a non-finite offset.
    pub fn try_new(
        gains: BalancedGains<T>,
        model: I,
        offset: Vector3<T>,
    ) -> Result<Self, FormationError> {
        Ok(Self {
            gains,
            model,
            offset: finite_vector("offset", offset)?,
        })
    }

    /// The agent's offset `dᵢ` \[m\].
    pub fn offset(&self) -> &Vector3<T> {
        &self.offset
    }

    /// The gains.
    pub fn gains(&self) -> &BalancedGains<T> {
        &self.gains
    }
}

impl<T: Real, I: InertiaModel<T>> AgentLaw<T> for BalancedFormation<T, I> {
    type State = LagrangianState<T>;
    type Input = Reference<T>;
    type Estimate = ();
    /// `(xᵢ, ẋᵢ) = (rᵢ − dᵢ, ṙᵢ)`.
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
        let g = &self.gains;
        let x = r - self.offset;
        let (mut rel, mut rel_rate) = (Vector3::zeros(), Vector3::zeros());
        for n in neighbours {
            rel += (x - n.message.0) * n.weight;
            rel_rate += (v - n.message.1) * n.weight;
        }
        let eps = g.epsilon;
        let tracking = (v - reference.velocity) * g.k3 + (x - reference.position) * g.k4
            - reference.acceleration;
        let b = self.model.mass(r) * tracking - self.model.coriolis(r, v) * reference.velocity;
        Output {
            command: -(rel_rate * (g.k1 / eps)) - rel * (g.k2 / (eps * eps)) - b,
            estimate_rate: (),
        }
    }

    #[inline]
    fn broadcast(&self, (r, v): &LagrangianState<T>, _estimate: &()) -> LagrangianState<T> {
        (r - self.offset, *v)
    }
}
