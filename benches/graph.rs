//! Sparse Laplacian spectra: `λ₂` (with its Fiedler vector) of a 10⁴-agent random
//! geometric graph of mean degree ≈ 28 and of the 10⁴-ring, and `λₙ` of the former.
//! Each iteration is the whole computation from the graph: checks, ordering,
//! sparse Cholesky factorization and Lanczos.
//!
//! `graph_lambda2_scipy.py` beside this file times SciPy's `eigsh` in shift-invert
//! mode on the identical graphs (it reads the edge lists the `graph_edges` example of
//! formation-consensus writes).

#![allow(missing_docs)] // criterion_group! generates undocumented items

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use formation_consensus::graph::Graph;
use formation_consensus::spectrum::{EigenOptions, fiedler, largest_eigenvalue};
use rand::SeedableRng;

/// The benchmark graph: 10⁴ points in the unit square, radius 0.0303, seed 28 (mean
/// degree 28.0; keep in step with the SciPy script).
const RGG: (usize, f64, u64) = (10_000, 0.0303, 28);
const RING: usize = 10_000;

fn spectra(c: &mut Criterion) {
    let (n, r, seed) = RGG;
    let rgg =
        Graph::random_geometric_square(n, r, &mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
    let ring = Graph::ring(RING);
    let options = EigenOptions::default();
    let mut g = c.benchmark_group("laplacian_spectrum");
    g.sample_size(20).measurement_time(Duration::from_secs(10));
    g.bench_function("lambda_2_rgg_10k_deg28", |b| {
        b.iter(|| fiedler(black_box(&rgg), &options).map(|f| f.lambda_2));
    });
    g.bench_function("lambda_2_ring_10k", |b| {
        b.iter(|| fiedler(black_box(&ring), &options).map(|f| f.lambda_2));
    });
    g.bench_function("lambda_n_rgg_10k_deg28", |b| {
        b.iter(|| largest_eigenvalue(black_box(&rgg), &options).map(|l| l.lambda_n));
    });
    g.finish();
}

criterion_group!(benches, spectra);
criterion_main!(benches);
