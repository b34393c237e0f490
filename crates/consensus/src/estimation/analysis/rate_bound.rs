//! The guaranteed convergence rate of the normalized consensus estimator, Theorem 4.1
//! and Section 4.2.4: `V(t + T₀) ≤ (1 − γ₁) V(t)` for every `t`, with `γ₁` from the
//! collective excitation levels, the gains and the graph.
//!
//! # The bound, re-derived
//! For (4.19) with `V = ½ Σᵢ η̃ᵢᵀΓ⁻¹η̃ᵢ`, `‖φᵢ‖ ≤ β`, `1 ≤ mᵢ² ≤ m'`, the collective PE
//! condition (4.22) with `α₀, β₀, T₀`, the Laplacian's `λ₂ > 0` and `λₙ`, and
//! `g = λ_max(Γ)²`, integrating `−V̇ = I₁ + I₂` (the excitation and the consensus
//! parts of (4.21)) over `[t, t + T₀]` and following (4.25)–(4.56) gives
//! ```text
//! (m' + gβ⁴T₀²) I₁ + gβ²λₙT₀² I₂ ≥ ½ A,            A ≥ A₁(x) ‖η̃‖²
//! gλₙβ²T₀² I₁ + (1 + gλₙ²T₀²) I₂ ≥ ½ T₀ q₀,         q₀ ≥ λ₂(1 − x²) ‖η̃‖²
//! A₁(x) = α₀T₀x²/n − 2√n β₀T₀ x √(1 − x²)                                  (4.34)
//! ```
//! so that, with `D₁ = m' + gβ⁴T₀²`, `D₂ = 1 + gλₙ²T₀²` and
//! ```text
//! Δ = gλₙβ²T₀² · max(1/D₁, 1/D₂)                                            (4.57)
//! ```
//! `V(t) − V(t + T₀) = I₁ + I₂ ≥ [A₁⁺/(2D₁) + T₀λ₂(1 − x²)/(2D₂)] ‖η̃‖² / (1 + Δ)`,
//! and with `‖η̃‖² ≥ 2λ_min(Γ) V`:
//! ```text
//! γ'₁(x) = λ_min(Γ)/(1 + Δ) · [A₁⁺(x)/D₁ + T₀λ₂(1 − x²)/D₂]                (4.58)–(4.60)
//! γ₁(x)  = λ_min(Γ) γ₂(x) γ₃ ≤ γ'₁(x)                                      (4.61)
//! γ₂(x)  = max(A₁(x), λ₂(1 − x²)),   γ₃ = min(1/((1 + Δ)D₁), T₀/((1 + Δ)D₂))
//! ```
//! The state's `x` is not known in advance, so the guarantee is the worst case over
//! `x ∈ [0, 1]` ([`RateBound::contraction`]).

use super::curves::{MaxForm, SumForm, Worst};
use super::error::BoundError;
use super::excitation::Excitation;
use super::spectrum::laplacian_extremes;
use crate::estimation::{ConsensusEstimator, NormalizedConsensus};
use crate::graph::Graph;

/// What the rate bound of Theorem 4.1 depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateBoundInputs {
    /// The number of agents `n ≥ 1`.
    pub agents: usize,
    /// The window `T₀ > 0` \[s\].
    pub window: f64,
    /// `α₀ ≥ 0` of (4.22).
    pub alpha0: f64,
    /// `β₀ ≥ α₀` of (4.22).
    pub beta0: f64,
    /// `β > 0`: `‖φᵢ(t)‖ ≤ β` for every agent and time.
    pub regressor_bound: f64,
    /// `m' ≥ 1`: `mᵢ² ≤ m'`.
    pub normalization_bound: f64,
    /// `λ_min(Γ) > 0`.
    pub gain_min: f64,
    /// `λ_max(Γ) ≥ λ_min(Γ)`.
    pub gain_max: f64,
    /// The algebraic connectivity `λ₂ > 0`.
    pub lambda2: f64,
    /// The largest Laplacian eigenvalue `λₙ ≥ λ₂`.
    pub lambda_max: f64,
}

