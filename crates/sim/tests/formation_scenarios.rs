//! The bundled Chapter 5.2 scenarios as users run them: the shapes of Fig. 5.2 (diamond)
//! and Fig. 5.3 (cube) form on the fast time scale while the centre tracks the reference
//! on the slow one, the fast time scale follows `ε`, and the recording places every
//! agent at its position.
#![allow(clippy::unwrap_used, clippy::panic)] // test helpers

use formation_sim::record::{self, RecordOptions, Recorder};
use formation_sim::runner::Runner;
use formation_sim::sample::RunLog;
use formation_sim::scenario::bundled;
use formation_sim::session::{Exchange, Session};
use formation_sim::{Scenario, Summary};

fn scenario(name: &str) -> Scenario {
    Scenario::from_toml(bundled(name).unwrap_or_else(|| panic!("no bundled {name}"))).unwrap()
}

fn run(scenario: Scenario) -> (Summary, RunLog) {
    let result = Session::new(scenario)
        .unwrap()
        .collect(true)
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    assert_eq!(result.outcome.counts.missed, 0);
    (result.summary, result.log.unwrap())
}

/// The series of the metric `name`: `(t, value)`.
fn series(scenario: &Scenario, log: &RunLog, name: &str) -> Vec<(f64, f64)> {
    let m = scenario.kind().layout().metric(name).unwrap();
    log.network.iter().map(|s| (s.time, s.values[m])).collect()
}

fn at(series: &[(f64, f64)], t: f64) -> f64 {
    series.iter().find(|(s, _)| *s >= t - 1e-9).unwrap().1
}

/// The last time the metric is at or above `fraction` of its start.
fn settling(series: &[(f64, f64)], fraction: f64) -> f64 {
    let start = series[0].1;
    series
        .iter()
        .rev()
        .find(|(_, v)| *v >= start * fraction)
        .map_or(0.0, |(t, _)| *t)
}

fn check_figure(name: &str) {
    let s = scenario(name);
    let (summary, log) = run(s.clone());
    let shape = series(&s, &log, "shape");
    let centre = series(&s, &log, "centre_error");
    let (s0, c0) = (shape[0].1, centre[0].1);
    // The shape forms on the fast time scale (ε = 0.1) ...
    assert!(
        at(&shape, 1.0) < 0.01 * s0,
        "shape at 1 s: {} of {s0}",
        at(&shape, 1.0)
    );
    // ... while the centre has barely started towards the reference,
    assert!(
        at(&centre, 1.0) > 0.5 * c0,
        "centre at 1 s: {} of {c0}",
        at(&centre, 1.0)
    );
    // which it then tracks on the slow time scale (k₃ = k₄ = 0.3).
    assert!(
        at(&centre, 60.0) < 0.01 * c0,
        "centre at 60 s: {}",
        at(&centre, 60.0)
    );
    // At the end the shape is exact and the centre is on the helix but for the lag
    // of the neighbours' velocities held over a step, (k₁/ε) d ‖R̈_r‖ h / (2 m k₄) ≈
    // 3 cm (d ≤ 4 neighbours, ‖R̈_r‖ = 0.1 m/s², m ≈ 1.1 kg).
    let end = |m: &str| summary.metric(m).unwrap().last;
    assert!(
        end("shape") < 1e-3 && end("centre_error") < 0.05,
        "{:?}",
        summary.metrics
    );
    // The summary's checkpoints report the same instants.
    assert_eq!(summary.checkpoints.len(), 2);
}

#[test]
fn fig_5_2_diamond_forms_fast_and_its_centre_tracks_the_reference_slowly() {
    check_figure("fig5_02_diamond6_formation");
}

#[test]
fn fig_5_3_cube_forms_fast_and_its_centre_tracks_the_reference_slowly() {
    check_figure("fig5_03_cube8_formation");
}

