//! The geometric tracking law with unknown time-varying inertia, (3.108) with the
//! adaptation (3.116), (3.137) or (3.154), as the Python class
//! `formation.attitude.GeometricTracking`.
//!
//! The number `N` of inertia terms `I = I₀ + Σψᵢ Iᵢ` (3.92) is a const generic in the
//! core; Python chooses it at run time through the length of `k` (`N + 1 ≤ 4`).
#![allow(clippy::missing_errors_doc, clippy::needless_pass_by_value)]
#![allow(rustdoc::broken_intra_doc_links)]

use formation_so3::nalgebra::{Matrix3, Vector3};
use formation_so3::rigid_body::RigidBodyState;
use formation_so3::tracking::{
    InertiaBounds, InertiaSignals, PerTerm, Reference, TrackingAdaptation, TrackingGains, lyapunov,
    torque,
};
use formation_so3::weighted_error::{ErrorWeight, weighted_error};
use numpy::PyArrayDyn;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::{ArrayIn, finite, mat, output, put_mat, put_vec3, stack, vec3};
use crate::error::GainError;
use crate::so3::rotation;

type Array<'py> = Bound<'py, PyArrayDyn<f64>>;

/// Validated gains for `N` inertia terms.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Gains {
    N0(TrackingGains<f64, 0>),
    N1(TrackingGains<f64, 1>),
    N2(TrackingGains<f64, 2>),
    N3(TrackingGains<f64, 3>),
}

fn per_term<const N: usize>(name: &str, v: &[f64]) -> PyResult<PerTerm<f64, N>> {
    let (rigid, rest) = v
        .split_first()
        .ok_or_else(|| PyValueError::new_err(format!("{name} must hold N + 1 ≥ 1 values")))?;
    let terms: [f64; N] = rest.try_into().map_err(|_| {
        PyValueError::new_err(format!(
            "{name} must hold N + 1 = {} values (one per inertia term), got {}",
            N + 1,
            v.len()
        ))
    })?;
    Ok(PerTerm {
        rigid: *rigid,
        terms,
    })
}

#[allow(clippy::too_many_arguments)]
fn build<const N: usize>(
    weight: ErrorWeight<f64>,
    b1: f64,
    d1: f64,
    b2: Option<f64>,
    bounds: InertiaBounds<f64>,
    k: &[f64],
    adaptation: &str,
    sigma0: Option<&[f64]>,
    m0: Option<&[f64]>,
    epsilon: Option<&[f64]>,
) -> PyResult<TrackingGains<f64, N>> {
    fn need<'a>(adaptation: &str, name: &str, v: Option<&'a [f64]>) -> PyResult<&'a [f64]> {
        v.ok_or_else(|| PyTypeError::new_err(format!("adaptation {adaptation:?} needs `{name}`")))
    }
    let adaptation = match adaptation {
        "gradient" => TrackingAdaptation::Gradient,
        "sigma" => TrackingAdaptation::SigmaModification {
            sigma0: per_term("sigma0", need(adaptation, "sigma0", sigma0)?)?,
            m0: per_term("m0", need(adaptation, "m0", m0)?)?,
        },
        "projection" => TrackingAdaptation::Projection {
            epsilon: per_term("epsilon", need(adaptation, "epsilon", epsilon)?)?,
        },
        other => {
            return Err(PyValueError::new_err(format!(
                "adaptation must be \"gradient\", \"sigma\" or \"projection\", got {other:?}"
            )));
        }
    };
    let k = per_term("k", k)?;
    let g = match b2 {
        Some(b2) => TrackingGains::try_new(weight, b1, d1, b2, bounds, k, adaptation),
        None => TrackingGains::with_thesis_b2(weight, b1, d1, bounds, k, adaptation),
    };
    g.map_err(|e| GainError::new_err(e.to_string()))
}

fn matrices(a: &ArrayIn<'_>, name: &'static str, n: usize) -> PyResult<Vec<Matrix3<f64>>> {
    let s = stack(a, name, &[3, 3])?;
    if s.single || s.len != n {
        let got = if s.single { 1 } else { s.len };
        return Err(PyValueError::new_err(format!(
            "{name} must be a stack of N + 1 = {n} matrices (I₀, I₁, …), got {got}"
        )));
    }
    let (ms, _) = s.data.as_chunks::<9>();
    ms.iter()
        .enumerate()
        .map(|(i, m)| {
            if finite(m) {
                Ok(mat(m))
            } else {
                Err(PyValueError::new_err(format!(
                    "{name}[{i}] has a NaN or infinite entry"
                )))
            }
        })
        .collect()
}

