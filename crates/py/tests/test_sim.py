"""formation.sim: recordings and runs as numpy arrays."""

import json
import os
import shutil
import subprocess
import sys
import textwrap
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
ARRAYS = ["t", "state", "command", "estimates", "alive", "t_network"]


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
    assert a.metrics.keys() == b.metrics.keys()
    for name, x in a.metrics.items():
        assert x.tobytes() == b.metrics[name].tobytes(), f"metric {name} differs"
    for names in ("state_names", "command_names", "estimate_names", "metric_names", "kind"):
        assert getattr(a, names) == getattr(b, names), names
    assert a.events == b.events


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
    assert fig36.estimates.shape == (n, 3, 9)
    assert fig36.state.shape == (n, 3, 7) and fig36.alive.all()
    assert fig36.kind == "rigid_body"
    assert fig36.state_names == ["q_w", "q_x", "q_y", "q_z", "omega_x", "omega_y", "omega_z"]
    assert fig36.estimate_names == [f"J_hat_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    assert fig36.command_names == ["u_x", "u_y", "u_z"]
    assert np.all(np.diff(t) > 0) and t[0] == 0.0
    np.testing.assert_allclose(fig36.attitude, so3_from_quat(fig36.quaternion), atol=1e-15)
    np.testing.assert_array_equal(fig36.omega_z, fig36.omega[:, :, 2])
    np.testing.assert_array_equal(fig36.torque, fig36.command)
    assert fig36.summary["scenario"] == FIG36
    assert fig36.summary["metrics"]["disagreement"]["final"] == fig36.disagreement[-1]
    assert fig36.disagreement is fig36.metrics["disagreement"]
    assert fig36.disagreement[-1] < fig36.disagreement[0]
    assert fig36.law == "(3.13)+(3.20)"


def test_unknown_words_and_metrics_name_what_there_is(fig36):
    with pytest.raises(AttributeError, match=r"no word 'psi_1' in a rigid_body run; its words are \['q_w'"):
        fig36.psi_1
    with pytest.raises(KeyError, match=r"no metric 'spread'"):
        fig36.metric("spread")
    with pytest.raises(AttributeError, match=r"a rigid_body run has no 'position'"):
        fig36.position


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
    assert back.kind == run.kind == "rigid_body"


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


def test_validate_of_a_tracking_scenario_of_1e8_seconds_returns_at_once():
    """Nothing proportional to the run's length is built by validate: a tracking run of
    10^8 s (10^11 steps) validates (or is refused with a ScenarioError naming the
    duration) in seconds and little memory. In a subprocess: an abort would end it,
    not the test session."""
    code = textwrap.dedent(
        """
        import resource, time, tomllib
        import formation
        from formation import sim
        for name in ["tracking_fuel_depletion", "tracking_moving_mass"]:
            d = tomllib.loads(sim.scenario_text(name))
            d["duration"] = 1e8
            started = time.monotonic()
            try:
                sim.validate(d)
            except formation.ScenarioError as e:
                assert "duration" in str(e), e
            assert time.monotonic() - started < 30, name
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        assert peak < 1_000_000, f"peak memory {peak} KiB"
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=False
    )
    assert done.returncode == 0, (done.returncode, done.stderr)


def test_unknown_scenario_names_and_types_raise():
    with pytest.raises(FileNotFoundError, match=r"no such file, and no bundled scenario"):
        sim.run("fig9_99_nothing")
    with pytest.raises(TypeError, match=r"scenario must be a path, a bundled name, TOML text or a dict"):
        sim.run(42)
    with pytest.raises(formation.ScenarioError, match=r"scenario dict cannot be written as TOML"):
        sim.run({"name": None})


# --- every kind, kills, transports, interrupts -------------------------------------------


def test_single_integrators_meet_at_the_initial_average():
    run = sim.run("consensus_ring6_single_integrators")
    assert run.kind == "single_integrator"
    assert run.position.shape == (run.t.shape[0], 6, 3)
    # On a ring every agent has degree 2, so the held-message (zero-order-hold) step
    # moves every agent by the same multiple of its command: the average is kept to
    # rounding, not just to O(h).
    np.testing.assert_allclose(run.position.mean(axis=1), run.position[:1].mean(axis=1).repeat(run.t.shape[0], 0), atol=1e-12)
    # e^{−2λ₂t} with λ₂ = 1 on the six-ring: 2·10⁻⁹ after 10 s.
    assert run.disagreement[-1] < 1e-8 * run.disagreement[0]
    assert np.all(np.diff(run.lyapunov) <= 0.0)


def fit_circle(xy):
    """Least-squares circle through points (n, 2): centre and radius."""
    a = np.column_stack([2 * xy, np.ones(len(xy))])
    b = (xy**2).sum(axis=1)
    (cx, cy, c), *_ = np.linalg.lstsq(a, b, rcond=None)
    return np.array([cx, cy]), float(np.sqrt(c + cx * cx + cy * cy))


def test_unicycles_turn_on_circles_of_radius_speed_over_rate():
    d = tomllib.loads(sim.scenario_text("unicycles_circle4"))
    d["law"]["gain"] = 0.0  # every vehicle turns at exactly ω₀
    run = sim.run(d)
    assert run.kind == "unicycle" and run.position.shape[2] == 2
    radius = d["agents"]["speed"] / d["law"]["omega0"]
    for k in range(run.agents):
        centre, r = fit_circle(run.position[:, k])
        assert abs(r - radius) < 1e-6 * radius
        np.testing.assert_allclose(np.linalg.norm(run.position[:, k] - centre, axis=1), radius, rtol=1e-6)


def test_coupled_unicycles_synchronize_their_headings():
    run = sim.run("unicycles_circle4")
    assert run.metric_names[0] == "disagreement"
    assert run.disagreement[-1] < 1e-6 * run.disagreement[0]


def with_kill(text: str, agent: int, at: float) -> str:
    d = tomllib.loads(text)
    d.setdefault("faults", {})["kill"] = [{"agent": agent, "time": at}]
    return sim._toml(d)


def test_a_run_with_a_killed_agent_gives_nan_after_its_death(fig36_text):
    run = sim.run(with_kill(fig36_text, 2, 1.0))
    dead = run.t > 1.0 + 1e-9
    assert not run.alive[dead, 2].any() and run.alive[:, :2].all()
    assert np.isnan(run.state[dead, 2]).all() and np.isfinite(run.state[:, :2]).all()
    assert any(e["kind"] == "agent_killed" or e["kind"] == "agent_dead" for e in run.events)


def test_a_recording_with_a_killed_agent_reads_back_bit_for_bit(tmp_path, fig36_text):
    path = tmp_path / "kill.mcap"
    run = sim.run(with_kill(fig36_text, 1, 0.5), record=path)
    assert_same_run(run, sim.read_recording(path))


def test_the_iceoryx2_transport_gives_the_in_process_numbers(fig36_text):
    text = fig36_text
    a = sim.run(text)
    b = sim.run(text, transport="iceoryx2", domain="formation_pytest")
    assert_same_run(a, b)
    assert a.summary == b.summary


def test_bad_transport_arguments_raise_value_error(fig36_text):
    with pytest.raises(ValueError, match=r"transport 'zenoh'"):
        sim.run(fig36_text, transport="zenoh")
    with pytest.raises(ValueError, match=r"threads = 0"):
        sim.run(fig36_text, threads=0)


def test_threads_give_the_same_numbers(fig36, fig36_text):
    assert_same_run(sim.run(fig36_text, threads=2), fig36)


def test_ctrl_c_stops_a_run_between_steps_with_keyboard_interrupt(tmp_path):
    import _thread
    import threading
    import time

    d = tomllib.loads(sim.scenario_text("fig3_11_tree13_optimal_adaptive"))
    d["duration"] = 1.0e4  # hours of work: only the interrupt ends it
    timer = threading.Timer(0.5, _thread.interrupt_main)
    path = tmp_path / "interrupted.mcap"
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run(d, record=path)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 30.0
    back = sim.read_recording(path)
    assert 0 < back.t.shape[0] and back.t[-1] < 1.0e4


def test_the_docstring_examples_run():
    import doctest

    result = doctest.testmod(sim, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
