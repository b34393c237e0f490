//! Property tests of the SO(3) geometry: the identities (3.2)–(3.3), exp/log round trips
//! over the full angle range, the norms of the error vectors (3.38), (3.43), and the
//! error-vector rates against central finite differences. Every property runs for
//! `f32` and `f64` (tolerances in units of the type's ε) unless it is a finite
//! difference, which only `f64` resolves.

#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions

use core::f64::consts::PI;

use formation_so3::attitude_error::{AntipodalPolicy, ErrorEval, half_angle_error, trace_error};
use formation_so3::testing::{arb_angle, arb_rotation_vector, arb_so3, arb_unit_vector};
use formation_so3::{Real, SO3, hat, vee};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

const CASES: u32 = 4096;

fn arb_vec<T: Real>(scale: f64) -> impl Strategy<Value = Vector3<T>> {
    prop::array::uniform3(-scale..scale)
        .prop_map(|a| Vector3::new(T::lit(a[0]), T::lit(a[1]), T::lit(a[2])))
}

fn arb_matrix<T: Real>() -> impl Strategy<Value = Matrix3<T>> {
    prop::array::uniform9(-2.0..2.0_f64)
        .prop_map(|a| Matrix3::from_iterator(a.into_iter().map(T::lit)))
}

fn eps<T: Real>() -> f64 {
    T::eps().to_subset().unwrap()
}

fn f<T: Real>(x: T) -> f64 {
    x.to_subset().unwrap()
}

/// (3.2): `hat(a) b = a × b = −b × a = −hat(b) a`, and `vee(hat(a)) = a`.
fn prop_hat_identities<T: Real>(a: Vector3<T>, b: Vector3<T>) -> Result<(), TestCaseError> {
    let tol = T::eps() * T::lit(16.0) * (T::one() + a.norm() * b.norm());
    prop_assert!((hat(&a) * b - a.cross(&b)).norm() <= tol);
    prop_assert!((a.cross(&b) + b.cross(&a)).norm() <= tol);
    prop_assert!((hat(&a) * b + hat(&b) * a).norm() <= tol);
    prop_assert_eq!(vee(&hat(&a)), a);
    // tr(−hat(a) hat(b)) = 2 aᵀb, used throughout Chapter 3.
    prop_assert!(f((-hat(&a) * hat(&b)).trace() - a.dot(&b) * T::lit(2.0)).abs() <= f(tol));
    Ok(())
}

/// (3.3): `tr(Q hat(a)) = ½ tr(hat(a)(Q − Qᵀ)) = aᵀ(Qᵀ − Q)^∨`, for rotations and for
/// arbitrary matrices alike; and `hat(R a) = R hat(a) Rᵀ` for rotations.
fn prop_trace_identity<T: Real>(q: Matrix3<T>, a: Vector3<T>) -> Result<(), TestCaseError> {
    let tol = f(T::eps()) * 32.0 * (1.0 + f(a.norm()) * f(q.norm()));
    let lhs = f((q * hat(&a)).trace());
    let mid = f((hat(&a) * (q - q.transpose())).trace() * T::lit(0.5));
    let rhs = f(a.dot(&vee(&(q.transpose() - q))));
    prop_assert!((lhs - mid).abs() <= tol, "{lhs} vs {mid}");
    prop_assert!((lhs - rhs).abs() <= tol, "{lhs} vs {rhs}");
    Ok(())
}

fn prop_hat_conjugation<T: Real>(r: SO3<T>, a: Vector3<T>) -> Result<(), TestCaseError> {
    let tol = T::eps() * T::lit(32.0) * (T::one() + a.norm());
    prop_assert!((hat(&(r * a)) - r.matrix() * hat(&a) * r.matrix().transpose()).norm() <= tol);
    Ok(())
}

/// `exp(log R) = R` to a few ε, the logarithm has norm ≤ π, and the quaternion is
/// unit with `w ≥ 0` and gives back `R`.
fn prop_exp_log<T: Real>(r: SO3<T>) -> Result<(), TestCaseError> {
    let tol = T::eps() * T::lit(32.0);
    let w = r.log();
    prop_assert!((SO3::exp(&w).matrix() - r.matrix()).norm() <= tol);
    prop_assert!(w.norm() <= T::pi() * (T::one() + T::eps()));
    prop_assert!((r.angle() - w.norm()).abs() <= tol);
    let q = r.quaternion();
    prop_assert!(q.w >= T::zero());
    prop_assert!((q.norm() - T::one()).abs() <= tol);
    prop_assert!((SO3::from_quaternion(&q).unwrap().matrix() - r.matrix()).norm() <= tol);
    Ok(())
}

