//! The size limits (`[limits]`) and the ranges of every float: each reproduced failure
//! of accepted input is now refused when the scenario is read, naming the key (and the
//! limit to raise), before anything proportional to it is built.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers

use std::time::{Duration, Instant};

use formation_sim::Scenario;
use formation_sim::runner::{RunHooks, Runner};
use formation_sim::scenario::{Limits, bundled};

/// The bundled scenario `name` with `key = …` lines replaced (top-level or inside a
/// table: the first line starting with `key =`).
fn with(name: &str, replacements: &[(&str, &str)]) -> String {
    let mut text = bundled(name).unwrap().to_owned();
    for (key, value) in replacements {
        let prefix = format!("{key} = ");
        let line = text
            .lines()
            .find(|l| l.starts_with(&prefix))
            .unwrap_or_else(|| panic!("{name} has no line `{prefix}`"))
            .to_owned();
        text = text.replace(&line, &format!("{key} = {value}"));
    }
    text
}

/// The error of reading `text`, which must come within `secs` seconds.
fn refusal(text: &str, secs: u64) -> String {
    let started = Instant::now();
    let e = Scenario::from_toml(text).expect_err("refused").to_string();
    assert!(
        started.elapsed() < Duration::from_secs(secs),
        "took {:?}: {e}",
        started.elapsed()
    );
    e
}

#[test]
fn a_duration_of_1e300_in_steps_of_1e_300_is_refused_naming_duration_step_and_the_limit() {
    let text = with("tree13", &[("duration", "1e300"), ("step", "1e-300")]);
    let e = refusal(&text, 5);
    assert!(e.contains("duration"), "{e}");
    assert!(e.contains("step"), "{e}");
    assert!(e.contains("limits.steps"), "{e}");
}

#[test]
fn more_steps_than_the_default_are_refused_until_the_limit_is_raised() {
    // 2·10⁵ s in steps of 1 ms: 2·10⁸ steps, twice the default.
    let long = with("tree13", &[("duration", "2e5")]);
    let e = refusal(&long, 5);
    assert!(e.contains("duration") && e.contains("limits.steps"), "{e}");
    let raised = format!(
        "{long}\n[limits]\nsteps = 300_000_000\nsamples = 1_000_000_000\nrecord_bytes = 100_000_000_000\n"
    );
    let s = Scenario::from_toml(&raised).unwrap();
    assert_eq!(s.steps(), 200_000_000);
    assert_eq!(s.limits.steps, 300_000_000);
    // Raising steps alone leaves the samples over their limit, named by the sampling.
    let steps_only = format!("{long}\n[limits]\nsteps = 300_000_000\n");
    let e = refusal(&steps_only, 5);
    assert!(
        e.contains("record.every") && e.contains("limits.samples"),
        "{e}"
    );
}

#[test]
fn the_defaults_are_documented_and_a_bad_limit_is_refused() {
    let l = Limits::default();
    assert_eq!(
        (l.steps, l.agents, l.edges, l.samples, l.record_bytes),
        (100_000_000, 10_000, 1_000_000, 100_000_000, 16 << 30)
    );
    let base = bundled("tree13").unwrap();
    for (limit, key) in [
        ("steps = 0", "limits.steps"),
        ("agents = 2_000_000", "limits.agents"),
        ("edges = 0", "limits.edges"),
    ] {
        let e = refusal(&format!("{base}\n[limits]\n{limit}\n"), 5);
        assert!(e.contains(key), "{limit}: {e}");
    }
    let e = refusal(&format!("{base}\n[limits]\nsteeps = 1\n"), 5);
    assert!(e.contains("steeps"), "{e}");
}

#[test]
fn a_complete_graph_of_a_million_agents_is_refused_before_it_is_built() {
    let million = with(
        "consensus_ring6_single_integrators",
        &[("count", "1_000_000")],
    )
    .replace("kind = \"ring\"", "kind = \"complete\"");
    // Over the default number of agents first …
    let e = refusal(&million, 5);
    assert!(
        e.contains("agents.count") && e.contains("limits.agents"),
        "{e}"
    );
    // … and with that limit raised, over the edges (5·10¹¹ of them), named before
    // a single one is built.
    let raised = format!("{million}\n[limits]\nagents = 1_000_000\n");
    let e = refusal(&raised, 10);
    assert!(e.contains("graph") && e.contains("limits.edges"), "{e}");
    // A topology switch to a complete graph is counted the same way.
    let switch = with("consensus_ring6_single_integrators", &[("count", "10_000")])
        + "\n[[topology]]\ntime = 1.0\ngraph = { kind = \"complete\" }\n";
    let e = refusal(&switch, 5);
    assert!(
        e.contains("topology[0].graph") && e.contains("limits.edges"),
        "{e}"
    );
}

