//! Chapter 5.1: robust and H∞ consensus of linear agents over a polytope of models,
//! with gains synthesized by LMI (5.20) and by the derived H∞ vertex LMI.

// Helpers outside `#[test]` functions set the scenarios up; a failure is a test failure.
#![allow(clippy::unwrap_used)]

use formation_consensus::graph::Graph;
use formation_consensus::lmi::l2_gain::{measured_l2_gain, simulate};
use formation_consensus::lmi::verify::{disagreement_abscissae, disagreement_hinf_norms};
use formation_consensus::lmi::{
    DesignError, HinfOptions, LaplacianSpectrum, Polytope, PolytopeError, RobustOptions,
    design_hinf_consensus, design_robust_consensus,
};
use formation_consensus::lti::LtiAgent;
use formation_consensus::lti_consensus::{LtiConsensus, LtiSums};
use formation_law::integrator::rk4;
use formation_law::{AgentLaw, Certificate, Neighbor, Plant, Real};
use nalgebra::{DMatrix, Matrix3, SMatrix, SVector, Vector1, Vector3, dmatrix};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A third-order chain `x⃛ = −a₀x − a₁ẋ − a₂ẍ + u + k₁ sin(x)`.
fn chain(a0: f64, a1: f64, a2: f64) -> DMatrix<f64> {
    dmatrix![0.0, 1.0, 0.0; 0.0, 0.0, 1.0; -a0, -a1, -a2]
}

const LIPSCHITZ: f64 = 0.3;

/// The robust-consensus model: `a₀ ∈ [−0.1, 0.5]`, `a₁ ∈ [−0.2, 1]`, `a₂ = 0.5`, four
/// vertices, unstable at three of them (the first grows as `e^{0.45t}`), `k₁ = 0.3`.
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
    .nonlinearity(dmatrix![0.0; 0.0; 1.0], LIPSCHITZ)
    .disturbance(dmatrix![0.0; 1.0; 0.5])
    .performance(dmatrix![1.0, 0.0, 0.0])
    .build()
    .unwrap()
}

/// The H∞ model: `a₀ ∈ [0.1, 0.4]`, `a₁ ∈ [0.5, 1.5]`, `a₂ = 1`, every vertex stable
/// (so a long disturbance run from rest stays bounded), `k₁ = 0.3`, `D = (0, 1, ½)`,
/// `z = C(x − x̄)` with `C = (1, 0, 0)`.
fn hinf_model() -> Polytope {
    Polytope::builder(
        vec![
            chain(0.1, 0.5, 1.0),
            chain(0.1, 1.5, 1.0),
            chain(0.4, 0.5, 1.0),
            chain(0.4, 1.5, 1.0),
        ],
        dmatrix![0.0; 0.0; 1.0],
    )
    .nonlinearity(dmatrix![0.0; 0.0; 1.0], LIPSCHITZ)
    .disturbance(dmatrix![0.0; 1.0; 0.5])
    .performance(dmatrix![1.0, 0.0, 0.0])
    .build()
    .unwrap()
}

fn nonlinearity<T: Real>(x: &SVector<T, 3>) -> Vector1<T> {
    Vector1::new(T::lit(LIPSCHITZ) * x.x.sin())
}

fn to_static<const R: usize, const C: usize, T: Real>(m: &DMatrix<f64>) -> SMatrix<T, R, C> {
    SMatrix::from_fn(|i, j| T::lit(m[(i, j)]))
}

fn graph() -> Graph {
    // A ring of six with one chord.
    Graph::from_edges(
        6,
        &[
            (0, 1, 1.0),
            (1, 2, 1.0),
            (2, 3, 1.0),
            (3, 4, 1.0),
            (4, 5, 1.0),
            (5, 0, 1.0),
            (0, 3, 1.0),
        ],
    )
}

const AGENTS: usize = 6;

