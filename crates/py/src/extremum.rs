//! `formation.extremum`: extremum seeking, cooperative source seeking and motion
//! camouflage (Sections 4.3–4.6) from Python.
//!
//! - building blocks: first-order filters (continuous and exactly discretized),
//!   dithers and their demodulation, the network condition (4.112), (4.117), `J₀`/`J₁`,
//!   the camouflage index (4.131), the averaged orbit (4.128), the gain (4.146);
//! - fields: a scenario's `[field]` table (quadratic, Gaussian, grid, sum) or a Python
//!   callable ([`field::FieldPy`]);
//! - laws: one class, built from the same `[law]` table a scenario has, called on flat
//!   word arrays and run closed loop on one vehicle in a field ([`law`]).
//!
//! Scenarios of the seeking kinds run through `formation.sim`.
#![allow(clippy::missing_errors_doc, clippy::needless_pass_by_value)]

pub mod field;
pub mod law;
pub mod words;

use formation_extremum::bessel::{bessel_j0, bessel_j1};
use formation_extremum::camouflage::bound::camouflage_gain;
use formation_extremum::camouflage::camouflage_index;
use formation_extremum::dither::{Dither, network_excitation};
use formation_extremum::filter::{HighPass, LowPass};
use formation_extremum::unicycle::orbit::OrbitParameters;
use formation_sim::kinds::holonomic_seeker::DitherSpec;
use formation_so3::nalgebra::SVector;
use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{ArrayIn, output, stack};
use crate::error::GainError;
use field::FieldPy;
use law::{Agent, LawOptions, RunSpec};

type Array1Py<'py> = Bound<'py, numpy::PyArray1<f64>>;

fn gain_err(e: impl std::fmt::Display) -> PyErr {
    GainError::new_err(e.to_string())
}

/// Every entry of `a` as a flat vector, and its shape.
fn flat(a: &ArrayIn<'_>) -> (Vec<f64>, Vec<usize>) {
    (a.as_array().iter().copied().collect(), a.shape().to_vec())
}

/// `f` applied elementwise, in `a`'s shape (a float for a 0-d input).
fn map_array<'py>(
    py: Python<'py>,
    a: &ArrayIn<'py>,
    f: impl Fn(f64) -> f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (v, shape) = flat(a);
    let out: Vec<f64> = v.into_iter().map(f).collect();
    if shape.is_empty() {
        return Ok(out
            .first()
            .copied()
            .unwrap_or(f64::NAN)
            .into_pyobject(py)?
            .into_any());
    }
    let arr = numpy::ndarray::ArrayD::from_shape_vec(numpy::ndarray::IxDyn(&shape), out)
        .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))?;
    Ok(arr.into_pyarray(py).into_any())
}

/// `J₀(x)`, elementwise.
#[pyfunction(name = "bessel_j0")]
pub fn bessel_j0_py<'py>(py: Python<'py>, x: ArrayIn<'py>) -> PyResult<Bound<'py, PyAny>> {
    map_array(py, &x, bessel_j0)
}

/// `J₁(x)`, elementwise.
#[pyfunction(name = "bessel_j1")]
pub fn bessel_j1_py<'py>(py: Python<'py>, x: ArrayIn<'py>) -> PyResult<Bound<'py, PyAny>> {
    map_array(py, &x, bessel_j1)
}

