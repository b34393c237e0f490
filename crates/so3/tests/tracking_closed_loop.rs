//! Closed-loop tests of the tracking law (3.108) for one spacecraft whose inertia
//! changes by fuel depletion (3.94)–(3.99), the last Chapter 3 row of the scenarios:
//! `K_p` with distinct eigenvalues, `b₂` from (3.126).
//!
//! Harness: fixed-step RK4 — Runge–Kutta–Munthe-Kaas for the attitudes `R` and `R_r`
//! (local coordinates `u`, `R = R₀ exp(u)`, `u̇ = dexp⁻¹_u(ω)` from the core's
//! `integrator::right_jacobian_inv`, the rigid-body rates from `dynamics`) and classical RK4 for
//! `ω, ψ, Î₀, Î₁`. The
//! moment is re-solved at every stage (the inertia is input-dependent: `ψ̇₁ = ‖M‖`).

// Test helpers outside #[test] functions unwrap their fixtures.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use formation_so3::dynamics::{Inertia, angular_acceleration_time_varying};
use formation_so3::integrator::right_jacobian_inv;
use formation_so3::rigid_body::RigidBodyState;
use formation_so3::tracking::{
    Estimates, FuelTank, InertiaBounds, InertiaModel, InertiaSignals, MovingMass, PerTerm,
    Reference, TrackingAdaptation, TrackingGains, clamp_to_ball, lyapunov, solve_linear, torque,
    torque_input_dependent, tracking_terms,
};
use formation_so3::weighted_error::{ErrorWeight, weighted_error};
use formation_so3::{Real, SO3};
use nalgebra::{Matrix3, Vector3};

#[derive(Clone, Copy, PartialEq)]
enum Law {
    /// The sign-corrected law of the crate.
    Derived,
    /// (3.114) and (3.116) with the printed signs.
    Printed,
}

#[derive(Clone, Copy)]
struct Flat<T: Real> {
    omega: Vector3<T>,
    psi: T,
    est: Estimates<T, 1>,
}

impl<T: Real> Flat<T> {
    fn axpy(&self, h: T, d: &Self) -> Self {
        Self {
            omega: self.omega + d.omega * h,
            psi: self.psi + d.psi * h,
            est: PerTerm {
                rigid: self.est.rigid + d.est.rigid * h,
                terms: [self.est.terms[0] + d.est.terms[0] * h],
            },
        }
    }
}

struct Setup<T: Real> {
    gains: TrackingGains<T, 1>,
    tank: FuelTank<T, 1>,
    /// `Some(mass)`: the inertia changes by a mass moving along a line with the
    /// prescribed `ρ(t)` (3.93) instead of by fuel depletion.
    moving: Option<MovingMass<T>>,
    model: InertiaModel<T, 1>,
    law: Law,
    disturbance: T,
    /// Clamp the estimates onto the projection balls after each step.
    clamp: Option<PerTerm<T, 1>>,
}

fn lit<T: Real>(x: f64) -> T {
    T::lit(x)
}

fn reference_rate<T: Real>(t: T) -> (Vector3<T>, Vector3<T>) {
    let (a, b, c) = (lit::<T>(0.4), lit::<T>(0.3), lit::<T>(0.2));
    let w = Vector3::new(
        lit::<T>(0.2) * (a * t).sin(),
        lit::<T>(0.15) * (b * t).cos(),
        lit::<T>(0.1) * (c * t).sin() + lit::<T>(0.05),
    );
    let wd = Vector3::new(
        lit::<T>(0.2) * a * (a * t).cos(),
        -lit::<T>(0.15) * b * (b * t).sin(),
        lit::<T>(0.1) * c * (c * t).cos(),
    );
    (w, wd)
}

fn disturbance<T: Real>(t: T, amp: T) -> Vector3<T> {
    Vector3::new(
        t.sin(),
        (lit::<T>(1.3) * t).cos(),
        (lit::<T>(0.7) * t).sin(),
    ) * amp
}

