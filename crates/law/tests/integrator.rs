//! The integrator's order and its invariants, in `f32` and `f64`.
#![allow(clippy::float_cmp)]

use formation_law::integrator::{closed_loop_step, rk4};
use formation_law::{AgentLaw, Circle, Manifold, Neighbor, Output, Plant, Real};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

/// Error after integrating a harmonic oscillator over one period with `n` steps.
fn oscillator_error<T: Real + formation_law::VectorSpace<T>>(n: u32) -> f64 {
    let h = T::two_pi() / T::lit(f64::from(n));
    let mut x = Vector2::new(T::one(), T::zero());
    for k in 0..n {
        x = rk4(&x, T::lit(f64::from(k)) * h, h, |_, x| {
            Vector2::new(x.y, -x.x)
        });
    }
    let e = (x - Vector2::new(T::one(), T::zero())).norm();
    nalgebra::try_convert(e).unwrap_or(f64::NAN)
}

/// Attitude error of a body spinning with `Ω(t) = (sin t, cos 2t, 1)` after 1 s with
/// `n` steps, against a reference solution of 2¹⁴ steps.
fn attitude_error(n: u32) -> f64 {
    let spin = |t: f64| Vector3::new(t.sin(), (2.0 * t).cos(), 1.0);
    let run = |n: u32| {
        let h = 1.0 / f64::from(n);
        let mut q = UnitQuaternion::identity();
        for k in 0..n {
            q = rk4(&q, f64::from(k) * h, h, |t, _| spin(t));
        }
        q
    };
    run(n).angle_to(&run(1 << 14))
}

macro_rules! order_tests {
    ($($name:ident: $t:ty, $n:expr, $tol:expr;)*) => {$(
        #[test]
        fn $name() {
            // Fourth order: halving the step divides the error by ≈ 16 (f32 from
            // coarser steps, above its rounding).
            let (e1, e2) = (oscillator_error::<$t>($n), oscillator_error::<$t>(2 * $n));
            assert!(e1 / e2 > 14.0 && e1 / e2 < 18.0, "{e1} / {e2}");
            assert!(oscillator_error::<$t>(1000) < $tol);
        }
    )*};
}

order_tests! {
    rk4_is_fourth_order_on_a_vector_space_f64: f64, 40, 1e-10;
    rk4_is_fourth_order_on_a_vector_space_f32: f32, 12, 1e-5;
}

#[test]
fn rkmk4_is_fourth_order_on_the_unit_quaternions() {
    let (e1, e2) = (attitude_error(16), attitude_error(32));
    assert!(e1 / e2 > 13.0 && e1 / e2 < 19.0, "{e1} / {e2}");
}

#[test]
fn rkmk4_keeps_the_quaternion_unit_over_a_million_steps() {
    let mut q = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -1.0, 2.0));
    for k in 0..1_000_000 {
        q = rk4(&q, f64::from(k) * 1e-3, 1e-3, |t, _| {
            Vector3::new(t.sin(), 0.3, (0.1 * t).cos())
        });
    }
    assert!((q.quaternion().norm() - 1.0).abs() < 1e-14);
    assert!(q.w >= 0.0);
}

#[test]
fn rkmk4_runs_in_f32() {
    let mut q = UnitQuaternion::<f32>::identity();
    for k in 0..1000_u16 {
        q = rk4(&q, f32::from(k) * 1e-3, 1e-3, |_, _| Vector3::z());
    }
    assert!((q.angle() - 1.0).abs() < 1e-5);
}

#[test]
fn a_constant_turning_rate_goes_round_the_circle() {
    let mut theta = Circle(0.0_f64);
    for k in 0..10_000 {
        theta = rk4(&theta, f64::from(k) * 1e-3, 1e-3, |_, _| 1.0);
        assert!((-core::f64::consts::PI..core::f64::consts::PI).contains(&theta.0));
    }
    // 10 rad = 10 − 2·2π after wrapping
    assert!((theta.0 - (10.0 - 4.0 * core::f64::consts::PI)).abs() < 1e-10);
}

#[test]
fn nan_propagates_without_panic() {
    let x = rk4(&Vector2::new(1.0, 0.0), 0.0, f64::NAN, |_, x| *x);
    assert!(!Manifold::is_finite(&x));
}

/// `ẋ = u`, `u = −Σ a (x − xⱼ)`, with an adaptive bias estimate `b̂̇ = x` (just to
/// exercise the estimate path) and `constrain` clamping it to `|b̂| ≤ 1`.
struct Integrator;
impl Plant<f64> for Integrator {
    type State = f64;
    type Input = f64;
    fn derivative(&self, _t: f64, _x: &f64, u: &f64) -> f64 {
        *u
    }
}
struct Law;
impl AgentLaw<f64> for Law {
    type State = f64;
    type Input = f64;
    type Estimate = f64;
    type Message = f64;
    type Command = f64;
    fn output(
        &self,
        _t: f64,
        x: &f64,
        input: &f64,
        _b: &f64,
        n: &[Neighbor<f64, f64>],
    ) -> Output<f64, f64> {
        let u: f64 = n.iter().map(|n| -n.weight * (x - n.message)).sum();
        Output {
            command: u + input,
            estimate_rate: 100.0,
        }
    }
    fn broadcast(&self, x: &f64, _b: &f64) -> f64 {
        *x
    }
    fn constrain(&self, b: &mut f64) {
        *b = b.clamp(-1.0, 1.0);
    }
}

#[test]
fn a_closed_loop_step_integrates_plant_and_estimate_and_reports_the_first_output() {
    let heard = [Neighbor {
        weight: 2.0,
        message: 1.0,
    }];
    let mut seen = Vec::new();
    let step = closed_loop_step(
        &Integrator,
        &Law,
        0.0,
        0.1,
        &0.0,
        &0.0,
        &heard,
        |x| *x,
        |t| {
            seen.push(t);
            0.0
        },
        |_, u| *u,
    );
    // ẋ = −2(x − 1): x(0.1) = 1 − e^{−0.2}
    assert!((step.state - (1.0 - (-0.2_f64).exp())).abs() < 1e-5);
    assert_eq!(step.first.command, 2.0);
    // the estimate ran to 10 and was put back on its set
    assert_eq!(step.estimate, 1.0);
    // the input was asked for at the four stage times
    assert_eq!(seen, vec![0.0, 0.05, 0.05, 0.1]);
}
