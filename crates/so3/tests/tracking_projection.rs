//! The Frobenius projection (3.154): Lemma 3.4 (3.155) and invariance (3.158)–(3.159).

// Test helpers outside #[test] functions unwrap their fixtures.
#![allow(clippy::unwrap_used)]

use formation_so3::tracking::{clamp_to_ball, project};
use nalgebra::Matrix3;
use proptest::prelude::*;

fn mat(range: f64) -> impl Strategy<Value = Matrix3<f64>> {
    proptest::collection::vec(-range..range, 9).prop_map(|v| Matrix3::from_column_slice(&v))
}

proptest! {
    /// GIVEN an estimate on or outside the ball, any update and any point Î* of the
    /// ball WHEN projecting THEN tr((Î − Î*)ᵀ(PR − τ)) ≤ 0 (3.155) — the term that
    /// (3.160) adds to V̇ with Î* the true parameter.
    #[test]
    fn given_any_update_when_projecting_then_lemma_3_4_holds(
        dir in mat(1.0), tau in mat(5.0), star in mat(1.0), eps in 0.5..10.0_f64, out in 1.0..1.5_f64, inside in 0.0..1.0_f64
    ) {
        prop_assume!(dir.norm() > 1e-3 && star.norm() > 1e-3);
        let est = dir * ((eps * out).sqrt() / dir.norm());
        let star = star * ((eps * inside).sqrt() / star.norm());
        let pr = project(&est, &tau, eps);
        prop_assert!((est - star).dot(&(pr - tau)) <= 1e-9 * (1.0 + tau.norm()) * eps);
    }

    /// GIVEN an estimate on or outside the boundary WHEN projecting any update THEN the
    /// norm does not grow: tr(ÎᵀPR(Î, τ)) ≤ 0 (3.158)–(3.159), and equals 0 when the raw
    /// update points outward.
    #[test]
    fn given_boundary_estimate_when_projecting_then_norm_does_not_grow(
        dir in mat(1.0), tau in mat(5.0), eps in 0.5..10.0_f64, out in 1.0..1.5_f64
    ) {
        prop_assume!(dir.norm() > 1e-3);
        let est = dir * ((eps * out).sqrt() / dir.norm());
        let pr = project(&est, &tau, eps);
        let radial = est.dot(&pr);
        prop_assert!(radial <= 1e-9 * tau.norm() * est.norm());
        if est.dot(&tau) > 0.0 {
            prop_assert!(radial.abs() <= 1e-9 * tau.norm() * est.norm());
        } else {
            prop_assert_eq!(pr, tau);
        }
    }

    /// GIVEN any estimate WHEN clamping THEN it lies in the ball and is unchanged if
    /// it already did.
    #[test]
    fn given_any_estimate_when_clamping_then_in_ball(m in mat(10.0), eps in 0.1..50.0_f64) {
        let c = clamp_to_ball(&m, eps);
        prop_assert!(c.norm_squared() <= eps * (1.0 + 1e-12));
        if m.norm_squared() <= eps {
            prop_assert_eq!(c, m);
        }
    }
}

/// GIVEN an estimate exactly on the boundary and an outward update WHEN projecting THEN
/// the strict test of the printed (3.154) would pass τ unchanged; the code projects
/// (uses ≥), so the estimate does not leave the ball.
#[test]
fn given_exact_boundary_when_projecting_outward_then_projected() {
    let est = Matrix3::identity(); // ‖Î‖²_F = 3
    let tau = Matrix3::identity() * 2.0;
    let pr = project(&est, &tau, 3.0);
    assert!(pr.norm() < 1e-15);
}
