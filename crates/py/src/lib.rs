//! Python bindings of formation: the extension module `formation._formation`.
//!
//! Conversion only: every function reads numpy arrays, calls the Rust core and builds
//! numpy results. The public Python API is the package `formation` (its modules
//! `formation.so3`, …), which re-exports these functions with their documentation.
//! Vectorized functions accept one item or a stack of items and loop in Rust with the
//! GIL released; bad input raises `ValueError` (or a subclass) naming the argument.

pub mod attitude;
pub mod consensus;
pub mod convert;
pub mod error;
pub mod estimation;
pub mod extremum;
pub mod lmi;
pub mod sim;
pub mod so3;
pub mod stepping;
pub mod tracking;

use pyo3::prelude::*;

/// The extension module `formation._formation`.
///
/// # Errors
/// If a function or exception type cannot be registered.
#[pymodule]
#[pyo3(name = "_formation")]
pub fn formation_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RotationError", py.get_type::<error::RotationError>())?;
    m.add("GainError", py.get_type::<error::GainError>())?;
    m.add("ScenarioError", py.get_type::<error::ScenarioError>())?;
    m.add("RecordingError", py.get_type::<error::RecordingError>())?;
    m.add(
        "SingularHessianError",
        py.get_type::<error::SingularHessianError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    so3::register(m)?;
    attitude::register(m)?;
    sim::register(m)?;
    consensus::register(m)?;
    estimation::register(m)?;
    extremum::register(m)?;
    m.add_class::<tracking::TrackingLawPy>()?;
    m.add_class::<stepping::StepperPy>()?;
    lmi::register(m)?;
    Ok(())
}
