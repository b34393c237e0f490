//! Properties of the weighted attitude error of Section 3.4: (3.103), (3.105),
//! (3.120), (3.131), and the validation of `K_p`.

// Test helpers outside #[test] functions unwrap their fixtures.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::float_cmp)]

use formation_so3::SO3;
use formation_so3::weighted_error::{ErrorWeight, WeightError, weighted_error};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn vec3(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-range..range, -range..range, -range..range).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// A rotation from a rotation vector of norm below π.
fn rot() -> impl Strategy<Value = SO3<f64>> {
    vec3(1.8).prop_map(|v| SO3::exp(&v))
}

/// `K_p = U diag(λ) Uᵀ` with well separated eigenvalues in [0.5, 5].
fn weight() -> impl Strategy<Value = ErrorWeight<f64>> {
    (rot(), 0.5..1.5_f64, 0.3..1.5_f64, 0.3..2.0_f64).prop_map(|(u, l1, g1, g2)| {
        let d = Matrix3::from_diagonal(&Vector3::new(l1, l1 + g1, l1 + g1 + g2));
        let k = u.matrix() * d * u.matrix().transpose();
        ErrorWeight::try_new((k + k.transpose()) * 0.5).unwrap()
    })
}

proptest! {
    /// GIVEN random (R, R_r, ω, ω_r, K_p) WHEN e_R is differentiated by central
    /// differences along Ṙ = R ω̂, Ṙ_r = R_r ω̂_r THEN it matches (3.120), and
    /// Ψ̇ matches e_R·e_ω (3.103).
    #[test]
    fn given_random_flow_when_differentiating_e_r_then_matches_3_120(
        k in weight(), r in rot(), rr in rot(), w in vec3(2.0), wr in vec3(2.0)
    ) {
        let h = 1e-5;
        let at = |t: f64| {
            let r_t = r * SO3::exp(&(w * t));
            let rr_t = rr * SO3::exp(&(wr * t));
            weighted_error(&k, &r_t, &w, &rr_t, &wr)
        };
        let e0 = at(0.0);
        let (ep, em) = (at(h), at(-h));
        let fd = (ep.e_r - em.e_r) / (2.0 * h);
        let scale = 1.0 + e0.e_r_dot.norm();
        prop_assert!((fd - e0.e_r_dot).norm() < 1e-7 * scale, "fd {fd} vs {}", e0.e_r_dot);
        let fd_psi = (ep.psi - em.psi) / (2.0 * h);
        prop_assert!((fd_psi - e0.e_r.dot(&e0.e_omega)).abs() < 1e-7 * scale);
    }

    /// GIVEN any attitude pair WHEN evaluating Ψ and e_R THEN c₁‖e_R‖² ≤ Ψ holds
    /// everywhere and Ψ ≤ c₂(ψ)‖e_R‖² on the sub-level set Ψ ≤ ψ (Lemma 3.1, (3.105)).
    #[test]
    fn given_any_attitudes_when_bounding_psi_then_lemma_3_1_holds(
        k in weight(), r in rot(), rr in rot(), frac in 0.05..0.95_f64
    ) {
        let e = weighted_error(&k, &r, &Vector3::zeros(), &rr, &Vector3::zeros());
        let n2 = e.e_r.norm_squared();
        prop_assert!(k.c1() * n2 <= e.psi * (1.0 + 1e-12) + 1e-15);
        let level = frac * k.undesired_values()[2];
        let (c1, c2) = k.quadratic_bounds(level).unwrap();
        prop_assert_eq!(c1, k.c1());
        if e.psi <= level {
            prop_assert!(e.psi <= c2 * n2 * (1.0 + 1e-12) + 1e-15, "psi {} c2 {} n2 {}", e.psi, c2, n2);
        }
    }

    /// GIVEN the printed (3.121) WHEN computing ‖tr(A)I − A‖_F THEN it is
    /// √(tr K_p² + (tr A)²), without the printed factor ½.
    #[test]
    fn given_any_attitudes_when_taking_the_norm_of_3_121_then_no_half(
        k in weight(), r in rot(), rr in rot()
    ) {
        let e = weighted_error(&k, &r, &Vector3::zeros(), &rr, &Vector3::zeros());
        let two_e = e.rate_matrix * 2.0; // tr(A)I − A
        let a = e.body_from_reference * k.matrix();
        let expected = ((k.matrix() * k.matrix()).trace() + a.trace().powi(2)).sqrt();
        prop_assert!((two_e.norm() - expected).abs() < 1e-12 * expected);
    }
}

