"""formation.consensus: graphs, spectra, the Section 4.2 estimators and their analysis."""

import math

import numpy as np
import pytest

import formation
from formation import consensus, sim
from formation.consensus import Estimator, Graph

# --- graphs and spectra ------------------------------------------------------------------


def test_spectra_match_closed_forms():
    n = 12
    k = np.arange(n)
    cases = [
        (Graph.line(n), 2 - 2 * np.cos(np.pi * k / n)),
        (Graph.ring(n), 2 - 2 * np.cos(2 * np.pi * k / n)),
        (Graph.complete(n), np.r_[0.0, np.full(n - 1, n)]),
        (Graph.star(n), np.r_[0.0, np.ones(n - 2), n]),
        (Graph.hypercube(4), np.repeat(2.0 * np.arange(5), [math.comb(4, j) for j in range(5)])),
    ]
    for g, expected in cases:
        np.testing.assert_allclose(consensus.laplacian_eigenvalues(g), np.sort(expected), atol=1e-10)


def test_sparse_lambda_2_of_the_10k_ring_meets_the_closed_form():
    lam, v = consensus.fiedler(Graph.ring(10_000))
    exact = 4 * math.sin(math.pi / 10_000) ** 2
    assert abs(lam - exact) < 1e-9 * exact
    assert v.shape == (10_000,)
    assert abs(v.sum()) < 1e-8 * np.abs(v).sum()


def test_sparse_solvers_match_dense_on_a_random_geometric_graph():
    g = Graph.random_geometric(400, 0.12, seed=3)
    assert g.is_connected()
    dense = consensus.laplacian_eigenvalues(g)
    assert abs(consensus.algebraic_connectivity(g) - dense[1]) < 1e-9 * dense[1]
    assert abs(consensus.largest_eigenvalue(g) - dense[-1]) < 1e-9 * dense[-1]
    lam, v = consensus.fiedler(g)
    np.testing.assert_allclose(g.laplacian() @ v, lam * v, atol=1e-8 * np.linalg.norm(v))


def test_laplacian_edges_degrees_and_grounding_agree():
    g = Graph.from_edges(4, [[0, 1], [1, 2], [2, 3], [3, 0]], [1.0, 2.0, 3.0, 4.0])
    L = g.laplacian()
    np.testing.assert_allclose(L.sum(axis=1), 0.0)
    np.testing.assert_allclose(np.diag(L), g.degrees())
    edges, w = g.edges()
    assert edges.shape == (4, 2) and edges.dtype == np.int64
    assert sorted(w) == [1.0, 2.0, 3.0, 4.0]
    np.testing.assert_allclose(g.grounded_laplacian([0]), L[1:, 1:])
    assert len(g) == 4 and g.edge_count == 4
    assert repr(g) == "Graph(agents=4, edges=4)"


def test_spanning_trees_match_kirchhoff():
    assert Graph.complete(5).spanning_trees() == 125  # n^(n-2)
    assert Graph.ring(7).spanning_trees() == 7
    assert Graph.tree(13, 3).spanning_trees() == 1
    assert Graph.from_edges(4, [[0, 1], [2, 3]]).spanning_trees() == 0


def test_bad_graphs_and_disconnected_spectra_are_refused_naming_the_value():
    with pytest.raises(ValueError, match=r"edge 1 \(1, 7\)"):
        Graph.from_edges(3, [[0, 1], [1, 7]])
    with pytest.raises(ValueError, match=r"weights has 1 entries for 2 edges"):
        Graph.from_edges(3, [[0, 1], [1, 2]], [1.0])
    with pytest.raises(ValueError, match=r"p = 1.5"):
        Graph.erdos_renyi(10, 1.5, 1)
    with pytest.raises(ValueError, match=r"radius = -1"):
        Graph.random_geometric(10, -1.0, 1)
    apart = Graph.from_edges(4, [[0, 1], [2, 3]])
    assert not apart.is_connected() and apart.component_count() == 2
    with pytest.raises(ValueError, match=r"connected"):
        consensus.fiedler(apart)
    with pytest.raises(ValueError, match=r"tolerance"):
        consensus.fiedler(Graph.ring(5), tolerance=float("nan"))


# --- field and estimators ----------------------------------------------------------------

H = np.array([[2.0, 0.5], [0.5, 1.0]])
SOURCE = np.array([1.0, -0.5])


def test_field_parameters_and_recovery_round_trip():
    eta = consensus.field_parameters(H, SOURCE, 3.0)
    np.testing.assert_allclose(eta, [2.0, 0.5, 1.0, *(-2 * H @ SOURCE)])
    p, h = consensus.recover_source(eta)
    np.testing.assert_allclose(p, SOURCE, atol=1e-14)
    np.testing.assert_allclose(h, H)
    iso = consensus.field_parameters(np.eye(3), [1.0, 2.0, 3.0], parametrization="isotropic")
    np.testing.assert_allclose(iso, [1.0, 2.0, 3.0])


