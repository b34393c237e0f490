//! `formation.consensus`: communication graphs and their Laplacian spectra (Chapter 4.1)
//! from numpy.
//!
//! One native class, `Graph`, holds an undirected weighted graph of
//! [`formation_consensus::graph`] (its generators are static methods); the spectra of
//! [`formation_consensus::spectrum`] are functions of it. Bad input raises
//! `ValueError` naming the argument and its value. The estimators and their analysis
//! are in [`crate::estimation`].
//!
//! The doc comments of the `#[pyfunction]`s and `#[pymethods]` are the Python docstrings.
// Units in brackets ([s], [1/s]) are text of the Python docstrings, not links.
#![allow(rustdoc::broken_intra_doc_links)]
#![allow(clippy::needless_pass_by_value, clippy::missing_errors_doc)]

use formation_consensus::graph::Graph;
use formation_consensus::lmi::weights::{fastest_mixing_weights, max_connectivity_weights};
use formation_consensus::spectrum::{
    EigenOptions, algebraic_connectivity, fiedler, laplacian_eigenvalues, largest_eigenvalue,
};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rand::SeedableRng;

/// The most agents a generator builds (the complete graph: far fewer, see there).
pub const MAX_AGENTS: usize = 10_000_000;
/// The most agents of the complete graph (its edges grow as `n²`).
pub const MAX_COMPLETE: usize = 10_000;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn agents(name: &str, n: usize, max: usize) -> PyResult<usize> {
    if n == 0 || n > max {
        return Err(PyValueError::new_err(format!(
            "{name} = {n}, expected between 1 and {max}"
        )));
    }
    Ok(n)
}

fn probability(name: &str, p: f64) -> PyResult<f64> {
    if p.is_finite() && (0.0..=1.0).contains(&p) {
        Ok(p)
    } else {
        Err(PyValueError::new_err(format!(
            "{name} = {p}, expected a probability in [0, 1]"
        )))
    }
}

/// The edges `(m, 2)` and their weights `(m,)` returned to Python.
type EdgeArrays<'py> = (Bound<'py, PyArray2<i64>>, Bound<'py, PyArray1<f64>>);

/// An undirected weighted communication graph: `L = D − A`.
///
/// Build one with a generator (``Graph.ring(6)``, ``Graph.random_geometric(...)``) or
/// from an edge list (``Graph.from_edges(n, edges, weights)``).
#[pyclass(name = "Graph", module = "formation._formation", frozen)]
#[derive(Debug, Clone)]
pub struct GraphPy {
    /// The graph.
    pub graph: Graph,
}

#[pymethods]
impl GraphPy {
    /// The path ``0 – 1 – … – n−1``.
    #[staticmethod]
    #[pyo3(text_signature = "(n)")]
    fn line(n: usize) -> PyResult<Self> {
        Ok(Self {
            graph: Graph::line(agents("n", n, MAX_AGENTS)?),
        })
    }

    /// The cycle on ``n`` agents.
    #[staticmethod]
    #[pyo3(text_signature = "(n)")]
    fn ring(n: usize) -> PyResult<Self> {
        Ok(Self {
            graph: Graph::ring(agents("n", n, MAX_AGENTS)?),
        })
    }

    /// The star with centre ``0``.
    #[staticmethod]
    #[pyo3(text_signature = "(n)")]
    fn star(n: usize) -> PyResult<Self> {
        Ok(Self {
            graph: Graph::star(agents("n", n, MAX_AGENTS)?),
        })
    }

    /// The complete graph (at most 10 000 agents).
    #[staticmethod]
    #[pyo3(text_signature = "(n)")]
    fn complete(n: usize) -> PyResult<Self> {
        Ok(Self {
            graph: Graph::complete(agents("n", n, MAX_COMPLETE)?),
        })
    }

    /// A rooted tree filled breadth-first, ``branching`` children per node.
    #[staticmethod]
    #[pyo3(text_signature = "(n, branching)")]
    fn tree(n: usize, branching: usize) -> PyResult<Self> {
        if branching == 0 {
            return Err(value_error("branching = 0, expected at least 1"));
        }
        Ok(Self {
            graph: Graph::tree(agents("n", n, MAX_AGENTS)?, branching),
        })
    }

