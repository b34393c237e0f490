//! The bundled source-localization scenarios of Section 4.2, run as users run them (a
//! session in process, and the `formation` command), each checking its claim: the
//! consensus estimators recover the source position and the Hessian where no agent alone
//! is persistently exciting, the selfish one does not, the Lyapunov functions never rise,
//! a fifth of the messages lost changes nothing, the two-time-scale estimator tracks the
//! network average within O(ε), recorded data need no live excitation, and a drifting
//! source is tracked within O(ε) of its speed.
#![allow(clippy::unwrap_used, clippy::panic, clippy::float_cmp)] // test helpers; exact source

use std::process::Command;

use formation_consensus::estimation::analysis::{collective_excitation, excitation};
use formation_consensus::estimation::{DiscreteFilter, FilterPole, Full, SampledRegressor};
use formation_sim::record;
use formation_sim::sample::RunLog;
use formation_sim::scenario::bundled;
use formation_sim::session::{Exchange, Session};
use formation_sim::summary::MetricSummary;
use formation_sim::{Scenario, Summary};
use formation_so3::nalgebra::{SVector, Vector2};

/// The field of the planar scenarios: `H = [[2, 0.5], [0.5, 1]]`, `θ* = (1, −0.5)`.
const SOURCE: [f64; 2] = [1.0, -0.5];
const HESSIAN: [f64; 3] = [2.0, 0.5, 1.0];

fn scenario(name: &str) -> Scenario {
    Scenario::from_toml(bundled(name).unwrap_or_else(|| panic!("no bundled {name}"))).unwrap()
}

/// A run of `scenario` in process: its summary and every sample.
fn run(scenario: Scenario) -> (Summary, RunLog) {
    let result = Session::new(scenario)
        .unwrap()
        .collect(true)
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    assert!(!result.outcome.interrupted);
    assert_eq!(result.outcome.counts.rejected, 0);
    (result.summary, result.log.unwrap())
}

fn metric(s: &Summary, name: &str) -> MetricSummary {
    *s.metric(name)
        .unwrap_or_else(|| panic!("no metric {name} in {:?}", s.metrics.keys()))
}

/// Every agent's final recovered source and Hessian (upper triangle) from its estimate
/// words.
fn recovered(s: &Summary) -> Vec<([f64; 2], [f64; 3])> {
    (0..s.agents.len())
        .map(|k| {
            let w = |n: &str| {
                let i = s.estimate_names.iter().position(|x| x == n).unwrap();
                s.agents[k].estimates[i]
            };
            (
                [w("source_x"), w("source_y")],
                [w("hessian_11"), w("hessian_12"), w("hessian_22")],
            )
        })
        .collect()
}

