"""Graphs, Laplacian spectra and distributed source localization (Chapter 4.1–4.2).

- :class:`Graph` — undirected weighted communication graphs: generators (line, ring,
  star, complete, tree, diamond, cube, grid, hypercube, Erdős–Rényi, random geometric),
  the Laplacian ``L = D − A`` and its grounded form, connectivity, spanning-tree counts,
  and edge weights by semidefinite programming (``max_connectivity_weights``,
  ``fastest_mixing_weights``);
- spectra — :func:`laplacian_eigenvalues` (dense), :func:`fiedler`,
  :func:`algebraic_connectivity` and :func:`largest_eigenvalue` (sparse: a sparse
  Cholesky factorization and Lanczos, for graphs of 10⁴–10⁵ agents);
- :class:`Estimator` — one agent's estimator of Section 4.2: ``"selfish"`` (4.11),
  ``"consensus"`` (4.14), ``"normalized"`` (4.19), ``"two_time_scale"`` (4.70)–(4.71),
  ``"recorded_data"`` (4.74); its :meth:`~Estimator.rate` and :meth:`~Estimator.step`
  take numpy arrays;
- the field — :func:`field_parameters` (``η`` of (4.5)–(4.8), (4.78)) and
  :func:`recover_source` (``θ*`` and ``H`` from an estimate; ``SingularHessianError``);
- analysis — :func:`excitation` (windowed PE levels (4.12), (4.22)),
  :func:`constant_regressor_rate` (``λ_min(γΨ + L⊗I)``, (4.16)),
  :func:`recorded_rank` (4.77), :func:`rate_bound` (Theorem 4.1, (4.57)–(4.68)) and
  :func:`rate_bound_curve` (the curves of Figs. 4.1–4.4).

Bad input raises ``ValueError`` (or ``GainError``, ``SingularHessianError``) naming
the argument and its value.

Examples
--------
>>> import numpy as np
>>> from formation import consensus
>>> g = consensus.Graph.ring(10_000)
>>> lam, v = consensus.fiedler(g)
>>> bool(abs(lam - 4 * np.sin(np.pi / 10_000) ** 2) < 1e-9 * lam)
True
"""

from __future__ import annotations

from typing import NamedTuple

import numpy.typing as npt

from ._formation import (
    Estimator,
    Graph,
    SingularHessianError,
    algebraic_connectivity,
    constant_regressor_rate,
    field_parameters,
    fiedler,
    laplacian_eigenvalues,
    largest_eigenvalue,
    rate_bound,
    rate_bound_curve,
    recorded_rank,
    recover_source,
)
from ._formation import excitation as _excitation

__all__ = [
    "Estimator",
    "Excitation",
    "Graph",
    "SingularHessianError",
    "algebraic_connectivity",
    "constant_regressor_rate",
    "excitation",
    "field_parameters",
    "fiedler",
    "laplacian_eigenvalues",
    "largest_eigenvalue",
    "rate_bound",
    "rate_bound_curve",
    "recorded_rank",
    "recover_source",
]


class Excitation(NamedTuple):
    """Persistence-of-excitation levels over every window of length ``window`` [s]:
    ``alpha0 I ≤ (1/T₀)∫ φφᵀ ≤ beta0 I`` (4.12), (4.22)."""

    alpha0: float
    beta0: float
    window: float


def excitation(regressors: npt.ArrayLike, step: float, window: float) -> Excitation:
    """The windowed excitation levels of recorded regressors.

    Parameters
    ----------
    regressors : array_like, (T, P) or (A, T, P)
        One agent's regressors ``φ(t_k)`` sampled every ``step`` [s], or a network's
        (the collective levels of ``Σᵢ φᵢφᵢᵀ``, (4.22), (4.31)).
    step, window : float
        The sampling step and the window ``T₀`` [s] (a multiple of the step).

    Returns
    -------
    Excitation
        ``(alpha0, beta0, window)``.
    """
    return Excitation(*_excitation(regressors, step, window))
