//! A run that stops early — dropped recorder, panic, Ctrl-C — still leaves a finished,
//! indexed recording.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers may fail loudly"
)]

#[allow(dead_code, reason = "shared with the example and other tests")]
mod record_support;

use std::path::Path;

use formation_sim::record::{self, RecordOptions, Recorder};
use record_support::synthetic::{AGENTS, agent_sample, network_sample, synthetic_scenario};

/// Asserts the file has a summary with statistics and chunk indexes, and returns the
/// number of network samples read back.
fn assert_indexed(path: &Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("the recording was finished: it has a summary");
    assert!(summary.stats.is_some());
    assert!(!summary.chunk_indexes.is_empty());
    let log = record::read(path).unwrap();
    for series in &log.agents {
        assert_eq!(series.len(), log.network.len());
    }
    log.network.len()
}

/// A recorder of the synthetic run at `path`.
fn recorder(path: &Path) -> Recorder {
    Recorder::for_scenario(path, &synthetic_scenario(), &RecordOptions::default()).unwrap()
}

fn record_steps(recorder: &mut Recorder, steps: u32) {
    for i in 0..steps {
        let agents: Vec<_> = (0..AGENTS).map(|k| agent_sample(k, i)).collect();
        recorder
            .record_instant(&agents, &network_sample(i))
            .unwrap();
    }
}

#[test]
fn given_a_recorder_dropped_without_finish_then_the_file_is_indexed() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dropped.mcap");
    {
        let mut recorder = recorder(&path);
        record_steps(&mut recorder, 40);
    }
    assert_eq!(assert_indexed(&path), 40);
}

#[test]
fn given_a_panic_mid_run_then_the_file_is_indexed() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("panicked.mcap");
    let result = std::panic::catch_unwind(|| {
        let mut recorder = recorder(&path);
        record_steps(&mut recorder, 25);
        panic!("the run failed");
    });
    assert!(result.is_err());
    assert_eq!(assert_indexed(&path), 25);
}

#[test]
fn given_the_interrupt_flag_twice_then_it_is_the_same_flag() {
    let a = record::interrupt_flag().unwrap();
    let b = record::interrupt_flag().unwrap();
    assert!(std::sync::Arc::ptr_eq(&a, &b));
}

/// Environment variable telling the child process where to record.
const CHILD_ENV: &str = "FORMATION_SIM_INTERRUPT_CHILD";

/// The child process of the Ctrl-C test: records until Ctrl-C, then finishes.
#[test]
#[ignore = "run as a child process by the Ctrl-C test"]
fn interrupt_child() {
    use std::io::Write;
    use std::sync::atomic::Ordering;
    let Some(path) = std::env::var_os(CHILD_ENV) else {
        return;
    };
    let stop = record::interrupt_flag().unwrap();
    let mut recorder = recorder(Path::new(&path));
    // Bounded: under a minute if no signal ever arrives.
    for i in 0..30_000 {
        if stop.load(Ordering::SeqCst) {
            break;
        }
        record_steps_from(&mut recorder, i);
        if i == 10 {
            println!();
            println!("recording");
            std::io::stdout().flush().unwrap();
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    assert!(stop.load(Ordering::SeqCst), "no Ctrl-C arrived");
    recorder.finish().unwrap();
    println!("finished");
}

fn record_steps_from(recorder: &mut Recorder, i: u32) {
    for k in 0..AGENTS {
        recorder.record_agent(&agent_sample(k, i)).unwrap();
    }
    recorder.record_network(&network_sample(i)).unwrap();
}

#[cfg(unix)]
#[test]
fn given_ctrl_c_during_a_run_then_the_run_stops_and_the_file_is_indexed() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("interrupted.mcap");
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "--ignored",
            "--exact",
            "interrupt_child",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_ENV, &path)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let started = lines
        .by_ref()
        .map_while(Result::ok)
        .any(|l| l.contains("recording"));
    assert!(started, "the child did not start recording");

    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    // Read to the end so that the child never writes into a closed pipe.
    let rest: Vec<String> = lines.map_while(Result::ok).collect();
    let finished = rest.iter().any(|l| l.contains("finished"));
    let exit = child.wait().unwrap();
    assert!(
        finished && exit.success(),
        "the child did not finish cleanly: {exit}"
    );
    assert!(assert_indexed(&path) > 10);
}