/// The network of agents at `A` under `law` from seeded random states, integrated as
/// one system by `formation_law`'s RK4 (one exchange of messages per stage); returns
/// the Lyapunov function (5.11) and the disagreement, sampled every `every` steps.
fn run<T: Real>(
    a: &DMatrix<f64>,
    law: &LtiConsensus<T, 3, 1>,
    seed: u64,
    h: T,
    steps: usize,
    every: usize,
) -> Vec<(T, T)> {
    let plant = LtiAgent::<T, _, 3, 1, 1, 1>::try_new(
        to_static(a),
        SMatrix::from_fn(|i, _| if i == 2 { T::one() } else { T::zero() }),
        SMatrix::from_fn(|i, _| if i == 2 { T::one() } else { T::zero() }),
        SMatrix::zeros(),
        nonlinearity::<T>,
    )
    .unwrap();
    let g = graph();
    assert_eq!(g.len(), AGENTS);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut x: [SVector<T, 3>; AGENTS] =
        core::array::from_fn(|_| SVector::from_fn(|_, _| T::lit(rng.random_range(-2.0..2.0))));
    let figures = |x: &[SVector<T, 3>; AGENTS]| {
        let mut sums = LtiSums::default();
        for (i, xi) in x.iter().enumerate() {
            law.accumulate(
                &mut sums,
                xi,
                g.neighbors(i)
                    .iter()
                    .map(|l| (T::lit(l.weight), &x[l.agent as usize])),
            );
        }
        let f = law.figures(&sums);
        (f.lyapunov, f.disagreement)
    };
    let network = |t: T, x: &[SVector<T, 3>; AGENTS]| -> [SVector<T, 3>; AGENTS] {
        let messages = x.map(|xi| law.broadcast(&xi, &()));
        core::array::from_fn(|i| {
            let heard: Vec<_> = g
                .neighbors(i)
                .iter()
                .map(|l| Neighbor {
                    weight: T::lit(l.weight),
                    message: messages[l.agent as usize],
                })
                .collect();
            let u = law.output(t, &x[i], &(), &(), &heard).command;
            plant.derivative(t, &x[i], &(u, Vector1::zeros()))
        })
    };
    let mut out = Vec::new();
    for k in 0..=steps {
        if k % every == 0 {
            out.push(figures(&x));
        }
        if k < steps {
            #[allow(clippy::cast_precision_loss)]
            let t = T::lit(k as f64) * h;
            x = rk4(&x, t, h, network);
        }
    }
    out
}

fn robust_law<T: Real>() -> (
    LtiConsensus<T, 3, 1>,
    formation_consensus::lmi::RobustDesign,
) {
    let spectrum = LaplacianSpectrum::from_graph(&graph()).unwrap();
    let design = design_robust_consensus(&model(), &spectrum, &RobustOptions::default()).unwrap();
    let law =
        LtiConsensus::try_new(to_static(&design.law_gain()), to_static(&design.p_inv)).unwrap();
    (law, design)
}

#[test]
fn synthesized_gain_drives_disagreement_to_zero_at_vertices_and_inside() {
    // GIVEN the gain of (5.20) for the polytope, WHEN six agents with the Lipschitz
    // nonlinearity run at every vertex and at random interior points, THEN the
    // disagreement vanishes.
    let (law, design) = robust_law::<f64>();
    let m = model();
    let mut points: Vec<DMatrix<f64>> = m.vertices().to_vec();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..4 {
        let rho: Vec<f64> = (0..4).map(|_| rng.random_range(0.0..1.0)).collect();
        points.push(m.interior(&rho).unwrap());
    }
    for (k, a) in points.iter().enumerate() {
        let trace = run(a, &law, 11 + k as u64, 0.005, 8000, 100);
        let (first, last) = (trace[0].1, trace[trace.len() - 1].1);
        assert!(
            last < first * 1e-6,
            "point {k}: disagreement {first:e} → {last:e} (k2 = {}, margin {:e})",
            design.k2,
            design.margin
        );
    }
}

