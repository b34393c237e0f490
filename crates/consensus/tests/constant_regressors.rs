//! Section 4.2.3–4.2.4 on networks: with constant regressors the error of (4.14) obeys
//! `ė = −(Ψ + L ⊗ I) e` (4.16) and decays at `λ_min(Ψ + L ⊗ I)`, positive if and only if
//! the graph is connected and `Σφᵢφᵢᵀ ≻ 0`; the measured contraction is never below the
//! guaranteed rate (4.61), re-derived, while the printed one promises more.
#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)] // step counts

mod common;

use common::{Network, connected_random, still};
use formation_consensus::estimation::analysis::{
    RateBound, RateBoundInputs, collective_excitation, constant_regressor_rate,
    normalized_constant_regressor_rate,
};
use formation_consensus::estimation::{
    ConsensusEstimator, NormalizedConsensus, Observed, Regression,
};
use formation_consensus::graph::Graph;
use formation_law::{AgentLaw, Certificate, Real};
use nalgebra::{DMatrix, SMatrix, SVector};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const P: usize = 3;

fn random_vector<const K: usize>(rng: &mut ChaCha8Rng, scale: f64) -> SVector<f64, K> {
    SVector::from_fn(|_, _| scale * (2.0 * rng.random::<f64>() - 1.0))
}

fn random_spd<const K: usize>(rng: &mut ChaCha8Rng) -> SMatrix<f64, K, K> {
    let b = SMatrix::<f64, K, K>::from_fn(|_, _| 2.0 * rng.random::<f64>() - 1.0);
    b * b.transpose() + SMatrix::identity() * (0.2 + rng.random::<f64>())
}

/// The two smallest eigenvalues of `blockdiag(γφᵢφᵢᵀ) + L ⊗ I`.
fn two_smallest(graph: &Graph, phi: &[SVector<f64, P>], gain: f64) -> (f64, f64) {
    let n = graph.len();
    let l = graph.laplacian();
    let m = DMatrix::from_fn(n * P, n * P, |r, c| {
        let (i, a, j, b) = (r / P, r % P, c / P, c % P);
        let block = if i == j {
            gain * phi[i][a] * phi[i][b]
        } else {
            0.0
        };
        block + if a == b { l[(i, j)] } else { 0.0 }
    });
    let mut e: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    (e[0], e[1])
}

/// Runs a network of `law` on constant regressors and returns `‖η̃‖` at `t1` and `t2`.
fn error_norms<L>(
    graph: &Graph,
    law: L,
    phi: &[SVector<f64, P>],
    eta: SVector<f64, P>,
    h: f64,
    t1: f64,
    t2: f64,
) -> (f64, f64)
where
    L: AgentLaw<
            f64,
            State = (),
            Input = Regression<f64, P>,
            Estimate = SVector<f64, P>,
            Message = SVector<f64, P>,
        > + Copy,
{
    let n = graph.len();
    let mut net = Network::<f64, L, 1>::new(
        graph.clone(),
        vec![law; n],
        vec![SVector::zeros(); n],
        vec![SVector::zeros(); n],
        |_| (),
    );
    let norm = |net: &Network<f64, L, 1>| {
        net.estimates
            .iter()
            .map(|e| (e - eta).norm_squared())
            .sum::<f64>()
            .sqrt()
    };
    let (k1, k2) = ((t1 / h).round() as usize, (t2 / h).round() as usize);
    let mut at1 = 0.0;
    for k in 0..k2 {
        if k == k1 {
            at1 = norm(&net);
        }
        net.step(
            h,
            still,
            |i, _| Regression::exact(phi[i], &eta),
            |_, _| false,
        );
    }
    (at1, norm(&net))
}

#[test]
fn constant_regressor_error_decays_at_lambda_min_of_psi_plus_laplacian() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let graphs = [
        ("line", Graph::line(5)),
        ("ring", Graph::ring(5)),
        ("complete", Graph::complete(5)),
        ("random", connected_random(6, 0.4, &mut rng)),
    ];
    let gain = 2.0;
    for (name, graph) in graphs {
        // one constant regressor per agent: rank one, so no agent alone is excited
        let phi: Vec<SVector<f64, P>> = (0..graph.len())
            .map(|_| random_vector(&mut rng, 1.0))
            .collect();
        let eta = random_vector::<P>(&mut rng, 2.0);
        let lambda = constant_regressor_rate(&graph, &phi, gain).unwrap();
        let (l1, l2) = two_smallest(&graph, &phi, gain);
        assert!((lambda - l1).abs() < 1e-12);
        assert!(lambda > 0.0, "{name}");
        // measure after the faster modes have died out
        let t1 = 8.0 / (l2 - l1);
        let t2 = t1 + 8.0 / l1;
        let (e1, e2) = error_norms(
            &graph,
            ConsensusEstimator::try_new(gain).unwrap(),
            &phi,
            eta,
            1e-3,
            t1,
            t2,
        );
        let measured = (e1 / e2).ln() / (t2 - t1);
        assert!(
            (measured - lambda).abs() < 5e-3 * lambda,
            "{name}: measured {measured}, λ_min {lambda}"
        );
    }
}

