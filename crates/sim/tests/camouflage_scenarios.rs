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

use formation_sim::Scenario;
use seeking_support::{mean, metric, run, run_text, text};

/// The first instant of `captured`, its time, and the distance series.
fn capture(
    name: &str,
    text_override: Option<&str>,
) -> (Option<usize>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let (_, log, layout) = match text_override {
        Some(t) => run_text(t),
        None => run(name),
    };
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

#[test]
fn fig4_19_seeking_on_the_index_captures_with_the_distance_falling_monotonically() {
    // GIVEN the planar chaser seeking on I with its heading dither, the evader turning
    // at sin(0.001 t), unknown to it
    let (at, t, distance, index) = capture("fig4_19_camouflage_seeking", None);
    // THEN it captures, near the thesis's 900 s
    let at = at.expect("captured");
    assert!((600.0..=900.0).contains(&t[at]), "captured at {} s", t[at]);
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
    let (at, t, _, index) = capture("fig4_23_camouflage_spatial", None);
    let at = at.expect("captured");
    assert!(t[at] < 400.0);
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
