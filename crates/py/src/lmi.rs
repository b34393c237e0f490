//! `formation.lmi`: consensus gains of linear agents by LMI (robust (5.20) and H∞) and
//! their verification (closed-loop eigenvalues at every vertex, the exact H∞ norm),
//! numpy in and out.
//!
//! The doc comments of the `#[pyfunction]`s are the Python docstrings; pyo3 hands
//! arguments over by value.
#![allow(clippy::missing_errors_doc, clippy::needless_pass_by_value)]
#![allow(rustdoc::broken_intra_doc_links)]

use formation_consensus::lmi::linalg::eigenvalues;
use formation_consensus::lmi::verify::{disagreement_matrix, hinf_norm};
use formation_consensus::lmi::{
    DesignError, HinfOptions, LaplacianSpectrum, Polytope, RobustOptions, common_lyapunov,
    design_hinf_consensus, design_robust_consensus,
};
use formation_so3::nalgebra::DMatrix;
use numpy::ndarray::{Array2, Array3};
use numpy::{Complex64, IntoPyArray, PyArray2, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::ArrayIn;

create_exception!(
    formation,
    PolytopeError,
    PyValueError,
    "An agent model was refused: mismatched shapes, a NaN entry, a negative Lipschitz constant, or a vertex whose (A_k, B) no gain can stabilize; the message names the matrix."
);
create_exception!(
    formation,
    InfeasibleError,
    PyValueError,
    "The LMIs have no solution in the search region (a certified infeasibility): no gain exists, and none is returned. The attribute-free message gives the best margin."
);

/// A 2-D float array as a matrix.
fn matrix(a: &ArrayIn<'_>, name: &str) -> PyResult<DMatrix<f64>> {
    let shape = a.shape();
    let [r, c] = *shape else {
        return Err(PyValueError::new_err(format!(
            "{name} must be a 2-D array, got shape {shape:?}"
        )));
    };
    let v = a.as_array();
    Ok(DMatrix::from_fn(r, c, |i, j| v[[i, j]]))
}

/// A stack `(p, n, n)` of square matrices.
fn stack3(a: &ArrayIn<'_>, name: &str) -> PyResult<Vec<DMatrix<f64>>> {
    let shape = a.shape();
    let [p, r, c] = *shape else {
        return Err(PyValueError::new_err(format!(
            "{name} must be a 3-D array (p, n, n) of vertices, got shape {shape:?}"
        )));
    };
    let v = a.as_array();
    Ok((0..p)
        .map(|k| DMatrix::from_fn(r, c, |i, j| v[[k, i, j]]))
        .collect())
}

fn to_numpy<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

fn design_error(e: DesignError) -> PyErr {
    match e {
        DesignError::Polytope(p) => PolytopeError::new_err(p.to_string()),
        DesignError::Infeasible { .. } => InfeasibleError::new_err(e.to_string()),
        DesignError::Spectrum(_) | DesignError::Option { .. } => {
            PyValueError::new_err(e.to_string())
        }
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// The polytope from its numpy parts.
#[allow(clippy::too_many_arguments)]
fn polytope(
    vertices: &ArrayIn<'_>,
    b: &ArrayIn<'_>,
    b1: Option<&ArrayIn<'_>>,
    lipschitz: f64,
    d: Option<&ArrayIn<'_>>,
    c: Option<&ArrayIn<'_>>,
) -> PyResult<Polytope> {
    let mut builder = Polytope::builder(stack3(vertices, "vertices")?, matrix(b, "b")?);
    if let Some(b1) = b1 {
        builder = builder.nonlinearity(matrix(b1, "b1")?, lipschitz);
    } else if lipschitz != 0.0 {
        return Err(PyValueError::new_err(format!(
            "lipschitz = {lipschitz} needs b1, the input matrix of the nonlinearity"
        )));
    }
    if let Some(d) = d {
        builder = builder.disturbance(matrix(d, "d")?);
    }
    if let Some(c) = c {
        builder = builder.performance(matrix(c, "c")?);
    }
    builder
        .build()
        .map_err(|e| PolytopeError::new_err(e.to_string()))
}

fn spectrum(lambda2: f64, lambda_max: Option<f64>) -> PyResult<LaplacianSpectrum> {
    LaplacianSpectrum::from_bounds(lambda2, lambda_max.unwrap_or(lambda2))
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// Robust consensus gain over a polytope of agent models by the vertex LMIs (5.20).
///
/// Agents ``ẋᵢ = A(ρ)xᵢ + B uᵢ + B₁ f(xᵢ)`` with ``A(ρ)`` in the convex hull of
/// ``vertices`` and ``‖f(x) − f(y)‖ ≤ lipschitz · ‖x − y‖``, under
/// ``uᵢ = k₂K Σⱼ aᵢⱼ(xᵢ − xⱼ)`` (5.7). One LMI per vertex, whatever the number of
/// agents: the network enters through ``lambda2`` only.
///
/// Returns a dict: ``p``, ``p_inv``, ``k`` (``−½BᵀP⁻¹``), ``law_gain`` (``k₂K``),
/// ``k2``, ``k3``, ``margin``, ``decay_rate`` [1/s], ``lambda2``, ``iterations``.
///
/// Raises
/// ------
/// PolytopeError
///     Mismatched shapes, NaN, a vertex no gain can stabilize.
/// InfeasibleError
///     The LMIs are infeasible (certified); no gain.
#[pyfunction(name = "robust_design")]
#[pyo3(signature = (vertices, b, *, lambda2, b1=None, lipschitz=0.0))]
pub fn robust_design_py<'py>(
    py: Python<'py>,
    vertices: ArrayIn<'py>,
    b: ArrayIn<'py>,
    lambda2: f64,
    b1: Option<ArrayIn<'py>>,
    lipschitz: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let model = polytope(&vertices, &b, b1.as_ref(), lipschitz, None, None)?;
    let network = spectrum(lambda2, None)?;
    let d = py
        .detach(|| design_robust_consensus(&model, &network, &RobustOptions::default()))
        .map_err(design_error)?;
    let out = PyDict::new(py);
    out.set_item("p", to_numpy(py, &d.p))?;
    out.set_item("p_inv", to_numpy(py, &d.p_inv))?;
    out.set_item("k", to_numpy(py, &d.k))?;
    out.set_item("law_gain", to_numpy(py, &d.law_gain()))?;
    out.set_item("k2", d.k2)?;
    out.set_item("k3", d.k3)?;
    out.set_item("margin", d.margin)?;
    out.set_item("decay_rate", d.decay_rate)?;
    out.set_item("lambda2", d.lambda2)?;
    out.set_item("iterations", d.iterations)?;
    Ok(out)
}

/// H∞ consensus gain over a polytope by the derived vertex LMI, ``γ`` minimized.
///
/// The disturbance enters as ``D ωᵢ``, the performance output is
/// ``zᵢ = C(xᵢ − x̄)``; the certified level bounds ``∫‖Z‖² ≤ γ² ∫‖Ω‖²`` from rest for
/// every model of the polytope and every ``f`` with that Lipschitz constant.
///
/// Returns a dict: ``p``, ``p_inv``, ``k``, ``law_gain``, ``k2``, ``k3``, ``gamma``,
/// ``scalings``, ``lambda2``.
///
/// Raises
/// ------
/// PolytopeError, InfeasibleError
#[pyfunction(name = "hinf_design")]
#[pyo3(signature = (vertices, b, d, c, *, lambda2, lambda_max=None, b1=None, lipschitz=0.0))]
#[allow(clippy::too_many_arguments)]
pub fn hinf_design_py<'py>(
    py: Python<'py>,
    vertices: ArrayIn<'py>,
    b: ArrayIn<'py>,
    d: ArrayIn<'py>,
    c: ArrayIn<'py>,
    lambda2: f64,
    lambda_max: Option<f64>,
    b1: Option<ArrayIn<'py>>,
    lipschitz: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let model = polytope(&vertices, &b, b1.as_ref(), lipschitz, Some(&d), Some(&c))?;
    let network = spectrum(lambda2, lambda_max)?;
    let h = py
        .detach(|| design_hinf_consensus(&model, &network, &HinfOptions::default()))
        .map_err(design_error)?;
    let out = PyDict::new(py);
    out.set_item("p", to_numpy(py, &h.p))?;
    out.set_item("p_inv", to_numpy(py, &h.p_inv))?;
    out.set_item("k", to_numpy(py, &h.k))?;
    out.set_item("law_gain", to_numpy(py, &h.law_gain()))?;
    out.set_item("k2", h.k2)?;
    out.set_item("k3", h.k3)?;
    out.set_item("gamma", h.gamma)?;
    out.set_item("scalings", h.scalings.clone().into_pyarray(py))?;
    out.set_item("lambda2", h.lambda2)?;
    Ok(out)
}

/// The exact H∞ norm of ``C (sI − A)⁻¹ D`` for a Hurwitz ``A`` (Hamiltonian bisection).
///
/// Returns ``(value, upper, frequency)``: a gain attained at ``frequency`` [rad/s]
/// within ``tol`` of the norm, and an upper bound.
///
/// Raises
/// ------
/// ValueError
///     ``A`` not Hurwitz, or mismatched shapes.
#[pyfunction(name = "hinf_norm")]
#[pyo3(signature = (a, d, c, tol=1e-9))]
pub fn hinf_norm_py(
    py: Python<'_>,
    a: ArrayIn<'_>,
    d: ArrayIn<'_>,
    c: ArrayIn<'_>,
    tol: f64,
) -> PyResult<(f64, f64, f64)> {
    let (a, d, c) = (matrix(&a, "a")?, matrix(&d, "d")?, matrix(&c, "c")?);
    let n = py
        .detach(|| hinf_norm(&a, &d, &c, tol))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((n.value, n.upper, n.frequency))
}

/// The eigenvalues of the closed-loop disagreement modes ``A_v + λₖ B G`` for every
/// vertex ``v`` and every ``λₖ`` in ``lambdas`` (``G = k₂K``, the law's gain).
///
/// Returns a complex array of shape ``(p, len(lambdas), n)``; the network is Hurwitz
/// at vertex ``v`` iff every real part in ``[v]`` is negative.
///
/// Raises
/// ------
/// ValueError
///     Mismatched shapes, or eigenvalues that could not be computed.
#[pyfunction(name = "vertex_eigenvalues")]
pub fn vertex_eigenvalues_py<'py>(
    py: Python<'py>,
    vertices: ArrayIn<'py>,
    b: ArrayIn<'py>,
    law_gain: ArrayIn<'py>,
    lambdas: Vec<f64>,
) -> PyResult<Bound<'py, numpy::PyArray3<Complex64>>> {
    let (a, b, g) = (
        stack3(&vertices, "vertices")?,
        matrix(&b, "b")?,
        matrix(&law_gain, "law_gain")?,
    );
    let n = b.nrows();
    if a.iter().any(|a| a.shape() != (n, n)) || g.shape() != (b.ncols(), n) {
        return Err(PyValueError::new_err(format!(
            "shapes: vertices must be (p, {n}, {n}) and law_gain ({}, {n}) for b of shape ({n}, {})",
            b.ncols(),
            b.ncols()
        )));
    }
    let mut out = Array3::from_elem((a.len(), lambdas.len(), n), Complex64::new(0.0, 0.0));
    for (v, av) in a.iter().enumerate() {
        for (k, lambda) in lambdas.iter().enumerate() {
            let ev = eigenvalues(&disagreement_matrix(av, &b, &g, *lambda));
            if ev.len() != n {
                return Err(PyValueError::new_err(format!(
                    "the eigenvalues of vertex {v} at λ = {lambda} could not be computed"
                )));
            }
            for (i, z) in ev.iter().enumerate() {
                out[[v, k, i]] = Complex64::new(z.re, z.im);
            }
        }
    }
    Ok(out.into_pyarray(py))
}

