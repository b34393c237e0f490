//! Deterministic tests of the SO(3) geometry: the corner matrices, the four critical
//! angles, precision near π, bad input, conversions, dynamics, and one test per scalar
//! type that calls every public function of the geometry.

#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions

use core::f64::consts::PI;

use formation_so3::attitude_error::{AntipodalPolicy, ErrorEval, half_angle_error, trace_error};
use formation_so3::dynamics::{
    Inertia, InertiaError, angular_acceleration, angular_acceleration_time_varying,
};
use formation_so3::integrator::{exp_step, rkmk4_step};
use formation_so3::testing::{self, corner_axes, corner_matrices};
use formation_so3::{Real, SO3, SO3Error, hat, vee};
use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};

fn f<T: Real>(x: T) -> f64 {
    x.to_subset().unwrap()
}

fn eps<T: Real>() -> f64 {
    f(T::eps())
}

/// A deterministic spread of unit axes (Fibonacci sphere).
fn axes(n: u32) -> impl Iterator<Item = Vector3<f64>> {
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..n).map(move |k| {
        let z = 1.0 - 2.0 * (f64::from(k) + 0.5) / f64::from(n);
        let r = (1.0 - z * z).sqrt();
        let phi = golden * f64::from(k);
        Vector3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

/// GIVEN the corner half-turns (exact ones and one rounded to f32, det ≠ 1)
/// WHEN taking log, the quaternion and the half-angle error
/// THEN the result is the half-turn about the right axis (either sign), never zero.
fn corner_half_turns<T: Real>() {
    for (m, axis) in corner_matrices::<T>().into_iter().zip(corner_axes::<T>()) {
        let axis = axis.map(f);
        for r in [SO3::from_matrix_unchecked(m), SO3::from_matrix(&m).unwrap()] {
            let l = r.log().map(f);
            let tol = 4.0 * eps::<T>().max(1e-7);
            assert!(
                (l.norm() - PI).abs() < tol,
                "‖log‖ = {} for {m:?}",
                l.norm()
            );
            let err = (l - axis * PI).norm().min((l + axis * PI).norm());
            assert!(err < tol, "log = {l:?} for {m:?}");
            assert!((f(r.angle()) - PI).abs() < tol);
            let q = r.quaternion();
            assert!(q.w >= T::zero() && f(q.w) < tol);
            let v = q.vector().map(f);
            assert!((v - axis).norm().min((v + axis).norm()) < tol);
        }
        // The half-angle error keeps the full unit axis (the Axis policy, and the Printed
        // policy wherever the computed w is not exactly zero).
        let id = SO3::identity();
        let z = Vector3::zeros();
        let e = half_angle_error(
            &id,
            &SO3::from_matrix_unchecked(m),
            &z,
            &z,
            AntipodalPolicy::Axis,
        );
        assert!((f(e.vector.norm()) - 1.0).abs() < 1e-6);
        assert!((f(e.value) - 2.0).abs() < 1e-6);
    }
    // The exact corners have w = 0 exactly: the Printed branch of (3.47) returns (Q − Qᵀ)^∨ = 0.
    for m in corner_matrices::<T>().into_iter().take(3) {
        let z = Vector3::zeros();
        let r = SO3::from_matrix_unchecked(m);
        assert_eq!(r.quaternion().w, T::zero());
        let e = half_angle_error(&SO3::identity(), &r, &z, &z, AntipodalPolicy::Printed);
        assert_eq!(e.vector, Vector3::zeros());
        let a = half_angle_error(&SO3::identity(), &r, &z, &z, AntipodalPolicy::Axis);
        // sign convention: the largest component positive
        let lead =
            a.vector.iter().copied().fold(
                T::zero(),
                |acc, x| if x.abs() > acc.abs() { x } else { acc },
            );
        assert!(lead > T::zero());
    }
    // f32-precision half-turn: rejected as a rotation at f64's tolerance, accepted at f32's.
    let m32 = testing::f32_half_turn::<T>();
    let det = f(m32.determinant());
    if eps::<T>() < 1e-10 {
        assert!((det - 1.0).abs() > 1e-12);
        assert!(matches!(
            SO3::try_from_matrix(m32),
            Err(SO3Error::NotOrthogonal { .. })
        ));
    } else {
        assert!(SO3::try_from_matrix(m32).is_ok());
    }
}

#[test]
fn corner_half_turns_f32() {
    corner_half_turns::<f32>();
}

#[test]
fn corner_half_turns_f64() {
    corner_half_turns::<f64>();
}

/// exp and log at θ = 0, 1e-8, π − 1e-8 and π exactly, about many axes.
fn critical_angles<T: Real>() {
    for axis in axes(200) {
        for theta in [0.0, 1e-8, PI - 1e-8, PI] {
            let omega = (axis * theta).map(T::lit);
            let r = SO3::exp(&omega);
            assert!(f(r.orthogonality_error()) < 16.0 * eps::<T>());
            let l = r.log();
            let th = f(omega.norm());
            let direct = f((l - omega).norm());
            let other = f((l - (omega - omega / omega.norm() * T::two_pi())).norm());
            if theta < 1.0 {
                // relative precision at small angles (exact at 0)
                assert!(direct <= 4.0 * eps::<T>() * th, "θ = {theta}: {direct:e}");
            } else {
                // absolute precision near π; the antipodal log is equally right at π
                let err = if th < PI - 1e-6 {
                    direct
                } else {
                    direct.min(other)
                };
                assert!(
                    err <= 32.0 * eps::<T>(),
                    "θ = {theta}: {direct:e} / {other:e}"
                );
                assert!(l.norm() > T::lit(3.0), "log collapsed at θ = {theta}");
            }
        }
    }
}

#[test]
fn critical_angles_f32() {
    critical_angles::<f32>();
}

#[test]
fn critical_angles_f64() {
    critical_angles::<f64>();
}

/// GIVEN R = exp(θ n) with θ ∈ [π − 1e-6, π)
/// WHEN computing the half-angle error vector of (I, R)
/// THEN it equals the quaternion formula sin(θ/2)·n to relative error `rel` (f64: 1e-12,
/// f32: 1e-5). The reference is evaluated in f64 from the exact input vector ω = θn
/// (as stored in T): v = sin(‖ω‖/2) ω/‖ω‖, w = cos(‖ω‖/2). Where |w| is within the
/// rounding of the computed Q (|w| ≤ 64 ε) the sign of w, hence of v, is undefined and
/// either sign is accepted; this covers every f32 angle in the interval.
fn near_pi_half_angle<T: Real>(rel: f64) -> (u32, u32) {
    let (mut strict, mut either) = (0, 0);
    let mut worst = 0.0_f64;
    let z = Vector3::zeros();
    let id = SO3::<T>::identity();
    let mut thetas: Vec<f64> = (0..500)
        .map(|k| PI - 1e-6 * (1.0 - f64::from(k) / 500.0))
        .collect();
    // the last representable angles below π
    let mut t = PI;
    for _ in 0..40 {
        t = f64::from_bits(t.to_bits() - 1);
        thetas.push(t);
    }
    for axis in axes(40) {
        for &theta in &thetas {
            let omega = (axis * theta).map(T::lit);
            let om = omega.map(f);
            let th = om.norm();
            let v_ref = om / th * (th / 2.0).sin();
            let w_ref = (th / 2.0).cos();
            for policy in [AntipodalPolicy::Axis, AntipodalPolicy::Printed] {
                let e = half_angle_error(&id, &SO3::exp(&omega), &z, &z, policy);
                let v = e.vector.map(f);
                let err = if w_ref.abs() > 64.0 * eps::<T>() {
                    strict += 1;
                    (v - v_ref * w_ref.signum()).norm()
                } else {
                    either += 1;
                    (v - v_ref).norm().min((v + v_ref).norm())
                };
                if policy == AntipodalPolicy::Axis || w_ref.abs() > 64.0 * eps::<T>() {
                    worst = worst.max(err / v_ref.norm());
                    assert!(
                        err / v_ref.norm() < rel,
                        "θ = {theta}, ‖ω‖ = {th}: relative error {:e}",
                        err / v_ref.norm()
                    );
                }
            }
        }
    }
    eprintln!("worst relative error {worst:e} ({strict} sign-defined, {either} sign-free cases)");
    (strict, either)
}

#[test]
fn near_pi_half_angle_error_f64_relative_1e_12() {
    let (strict, either) = near_pi_half_angle::<f64>(1e-12);
    // every angle of the grid (down to 2e-9 from π) has a defined sign; only the last
    // representable angles below π are sign-free
    assert!(
        strict >= 500 * 40 * 2,
        "{strict} strict, {either} sign-free"
    );
}

#[test]
fn near_pi_half_angle_error_f32_relative_1e_5() {
    near_pi_half_angle::<f32>(1e-5);
}

/// The printed quotient (3.42) loses every digit near π; the Shepperd-based vector keeps
/// them. Shown for θ = π − 1e-7 in f64.
#[test]
fn printed_quotient_cancels_but_ours_does_not() {
    let theta = PI - 1e-7;
    let n = Vector3::new(0.48, -0.6, 0.64);
    let q = SO3::exp(&(n * theta));
    let m = q.matrix();
    let printed = vee(&(m - m.transpose())) / (2.0 * (1.0 + m.trace()).sqrt());
    let exact = n * (theta / 2.0).sin();
    let z = Vector3::zeros();
    let ours = half_angle_error(&SO3::identity(), &q, &z, &z, AntipodalPolicy::Printed).vector;
    assert!((ours - exact).norm() < 1e-15);
    assert!(
        (printed - exact).norm() > 1e-10,
        "the printed form was expected to lose digits"
    );
}

/// Values keep full relative precision at small angles (the printed (3 − tr)/2 and
/// 2 − √(1 + tr) give 0 at θ = 1e-8).
#[test]
fn error_values_are_precise_at_tiny_angles() {
    let z = Vector3::zeros();
    let theta = 1e-8;
    let r = SO3::exp(&Vector3::new(0.0, theta, 0.0));
    let id = SO3::identity();
    let t = trace_error(&id, &r, &z, &z);
    let h = half_angle_error(&id, &r, &z, &z, AntipodalPolicy::Printed);
    let t_exact = 2.0 * (theta / 2.0_f64).sin().powi(2);
    let h_exact = 4.0 * (theta / 4.0_f64).sin().powi(2);
    assert!((t.value - t_exact).abs() < 1e-15 * t_exact);
    assert!((h.value - h_exact).abs() < 1e-15 * h_exact);
    assert!(
        ((3.0 - r.matrix().trace()) / 2.0 - t_exact).abs() > 0.5 * t_exact,
        "printed form expected to cancel"
    );
}

/// Bad input gives a typed error or a documented NaN, never a panic.
fn bad_input<T: Real>() {
    let nan = T::lit(f64::NAN);
    let mut m = Matrix3::<T>::identity();
    m.m23 = nan;
    assert_eq!(SO3::try_from_matrix(m), Err(SO3Error::NonFinite));
    assert_eq!(SO3::from_matrix(&m), Err(SO3Error::NonFinite));
    let mut inf = Matrix3::<T>::identity();
    inf.m11 = T::lit(f64::INFINITY);
    assert_eq!(SO3::try_from(inf), Err(SO3Error::NonFinite));
    assert!(matches!(
        SO3::try_from_matrix(Matrix3::<T>::identity() * T::lit(1.1)),
        Err(SO3Error::NotOrthogonal { .. })
    ));
    assert!(matches!(
        SO3::from_matrix(&Matrix3::<T>::zeros()),
        Err(SO3Error::NotOrthogonal { .. })
    ));
    assert!(matches!(
        SO3::from_matrix(&(Matrix3::<T>::identity() * T::lit(2.0))),
        Err(SO3Error::NotOrthogonal { .. })
    ));
    let reflection = Matrix3::from_diagonal(&Vector3::new(T::one(), T::one(), -T::one()));
    assert!(matches!(
        SO3::try_from_matrix(reflection),
        Err(SO3Error::Reflection { .. })
    ));
    assert!(matches!(
        SO3::from_matrix(&reflection),
        Err(SO3Error::Reflection { .. })
    ));
    // a NaN tolerance accepts nothing
    assert!(matches!(
        SO3::try_from_matrix_with_tolerance(Matrix3::<T>::identity(), nan),
        Err(SO3Error::NotOrthogonal { .. })
    ));
    assert_eq!(
        SO3::from_quaternion(&Quaternion::new(T::zero(), T::zero(), T::zero(), T::zero())),
        Err(SO3Error::ZeroQuaternion)
    );
    assert_eq!(
        SO3::from_quaternion(&Quaternion::new(nan, T::one(), T::zero(), T::zero())),
        Err(SO3Error::ZeroQuaternion)
    );
    let bad_w = Vector3::new(nan, T::zero(), T::zero());
    assert_eq!(SO3::try_exp(&bad_w), Err(SO3Error::NonFinite));
    assert_eq!(
        SO3::try_exp(&Vector3::new(T::lit(f64::INFINITY), T::zero(), T::zero())),
        Err(SO3Error::NonFinite)
    );
    // documented: the infallible paths propagate NaN
    assert!(SO3::exp(&bad_w).matrix().iter().all(|x| f(*x).is_nan()));
    let garbage = SO3::from_matrix_unchecked(m);
    assert!(garbage.log().iter().any(|x| f(*x).is_nan()));
    let z = Vector3::zeros();
    assert!(
        trace_error(&SO3::identity(), &garbage, &z, &z)
            .vector
            .iter()
            .any(|x| f(*x).is_nan())
    );
    let e = half_angle_error(
        &SO3::identity(),
        &SO3::identity(),
        &bad_w,
        &z,
        AntipodalPolicy::Axis,
    );
    assert!(e.rate.iter().any(|x| f(*x).is_nan()));
    // finite garbage gives finite garbage (no division by zero anywhere)
    let zero = SO3::from_matrix_unchecked(Matrix3::<T>::zeros());
    assert!(zero.log().iter().all(T::is_finite));
    assert!(zero.quaternion().coords.iter().all(T::is_finite));
    // inertia
    let mut j = Matrix3::<T>::identity();
    j.m13 = T::lit(f64::INFINITY);
    assert!(matches!(
        Inertia::try_new(j),
        Err(InertiaError::NonFinite { row: 0, col: 2, .. })
    ));
    assert!(matches!(
        Inertia::try_from_principal(&Vector3::new(T::one(), T::zero(), T::one())),
        Err(InertiaError::NotPositiveDefinite { pivot: 2, .. })
    ));
    assert!(matches!(
        Inertia::try_from_principal(&Vector3::new(T::one(), T::one(), -T::one())),
        Err(InertiaError::NotPositiveDefinite { pivot: 3, .. })
    ));
}

/// Finite quaternions of any scale are normalized without overflow or underflow.
fn quaternion_scale<T: Real>() {
    let axis = Vector3::new(T::lit(0.6), T::zero(), T::lit(0.8));
    let reference = SO3::exp(&(axis * T::lit(1.0)));
    let q = reference.quaternion();
    let tol = T::eps() * T::lit(16.0);
    for scale in [1e-30, 1e-20, 1.0, 1e20, 1e30] {
        let r = SO3::from_quaternion(&(q * T::lit(scale))).unwrap();
        assert!(
            (r.matrix() - reference.matrix()).norm() <= tol,
            "scale {scale}"
        );
    }
    let inf = Quaternion::new(T::lit(f64::INFINITY), T::zero(), T::zero(), T::zero());
    assert_eq!(SO3::from_quaternion(&inf), Err(SO3Error::ZeroQuaternion));
}

#[test]
fn quaternion_scale_f32() {
    quaternion_scale::<f32>();
}

#[test]
fn quaternion_scale_f64() {
    quaternion_scale::<f64>();
}

#[test]
fn bad_input_f32() {
    bad_input::<f32>();
}

#[test]
fn bad_input_f64() {
    bad_input::<f64>();
}

#[test]
fn error_messages_name_the_field_and_value() {
    let e = SO3::<f64>::try_from_matrix(Matrix3::identity() * 2.0).unwrap_err();
    assert!(e.to_string().contains("‖RᵀR − I‖_F = 5.19"), "{e}");
    let e = SO3::<f64>::try_from_matrix(Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)))
        .unwrap_err();
    assert!(e.to_string().contains("det = -1"), "{e}");
    let asym = Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    let e = Inertia::<f64>::try_new(asym).unwrap_err();
    assert!(e.to_string().contains("J[0][1] − J[1][0] = 5e-1"), "{e}");
    let e = Inertia::<f64>::try_from_principal(&Vector3::new(1.0, -2.0, 1.0)).unwrap_err();
    assert!(e.to_string().contains("pivot 2 = -2e0"), "{e}");
    assert!(SO3Error::ZeroQuaternion.to_string().contains("zero"));
    assert!(SO3Error::NonFinite.to_string().contains("NaN"));
}

