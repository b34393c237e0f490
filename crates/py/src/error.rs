//! Python exception types and the mapping of the Rust errors onto them.
//!
//! Every exception derives from `ValueError`, so `except ValueError` catches bad input
//! of any kind; the subclasses tell what was wrong. A Rust error never reaches Python
//! as a panic: every fallible path returns one of these.

use std::fmt;

use formation_so3::SO3Error;
use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

create_exception!(
    formation,
    RotationError,
    PyValueError,
    "A matrix or quaternion that should be a rotation is not one (not orthogonal, a reflection, or a zero quaternion)."
);
create_exception!(
    formation,
    GainError,
    PyValueError,
    "A control gain is out of its admissible range; the message names the gain and its value."
);
create_exception!(
    formation,
    ScenarioError,
    PyValueError,
    "A scenario could not be parsed or failed validation; the message lists every problem with its key path."
);
create_exception!(
    formation,
    SingularHessianError,
    PyValueError,
    "An estimate of the field's parameters describes a singular Hessian, so the source position it implies is not determined."
);
create_exception!(
    formation,
    RecordingError,
    PyValueError,
    "An MCAP recording could not be read back (missing file, corrupt data, unknown schema)."
);

/// What is wrong with one element of an input stack.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ElementErrorKind {
    /// An entry is NaN or infinite.
    NonFinite,
    /// The element is not a rotation.
    NotRotation(SO3Error),
    /// A worker thread failed (a bug, never bad input).
    Internal,
}

/// A rejected element of a stacked argument: which argument, which element, and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementError {
    /// The Python name of the argument.
    pub arg: &'static str,
    /// The index of the element in its stack, `None` for a single (unstacked) input.
    pub index: Option<usize>,
    /// Why it was rejected.
    pub kind: ElementErrorKind,
}

impl ElementError {
    /// An error in element `index` of argument `arg` (`index` is dropped for single inputs).
    pub fn new(arg: &'static str, index: usize, single: bool, kind: ElementErrorKind) -> Self {
        Self {
            arg,
            index: (!single).then_some(index),
            kind,
        }
    }
}

impl fmt::Display for ElementError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.arg)?;
        if let Some(i) = self.index {
            write!(f, "[{i}]")?;
        }
        match self.kind {
            ElementErrorKind::NonFinite => f.write_str(" has a NaN or infinite entry"),
            ElementErrorKind::NotRotation(SO3Error::ZeroQuaternion) => {
                f.write_str(" is not a rotation: quaternion has zero or non-finite norm")
            }
            ElementErrorKind::NotRotation(e) => write!(f, " is not a rotation: {e}"),
            ElementErrorKind::Internal => f.write_str(": a worker thread failed (internal error)"),
        }
    }
}

impl std::error::Error for ElementError {}

impl From<ElementError> for PyErr {
    fn from(e: ElementError) -> Self {
        match e.kind {
            ElementErrorKind::NonFinite => PyValueError::new_err(e.to_string()),
            ElementErrorKind::NotRotation(_) => RotationError::new_err(e.to_string()),
            ElementErrorKind::Internal => PyRuntimeError::new_err(e.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_argument_index_and_cause() {
        let e = ElementError::new("R", 17, false, ElementErrorKind::NonFinite);
        assert_eq!(e.to_string(), "R[17] has a NaN or infinite entry");
        let e = ElementError::new(
            "R_i",
            0,
            true,
            ElementErrorKind::NotRotation(SO3Error::Reflection { determinant: -1.0 }),
        );
        assert_eq!(
            e.to_string(),
            "R_i is not a rotation: matrix is a reflection, not a rotation: det = -1"
        );
    }
}