/// The guaranteed contraction of Theorem 4.1, re-derived (see the module docs).
///
/// # Examples
/// ```
/// use formation_consensus::estimation::analysis::{RateBound, RateBoundInputs};
/// let bound = RateBound::try_new(RateBoundInputs {
///     agents: 4, window: 1.0, alpha0: 0.5, beta0: 2.0, regressor_bound: 1.0,
///     normalization_bound: 1.0, gain_min: 1.0, gain_max: 1.0, lambda2: 2.0, lambda_max: 4.0,
/// })?;
/// let gamma = bound.contraction();
/// assert!(gamma > 0.0 && gamma < 1.0);
/// assert!(bound.gamma1(bound.max_form().worst().x) <= gamma);
/// # Ok::<(), formation_consensus::estimation::analysis::BoundError>(())
/// ```
///
/// # Misprints
/// * (4.58)–(4.61) divide by `Δ` where the step from (4.56) gives `1 + Δ`:
///   `V(t+T₀) − V(t) ≤ −(…)‖η̃‖² + Δ (V(t) − V(t + T₀))`. With `1/Δ` the promised
///   contraction grows without bound as `T₀ → 0` (and exceeds 1, impossible for
///   `V ≥ 0`); simulated networks contract less than the printed bound promises
///   (a test shows one).
/// * (4.35), (4.39), (4.42), (4.53)–(4.56) drop the `Γ` that (4.19) puts in front of
///   the consensus term: every `λₙ`-term of `Δ`, `D₂` carries `λ_max(Γ)²`.
/// * (4.57) has `m'²` in its first entry and no `β²` in its second; re-derived above.
/// * The other constants of the print (the extra halves, `2β²T₀²λₙ` in (4.42), the
///   factor 2 of `‖η̃‖² ≥ 2λ_min(Γ)V`) are only conservative; the bound above keeps
///   the sharper ones. The cross term `2√n β₀T₀x√(1 − x²)` is the print's (valid;
///   `2β₀T₀x√(1 − x²)` would also hold).
/// * (4.61) writes `V(t + T₀) − V(t) = −γ₁V(t)` for `≤`, and Theorem 4.1 cites (4.14)
///   where its proof is for (4.19) (of which (4.14) is the case `Γ = I`, `m = 1`,
///   regressors `√γ φᵢ`); it is the error `η̃`, not `η̂`, that converges to 0.
/// * (4.68) is the crossing with `b` the `x²` coefficient of the excitation term
///   (`b + a` in the notation of (4.62)): see [`MaxForm`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateBound {
    p: RateBoundInputs,
    delta: f64,
    d1: f64,
    d2: f64,
}

fn positive(name: &'static str, value: f64) -> Result<f64, BoundError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(BoundError::NotPositive { name, value })
    }
}

fn at_least(name: &'static str, value: f64, bound: f64) -> Result<f64, BoundError> {
    if value.is_finite() && value >= bound {
        Ok(value)
    } else {
        Err(BoundError::BelowBound { name, value, bound })
    }
}

impl RateBound {
    /// The bound for the given inputs.
    ///
    /// # Errors
    /// [`BoundError::Disconnected`] for `λ₂ ≤ 0`; [`BoundError::NotPositive`] or
    /// [`BoundError::BelowBound`] naming the first inconsistent input.
    pub fn try_new(p: RateBoundInputs) -> Result<Self, BoundError> {
        if p.agents == 0 {
            return Err(BoundError::NotPositive {
                name: "agents",
                value: 0.0,
            });
        }
        if !(p.lambda2.is_finite() && p.lambda2 > 0.0) {
            return Err(BoundError::Disconnected { lambda2: p.lambda2 });
        }
        let t = positive("window", p.window)?;
        at_least("alpha0", p.alpha0, 0.0)?;
        at_least("beta0", p.beta0, p.alpha0)?;
        let beta = positive("regressor_bound", p.regressor_bound)?;
        let m = at_least("normalization_bound", p.normalization_bound, 1.0)?;
        positive("gain_min", p.gain_min)?;
        let gmax = at_least("gain_max", p.gain_max, p.gain_min)?;
        let ln = at_least("lambda_max", p.lambda_max, p.lambda2)?;
        let g = gmax * gmax;
        let t2 = t * t;
        let d1 = m + g * beta.powi(4) * t2;
        let d2 = 1.0 + g * ln * ln * t2;
        let delta = g * ln * beta * beta * t2 * (1.0 / d1).max(1.0 / d2);
        Ok(Self { p, delta, d1, d2 })
    }

