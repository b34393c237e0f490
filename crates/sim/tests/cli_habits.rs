//! The command line's habits: a scenario from standard input (`-`), `--quiet`, shell
//! completions, numbers rounded to a few significant digits, plain wording (`never
//! settled`, `1 agent`), and `--processes` without `--transport iceoryx2` refused.
#![allow(clippy::unwrap_used, clippy::panic)] // test helpers

mod cli_support;
use cli_support::{RING4, formation, stderr, stdout};

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

/// `formation ARGS…` with `input` on its standard input.
fn formation_with_input(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(input.as_bytes()).unwrap();
    drop(stdin);
    child.wait_with_output().unwrap()
}

/// The names of the files in `dir`.
fn files_in(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

/// The significant digits of a number written as `text` (`1.6300000000000001` has
/// 17, `2.314430e1` has 7, `0.0123` has 3).
fn significant_digits(text: &str) -> usize {
    let mantissa = text.split(['e', 'E']).next().unwrap_or("");
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let trimmed = digits.trim_start_matches('0');
    if mantissa.contains('.') {
        trimmed.len()
    } else {
        trimmed.trim_end_matches('0').len().max(1)
    }
}

/// Every number with a fraction or an exponent in `text`.
fn decimals(text: &str) -> Vec<String> {
    text.split(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-')))
        .map(|t| t.trim_matches(|c| c == '.' || c == '-'))
        .filter(|t| t.parse::<f64>().is_ok() && (t.contains('.') || t.contains('e')))
        .map(str::to_owned)
        .collect()
}

#[test]
fn a_scenario_is_read_from_standard_input_by_dash() {
    let o = formation_with_input(&["validate", "-"], RING4);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("stdin: ok — 4 rigid_body agents"),
        "{}",
        stdout(&o)
    );
    let dir = tempfile::tempdir().unwrap();
    let sum = dir.path().join("s.json");
    let o = formation_with_input(&["run", "-", "--summary", sum.to_str().unwrap()], RING4);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).starts_with("small: "), "{}", stdout(&o));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sum).unwrap()).unwrap();
    assert_eq!(v["counts"]["agents"], 4);
}

#[test]
fn a_bad_scenario_on_standard_input_is_one_line_naming_stdin_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let sum = dir.path().join("s.json");
    let bad = RING4.replace("mu = 5.0", "mu = -5.0");
    for args in [
        vec!["validate", "-"],
        vec!["run", "-", "--summary", sum.to_str().unwrap()],
    ] {
        let o = formation_with_input(&args, &bad);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.starts_with("error: stdin: law.mu"), "{err}");
    }
    assert!(
        files_in(dir.path()).is_empty(),
        "{:?}",
        files_in(dir.path())
    );
}

#[test]
fn quiet_prints_no_report_lines_but_still_writes_the_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("good.toml");
    std::fs::write(&path, RING4).unwrap();
    let sum = dir.path().join("s.json");
    let o = formation(&[
        "run",
        path.to_str().unwrap(),
        "--quiet",
        "--summary",
        sum.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stdout(&o), "");
    assert_eq!(stderr(&o), "");
    assert!(sum.is_file());
    // Before the command too, and for `validate`.
    let o = formation(&["-q", "validate", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!((stdout(&o).as_str(), stderr(&o).as_str()), ("", ""));
}

#[test]
fn quiet_still_prints_errors() {
    let o = formation_with_input(
        &["run", "-", "--quiet"],
        &RING4.replace("count = 4", "count = \"four\""),
    );
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("agents.count"), "{err}");
}

#[test]
fn completions_are_printed_for_bash_zsh_and_fish() {
    for shell in ["bash", "zsh", "fish"] {
        let o = formation(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{shell}: {}", stderr(&o));
        let script = stdout(&o);
        assert!(script.contains("formation"), "{shell}");
        for word in ["validate", "completions", "record", "quiet"] {
            assert!(script.contains(word), "{shell} lacks {word}");
        }
    }
    let o = formation(&["completions", "tcsh"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn numbers_are_printed_rounded() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("good.toml");
    // A duration and a step whose ratio and sample times are not exact in binary.
    std::fs::write(
        &path,
        RING4
            .replace("duration = 1.0", "duration = 2.1")
            .replace("step = 0.01", "step = 0.003"),
    )
    .unwrap();
    for cmd in ["validate", "run"] {
        let o = formation(&[cmd, path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let text = stdout(&o) + &stderr(&o);
        for n in decimals(&text) {
            assert!(significant_digits(&n) <= 6, "{cmd}: {n} in {text}");
        }
    }
}

#[test]
fn the_digit_count_of_the_test_is_right() {
    assert_eq!(significant_digits("1.6300000000000001"), 17);
    assert_eq!(significant_digits("2.314430e1"), 7);
    assert_eq!(significant_digits("0.0123"), 3);
    assert_eq!(significant_digits("1.63"), 3);
    assert_eq!(
        decimals("at 1.6300000000000001 s, 2.3e-5 → 4; (3.67)+(3.73)"),
        ["1.6300000000000001", "2.3e-5", "3.67", "3.73"]
    );
}

#[test]
fn a_run_that_never_settles_says_so_plainly() {
    // 0.05 s is far too short for the rate error to fall below its tolerance.
    let o = formation_with_input(
        &["run", "-"],
        &RING4.replace("duration = 1.0", "duration = 0.05"),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("never settled (rate ≤ 0.05)"), "{out}");
    assert!(!out.contains("at never"), "{out}");
}

#[test]
fn one_agent_is_one_agent() {
    let one = RING4
        .replace("count = 4", "count = 1")
        .replace("kind = \"ring\"", "kind = \"line\"");
    let o = formation_with_input(&["validate", "-"], &one);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("ok — 1 rigid_body agent, 0 edges,"), "{out}");
    let o = formation_with_input(&["run", "-"], &one);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("steps × 1 agent in"), "{}", stderr(&o));
}

#[test]
fn processes_without_the_iceoryx2_transport_are_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("good.toml");
    std::fs::write(&path, RING4).unwrap();
    let sum = dir.path().join("s.json");
    for extra in [&[][..], &["--transport", "inproc"][..]] {
        let mut args = vec![
            "run",
            path.to_str().unwrap(),
            "--processes",
            "--summary",
            sum.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = formation(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = stderr(&o);
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("--processes") && err.contains("--transport iceoryx2"),
            "{err}"
        );
        assert!(stdout(&o).is_empty(), "{}", stdout(&o));
    }
    assert_eq!(files_in(dir.path()), ["good.toml"]);
}