fn distance<const K: usize>(a: &[f64; K], b: &[f64; K]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn consensus_recovers_source_and_hessian_though_no_agent_alone_is_exciting() {
    // GIVEN four agents on lines, the consensus estimator (4.14), 60 s
    let (s, log) = run(scenario("loc4_lines_consensus"));
    // THEN every agent's estimate gives the source within 1e-4 m and H within 1e-4
    for (k, (p, h)) in recovered(&s).iter().enumerate() {
        assert!(distance(p, &SOURCE) < 1e-4, "agent {k}: source {p:?}");
        assert!(distance(h, &HESSIAN) < 1e-4, "agent {k}: H {h:?}");
    }
    assert!(metric(&s, "source_error").last < 1e-4);
    assert!(metric(&s, "hessian_error").last < 1e-4);
    // AND no agent alone is persistently exciting, the four together are: the regressors
    // of the agents' filters over their recorded paths (every 0.2 s, windows of 10 s)
    let filter = DiscreteFilter::try_new(FilterPole::try_new(1.0).unwrap(), 0.2).unwrap();
    let regressors: Vec<Vec<SVector<f64, 5>>> = log
        .agents
        .iter()
        .map(|samples| {
            let at = |i: usize| Vector2::new(samples[i].state[0], samples[i].state[1]);
            let mut sensor = SampledRegressor::start(Full::<2>, filter, &at(0), 0.0);
            (1..samples.len())
                .map(|i| sensor.update(&at(i), 0.0).regressor)
                .skip(50)
                .collect()
        })
        .collect();
    for (k, r) in regressors.iter().enumerate() {
        let e = excitation(r, 0.2, 10.0).unwrap();
        assert!(
            e.alpha0 < 1e-9 * e.beta0,
            "agent {k} alone is exciting: {e:?}"
        );
    }
    let e = collective_excitation(&regressors, 0.2, 10.0).unwrap();
    assert!(e.alpha0 > 1e-3 * e.beta0, "{e:?}");
}

#[test]
fn selfish_estimates_do_not_recover_the_source() {
    // GIVEN the same agents with the selfish estimator (4.11)
    let (s, _) = run(scenario("loc4_lines_selfish"));
    // THEN no agent's estimate is near the parameters, and none gives the source: its
    // estimated H is singular (NaN words) or the source is off by more than 0.1 m
    assert!(metric(&s, "error").last > 1.0, "{:?}", metric(&s, "error"));
    for (k, (p, _)) in recovered(&s).iter().enumerate() {
        assert!(
            p.iter().any(|x| x.is_nan()) || distance(p, &SOURCE) > 0.1,
            "agent {k} found the source: {p:?}"
        );
    }
}

#[test]
fn consensus_recovers_the_source_with_a_fifth_of_the_messages_lost() {
    let (s, _) = run(scenario("loc4_lines_consensus_drop20"));
    assert!(s.counts.missed_messages > 0, "{:?}", s.counts);
    assert!(metric(&s, "source_error").last < 1e-4);
    assert!(metric(&s, "hessian_error").last < 1e-4);
}

#[test]
fn lyapunov_functions_never_increase_along_the_localization_runs() {
    for name in [
        "loc4_lines_consensus",
        "loc4_lines_selfish",
        "loc4_lines_consensus_drop20",
        "loc4_lines_two_time_scale",
        "loc4_recorded_data",
        "loc4_space_circles_consensus",
    ] {
        let (s, _) = run(scenario(name));
        let v = metric(&s, "lyapunov");
        assert!(
            v.max_increase <= 1e-12 * v.initial,
            "{name}: V rose by {}",
            v.max_increase
        );
        assert!(v.last < v.initial, "{name}: {v:?}");
    }
}

/// The largest distance of an agent's tracked average `xᵢ` from the network average of
/// the local estimates `θ̂ⱼ` from `t ≥ 1 s` on, and the final source error.
fn two_time_scale(epsilon: f64) -> (f64, f64) {
    let mut sc = scenario("loc4_lines_two_time_scale");
    let text = sc
        .text()
        .replace("epsilon = 0.02", &format!("epsilon = {epsilon}"));
    sc = Scenario::from_toml(&text).unwrap();
    sc.duration = 20.0;
    let (s, log) = run(sc);
    let names: Vec<String> = ["h11", "h12", "h22", "xi1", "xi2"]
        .iter()
        .map(|p| (*p).to_owned())
        .collect();
    let at = |prefix: &str| -> Vec<usize> {
        names
            .iter()
            .map(|p| {
                s.estimate_names
                    .iter()
                    .position(|n| *n == format!("{prefix}_{p}"))
                    .unwrap()
            })
            .collect()
    };
    let (avg, local) = (at("eta"), at("local"));
    let mut worst = 0.0_f64;
    for i in 0..log.agents[0].len() {
        if log.agents[0][i].time < 1.0 {
            continue;
        }
        let mean: Vec<f64> = local
            .iter()
            .map(|&w| log.agents.iter().map(|a| a[i].estimates[w]).sum::<f64>() / 4.0)
            .collect();
        for a in &log.agents {
            let d = avg
                .iter()
                .zip(&mean)
                .map(|(&w, m)| (a[i].estimates[w] - m).powi(2))
                .sum::<f64>()
                .sqrt();
            worst = worst.max(d);
        }
    }
    (worst, metric(&s, "source_error").last)
}

#[test]
fn two_time_scale_tracks_the_average_within_order_epsilon_and_converges() {
    // GIVEN the two-time-scale estimator (4.70)-(4.73) at ε = 0.02 s and 0.01 s
    let (lag, _) = two_time_scale(0.02);
    let (half, _) = two_time_scale(0.01);
    // THEN the tracked averages stay within O(ε) of the network average: halving ε
    // halves the lag
    assert!(lag < 0.2, "lag {lag}, {half} at ε/2");
    let ratio = lag / half;
    assert!((1.6..2.4).contains(&ratio), "lag {lag} at ε, {half} at ε/2");
    // AND over the bundled 120 s the estimates recover the source
    let (s, _) = run(scenario("loc4_lines_two_time_scale"));
    assert!(metric(&s, "source_error").last < 1e-4);
    assert!(metric(&s, "hessian_error").last < 1e-4);
}

#[test]
fn recorded_data_locate_the_source_without_live_excitation() {
    // GIVEN agents that stand still (zero live regressors) with the memory of a survey
    let (s, log) = run(scenario("loc4_recorded_data"));
    for a in &log.agents {
        assert!(a.iter().all(|x| x.state == a[0].state), "an agent moved");
    }
    // THEN they recover the source and H from the recorded data alone
    assert!(metric(&s, "source_error").last < 1e-6);
    assert!(metric(&s, "hessian_error").last < 1e-6);
}

/// The largest error of the estimates of the drifting source over the last 100 s.
fn drift_error(speed: f64) -> f64 {
    let sc = scenario("drift4_circles_source");
    let text = sc
        .text()
        .replace("speed = 0.02", &format!("speed = {speed}"));
    let mut sc = Scenario::from_toml(&text).unwrap();
    sc.summary.tail_from = Some(200.0);
    let (s, _) = run(sc);
    metric(&s, "error").tail_max
}

#[test]
fn a_drifting_source_is_tracked_within_order_of_its_speed() {
    // GIVEN the source drifting at ε = 0.02 m/s and at ε/2
    let (e, half) = (drift_error(0.02), drift_error(0.01));
    // THEN the tracking error is O(ε): below 0.15 m, and halved with ε
    assert!(e < 0.15, "{e}");
    let ratio = e / half;
    assert!((1.6..2.4).contains(&ratio), "error {e} at ε, {half} at ε/2");
}

#[test]
fn spatial_agents_recover_a_full_three_by_three_hessian() {
    let (s, _) = run(scenario("loc4_space_circles_consensus"));
    assert_eq!(s.state_names, ["x", "y", "z"]);
    assert!(metric(&s, "source_error").last < 1e-4);
    assert!(metric(&s, "hessian_error").last < 1e-4);
    assert_eq!(
        [
            metric(&s, "source_x").last,
            metric(&s, "source_y").last,
            metric(&s, "source_z").last
        ],
        [1.0, 0.5, -0.5]
    );
}

#[test]
fn the_recording_places_each_agent_at_its_position() {
    let mut sc = scenario("loc4_lines_consensus");
    sc.duration = 1.0;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let result = Session::new(sc)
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
        .filter(|m| m.channel.topic == record::TF_TOPIC)
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    // agents interleaved per instant: agent 1's sample 3 is transform 4 · 3 + 1
    let (m, x) = (&tf[4 * 3 + 1], &log.agents[1][3]);
    assert_eq!(m["child_frame_id"], "agent_1");
    assert_eq!(m["translation"]["x"].as_f64(), Some(x.state[0]));
    assert_eq!(m["translation"]["y"].as_f64(), Some(x.state[1]));
    assert_eq!(m["translation"]["z"].as_f64(), Some(0.0));
}

#[test]
fn the_command_line_run_recovers_the_source() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("summary.json");
    let out = Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(["run", "loc4_lines_consensus", "--summary"])
        .arg(&summary)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let last = |m: &str| s["metrics"][m]["final"].as_f64().unwrap();
    assert!(last("source_error") < 1e-4 && last("hessian_error") < 1e-4);
    assert_eq!(s["kind"], "sensing");
}

