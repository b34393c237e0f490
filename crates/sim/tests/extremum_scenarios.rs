//! Every bundled extremum-seeking scenario of Sections 4.3–4.5 checks the claim of its
//! thesis figure, run as users run it: the scenario file through a session, in
//! process; the recordings carry the paths in `/tf`.
#![allow(
    clippy::unwrap_used,
    clippy::panic,
    clippy::cast_precision_loss,
    clippy::cast_possible_truncation
)] // test helpers

mod seeking_support;

use formation_extremum::unicycle::orbit::OrbitParameters;
use formation_sim::Scenario;
use formation_sim::sample::RunLog;
use formation_sim::session::{Exchange, Session};
use seeking_support::{dist, mean, metric, run, run_text, text, times, track};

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

/// The estimates `θ̂` of every agent at the last sample, by the kind's word names.
fn final_estimates(log: &RunLog, layout: &formation_sim::kinds::Layout) -> Vec<[f64; 2]> {
    let x = layout
        .estimates
        .iter()
        .position(|n| n == "theta_x")
        .unwrap();
    log.agents
        .iter()
        .map(|a| {
            let e = &a.last().unwrap().estimates;
            [e[x], e[x + 1]]
        })
        .collect()
}

#[test]
fn eq4_112_split_adaptive_dithers_locate_the_source_though_no_agent_alone_is_exciting() {
    // GIVEN two adaptive seekers measuring d², agent 0 dithering x, agent 1 y
    let (summary, log, layout) = run("eq4_112_split_dithers_adaptive");
    // THEN both estimates converge to the source (1, −0.5)
    for e in final_estimates(&log, &layout) {
        assert!(dist(&e, &[1.0, -0.5]) < 1e-6, "estimate {e:?}");
    }
    assert!(summary.metric("estimate_error").unwrap().last < 1e-6);
    // AND the certificate V = ½Σ‖r̂ᵢ − r*‖² never increases (to rounding)
    let v = metric(&log, &layout, "lyapunov");
    for (k, w) in v.windows(2).enumerate() {
        assert!(
            w[1] <= w[0] + 1e-15 * v[0],
            "V rose at {k}: {} → {}",
            w[0],
            w[1]
        );
    }
}

#[test]
fn eq4_112_when_both_agents_dither_x_the_y_estimates_do_not_move() {
    // GIVEN the same pair, both dithering x only (Σχᵢ singular in y), level in y
    let t = text("eq4_112_split_dithers_adaptive")
        .replace(
            "{ y = { amplitude = 2.0, frequency = 20.0 } }",
            "{ x = { amplitude = 2.0, frequency = 20.0 } }",
        )
        .replace("[[0.0, 0.0], [0.5, 0.5]]", "[[0.0, 0.5], [0.5, 0.5]]");
    let (_, log, layout) = run_text(&t);
    // THEN x is found and y stays at its wrong initial value
    for e in final_estimates(&log, &layout) {
        assert!((e[0] - 1.0).abs() < 1e-6, "{e:?}");
        assert!((e[1] - 0.5).abs() < 1e-9, "{e:?}");
    }
    let ey = metric(&log, &layout, "error_y");
    assert!((ey[ey.len() - 1] - 1.0).abs() < 1e-9);
}

/// Each agent's estimate averaged over the last common dither period (16 samples of
/// 16 steps: the estimates ripple at the dithers).
fn last_period_means(log: &RunLog, layout: &formation_sim::kinds::Layout) -> Vec<[f64; 2]> {
    let x = layout
        .estimates
        .iter()
        .position(|n| n == "theta_x")
        .unwrap();
    log.agents
        .iter()
        .map(|a| {
            let tail = &a[a.len() - 17..a.len() - 1];
            [0, 1].map(|i| mean(tail.iter().map(|s| s.estimates[x + i])))
        })
        .collect()
}

#[test]
fn eq4_117_split_gradient_dithers_take_every_estimate_to_the_maximum() {
    // GIVEN three gradient seekers on a line, only the end agents dithering, one
    // coordinate each (Σ Πᵢ > 0)
    let (_, log, layout) = run("eq4_117_split_dithers_gradient");
    // THEN every estimate reaches (1, 1)
    for e in last_period_means(&log, &layout) {
        assert!(dist(&e, &SOURCE) < 1e-3, "estimate {e:?}");
    }
    // AND V sampled once per common dither period falls until the ripple floor
    let v: Vec<f64> = metric(&log, &layout, "lyapunov")
        .into_iter()
        .step_by(16)
        .collect();
    let settled = v.iter().position(|v| *v < 1e-4).unwrap();
    assert!(settled > 5);
    for w in v[..settled].windows(2) {
        assert!(w[1] <= w[0], "V rose: {} → {}", w[0], w[1]);
    }
}

