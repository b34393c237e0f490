//! Every bundled Chapter 3 scenario gives the numbers, bit for bit, that the
//! simulator gave before agents became kinds of their own: the summaries and digests of
//! every recorded sample stored in `tests/data/chapter3/`, read through the new layout
//! (state `q, Ω`, command `u`, estimates; the tracking kind's `ψ₁` is a state word now,
//! where it was the last estimate word).
//!
//! The fuel-tank tracking scenarios are the exception, by design: their plant now
//! depletes fuel at `ψ̇₁ = ‖M‖` of the moment it applies, where before it used the
//! law's own solution of (3.162) for `‖M‖` (the same number up to rounding). Their
//! numbers are checked against the stored ones to a relative `1e-6` instead.
#![allow(clippy::unwrap_used, clippy::panic, clippy::float_cmp)] // test helpers

use formation_sim::sample::RunLog;
use formation_sim::scenario::{BUNDLED, Scenario};
use formation_sim::{Runner, Summary};
use serde_json::Value;

/// FNV-1a over the bit patterns, as the stored digests were made.
fn fnv(h: &mut u64, x: f64) {
    for b in x.to_bits().to_le_bytes() {
        *h ^= u64::from(b);
        *h = h.wrapping_mul(0x0100_0000_01b3);
    }
}

/// The digests of the samples in the old layout: time, attitude, rate, torque,
/// estimates (with `ψ₁` last for the tracking kind); and of the network series
/// (time, disagreement, Lyapunov value, rate error).
fn digests(log: &RunLog, tracking: bool) -> (String, String) {
    let mut agents = 0xcbf2_9ce4_8422_2325_u64;
    for series in &log.agents {
        for s in series {
            fnv(&mut agents, s.time);
            for x in s.state[..7].iter().chain(&s.command).chain(&s.estimates) {
                fnv(&mut agents, *x);
            }
            if tracking {
                fnv(&mut agents, s.state[7]);
            }
        }
    }
    let mut net = 0xcbf2_9ce4_8422_2325_u64;
    for n in &log.network {
        fnv(&mut net, n.time);
        for x in &n.values[..3] {
            fnv(&mut net, *x);
        }
    }
    (format!("{agents:016x}"), format!("{net:016x}"))
}