def test_a_singular_estimated_hessian_and_bad_fields_raise_typed_errors():
    with pytest.raises(formation.SingularHessianError, match=r"singular"):
        consensus.recover_source([1.0, 1.0, 1.0, 0.3, 0.3])  # H = [[1, 1], [1, 1]]
    assert issubclass(formation.SingularHessianError, ValueError)
    with pytest.raises(ValueError, match=r"not symmetric"):
        consensus.field_parameters([[1.0, 2.0], [0.0, 1.0]], SOURCE)
    with pytest.raises(ValueError, match=r"H = I"):
        consensus.field_parameters(H, SOURCE, parametrization="isotropic")


def test_consensus_rate_is_the_printed_law():
    rng = np.random.default_rng(1)
    phi, est, nb, w = rng.normal(size=5), rng.normal(size=5), rng.normal(size=(3, 5)), [1.0, 2.0, 0.5]
    z = 0.7
    law = Estimator("consensus", 2.0)
    expected = -2.0 * phi * (phi @ est - z) - sum(wj * (est - nj) for wj, nj in zip(w, nb))
    np.testing.assert_allclose(law.rate(phi, z, est, nb, w), expected, rtol=1e-12)
    # the selfish estimator ignores its neighbours
    selfish = Estimator("selfish", 2.0)
    np.testing.assert_allclose(selfish.rate(phi, z, est, nb, w), -2.0 * phi * (phi @ est - z))
    # normalized: −Γ(φε/m² + Σ …) with m² = 1 + κφᵀφ
    norm = Estimator("normalized", 2.0, kappa=0.5)
    m2 = 1 + 0.5 * phi @ phi
    expected = -2.0 * (phi * (phi @ est - z) / m2 + sum(wj * (est - nj) for wj, nj in zip(w, nb)))
    np.testing.assert_allclose(norm.rate(phi, z, est, nb, w), expected, rtol=1e-12)


def test_recorded_data_and_two_time_scale_read_their_own_shapes():
    eta = np.array([3.0, 4.0])
    memory_phi = np.eye(2)
    rec = Estimator("recorded_data", 0.0, rho=1.0)
    rate = rec.rate([0.0, 0.0], 0.0, [0.0, 0.0], memory_phi=memory_phi, memory_z=memory_phi @ eta)
    np.testing.assert_allclose(rate, eta)  # the memory alone pulls η̂ = 0 to η
    tts = Estimator("two_time_scale", 1.0, beta=1.0, epsilon=0.01)
    start = np.array([np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2)])
    r = tts.rate([1.0, 0.0], 3.0, start, np.zeros((2, 2, 2)), [1.0, 1.0])
    assert r.shape == (4, 2)
    np.testing.assert_allclose(r[0], [3.0, 0.0])


def test_bad_gains_and_arrays_are_refused_naming_them():
    with pytest.raises(formation.GainError, match=r"gamma = 0"):
        Estimator("consensus", 0.0)
    with pytest.raises(formation.GainError, match=r"epsilon"):
        Estimator("two_time_scale", 1.0, beta=1.0)
    with pytest.raises(ValueError, match=r"kind = 'blimp'|kind = \"blimp\""):
        Estimator("blimp", 1.0)
    law = Estimator("consensus", 1.0)
    with pytest.raises(ValueError, match=r"phi has a NaN"):
        law.rate([np.nan, 0.0], 0.0, [0.0, 0.0])
    with pytest.raises(ValueError, match=r"estimate must have shape"):
        law.rate([1.0, 0.0], 0.0, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"neighbours must have shape"):
        law.rate([1.0, 0.0], 0.0, [0.0, 0.0], np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"h = -1"):
        law.step([1.0, 0.0], 0.0, [0.0, 0.0], h=-1.0)


def test_constant_regressor_error_decays_at_lambda_min_of_psi_plus_laplacian():
    # GIVEN four agents on a ring, each regressor one axis of R², constant (4.16)
    g = Graph.ring(4)
    phi = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    eta = np.array([1.0, -2.0])
    law = Estimator("consensus", 1.0)
    rate = consensus.constant_regressor_rate(g, phi, 1.0)
    assert rate > 0
    est = np.zeros((4, 2))
    edges, _ = g.edges()
    neighbours = [[j for e in edges for j in e if i in e and j != i] for i in range(4)]
    h, steps = 0.01, 2000
    errors = []
    for _ in range(steps):
        held = est.copy()
        est = np.array(
            [law.step(phi[i], phi[i] @ eta, held[i], held[neighbours[i]], h=h) for i in range(4)]
        )
        errors.append(np.linalg.norm(est - eta))
    # THEN the error decays at λ_min(Ψ + L⊗I) (slope of the log over the last 10 s)
    measured = -(math.log(errors[-1]) - math.log(errors[-1001])) / (1000 * h)
    assert abs(measured - rate) < 0.02 * rate, (measured, rate)


