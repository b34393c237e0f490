//! The attitude error functions of Chapter 3 over stacks: the trace error (3.37)–(3.38),
//! the half-angle error (3.41)–(3.43) and the weighted error of the tracking law.

use formation_so3::attitude_error::{AntipodalPolicy, ErrorEval, half_angle_error, trace_error};
use formation_so3::weighted_error::{ErrorWeight, weighted_error};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::{Array, finite_vec, rotation};
use crate::convert::{ArrayIn, Stack, broadcast, item, mat, output, put_vec3, stack};
use crate::error::{ElementError, GainError};

/// Which error function of Chapter 3.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorFn {
    /// (3.37)–(3.38).
    Trace,
    /// (3.41)–(3.43) with the policy at θ = π.
    HalfAngle(AntipodalPolicy),
}

/// Flat result buffers of an error function over a stack.
#[derive(Debug, Default, PartialEq)]
pub struct ErrorBuffers {
    /// `n` values.
    pub values: Vec<f64>,
    /// `3n` vector components.
    pub vectors: Vec<f64>,
    /// `3n` rate components.
    pub rates: Vec<f64>,
}

/// The error function `f` between `R_i` and `R_j` over broadcast stacks.
///
/// # Errors
/// The first rejected element.
#[allow(clippy::too_many_arguments)]
pub fn error_items(
    f: ErrorFn,
    n: usize,
    r_i: &Stack<'_>,
    r_j: &Stack<'_>,
    w_i: Option<&Stack<'_>>,
    w_j: Option<&Stack<'_>>,
    single: bool,
    check: bool,
) -> Result<ErrorBuffers, ElementError> {
    let (ri, _) = r_i.data.as_chunks::<9>();
    let (rj, _) = r_j.data.as_chunks::<9>();
    let zero = [[0.0; 3]];
    let wi = w_i.map_or(&zero[..], |s| s.data.as_chunks::<3>().0);
    let wj = w_j.map_or(&zero[..], |s| s.data.as_chunks::<3>().0);
    let mut values = Vec::with_capacity(n);
    let mut vectors = vec![0.0; 3 * n];
    let mut rates = vec![0.0; 3 * n];
    let (vo, _) = vectors.as_chunks_mut::<3>();
    let (ro, _) = rates.as_chunks_mut::<3>();
    let err =
        |s: &Stack<'_>, i: usize, kind| ElementError::new(s.name, i, single || s.len == 1, kind);
    for (i, (v_out, r_out)) in vo.iter_mut().zip(ro.iter_mut()).enumerate() {
        let (Some(a), Some(b), Some(x), Some(y)) =
            (item(ri, i), item(rj, i), item(wi, i), item(wj, i))
        else {
            break;
        };
        let a = rotation(a, check).map_err(|k| err(r_i, i, k))?;
        let b = rotation(b, check).map_err(|k| err(r_j, i, k))?;
        let x = finite_vec(x).map_err(|k| w_i.map_or_else(|| err(r_i, i, k), |s| err(s, i, k)))?;
        let y = finite_vec(y).map_err(|k| w_j.map_or_else(|| err(r_j, i, k), |s| err(s, i, k)))?;
        let e: ErrorEval<f64> = match f {
            ErrorFn::Trace => trace_error(&a, &b, &x, &y),
            ErrorFn::HalfAngle(p) => half_angle_error(&a, &b, &x, &y, p),
        };
        values.push(e.value);
        put_vec3(&e.vector, v_out);
        put_vec3(&e.rate, r_out);
    }
    Ok(ErrorBuffers {
        values,
        vectors,
        rates,
    })
}

/// The numpy result of an error function: `(value, vector, rate)`.
pub type ErrorTuple<'py> = (Array<'py>, Array<'py>, Array<'py>);

