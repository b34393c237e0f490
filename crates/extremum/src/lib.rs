//! Extremum seeking, cooperative source seeking and motion camouflage of *Spatial
//! Formation Control* (Chapters 4.3–4.6), and the vehicles they steer.
//!
//! Every per-agent law is `no_std`, allocation-free and panic-free, generic over `f32`
//! and `f64`, and implements [`formation_law::AgentLaw`]: the field reading (or the
//! observed target) is the law's input, its filters and estimators are its estimate,
//! integrated alongside the vehicle. Gains are validated once by each law's builder or
//! `try_new`. [`sensing::Sensed`] pairs a law with a [`field::Field`] for simulation.
//!
//! | module | contents |
//! |---|---|
//! | [`filter`] | first-order high- and low-pass filters, continuous and exactly discretized |
//! | [`dither`] | sine and square tones, per-coordinate dithers, demodulation (gradient and Hessian), the network condition (4.112), (4.117) |
//! | [`saturation`] | estimate boxes with anti-windup, command saturation |
//! | [`field`] | quadratic, Gaussian, sums, user fields |
//! | [`sensing`] | laws that read a field, and the adapter that reads it for them |
//! | [`adaptive`] | extremum seeking by adaptive localization (4.83)–(4.112) |
//! | [`gradient`] | perturbation extremum seeking with split dithers (4.113)–(4.117) |
//! | [`newton`] | Newton-based extremum seeking (Remark 4.6) |
//! | [`unicycle`] | unicycles, heading consensus, cooperative source seeking (4.118)–(4.129) |
//! | [`spatial`] | the constant-speed vehicle in space and its source seeking (Fig. 4.14–4.15) |
//! | [`camouflage`] | motion camouflage: index (4.131), laws (4.139), (4.142), bounds (4.145)–(4.151), seeking (Fig. 4.18, 4.22) |
//! | [`bessel`] | `J₀`, `J₁` for the averaged unicycle dynamics (4.126) |
//! | `testing` (feature `test-util`) | a closed-loop harness stepping networks of agents |
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]
#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "formation-extremum needs the `std` or the `libm` feature for floating-point functions"
);

mod cooperative;
mod error;
mod seeker;
pub mod space;

pub mod adaptive;
pub mod bessel;
pub mod camouflage;
pub mod dither;
pub mod field;
pub mod filter;
pub mod gradient;
pub mod newton;
pub mod saturation;
pub mod sensing;
pub mod spatial;
#[cfg(feature = "test-util")]
pub mod testing;
pub mod unicycle;

pub use error::ParameterError;
pub use seeker::{EstimateSums, Estimated, Goal, SeekerError};
