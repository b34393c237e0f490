//! A recording cut short — at any byte, as a killed process or a power loss leaves it —
//! is rewritten by `formation recover` into a finished, indexed file holding every
//! complete chunk: never more messages than were written, more the later the cut.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // test helpers

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use formation_sim::record::{self, RecordOptions, Recorder, recover};
use formation_sim::runner::Runner;
use formation_sim::scenario::{Scenario, bundled};

/// A real run (tree13, 2 s) recorded in chunks of 16 KiB: dozens of chunks.
fn recording(dir: &Path) -> (PathBuf, u64) {
    let mut scenario = Scenario::from_toml(bundled("tree13").unwrap()).unwrap();
    scenario.duration = 2.0;
    let runner = Runner::new(scenario).unwrap();
    let path = dir.join("run.mcap");
    let options = RecordOptions {
        chunk_size: 16 * 1024,
        ..RecordOptions::default()
    };
    let mut recorder = Recorder::for_scenario(&path, runner.scenario(), &options).unwrap();
    runner.run(&mut recorder).unwrap();
    let stats = recorder.finish().unwrap();
    (path, stats.messages)
}

/// Messages of a finished file, counted by streaming it, and its summary's count.
fn counts(path: &Path) -> (u64, u64) {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("the recovered file is finished: it has a summary");
    assert!(
        !summary.chunk_indexes.is_empty() || summary.stats.as_ref().unwrap().message_count == 0
    );
    let mut streamed = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        m.unwrap();
        streamed += 1;
    }
    (streamed, summary.stats.unwrap().message_count)
}

#[test]
fn a_recording_cut_anywhere_recovers_its_complete_chunks_monotonically() {
    let dir = tempfile::tempdir().unwrap();
    let (path, written) = recording(dir.path());
    let bytes = std::fs::read(&path).unwrap();
    let len = bytes.len();
    assert!(len > 200_000, "{len}: too few chunks to cut");
    // Short of the magic and header: nothing to recover, a typed error.
    let cut = dir.path().join("cut.mcap");
    let out = dir.path().join("out.mcap");
    for at in [0, 5, 8, 12] {
        std::fs::write(&cut, &bytes[..at]).unwrap();
        let e = recover(&cut, &out).unwrap_err();
        assert!(
            matches!(e.kind, record::RecordErrorKind::Mcap(_)),
            "{at}: {e}"
        );
    }
    let mut offsets: Vec<usize> = (1..48).map(|i| i * len / 48).collect();
    offsets.extend([64, 4096, len - 1, len]);
    offsets.sort_unstable();
    let mut last = 0;
    for at in offsets {
        std::fs::write(&cut, &bytes[..at]).unwrap();
        assert!(at == len || record::read(&cut).is_err());
        let kept = recover(&cut, &out).unwrap();
        let (streamed, indexed) = counts(&out);
        assert_eq!(streamed, kept.messages, "cut at {at}");
        assert_eq!(indexed, kept.messages, "cut at {at}");
        assert!(kept.messages <= written, "cut at {at}: {kept}");
        assert!(kept.messages >= last, "cut at {at}: {kept} after {last}");
        assert!(kept.bytes_kept <= at as u64);
        last = kept.messages;
        if kept.complete {
            // Cut in the summary, after the data end: nothing is lost.
            assert_eq!(kept.messages, written, "cut at {at}");
        }
        if at == len {
            assert!(kept.complete);
            // Read back by the simulator's own reader as the original.
            assert_eq!(record::read(&out).unwrap(), record::read(&path).unwrap());
        } else if at > len / 4 {
            assert!(kept.messages > 0, "cut at {at}");
            // Complete instants read back as a run log.
            let log = record::read(&out).unwrap();
            assert_eq!(log.agents.len(), 13);
            assert!(!log.network.is_empty());
        }
        if at < len * 3 / 4 {
            assert!(
                !kept.complete && kept.messages < written,
                "cut at {at}: {kept}"
            );
        }
    }
    // A cut late in the file loses at most the chunk being written and the summary.
    std::fs::write(&cut, &bytes[..len - len / 20]).unwrap();
    let kept = recover(&cut, &out).unwrap();
    assert!(kept.messages * 10 > written * 8, "{kept} of {written}");
}

#[test]
fn a_damaged_byte_anywhere_ends_the_recovery_before_its_record() {
    let dir = tempfile::tempdir().unwrap();
    let (path, written) = recording(dir.path());
    let original = std::fs::read(&path).unwrap();
    let damaged = dir.path().join("damaged.mcap");
    let out = dir.path().join("out.mcap");
    // Every field of some chunk is hit somewhere (lengths, sizes, checksums, data).
    for k in 0..97 {
        let at = 8 + k * (original.len() - 8) / 97 + k % 7;
        let mut bytes = original.clone();
        bytes[at] ^= 0x5a;
        std::fs::write(&damaged, &bytes).unwrap();
        match recover(&damaged, &out) {
            Ok(kept) => {
                assert!(kept.messages <= written, "byte {at}: {kept}");
                assert_eq!(counts(&out).0, kept.messages, "byte {at}");
                // Complete only if the damage hit no chunk (an index, the summary).
                if kept.complete {
                    assert_eq!(kept.messages, written, "byte {at}");
                }
            }
            // Only a damaged header leaves nothing to recover.
            Err(e) => assert!(at < 64, "byte {at}: {e}"),
        }
    }
}

fn formation(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(args)
        .output()
        .unwrap()
}

/// The temporary file a run writes its recording under before renaming it.
fn partial_recording(dir: &Path) -> Option<PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.file_name().unwrap().to_string_lossy().contains("partial"))
}

#[test]
fn a_run_killed_outright_leaves_a_recording_that_recover_finishes() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("long.toml");
    std::fs::write(&scenario, include_str!("data/long_ring4.toml")).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_formation"))
        .args(["run", scenario.to_str().unwrap(), "--record"])
        .arg(dir.path().join("run.mcap"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until a few chunks have reached the file, then SIGKILL.
    let started = Instant::now();
    let partial = loop {
        if let Some(p) = partial_recording(dir.path())
            && std::fs::metadata(&p).unwrap().len() > 3 * 1024 * 1024
        {
            break p;
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no recording grew"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        record::read(&partial).is_err(),
        "a killed run's file is not finished"
    );
    let out = dir.path().join("recovered.mcap");
    let o = formation(&[
        "recover",
        partial.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(stdout.contains("cut short"), "{stdout}");
    let (streamed, indexed) = counts(&out);
    assert!(streamed > 0);
    assert_eq!(streamed, indexed);
    let log = record::read(&out).unwrap();
    assert_eq!(log.agents.len(), 4);
    assert!(!log.network.is_empty());
}

#[test]
fn recover_refuses_a_missing_file_a_non_recording_and_its_own_input() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("none.mcap");
    let o = formation(&["recover", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let text = dir.path().join("notes.mcap");
    std::fs::write(&text, "not a recording at all").unwrap();
    let o = formation(&["recover", text.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!dir.path().join("notes.recovered.mcap").exists());
    let o = formation(&[
        "recover",
        text.to_str().unwrap(),
        "-o",
        text.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(&text).unwrap(),
        "not a recording at all"
    );
    // The default output sits beside the input.
    let (path, written) = recording(dir.path());
    let o = formation(&["recover", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(counts(&dir.path().join("run.recovered.mcap")).0, written);
}