#[test]
fn eq4_117_when_no_agent_probes_y_the_network_cannot_climb_it() {
    let t = text("eq4_117_split_dithers_gradient").replace(
        "{ y = { amplitude = 0.1, frequency = 25.0 } }",
        "{ x = { amplitude = 0.1, frequency = 25.0 } }",
    );
    let (_, log, layout) = run_text(&t);
    for e in last_period_means(&log, &layout) {
        assert!((e[0] - 1.0).abs() < 1e-3, "x {e:?}");
        assert!(
            (e[1] - 0.5 / 3.0).abs() < 1e-3,
            "y stays at the initial average: {e:?}"
        );
    }
}

#[test]
fn newton_seeking_climbs_a_sum_of_plumes_to_its_maximum() {
    let (summary, log, layout) = run("newton_two_plumes");
    // the maximum of the sum, found by the observer's search, lies between the plumes
    let e = final_estimates(&log, &layout)[0];
    assert!(e[0] < 1.0 && e[1] > 1.0, "estimate {e:?}");
    let error = summary.metric("estimate_error").unwrap();
    assert!(error.initial > 0.9 && error.last < 0.01, "{error:?}");
    let p = &log.agents[0].last().unwrap().state;
    assert!(dist(p, &e) < 0.2, "the agent at {p:?}, its estimate {e:?}");
}

