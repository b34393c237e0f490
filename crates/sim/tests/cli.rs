//! The `formation` binary: listing, validation, runs, sweeps, and one clear error line
//! with exit code 2 for each kind of bad scenario.
#![allow(clippy::unwrap_used, clippy::panic)] // test helpers

use std::path::Path;
use std::process::{Command, Output};

fn formation(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The temporary file a run writes its output `stem.*` to until it is complete
/// (`.stem.partial-XXXXXX.ext`), or a path that does not exist.
fn partial(dir: &Path, stem: &str) -> std::path::PathBuf {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name().is_some_and(|n| {
                n.to_string_lossy()
                    .starts_with(&format!(".{stem}.partial-"))
            })
        })
        .unwrap_or_else(|| dir.join("none"))
}

/// Sends SIGINT to a running `formation` once and waits (at most 2 min) for it to exit.
fn interrupt(mut child: std::process::Child) -> std::process::Output {
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            child.kill().unwrap();
            panic!("the run did not stop on SIGINT");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

const GOOD: &str = r#"name = "small"
seed = 5
duration = 1.0
step = 0.01

[agents]
kind = "rigid_body"
count = 4
inertia = { kind = "principal", values = [1.0, 1.5, 2.0] }
attitude = { kind = "uniform" }

[graph]
kind = "ring"

[law]
kind = "optimal_norm_adaptive"
mu = 5.0
alpha = 1.0
"#;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

/// Runs `validate` and `run` on a bad scenario: both exit 2 with exactly one line on
/// stderr that contains every `needle`.
fn assert_bad(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "bad.toml", text);
    for cmd in ["validate", "run"] {
        let o = formation(&[cmd, &path]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{cmd}: not one line: {err:?}"
        );
        for n in needles {
            assert!(err.contains(n), "{cmd}: {err:?} lacks {n:?}");
        }
    }
}

#[test]
fn unknown_key_is_one_line_naming_the_key_and_exit_2() {
    assert_bad(
        &GOOD.replace("alpha = 1.0", "alpha = 1.0\ngamma = 2.0"),
        &["law.gamma", "unknown key", "alpha"],
    );
    assert_bad(
        &GOOD.replace("alpha = 1.0", "alpah = 1.0"),
        &["law.alpah", "unknown key", "(did you mean `alpha`?)"],
    );
}

#[test]
fn wrong_type_is_one_line_naming_path_value_and_expectation_and_exit_2() {
    assert_bad(
        &GOOD.replace("count = 4", "count = \"four\""),
        &["agents.count", "\"four\"", "expected"],
    );
}

#[test]
fn disconnected_graph_is_one_line_and_exit_2() {
    let text = GOOD.replace(
        "kind = \"ring\"",
        "kind = \"edges\"\nedges = [[0, 1], [2, 3]]",
    );
    assert_bad(&text, &["graph", "connected"]);
}

#[test]
fn negative_step_is_one_line_naming_the_value_and_exit_2() {
    assert_bad(
        &GOOD.replace("step = 0.01", "step = -0.01"),
        &["step", "-0.01", "positive"],
    );
}

#[test]
fn gain_rejected_by_the_core_is_one_line_and_exit_2() {
    // μ l = 0.1 < 1/(2α) = 0.5: the core's try_new refuses it (Theorem 3.2)
    assert_bad(&GOOD.replace("mu = 5.0", "mu = 0.1"), &["law.mu", "1/(2α)"]);
}

#[test]
fn missing_file_is_exit_2() {
    let o = formation(&["run", "no-such-scenario.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no such file"));
}

#[test]
fn list_names_every_bundled_scenario_and_each_validates() {
    let o = formation(&["list"]);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let names: Vec<_> = out
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert!(names.len() >= 10, "{out}");
    assert!(names.contains(&"fig3_11_tree13_optimal_adaptive"));
    for n in names {
        let v = formation(&["validate", n]);
        assert!(v.status.success(), "{n}: {}", stderr(&v));
        let out = String::from_utf8_lossy(&v.stdout).into_owned();
        assert!(out.starts_with(&format!("{n}: ok — ")), "{out}");
    }
}