/// The moment and estimate rates of the chosen law variant, with `‖M‖` solved.
fn law<T: Real>(
    s: &Setup<T>,
    state: &RigidBodyState<T>,
    reference: &Reference<T>,
    f: &Flat<T>,
    t: T,
) -> (Vector3<T>, T, Estimates<T, 1>) {
    if s.moving.is_some() {
        let psi_dot = moving_signal(t).1;
        let signals = InertiaSignals {
            psi: [f.psi],
            psi_dot: [psi_dot],
        };
        return match s.law {
            Law::Derived => {
                let out = torque(&s.gains, state, reference, &signals, &f.est);
                (out.command, psi_dot, out.estimate_rate)
            }
            Law::Printed => {
                let terms = tracking_terms(&s.gains, state, reference, &[f.psi], &f.est);
                let command = terms.moment(&[-psi_dot]);
                let k = s.gains.k();
                let sym = |l: Matrix3<T>| l + l.transpose();
                let rate = PerTerm {
                    rigid: sym(terms.lambda0) * (-k.rigid * lit::<T>(0.5)),
                    terms: [sym(-terms.lambda(f.psi, psi_dot)) * (-k.terms[0] * lit::<T>(0.5))],
                };
                (command, psi_dot, rate)
            }
        };
    }
    match s.law {
        Law::Derived => {
            let out = torque_input_dependent(&s.gains, state, reference, &[f.psi], &f.est)
                .expect("feasible");
            (out.output.command, out.psi_dot[0], out.output.estimate_rate)
        }
        Law::Printed => {
            let terms = tracking_terms(&s.gains, state, reference, &[f.psi], &f.est);
            // printed ν = −Σψ̇ᵢÎᵢ(ω − ½s): solve M = base − ‖M‖ α₃
            let dir = -terms.rate_directions[0];
            let m = solve_linear(&terms.base_moment, &dir).expect("feasible");
            let command = terms.base_moment + dir * m;
            let k = s.gains.k();
            let sym = |l: Matrix3<T>| l + l.transpose();
            let rate = PerTerm {
                rigid: sym(terms.lambda0) * (-k.rigid * lit::<T>(0.5)),
                // printed Λ₁ = −(ψΛ₀ + ψ̇(ω − ½s)sᵀ)
                terms: [sym(-terms.lambda(f.psi, m)) * (-k.terms[0] * lit::<T>(0.5))],
            };
            (command, m, rate)
        }
    }
}

struct Deriv<T: Real> {
    omega_body: Vector3<T>,
    omega_ref: Vector3<T>,
    flat: Flat<T>,
}

fn deriv<T: Real>(s: &Setup<T>, t: T, r: &SO3<T>, rr: &SO3<T>, f: &Flat<T>) -> Deriv<T> {
    let (wr, wrd) = reference_rate(t);
    let state = RigidBodyState {
        attitude: *r,
        omega: f.omega,
    };
    let reference = Reference {
        attitude: *rr,
        omega: wr,
        omega_dot: wrd,
    };
    let (m, m_norm, est_rate) = law(s, &state, &reference, f, t);
    let psi_dot = if s.moving.is_some() {
        m_norm
    } else {
        s.tank.psi_rate(m_norm, &[f.psi])[0]
    };
    let i = s.model.inertia(&[f.psi]);
    let i_dot = s.model.rate(&[psi_dot]);
    let w = f.omega;
    let moment = m + disturbance(t, s.disturbance);
    let inertia = Inertia::try_new(i).expect("the model's inertia is positive definite");
    let omega_dot = angular_acceleration_time_varying(&inertia, &i_dot, &w, &moment);
    Deriv {
        omega_body: w,
        omega_ref: wr,
        flat: Flat {
            omega: omega_dot,
            psi: psi_dot,
            est: est_rate,
        },
    }
}

#[derive(Clone, Copy)]
struct State<T: Real> {
    t: T,
    r: SO3<T>,
    rr: SO3<T>,
    flat: Flat<T>,
}