/// `log(exp ω) = ω` with error `≤ 32 ε θ` (relative at small angles, absolute near π);
/// within rounding of `θ = π` the antipodal logarithm `ω − 2π ω/θ` is accepted too.
fn prop_log_exp<T: Real>(omega: Vector3<T>) -> Result<(), TestCaseError> {
    let theta = f(omega.norm());
    let l = SO3::exp(&omega).log();
    let direct = f((l - omega).norm());
    let tol = 32.0 * eps::<T>() * theta;
    if direct <= tol {
        return Ok(());
    }
    // near π: the other logarithm of the same rotation
    prop_assert!(
        theta > PI - 1e3 * eps::<T>(),
        "θ = {theta}: error {direct:e} > {tol:e}"
    );
    let n = omega / omega.norm();
    let other = f((l - (omega - n * T::two_pi())).norm());
    prop_assert!(
        other <= 32.0 * eps::<T>() * PI,
        "θ = {theta}: errors {direct:e}, {other:e}"
    );
    Ok(())
}

/// The trace error (3.37)–(3.38): value `1 − cos θ`, `e = sin θ · n` (so `‖e‖ = sin θ`),
/// with `Rⱼ = Rᵢ exp(θ n)`.
fn prop_trace_norm<T: Real>(r_i: SO3<T>, theta: f64, n: Vector3<f64>) -> Result<(), TestCaseError> {
    let omega = (n * theta).map(T::lit);
    let r_j = r_i * SO3::exp(&omega);
    let e = trace_error(&r_i, &r_j, &Vector3::zeros(), &Vector3::zeros());
    let th = f(omega.norm());
    let tol = 16.0 * eps::<T>();
    prop_assert!(
        (f(e.vector.norm()) - th.sin()).abs() <= tol,
        "{} vs {}",
        f(e.vector.norm()),
        th.sin()
    );
    prop_assert!((e.vector.map(f) - n * th.sin()).norm() <= tol);
    let value = 2.0 * (th / 2.0).sin().powi(2);
    prop_assert!((f(e.value) - value).abs() <= tol * (value + th));
    Ok(())
}

/// The half-angle error (3.41)–(3.43): value `2 − 2cos(θ/2)`, `e = sin(θ/2) · n` (so
/// `‖e‖ = sin(θ/2)`); the sign of `e` is free only where `cos(θ/2)` is below rounding.
fn prop_half_angle_norm<T: Real>(
    r_i: SO3<T>,
    theta: f64,
    n: Vector3<f64>,
) -> Result<(), TestCaseError> {
    let omega = (n * theta).map(T::lit);
    let r_j = r_i * SO3::exp(&omega);
    let th = f(omega.norm());
    let nn = omega.map(f) / th.max(f64::MIN_POSITIVE);
    let tol = 16.0 * eps::<T>();
    for policy in [AntipodalPolicy::Axis, AntipodalPolicy::Printed] {
        let e = half_angle_error(&r_i, &r_j, &Vector3::zeros(), &Vector3::zeros(), policy);
        let v = e.vector.map(f);
        let w_true = (th / 2.0).cos();
        if w_true.abs() > tol || policy == AntipodalPolicy::Axis {
            prop_assert!(
                (v.norm() - (th / 2.0).sin()).abs() <= tol,
                "{} vs {}",
                v.norm(),
                (th / 2.0).sin()
            );
            let reference = nn * (th / 2.0).sin() * w_true.signum();
            let err = if w_true.abs() > tol {
                (v - reference).norm()
            } else {
                (v - reference).norm().min((v + reference).norm())
            };
            prop_assert!(err <= tol, "θ = {th}: {err:e}");
        }
        let value = 2.0 * (th / 4.0).sin().powi(2) * 2.0;
        prop_assert!(
            (f(e.value) - value).abs() <= tol * (value + th),
            "{} vs {value}",
            f(e.value)
        );
    }
    Ok(())
}

/// `ErrorEval::rate` against a central difference of `ErrorEval::vector` along
/// `Rᵢ(t) = Rᵢ exp(tΩᵢ)`, `Rⱼ(t) = Rⱼ exp(tΩⱼ)` (f64, h = 1e-5).
fn check_rate(
    eval: impl Fn(&SO3<f64>, &SO3<f64>, &Vector3<f64>, &Vector3<f64>) -> ErrorEval<f64>,
    r_i: SO3<f64>,
    r_j: SO3<f64>,
    w_i: Vector3<f64>,
    w_j: Vector3<f64>,
) -> Result<(), TestCaseError> {
    let h = 1e-5;
    let at = |t: f64| {
        let a = r_i * SO3::exp(&(w_i * t));
        let b = r_j * SO3::exp(&(w_j * t));
        eval(&a, &b, &w_i, &w_j).vector
    };
    let fd = (at(h) - at(-h)) / (2.0 * h);
    let rate = eval(&r_i, &r_j, &w_i, &w_j).rate;
    let scale = 1.0 + w_i.norm() + w_j.norm();
    prop_assert!(
        (fd - rate).norm() <= 1e-8 * scale.powi(3),
        "fd {fd:?} vs rate {rate:?}"
    );
    Ok(())
}