#[test]
fn normalized_estimator_decays_at_its_gain_weighted_rate() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let graph = Graph::ring(4);
    let phi: Vec<SVector<f64, P>> = (0..4).map(|_| random_vector(&mut rng, 1.5)).collect();
    let eta = random_vector::<P>(&mut rng, 1.0);
    let law = NormalizedConsensus::try_new(random_spd::<P>(&mut rng), 0.5).unwrap();
    let lambda = normalized_constant_regressor_rate(&graph, &phi, &law).unwrap();
    assert!(lambda > 0.0);
    let (e1, e2) = error_norms(&graph, law, &phi, eta, 1e-3, 30.0, 30.0 + 8.0 / lambda);
    let measured = (e1 / e2).ln() / (8.0 / lambda);
    assert!(
        (measured - lambda).abs() < 5e-3 * lambda,
        "measured {measured}, λ {lambda}"
    );
}

#[test]
fn the_rate_vanishes_on_a_disconnected_graph_or_without_collective_excitation() {
    let x = SVector::<f64, P>::x();
    let y = SVector::<f64, P>::y();
    let z = SVector::<f64, P>::z();
    let eta = SVector::<f64, P>::new(1.0, -1.0, 2.0);
    let law = ConsensusEstimator::try_new(1.0).unwrap();
    // together the three axes; split {0, 1} | {2}: neither part sees all of them
    let phi = [x, y, z];
    let split = Graph::from_edges(3, &[(0, 1, 1.0)]);
    assert!(constant_regressor_rate(&Graph::line(3), &phi, 1.0).unwrap() > 0.1);
    assert!(constant_regressor_rate(&split, &phi, 1.0).unwrap().abs() < 1e-12);
    let (e0, e1) = error_norms(&split, law, &phi, eta, 1e-2, 0.0, 40.0);
    assert!(e1 > 0.5 * e0, "{e0} → {e1}");
    // connected, but every regressor in the x–y plane: the z error never decays
    let flat = [x, y, x + y];
    assert!(
        constant_regressor_rate(&Graph::complete(3), &flat, 1.0)
            .unwrap()
            .abs()
            < 1e-12
    );
    let (_, e1) = error_norms(&Graph::complete(3), law, &flat, eta, 1e-2, 0.0, 40.0);
    assert!((e1 - 3.0_f64.sqrt() * 2.0).abs() < 1e-6, "{e1}"); // ‖(0, 0, 2)‖ for each of 3 agents
}

/// One randomized case: `n` agents, regressors constant or sinusoidal, the normalized
/// estimator with a random Γ and κ; returns (guaranteed, worst measured) contraction.
fn bound_case(seed: u64) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = 3 + (rng.next_u32() % 4) as usize;
    let graph = connected_random(n, 0.5, &mut rng);
    let law = NormalizedConsensus::try_new(
        random_spd::<P>(&mut rng),
        if seed.is_multiple_of(2) {
            0.0
        } else {
            rng.random::<f64>()
        },
    )
    .unwrap();
    let a: Vec<SVector<f64, P>> = (0..n).map(|_| random_vector(&mut rng, 1.0)).collect();
    let b: Vec<SVector<f64, P>> = (0..n)
        .map(|_| random_vector(&mut rng, if seed.is_multiple_of(3) { 0.0 } else { 1.0 }))
        .collect();
    let w: Vec<f64> = (0..n).map(|_| 0.5 + 2.0 * rng.random::<f64>()).collect();
    let phi = move |i: usize, t: f64| a[i] + b[i] * (w[i] * t).sin();
    let eta = random_vector::<P>(&mut rng, 1.0);
    let h = 1e-3;
    let window = 0.01 * f64::from(20 + rng.next_u32() % 280);
    let width = (window / h).round() as usize;
    let steps = 4 * width;
    // the record the analysis reads: every agent's regressor on the step grid
    let record: Vec<Vec<SVector<f64, P>>> = (0..n)
        .map(|i| (0..=steps).map(|k| phi(i, k as f64 * h)).collect())
        .collect();
    let excitation = collective_excitation(&record, h, window).unwrap();
    let beta = record
        .iter()
        .flatten()
        .map(SVector::norm)
        .fold(0.0, f64::max);
    let bound = RateBound::for_normalized(&graph, &excitation, beta, &law).unwrap();
    let mut net = Network::<f64, _, 1>::new(
        graph,
        vec![law; n],
        vec![SVector::zeros(); n],
        (0..n).map(|_| random_vector(&mut rng, 1.0)).collect(),
        |_| (),
    );
    let mut v = Vec::with_capacity(steps + 1);
    for _ in 0..=steps {
        v.push(
            net.figures(&law, |i| Observed {
                estimate: net.estimates[i],
                truth: eta,
            })
            .lyapunov,
        );
        net.step(
            h,
            still,
            |i, t| Regression::exact(phi(i, t), &eta),
            |_, _| false,
        );
    }
    let worst = v
        .iter()
        .zip(v.iter().skip(width))
        .map(|(a, b)| 1.0 - b / a)
        .fold(f64::INFINITY, f64::min);
    (bound.contraction(), worst)
}