    /// The 6-agent diamond (octahedron) graph.
    #[staticmethod]
    #[pyo3(text_signature = "()")]
    fn diamond() -> Self {
        Self {
            graph: Graph::diamond(),
        }
    }

    /// The 8-agent cube graph.
    #[staticmethod]
    #[pyo3(text_signature = "()")]
    fn cube() -> Self {
        Self {
            graph: Graph::cube(),
        }
    }

    /// The ``rows × cols`` grid.
    #[staticmethod]
    #[pyo3(text_signature = "(rows, cols)")]
    fn grid(rows: usize, cols: usize) -> PyResult<Self> {
        agents("rows * cols", rows.saturating_mul(cols), MAX_AGENTS)?;
        Ok(Self {
            graph: Graph::grid(rows, cols),
        })
    }

    /// The ``d``-dimensional hypercube (``2**d`` agents, ``d ≤ 23``).
    #[staticmethod]
    #[pyo3(text_signature = "(d)")]
    fn hypercube(d: u32) -> PyResult<Self> {
        if d > 23 {
            return Err(PyValueError::new_err(format!(
                "d = {d}, expected at most 23"
            )));
        }
        Ok(Self {
            graph: Graph::hypercube(d),
        })
    }

    /// Erdős–Rényi ``G(n, p)`` from ``seed``.
    #[staticmethod]
    #[pyo3(text_signature = "(n, p, seed)")]
    fn erdos_renyi(n: usize, p: f64, seed: u64) -> PyResult<Self> {
        Ok(Self {
            graph: Graph::erdos_renyi(agents("n", n, MAX_COMPLETE)?, probability("p", p)?, seed),
        })
    }

    /// A random geometric graph: ``n`` points uniform in the unit square (``dim=2``) or
    /// cube (``dim=3``) from ``seed``, joined when closer than ``radius``.
    #[staticmethod]
    #[pyo3(signature = (n, radius, seed, dim = 2))]
    #[pyo3(text_signature = "(n, radius, seed, dim=2)")]
    fn random_geometric(n: usize, radius: f64, seed: u64, dim: u32) -> PyResult<Self> {
        let n = agents("n", n, MAX_AGENTS)?;
        if !(radius.is_finite() && radius > 0.0) {
            return Err(PyValueError::new_err(format!(
                "radius = {radius}, expected a finite value > 0"
            )));
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let graph = match dim {
            2 => Graph::random_geometric_square(n, radius, &mut rng),
            3 => Graph::random_geometric_cube(n, radius, &mut rng),
            _ => {
                return Err(PyValueError::new_err(format!(
                    "dim = {dim}, expected 2 or 3"
                )));
            }
        };
        Ok(Self { graph })
    }

    /// The graph on ``n`` agents with the undirected ``edges`` (``(m, 2)`` integers) and
    /// their ``weights`` (``(m,)``, all 1 if omitted).
    #[staticmethod]
    #[pyo3(signature = (n, edges, weights = None))]
    #[pyo3(text_signature = "(n, edges, weights=None)")]
    fn from_edges(n: usize, edges: Vec<Vec<i64>>, weights: Option<Vec<f64>>) -> PyResult<Self> {
        let n = agents("n", n, MAX_AGENTS)?;
        if let Some(w) = &weights
            && w.len() != edges.len()
        {
            return Err(PyValueError::new_err(format!(
                "weights has {} entries for {} edges",
                w.len(),
                edges.len()
            )));
        }
        let mut list = Vec::with_capacity(edges.len());
        for (k, row) in edges.iter().enumerate() {
            let index = |x: &i64| u32::try_from(*x).ok();
            let (Some(i), Some(j), 2) = (
                row.first().and_then(index),
                row.get(1).and_then(index),
                row.len(),
            ) else {
                return Err(PyValueError::new_err(format!(
                    "edges[{k}] = {row:?}, expected a pair of agent indices in [0, {n})"
                )));
            };
            let w = weights
                .as_ref()
                .and_then(|w| w.get(k))
                .copied()
                .unwrap_or(1.0);
            list.push((i, j, w));
        }
        Graph::check_edges(n, &list).map_err(value_error)?;
        Ok(Self {
            graph: Graph::from_edges(n, &list),
        })
    }

    fn __len__(&self) -> usize {
        self.graph.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Graph(agents={}, edges={})",
            self.graph.len(),
            self.graph.edge_count()
        )
    }

