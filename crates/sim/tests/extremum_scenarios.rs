//! Every bundled extremum-seeking scenario (Sections 4.3–4.6) checks the claim of its
//! thesis figure, run as users run it: the scenario file through a session, in
//! process; the recordings carry the paths in `/tf`.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation
)] // test helpers

use formation_extremum::unicycle::orbit::OrbitParameters;
use formation_sim::kinds::Layout;
use formation_sim::sample::{AgentSample, RunLog};
use formation_sim::scenario::bundled;
use formation_sim::session::{Exchange, Session};
use formation_sim::{Scenario, Summary};

/// A scenario run to its end in process: the summary, every sample, the kind's layout.
fn run_text(text: &str) -> (Summary, RunLog, Layout) {
    let scenario = Scenario::from_toml(text).unwrap();
    let layout = scenario.kind().layout().clone();
    let result = Session::new(scenario)
        .unwrap()
        .collect(true)
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    assert!(!result.outcome.interrupted);
    assert_eq!(result.outcome.counts.missed, 0);
    assert_eq!(result.outcome.counts.rejected, 0);
    (result.summary, result.log.unwrap(), layout)
}

fn text(name: &str) -> &'static str {
    bundled(name).unwrap_or_else(|| panic!("no bundled scenario {name}"))
}

fn run(name: &str) -> (Summary, RunLog, Layout) {
    run_text(text(name))
}

/// The first `dim` state words of agent `k` at every sampled instant.
fn track(log: &RunLog, k: usize, dim: usize) -> Vec<Vec<f64>> {
    log.agents[k]
        .iter()
        .map(|s: &AgentSample| s.state[..dim].to_vec())
        .collect()
}

