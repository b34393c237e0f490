//! The non-attitude kinds over iceoryx2: the bundled single-integrator and unicycle
//! scenarios give the same recording, bit for bit, in process, as iceoryx2 threads and
//! as supervised iceoryx2 processes (`formation run --transport iceoryx2 [--processes]`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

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
