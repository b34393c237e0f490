"""The attitude synchronization laws of Chapter 3 (Sections 3.2–3.3) as Python objects.

Each class holds validated gains (a bad gain raises :class:`formation.GainError`, a
``ValueError``, naming the gain) and computes torques two ways:

- :meth:`~SyncLaw.torque` — one agent, from its own attitude ``R`` (3, 3), body rate
  ``omega`` (3,) [rad/s] and its neighbours' broadcast attitudes (M, 3, 3), rates (M, 3)
  and edge weights (M,): what runs on a vehicle;
- :meth:`~SyncLaw.network` — every agent of a network at once, from the stacked
  attitudes (N, 3, 3), rates (N, 3) and the adjacency matrix (N, N) (``a[k, j]`` is the
  weight agent k gives to agent j; the diagonal is ignored).

Both return a :class:`LawOutput` ``(torque, J_hat_dot)``: the torque [N·m] in body axes
and, for adaptive laws, the time derivative of the inertia estimate ``Ĵ`` (``None`` for
the known-inertia laws). Integrating the state and the estimate is the caller's job.

With ``Ωʳ = Ω − Ω_d`` and ``s = Ωʳ − F`` (or ``Ωʳ − G``):

========================  ===================  =====================================
class                     equations            coupling, extra term
========================  ===================  =====================================
TraceKnownInertia         (3.13), ``Ĵ = J``    ``F = α Σ a (RₖᵀRⱼ − RⱼᵀRₖ)^∨``
TraceAdaptive             (3.13)+(3.20)        as TraceKnownInertia, ``Ĵ`` adapted
TraceRobustSmooth         (3.24)+(3.25)        + ``−Δ² s/(Δ‖s‖ + ε)``, σ-modification
TraceRobustSign           (3.32)–(3.34)        + ``−Δᵢ sign(sᵢ)``
HalfAngleKnownInertia     (3.47)               ``G = α Σ a v`` (half-angle vector)
HalfAngleAdaptive         (3.67)+(3.73)        symmetric adaptation
HalfAngleRobustSign       (3.77)–(3.79)        + ``−Δᵢ sign(sᵢ)``
HalfAngleRobustSmooth     (3.82)               + ``−Δ² s/(Δ‖s‖ + ε)``
========================  ===================  =====================================

Every law checks the condition ``μ l ≥ 1/(2α)`` of Theorems 3.1–3.3. The misprints of
the printed laws (signs of the robust terms, the transposed adaptation gradients,
the σ-term of (3.25)) are corrected as documented in the Rust crate ``formation-so3``
(module ``sync``).
"""

from __future__ import annotations

from typing import NamedTuple, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from ._formation import SyncLaw as _SyncLaw
from ._formation import TrackingLaw as _TrackingLaw
from ._formation import half_angle_disagreement, trace_disagreement

__all__ = [
    "GeometricTracking",
    "HalfAngleAdaptive",
    "HalfAngleKnownInertia",
    "HalfAngleRobustSign",
    "HalfAngleRobustSmooth",
    "LawOutput",
    "SyncLaw",
    "TraceAdaptive",
    "TraceKnownInertia",
    "TraceRobustSign",
    "TraceRobustSmooth",
    "half_angle_disagreement",
    "trace_disagreement",
]

ArrayLike = npt.ArrayLike
Vector = Union[Sequence[float], np.ndarray]


class LawOutput(NamedTuple):
    """What a law returns: the torque and, for adaptive laws, ``Ĵ̇``."""

    torque: np.ndarray
    """Control torque ``u`` [N·m], body axes: (3,) for one agent, (N, 3) for a network."""
    J_hat_dot: Optional[np.ndarray]
    """Time derivative of the inertia estimate, (3, 3) or (N, 3, 3); None without adaptation."""


