//! Gains of the tracking law: (3.124)–(3.126) and the validation of `TrackingGains`.

// Test helpers outside #[test] functions unwrap their fixtures.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use formation_so3::tracking::{
    InertiaBounds, PerTerm, TrackingAdaptation, TrackingGainError, TrackingGains, check_b2,
    s_constant, thesis_b2,
};
use formation_so3::weighted_error::ErrorWeight;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn weight(d: [f64; 3]) -> ErrorWeight<f64> {
    ErrorWeight::try_new(Matrix3::from_diagonal(&Vector3::from(d))).unwrap()
}

/// (3.126) exactly as printed, `γ = max(3b₁σ_max/√2, 9σ_max²/8)`.
fn printed_b2(k: &ErrorWeight<f64>, b1: f64, d1: f64, b: &InertiaBounds<f64>) -> f64 {
    let s = s_constant(k);
    let (sm, smin, c1) = (b.sigma_max, b.sigma_min, k.c1());
    let gamma = (3.0 * b1 * sm / 2.0_f64.sqrt()).max(9.0 * sm * sm / 8.0);
    let x = b1 * d1 / (2.0 * gamma);
    let fourth = (c1 * d1 * smin
        + (c1 * c1 * d1 * d1 * smin * smin + 2.0 * c1 * b1 * smin * sm * sm).sqrt())
        / (sm * sm);
    x.min(x.cbrt()).min(2.0 * d1 / (sm * s.sqrt())).min(fourth)
}

proptest! {
    /// GIVEN any positive b₁, d₁, inertia bounds and K_p WHEN b₂ is chosen by (3.126)
    /// (γ corrected) THEN Q of (3.124) is positive definite and W of (3.107) too.
    #[test]
    fn given_any_gains_when_choosing_b2_then_q_positive_definite(
        b1 in 0.1..500.0_f64, d1 in 0.1..500.0_f64, smin in 0.5..50.0_f64, ratio in 1.0..5.0_f64,
        l1 in 0.2..3.0_f64, g1 in 0.1..2.0_f64, g2 in 0.1..2.0_f64
    ) {
        let k = weight([l1, l1 + g1, l1 + g1 + g2]);
        let b = InertiaBounds { sigma_min: smin, sigma_max: smin * ratio };
        let b2 = thesis_b2(&k, b1, d1, &b).unwrap();
        prop_assert!(b2 > 0.0);
        prop_assert!(check_b2(&k, b1, d1, b2, &b).is_ok());
    }
}

/// GIVEN gains where the fourth bound of (3.126), the root of `W = 0`, is the smallest
/// WHEN b₂ is chosen THEN the W condition accepts it (zero to rounding, not negative).
#[test]
fn given_b2_at_the_w_root_when_checking_then_rounding_is_not_a_failure() {
    let k = weight([
        0.857_800_437_096_605_9,
        0.857_800_437_096_605_9 + 0.790_437_723_182_400_8,
        0.857_800_437_096_605_9 + 0.790_437_723_182_400_8 + 1.349_827_935_215_689,
    ]);
    let smin = 11.769_947_018_148_011;
    let b = InertiaBounds {
        sigma_min: smin,
        sigma_max: smin * 4.972_456_491_677_129,
    };
    let (b1, d1) = (125.229_850_478_100_06, 493.351_618_980_267_35);
    let b2 = thesis_b2(&k, b1, d1, &b).unwrap();
    assert!(check_b2(&k, b1, d1, b2, &b).is_ok());
    // Just past the root, W is negative and refused.
    assert!(matches!(
        check_b2(&k, b1, d1, b2 * 1.001, &b),
        Err(TrackingGainError::WNotPositiveDefinite { .. }
            | TrackingGainError::QNotPositiveDefinite { .. })
    ));
}

/// GIVEN K_p with S = tr K_p² + (9/4)(tr K_p)² > 18 WHEN b₂ follows (3.126) as printed
/// THEN (3.124) fails (Q is not positive definite) — the printed γ is (3.126) at S = 18;
/// with S < 18 the printed rule works.
#[test]
fn given_large_s_when_using_printed_gamma_then_q_fails() {
    let b = InertiaBounds {
        sigma_min: 30.0,
        sigma_max: 65.0,
    };
    let big = weight([1.0, 1.5, 2.0]);
    assert!(s_constant(&big) > 18.0);
    let b2 = printed_b2(&big, 100.0, 200.0, &b);
    assert!(matches!(
        check_b2(&big, 100.0, 200.0, b2, &b),
        Err(TrackingGainError::QNotPositiveDefinite { .. })
    ));
    let small = weight([0.5, 0.6, 0.7]);
    assert!(s_constant(&small) < 18.0);
    let b2 = printed_b2(&small, 100.0, 200.0, &b);
    assert!(check_b2(&small, 100.0, 200.0, b2, &b).is_ok());
}

