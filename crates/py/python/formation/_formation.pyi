"""Type stubs of the extension module ``formation._formation`` (use the public modules)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "Estimator",
    "Dither",
    "Field",
    "Filter",
    "GainError",
    "Graph",
    "InfeasibleError",
    "PolytopeError",
    "RecordingError",
    "RotationError",
    "ScenarioError",
    "Stepper",
    "SingularHessianError",
    "SeekingLaw",
    "SyncLaw",
    "TrackingLaw",
    "__version__",
    "algebraic_connectivity",
    "angle",
    "as_quat",
    "averaged_orbit",
    "bessel_j0",
    "bessel_j1",
    "bundled_scenario",
    "bundled_scenarios",
    "constant_regressor_rate",
    "excitation",
    "camouflage_gain",
    "camouflage_index",
    "common_lyapunov",
    "exp",
    "field_parameters",
    "fiedler",
    "from_quat",
    "half_angle_disagreement",
    "half_angle_error",
    "laplacian_eigenvalues",
    "largest_eigenvalue",
    "hat",
    "hinf_design",
    "hinf_norm",
    "log",
    "nearest_rotation",
    "rate_bound",
    "rate_bound_curve",
    "network_excitation",
    "read_recording",
    "recorded_rank",
    "recover_source",
    "robust_design",
    "run_scenario",
    "sweep_scenario",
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
class SingularHessianError(ValueError): ...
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
def sweep_scenario(
    toml: str,
    /,
    grid: List[Tuple[str, List[str]]],
    seeds: int = 1,
    set: List[str] = ...,
    workers: Optional[int] = None,
) -> Dict[str, Any]: ...
@final
class Stepper:
    def __new__(cls, toml: str, /, agent: int = 0) -> Stepper: ...
    @property
    def agent(self) -> int: ...
    @property
    def agents(self) -> int: ...
    @property
    def neighbours(self) -> List[int]: ...
    @property
    def total_steps(self) -> int: ...
    @property
    def step_size(self) -> float: ...
    @property
    def scenario(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def law(self) -> str: ...
    @property
    def state_names(self) -> List[str]: ...
    @property
    def command_names(self) -> List[str]: ...
    @property
    def metric_names(self) -> List[str]: ...
    def reset(self, seed: Optional[int] = None) -> Dict[str, Any]: ...
    def step(self, action: Optional[Sequence[float]] = None) -> Dict[str, Any]: ...

# --- formation.consensus -------------------------------------------------------------
_I = npt.NDArray[np.int64]

@final
class Graph:
    @staticmethod
    def line(n: int) -> Graph: ...
    @staticmethod
    def ring(n: int) -> Graph: ...
    @staticmethod
    def star(n: int) -> Graph: ...
    @staticmethod
    def complete(n: int) -> Graph: ...
    @staticmethod
    def tree(n: int, branching: int) -> Graph: ...
    @staticmethod
    def diamond() -> Graph: ...
    @staticmethod
    def cube() -> Graph: ...
    @staticmethod
    def grid(rows: int, cols: int) -> Graph: ...
    @staticmethod
    def hypercube(d: int) -> Graph: ...
    @staticmethod
    def erdos_renyi(n: int, p: float, seed: int) -> Graph: ...
    @staticmethod
    def random_geometric(n: int, radius: float, seed: int, dim: int = 2) -> Graph: ...
    @staticmethod
    def from_edges(
        n: int, edges: Sequence[Sequence[int]], weights: Optional[Sequence[float]] = None
    ) -> Graph: ...
    def __len__(self) -> int: ...
    @property
    def edge_count(self) -> int: ...
    def edges(self) -> Tuple[_I, _F]: ...
    def degrees(self) -> _F: ...
    def max_connectivity_weights(self, budget: float = 1.0) -> Tuple[Graph, float]: ...
    def fastest_mixing_weights(self) -> Tuple[Graph, float]: ...
    def laplacian(self) -> _F: ...
    def grounded_laplacian(self, removed: Sequence[int]) -> _F: ...
    def is_connected(self) -> bool: ...
    def component_count(self) -> int: ...
    def spanning_trees(self) -> Union[int, float]: ...

def laplacian_eigenvalues(graph: Graph, /) -> _F: ...
def fiedler(
    graph: Graph,
    /,
    *,
    tolerance: float = 1e-10,
    basis: int = 24,
    max_applications: int = 3000,
) -> Tuple[float, _F]: ...
def algebraic_connectivity(graph: Graph, /) -> float: ...
def largest_eigenvalue(
    graph: Graph,
    /,
    *,
    tolerance: float = 1e-10,
    basis: int = 24,
    max_applications: int = 3000,
) -> float: ...
@final
class Estimator:
    def __new__(
        cls,
        kind: str,
        gamma: float,
        *,
        kappa: Optional[float] = None,
        beta: Optional[float] = None,
        epsilon: Optional[float] = None,
        rho: Optional[float] = None,
    ) -> Estimator: ...
    def rate(
        self,
        phi: npt.ArrayLike,
        z: float,
        estimate: npt.ArrayLike,
        neighbours: Optional[npt.ArrayLike] = None,
        weights: Optional[npt.ArrayLike] = None,
        *,
        memory_phi: Optional[npt.ArrayLike] = None,
        memory_z: Optional[npt.ArrayLike] = None,
    ) -> _F: ...
    def step(
        self,
        phi: npt.ArrayLike,
        z: float,
        estimate: npt.ArrayLike,
        neighbours: Optional[npt.ArrayLike] = None,
        weights: Optional[npt.ArrayLike] = None,
        *,
        h: float,
        memory_phi: Optional[npt.ArrayLike] = None,
        memory_z: Optional[npt.ArrayLike] = None,
    ) -> _F: ...

def field_parameters(
    hessian: npt.ArrayLike,
    source: npt.ArrayLike,
    offset: float = 0.0,
    parametrization: str = "full",
) -> _F: ...
def recover_source(eta: npt.ArrayLike, /) -> Tuple[_F, _F]: ...
def excitation(regressors: npt.ArrayLike, step: float, window: float) -> Tuple[float, float, float]: ...
def constant_regressor_rate(graph: Graph, phi: npt.ArrayLike, gamma: float) -> float: ...
def recorded_rank(samples: npt.ArrayLike, /) -> int: ...
def rate_bound(
    *,
    agents: int,
    window: float,
    alpha0: float,
    beta0: float,
    regressor_bound: float,
    normalization_bound: float,
    gain_min: float,
    gain_max: float,
    lambda2: float,
    lambda_max: float,
) -> Dict[str, Any]: ...
def rate_bound_curve(
    form: str, a: float, b: float, c: float, points: int = 201
) -> Tuple[_F, _F, Tuple[float, float]]: ...
# --- formation.extremum ---------------------------------------------------------------
@final
class Field:
    def __new__(cls, spec: str, /, dimension: int) -> Field: ...
    @staticmethod
    def from_callable(f: Any, /, dimension: int) -> Field: ...
    @property
    def dimension(self) -> int: ...
    def value(self, points: npt.ArrayLike) -> Any: ...
    def extremum(self, goal: str = "maximize") -> Tuple[_F, float]: ...

@final
class Filter:
    def __new__(cls, kind: str, cutoff: float) -> Filter: ...
    def rate(self, state: float, input: npt.ArrayLike) -> Any: ...
    def output(self, state: float, input: float) -> float: ...
    def step(self, h: float, state: float, input: float) -> Tuple[float, float]: ...
    def at_rest(self, input: float) -> float: ...

@final
class Dither:
    def __new__(cls, spec: str, /, dimension: int) -> Dither: ...
    @property
    def dimension(self) -> int: ...
    def probe(self, t: npt.ArrayLike) -> _F: ...
    def probe_rate(self, t: npt.ArrayLike) -> _F: ...
    def demodulation(self, t: npt.ArrayLike) -> _F: ...
    def hessian_demodulation(self, t: npt.ArrayLike) -> _F: ...
    def excitation(self) -> _F: ...
    def check_hessian_estimation(self) -> None: ...

@final
class SeekingLaw:
    def __new__(
        cls,
        spec: str,
        /,
        dimension: int = 2,
        *,
        agent: int = 0,
        blind: bool = False,
        speed: Optional[float] = None,
        evader_speed: Optional[float] = None,
    ) -> SeekingLaw: ...
    @property
    def kind(self) -> str: ...
    @property
    def names(self) -> Dict[str, List[str]]: ...
    def output(
        self,
        t: float,
        state: npt.ArrayLike,
        input: Optional[npt.ArrayLike] = None,
        estimate: Optional[npt.ArrayLike] = None,
        neighbours: Optional[npt.ArrayLike] = None,
        weights: Optional[npt.ArrayLike] = None,
    ) -> Tuple[_F, _F]: ...
    def step(
        self,
        t: float,
        state: npt.ArrayLike,
        input: Optional[npt.ArrayLike] = None,
        estimate: Optional[npt.ArrayLike] = None,
        neighbours: Optional[npt.ArrayLike] = None,
        weights: Optional[npt.ArrayLike] = None,
        *,
        step: float,
    ) -> Tuple[_F, _F]: ...
    def broadcast(
        self,
        state: npt.ArrayLike,
        estimate: Optional[npt.ArrayLike] = None,
        input: Optional[npt.ArrayLike] = None,
    ) -> _F: ...
    def initial_estimate(
        self,
        state: npt.ArrayLike,
        input: Optional[npt.ArrayLike] = None,
        guess: Optional[npt.ArrayLike] = None,
        neighbours: Optional[npt.ArrayLike] = None,
        weights: Optional[npt.ArrayLike] = None,
    ) -> _F: ...
    def run(
        self,
        field: Field,
        state: npt.ArrayLike,
        *,
        duration: float,
        step: float,
        estimate: Optional[npt.ArrayLike] = None,
        every: int = 1,
        speed: Optional[float] = None,
    ) -> Dict[str, _F]: ...

def bessel_j0(x: npt.ArrayLike) -> Any: ...
def bessel_j1(x: npt.ArrayLike) -> Any: ...
def camouflage_index(relative_position: npt.ArrayLike, relative_velocity: npt.ArrayLike) -> Tuple[Any, Any]: ...
def camouflage_gain(ratio: float, radius: float, margin: float) -> float: ...
def averaged_orbit(
    *,
    speed: float,
    amplitude: float,
    steering: float,
    damping: float,
    high_pass: float,
    curvature: float,
    offset: float,
) -> Dict[str, Any]: ...
def network_excitation(dithers: List[Dither]) -> None: ...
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