/// GIVEN K_p with distinct eigenvalues WHEN R = R_r exp(π ν̂_j) THEN e_R = 0 and
/// Ψ = tr(K_p) − λ_j (3.130)–(3.131), to rounding.
#[test]
fn given_undesired_equilibria_when_evaluating_then_psi_is_trace_minus_eigenvalue() {
    let u = SO3::<f64>::exp(&Vector3::new(0.3, -0.7, 0.4));
    let d = Matrix3::from_diagonal(&Vector3::new(1.0, 2.5, 4.0));
    let kp = u.matrix() * d * u.matrix().transpose();
    let k = ErrorWeight::try_new((kp + kp.transpose()) * 0.5).unwrap();
    let rr = SO3::exp(&Vector3::new(-1.0, 0.2, 0.9));
    let eq = k.undesired_equilibria(&rr);
    let values: [f64; 3] = k.undesired_values();
    assert!(
        (values[0] - 6.5).abs() < 1e-12
            && (values[1] - 5.0).abs() < 1e-12
            && (values[2] - 3.5).abs() < 1e-12
    );
    for (r, v) in eq.iter().zip(values) {
        let e = weighted_error(&k, r, &Vector3::zeros(), &rr, &Vector3::zeros());
        assert!((e.psi - v).abs() < 1e-12, "psi {} vs {v}", e.psi);
        assert!(e.e_r.norm() < 1e-12, "e_R {}", e.e_r);
    }
}

/// GIVEN a diagonal K_p WHEN R = exp(π e_j) THEN Ψ is exactly tr K_p − λ_j (exact
/// arithmetic: the rotation matrix is diagonal ±1).
#[test]
fn given_diagonal_weight_when_half_turn_about_an_axis_then_value_is_exact() {
    let k = ErrorWeight::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 4.0))).unwrap();
    for (j, lambda) in [1.0, 2.0, 4.0].into_iter().enumerate() {
        let mut m = -Matrix3::<f64>::identity();
        m[(j, j)] = 1.0;
        let r = SO3::try_from_matrix(m).unwrap();
        let e = weighted_error(
            &k,
            &r,
            &Vector3::zeros(),
            &SO3::identity(),
            &Vector3::zeros(),
        );
        assert_eq!(e.psi, 7.0 - lambda);
        assert_eq!(e.e_r, Vector3::zeros());
    }
}

/// GIVEN invalid weights WHEN validating THEN each gets its typed error.
#[test]
fn given_invalid_weights_when_validating_then_typed_errors() {
    let repeated = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 2.0));
    assert!(matches!(
        ErrorWeight::try_new(repeated),
        Err(WeightError::RepeatedEigenvalues { .. })
    ));
    let mut asym = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    asym[(1, 2)] = 0.5;
    let err = ErrorWeight::try_new(asym).unwrap_err();
    assert!(matches!(
        err,
        WeightError::NotSymmetric { row: 1, col: 2, .. }
    ));
    assert!(err.to_string().contains("K_p[1][2]"));
    let indefinite = Matrix3::from_diagonal(&Vector3::new(1.0, -2.0, 3.0));
    assert!(matches!(
        ErrorWeight::try_new(indefinite),
        Err(WeightError::NotPositiveDefinite { .. })
    ));
    let mut nan = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    nan[(0, 0)] = f64::INFINITY;
    assert!(matches!(
        ErrorWeight::try_new(nan),
        Err(WeightError::NonFinite { row: 0, col: 0 })
    ));
    let k = ErrorWeight::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0))).unwrap();
    assert!(k.quadratic_bounds(3.0).is_err() && k.quadratic_bounds(-0.1).is_err());
    assert!(k.quadratic_bounds(f64::NAN).is_err());
}

/// GIVEN f32 inputs WHEN differentiating e_R numerically THEN (3.120) holds to f32
/// precision (tolerance 2e-2 relative with step 1e-2).
#[test]
fn given_f32_when_differentiating_e_r_then_matches_3_120() {
    let k =
        ErrorWeight::<f32>::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.5))).unwrap();
    let r = SO3::exp(&Vector3::new(0.5_f32, -1.0, 0.7));
    let rr = SO3::exp(&Vector3::new(-0.3_f32, 0.4, 0.2));
    let (w, wr) = (
        Vector3::new(0.3_f32, -0.2, 0.5),
        Vector3::new(0.1_f32, 0.2, -0.4),
    );
    let at = |t: f32| {
        weighted_error(
            &k,
            &(r * SO3::exp(&(w * t))),
            &w,
            &(rr * SO3::exp(&(wr * t))),
            &wr,
        )
    };
    let h = 1e-2_f32;
    let fd = (at(h).e_r - at(-h).e_r) / (2.0 * h);
    let an = at(0.0).e_r_dot;
    assert!((fd - an).norm() < 2e-2 * (1.0 + an.norm()), "{fd} vs {an}");
}
