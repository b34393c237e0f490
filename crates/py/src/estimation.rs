//! `formation.consensus` (continued): the source-localization estimators of Section 4.2
//! per agent, the field's parametrizations, and the analysis (persistence of excitation,
//! decay rates, the guaranteed rate (4.61) and its curves) from numpy.
//!
//! One native class, `Estimator`, holds the gains of any of the estimators (validated
//! once by the core's constructors, `GainError` naming the gain); its `rate` and `step`
//! read numpy arrays of any parameter count `P ≤ 9` and call the core law for that `P`.
// Units in brackets ([s], [1/s]) are text of the Python docstrings, not links.
#![allow(rustdoc::broken_intra_doc_links)]
#![allow(
    clippy::needless_pass_by_value,
    clippy::too_many_arguments,
    clippy::missing_errors_doc
)]

use formation_consensus::estimation::analysis::{
    MaxForm, RateBound, RateBoundInputs, SumForm, collective_excitation, constant_regressor_rate,
    recorded_rank,
};
use formation_consensus::estimation::{
    AverageMessage, AverageTracking, ConsensusEstimator, DataMemory, Diagonal, Full, Isotropic,
    NormalizedConsensus, Parametrization, QuadraticField, RecordedData, Regression, Selfish,
    TwoTimeScale,
};
use formation_law::integrator::rk4;
use formation_law::{AgentLaw, Manifold, Neighbor};
use formation_so3::nalgebra::{SMatrix, SVector};
use numpy::ndarray::{Array1, Array2, ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::consensus::GraphPy;
use crate::convert::ArrayIn;
use crate::error::{GainError, SingularHessianError};

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The estimators, with their gains.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Selfish { gamma: f64 },
    Consensus { gamma: f64 },
    Normalized { gamma: f64, kappa: f64 },
    TwoTimeScale { gamma: f64, beta: f64, epsilon: f64 },
    RecordedData { gamma: f64, rho: f64 },
}

/// A numpy argument read as a flat row-major buffer with its shape.
struct Flat {
    data: Vec<f64>,
    shape: Vec<usize>,
}

fn flat(a: &ArrayIn<'_>, name: &str) -> PyResult<Flat> {
    let data: Vec<f64> = a.as_array().iter().copied().collect();
    if let Some((i, x)) = data.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name} has a NaN or infinite entry: flat index {i} = {x}"
        )));
    }
    Ok(Flat {
        data,
        shape: a.shape().to_vec(),
    })
}

fn shape_error(name: &str, want: &str, got: &[usize]) -> PyErr {
    PyValueError::new_err(format!("{name} must have shape {want}, got {got:?}"))
}

/// What one call of `rate`/`step` reads.
struct Call<'a> {
    phi: &'a [f64],
    z: f64,
    estimate: &'a [f64],
    neighbours: &'a [f64],
    weights: &'a [f64],
    memory: Option<(&'a [f64], &'a [f64])>,
}

fn vector<const P: usize>(x: &[f64]) -> SVector<f64, P> {
    SVector::from_fn(|i, _| x.get(i).copied().unwrap_or(0.0))
}

fn run<L, const P: usize>(
    law: &L,
    call: &Call<'_>,
    estimate: L::Estimate,
    message: impl Fn(&[f64]) -> L::Message,
    words: usize,
    h: Option<f64>,
) -> L::Estimate
where
    L: AgentLaw<f64, State = (), Input = Regression<f64, P>>,
    L::Estimate: Manifold<f64, Tangent = L::Estimate>,
{
    let input = Regression {
        regressor: vector(call.phi),
        measurement: call.z,
    };
    let heard: Vec<Neighbor<f64, L::Message>> = call
        .weights
        .iter()
        .enumerate()
        .map(|(k, w)| Neighbor {
            weight: *w,
            message: message(call.neighbours.get(k * words..).unwrap_or_default()),
        })
        .collect();
    let f = |t: f64, e: &L::Estimate| law.output(t, &(), &input, e, &heard).estimate_rate;
    match h {
        None => f(0.0, &estimate),
        Some(h) => rk4(&estimate, 0.0, h, f),
    }
}