class SyncLaw:
    """Base of the synchronization laws: the shared calls. Not instantiated directly."""

    _law: _SyncLaw

    @property
    def adaptive(self) -> bool:
        """Whether the law adapts an inertia estimate ``J_hat``."""
        return self._law.adaptive

    def __repr__(self) -> str:
        return repr(self._law)

    def torque(
        self,
        R: ArrayLike,
        omega: ArrayLike,
        R_neighbors: ArrayLike,
        omega_neighbors: ArrayLike,
        weights: ArrayLike,
        J_hat: Optional[ArrayLike] = None,
    ) -> LawOutput:
        """The torque of one agent (and ``Ĵ̇`` for adaptive laws).

        Parameters
        ----------
        R : (3, 3)
            The agent's attitude (body to inertial).
        omega : (3,)
            Its body rate [rad/s].
        R_neighbors : (M, 3, 3)
            The attitudes its M neighbours broadcast.
        omega_neighbors : (M, 3)
            Their body rates [rad/s].
        weights : (M,)
            The edge weights ``a_kj ≥ 0``.
        J_hat : (3, 3), required for adaptive laws
            The agent's current inertia estimate [kg·m²].
        """
        u, jd = self._law.torque(R, omega, R_neighbors, omega_neighbors, weights, J_hat)
        return LawOutput(u, jd)

    def network(
        self,
        R: ArrayLike,
        omega: ArrayLike,
        adjacency: ArrayLike,
        J_hat: Optional[ArrayLike] = None,
        inertia: Optional[ArrayLike] = None,
    ) -> LawOutput:
        """The torques of all N agents, every agent applying this law to its neighbours.

        Parameters
        ----------
        R : (N, 3, 3)
        omega : (N, 3)
        adjacency : (N, N)
            ``adjacency[k, j] = a_kj ≥ 0``; zero means no edge; the diagonal is ignored.
        J_hat : (N, 3, 3) or (3, 3), required for adaptive laws
            Each agent's inertia estimate (one matrix is used for every agent).
        inertia : (N, 3, 3) or (3, 3), optional, known-inertia laws only
            Per-agent inertias overriding the law's ``inertia`` (validated, GainError).
        """
        u, jd = self._law.network(R, omega, adjacency, J_hat, inertia)
        return LawOutput(u, jd)

    def lyapunov(
        self,
        R: ArrayLike,
        omega: ArrayLike,
        adjacency: ArrayLike,
        inertia: Optional[ArrayLike] = None,
        J_hat: Optional[ArrayLike] = None,
    ) -> float:
        """The law's Lyapunov function on the network state.

        (3.14) for the trace-error laws, (3.48) for the known-inertia half-angle laws,
        (3.68) for the adaptive half-angle laws; potentials shifted so that ``V ≥ 0``,
        with the ``½`` of (3.68) in (3.48) as the derivation needs. ``inertia`` (the
        true ``J``, (N, 3, 3) or (3, 3)) is required for adaptive laws; known-inertia
        laws default to their own.
        """
        return self._law.lyapunov(R, omega, adjacency, inertia, J_hat)


def _omega_d(omega_d: Optional[Vector]) -> Optional[np.ndarray]:
    return None if omega_d is None else np.asarray(omega_d, dtype=np.float64)


class TraceKnownInertia(SyncLaw):
    """Synchronization with the trace error and known inertia: (3.13) with ``Ĵ = J``.

    ``F = α Σ a (RₖᵀRⱼ − RⱼᵀRₖ)^∨``, ``u = −(JΩ)×Ω + J Ḟ + μ (F − Ω + Ω_d)``;
    Lyapunov function (3.14) with ``J̃ = 0``. The law Fig. 3.3 compares the optimal
    (half-angle) norm law (3.47) against.

    Parameters
    ----------
    mu, alpha, l, omega_d
        As :class:`TraceAdaptive`.
    inertia : (3, 3)
        The agent's inertia ``J`` [kg·m²], symmetric positive definite.
    """

    def __init__(
        self,
        *,
        mu: float,
        alpha: float,
        inertia: ArrayLike,
        l: float = 1.0,  # noqa: E741 (the thesis's symbol)
        omega_d: Optional[Vector] = None,
    ) -> None:
        self._law = _SyncLaw(
            "TraceKnownInertia",
            mu=mu,
            alpha=alpha,
            l=l,
            omega_d=_omega_d(omega_d),
            inertia=np.asarray(inertia, dtype=np.float64),
        )


