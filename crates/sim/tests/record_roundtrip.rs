//! A recorded run reads back equal, is indexed, and is deterministic.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers may fail loudly"
)]
#![allow(clippy::float_cmp, reason = "round trips are exact")]

#[allow(dead_code, reason = "shared with the example and other tests")]
mod record_support;

use std::collections::BTreeSet;

use formation_sim::record::{
    self, AGENT_STATE_SCHEMA, AgentChannel, Compression, EVENT_SCHEMA, FRAME_TRANSFORM_SCHEMA,
    LOG_SCHEMA, NETWORK_SCHEMA, RecordErrorKind, RecordOptions, Recorder,
};
use formation_sim::sample::{AgentSample, RunLog};
use record_support::synthetic::{AGENTS, SAMPLES, synthetic_agents, synthetic_log};

fn summary(path: &std::path::Path) -> mcap::Summary {
    let bytes = std::fs::read(path).unwrap();
    mcap::Summary::read(&bytes)
        .unwrap()
        .expect("an indexed file has a summary")
}

#[test]
fn given_a_synthetic_run_when_recorded_and_read_back_then_it_is_equal() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let log = synthetic_log();
    let stats = record::write(&path, &log, &synthetic_agents(), &RecordOptions::default()).unwrap();
    assert_eq!(stats.agent_states, u64::from(AGENTS * SAMPLES));
    assert_eq!(stats.frame_transforms, u64::from(AGENTS * SAMPLES));
    assert_eq!(stats.network, u64::from(SAMPLES));
    assert_eq!(stats.events, 2);
    assert_eq!(stats.log_lines, 2);
    assert_eq!(
        stats.messages,
        u64::from(2 * AGENTS * SAMPLES + SAMPLES) + 4
    );

    let back = record::read_recording(&path).unwrap();
    assert_eq!(back.log, log);
    assert_eq!(
        back.agents,
        synthetic_agents()
            .into_iter()
            .map(|a| AgentChannel {
                position: None,
                ..a
            })
            .collect::<Vec<_>>()
    );
}

#[test]
fn given_no_compression_when_read_back_then_it_is_equal() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let log = synthetic_log();
    let options = RecordOptions {
        compression: Compression::None,
        chunk_size: 4096,
        ..RecordOptions::default()
    };
    record::write(&path, &log, &synthetic_agents(), &options).unwrap();
    assert_eq!(record::read(&path).unwrap(), log);
    assert!(
        summary(&path).chunk_indexes.len() > 1,
        "small chunks give several"
    );
}

#[test]
fn given_a_recording_then_the_summary_lists_channels_schemas_counts_and_time_range() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    record::write(
        &path,
        &synthetic_log(),
        &synthetic_agents(),
        &RecordOptions::default(),
    )
    .unwrap();
    let summary = summary(&path);
    let stats = summary.stats.as_ref().unwrap();
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(
        stats.message_end_time,
        u64::from(SAMPLES - 1) * 50_000_000 // DT = 0.05 s
    );
    let count = |topic: &str| {
        let id = summary
            .channels
            .values()
            .find(|c| c.topic == topic)
            .unwrap()
            .id;
        stats.channel_message_counts[&id]
    };
    for k in 0..AGENTS {
        assert_eq!(count(&record::agent_topic(k)), u64::from(SAMPLES));
    }
    assert_eq!(count(record::TF_TOPIC), u64::from(AGENTS * SAMPLES));
    assert_eq!(count(record::NETWORK_TOPIC), u64::from(SAMPLES));
    assert_eq!(count(record::EVENTS_TOPIC), 2);
    assert_eq!(count(record::LOG_TOPIC), 2);
    let names: BTreeSet<_> = summary.schemas.values().map(|s| s.name.as_str()).collect();
    let expected = [
        AGENT_STATE_SCHEMA,
        EVENT_SCHEMA,
        NETWORK_SCHEMA,
        FRAME_TRANSFORM_SCHEMA,
        LOG_SCHEMA,
    ];
    assert_eq!(names, BTreeSet::from(expected));
    assert!(summary.schemas.values().all(|s| s.encoding == "jsonschema"));
    assert!(
        summary
            .channels
            .values()
            .all(|c| c.message_encoding == "json")
    );
}

#[test]
fn given_a_frame_transform_then_it_carries_the_attitude_in_xyzw_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let log = synthetic_log();
    record::write(&path, &log, &synthetic_agents(), &RecordOptions::default()).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let tf: Vec<serde_json::Value> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == record::TF_TOPIC)
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    // Agent 2's sample 7 is the 3 · 7 + 2-th transform (agents interleaved per instant).
    let m = &tf[3 * 7 + 2];
    let s = &log.agents[2][7];
    assert_eq!(m["parent_frame_id"], "world");
    assert_eq!(m["child_frame_id"], "agent_2");
    let r = &m["rotation"];
    let got = [&r["w"], &r["x"], &r["y"], &r["z"]].map(|v| v.as_f64().unwrap());
    assert_eq!(got, s.attitude);
    assert_eq!(m["translation"]["x"].as_f64(), Some(4.0));
    assert_eq!(m["timestamp"]["sec"], 0);
    assert_eq!(m["timestamp"]["nsec"], 350_000_000);
}

#[test]
fn given_an_event_then_it_is_also_a_foxglove_warning_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    record::write(
        &path,
        &synthetic_log(),
        &synthetic_agents(),
        &RecordOptions::default(),
    )
    .unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let lines: Vec<serde_json::Value> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == record::LOG_TOPIC)
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["level"], 3);
    assert_eq!(lines[0]["name"], "agent_1");
    assert_eq!(
        lines[0]["message"],
        "message_rejected: stale sequence number"
    );
    assert_eq!(lines[1]["timestamp"]["sec"], 2);
    assert_eq!(lines[1]["timestamp"]["nsec"], 500_000_000);
}

#[test]
fn given_the_same_run_twice_then_the_recordings_are_byte_identical() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.mcap"), dir.path().join("b.mcap"));
    for path in [&a, &b] {
        record::write(
            path,
            &synthetic_log(),
            &synthetic_agents(),
            &RecordOptions::default(),
        )
        .unwrap();
    }
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

#[test]
fn given_non_finite_values_then_they_read_back_as_nan() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nan.mcap");
    let mut rec = Recorder::create(
        &path,
        &[AgentChannel::new("a").with_estimates(["k"])],
        &RecordOptions::default(),
    )
    .unwrap();
    rec.record_agent(&AgentSample {
        omega: [f64::NAN, f64::INFINITY, 1.0],
        estimates: vec![f64::NAN],
        ..AgentSample::default()
    })
    .unwrap();
    rec.finish().unwrap();
    let log = record::read(&path).unwrap();
    let s = &log.agents[0][0];
    assert!(s.omega[0].is_nan() && s.omega[1].is_nan());
    assert_eq!(s.omega[2], 1.0);
    assert!(s.estimates[0].is_nan());
}

#[test]
fn given_an_empty_log_then_it_reads_back_empty() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.mcap");
    record::write(&path, &RunLog::default(), &[], &RecordOptions::default()).unwrap();
    assert_eq!(record::read(&path).unwrap(), RunLog::default());
}

#[test]
fn given_a_file_that_is_not_a_recording_then_read_names_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("junk.mcap");
    std::fs::write(&path, b"not an mcap file").unwrap();
    let e = record::read(&path).unwrap_err();
    assert!(e.to_string().contains("junk.mcap"), "{e}");
    let e = record::read(dir.path().join("absent.mcap")).unwrap_err();
    assert!(matches!(e.kind, RecordErrorKind::Io(_)), "{e}");
}
