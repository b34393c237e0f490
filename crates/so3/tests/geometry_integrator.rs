//! Long-run properties of the Lie-group integrators.

#![allow(clippy::unwrap_used)] // test helpers outside #[test] functions

use formation_so3::dynamics::{Inertia, angular_acceleration};
use formation_so3::integrator::{exp_step, rkmk4_step};
use formation_so3::{Real, SO3};
use nalgebra::Vector3;

/// GIVEN a body spinning at |Ω| = 3 rad/s about a tumbling axis
/// WHEN 10⁶ exponential steps of h = 1e-3 s are taken
/// THEN ‖RᵀR − I‖_F stays below 1e-12 at every sampled step (f64).
#[test]
fn a_million_exp_steps_keep_r_orthogonal_f64() {
    let mut r = SO3::<f64>::exp(&Vector3::new(0.3, -1.2, 2.0));
    let mut worst = 0.0_f64;
    for n in 0..1_000_000_u32 {
        let t = f64::from(n) * 1e-3;
        // a rate of constant norm 3 whose direction wanders
        let omega = Vector3::new(t.cos(), t.sin(), 0.5).normalize() * 3.0;
        r = exp_step(&r, &omega, 1e-3);
        if n % 1000 == 0 {
            worst = worst.max(r.orthogonality_error());
        }
    }
    worst = worst.max(r.orthogonality_error());
    assert!(worst < 1e-12, "‖RᵀR − I‖ reached {worst:e}");
}

/// The same kind of run in f32 (10⁵ steps) stays at f32 rounding level (no drift).
#[test]
fn many_exp_steps_keep_r_orthogonal_f32() {
    let mut r = SO3::<f32>::exp(&Vector3::new(0.3, -1.2, 2.0));
    let omega = Vector3::new(1.0_f32, 2.0, 2.0);
    for _ in 0..100_000 {
        r = exp_step(&r, &omega, 1e-3);
    }
    assert!(
        r.orthogonality_error() < 64.0 * f32::EPSILON,
        "{}",
        r.orthogonality_error()
    );
}

fn torque_free<T: Real>(steps: u32, h: T) -> (SO3<T>, Vector3<T>) {
    let lit = T::lit;
    let j = Inertia::try_from_principal(&Vector3::new(lit(1.0), lit(2.0), lit(3.0))).unwrap();
    let mut r = SO3::identity();
    let mut w = Vector3::new(lit(0.2), lit(2.5), lit(0.3));
    for n in 0..steps {
        (r, w) = rkmk4_step(&r, &w, lit(f64::from(n)) * h, h, |_, _, w| {
            angular_acceleration(&j, w, &Vector3::zeros())
        });
    }
    (r, w)
}

/// RKMK4 on torque-free Euler equations: fourth-order convergence of (R, Ω), and
/// conservation of the inertial angular momentum R J Ω and of the energy.
#[test]
fn rkmk4_is_fourth_order_and_conserves_momentum() {
    let t_end = 4.0;
    let (r_ref, w_ref) = torque_free::<f64>(16000, t_end / 16000.0);
    let err = |n: u32| {
        let (r, w) = torque_free::<f64>(n, t_end / f64::from(n));
        r.angle_to(&r_ref) + (w - w_ref).norm()
    };
    let (e1, e2) = (err(100), err(200));
    let order = (e1 / e2).log2();
    assert!(
        order > 3.7 && order < 4.5,
        "observed order {order} ({e1:e}, {e2:e})"
    );

    let j = Inertia::try_from_principal(&Vector3::new(1.0, 2.0, 3.0)).unwrap();
    let w0 = Vector3::new(0.2, 2.5, 0.3);
    let (r, w) = torque_free::<f64>(4000, 1e-3);
    assert!((r * j.angular_momentum(&w) - j.angular_momentum(&w0)).norm() < 1e-10);
    assert!((j.kinetic_energy(&w) - j.kinetic_energy(&w0)).abs() < 1e-10);
    assert!(r.orthogonality_error() < 1e-14);
}