macro_rules! typed_properties {
    ($($m:ident: $t:ty),*) => {$(
        mod $m {
            use super::*;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(CASES))]
                #[test]
                fn hat_identities_3_2(a in arb_vec::<$t>(10.0), b in arb_vec::<$t>(10.0)) {
                    prop_hat_identities(a, b)?;
                }
                #[test]
                fn trace_identity_3_3_rotation(r in arb_so3::<$t>(), a in arb_vec::<$t>(10.0)) {
                    prop_trace_identity(*r.matrix(), a)?;
                    prop_hat_conjugation(r, a)?;
                }
                #[test]
                fn trace_identity_3_3_any_matrix(q in arb_matrix::<$t>(), a in arb_vec::<$t>(10.0)) {
                    prop_trace_identity(q, a)?;
                }
                #[test]
                fn exp_of_log(r in arb_so3::<$t>()) {
                    prop_exp_log(r)?;
                }
                #[test]
                fn log_of_exp(omega in arb_rotation_vector::<$t>()) {
                    prop_log_exp(omega)?;
                }
                #[test]
                fn trace_error_norm_is_sin_theta(r in arb_so3::<$t>(), theta in arb_angle(), n in arb_unit_vector()) {
                    prop_trace_norm(r, theta, n)?;
                }
                #[test]
                fn half_angle_error_norm_is_sin_half_theta_3_43(r in arb_so3::<$t>(), theta in arb_angle(), n in arb_unit_vector()) {
                    prop_half_angle_norm(r, theta, n)?;
                }
                #[test]
                fn conversions_round_trip(r in arb_so3::<$t>()) {
                    let tol = <$t>::EPSILON * 16.0;
                    prop_assert_eq!(SO3::from(Rotation3::from(r)), r);
                    prop_assert_eq!(SO3::try_from(Matrix3::from(r)), Ok(r));
                    let q = UnitQuaternion::from(r);
                    prop_assert!((SO3::from(q).matrix() - r.matrix()).norm() <= tol);
                    prop_assert!(q.w >= 0.0);
                }
                #[test]
                fn from_matrix_is_the_nearest_rotation(r in arb_so3::<$t>(), d in arb_matrix::<$t>()) {
                    // drift of 1e-3 relative: compare with the SVD polar factor U Vᵀ
                    let m = r.matrix() + d * 5e-4;
                    let fixed = SO3::from_matrix(&m).unwrap();
                    let svd = m.svd(true, true);
                    let polar = svd.u.unwrap() * svd.v_t.unwrap();
                    prop_assert!((fixed.matrix() - polar).norm() <= <$t>::EPSILON * 64.0);
                    prop_assert!(fixed.orthogonality_error() <= <$t>::EPSILON * 16.0);
                }
            }
        }
    )*};
}

typed_properties!(f32_props: f32, f64_props: f64);

fn arb_rate() -> impl Strategy<Value = Vector3<f64>> {
    arb_vec::<f64>(3.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// (3.38): the trace-error rate `½(tr(Q)I − Qᵀ)(Ωⱼ − QᵀΩᵢ)` matches the flow.
    #[test]
    fn trace_error_rate_matches_finite_difference(
        r_i in arb_so3::<f64>(), r_j in arb_so3::<f64>(), w_i in arb_rate(), w_j in arb_rate()
    ) {
        check_rate(trace_error, r_i, r_j, w_i, w_j)?;
    }

    /// (3.42): the half-angle rate `½(wω + v×ω)` matches the flow away from the
    /// half-turn (where the vector itself is discontinuous).
    #[test]
    fn half_angle_error_rate_matches_finite_difference(
        r_i in arb_so3::<f64>(), theta in 0.0..(PI - 1e-3), n in arb_unit_vector(),
        w_i in arb_rate(), w_j in arb_rate()
    ) {
        let r_j = r_i * SO3::exp(&(n * theta));
        let eval = |a: &SO3<f64>, b: &SO3<f64>, wa: &Vector3<f64>, wb: &Vector3<f64>| {
            half_angle_error(a, b, wa, wb, AntipodalPolicy::Axis)
        };
        check_rate(eval, r_i, r_j, w_i, w_j)?;
    }
}
