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
//!
//! # Examples
//! A unicycle at 0.1 m/s with the heading dither `sin(60t)` and its sensor 0.1 m ahead
//! (Section 4.5) finds the maximum of `z = 1 − (x−1)² − 1.2(y−1)²` from 2.5 m away,
//! reading the field at every Runge–Kutta stage:
//! ```
//! use formation_extremum::field::{Field, Quadratic};
//! use formation_extremum::sensing::Sensed;
//! use formation_extremum::unicycle::{SourceSeeking, Unicycle, UnicycleState};
//! use formation_law::{Circle, integrator::closed_loop_step};
//! use nalgebra::Vector2;
//!
//! let field = Quadratic::<f64, 2>::thesis_example();
//! let law = SourceSeeking::builder(1.0, 60.0, 20.0, 1.0).sensor_offset(0.1).build()?;
//! let mut x: UnicycleState<f64> = (Vector2::new(-1.5, 0.0), Circle(0.0));
//! let mut filters = law.initial_estimate(&x, field.value(&law.sensor_point(&x)), &[]);
//! let (vehicle, agent) = (Unicycle::try_new(0.1)?, Sensed::new(law, field));
//! let h = 2e-3;
//! for k in 0..40_000 {
//!     let s = closed_loop_step(&vehicle, &agent, f64::from(k) * h, h, &x, &filters, &[],
//!         |x| *x, |_| (), |_, turn| *turn);
//!     (x, filters) = (s.state, s.estimate);
//! }
//! assert!((x.0 - Vector2::new(1.0, 1.0)).norm() < 1.0);
//! # Ok::<(), Box<dyn core::error::Error>>(())
//! ```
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

/// The README's examples, run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
