//! No-panic wrappers of the distributed estimators of `formation_consensus::estimation`
//! (Section 4.2): the selfish (4.11), consensus (4.14), normalized (4.19), PI average
//! (4.69), two-time-scale (4.70)–(4.71) and recorded-data (4.74) laws on a regression, and the
//! filtered front-end with the full planar (4.10), full spatial, diagonal (4.8) and
//! isotropic (4.78) parametrizations, in `f32` and `f64`.

use formation_consensus::estimation::{
    AverageTracking, ConsensusEstimator, DataMemory, Diagonal, DriftingSource, FilterPole,
    Filtered, FilteredEstimate, Full, Isotropic, NormalizedConsensus, PiAverage, PiState,
    RecordedData, Regression, Selfish, TwoTimeScale,
};
use formation_law::{AgentLaw, Neighbor, Output};
use nalgebra::{SMatrix, SVector};
use no_panic::no_panic;

/// A wrapper of `$law`'s `output`, its types read from the law.
macro_rules! wrap {
    ($name:ident, $t:ty, $law:ty) => {
        #[no_panic]
        #[inline(never)]
        fn $name(
            law: &$law,
            t: $t,
            own: &<$law as AgentLaw<$t>>::State,
            input: &<$law as AgentLaw<$t>>::Input,
            estimate: &<$law as AgentLaw<$t>>::Estimate,
            neighbours: &[Neighbor<$t, <$law as AgentLaw<$t>>::Message>],
        ) -> Output<(), <$law as AgentLaw<$t>>::Estimate> {
            law.output(t, own, input, estimate, neighbours)
        }
    };
}

macro_rules! wrappers {
    ($t:ty, $selfish:ident, $consensus:ident, $normalized:ident, $two:ident, $recorded:ident,
     $full2:ident, $full3:ident, $diag:ident, $drift:ident, $pi:ident) => {
        wrap!($selfish, $t, Selfish<$t, 5>);
        wrap!($consensus, $t, ConsensusEstimator<$t, 5>);
        wrap!($normalized, $t, NormalizedConsensus<$t, 5>);
        wrap!($two, $t, TwoTimeScale<$t, 5>);
        wrap!($recorded, $t, RecordedData<$t, 5>);
        wrap!($full2, $t, Filtered<$t, Full<2>, ConsensusEstimator<$t, 5>, 2, 5>);
        wrap!($full3, $t, Filtered<$t, Full<3>, NormalizedConsensus<$t, 9>, 3, 9>);
        wrap!($diag, $t, Filtered<$t, Diagonal<3>, TwoTimeScale<$t, 6>, 3, 6>);
        wrap!($drift, $t, DriftingSource<$t, 2>);
        wrap!($pi, $t, PiAverage<$t, 5>);
    };
}

wrappers!(
    f64,
    selfish_f64,
    consensus_f64,
    normalized_f64,
    two_f64,
    recorded_f64,
    full2_f64,
    full3_f64,
    diag_f64,
    drift_f64,
    pi_f64
);
wrappers!(
    f32,
    selfish_f32,
    consensus_f32,
    normalized_f32,
    two_f32,
    recorded_f32,
    full2_f32,
    full3_f32,
    diag_f32,
    drift_f32,
    pi_f32
);

/// Opaque values, so nothing is constant-folded away.
fn opaque<T>(x: T) -> T {
    core::hint::black_box(x)
}

