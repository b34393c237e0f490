//! Extremum seeking, source localization and motion camouflage of *Spatial Formation
//! Control* (Chapters 4.3–4.6), and the vehicles they steer.
//!
//! The per-agent laws are `no_std` and implement [`formation_law::AgentLaw`].
//!
//! | module | contents |
//! |---|---|
//! | [`unicycle`] | unicycles at constant forward speed, heading consensus |
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]
#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "formation-extremum needs the `std` or the `libm` feature for floating-point functions"
);

pub mod unicycle;