/// The nearest rotation to a drifted matrix is its polar factor (compared with the SVD),
/// including a drift that a single Shepperd pivot would not see symmetrically.
#[test]
fn re_orthonormalization_returns_the_polar_factor() {
    let r = SO3::exp(&Vector3::new(0.0, 0.0, PI / 2.0));
    let stretch = Matrix3::from_diagonal(&Vector3::new(1.02, 1.0, 0.99));
    let m = r.matrix() * stretch; // polar factor is exactly r
    let fixed = SO3::from_matrix(&m).unwrap();
    assert!((fixed.matrix() - r.matrix()).norm() < 1e-15);
    // cheap renormalization squares a small drift
    let drifted = SO3::from_matrix_unchecked(
        r.matrix() * Matrix3::from_diagonal(&Vector3::new(1.0 + 1e-6, 1.0, 1.0)),
    );
    assert!(drifted.orthogonality_error() > 1e-6);
    let once = drifted.renormalize();
    assert!(once.orthogonality_error() < 1e-11);
    assert!(once.renormalize().orthogonality_error() < 1e-14);
}

/// (3.4) and (3.90): agreement at İ = 0, the momentum balance, and the sign of the
/// gyroscopic term (Euler's equations).
#[test]
fn rigid_body_dynamics() {
    let m = Matrix3::new(3.0, 0.2, -0.1, 0.2, 2.0, 0.05, -0.1, 0.05, 1.0_f64);
    let j = Inertia::try_new(m).unwrap();
    let w = Vector3::new(0.3, -1.0, 2.0);
    let u = Vector3::new(0.1, 0.0, -0.2);
    let a = angular_acceleration(&j, &w, &u);
    // J Ω̇ = (JΩ) × Ω + u
    assert!((m * a - ((m * w).cross(&w) + u)).norm() < 1e-14);
    assert!((angular_acceleration_time_varying(&j, &Matrix3::zeros(), &w, &u) - a).norm() < 1e-15);
    // İω + Iω̇ + ω × Iω = M
    let i_dot = Matrix3::new(-0.1, 0.01, 0.0, 0.01, -0.2, 0.0, 0.0, 0.0, 0.05);
    let b = angular_acceleration_time_varying(&j, &i_dot, &w, &u);
    assert!((i_dot * w + m * b + w.cross(&(m * w)) - u).norm() < 1e-14);
    // principal axes: Euler, J₁Ω̇₁ = (J₂ − J₃) Ω₂ Ω₃
    let jd = Inertia::try_from_principal(&Vector3::new(1.0, 2.0, 3.0)).unwrap();
    let ad = angular_acceleration(&jd, &w, &Vector3::zeros());
    assert!((ad.x - (2.0 - 3.0) * w.y * w.z).abs() < 1e-15);
    assert!((jd.kinetic_energy(&w) - 0.5 * (0.09 + 2.0 + 12.0)).abs() < 1e-15);
    assert!((jd.solve(&Vector3::new(1.0, 2.0, 3.0)) - Vector3::new(1.0, 1.0, 1.0)).norm() < 1e-15);
}