fn vector(a: &ArrayIn<'_>, name: &'static str) -> PyResult<Vector3<f64>> {
    let s = stack(a, name, &[3])?;
    let (v, _) = s.data.as_chunks::<3>();
    match (s.single, v.first()) {
        (true, Some(v)) if finite(v) => Ok(vec3(v)),
        (true, Some(_)) => Err(PyValueError::new_err(format!(
            "{name} has a NaN or infinite entry"
        ))),
        _ => Err(PyValueError::new_err(format!(
            "{name} must have shape (3,)"
        ))),
    }
}

fn attitude(a: &ArrayIn<'_>, name: &'static str) -> PyResult<formation_so3::SO3<f64>> {
    let s = stack(a, name, &[3, 3])?;
    let (m, _) = s.data.as_chunks::<9>();
    match (s.single, m.first()) {
        (true, Some(m)) => {
            rotation(m, true).map_err(|k| crate::error::ElementError::new(name, 0, true, k).into())
        }
        _ => Err(PyValueError::new_err(format!(
            "{name} must have shape (3, 3)"
        ))),
    }
}

fn scalars<const N: usize>(v: &[f64], name: &str) -> PyResult<[f64; N]> {
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name} has a non-finite entry {x}"
        )));
    }
    v.try_into().map_err(|_| {
        PyValueError::new_err(format!("{name} must hold N = {N} values, got {}", v.len()))
    })
}

fn terms<const N: usize>(m: &[Matrix3<f64>]) -> PyResult<PerTerm<Matrix3<f64>, N>> {
    let (rigid, rest) = m
        .split_first()
        .ok_or_else(|| PyValueError::new_err("no inertia terms"))?;
    let terms: [Matrix3<f64>; N] = rest
        .try_into()
        .map_err(|_| PyValueError::new_err(format!("expected N + 1 = {} matrices", N + 1)))?;
    Ok(PerTerm {
        rigid: *rigid,
        terms,
    })
}

fn flatten<const N: usize>(p: &PerTerm<Matrix3<f64>, N>) -> Vec<Matrix3<f64>> {
    let mut v = vec![p.rigid];
    v.extend_from_slice(&p.terms);
    v
}

/// The tracking law (3.108) with its adaptation; native base of
/// ``formation.attitude.GeometricTracking``.
#[pyclass(name = "TrackingLaw", module = "formation._formation", frozen)]
#[derive(Clone, Debug)]
pub struct TrackingLawPy {
    gains: Gains,
}

macro_rules! each {
    ($g:expr, $gains:ident => $body:expr) => {
        match $g {
            Gains::N0($gains) => $body,
            Gains::N1($gains) => $body,
            Gains::N2($gains) => $body,
            Gains::N3($gains) => $body,
        }
    };
}

