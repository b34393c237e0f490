//! Every bundled Chapter 3 scenario checks the claim of its thesis figure from its
//! summary.
#![allow(clippy::unwrap_used, clippy::panic, clippy::unnecessary_wraps)] // test helpers

mod sections;

use formation_sim::kinds::disturbance::DisturbanceSpec;
use formation_sim::kinds::tracking::TrackingAdaptationSpec;
use formation_sim::sample::{AgentSample, RunLog};
use formation_sim::scenario::bundled;
use formation_sim::session::{Exchange, Session};
use formation_sim::summary::MetricSummary;
use formation_sim::{Scenario, Summary};
use formation_so3::SO3;
use formation_so3::nalgebra::{Matrix3, Quaternion, Vector3};
use formation_so3::rigid_body::RigidBodyState;
use formation_so3::sync::{
    Adaptation, SmoothRobust, SyncGains, UltimateBound, trace_robust_bound, trace_robust_measure,
};

/// A bundled scenario run to its end in process: the scenario, the summary and every
/// sample.
fn run_all(name: &str) -> (Scenario, Summary, RunLog) {
    let text = bundled(name).unwrap_or_else(|| panic!("no bundled scenario {name}"));
    let scenario = Scenario::from_toml(text).unwrap();
    let result = Session::new(scenario.clone())
        .unwrap()
        .collect(true)
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    assert!(!result.outcome.interrupted);
    assert_eq!(result.outcome.counts.missed, 0);
    assert_eq!(result.outcome.counts.rejected, 0);
    (scenario, result.summary, result.log.unwrap())
}

fn run(name: &str) -> (Scenario, Summary) {
    let (scenario, summary, _) = run_all(name);
    (scenario, summary)
}

/// The summary of the metric `name`.
fn metric(s: &Summary, name: &str) -> MetricSummary {
    *s.metric(name)
        .unwrap_or_else(|| panic!("no metric {name} in {:?}", s.metrics.keys()))
}

/// The largest tail value of the per-axis rate errors `rate_error_x/y/z`.
fn tail_axes(s: &Summary) -> [f64; 3] {
    ["rate_error_x", "rate_error_y", "rate_error_z"].map(|a| metric(s, a).tail_max)
}

/// The largest of [`tail_axes`].
fn tail_component(s: &Summary) -> f64 {
    tail_axes(s).into_iter().fold(0.0, f64::max)
}

fn sync_gains(s: &Scenario) -> SyncGains<f64> {
    let g = sections::RigidBody::of(s).law;
    SyncGains::try_new(g.mu, g.alpha, g.l, Vector3::from(g.omega_d)).unwrap()
}

fn adaptation(s: &Scenario) -> Adaptation<f64> {
    let g = sections::RigidBody::of(s).law;
    Adaptation::try_new(g.adaptation, g.sigma.unwrap_or(0.0)).unwrap()
}

/// The final network state from the summary: states and estimates.
fn final_state(sum: &Summary) -> (Vec<RigidBodyState<f64>>, Vec<Matrix3<f64>>) {
    let states = (0..sum.agents.len())
        .map(|k| {
            let w = |name: &str| sum.final_state(k, name).unwrap();
            RigidBodyState {
                attitude: SO3::from_quaternion(&Quaternion::new(
                    w("q_w"),
                    w("q_x"),
                    w("q_y"),
                    w("q_z"),
                ))
                .unwrap(),
                omega: Vector3::new(w("omega_x"), w("omega_y"), w("omega_z")),
            }
        })
        .collect();
    let estimates = sum
        .agents
        .iter()
        .map(|a| Matrix3::from_row_slice(&a.estimates))
        .collect();
    (states, estimates)
}

