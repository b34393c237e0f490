//! Extremum seeking, source localization and motion camouflage
//! (Chapters 4.3–4.6 of *Spatial Formation Control*).
//!
//! This crate is being filled chapter by chapter; its seeking loops follow the
//! same per-agent shape as the attitude laws of `formation-so3`.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]
#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "formation-extremum needs the `std` or the `libm` feature for floating-point functions"
);
