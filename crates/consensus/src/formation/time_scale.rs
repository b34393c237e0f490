//! The admissible time-scale ratio `ε` of the two-time-scale formation (5.53)–(5.62).

use formation_law::Real;

use super::{FormationError, positive, to_f64};

/// The interconnection bounds of a singularly perturbed system
/// `ẋ = f(x, z)`, `εż = g(x, z) + ε h(x, z)` with the composite Lyapunov function
/// `ν = (1 − d)V₂ + dV₁` (5.61) (Khalil, *Nonlinear Systems*, Thm. 11.3):
///
/// ```text
/// V̇₂ ≤ −α₁‖x‖² + β₁‖x‖‖z‖        (slow: reduced system and its coupling (5.57)–(5.59))
/// V̇₁ ≤ −(α₂/ε)‖z‖² + β₂‖x‖‖z‖ + γ‖z‖²   (fast: boundary layer and its perturbation (5.60))
/// ```
///
/// For the two-agent formation, [`SingularPerturbation::two_agent`] maps the thesis's
/// quantities onto these.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularPerturbation<T> {
    /// `α₁ > 0`, the slow decay.
    pub alpha1: T,
    /// `α₂ > 0`, the boundary layer's decay (on the fast time).
    pub alpha2: T,
    /// `β₁ ≥ 0`, the slow subsystem's coupling to the fast state.
    pub beta1: T,
    /// `β₂ ≥ 0`, the fast subsystem's coupling to the slow state.
    pub beta2: T,
    /// `γ ≥ 0`, the fast subsystem's own slow-time perturbation.
    pub gamma: T,
}

impl<T: Real> SingularPerturbation<T> {
    /// The bounds of the two-agent formation (5.51)–(5.60): with `λ_W1 = λ_min(W₁)`
    /// (boundary layer (5.51)), `λ_W2 = λ_min(W₂)` (reduced system (5.54)),
    /// `γ₁ = C/M̲` (5.56), `λ_P = λ_max(P)`, and the region `‖X_R2‖ ≤ l₁`,
    /// `‖Ṙ_r‖ ≤ V̄_r`:
    ///
    /// ```text
    /// α₁ = λ_W2 − 2γ₁λ_P(l₁ + V̄_r),  β₁ = γ₁λ_P(l₁ + V̄_r),  α₂ = λ_W1,
    /// β₂ = γ = l₁ + V̄_r
    /// ```
    ///
    /// # Errors
    /// [`FormationError::NotPositive`] for a non-positive eigenvalue or bound,
    /// [`FormationError::NoTimeScale`] when `α₁ ≤ 0` (the reduced system's decay does
    /// not dominate its Coriolis coupling in the region: no `ε` works).
    pub fn two_agent(
        lambda_w1: T,
        lambda_w2: T,
        gamma1: T,
        lambda_p: T,
        l1: T,
        v_r: T,
    ) -> Result<Self, FormationError> {
        positive("lambda_w1", lambda_w1)?;
        positive("lambda_w2", lambda_w2)?;
        positive("lambda_p", lambda_p)?;
        positive("l1", l1)?;
        super::non_negative("gamma1", gamma1)?;
        super::non_negative("v_r", v_r)?;
        let reach = l1 + v_r;
        let two = T::lit(2.0);
        let alpha1 = lambda_w2 - two * gamma1 * lambda_p * reach;
        if !(alpha1.is_finite() && alpha1 > T::zero()) {
            return Err(FormationError::NoTimeScale {
                value: to_f64(alpha1),
            });
        }
        Ok(Self {
            alpha1,
            alpha2: lambda_w1,
            beta1: gamma1 * lambda_p * reach,
            beta2: reach,
            gamma: reach,
        })
    }