fn error_py<'py>(
    py: Python<'py>,
    f: ErrorFn,
    r_i: ArrayIn<'py>,
    r_j: ArrayIn<'py>,
    omega_i: Option<ArrayIn<'py>>,
    omega_j: Option<ArrayIn<'py>>,
    check: bool,
) -> PyResult<ErrorTuple<'py>> {
    let si = stack(&r_i, "R_i", &[3, 3])?;
    let sj = stack(&r_j, "R_j", &[3, 3])?;
    let wi = omega_i
        .as_ref()
        .map(|a| stack(a, "omega_i", &[3]))
        .transpose()?;
    let wj = omega_j
        .as_ref()
        .map(|a| stack(a, "omega_j", &[3]))
        .transpose()?;
    let mut all = vec![&si, &sj];
    all.extend(wi.as_ref());
    all.extend(wj.as_ref());
    let (n, single) = broadcast(&all)?;
    let ErrorBuffers {
        values: v,
        vectors: e,
        rates: r,
    } = py.detach(|| error_items(f, n, &si, &sj, wi.as_ref(), wj.as_ref(), single, check))?;
    Ok((
        output(py, v, n, single, &[])?,
        output(py, e, n, single, &[3])?,
        output(py, r, n, single, &[3])?,
    ))
}

/// Raw form of :func:`formation.so3.trace_error` (returns a plain tuple).
#[pyfunction(name = "trace_error")]
#[pyo3(signature = (r_i, r_j, /, omega_i = None, omega_j = None, *, check = true))]
#[pyo3(text_signature = "(R_i, R_j, /, omega_i=None, omega_j=None, *, check=True)")]
pub fn trace_error_py<'py>(
    py: Python<'py>,
    r_i: ArrayIn<'py>,
    r_j: ArrayIn<'py>,
    omega_i: Option<ArrayIn<'py>>,
    omega_j: Option<ArrayIn<'py>>,
    check: bool,
) -> PyResult<ErrorTuple<'py>> {
    error_py(py, ErrorFn::Trace, r_i, r_j, omega_i, omega_j, check)
}

/// Raw form of :func:`formation.so3.half_angle_error` (returns a plain tuple).
#[pyfunction(name = "half_angle_error")]
#[pyo3(signature = (r_i, r_j, /, omega_i = None, omega_j = None, *, antipodal = "printed", check = true))]
#[pyo3(
    text_signature = "(R_i, R_j, /, omega_i=None, omega_j=None, *, antipodal=\"printed\", check=True)"
)]
#[allow(clippy::too_many_arguments)]
pub fn half_angle_error_py<'py>(
    py: Python<'py>,
    r_i: ArrayIn<'py>,
    r_j: ArrayIn<'py>,
    omega_i: Option<ArrayIn<'py>>,
    omega_j: Option<ArrayIn<'py>>,
    antipodal: &str,
    check: bool,
) -> PyResult<ErrorTuple<'py>> {
    let policy = match antipodal {
        "printed" => AntipodalPolicy::Printed,
        "axis" => AntipodalPolicy::Axis,
        other => {
            return Err(PyValueError::new_err(format!(
                "antipodal must be \"printed\" or \"axis\", got {other:?}"
            )));
        }
    };
    error_py(
        py,
        ErrorFn::HalfAngle(policy),
        r_i,
        r_j,
        omega_i,
        omega_j,
        check,
    )
}

/// Flat result buffers of the weighted error over a stack.
#[derive(Debug, Default, PartialEq)]
pub struct WeightedBuffers {
    /// `n` values `Ψ`.
    pub psi: Vec<f64>,
    /// `3n` components of `e_R`.
    pub e_r: Vec<f64>,
    /// `3n` components of `ė_R`.
    pub e_r_dot: Vec<f64>,
    /// `3n` components of `e_ω`.
    pub e_omega: Vec<f64>,
}