    /// The bound for the normalized estimator `law` (4.19) on `graph`, with the
    /// measured collective excitation and the regressor bound `β` (`m' = 1 + κβ²`).
    ///
    /// # Errors
    /// [`BoundError::Disconnected`] for a disconnected graph (naming its `λ₂`), and
    /// as [`RateBound::try_new`].
    pub fn for_normalized<const P: usize>(
        graph: &Graph,
        excitation: &Excitation,
        regressor_bound: f64,
        law: &NormalizedConsensus<f64, P>,
    ) -> Result<Self, BoundError> {
        let lap = laplacian_extremes(graph).map_err(|_| BoundError::NotPositive {
            name: "agents",
            value: 0.0,
        })?;
        let gamma = nalgebra::DMatrix::from_column_slice(P, P, law.gain().as_slice());
        let eig = gamma.symmetric_eigenvalues();
        Self::try_new(RateBoundInputs {
            agents: graph.len(),
            window: excitation.window,
            alpha0: excitation.alpha0,
            beta0: excitation.beta0,
            regressor_bound,
            normalization_bound: law.normalization_bound(regressor_bound),
            gain_min: eig.min(),
            gain_max: eig.max(),
            lambda2: lap.lambda2,
            lambda_max: lap.lambda_max,
        })
    }

    /// The bound for the consensus estimator `law` (4.14) on `graph`: (4.19) with
    /// `Γ = I`, `m = 1` and the regressors `√γ φᵢ` (so `α₀, β₀` scale by `γ` and `β`
    /// by `√γ`). `excitation` and `β` are those of the unscaled `φᵢ`.
    ///
    /// # Errors
    /// As [`RateBound::for_normalized`].
    pub fn for_consensus<const P: usize>(
        graph: &Graph,
        excitation: &Excitation,
        regressor_bound: f64,
        law: &ConsensusEstimator<f64, P>,
    ) -> Result<Self, BoundError> {
        let lap = laplacian_extremes(graph).map_err(|_| BoundError::NotPositive {
            name: "agents",
            value: 0.0,
        })?;
        let gamma = law.gain();
        Self::try_new(RateBoundInputs {
            agents: graph.len(),
            window: excitation.window,
            alpha0: excitation.alpha0 * gamma,
            beta0: excitation.beta0 * gamma,
            regressor_bound: regressor_bound * gamma.sqrt(),
            normalization_bound: 1.0,
            gain_min: 1.0,
            gain_max: 1.0,
            lambda2: lap.lambda2,
            lambda_max: lap.lambda_max,
        })
    }

    /// The inputs.
    pub fn inputs(&self) -> &RateBoundInputs {
        &self.p
    }

    /// `Δ` (4.57), re-derived.
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// `A₁(x) = α₀T₀x²/n − 2√n β₀T₀ x √(1 − x²)` (4.34), the excitation term.
    pub fn excitation_term(&self, x: f64) -> f64 {
        let n = super::count(self.p.agents);
        let u = (x * x).min(1.0);
        let t = self.p.window;
        self.p.alpha0 * t * u / n - 2.0 * n.sqrt() * self.p.beta0 * t * (u * (1.0 - u)).sqrt()
    }