macro_rules! lyapunov_test {
    ($name:ident, $t:ty, $h:expr) => {
        #[test]
        fn $name() {
            // V (5.11) with the synthesized P never increases along the closed loop (at
            // the vertex whose uncoupled agent is marginally stable, so the average
            // stays bounded and f32 can resolve the disagreement to the end).
            let (law, _) = robust_law::<$t>();
            let m = model();
            let trace = run(&m.vertices()[3], &law, 3, $h, 4000, 10);
            for w in trace.windows(2) {
                assert!(
                    w[1].0 <= w[0].0 * (1.0 + 1e-4) + 1e-6,
                    "V rose: {} → {}",
                    w[0].0,
                    w[1].0
                );
            }
            assert!(trace[trace.len() - 1].0 < trace[0].0 * 1e-2);
        }
    };
}
lyapunov_test!(lyapunov_function_5_11_never_increases_f64, f64, 0.005);
lyapunov_test!(lyapunov_function_5_11_never_increases_f32, f32, 0.005);

#[test]
fn disagreement_modes_are_hurwitz_at_every_vertex_for_every_laplacian_eigenvalue() {
    let (_, design) = robust_law::<f64>();
    let spectrum = LaplacianSpectrum::from_graph(&graph()).unwrap();
    let checks = disagreement_abscissae(&model(), &design.law_gain(), &spectrum);
    assert_eq!(checks.len(), 4 * 5);
    for c in checks {
        assert!(c.abscissa < 0.0, "{c:?}");
    }
    // Without the coupling the polytope has unstable vertices: the gain does the work.
    assert!(
        model()
            .vertices()
            .iter()
            .any(|a| formation_consensus::lmi::linalg::spectral_abscissa(a) > 0.0)
    );
}

#[test]
fn the_gain_is_certified_for_any_larger_coupling_and_any_network_with_that_lambda2() {
    let (_, design) = robust_law::<f64>();
    // A larger network with a larger λ₂ (the complete graph) keeps every mode Hurwitz.
    let spectrum = LaplacianSpectrum::from_graph(&Graph::complete(9)).unwrap();
    for c in disagreement_abscissae(&model(), &(design.law_gain() * 3.0), &spectrum) {
        assert!(c.abscissa < 0.0, "{c:?}");
    }
}

#[test]
fn an_infeasible_instance_returns_the_infeasibility_result_and_no_gain() {
    // A stable mode B cannot reach carries a nonlinearity too strong for any P:
    // (5.20)'s (1,1) entry −0.2 p₁₁ + 25 + (P²)₁₁ is positive for every p₁₁ > 0.
    let model = Polytope::builder(vec![dmatrix![-0.1, 0.0; 0.0, 1.0]], dmatrix![0.0; 1.0])
        .nonlinearity(dmatrix![1.0; 0.0], 5.0)
        .build()
        .unwrap();
    let spectrum = LaplacianSpectrum::from_graph(&Graph::ring(5)).unwrap();
    let e = design_robust_consensus(&model, &spectrum, &RobustOptions::default()).unwrap_err();
    assert!(
        matches!(e, DesignError::Infeasible { margin, .. } if margin <= 1e-8),
        "{e}"
    );
    let e = design_hinf_consensus(&model, &spectrum, &HinfOptions::default()).unwrap_err();
    assert!(matches!(e, DesignError::Infeasible { .. }), "{e}");
}