    /// The number of undirected edges.
    #[getter]
    fn edge_count(&self) -> usize {
        self.graph.edge_count()
    }

    /// The edges ``(m, 2)`` (``i < j``) and their weights ``(m,)``.
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<EdgeArrays<'py>> {
        let list: Vec<_> = self.graph.edges().collect();
        let pairs: Vec<i64> = list
            .iter()
            .flat_map(|(i, j, _)| [i64::from(*i), i64::from(*j)])
            .collect();
        let w: Vec<f64> = list.iter().map(|(_, _, w)| *w).collect();
        let pairs = Array2::from_shape_vec((list.len(), 2), pairs).map_err(value_error)?;
        Ok((pairs.into_pyarray(py), Array1::from(w).into_pyarray(py)))
    }

    /// The nonnegative edge weights on this graph's edges with ``Σ w = budget`` that
    /// maximize ``λ₂(L(w))``, found by a semidefinite program (Clarabel).
    ///
    /// Returns ``(graph, lambda2)``: the graph with those weights (edges whose weight is
    /// below 1e-9 left out) and its ``λ₂``. On the complete graph of ``n`` agents the
    /// optimum is uniform with ``λ₂ = 2·budget/(n − 1)``; on the star,
    /// ``budget/(n − 1)``.
    ///
    /// Raises ``ValueError`` for a disconnected graph, fewer than two agents or a
    /// budget that is not positive and finite.
    ///
    /// >>> from formation.consensus import Graph
    /// >>> g, lam = Graph.complete(5).max_connectivity_weights(1.0)
    /// >>> round(lam, 6)
    /// 0.5
    #[pyo3(signature = (budget = 1.0))]
    fn max_connectivity_weights(&self, py: Python<'_>, budget: f64) -> PyResult<(Self, f64)> {
        let n = self.graph.len();
        let g = &self.graph;
        let w = py
            .detach(|| max_connectivity_weights(g, budget))
            .map_err(value_error)?;
        Ok((Self { graph: w.graph(n) }, w.value))
    }

    /// The fastest-mixing weights on this graph's edges: every weighted degree at most
    /// 1, so ``W = I − L(w)`` is symmetric and stochastic, with the smallest second
    /// largest eigenvalue modulus ``SLEM = ‖W − 𝟙𝟙ᵀ/n‖₂`` (a semidefinite program,
    /// Clarabel). The averaging iteration ``x ← W x`` converges as ``SLEMᵏ``.
    ///
    /// Returns ``(graph, slem)``. On the path of ``n`` agents every weight is ½ and
    /// ``SLEM = cos(π/n)``.
    ///
    /// Raises ``ValueError`` for a disconnected graph or fewer than two agents.
    ///
    /// >>> import math
    /// >>> from formation.consensus import Graph
    /// >>> g, slem = Graph.line(4).fastest_mixing_weights()
    /// >>> abs(slem - math.cos(math.pi / 4)) < 1e-6
    /// True
    fn fastest_mixing_weights(&self, py: Python<'_>) -> PyResult<(Self, f64)> {
        let n = self.graph.len();
        let g = &self.graph;
        let w = py
            .detach(|| fastest_mixing_weights(g))
            .map_err(value_error)?;
        Ok((Self { graph: w.graph(n) }, w.value))
    }

    /// The weighted degrees ``dᵢ = Σⱼ aᵢⱼ``, ``(n,)``.
    fn degrees<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let d: Vec<f64> = (0..self.graph.len())
            .map(|i| self.graph.degree(i))
            .collect();
        Array1::from(d).into_pyarray(py)
    }

    /// The Laplacian ``L = D − A``, ``(n, n)`` (dense: at most 10 000 agents).
    fn laplacian<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        agents("len(graph)", self.graph.len(), MAX_COMPLETE)?;
        Ok(dense(py, &self.graph.laplacian()))
    }

    /// The grounded Laplacian: ``L`` without the rows and columns of ``removed``.
    #[pyo3(text_signature = "($self, removed)")]
    fn grounded_laplacian<'py>(
        &self,
        py: Python<'py>,
        removed: Vec<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        agents("len(graph)", self.graph.len(), MAX_COMPLETE)?;
        let m = self
            .graph
            .grounded_laplacian(&removed)
            .map_err(value_error)?;
        Ok(dense(py, &m))
    }

    /// Whether every agent reaches every other.
    fn is_connected(&self) -> bool {
        self.graph.is_connected()
    }

    /// The number of connected components.
    fn component_count(&self) -> usize {
        self.graph.component_count()
    }

    /// The (weighted) number of spanning trees, by the matrix-tree theorem; an ``int``
    /// when it is exact, else a ``float``.
    fn spanning_trees(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let t = self.graph.spanning_trees().map_err(value_error)?;
        if let Some(exact) = t.exact() {
            return Ok(exact.into_pyobject(py)?.into_any().unbind());
        }
        let count = t.count().map_err(value_error)?;
        Ok(count.into_pyobject(py)?.into_any().unbind())
    }
}