fn tracking<const P: usize>(x: &[f64]) -> AverageTracking<f64, P> {
    let part = |k: usize| vector::<P>(x.get(k * P..).unwrap_or_default());
    AverageTracking {
        estimate: part(0),
        proportional: part(1),
        integral: part(2),
        average: part(3),
    }
}

fn rate_p<const P: usize>(kind: Kind, call: &Call<'_>, h: Option<f64>) -> Result<Vec<f64>, String> {
    let e = vector::<P>(call.estimate);
    let estimate = |v: &[f64]| vector::<P>(v);
    let out: Vec<f64> = match kind {
        Kind::Selfish { gamma } => {
            let law = Selfish::<f64, P>::try_new(gamma).map_err(|e| e.to_string())?;
            run(&law, call, e, |_| (), P, h).as_slice().to_vec()
        }
        Kind::Consensus { gamma } => {
            let law = ConsensusEstimator::<f64, P>::try_new(gamma).map_err(|e| e.to_string())?;
            run(&law, call, e, estimate, P, h).as_slice().to_vec()
        }
        Kind::Normalized { gamma, kappa } => {
            let law = NormalizedConsensus::<f64, P>::with_scalar_gain(gamma, kappa)
                .map_err(|e| e.to_string())?;
            run(&law, call, e, estimate, P, h).as_slice().to_vec()
        }
        Kind::RecordedData { gamma, rho } => {
            let mut memory = DataMemory::<f64, P>::new();
            if let Some((phis, zs)) = call.memory {
                for (k, z) in zs.iter().enumerate() {
                    let phi = vector::<P>(phis.get(k * P..).unwrap_or_default());
                    memory
                        .record(&Regression {
                            regressor: phi,
                            measurement: *z,
                        })
                        .map_err(|e| format!("memory sample {k}: {e}"))?;
                }
            }
            let law = RecordedData::try_new(gamma, rho, memory).map_err(|e| e.to_string())?;
            run(&law, call, e, estimate, P, h).as_slice().to_vec()
        }
        Kind::TwoTimeScale {
            gamma,
            beta,
            epsilon,
        } => {
            let law =
                TwoTimeScale::<f64, P>::try_new(gamma, beta, epsilon).map_err(|e| e.to_string())?;
            let m = |w: &[f64]| AverageMessage {
                proportional: vector::<P>(w),
                integral: vector::<P>(w.get(P..).unwrap_or_default()),
            };
            let r = run(&law, call, tracking::<P>(call.estimate), m, 2 * P, h);
            [r.estimate, r.proportional, r.integral, r.average]
                .iter()
                .flat_map(|v| v.iter().copied())
                .collect()
        }
    };
    Ok(out)
}

macro_rules! dispatch {
    ($p:expr, $kind:expr, $call:expr, $h:expr, [$($n:literal),*]) => {
        match $p {
            $($n => rate_p::<$n>($kind, $call, $h),)*
            p => Err(format!("phi has {p} parameters, expected 1 to 9")),
        }
    };
}

/// One agent's estimator of Section 4.2 with its gains.
///
/// ``kind`` is ``"selfish"`` (4.11), ``"consensus"`` (4.14), ``"normalized"`` (4.19)
/// (``Γ = γI``, ``kappa``), ``"two_time_scale"`` (4.70)–(4.71) (``beta``,
/// ``epsilon``) or ``"recorded_data"`` (4.74) (``rho``; ``γ ≥ 0``).
#[pyclass(name = "Estimator", module = "formation._formation", frozen)]
#[derive(Debug, Clone)]
pub struct EstimatorPy {
    kind: Kind,
}

