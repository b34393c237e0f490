//! The shape every law of *Spatial Formation Control* shares, in one small `no_std`
//! crate: the scalar [`Real`], the per-agent [`AgentLaw`] with its exogenous input, the
//! neighbour message [`Neighbor`], the [`Plant`] it drives on a [`Manifold`] (vector
//! spaces, SO(3) as unit quaternions, the [`Circle`]), one integrator for all of them
//! ([`integrator::rk4`]: RK4, RKMK4 on groups) and the network [`Certificate`] an
//! observer evaluates in `O(agents + edges)`.
//!
//! The law crates (`formation-so3`, `formation-consensus`, `formation-extremum`)
//! implement these traits; the simulator drives any law through them, and so can
//! firmware: no heap, no panic, `f32` and `f64`.
//!
//! # Examples
//! A point in ℝ³ under linear consensus with one neighbour held at `(1, 0, 0)`:
//! ```
//! use formation_law::{AgentLaw, Neighbor, Output, Plant, integrator::closed_loop_step};
//! use nalgebra::Vector3;
//!
//! struct Point;
//! impl Plant<f64> for Point {
//!     type State = Vector3<f64>;
//!     type Input = Vector3<f64>;
//!     fn derivative(&self, _t: f64, _x: &Vector3<f64>, u: &Vector3<f64>) -> Vector3<f64> { *u }
//! }
//! struct Consensus;
//! impl AgentLaw<f64> for Consensus {
//!     type State = Vector3<f64>;
//!     type Input = ();
//!     type Estimate = ();
//!     type Message = Vector3<f64>;
//!     type Command = Vector3<f64>;
//!     fn output(&self, _t: f64, x: &Vector3<f64>, _: &(), _: &(), n: &[Neighbor<f64, Vector3<f64>>])
//!         -> Output<Vector3<f64>, ()> {
//!         let u = n.iter().fold(Vector3::zeros(), |u, n| u - (x - n.message) * n.weight);
//!         Output { command: u, estimate_rate: () }
//!     }
//!     fn broadcast(&self, x: &Vector3<f64>, _: &()) -> Vector3<f64> { *x }
//! }
//!
//! let heard = [Neighbor { weight: 1.0, message: Vector3::x() }];
//! let mut x = Vector3::zeros();
//! for n in 0..1000 {
//!     x = closed_loop_step(&Point, &Consensus, f64::from(n) * 1e-2, 1e-2, &x, &(), &heard,
//!         |x| *x, |_| (), |_, u| *u).state;
//! }
//! assert!((x - Vector3::x()).norm() < 1e-4); // e^{−10}
//! ```
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("formation-law needs the `std` or the `libm` feature for floating-point functions");

mod agent;
mod certificate;
pub mod integrator;
mod plant;
mod real;
pub mod space;

pub use agent::{AgentLaw, Neighbor, Output};
pub use certificate::{Certificate, Figures};
pub use plant::Plant;
pub use real::Real;
pub use space::{Circle, Manifold, VectorSpace};

pub use nalgebra;

/// The README's examples, run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
