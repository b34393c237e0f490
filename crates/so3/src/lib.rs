//! Attitude geometry on SO(3) and the attitude synchronization and tracking laws of
//! *Spatial Formation Control*, Chapter 3.
//!
//! `no_std`, no heap, no panic on the control path, generic over `f32` and `f64`.
//! Conventions: `R` maps body to inertial, `Ṙ = R hat(Ω)` (3.5), `Ω` in body axes,
//! quaternions `(w, x, y, z)` with `w ≥ 0`.
//!
//! # Modules
//!
//! | module | contents |
//! |---|---|
//! | [`SO3`], [`hat`], [`vee`] | the group, `exp`/`log`, quaternions, kinematics `Ṙ = R hat(Ω)` (3.5) |
//! | [`dynamics`] | validated [`Inertia`](dynamics::Inertia), `JΩ̇ = (JΩ)×Ω + u` (3.4), time-varying inertia (3.90) |
//! | [`integrator`] | Lie–Euler and RKMK4 steps on SO(3) |
//! | [`attitude_error`] | trace error (3.37)–(3.38), half-angle error (3.41)–(3.43) |
//! | [`weighted_error`] | the weighted errors `Ψ, e_R, e_ω` of (3.100)–(3.105), (3.120) |
//! | [`rigid_body`] | the rigid body's state and message, the two attitude forms; the laws implement [`AgentLaw`](formation_law::AgentLaw) |
//! | [`plant`] | the rigid body `JΩ̇ = (JΩ)×Ω + u` (3.4) and the time-varying-inertia body (3.90) as [`Plant`](formation_law::Plant)s |
//! | [`sync`] | the synchronization laws of Sections 3.2–3.3, below |
//! | [`tracking`] | tracking with time-varying inertia, Section 3.4: (3.108) with (3.116), (3.137), (3.154); input-dependent (3.161) |
//!
//! The synchronization laws, with `Ωʳ = Ω − Ω_d`, `s = Ωʳ − F` (or `Ωʳ − G`):
//!
//! | law | virtual rate | torque `u` |
//! |---|---|---|
//! | [`TraceAdaptive`](sync::TraceAdaptive) (3.13), (3.20) | `F = α Σ a (RₖᵀRⱼ − RⱼᵀRₖ)^∨` | `−(ĴΩ)×Ω + ĴḞ − μ s` |
//! | [`TraceRobustSmooth`](sync::TraceRobustSmooth) (3.24), (3.25) | `F` | + `−Δ² s/(Δ‖s‖ + ε)` |
//! | [`TraceRobustSign`](sync::TraceRobustSign) (3.32)–(3.34) | `F` | + `−Δᵢ sign(sᵢ)` |
//! | [`HalfAngleKnownInertia`](sync::HalfAngleKnownInertia) (3.47) | `G = α Σ a v`, `v = (Q − Qᵀ)^∨/(2√(1 + tr Q))` | `−(JΩ)×Ω + JN − μ s` |
//! | [`HalfAngleAdaptive`](sync::HalfAngleAdaptive) (3.67), (3.73) | `G` | `−(ĴΩ)×Ω + ĴN − μ s` |
//! | [`HalfAngleRobustSign`](sync::HalfAngleRobustSign) (3.77)–(3.79) | `G` | + `−Δᵢ sign(sᵢ)` |
//! | [`HalfAngleRobustSmooth`](sync::HalfAngleRobustSmooth) (3.82) | `G` | + `−Δ² s/(Δ‖s‖ + ε)` |
//!
//! The tracking law [`tracking::torque`] is (3.108),
//! `M = −b₁e_R − d₁e_ω + Î a + ω × Îω + Σ ψ̇ᵢ Îᵢ (ω − ½s)` with `s = e_ω + b₂e_R`, and
//! the adaptation (3.116), (3.137) or (3.154) of [`tracking::TrackingAdaptation`].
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
pub mod plant;
mod real;
pub mod rigid_body;
#[cfg(feature = "serde")]
mod serde_array;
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

pub use formation_law;
pub use nalgebra;

/// The README's examples, run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