#[test]
fn a_sensing_scenario_with_a_huge_count_is_refused_before_allocating() {
    for name in ["loc4_lines_consensus", "loc4_space_circles_consensus"] {
        let text = with(name, &[("count", "4_000_000_000")]);
        let e = refusal(&text, 5);
        assert!(
            e.contains("agents.count") && e.contains("limits.agents"),
            "{name}: {e}"
        );
    }
}

/// Stops a run after `after` steps.
struct StopAfter {
    after: u64,
    done: u64,
}

impl RunHooks for StopAfter {
    fn progress(&mut self, done: u64, _total: u64) {
        self.done = done;
    }

    fn cancelled(&mut self) -> bool {
        self.done >= self.after
    }
}

/// `text` is either refused naming `key`, or validates and runs its first steps.
fn refused_by_key_or_runs(text: &str, key: &str) {
    match Scenario::from_toml(text) {
        Err(e) => {
            let e = e.to_string();
            assert!(e.contains(key), "refused without naming {key}: {e}");
        }
        Ok(s) => {
            let mut hooks = StopAfter { after: 5, done: 0 };
            let outcome = Runner::new(s)
                .and_then(|r| r.run(&mut hooks))
                .unwrap_or_else(|e| panic!("{key}: validated, then refused at run time: {e}"));
            assert!(outcome.steps <= 10, "{key}");
        }
    }
}

#[test]
fn non_finite_reference_values_are_refused_naming_their_key() {
    for name in ["tracking_fuel_depletion", "tracking_moving_mass"] {
        for bad in ["nan", "inf", "-inf"] {
            for (key, value) in [
                ("frequency", format!("[{bad}, 0.3, 0.2]")),
                ("phase", format!("[0.0, {bad}, 0.0]")),
                ("offset", format!("[0.0, 0.0, {bad}]")),
                ("amplitude", format!("[{bad}, 0.15, 0.1]")),
            ] {
                let text = with(name, &[(key, &value)]);
                let e = refusal(&text, 5);
                assert!(
                    e.contains(&format!("reference.{key}")),
                    "{name} {key} {bad}: {e}"
                );
            }
            let text = with(
                name,
                &[("initial_estimate", &format!("[64.0, {bad}, 64.0]"))],
            );
            let e = refusal(&text, 5);
            assert!(e.contains("law.initial_estimate"), "{name} {bad}: {e}");
        }
    }
}

#[test]
fn a_non_finite_reference_attitude_is_refused_naming_its_key() {
    let text = bundled("tracking_fuel_depletion").unwrap();
    for bad in ["nan", "inf"] {
        let with_attitude = text.replace(
            "offset = [0.0, 0.0, 0.05]",
            &format!("offset = [0.0, 0.0, 0.05]\nattitude = [{bad}, 0.0, 0.0]"),
        );
        refused_by_key_or_runs(&with_attitude, "reference.attitude");
        if let Err(e) = Scenario::from_toml(&with_attitude) {
            let e = e.to_string();
            assert!(
                e.contains("reference.attitude") || e.contains("unknown"),
                "{bad}: {e}"
            );
        }
    }
}

#[test]
fn a_vanishing_inertia_is_refused_naming_its_key() {
    for tiny in ["1e-300", "0.0", "-1.0", "nan", "inf", "1e300"] {
        let text = with(
            "fig3_03a_line4_antipodal_optimal",
            &[(
                "inertia",
                &format!("{{ kind = \"principal\", values = [{tiny}, 1.5, 2.0] }}"),
            )],
        );
        let e = refusal(&text, 5);
        assert!(e.contains("agents.inertia"), "{tiny}: {e}");
    }
}
