//! `formation.attitude`: the synchronization laws of Chapter 3 (Sections 3.2–3.3) as
//! Python objects, per agent and over a whole network.
//!
//! One native class, `SyncLaw`, holds any of the eight laws of
//! [`formation_so3::sync`] (the core's [`SyncLaw`], chosen by [`SyncLawKind`]); the
//! Python module wraps it in one class per law with the
//! gains as keyword arguments. Gains are validated once, in the constructor
//! (`GainError` naming the gain); the torque calls then only validate the arrays.
#![allow(clippy::missing_errors_doc, clippy::needless_pass_by_value)]
#![allow(rustdoc::broken_intra_doc_links)]

use formation_law::{AgentLaw, Certificate};
use formation_so3::attitude_error::AntipodalPolicy;
use formation_so3::nalgebra::{Matrix3, Vector3};
use formation_so3::rigid_body::{AttitudeNeighbor, ObservedBody, RigidBodyState, neighbor};
use formation_so3::sync::{
    Adaptation, Inertia, SignRobust, SmoothRobust, SyncGains, SyncLaw, SyncLawKind, SyncParameters,
    SyncSums, half_angle_disagreement, trace_disagreement,
};
use numpy::{PyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::{ArrayIn, Stack, finite, mat, output, put_mat, put_vec3, stack, vec3};
use crate::error::{ElementError, ElementErrorKind, GainError};
use crate::so3::rotation;

/// Why a law call was rejected.
#[derive(Clone, Debug, PartialEq)]
pub enum CallError {
    /// An array element was rejected.
    Element(ElementError),
    /// A per-agent inertia override is not a valid inertia.
    Inertia {
        /// The agent.
        agent: usize,
        /// Why.
        error: formation_so3::sync::GainError,
    },
}

impl From<ElementError> for CallError {
    fn from(e: ElementError) -> Self {
        Self::Element(e)
    }
}

impl From<CallError> for PyErr {
    fn from(e: CallError) -> Self {
        match e {
            CallError::Element(e) => e.into(),
            CallError::Inertia { agent, error } => {
                GainError::new_err(format!("J[{agent}]: {error}"))
            }
        }
    }
}

/// `(u, Ĵ̇)` of `law` for one agent (zero `Ĵ̇` for the known-inertia laws).
fn law_torque(
    law: &SyncLaw<f64>,
    own: &RigidBodyState<f64>,
    j_hat: &Matrix3<f64>,
    neighbours: &[AttitudeNeighbor<f64>],
) -> (Vector3<f64>, Matrix3<f64>) {
    let out = law.output(0.0, own, &(), j_hat, neighbours);
    (out.command, out.estimate_rate)
}

/// `law` with the inertia `j` (a known-inertia law; others unchanged).
fn with_inertia(law: &SyncLaw<f64>, j: Inertia<f64>) -> SyncLaw<f64> {
    let mut l = *law;
    match &mut l {
        SyncLaw::TraceKnownInertia(x) => x.inertia = j,
        SyncLaw::HalfAngleKnownInertia(x) => x.inertia = j,
        SyncLaw::HalfAngleRobustSmooth(x) => x.inertia = j,
        _ => {}
    }
    l
}

fn gain_err(e: formation_so3::sync::GainError) -> PyErr {
    GainError::new_err(e.to_string())
}

fn policy(antipodal: &str) -> PyResult<AntipodalPolicy> {
    match antipodal {
        "printed" => Ok(AntipodalPolicy::Printed),
        "axis" => Ok(AntipodalPolicy::Axis),
        other => Err(PyValueError::new_err(format!(
            "antipodal must be \"printed\" or \"axis\", got {other:?}"
        ))),
    }
}

fn missing(law: &str, gain: &str) -> PyErr {
    PyTypeError::new_err(format!("{law} needs the gain `{gain}`"))
}

/// Every synchronization law's class name, in the order of the thesis (the names the
/// Python classes take; the list the Python package is checked against).
#[pyfunction(name = "sync_law_kinds")]
pub fn sync_law_kinds_py() -> Vec<&'static str> {
    SyncLawKind::ALL.iter().map(|k| k.type_name()).collect()
}

