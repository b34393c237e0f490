//! Chapter 5.2–5.3: two-time-scale formation control of Lagrangian agents.

// Helpers outside `#[test]` functions set the scenarios up; a failure is a test failure.
#![allow(clippy::unwrap_used)]

use formation_consensus::formation::balanced::{BalancedFormation, BalancedGains};
use formation_consensus::formation::centre::{CentreFormation, CentreGains};
use formation_consensus::formation::energy::{BalancedEnergy, CentreEnergy};
use formation_consensus::formation::lagrangian::{
    ConstantInertia, InertiaModel, LagrangianAgent, LagrangianState, PeriodicInertia,
};
use formation_consensus::formation::{FormationError, Reference};
use formation_consensus::graph::Graph;
use formation_law::integrator::rk4;
use formation_law::{AgentLaw, Certificate, Neighbor, Plant, Real};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The reference of the formation's centre chosen for Fig. 5.2–5.3 (the thesis does not
/// give it): a slow helix `R_r(t) = (15 + 10 cos 0.1t, 15 + 10 sin 0.1t, 0.2t)` [m].
fn helix<T: Real>(t: T) -> Reference<T> {
    let w = T::lit(0.1);
    let (s, c) = (w * t).sin_cos();
    let ten = T::lit(10.0);
    Reference {
        position: Vector3::new(
            T::lit(15.0) + ten * c,
            T::lit(15.0) + ten * s,
            T::lit(0.2) * t,
        ),
        velocity: Vector3::new(-ten * w * s, ten * w * c, T::lit(0.2)),
        acceleration: Vector3::new(-ten * w * w * c, -ten * w * w * s, T::zero()),
    }
}

/// Offsets of Fig. 5.2 (columns = agents).
const DIAMOND: [[f64; 3]; 6] = [
    [1.0, 1.0, 3.0],
    [5.0, 1.0, 3.0],
    [5.0, 5.0, 3.0],
    [1.0, 5.0, 3.0],
    [3.0, 3.0, -2.0],
    [3.0, 3.0, 8.0],
];

/// Offsets of Fig. 5.3.
const CUBE: [[f64; 3]; 8] = [
    [1.0, 1.0, 3.0],
    [5.0, 1.0, 3.0],
    [5.0, 5.0, 3.0],
    [1.0, 5.0, 3.0],
    [5.0, 1.0, 7.0],
    [5.0, 5.0, 7.0],
    [1.0, 5.0, 7.0],
    [1.0, 1.0, 7.0],
];

/// One sample of a run: time, the shape error `maxᵢⱼ ‖xᵢ − xⱼ‖` over the edges, the
/// centre error `‖x̄ − R_r‖` (`xᵢ = rᵢ − dᵢ`) and a certificate's Lyapunov value.
#[derive(Clone, Copy, Debug)]
struct Sample<T> {
    t: T,
    shape: T,
    centre: T,
    lyapunov: T,
}

/// Runs `A` agents `plant` under `laws` on `graph` by RK4 on the whole network (one
/// exchange per stage), sampling every `every` steps with `certificate`.
#[allow(clippy::too_many_arguments)]
fn run<T, const A: usize, P, L, C, R>(
    plant: &P,
    laws: &[L; A],
    graph: &Graph,
    x0: [LagrangianState<T>; A],
    reference: R,
    h: T,
    steps: usize,
    every: usize,
    certificate: impl Fn(T) -> C,
) -> Vec<Sample<T>>
where
    T: Real,
    P: Plant<T, State = LagrangianState<T>, Input = Vector3<T>>,
    L: AgentLaw<
            T,
            State = LagrangianState<T>,
            Input = Reference<T>,
            Estimate = (),
            Message = LagrangianState<T>,
            Command = Vector3<T>,
        > + Offset<T>,
    C: Certificate<T, Agent = (LagrangianState<T>, Vector3<T>)>,
    R: Fn(T) -> Reference<T>,
{
    let mut x = x0;
    let mut out = Vec::new();
    for k in 0..=steps {
        #[allow(clippy::cast_precision_loss)]
        let t = T::lit(k as f64) * h;
        if k % every == 0 {
            let agents: Vec<_> = (0..A).map(|i| (x[i], *laws[i].offset_of())).collect();
            let formation: Vec<Vector3<T>> = agents.iter().map(|((r, _), d)| r - d).collect();
            let mut shape = T::zero();
            for (i, j, _) in graph.edges() {
                shape = shape.max((formation[i as usize] - formation[j as usize]).norm());
            }
            #[allow(clippy::cast_precision_loss)]
            let mean = formation.iter().fold(Vector3::zeros(), |s, x| s + x) / T::lit(A as f64);
            let cert = certificate(t);
            let mut sums = C::Sums::default();
            for (i, agent) in agents.iter().enumerate() {
                cert.accumulate(
                    &mut sums,
                    agent,
                    graph
                        .neighbors(i)
                        .iter()
                        .map(|l| (T::lit(l.weight), &agents[l.agent as usize])),
                );
            }
            out.push(Sample {
                t,
                shape,
                centre: (mean - reference(t).position).norm(),
                lyapunov: cert.figures(&sums).lyapunov,
            });
        }
        if k == steps {
            break;
        }
        x = rk4(&x, t, h, |t, x: &[LagrangianState<T>; A]| {
            let messages: [LagrangianState<T>; A] =
                core::array::from_fn(|i| laws[i].broadcast(&x[i], &()));
            let input = reference(t);
            core::array::from_fn(|i| {
                let heard: Vec<_> = graph
                    .neighbors(i)
                    .iter()
                    .map(|l| Neighbor {
                        weight: T::lit(l.weight),
                        message: messages[l.agent as usize],
                    })
                    .collect();
                let f = laws[i].output(t, &x[i], &input, &(), &heard).command;
                plant.derivative(t, &x[i], &f)
            })
        });
    }
    out
}