/// Calls every public function of the geometry for one scalar type and checks each
/// result for a property that holds in both precisions.
macro_rules! every_public_function {
    ($name:ident, $t:ty) => {
        #[test]
        fn $name() {
            type T = $t;
            let tol: T = T::EPSILON * 64.0;
            let lit = |x: f64| <T as Real>::lit(x);
            let a = Vector3::new(lit(0.3), lit(-0.4), lit(1.2));
            let b = Vector3::new(lit(-1.0), lit(0.5), lit(0.25));
            // hat / vee
            assert!((hat(&a) * b - a.cross(&b)).norm() <= tol);
            assert_eq!(vee(&hat(&a)), a);
            // construction
            let id = SO3::<T>::identity();
            assert_eq!(id, SO3::default());
            let r = SO3::exp(&a);
            let s = SO3::try_exp(&b).unwrap();
            assert_eq!(SO3::from_matrix_unchecked(*r.matrix()), r);
            assert_eq!(SO3::try_from_matrix(*r.matrix()), Ok(r));
            assert_eq!(SO3::try_from_matrix_with_tolerance(*r.matrix(), tol), Ok(r));
            assert!(SO3::<T>::default_tolerance() > T::EPSILON);
            assert!((SO3::from_matrix(r.matrix()).unwrap().matrix() - r.matrix()).norm() <= tol);
            let q = r.quaternion();
            assert!(
                (SO3::from_quaternion(&(q * lit(3.0))).unwrap().matrix() - r.matrix()).norm()
                    <= tol
            );
            assert!((SO3::from_unit_quaternion_unchecked(&q).matrix() - r.matrix()).norm() <= tol);
            let axis = Unit::new_normalize(a);
            assert!((SO3::from_axis_angle(&axis, a.norm()).matrix() - r.matrix()).norm() <= tol);
            // exp / log / angles
            assert!((r.log() - a).norm() <= tol);
            assert!((r.angle() - a.norm()).abs() <= tol);
            assert!((r.angle_to(&s) - s.angle_to(&r)).abs() <= tol);
            assert!(r.orthogonality_error() <= tol);
            assert!((r.renormalize().matrix() - r.matrix()).norm() <= tol);
            // group operations
            assert!(((r * r.inverse()).matrix() - Matrix3::identity()).norm() <= tol);
            assert!((r.between(&s).matrix() - (r.inverse() * s).matrix()).norm() <= tol);
            assert!((r.kinematics(&b) - r.matrix() * hat(&b)).norm() <= tol);
            assert!((r * b - r.matrix() * b).norm() <= tol);
            let m: &Matrix3<T> = r.as_ref();
            assert_eq!(m, r.matrix());
            // conversions
            assert_eq!(SO3::from(Rotation3::from(r)), r);
            assert_eq!(SO3::try_from(Matrix3::from(r)), Ok(r));
            assert!((SO3::from(UnitQuaternion::from(r)).matrix() - r.matrix()).norm() <= tol);
            // error functions
            let z = Vector3::zeros();
            let t: ErrorEval<T> = trace_error(&r, &s, &a, &b);
            assert!((t.vector.norm() - r.angle_to(&s).sin()).abs() <= tol);
            assert!(t.rate.iter().all(|x| x.is_finite()));
            for policy in [
                AntipodalPolicy::Printed,
                AntipodalPolicy::Axis,
                AntipodalPolicy::default(),
            ] {
                let h = half_angle_error(&r, &s, &z, &b, policy);
                assert!((h.vector.norm() - (r.angle_to(&s) * lit(0.5)).sin()).abs() <= tol);
                assert!(h.value >= 0.0);
            }
            // dynamics
            let j =
                Inertia::try_from_principal(&Vector3::new(lit(1.0), lit(2.0), lit(3.0))).unwrap();
            let j2 = Inertia::try_new(*j.matrix()).unwrap();
            assert_eq!(j, j2);
            assert!((j.matrix() * j.solve(&b) - b).norm() <= tol);
            assert!((j.angular_momentum(&a) - j.matrix() * a).norm() <= tol);
            assert!(j.kinetic_energy(&a) > 0.0);
            let acc = angular_acceleration(&j, &a, &b);
            let acc2 = angular_acceleration_time_varying(&j, &Matrix3::zeros(), &a, &b);
            assert!((acc - acc2).norm() <= tol);
            // integrators
            let h = lit(1e-2);
            let r1 = exp_step(&r, &a, h);
            assert!((r1.matrix() - (r * SO3::exp(&(a * h))).matrix()).norm() <= tol);
            let (r2, w2) = rkmk4_step(&r, &a, 0.0, h, |_, _, w| angular_acceleration(&j, w, &b));
            assert!(r2.orthogonality_error() <= tol);
            assert!((w2 - (a + acc * h)).norm() <= lit(1e-3));
            // errors display
            assert!(!SO3Error::NonFinite.to_string().is_empty());
            assert!(
                !InertiaError::NotPositiveDefinite {
                    pivot: 1,
                    value: 0.0
                }
                .to_string()
                .is_empty()
            );
            // testing module
            assert_eq!(
                testing::check_examples::<T>(testing::default_tolerance()),
                Ok(())
            );
            let ex = testing::examples::<T>();
            assert_eq!(ex.len(), testing::EXAMPLE_COUNT);
            assert_eq!(testing::check_element(&r, tol), Ok(()));
            assert_eq!(testing::check_group(&r, &s, &id, tol), Ok(()));
            assert_eq!(corner_matrices::<T>().len(), corner_axes::<T>().len());
            assert!((testing::f32_half_turn_axis::<T>().norm() - 1.0).abs() <= tol);
            assert!(testing::f32_half_turn::<T>().iter().all(|x| x.is_finite()));
            let bad =
                testing::check_element(&SO3::from_matrix_unchecked(Matrix3::<T>::zeros()), tol);
            assert!(bad.is_err_and(|v| v.to_string().contains("orthogonality")));
        }
    };
}