#[test]
fn the_shape_settles_in_a_time_proportional_to_epsilon_the_centre_does_not() {
    // GIVEN Fig. 5.2 with ε = 0.05, 0.1, 0.2 and identical constant inertias (1 kg,
    // 0.1 kg/s), WHEN each is run from the same start, THEN the shape settles (to 1 %)
    // in a time proportional to ε and the centre (to 5 %) in a time independent of it.
    // With identical constant masses the relative forces cancel in the centre's
    // acceleration; under the bundled M(r) the fast phase's Coriolis forces, ∝ ‖ṙ‖²
    // ∝ 1/ε², do not, and the centre's path depends on ε. The 1 ms step resolves the
    // fastest shape mode (ε = 0.05) well enough that the held messages leave the centre
    // alone.
    let text = bundled("fig5_02_diamond6_formation").unwrap().replace(
        "inertia = { kind = \"periodic\", mass = 1.0, variation = 0.2, damping = 0.1 }",
        "inertia = { kind = \"constant\", mass = 1.0, damping = 0.1 }",
    );
    let (mut fast, mut slow) = (Vec::new(), Vec::new());
    for eps in [0.05, 0.1, 0.2] {
        let mut s = Scenario::from_toml(
            &text
                .replace("epsilon = 0.1", &format!("epsilon = {eps}"))
                .replace("every = 10", "every = 5")
                .replace("step = 0.005", "step = 0.001"),
        )
        .unwrap();
        s.duration = 25.0;
        let (_, log) = run(s.clone());
        fast.push(settling(&series(&s, &log, "shape"), 0.01) / eps);
        slow.push(settling(&series(&s, &log, "centre_error"), 0.05));
    }
    println!("shape settling time / ε = {fast:?}; centre settling time = {slow:?} s");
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

#[test]
fn the_recording_places_each_agent_at_its_position() {
    let mut s = scenario("fig5_03_cube8_formation");
    s.duration = 0.5;
    let runner = Runner::new(s).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cube.mcap");
    let mut recorder =
        Recorder::for_scenario(&path, runner.scenario(), &RecordOptions::default()).unwrap();
    runner.run(&mut recorder).unwrap();
    recorder.finish().unwrap();
    let log = record::read(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let tf: Vec<serde_json::Value> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == record::TF_TOPIC)
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    assert_eq!(tf.len(), 8 * log.network.len());
    // Agent 5's third sample is the 8 · 2 + 5-th transform (agents interleaved).
    let (m, sample) = (&tf[8 * 2 + 5], &log.agents[5][2]);
    assert_eq!(m["child_frame_id"], "agent_5");
    let t = &m["translation"];
    let got = [&t["x"], &t["y"], &t["z"]].map(|v| v.as_f64().unwrap());
    assert_eq!(got[..], sample.state[..3]);
}

#[test]
fn held_messages_make_the_centre_trail_by_the_predicted_lag() {
    // GIVEN Fig. 5.2 with the neighbours' messages held as sent (zero-order hold,
    // h = 5 ms), THEN the shape still forms but the centre trails the helix by about
    // (k₂/ε²) d ‖Ṙ_r‖ h / (2 m k₄): d = 4 neighbours, ‖Ṙ_r‖ = √1.04 m/s, m ≈ 1.1 kg
    // (the mean of 1 + 0.2 sin²), k₄ = 0.3.
    let text = bundled("fig5_02_diamond6_formation")
        .unwrap()
        .replace("hold = \"first_order\"", "hold = \"zero_order\"");
    let mut s = Scenario::from_toml(&text).unwrap();
    s.duration = 60.0;
    let (summary, _) = run(s);
    let predicted = 100.0 * 4.0 * 1.04_f64.sqrt() * 0.005 / (2.0 * 1.1 * 0.3);
    let lag = summary.metric("centre_error").unwrap().last;
    assert!(
        (0.75..1.25).contains(&(lag / predicted)),
        "lag {lag} m, predicted {predicted} m"
    );
    assert!(summary.metric("shape").unwrap().last < 1e-3);
}
