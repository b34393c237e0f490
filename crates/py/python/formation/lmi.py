"""Consensus gains of linear agents by LMI, and their verification (Chapter 5.1).

Agents ``ẋᵢ = A(ρ)xᵢ + B uᵢ + B₁ f(xᵢ) + D ωᵢ`` (5.1), (5.4) whose matrix ``A(ρ)`` is
known only to lie in the convex hull of ``vertices`` (an array ``(p, n, n)``) and whose
nonlinearity ``f`` is Lipschitz with constant ``lipschitz``, under the consensus law
``uᵢ = k₂K Σⱼ aᵢⱼ(xᵢ − xⱼ)`` (5.7). The network enters through its Laplacian
eigenvalues only (``lambda2``, and ``lambda_max`` for the H∞ design), so one small LMI
per vertex serves a network of any size.

- :func:`robust_design` — the vertex LMIs (5.20): ``P``, ``k₃``, ``K = −½BᵀP⁻¹``,
  ``k₂ = k₃/λ₂``, the certified decay rate;
- :func:`hinf_design` — the H∞ vertex LMI (bounded-real lemma on the disagreement
  dynamics), ``γ`` minimized;
- :func:`hinf_norm` — the exact H∞ norm of ``C (sI − A)⁻¹ D`` (Hamiltonian bisection);
- :func:`vertex_eigenvalues` — the closed-loop disagreement eigenvalues
  ``eig(A_v + λₖ B k₂K)`` at every vertex and every ``λₖ``;
- :func:`common_lyapunov` — a common quadratic Lyapunov function of a set of matrices.

Infeasible LMIs raise :class:`InfeasibleError` (never a gain); a bad model raises
:class:`PolytopeError` naming the matrix. Both derive from ``ValueError``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Optional, Sequence

import numpy as np
import numpy.typing as npt

from ._formation import InfeasibleError, PolytopeError
from ._formation import common_lyapunov as _common_lyapunov
from ._formation import hinf_design as _hinf_design
from ._formation import hinf_norm as _hinf_norm
from ._formation import robust_design as _robust_design
from ._formation import vertex_eigenvalues as _vertex_eigenvalues

__all__ = [
    "HinfDesign",
    "HinfNorm",
    "InfeasibleError",
    "PolytopeError",
    "RobustDesign",
    "common_lyapunov",
    "hinf_design",
    "hinf_norm",
    "robust_design",
    "vertex_eigenvalues",
]

_F = npt.NDArray[np.float64]


@dataclass(frozen=True)
class RobustDesign:
    """A gain of the consensus law (5.7) certified by the vertex LMIs (5.20)."""

    p: _F
    """``P ≻ 0``; the Lyapunov function (5.11) is ``(1/n) Σᵢ eᵢᵀ P⁻¹ eᵢ``."""
    p_inv: _F
    """``P⁻¹``."""
    k: _F
    """``K = −½ Bᵀ P⁻¹`` (``m × n``)."""
    law_gain: _F
    """``k₂ K``, the matrix of ``uᵢ = k₂K Σⱼ aᵢⱼ(xᵢ − xⱼ)``."""
    k2: float
    """``k₂ = k₃/λ₂`` (any larger ``k₂`` keeps the certificate)."""
    k3: float
    """``k₃`` of (5.20)."""
    margin: float
    """The verified margin ``minₖ −λ_max(Fₖ)``."""
    decay_rate: float
    """The certified decay rate of ``V`` (5.11) [1/s]."""
    lambda2: float
    """The ``λ₂`` the design used."""
    iterations: int
    """Interior-point iterations of the program that gave the gain."""


@dataclass(frozen=True)
class HinfDesign:
    """An H∞ consensus gain and its certified level ``γ``."""

    p: _F
    """``P ≻ 0`` of the storage function ``Σᵢ eᵢᵀ P⁻¹ eᵢ``."""
    p_inv: _F
    """``P⁻¹``."""
    k: _F
    """``K = −½ Bᵀ P⁻¹``."""
    law_gain: _F
    """``k₂ K``."""
    k2: float
    """``k₂ = k₃/λ₂``."""
    k3: float
    """``k₃``."""
    gamma: float
    """The certified level: ``∫‖Z‖² ≤ γ² ∫‖Ω‖²`` from rest, at every model of the
    polytope and for every ``f`` with that Lipschitz constant."""
    scalings: _F
    """The S-procedure scalings, one per vertex (empty without a nonlinearity)."""
    lambda2: float
    """The ``λ₂`` the design used."""


class HinfNorm(NamedTuple):
    """The H∞ norm of ``C (sI − A)⁻¹ D``."""

    value: float
    """A gain attained at ``frequency``, within the tolerance of the norm."""
    upper: float
    """An upper bound of the norm."""
    frequency: float
    """The peak frequency [rad/s]."""


def robust_design(
    vertices: npt.ArrayLike,
    b: npt.ArrayLike,
    *,
    lambda2: float,
    b1: Optional[npt.ArrayLike] = None,
    lipschitz: float = 0.0,
) -> RobustDesign:
    """The robust consensus gain of the vertex LMIs (5.20).

    Parameters
    ----------
    vertices
        ``(p, n, n)``: the vertices ``A₁ … A_p`` of ``A(ρ)``.
    b
        ``(n, m)``: the input matrix ``B``.
    lambda2
        The algebraic connectivity ``λ₂ > 0`` of the network.
    b1, lipschitz
        The nonlinearity ``B₁ f(x)`` (``(n, q)``) and its Lipschitz constant ``k₁``.

    Raises
    ------
    PolytopeError
        Mismatched shapes, NaN, or a vertex whose ``(A_k, B)`` is not stabilizable.
    InfeasibleError
        No ``P``, ``k₃`` satisfies the LMIs: no gain.
    """
    r = _robust_design(vertices, b, lambda2=lambda2, b1=b1, lipschitz=lipschitz)
    return RobustDesign(**r)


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
) -> HinfDesign:
    """The H∞ consensus gain of the vertex LMI, ``γ`` minimized.

    ``d`` (``(n, w)``) is the disturbance input ``D``, ``c`` (``(p, n)``) the
    performance output ``zᵢ = C(xᵢ − x̄)`` (5.6); the rest as in :func:`robust_design`.

    Raises
    ------
    PolytopeError, InfeasibleError
    """
    r = _hinf_design(
        vertices, b, d, c, lambda2=lambda2, lambda_max=lambda_max, b1=b1, lipschitz=lipschitz
    )
    return HinfDesign(**r)


def hinf_norm(a: npt.ArrayLike, d: npt.ArrayLike, c: npt.ArrayLike, tol: float = 1e-9) -> HinfNorm:
    """The exact H∞ norm of ``C (sI − A)⁻¹ D`` for a Hurwitz ``A``.

    Raises
    ------
    ValueError
        ``A`` is not Hurwitz, or the shapes do not match.
    """
    return HinfNorm(*_hinf_norm(a, d, c, tol))


def vertex_eigenvalues(
    vertices: npt.ArrayLike,
    b: npt.ArrayLike,
    law_gain: npt.ArrayLike,
    lambdas: Sequence[float],
) -> npt.NDArray[np.complex128]:
    """``eig(A_v + λₖ B G)`` for every vertex and every ``λₖ``: shape ``(p, len(lambdas), n)``.

    The linear disagreement dynamics under ``G = k₂K`` are Hurwitz at vertex ``v`` iff
    every real part in ``[v]`` is negative.
    """
    return _vertex_eigenvalues(vertices, b, law_gain, list(lambdas))


def common_lyapunov(matrices: npt.ArrayLike) -> tuple[_F, float]:
    """``P ≻ 0``, ``tr P = 1``, with ``AₖᵀP + PAₖ ≺ 0`` for every ``Aₖ`` of ``matrices``
    (``(p, n, n)``), and its margin.

    Raises
    ------
    InfeasibleError
        No common quadratic Lyapunov function exists.
    """
    return _common_lyapunov(matrices)