#[test]
fn run_writes_a_summary_and_two_runs_are_identical() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "good.toml", GOOD);
    let s1 = dir.path().join("s1.json");
    let s2 = dir.path().join("s2.json");
    for s in [&s1, &s2] {
        let o = formation(&[
            "run",
            &path,
            "--summary",
            s.to_str().unwrap(),
            "--transport",
            "inproc",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let a = std::fs::read_to_string(&s1).unwrap();
    assert_eq!(a, std::fs::read_to_string(&s2).unwrap());
    let v: serde_json::Value = serde_json::from_str(&a).unwrap();
    assert_eq!(v["counts"]["agents"], 4);
    assert_eq!(v["counts"]["steps"], 100);
    let d = &v["metrics"]["disagreement"];
    assert!(d["final"].as_f64().unwrap() < d["initial"].as_f64().unwrap());
    assert_eq!(v["kind"], "rigid_body");
    assert_eq!(v["agents"].as_array().unwrap().len(), 4);
    // no wall-clock in the summary
    assert!(!a.contains("elapsed") && !a.contains("wall"));
}

#[test]
fn sweep_tabulates_every_seed() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "good.toml", GOOD);
    let o = formation(&["sweep", &path, "--seeds", "3", "--threads", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    for seed in ["5", "6", "7"] {
        assert!(
            out.lines()
                .any(|l| l.split_whitespace().next() == Some(seed)),
            "{out}"
        );
    }
    assert!(out.contains("converged"), "{out}");
}

#[test]
fn bundled_tree_records_and_plots_and_recordings_are_identical_across_runs() {
    // The README's main command, from a directory without the scenarios.
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = Vec::new();
    for i in 0..2 {
        let rec = dir.path().join(format!("r{i}.mcap"));
        let png = dir.path().join(format!("p{i}.png"));
        let svg = dir.path().join(format!("p{i}.svg"));
        let sum = dir.path().join(format!("s{i}.json"));
        let plot = if i == 0 { &png } else { &svg };
        let o = Command::new(env!("CARGO_BIN_EXE_formation"))
            .current_dir(dir.path())
            .args(["run", "fig3_11_tree13_optimal_adaptive", "--record"])
            .arg(&rec)
            .arg("--plot")
            .arg(plot)
            .arg("--summary")
            .arg(&sum)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(std::fs::metadata(plot).unwrap().len() > 10_000);
        let log = formation_sim::record::read(&rec).unwrap();
        assert_eq!(log.agents.len(), 13);
        assert_eq!(log.network.len(), 1201);
        assert!(
            log.agents
                .iter()
                .all(|a| a.len() == 1201 && a[0].estimates.len() == 9)
        );
        bytes.push((std::fs::read(&rec).unwrap(), std::fs::read(&sum).unwrap()));
    }
    assert!(
        bytes[0] == bytes[1],
        "recordings or summaries differ between runs"
    );
}

#[test]
fn a_step_too_long_for_the_gains_is_refused_before_the_run() {
    // μ = 5000 with h = 0.1 s: RK4 is far outside its stability region, which the
    // validation finds before the run (it used to diverge at run time).
    let dir = tempfile::tempdir().unwrap();
    let text = GOOD
        .replace("mu = 5.0", "mu = 5000.0")
        .replace("step = 0.01", "step = 0.1");
    let path = write(dir.path(), "diverge.toml", &text);
    let sum = dir.path().join("s.json");
    let o = formation(&["run", &path, "--summary", sum.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("step: 0.1, expected a step ≤ 5.56e-4 s") && err.contains("`law.mu`"),
        "{err}"
    );
    assert!(!sum.exists());
    assert_bad(&text, &["step", "law.mu", "RK4"]);
}

/// A run of 4 agents long enough (10⁶ steps) to be interrupted well before it ends.
const LONG: &str = include_str!("data/long_ring4.toml");

#[cfg(unix)]
#[test]
fn sigint_mid_run_exits_130_with_a_readable_recording_and_quiet_stderr() {
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "long.toml", LONG);
    let rec = dir.path().join("long.mcap");
    let mut child = Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(["run", &path, "--record"])
        .arg(&rec)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // GIVEN a run that has been recording for a while (the handler is installed
    // before the recording is created, and chunks have reached the file, which has
    // its temporary name until the run ends)
    let deadline = Instant::now() + Duration::from_secs(120);
    while std::fs::metadata(partial(dir.path(), "long")).map_or(0, |m| m.len()) < 256 * 1024 {
        assert!(child.try_wait().unwrap().is_none(), "run ended early");
        assert!(Instant::now() < deadline, "the recording never grew");
        std::thread::sleep(Duration::from_millis(20));
    }
    // WHEN it receives SIGINT
    let o = interrupt(child);
    let err = stderr(&o);
    // THEN it exits 130, says so in one line, and draws no progress bar on a pipe
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err:?}");
    assert!(
        !err.contains('\u{1b}') && !err.contains('\r'),
        "terminal codes on a pipe: {err:?}"
    );
    assert!(err.lines().count() <= 3, "{err:?}");
    // AND the recording is finished: it opens and holds a prefix of the run
    let log = formation_sim::record::read(&rec).unwrap();
    assert_eq!(log.agents.len(), 4);
    let n = log.network.len();
    assert!(n > 1 && n < 1_000_001, "{n} samples");
    assert!(log.agents.iter().all(|a| a.len() == n));
}

#[cfg(unix)]
#[test]
fn sigint_mid_threaded_run_exits_130_with_a_finished_recording() {
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "long.toml", LONG);
    let rec = dir.path().join("long.mcap");
    let sum = dir.path().join("long.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(["run", &path, "--threads", "2", "--record"])
        .arg(&rec)
        .arg("--summary")
        .arg(&sum)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // GIVEN a run on two agent threads under way (the recording, created after the
    // handler is installed, exists)
    let deadline = Instant::now() + Duration::from_secs(120);
    while !partial(dir.path(), "long").exists() {
        assert!(child.try_wait().unwrap().is_none(), "run ended early");
        assert!(Instant::now() < deadline, "the recording was never created");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    assert!(child.try_wait().unwrap().is_none(), "run ended early");
    // WHEN it receives SIGINT (once: a second one would exit at once)
    let o = interrupt(child);
    let err = stderr(&o);
    // THEN it stops between steps and exits 130, saying so
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err:?}");
    // AND the summary says it was interrupted, after some but not all steps
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&sum).unwrap()).unwrap();
    assert_eq!(v["interrupted"], true);
    let steps = v["counts"]["steps"].as_u64().unwrap();
    assert!((1..1_000_000).contains(&steps), "{steps} steps");
    // AND the recording is finished and indexed: it opens and holds a prefix of the
    // run, every agent stopped after the same step
    let log = formation_sim::record::read(&rec).unwrap();
    assert_eq!(log.agents.len(), 4);
    let n = log.network.len();
    assert!(n > 1 && n < 100_001, "{n} samples");
    assert!(log.agents.iter().all(|a| a.len() == n));
    assert_eq!(v["counts"]["samples"].as_u64().unwrap(), n as u64);
}

