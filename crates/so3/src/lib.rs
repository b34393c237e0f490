//! Attitude geometry on SO(3) and the attitude synchronization and tracking laws of
//! *Spatial Formation Control*, Chapter 3.
//!
//! `no_std`, no heap, no panic on the control path, generic over `f32` and `f64`.
//! Conventions: `R` maps body to inertial, `Ṙ = R hat(Ω)` (3.5), `Ω` in body axes,
//! quaternions `(w, x, y, z)` with `w ≥ 0`.
//!
//! # Examples
//! ```
//! use formation_so3::{SO3, hat, vee};
//! use nalgebra::Vector3;
//!
//! let omega = Vector3::new(0.3, -0.2, 0.1);
//! assert_eq!(vee(&hat(&omega)), omega);
//! let r = SO3::exp(&omega);
//! assert!((r.log() - omega).norm() < 1e-15);
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("formation-so3 needs the `std` or the `libm` feature for floating-point functions");

pub mod attitude_error;
mod conversion;
pub mod dynamics;
mod error;
mod hat;
pub mod integrator;
pub mod law;
mod real;
mod so3;
pub mod sync;
#[cfg(feature = "test-util")]
pub mod testing;
pub mod tracking;
pub mod weighted_error;

pub use error::SO3Error;
pub use hat::{hat, vee};
pub use real::Real;
pub use so3::SO3;

pub use nalgebra;

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