    /// `γ₂(x) = max(A₁(x), λ₂(1 − x²))` (4.61), (4.67).
    pub fn gamma2(&self, x: f64) -> f64 {
        let u = (x * x).min(1.0);
        self.excitation_term(x).max(self.p.lambda2 * (1.0 - u))
    }

    /// `γ₃ = min(1/((1 + Δ)D₁), T₀/((1 + Δ)D₂))` (4.61), re-derived.
    pub fn gamma3(&self) -> f64 {
        let k = 1.0 + self.delta;
        (1.0 / (k * self.d1)).min(self.p.window / (k * self.d2))
    }

    /// `γ₁(x) = λ_min(Γ) γ₂(x) γ₃` (4.61).
    pub fn gamma1(&self, x: f64) -> f64 {
        self.p.gain_min * self.gamma2(x) * self.gamma3()
    }

    /// `γ'₁(x)` (4.58)–(4.60) with the excitation term clipped at 0: the contraction
    /// of `V` over one window when the consensus measure is `x`.
    pub fn sum_bound(&self, x: f64) -> f64 {
        let k = self.p.gain_min / (1.0 + self.delta);
        let u = (x * x).min(1.0);
        k * (self.excitation_term(x).max(0.0) / self.d1
            + self.p.window * self.p.lambda2 * (1.0 - u) / self.d2)
    }

    /// `γ'₁` unclipped, as `a + bx² − c|x|√(1 − x²)` (4.62).
    pub fn sum_form(&self) -> SumForm {
        let n = super::count(self.p.agents);
        let k = self.p.gain_min / (1.0 + self.delta);
        let (k1, k2) = (k / self.d1, k * self.p.window / self.d2);
        let a = k2 * self.p.lambda2;
        SumForm {
            a,
            b: k1 * self.p.alpha0 * self.p.window / n - a,
            c: 2.0 * n.sqrt() * self.p.beta0 * self.p.window * k1,
        }
    }

    /// `γ₁(x)` as `max(a(1 − x²), bx² − c|x|√(1 − x²))`.
    pub fn max_form(&self) -> MaxForm {
        let n = super::count(self.p.agents);
        let k = self.p.gain_min * self.gamma3();
        MaxForm {
            a: k * self.p.lambda2,
            b: k * self.p.alpha0 * self.p.window / n,
            c: k * 2.0 * n.sqrt() * self.p.beta0 * self.p.window,
        }
    }

    /// The worst case of [`RateBound::sum_bound`] over `x ∈ [0, 1]`.
    ///
    /// Below `x₀`, where `A₁(x₀) = 0`, the bound is the decreasing consensus term; above
    /// it, the sum form (convex in `x²`): the minimum is at its critical point (4.63)
    /// clamped to `[x₀, 1]`.
    pub fn worst(&self) -> Worst {
        let n = super::count(self.p.agents);
        let (a0, b0) = (self.p.alpha0, self.p.beta0);
        let cross = 4.0 * n.powi(3) * b0 * b0;
        let u0 = if a0 > 0.0 {
            cross / (a0 * a0 + cross)
        } else {
            1.0
        };
        let u_star = self.sum_form().worst().x.powi(2);
        [u_star.clamp(u0, 1.0), u0, 1.0]
            .into_iter()
            .map(|u| {
                let x = u.sqrt();
                Worst {
                    x,
                    value: self.sum_bound(x),
                }
            })
            .fold(
                Worst {
                    x: 1.0,
                    value: f64::INFINITY,
                },
                |m, w| if w.value < m.value { w } else { m },
            )
    }

    /// The guaranteed contraction `γ`: `V(t + T₀) ≤ (1 − γ) V(t)` for every `t`.
    pub fn contraction(&self) -> f64 {
        self.worst().value
    }