/// `(P, I)` of (4.131) for relative positions and velocities `(D,)` or `(M, D)`,
/// `D` 2 or 3.
#[pyfunction(name = "camouflage_index")]
pub fn camouflage_index_py<'py>(
    py: Python<'py>,
    relative_position: ArrayIn<'py>,
    relative_velocity: ArrayIn<'py>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let d = relative_position.shape().last().copied().unwrap_or(0);
    if !(d == 2 || d == 3) {
        return Err(PyValueError::new_err(format!(
            "relative_position must have 2 or 3 coordinates, got shape {:?}",
            relative_position.shape()
        )));
    }
    let r = stack(&relative_position, "relative_position", &[d])?;
    let v = stack(&relative_velocity, "relative_velocity", &[d])?;
    let (n, single) = crate::convert::broadcast(&[&r, &v])?;
    let (mut p, mut i) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let pick = |s: &crate::convert::Stack<'_>| {
            let j = if s.len == 1 { 0 } else { k };
            s.data
                .get(j * d..(j + 1) * d)
                .map(<[f64]>::to_vec)
                .unwrap_or_default()
        };
        let (a, b) = (pick(&r), pick(&v));
        let m = if d == 2 {
            camouflage_index(
                &SVector::<f64, 2>::from_column_slice(&a),
                &SVector::<f64, 2>::from_column_slice(&b),
            )
        } else {
            camouflage_index(
                &SVector::<f64, 3>::from_column_slice(&a),
                &SVector::<f64, 3>::from_column_slice(&b),
            )
        };
        let m = m.map_err(|e| {
            PyValueError::new_err(if single {
                e.to_string()
            } else {
                format!("element {k}: {e}")
            })
        })?;
        p.push(m.alignment);
        i.push(m.index);
    }
    if single {
        let f = |x: &[f64]| -> PyResult<Bound<'py, PyAny>> {
            Ok(x.first()
                .copied()
                .unwrap_or(f64::NAN)
                .into_pyobject(py)?
                .into_any())
        };
        return Ok((f(&p)?, f(&i)?));
    }
    Ok((
        output(py, p, n, false, &[])?.into_any(),
        output(py, i, n, false, &[])?.into_any(),
    ))
}

/// The averaged orbit (4.128) of one source-seeking unicycle and its stability.
#[pyfunction(name = "averaged_orbit")]
#[pyo3(signature = (*, speed, amplitude, steering, damping, high_pass, curvature, offset))]
#[allow(clippy::too_many_arguments)]
pub fn averaged_orbit_py(
    py: Python<'_>,
    speed: f64,
    amplitude: f64,
    steering: f64,
    damping: f64,
    high_pass: f64,
    curvature: f64,
    offset: f64,
) -> PyResult<Bound<'_, PyDict>> {
    let p = OrbitParameters {
        speed,
        amplitude,
        steering,
        damping,
        high_pass,
        curvature,
        offset,
    };
    let eq = p.equilibrium().map_err(gain_err)?;
    let (a2, a1, a0) = p.characteristic().map_err(gain_err)?;
    let j = p.jacobian().map_err(gain_err)?;
    let d = PyDict::new(py);
    d.set_item("radius", eq.radius)?;
    d.set_item("filter", eq.filter)?;
    d.set_item("stable", p.is_stable().map_err(gain_err)?)?;
    d.set_item("characteristic", (a2, a1, a0))?;
    let rows: Vec<f64> = j.transpose().iter().copied().collect();
    d.set_item("jacobian", output(py, rows, 3, false, &[3])?)?;
    d.set_item("damping_condition", p.damping_condition())?;
    Ok(d)
}

/// `k₁` of (4.146) for the speed ratio `ν`, the radius `r̄` and the margin `c̄`.
#[pyfunction(name = "camouflage_gain")]
pub fn camouflage_gain_py(ratio: f64, radius: f64, margin: f64) -> PyResult<f64> {
    camouflage_gain(ratio, radius, margin).map_err(gain_err)
}

/// A first-order filter: low-pass `ω/(s + ω)` or high-pass `s/(s + ω)`.
#[pyclass(name = "Filter", module = "formation._formation", frozen)]
#[derive(Clone, Copy, Debug)]
pub struct FilterPy {
    high: bool,
    low: LowPass<f64>,
    high_pass: HighPass<f64>,
}

#[pymethods]
impl FilterPy {
    /// ``kind`` is ``"low_pass"`` or ``"high_pass"``, ``cutoff`` ω > 0 [rad/s].
    #[new]
    #[pyo3(signature = (kind, cutoff))]
    fn new(kind: &str, cutoff: f64) -> PyResult<Self> {
        let high = match kind {
            "low_pass" => false,
            "high_pass" => true,
            other => {
                return Err(PyValueError::new_err(format!(
                    "kind {other:?}: expected \"low_pass\" or \"high_pass\""
                )));
            }
        };
        Ok(Self {
            high,
            low: LowPass::try_new(cutoff).map_err(gain_err)?,
            high_pass: HighPass::try_new(cutoff).map_err(gain_err)?,
        })
    }