#[test]
fn threads_give_the_same_summary_as_one_thread() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "small.toml", GOOD);
    let mut sums = Vec::new();
    for threads in ["1", "3"] {
        let sum = dir.path().join(format!("s{threads}.json"));
        let o = Command::new(env!("CARGO_BIN_EXE_formation"))
            .args(["run", &path, "--threads", threads, "--summary"])
            .arg(&sum)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        sums.push(std::fs::read(&sum).unwrap());
    }
    assert!(!sums[0].is_empty());
    assert!(
        sums[0] == sums[1],
        "summaries differ between 1 and 3 threads"
    );
}

#[test]
fn threads_record_the_same_mcap_as_one_thread() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "small.toml", GOOD);
    let mut bytes = Vec::new();
    for threads in ["1", "2"] {
        let rec = dir.path().join(format!("r{threads}.mcap"));
        let o = Command::new(env!("CARGO_BIN_EXE_formation"))
            .args(["run", &path, "--threads", threads, "--record"])
            .arg(&rec)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(formation_sim::record::read(&rec).unwrap().agents.len(), 4);
        bytes.push(std::fs::read(&rec).unwrap());
    }
    assert!(
        bytes[0] == bytes[1],
        "recordings differ between 1 and 2 threads"
    );
}

#[test]
fn zero_threads_is_a_usage_error() {
    let o = formation(&["run", "tree13", "--threads", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn tracking_law_on_rigid_body_agents_is_one_line_naming_law_kind_and_exit_2() {
    let text = GOOD.replace(
        "[law]\nkind = \"optimal_norm_adaptive\"\nmu = 5.0\nalpha = 1.0\n",
        "[law]\nkind = \"geometric_tracking\"\nweight = [1.0, 1.5, 2.0]\nb1 = 100.0\nd1 = 200.0\nsigma_min = 30.0\nsigma_max = 65.0\nk = [500.0, 1e-3]\nadaptation = { kind = \"gradient\" }\ninitial_estimate = [45.0, 45.0, 45.0]\n",
    );
    assert_bad(&text, &["law.kind", "geometric_tracking", "\"rigid_body\""]);
}

/// Built without the `iceoryx2` feature, the shared-memory transport is refused with
/// exit 2 and one line naming the feature, before any output file is written.
#[cfg(not(feature = "iceoryx2"))]
#[test]
fn iceoryx2_transport_without_the_feature_is_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = write(dir.path(), "good.toml", GOOD);
    let rec = dir.path().join("run.mcap");
    let rec = rec.to_str().unwrap();
    for extra in [&[][..], &["--processes"][..]] {
        let mut args = vec!["run", scenario.as_str(), "--transport", "iceoryx2"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--record", rec]);
        let o = formation(&args);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("`iceoryx2` feature"), "{err}");
        assert!(!Path::new(rec).exists());
    }
    // The in-process transport works as usual.
    let o = formation(&["run", scenario.as_str()]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn tracking_runs_plot_their_tracking_errors_under_their_own_names() {
    let dir = tempfile::tempdir().unwrap();
    // GIVEN each bundled scenario of the tracking law (3.108)
    for name in [
        "tracking_fuel_depletion",
        "tracking_fuel_depletion_gradient",
        "tracking_fuel_depletion_sigma",
        "tracking_moving_mass",
    ] {
        let svg = dir.path().join(format!("{name}.svg"));
        let png = dir.path().join(format!("{name}.png"));
        let paths: &[&Path] = if name == "tracking_fuel_depletion" {
            &[&svg, &png]
        } else {
            &[&svg]
        };
        for path in paths {
            // WHEN it is run with a plot
            let o = Command::new(env!("CARGO_BIN_EXE_formation"))
                .args(["run", name, "--plot"])
                .arg(path)
                .output()
                .unwrap();
            assert!(o.status.success(), "{name}: {}", stderr(&o));
            // THEN the figure is written
            assert!(std::fs::metadata(path).unwrap().len() > 1000, "{name}");
        }
        // AND its panels are titled with what they show: Ψ (3.101), ‖e_ω‖ (3.100), V (3.106)
        let text = std::fs::read_to_string(&svg).unwrap();
        for title in [
            "Attitude tracking error Ψ (3.101)",
            "Angular velocity tracking error ‖e_ω‖ (3.100)",
            "Lyapunov function V (3.106)",
            "Body rate ω₁",
            name,
        ] {
            assert!(text.contains(title), "{name}: no {title:?} in the figure");
        }
        // AND no synchronization wording is left
        assert!(!text.to_lowercase().contains("disagreement"), "{name}");
        assert!(!text.contains("Ω_d"), "{name}");
    }
}

#[test]
fn bad_moving_mass_is_one_line_naming_key_and_value_and_exit_2() {
    let text = formation_sim::scenario::bundled("tracking_moving_mass")
        .unwrap()
        .replace("mass = 5.0", "mass = -5.0");
    assert_bad(&text, &["agents.moving_mass.mass", "-5", "positive mass"]);
}
