//! Distributed localization of a field source, Section 4.2: the field and its linear
//! parametrization, the filters that build the regression without differentiation, the
//! per-agent estimators (`no_std`) and their analysis (`std`).
//!
//! Each sensing agent is a holonomic point `θᵢ ∈ ℝᴺ` \[m\]
//! ([`SingleIntegrator<N>`](crate::linear::SingleIntegrator)) measuring the quadratic
//! field `yᵢ = F(θᵢ)` (4.1) of a source at `θ*`. A [`Parametrization`] writes `yᵢ`
//! linearly in the unknown parameters `η` (4.5)–(4.6); the filters `s/(s + a)` turn the
//! measurements into the regression `zᵢ = φᵢᵀη` (4.10) ([`Regression`]); an estimator
//! drives its estimate `η̂ᵢ` towards `η`, and [`Parametrization::recover`] turns `η̂ᵢ`
//! back into the source position and Hessian.
//!
//! | item | equations | what |
//! |---|---|---|
//! | [`QuadraticField`] | (4.1), (4.3) | the field |
//! | [`Full`], [`Diagonal`], [`Isotropic`] | (4.5)–(4.6), (4.8), (4.10), (4.78) | parametrizations; [`Parametrization::recover`] gives `θ*` and `H` |
//! | [`FilterState`], [`DiscreteFilter`], [`SampledRegressor`] | (4.7), (4.10) | the filters, continuous and exactly discretized |
//! | [`Selfish`] | (4.11) | each agent alone |
//! | [`ConsensusEstimator`] | (4.14)–(4.18) | gradient + consensus |
//! | [`NormalizedConsensus`] | (4.19)–(4.21) | normalized, gain matrix `Γ` |
//! | [`PiAverage`] | (4.69) | PI average consensus of constant inputs (Lemma 4.1) |
//! | [`TwoTimeScale`] | (4.70)–(4.73) | consensus first: dynamic average consensus on the fast scale |
//! | [`RecordedData`], [`DataMemory`] | (4.74)–(4.77) | concurrent learning with recorded samples |
//! | [`DriftingSource`] | (4.78)–(4.82) | a slowly drifting source |
//! | [`Filtered`] | (4.10) | any estimator fed by its own field measurements |
//! | [`analysis`] (std) | (4.12), (4.16), (4.22)–(4.68), (4.77) | PE Gramians, decay rates, the guaranteed rate and its worst cases |
//!
//! Every estimator is an [`AgentLaw`](formation_law::AgentLaw) whose `Input` is its
//! [`Regression`] (the [`Filtered`] wrapper's: the field value, its `State` the
//! agent's position), whose `Estimate` is `η̂ᵢ` (with the filter or consensus states
//! where they belong), whose `Message` is what its neighbours need, and a
//! [`Certificate`](formation_law::Certificate) whose `Agent` is [`Observed`]: the
//! estimate and the true `η`, which only the observer knows.
//!
//! Conventions: `η̃ = η̂ − η` throughout (the thesis switches from `η − η̂` to
//! `η̂ − η` at (4.19)); the thesis' `m` is the dimension `N` of the space in (4.1)–(4.10)
//! and the number of parameters `P` from (4.16) on; the code says `N` and `P`.
//!
//! # NaN policy
//! Constructors and [`Regression::try_new`] refuse non-finite values with typed errors
//! naming them. On the control path nothing is checked: a non-finite input propagates
//! to a non-finite rate, which the caller detects (`Manifold::is_finite`). Nothing
//! panics.
//!
//! # Examples
//! Four agents on a ring, each regressor exciting one direction of ℝ², together all:
//! ```
//! use formation_consensus::estimation::{ConsensusEstimator, Regression};
//! use formation_law::{AgentLaw, Neighbor};
//! use nalgebra::Vector2;
//! let eta = Vector2::new(1.0, -2.0);
//! let phi = [Vector2::x(), Vector2::y(), Vector2::x(), Vector2::y()];
//! let law = ConsensusEstimator::<f64, 2>::try_new(1.0)?;
//! let mut est = [Vector2::zeros(); 4];
//! for _ in 0..4000 {
//!     let msg = est;
//!     for i in 0..4 {
//!         let heard = [(i + 1) % 4, (i + 3) % 4].map(|j| Neighbor { weight: 1.0, message: msg[j] });
//!         let r = Regression::exact(phi[i], &eta);
//!         est[i] += law.output(0.0, &(), &r, &msg[i], &heard).estimate_rate * 0.01;
//!     }
//! }
//! assert!(est.iter().all(|e| (e - eta).norm() < 1e-6));
//! # Ok::<(), formation_consensus::estimation::GainError>(())
//! ```

#[cfg(feature = "std")]
pub mod analysis;
mod consensus;
mod drift;
mod error;
mod field;
mod filter;
mod filtered;
mod normalized;
mod parametrization;
mod pi_average;
mod recorded;
mod regression;
mod selfish;
mod two_time_scale;

pub use consensus::ConsensusEstimator;
pub use drift::{
    DriftingSource, drift_perturbation_bound, drift_residual_bound, drift_tracking_bound,
};
pub use error::{FilterError, GainError, RegressionError};
pub use field::{FieldError, QuadraticField};
pub use filter::{DiscreteFilter, FilterPole, FilterState, SampledRegressor};
pub use filtered::{Filtered, FilteredEstimate};
pub use normalized::NormalizedConsensus;
pub use parametrization::{Diagonal, Full, Isotropic, Parametrization, RecoverError, Source};
pub use pi_average::{PiAverage, PiObserved, PiState, PiSums};
pub use recorded::{DataMemory, RecordedData};
pub use regression::{EstimationSums, Observed, Regression};
pub use selfish::Selfish;
pub use two_time_scale::{AverageMessage, AverageTracking, TwoTimeScale};
