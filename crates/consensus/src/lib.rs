//! Graphs, consensus laws and distributed estimation of *Spatial Formation Control*
//! (Chapters 4.2 and 5).
//!
//! The per-agent laws are `no_std` and implement [`formation_law::AgentLaw`], like the
//! attitude laws of `formation-so3`: own state and neighbour messages in, command and
//! estimate rates out. The graphs and the analysis need the `std` feature.
//!
//! | module | contents |
//! |---|---|
//! | [`graph`] (std) | undirected and directed weighted graphs, generators, Laplacians, spanning trees |
//! | [`spectrum`] (std) | Laplacian eigenvalues: all (dense), `λ₂` and the Fiedler vector, `λₙ` (sparse) |
//! | [`linear`] | single integrators `ẋᵢ = uᵢ` in ℝᴺ under `uᵢ = −Σⱼ aᵢⱼ(xᵢ − xⱼ)` |
//! | [`estimation`] | distributed source localization (Section 4.2): field, filters, estimators; analysis with std |
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]
#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "formation-consensus needs the `std` or the `libm` feature for floating-point functions"
);

pub mod estimation;
#[cfg(feature = "std")]
pub mod graph;
pub mod linear;
#[cfg(feature = "std")]
pub mod spectrum;
