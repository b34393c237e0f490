//! Fields from Python: a `[field]` section of a scenario (quadratic, Gaussian plume,
//! grid, sum) built by the simulator's own parser, or a Python callable.

use std::cell::RefCell;

use formation_extremum::Goal;
use formation_extremum::field::Field;
use formation_sim::kinds::field::{FieldSpec, SimField};
use formation_so3::nalgebra::SVector;
use numpy::IntoPyArray;
use numpy::ndarray::Array1;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::{ArrayIn, output};
use crate::error::ScenarioError;

/// What a [`FieldPy`] holds.
#[derive(Debug)]
pub enum Held {
    /// A field in the plane.
    Plane(SimField<2>),
    /// A field in space.
    Space(SimField<3>),
    /// `f(point) -> float`, called with a `(dimension,)` array.
    Callable {
        /// The callable.
        f: Py<PyAny>,
        /// 2 or 3.
        dimension: usize,
    },
}

/// A scalar field in the plane or in space (native base of ``formation.extremum.Field``).
#[pyclass(name = "Field", module = "formation._formation", frozen)]
#[derive(Debug)]
pub struct FieldPy {
    /// The field.
    pub held: Held,
}

fn goal(name: &str) -> PyResult<Goal> {
    match name {
        "maximize" => Ok(Goal::Maximize),
        "minimize" => Ok(Goal::Minimize),
        other => Err(PyValueError::new_err(format!(
            "goal {other:?}: expected \"maximize\" or \"minimize\""
        ))),
    }
}

/// `goal` as the core's [`Goal`].
///
/// # Errors
/// `ValueError` for another name.
pub fn parse_goal(name: &str) -> PyResult<Goal> {
    goal(name)
}

#[pymethods]
impl FieldPy {
    /// The field of a scenario's ``[field]`` section, given as JSON, in ``dimension``
    /// (2 or 3) coordinates.
    #[new]
    #[pyo3(signature = (spec, /, dimension))]
    fn new(spec: &str, dimension: usize) -> PyResult<Self> {
        let spec: FieldSpec = serde_json::from_str(spec)
            .map_err(|e| ScenarioError::new_err(format!("field: {e}")))?;
        let bad = |(key, value, expected): (String, String, String)| {
            ScenarioError::new_err(format!("{key}: {value}: {expected}"))
        };
        let held = match dimension {
            2 => Held::Plane(spec.build::<2>("field").map_err(bad)?),
            3 => Held::Space(spec.build::<3>("field").map_err(bad)?),
            d => {
                return Err(PyValueError::new_err(format!(
                    "dimension = {d}: expected 2 (the plane) or 3 (space)"
                )));
            }
        };
        Ok(Self { held })
    }

    /// A field given by a Python callable ``f(point) -> float`` (``point`` a
    /// ``(dimension,)`` array).
    #[staticmethod]
    #[pyo3(signature = (f, /, dimension))]
    fn from_callable(f: Bound<'_, PyAny>, dimension: usize) -> PyResult<Self> {
        if !f.is_callable() {
            return Err(PyTypeError::new_err(
                "f must be callable: f(point) -> float",
            ));
        }
        if !(dimension == 2 || dimension == 3) {
            return Err(PyValueError::new_err(format!(
                "dimension = {dimension}: expected 2 (the plane) or 3 (space)"
            )));
        }
        Ok(Self {
            held: Held::Callable {
                f: f.unbind(),
                dimension,
            },
        })
    }

    /// The number of coordinates.
    #[getter]
    fn dimension(&self) -> usize {
        match &self.held {
            Held::Plane(_) => 2,
            Held::Space(_) => 3,
            Held::Callable { dimension, .. } => *dimension,
        }
    }