fn read3(a: Option<ArrayIn<'_>>, name: &'static str) -> PyResult<Option<Vector3<f64>>> {
    let Some(a) = a else { return Ok(None) };
    let s = stack(&a, name, &[3])?;
    let (items, _) = s.data.as_chunks::<3>();
    match (s.single, items.first()) {
        (true, Some(v)) => Ok(Some(vec3(v))),
        _ => Err(PyValueError::new_err(format!(
            "{name} must have shape (3,)"
        ))),
    }
}

fn read33(a: Option<ArrayIn<'_>>, name: &'static str) -> PyResult<Option<Matrix3<f64>>> {
    let Some(a) = a else { return Ok(None) };
    let s = stack(&a, name, &[3, 3])?;
    let (items, _) = s.data.as_chunks::<9>();
    match (s.single, items.first()) {
        (true, Some(m)) => Ok(Some(mat(m))),
        _ => Err(PyValueError::new_err(format!(
            "{name} must have shape (3, 3)"
        ))),
    }
}

/// Reads `(N, 3, 3)` rotations and `(N, 3)` rates into agent states.
fn states(r: &Stack<'_>, omega: &Stack<'_>) -> Result<Vec<RigidBodyState<f64>>, ElementError> {
    let (rs, _) = r.data.as_chunks::<9>();
    let (ws, _) = omega.data.as_chunks::<3>();
    rs.iter()
        .zip(ws)
        .enumerate()
        .map(|(i, (a, w))| {
            let attitude =
                rotation(a, true).map_err(|k| ElementError::new(r.name, i, r.single, k))?;
            if !finite(w) {
                return Err(ElementError::new(
                    omega.name,
                    i,
                    omega.single,
                    ElementErrorKind::NonFinite,
                ));
            }
            Ok(RigidBodyState {
                attitude,
                omega: vec3(w),
            })
        })
        .collect()
}

fn matrices(s: &Stack<'_>) -> Result<Vec<Matrix3<f64>>, ElementError> {
    let (ms, _) = s.data.as_chunks::<9>();
    ms.iter()
        .enumerate()
        .map(|(i, m)| {
            if finite(m) {
                Ok(mat(m))
            } else {
                Err(ElementError::new(
                    s.name,
                    i,
                    s.single,
                    ElementErrorKind::NonFinite,
                ))
            }
        })
        .collect()
}

/// An `(N, N)` adjacency matrix: finite, non-negative (the diagonal is ignored).
fn adjacency(a: &ArrayIn<'_>, n: usize) -> PyResult<Vec<f64>> {
    if a.shape() != [n, n] {
        return Err(PyValueError::new_err(format!(
            "adjacency must have shape ({n}, {n}) for {n} agents, got {:?}",
            a.shape()
        )));
    }
    let s = stack(a, "adjacency", &[n])?;
    if s.single || s.len != n {
        return Err(PyValueError::new_err(format!(
            "adjacency must have shape ({n}, {n}) for {n} agents, got {:?}",
            a.shape()
        )));
    }
    for (idx, w) in s.data.iter().enumerate() {
        if !(w.is_finite() && *w >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "adjacency[{}, {}] = {w} must be finite and non-negative",
                idx / n.max(1),
                idx % n.max(1)
            )));
        }
    }
    Ok(s.data.into_owned())
}

fn need_len(s: &Stack<'_>, n: usize, what: &str) -> PyResult<()> {
    if s.single || s.len != n {
        return Err(PyValueError::new_err(format!(
            "{} must be a stack of {n} {what} (one per agent), got {} item(s)",
            s.name,
            if s.single { 1 } else { s.len }
        )));
    }
    Ok(())
}

type Array<'py> = Bound<'py, PyArrayDyn<f64>>;

/// A synchronization law of Chapter 3 with validated gains (native base of the
/// classes in ``formation.attitude``).
#[pyclass(name = "SyncLaw", module = "formation._formation", frozen)]
#[derive(Clone, Debug)]
pub struct SyncLawPy {
    law: SyncLaw<f64>,
}

