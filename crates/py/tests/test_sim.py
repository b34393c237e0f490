"""formation.sim: recordings and runs as numpy arrays."""

import json
import os
import shutil
import subprocess
import tomllib
from pathlib import Path

import numpy as np
import pytest

import formation
from formation import sim


def test_missing_recording_raises_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"nope\.mcap"):
        sim.read_recording(tmp_path / "nope.mcap")


def test_a_file_that_is_not_mcap_raises_recording_error(tmp_path):
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"this is not an MCAP file")
    with pytest.raises(formation.RecordingError, match=r"bad\.mcap"):
        sim.read_recording(bad)
    assert issubclass(formation.RecordingError, ValueError)


# --- runs ------------------------------------------------------------------------------


FIG36 = "fig3_06_complete3_trace_adaptive"
REPO = Path(__file__).resolve().parents[3]
ARRAYS = ["t", "quaternion", "attitude", "omega", "torque", "estimates", "t_network", "disagreement", "lyapunov", "rate_error"]


def short(text: str, duration: float = 4.0) -> str:
    """The scenario with a shorter duration (tests stay fast)."""
    d = tomllib.loads(text)
    d["duration"] = duration
    return sim._toml(d)


@pytest.fixture(scope="module")
def fig36_text() -> str:
    return short(sim.scenario_text(FIG36))


@pytest.fixture(scope="module")
def fig36(fig36_text) -> sim.Run:
    return sim.run(fig36_text)


def assert_same_run(a: sim.Run, b: sim.Run) -> None:
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        assert x.tobytes() == y.tobytes(), f"{name} differs"


def test_bundled_scenarios_are_listed():
    names = sim.scenarios()
    assert FIG36 in names and "fig3_11_tree13_optimal_adaptive" in names
    with pytest.raises(ValueError, match=r"no bundled scenario 'nope'"):
        sim.scenario_text("nope")


def test_a_run_gives_time_major_arrays_and_the_summary(fig36):
    t = fig36.t
    n = t.shape[0]
    assert fig36.agents == 3
    assert fig36.quaternion.shape == (n, 3, 4)
    assert fig36.attitude.shape == (n, 3, 3, 3)
    assert fig36.omega.shape == fig36.torque.shape == (n, 3, 3)
    assert fig36.estimates.shape[:2] == (n, 3)
    assert np.all(np.diff(t) > 0) and t[0] == 0.0
    np.testing.assert_allclose(fig36.attitude, so3_from_quat(fig36.quaternion), atol=1e-15)
    assert fig36.summary["scenario"] == FIG36
    assert fig36.summary["final"]["disagreement"] == fig36.disagreement[-1]
    assert fig36.disagreement[-1] < fig36.disagreement[0]
    assert fig36.law


def so3_from_quat(q):
    from formation import so3

    return so3.from_quat(q.reshape(-1, 4)).reshape(q.shape[:-1] + (3, 3))


def test_fig_3_6_claim_rates_reach_omega_d_and_disagreement_vanishes():
    run = sim.run(FIG36)
    late = run.t >= 2.5
    assert np.max(np.abs(run.omega[late, :, 2] - 1.0)) < 0.1
    assert run.disagreement[-1] < 1e-3 * run.disagreement[0]


def test_path_toml_text_and_dict_give_the_same_run(tmp_path, fig36, fig36_text):
    path = tmp_path / "s.toml"
    path.write_text(fig36_text, encoding="utf-8")
    assert_same_run(sim.run(path), fig36)
    assert_same_run(sim.run(str(path)), fig36)
    assert_same_run(sim.run(tomllib.loads(fig36_text)), fig36)


def test_recording_reads_back_bit_for_bit(tmp_path, fig36_text):
    path = tmp_path / "run.mcap"
    run = sim.run(fig36_text, record=path)
    back = sim.read_recording(path)
    assert_same_run(run, back)
    assert back.agent_names == ["agent_0", "agent_1", "agent_2"]
    assert back.estimate_names == run.estimate_names


def test_recording_is_readable_by_the_mcap_package(tmp_path, fig36_text):
    from mcap.reader import make_reader

    path = tmp_path / "run.mcap"
    run = sim.run(fig36_text, record=path)
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    topics = {c.topic for c in summary.channels.values()}
    assert {"/agent_0/state", "/agent_1/state", "/agent_2/state", "/network"} <= topics
    counts = summary.statistics.channel_message_counts
    network = next(i for i, c in summary.channels.items() if c.topic == "/network")
    assert counts[network] == run.t_network.shape[0]


def cli() -> str:
    exe = os.environ.get("FORMATION_CLI")
    if exe:
        return exe
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no cargo to build the formation command (set FORMATION_CLI)")
    subprocess.run(
        [cargo, "build", "--release", "-q", "-p", "formation-sim", "--bin", "formation"], cwd=REPO, check=True
    )
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return str(target / "release" / "formation")


def test_a_run_from_python_equals_the_command_line_run_bit_for_bit(tmp_path, fig36_text):
    scenario = tmp_path / "fig36.toml"
    scenario.write_text(fig36_text, encoding="utf-8")
    summary, record = tmp_path / "cli.json", tmp_path / "cli.mcap"
    subprocess.run(
        [cli(), "run", str(scenario), "--summary", str(summary), "--record", str(record)],
        check=True,
        capture_output=True,
    )
    run = sim.run(scenario)
    assert run.summary == json.loads(summary.read_text(encoding="utf-8"))
    assert_same_run(run, sim.read_recording(record))


# --- bad scenarios -----------------------------------------------------------------------


def test_bad_scenarios_raise_scenario_error_naming_the_key(fig36_text):
    d = tomllib.loads(fig36_text)
    d["law"]["mu"] = -5.0
    with pytest.raises(formation.ScenarioError, match=r"law\.mu"):
        sim.run(d)
    d = tomllib.loads(fig36_text)
    d["law"]["bogus"] = 1
    with pytest.raises(formation.ScenarioError, match=r"bogus"):
        sim.validate(d)
    with pytest.raises(formation.ScenarioError):
        sim.run("name = 3\nthis is not toml = =")
    assert issubclass(formation.ScenarioError, ValueError)


def test_unknown_scenario_names_and_types_raise():
    with pytest.raises(FileNotFoundError, match=r"no such file, and no bundled scenario"):
        sim.run("fig9_99_nothing")
    with pytest.raises(TypeError, match=r"scenario must be a path, a bundled name, TOML text or a dict"):
        sim.run(42)
    with pytest.raises(formation.ScenarioError, match=r"scenario dict cannot be written as TOML"):
        sim.run({"name": None})