#[pymethods]
impl EstimatorPy {
    #[new]
    #[pyo3(signature = (kind, gamma, *, kappa = None, beta = None, epsilon = None, rho = None))]
    #[pyo3(text_signature = "(kind, gamma, *, kappa=None, beta=None, epsilon=None, rho=None)")]
    fn new(
        kind: &str,
        gamma: f64,
        kappa: Option<f64>,
        beta: Option<f64>,
        epsilon: Option<f64>,
        rho: Option<f64>,
    ) -> PyResult<Self> {
        let need = |name: &str, x: Option<f64>| {
            x.ok_or_else(|| GainError::new_err(format!("{kind} needs the gain {name}")))
        };
        let k = match kind {
            "selfish" => Kind::Selfish { gamma },
            "consensus" => Kind::Consensus { gamma },
            "normalized" => Kind::Normalized {
                gamma,
                kappa: kappa.unwrap_or(0.0),
            },
            "two_time_scale" => Kind::TwoTimeScale {
                gamma,
                beta: need("beta", beta)?,
                epsilon: need("epsilon", epsilon)?,
            },
            "recorded_data" => Kind::RecordedData {
                gamma,
                rho: need("rho", rho)?,
            },
            other => {
                return Err(PyValueError::new_err(format!(
                    "kind = {other:?}, expected one of \"selfish\", \"consensus\", \"normalized\", \"two_time_scale\", \"recorded_data\""
                )));
            }
        };
        // the gains are validated by the core's constructor (any P will do)
        let probe = Call {
            phi: &[0.0],
            z: 0.0,
            estimate: &[0.0; 4],
            neighbours: &[],
            weights: &[],
            memory: None,
        };
        rate_p::<1>(k, &probe, None).map_err(GainError::new_err)?;
        Ok(Self { kind: k })
    }

    /// The estimate rate ``η̂̇ᵢ`` of one agent.
    ///
    /// ``phi`` ``(P,)`` and ``z`` are its regression ``zᵢ = φᵢᵀη`` (4.10); ``estimate``
    /// is ``η̂ᵢ`` ``(P,)`` (two-time-scale: ``(4, P)``, rows ``θ̂ᵢ, zᵢ, νᵢ, xᵢ``);
    /// ``neighbours`` the messages ``(k, P)`` (two-time-scale: ``(k, 2, P)``, rows
    /// ``zⱼ, νⱼ``) with ``weights`` ``(k,)``; ``memory_phi`` ``(K, P)`` and
    /// ``memory_z`` ``(K,)`` the recorded samples (recorded data).
    #[pyo3(signature = (phi, z, estimate, neighbours = None, weights = None, *, memory_phi = None, memory_z = None))]
    #[pyo3(
        text_signature = "($self, phi, z, estimate, neighbours=None, weights=None, *, memory_phi=None, memory_z=None)"
    )]
    fn rate<'py>(
        &self,
        py: Python<'py>,
        phi: ArrayIn<'py>,
        z: f64,
        estimate: ArrayIn<'py>,
        neighbours: Option<ArrayIn<'py>>,
        weights: Option<ArrayIn<'py>>,
        memory_phi: Option<ArrayIn<'py>>,
        memory_z: Option<ArrayIn<'py>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.call(
            py, phi, z, estimate, neighbours, weights, memory_phi, memory_z, None,
        )
    }

    /// The estimate after one RK4 step of ``h`` [s] with the regression and the
    /// neighbours' messages held over the step (the simulator's zero-order hold);
    /// arguments as :meth:`rate`.
    #[pyo3(signature = (phi, z, estimate, neighbours = None, weights = None, *, h, memory_phi = None, memory_z = None))]
    #[pyo3(
        text_signature = "($self, phi, z, estimate, neighbours=None, weights=None, *, h, memory_phi=None, memory_z=None)"
    )]
    fn step<'py>(
        &self,
        py: Python<'py>,
        phi: ArrayIn<'py>,
        z: f64,
        estimate: ArrayIn<'py>,
        neighbours: Option<ArrayIn<'py>>,
        weights: Option<ArrayIn<'py>>,
        h: f64,
        memory_phi: Option<ArrayIn<'py>>,
        memory_z: Option<ArrayIn<'py>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        if !(h.is_finite() && h > 0.0) {
            return Err(PyValueError::new_err(format!(
                "h = {h}, expected a finite step > 0"
            )));
        }
        self.call(
            py,
            phi,
            z,
            estimate,
            neighbours,
            weights,
            memory_phi,
            memory_z,
            Some(h),
        )
    }
}

