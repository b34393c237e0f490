"""The recorder's MCAP files read with the reference Python `mcap` reader."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

from mcap.reader import make_reader

AGENTS = 3
SAMPLES = 100
DT_NS = 50_000_000
STATE_NAMES = ["q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z"]
COMMAND_NAMES = ["u_x", "u_y", "u_z"]
ESTIMATE_NAMES = [f"J_hat_{i}{j}" for i in range(1, 4) for j in range(1, 4)]
METRIC_NAMES = ["disagreement", "lyapunov", "rate_error", "rate_error_x", "rate_error_y", "rate_error_z"]


def test_summary_counts_messages_per_channel(sample_mcap: Path) -> None:
    with sample_mcap.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None, "the file is finished and indexed"
    assert summary.statistics is not None
    counts = {
        summary.channels[cid].topic: n for cid, n in summary.statistics.channel_message_counts.items()
    }
    expected = {f"/agent_{k}/state": SAMPLES for k in range(AGENTS)}
    expected |= {"/tf": AGENTS * SAMPLES, "/network": SAMPLES, "/events": 2, "/log": 2}
    assert counts == expected
    assert summary.statistics.message_count == sum(expected.values())
    assert summary.chunk_indexes, "chunks are indexed"


def test_time_range_is_the_simulation_time_in_nanoseconds(sample_mcap: Path) -> None:
    with sample_mcap.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_start_time == 0
    assert summary.statistics.message_end_time == (SAMPLES - 1) * DT_NS


def test_schemas_are_embedded_json_schemas(sample_mcap: Path) -> None:
    with sample_mcap.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    names = {s.name for s in summary.schemas.values()}
    assert names == {
        "formation.AgentState",
        "formation.NetworkMetrics",
        "formation.Event",
        "foxglove.FrameTransform",
        "foxglove.Log",
    }
    for schema in summary.schemas.values():
        assert schema.encoding == "jsonschema"
        assert json.loads(schema.data)["title"] == schema.name
    assert all(c.message_encoding == "json" for c in summary.channels.values())


def test_messages_match_their_schemas_and_stream_in_time_order(sample_mcap: Path) -> None:
    seen: Counter[str] = Counter()
    last_time = -1
    with sample_mcap.open("rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(log_time_order=False):
            assert schema is not None
            properties = json.loads(schema.data)["properties"]
            body = json.loads(message.data)
            assert set(body) == set(properties), channel.topic
            assert message.log_time >= last_time
            last_time = message.log_time
            stamp = body["timestamp"]
            assert stamp["sec"] * 1_000_000_000 + stamp["nsec"] == message.log_time
            seen[channel.topic] += 1
    assert seen["/tf"] == AGENTS * SAMPLES


def test_frame_transforms_put_each_agent_frame_in_world(sample_mcap: Path) -> None:
    states: dict[tuple[str, int], dict] = {}
    frames: dict[tuple[str, int], dict] = {}
    with sample_mcap.open("rb") as f:
        for _, channel, message in make_reader(f).iter_messages(topics=["/tf", "/agent_2/state"]):
            body = json.loads(message.data)
            if channel.topic == "/tf":
                frames[(body["child_frame_id"], message.log_time)] = body
            else:
                states[(f"agent_{body['agent']}", message.log_time)] = body
    assert {frame for frame, _ in frames} == {f"agent_{k}" for k in range(AGENTS)}
    assert all(tf["parent_frame_id"] == "world" for tf in frames.values())
    assert states
    for key, body in states.items():
        rotation = frames[key]["rotation"]
        assert list(rotation) == ["x", "y", "z", "w"]
        state = body["state"]
        assert rotation == {"x": state["q_x"], "y": state["q_y"], "z": state["q_z"], "w": state["q_w"]}
        assert abs(sum(v * v for v in rotation.values()) - 1.0) < 1e-12
        assert frames[key]["translation"] == {"x": 2.0 * body["agent"], "y": 0.0, "z": 0.0}


def test_channels_declare_the_kind_and_the_names_of_their_words(sample_mcap: Path) -> None:
    with sample_mcap.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        by_topic = {c.topic: c for c in summary.channels.values()}
        for k in range(AGENTS):
            meta = by_topic[f"/agent_{k}/state"].metadata
            assert meta["agent"] == str(k)
            assert meta["name"] == f"agent_{k}"
            assert meta["kind"] == "rigid_body"
            assert json.loads(meta["state_names"]) == STATE_NAMES
            assert json.loads(meta["command_names"]) == COMMAND_NAMES
            assert json.loads(meta["estimate_names"]) == ESTIMATE_NAMES
        network = by_topic["/network"].metadata
        assert network["kind"] == "rigid_body"
        assert json.loads(network["metric_names"]) == METRIC_NAMES
        _, _, first = next(reader.iter_messages(topics=["/agent_2/state"]))
        _, _, metrics = next(reader.iter_messages(topics=["/network"]))
    body = json.loads(first.data)
    assert (body["agent"], body["time"]) == (2, 0.0)
    assert list(body["state"]) == STATE_NAMES
    assert list(body["command"]) == COMMAND_NAMES
    assert list(body["estimates"]) == ESTIMATE_NAMES
    assert list(json.loads(metrics.data)) == ["timestamp", "time", *METRIC_NAMES]


def test_events_are_recorded(sample_mcap: Path) -> None:
    with sample_mcap.open("rb") as f:
        events = [json.loads(m.data) for _, _, m in make_reader(f).iter_messages(topics=["/events"])]
    assert [(e["time"], e["agent"], e["kind"]) for e in events] == [
        (1.0, 1, "message_rejected"),
        (2.5, 2, "topology_switch"),
    ]


def test_events_are_foxglove_log_lines(sample_mcap: Path) -> None:
    with sample_mcap.open("rb") as f:
        lines = [json.loads(m.data) for _, _, m in make_reader(f).iter_messages(topics=["/log"])]
    assert [(line["level"], line["name"]) for line in lines] == [(3, "agent_1"), (3, "agent_2")]
    assert lines[1]["message"] == "topology_switch: edge (1, 2) dropped"
