//! How an agent uses the neighbours' messages between two exchanges.
//!
//! The simulator delivers each neighbour's message of the last exchange, sent at
//! `tₛ`, and holds it over the step (see [`crate::kinds::vehicle`]). Under (5.76) a held
//! position lags the neighbour by `ẋⱼ (t − tₛ)`, on average `‖ẋ‖ h/2` over a step `h`,
//! and the stiff relative term `(k₂/ε²) Σⱼ aᵢⱼ (xᵢ − xⱼ)` turns that lag into a force
//! of about `(k₂/ε²) dᵢ ‖ẋ‖ h/2` against the motion (`dᵢ = Σⱼ aᵢⱼ`). On a regular graph
//! every agent feels the same force, so the shape is still formed exactly, but the
//! centre trails a moving reference by about `(k₂/ε²) d ‖Ṙ_r‖ h / (2 m k₄)` — 3.4 m for
//! Fig. 5.2 at `h = 5` ms and `‖Ṙ_r‖ ≈ 1` m/s. The continuous-time analysis of the
//! thesis has no such term. A first-order hold predicts the neighbour's position from
//! its broadcast velocity, `xⱼ(tₛ) + ẋⱼ(tₛ)(t − tₛ)`; what is left is the lag of the
//! held velocity in the damping term, about `(k₁/ε) d ‖R̈_r‖ h / (2 m k₄)` behind an
//! accelerating reference (3 cm for Fig. 5.2).

use formation_consensus::formation::Reference;
use formation_consensus::formation::lagrangian::LagrangianState;
use formation_law::{AgentLaw, Neighbor, Output};
use formation_so3::nalgebra::Vector3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The hold of the neighbours' messages (`law.hold`).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, JsonSchema, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Hold {
    /// The message as sent, held constant (the simulator's exchange).
    #[default]
    ZeroOrder,
    /// The position extrapolated by the broadcast velocity since it was sent.
    FirstOrder,
}

/// A neighbour's message and the time it was sent \[s\].
pub type Timed = (LagrangianState<f64>, f64);

/// The most neighbours predicted without a heap allocation.
const INLINE: usize = 16;

/// A formation law `L` with its neighbours' messages held by `hold`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Held<L> {
    /// The law.
    pub law: L,
    /// The hold.
    pub hold: Hold,
}

impl<L> Held<L> {
    fn predicted(&self, t: f64, n: &Neighbor<f64, Timed>) -> Neighbor<f64, LagrangianState<f64>> {
        let ((x, v), sent) = n.message;
        let x = match self.hold {
            Hold::ZeroOrder => x,
            Hold::FirstOrder => x + v * (t - sent),
        };
        Neighbor {
            weight: n.weight,
            message: (x, v),
        }
    }
}

impl<L> AgentLaw<f64> for Held<L>
where
    L: AgentLaw<
            f64,
            State = LagrangianState<f64>,
            Input = Reference<f64>,
            Estimate = (),
            Message = LagrangianState<f64>,
            Command = Vector3<f64>,
        >,
{
    type State = LagrangianState<f64>;
    type Input = Reference<f64>;
    type Estimate = ();
    type Message = Timed;
    type Command = Vector3<f64>;

    #[inline]
    fn output(
        &self,
        t: f64,
        own: &LagrangianState<f64>,
        input: &Reference<f64>,
        estimate: &(),
        neighbours: &[Neighbor<f64, Timed>],
    ) -> Output<Vector3<f64>, ()> {
        if neighbours.len() <= INLINE {
            let mut heard = [Neighbor::default(); INLINE];
            for (slot, n) in heard.iter_mut().zip(neighbours) {
                *slot = self.predicted(t, n);
            }
            let heard = heard.get(..neighbours.len()).unwrap_or(&[]);
            return self.law.output(t, own, input, estimate, heard);
        }
        let heard: Vec<_> = neighbours.iter().map(|n| self.predicted(t, n)).collect();
        self.law.output(t, own, input, estimate, &heard)
    }

    /// The law's message; the simulator stamps the time it is sent.
    #[inline]
    fn broadcast(&self, own: &LagrangianState<f64>, estimate: &()) -> Timed {
        (self.law.broadcast(own, estimate), 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use formation_consensus::formation::balanced::{BalancedFormation, BalancedGains};
    use formation_consensus::formation::lagrangian::ConstantInertia;

    #[test]
    fn the_first_order_hold_sees_a_moving_neighbour_where_it_is() {
        let gains = BalancedGains::try_new(1.0, 1.0, 0.3, 0.3, 0.1).unwrap();
        let law = BalancedFormation::try_new(
            gains,
            ConstantInertia::try_new(1.0, 0.0).unwrap(),
            Vector3::zeros(),
        )
        .unwrap();
        // Both agents move at 1 m/s along x, side by side at t = 0.5 s; the neighbour's
        // message was sent at t = 0.
        let v = Vector3::x();
        let own = (v * 0.5, v);
        let sent = Neighbor {
            weight: 1.0,
            message: ((Vector3::zeros(), v), 0.0),
        };
        let r = Reference {
            position: v * 0.5,
            velocity: v,
            acceleration: Vector3::zeros(),
        };
        let first = Held {
            law,
            hold: Hold::FirstOrder,
        };
        let zero = Held {
            law,
            hold: Hold::ZeroOrder,
        };
        assert!(first.output(0.5, &own, &r, &(), &[sent]).command.norm() < 1e-12);
        // Held, the neighbour seems 0.5 m behind: (k₂/ε²) · 0.5 = 50 N backwards.
        let f = zero.output(0.5, &own, &r, &(), &[sent]).command;
        assert!((f + v * 50.0).norm() < 1e-9, "{f}");
        let many = vec![sent; 40];
        let f = first.output(0.5, &own, &r, &(), &many).command;
        assert!(f.norm() < 1e-9, "{f}");
    }
}