impl EstimatorPy {
    fn call<'py>(
        &self,
        py: Python<'py>,
        phi: ArrayIn<'py>,
        z: f64,
        estimate: ArrayIn<'py>,
        neighbours: Option<ArrayIn<'py>>,
        weights: Option<ArrayIn<'py>>,
        memory_phi: Option<ArrayIn<'py>>,
        memory_z: Option<ArrayIn<'py>>,
        h: Option<f64>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let phi = flat(&phi, "phi")?;
        let [p] = phi.shape[..] else {
            return Err(shape_error("phi", "(P,)", &phi.shape));
        };
        if !z.is_finite() {
            return Err(PyValueError::new_err(format!(
                "z = {z}, expected a finite value"
            )));
        }
        let two = matches!(self.kind, Kind::TwoTimeScale { .. });
        let est = flat(&estimate, "estimate")?;
        let want: &[usize] = if two { &[4, p] } else { &[p] };
        if est.shape != want {
            return Err(shape_error("estimate", &format!("{want:?}"), &est.shape));
        }
        let nb = neighbours.map(|n| flat(&n, "neighbours")).transpose()?;
        let w = weights.map(|w| flat(&w, "weights")).transpose()?;
        let k = nb
            .as_ref()
            .map_or(0, |n| n.shape.first().copied().unwrap_or(0));
        if let Some(n) = &nb {
            let want: Vec<usize> = if two { vec![k, 2, p] } else { vec![k, p] };
            if n.shape != want {
                return Err(shape_error("neighbours", &format!("{want:?}"), &n.shape));
            }
        }
        let weights = match &w {
            Some(w) if w.shape != [k] => {
                return Err(shape_error("weights", &format!("({k},)"), &w.shape));
            }
            Some(w) => w.data.clone(),
            None => vec![1.0; k],
        };
        let mp = memory_phi.map(|m| flat(&m, "memory_phi")).transpose()?;
        let mz = memory_z.map(|m| flat(&m, "memory_z")).transpose()?;
        let memory = match (&mp, &mz) {
            (Some(a), Some(b)) => {
                let kk = b.shape.first().copied().unwrap_or(0);
                if b.shape != [kk] || a.shape != [kk, p] {
                    return Err(shape_error(
                        "memory_phi, memory_z",
                        &format!("(K, {p}), (K,)"),
                        &a.shape,
                    ));
                }
                Some((&a.data[..], &b.data[..]))
            }
            (None, None) => None,
            _ => return Err(value_error("memory_phi and memory_z go together")),
        };
        let no_neighbours = Vec::new();
        let call = Call {
            phi: &phi.data,
            z,
            estimate: &est.data,
            neighbours: nb.as_ref().map_or(&no_neighbours, |n| &n.data),
            weights: &weights,
            memory,
        };
        let kind = self.kind;
        let out = py
            .detach(|| dispatch!(p, kind, &call, h, [1, 2, 3, 4, 5, 6, 7, 8, 9]))
            .map_err(value_error)?;
        ArrayD::from_shape_vec(IxDyn(want), out)
            .map(|a| a.into_pyarray(py))
            .map_err(value_error)
    }
}

fn matrix<const N: usize>(name: &str, a: &Flat) -> PyResult<SMatrix<f64, N, N>> {
    if a.shape != [N, N] {
        return Err(shape_error(name, &format!("({N}, {N})"), &a.shape));
    }
    Ok(SMatrix::from_row_slice(&a.data))
}

fn field_parameters_n<const N: usize, Q, const P: usize>(
    q: Q,
    h: &Flat,
    s: &Flat,
    offset: f64,
) -> PyResult<Vec<f64>>
where
    Q: Parametrization<f64, N, P>,
{
    let field = QuadraticField::try_new(matrix::<N>("hessian", h)?, vector::<N>(&s.data), offset)
        .map_err(value_error)?;
    Ok(q.parameters(&field)
        .map_err(value_error)?
        .as_slice()
        .to_vec())
}

fn recover_n<const N: usize, Q, const P: usize>(q: Q, eta: &[f64]) -> PyResult<(Vec<f64>, Vec<f64>)>
where
    Q: Parametrization<f64, N, P>,
{
    let s = q.recover(&vector::<P>(eta)).map_err(|e| match e {
        formation_consensus::estimation::RecoverError::SingularHessian { .. } => {
            SingularHessianError::new_err(e.to_string())
        }
        e => value_error(e),
    })?;
    let h = s.hessian.transpose();
    Ok((s.position.as_slice().to_vec(), h.as_slice().to_vec()))
}

