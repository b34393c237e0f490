"""formation: spatial formation control from numpy.

The Rust core of the thesis *Spatial Formation Control*, vectorized over numpy arrays:

- :mod:`formation.attitude` — the synchronization laws of Chapter 3, per agent and per network;
- :mod:`formation.consensus` — graphs, Laplacian spectra, the source-localization
  estimators of Section 4.2 and their analysis;
- :mod:`formation.extremum` — extremum seeking, source seeking and motion camouflage
  (Sections 4.3–4.6): fields, dithers, filters and the seeking laws;
- :mod:`formation.lmi` — robust and H∞ consensus gains of linear agents by LMI (Chapter 5.1)
  and their verification;
- :mod:`formation.sim` — simulator runs and MCAP recordings as numpy arrays;
- :mod:`formation.so3` — hat/vee, exp/log, quaternions and the attitude error
  functions of Chapter 3, each on one item or a stack of N items;
- :mod:`formation.env` (imported on its own) — a Gymnasium-compatible environment: one
  agent of a scenario under a policy, the others under their laws.

Installed as the distribution ``formation-control`` (``pip install formation-control``);
the import name is ``formation``.

Conventions
-----------
- A rotation ``R`` maps body to inertial coordinates; kinematics ``Ṙ = R hat(Ω)``
  (3.5) with the body rate ``Ω`` in body axes.
- Quaternions are scalar-first ``(w, x, y, z)`` with ``w ≥ 0``; scipy's
  ``Rotation.as_quat()`` is scalar-last ``(x, y, z, w)`` — every quaternion function
  takes ``scalar_first=False`` for scipy's order.

Every bad input raises ``ValueError`` (or one of its subclasses below) with a message
naming the argument and, for stacks, the index of the offending element.
"""

from ._formation import (
    GainError,
    InfeasibleError,
    PolytopeError,
    RecordingError,
    RotationError,
    ScenarioError,
    SingularHessianError,
    __version__,
)
from . import attitude, consensus, extremum, sim, so3
from . import attitude, lmi, sim, so3

__all__ = [
    "GainError",
    "InfeasibleError",
    "PolytopeError",
    "RecordingError",
    "RotationError",
    "ScenarioError",
    "SingularHessianError",
    "__version__",
    "attitude",
    "consensus",
    "extremum",
    "lmi",
    "sim",
    "so3",
]
