"""Type stubs of the extension module ``formation._formation`` (use the public modules)."""

from typing import Any, Dict, List, Optional, Tuple, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "GainError",
    "InfeasibleError",
    "PolytopeError",
    "RecordingError",
    "RotationError",
    "ScenarioError",
    "SyncLaw",
    "TrackingLaw",
    "__version__",
    "angle",
    "as_quat",
    "bundled_scenario",
    "bundled_scenarios",
    "common_lyapunov",
    "exp",
    "from_quat",
    "half_angle_disagreement",
    "half_angle_error",
    "hat",
    "hinf_design",
    "hinf_norm",
    "log",
    "nearest_rotation",
    "read_recording",
    "robust_design",
    "run_scenario",
    "sync_law_kinds",
    "toml_from_json",
    "trace_disagreement",
    "trace_error",
    "validate_scenario",
    "vee",
    "vertex_eigenvalues",
    "weighted_error",
]

class RotationError(ValueError): ...
class GainError(ValueError): ...
class ScenarioError(ValueError): ...
class RecordingError(ValueError): ...
class PolytopeError(ValueError): ...
class InfeasibleError(ValueError): ...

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
def weighted_error(
    K_p: npt.ArrayLike,
    R: npt.ArrayLike,
    R_ref: npt.ArrayLike,
    /,
    omega: Optional[npt.ArrayLike] = None,
    omega_ref: Optional[npt.ArrayLike] = None,
    *,
    check: bool = True,
) -> Tuple[_F, _F, _F, _F]: ...

# --- formation.attitude --------------------------------------------------------------
@final
class SyncLaw:
    def __new__(
        cls,
        kind: str,
        *,
        mu: float,
        alpha: float,
        l: float = 1.0,
        omega_d: Optional[npt.ArrayLike] = None,
        inertia: Optional[npt.ArrayLike] = None,
        d: Optional[float] = None,
        sigma: float = 0.0,
        delta: Optional[npt.ArrayLike] = None,
        epsilon: Optional[float] = None,
        boundary_layer: float = 0.0,
        antipodal: str = "printed",
    ) -> SyncLaw: ...
    @property
    def kind(self) -> str: ...
    @property
    def adaptive(self) -> bool: ...
    def torque(
        self,
        r: npt.ArrayLike,
        omega: npt.ArrayLike,
        r_neighbors: npt.ArrayLike,
        omega_neighbors: npt.ArrayLike,
        weights: npt.ArrayLike,
        j_hat: Optional[npt.ArrayLike] = None,
    ) -> Tuple[_F, Optional[_F]]: ...
    def network(
        self,
        r: npt.ArrayLike,
        omega: npt.ArrayLike,
        adjacency: npt.ArrayLike,
        j_hat: Optional[npt.ArrayLike] = None,
        inertia: Optional[npt.ArrayLike] = None,
    ) -> Tuple[_F, Optional[_F]]: ...
    def lyapunov(
        self,
        r: npt.ArrayLike,
        omega: npt.ArrayLike,
        adjacency: npt.ArrayLike,
        inertia: Optional[npt.ArrayLike] = None,
        j_hat: Optional[npt.ArrayLike] = None,
    ) -> float: ...

@final
class TrackingLaw:
    def __new__(
        cls,
        k_p: npt.ArrayLike,
        *,
        b1: float,
        d1: float,
        sigma_min: float,
        sigma_max: float,
        k: List[float],
        b2: Optional[float] = None,
        adaptation: str = "gradient",
        sigma0: Optional[List[float]] = None,
        m0: Optional[List[float]] = None,
        epsilon: Optional[List[float]] = None,
    ) -> TrackingLaw: ...
    @property
    def terms(self) -> int: ...
    @property
    def b2(self) -> float: ...
    def torque(
        self,
        r: npt.ArrayLike,
        omega: npt.ArrayLike,
        r_ref: npt.ArrayLike,
        omega_ref: npt.ArrayLike,
        omega_ref_dot: npt.ArrayLike,
        i_hat: npt.ArrayLike,
        psi: List[float] = ...,
        psi_dot: List[float] = ...,
    ) -> Tuple[_F, _F]: ...
    def lyapunov(
        self,
        r: npt.ArrayLike,
        omega: npt.ArrayLike,
        r_ref: npt.ArrayLike,
        omega_ref: npt.ArrayLike,
        inertia: npt.ArrayLike,
        i_hat: npt.ArrayLike,
        i_true: npt.ArrayLike,
    ) -> float: ...

def sync_law_kinds() -> List[str]: ...
def trace_disagreement(r: npt.ArrayLike, adjacency: npt.ArrayLike) -> float: ...
def half_angle_disagreement(r: npt.ArrayLike, adjacency: npt.ArrayLike) -> float: ...

# --- formation.sim -------------------------------------------------------------------
def read_recording(path: str, /) -> Dict[str, Any]: ...
def run_scenario(
    toml: str,
    /,
    record: Optional[str] = None,
    transport: str = "inproc",
    threads: int = 1,
    domain: str = "formation",
) -> Tuple[Dict[str, Any], str]: ...
def validate_scenario(toml: str, /) -> None: ...
def toml_from_json(json: str, /) -> str: ...
def bundled_scenario(name: str, /) -> Optional[str]: ...
def bundled_scenarios() -> List[str]: ...

# --- formation.lmi -------------------------------------------------------------------
def robust_design(
    vertices: npt.ArrayLike,
    b: npt.ArrayLike,
    *,
    lambda2: float,
    b1: Optional[npt.ArrayLike] = None,
    lipschitz: float = 0.0,
) -> Dict[str, Any]: ...
def hinf_design(
    vertices: npt.ArrayLike,
    b: npt.ArrayLike,
    d: npt.ArrayLike,
    c: npt.ArrayLike,
    *,
    lambda2: float,
    lambda_max: Optional[float] = None,
    b1: Optional[npt.ArrayLike] = None,
    lipschitz: float = 0.0,
) -> Dict[str, Any]: ...
def hinf_norm(
    a: npt.ArrayLike, d: npt.ArrayLike, c: npt.ArrayLike, tol: float = 1e-09
) -> Tuple[float, float, float]: ...
def vertex_eigenvalues(
    vertices: npt.ArrayLike, b: npt.ArrayLike, law_gain: npt.ArrayLike, lambdas: List[float]
) -> npt.NDArray[np.complex128]: ...
def common_lyapunov(matrices: npt.ArrayLike) -> Tuple[_F, float]: ...