/// A vector and a matrix returned to Python.
type VectorMatrix<'py> = (
    Bound<'py, numpy::PyArray1<f64>>,
    Bound<'py, numpy::PyArray2<f64>>,
);

/// A curve `(x, value)` and its worst point returned to Python.
type Curve<'py> = (
    Bound<'py, numpy::PyArray1<f64>>,
    Bound<'py, numpy::PyArray1<f64>>,
    (f64, f64),
);

/// The true parameters ``η`` of the field ``(θ − θ*)ᵀH(θ − θ*) + c₁`` (4.1) under a
/// parametrization: ``"full"`` (4.5)–(4.6), ``"diagonal"`` (4.8), ``"isotropic"`` (4.78).
#[pyfunction(name = "field_parameters")]
#[pyo3(signature = (hessian, source, offset = 0.0, parametrization = "full"))]
#[pyo3(text_signature = "(hessian, source, offset=0.0, parametrization='full')")]
pub fn field_parameters_py<'py>(
    py: Python<'py>,
    hessian: ArrayIn<'py>,
    source: ArrayIn<'py>,
    offset: f64,
    parametrization: &str,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let h = flat(&hessian, "hessian")?;
    let s = flat(&source, "source")?;
    let eta = match (s.shape.as_slice(), parametrization) {
        ([2], "full") => field_parameters_n::<2, _, 5>(Full::<2>, &h, &s, offset)?,
        ([3], "full") => field_parameters_n::<3, _, 9>(Full::<3>, &h, &s, offset)?,
        ([2], "diagonal") => field_parameters_n::<2, _, 4>(Diagonal::<2>, &h, &s, offset)?,
        ([3], "diagonal") => field_parameters_n::<3, _, 6>(Diagonal::<3>, &h, &s, offset)?,
        ([2], "isotropic") => field_parameters_n::<2, _, 2>(Isotropic::<2>, &h, &s, offset)?,
        ([3], "isotropic") => field_parameters_n::<3, _, 3>(Isotropic::<3>, &h, &s, offset)?,
        (shape, q) => {
            return Err(PyValueError::new_err(format!(
                "source of shape {shape:?} with parametrization {q:?}: expected (2,) or (3,) and \"full\", \"diagonal\" or \"isotropic\""
            )));
        }
    };
    Ok(Array1::from(eta).into_pyarray(py))
}

/// The source position ``θ*`` and ``H`` an estimate ``η̂`` describes; raises
/// ``SingularHessianError`` when the estimated ``H`` is singular. The parametrization
/// follows from ``len(eta)``: 5 or 9 full, 4 or 6 diagonal, 2 or 3 isotropic.
#[pyfunction(name = "recover_source")]
#[pyo3(text_signature = "(eta, /)")]
pub fn recover_source_py<'py>(py: Python<'py>, eta: ArrayIn<'py>) -> PyResult<VectorMatrix<'py>> {
    let e = flat(&eta, "eta")?;
    let (p, h) = match e.shape.as_slice() {
        [5] => recover_n::<2, _, 5>(Full::<2>, &e.data)?,
        [9] => recover_n::<3, _, 9>(Full::<3>, &e.data)?,
        [4] => recover_n::<2, _, 4>(Diagonal::<2>, &e.data)?,
        [6] => recover_n::<3, _, 6>(Diagonal::<3>, &e.data)?,
        [2] => recover_n::<2, _, 2>(Isotropic::<2>, &e.data)?,
        [3] => recover_n::<3, _, 3>(Isotropic::<3>, &e.data)?,
        shape => return Err(shape_error("eta", "(P,) with P in 2, 3, 4, 5, 6, 9", shape)),
    };
    let n = p.len();
    let h = Array2::from_shape_vec((n, n), h).map_err(value_error)?;
    Ok((Array1::from(p).into_pyarray(py), h.into_pyarray(py)))
}

fn rows<const P: usize>(data: &[f64]) -> Vec<SVector<f64, P>> {
    data.chunks_exact(P)
        .map(SVector::from_column_slice)
        .collect()
}

