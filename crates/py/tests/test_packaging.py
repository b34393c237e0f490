"""The distribution: its name, the repr of a run, and (from scripts/test-python) that the
suite runs against the abi3 wheel installed into a fresh virtual environment."""

import os
import tomllib
from importlib import metadata
from pathlib import Path

import pytest

import formation
from formation import sim

WHEEL = os.environ.get("FORMATION_WHEEL")


def test_a_run_has_a_one_line_repr():
    d = tomllib.loads(sim.scenario_text("fig3_06_complete3_trace_adaptive"))
    d["duration"] = 1.0
    d.pop("summary", None)
    run = sim.run(d)
    text = repr(run)
    assert "\n" not in text and len(text) < 160
    final = float(run.disagreement[-1])
    assert text == (
        "<Run 'fig3_06_complete3_trace_adaptive': rigid_body, 3 agents, 1000 steps over 1 s, "
        f"final disagreement {final:.3g}>"
    )


def test_a_recording_read_back_has_a_repr_too(tmp_path):
    d = tomllib.loads(sim.scenario_text("consensus_ring6_single_integrators"))
    d["duration"] = 0.5
    d.pop("summary", None)
    sim.run(d, record=tmp_path / "r.mcap")
    text = repr(sim.read_recording(tmp_path / "r.mcap"))
    assert text.startswith("<Run recording: single_integrator, 6 agents, ")
    assert "final disagreement" in text


@pytest.mark.skipif(WHEEL is None, reason="scripts/test-python sets FORMATION_WHEEL to the wheel it installed")
def test_the_suite_runs_against_the_installed_abi3_wheel():
    wheel = Path(WHEEL)
    assert wheel.name.startswith("formation_control-") and "-abi3-" in wheel.name
    dist = metadata.distribution("formation-control")
    assert dist.version == formation.__version__
    # imported from the installed wheel, not from the source tree
    source = Path(__file__).resolve().parents[1] / "python"
    assert source not in Path(formation.__file__).resolve().parents
    assert Path(formation._formation.__file__).name.endswith(".abi3.so")
    assert Path(formation.__file__).with_name("py.typed").exists()