/// The agent's formation offset, for the observer.
trait Offset<T: Real> {
    fn offset_of(&self) -> &Vector3<T>;
}
impl<T: Real, I: InertiaModel<T>> Offset<T> for BalancedFormation<T, I> {
    fn offset_of(&self) -> &Vector3<T> {
        self.offset()
    }
}
impl<T: Real, I: InertiaModel<T>> Offset<T> for CentreFormation<T, I> {
    fn offset_of(&self) -> &Vector3<T> {
        self.offset()
    }
}

fn uniform_start<T: Real, const A: usize>(seed: u64) -> [LagrangianState<T>; A] {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    core::array::from_fn(|_| {
        (
            Vector3::from_fn(|_, _| T::lit(rng.random_range(0.0..30.0))),
            Vector3::zeros(),
        )
    })
}

/// The first sample time at which `f` drops below `fraction` of its start (and stays).
fn settling<T: Real>(samples: &[Sample<T>], f: impl Fn(&Sample<T>) -> T, fraction: T) -> T {
    let start = f(&samples[0]);
    let mut last = samples[0].t;
    for s in samples.iter().rev() {
        if f(s) >= start * fraction {
            last = s.t;
            break;
        }
    }
    last
}

fn balanced_laws<const A: usize>(
    gains: BalancedGains<f64>,
    model: PeriodicInertia<f64>,
    offsets: &[[f64; 3]; A],
) -> [BalancedFormation<f64, PeriodicInertia<f64>>; A] {
    core::array::from_fn(|i| {
        BalancedFormation::try_new(gains, model, Vector3::from(offsets[i])).unwrap()
    })
}

fn thesis_gains(epsilon: f64) -> BalancedGains<f64> {
    BalancedGains::try_new(1.0, 1.0, 0.3, 0.3, epsilon).unwrap()
}

/// The agents of Fig. 5.2–5.3: the example inertia `M(r) = diag(1 + 0.2 sin² r_y, …)`
/// kg with damping 0.1 kg/s (the thesis does not give one).
fn thesis_model() -> PeriodicInertia<f64> {
    PeriodicInertia::try_new(1.0, 0.2, 0.1).unwrap()
}

fn check_figure<const A: usize>(graph: &Graph, offsets: &[[f64; 3]; A], seed: u64) {
    let model = thesis_model();
    let laws = balanced_laws(thesis_gains(0.1), model, offsets);
    let plant = LagrangianAgent { model };
    let samples = run(
        &plant,
        &laws,
        graph,
        uniform_start::<f64, A>(seed),
        helix,
        0.002,
        40_000,
        50,
        |_| BalancedEnergy {
            gains: thesis_gains(0.1),
            model,
            target: Vector3::zeros(),
        },
    );
    let at = |t: f64| samples.iter().find(|s| s.t >= t - 1e-9).unwrap();
    let (s0, c0) = (samples[0].shape, samples[0].centre);
    // The shape forms on the fast time scale (ε = 0.1 s) ...
    assert!(
        at(1.0).shape < 0.01 * s0,
        "shape at 1 s: {} of {s0}",
        at(1.0).shape
    );
    // ... while the centre has barely started towards the reference,
    assert!(
        at(1.0).centre > 0.5 * c0,
        "centre at 1 s: {} of {c0}",
        at(1.0).centre
    );
    // which it tracks on the slow one (k₃ = k₄ = 0.3: e^{−0.15 t}).
    assert!(
        at(60.0).centre < 0.01 * c0,
        "centre at 60 s: {} of {c0}",
        at(60.0).centre
    );
    let end = samples.last().unwrap();
    assert!(end.shape < 1e-3 && end.centre < 1e-3, "end: {end:?}");
    // The agents hold the offsets: each rᵢ − dᵢ is on the reference.
}