/// The field of Section 4.5 sampled on a grid over `[−2, 3]²` (51 × 51 nodes), as the
/// nested arrays of a `[field]` of kind "grid".
fn thesis_grid() -> String {
    let at = |i: usize| -2.0 + 0.1 * i as f64;
    let rows: Vec<String> = (0..51)
        .map(|i| {
            let row: Vec<String> = (0..51)
                .map(|j| {
                    let (x, y) = (at(i), at(j));
                    format!("{}", 1.0 - (x - 1.0).powi(2) - 1.2 * (y - 1.0).powi(2))
                })
                .collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    format!(
        "[field]\nkind = \"grid\"\nlower = [-2.0, -2.0]\nupper = [3.0, 3.0]\nvalues = [{}]\n",
        rows.join(", ")
    )
}

#[test]
fn a_grid_field_from_the_scenario_is_sought_like_the_quadratic_it_samples() {
    let quadratic = "[field]\nkind = \"quadratic\"\nvalue = 1.0\ncentre = [1.0, 1.0]\nhessian = [[-2.0, 0.0], [0.0, -2.4]]\n";
    let t = text("fig4_08_unicycles2_rendezvous_seeking").replace(quadratic, &thesis_grid());
    assert_ne!(t, text("fig4_08_unicycles2_rendezvous_seeking"));
    let (_, log, _) = run_text(&t);
    let (a, b) = (track(&log, 0, 2), track(&log, 1, 2));
    let late = a.len() * 2 / 3;
    let near = mean(
        a[late..]
            .iter()
            .zip(&b[late..])
            .map(|(p, q)| dist(p, &SOURCE).max(dist(q, &SOURCE))),
    );
    assert!(near < 0.5, "mean distance {near}");
}

#[test]
fn outside_a_grid_the_reading_is_a_dropout_and_the_command_stays_finite() {
    // GIVEN a grid that ends 0.5 m from the start of agent 0
    let grid = thesis_grid().replace("lower = [-2.0, -2.0]", "lower = [-1.0, -1.0]");
    let quadratic = "[field]\nkind = \"quadratic\"\nvalue = 1.0\ncentre = [1.0, 1.0]\nhessian = [[-2.0, 0.0], [0.0, -2.4]]\n";
    let mut scenario = Scenario::from_toml(
        &text("fig4_08_unicycles2_rendezvous_seeking").replace(quadratic, &grid),
    )
    .unwrap();
    scenario.duration = 20.0;
    // WHEN it runs (the sensor starts outside the box, where the field is NaN)
    let result = Session::new(scenario)
        .unwrap()
        .collect(true)
        .run(&Exchange::Inproc { threads: 1 })
        .unwrap();
    // THEN every command and state is finite
    let log = result.log.unwrap();
    for s in log.agents.iter().flatten() {
        assert!(
            s.command.iter().chain(&s.state).all(|x| x.is_finite()),
            "{s:?}"
        );
    }
}

#[test]
fn bad_fields_and_gains_are_refused_naming_their_key() {
    let base = text("fig4_08_unicycles2_rendezvous_seeking");
    for (from, to, key) in [
        (
            "hessian = [[-2.0, 0.0], [0.0, -2.4]]",
            "hessian = [[-2.0, 1.0], [0.0, -2.4]]",
            "field.hessian",
        ),
        (
            "centre = [1.0, 1.0]",
            "centre = [1.0, 1.0, 1.0]",
            "field.centre",
        ),
        ("steering = 20.0", "steering = -20.0", "law.steering"),
        ("cutoff = 1.0 }", "cutoff = 0.0 }", "law.filter.cutoff"),
        ("weight = 5.0", "weight = -5.0", "law.formation.weight"),
        (
            "heading = { kind = \"given\", values = [0.0, 1.5] }",
            "heading = { kind = \"given\", values = [0.0, 1.5] }\nblind = [2]",
            "agents.blind[0]",
        ),
    ] {
        let t = base.replace(from, to);
        assert_ne!(t, base, "{from}");
        let e = Scenario::from_toml(&t).unwrap_err().to_string();
        assert!(e.starts_with(key), "{key}: {e}");
    }
    let split = text("eq4_112_split_dithers_adaptive");
    let t = split.replace("adaptation = 200.0", "adaptation = 0.0");
    let e = Scenario::from_toml(&t).unwrap_err().to_string();
    assert!(e.starts_with("law.adaptation"), "{e}");
    // one dither for all agents is fine, three for two are not
    let t = split.replace(
        "{ y = { amplitude = 2.0, frequency = 20.0 } },\n",
        "{ y = { amplitude = 2.0, frequency = 20.0 } },\n    {},\n",
    );
    let e = Scenario::from_toml(&t).unwrap_err().to_string();
    assert!(e.starts_with("law.dither"), "{e}");
    let t = split.replace("dimension = 2", "dimension = 4");
    let e = Scenario::from_toml(&t).unwrap_err().to_string();
    assert!(e.starts_with("agents.dimension"), "{e}");
}

/// The bundled scenarios of Sections 4.3–4.6.
const SEEKING: &[&str] = &[
    "fig4_08_unicycles2_rendezvous_seeking",
    "fig4_09_unicycles2_blind_agent",
    "fig4_11_unicycles2_sensor_centre_derivative",
    "fig4_12_unicycles2_formation",
    "fig4_13_unicycles3_line_formation",
    "fig4_14_spatial3_formation",
    "eq4_128_unicycle_orbit",
    "eq4_112_split_dithers_adaptive",
    "eq4_117_split_dithers_gradient",
    "fig4_19_camouflage_seeking",
    "fig4_23_camouflage_spatial",
    "newton_two_plumes",
];

#[test]
fn every_seeking_scenario_plots_its_paths_over_the_field_and_its_metrics() {
    use formation_sim::plot::{self, PlotOptions};
    let dir = tempfile::tempdir().unwrap();
    for name in SEEKING {
        let mut scenario = Scenario::from_toml(text(name)).unwrap();
        scenario.duration = 200.0 * scenario.step;
        let camouflage = scenario.kind().name() == "camouflage";
        let result = Session::new(scenario)
            .unwrap()
            .plot(true)
            .run(&Exchange::Inproc { threads: 1 })
            .unwrap();
        let path = dir.path().join(format!("{name}.svg"));
        plot::render(&result.plot.unwrap(), &path, &PlotOptions::default()).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.contains("Paths"), "{name}");
        assert!(svg.contains("x [m]") && svg.contains("y [m]"), "{name}");
        // the field's contour lines are drawn as short segments under the paths
        let segments = svg.matches("<polyline").count();
        if camouflage {
            assert!(svg.contains("Distance between the agents") && svg.contains("(4.131)"));
        } else {
            assert!(segments > 100, "{name}: {segments} lines");
        }
    }
}

#[test]
fn the_command_line_runs_a_seeking_scenario_to_the_claim_of_its_figure() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("summary.json");
    let figure = dir.path().join("figure.png");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(["run", "eq4_112_split_dithers_adaptive", "--summary"])
        .arg(&summary)
        .arg("--plot")
        .arg(&figure)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value = serde_json::from_slice(&std::fs::read(&summary).unwrap()).unwrap();
    assert_eq!(s["kind"], "holonomic_seeker");
    let error = s["metrics"]["estimate_error"]["final"].as_f64().unwrap();
    assert!(error < 1e-6, "{error}");
    assert!(std::fs::metadata(&figure).unwrap().len() > 10_000);
}