    /// The state's rate ``ẋ = ω (u − x)`` (both kinds), elementwise.
    fn rate<'py>(
        &self,
        py: Python<'py>,
        state: f64,
        input: ArrayIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = self.low;
        map_array(py, &input, |u| f.rate(&state, &u))
    }

    /// The output: the state (low-pass) or ``u − x`` (high-pass).
    fn output(&self, state: f64, input: f64) -> f64 {
        if self.high {
            self.high_pass.output(&state, &input)
        } else {
            self.low.output(&state)
        }
    }

    /// One step of the exact discretization for the step ``h`` [s], the input held:
    /// ``(state, output)`` after it.
    fn step(&self, h: f64, state: f64, input: f64) -> PyResult<(f64, f64)> {
        if self.high {
            let d = self.high_pass.discretize(h).map_err(gain_err)?;
            Ok(d.step(&state, &input))
        } else {
            let d = self.low.discretize(h).map_err(gain_err)?;
            let x = d.step(&state, &input);
            Ok((x, x))
        }
    }

    /// The state at rest on the input.
    fn at_rest(&self, input: f64) -> f64 {
        self.low.at_rest(&input)
    }
}

/// The dither of one agent in the plane or in space.
#[derive(Clone, Copy, Debug)]
enum AnyDither {
    Plane(Dither<f64, 2>),
    Space(Dither<f64, 3>),
}

/// A dither: a tone per coordinate, each optional (native base of
/// ``formation.extremum.Dither``).
#[pyclass(name = "Dither", module = "formation._formation", frozen)]
#[derive(Clone, Copy, Debug)]
pub struct DitherPy {
    dither: AnyDither,
}

#[pymethods]
impl DitherPy {
    /// The dither of a scenario's ``law.dither`` entry (JSON: ``{"x": tone, …}``) in
    /// ``dimension`` coordinates.
    #[new]
    #[pyo3(signature = (spec, /, dimension))]
    fn new(spec: &str, dimension: usize) -> PyResult<Self> {
        let spec: DitherSpec = serde_json::from_str(spec)
            .map_err(|e| PyValueError::new_err(format!("dither: {e}")))?;
        let bad = |(c, e): (String, String)| {
            GainError::new_err(if c.is_empty() { e } else { format!("{c}: {e}") })
        };
        let dither = match dimension {
            2 => AnyDither::Plane(spec.build::<2>().map_err(bad)?),
            3 => AnyDither::Space(spec.build::<3>().map_err(bad)?),
            d => {
                return Err(PyValueError::new_err(format!(
                    "dimension = {d}: expected 2 or 3"
                )));
            }
        };
        Ok(Self { dither })
    }

    /// The number of coordinates.
    #[getter]
    fn dimension(&self) -> usize {
        match self.dither {
            AnyDither::Plane(_) => 2,
            AnyDither::Space(_) => 3,
        }
    }

    /// The probe ``S(t)``: ``(D,)`` for a float ``t``, ``(T, D)`` for ``(T,)``.
    fn probe<'py>(&self, py: Python<'py>, t: ArrayIn<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_time(py, &t, |d, t| match d {
            AnyDither::Plane(d) => d.probe(t).iter().copied().collect(),
            AnyDither::Space(d) => d.probe(t).iter().copied().collect(),
        })
    }

    /// ``Ṡ(t)``.
    fn probe_rate<'py>(&self, py: Python<'py>, t: ArrayIn<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_time(py, &t, |d, t| match d {
            AnyDither::Plane(d) => d.probe_rate(t).iter().copied().collect(),
            AnyDither::Space(d) => d.probe_rate(t).iter().copied().collect(),
        })
    }

    /// The gradient demodulation ``M(t)`` (``avg M Sᵀ = Π``).
    fn demodulation<'py>(&self, py: Python<'py>, t: ArrayIn<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.per_time(py, &t, |d, t| match d {
            AnyDither::Plane(d) => d.demodulation(t).iter().copied().collect(),
            AnyDither::Space(d) => d.demodulation(t).iter().copied().collect(),
        })
    }

    /// The Hessian demodulation ``N(t)`` row by row: ``(D, D)`` or ``(T, D, D)``.
    fn hessian_demodulation<'py>(
        &self,
        py: Python<'py>,
        t: ArrayIn<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let d = self.dimension();
        let (times, shape) = flat(&t);
        let mut out = Vec::with_capacity(times.len() * d * d);
        for t in &times {
            match self.dither {
                AnyDither::Plane(x) => out.extend(x.hessian_demodulation(*t).transpose().iter()),
                AnyDither::Space(x) => out.extend(x.hessian_demodulation(*t).transpose().iter()),
            }
        }
        Ok(output(py, out, times.len(), shape.is_empty(), &[d, d])?.into_any())
    }

    /// The diagonal of ``χ = avg S Sᵀ`` (4.110).
    fn excitation<'py>(&self, py: Python<'py>) -> Array1Py<'py> {
        let v: Vec<f64> = match self.dither {
            AnyDither::Plane(d) => d.excitation().iter().copied().collect(),
            AnyDither::Space(d) => d.excitation().iter().copied().collect(),
        };
        Array1::from_vec(v).into_pyarray(py)
    }

    /// Raises ``ValueError`` unless the tones allow Hessian estimation (Newton seeking).
    fn check_hessian_estimation(&self) -> PyResult<()> {
        match self.dither {
            AnyDither::Plane(d) => d.check_hessian_estimation(),
            AnyDither::Space(d) => d.check_hessian_estimation(),
        }
        .map_err(gain_err)
    }
}