#[pymethods]
impl SyncLawPy {
    /// Builds the law `kind` from its gains; gains a law does not use must be None.
    #[new]
    #[pyo3(signature = (kind, *, mu, alpha, l = 1.0, omega_d = None, inertia = None, d = None, sigma = 0.0, delta = None, epsilon = None, boundary_layer = 0.0, antipodal = "printed"))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        kind: &str,
        mu: f64,
        alpha: f64,
        l: f64,
        omega_d: Option<ArrayIn<'_>>,
        inertia: Option<ArrayIn<'_>>,
        d: Option<f64>,
        sigma: f64,
        delta: Option<ArrayIn<'_>>,
        epsilon: Option<f64>,
        boundary_layer: f64,
        antipodal: &str,
    ) -> PyResult<Self> {
        let omega_d = read3(omega_d, "omega_d")?.unwrap_or_else(Vector3::z);
        let sync = SyncGains::try_new(mu, alpha, l, omega_d).map_err(gain_err)?;
        let policy = policy(antipodal)?;
        let adaptation = || -> PyResult<Adaptation<f64>> {
            Adaptation::try_new(d.ok_or_else(|| missing(kind, "d"))?, sigma).map_err(gain_err)
        };
        let inertia_m = read33(inertia, "inertia")?;
        let inertia = || -> PyResult<Inertia<f64>> {
            Inertia::try_new(inertia_m.ok_or_else(|| missing(kind, "inertia"))?)
                .map_err(|e| gain_err(e.into()))
        };
        let delta_scalar = |name: &str| -> PyResult<f64> {
            let Some(a) = &delta else {
                return Err(missing(name, "delta"));
            };
            match a.as_slice() {
                Ok([x]) if a.ndim() == 0 => Ok(*x),
                _ => Err(PyValueError::new_err(format!(
                    "{name}: delta must be a float (the bound ‖δ‖ ≤ Δ)"
                ))),
            }
        };
        let smooth = |name: &str| -> PyResult<SmoothRobust<f64>> {
            SmoothRobust::try_new(
                delta_scalar(name)?,
                epsilon.ok_or_else(|| missing(name, "epsilon"))?,
            )
            .map_err(gain_err)
        };
        let sign = |name: &str| -> PyResult<SignRobust<f64>> {
            let Some(a) = &delta else {
                return Err(missing(name, "delta"));
            };
            let v = match (a.ndim(), a.as_slice()) {
                (0, Ok([x])) => Vector3::repeat(*x),
                (1, Ok([x, y, z])) => Vector3::new(*x, *y, *z),
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "{name}: delta must be a float or 3 floats (the bounds |δᵢ| ≤ Δᵢ)"
                    )));
                }
            };
            SignRobust::try_new(v, boundary_layer).map_err(gain_err)
        };
        let Some(which) = SyncLawKind::from_name(kind) else {
            return Err(PyValueError::new_err(format!(
                "unknown synchronization law {kind:?}, expected one of {:?}",
                sync_law_kinds_py()
            )));
        };
        let name = which.type_name();
        let params = SyncParameters {
            sync,
            adaptation: if which.adaptive() {
                adaptation()?
            } else {
                Adaptation::unit()
            },
            inertia: if which.knows_inertia() {
                Some(inertia()?)
            } else {
                None
            },
            smooth: if which.robust() == Some(true) {
                Some(smooth(name)?)
            } else {
                None
            },
            sign: if which.robust() == Some(false) {
                Some(sign(name)?)
            } else {
                None
            },
            policy,
        };
        let law = SyncLaw::try_new(which, &params).map_err(gain_err)?;
        Ok(Self { law })
    }

    /// The law's name.
    #[getter]
    fn kind(&self) -> &'static str {
        self.law.kind().type_name()
    }

    /// Whether the law adapts an inertia estimate ``J_hat``.
    #[getter]
    fn adaptive(&self) -> bool {
        self.law.kind().adaptive()
    }

    fn __repr__(&self) -> String {
        let s = self.law.sync();
        format!(
            "{}(mu={}, alpha={}, l={}, omega_d={:?})",
            self.law.kind().type_name(),
            s.mu(),
            s.alpha(),
            s.l(),
            [s.omega_d().x, s.omega_d().y, s.omega_d().z]
        )
    }

    /// Torque of one agent from its own state and its neighbours' messages.
    #[pyo3(signature = (r, omega, r_neighbors, omega_neighbors, weights, j_hat = None))]
    #[allow(clippy::too_many_arguments)]
    fn torque<'py>(
        &self,
        py: Python<'py>,
        r: ArrayIn<'py>,
        omega: ArrayIn<'py>,
        r_neighbors: ArrayIn<'py>,
        omega_neighbors: ArrayIn<'py>,
        weights: ArrayIn<'py>,
        j_hat: Option<ArrayIn<'py>>,
    ) -> PyResult<(Array<'py>, Option<Array<'py>>)> {
        let sr = stack(&r, "R", &[3, 3])?;
        let sw = stack(&omega, "omega", &[3])?;
        if !(sr.single && sw.single) {
            return Err(PyValueError::new_err(
                "R and omega are one agent's state: shapes (3, 3) and (3,); use network() for all agents",
            ));
        }
        let own = states(&sr, &sw)?
            .pop()
            .ok_or_else(|| PyValueError::new_err("empty state"))?;
        let nr = stack(&r_neighbors, "R_neighbors", &[3, 3])?;
        let m = if nr.single { 1 } else { nr.len };
        let nw = stack(&omega_neighbors, "omega_neighbors", &[3])?;
        need_len(&nw, m, "rates").or_else(|e| {
            if nr.single && nw.single {
                Ok(())
            } else {
                Err(e)
            }
        })?;
        let wts = stack(&weights, "weights", &[])?;
        if wts.data.len() != m {
            return Err(PyValueError::new_err(format!(
                "weights must hold one weight per neighbour ({m}), got {}",
                wts.data.len()
            )));
        }
        if let Some(w) = wts.data.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
            return Err(PyValueError::new_err(format!(
                "weights: {w} must be finite and non-negative"
            )));
        }
        let neighbours: Vec<AttitudeNeighbor<f64>> = states(&nr, &nw)?
            .into_iter()
            .zip(wts.data.iter())
            .map(|(s, &weight)| neighbor(weight, s.attitude, s.omega))
            .collect();
        let j_hat = self.estimate(j_hat)?;
        let (u, jd) = py.detach(|| law_torque(&self.law, &own, &j_hat, &neighbours));
        let mut ub = vec![0.0; 3];
        if let Some(a) = ub.as_chunks_mut::<3>().0.first_mut() {
            put_vec3(&u, a);
        }
        let u = output(py, ub, 1, true, &[3])?;
        Ok((u, self.rate_out(py, &[jd], true)?))
    }

    /// Torques of every agent of a network.
    #[pyo3(signature = (r, omega, adjacency, j_hat = None, inertia = None))]
    fn network<'py>(
        &self,
        py: Python<'py>,
        r: ArrayIn<'py>,
        omega: ArrayIn<'py>,
        adjacency: ArrayIn<'py>,
        j_hat: Option<ArrayIn<'py>>,
        inertia: Option<ArrayIn<'py>>,
    ) -> PyResult<(Array<'py>, Option<Array<'py>>)> {
        let (st, n) = network_states(&r, &omega)?;
        let adj = adjacency_or(&adjacency, n)?;
        let laws = self.per_agent_laws(inertia.as_ref(), n)?;
        let est = self.estimates(j_hat.as_ref(), n)?;
        let (u, jd) = py.detach(|| {
            let mut u = vec![0.0; 3 * n];
            let mut jd = Vec::with_capacity(n);
            let mut nb = Vec::with_capacity(n);
            for (k, ((own, law), (jh, uk))) in st
                .iter()
                .zip(&laws)
                .zip(est.iter().zip(u.as_chunks_mut::<3>().0))
                .enumerate()
            {
                nb.clear();
                for (j, s) in st.iter().enumerate() {
                    let w = adj.get(k * n + j).copied().unwrap_or(0.0);
                    if j != k && w != 0.0 {
                        nb.push(neighbor(w, s.attitude, s.omega));
                    }
                }
                let (t, r) = law_torque(law, own, jh, &nb);
                put_vec3(&t, uk);
                jd.push(r);
            }
            (u, jd)
        });
        Ok((
            output(py, u, n, false, &[3])?,
            self.rate_out(py, &jd, false)?,
        ))
    }

    /// The law's Lyapunov function on the network.
    #[pyo3(signature = (r, omega, adjacency, inertia = None, j_hat = None))]
    fn lyapunov(
        &self,
        py: Python<'_>,
        r: ArrayIn<'_>,
        omega: ArrayIn<'_>,
        adjacency: ArrayIn<'_>,
        inertia: Option<ArrayIn<'_>>,
        j_hat: Option<ArrayIn<'_>>,
    ) -> PyResult<f64> {
        let (st, n) = network_states(&r, &omega)?;
        let adj = adjacency_or(&adjacency, n)?;
        let inertias: Vec<Matrix3<f64>> = match (&inertia, self.law.inertia()) {
            (Some(a), _) => broadcast_matrices(a, "inertia", n)?,
            (None, Some(j)) => vec![*j.matrix(); n],
            (None, None) => {
                return Err(PyTypeError::new_err(format!(
                    "{}.lyapunov needs the true inertias `inertia` (its estimation term compares them with J_hat)",
                    self.law.kind().type_name()
                )));
            }
        };
        let est = self.estimates(j_hat.as_ref(), n)?;
        let law = self.law;
        Ok(py.detach(|| {
            let bodies: Vec<ObservedBody<f64>> = st
                .iter()
                .zip(&inertias)
                .zip(&est)
                .map(|((s, j), e)| ObservedBody {
                    state: *s,
                    inertia: *j,
                    estimate: if law.kind().adaptive() { *e } else { *j },
                })
                .collect();
            let mut sums = SyncSums::default();
            for (k, b) in bodies.iter().enumerate() {
                let heard = bodies.iter().enumerate().filter_map(|(j, o)| {
                    let w = adj.get(k * n + j).copied().unwrap_or(0.0);
                    (j != k && w != 0.0).then_some((w, o))
                });
                law.accumulate(&mut sums, b, heard);
            }
            law.figures(&sums).lyapunov
        }))
    }
}