#[test]
fn measured_contraction_is_never_below_the_guaranteed_rate() {
    for seed in 0..24 {
        let (guaranteed, measured) = bound_case(seed);
        assert!(
            (0.0..1.0).contains(&guaranteed),
            "seed {seed}: {guaranteed}"
        );
        assert!(
            measured >= guaranteed * (1.0 - 1e-9),
            "seed {seed}: measured {measured} < guaranteed {guaranteed}"
        );
    }
}

#[test]
fn guaranteed_rate_never_exceeds_the_exact_rate_for_constant_regressors() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for _ in 0..40 {
        let n = 2 + (rng.next_u32() % 5) as usize;
        let graph = connected_random(n, 0.5, &mut rng);
        let phi: Vec<SVector<f64, P>> = (0..n).map(|_| random_vector(&mut rng, 2.0)).collect();
        let gain = 0.1 + 3.0 * rng.random::<f64>();
        let lambda = constant_regressor_rate(&graph, &phi, gain).unwrap();
        let window = 0.05 + 5.0 * rng.random::<f64>();
        let record: Vec<Vec<SVector<f64, P>>> = phi.iter().map(|p| vec![*p; 11]).collect();
        let excitation = collective_excitation(&record, window / 10.0, window).unwrap();
        let beta = phi.iter().map(SVector::norm).fold(0.0, f64::max);
        let law = ConsensusEstimator::<f64, P>::try_new(gain).unwrap();
        let bound = RateBound::for_consensus(&graph, &excitation, beta, &law).unwrap();
        // V = ½‖η̃‖² decays as e^{−2λt}: the guarantee can only be slower
        let (guaranteed, exact) = (bound.lyapunov_rate(), 2.0 * lambda);
        assert!(
            guaranteed <= exact * (1.0 + 1e-9) + 1e-12,
            "{guaranteed} vs {exact}"
        );
    }
}

