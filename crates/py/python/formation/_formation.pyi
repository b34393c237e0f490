"""Type stubs of the extension module ``formation._formation`` (use the public modules)."""

from typing import Optional, Tuple

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "GainError",
    "RecordingError",
    "RotationError",
    "ScenarioError",
    "__version__",
    "angle",
    "as_quat",
    "exp",
    "from_quat",
    "half_angle_error",
    "hat",
    "log",
    "nearest_rotation",
    "trace_error",
    "vee",
]

class RotationError(ValueError): ...
class GainError(ValueError): ...
class ScenarioError(ValueError): ...
class RecordingError(ValueError): ...

_F = npt.NDArray[np.float64]

# --- formation.so3 -------------------------------------------------------------------
def hat(x: npt.ArrayLike, /) -> _F: ...
def vee(m: npt.ArrayLike, /) -> _F: ...
def exp(rotvec: npt.ArrayLike, /) -> _F: ...
def log(R: npt.ArrayLike, /, *, check: bool = True) -> _F: ...
def as_quat(R: npt.ArrayLike, /, *, scalar_first: bool = True, check: bool = True) -> _F: ...
def from_quat(q: npt.ArrayLike, /, *, scalar_first: bool = True) -> _F: ...
def nearest_rotation(m: npt.ArrayLike, /) -> _F: ...
def angle(R: npt.ArrayLike, /, *, check: bool = True) -> _F: ...
def trace_error(
    R_i: npt.ArrayLike,
    R_j: npt.ArrayLike,
    /,
    omega_i: Optional[npt.ArrayLike] = None,
    omega_j: Optional[npt.ArrayLike] = None,
    *,
    check: bool = True,
) -> Tuple[_F, _F, _F]: ...
def half_angle_error(
    R_i: npt.ArrayLike,
    R_j: npt.ArrayLike,
    /,
    omega_i: Optional[npt.ArrayLike] = None,
    omega_j: Optional[npt.ArrayLike] = None,
    *,
    antipodal: str = "printed",
    check: bool = True,
) -> Tuple[_F, _F, _F]: ...