fn step<T: Real>(s: &Setup<T>, x: &State<T>, h: T) -> State<T> {
    let half = lit::<T>(0.5);
    let (c, b) = ([T::zero(), half, half, T::one()], [1.0, 2.0, 2.0, 1.0]);
    let mut ku = [Vector3::zeros(); 4];
    let mut kur = [Vector3::zeros(); 4];
    let mut kf: [Option<Flat<T>>; 4] = [None; 4];
    for i in 0..4 {
        let (u, ur, f) = if i == 0 {
            (Vector3::zeros(), Vector3::zeros(), x.flat)
        } else {
            let a = c[i] * h;
            (
                ku[i - 1] * a,
                kur[i - 1] * a,
                x.flat.axpy(a, kf[i - 1].as_ref().unwrap()),
            )
        };
        let d = deriv(
            s,
            x.t + c[i] * h,
            &(x.r * SO3::exp(&u)),
            &(x.rr * SO3::exp(&ur)),
            &f,
        );
        ku[i] = right_jacobian_inv(&u, &d.omega_body);
        kur[i] = right_jacobian_inv(&ur, &d.omega_ref);
        kf[i] = Some(d.flat);
    }
    let sixth = h / lit::<T>(6.0);
    let mut u = Vector3::zeros();
    let mut ur = Vector3::zeros();
    let mut flat = x.flat;
    for i in 0..4 {
        let w = lit::<T>(b[i]) * sixth;
        u += ku[i] * w;
        ur += kur[i] * w;
        flat = flat.axpy(w, kf[i].as_ref().unwrap());
    }
    if let Some(eps) = &s.clamp {
        flat.est.rigid = clamp_to_ball(&flat.est.rigid, eps.rigid);
        flat.est.terms[0] = clamp_to_ball(&flat.est.terms[0], eps.terms[0]);
    }
    State {
        t: x.t + h,
        r: x.r * SO3::exp(&u),
        rr: x.rr * SO3::exp(&ur),
        flat,
    }
}

struct Sample<T: Real> {
    v: T,
    e_r: T,
    e_omega: T,
    angle: T,
    est: Estimates<T, 1>,
    fuel: T,
}

fn sample<T: Real>(s: &Setup<T>, x: &State<T>) -> Sample<T> {
    let (wr, _) = reference_rate(x.t);
    let e = weighted_error(s.gains.weight(), &x.r, &x.flat.omega, &x.rr, &wr);
    let i = s.model.inertia(&[x.flat.psi]);
    Sample {
        v: lyapunov(&s.gains, &e, &i, &x.flat.est, &s.model.parameters),
        e_r: e.e_r.norm(),
        e_omega: e.e_omega.norm(),
        angle: x.r.angle_to(&x.rr),
        est: x.flat.est,
        fuel: s.tank.mass(&[x.flat.psi]),
    }
}

fn setup<T: Real>(law: Law, adaptation: TrackingAdaptation<T, 1>, disturbance: f64) -> Setup<T> {
    let tank = FuelTank::try_new(
        Matrix3::from_diagonal(&Vector3::new(lit(30.0), lit(35.0), lit(40.0))),
        lit(20.0),
        Vector3::new(lit(0.8), lit(-0.6), lit(0.4)),
        FuelTank::<T, 1>::spherical_shape(lit(0.4)),
        [lit(C1)],
    )
    .unwrap();
    let model = tank.model();
    // K_p = U diag(1, 1.5, 2) Uᵀ: distinct eigenvalues, not axis-aligned.
    let u = SO3::<T>::exp(&Vector3::new(lit(0.3), lit(-0.5), lit(0.2)));
    let d = Matrix3::from_diagonal(&Vector3::new(lit(1.0), lit(1.5), lit(2.0)));
    let kp = u.matrix() * d * u.matrix().transpose();
    let weight = ErrorWeight::try_new((kp + kp.transpose()) * lit::<T>(0.5)).unwrap();
    // σ_min = λ_min(I_dry) (empty tank), σ_max ≥ λ_max(I_dry + m₀α₁) (full tank).
    let bounds = InertiaBounds {
        sigma_min: lit(30.0),
        sigma_max: lit(65.0),
    };
    let k = PerTerm {
        rigid: lit(K0),
        terms: [lit(K1)],
    };
    let gains =
        TrackingGains::with_thesis_b2(weight, lit(B1), lit(D1), bounds, k, adaptation).unwrap();
    let clamp = match adaptation {
        TrackingAdaptation::Projection { epsilon } => Some(epsilon),
        _ => None,
    };
    Setup {
        gains,
        tank,
        moving: None,
        model,
        law,
        disturbance: lit(disturbance),
        clamp,
    }
}

