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

from ._formation import read_recording as _read_recording

__all__ = ["Run", "read_recording"]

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

    @property
    def agents(self) -> int:
        """The number of agents A."""
        return int(self.omega.shape[1])

    @classmethod
    def _from_dict(cls, d: Dict[str, Any], summary: Optional[Dict[str, Any]] = None) -> "Run":
        names = [f.name for f in cls.__dataclass_fields__.values()]  # type: ignore[attr-defined]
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
