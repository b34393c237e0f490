//! The recorded-data estimator (4.74)–(4.77): with no live excitation at all, the
//! network converges once the recorded samples of all agents together have rank `P`
//! (4.77), at least at the rate `λ_min(ρ blockdiag(Gᵢ) + L ⊗ I)`, and not before.
#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::cast_precision_loss
)] // step counts

mod common;

use common::{Network, still};
use formation_consensus::estimation::analysis::{recorded_rank, recorded_rate};
use formation_consensus::estimation::{DataMemory, Observed, RecordedData, Regression};
use formation_consensus::graph::Graph;
use formation_law::Real;
use nalgebra::SVector;

const P: usize = 3;

macro_rules! recorded_data_converges {
    ($name:ident, $t:ty, $tol:expr) => {
        #[test]
        fn $name() {
            let eta = SVector::<$t, P>::new(1.0, -2.0, 0.5);
            let v = |x: $t, y: $t, z: $t| SVector::<$t, P>::new(x, y, z);
            // agent i recorded samples along one or two directions; agent 3 nothing yet
            let samples = [
                vec![v(1.0, 0.0, 0.0), v(2.0, 0.0, 0.0)],
                vec![v(0.0, 1.0, 1.0)],
                vec![v(1.0, 1.0, 1.0)],
                vec![],
            ];
            let graph = Graph::ring(4);
            let laws: Vec<_> = samples
                .iter()
                .map(|s| {
                    let mut m = DataMemory::new();
                    for phi in s {
                        m.record(&Regression::exact(*phi, &eta)).unwrap();
                    }
                    RecordedData::try_new(1.0, 10.0, m).unwrap()
                })
                .collect();
            let rank = |extra: &[SVector<$t, P>]| {
                let z: Vec<SVector<f64, P>> = samples
                    .iter()
                    .flatten()
                    .chain(extra)
                    .map(|p| p.map(f64::from))
                    .collect();
                recorded_rank(&z).unwrap()
            };
            // rank 2: (1, 0, 0), (0, 1, 1), (1, 1, 1) span a plane
            assert_eq!(rank(&[]), 2);
            let start = vec![SVector::<$t, P>::zeros(); 4];
            let mut net =
                Network::<$t, _, 1>::new(graph, laws, vec![SVector::zeros(); 4], start, |_| ());
            let lyapunov = |net: &Network<$t, RecordedData<$t, P>, 1>| {
                net.figures(&net.laws[0], |i| Observed {
                    estimate: net.estimates[i],
                    truth: eta,
                })
                .lyapunov
            };
            let h: $t = 0.005;
            let mut last = lyapunov(&net);
            for _ in 0..12_000 {
                // no live excitation: the agents do not move, φᵢ = 0
                net.step(h, still, |_, _| Regression::default(), |_, _| false);
                let v = lyapunov(&net);
                assert!(
                    v <= last * (1.0 + 8.0 * <$t>::eps()),
                    "V rose: {last} → {v}"
                );
                last = v;
            }
            // the direction the records miss has not moved: the mean estimate along
            // (0, 1, −1) is still that of the start, 0
            let miss = v(0.0, 1.0, -1.0) / (2.0 as $t).sqrt();
            let mean = net
                .estimates
                .iter()
                .fold(SVector::<$t, P>::zeros(), |m, e| m + e)
                / 4.0;
            assert!(mean.dot(&miss).abs() < $tol, "{mean}");
            assert!((mean - eta).dot(&miss).abs() > 1.0);
            // agent 3 records one sample off the plane: rank Z = P, and from here V
            // decays at least at 2λ_min(ρ blockdiag(Gᵢ) + L ⊗ I)
            let extra = v(0.0, 0.0, 1.0);
            net.laws[3]
                .memory_mut()
                .record(&Regression::exact(extra, &eta))
                .unwrap();
            assert_eq!(rank(&[extra]), P);
            let memories: Vec<DataMemory<f64, P>> = samples
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let mut d = DataMemory::new();
                    for phi in s.iter().chain((i == 3).then_some(&extra)) {
                        d.record(&Regression::exact(phi.map(f64::from), &eta.map(f64::from)))
                            .unwrap();
                    }
                    d
                })
                .collect();
            let lambda = recorded_rate(&net.graph, &memories, 10.0).unwrap();
            assert!(lambda > 0.1, "{lambda}");
            let v0 = f64::from(lyapunov(&net));
            for k in 1..=24_000_u32 {
                net.step(h, still, |_, _| Regression::default(), |_, _| false);
                let v = f64::from(lyapunov(&net));
                // the bound is tight here (no live signal: a linear time-invariant
                // network): allow the held-message discretization 0.1 % of the rate,
                // and the rounding floor of the type
                let t = f64::from(k) * f64::from(h);
                let bound = v0 * (-2.0 * 0.999 * lambda * t).exp();
                let floor = 64.0 * f64::from(<$t>::eps()) * v0;
                assert!(v <= bound + floor, "t = {t}: V = {v} above {bound}");
            }
            for e in &net.estimates {
                assert!((e - eta).norm() < $tol, "{e}");
            }
        }
    };
}
recorded_data_converges!(
    recorded_data_converge_once_rank_z_is_full_without_live_excitation_f64,
    f64,
    1e-6
);
recorded_data_converges!(
    recorded_data_converge_once_rank_z_is_full_without_live_excitation_f32,
    f32,
    1e-3
);