/// The weighted tracking error (3.100)–(3.104), (3.120) over broadcast stacks.
///
/// # Errors
/// The first rejected element.
#[allow(clippy::too_many_arguments)]
pub fn weighted_items(
    weight: &ErrorWeight<f64>,
    n: usize,
    r: &Stack<'_>,
    r_ref: &Stack<'_>,
    w: Option<&Stack<'_>>,
    w_ref: Option<&Stack<'_>>,
    single: bool,
    check: bool,
) -> Result<WeightedBuffers, ElementError> {
    let (rs, _) = r.data.as_chunks::<9>();
    let (rr, _) = r_ref.data.as_chunks::<9>();
    let zero = [[0.0; 3]];
    let ws = w.map_or(&zero[..], |s| s.data.as_chunks::<3>().0);
    let wr = w_ref.map_or(&zero[..], |s| s.data.as_chunks::<3>().0);
    let mut out = WeightedBuffers {
        psi: Vec::with_capacity(n),
        e_r: vec![0.0; 3 * n],
        e_r_dot: vec![0.0; 3 * n],
        e_omega: vec![0.0; 3 * n],
    };
    let err =
        |s: &Stack<'_>, i: usize, kind| ElementError::new(s.name, i, single || s.len == 1, kind);
    let (a_out, _) = out.e_r.as_chunks_mut::<3>();
    let (b_out, _) = out.e_r_dot.as_chunks_mut::<3>();
    let (c_out, _) = out.e_omega.as_chunks_mut::<3>();
    for (i, ((a_o, b_o), c_o)) in a_out
        .iter_mut()
        .zip(b_out.iter_mut())
        .zip(c_out.iter_mut())
        .enumerate()
    {
        let (Some(a), Some(b), Some(x), Some(y)) =
            (item(rs, i), item(rr, i), item(ws, i), item(wr, i))
        else {
            break;
        };
        let a = rotation(a, check).map_err(|k| err(r, i, k))?;
        let b = rotation(b, check).map_err(|k| err(r_ref, i, k))?;
        let x = finite_vec(x).map_err(|k| w.map_or_else(|| err(r, i, k), |s| err(s, i, k)))?;
        let y =
            finite_vec(y).map_err(|k| w_ref.map_or_else(|| err(r_ref, i, k), |s| err(s, i, k)))?;
        let e = weighted_error(weight, &a, &x, &b, &y);
        out.psi.push(e.psi);
        put_vec3(&e.e_r, a_o);
        put_vec3(&e.e_r_dot, b_o);
        put_vec3(&e.e_omega, c_o);
    }
    Ok(out)
}

/// The numpy result of the weighted error: `(psi, e_R, e_R_dot, e_omega)`.
pub type WeightedTuple<'py> = (Array<'py>, Array<'py>, Array<'py>, Array<'py>);

/// Raw form of :func:`formation.so3.weighted_error` (returns a plain tuple).
#[pyfunction(name = "weighted_error")]
#[pyo3(signature = (k_p, r, r_ref, /, omega = None, omega_ref = None, *, check = true))]
#[pyo3(text_signature = "(K_p, R, R_ref, /, omega=None, omega_ref=None, *, check=True)")]
#[allow(clippy::too_many_arguments)]
pub fn weighted_error_py<'py>(
    py: Python<'py>,
    k_p: ArrayIn<'py>,
    r: ArrayIn<'py>,
    r_ref: ArrayIn<'py>,
    omega: Option<ArrayIn<'py>>,
    omega_ref: Option<ArrayIn<'py>>,
    check: bool,
) -> PyResult<WeightedTuple<'py>> {
    let sk = stack(&k_p, "K_p", &[3, 3])?;
    let (km, _) = sk.data.as_chunks::<9>();
    let k = match (sk.single, km.first()) {
        (true, Some(k)) => mat(k),
        _ => return Err(PyValueError::new_err("K_p must have shape (3, 3)")),
    };
    let weight = ErrorWeight::try_new(k).map_err(|e| GainError::new_err(e.to_string()))?;
    let sr = stack(&r, "R", &[3, 3])?;
    let srr = stack(&r_ref, "R_ref", &[3, 3])?;
    let sw = omega
        .as_ref()
        .map(|a| stack(a, "omega", &[3]))
        .transpose()?;
    let swr = omega_ref
        .as_ref()
        .map(|a| stack(a, "omega_ref", &[3]))
        .transpose()?;
    let mut all = vec![&sr, &srr];
    all.extend(sw.as_ref());
    all.extend(swr.as_ref());
    let (n, single) = broadcast(&all)?;
    let b = py.detach(|| {
        weighted_items(
            &weight,
            n,
            &sr,
            &srr,
            sw.as_ref(),
            swr.as_ref(),
            single,
            check,
        )
    })?;
    Ok((
        output(py, b.psi, n, single, &[])?,
        output(py, b.e_r, n, single, &[3])?,
        output(py, b.e_r_dot, n, single, &[3])?,
        output(py, b.e_omega, n, single, &[3])?,
    ))
}