def test_excitation_rank_and_rate_bound():
    t = np.arange(0, 2001) * (np.pi / 500)
    e = consensus.excitation(np.c_[np.cos(t), np.sin(t)], np.pi / 500, 2 * np.pi)
    assert abs(e.alpha0 - 0.5) < 1e-5 and abs(e.beta0 - 0.5) < 1e-5
    a = np.c_[np.ones(101), np.zeros(101)]
    b = np.c_[np.zeros(101), 2 * np.ones(101)]
    assert consensus.excitation(a, 0.1, 1.0).alpha0 == 0.0
    both = consensus.excitation(np.stack([a, b]), 0.1, 1.0)
    assert abs(both.alpha0 - 1.0) < 1e-12 and abs(both.beta0 - 4.0) < 1e-12
    assert consensus.recorded_rank(np.eye(3)[:2]) == 2
    bound = consensus.rate_bound(
        agents=4, window=1.0, alpha0=0.5, beta0=2.0, regressor_bound=1.0,
        normalization_bound=2.0, gain_min=1.0, gain_max=1.0, lambda2=2.0, lambda_max=4.0,
    )
    assert 0.0 < bound["contraction"] <= 1.0
    assert bound["lyapunov_rate"] > 0.0
    with pytest.raises(ValueError, match=r"lambda2|λ₂|disconnected"):
        consensus.rate_bound(
            agents=4, window=1.0, alpha0=0.5, beta0=2.0, regressor_bound=1.0,
            normalization_bound=2.0, gain_min=1.0, gain_max=1.0, lambda2=0.0, lambda_max=4.0,
        )


def test_rate_bound_curves_of_figs_4_1_to_4_4():
    for form, (a, b, c) in [("sum", (1.0, 0.25, 0.5)), ("sum", (1.0, -0.5, 1.0)), ("max", (2.0, 1.0, 0.5))]:
        x, v, (xw, vw) = consensus.rate_bound_curve(form, a, b, c, 401)
        assert x.shape == v.shape == (401,)
        assert x[0] == -1.0 and x[-1] == 1.0
        np.testing.assert_allclose(v, v[::-1], atol=1e-12)  # even in x
        assert vw <= v.min() + 1e-9
    with pytest.raises(ValueError, match=r"form"):
        consensus.rate_bound_curve("product", 1.0, 1.0, 1.0)


# --- simulator runs --------------------------------------------------------------------------


def test_localization_runs_return_the_arrays_of_their_kind():
    r = sim.run("loc4_lines_consensus")
    assert r.kind == "sensing"
    assert r.position.shape[1:] == (4, 2)
    assert r.estimates.shape[1:] == (4, len(r.estimate_names))
    assert r.source_error[-1] < 1e-4 and r.hessian_error[-1] < 1e-4
    np.testing.assert_allclose(r.word("source_x")[-1], 1.0, atol=1e-4)
    assert np.all(np.diff(r.lyapunov) <= 1e-12 * r.lyapunov[0])
    selfish = sim.run("loc4_lines_selfish")
    assert selfish.error[-1] > 1.0


def test_weight_sdps_meet_their_closed_forms():
    # λ₂-maximising unit budgets: 2/(n−1) on the complete graph, 1/(n−1) on the star.
    for n in (4, 7):
        g, lam = consensus.Graph.complete(n).max_connectivity_weights(1.0)
        assert abs(lam - 2 / (n - 1)) < 1e-6
        _, w = g.edges()
        assert abs(w.sum() - 1.0) < 1e-6
        _, lam = consensus.Graph.star(n).max_connectivity_weights(1.0)
        assert abs(lam - 1 / (n - 1)) < 1e-6
        # The weighted graph's own spectrum gives the same λ₂.
        assert abs(np.sort(np.linalg.eigvalsh(g.laplacian()))[1] - 2 / (n - 1)) < 1e-6
    # Fastest mixing on a path: every weight ½, SLEM cos(π/n).
    g, slem = consensus.Graph.line(6).fastest_mixing_weights()
    assert abs(slem - np.cos(np.pi / 6)) < 1e-6
    np.testing.assert_allclose(g.edges()[1], 0.5, atol=1e-4)


def test_weight_sdps_refuse_bad_input():
    disconnected = consensus.Graph.from_edges(4, [[0, 1], [2, 3]])
    with pytest.raises(ValueError, match="connected"):
        disconnected.max_connectivity_weights(1.0)
    with pytest.raises(ValueError, match="connected"):
        disconnected.fastest_mixing_weights()
    with pytest.raises(ValueError, match="budget"):
        consensus.Graph.ring(5).max_connectivity_weights(float("nan"))