#[test]
fn fig3_06_trace_adaptive_complete_graph_synchronizes_within_two_seconds() {
    // GIVEN (3.13)+(3.20) on three agents, complete graph, μ = 5, α = 1
    let (_, s) = run("fig3_06_complete3_trace_adaptive");
    // THEN Ω₃ of every agent is within 0.05 of 1 from t = 3 s on, settled by ≈ 2 s
    assert!(tail_axes(&s)[2] < 0.05, "{:?}", tail_axes(&s));
    assert!(
        s.convergence.rate_time.is_some_and(|t| t <= 2.5),
        "{:?}",
        s.convergence
    );
    // AND the disagreement (3.177) vanishes
    let d = metric(&s, "disagreement");
    assert!(d.last < 1e-4 * d.initial, "{d:?}");
}

fn trace_robust_w(name: &str) -> (f64, f64) {
    let (sc, s) = run(name);
    let (states, estimates) = final_state(&s);
    let sections = sections::RigidBody::of(&sc);
    let inertias: Vec<_> = (0..sc.agent_count())
        .map(|k| sections.inertia(&sc, k))
        .collect();
    let g = &sections.law;
    let graph = sc.graph().unwrap();
    let weight = |k: usize, j: usize| {
        if graph.neighbors(k).iter().any(|l| l.agent as usize == j) {
            1.0
        } else {
            0.0
        }
    };
    let w = trace_robust_measure(
        &states,
        &inertias,
        &estimates,
        weight,
        &sync_gains(&sc),
        &adaptation(&sc),
    );
    let robust = SmoothRobust::try_new(g.delta.unwrap(), g.epsilon.unwrap()).unwrap();
    let bound = trace_robust_bound(&sync_gains(&sc), &adaptation(&sc), &robust, 1.0, 3);
    (w, bound)
}

#[test]
fn fig3_08_and_3_09_robust_trajectories_enter_the_ultimate_set_tighter_for_small_gains() {
    // GIVEN (3.24)+(3.25), 3 agents on a line, ‖δ‖ ≤ 10√3, λ_{K,M} = 1
    let (w8, b8) = trace_robust_w("fig3_08_line3_trace_robust");
    let (w9, b9) = trace_robust_w("fig3_09_line3_trace_robust_tight");
    // THEN the bounds are the thesis's 15/2 and 0.15/2
    assert!(
        (b8 - 7.5).abs() < 1e-12 && (b9 - 0.075).abs() < 1e-12,
        "{b8} {b9}"
    );
    // AND the final state lies in the set (3.178)–(3.180), and ε = σ = 0.01 lands tighter
    assert!(w8 <= b8, "W = {w8} > {b8}");
    assert!(w9 <= b9, "W = {w9} > {b9}");
    assert!(w9 < w8, "{w9} ≥ {w8}");
}

#[test]
fn fig3_11_tree_starts_at_the_thesis_disagreement_and_synchronizes_after_eight_seconds() {
    // GIVEN (3.67)+(3.73) on the 13-agent tree, seeded attitudes reproducing Ψ₂(0)
    let (_, s) = run("fig3_11_tree13_optimal_adaptive");
    let d = metric(&s, "disagreement");
    assert!((d.initial - 23.1443).abs() < 5e-5, "Ψ₂(0) = {}", d.initial);
    assert_eq!((s.counts.agents, s.counts.edges), (13, 12));
    // THEN Ω₃ of every agent within 0.05 of 1 after t = 8 s (and the other axes within 0.05 of 0)
    assert!((s.tail_from - 8.0).abs() < 1e-12);
    assert!(tail_axes(&s)[2] < 0.05, "{:?}", tail_axes(&s));
    assert!(tail_component(&s) < 0.05, "{:?}", tail_axes(&s));
    // AND the disagreement goes to zero while V (3.68) never increases
    assert!(d.last < 0.01 * d.initial, "{d:?}");
    let v = metric(&s, "lyapunov");
    assert!(v.max_increase <= 1e-9, "{}", v.max_increase);
}

#[test]
fn fig3_10b_star_behaves_like_the_tree() {
    let (_, s) = run("fig3_10b_star13_optimal_adaptive");
    assert!(tail_component(&s) < 0.05, "{:?}", tail_axes(&s));
    let d = metric(&s, "disagreement");
    assert!(d.last < 0.01 * d.initial, "{d:?}");
    let v = metric(&s, "lyapunov");
    assert!(v.max_increase <= 1e-9, "{}", v.max_increase);
}