#[pymethods]
impl TrackingLawPy {
    #[new]
    #[pyo3(signature = (k_p, *, b1, d1, sigma_min, sigma_max, k, b2 = None, adaptation = "gradient", sigma0 = None, m0 = None, epsilon = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        k_p: ArrayIn<'_>,
        b1: f64,
        d1: f64,
        sigma_min: f64,
        sigma_max: f64,
        k: Vec<f64>,
        b2: Option<f64>,
        adaptation: &str,
        sigma0: Option<Vec<f64>>,
        m0: Option<Vec<f64>>,
        epsilon: Option<Vec<f64>>,
    ) -> PyResult<Self> {
        let sk = stack(&k_p, "K_p", &[3, 3])?;
        let (km, _) = sk.data.as_chunks::<9>();
        let kp = match (sk.single, km.first()) {
            (true, Some(m)) => mat(m),
            _ => return Err(PyValueError::new_err("K_p must have shape (3, 3)")),
        };
        let weight = ErrorWeight::try_new(kp).map_err(|e| GainError::new_err(e.to_string()))?;
        let bounds = InertiaBounds {
            sigma_min,
            sigma_max,
        };
        let (s0, m, e) = (sigma0.as_deref(), m0.as_deref(), epsilon.as_deref());
        let gains = match k.len() {
            1 => Gains::N0(build(weight, b1, d1, b2, bounds, &k, adaptation, s0, m, e)?),
            2 => Gains::N1(build(weight, b1, d1, b2, bounds, &k, adaptation, s0, m, e)?),
            3 => Gains::N2(build(weight, b1, d1, b2, bounds, &k, adaptation, s0, m, e)?),
            4 => Gains::N3(build(weight, b1, d1, b2, bounds, &k, adaptation, s0, m, e)?),
            n => {
                return Err(PyValueError::new_err(format!(
                    "k must hold N + 1 adaptation gains for N = 0…3 inertia terms, got {n}"
                )));
            }
        };
        Ok(Self { gains })
    }

    /// The number N of time-varying inertia terms.
    #[getter]
    fn terms(&self) -> usize {
        match &self.gains {
            Gains::N0(_) => 0,
            Gains::N1(_) => 1,
            Gains::N2(_) => 2,
            Gains::N3(_) => 3,
        }
    }

    /// The gain ``b₂`` in use (given, or from (3.126)).
    #[getter]
    fn b2(&self) -> f64 {
        each!(&self.gains, g => g.b2())
    }

    /// The moment ``M`` (3.108) \[N·m\] and the estimate rates ``Î̇ᵢ`` (N + 1, 3, 3).
    #[pyo3(signature = (r, omega, r_ref, omega_ref, omega_ref_dot, i_hat, psi = Vec::new(), psi_dot = Vec::new()))]
    #[allow(clippy::too_many_arguments)]
    fn torque<'py>(
        &self,
        py: Python<'py>,
        r: ArrayIn<'py>,
        omega: ArrayIn<'py>,
        r_ref: ArrayIn<'py>,
        omega_ref: ArrayIn<'py>,
        omega_ref_dot: ArrayIn<'py>,
        i_hat: ArrayIn<'py>,
        psi: Vec<f64>,
        psi_dot: Vec<f64>,
    ) -> PyResult<(Array<'py>, Array<'py>)> {
        let state = RigidBodyState {
            attitude: attitude(&r, "R")?,
            omega: vector(&omega, "omega")?,
        };
        let reference = Reference {
            attitude: attitude(&r_ref, "R_ref")?,
            omega: vector(&omega_ref, "omega_ref")?,
            omega_dot: vector(&omega_ref_dot, "omega_ref_dot")?,
        };
        let n = self.terms() + 1;
        let est = matrices(&i_hat, "I_hat", n)?;
        let (u, rates) = each!(&self.gains, g => {
            let signals = InertiaSignals { psi: scalars(&psi, "psi")?, psi_dot: scalars(&psi_dot, "psi_dot")? };
            let e = terms(&est)?;
            let out = torque(g, &state, &reference, &signals, &e);
            (out.command, flatten(&out.estimate_rate))
        });
        let mut ub = vec![0.0; 3];
        if let Some(a) = ub.as_chunks_mut::<3>().0.first_mut() {
            put_vec3(&u, a);
        }
        let mut rb = vec![0.0; 9 * rates.len()];
        for (m, o) in rates.iter().zip(rb.as_chunks_mut::<9>().0) {
            put_mat(m, o);
        }
        Ok((
            output(py, ub, 1, true, &[3])?,
            output(py, rb, rates.len(), false, &[3, 3])?,
        ))
    }

    /// The Lyapunov function (3.106) with the true inertia ``I`` and parameters ``I_true``.
    #[pyo3(signature = (r, omega, r_ref, omega_ref, inertia, i_hat, i_true))]
    #[allow(clippy::too_many_arguments)]
    fn lyapunov(
        &self,
        r: ArrayIn<'_>,
        omega: ArrayIn<'_>,
        r_ref: ArrayIn<'_>,
        omega_ref: ArrayIn<'_>,
        inertia: ArrayIn<'_>,
        i_hat: ArrayIn<'_>,
        i_true: ArrayIn<'_>,
    ) -> PyResult<f64> {
        let n = self.terms() + 1;
        let (a, w) = (attitude(&r, "R")?, vector(&omega, "omega")?);
        let (ar, wr) = (attitude(&r_ref, "R_ref")?, vector(&omega_ref, "omega_ref")?);
        let inertia = matrices(&inertia, "inertia", 1)?;
        let j = inertia.first().copied().unwrap_or_else(Matrix3::zeros);
        let est = matrices(&i_hat, "I_hat", n)?;
        let truth = matrices(&i_true, "I_true", n)?;
        Ok(each!(&self.gains, g => {
            let e = weighted_error(g.weight(), &a, &w, &ar, &wr);
            lyapunov(g, &e, &j, &terms(&est)?, &terms(&truth)?)
        }))
    }

    fn __repr__(&self) -> String {
        each!(&self.gains, g => format!("GeometricTracking(b1={}, d1={}, b2={}, terms={})", g.b1(), g.d1(), g.b2(), self.terms()))
    }
}