impl SyncLawPy {
    fn estimate(&self, j_hat: Option<ArrayIn<'_>>) -> PyResult<Matrix3<f64>> {
        match (self.law.kind().adaptive(), j_hat) {
            (true, Some(a)) => {
                let m = read33(Some(a), "J_hat")?.unwrap_or_else(Matrix3::zeros);
                if finite(m.as_slice()) {
                    Ok(m)
                } else {
                    Err(PyValueError::new_err("J_hat has a NaN or infinite entry"))
                }
            }
            (true, None) => Err(PyTypeError::new_err(format!(
                "{} adapts an inertia estimate: pass J_hat",
                self.law.kind().type_name()
            ))),
            (false, None) => Ok(Matrix3::zeros()),
            (false, Some(_)) => Err(PyTypeError::new_err(format!(
                "{} has a known inertia and no estimate: J_hat must be None",
                self.law.kind().type_name()
            ))),
        }
    }

    fn estimates(&self, j_hat: Option<&ArrayIn<'_>>, n: usize) -> PyResult<Vec<Matrix3<f64>>> {
        match (self.law.kind().adaptive(), j_hat) {
            (true, Some(a)) => broadcast_matrices(a, "J_hat", n),
            (true, None) => Err(PyTypeError::new_err(format!(
                "{} adapts an inertia estimate: pass J_hat",
                self.law.kind().type_name()
            ))),
            (false, None) => Ok(vec![Matrix3::zeros(); n]),
            (false, Some(_)) => Err(PyTypeError::new_err(format!(
                "{} has a known inertia and no estimate: J_hat must be None",
                self.law.kind().type_name()
            ))),
        }
    }

