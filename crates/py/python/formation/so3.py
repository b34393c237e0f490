"""SO(3) geometry and the attitude error functions of Chapter 3, vectorized.

Every function takes one item — a vector of shape ``(3,)``, a matrix ``(3, 3)``, a
quaternion ``(4,)`` — or a stack of N of them, ``(N, 3)``, ``(N, 3, 3)``, ``(N, 4)``,
and returns the same stacking. The loop runs in Rust with the GIL released; stacks of
65 536 items or more are split over the available cores (set the environment variable
``FORMATION_THREADS=1`` to stay on one). Inputs are anything numpy can cast to ``float64``.

Relation to ``scipy.spatial.transform.Rotation``::

    exp(v)                       == Rotation.from_rotvec(v).as_matrix()
    log(R)                       == Rotation.from_matrix(R).as_rotvec()
    as_quat(R, scalar_first=False) ≅ Rotation.from_matrix(R).as_quat()   (up to the sign of q)
    from_quat(q, scalar_first=False) == Rotation.from_quat(q).as_matrix()
    angle(R)                     == Rotation.from_matrix(R).magnitude()

Quaternions here are scalar-first ``(w, x, y, z)`` with ``w ≥ 0`` by default; scipy's
default is scalar-last ``(x, y, z, w)`` with no sign fixed. Use :func:`to_scalar_last`
and :func:`to_scalar_first` to reorder existing arrays.
"""

from __future__ import annotations

from typing import NamedTuple, Optional, Union

import numpy as np
import numpy.typing as npt

from ._formation import as_quat, exp, from_quat, hat, log, nearest_rotation, vee
from ._formation import angle as _angle
from ._formation import half_angle_error as _half_angle_error
from ._formation import trace_error as _trace_error
from ._formation import weighted_error as _weighted_error

__all__ = [
    "ErrorEval",
    "angle",
    "as_quat",
    "exp",
    "from_quat",
    "half_angle_error",
    "hat",
    "log",
    "nearest_rotation",
    "to_scalar_first",
    "to_scalar_last",
    "trace_error",
    "vee",
    "weighted_error",
    "WeightedErrorEval",
]

ArrayLike = npt.ArrayLike
FloatOrArray = Union[float, "np.ndarray"]


class ErrorEval(NamedTuple):
    """An attitude error function evaluated along the flow.

    Attributes
    ----------
    value : float or ndarray (N,)
        The potential Ψ ≥ 0.
    vector : ndarray (3,) or (N, 3)
        The error vector ``e``, in the body frame of agent i, pointing from i towards j.
    rate : ndarray (3,) or (N, 3)
        Its time derivative ``ė`` along the kinematics (3.5).
    """

    value: FloatOrArray
    vector: np.ndarray
    rate: np.ndarray


def _scalar(x: np.ndarray) -> FloatOrArray:
    return float(x) if x.ndim == 0 else x


def angle(R: ArrayLike, /, *, check: bool = True) -> FloatOrArray:
    """The rotation angle ``θ = ‖log R‖ ∈ [0, π]`` [rad] (scipy: ``magnitude()``).

    Returns a float for one matrix, an array of shape (N,) for a stack.
    """
    return _scalar(_angle(R, check=check))


def trace_error(
    R_i: ArrayLike,
    R_j: ArrayLike,
    /,
    omega_i: Optional[ArrayLike] = None,
    omega_j: Optional[ArrayLike] = None,
    *,
    check: bool = True,
) -> ErrorEval:
    """The trace error between attitudes ``R_i`` and ``R_j``, Eqs. (3.37)–(3.38).

    With ``Q = R_iᵀ R_j``::

        Ψ = ½ tr(I − Q),   e = ½ (Q − Qᵀ)^∨,   ‖e‖ = sin θ
        ė = ½ (tr(Q) I − Qᵀ) (Ω_j − Qᵀ Ω_i)

    (3.36) sums ``tr(I − R_iᵀR_j)`` without the ½.

    Parameters
    ----------
    R_i, R_j : array_like, (3, 3) or (N, 3, 3)
        Attitudes; a single matrix broadcasts against a stack.
    omega_i, omega_j : array_like, (3,) or (N, 3), optional
        Body rates [rad/s] for the derivative; zero if omitted.
    check : bool, default True
        Reject non-rotations (``RotationError``).

    Returns
    -------
    ErrorEval
        ``(value, vector, rate)``.
    """
    v, e, r = _trace_error(R_i, R_j, omega_i, omega_j, check=check)
    return ErrorEval(_scalar(v), e, r)


