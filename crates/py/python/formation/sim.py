"""The simulator from Python: runs and MCAP recordings as numpy arrays.

Every agent kind (rigid bodies, bodies of time-varying inertia, single integrators,
unicycles, …) records named vectors; with T sampling instants and A agents:

============== ============== ==============================================
field          shape          meaning
============== ============== ==============================================
t              (T,)           sample times [s]
state          (T, A, S)      each agent's state words, named by ``state_names``
command        (T, A, C)      the command applied (a torque, a velocity, a turning rate)
estimates      (T, A, K)      the law's estimates (``Ĵ`` row-major, …), ``estimate_names``
alive          (T, A)         False once an agent is gone (killed): its words are NaN
t_network      (T',)          times of the network samples [s]
metrics        {name: (T',)}  the kind's network metrics (``metric_names``)
============== ============== ==============================================

plus ``kind``, ``law``, ``events`` (a list of dicts: time, agent, kind, detail), the
agents' names and, for a run, the summary dict of ``formation run --summary``.

A word or a metric is also an attribute: ``run.omega_z`` is ``(T, A)``,
``run.disagreement`` is ``(T',)``. Groups of words have names of their own where the
kind has them: ``quaternion`` ``(T, A, 4)`` (scalar-first, ``w ≥ 0``), ``attitude``
``(T, A, 3, 3)`` (body to inertial), ``omega`` ``(T, A, 3)`` [rad/s], ``torque``
``(T, A, 3)`` [N·m], ``position`` ``(T, A, 2 or 3)`` [m].
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

import importlib
import json
import math
from pathlib import Path

from ._formation import bundled_scenario as _bundled_scenario
from ._formation import bundled_scenarios as _bundled_scenarios
from ._formation import read_recording as _read_recording
from ._formation import run_scenario as _run_scenario
from ._formation import sweep_scenario as _sweep_scenario
from ._formation import toml_from_json as _toml_from_json
from ._formation import validate_scenario as _validate_scenario

__all__ = ["Run", "read_recording", "run", "scenario_text", "scenarios", "sweep", "validate"]

Scenario = Union[str, "os.PathLike[str]", Dict[str, Any]]

PathLike = Union[str, "os.PathLike[str]"]

_GROUPS: Dict[str, Tuple[Tuple[str, ...], ...]] = {
    "quaternion": (("q_w", "q_x", "q_y", "q_z"),),
    "omega": (("omega_x", "omega_y", "omega_z"),),
    "torque": (("u_x", "u_y", "u_z"), ("M_x", "M_y", "M_z")),
    "position": (("x", "y", "z"), ("x", "y")),
}


def _rotation_matrices(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (…, 3, 3) of unit quaternions (…, 4), scalar-first."""
    w, x, y, z = (q[..., i] for i in range(4))
    m = np.empty(q.shape[:-1] + (3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y - w * z)
    m[..., 0, 2] = 2 * (x * z + w * y)
    m[..., 1, 0] = 2 * (x * y + w * z)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z - w * x)
    m[..., 2, 0] = 2 * (x * z - w * y)
    m[..., 2, 1] = 2 * (y * z + w * x)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


