"""formation.attitude: the synchronization laws from Python."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import formation
from formation import attitude, so3

J = np.diag([1.0, 1.5, 2.0])
OMEGA_D = np.array([0.0, 0.0, 1.0])
COMPLETE3 = np.ones((3, 3)) - np.eye(3)


def make_all():
    return [
        attitude.TraceKnownInertia(mu=5.0, alpha=1.0, inertia=J),
        attitude.TraceAdaptive(mu=5.0, alpha=1.0),
        attitude.TraceRobustSmooth(mu=5.0, alpha=3.0, delta=math.sqrt(300), epsilon=1.0, sigma=1.0),
        attitude.TraceRobustSign(mu=5.0, alpha=1.0, delta=[1.0, 2.0, 3.0], boundary_layer=0.1),
        attitude.HalfAngleKnownInertia(mu=5.0, alpha=1.0, inertia=J),
        attitude.HalfAngleAdaptive(mu=5.0, alpha=1.0),
        attitude.HalfAngleRobustSign(mu=5.0, alpha=1.0, delta=2.0),
        attitude.HalfAngleRobustSmooth(mu=5.0, alpha=1.0, inertia=J, delta=20.0, epsilon=1.0),
    ]


def test_every_core_synchronization_law_has_a_python_class():
    """The core's list of laws (SyncLawKind::ALL) against the package's classes."""
    from formation import _formation

    kinds = _formation.sync_law_kinds()
    assert len(kinds) == 8
    classes = {name for name in attitude.__all__ if isinstance(getattr(attitude, name), type)}
    assert set(kinds) <= classes, set(kinds) - classes
    assert [type(law).__name__ for law in make_all()] == kinds


def random_network(rng, n):
    r = Rotation.random(n, random_state=rng).as_matrix()
    w = rng.normal(size=(n, 3))
    return r, w


@pytest.mark.parametrize("law", make_all(), ids=lambda law: type(law).__name__)
def test_network_rows_equal_the_per_agent_torques(rng, law):
    r, w = random_network(rng, 4)
    adj = np.array([[0, 1, 0, 2.0], [1, 0, 1, 0], [0, 1, 0, 1], [2, 0, 1, 0]])
    j_hat = np.stack([J * (1 + 0.1 * k) for k in range(4)]) if law.adaptive else None
    net = law.network(r, w, adj, J_hat=j_hat)
    assert net.torque.shape == (4, 3)
    for k in range(4):
        nb = [j for j in range(4) if j != k and adj[k, j] != 0]
        one = law.torque(r[k], w[k], r[nb], w[nb], adj[k, nb], None if j_hat is None else j_hat[k])
        np.testing.assert_array_equal(one.torque, net.torque[k])
        if law.adaptive:
            np.testing.assert_array_equal(one.J_hat_dot, net.J_hat_dot[k])
        else:
            assert one.J_hat_dot is None and net.J_hat_dot is None


def test_half_angle_known_inertia_is_equation_3_47(rng):
    """u = −(JΩ)×Ω + J N + μ (G − Ω + Ω_d), G = α Σ a v, N = α Σ a v̇."""
    mu, alpha = 4.0, 0.7
    law = attitude.HalfAngleKnownInertia(mu=mu, alpha=alpha, inertia=J, omega_d=OMEGA_D)
    r, w = random_network(rng, 3)
    a = np.array([1.0, 0.5])
    e = so3.half_angle_error(r[0], r[1:], w[0], w[1:])
    g = alpha * (a[:, None] * e.vector).sum(axis=0)
    n = alpha * (a[:, None] * e.rate).sum(axis=0)
    expect = -np.cross(J @ w[0], w[0]) + J @ n + mu * (g - w[0] + OMEGA_D)
    np.testing.assert_allclose(law.torque(r[0], w[0], r[1:], w[1:], a).torque, expect, atol=1e-13)


def test_trace_adaptive_is_equations_3_13_and_3_20(rng):
    mu, alpha, l, d = 5.0, 1.0, 0.8, 2.0
    law = attitude.TraceAdaptive(mu=mu, alpha=alpha, l=l, d=d)
    r, w = random_network(rng, 3)
    j_hat = np.diag([1.2, 1.1, 0.9])
    e = so3.trace_error(r[0], r[1:], w[0], w[1:])
    f = 2 * alpha * e.vector.sum(axis=0)  # α Σ (Q − Qᵀ)^∨ = 2α Σ e
    fdot = 2 * alpha * e.rate.sum(axis=0)
    s = w[0] - OMEGA_D - f
    u = -np.cross(j_hat @ w[0], w[0]) + j_hat @ fdot + mu * (f - w[0] + OMEGA_D)
    jd = -d * l * (np.outer(s, fdot) + np.outer(np.cross(s, w[0]), w[0]))
    out = law.torque(r[0], w[0], r[1:], w[1:], [1.0, 1.0], j_hat)
    np.testing.assert_allclose(out.torque, u, atol=1e-13)
    np.testing.assert_allclose(out.J_hat_dot, jd, atol=1e-13)


def test_half_angle_adaptive_keeps_the_estimate_symmetric(rng):
    law = attitude.HalfAngleAdaptive(mu=5.0, alpha=1.0)
    r, w = random_network(rng, 5)
    out = law.network(r, w, np.ones((5, 5)), J_hat=J)
    np.testing.assert_allclose(out.J_hat_dot, np.swapaxes(out.J_hat_dot, 1, 2), atol=1e-14)


def rk_step(law, r, w, j_hat, j_true, adj, h):
    """One step: Euler on the estimate, Lie–Euler on SO(3), explicit midpoint on Ω."""
    jinv = np.linalg.inv(j_true)

    def wdot(r, w, j_hat):
        u, jd = law.network(r, w, adj, J_hat=j_hat)
        jw = np.einsum("ij,nj->ni", j_true, w)
        return np.einsum("ij,nj->ni", jinv, np.cross(jw, w) + u), jd

    a, jd = wdot(r, w, j_hat)
    wm = w + 0.5 * h * a
    rm = np.einsum("nij,njk->nik", r, so3.exp(0.5 * h * w))
    am, jdm = wdot(rm, wm, j_hat + 0.5 * h * jd)
    r_new = so3.nearest_rotation(np.einsum("nij,njk->nik", r, so3.exp(h * wm)))
    return r_new, w + h * am, j_hat + h * jdm


def test_closed_loop_fig_3_6_synchronizes_and_v_decreases(rng):
    """Fig. 3.6–3.7 setup: (3.13)+(3.20), 3 agents, complete graph, μ = 5, α = 1."""
    law = attitude.TraceAdaptive(mu=5.0, alpha=1.0, omega_d=OMEGA_D)
    r = Rotation.from_rotvec(rng.uniform(-1, 1, size=(3, 3))).as_matrix()
    w = rng.normal(size=(3, 3))
    j_hat = np.broadcast_to(np.diag([0.8, 1.2, 2.5]), (3, 3, 3)).copy()
    h, steps = 0.002, 3000
    psi0 = attitude.trace_disagreement(r, COMPLETE3)
    v = [law.lyapunov(r, w, COMPLETE3, inertia=J, J_hat=j_hat)]
    for _ in range(steps):
        r, w, j_hat = rk_step(law, r, w, j_hat, J, COMPLETE3, h)
        v.append(law.lyapunov(r, w, COMPLETE3, inertia=J, J_hat=j_hat))
    v = np.array(v)
    assert np.all(np.diff(v) <= 1e-6 * v[0])
    assert np.max(np.abs(w - OMEGA_D)) < 0.05
    assert attitude.trace_disagreement(r, COMPLETE3) < 1e-2 * psi0


def test_disagreements_match_their_definitions(rng):
    r, _ = random_network(rng, 4)
    adj = rng.uniform(0, 1, size=(4, 4))
    adj = adj + adj.T
    q = np.einsum("kji,mjl->kmil", r, r)
    tr = np.trace(q, axis1=2, axis2=3)
    off = ~np.eye(4, dtype=bool)
    np.testing.assert_allclose(attitude.trace_disagreement(r, adj), np.sum((adj * (3 - tr))[off]), rtol=1e-12)
    np.testing.assert_allclose(
        attitude.half_angle_disagreement(r, adj), np.sum((adj * (2 - np.sqrt(1 + tr)))[off]), rtol=1e-12
    )


def test_per_agent_inertias_override_the_known_inertia(rng):
    law = attitude.HalfAngleKnownInertia(mu=5.0, alpha=1.0, inertia=np.eye(3))
    r, w = random_network(rng, 2)
    same = law.network(r, w, np.ones((2, 2)), inertia=np.eye(3))
    np.testing.assert_array_equal(same.torque, law.network(r, w, np.ones((2, 2))).torque)
    other = attitude.HalfAngleKnownInertia(mu=5.0, alpha=1.0, inertia=J)
    np.testing.assert_array_equal(
        law.network(r, w, np.ones((2, 2)), inertia=np.stack([J, J])).torque,
        other.network(r, w, np.ones((2, 2))).torque,
    )


# --- gains and inputs --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: attitude.TraceAdaptive(mu=-1.0, alpha=1.0), r"gain `mu` = -1 must be strictly positive"),
        (lambda: attitude.TraceAdaptive(mu=5.0, alpha=0.0), r"gain `alpha` = 0 must be strictly positive"),
        (lambda: attitude.TraceAdaptive(mu=5.0, alpha=1.0, l=math.nan), r"gain `l` = NaN is not finite"),
        (lambda: attitude.TraceAdaptive(mu=0.1, alpha=1.0), r"μ l ≥ 1/\(2α\) = 0.5"),
        (lambda: attitude.TraceAdaptive(mu=5.0, alpha=1.0, d=0.0), r"gain `d` = 0 must be strictly positive"),
        (lambda: attitude.TraceAdaptive(mu=5.0, alpha=1.0, sigma=-1.0), r"gain `sigma` = -1 must be non-negative"),
        (
            lambda: attitude.TraceRobustSmooth(mu=5.0, alpha=1.0, delta=1.0, epsilon=0.0),
            r"gain `epsilon` = 0 must be strictly positive",
        ),
        (
            lambda: attitude.TraceRobustSign(mu=5.0, alpha=1.0, delta=[1.0, -1.0, 1.0]),
            r"gain `delta` = -1 must be non-negative",
        ),
        (
            lambda: attitude.HalfAngleKnownInertia(mu=5.0, alpha=1.0, inertia=-np.eye(3)),
            r"gain `inertia` is not positive definite",
        ),
        (
            lambda: attitude.HalfAngleKnownInertia(mu=5.0, alpha=1.0, inertia=[[1, 1, 0], [0, 1, 0], [0, 0, 1]]),
            r"gain `inertia` is not symmetric",
        ),
        (
            lambda: attitude.HalfAngleKnownInertia(mu=5.0, alpha=1.0, inertia=np.eye(3), omega_d=[0, np.inf, 0]),
            r"gain `omega_d` = inf is not finite",
        ),
    ],
)
def test_bad_gains_raise_gain_error_naming_the_gain(build, message):
    with pytest.raises(formation.GainError, match=message):
        build()
    assert issubclass(formation.GainError, ValueError)


def test_bad_options_raise():
    with pytest.raises(ValueError, match=r'antipodal must be "printed" or "axis"'):
        attitude.HalfAngleAdaptive(mu=5.0, alpha=1.0, antipodal="sideways")
    with pytest.raises(ValueError, match=r"delta must be a float or 3 floats"):
        attitude.TraceRobustSign(mu=5.0, alpha=1.0, delta=[1.0, 2.0])
    with pytest.raises(ValueError, match=r"omega_d must have shape \(3,\)"):
        attitude.TraceAdaptive(mu=5.0, alpha=1.0, omega_d=[0.0, 1.0])


def test_bad_call_inputs_raise_clear_errors(rng):
    r, w = random_network(rng, 3)
    adaptive = attitude.TraceAdaptive(mu=5.0, alpha=1.0)
    known = attitude.HalfAngleKnownInertia(mu=5.0, alpha=1.0, inertia=J)
    with pytest.raises(TypeError, match=r"TraceAdaptive adapts an inertia estimate: pass J_hat"):
        adaptive.network(r, w, COMPLETE3)
    with pytest.raises(TypeError, match=r"known inertia and no estimate: J_hat must be None"):
        known.network(r, w, COMPLETE3, J_hat=J)
    with pytest.raises(ValueError, match=r"adjacency must have shape \(3, 3\) for 3 agents"):
        known.network(r, w, np.ones((2, 2)))
    with pytest.raises(ValueError, match=r"adjacency\[0, 1\] = -1 must be finite and non-negative"):
        known.network(r, w, -COMPLETE3)
    with pytest.raises(ValueError, match=r"omega must be a stack of 3 rates"):
        known.network(r, w[:2], COMPLETE3)
    bad = r.copy()
    bad[1] *= 1.1
    with pytest.raises(formation.RotationError, match=r"^R\[1\] is not a rotation"):
        known.network(bad, w, COMPLETE3)
    with pytest.raises(ValueError, match=r"weights must hold one weight per neighbour \(2\), got 1"):
        known.torque(r[0], w[0], r[1:], w[1:], [1.0])
    with pytest.raises(formation.GainError, match=r"J\[1\]: gain `inertia` is not positive definite"):
        known.network(r, w, COMPLETE3, inertia=np.stack([J, -J, J]))
    with pytest.raises(TypeError, match=r"lyapunov needs the true inertias"):
        adaptive.lyapunov(r, w, COMPLETE3, J_hat=J)


# --- tracking (Section 3.4) ---------------------------------------------------------------

KP = np.diag([1.0, 1.5, 2.0])


def tracking(**kw):
    args = dict(b1=2.0, d1=8.0, sigma_min=0.5, sigma_max=3.0, k=[1.0])
    args.update(kw)
    return attitude.GeometricTracking(KP, **args)


def test_tracking_moment_is_equation_3_108(rng):
    law = tracking()
    r, rr = Rotation.random(2, random_state=rng).as_matrix()
    w, wr, wrd = rng.normal(size=(3, 3))
    i_hat = np.diag([1.1, 1.4, 2.2])
    out = law.torque(r, w, rr, wr, wrd, i_hat[None])
    e = so3.weighted_error(KP, r, rr, w, wr)
    p = r.T @ rr
    a = p @ wrd - np.cross(w, p @ wr)
    expect = -2.0 * e.vector - 8.0 * e.e_omega + i_hat @ a + np.cross(w, i_hat @ w)
    np.testing.assert_allclose(out.torque, expect, atol=1e-12)
    assert out.J_hat_dot.shape == (1, 3, 3)
    np.testing.assert_allclose(out.J_hat_dot[0], out.J_hat_dot[0].T, atol=1e-14)


def test_tracking_closed_loop_converges_and_v_decreases(rng):
    law = tracking()
    j_true = np.diag([1.0, 1.4, 2.1])
    r = so3.exp([0.6, -0.4, 0.3])
    w = np.zeros(3)
    i_hat = np.diag([0.8, 1.2, 2.5])[None].copy()
    rr, wr = np.eye(3), np.zeros(3)
    h = 0.002
    v = []
    for _ in range(4000):
        v.append(law.lyapunov(r, w, rr, wr, j_true[None], i_hat, j_true[None]))
        out = law.torque(r, w, rr, wr, np.zeros(3), i_hat)
        wd = np.linalg.solve(j_true, np.cross(j_true @ w, w) + out.torque)
        r = so3.nearest_rotation(r @ so3.exp(h * w))
        w = w + h * wd
        i_hat = i_hat + h * out.J_hat_dot
    v = np.array(v)
    assert np.all(np.diff(v) <= 1e-6 * v[0])
    assert so3.angle(r) < 0.1 * np.linalg.norm([0.6, -0.4, 0.3]) and np.linalg.norm(w) < 0.05
    assert v[-1] < 0.1 * v[0]


def test_tracking_gains_are_validated():
    with pytest.raises(formation.GainError, match=r"b1"):
        tracking(b1=-1.0)
    with pytest.raises(formation.GainError, match=r"K_p needs three distinct eigenvalues"):
        attitude.GeometricTracking(np.eye(3), b1=2.0, d1=8.0, sigma_min=0.5, sigma_max=3.0, k=[1.0])
    with pytest.raises(ValueError, match=r"k must hold N \+ 1 adaptation gains"):
        tracking(k=[1.0] * 5)
    with pytest.raises(ValueError, match=r'adaptation must be "gradient", "sigma" or "projection"'):
        tracking(adaptation="magic")
    with pytest.raises(TypeError, match=r'adaptation "projection" needs `epsilon`'):
        tracking(adaptation="projection")
    law = tracking(k=[1.0, 0.5], adaptation="projection", epsilon=[30.0, 5.0])
    assert law.terms == 1 and law.b2 > 0
    with pytest.raises(ValueError, match=r"psi must hold N = 1 values, got 0"):
        law.torque(np.eye(3), np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3), np.stack([np.eye(3)] * 2))
    with pytest.raises(ValueError, match=r"I_hat must be a stack of N \+ 1 = 2 matrices"):
        law.torque(np.eye(3), np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3), np.eye(3)[None], [0.0], [0.0])
