//! The bundled motion-camouflage scenarios (Section 4.6) check the claims of their
//! thesis figures, run as users run them (the scenario file through a session); bad
//! parameters are refused naming their key.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss
)] // test helpers

mod seeking_support;

use formation_sim::session::{Exchange, Session};
use formation_sim::{Scenario, Summary};
use seeking_support::{mean, metric, run, run_text, text};

/// The first instant of `captured`, the times, the distance and index series.
fn capture(
    name: &str,
    text_override: Option<&str>,
) -> (Option<usize>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let (summary, log, layout) = match text_override {
        Some(t) => run_text(t),
        None => run(name),
    };
    ends_at_capture(&summary, log.network.last().map_or(0.0, |n| n.time));
    let captured = metric(&log, &layout, "captured");
    let times: Vec<f64> = log.network.iter().map(|n| n.time).collect();
    let at = captured.iter().position(|c| *c > 0.5);
    (
        at,
        times,
        metric(&log, &layout, "distance"),
        metric(&log, &layout, "index"),
    )
}

/// The run ended at capture: the event in the summary, the last instant one step after
/// it (the step the pair agreed on), well before the scenario's duration, not
/// interrupted.
fn ends_at_capture(summary: &Summary, last: f64) {
    let ended = summary
        .ended
        .as_ref()
        .unwrap_or_else(|| panic!("not ended at capture: {summary:?}"));
    assert_eq!(ended.kind, "captured");
    assert_eq!(ended.agent, 0);
    assert!(ended.detail.contains("capture radius"), "{}", ended.detail);
    assert!(!summary.interrupted);
    assert!(
        (last - (ended.time + summary.step)).abs() < 1e-9,
        "last instant {last} s, captured at {} s",
        ended.time
    );
    assert!(last < summary.duration - 1.0, "{last} s");
    #[allow(clippy::cast_precision_loss)]
    let steps = summary.counts.steps as f64;
    assert!((steps * summary.step - last).abs() < 1e-9);
}

#[test]
fn fig4_19_seeking_on_the_index_captures_with_the_distance_falling_monotonically() {
    // GIVEN the planar chaser seeking on I with its heading dither, the evader turning
    // at sin(0.001 t), unknown to it
    let (at, t, distance, index) = capture("fig4_19_camouflage_seeking", None);
    // THEN it captures, near the thesis's 900 s, and the run ends there
    let at = at.expect("captured");
    assert!((600.0..=900.0).contains(&t[at]), "captured at {} s", t[at]);
    assert_eq!(at, t.len() - 1, "instants after the capture");
    assert!(distance[at] < 0.05, "{}", distance[at]);
    // AND the distance falls monotonically until then
    for (k, w) in distance[..=at].windows(2).enumerate() {
        assert!(
            w[1] < w[0],
            "distance rose at {} s: {} → {}",
            t[k],
            w[0],
            w[1]
        );
    }
    // AND the index stays small once the search has settled (the dither keeps it off 0)
    let settled = t.iter().position(|t| *t >= 100.0).unwrap();
    let m = mean(index[settled..at].iter().copied());
    assert!(m < 0.05, "mean index {m}");
    assert!(index[0] > 0.3);
}

#[test]
fn fig4_23_spatial_seeking_with_two_frequencies_drives_the_index_to_zero_and_captures() {
    let (at, t, distance, index) = capture("fig4_23_camouflage_spatial", None);
    let at = at.expect("captured");
    assert!(t[at] < 400.0);
    assert_eq!(at, t.len() - 1, "instants after the capture");
    assert!(distance[at] < 0.05, "{}", distance[at]);
    assert!(index[0] > 0.7, "I(0) = {}", index[0]);
    // 10 s means of I from 10 s to the capture: near 0 but for short excursions when
    // the evader's turning grows
    let per = (10.0 / (t[1] - t[0])).round() as usize;
    let means: Vec<f64> = index[per..at]
        .chunks(per)
        .map(|w| mean(w.iter().copied()))
        .collect();
    let mut sorted = means.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let m = mean(means.iter().copied());
    assert!(means[0] < 0.05 && median < 0.02 && m < 0.06, "{means:?}");
}

