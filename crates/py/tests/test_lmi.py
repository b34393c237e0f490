"""formation.lmi: robust and H∞ consensus gains by LMI, verified three ways from numpy
(closed-loop eigenvalues at every vertex, the exact H∞ norm against a frequency sweep,
and the certified level against that norm)."""

import numpy as np
import pytest

from formation import lmi


def chain(a0: float, a1: float, a2: float) -> np.ndarray:
    return np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-a0, -a1, -a2]])


# a₀ ∈ [−0.1, 0.5], a₁ ∈ [−0.2, 1], a₂ = 0.5: three of the four vertices unstable.
VERTICES = np.array([chain(a0, a1, 0.5) for a0 in (-0.1, 0.5) for a1 in (-0.2, 1.0)])
B = np.array([[0.0], [0.0], [1.0]])
# The Laplacian of a ring of six with the chord 0–3.
EDGES = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0), (0, 3)]


def laplacian_eigenvalues() -> np.ndarray:
    lap = np.zeros((6, 6))
    for i, j in EDGES:
        lap[i, i] += 1
        lap[j, j] += 1
        lap[i, j] -= 1
        lap[j, i] -= 1
    return np.linalg.eigvalsh(lap)[1:]


def test_robust_gain_makes_every_vertex_hurwitz_for_every_laplacian_eigenvalue() -> None:
    lambdas = laplacian_eigenvalues()
    d = lmi.robust_design(VERTICES, B, lambda2=lambdas[0], b1=B, lipschitz=0.3)
    assert d.margin > 0 and d.decay_rate > 0
    np.testing.assert_allclose(d.k, -0.5 * B.T @ d.p_inv, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(d.law_gain, d.k2 * d.k, rtol=1e-12)
    assert d.k2 == pytest.approx(d.k3 / lambdas[0])
    ev = lmi.vertex_eigenvalues(VERTICES, B, d.law_gain, lambdas)
    assert ev.shape == (4, 5, 3)
    assert ev.real.max() < 0
    # The same eigenvalues as numpy's, and the gain does the work: uncoupled, some
    # vertex is unstable.
    for v, a in enumerate(VERTICES):
        for k, lam in enumerate(lambdas):
            expected = np.sort_complex(np.linalg.eigvals(a + lam * B @ d.law_gain))
            np.testing.assert_allclose(np.sort_complex(ev[v, k]), expected, atol=1e-9)
    assert max(np.linalg.eigvals(a).real.max() for a in VERTICES) > 0


def test_infeasible_lmis_raise_and_return_no_gain() -> None:
    # A stable mode B cannot reach carries a nonlinearity too strong for any P.
    vertices = np.array([[[-0.1, 0.0], [0.0, 1.0]]])
    with pytest.raises(lmi.InfeasibleError, match="infeasible"):
        lmi.robust_design(vertices, [[0.0], [1.0]], lambda2=1.0, b1=[[1.0], [0.0]], lipschitz=5.0)


def test_bad_polytopes_raise_typed_errors_naming_the_matrix() -> None:
    with pytest.raises(lmi.PolytopeError, match="A_0 is 2 × 2, expected 3 × 3"):
        lmi.robust_design(np.array([-np.eye(2)]), B, lambda2=1.0)
    with pytest.raises(lmi.PolytopeError, match="NaN"):
        lmi.robust_design(np.array([[[np.nan, 0.0], [0.0, 0.0]]]), [[0.0], [1.0]], lambda2=1.0)
    with pytest.raises(lmi.PolytopeError, match="not stabilizable"):
        lmi.robust_design(np.array([[[2.0, 0.0], [0.0, 0.0]]]), [[0.0], [1.0]], lambda2=1.0)
    with pytest.raises(ValueError, match="3-D"):
        lmi.robust_design(np.eye(3), B, lambda2=1.0)
    assert issubclass(lmi.InfeasibleError, ValueError)


def test_feasp_example_has_a_common_lyapunov_function_and_a_perturbed_one_not() -> None:
    a = np.array(
        [
            [[-1.0, 2.0], [1.0, -3.0]],
            [[-0.8, 1.5], [1.3, -2.7]],
            [[-1.4, 0.9], [0.7, -2.0]],
        ]
    )
    p, margin = lmi.common_lyapunov(a)
    assert margin > 0 and np.trace(p) == pytest.approx(1.0)
    for ak in a:
        assert np.linalg.eigvalsh(ak.T @ p + p @ ak).max() < 0
    a[2] = [[0.4, 0.9], [0.7, -2.0]]  # an unstable vertex
    with pytest.raises(lmi.InfeasibleError):
        lmi.common_lyapunov(a)


def sweep(a: np.ndarray, d: np.ndarray, c: np.ndarray) -> float:
    n = a.shape[0]
    return max(
        np.linalg.svd(c @ np.linalg.solve(1j * w * np.eye(n) - a, d), compute_uv=False)[0]
        for w in np.linspace(0.0, 10.0, 20001)
    )


def test_hinf_norm_matches_a_frequency_sweep() -> None:
    a = np.array([[0.0, 1.0], [-1.0, -0.2]])
    n = lmi.hinf_norm(a, [[0.0], [1.0]], [[1.0, 0.0]])
    assert n.value == pytest.approx(1.0 / (0.2 * np.sqrt(0.99)), rel=1e-8)
    assert n.upper >= n.value
    assert n.frequency == pytest.approx(np.sqrt(0.98), rel=1e-3)
    s = sweep(a, np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]))
    assert s <= n.upper and s >= n.value * (1 - 1e-4)
    with pytest.raises(ValueError, match="Hurwitz"):
        lmi.hinf_norm([[0.5]], [[1.0]], [[1.0]])


def test_certified_gamma_bounds_the_exact_norm_at_every_vertex_and_eigenvalue() -> None:
    vertices = np.array([chain(a0, a1, 1.0) for a0 in (0.1, 0.4) for a1 in (0.5, 1.5)])
    d, c = np.array([[0.0], [1.0], [0.5]]), np.array([[1.0, 0.0, 0.0]])
    lambdas = laplacian_eigenvalues()
    h = lmi.hinf_design(
        vertices, B, d, c, lambda2=lambdas[0], lambda_max=lambdas[-1], b1=B, lipschitz=0.3
    )
    exact = max(
        lmi.hinf_norm(a + lam * B @ h.law_gain, d, c).value for a in vertices for lam in lambdas
    )
    assert h.gamma >= exact > 0
    assert h.scalings.shape == (4,)
