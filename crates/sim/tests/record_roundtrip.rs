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

use formation_sim::kinds::{Layout, Metric, Pose};
use formation_sim::record::{
    self, AGENT_STATE_SCHEMA, Compression, EVENT_SCHEMA, FRAME_TRANSFORM_SCHEMA, LOG_SCHEMA,
    NETWORK_SCHEMA, PoseFn, RecordErrorKind, RecordLayout, RecordOptions, Recorder,
};
use formation_sim::sample::{AgentSample, RunLog};
use record_support::synthetic::{
    AGENTS, SAMPLES, agent_sample, network_sample, synthetic_log, synthetic_scenario,
};

fn summary(path: &std::path::Path) -> mcap::Summary {
    let bytes = std::fs::read(path).unwrap();
    mcap::Summary::read(&bytes)
        .unwrap()
        .expect("an indexed file has a summary")
}

/// Writes the synthetic log to `path` as a run of the synthetic scenario.
fn write_synthetic(path: &std::path::Path, options: &RecordOptions) -> record::RecordStats {
    record::write(path, &synthetic_log(), &synthetic_scenario(), options).unwrap()
}

/// A layout of one agent with the words `state`, one command word, the estimates
/// `estimates` and one metric.
fn small_layout(state: &[&str], estimates: &[&str], agents: usize) -> RecordLayout {
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    RecordLayout {
        kind: "test".to_owned(),
        layout: Layout {
            state: names(state),
            command: names(&["u"]),
            estimates: names(estimates),
            metrics: vec![Metric::new("v", "v", "")],
            panels: Vec::new(),
        },
        agents: (0..agents).map(|k| format!("craft {k}")).collect(),
    }
}

fn origin() -> PoseFn {
    Box::new(|_, _| Pose {
        translation: [0.0; 3],
        rotation: [1.0, 0.0, 0.0, 0.0],
    })
}

#[test]
fn given_a_synthetic_run_when_recorded_and_read_back_then_it_is_equal() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let log = synthetic_log();
    let stats = write_synthetic(&path, &RecordOptions::default());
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
    // The recording declares the kind, the names of its words and metrics, and the
    // agents' names (the metrics by name only: titles and panels stay with the kind).
    let scenario = synthetic_scenario();
    let kind = scenario.kind().layout();
    assert_eq!(back.layout.kind, "rigid_body");
    assert_eq!(
        back.layout.agents,
        (0..AGENTS)
            .map(|k| format!("agent_{k}"))
            .collect::<Vec<_>>()
    );
    let l = &back.layout.layout;
    assert_eq!(
        (&l.state, &l.command, &l.estimates),
        (&kind.state, &kind.command, &kind.estimates)
    );
    assert_eq!(l.metric_names(), kind.metric_names());
    assert!(l.panels.is_empty());
}

#[test]
fn given_a_layout_of_its_own_when_recorded_and_read_back_then_it_is_declared() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("own.mcap");
    let layout = small_layout(&["x", "y"], &["k"], 2);
    let mut rec = Recorder::create(&path, &layout, origin(), &RecordOptions::default()).unwrap();
    let sample = |agent: u32| AgentSample {
        agent,
        time: 0.5,
        state: vec![1.0, -2.0],
        command: vec![0.25],
        estimates: vec![f64::from(agent)],
    };
    rec.record_agent(&sample(0)).unwrap();
    rec.record_agent(&sample(1)).unwrap();
    rec.finish().unwrap();
    let back = record::read_recording(&path).unwrap();
    assert_eq!(back.layout.kind, "test");
    assert_eq!(back.layout.agents, layout.agents);
    assert_eq!(back.layout.layout.state, layout.layout.state);
    assert_eq!(back.layout.layout.estimates, layout.layout.estimates);
    assert_eq!(back.log.agents, vec![vec![sample(0)], vec![sample(1)]]);
}

#[test]
fn given_no_compression_when_read_back_then_it_is_equal() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let options = RecordOptions {
        compression: Compression::None,
        chunk_size: 4096,
    };
    write_synthetic(&path, &options);
    assert_eq!(record::read(&path).unwrap(), synthetic_log());
    assert!(
        summary(&path).chunk_indexes.len() > 1,
        "small chunks give several"
    );
}