impl DitherPy {
    fn per_time<'py>(
        &self,
        py: Python<'py>,
        t: &ArrayIn<'py>,
        f: impl Fn(AnyDither, f64) -> Vec<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (times, shape) = flat(t);
        let d = self.dimension();
        let mut out = Vec::with_capacity(times.len() * d);
        for t in &times {
            out.extend(f(self.dither, *t));
        }
        Ok(output(py, out, times.len(), shape.is_empty(), &[d])?.into_any())
    }
}

/// Raises ``ValueError`` naming the first coordinate no dither of the network probes
/// (the condition Σχᵢ > 0 of (4.112), Σ Πᵢ > 0 of (4.117)).
#[pyfunction(name = "network_excitation")]
pub fn network_excitation_py(dithers: Vec<PyRef<'_, DitherPy>>) -> PyResult<()> {
    let plane: Vec<Dither<f64, 2>> = dithers
        .iter()
        .filter_map(|d| match d.dither {
            AnyDither::Plane(x) => Some(x),
            AnyDither::Space(_) => None,
        })
        .collect();
    let space: Vec<Dither<f64, 3>> = dithers
        .iter()
        .filter_map(|d| match d.dither {
            AnyDither::Space(x) => Some(x),
            AnyDither::Plane(_) => None,
        })
        .collect();
    let r = match (plane.is_empty(), space.is_empty()) {
        (false, true) => network_excitation(&plane),
        (true, false) => network_excitation(&space),
        (true, true) => return Err(PyValueError::new_err("dithers: no dither given")),
        (false, false) => {
            return Err(PyValueError::new_err(
                "dithers: all of one dimension (plane or space)",
            ));
        }
    };
    r.map_err(|e| PyValueError::new_err(e.to_string()))
}

/// An extremum-seeking or camouflage law (native base of the classes of
/// ``formation.extremum``).
#[pyclass(name = "SeekingLaw", module = "formation._formation", frozen)]
pub struct SeekingLawPy {
    agent: Box<dyn Agent>,
}

impl std::fmt::Debug for SeekingLawPy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SeekingLaw")
            .field("kind", &self.agent.kind())
            .finish_non_exhaustive()
    }
}

fn words_of(a: Option<&ArrayIn<'_>>) -> Vec<f64> {
    a.map(|a| flat(a).0).unwrap_or_default()
}

/// `(weight, message words)` of the neighbours: `(M, L)` messages and `(M,)` weights.
fn neighbours(
    m: Option<&ArrayIn<'_>>,
    w: Option<&ArrayIn<'_>>,
) -> PyResult<(Vec<f64>, Vec<f64>, usize)> {
    match (m, w) {
        (None, None) => Ok((Vec::new(), Vec::new(), 0)),
        (Some(m), Some(w)) => {
            let (mv, ms) = flat(m);
            let (wv, _) = flat(w);
            let rows = ms.first().copied().unwrap_or(0);
            if ms.len() != 2 || rows != wv.len() {
                return Err(PyValueError::new_err(format!(
                    "neighbours must be (M, L) with one weight each in weights (M,), got {ms:?} and {} weights",
                    wv.len()
                )));
            }
            let len = ms.get(1).copied().unwrap_or(0);
            Ok((mv, wv, len))
        }
        _ => Err(PyTypeError::new_err("neighbours and weights go together")),
    }
}