class TraceAdaptive(SyncLaw):
    """Adaptive synchronization with the trace error, (3.13) + adaptation (3.20).

    ``u = −(ĴΩ)×Ω + Ĵ Ḟ + μ (F − Ω + Ω_d)``,
    ``Ĵ̇ = −d l [s Ḟᵀ + (s×Ω) Ωᵀ] − d σ Ĵ``; Lyapunov function (3.14).

    Parameters
    ----------
    mu : float
        Damping gain ``μ > 0``.
    alpha : float
        Coupling gain ``α > 0``.
    l : float, default 1
        Weight ``l > 0`` of the kinetic term of (3.14); ``μ l ≥ 1/(2α)`` is required.
    omega_d : (3,), default (0, 0, 1)
        Desired common body rate ``Ω_d`` [rad/s].
    d : float, default 1
        Adaptation rate ``d > 0``.
    sigma : float, default 0
        σ-modification ``σ ≥ 0``.
    """

    def __init__(
        self,
        *,
        mu: float,
        alpha: float,
        l: float = 1.0,  # noqa: E741 (the thesis's symbol)
        omega_d: Optional[Vector] = None,
        d: float = 1.0,
        sigma: float = 0.0,
    ) -> None:
        self._law = _SyncLaw(
            "TraceAdaptive", mu=mu, alpha=alpha, l=l, omega_d=_omega_d(omega_d), d=d, sigma=sigma
        )


class TraceRobustSmooth(SyncLaw):
    """Robust adaptive synchronization, smooth term, (3.24) + (3.25).

    Adds ``−Δ² s/(Δ‖s‖ + ε)`` to (3.13) for a disturbance ``‖δ‖ ≤ Δ`` and the
    σ-modification ``−d σ Ĵ`` to the adaptation (the sign of (3.25) corrected).

    Parameters
    ----------
    mu, alpha, l, omega_d, d, sigma
        As :class:`TraceAdaptive`.
    delta : float
        Disturbance bound ``Δ ≥ 0`` [N·m].
    epsilon : float
        Smoothing ``ε > 0``.
    """

    def __init__(
        self,
        *,
        mu: float,
        alpha: float,
        delta: float,
        epsilon: float,
        l: float = 1.0,  # noqa: E741
        omega_d: Optional[Vector] = None,
        d: float = 1.0,
        sigma: float = 0.0,
    ) -> None:
        self._law = _SyncLaw(
            "TraceRobustSmooth",
            mu=mu,
            alpha=alpha,
            l=l,
            omega_d=_omega_d(omega_d),
            d=d,
            sigma=sigma,
            delta=np.float64(delta),
            epsilon=epsilon,
        )


class TraceRobustSign(SyncLaw):
    """Robust adaptive synchronization, element-wise sign term, (3.32)–(3.34).

    Adds ``−Δᵢ sat(sᵢ/φ)`` (``φ = 0``: ``−Δᵢ sign(sᵢ)``, the sign of (3.32) corrected).

    Parameters
    ----------
    mu, alpha, l, omega_d, d, sigma
        As :class:`TraceAdaptive`.
    delta : float or (3,)
        Per-axis disturbance bounds ``Δᵢ ≥ 0`` [N·m].
    boundary_layer : float, default 0
        Boundary layer ``φ ≥ 0`` [rad/s] for actuators that cannot chatter.
    """

    def __init__(
        self,
        *,
        mu: float,
        alpha: float,
        delta: Union[float, Vector],
        l: float = 1.0,  # noqa: E741
        omega_d: Optional[Vector] = None,
        d: float = 1.0,
        sigma: float = 0.0,
        boundary_layer: float = 0.0,
    ) -> None:
        self._law = _SyncLaw(
            "TraceRobustSign",
            mu=mu,
            alpha=alpha,
            l=l,
            omega_d=_omega_d(omega_d),
            d=d,
            sigma=sigma,
            delta=np.asarray(delta, dtype=np.float64),
            boundary_layer=boundary_layer,
        )


class HalfAngleKnownInertia(SyncLaw):
    """Synchronization with the optimal (half-angle) norm and known inertia, (3.47).

    ``G = α Σ a v`` with ``v`` the half-angle error vector (3.42) (exact near π),
    ``u = −(JΩ)×Ω + J N + μ (G − Ω + Ω_d)``, ``N = Ġ`` computed analytically;
    Lyapunov function (3.48).

    Parameters
    ----------
    mu, alpha, l, omega_d
        As :class:`TraceAdaptive`.
    inertia : (3, 3)
        The agent's inertia ``J`` [kg·m²], symmetric positive definite.
    antipodal : {"printed", "axis"}, default "printed"
        What an exactly antipodal neighbour (θ = π) contributes; see
        :func:`formation.so3.half_angle_error`.
    """

    def __init__(
        self,
        *,
        mu: float,
        alpha: float,
        inertia: ArrayLike,
        l: float = 1.0,  # noqa: E741
        omega_d: Optional[Vector] = None,
        antipodal: str = "printed",
    ) -> None:
        self._law = _SyncLaw(
            "HalfAngleKnownInertia",
            mu=mu,
            alpha=alpha,
            l=l,
            omega_d=_omega_d(omega_d),
            inertia=np.asarray(inertia, dtype=np.float64),
            antipodal=antipodal,
        )