    /// The guaranteed exponential rate of `V` \[1/s\]: `V(t) ≤ V(0) e^{−rt}` up to one
    /// window, `r = −ln(1 − γ)/T₀`.
    pub fn lyapunov_rate(&self) -> f64 {
        -(-self.contraction()).ln_1p() / self.p.window
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // a minimum is compared with its own evaluation
mod tests {
    use super::*;

    fn inputs() -> RateBoundInputs {
        RateBoundInputs {
            agents: 4,
            window: 1.0,
            alpha0: 0.5,
            beta0: 2.0,
            regressor_bound: 1.0,
            normalization_bound: 1.0,
            gain_min: 1.0,
            gain_max: 1.0,
            lambda2: 2.0,
            lambda_max: 4.0,
        }
    }

    #[test]
    fn a_disconnected_graph_and_inconsistent_inputs_are_refused_naming_the_value() {
        let e = RateBound::try_new(RateBoundInputs {
            lambda2: 0.0,
            ..inputs()
        })
        .unwrap_err();
        assert_eq!(e, BoundError::Disconnected { lambda2: 0.0 });
        assert!(e.to_string().contains("disconnected"), "{e}");
        let e = RateBound::try_new(RateBoundInputs {
            beta0: 0.1,
            ..inputs()
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "beta0 = 0.1, expected a finite value ≥ 0.5");
        let e = RateBound::try_new(RateBoundInputs {
            normalization_bound: 0.5,
            ..inputs()
        })
        .unwrap_err();
        assert!(matches!(
            e,
            BoundError::BelowBound {
                name: "normalization_bound",
                ..
            }
        ));
        let split = Graph::from_edges(4, &[(0, 1, 1.0), (2, 3, 1.0)]);
        let exc = Excitation {
            alpha0: 1.0,
            beta0: 1.0,
            window: 1.0,
        };
        let law = ConsensusEstimator::try_new(1.0).unwrap();
        assert!(matches!(
            RateBound::for_consensus::<2>(&split, &exc, 1.0, &law).unwrap_err(),
            BoundError::Disconnected { .. }
        ));
    }

    #[test]
    fn the_worst_case_is_the_minimum_over_x_and_bounds_the_product_form() {
        for alpha0 in [0.0, 0.1, 0.5, 3.0] {
            for window in [0.05, 1.0, 10.0] {
                let b = RateBound::try_new(RateBoundInputs {
                    alpha0,
                    beta0: alpha0.max(2.0),
                    window,
                    ..inputs()
                })
                .unwrap();
                let w = b.worst();
                let grid = (0..=20_000)
                    .map(|k| b.sum_bound(f64::from(k) / 20_000.0))
                    .fold(f64::INFINITY, f64::min);
                // a minimum: below every grid point, attained at w.x
                assert!(w.value <= grid * (1.0 + 1e-12), "{w:?} vs {grid}");
                assert_eq!(w.value, b.sum_bound(w.x));
                for dx in [-1e-7, 1e-7] {
                    assert!(b.sum_bound((w.x + dx).min(1.0)) >= w.value * (1.0 - 1e-12));
                }
                for k in 0..=100 {
                    let x = f64::from(k) / 100.0;
                    assert!(b.gamma1(x) <= b.sum_bound(x) * (1.0 + 1e-12));
                }
                // without excitation agreeing errors (x = 1) never decay
                assert_eq!(w.value > 0.0, alpha0 > 0.0, "{w:?}");
                assert!(w.value < 1.0, "{w:?}");
            }
        }
    }

    #[test]
    fn the_guaranteed_contraction_never_exceeds_one_for_consistent_inputs() {
        // With α₀ ≤ β₀ ≤ nβ², each term is at most ½ (u/(1 + u²) ≤ ½).
        for window in [1e-3, 0.1, 1.0, 100.0] {
            for beta in [0.1, 1.0, 10.0] {
                let n = 4.0;
                let b = RateBound::try_new(RateBoundInputs {
                    window,
                    alpha0: n * beta * beta,
                    beta0: n * beta * beta,
                    regressor_bound: beta,
                    ..inputs()
                })
                .unwrap();
                for k in 0..=100 {
                    assert!(b.sum_bound(f64::from(k) / 100.0) <= 1.0);
                }
            }
        }
    }
}
