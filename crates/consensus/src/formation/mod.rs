//! Two-time-scale formation control of Lagrangian agents (Chapter 5.2).
//!
//! | item | what |
//! |---|---|
//! | [`lagrangian`] | agents `M(r) r̈ + C(r, ṙ) ṙ = f + ω` (5.37), two inertia models, the plant |
//! | [`centre`] | the centre-and-offset law (5.42)–(5.43), (5.63)–(5.65): complete graph, any `n` |
//! | [`balanced`] | the law (5.76) on a balanced (undirected) graph |
//! | [`time_scale`] | the bound on `ε` (5.62) from the singular-perturbation interconnection |
//! | [`energy`] | the Lyapunov functions the tests follow along the closed loops |
//! | [`transform`] (std) | the transformation `U` (5.71), its inverse (5.75), the reduced fast system (5.89) |
//!
//! The formation offset of each agent is part of its law (a vehicle knows its own
//! place in the shape); the reference trajectory `R_r(t)` is the law's exogenous input.

use core::fmt;

use formation_law::Real;
use nalgebra::Vector3;

pub mod balanced;
pub mod centre;
pub mod energy;
pub mod lagrangian;
pub mod time_scale;
#[cfg(feature = "std")]
pub mod transform;

/// The reference trajectory of the formation's centre at one instant: `R_r`, `Ṙ_r`,
/// `R̈_r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<T: Real> {
    /// `R_r` \[m\].
    pub position: Vector3<T>,
    /// `Ṙ_r` \[m/s\].
    pub velocity: Vector3<T>,
    /// `R̈_r` \[m/s²\].
    pub acceleration: Vector3<T>,
}

impl<T: Real> Default for Reference<T> {
    /// At rest at the origin.
    fn default() -> Self {
        Self {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        }
    }
}

/// A parameter a constructor of this module refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum FormationError {
    /// The value must be finite and positive.
    NotPositive {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The value must be finite and non-negative.
    Negative {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The vector has a NaN or infinite component.
    NotFinite {
        /// The parameter's name.
        name: &'static str,
    },
    /// The bound has no admissible `ε`: the slow subsystem's decay does not beat its
    /// own perturbation (`α₁ ≤ 0`), or `d` is not in `(0, 1)`.
    NoTimeScale {
        /// The offending value.
        value: f64,
    },
}

impl fmt::Display for FormationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotPositive { name, value } => {
                write!(f, "{name} = {value}, expected a finite value > 0")
            }
            Self::Negative { name, value } => {
                write!(f, "{name} = {value}, expected a finite value ≥ 0")
            }
            Self::NotFinite { name } => write!(f, "{name} has a NaN or infinite component"),
            Self::NoTimeScale { value } => write!(
                f,
                "no admissible epsilon: {value} (expected a positive slow decay and 0 < d < 1)"
            ),
        }
    }
}

impl core::error::Error for FormationError {}

pub(crate) fn to_f64<T: Real>(x: T) -> f64 {
    nalgebra::try_convert(x).unwrap_or(f64::NAN)
}

pub(crate) fn positive<T: Real>(name: &'static str, x: T) -> Result<T, FormationError> {
    if x.is_finite() && x > T::zero() {
        Ok(x)
    } else {
        Err(FormationError::NotPositive {
            name,
            value: to_f64(x),
        })
    }
}

pub(crate) fn non_negative<T: Real>(name: &'static str, x: T) -> Result<T, FormationError> {
    if x.is_finite() && x >= T::zero() {
        Ok(x)
    } else {
        Err(FormationError::Negative {
            name,
            value: to_f64(x),
        })
    }
}

pub(crate) fn finite_vector<T: Real>(
    name: &'static str,
    v: Vector3<T>,
) -> Result<Vector3<T>, FormationError> {
    if v.iter().all(nalgebra::ComplexField::is_finite) {
        Ok(v)
    } else {
        Err(FormationError::NotFinite { name })
    }
}
