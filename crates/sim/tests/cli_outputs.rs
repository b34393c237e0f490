//! The files `formation run` writes: every path is checked before the run (one line,
//! exit 2, within seconds even for a run of hours), outputs are distinct from each other
//! and from the scenario, a finished file appears under its name only when complete,
//! and a closed standard output (`| head`) is no failure.
#![allow(clippy::unwrap_used, clippy::panic)] // test helpers

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// 4 agents on a ring for 10⁶ steps: a run that would take minutes.
const LONG: &str = include_str!("data/long_ring4.toml");

fn formation(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `formation run LONG ARGS…` refused at once: exit 2, one line holding every needle,
/// and no file left in `dir` but the scenario.
fn assert_refused_before_the_run(dir: &Path, args: &[&str], needles: &[&str]) {
    let scenario = dir.join("long.toml");
    std::fs::write(&scenario, LONG).unwrap();
    let mut all = vec!["run", scenario.to_str().unwrap()];
    all.extend_from_slice(args);
    let started = Instant::now();
    let o = formation(&all);
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "{:?}",
        started.elapsed()
    );
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let err = stderr(&o);
    assert_eq!(err.lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "{err} lacks {n}");
    }
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "long.toml")
        .collect();
    assert!(left.is_empty(), "{left:?}");
    assert_eq!(std::fs::read_to_string(&scenario).unwrap(), LONG);
}

#[test]
fn an_output_in_a_missing_directory_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    for flag in ["--record", "--summary", "--plot"] {
        let ext = if flag == "--plot" { "png" } else { "out" };
        let path = dir.path().join(format!("no/such/dir/x.{ext}"));
        assert_refused_before_the_run(
            dir.path(),
            &[flag, path.to_str().unwrap()],
            &[flag, "no directory"],
        );
    }
}

#[test]
fn two_outputs_naming_one_file_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.out");
    let x = x.to_str().unwrap();
    assert_refused_before_the_run(
        dir.path(),
        &["--record", x, "--summary", x],
        &["--record", "--summary", "both name"],
    );
}

#[test]
fn an_output_naming_the_scenario_file_is_refused_and_the_scenario_kept() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("long.toml");
    assert_refused_before_the_run(
        dir.path(),
        &["--record", scenario.to_str().unwrap()],
        &["--record", "scenario file itself"],
    );
}

#[test]
fn a_device_or_a_directory_as_output_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    assert_refused_before_the_run(
        dir.path(),
        &["--summary", "/dev/full"],
        &["--summary", "/dev/full", "not a regular file"],
    );
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let scenario = dir.path().join("long.toml");
    let o = formation(&[
        "run",
        scenario.to_str().unwrap(),
        "--record",
        sub.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
}

#[test]
fn a_plot_of_an_unknown_format_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("plot.txt");
    assert_refused_before_the_run(dir.path(), &["--plot", p.to_str().unwrap()], &["plot.txt"]);
}

#[test]
fn a_missing_scenario_path_is_no_bundled_scenario() {
    let o = formation(&["run", "/no/such/dir/tree13.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no such file"), "{}", stderr(&o));
    let o = formation(&["validate", "tree13.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn outputs_appear_complete_under_their_names_and_nothing_else_is_left() {
    let dir = tempfile::tempdir().unwrap();
    let (rec, plot, summary) = (
        dir.path().join("run.mcap"),
        dir.path().join("run.png"),
        dir.path().join("run.json"),
    );
    let o = formation(&[
        "run",
        "consensus_ring6_single_integrators",
        "--record",
        rec.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "--summary",
        summary.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(formation_sim::record::read(&rec).is_ok());
    assert!(std::fs::read(&plot).unwrap().starts_with(b"\x89PNG"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert!(json.is_object());
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["run.json", "run.mcap", "run.png"]);
}

/// Runs `formation ARGS` with its standard output closed at once, as `| head -0` does.
fn with_stdout_closed(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

#[test]
fn a_closed_standard_output_is_no_failure_and_the_files_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let summary = dir.path().join("s.json");
    let o = with_stdout_closed(&["run", "tree13", "--summary", summary.to_str().unwrap()]);
    assert!(o.status.success(), "{:?}: {}", o.status, stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    assert!(summary.is_file());
    let o = with_stdout_closed(&["list"]);
    assert!(o.status.success(), "{:?}: {}", o.status, stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}