#[test]
fn fig3_13_robust_sign_law_synchronizes_despite_the_sinusoidal_disturbance() {
    // GIVEN (3.77)+(3.78), the tree, δ = 10 sin(t)[1, 1, 1] N·m
    let (sc, s) = run("fig3_13_tree13_robust_sign");
    assert!(matches!(
        sections::RigidBody::of(&sc).disturbance,
        DisturbanceSpec::Sinusoidal { .. }
    ));
    // THEN the network synchronizes anyway
    let d = metric(&s, "disagreement");
    assert!(d.last < 0.01 * d.initial, "{d:?}");
    let r = metric(&s, "rate_error");
    assert!(r.tail_max < 0.1, "{r:?}");
    assert!(r.last < 0.05, "{r:?}");
}

fn smooth_bound(name: &str) -> (Summary, f64, f64) {
    let (sc, s) = run(name);
    let g = sections::RigidBody::of(&sc).law;
    // Line of 6: λ₂ = 2 − 2 cos(π/6); λ_max(J) = 2; Σε = 6ε
    let lambda2 = 2.0 - 2.0 * (std::f64::consts::PI / 6.0).cos();
    let b =
        UltimateBound::try_new(&sync_gains(&sc), lambda2, 2.0, 6.0 * g.epsilon.unwrap()).unwrap();
    let at_end = b.at(sc.duration, metric(&s, "lyapunov").initial);
    (s, at_end, b.limit())
}

#[test]
fn fig3_14_smooth_robust_law_enters_the_bound_tighter_for_small_epsilon() {
    // GIVEN (3.82) on a line of 6, Δ = 20, ε = 1 (a) and ε = 0.1 (b)
    let (a, at_a, lim_a) = smooth_bound("fig3_14a_line6_robust_smooth");
    let (b, at_b, lim_b) = smooth_bound("fig3_14b_line6_robust_smooth_tight");
    // THEN V (3.48) ends below the bound (3.87)/(3.181), which is tighter for (b)
    let (va, vb) = (metric(&a, "lyapunov").last, metric(&b, "lyapunov").last);
    assert!(va <= at_a, "{va} > {at_a}");
    assert!(vb <= at_b, "{vb} > {at_b}");
    assert!(lim_b < lim_a);
    // AND the measured tail is no worse for (b)
    let (ra, rb) = (metric(&a, "rate_error"), metric(&b, "rate_error"));
    assert!(rb.tail_max <= ra.tail_max, "{rb:?} vs {ra:?}");
}

#[test]
fn fig3_3_optimal_norm_reduces_the_disagreement_faster_at_the_start() {
    // GIVEN 4 agents on a line, neighbours ≈ π apart, equal gains
    let (_, opt) = run("fig3_03a_line4_antipodal_optimal");
    let (_, tr) = run("fig3_03b_line4_antipodal_trace");
    // the comparison law is the known-inertia trace law (3.13) with Ĵ = J, whose
    // (3.14) never increases
    assert_eq!(tr.law, "(3.13)");
    let v = metric(&tr, "lyapunov");
    assert!(v.max_increase <= 1e-9, "{}", v.max_increase);
    assert_eq!(
        metric(&opt, "disagreement").initial.to_bits(),
        metric(&tr, "disagreement").initial.to_bits()
    );
    // THEN at 0.25 s and 0.5 s the optimal-norm law (3.47) has reduced the same
    // disagreement further than the trace law
    for (o, t) in opt.checkpoints.iter().zip(&tr.checkpoints).take(2) {
        assert!(o.time <= 0.5 + 1e-9);
        let (a, b) = (o.values["disagreement"], t.values["disagreement"]);
        assert!(a < b, "t = {}: {a} ≥ {b}", o.time);
    }
}