/// `ψ = ρ²`, `ψ̇ = 2ρρ̇` for `ρ(t) = 1 + 0.5 sin(0.7t)` \[m\].
fn moving_signal<T: Real>(t: T) -> (T, T) {
    let w = lit::<T>(0.7);
    let rho = T::one() + lit::<T>(0.5) * (w * t).sin();
    let rho_dot = lit::<T>(0.5) * w * (w * t).cos();
    MovingMass::signal(rho, rho_dot)
}

/// The fuel setup with the fuel replaced by a 5 kg mass moving along (0.6, 0.8, 0):
/// `I₀ = I_dry + m₀α₁` (the tank is then just a fixed mass), `I₁ = m(dᵀd I − d dᵀ)`.
fn setup_moving(law: Law) -> Setup<f64> {
    let mut s = setup::<f64>(law, TrackingAdaptation::Gradient, 0.0);
    let mass = MovingMass {
        mass: 5.0,
        direction: Vector3::new(0.6, 0.8, 0.0),
    };
    s.model = InertiaModel {
        parameters: PerTerm {
            rigid: s.model.parameters.rigid,
            terms: [mass.parameter()],
        },
    };
    s.moving = Some(mass);
    let g = s.gains;
    let k = PerTerm {
        rigid: K0,
        terms: [1.0],
    };
    s.gains = TrackingGains::try_new(
        *g.weight(),
        g.b1(),
        g.d1(),
        g.b2(),
        *g.bounds(),
        k,
        TrackingAdaptation::Gradient,
    )
    .unwrap();
    s
}

fn initial<T: Real>(est: Estimates<T, 1>) -> State<T> {
    State {
        t: T::zero(),
        r: SO3::exp(&Vector3::new(lit(1.2), lit(-0.8), lit(0.6))),
        rr: SO3::identity(),
        flat: Flat {
            omega: Vector3::new(lit(0.1), lit(-0.1), lit(0.2)),
            psi: T::zero(),
            est,
        },
    }
}

fn wrong_estimates<T: Real>() -> Estimates<T, 1> {
    PerTerm {
        rigid: Matrix3::identity() * lit::<T>(45.0),
        terms: [Matrix3::zeros()],
    }
}

#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // t_end / h is a small positive count
fn run<T: Real>(s: &Setup<T>, x0: State<T>, h: f64, t_end: f64) -> (Vec<Sample<T>>, State<T>) {
    let steps = (t_end / h).round() as usize;
    let mut x = x0;
    let mut out = vec![sample(s, &x)];
    for _ in 0..steps {
        x = step(s, &x, lit(h));
        out.push(sample(s, &x));
    }
    (out, x)
}

/// Largest one-step increase of V along the samples.
fn max_increase<T: Real>(trace: &[Sample<T>]) -> T {
    trace
        .windows(2)
        .map(|w| w[1].v - w[0].v)
        .fold(T::zero(), nalgebra::RealField::max)
}

const H: f64 = 0.01;
/// Disturbance amplitude \[N·m\] of the σ-modification test.
const DISTURBANCE: f64 = 5.0;
const C1: f64 = 0.02;
const B1: f64 = 100.0;
const D1: f64 = 200.0;
const K0: f64 = 500.0;
const K1: f64 = 1e-3;
/// Tolerance on a one-step increase of V, relative to V(0): the RK4 local error at
/// h = 0.01 (measured ≤ 1e-10 · V(0) for the derived law).
const V_TOL_F64: f64 = 1e-8;