fn stored(name: &str, what: &str) -> Value {
    let path = format!(
        "{}/tests/data/chapter3/{name}.{what}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap()
}

/// The old summary's fields, read off the new summary.
fn old_layout(s: &Summary, tracking: bool) -> Value {
    let m = |name: &str| s.metric(name).copied().unwrap();
    let at = |which: fn(&formation_sim::summary::MetricSummary) -> f64, time: f64| {
        serde_json::json!({
            "time": time,
            "disagreement": which(&m("disagreement")),
            "lyapunov": which(&m("lyapunov")),
            "rate_error": which(&m("rate_error")),
        })
    };
    let axes = ["rate_error_x", "rate_error_y", "rate_error_z"].map(|a| m(a).tail_max);
    let mut v = serde_json::json!({
        "scenario": s.scenario,
        "law": s.law,
        "seed": s.seed,
        "step": s.step,
        "duration": s.duration,
        "interrupted": s.interrupted,
        "counts": {
            "agents": s.counts.agents,
            "edges": s.counts.edges,
            "steps": s.counts.steps,
            "samples": s.counts.samples,
            "events": s.counts.events,
            "missed_messages": s.counts.missed_messages,
        },
        "initial": at(|x| x.initial, s.start),
        "final": at(|x| x.last, s.end),
        "max_disagreement": m("disagreement").max,
        "max_lyapunov_increase": m("lyapunov").max_increase,
        "tail": {
            "from": s.tail_from,
            "max_rate_error": m("rate_error").tail_max,
            "max_disagreement": m("disagreement").tail_max,
            "max_component_error": axes.iter().copied().fold(0.0, f64::max),
            "max_axis_error": axes,
        },
        "convergence": serde_json::to_value(s.convergence).unwrap(),
        "checkpoints": s.checkpoints.iter().map(|c| serde_json::json!({
            "time": c.time,
            "disagreement": c.values["disagreement"],
            "lyapunov": c.values["lyapunov"],
            "rate_error": c.values["rate_error"],
        })).collect::<Vec<_>>(),
        "agents": s.agents.iter().map(|a| {
            let q = |n: &str| a.state[s.state_names.iter().position(|x| x == n).unwrap()];
            // the old order: Ĵ (or Î₀, Î₁) row by row, then ψ₁
            let mut estimates = a.estimates.clone();
            if tracking {
                estimates.push(q("psi_1"));
            }
            serde_json::json!({
                "agent": a.agent,
                "omega": [q("omega_x"), q("omega_y"), q("omega_z")],
                "attitude": [q("q_w"), q("q_x"), q("q_y"), q("q_z")],
                "estimates": estimates,
            })
        }).collect::<Vec<_>>(),
    });
    if tracking {
        let axes =
            ["attitude_error_x", "attitude_error_y", "attitude_error_z"].map(|a| m(a).tail_max);
        v["tracking"] = serde_json::json!({
            "initial_attitude_error": m("attitude_error").initial,
            "final_attitude_error": m("attitude_error").last,
            "tail_max_attitude_error": m("attitude_error").tail_max,
            "tail_max_attitude_axis_error": axes,
        });
    }
    v
}

/// Every number of `a` within `rel` (relative) of `b`, every other value equal.
fn close(a: &Value, b: &Value, rel: f64, path: &str) -> Result<(), String> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if x == y || (x - y).abs() <= rel * x.abs().max(y.abs()) {
                Ok(())
            } else {
                Err(format!("{path}: {x} against {y}"))
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            if x.len() != y.len() {
                return Err(format!(
                    "{path}: keys {:?} against {:?}",
                    x.keys().collect::<Vec<_>>(),
                    y.keys().collect::<Vec<_>>()
                ));
            }
            for (k, v) in x {
                close(
                    v,
                    y.get(k).unwrap_or(&Value::Null),
                    rel,
                    &format!("{path}.{k}"),
                )?;
            }
            Ok(())
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                close(p, q, rel, &format!("{path}[{i}]"))?;
            }
            Ok(())
        }
        _ if a == b => Ok(()),
        _ => Err(format!("{path}: {a} against {b}")),
    }
}

#[test]
fn every_chapter_3_scenario_gives_the_stored_numbers_bit_for_bit() {
    let mut checked = 0;
    for (name, text) in BUNDLED {
        if !(name.starts_with("fig3_") || name.starts_with("tracking_")) {
            continue;
        }
        let scenario = Scenario::from_toml(text).unwrap();
        let tracking = scenario.kind().name() == "time_varying_inertia";
        let fuel = tracking && name.contains("fuel");
        let runner = Runner::new(scenario).unwrap();
        let mut collector =
            formation_sim::runner::LogCollector::new(runner.scenario().agent_count() as usize);
        let mut summary = formation_sim::summary::SummaryBuilder::new(
            runner.scenario(),
            runner.graph().edge_count(),
        );
        let mut hooks = formation_sim::runner::Fanout(vec![&mut collector, &mut summary]);
        let outcome = runner.run(&mut hooks).unwrap();
        let summary = summary.finish(&outcome);
        let ours = old_layout(&summary, tracking);
        let theirs = stored(name, "summary");
        let digest = stored(name, "digest");
        let (agents, network) = digests(&collector.log, tracking);
        let counts: Vec<usize> = collector.log.agents.iter().map(Vec::len).collect();
        assert_eq!(
            serde_json::to_value(&counts).unwrap(),
            digest["samples_per_agent"],
            "{name}"
        );
        if fuel {
            if let Err(e) = close(&ours, &theirs, 1e-6, name) {
                panic!("{e}");
            }
        } else {
            if let Err(e) = close(&ours, &theirs, 0.0, name) {
                panic!("{e}");
            }
            assert_eq!(
                agents,
                digest["agent_samples"].as_str().unwrap(),
                "{name}: samples"
            );
            assert_eq!(
                network,
                digest["network_samples"].as_str().unwrap(),
                "{name}: network"
            );
        }
        checked += 1;
    }
    assert_eq!(checked, 14);
}