/// The word `name` of a sample of `scenario`'s kind.
fn word(scenario: &Scenario, x: &AgentSample, name: &str) -> f64 {
    scenario.kind().layout().word(name).unwrap().of(x).unwrap()
}

/// The tracking metrics' `e_R` (3.104): `‖e_R‖` and the largest tail value per axis.
fn attitude_error(s: &Summary) -> (MetricSummary, [f64; 3]) {
    let axes =
        ["attitude_error_x", "attitude_error_y", "attitude_error_z"].map(|a| metric(s, a).tail_max);
    (metric(s, "attitude_error"), axes)
}

#[test]
fn tracking_3_108_with_fuel_depletion_converges_with_bounded_projected_estimates() {
    // GIVEN one fuel-depleting spacecraft, a smooth reference and the projection (3.154)
    let (sc, s, log) = run_all("tracking_fuel_depletion");
    let sections = sections::Tracking::of(&sc);
    let TrackingAdaptationSpec::Projection { epsilon } = sections.law().adaptation else {
        panic!("not the projection");
    };
    assert_eq!(s.kind, "time_varying_inertia");
    assert_eq!(s.law, "(3.108)+(3.161)");
    // THEN e_R (through Ψ, (3.100)) and e_ω (3.104) fall by orders of magnitude and are
    // small over the tail
    let (psi, rate) = (metric(&s, "disagreement"), metric(&s, "rate_error"));
    assert!(psi.initial > 0.5, "{psi:?}");
    assert!(psi.tail_max < 1e-3 * psi.initial, "{psi:?}");
    assert!(rate.tail_max < 2e-2 * rate.initial, "{rate:?}");
    assert!(
        rate.last < 1e-2 * rate.initial && psi.last < 1e-4 * psi.initial,
        "{rate:?} {psi:?}"
    );
    // AND the tail's per-axis rate errors are the components of e_ω (3.100) against the
    // reference, not of ω against a constant Ω_d: each is at most ‖e_ω‖ (ω itself
    // follows ω_r, whose components reach 0.1 rad/s and more over the tail)
    assert!(
        tail_component(&s) <= rate.tail_max * (1.0 + 1e-12),
        "{:?} vs {rate:?}",
        tail_axes(&s)
    );
    assert!(tail_component(&s) < 1e-2, "{:?}", tail_axes(&s));
    // AND e_R (3.104) against R_r(t) falls by orders of magnitude too
    let (e, axes) = attitude_error(&s);
    assert!(e.initial > 0.5, "{e:?}");
    assert!(
        e.tail_max < 2e-2 * e.initial && e.last <= e.tail_max,
        "{e:?}"
    );
    assert!(
        axes.iter().all(|&x| x <= e.tail_max * (1.0 + 1e-12)),
        "{axes:?} vs {e:?}"
    );
    // AND V (3.106) never increases (RK4 at h = 0.01; tolerance 1e-8·V(0))
    let v = metric(&s, "lyapunov");
    assert!(
        v.max_increase <= 1e-8 * v.initial,
        "{} (V(0) = {})",
        v.max_increase,
        v.initial
    );
    // AND every sampled estimate stays in its projection ball, ‖Îᵢ‖²_F ≤ εᵢ, and fuel
    // was spent (ψ₁ grows)
    let series = &log.agents[0];
    for x in series {
        let (i0, i1) = tracking_estimates(x);
        assert!(
            i0.norm_squared() <= epsilon[0] * (1.0 + 1e-12),
            "t = {}",
            x.time
        );
        assert!(
            i1.norm_squared() <= epsilon[1] * (1.0 + 1e-12),
            "t = {}",
            x.time
        );
        assert!(x.estimates.iter().all(|w| w.is_finite()));
    }
    let (first, last) = (&series[0], series.last().unwrap());
    assert!(
        word(&sc, last, "psi_1") > word(&sc, first, "psi_1"),
        "ψ₁ did not grow"
    );
}

