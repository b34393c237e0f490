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
//! | [`lti`] | linear agents `ẋ = Ax + Bu + B₁f(x) + Dω` (5.1), (5.4) |
//! | [`lti_consensus`] | the consensus law (5.7) `uᵢ = k₂K Σⱼ aᵢⱼ(xᵢ − xⱼ)` and its Lyapunov function (5.11) |
//! | `lmi` (feature `synthesis`) | robust and H∞ consensus gains by LMI, their verification, graph weights by SDP |
//! | [`formation`] | Lagrangian agents (5.37) and the two-time-scale formation laws (5.42)–(5.90) |
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]
#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "formation-consensus needs the `std` or the `libm` feature for floating-point functions"
);

pub mod estimation;
pub mod formation;
#[cfg(feature = "std")]
pub mod graph;
pub mod linear;
#[cfg(feature = "synthesis")]
pub mod lmi;
pub mod lti;
pub mod lti_consensus;
#[cfg(feature = "std")]
pub mod spectrum;

/// The README's examples, run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
