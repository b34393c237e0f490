//! Robust-consensus synthesis (5.20), solver time included: the vertex LMIs (one per
//! polytope vertex, the network entering through `λ₂` only) for N = 6 … 1000 agents,
//! against the naive whole-network LMI (size `2n(N − 1)` per vertex, the coupling
//! `L ⊗ BBᵀ` kept whole) for N ≤ 13. The model: n = 3, four vertices, k₁ = 0.3.
//! The CVXPY + Clarabel peer of the same two programs is `lmi_cvxpy.py` beside this
//! file: run both in the same session to compare.

// Setup failures are bugs of the benchmark itself.
#![allow(clippy::expect_used)]

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use formation_consensus::graph::Graph;
use formation_consensus::lmi::sdp::{AffineMatrix, Sdp};
use formation_consensus::lmi::{
    LaplacianSpectrum, Polytope, RobustOptions, design_robust_consensus,
};
use nalgebra::{DMatrix, dmatrix};

fn chain(a0: f64, a1: f64, a2: f64) -> DMatrix<f64> {
    dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; -a0, -a1, -a2]
}

fn model() -> Polytope {
    Polytope::builder(
        vec![
            chain(-0.1, -0.2, 0.5),
            chain(-0.1, 1.0, 0.5),
            chain(0.5, -0.2, 0.5),
            chain(0.5, 1.0, 0.5),
        ],
        dmatrix![0.0; 0.0; 1.0],
    )
    .nonlinearity(dmatrix![0.0; 0.0; 1.0], 0.3)
    .build()
    .expect("valid model")
}

/// The ring's `λ₂ = 2 − 2cos(2π/N)` and `λₙ` (no eigenvalue solver in the loop).
fn ring_spectrum(n: usize) -> LaplacianSpectrum {
    #[allow(clippy::cast_precision_loss)]
    let l2 = 2.0 - 2.0 * (std::f64::consts::TAU / n as f64).cos();
    LaplacianSpectrum::from_bounds(l2, 4.0).expect("connected ring")
}

/// The margin program of (5.18) without the `λ₂` decoupling: per vertex
/// `[(I ⊗ (AP + PAᵀ + k₁²B₁B₁ᵀ)) − k₂ (QᵀLQ ⊗ BBᵀ), I ⊗ P; I ⊗ P, −I] ≼ −tI` on the
/// disagreement subspace (`Q` an orthonormal basis of `𝟙⊥`), with `P`, `k₂`, `t`.
fn naive_margin(model: &Polytope, graph: &Graph) -> f64 {
    let n = model.states();
    let agents = graph.len();
    let r = agents - 1;
    // Q: the last N − 1 eigenvectors of the Laplacian span 𝟙⊥.
    let l = graph.laplacian();
    let eig = l.clone().symmetric_eigen();
    let mut order: Vec<usize> = (0..agents).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let q = DMatrix::from_fn(agents, r, |i, j| eig.eigenvectors[(i, order[j + 1])]);
    let lr = q.transpose() * &l * &q;
    let (b, b1, k1) = (model.b(), model.b1(), model.lipschitz());
    let bbt = b * b.transpose();
    let nonlinear = b1 * b1.transpose() * (k1 * k1);
    let eye = DMatrix::<f64>::identity(n, n);
    let mut sdp = Sdp::new();
    let p = sdp.add_symmetric(n);
    let k2 = sdp.add_variables(1);
    let t = sdp.add_variables(1);
    let size = 2 * n * r;
    for a in model.vertices() {
        let mut g = AffineMatrix::zeros(size);
        for k in 0..r {
            let o = k * n;
            g.add_symmetric(&p, o, o, &(-a), &eye);
            g.add_symmetric(&p, o, o, &(-&eye), &a.transpose());
            g.add_constant(o, o, &(-&nonlinear));
            g.add_symmetric(&p, o, n * r + o, &(-&eye), &eye);
            g.add_constant(n * r + o, n * r + o, &eye);
        }
        g.add_term(k2, 0, 0, &lr.kronecker(&bbt));
        g.add_term(t, 0, 0, &(-DMatrix::<f64>::identity(size, size)));
        sdp.psd(g);
    }
    let mut lower = AffineMatrix::zeros(n);
    lower.add_symmetric(&p, 0, 0, &eye, &eye);
    lower.add_constant(0, 0, &(-&eye * 1e-6));
    sdp.psd(lower);
    sdp.at_most((0..n).map(|i| (p.var(i, i), 1.0)).collect(), 1e4);
    sdp.at_most(vec![(k2, -1.0)], 0.0);
    sdp.at_most(vec![(k2, 1.0)], 1e4);
    sdp.minimize(t, -1.0);
    sdp.solve(200).expect("solvable").x[t]
}

fn bench(c: &mut Criterion) {
    let model = model();
    let options = RobustOptions::default();
    let mut group = c.benchmark_group("robust_consensus_design");
    for agents in [6_usize, 13, 100, 1000] {
        let spectrum = ring_spectrum(agents);
        group.bench_with_input(
            BenchmarkId::new("vertex_lmis", agents),
            &spectrum,
            |bch, s| {
                bch.iter(|| {
                    design_robust_consensus(black_box(&model), black_box(s), &options)
                        .expect("feasible")
                });
            },
        );
    }
    group.sample_size(10);
    for agents in [6_usize, 9, 13] {
        let graph = Graph::ring(agents);
        group.bench_with_input(
            BenchmarkId::new("whole_network_lmi", agents),
            &graph,
            |bch, g| {
                bch.iter(|| naive_margin(black_box(&model), black_box(g)));
            },
        );
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