/// The bundled consensus scenario with `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    let text = bundled("loc4_lines_consensus").unwrap();
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

#[test]
fn bad_sensing_sections_are_refused_naming_the_key_and_value() {
    let cases = [
        (
            edited("[[2.0, 0.5], [0.5, 1.0]]", "[[2.0, 0.5], [0.7, 1.0]]"),
            "source.hessian",
            "not symmetric",
        ),
        (
            edited("position = [1.0, -0.5]", "position = [1.0, -0.5, 0.0, 1.0]"),
            "source.position",
            "2 or 3 coordinates",
        ),
        (
            edited("kind = \"consensus\"", "kind = \"drifting_source\""),
            "source.hessian",
            "H = I",
        ),
        (edited("gamma = 5.0", "gamma = -5.0"), "law.gamma", "-5"),
        (
            edited("gamma = 5.0", "gamma = 5.0\nkappa = 1.0"),
            "law.kappa",
            "only for normalized",
        ),
        (edited("count = 4", "count = 5"), "agents.motion", "5"),
        (
            edited("amplitude = 2.0", "amplitude = nan"),
            "agents.motion[0].amplitude",
            "NaN",
        ),
        (
            edited("direction = [1.0, 0.0]", "direction = [0.0, 0.0]"),
            "agents.motion[0].direction",
            "non-zero",
        ),
        (
            edited(
                "kind = \"consensus\"",
                "kind = \"recorded_data\"\nrho = 1.0",
            ),
            "law.memory",
            "missing",
        ),
    ];
    for (text, key, detail) in cases {
        let e = Scenario::from_toml(&text).unwrap_err().to_string();
        assert!(e.contains(key) && e.contains(detail), "{key}: {e}");
    }
    // a disconnected graph is refused for consensus, accepted for the selfish estimator
    let apart = edited(
        "edges = [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]\nweights = [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]",
        "edges = [[0, 1], [2, 3]]",
    );
    let e = Scenario::from_toml(&apart).unwrap_err().to_string();
    assert!(e.contains("connected"), "{e}");
    assert!(Scenario::from_toml(&apart.replace("\"consensus\"", "\"selfish\"")).is_ok());
}