@dataclass(frozen=True)
class Run:
    """The arrays of a simulator run or of a recording (see the module docstring)."""

    kind: str
    t: np.ndarray
    state: np.ndarray
    command: np.ndarray
    estimates: np.ndarray
    alive: np.ndarray
    t_network: np.ndarray
    metrics: Dict[str, np.ndarray]
    state_names: List[str] = field(default_factory=list)
    command_names: List[str] = field(default_factory=list)
    estimate_names: List[str] = field(default_factory=list)
    metric_names: List[str] = field(default_factory=list)
    events: List[Dict[str, Any]] = field(default_factory=list)
    agent_names: List[str] = field(default_factory=list)
    summary: Optional[Dict[str, Any]] = None
    law: Optional[str] = None

    @property
    def agents(self) -> int:
        """The number of agents A."""
        return int(self.state.shape[1])

    def __repr__(self) -> str:
        """One line: scenario, kind, agents, steps, duration and the final disagreement."""
        s = self.summary or {}
        name = s.get("scenario")
        head = "recording" if name is None else repr(name)
        span = float(self.t[-1] - self.t[0]) if len(self.t) else 0.0
        step = s.get("step")
        if step:
            count = f"{round(float(s.get('end', span)) / float(step))} steps"
        else:
            count = f"{len(self.t)} samples"
        metric = "disagreement" if "disagreement" in self.metrics else next(iter(self.metric_names), None)
        tail = ""
        if metric is not None and len(self.metrics.get(metric, ())):
            tail = f", final {metric} {float(self.metrics[metric][-1]):.3g}"
        agents = f"{self.agents} agent" + ("" if self.agents == 1 else "s")
        return f"<Run {head}: {self.kind}, {agents}, {count} over {span:.4g} s{tail}>"

    def word(self, name: str) -> np.ndarray:
        """The word ``name`` of every agent, (T, A): a state, command or estimate word."""
        for names, array in (
            (self.state_names, self.state),
            (self.command_names, self.command),
            (self.estimate_names, self.estimates),
        ):
            if name in names:
                return np.asarray(array[:, :, names.index(name)])
        raise KeyError(
            f"no word {name!r} in a {self.kind} run; its words are "
            f"{self.state_names + self.command_names + self.estimate_names}"
        )

    def words(self, names: Sequence[str]) -> np.ndarray:
        """Several words stacked on the last axis, (T, A, len(names))."""
        return np.stack([self.word(n) for n in names], axis=-1)

    def metric(self, name: str) -> np.ndarray:
        """The network metric ``name``, (T',)."""
        try:
            return self.metrics[name]
        except KeyError:
            raise KeyError(f"no metric {name!r} in a {self.kind} run; its metrics are {self.metric_names}") from None

    @property
    def attitude(self) -> np.ndarray:
        """The attitudes as rotation matrices (body to inertial), (T, A, 3, 3)."""
        return _rotation_matrices(self.quaternion)

    def __getattr__(self, name: str) -> np.ndarray:
        if name.startswith("_"):
            raise AttributeError(name)
        if name in _GROUPS:
            every = set(self.state_names) | set(self.command_names)
            for names in _GROUPS[name]:
                if set(names) <= every:
                    return self.words(names)
            raise AttributeError(f"a {self.kind} run has no {name!r}")
        if name in self.metrics:
            return self.metrics[name]
        try:
            return self.word(name)
        except KeyError as e:
            raise AttributeError(str(e)) from None

    def to_pandas(self, table: str = "agents") -> Any:
        """The run as a pandas DataFrame, the tables of ``formation export``.

        ``table="agents"``: one row per agent sample (an agent's rows end where it was
        killed): ``agent``, ``time``, then ``state.W``, ``command.W`` and
        ``estimates.W`` for every word ``W``. ``table="network"``: one row per network
        sample, ``time`` and one column per metric.
        """
        pd = importlib.import_module("pandas")
        if table == "network":
            cols: Dict[str, Any] = {"time": np.asarray(self.t_network)}
            for name in self.metric_names:
                cols[name] = np.asarray(self.metrics[name])
            return pd.DataFrame(cols)
        if table != "agents":
            raise ValueError(f"table {table!r}: expected 'agents' or 'network'")
        alive = np.asarray(self.alive, dtype=bool)
        # Agent by agent, each in time order, as the export writes them.
        agents, ts = np.nonzero(alive.T)
        cols = {"agent": agents.astype(np.uint64), "time": np.asarray(self.t)[ts]}
        for group, names, array in (
            ("state", self.state_names, self.state),
            ("command", self.command_names, self.command),
            ("estimates", self.estimate_names, self.estimates),
        ):
            for i, name in enumerate(names):
                cols[f"{group}.{name}"] = np.asarray(array)[ts, agents, i]
        return pd.DataFrame(cols)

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


