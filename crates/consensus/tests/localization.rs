//! The localization claim of Section 4.2: four sensing agents on straight paths, each
//! exciting a two-dimensional subspace of the five parameters of a planar field, so that
//! no agent alone is persistently exciting but the network is. The consensus estimator
//! (4.14) recovers the source position and the Hessian — also with a fifth of the
//! messages lost — and the selfish one (4.11) does not.
#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)] // step counts

mod common;

use common::Network;
use formation_consensus::estimation::analysis::{collective_excitation, excitation};
use formation_consensus::estimation::{
    ConsensusEstimator, FilterPole, Filtered, FilteredEstimate, Full, Observed, Parametrization,
    QuadraticField, Regression, Selfish,
};
use formation_consensus::graph::Graph;
use formation_law::{AgentLaw, Real};
use nalgebra::{Matrix2, SVector, Vector2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Agent `i` runs back and forth along a line: `pᵢ + dᵢ sin(ωᵢ t)`.
struct Paths<T> {
    origin: [Vector2<T>; 4],
    direction: [Vector2<T>; 4],
    omega: [T; 4],
}

impl<T: Real> Paths<T> {
    fn new() -> Self {
        let v = |x: f64, y: f64| Vector2::new(T::lit(x), T::lit(y));
        let r = std::f64::consts::FRAC_1_SQRT_2;
        Self {
            origin: [v(0.0, 0.0), v(0.5, 1.0), v(-1.0, 0.5), v(1.0, -1.0)],
            direction: [v(1.0, 0.0), v(0.0, 1.0), v(r, r), v(r, -r)],
            omega: [T::lit(1.0), T::lit(1.3), T::lit(0.8), T::lit(1.1)],
        }
    }
    fn position(&self, i: usize, t: T) -> Vector2<T> {
        self.origin[i] + self.direction[i] * (self.omega[i] * t).sin()
    }
    fn velocity(&self, i: usize, t: T) -> Vector2<T> {
        self.direction[i] * (self.omega[i] * (self.omega[i] * t).cos())
    }
}

fn field<T: Real>() -> QuadraticField<T, 2> {
    QuadraticField::try_new(
        Matrix2::new(T::lit(2.0), T::lit(0.5), T::lit(0.5), T::lit(1.0)),
        Vector2::new(T::lit(1.0), T::lit(-0.5)),
        T::lit(3.0),
    )
    .unwrap()
}

type Law<T, L> = Filtered<T, Full<2>, L, 2, 5>;

/// The regressors each agent saw, step by step.
type Seen = Vec<Vec<SVector<f64, 5>>>;

/// Runs the four agents for `steps` of `h`, losing each message with probability
/// `loss` (seeded), and returns the network with the regressors each agent saw.
fn run<T, L>(
    inner: L,
    start: L::Estimate,
    graph: Graph,
    h: T,
    steps: usize,
    loss: f64,
) -> (Network<T, Law<T, L>, 2>, Seen)
where
    T: Real,
    L: AgentLaw<T, State = (), Input = Regression<T, 5>> + Copy,
    L::Estimate: formation_law::Manifold<T, Tangent = L::Estimate> + formation_law::VectorSpace<T>,
    L::Message: Copy,
{
    let paths = Paths::<T>::new();
    let f = field::<T>();
    let law = Filtered::new(Full::<2>, FilterPole::try_new(T::one()).unwrap(), inner);
    let positions: Vec<_> = (0..4).map(|i| paths.position(i, T::zero())).collect();
    let estimates: Vec<_> = positions
        .iter()
        .map(|p| law.start(p, f.value(p), start))
        .collect();
    let mut net = Network::new(graph, vec![law; 4], positions, estimates, |x| *x);
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut seen: Seen = (0..4).map(|_| Vec::with_capacity(steps)).collect();
    for _ in 0..steps {
        for (i, s) in seen.iter_mut().enumerate() {
            let p = net.positions[i];
            let r = law.regression(&p, f.value(&p), &net.estimates[i]);
            s.push(
                r.regressor
                    .map(|x| nalgebra::try_convert(x).unwrap_or(f64::NAN)),
            );
        }
        net.step(
            h,
            |i, t| paths.velocity(i, t),
            |i, t| f.value(&paths.position(i, t)),
            |_, _| loss > 0.0 && rng.random::<f64>() < loss,
        );
    }
    (net, seen)
}

/// The largest source-position and Hessian errors over the agents (∞ where the
/// estimated Hessian is singular).
fn recovery_errors<T: Real, E>(
    estimates: &[FilteredEstimate<T, E, 5>],
    inner: impl Fn(&E) -> SVector<T, 5>,
) -> (f64, f64) {
    let f = field::<T>();
    let mut worst = (0.0_f64, 0.0_f64);
    for e in estimates {
        let (dp, dh) = match Full::<2>.recover(&inner(&e.inner)) {
            Ok(s) => (
                (s.position - f.source()).norm(),
                (s.hessian - f.hessian()).norm(),
            ),
            Err(_) => (
                T::max_value().unwrap_or(T::one()),
                T::max_value().unwrap_or(T::one()),
            ),
        };
        let c = |x: T| nalgebra::try_convert::<T, f64>(x).unwrap_or(f64::NAN);
        worst = (worst.0.max(c(dp)), worst.1.max(c(dh)));
    }
    worst
}

#[test]
fn no_agent_alone_is_exciting_but_the_network_is() {
    let (_, seen) = run(
        ConsensusEstimator::<f64, 5>::try_new(5.0).unwrap(),
        SVector::zeros(),
        Graph::ring(4),
        0.01,
        6000,
        0.0,
    );
    // windows of 10 s from t = 10 s on, past the filters' start
    let tail: Vec<_> = seen.iter().map(|s| s[1000..].to_vec()).collect();
    for (i, s) in tail.iter().enumerate() {
        let e = excitation(s, 0.01, 10.0).unwrap();
        assert!(
            e.alpha0 < 1e-9 * e.beta0,
            "agent {i} alone is exciting: {e:?}"
        );
    }
    let e = collective_excitation(&tail, 0.01, 10.0).unwrap();
    assert!(e.alpha0 > 1e-3 * e.beta0, "{e:?}");
}

macro_rules! consensus_recovers {
    ($name:ident, $t:ty, $tol:expr) => {
        #[test]
        fn $name() {
            // 600 s at 10 ms on a ring: every agent within the tolerance of θ* [m] and of H
            // (Frobenius). The floor is the integration residual |z − φᵀη| (≈ 1e-9 in
            // f64 at this step; f32 rounding in f32) amplified by the weak excitation
            // (α₀/β₀ ≈ 0.007).
            let (net, _) = run(
                ConsensusEstimator::<$t, 5>::try_new(20.0).unwrap(),
                SVector::zeros(),
                Graph::ring(4),
                0.01,
                60_000,
                0.0,
            );
            let (dp, dh) = recovery_errors(&net.estimates, |e| *e);
            assert!(
                dp < $tol && dh < $tol,
                "source error {dp} m, Hessian error {dh}"
            );
        }
    };
}
consensus_recovers!(
    consensus_estimates_recover_the_source_and_hessian_f64,
    f64,
    1e-5
);
consensus_recovers!(
    consensus_estimates_recover_the_source_and_hessian_f32,
    f32,
    1e-2
);

#[test]
fn selfish_estimates_do_not_recover_the_source() {
    let (net, _) = run(
        Selfish::<f64, 5>::try_new(20.0).unwrap(),
        SVector::zeros(),
        Graph::ring(4),
        0.01,
        60_000,
        0.0,
    );
    let f = field::<f64>();
    let eta = Full::<2>.parameters(&f).unwrap();
    for (i, e) in net.estimates.iter().enumerate() {
        // each agent learns only the two directions its path excites
        assert!(
            (e.inner - eta).norm() > 0.5,
            "agent {i}: {}",
            (e.inner - eta).norm()
        );
        match Full::<2>.recover(&e.inner) {
            Ok(s) => assert!(
                (s.position - f.source()).norm() > 0.1,
                "agent {i} found the source"
            ),
            Err(err) => assert!(err.to_string().contains("singular"), "{err}"),
        }
    }
}

#[test]
fn consensus_recovers_the_source_with_a_fifth_of_the_messages_lost() {
    // each directed message lost with probability 0.2 (seeded); the receiver keeps the
    // last one it got
    let (net, _) = run(
        ConsensusEstimator::<f64, 5>::try_new(20.0).unwrap(),
        SVector::zeros(),
        Graph::ring(4),
        0.01,
        60_000,
        0.2,
    );
    let (dp, dh) = recovery_errors(&net.estimates, |e| *e);
    assert!(
        dp < 1e-5 && dh < 1e-5,
        "source error {dp} m, Hessian error {dh}"
    );
}

#[test]
fn the_consensus_lyapunov_function_never_increases_along_the_localization_run() {
    let law = ConsensusEstimator::<f64, 5>::try_new(20.0).unwrap();
    let eta = Full::<2>.parameters(&field::<f64>()).unwrap();
    let (mut net, _) = run(law, SVector::zeros(), Graph::ring(4), 0.01, 0, 0.0);
    let paths = Paths::<f64>::new();
    let f = field::<f64>();
    let mut last = f64::INFINITY;
    for _ in 0..20_000 {
        let v = net
            .figures(&law, |i| Observed {
                estimate: net.estimates[i].inner,
                truth: eta,
            })
            .lyapunov;
        assert!(v <= last * (1.0 + 1e-12), "V rose: {last} → {v}");
        last = v;
        net.step(
            0.01,
            |i, t| paths.velocity(i, t),
            |i, t| f.value(&paths.position(i, t)),
            |_, _| false,
        );
    }
}