class HalfAngleAdaptive(SyncLaw):
    """Adaptive synchronization with the optimal norm, (3.67) + symmetric adaptation (3.73).

    ``u = −(ĴΩ)×Ω + Ĵ N + μ (G − Ω + Ω_d)``,
    ``Ĵ̇ = −(d l/2)[N sᵀ + Ω(s×Ω)ᵀ + s Nᵀ + (s×Ω)Ωᵀ] − d σ Ĵ`` (symmetric);
    Lyapunov function (3.68), Theorem 3.2.

    Parameters
    ----------
    mu, alpha, l, omega_d, d, sigma
        As :class:`TraceAdaptive`.
    antipodal : {"printed", "axis"}, default "printed"
        As :class:`HalfAngleKnownInertia`.
    """

    def __init__(
        self,
        *,
        mu: float,
        alpha: float,
        l: float = 1.0,  # noqa: E741
        omega_d: Optional[Vector] = None,
        d: float = 1.0,
        sigma: float = 0.0,
        antipodal: str = "printed",
    ) -> None:
        self._law = _SyncLaw(
            "HalfAngleAdaptive",
            mu=mu,
            alpha=alpha,
            l=l,
            omega_d=_omega_d(omega_d),
            d=d,
            sigma=sigma,
            antipodal=antipodal,
        )


class HalfAngleRobustSign(SyncLaw):
    """Robust adaptive synchronization with the optimal norm and sign term, (3.77)–(3.79).

    Parameters
    ----------
    mu, alpha, l, omega_d, d, sigma, antipodal
        As :class:`HalfAngleAdaptive`.
    delta : float or (3,)
        Per-axis disturbance bounds ``Δᵢ ≥ 0`` [N·m].
    boundary_layer : float, default 0
        Boundary layer ``φ ≥ 0`` [rad/s].
    """

    def __init__(
        self,
        *,
        mu: float,
        alpha: float,
        delta: Union[float, Vector],
        l: float = 1.0,  # noqa: E741
        omega_d: Optional[Vector] = None,
        d: float = 1.0,
        sigma: float = 0.0,
        boundary_layer: float = 0.0,
        antipodal: str = "printed",
    ) -> None:
        self._law = _SyncLaw(
            "HalfAngleRobustSign",
            mu=mu,
            alpha=alpha,
            l=l,
            omega_d=_omega_d(omega_d),
            d=d,
            sigma=sigma,
            delta=np.asarray(delta, dtype=np.float64),
            boundary_layer=boundary_layer,
            antipodal=antipodal,
        )


class HalfAngleRobustSmooth(SyncLaw):
    """Robust synchronization with the optimal norm and smooth term, known inertia, (3.82).

    Ultimate bound (3.87).

    Parameters
    ----------
    mu, alpha, l, omega_d, inertia, antipodal
        As :class:`HalfAngleKnownInertia`.
    delta : float
        Disturbance bound ``Δ ≥ 0`` [N·m].
    epsilon : float
        Smoothing ``ε > 0``.
    """

    def __init__(
        self,
        *,
        mu: float,
        alpha: float,
        inertia: ArrayLike,
        delta: float,
        epsilon: float,
        l: float = 1.0,  # noqa: E741
        omega_d: Optional[Vector] = None,
        antipodal: str = "printed",
    ) -> None:
        self._law = _SyncLaw(
            "HalfAngleRobustSmooth",
            mu=mu,
            alpha=alpha,
            l=l,
            omega_d=_omega_d(omega_d),
            inertia=np.asarray(inertia, dtype=np.float64),
            delta=np.float64(delta),
            epsilon=epsilon,
            antipodal=antipodal,
        )