def half_angle_error(
    R_i: ArrayLike,
    R_j: ArrayLike,
    /,
    omega_i: Optional[ArrayLike] = None,
    omega_j: Optional[ArrayLike] = None,
    *,
    antipodal: str = "printed",
    check: bool = True,
) -> ErrorEval:
    """The half-angle ("optimal norm") error between ``R_i`` and ``R_j``, Eqs. (3.41)–(3.43).

    With ``Q = R_iᵀ R_j`` and its unit quaternion ``(w, v)``, ``w ≥ 0``::

        Ψ = 2 − √(1 + tr Q) = 2 − 2w,   e = (Q − Qᵀ)^∨ / (2√(1 + tr Q)) = v,
        ‖e‖ = sin(θ/2),   ė = ½ (w ω + v × ω),   ω = Ω_j − Qᵀ Ω_i

    The vector is exactly the vector part of scipy's quaternion of ``Q`` with its sign
    fixed by ``w ≥ 0``. It is computed by Shepperd's extraction, stable up to θ = π,
    unlike the printed quotient (3.42) which cancels catastrophically there.

    Parameters
    ----------
    R_i, R_j : array_like, (3, 3) or (N, 3, 3)
    omega_i, omega_j : array_like, (3,) or (N, 3), optional
        Body rates [rad/s]; zero if omitted.
    antipodal : {"printed", "axis"}, default "printed"
        What to return at exactly θ = π, where the error is not differentiable:
        ``"printed"`` takes the "otherwise" branch of (3.47), ``½(Q − Qᵀ)^∨ = 0``;
        ``"axis"`` the unit rotation axis (largest component positive), an element of
        the generalized gradient (Remark 3.2).
    check : bool, default True
        Reject non-rotations (``RotationError``).

    Returns
    -------
    ErrorEval
        ``(value, vector, rate)``.
    """
    v, e, r = _half_angle_error(R_i, R_j, omega_i, omega_j, antipodal=antipodal, check=check)
    return ErrorEval(_scalar(v), e, r)


def to_scalar_last(q: ArrayLike, /) -> np.ndarray:
    """Reorder quaternions ``(w, x, y, z)`` → scipy's ``(x, y, z, w)`` (a copy)."""
    q = np.asarray(q, dtype=np.float64)
    if q.shape[-1:] != (4,):
        raise ValueError(f"q must have shape (4,) or (N, 4), got {q.shape}")
    return np.roll(q, -1, axis=-1)


def to_scalar_first(q: ArrayLike, /) -> np.ndarray:
    """Reorder quaternions scipy's ``(x, y, z, w)`` → ``(w, x, y, z)`` (a copy)."""
    q = np.asarray(q, dtype=np.float64)
    if q.shape[-1:] != (4,):
        raise ValueError(f"q must have shape (4,) or (N, 4), got {q.shape}")
    return np.roll(q, 1, axis=-1)


class WeightedErrorEval(NamedTuple):
    """The weighted tracking error of Section 3.4 evaluated along the flow.

    Attributes
    ----------
    value : float or ndarray (N,)
        ``Ψ = ½ tr(K_p (I − R_rᵀR))`` (3.101).
    vector : ndarray (3,) or (N, 3)
        ``e_R = ½ (K_p R_rᵀR − RᵀR_r K_p)^∨`` (3.104), body frame.
    rate : ndarray (3,) or (N, 3)
        ``ė_R = ½ [tr(RᵀR_r K_p) I − RᵀR_r K_p] e_ω`` (3.120).
    e_omega : ndarray (3,) or (N, 3)
        ``e_ω = ω − RᵀR_r ω_r`` (3.100) [rad/s].
    """

    value: FloatOrArray
    vector: np.ndarray
    rate: np.ndarray
    e_omega: np.ndarray


def weighted_error(
    K_p: ArrayLike,
    R: ArrayLike,
    R_ref: ArrayLike,
    /,
    omega: Optional[ArrayLike] = None,
    omega_ref: Optional[ArrayLike] = None,
    *,
    check: bool = True,
) -> WeightedErrorEval:
    """The weighted attitude tracking error, Eqs. (3.100)–(3.104) and (3.120).

    Parameters
    ----------
    K_p : array_like, (3, 3)
        Symmetric positive definite weight with three distinct eigenvalues
        (``GainError`` otherwise).
    R, R_ref : array_like, (3, 3) or (N, 3, 3)
        Body and reference attitudes; a single matrix broadcasts against a stack.
    omega, omega_ref : array_like, (3,) or (N, 3), optional
        Body and reference rates [rad/s]; zero if omitted.
    check : bool, default True
        Reject non-rotations (``RotationError``).
    """
    v, e, r, w = _weighted_error(K_p, R, R_ref, omega, omega_ref, check=check)
    return WeightedErrorEval(_scalar(v), e, r, w)