/// The printed (4.57) and (4.61): `Δ` with `m'²` and no `Γ` in the consensus terms,
/// and the division by `Δ`; the worst case over `x` on a fine grid.
fn printed_contraction(p: &RateBoundInputs) -> f64 {
    let (n, t, a0, b0, beta) = (
        p.agents as f64,
        p.window,
        p.alpha0,
        p.beta0,
        p.regressor_bound,
    );
    let (m, gmin, gmax, l2, ln) = (
        p.normalization_bound,
        p.gain_min,
        p.gain_max,
        p.lambda2,
        p.lambda_max,
    );
    let delta = (ln * gmax * gmax * m * m * beta * beta * t * t / (1.0 + 2.0 * ln * ln * t * t))
        .max(2.0 * t * t * ln / (m + beta.powi(4) * gmax * gmax * t * t));
    let g3 = (1.0 / (delta * (2.0 * m + 2.0 * beta.powi(4) * gmax * gmax * t * t)))
        .min(t / (4.0 * delta * (1.0 + 2.0 * ln * ln * t * t)));
    (0..=10_000)
        .map(|k| {
            let x = f64::from(k) / 10_000.0;
            let eb = x / n.sqrt();
            let g2 = (eb * eb * a0 * t - 2.0 * n * b0 * t * eb * (1.0 - x * x).max(0.0).sqrt())
                .max(l2 * (1.0 - x * x));
            gmin * g2 * g3
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn printed_rate_bound_promises_more_than_a_network_delivers() {
    // three agents on a line, constant regressors, a short window
    let graph = Graph::line(3);
    let phi = [
        SVector::<f64, P>::new(1.0, 0.2, 0.0),
        SVector::<f64, P>::new(0.0, 1.0, 0.3),
        SVector::<f64, P>::new(0.4, 0.0, 1.0),
    ];
    let eta = SVector::<f64, P>::new(1.0, 2.0, 3.0);
    let law = ConsensusEstimator::try_new(1.0).unwrap();
    // a short window: the printed bound grows like 1/T₀ there
    let (h, window) = (1e-4, 1e-3);
    let record: Vec<Vec<SVector<f64, P>>> = phi.iter().map(|p| vec![*p; 11]).collect();
    let e = collective_excitation(&record, h, window).unwrap();
    let beta = phi.iter().map(SVector::norm).fold(0.0, f64::max);
    let bound = RateBound::for_consensus(&graph, &e, beta, &law).unwrap();
    let printed = printed_contraction(bound.inputs());
    // measured: the worst one-window contraction of V over a run
    let mut net = Network::<f64, _, 1>::new(
        graph,
        vec![law; 3],
        vec![SVector::zeros(); 3],
        vec![SVector::zeros(); 3],
        |_| (),
    );
    let mut v = Vec::new();
    for _ in 0..=30_000 {
        v.push(
            net.figures(&law, |i| Observed {
                estimate: net.estimates[i],
                truth: eta,
            })
            .lyapunov,
        );
        net.step(
            h,
            still,
            |i, _| Regression::exact(phi[i], &eta),
            |_, _| false,
        );
    }
    let measured = v
        .iter()
        .zip(v.iter().skip(10))
        .map(|(a, b)| 1.0 - b / a)
        .fold(f64::INFINITY, f64::min);
    assert!(
        printed > 10.0 * measured,
        "printed {printed} vs measured {measured}"
    );
    assert!(
        bound.contraction() <= measured,
        "{} vs {measured}",
        bound.contraction()
    );
}

/// `V` of (4.14) and (4.19) never increases, in both widths.
macro_rules! lyapunov_never_increases {
    ($name:ident, $t:ty) => {
        #[test]
        fn $name() {
            fn run<L>(
                graph: &Graph,
                law: L,
                phi: &[SVector<$t, P>; 4],
                eta: SVector<$t, P>,
                start: &[SVector<$t, P>],
            ) -> $t
            where
                L: AgentLaw<
                        $t,
                        State = (),
                        Input = Regression<$t, P>,
                        Estimate = SVector<$t, P>,
                        Message = SVector<$t, P>,
                    > + Certificate<$t, Agent = Observed<$t, P>>
                    + Copy,
            {
                let mut net = Network::<$t, L, 1>::new(
                    graph.clone(),
                    vec![law; 4],
                    vec![SVector::zeros(); 4],
                    start.to_vec(),
                    |_| (),
                );
                let mut last = <$t>::INFINITY;
                for _ in 0..3000 {
                    let v = net
                        .figures(&law, |i| Observed {
                            estimate: net.estimates[i],
                            truth: eta,
                        })
                        .lyapunov;
                    assert!(
                        v <= last * (1.0 + 8.0 * <$t>::eps()),
                        "V rose: {last} → {v}"
                    );
                    last = v;
                    net.step(
                        0.01,
                        still,
                        |i, _| Regression::exact(phi[i], &eta),
                        |_, _| false,
                    );
                }
                last
            }
            let graph = Graph::ring(4);
            let phi = [
                SVector::<$t, P>::x(),
                SVector::y(),
                SVector::z(),
                SVector::<$t, P>::new(1.0, 1.0, 1.0),
            ];
            let eta = SVector::<$t, P>::new(1.0, -2.0, 0.5);
            let start: Vec<SVector<$t, P>> = (0..4)
                .map(|i| SVector::repeat(<$t>::from(i as u8) - 1.5))
                .collect();
            let v0 = 0.5 * start.iter().map(|s| (s - eta).norm_squared()).sum::<$t>();
            let v = run(
                &graph,
                ConsensusEstimator::try_new(1.0).unwrap(),
                &phi,
                eta,
                &start,
            );
            assert!(v < 1e-2 * v0, "{v}");
            let gamma = nalgebra::Matrix3::<$t>::new(2.0, 0.5, 0.0, 0.5, 1.0, 0.2, 0.0, 0.2, 1.5);
            let v = run(
                &graph,
                NormalizedConsensus::try_new(gamma, 0.5).unwrap(),
                &phi,
                eta,
                &start,
            );
            assert!(v < 1e-2 * v0, "{v}");
        }
    };
}
lyapunov_never_increases!(consensus_lyapunov_functions_never_increase_f64, f64);
lyapunov_never_increases!(consensus_lyapunov_functions_never_increase_f32, f32);