macro_rules! by_p {
    ($p:expr, $f:ident, $args:tt) => {
        match $p {
            1 => $f::<1> $args,
            2 => $f::<2> $args,
            3 => $f::<3> $args,
            4 => $f::<4> $args,
            5 => $f::<5> $args,
            6 => $f::<6> $args,
            7 => $f::<7> $args,
            8 => $f::<8> $args,
            9 => $f::<9> $args,
            p => Err(value_error(format!("{p} parameters, expected 1 to 9"))),
        }
    };
}

fn excitation_p<const P: usize>(
    data: &[f64],
    agents: usize,
    step: f64,
    window: f64,
) -> PyResult<(f64, f64, f64)> {
    let per = data.len() / agents.max(1);
    let records: Vec<Vec<SVector<f64, P>>> = data.chunks_exact(per.max(1)).map(rows::<P>).collect();
    let e = collective_excitation(&records, step, window).map_err(value_error)?;
    Ok((e.alpha0, e.beta0, e.window))
}

/// The windowed excitation levels (4.12) of recorded regressors ``(T, P)`` sampled every
/// ``step`` [s], or the collective levels (4.22), (4.31) of a network ``(A, T, P)``:
/// ``(alpha0, beta0, window)`` with ``α₀ I ≤ (1/T₀)∫φφᵀ ≤ β₀ I`` over every window.
#[pyfunction(name = "excitation")]
#[pyo3(text_signature = "(regressors, step, window)")]
pub fn excitation_py(
    py: Python<'_>,
    regressors: ArrayIn<'_>,
    step: f64,
    window: f64,
) -> PyResult<(f64, f64, f64)> {
    let r = flat(&regressors, "regressors")?;
    let (agents, p) = match r.shape[..] {
        [_, p] => (1, p),
        [a, _, p] => (a, p),
        _ => return Err(shape_error("regressors", "(T, P) or (A, T, P)", &r.shape)),
    };
    let data = r.data;
    py.detach(|| by_p!(p, excitation_p, (&data, agents, step, window)))
}

fn constant_rate_p<const P: usize>(graph: &GraphPy, data: &[f64], gamma: f64) -> PyResult<f64> {
    constant_regressor_rate(&graph.graph, &rows::<P>(data), gamma).map_err(value_error)
}

/// The decay rate ``λ_min(γΨ + L ⊗ I)`` of the consensus estimator (4.14) for constant
/// regressors ``phi`` ``(A, P)`` (4.16): the error obeys ``ė = −(γΨ + L⊗I)e``.
#[pyfunction(name = "constant_regressor_rate")]
#[pyo3(text_signature = "(graph, phi, gamma)")]
pub fn constant_regressor_rate_py(graph: &GraphPy, phi: ArrayIn<'_>, gamma: f64) -> PyResult<f64> {
    let r = flat(&phi, "phi")?;
    let [a, p] = r.shape[..] else {
        return Err(shape_error("phi", "(A, P)", &r.shape));
    };
    if a != graph.graph.len() {
        return Err(PyValueError::new_err(format!(
            "phi has {a} rows for a graph of {} agents",
            graph.graph.len()
        )));
    }
    by_p!(p, constant_rate_p, (graph, &r.data, gamma))
}

fn rank_p<const P: usize>(data: &[f64]) -> PyResult<usize> {
    recorded_rank(&rows::<P>(data)).map_err(value_error)
}

/// The rank of recorded samples ``(K, P)`` — the rank condition (4.77) holds when it is
/// ``P``.
#[pyfunction(name = "recorded_rank")]
#[pyo3(text_signature = "(samples, /)")]
pub fn recorded_rank_py(samples: ArrayIn<'_>) -> PyResult<usize> {
    let r = flat(&samples, "samples")?;
    let [_, p] = r.shape[..] else {
        return Err(shape_error("samples", "(K, P)", &r.shape));
    };
    by_p!(p, rank_p, (&r.data))
}