    /// The largest `ε` for which `ν̇ ≤ −zᵀW₃z` with `W₃ ≻ 0`, for the weight
    /// `d ∈ (0, 1)`:
    ///
    /// ```text
    /// W₃ = ⎡ (1 − d)α₁                     −½((1 − d)β₁ + dβ₂) ⎤
    ///      ⎣ −½((1 − d)β₁ + dβ₂)            d(α₂/ε − γ)        ⎦
    ///
    /// ε* = α₁α₂ / ( α₁γ + ((1 − d)β₁ + dβ₂)² / (4d(1 − d)) )              (5.62)
    /// ```
    ///
    /// # Misprints
    /// (5.62) prints the last term over `4(1 − d)`; `det W₃ > 0` needs `4d(1 − d)`. The
    /// printed `W₃` has `(d/ε)λ_min(W₁) − ε(l₁ + V̄_r)` in its lower corner, but the
    /// perturbation `h` of the fast equation enters `V̇₁` without the factor `ε` ((5.60)
    /// bounds `ε ∂V₁/∂X_E · h`, and `Ẋ_E` carries `h` unscaled): it is
    /// `d(λ_min(W₁)/ε − (l₁ + V̄_r))`, which is what the printed (5.62) follows.
    ///
    /// # Errors
    /// [`FormationError::NoTimeScale`] for `d ∉ (0, 1)` or `α₁, α₂ ≤ 0`.
    pub fn epsilon_bound(&self, d: T) -> Result<T, FormationError> {
        if !(d > T::zero() && d < T::one()) {
            return Err(FormationError::NoTimeScale { value: to_f64(d) });
        }
        if !(self.alpha1 > T::zero() && self.alpha2 > T::zero()) {
            return Err(FormationError::NoTimeScale {
                value: to_f64(self.alpha1.min(self.alpha2)),
            });
        }
        let one = T::one();
        let mix = (one - d) * self.beta1 + d * self.beta2;
        let denom = self.alpha1 * self.gamma + mix * mix / (T::lit(4.0) * d * (one - d));
        Ok(if denom > T::zero() {
            self.alpha1 * self.alpha2 / denom
        } else {
            T::max_value().unwrap_or_else(T::one)
        })
    }

    /// The best bound over `d`: at `d* = β₁/(β₁ + β₂)` the coupling term is smallest,
    /// `ε* = α₁α₂/(α₁γ + β₁β₂)` (Khalil's `ε*`).
    ///
    /// # Errors
    /// As [`SingularPerturbation::epsilon_bound`].
    pub fn best_epsilon_bound(&self) -> Result<(T, T), FormationError> {
        let sum = self.beta1 + self.beta2;
        let d = if sum > T::zero() {
            self.beta1 / sum
        } else {
            T::lit(0.5)
        };
        let d = d.max(T::lit(1e-6)).min(T::one() - T::lit(1e-6));
        Ok((d, self.epsilon_bound(d)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `W₃ ≻ 0` at `(ε, d)`.
    fn w3_positive(s: &SingularPerturbation<f64>, eps: f64, d: f64) -> bool {
        let mix = (1.0 - d) * s.beta1 + d * s.beta2;
        let a = (1.0 - d) * s.alpha1;
        let c = d * (s.alpha2 / eps - s.gamma);
        a > 0.0 && c > 0.0 && a * c > 0.25 * mix * mix
    }

    #[test]
    fn the_bound_is_exactly_where_w3_stops_being_positive() {
        let s = SingularPerturbation::<f64>::two_agent(0.8, 2.0, 0.1, 3.0, 1.0, 0.5).unwrap();
        for d in [0.1, 0.3, 0.5, 0.9] {
            let eps = s.epsilon_bound(d).unwrap();
            assert!(w3_positive(&s, eps * 0.999, d), "d = {d}");
            assert!(!w3_positive(&s, eps * 1.001, d), "d = {d}");
        }
        // The printed 4(1 − d) instead of 4d(1 − d) overshoots the true bound.
        let d = 0.3;
        let mix = (1.0 - d) * s.beta1 + d * s.beta2;
        let printed = s.alpha1 * s.alpha2 / (s.alpha1 * s.gamma + mix * mix / (4.0 * (1.0 - d)));
        assert!(printed > s.epsilon_bound(d).unwrap() && !w3_positive(&s, printed * 0.999, d));
    }

    #[test]
    fn the_best_weight_gives_khalils_bound() {
        let s = SingularPerturbation::<f64>::two_agent(0.8, 2.0, 0.1, 3.0, 1.0, 0.5).unwrap();
        let (d, eps) = s.best_epsilon_bound().unwrap();
        let khalil = s.alpha1 * s.alpha2 / (s.alpha1 * s.gamma + s.beta1 * s.beta2);
        assert!((eps - khalil).abs() < 1e-12 * khalil);
        for other in [0.05, 0.2, 0.5, 0.8] {
            assert!(
                s.epsilon_bound(other).unwrap() <= eps * (1.0 + 1e-12),
                "d = {other} vs {d}"
            );
        }
    }

    #[test]
    fn a_coriolis_coupling_that_beats_the_slow_decay_has_no_time_scale() {
        assert!(matches!(
            SingularPerturbation::<f64>::two_agent(0.8, 1.0, 1.0, 3.0, 1.0, 0.5),
            Err(FormationError::NoTimeScale { .. })
        ));
        let s = SingularPerturbation::two_agent(0.8, 2.0, 0.1, 3.0, 1.0, 0.5_f32).unwrap();
        assert!(s.epsilon_bound(1.0).is_err());
    }
}
