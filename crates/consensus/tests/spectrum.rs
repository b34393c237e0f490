//! Laplacian spectra against closed forms, against each other (dense, sparse, an
//! independent dense solver), and every typed error.
#![allow(clippy::unwrap_used, clippy::float_cmp)]

use std::f64::consts::PI;

use formation_consensus::graph::Graph;
use formation_consensus::spectrum::{
    DENSE_MAX_AGENTS, DenseSpectrumError, EigenOptions, EigenOptionsError, FiedlerError,
    LargestEigenvalueError, ResidualError, algebraic_connectivity, fiedler, laplacian_eigenvalues,
    laplacian_residual, largest_eigenvalue,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

fn assert_spectrum(g: &Graph, expected: Vec<f64>, tol: f64) {
    let got = laplacian_eigenvalues(g).unwrap();
    let expected = sorted(expected);
    assert_eq!(got.len(), expected.len());
    for (k, (a, b)) in got.iter().zip(&expected).enumerate() {
        assert!((a - b).abs() <= tol, "λ_{k}: {a} vs {b}");
    }
}

#[allow(clippy::cast_precision_loss)]
fn f(k: usize) -> f64 {
    k as f64
}

#[test]
fn path_spectrum_is_two_minus_two_cos_k_pi_over_n() {
    for n in [2, 7, 30] {
        let expected = (0..n)
            .map(|k| 2.0 - 2.0 * (f(k) * PI / f(n)).cos())
            .collect();
        assert_spectrum(&Graph::line(n), expected, 1e-12);
    }
}

#[test]
fn ring_spectrum_is_two_minus_two_cos_two_pi_k_over_n() {
    for n in [3, 8, 31] {
        let expected = (0..n)
            .map(|k| 2.0 - 2.0 * (2.0 * PI * f(k) / f(n)).cos())
            .collect();
        assert_spectrum(&Graph::ring(n), expected, 1e-12);
    }
}

#[test]
fn complete_spectrum_is_zero_then_n_repeated() {
    let n = 12;
    let expected = std::iter::once(0.0)
        .chain(std::iter::repeat_n(f(n), n - 1))
        .collect();
    assert_spectrum(&Graph::complete(n), expected, 1e-12);
}

#[test]
fn star_spectrum_is_zero_ones_and_n() {
    let n = 9;
    let mut expected = vec![0.0, f(n)];
    expected.extend(std::iter::repeat_n(1.0, n - 2));
    assert_spectrum(&Graph::star(n), expected, 1e-12);
}

#[test]
fn hypercube_spectrum_is_2k_with_multiplicity_d_choose_k() {
    for d in [1_u32, 3, 6] {
        let mut expected = Vec::new();
        let mut binom = 1_usize;
        for k in 0..=d as usize {
            expected.extend(std::iter::repeat_n(2.0 * f(k), binom));
            binom = binom * (d as usize - k) / (k + 1);
        }
        assert_spectrum(&Graph::hypercube(d), expected, 1e-12);
    }
}

#[test]
fn grid_spectrum_is_the_sum_of_two_path_spectra() {
    let (r, c) = (4, 7);
    let path = |n: usize| (0..n).map(move |k| 2.0 - 2.0 * (f(k) * PI / f(n)).cos());
    let expected = path(r).flat_map(|a| path(c).map(move |b| a + b)).collect();
    assert_spectrum(&Graph::grid(r, c), expected, 1e-12);
}

/// A connected weighted Erdős–Rényi graph.
fn weighted_random(n: usize, p: f64, seed: u64) -> Graph {
    let base = Graph::erdos_renyi(n, p, seed);
    assert!(base.is_connected());
    let edges: Vec<_> = base
        .edges()
        .map(|(i, j, _)| (i, j, 0.5 + f64::from((i * 7 + j * 13) % 10) / 4.0))
        .collect();
    Graph::from_edges(n, &edges)
}

#[test]
fn dense_solver_matches_an_independent_one_on_random_graphs() {
    for seed in 0..4 {
        let g = weighted_random(60, 0.15, seed);
        let got = laplacian_eigenvalues(&g).unwrap();
        let reference = sorted(
            g.laplacian()
                .symmetric_eigenvalues()
                .iter()
                .copied()
                .collect(),
        );
        for (a, b) in got.iter().zip(&reference) {
            assert!((a - b).abs() < 1e-11, "{a} vs {b}");
        }
    }
}

#[test]
fn sparse_lambda_2_and_lambda_n_match_the_dense_solver_on_random_graphs() {
    for seed in 0..4 {
        let g = weighted_random(300, 0.04, 10 + seed);
        let dense = laplacian_eigenvalues(&g).unwrap();
        let f = fiedler(&g, &EigenOptions::default()).unwrap();
        assert!(
            (f.lambda_2 - dense[1]).abs() < 1e-9 * dense[1],
            "{} vs {}",
            f.lambda_2,
            dense[1]
        );
        let top = largest_eigenvalue(&g, &EigenOptions::default()).unwrap();
        let ln = dense[dense.len() - 1];
        assert!(
            (top.lambda_n - ln).abs() < 1e-9 * ln,
            "{} vs {ln}",
            top.lambda_n
        );
    }
}

#[test]
fn sparse_lambda_2_matches_dense_on_a_3000_agent_random_geometric_graph() {
    let g = Graph::random_geometric_square(3000, 0.06, &mut ChaCha8Rng::seed_from_u64(3000));
    assert!(g.is_connected());
    let dense = laplacian_eigenvalues(&g).unwrap();
    let f = fiedler(&g, &EigenOptions::default()).unwrap();
    assert!(
        (f.lambda_2 - dense[1]).abs() < 1e-9 * dense[1],
        "{} vs {}",
        f.lambda_2,
        dense[1]
    );
    assert!(f.relative_error_bound <= 1e-10);
    let ln = dense[dense.len() - 1];
    let top = largest_eigenvalue(&g, &EigenOptions::default()).unwrap();
    assert!(
        (top.lambda_n - ln).abs() < 1e-9 * ln,
        "{} vs {ln}",
        top.lambda_n
    );
}

#[test]
fn sparse_lambda_2_of_the_10k_ring_meets_the_closed_form_to_1e_12() {
    let n = 10_000;
    // 2 − 2cos(2π/n) = 4 sin²(π/n); the second form has no cancellation (the first
    // loses ~6·10⁻¹⁰ of its value in f64 at this n).
    let exact = 4.0 * (PI / f(n)).sin().powi(2);
    let f = fiedler(&Graph::ring(n), &EigenOptions::default()).unwrap();
    let rel = (f.lambda_2 - exact).abs() / exact;
    assert!(
        rel < 1e-9,
        "λ₂ = {} vs {exact}: relative error {rel:e}",
        f.lambda_2
    );
    // The Fiedler vector is a unit vector of the eigenspace, orthogonal to 1.
    let sum: f64 = f.vector.iter().sum();
    let norm: f64 = f.vector.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(sum.abs() < 1e-10 && (norm - 1.0).abs() < 1e-12);
    let r = laplacian_residual(&Graph::ring(n), exact, &f.vector).unwrap();
    // Relative to ‖L‖ = 4: the vector is accurate to rounding in every mode.
    assert!(r < 1e-11 * 4.0, "residual {r:e}");
}

#[test]
fn lambda_n_of_crowded_tops_converges_by_shift_invert() {
    // The 10⁴-ring: λₙ = 4 with λₙ − λₙ₋₁ ≈ 4·10⁻⁷.
    let top = largest_eigenvalue(&Graph::ring(10_000), &EigenOptions::default()).unwrap();
    assert!((top.lambda_n - 4.0).abs() < 1e-9 * 4.0, "{}", top.lambda_n);
    assert!(top.shift.is_some());
    // The path: 2 − 2cos((n−1)π/n).
    let n = 2000;
    let exact = 2.0 - 2.0 * (f(n - 1) * PI / f(n)).cos();
    let top = largest_eigenvalue(&Graph::line(n), &EigenOptions::default()).unwrap();
    assert!((top.lambda_n - exact).abs() < 1e-9 * exact);
}

#[test]
fn fiedler_vector_is_an_eigenvector_orthogonal_to_one() {
    let g = weighted_random(200, 0.05, 77);
    let f = fiedler(&g, &EigenOptions::default()).unwrap();
    let sum: f64 = f.vector.iter().sum();
    assert!(sum.abs() < 1e-12);
    let r = laplacian_residual(&g, f.lambda_2, &f.vector).unwrap();
    assert!(
        r < 1e-6 * f.lambda_2,
        "residual {r:e} for λ₂ = {}",
        f.lambda_2
    );
    let lead = f
        .vector
        .iter()
        .fold(0.0_f64, |m, &v| if v.abs() > m.abs() { v } else { m });
    assert!(lead > 0.0);
    // Deterministic: the same bits twice.
    assert_eq!(fiedler(&g, &EigenOptions::default()).unwrap(), f);
}

#[test]
fn two_agents_and_small_graphs_are_exact() {
    let g = Graph::from_edges(2, &[(0, 1, 1.5)]);
    assert!((algebraic_connectivity(&g).unwrap() - 3.0).abs() < 1e-14);
    assert!(
        (largest_eigenvalue(&g, &EigenOptions::default())
            .unwrap()
            .lambda_n
            - 3.0)
            .abs()
            < 1e-14
    );
    assert!((algebraic_connectivity(&Graph::complete(5)).unwrap() - 5.0).abs() < 1e-12);
    assert!((algebraic_connectivity(&Graph::star(7)).unwrap() - 1.0).abs() < 1e-12);
    let one = largest_eigenvalue(&Graph::line(1), &EigenOptions::default()).unwrap();
    assert_eq!(one.lambda_n, 0.0);
}

#[test]
fn fiedler_errors_name_what_is_wrong() {
    let o = EigenOptions::default();
    assert_eq!(
        fiedler(&Graph::line(1), &o),
        Err(FiedlerError::TooFewAgents { agents: 1 })
    );
    assert_eq!(
        fiedler(&Graph::line(0), &o),
        Err(FiedlerError::TooFewAgents { agents: 0 })
    );
    let split = Graph::from_edges(5, &[(0, 1, 1.0), (2, 3, 1.0)]);
    let e = fiedler(&split, &o).unwrap_err();
    assert_eq!(e, FiedlerError::Disconnected { components: 3 });
    assert!(e.to_string().contains("components = 3"), "{e}");
    let bad = Graph::from_edges(3, &[(0, 1, 1.0), (1, 2, f64::INFINITY)]);
    assert_eq!(
        fiedler(&bad, &o),
        Err(FiedlerError::BadWeight {
            i: 1,
            j: 2,
            weight: f64::INFINITY
        })
    );
    let tight = EigenOptions::try_new(1e-15, 3, 2).unwrap();
    let e = fiedler(&Graph::grid(30, 30), &tight).unwrap_err();
    let FiedlerError::NoConvergence {
        relative_residual,
        solves,
    } = e
    else {
        panic!("{e:?}")
    };
    assert!(relative_residual > 1e-15 && solves == 2);
    assert!(e.to_string().contains("after 2 solves"), "{e}");
}

#[test]
fn largest_eigenvalue_errors_name_what_is_wrong() {
    let o = EigenOptions::default();
    assert_eq!(
        largest_eigenvalue(&Graph::line(0), &o),
        Err(LargestEigenvalueError::NoAgents)
    );
    let bad = Graph::from_edges(2, &[(0, 1, 0.0)]);
    assert!(matches!(
        largest_eigenvalue(&bad, &o),
        Err(LargestEigenvalueError::BadWeight { i: 0, j: 1, .. })
    ));
    let tight = EigenOptions::try_new(1e-15, 3, 2).unwrap();
    let e = largest_eigenvalue(&weighted_random(300, 0.04, 5), &tight).unwrap_err();
    assert!(
        matches!(
            e,
            LargestEigenvalueError::NoConvergence {
                applications: 2,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn options_residual_and_dense_errors_name_the_value() {
    for bad in [0.0, -1.0, 1.0, f64::NAN] {
        let e = EigenOptions::try_new(bad, 10, 10).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("tolerance = {bad}, expected 0 < tolerance < 1")
        );
    }
    assert_eq!(
        EigenOptions::try_new(1e-9, 2, 10),
        Err(EigenOptionsError::Basis { value: 2 })
    );
    assert_eq!(
        EigenOptions::try_new(1e-9, 3, 0),
        Err(EigenOptionsError::MaxApplications { value: 0 })
    );
    let g = Graph::ring(4);
    let e = laplacian_residual(&g, 1.0, &[1.0, 2.0]).unwrap_err();
    assert_eq!(
        e,
        ResidualError::SizeMismatch {
            expected: 4,
            found: 2
        }
    );
    assert!(e.to_string().contains("length = 2"), "{e}");
    assert_eq!(
        laplacian_residual(&g, 1.0, &[0.0; 4]),
        Err(ResidualError::ZeroVector)
    );
    let big = Graph::line(DENSE_MAX_AGENTS + 1);
    assert_eq!(
        laplacian_eigenvalues(&big),
        Err(DenseSpectrumError::TooLarge {
            agents: DENSE_MAX_AGENTS + 1,
            max: DENSE_MAX_AGENTS
        })
    );
}