/// A bundled tracking scenario's run, summary and true inertia parameters `(I₀, I₁)`.
fn tracking_run(name: &str) -> (Scenario, RunLog, Summary, (Matrix3<f64>, Matrix3<f64>)) {
    let (sc, s, log) = run_all(name);
    let sections = sections::Tracking::of(&sc);
    let t = sections.agents().fuel_tank.as_ref().unwrap();
    let tank = formation_so3::tracking::FuelTank::<f64, 1>::try_new(
        Matrix3::from_diagonal(&Vector3::from(t.dry_inertia)),
        t.initial_mass,
        Vector3::from(t.tank_position),
        formation_so3::tracking::FuelTank::<f64, 1>::spherical_shape(t.tank_radius),
        [t.depletion],
    )
    .unwrap();
    let truth = tank.model().parameters;
    (sc, log, s, (truth.rigid, truth.terms[0]))
}

/// `(Î₀, Î₁)` of one sample of the tracking law.
fn tracking_estimates(x: &AgentSample) -> (Matrix3<f64>, Matrix3<f64>) {
    (
        Matrix3::from_row_slice(&x.estimates[..9]),
        Matrix3::from_row_slice(&x.estimates[9..18]),
    )
}

/// e_R and e_ω fall by orders of magnitude and V (3.106) never increases.
fn assert_tracks(s: &Summary) {
    let (e, _) = attitude_error(s);
    assert!(e.initial > 0.5, "{e:?}");
    assert!(e.tail_max < 5e-2 * e.initial, "{e:?}");
    let rate = metric(s, "rate_error");
    assert!(rate.tail_max < 5e-2 * rate.initial, "{rate:?}");
    let v = metric(s, "lyapunov");
    assert!(
        v.max_increase <= 1e-8 * v.initial,
        "{} (V(0) = {})",
        v.max_increase,
        v.initial
    );
}

#[test]
fn tracking_3_108_with_the_gradient_law_converges_with_estimates_in_the_lyapunov_ball() {
    // GIVEN the tracking law with the plain gradient adaptation (3.116), started with
    // an inertia estimate far from the truth
    let (sc, log, s, (i0, i1)) = tracking_run("tracking_fuel_depletion_gradient");
    let sections = sections::Tracking::of(&sc);
    let spec = sections.law();
    assert_eq!(spec.adaptation, TrackingAdaptationSpec::Gradient);
    // THEN e_R, e_ω → 0 and V (3.106) never increases (Theorem 3.4)
    assert_tracks(&s);
    // AND so every estimate stays in ‖Îᵢ − Iᵢ‖²_F ≤ 2kᵢV(0)
    let v0 = metric(&s, "lyapunov").initial;
    let series = &log.agents[0];
    for x in series {
        let (e0, e1) = tracking_estimates(x);
        assert!(
            (e0 - i0).norm_squared() <= 2.0 * spec.k[0] * v0,
            "t = {}",
            x.time
        );
        assert!(
            (e1 - i1).norm_squared() <= 2.0 * spec.k[1] * v0,
            "t = {}",
            x.time
        );
    }
    // AND the estimate, started outside the ball ‖Î₀‖_F ≤ 1.2‖I₀‖_F, is left outside it
    // (no drift correction: compare the σ-modification's scenario)
    let last = tracking_estimates(series.last().unwrap()).0;
    assert!(last.norm() > 1.2 * i0.norm(), "‖Î₀‖_F = {}", last.norm());
}