/// Start exactly on the reference with `Î₀ = I₀`, `Î₁ = 2I₁` and half the
/// fuel budget already used (`ψ₁(0) = 50`), so that the `ψ`, `ψ̇` terms dominate.
fn on_reference(s: &Setup<f64>) -> State<f64> {
    let (wr, _) = reference_rate(0.0);
    let truth = s.model.parameters;
    State {
        t: 0.0,
        r: SO3::identity(),
        rr: SO3::identity(),
        flat: Flat {
            omega: wr,
            psi: 50.0,
            est: PerTerm {
                rigid: truth.rigid,
                terms: [truth.terms[0] * 2.0],
            },
        },
    }
}

/// GIVEN a fuel-depleting spacecraft WHEN the law (3.108), (3.161), (3.116) tracks a
/// smooth reference — from a large error with wrong estimates, from a start on the
/// reference with an error in `Î₁` only, and from a start on the reference with exact
/// estimates — THEN V (3.106) never increases by more than 1e-8·max(V(0), 1 J) per
/// step (RK4 at h = 0.01; measured: no increase at all), from the large error it
/// falls below half of V(0), and with exact estimates it stays at 0 (≤ 1e-10 J).
#[test]
fn given_fuel_depletion_when_tracking_then_lyapunov_is_non_increasing() {
    let s = setup::<f64>(Law::Derived, TrackingAdaptation::Gradient, 0.0);
    let mut exact = on_reference(&s);
    exact.flat.est = s.model.parameters;
    let starts = [
        ("large error", initial(wrong_estimates()), 30.0),
        ("on reference, Î₁ wrong", on_reference(&s), 20.0),
        ("on reference, exact estimates", exact, 20.0),
    ];
    for (label, x0, t_end) in starts {
        let (trace, _) = run(&s, x0, H, t_end);
        let v0 = trace[0].v;
        let inc = max_increase(&trace);
        let v_end = trace.last().unwrap().v;
        println!("{label}: V(0) = {v0:e}, V(end) = {v_end:e}, max one-step increase = {inc:e}");
        assert!(
            inc <= V_TOL_F64 * v0.max(1.0),
            "{label}: V increased by {inc:e} (V0 = {v0})"
        );
        if label == "large error" {
            assert!(v_end < 0.5 * v0);
        }
        if label == "on reference, exact estimates" {
            assert!(trace.iter().all(|x| x.v <= 1e-10), "{label}: V left 0");
        }
    }
}

/// GIVEN a start on the reference with an error in `Î₁` only WHEN (3.114) and
/// (3.116) are used with their printed signs THEN V (3.106) increases along the
/// closed loop (by more than 100× the tolerance the derived law meets on the same
/// run) — the printed signs are misprints.
#[test]
fn given_printed_signs_when_tracking_then_lyapunov_increases() {
    let derived = setup::<f64>(Law::Derived, TrackingAdaptation::Gradient, 0.0);
    let (trace_d, _) = run(&derived, on_reference(&derived), H, 20.0);
    let printed = setup::<f64>(Law::Printed, TrackingAdaptation::Gradient, 0.0);
    let (trace_p, _) = run(&printed, on_reference(&printed), H, 20.0);
    let v0 = trace_p[0].v;
    let (inc_d, inc_p) = (max_increase(&trace_d), max_increase(&trace_p));
    let v_end_p = trace_p.last().unwrap().v;
    println!(
        "on reference: V(0) = {v0:e}; derived max increase {inc_d:e}; printed max increase {inc_p:e}, V(end) {v_end_p:e}"
    );
    assert!(inc_d <= V_TOL_F64 * v0);
    assert!(
        inc_p > 100.0 * V_TOL_F64 * v0,
        "printed signs did not increase V: {inc_p:e}"
    );
    assert!(v_end_p > v0);
}