/// Every wrapper of one type on opaque inputs, three neighbours each; a checksum.
macro_rules! drive_type {
    ($t:ty, $selfish:ident, $consensus:ident, $normalized:ident, $two:ident, $recorded:ident,
     $full2:ident, $full3:ident, $diag:ident, $drift:ident, $pi:ident) => {{
        let (Ok(selfish), Ok(consensus), Ok(normalized), Ok(two), Ok(pole)) = (
            Selfish::<$t, 5>::try_new(1.0),
            ConsensusEstimator::<$t, 5>::try_new(1.0),
            NormalizedConsensus::<$t, 5>::with_scalar_gain(1.0, 1.0),
            TwoTimeScale::<$t, 5>::try_new(1.0, 1.0, 0.01),
            FilterPole::<$t>::try_new(1.0),
        ) else {
            return f64::NAN;
        };
        let (Ok(normalized9), Ok(two6)) = (
            NormalizedConsensus::<$t, 9>::try_new(SMatrix::identity(), 0.5),
            TwoTimeScale::<$t, 6>::try_new(1.0, 1.0, 0.01),
        ) else {
            return f64::NAN;
        };
        let mut memory = DataMemory::<$t, 5>::new();
        let _ = memory.record(&Regression::exact(
            SVector::repeat(1.0),
            &SVector::repeat(0.5),
        ));
        let Ok(recorded) = RecordedData::try_new(1.0, 1.0, memory) else {
            return f64::NAN;
        };
        let t: $t = opaque(0.5);
        let r: Regression<$t, 5> = opaque(Regression {
            regressor: SVector::repeat(0.3),
            measurement: 0.2,
        });
        let e: SVector<$t, 5> = opaque(SVector::repeat(0.1));
        let n = [Neighbor {
            weight: 1.0,
            message: SVector::<$t, 5>::repeat(0.2),
        }; 3];
        let n: &[Neighbor<$t, SVector<$t, 5>>] = opaque(&n[..]);
        let s: AverageTracking<$t, 5> = opaque(two.start(SVector::repeat(0.1)));
        let nt = [Neighbor {
            weight: 1.0,
            message: two.broadcast(&(), &s),
        }; 3];
        let nt = opaque(&nt[..]);
        let mut acc: $t = 0.0;
        acc += $selfish(
            &opaque(selfish),
            t,
            &(),
            &r,
            &e,
            opaque(
                &[Neighbor {
                    weight: 1.0,
                    message: (),
                }; 3][..],
            ),
        )
        .estimate_rate
        .x;
        acc += $consensus(&opaque(consensus), t, &(), &r, &e, n)
            .estimate_rate
            .x;
        acc += $normalized(&opaque(normalized), t, &(), &r, &e, n)
            .estimate_rate
            .x;
        acc += $two(&opaque(two), t, &(), &r, &s, nt)
            .estimate_rate
            .average
            .x;
        acc += $recorded(&opaque(recorded), t, &(), &r, &e, n)
            .estimate_rate
            .x;

        let f2 = opaque(Filtered::new(Full::<2>, pole, consensus));
        let p2: SVector<$t, 2> = opaque(SVector::repeat(0.4));
        let e2: FilteredEstimate<$t, SVector<$t, 5>, 5> = opaque(f2.start(&p2, 1.0, e));
        acc += $full2(&f2, t, &p2, &opaque(1.5), &e2, n)
            .estimate_rate
            .inner
            .x;

        let f3 = opaque(Filtered::new(Full::<3>, pole, normalized9));
        let p3: SVector<$t, 3> = opaque(SVector::repeat(0.4));
        let e3 = opaque(f3.start(&p3, 1.0, SVector::repeat(0.1)));
        let n9 = [Neighbor {
            weight: 1.0,
            message: SVector::<$t, 9>::repeat(0.2),
        }; 3];
        acc += $full3(&f3, t, &p3, &opaque(1.5), &e3, opaque(&n9[..]))
            .estimate_rate
            .inner
            .sum();

        let fd = opaque(Filtered::new(Diagonal::<3>, pole, two6));
        let ed = opaque(fd.start(&p3, 1.0, two6.start(SVector::repeat(0.1))));
        let nd = [Neighbor {
            weight: 1.0,
            message: two6.broadcast(&(), &ed.inner),
        }; 3];
        acc += $diag(&fd, t, &p3, &opaque(1.5), &ed, opaque(&nd[..]))
            .estimate_rate
            .inner
            .average
            .x;

        let Ok(inner2) = ConsensusEstimator::<$t, 2>::try_new(1.0) else {
            return f64::NAN;
        };
        let fi: DriftingSource<$t, 2> = opaque(Filtered::new(Isotropic::<2>, pole, inner2));
        let ei = opaque(fi.start(&p2, 1.0, SVector::repeat(0.1)));
        let ni = [Neighbor {
            weight: 1.0,
            message: SVector::<$t, 2>::repeat(0.2),
        }; 3];
        acc += $drift(&fi, t, &p2, &opaque(1.5), &ei, opaque(&ni[..]))
            .estimate_rate
            .inner
            .x;
        let pi = opaque(PiAverage::<$t, 5>::new());
        let ps: PiState<$t, 5> = opaque(PiState::default());
        let np = [Neighbor {
            weight: 1.0,
            message: pi.broadcast(&(), &ps),
        }; 3];
        acc += $pi(&pi, t, &(), &e, &ps, opaque(&np[..]))
            .estimate_rate
            .proportional
            .x;
        f64::from(acc)
    }};
}

fn drive_f32() -> f64 {
    drive_type!(
        f32,
        selfish_f32,
        consensus_f32,
        normalized_f32,
        two_f32,
        recorded_f32,
        full2_f32,
        full3_f32,
        diag_f32,
        drift_f32,
        pi_f32
    )
}

fn drive_f64() -> f64 {
    drive_type!(
        f64,
        selfish_f64,
        consensus_f64,
        normalized_f64,
        two_f64,
        recorded_f64,
        full2_f64,
        full3_f64,
        diag_f64,
        drift_f64,
        pi_f64
    )
}

/// Calls every estimator wrapper, `f32` and `f64`, on opaque inputs; a finite checksum.
pub fn drive() -> f64 {
    drive_f32() + drive_f64()
}