/// GIVEN invalid gains WHEN constructing TrackingGains THEN each gets a typed error
/// naming the field (and term index) and value.
#[test]
fn given_invalid_gains_when_constructing_then_typed_errors() {
    let k = weight([1.0, 1.5, 2.0]);
    let b = InertiaBounds {
        sigma_min: 30.0,
        sigma_max: 65.0,
    };
    let good_k = PerTerm {
        rigid: 1.0,
        terms: [1.0],
    };
    let new = |b1: f64,
               b2: f64,
               bounds: InertiaBounds<f64>,
               kk: PerTerm<f64, 1>,
               a: TrackingAdaptation<f64, 1>| {
        TrackingGains::try_new(k, b1, 200.0, b2, bounds, kk, a)
    };
    let e = new(-1.0, 0.1, b, good_k, TrackingAdaptation::Gradient).unwrap_err();
    assert_eq!(
        e,
        TrackingGainError::NotPositive {
            field: "b1",
            index: None,
            value: -1.0
        }
    );
    assert!(e.to_string().contains("b1 = -1"));
    let e = new(
        100.0,
        0.1,
        b,
        PerTerm {
            rigid: 1.0,
            terms: [0.0],
        },
        TrackingAdaptation::Gradient,
    )
    .unwrap_err();
    assert_eq!(
        e,
        TrackingGainError::NotPositive {
            field: "k",
            index: Some(1),
            value: 0.0
        }
    );
    assert!(e.to_string().contains("k[1] = 0"));
    let e = new(
        100.0,
        0.1,
        InertiaBounds {
            sigma_min: 70.0,
            sigma_max: 65.0,
        },
        good_k,
        TrackingAdaptation::Gradient,
    )
    .unwrap_err();
    assert!(matches!(e, TrackingGainError::InertiaBounds { .. }));
    let e = new(100.0, 5.0, b, good_k, TrackingAdaptation::Gradient).unwrap_err();
    assert!(
        matches!(e, TrackingGainError::QNotPositiveDefinite { .. }),
        "{e}"
    );
    let sigma = TrackingAdaptation::SigmaModification {
        sigma0: PerTerm::splat(1.0),
        m0: PerTerm {
            rigid: f64::NAN,
            terms: [1.0],
        },
    };
    let e = new(100.0, 0.1, b, good_k, sigma).unwrap_err();
    assert!(matches!(
        e,
        TrackingGainError::NotPositive {
            field: "m0",
            index: Some(0),
            ..
        }
    ));
    let proj = TrackingAdaptation::Projection {
        epsilon: PerTerm {
            rigid: 1.0,
            terms: [-1.0],
        },
    };
    let e = new(100.0, 0.1, b, good_k, proj).unwrap_err();
    assert!(matches!(
        e,
        TrackingGainError::NotPositive {
            field: "epsilon",
            index: Some(1),
            ..
        }
    ));
    assert!(new(100.0, 0.1, b, good_k, TrackingAdaptation::Gradient).is_ok());
}

/// GIVEN a b₂ that satisfies (3.124) WHEN σ_min is so small that W of (3.107) is
/// indefinite THEN the last condition of (3.125) rejects it.
#[test]
fn given_tiny_sigma_min_when_checking_then_w_condition_fails() {
    let k = weight([1.0, 1.5, 2.0]);
    let b = InertiaBounds {
        sigma_min: 30.0,
        sigma_max: 65.0,
    };
    let b2 = thesis_b2(&k, 100.0, 200.0, &b).unwrap();
    let tiny = InertiaBounds {
        sigma_min: 1e-4,
        sigma_max: 65.0,
    };
    assert!(matches!(
        check_b2(&k, 100.0, 200.0, b2, &tiny),
        Err(TrackingGainError::WNotPositiveDefinite { .. })
    ));
}