const ANALYTIC: &str = r#"
name = "sign"
duration = 400.0
step = 0.005
[agents]
kind = "camouflage"
chaser = { speed = 0.2, position = [0.0, 0.0], heading = 0.5 }
evader = { speed = 0.1, position = [24.0, 18.0], heading = 1.5707963267948966, turn = [{ amplitude = 1.0, frequency = 0.001 }] }
[graph]
kind = "line"
[law]
kind = "analytic"
gain = 10.0
robustness = { kind = "sign", gain = 2.0, bound = 1.0 }
[record]
every = 20
"#;

#[test]
fn the_analytic_sign_law_captures_with_its_alignment_cost_falling_to_the_surface() {
    // GIVEN (4.139) with k₁ = 10/m (beyond (4.146) for r̄ = 1 m, c̄ = 1/m) and k₂ = 2
    let (_, log, layout) = run_text(ANALYTIC);
    let cost = metric(&log, &layout, "lyapunov");
    let captured = metric(&log, &layout, "captured");
    let at = captured.iter().position(|c| *c > 0.5).expect("captured");
    // THEN 1 + P falls to the sliding surface and the evader is captured
    let surface = cost.iter().position(|c| *c < 1e-3).unwrap();
    for w in cost[..=surface].windows(2) {
        assert!(w[1] <= w[0] + 1e-12, "1 + P rose: {} → {}", w[0], w[1]);
    }
    assert!(surface < at);
}

#[test]
fn bad_camouflage_parameters_are_refused_naming_their_key() {
    for (from, to, key) in [
        (
            "kind = \"sign\", gain = 2.0",
            "kind = \"sign\", gain = 1.5",
            "law.robustness.gain",
        ),
        (
            "evader = { speed = 0.1",
            "evader = { speed = 0.3",
            "agents.evader.speed",
        ),
        ("gain = 10.0", "gain = -1.0", "law.gain"),
        (
            "turn = [{ amplitude = 1.0, frequency = 0.001 }]",
            "turn = []",
            "agents.evader.turn",
        ),
    ] {
        let t = ANALYTIC.replace(from, to);
        let e = Scenario::from_toml(&t).unwrap_err().to_string();
        assert!(e.starts_with(key), "{key}: {e}");
    }
    let spatial = text("fig4_23_camouflage_spatial").replace("[20.0, 26.0]", "[20.0, 20.0]");
    let e = Scenario::from_toml(&spatial).unwrap_err().to_string();
    assert!(
        e.starts_with("law.frequency") && e.contains("distinct"),
        "{e}"
    );
    let planar =
        text("fig4_19_camouflage_seeking").replace("kind = \"seeking\"", "kind = \"analytic\"");
    assert!(Scenario::from_toml(&planar).is_err());
}

#[test]
fn a_capture_ends_the_run_after_the_same_step_on_one_thread_and_on_two() {
    // GIVEN the analytic pursuit from 3 m, far shorter than its duration
    let text = ANALYTIC.replace("[24.0, 18.0]", "[2.4, 1.8]");
    let run = |threads| {
        Session::new(Scenario::from_toml(&text).unwrap())
            .unwrap()
            .collect(true)
            .run(&Exchange::Inproc { threads })
            .unwrap()
    };
    let (one, two) = (run(1), run(2));
    // THEN both end at capture after the same step, with the same samples and events
    for r in [&one, &two] {
        assert!(r.outcome.ended && !r.outcome.interrupted);
        assert!(r.outcome.steps < 80_000, "{}", r.outcome.steps);
        let log = r.log.as_ref().unwrap();
        ends_at_capture(&r.summary, log.network.last().unwrap().time);
        let captured: Vec<_> = log.events.iter().filter(|e| e.kind == "captured").collect();
        assert_eq!(captured.len(), 1, "{:?}", log.events);
    }
    assert_eq!(one.outcome, two.outcome);
    assert_eq!(one.log, two.log);
    assert_eq!(one.summary, two.summary);
}