/// `λ_min` of `Q` (3.124) for the gains of [`setup`].
fn lambda_min_q(s: &Setup<f64>) -> f64 {
    let g = &s.gains;
    let root_s = formation_so3::tracking::s_constant(g.weight()).sqrt();
    let sm = g.bounds().sigma_max;
    let (b1, b2, d1) = (g.b1(), g.b2(), g.d1());
    let q11 = b1 * b2;
    let q22 = d1 - b2 * sm * root_s / 2.0;
    let q12 = -b2 * b2 * sm * root_s / 4.0;
    let m = f64::midpoint(q11, q22);
    m - (((q11 - q22) / 2.0).powi(2) + q12 * q12).sqrt()
}

/// GIVEN the derived law WHEN tracking for 300 s THEN z = (‖e_R‖, ‖e_ω‖) is in L2 with
/// λ_min(Q) ∫‖z‖² ≤ V(0) − V(T) (3.127), and e_R, e_ω → 0: they fall from
/// (1.7, 0.4) to below 1e-2 and 2e-3 over the last 100 s, and R → R_r (angle < 1e-2 rad).
/// The decay is slow (estimates do not converge: no persistent excitation), as the
/// Barbalat argument of Theorem 3.4 gives no rate.
#[test]
fn given_fuel_depletion_when_tracking_then_errors_converge() {
    let s = setup::<f64>(Law::Derived, TrackingAdaptation::Gradient, 0.0);
    let (trace, _) = run(&s, initial(wrong_estimates()), H, 300.0);
    let z2: f64 = trace
        .windows(2)
        .map(|w| {
            0.5 * H
                * (w[0].e_r.powi(2)
                    + w[0].e_omega.powi(2)
                    + w[1].e_r.powi(2)
                    + w[1].e_omega.powi(2))
        })
        .sum();
    let (v0, vt) = (trace[0].v, trace.last().unwrap().v);
    let lq = lambda_min_q(&s);
    println!(
        "L2: lambda_min(Q) ∫‖z‖² = {:e} ≤ V(0) − V(T) = {:e}",
        lq * z2,
        v0 - vt
    );
    assert!(lq > 0.0 && lq * z2 <= v0 - vt);
    assert!(trace[0].e_r > 1.5 && trace[0].e_omega > 0.3);
    let tail = &trace[trace.len() - 10_000..];
    let max_tail = tail.iter().fold((0.0_f64, 0.0_f64, 0.0_f64), |m, x| {
        (m.0.max(x.e_r), m.1.max(x.e_omega), m.2.max(x.angle))
    });
    let end = trace.last().unwrap();
    println!(
        "tail max: e_R {:e}, e_w {:e}, angle {:e}; fuel left {}",
        max_tail.0, max_tail.1, max_tail.2, end.fuel
    );
    assert!(max_tail.0 < 1e-2 && max_tail.1 < 2e-3 && max_tail.2 < 1e-2);
    assert!(end.fuel < 20.0 && end.fuel > 0.0);
}

/// GIVEN the derived law WHEN tracking THEN the estimates stay symmetric (to 1e-12)
/// and inside the bound ‖Îᵢ − Iᵢ‖²_F ≤ 2kᵢV(0) implied by V non-increasing.
#[test]
fn given_fuel_depletion_when_tracking_then_estimates_bounded_and_symmetric() {
    let s = setup::<f64>(Law::Derived, TrackingAdaptation::Gradient, 0.0);
    let (trace, _) = run(&s, initial(wrong_estimates()), H, 30.0);
    let v0 = trace[0].v;
    let k = s.gains.k();
    let truth = s.model.parameters;
    for x in &trace {
        for e in [x.est.rigid, x.est.terms[0]] {
            assert!((e - e.transpose()).amax() < 1e-12);
        }
        assert!((x.est.rigid - truth.rigid).norm_squared() <= 2.0 * k.rigid * v0 * (1.0 + 1e-8));
        assert!(
            (x.est.terms[0] - truth.terms[0]).norm_squared()
                <= 2.0 * k.terms[0] * v0 * (1.0 + 1e-8)
        );
    }
}