class GeometricTracking:
    """Geometric attitude tracking with unknown time-varying inertia, Section 3.4.

    The moment (3.108) with ``ν`` of (3.161) and the adaptation (3.116) (``"gradient"``),
    the switching σ-modification (3.137) (``"sigma"``) or the Frobenius projection
    (3.154) (``"projection"``), for the inertia model ``I = I₀ + Σᵢ ψᵢ Iᵢ`` (3.92) with
    N = ``len(k) − 1`` time-varying terms (0 to 3). With ``s = e_ω + b₂ e_R`` and
    ``a = RᵀR_r ω̇_r − ω × RᵀR_r ω_r``::

        M = −b₁ e_R − d₁ e_ω + Î a + ω × Îω + Σ ψ̇ᵢ Îᵢ (ω − ½ s)
        Î̇ᵢ = −(kᵢ/2)(Λᵢ + Λᵢᵀ),  Λ₀ = a sᵀ + ω (s×ω)ᵀ,  Λᵢ = ψᵢ Λ₀ + ψ̇ᵢ (ω − ½s) sᵀ

    (the signs of (3.114) and (3.116) corrected, as documented in ``formation-so3``).

    Parameters
    ----------
    K_p : (3, 3)
        Error weight of (3.101): symmetric positive definite, distinct eigenvalues.
    b1, d1 : float
        Gains ``b₁, d₁ > 0``.
    sigma_min, sigma_max : float
        Bounds on the eigenvalues of the true inertia [kg·m²].
    k : sequence of N + 1 floats
        Adaptation gains ``k₀ … k_N > 0``.
    b2 : float, optional
        ``b₂ > 0``, checked against (3.124)–(3.125); default: the choice (3.126).
    adaptation : {"gradient", "sigma", "projection"}
    sigma0, m0 : sequences of N + 1 floats, for ``"sigma"``
    epsilon : sequence of N + 1 floats, for ``"projection"`` [(kg·m²)²]
    """

    def __init__(
        self,
        K_p: ArrayLike,
        *,
        b1: float,
        d1: float,
        sigma_min: float,
        sigma_max: float,
        k: Sequence[float],
        b2: Optional[float] = None,
        adaptation: str = "gradient",
        sigma0: Optional[Sequence[float]] = None,
        m0: Optional[Sequence[float]] = None,
        epsilon: Optional[Sequence[float]] = None,
    ) -> None:
        self._law = _TrackingLaw(
            np.asarray(K_p, dtype=np.float64),
            b1=b1,
            d1=d1,
            sigma_min=sigma_min,
            sigma_max=sigma_max,
            k=[float(x) for x in k],
            b2=b2,
            adaptation=adaptation,
            sigma0=None if sigma0 is None else [float(x) for x in sigma0],
            m0=None if m0 is None else [float(x) for x in m0],
            epsilon=None if epsilon is None else [float(x) for x in epsilon],
        )

    @property
    def terms(self) -> int:
        """The number N of time-varying inertia terms."""
        return self._law.terms

    @property
    def b2(self) -> float:
        """The gain ``b₂`` in use."""
        return self._law.b2

    def __repr__(self) -> str:
        return repr(self._law)

    def torque(
        self,
        R: ArrayLike,
        omega: ArrayLike,
        R_ref: ArrayLike,
        omega_ref: ArrayLike,
        omega_ref_dot: ArrayLike,
        I_hat: ArrayLike,
        psi: Sequence[float] = (),
        psi_dot: Sequence[float] = (),
    ) -> LawOutput:
        """The moment ``M`` [N·m] and the estimate rates ``Î̇ᵢ``, shape (N + 1, 3, 3).

        ``R, omega``: the body's attitude and rate; ``R_ref, omega_ref, omega_ref_dot``:
        the reference (rates in the reference frame); ``I_hat``: the estimates
        ``Î₀ … Î_N``, shape (N + 1, 3, 3); ``psi, psi_dot``: the N signals ``ψᵢ, ψ̇ᵢ``.
        """
        u, jd = self._law.torque(
            R, omega, R_ref, omega_ref, omega_ref_dot, I_hat, [float(x) for x in psi], [float(x) for x in psi_dot]
        )
        return LawOutput(u, jd)

    def lyapunov(
        self,
        R: ArrayLike,
        omega: ArrayLike,
        R_ref: ArrayLike,
        omega_ref: ArrayLike,
        inertia: ArrayLike,
        I_hat: ArrayLike,
        I_true: ArrayLike,
    ) -> float:
        """The Lyapunov function (3.106) with the true inertia (1, 3, 3) and parameters (N + 1, 3, 3)."""
        return self._law.lyapunov(R, omega, R_ref, omega_ref, inertia, I_hat, I_true)
