//! The analysis of the estimators (std): persistence of excitation measured on
//! recorded regressors, decay rates for constant regressors and recorded data, and the
//! guaranteed rate of Theorem 4.1 with its worst cases and the curves of
//! Figs. 4.1–4.4.
//!
//! | item | equations |
//! |---|---|
//! | [`excitation`], [`collective_excitation`] → [`Excitation`] | windowed Gramians (4.12), (4.22), (4.31): `α₀`, `β₀`, `T₀` |
//! | [`constant_regressor_rate`], [`normalized_constant_regressor_rate`] | `λ_min(Ψ + L ⊗ I)` (4.16); its `Γ`-weighted form for (4.19) |
//! | [`recorded_rate`], [`recorded_rank`], [`block_laplacian_rate`] | the recorded-data rate and the rank condition (4.77) |
//! | [`RateBound`] | `γ₁ = λ_min(Γ)γ₂γ₃`, `Δ` (4.57)–(4.61), re-derived |
//! | [`SumForm`], [`MaxForm`] | `γ'₁(x)` (4.62) and `γ₂`-shaped bounds, worst cases (4.63)–(4.68), curves of Figs. 4.1–4.4 |
//! | [`laplacian_extremes`] | `λ₂`, `λₙ` |
//! | [`pi_average_equilibrium`] | the equilibrium of (4.69), for its certificate |
//!
//! Everything here is `f64` and allocates; the per-agent laws need none of it.

/// A count as `f64`: agent and sample counts are far below `2⁵³`.
#[allow(clippy::cast_precision_loss)]
fn count(n: usize) -> f64 {
    n as f64
}

mod curves;
mod error;
mod excitation;
mod rate_bound;
mod spectrum;

pub use curves::{MaxForm, SumForm, Worst};
pub use error::{BoundError, ExcitationError, SpectrumError};
pub use excitation::{Excitation, collective_excitation, excitation};
pub use rate_bound::{RateBound, RateBoundInputs};
pub use spectrum::{
    LaplacianExtremes, block_laplacian_rate, constant_regressor_rate, laplacian_extremes,
    normalized_constant_regressor_rate, pi_average_equilibrium, recorded_rank, recorded_rate,
};