#[test]
fn fig_5_2_diamond_shape_forms_fast_and_centre_tracks_slowly() {
    check_figure(&Graph::diamond(), &DIAMOND, 52);
}

#[test]
fn fig_5_3_cube_shape_forms_fast_and_centre_tracks_slowly() {
    check_figure(&Graph::cube(), &CUBE, 53);
}

#[test]
fn the_fast_time_scale_follows_epsilon_and_the_slow_one_does_not() {
    // GIVEN the diamond under (5.76) with ε = 0.05, 0.1, 0.2, WHEN the same start is
    // run, THEN the shape settles in a time proportional to ε and the centre in a time
    // independent of it.
    let model = thesis_model();
    let plant = LagrangianAgent { model };
    let mut fast = Vec::new();
    let mut slow = Vec::new();
    for eps in [0.05, 0.1, 0.2] {
        let laws = balanced_laws(thesis_gains(eps), model, &DIAMOND);
        let samples = run(
            &plant,
            &laws,
            &Graph::diamond(),
            uniform_start::<f64, 6>(9),
            helix,
            0.002,
            25_000,
            5,
            |_| BalancedEnergy {
                gains: thesis_gains(eps),
                model,
                target: Vector3::zeros(),
            },
        );
        fast.push(settling(&samples, |s| s.shape, 0.01) / eps);
        slow.push(settling(&samples, |s| s.centre, 0.05));
    }
    println!("shape settling time / ε = {fast:?} s; centre settling time = {slow:?} s");
    let spread = |v: &[f64]| {
        v.iter().copied().fold(f64::MIN, f64::max) / v.iter().copied().fold(f64::MAX, f64::min)
    };
    assert!(spread(&fast) < 1.25, "t_fast/ε varies: {fast:?}");
    assert!(spread(&slow) < 1.1, "t_slow varies with ε: {slow:?}");
    assert!(
        fast[1] * 0.1 < 0.05 * slow[1],
        "no separation: {fast:?} {slow:?}"
    );
}

macro_rules! balanced_energy {
    ($name:ident, $t:ty) => {
        #[test]
        fn $name() {
            // (5.76) regulating to a point, constant inertia with damping: V never rises.
            let model = ConstantInertia::<$t>::try_new(1.5, 0.2).unwrap();
            let gains = BalancedGains::<$t>::try_new(1.0, 1.0, 0.3, 0.3, 0.1).unwrap();
            let laws: [_; 6] = core::array::from_fn(|i| {
                BalancedFormation::try_new(gains, model, DIAMOND[i].map(<$t as Real>::lit).into())
                    .unwrap()
            });
            let target = Vector3::new(3.0, 2.0, 1.0);
            let fixed = move |_t: $t| Reference {
                position: target,
                ..Reference::default()
            };
            let samples = run(
                &LagrangianAgent { model },
                &laws,
                &Graph::diamond(),
                uniform_start::<$t, 6>(4),
                fixed,
                0.002,
                5000,
                5,
                |_| BalancedEnergy {
                    gains,
                    model,
                    target,
                },
            );
            let floor = samples[0].lyapunov * <$t>::EPSILON * 100.0;
            for w in samples.windows(2) {
                assert!(
                    w[1].lyapunov <= w[0].lyapunov * (1.0 + 1e-5) + floor,
                    "V rose at t = {}: {} → {}",
                    w[1].t,
                    w[0].lyapunov,
                    w[1].lyapunov
                );
            }
            assert!(samples.last().unwrap().lyapunov < samples[0].lyapunov * 0.2);
        }
    };
}
balanced_energy!(balanced_law_energy_never_increases_f64, f64);
balanced_energy!(balanced_law_energy_never_increases_f32, f32);

