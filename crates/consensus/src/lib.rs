//! Graphs, Laplacian spectra, distributed estimation and robust consensus
//! (Chapters 4.2 and 5 of *Spatial Formation Control*).
//!
//! This crate is being filled chapter by chapter; its per-agent laws follow the
//! same shape as the attitude laws of `formation-so3`: own state and neighbour
//! messages in, command and estimate rates out.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]
#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "formation-consensus needs the `std` or the `libm` feature for floating-point functions"
);