fn dense<'py>(
    py: Python<'py>,
    m: &formation_so3::nalgebra::DMatrix<f64>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(r, c)| m[(r, c)]).into_pyarray(py)
}

fn options(tolerance: f64, basis: usize, max_applications: usize) -> PyResult<EigenOptions> {
    EigenOptions::try_new(tolerance, basis, max_applications).map_err(value_error)
}

/// Every Laplacian eigenvalue, ascending (dense; at most 8192 agents).
#[pyfunction(name = "laplacian_eigenvalues")]
#[pyo3(text_signature = "(graph, /)")]
pub fn laplacian_eigenvalues_py<'py>(
    py: Python<'py>,
    graph: &GraphPy,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let g = &graph.graph;
    let v = py
        .detach(|| laplacian_eigenvalues(g))
        .map_err(value_error)?;
    Ok(Array1::from(v).into_pyarray(py))
}

/// ``λ₂`` and the Fiedler vector of a connected graph (sparse: Lanczos on the grounded
/// pseudo-inverse, one sparse Cholesky factorization), returned as
/// ``(lambda_2, vector)``.
#[pyfunction(name = "fiedler")]
#[pyo3(signature = (graph, /, *, tolerance = 1e-10, basis = 24, max_applications = 3000))]
#[pyo3(text_signature = "(graph, /, *, tolerance=1e-10, basis=24, max_applications=3000)")]
pub fn fiedler_py<'py>(
    py: Python<'py>,
    graph: &GraphPy,
    tolerance: f64,
    basis: usize,
    max_applications: usize,
) -> PyResult<(f64, Bound<'py, PyArray1<f64>>)> {
    let o = options(tolerance, basis, max_applications)?;
    let g = &graph.graph;
    let f = py.detach(|| fiedler(g, &o)).map_err(value_error)?;
    Ok((f.lambda_2, Array1::from(f.vector).into_pyarray(py)))
}

/// The algebraic connectivity ``λ₂`` of a connected graph (sparse).
#[pyfunction(name = "algebraic_connectivity")]
#[pyo3(text_signature = "(graph, /)")]
pub fn algebraic_connectivity_py(py: Python<'_>, graph: &GraphPy) -> PyResult<f64> {
    let g = &graph.graph;
    py.detach(|| algebraic_connectivity(g)).map_err(value_error)
}

/// The largest Laplacian eigenvalue ``λₙ`` (sparse).
#[pyfunction(name = "largest_eigenvalue")]
#[pyo3(signature = (graph, /, *, tolerance = 1e-10, basis = 24, max_applications = 3000))]
#[pyo3(text_signature = "(graph, /, *, tolerance=1e-10, basis=24, max_applications=3000)")]
pub fn largest_eigenvalue_py(
    py: Python<'_>,
    graph: &GraphPy,
    tolerance: f64,
    basis: usize,
    max_applications: usize,
) -> PyResult<f64> {
    let o = options(tolerance, basis, max_applications)?;
    let g = &graph.graph;
    py.detach(|| largest_eigenvalue(g, &o))
        .map(|l| l.lambda_n)
        .map_err(value_error)
}

/// Registers the class and the functions.
///
/// # Errors
/// If one cannot be added.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<GraphPy>()?;
    m.add_function(wrap_pyfunction!(laplacian_eigenvalues_py, m)?)?;
    m.add_function(wrap_pyfunction!(fiedler_py, m)?)?;
    m.add_function(wrap_pyfunction!(algebraic_connectivity_py, m)?)?;
    m.add_function(wrap_pyfunction!(largest_eigenvalue_py, m)?)?;
    Ok(())
}