#[test]
fn given_a_recording_then_the_summary_lists_channels_schemas_counts_and_time_range() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    write_synthetic(&path, &RecordOptions::default());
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
fn given_a_state_message_then_its_words_are_named_by_the_kind() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    write_synthetic(&path, &RecordOptions::default());
    let bytes = std::fs::read(&path).unwrap();
    let summary = summary(&path);
    let channel = summary
        .channels
        .values()
        .find(|c| c.topic == record::agent_topic(1))
        .unwrap();
    let meta = |key: &str| channel.metadata[key].as_str();
    let names = |key: &str| serde_json::from_str::<Vec<String>>(meta(key)).unwrap();
    let layout = synthetic_scenario().kind().layout().clone();
    assert_eq!(meta("kind"), "rigid_body");
    assert_eq!(meta("agent"), "1");
    assert_eq!(meta("name"), "agent_1");
    assert_eq!(names("state_names"), layout.state);
    assert_eq!(names("command_names"), layout.command);
    assert_eq!(names("estimate_names"), layout.estimates);
    let network = summary
        .channels
        .values()
        .find(|c| c.topic == record::NETWORK_TOPIC)
        .unwrap();
    let names: Vec<String> = serde_json::from_str(&network.metadata["metric_names"]).unwrap();
    assert_eq!(names, layout.metric_names());

    // The first message of `topic`, as text.
    let first = |topic: &str| -> String {
        mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(Result::unwrap)
            .find(|m| m.channel.topic == topic)
            .map(|m| String::from_utf8(m.data.to_vec()).unwrap())
            .unwrap()
    };
    let text = first(&record::agent_topic(1));
    let m: serde_json::Value = serde_json::from_str(&text).unwrap();
    let s = agent_sample(1, 0);
    assert_eq!(m["agent"], 1);
    assert_eq!(m["time"], 0.0);
    for (part, names, values) in [
        ("state", &layout.state, &s.state),
        ("command", &layout.command, &s.command),
        ("estimates", &layout.estimates, &s.estimates),
    ] {
        let words = m[part].as_object().unwrap();
        assert_eq!(words.len(), names.len(), "{part}");
        for (name, value) in names.iter().zip(values) {
            assert_eq!(words[name].as_f64(), Some(*value), "{part}.{name}");
        }
        // written in the kind's order
        let at: Vec<usize> = names
            .iter()
            .map(|n| text.find(&format!("\"{n}\":")).unwrap())
            .collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{part}: {text}");
    }
    let n: serde_json::Value = serde_json::from_str(&first(record::NETWORK_TOPIC)).unwrap();
    let values = network_sample(0).values;
    for (name, value) in layout.metric_names().iter().zip(&values) {
        assert_eq!(n[name].as_f64(), Some(*value), "{name}");
    }
}

#[test]
fn given_a_frame_transform_then_it_carries_the_attitude_in_xyzw_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let log = synthetic_log();
    write_synthetic(&path, &RecordOptions::default());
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
    assert_eq!(got[..], s.state[..4]);
    assert_eq!(m["translation"]["x"].as_f64(), Some(4.0));
    assert_eq!(m["timestamp"]["sec"], 0);
    assert_eq!(m["timestamp"]["nsec"], 350_000_000);
}

#[test]
fn given_an_event_then_it_is_also_a_foxglove_warning_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    write_synthetic(&path, &RecordOptions::default());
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
        write_synthetic(path, &RecordOptions::default());
    }
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

#[test]
fn given_non_finite_values_then_they_read_back_as_nan() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nan.mcap");
    let mut rec = Recorder::create(
        &path,
        &small_layout(&["a", "b", "c"], &["k"], 1),
        origin(),
        &RecordOptions::default(),
    )
    .unwrap();
    rec.record_agent(&AgentSample {
        state: vec![f64::NAN, f64::INFINITY, 1.0],
        command: vec![f64::NEG_INFINITY],
        estimates: vec![f64::NAN],
        ..AgentSample::default()
    })
    .unwrap();
    rec.finish().unwrap();
    let log = record::read(&path).unwrap();
    let s = &log.agents[0][0];
    assert!(s.state[0].is_nan() && s.state[1].is_nan());
    assert_eq!(s.state[2], 1.0);
    assert!(s.command[0].is_nan());
    assert!(s.estimates[0].is_nan());
}

#[test]
fn given_an_empty_log_then_it_reads_back_empty() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.mcap");
    let mut rec = Recorder::create(
        &path,
        &small_layout(&["x"], &[], 0),
        origin(),
        &RecordOptions::default(),
    )
    .unwrap();
    rec.record_log(&RunLog::default()).unwrap();
    assert_eq!(rec.finish().unwrap().messages, 0);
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

/// Where [`write_sample_recording`] writes (the Python reader's tests set it).
const SAMPLE_ENV: &str = "FORMATION_SAMPLE_MCAP";

/// Writes the synthetic run to the file named by `FORMATION_SAMPLE_MCAP`, for the
/// Python reader's tests; does nothing without it.
#[test]
#[ignore = "run by the Python reader's tests to write their recording"]
fn write_sample_recording() {
    let Some(path) = std::env::var_os(SAMPLE_ENV) else {
        return;
    };
    write_synthetic(std::path::Path::new(&path), &RecordOptions::default());
}
