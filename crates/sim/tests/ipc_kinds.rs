//! The non-attitude kinds over iceoryx2: the bundled single-integrator and unicycle
//! scenarios give the same recording, bit for bit, in process, as iceoryx2 threads and
//! as supervised iceoryx2 processes (`formation run --transport iceoryx2 [--processes]`),
//! and a pursuit ends at capture after the same step over all of them.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss
)]

use std::path::Path;
use std::process::Command;

use formation_sim::sample::RunLog;
use formation_sim::scenario::bundled;
use formation_sim::transport::iceoryx2::Domain;

/// `formation run FILE --record OUT ARGS…`, the recording read back.
fn record(file: &Path, out: &Path, args: &[&str]) -> RunLog {
    let output = Command::new(env!("CARGO_BIN_EXE_formation"))
        .arg("run")
        .arg(file)
        .args(args)
        .arg("--record")
        .arg(out)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    formation_sim::record::read(out).unwrap()
}

/// The bundled scenario `name`, cut to `duration` seconds, through the three exchanges.
fn check(name: &str, duration: &str) {
    let text = bundled(name).unwrap();
    let line = text.lines().find(|l| l.starts_with("duration =")).unwrap();
    let text = text.replace(line, &format!("duration = {duration}"));
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();

    let inproc = record(&file, &dir.path().join("inproc.mcap"), &[]);
    assert!(inproc.agents.iter().all(|a| a.len() > 10));
    let threads_domain = Domain::unique("fmt_kt").unwrap();
    let threads = record(
        &file,
        &dir.path().join("threads.mcap"),
        &[
            "--transport",
            "iceoryx2",
            "--domain",
            threads_domain.prefix(),
        ],
    );
    let processes_domain = Domain::unique("fmt_kp").unwrap();
    let processes = record(
        &file,
        &dir.path().join("processes.mcap"),
        &[
            "--transport",
            "iceoryx2",
            "--processes",
            "--domain",
            processes_domain.prefix(),
        ],
    );
    for (how, log) in [("threads", &threads), ("processes", &processes)] {
        assert_eq!(log.agents, inproc.agents, "{name} over iceoryx2 {how}");
        assert_eq!(log.network, inproc.network, "{name} over iceoryx2 {how}");
        assert_eq!(log.events, inproc.events, "{name} over iceoryx2 {how}");
    }
}

#[test]
fn single_integrators_over_iceoryx2_threads_and_processes_are_bit_identical_to_in_process() {
    check("consensus_ring6_single_integrators", "4.0");
}

#[test]
fn unicycles_over_iceoryx2_threads_and_processes_are_bit_identical_to_in_process() {
    check("unicycles_circle4", "8.0");
}

/// A pursuit that captures within seconds: the analytic sign law (4.139) from 3 m.
const PURSUIT: &str = r#"
name = "pursuit"
duration = 60.0
step = 0.01
[agents]
kind = "camouflage"
capture_radius = 0.05
chaser = { speed = 0.2, position = [0.0, 0.0], heading = 0.5 }
evader = { speed = 0.1, position = [2.4, 1.8], heading = 1.5707963267948966, turn = [{ amplitude = 1.0, frequency = 0.1 }] }
[graph]
kind = "line"
[law]
kind = "analytic"
gain = 10.0
robustness = { kind = "sign", gain = 2.0, bound = 1.0 }
[record]
every = 7
"#;

/// `formation run FILE --summary OUT ARGS…`, the summary read back as JSON.
fn summary(file: &Path, out: &Path, args: &[&str]) -> serde_json::Value {
    let output = Command::new(env!("CARGO_BIN_EXE_formation"))
        .arg("run")
        .arg(file)
        .args(args)
        .arg("--summary")
        .arg(out)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        String::from_utf8_lossy(&output.stdout).contains("captured at "),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stdout)
    );
    serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap()
}

#[test]
fn a_pursuit_ends_at_capture_after_the_same_step_in_process_and_over_iceoryx2() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("pursuit.toml");
    std::fs::write(&file, PURSUIT).unwrap();
    let threads_domain = Domain::unique("fmt_ct").unwrap();
    let processes_domain = Domain::unique("fmt_cp").unwrap();
    let exchanges: [(&str, Vec<&str>); 4] = [
        ("one thread", vec![]),
        ("two threads", vec!["--threads", "2"]),
        (
            "iceoryx2 threads",
            vec![
                "--transport",
                "iceoryx2",
                "--domain",
                threads_domain.prefix(),
            ],
        ),
        (
            "iceoryx2 processes",
            vec![
                "--transport",
                "iceoryx2",
                "--processes",
                "--domain",
                processes_domain.prefix(),
            ],
        ),
    ];
    let mut first: Option<(RunLog, serde_json::Value)> = None;
    for (k, (how, args)) in exchanges.iter().enumerate() {
        let log = record(&file, &dir.path().join(format!("{k}.mcap")), args);
        let s = summary(&file, &dir.path().join(format!("{k}.json")), args);
        // THEN the run ends at capture, one step after it, not interrupted
        let ended = &s["ended"];
        assert_eq!(ended["kind"], "captured", "{how}: {s}");
        assert_eq!(ended["agent"], 0, "{how}");
        assert_eq!(s["interrupted"], false, "{how}");
        let at = ended["time"].as_f64().unwrap();
        let steps = s["counts"]["steps"].as_u64().unwrap();
        assert_eq!(steps, (at / 0.01).round() as u64 + 1, "{how}");
        assert!(steps < 6000, "{how}: {steps}");
        assert_eq!(
            log.events.iter().filter(|e| e.kind == "captured").count(),
            1,
            "{how}: {:?}",
            log.events
        );
        // AND every exchange gives the same run, bit for bit
        match &first {
            None => first = Some((log, s)),
            Some((log0, s0)) => {
                assert_eq!(&log.agents, &log0.agents, "{how}");
                assert_eq!(&log.network, &log0.network, "{how}");
                assert_eq!(&log.events, &log0.events, "{how}");
                assert_eq!(&s["ended"], &s0["ended"], "{how}");
                assert_eq!(&s["counts"], &s0["counts"], "{how}");
            }
        }
    }
}
