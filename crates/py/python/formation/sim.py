"""The simulator from Python: runs and MCAP recordings as numpy arrays.

Arrays are time-major: with T samples and A agents,

============== ============== ==============================================
field          shape          meaning
============== ============== ==============================================
t              (T,)           sample times [s]
quaternion     (T, A, 4)      attitudes, scalar-first ``(w, x, y, z)``, ``w ≥ 0``
attitude       (T, A, 3, 3)   attitudes as rotation matrices (body to inertial)
omega          (T, A, 3)      body rates ``Ω`` [rad/s]
torque         (T, A, 3)      control torques ``u`` [N·m], body axes
estimates      (T, A, K)      each law's estimates, flattened (``Ĵ`` row-major)
t_network      (T',)          times of the network samples [s]
disagreement   (T',)          the network's attitude disagreement (e.g. (3.46), (3.177))
lyapunov       (T',)          the law's Lyapunov function
rate_error     (T',)          ``max_k ‖Ω_k − Ω_d‖`` [rad/s]
============== ============== ==============================================

plus ``events`` (a list of dicts: time, agent, kind, detail), the agents' names and
estimate names, and for a run the summary dict.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Union

import numpy as np

import json
from pathlib import Path

from ._formation import bundled_scenario as _bundled_scenario
from ._formation import bundled_scenarios as _bundled_scenarios
from ._formation import read_recording as _read_recording
from ._formation import run_scenario as _run_scenario
from ._formation import toml_from_json as _toml_from_json
from ._formation import validate_scenario as _validate_scenario

__all__ = ["Run", "read_recording", "run", "scenario_text", "scenarios", "validate"]

Scenario = Union[str, "os.PathLike[str]", Dict[str, Any]]

PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True)
class Run:
    """The arrays of a simulator run or of a recording (see the module docstring)."""

    t: np.ndarray
    quaternion: np.ndarray
    attitude: np.ndarray
    omega: np.ndarray
    torque: np.ndarray
    estimates: np.ndarray
    t_network: np.ndarray
    disagreement: np.ndarray
    lyapunov: np.ndarray
    rate_error: np.ndarray
    events: List[Dict[str, Any]] = field(default_factory=list)
    agent_names: List[str] = field(default_factory=list)
    estimate_names: List[List[str]] = field(default_factory=list)
    summary: Optional[Dict[str, Any]] = None
    law: Optional[str] = None

    @property
    def agents(self) -> int:
        """The number of agents A."""
        return int(self.omega.shape[1])

    @classmethod
    def _from_dict(cls, d: Dict[str, Any], summary: Optional[Dict[str, Any]] = None) -> "Run":
        names = [f.name for f in cls.__dataclass_fields__.values()]
        kwargs = {k: v for k, v in d.items() if k in names}
        if summary is not None:
            kwargs["summary"] = summary
        return cls(**kwargs)


def read_recording(path: PathLike, /) -> Run:
    """Read an MCAP recording written by the simulator back into a :class:`Run`.

    Raises
    ------
    FileNotFoundError
        No such file.
    formation.RecordingError
        (a ValueError) the file is not a finished MCAP recording of the simulator, or its
        channels do not line up; the message names the file and the problem.
    """
    return Run._from_dict(_read_recording(os.fspath(path)))


def scenarios() -> List[str]:
    """The names of the scenarios bundled with the simulator (the thesis's figures)."""
    return list(_bundled_scenarios())


def scenario_text(name: str, /) -> str:
    """The TOML text of a bundled scenario (``tomllib.loads`` it to edit it as a dict)."""
    text = _bundled_scenario(name)
    if text is None:
        raise ValueError(f"no bundled scenario {name!r}; the bundled ones are {scenarios()}")
    return text


def _toml(scenario: Scenario) -> str:
    """TOML text from a path, a bundled name, TOML text or a dict."""
    if isinstance(scenario, dict):
        return _toml_from_json(json.dumps(scenario))
    if isinstance(scenario, os.PathLike):
        return Path(scenario).read_text(encoding="utf-8")
    if not isinstance(scenario, str):
        raise TypeError(
            f"scenario must be a path, a bundled name, TOML text or a dict, not {type(scenario).__name__}"
        )
    if "\n" not in scenario and "=" not in scenario:
        if os.path.isfile(scenario):
            return Path(scenario).read_text(encoding="utf-8")
        text = _bundled_scenario(scenario)
        if text is not None:
            return text
        raise FileNotFoundError(
            f"{scenario}: no such file, and no bundled scenario of that name (see formation.sim.scenarios())"
        )
    return scenario


def validate(scenario: Scenario, /) -> None:
    """Check a scenario without running it.

    Raises
    ------
    formation.ScenarioError
        (a ValueError) listing every problem with its key path.
    """
    _validate_scenario(_toml(scenario))


def run(scenario: Scenario, /, *, record: Optional[PathLike] = None) -> Run:
    """Run a scenario and return its arrays and summary.

    The same run as ``formation run SCENARIO --summary … --record …`` on the command
    line, bit for bit: the simulator's Rust runner is called directly (in-process
    transport, lockstep), with the GIL released.

    Parameters
    ----------
    scenario : path, str or dict
        A TOML file (``str`` or ``os.PathLike``), the name of a bundled scenario (see
        :func:`scenarios`), TOML text, or a dict with the same structure as the TOML.
    record : path, optional
        Also write an MCAP recording there (readable by :func:`read_recording` and
        Foxglove).

    Returns
    -------
    Run
        The arrays (see the module docstring), ``summary`` (the dict of
        ``formation run --summary``) and ``law``.

    Raises
    ------
    formation.ScenarioError
        (a ValueError) the scenario does not parse or fails validation.
    FileNotFoundError
        A path or name that is neither a file nor a bundled scenario.
    """
    d, summary = _run_scenario(_toml(scenario), None if record is None else os.fspath(record))
    return Run._from_dict(d, json.loads(summary))