fn times(log: &RunLog) -> Vec<f64> {
    log.agents[0].iter().map(|s| s.time).collect()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn mean(x: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = x.fold((0.0, 0.0), |(s, n), v| (s + v, n + 1.0));
    s / n
}

/// The values of the network metric `name` at every instant.
fn metric(log: &RunLog, layout: &Layout, name: &str) -> Vec<f64> {
    let i = layout
        .metric(name)
        .unwrap_or_else(|| panic!("no metric {name} in {:?}", layout.metric_names()));
    log.network.iter().map(|n| n.values[i]).collect()
}

const SOURCE: [f64; 2] = [1.0, 1.0];

#[test]
fn fig4_08_two_unicycles_first_meet_then_reach_the_source_together() {
    // GIVEN two unicycles with the rendezvous cost, sin(60t), q = 0.1 m, h = 1
    let (summary, log, _) = run("fig4_08_unicycles2_rendezvous_seeking");
    let (a, b) = (track(&log, 0, 2), track(&log, 1, 2));
    let t = times(&log);
    let gap: Vec<f64> = a.iter().zip(&b).map(|(p, q)| dist(p, q)).collect();
    let near: Vec<f64> = a
        .iter()
        .zip(&b)
        .map(|(p, q)| dist(p, &SOURCE).max(dist(q, &SOURCE)))
        .collect();
    // THEN they meet first, then arrive together, and stay together
    let met = gap.iter().position(|g| *g < 0.1).unwrap();
    let arrived = near.iter().position(|d| *d < 0.5).unwrap();
    assert!(
        met < arrived,
        "met at {} s, arrived at {} s",
        t[met],
        t[arrived]
    );
    assert!(gap[met..].iter().all(|g| *g < 0.1), "they part");
    // AND the pair stays in a neighbourhood of (1, 1) over the last third
    let late = &near[near.len() * 2 / 3..];
    assert!(mean(late.iter().copied()) < 0.5 && late.iter().all(|d| *d < 0.8));
    // AND the summary's distance metric tells the same
    assert!(summary.metric("distance").unwrap().tail_max < 0.8);
}

#[test]
fn fig4_09_the_blind_agent_reaches_the_source_through_the_shared_cost() {
    let (_, log, _) = run("fig4_09_unicycles2_blind_agent");
    let (a, b) = (track(&log, 0, 2), track(&log, 1, 2));
    assert!(dist(&b[0], &SOURCE) > 2.5);
    let half = a.len() / 2;
    let blind = mean(b[half..].iter().map(|p| dist(p, &SOURCE)));
    assert!(
        blind < 1.5,
        "the blind agent stays {blind} m away on average"
    );
    let gap = mean(a[half..].iter().zip(&b[half..]).map(|(p, q)| dist(p, q)));
    assert!((gap - 1.0).abs() < 0.1, "formation distance {gap}");
}

#[test]
fn fig4_11_sensors_at_the_centres_converge_with_the_derivative_filter() {
    let (_, log, _) = run("fig4_11_unicycles2_sensor_centre_derivative");
    for k in 0..2 {
        let p = track(&log, k, 2);
        let d = mean(p[p.len() / 2..].iter().map(|p| dist(p, &SOURCE)));
        assert!(d < 0.6, "agent {k} stays {d} m away on average");
    }
}

/// The mean distance of every edge of a line and of the centroid to `source` over the
/// last 40 % of the run.
fn line_formation(log: &RunLog, n: usize, dim: usize, source: &[f64]) -> (Vec<f64>, f64) {
    let tracks: Vec<_> = (0..n).map(|k| track(log, k, dim)).collect();
    let from = tracks[0].len() * 3 / 5;
    let edges = (0..n - 1)
        .map(|i| {
            mean(
                tracks[i][from..]
                    .iter()
                    .zip(&tracks[i + 1][from..])
                    .map(|(p, q)| dist(p, q)),
            )
        })
        .collect();
    let centroid = mean((from..tracks[0].len()).map(|s| {
        let c: Vec<f64> = (0..dim)
            .map(|d| tracks.iter().map(|t| t[s][d]).sum::<f64>() / n as f64)
            .collect();
        dist(&c, source)
    }));
    (edges, centroid)
}

#[test]
fn fig4_12_and_4_13_formations_of_two_and_three_hold_1_m_and_reach_the_source() {
    for (name, n) in [
        ("fig4_12_unicycles2_formation", 2),
        ("fig4_13_unicycles3_line_formation", 3),
    ] {
        let (_, log, _) = run(name);
        let (edges, centroid) = line_formation(&log, n, 2, &SOURCE);
        for (i, gap) in edges.iter().enumerate() {
            assert!((gap - 1.0).abs() < 0.15, "{name}: edge {i} at {gap} m");
        }
        assert!(
            centroid < 0.6,
            "{name}: centroid {centroid} m from the source"
        );
    }
}

#[test]
fn fig4_14_three_vehicles_in_space_hold_the_formation_and_reach_the_source() {
    let (summary, log, _) = run("fig4_14_spatial3_formation");
    let source = [1.0, 1.0, 1.0];
    let start = track(&log, 0, 3);
    assert!(dist(&start[0], &source) > 2.0);
    let (edges, centroid) = line_formation(&log, 3, 3, &source);
    for (i, gap) in edges.iter().enumerate() {
        assert!((gap - 1.0).abs() < 0.15, "edge {i} at {gap} m");
    }
    assert!(centroid < 0.6, "centroid {centroid} m from the source");
    // the attitudes stay unit quaternions
    for s in log.agents.iter().flatten() {
        let q = &s.state[3..7];
        assert!((q.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-9);
    }
    assert!(summary.metric("centroid_distance").unwrap().last < 0.8);
}

/// The orbit radius (4.128) of the scenario's law with `c` and `d`, and the radius the
/// run settles on (the mean distance over its last 100 s).
fn orbit(c: f64, d: f64) -> (f64, f64, f64) {
    let t = text("eq4_128_unicycle_orbit")
        .replace("steering = 10.0", &format!("steering = {c}"))
        .replace("damping = 300.0", &format!("damping = {d}"));
    let (_, log, layout) = run_text(&t);
    let distance = metric(&log, &layout, "distance");
    let tail = &distance[distance.len() * 3 / 4..];
    let m = mean(tail.iter().copied());
    let spread = tail.iter().fold(0.0_f64, |s, x| s.max((x - m).abs()));
    let p = OrbitParameters {
        speed: 0.1,
        amplitude: 1.0,
        steering: c,
        damping: d,
        high_pass: 1.0,
        curvature: 1.0,
        offset: 0.1,
    };
    assert!(d == 0.0 || p.is_stable().unwrap());
    (p.equilibrium().unwrap().radius, m, spread)
}

#[test]
fn eq4_128_the_orbit_radius_matches_the_averaged_orbit_within_2_percent_for_two_gains() {
    // d = 300 (c = 10) and d = 1000 (c = 50): the slowest eigenvalues of the averaged
    // system at −0.30 1/s and −0.20 1/s (see the scenario file)
    for (c, d) in [(10.0, 300.0), (50.0, 1000.0)] {
        let (radius, measured, _) = orbit(c, d);
        assert!(
            (measured / radius - 1.0).abs() < 0.02,
            "c = {c}: orbit {measured} m, (4.128) {radius} m"
        );
    }
    // √(U J₀(1) / (2 · 10 · 1 · 0.1 · J₁(1))) for the bundled values
    assert!((orbit(10.0, 300.0).0 - 0.294_863).abs() < 1e-6);
}

#[test]
fn eq4_128_without_damping_the_radius_keeps_oscillating() {
    let (_, _, damped) = orbit(10.0, 300.0);
    let (_, _, undamped) = orbit(10.0, 0.0);
    assert!(
        undamped > 5.0 * damped,
        "spread {undamped} m against {damped} m"
    );
}

#[test]
fn a_seeking_run_records_every_agents_path_in_tf() {
    let mut scenario = Scenario::from_toml(text("fig4_13_unicycles3_line_formation")).unwrap();
    scenario.duration = 2.0;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let result = Session::new(scenario)
        .unwrap()
        .record(&path)
        .collect(true)
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    let log = result.log.unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let tf: Vec<serde_json::Value> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == formation_sim::record::TF_TOPIC)
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    assert_eq!(tf.len(), 3 * log.agents[0].len());
    let last = &tf[tf.len() - 1];
    let s = log.agents[2].last().unwrap();
    assert_eq!(last["child_frame_id"], "agent_2");
    assert_eq!(last["translation"]["x"].as_f64(), Some(s.state[0]));
    assert_eq!(last["translation"]["y"].as_f64(), Some(s.state[1]));
}