def run(
    scenario: Scenario,
    /,
    *,
    record: Optional[PathLike] = None,
    transport: str = "inproc",
    threads: int = 1,
    domain: str = "formation",
) -> Run:
    """Run a scenario and return its arrays and summary.

    The same run as ``formation run SCENARIO --summary … --record …`` on the command
    line, bit for bit: the simulator's Rust session is called directly, with the GIL
    released. Ctrl-C stops the run between two steps and raises ``KeyboardInterrupt``
    (a recording is finished as far as the run got).

    Parameters
    ----------
    scenario : path, str or dict
        A TOML file (``str`` or ``os.PathLike``), the name of a bundled scenario (see
        :func:`scenarios`), TOML text, or a dict with the same structure as the TOML.
    record : path, optional
        Also write an MCAP recording there (readable by :func:`read_recording` and
        Foxglove).
    transport : {"inproc", "iceoryx2"}, default "inproc"
        Where the agents exchange their messages: in this process, or over iceoryx2
        shared memory (one node per agent, agents as threads). The numbers are the same.
    threads : int, default 1
        Agent threads of the in-process transport.
    domain : str, default "formation"
        The iceoryx2 domain (prefix of the shared-memory resources).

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
    ValueError
        An unknown transport, or ``threads < 1``.
    KeyboardInterrupt
        Ctrl-C during the run.

    Examples
    --------
    >>> import tomllib
    >>> from formation import sim
    >>> d = tomllib.loads(sim.scenario_text("consensus_ring6_single_integrators"))
    >>> d["duration"] = 1.0
    >>> r = sim.run(d)
    >>> r.kind, r.position.shape[1:]
    ('single_integrator', (6, 3))
    >>> bool(r.disagreement[-1] < r.disagreement[0])
    True
    """
    if transport not in ("inproc", "iceoryx2"):
        raise ValueError(f"transport {transport!r}: expected 'inproc' or 'iceoryx2'")
    if threads < 1:
        raise ValueError(f"threads = {threads}: at least one thread runs the agents")
    d, summary = _run_scenario(
        _toml(scenario),
        None if record is None else os.fspath(record),
        transport=transport,
        threads=threads,
        domain=domain,
    )
    return Run._from_dict(d, json.loads(summary))


def _toml_value(value: Any) -> str:
    """A Python value as the text of a TOML value (``--set`` and ``--grid`` syntax)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, (int, str)):
        return str(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"a value to set must be a number, bool, string or list, not {type(value).__name__}")


def sweep(
    scenario: Scenario,
    /,
    *,
    grid: Optional[Dict[str, Sequence[Any]]] = None,
    seeds: int = 1,
    set: Optional[Dict[str, Any]] = None,
    workers: Optional[int] = None,
    frame: str = "pandas",
) -> Any:
    """Run a scenario over a grid of key values and seeds, in parallel: ``formation sweep``.

    Parameters
    ----------
    scenario : path, str or dict
        As for :func:`run`.
    grid : dict, optional
        Key path (``"law.k"``, ``"agents.inertia.values[1]"``) to the values it takes;
        the grid is the cartesian product, the first key varying slowest.
    seeds : int, default 1
        Seeds per grid point: the scenario's seed, then the next ones.
    set : dict, optional
        Key path to value, applied to every run before the grid.
    workers : int, optional
        Worker threads (default: all cores). The table is the same for any number.
    frame : {"pandas", "polars"}, default "pandas"
        The kind of data frame returned (polars only where it is installed).

    Returns
    -------
    DataFrame
        One row per run, grid point by grid point, seed by seed: ``grid``, ``seed``,
        one column per grid key, ``steps``, ``samples``, ``missed_messages``,
        ``rate_time``, ``disagreement_time``, ``ended_time`` (NaN where it never came)
        and for every metric ``M``: ``M_initial``, ``M_final``, ``M_min``, ``M_max``,
        ``M_tail_max`` — the columns of ``formation sweep --csv``.

    Raises
    ------
    formation.ScenarioError
        (a ValueError) an unknown key path (the message names it and the nearest key),
        a value of the wrong type, or a grid point whose scenario is not valid.

    Examples
    --------
    >>> from formation import sim
    >>> df = sim.sweep("tree13", grid={"law.mu": [2.0, 5.0]}, seeds=2, set={"duration": 8.5})
    >>> len(df), list(df.columns[:3])
    (4, ['grid', 'seed', 'law.mu'])
    """
    if frame not in ("pandas", "polars"):
        raise ValueError(f"frame {frame!r}: expected 'pandas' or 'polars'")
    if seeds < 1:
        raise ValueError(f"seeds = {seeds}: a sweep needs at least one seed")
    axes = [(path, [_toml_value(v) for v in values]) for path, values in (grid or {}).items()]
    overrides = [f"{path}={_toml_value(v)}" for path, v in (set or {}).items()]
    columns = _sweep_scenario(_toml(scenario), axes, seeds=seeds, set=overrides, workers=workers)
    module = importlib.import_module(frame)
    return module.DataFrame(columns)