/// GIVEN the projection (3.154) with balls that contain the true parameters and an
/// initial estimate on the boundary WHEN tracking THEN ‖Îᵢ‖²_F ≤ εᵢ at every step
/// (to rounding), V is non-increasing (Lemma 3.4) and the errors fall by 100× in 60 s.
#[test]
fn given_projection_when_tracking_then_estimates_stay_in_the_ball() {
    let truth = setup::<f64>(Law::Derived, TrackingAdaptation::Gradient, 0.0)
        .model
        .parameters;
    // Balls 1.2× the true norms, so that the truth is inside (Lemma 3.4).
    let eps = truth.map(|m| 1.44 * m.norm_squared());
    let s = setup::<f64>(
        Law::Derived,
        TrackingAdaptation::Projection { epsilon: eps },
        0.0,
    );
    // Start on the rigid ball's boundary, pointing away from the truth.
    let est = PerTerm {
        rigid: Matrix3::identity() * (eps.rigid / 3.0).sqrt(),
        terms: [Matrix3::zeros()],
    };
    let (trace, _) = run(&s, initial(est), H, 60.0);
    let mut max_ratio = 0.0_f64;
    for x in &trace {
        max_ratio = max_ratio.max(x.est.rigid.norm_squared() / eps.rigid);
        assert!(x.est.rigid.norm_squared() <= eps.rigid * (1.0 + 1e-12));
        assert!(x.est.terms[0].norm_squared() <= eps.terms[0] * (1.0 + 1e-12));
    }
    let v0 = trace[0].v;
    let end = trace.last().unwrap();
    println!(
        "projection: max ‖Î₀‖²/ε = {max_ratio}, end e_R {:e}",
        end.e_r
    );
    assert!(max_increase(&trace) <= V_TOL_F64 * v0);
    assert!(end.e_r < 1e-2 * trace[0].e_r && end.e_omega < 1e-2 * trace[0].e_omega);
}

/// GIVEN a bounded disturbance torque (5 N·m per axis) and an initial estimate
/// `‖Î₀‖_F = 3M₀` far outside the known bound WHEN the switching σ-modification (3.137)
/// adapts THEN the estimate is pulled back below `2M₀` within 10 s and stays there,
/// the estimates stay bounded, and the tracking errors stay bounded (‖e_ω‖ < 0.05
/// rad/s, attitude error < 0.05 rad over the last 30 s of 90 s). The gradient law
/// (3.116) leaves the same estimate above `2M₀` (checked too).
#[test]
fn given_disturbance_when_sigma_modification_then_bounded() {
    let truth = setup::<f64>(Law::Derived, TrackingAdaptation::Gradient, 0.0)
        .model
        .parameters;
    // M₀ᵢ = 1.2‖Iᵢ‖_F ≥ ‖Iᵢ‖_F, as (3.139) requires.
    let m0 = truth.map(|m| 1.2 * m.norm());
    let adaptation = TrackingAdaptation::SigmaModification {
        sigma0: PerTerm::splat(0.5),
        m0,
    };
    let s = setup::<f64>(Law::Derived, adaptation, DISTURBANCE);
    let est = PerTerm {
        rigid: Matrix3::identity() * (3.0 * m0.rigid / 3.0_f64.sqrt()),
        terms: [Matrix3::zeros()],
    };
    let (trace, _) = run(&s, initial(est), H, 90.0);
    let after = &trace[1000..];
    let worst0 = after.iter().map(|x| x.est.rigid.norm()).fold(0.0, f64::max);
    let worst1 = trace
        .iter()
        .map(|x| x.est.terms[0].norm())
        .fold(0.0, f64::max);
    println!(
        "sigma: M0 = {}, max ‖Î₀‖ after 10 s {worst0}, max ‖Î₁‖ {worst1}",
        m0.rigid
    );
    assert!(worst0 < 2.0 * m0.rigid && worst1 < 2.0 * m0.terms[0]);
    for x in &trace[trace.len() - 3000..] {
        assert!(
            x.e_omega < 0.05 && x.angle < 0.05,
            "e_w {} angle {}",
            x.e_omega,
            x.angle
        );
    }
    let g = setup::<f64>(Law::Derived, TrackingAdaptation::Gradient, DISTURBANCE);
    let (trace_g, _) = run(&g, initial(est), H, 10.0);
    let end_g = trace_g.last().unwrap().est.rigid.norm();
    println!("gradient: ‖Î₀‖ after 10 s {end_g}");
    assert!(end_g > 2.0 * m0.rigid);
}