#[test]
fn tracking_3_108_with_switching_sigma_pulls_the_estimate_into_its_ball() {
    // GIVEN the tracking law with the switching σ-modification (3.137), M₀ᵢ ≥ ‖Iᵢ‖_F,
    // started with Î₀ outside its ball ‖Î₀‖_F ≤ M₀₀
    let (sc, log, s, (i0, i1)) = tracking_run("tracking_fuel_depletion_sigma");
    let sections = sections::Tracking::of(&sc);
    let TrackingAdaptationSpec::Sigma { m0, .. } = sections.law().adaptation else {
        panic!("not the σ-modification");
    };
    let series = &log.agents[0];
    let first = tracking_estimates(&series[0]);
    let last = tracking_estimates(series.last().unwrap());
    assert!(i0.norm() <= m0[0] && i1.norm() <= m0[1]);
    assert!(first.0.norm() > m0[0] && first.1.norm() < m0[1]);
    // THEN e_R, e_ω → 0 and V (3.106) never increases (Theorem 3.6, (3.139))
    assert_tracks(&s);
    // AND the σ term has pulled Î₀ into its ball, Î₁ never left its own (Remark 3.9),
    // and every estimate stayed finite and symmetric
    assert!(
        last.0.norm() <= m0[0],
        "‖Î₀‖_F = {} > M₀₀ = {}",
        last.0.norm(),
        m0[0]
    );
    for x in series {
        let (e0, e1) = tracking_estimates(x);
        assert!(e1.norm() <= m0[1], "t = {}", x.time);
        assert!(e0.iter().all(|w| w.is_finite()), "t = {}", x.time);
        assert!(
            (e0 - e0.transpose()).norm() <= 1e-9 * e0.norm(),
            "t = {}",
            x.time
        );
    }
    // AND the plain gradient law (3.116) from the same start leaves Î₀ outside it
    let (_, gradient, _, _) = tracking_run("tracking_fuel_depletion_gradient");
    assert_eq!(
        tracking_estimates(&gradient.agents[0][0]),
        first,
        "different starts"
    );
    let g_last = tracking_estimates(gradient.agents[0].last().unwrap()).0;
    assert!(g_last.norm() > m0[0], "‖Î₀‖_F = {}", g_last.norm());
}

#[test]
fn tracking_3_108_with_a_moving_mass_converges_while_the_inertia_varies() {
    // GIVEN the tracking law (3.108) on a spacecraft with a mass sliding on a line (3.93)
    let (sc, s, log) = run_all("tracking_moving_mass");
    let sections = sections::Tracking::of(&sc);
    let m = sections.agents().moving_mass.clone().unwrap();
    assert!(sections.agents().fuel_tank.is_none());
    let spec = sections.law();
    // the plant's ψ̇₁ = 2ρρ̇ does not depend on the moment: (3.108) without (3.161)
    assert_eq!(s.law, "(3.108)");
    // THEN e_R, e_ω → 0 and V (3.106) never increases
    assert_tracks(&s);
    // AND the measured signal is ψ₁ = ρ(t)², which swept most of [0.25, 2.25] m²: the
    // inertia really varied, by ψ₁ m (dᵀd I − d dᵀ)
    let rho = |t: f64| m.offset + m.amplitude * (m.frequency * t + m.phase).sin();
    let series = &log.agents[0];
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for x in series {
        let psi = word(&sc, x, "psi_1");
        let r = rho(x.time);
        assert!((psi - r * r).abs() < 1e-8, "t = {}: ψ₁ = {psi}", x.time);
        (lo, hi) = (lo.min(psi), hi.max(psi));
    }
    assert!(lo < 0.3 && hi > 2.2, "ψ₁ in [{lo}, {hi}]");
    // the run starts from I(0) = I₀ + ρ(0)² I₁, ρ(0) = offset
    let psi0 = word(&sc, &series[0], "psi_1");
    assert!((psi0 - m.offset * m.offset).abs() < 1e-12, "ψ₁(0) = {psi0}");
    // AND the estimates stay in ‖Îᵢ − Iᵢ‖²_F ≤ 2kᵢV(0) around the truth
    let i0 = Matrix3::from_diagonal(&Vector3::from(m.rigid_inertia));
    let i1 = formation_so3::tracking::MovingMass {
        mass: m.mass,
        direction: Vector3::from(m.direction),
    }
    .parameter();
    let v0 = metric(&s, "lyapunov").initial;
    for x in series {
        let (e0, e1) = tracking_estimates(x);
        assert!((e0 - i0).norm_squared() <= 2.0 * spec.k[0] * v0);
        assert!((e1 - i1).norm_squared() <= 2.0 * spec.k[1] * v0);
    }
}