    fn per_agent_laws(
        &self,
        inertia: Option<&ArrayIn<'_>>,
        n: usize,
    ) -> PyResult<Vec<SyncLaw<f64>>> {
        match (inertia, self.law.inertia()) {
            (None, _) => Ok(vec![self.law; n]),
            (Some(_), None) => Err(PyTypeError::new_err(format!(
                "{} estimates the inertia: pass J_hat, not inertia",
                self.law.kind().type_name()
            ))),
            (Some(a), Some(_)) => broadcast_matrices(a, "inertia", n)?
                .into_iter()
                .enumerate()
                .map(|(agent, j)| {
                    Inertia::try_new(j)
                        .map(|j| with_inertia(&self.law, j))
                        .map_err(|e| {
                            CallError::Inertia {
                                agent,
                                error: e.into(),
                            }
                            .into()
                        })
                })
                .collect(),
        }
    }

    fn rate_out<'py>(
        &self,
        py: Python<'py>,
        rates: &[Matrix3<f64>],
        single: bool,
    ) -> PyResult<Option<Array<'py>>> {
        if !self.law.kind().adaptive() {
            return Ok(None);
        }
        let mut data = vec![0.0; 9 * rates.len()];
        for (m, o) in rates.iter().zip(data.as_chunks_mut::<9>().0) {
            put_mat(m, o);
        }
        output(py, data, rates.len(), single, &[3, 3]).map(Some)
    }
}