    /// The value at ``points``: one point ``(D,)`` or a stack ``(M, D)``.
    fn value<'py>(&self, py: Python<'py>, points: ArrayIn<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = self.dimension();
        let s = crate::convert::stack(&points, "points", &[d])?;
        let mut out = Vec::with_capacity(s.len);
        for p in s.data.chunks_exact(d) {
            out.push(self.at(py, p)?);
        }
        if s.single {
            Ok(out
                .first()
                .copied()
                .unwrap_or(f64::NAN)
                .into_pyobject(py)?
                .into_any())
        } else {
            Ok(output(py, out, s.len, false, &[])?.into_any())
        }
    }

    /// The extremum ``(point, value)`` the seekers look for (the maximum for
    /// ``goal="maximize"``): exact for a quadratic and a plume, the best node of a grid,
    /// a local search from the terms' extrema for a sum.
    #[pyo3(signature = (goal = "maximize"))]
    fn extremum<'py>(
        &self,
        py: Python<'py>,
        goal: &str,
    ) -> PyResult<(Bound<'py, numpy::PyArray1<f64>>, f64)> {
        let g = parse_goal(goal)?;
        let (p, v): (Vec<f64>, f64) = match &self.held {
            Held::Plane(f) => {
                let (p, v) = f.extremum(g);
                (p.iter().copied().collect(), v)
            }
            Held::Space(f) => {
                let (p, v) = f.extremum(g);
                (p.iter().copied().collect(), v)
            }
            Held::Callable { .. } => {
                return Err(PyTypeError::new_err(
                    "the extremum of a callable field is unknown: sample it on a grid first",
                ));
            }
        };
        Ok((Array1::from_vec(p).into_pyarray(py), v))
    }

    fn __repr__(&self) -> String {
        match &self.held {
            Held::Plane(f) => format!("Field(dimension=2, {f:?})"),
            Held::Space(f) => format!("Field(dimension=3, {f:?})"),
            Held::Callable { dimension, .. } => format!("Field(callable, dimension={dimension})"),
        }
    }
}

impl FieldPy {
    /// The value at `p` (`D` words); a callable's error is raised.
    fn at(&self, py: Python<'_>, p: &[f64]) -> PyResult<f64> {
        Ok(match &self.held {
            Held::Plane(f) => f.value(&SVector::from_fn(|i, _| p.get(i).copied().unwrap_or(0.0))),
            Held::Space(f) => f.value(&SVector::from_fn(|i, _| p.get(i).copied().unwrap_or(0.0))),
            Held::Callable { f, .. } => {
                let arg = Array1::from_vec(p.to_vec()).into_pyarray(py);
                f.bind(py).call1((arg,))?.extract::<f64>()?
            }
        })
    }
}

/// A Python callable as a [`Field`] in `ℝᴺ` while the GIL is held: a failed call reads
/// NaN (a dropout for the laws) and keeps the first error, raised once the loop is done.
pub struct Callable<'py, const N: usize> {
    f: Bound<'py, PyAny>,
    error: RefCell<Option<PyErr>>,
}

impl<'py, const N: usize> Callable<'py, N> {
    /// `f` as a field.
    pub fn new(f: Bound<'py, PyAny>) -> Self {
        Self {
            f,
            error: RefCell::new(None),
        }
    }

    /// The first error a call raised.
    pub fn take_error(&self) -> Option<PyErr> {
        self.error.borrow_mut().take()
    }
}

impl<const N: usize> Field<f64, N> for Callable<'_, N> {
    fn value(&self, point: &SVector<f64, N>) -> f64 {
        if self.error.borrow().is_some() {
            return f64::NAN;
        }
        let py = self.f.py();
        let arg = Array1::from_iter(point.iter().copied()).into_pyarray(py);
        match self.f.call1((arg,)).and_then(|v| v.extract::<f64>()) {
            Ok(v) => v,
            Err(e) => {
                *self.error.borrow_mut() = Some(e);
                f64::NAN
            }
        }
    }
}

/// Makes a numpy-returning closure's error from an [`ArrayIn`]'s shape (re-exported for
/// the law module).
pub fn shape_error(name: &str, expected: usize, got: usize) -> PyErr {
    PyValueError::new_err(format!("{name} must have {expected} words, got {got}"))
}