/// The guaranteed rate of Theorem 4.1, (4.57)–(4.61) re-derived, and its worst cases
/// (4.63)–(4.68), as a dict: ``delta``, ``gamma3``, ``contraction`` (``V(t+T₀) ≤
/// (1 − γ)V(t)``), ``lyapunov_rate`` [1/s], ``worst_x``, and the coefficients
/// ``sum_form`` and ``max_form`` ``(a, b, c)`` of the curves of Figs. 4.1–4.4.
#[pyfunction(name = "rate_bound")]
#[pyo3(signature = (*, agents, window, alpha0, beta0, regressor_bound, normalization_bound, gain_min, gain_max, lambda2, lambda_max))]
#[pyo3(
    text_signature = "(*, agents, window, alpha0, beta0, regressor_bound, normalization_bound, gain_min, gain_max, lambda2, lambda_max)"
)]
pub fn rate_bound_py(
    py: Python<'_>,
    agents: usize,
    window: f64,
    alpha0: f64,
    beta0: f64,
    regressor_bound: f64,
    normalization_bound: f64,
    gain_min: f64,
    gain_max: f64,
    lambda2: f64,
    lambda_max: f64,
) -> PyResult<Bound<'_, PyDict>> {
    let b = RateBound::try_new(RateBoundInputs {
        agents,
        window,
        alpha0,
        beta0,
        regressor_bound,
        normalization_bound,
        gain_min,
        gain_max,
        lambda2,
        lambda_max,
    })
    .map_err(value_error)?;
    let d = PyDict::new(py);
    let w = b.worst();
    let (s, m) = (b.sum_form(), b.max_form());
    d.set_item("delta", b.delta())?;
    d.set_item("gamma3", b.gamma3())?;
    d.set_item("contraction", b.contraction())?;
    d.set_item("lyapunov_rate", b.lyapunov_rate())?;
    d.set_item("worst_x", w.x)?;
    d.set_item("sum_form", (s.a, s.b, s.c))?;
    d.set_item("max_form", (m.a, m.b, m.c))?;
    Ok(d)
}

/// The rate-bound curve of Figs. 4.1–4.4 against the consensus measure ``x ∈ [−1, 1]``:
/// ``form`` ``"sum"`` (4.62) or ``"max"``, coefficients ``a, b, c``; returns
/// ``(x, value, (x_worst, value_worst))`` with the worst case (4.65), (4.68).
#[pyfunction(name = "rate_bound_curve")]
#[pyo3(signature = (form, a, b, c, points = 201))]
#[pyo3(text_signature = "(form, a, b, c, points=201)")]
pub fn rate_bound_curve_py<'py>(
    py: Python<'py>,
    form: &str,
    a: f64,
    b: f64,
    c: f64,
    points: usize,
) -> PyResult<Curve<'py>> {
    if ![a, b, c].iter().all(|x: &f64| x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "a, b, c = {a}, {b}, {c}, expected finite values"
        )));
    }
    if !(2..=1_000_000).contains(&points) {
        return Err(PyValueError::new_err(format!(
            "points = {points}, expected between 2 and 1000000"
        )));
    }
    let (curve, worst) = match form {
        "sum" => {
            let f = SumForm { a, b, c };
            (f.curve(points), f.worst())
        }
        "max" => {
            let f = MaxForm { a, b, c };
            (f.curve(points), f.worst())
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "form = {other:?}, expected \"sum\" or \"max\""
            )));
        }
    };
    let x: Vec<f64> = curve.iter().map(|p| p.0).collect();
    let v: Vec<f64> = curve.iter().map(|p| p.1).collect();
    Ok((
        Array1::from(x).into_pyarray(py),
        Array1::from(v).into_pyarray(py),
        (worst.x, worst.value),
    ))
}

/// Registers the class and the functions.
///
/// # Errors
/// If one cannot be added.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<EstimatorPy>()?;
    m.add_function(wrap_pyfunction!(field_parameters_py, m)?)?;
    m.add_function(wrap_pyfunction!(recover_source_py, m)?)?;
    m.add_function(wrap_pyfunction!(excitation_py, m)?)?;
    m.add_function(wrap_pyfunction!(constant_regressor_rate_py, m)?)?;
    m.add_function(wrap_pyfunction!(recorded_rank_py, m)?)?;
    m.add_function(wrap_pyfunction!(rate_bound_py, m)?)?;
    m.add_function(wrap_pyfunction!(rate_bound_curve_py, m)?)?;
    Ok(())
}