every_public_function!(every_public_function_f32, f32);
every_public_function!(every_public_function_f64, f64);

/// At an exact half-turn the `Printed` rate is the full derivative of the printed
/// "otherwise" vector `(Q − Qᵀ)^∨` (not half of it), checked by central differences
/// along the kinematics; `Axis` gives both agents of the pair the same inertial axis.
fn half_turn_branches<T: Real>(tol: f64) {
    let lit = |x: f64| T::lit(x);
    let base = SO3::exp(&Vector3::new(lit(0.3), lit(-0.7), lit(0.2)));
    // Rⱼ = Rᵢ · (half-turn about z), built from exact entries so that w = 0 exactly.
    let half_turn = SO3::try_from_matrix(Matrix3::from_diagonal(&Vector3::new(
        -T::one(),
        -T::one(),
        T::one(),
    )))
    .unwrap();
    let (r_i, r_j) = (SO3::identity(), half_turn);
    let omega_i = Vector3::new(lit(0.4), lit(-0.3), lit(0.9));
    let omega_j = Vector3::new(lit(-0.2), lit(0.5), lit(0.1));
    let printed = half_angle_error(&r_i, &r_j, &omega_i, &omega_j, AntipodalPolicy::Printed);
    assert_eq!(printed.vector, Vector3::zeros());
    let otherwise = |t: f64| {
        let ri = r_i * SO3::exp(&(omega_i * lit(t)));
        let rj = r_j * SO3::exp(&(omega_j * lit(t)));
        let q = ri.matrix().tr_mul(rj.matrix());
        vee(&(q - q.transpose()))
    };
    let h = if eps::<T>() > 1e-10 { 1e-2 } else { 1e-5 };
    let numeric = (otherwise(h) - otherwise(-h)) / lit(2.0 * h);
    let err = f((printed.rate - numeric).norm());
    assert!(
        err < tol,
        "printed rate {:?} vs numeric {:?}",
        printed.rate,
        numeric
    );
    assert!(
        f(numeric.norm()) > 0.1,
        "the test needs a nonzero derivative"
    );
    // ½ of it would be far off.
    assert!(f((printed.rate * lit(0.5) - numeric).norm()) > 0.05);

    // Axis: both views give the same unit axis, the same inertial direction.
    for (ri, rj) in [(r_i, r_j), (base, base * half_turn)] {
        let ij = half_angle_error(&ri, &rj, &omega_i, &omega_j, AntipodalPolicy::Axis);
        let ji = half_angle_error(&rj, &ri, &omega_j, &omega_i, AntipodalPolicy::Axis);
        assert!((f(ij.vector.norm()) - 1.0).abs() < tol);
        let (a, b) = (ri * ij.vector, rj * ji.vector);
        assert!(f((a - b).norm()) < tol, "{a:?} vs {b:?}: not the same axis");
    }
}

#[test]
fn half_turn_branches_f32() {
    half_turn_branches::<f32>(2e-3);
}

#[test]
fn half_turn_branches_f64() {
    half_turn_branches::<f64>(1e-8);
}
