//! The input-dependent inertia of Section 3.4.5: (3.161)–(3.162), (3.172)–(3.176).

// Test helpers outside #[test] functions unwrap their fixtures.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use formation_so3::SO3;
use formation_so3::rigid_body::RigidBodyState;
use formation_so3::tracking::{
    InertiaBounds, MomentError, PerTerm, Reference, TrackingAdaptation, TrackingGains,
    solve_linear, solve_second_order, torque_input_dependent,
};
use formation_so3::weighted_error::ErrorWeight;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn vec3(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-range..range, -range..range, -range..range).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

fn gains<const N: usize>() -> TrackingGains<f64, N> {
    let k = ErrorWeight::try_new(Matrix3::from_diagonal(&Vector3::new(1.0, 1.5, 2.0))).unwrap();
    TrackingGains::with_thesis_b2(
        k,
        100.0,
        200.0,
        InertiaBounds {
            sigma_min: 30.0,
            sigma_max: 65.0,
        },
        PerTerm::splat(1.0),
        TrackingAdaptation::Gradient,
    )
    .unwrap()
}

proptest! {
    /// GIVEN any α₂ and ‖α₃‖ < 1 WHEN solving (3.162) THEN the root is ≥ 0 and
    /// ‖α₂ + ‖M‖α₃‖ = ‖M‖ to rounding.
    #[test]
    fn given_feasible_alpha3_when_solving_then_root_satisfies_3_161(
        a2 in vec3(50.0), dir in vec3(1.0), scale in 0.0..0.999_f64
    ) {
        let a3 = if dir.norm() > 1e-9 { dir.normalize() * scale } else { Vector3::zeros() };
        let m = solve_linear(&a2, &a3).unwrap();
        prop_assert!(m >= 0.0);
        let residual = ((a2 + a3 * m).norm() - m).abs();
        prop_assert!(residual <= 1e-12 * (1.0 + m) / (1.0 - scale).max(1e-3), "residual {residual}");
    }

    /// GIVEN ‖α₃‖ ≥ 1 WHEN solving (3.162) THEN the typed error names ‖α₃‖, never NaN.
    #[test]
    fn given_infeasible_alpha3_when_solving_then_typed_error(
        a2 in vec3(50.0), dir in vec3(1.0), scale in 1.0..10.0_f64
    ) {
        prop_assume!(dir.norm() > 1e-6);
        let a3 = dir.normalize() * scale;
        match solve_linear(&a2, &a3) {
            Err(MomentError::Infeasible { alpha3_norm }) => prop_assert!((alpha3_norm - scale).abs() < 1e-9),
            other => prop_assert!(false, "expected Infeasible, got {other:?}"),
        }
    }

    /// GIVEN a small second-order term α₄ = εα₄' WHEN using (3.176) THEN its residual
    /// in (3.172) is O(ε²) (below 50ε²(1 + M³)‖α₄'‖²) and Newton's refinement
    /// solves (3.172) to rounding.
    #[test]
    fn given_small_second_order_term_when_solving_then_3_176_is_second_order(
        a2 in vec3(5.0), a3 in vec3(0.5), a4p in vec3(1.0), eps in 1e-5..1e-3_f64
    ) {
        let a4 = a4p * eps;
        let sol = solve_second_order(&a2, &a3, &a4).unwrap();
        let res = |m: f64| ((a2 + a3 * m + a4 * m * m).norm() - m).abs();
        let m = sol.perturbed;
        prop_assert!(res(m) <= 50.0 * eps * eps * (1.0 + m.powi(4)) * (1.0 + a4p.norm_squared()) + 1e-12,
            "perturbed residual {} (zeroth {})", res(m), res(sol.zeroth));
        prop_assert!(res(sol.refined) <= 1e-9 * (1.0 + sol.refined));
    }
}