#[pymethods]
impl SeekingLawPy {
    /// The law of the ``[law]`` table ``spec`` (JSON) for agent ``agent``, of a vehicle
    /// in ``dimension`` coordinates.
    #[new]
    #[pyo3(signature = (spec, /, dimension = 2, *, agent = 0, blind = false, speed = None, evader_speed = None))]
    fn new(
        spec: &str,
        dimension: usize,
        agent: u32,
        blind: bool,
        speed: Option<f64>,
        evader_speed: Option<f64>,
    ) -> PyResult<Self> {
        let o = LawOptions {
            dimension,
            agent,
            blind,
            speed,
            evader_speed,
        };
        Ok(Self {
            agent: law::build(spec, &o).map_err(GainError::new_err)?,
        })
    }

    /// The law's name.
    #[getter]
    fn kind(&self) -> &'static str {
        self.agent.kind()
    }

    /// The names of the state, input, estimate, message and command words.
    #[getter]
    fn names<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let n = self.agent.names();
        let d = PyDict::new(py);
        d.set_item("state", &n.state)?;
        d.set_item("input", &n.input)?;
        d.set_item("estimate", &n.estimate)?;
        d.set_item("message", &n.message)?;
        d.set_item("command", &n.command)?;
        Ok(d)
    }

    /// ``(command, estimate_rate)`` at time ``t`` from flat word arrays.
    #[pyo3(signature = (t, state, input = None, estimate = None, neighbours = None, weights = None))]
    #[allow(clippy::too_many_arguments)]
    fn output<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        state: ArrayIn<'py>,
        input: Option<ArrayIn<'py>>,
        estimate: Option<ArrayIn<'py>>,
        neighbours: Option<ArrayIn<'py>>,
        weights: Option<ArrayIn<'py>>,
    ) -> PyResult<(Array1Py<'py>, Array1Py<'py>)> {
        let (mv, wv, len) = self::neighbours(neighbours.as_ref(), weights.as_ref())?;
        let heard: Vec<(f64, &[f64])> = wv
            .iter()
            .enumerate()
            .map(|(k, w)| (*w, mv.get(k * len..(k + 1) * len).unwrap_or(&[])))
            .collect();
        let (u, r) = self
            .agent
            .output(
                t,
                &flat(&state).0,
                &words_of(input.as_ref()),
                &words_of(estimate.as_ref()),
                &heard,
            )
            .map_err(PyValueError::new_err)?;
        Ok((
            Array1::from_vec(u).into_pyarray(py),
            Array1::from_vec(r).into_pyarray(py),
        ))
    }

    /// One step of the agent's computer from ``t`` over ``step`` [s]: ``(command,
    /// estimate)``, the command at ``t`` and the estimates at ``t + step``, integrated
    /// by RK4 with the state, the reading ``input`` and the neighbours held.
    #[pyo3(signature = (t, state, input = None, estimate = None, neighbours = None, weights = None, *, step))]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        state: ArrayIn<'py>,
        input: Option<ArrayIn<'py>>,
        estimate: Option<ArrayIn<'py>>,
        neighbours: Option<ArrayIn<'py>>,
        weights: Option<ArrayIn<'py>>,
        step: f64,
    ) -> PyResult<(Array1Py<'py>, Array1Py<'py>)> {
        let (mv, wv, len) = self::neighbours(neighbours.as_ref(), weights.as_ref())?;
        let heard: Vec<(f64, &[f64])> = wv
            .iter()
            .enumerate()
            .map(|(k, w)| (*w, mv.get(k * len..(k + 1) * len).unwrap_or(&[])))
            .collect();
        let (u, e) = self
            .agent
            .step(
                t,
                step,
                &flat(&state).0,
                &words_of(input.as_ref()),
                &words_of(estimate.as_ref()),
                &heard,
            )
            .map_err(PyValueError::new_err)?;
        Ok((
            Array1::from_vec(u).into_pyarray(py),
            Array1::from_vec(e).into_pyarray(py),
        ))
    }

    /// The message the agent broadcasts (a sensing law's carries the reading ``input``).
    #[pyo3(signature = (state, estimate = None, input = None))]
    fn broadcast<'py>(
        &self,
        py: Python<'py>,
        state: ArrayIn<'py>,
        estimate: Option<ArrayIn<'py>>,
        input: Option<ArrayIn<'py>>,
    ) -> PyResult<Array1Py<'py>> {
        let m = self
            .agent
            .broadcast(
                &flat(&state).0,
                &words_of(estimate.as_ref()),
                &words_of(input.as_ref()),
            )
            .map_err(PyValueError::new_err)?;
        Ok(Array1::from_vec(m).into_pyarray(py))
    }

    /// The estimates at rest on the first input (``guess``: the initial estimate of the
    /// extremum, default the position).
    #[pyo3(signature = (state, input = None, guess = None, neighbours = None, weights = None))]
    fn initial_estimate<'py>(
        &self,
        py: Python<'py>,
        state: ArrayIn<'py>,
        input: Option<ArrayIn<'py>>,
        guess: Option<ArrayIn<'py>>,
        neighbours: Option<ArrayIn<'py>>,
        weights: Option<ArrayIn<'py>>,
    ) -> PyResult<Array1Py<'py>> {
        let (mv, wv, len) = self::neighbours(neighbours.as_ref(), weights.as_ref())?;
        let heard: Vec<(f64, &[f64])> = wv
            .iter()
            .enumerate()
            .map(|(k, w)| (*w, mv.get(k * len..(k + 1) * len).unwrap_or(&[])))
            .collect();
        let g = guess.as_ref().map(|g| flat(g).0);
        let e = self
            .agent
            .start(
                &flat(&state).0,
                &words_of(input.as_ref()),
                g.as_deref(),
                &heard,
            )
            .map_err(PyValueError::new_err)?;
        Ok(Array1::from_vec(e).into_pyarray(py))
    }

    /// One vehicle under the law in ``field`` for ``duration`` [s] at the step ``step``,
    /// the field read at every Runge–Kutta stage; a dict of ``t`` (T,), ``state``
    /// (T, S), ``command`` (T, C), ``estimate`` (T, K), ``reading`` (T,).
    #[pyo3(signature = (field, state, *, duration, step, estimate = None, every = 1, speed = None))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &self,
        py: Python<'py>,
        field: PyRef<'py, FieldPy>,
        state: ArrayIn<'py>,
        duration: f64,
        step: f64,
        estimate: Option<ArrayIn<'py>>,
        every: u64,
        speed: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(step.is_finite() && step > 0.0) {
            return Err(PyValueError::new_err(format!(
                "step = {step}: expected a finite step > 0 in s"
            )));
        }
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "duration = {duration}: expected a finite duration ≥ 0 in s"
            )));
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let steps = (duration / step).round() as u64;
        let spec = RunSpec {
            steps,
            step,
            every: every.max(1),
            speed,
        };
        let e = estimate.as_ref().map(|e| flat(e).0);
        let trace = self
            .agent
            .run(py, &field, &flat(&state).0, e.as_deref(), &spec)?;
        let n = self.agent.names();
        let rows = trace.t.len();
        let d = PyDict::new(py);
        d.set_item("t", Array1::from_vec(trace.t).into_pyarray(py))?;
        d.set_item(
            "state",
            output(py, trace.state, rows, false, &[n.state.len()])?,
        )?;
        d.set_item(
            "command",
            output(py, trace.command, rows, false, &[n.command.len()])?,
        )?;
        d.set_item(
            "estimate",
            output(py, trace.estimate, rows, false, &[n.estimate.len()])?,
        )?;
        d.set_item("reading", Array1::from_vec(trace.reading).into_pyarray(py))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("SeekingLaw(kind={:?})", self.agent.kind())
    }
}

/// Registers the classes and functions of this module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<FieldPy>()?;
    m.add_class::<FilterPy>()?;
    m.add_class::<DitherPy>()?;
    m.add_class::<SeekingLawPy>()?;
    m.add_function(wrap_pyfunction!(bessel_j0_py, m)?)?;
    m.add_function(wrap_pyfunction!(bessel_j1_py, m)?)?;
    m.add_function(wrap_pyfunction!(camouflage_index_py, m)?)?;
    m.add_function(wrap_pyfunction!(camouflage_gain_py, m)?)?;
    m.add_function(wrap_pyfunction!(averaged_orbit_py, m)?)?;
    m.add_function(wrap_pyfunction!(network_excitation_py, m)?)?;
    Ok(())
}