fn network_states(
    r: &ArrayIn<'_>,
    omega: &ArrayIn<'_>,
) -> PyResult<(Vec<RigidBodyState<f64>>, usize)> {
    let sr = stack(r, "R", &[3, 3])?;
    if sr.single {
        return Err(PyValueError::new_err(
            "R must be a stack (N, 3, 3) of the N agents' attitudes",
        ));
    }
    let n = sr.len;
    let sw = stack(omega, "omega", &[3])?;
    need_len(&sw, n, "rates")?;
    Ok((states(&sr, &sw)?, n))
}

fn adjacency_or(a: &ArrayIn<'_>, n: usize) -> PyResult<Vec<f64>> {
    adjacency(a, n)
}

fn broadcast_matrices(
    a: &ArrayIn<'_>,
    name: &'static str,
    n: usize,
) -> PyResult<Vec<Matrix3<f64>>> {
    let s = stack(a, name, &[3, 3])?;
    let m = matrices(&s)?;
    if s.single {
        Ok(vec![m.first().copied().unwrap_or_else(Matrix3::zeros); n])
    } else {
        need_len(&s, n, "matrices")?;
        Ok(m)
    }
}

fn disagreement(
    r: &ArrayIn<'_>,
    adjacency: &ArrayIn<'_>,
) -> PyResult<(Vec<RigidBodyState<f64>>, Vec<f64>, usize)> {
    let sr = stack(r, "R", &[3, 3])?;
    if sr.single {
        return Err(PyValueError::new_err(
            "R must be a stack (N, 3, 3) of the N agents' attitudes",
        ));
    }
    let n = sr.len;
    let zeros = vec![0.0; 3 * n];
    let sw = Stack {
        name: "omega",
        data: zeros.into(),
        len: n,
        single: false,
    };
    let st = states(&sr, &sw)?;
    Ok((st, adjacency_or(adjacency, n)?, n))
}

/// trace_disagreement(R, adjacency)
/// --
///
/// The trace disagreement (3.36)/(3.177): ``Σᵢ Σⱼ aᵢⱼ tr(I − RᵢᵀRⱼ)`` (each edge counted twice).
#[pyfunction(name = "trace_disagreement")]
#[pyo3(signature = (r, adjacency))]
pub fn trace_disagreement_py(
    py: Python<'_>,
    r: ArrayIn<'_>,
    adjacency: ArrayIn<'_>,
) -> PyResult<f64> {
    let (st, adj, n) = disagreement(&r, &adjacency)?;
    Ok(py.detach(|| trace_disagreement(&st, |k, j| adj.get(k * n + j).copied().unwrap_or(0.0))))
}

/// The half-angle disagreement (3.46), ``Ψ₂ = Σᵢ Σⱼ aᵢⱼ (2 − √(1 + tr RᵢᵀRⱼ))`` (each edge counted twice).
#[pyfunction(name = "half_angle_disagreement")]
#[pyo3(signature = (r, adjacency))]
pub fn half_angle_disagreement_py(
    py: Python<'_>,
    r: ArrayIn<'_>,
    adjacency: ArrayIn<'_>,
) -> PyResult<f64> {
    let (st, adj, n) = disagreement(&r, &adjacency)?;
    Ok(py
        .detach(|| half_angle_disagreement(&st, |k, j| adj.get(k * n + j).copied().unwrap_or(0.0))))
}

/// Registers the class and functions of this module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<SyncLawPy>()?;
    m.add_function(wrap_pyfunction!(sync_law_kinds_py, m)?)?;
    m.add_function(wrap_pyfunction!(trace_disagreement_py, m)?)?;
    m.add_function(wrap_pyfunction!(half_angle_disagreement_py, m)?)?;
    Ok(())
}