/// GIVEN the same scenario in f32 WHEN tracking for 60 s at h = 0.01 THEN the errors
/// fall by 100× (‖e_R‖ < 1.7e-2, ‖e_ω‖ < 4e-3, as the f64 run) and V never
/// increases by more than 1e-4·V(0) per step (f32 rounding of V ≈ 300 is ≈ 3e-5).
#[test]
fn given_f32_when_tracking_then_converges() {
    let s = setup::<f32>(Law::Derived, TrackingAdaptation::Gradient, 0.0);
    let (trace, _) = run(&s, initial(wrong_estimates()), H, 60.0);
    let v0 = trace[0].v;
    let end = trace.last().unwrap();
    let inc = max_increase(&trace);
    println!(
        "f32: e_R {:e}, e_w {:e}, max inc {inc:e}, V0 {v0}",
        end.e_r, end.e_omega
    );
    assert!(end.e_r < 1e-2 * trace[0].e_r && end.e_omega < 1e-2 * trace[0].e_omega);
    assert!(inc <= 1e-4 * v0);
}

/// GIVEN a mass moving along a line (3.93) with prescribed ρ(t) (İ up to ≈ 5 kg·m²/s)
/// and wrong estimates WHEN the measured-ψ̇ law `torque` (3.108), (3.114), (3.116)
/// tracks THEN V (3.106) never increases by more than 1e-8·V(0) per step, the
/// errors fall by 100× in 60 s; from the reference with an error in Î₁ the printed
/// signs make V grow (by more than 100× the tolerance).
#[test]
fn given_moving_mass_when_tracking_then_lyapunov_non_increasing_and_converges() {
    let mut x0 = initial(wrong_estimates());
    x0.flat.psi = moving_signal(0.0).0;
    let s = setup_moving(Law::Derived);
    let (trace, x_end) = run(&s, x0, H, 60.0);
    let v0 = trace[0].v;
    let inc = max_increase(&trace);
    let end = trace.last().unwrap();
    println!(
        "moving mass: V(0) {v0:e}, max increase {inc:e}, e_R {:e}, e_w {:e}",
        end.e_r, end.e_omega
    );
    assert!(inc <= V_TOL_F64 * v0);
    assert!(end.e_r < 1e-2 * trace[0].e_r && end.e_omega < 1e-2 * trace[0].e_omega);
    // ψ integrated from ψ̇ stays on ρ² (the harness is consistent)
    assert!((x_end.flat.psi - moving_signal(60.0).0).abs() < 1e-8);
    // From the reference with Î₁ = 2I₁: the derived law keeps V non-increasing, the
    // printed signs make it grow.
    let start = |s: &Setup<f64>| {
        let mut x = on_reference(s);
        x.flat.psi = moving_signal(0.0).0;
        x
    };
    let (trace_d, _) = run(&s, start(&s), H, 20.0);
    let p = setup_moving(Law::Printed);
    let (trace_p, _) = run(&p, start(&p), H, 20.0);
    let v0 = trace_p[0].v;
    let (inc_d, inc_p) = (max_increase(&trace_d), max_increase(&trace_p));
    println!(
        "moving mass from the reference: V(0) {v0:e}, derived max increase {inc_d:e}, printed {inc_p:e}"
    );
    assert!(inc_d <= V_TOL_F64 * v0);
    assert!(inc_p > 100.0 * V_TOL_F64 * v0);
}