/// GIVEN an inertia-rate estimate so large that ‖α₃‖ = ‖Î₁(ω − ½s)‖ ≥ 1 WHEN the
/// input-dependent law (3.161) is evaluated THEN it returns the typed
/// `MomentError::Infeasible` (and its message names ‖alpha3‖), not NaN.
#[test]
fn given_large_inertia_rate_estimate_when_torque_then_infeasible_error() {
    let g = gains::<1>();
    let state = RigidBodyState {
        attitude: SO3::identity(),
        omega: Vector3::new(0.5, -0.3, 0.8),
    };
    let reference = Reference::default();
    let est = PerTerm {
        rigid: Matrix3::identity() * 50.0,
        terms: [Matrix3::identity() * 5.0],
    };
    let err = torque_input_dependent(&g, &state, &reference, &[0.0], &est).unwrap_err();
    match err {
        MomentError::Infeasible { alpha3_norm } => assert!(alpha3_norm >= 1.0),
        other => panic!("expected Infeasible, got {other:?}"),
    }
    assert!(err.to_string().contains("alpha3"));
    // A small Î₁ is feasible and returns ψ̇₁ = ‖M‖.
    let est = PerTerm {
        rigid: est.rigid,
        terms: [Matrix3::identity() * 0.01],
    };
    let out = torque_input_dependent(&g, &state, &reference, &[0.0], &est).unwrap();
    assert!((out.output.command.norm() - out.moment_norm).abs() < 1e-10);
    assert!((out.psi_dot[0] - out.moment_norm).abs() <= f64::EPSILON * out.moment_norm);
}

/// GIVEN the second-order fuel model (N = 2) WHEN the law is evaluated THEN ψ̇ =
/// (‖M‖, ‖M‖²) and ‖M‖ solves (3.172) to rounding.
#[test]
fn given_second_order_fuel_when_torque_then_moment_norm_consistent() {
    let g = gains::<2>();
    let state = RigidBodyState {
        attitude: SO3::exp(&Vector3::new(0.4, -0.2, 0.3)),
        omega: Vector3::new(0.2, -0.1, 0.3),
    };
    let reference = Reference {
        attitude: SO3::identity(),
        omega: Vector3::new(0.0, 0.1, 0.05),
        omega_dot: Vector3::zeros(),
    };
    let est = PerTerm {
        rigid: Matrix3::identity() * 50.0,
        terms: [Matrix3::identity() * -0.03, Matrix3::identity() * 1e-4],
    };
    let out = torque_input_dependent(&g, &state, &reference, &[10.0, 100.0], &est).unwrap();
    let m = out.moment_norm;
    assert!((out.output.command.norm() - m).abs() < 1e-9 * (1.0 + m));
    assert!((out.psi_dot[0] - m).abs() < 1e-15 && (out.psi_dot[1] - m * m).abs() < 1e-12 * m * m);
}

/// GIVEN a fixed second-order model WHEN ε is halved THEN the error of (3.176)
/// against the exact root falls by ≈ 4 (second order) and that of M₀ by ≈ 2.
#[test]
fn given_halved_epsilon_when_using_3_176_then_error_quarters() {
    let a2 = Vector3::new(3.0, -1.0, 2.0);
    let a3 = Vector3::new(0.2, 0.3, -0.1);
    let a4p = Vector3::new(0.5, 0.4, 0.3);
    let errs = |eps: f64| {
        let s = solve_second_order(&a2, &a3, &(a4p * eps)).unwrap();
        (
            (s.perturbed - s.refined).abs(),
            (s.zeroth - s.refined).abs(),
        )
    };
    let (p1, z1) = errs(1e-3);
    let (p2, z2) = errs(5e-4);
    println!("perturbed {p1:e} -> {p2:e}, zeroth {z1:e} -> {z2:e}");
    assert!((3.5..4.5).contains(&(p1 / p2)), "ratio {}", p1 / p2);
    assert!((1.8..2.2).contains(&(z1 / z2)), "ratio {}", z1 / z2);
    assert!(p1 < 0.1 * z1);
}

/// GIVEN NaN in α₂ WHEN solving THEN `NonFinite`, not NaN.
#[test]
fn given_nan_when_solving_then_non_finite_error() {
    let r = solve_linear(&Vector3::new(f64::NAN, 0.0, 0.0), &Vector3::zeros());
    assert_eq!(r, Err(MomentError::NonFinite));
}