#[test]
fn bad_polytopes_give_typed_errors() {
    let b = dmatrix![0.0; 1.0];
    assert!(matches!(
        Polytope::builder(
            vec![dmatrix![0.0, 1.0; 0.0, 0.0], dmatrix![0.0, 1.0, 0.0]],
            b.clone()
        )
        .build(),
        Err(PolytopeError::Shape {
            matrix: "A",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        Polytope::builder(vec![dmatrix![f64::NAN, 1.0; 0.0, 0.0]], b.clone()).build(),
        Err(PolytopeError::NotFinite {
            matrix: "A",
            index: 0
        })
    ));
    assert!(matches!(
        Polytope::builder(vec![dmatrix![2.0, 0.0; 0.0, 0.0]], b).build(),
        Err(PolytopeError::NotStabilizable { vertex: 0, .. })
    ));
    let disconnected = Graph::from_edges(4, &[(0, 1, 1.0), (2, 3, 1.0)]);
    assert!(LaplacianSpectrum::from_graph(&disconnected).is_err());
    let bad = RobustOptions {
        p_min: f64::NAN,
        ..RobustOptions::default()
    };
    let spectrum = LaplacianSpectrum::from_bounds(1.0, 2.0).unwrap();
    assert!(matches!(
        design_robust_consensus(&model(), &spectrum, &bad),
        Err(DesignError::Option { name: "p_min", .. })
    ));
}

#[test]
fn certified_gamma_bounds_the_exact_norm_and_the_measured_l2_gain() {
    // GIVEN the H∞ design, THEN γ ≥ the exact H∞ norm of the linear disagreement
    // dynamics at every vertex and every λₖ, and γ ≥ the L2 gain measured in simulation
    // (nonlinearity on) under worst-case-seeking disturbances.
    let g = graph();
    let spectrum = LaplacianSpectrum::from_graph(&g).unwrap();
    let m = hinf_model();
    let design = design_hinf_consensus(&m, &spectrum, &HinfOptions::default()).unwrap();
    let norms = disagreement_hinf_norms(&m, &design.law_gain(), &spectrum).unwrap();
    let exact = norms.iter().map(|n| n.norm.value).fold(0.0, f64::max);
    assert!(
        design.gamma >= exact,
        "γ = {} < exact {exact}",
        design.gamma
    );
    let law =
        LtiConsensus::<f64, 3, 1>::try_new(to_static(&design.law_gain()), to_static(&design.p_inv))
            .unwrap();
    let mut measured = 0.0_f64;
    for (k, a) in m.vertices().iter().enumerate() {
        let plant = LtiAgent::<f64, _, 3, 1, 1, 1>::try_new(
            to_static(a),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(0.0, 1.0, 0.5),
            nonlinearity::<f64>,
        )
        .unwrap();
        let gain = measured_l2_gain(
            &plant,
            &law,
            &Vector3::new(0.0, 1.0, 0.5),
            &SMatrix::<f64, 1, 3>::new(1.0, 0.0, 0.0),
            &g,
            0.01,
            20.0,
        )
        .unwrap();
        assert!(
            gain.gain <= design.gamma,
            "vertex {k}: measured {} > γ {}",
            gain.gain,
            design.gamma
        );
        measured = measured.max(gain.gain);
    }
    println!(
        "H∞: certified γ = {:.4}, exact linear norm = {exact:.4} (γ/exact = {:.2}), measured L2 gain = {measured:.4} (γ/measured = {:.2})",
        design.gamma,
        design.gamma / exact,
        design.gamma / measured
    );
    assert!(
        measured > 0.5 * exact,
        "the disturbance search found little: {measured} vs {exact}"
    );
}

#[test]
fn the_same_gain_holds_on_every_network_size_because_only_lambda2_enters() {
    // The design depends on the network through λ₂ only (5.18): the same LMIs for a
    // complete graph of 6 and one of 600 with the same λ₂ scale (λ₂ = n).
    let m = model();
    let a = design_robust_consensus(
        &m,
        &LaplacianSpectrum::from_bounds(6.0, 6.0).unwrap(),
        &RobustOptions::default(),
    )
    .unwrap();
    let b = design_robust_consensus(
        &m,
        &LaplacianSpectrum::from_bounds(600.0, 600.0).unwrap(),
        &RobustOptions::default(),
    )
    .unwrap();
    assert!((&a.p - &b.p).norm() < 1e-9 * a.p.norm());
    assert!((a.k2 * 6.0 - b.k2 * 600.0).abs() < 1e-9 * a.k3);
    let _ = Matrix3::<f64>::identity();
    let _ = simulate::<
        3,
        1,
        1,
        1,
        fn(&SVector<f64, 3>) -> Vector1<f64>,
        fn(f64, usize) -> Vector1<f64>,
        fn(f64, &[SVector<f64, 3>]),
    >;
}
