//! A slowly drifting source, (4.78)–(4.82): the consensus estimator (4.14) tracks it
//! with an error of the order of the drift rate.
//!
//! The agents measure the isotropic field `fᵢ = ‖θᵢ − θ*(t)‖² + c₁` (4.78) with
//! `‖θ̇*‖ ≤ ε` \[m/s\], `‖θ*‖ ≤ δ` and `‖θᵢ‖ ≤ M` \[m\]. With the parameters
//! `η = θ*` ([`Isotropic`]), the regressor `ψ = −2θᵢ` and the signal `gᵢ = fᵢ − ‖θᵢ‖²`,
//! ```text
//! d/dt gᵢ = ψ̇ᵢᵀθ* + αᵢ,    αᵢ = −2 (θᵢ − θ*)ᵀ θ̇*,   |αᵢ| ≤ 2(δ + M) ε          (4.79)–(4.80)
//! ```
//! Through the filters (started at the first sample) the regression residual
//! `dᵢ = zᵢ − φᵢᵀθ*` obeys `ḋᵢ = −a dᵢ + 2(θ* − θ̄ᵢ)ᵀθ̇*` (`θ̄ᵢ` the low-passed
//! position), so `|dᵢ| ≤ 2(δ + M) ε / a` ([`drift_residual_bound`]). The estimator
//! (4.14) run on it — [`DriftingSource`] — has the error `η̃ᵢ = η̂ᵢ − θ*` with
//! ```text
//! η̃̇ᵢ = −γ φᵢφᵢᵀ η̃ᵢ − Σⱼ aᵢⱼ (η̃ᵢ − η̃ⱼ) + pᵢ,   pᵢ = γ φᵢ dᵢ − θ̇*,
//! ‖pᵢ‖ ≤ ε (2γβ(δ + M)/a + 1) = O(ε)                                          (4.81)–(4.82)
//! ```
//! ([`drift_perturbation_bound`]). Under collective PE the unperturbed network
//! contracts `V = ½‖η̃‖²` by `1 − γ₁` over every window `T₀` (Theorem 4.1) and never
//! expands it, so `‖η̃‖` ends within [`drift_tracking_bound`] `= O(ε)`.

use formation_law::Real;

use super::consensus::ConsensusEstimator;
use super::filtered::Filtered;
use super::parametrization::Isotropic;

/// The drifting-source estimator of one agent in ℝᴺ: the consensus estimator (4.14)
/// fed by the isotropic regression (4.78)–(4.79); its estimate of `θ*` is the inner
/// estimate.
///
/// # Misprints
/// * (4.81) prints the error dynamics with `+γφᵢφᵢᵀη̃ᵢ`: with either sign convention of
///   `η̃` the data term must be `−γφᵢφᵢᵀη̃ᵢ`, as in (4.15); and the perturbation
///   enters through the regressor, `γφᵢαᵢ` (filtered), not as `α(ε)` added to the
///   rate. The implementable law is (4.14) itself,
///   `η̂̇ᵢ = −γφᵢ(φᵢᵀη̂ᵢ − zᵢ) + Σⱼaᵢⱼ(η̂ⱼ − η̂ᵢ)`.
/// * (4.80) bounds `α` with `m ε (δ + M)` from per-coordinate bounds; with Euclidean
///   norms the `m` drops. (4.82) adds the bound of the vector `θ̇*` to that of the
///   scalar `α`; the bound above keeps them apart.
/// * Remark 4.2 writes `‖θ̇ᵢ*‖ ≤ εᵢ` and `|θᵢ| ≤ δᵢ` for the source bounds: they are
///   bounds on `θ*`, not on the agents' positions.
pub type DriftingSource<T, const N: usize> =
    Filtered<T, Isotropic<N>, ConsensusEstimator<T, N>, N, N>;

/// `2(δ + M) ε / a` \[u\]: the bound on the filtered residual `|zᵢ − φᵢᵀθ*|` for a
/// source drifting at most at `ε` \[m/s\] with `‖θ*‖ ≤ δ` \[m\], agents within
/// `‖θᵢ‖ ≤ M` \[m\] and the filter pole `a` \[1/s\].
pub fn drift_residual_bound<T: Real>(
    drift_rate: T,
    source_bound: T,
    position_bound: T,
    pole: T,
) -> T {
    T::lit(2.0) * (source_bound + position_bound) * drift_rate / pole
}

/// `γ β d̄ + ε`: the bound on each agent's perturbation `pᵢ = γφᵢdᵢ − θ̇*` of (4.81),
/// from the gain `γ`, the regressor bound `‖φᵢ‖ ≤ β`, the residual bound `d̄` and the
/// drift rate `ε`.
pub fn drift_perturbation_bound<T: Real>(
    gain: T,
    regressor_bound: T,
    residual_bound: T,
    drift_rate: T,
) -> T {
    gain * regressor_bound * residual_bound + drift_rate
}

/// `√n p̄ T₀ (1/(1 − √(1 − γ₁)) + 1)`: the ultimate bound on `‖η̃‖` for `n` agents
/// whose unperturbed network contracts `‖η̃‖²` by `1 − γ₁` over each window `T₀` \[s\]
/// and never expands it, under perturbations `‖pᵢ‖ ≤ p̄`.
///
/// Over one window, `‖η̃(t + T₀)‖ ≤ √(1 − γ₁)‖η̃(t)‖ + √n p̄ T₀`; iterating gives the
/// first term, and within a window the error grows by at most `√n p̄ T₀` more.
/// Infinite for `γ₁ ≤ 0`.
pub fn drift_tracking_bound<T: Real>(
    contraction: T,
    window: T,
    agents: usize,
    perturbation: T,
) -> T {
    let rho = (T::one() - contraction).max(T::zero()).sqrt();
    // agent counts are far below 2⁵³
    #[allow(clippy::cast_precision_loss)]
    let n: T = nalgebra::convert(agents as f64);
    let per_window = n.sqrt() * perturbation * window;
    if contraction > T::zero() {
        per_window * (T::one() / (T::one() - rho) + T::one())
    } else {
        T::max_value().unwrap_or(T::one() / T::zero())
    }
}