macro_rules! centre_energy {
    ($name:ident, $t:ty) => {
        #[test]
        fn $name() {
            // (5.65) on the complete graph of six identical damped agents tracking the
            // helix: the split Lyapunov function never rises and the formation is made.
            let (m, c) = (2.0, 0.4);
            let model = ConstantInertia::<$t>::try_new(m, c).unwrap();
            let gains = CentreGains::<$t>::try_new(0.5, 1.0, 1.0, 2.0, 0.1).unwrap();
            // Offsets about the centre: the diamond's less its mean (3, 3, 3).
            let laws: [_; 6] = core::array::from_fn(|i| {
                let d = DIAMOND[i].map(|v| <$t as Real>::lit(v - 3.0));
                CentreFormation::try_new(gains, model, d.into()).unwrap()
            });
            let samples = run(
                &LagrangianAgent { model },
                &laws,
                &Graph::complete(6),
                uniform_start::<$t, 6>(5),
                helix::<$t>,
                0.002,
                15_000,
                5,
                |t| CentreEnergy {
                    gains,
                    damping_rate: c / m,
                    reference: helix(t),
                },
            );
            // Rounding floor: a few ulps of the initial value.
            let floor = samples[0].lyapunov * <$t>::EPSILON * 100.0;
            for w in samples.windows(2) {
                assert!(
                    w[1].lyapunov <= w[0].lyapunov * (1.0 + 1e-4) + floor,
                    "V rose at t = {}: {} → {}",
                    w[1].t,
                    w[0].lyapunov,
                    w[1].lyapunov
                );
            }
            let end = samples.last().unwrap();
            assert!(end.shape < 1e-2 && end.centre < 1e-2, "{end:?}");
        }
    };
}
centre_energy!(centre_law_lyapunov_function_never_increases_f64, f64);
centre_energy!(centre_law_lyapunov_function_never_increases_f32, f32);

#[test]
fn centre_law_for_two_agents_is_the_printed_5_43() {
    // f₁ = C₁Ṙ_r + M₁(R̈_r + f_r1(e_R) + f_r2(ė_R) + ε⁻²f_e1(e_E) + ε⁻¹f_e2(ė_E)),
    // f₂ = C₂Ṙ_r + M₂(R̈_r + f_r1 + f_r2 − ε⁻²f_e1 − ε⁻¹f_e2), E = (r₁ − r₂)/2.
    let model = PeriodicInertia::try_new(1.0, 0.4, 0.3).unwrap();
    let gains = CentreGains::try_new(0.7, 1.1, 2.0, 3.0, 0.2).unwrap();
    let half = Vector3::new(1.0, -0.5, 0.25);
    let laws = [
        CentreFormation::try_new(gains, model, half).unwrap(),
        CentreFormation::try_new(gains, model, -half).unwrap(),
    ];
    let x = [
        (Vector3::new(0.3, 2.0, -1.0), Vector3::new(0.1, 0.4, -0.2)),
        (Vector3::new(-1.2, 0.5, 0.7), Vector3::new(-0.3, 0.2, 0.6)),
    ];
    let reference = helix(3.0);
    let (rc, vc) = ((x[0].0 + x[1].0) / 2.0, (x[0].1 + x[1].1) / 2.0);
    let (e, ed) = ((x[0].0 - x[1].0) / 2.0 - half, (x[0].1 - x[1].1) / 2.0);
    let slow =
        reference.acceleration - (rc - reference.position) * 0.7 - (vc - reference.velocity) * 1.1;
    let fast = -e * (2.0 / 0.04) - ed * (3.0 / 0.2);
    for (i, sign) in [(0, 1.0), (1, -1.0)] {
        let (r, v) = x[i];
        let printed =
            model.coriolis(&r, &v) * reference.velocity + model.mass(&r) * (slow + fast * sign);
        let heard = [Neighbor {
            weight: 1.0,
            message: x[1 - i],
        }];
        let f = laws[i].output(3.0, &x[i], &reference, &(), &heard).command;
        assert!(
            (f - printed).norm() < 1e-12 * printed.norm(),
            "agent {i}: {f} vs {printed}"
        );
    }
}

#[test]
fn bad_formation_gains_are_refused_with_their_name() {
    let e = BalancedGains::try_new(1.0, 1.0, 0.3, 0.3, 0.0).unwrap_err();
    assert_eq!(
        e,
        FormationError::NotPositive {
            name: "epsilon",
            value: 0.0
        }
    );
    assert!(e.to_string().starts_with("epsilon = 0"));
    assert!(CentreGains::try_new(f64::NAN, 1.0, 1.0, 1.0, 0.1).is_err());
    let model = ConstantInertia::try_new(1.0, 0.0).unwrap();
    assert!(
        BalancedFormation::try_new(thesis_gains(0.1), model, Vector3::new(f64::NAN, 0.0, 0.0))
            .is_err()
    );
}