/// A common quadratic Lyapunov function ``xᵀPx`` of ``ẋ = Aₖx`` for every matrix of
/// ``matrices`` (shape ``(p, n, n)``), normalized to ``tr P = 1``.
///
/// Returns ``(P, margin)``.
///
/// Raises
/// ------
/// InfeasibleError
///     No common ``P`` exists.
#[pyfunction(name = "common_lyapunov")]
pub fn common_lyapunov_py<'py>(
    py: Python<'py>,
    matrices: ArrayIn<'py>,
) -> PyResult<(Bound<'py, PyArray2<f64>>, f64)> {
    let a = stack3(&matrices, "matrices")?;
    let v = py
        .detach(|| common_lyapunov(&a, 1e-9))
        .map_err(design_error)?;
    Ok((to_numpy(py, &v.p), v.margin))
}

/// Registers the functions and exception types.
///
/// # Errors
/// If one cannot be added.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("PolytopeError", py.get_type::<PolytopeError>())?;
    m.add("InfeasibleError", py.get_type::<InfeasibleError>())?;
    m.add_function(wrap_pyfunction!(robust_design_py, m)?)?;
    m.add_function(wrap_pyfunction!(hinf_design_py, m)?)?;
    m.add_function(wrap_pyfunction!(hinf_norm_py, m)?)?;
    m.add_function(wrap_pyfunction!(vertex_eigenvalues_py, m)?)?;
    m.add_function(wrap_pyfunction!(common_lyapunov_py, m)?)?;
    Ok(())
}
