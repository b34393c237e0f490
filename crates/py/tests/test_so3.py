"""formation.so3 against scipy.spatial.transform.Rotation, and its input validation."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import formation
from formation import so3

N = 10_000
TOL = 1e-12


def random_rotvecs(rng: np.random.Generator, n: int) -> np.ndarray:
    """Rotation vectors with uniform axes and angles uniform in [0, π)."""
    axes = rng.normal(size=(n, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    return axes * rng.uniform(0.0, math.pi, size=(n, 1))


def special_rotvecs() -> np.ndarray:
    """Angles 0, 1e-8, π − 1e-8 and π about several axes."""
    axes = np.array(
        [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1], [1, -2, 0.5], [-0.3, 0.1, -2]], dtype=float
    )
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = [0.0, 1e-8, math.pi - 1e-8, math.pi]
    return np.array([a * ax for a in angles for ax in axes])


def same_rotvec(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance between rotation vectors, allowing ω ≡ −ω at exactly θ = π."""
    d = np.linalg.norm(a - b, axis=-1)
    at_pi = np.isclose(np.linalg.norm(b, axis=-1), math.pi, rtol=0, atol=1e-15)
    return np.where(at_pi, np.minimum(d, np.linalg.norm(a + b, axis=-1)), d)


# --- exp / log against scipy -------------------------------------------------------------


def test_exp_matches_scipy_on_random_rotations(rng):
    v = random_rotvecs(rng, N)
    assert np.max(np.abs(so3.exp(v) - Rotation.from_rotvec(v).as_matrix())) < TOL


def test_log_matches_scipy_on_random_rotations(rng):
    r = Rotation.from_rotvec(random_rotvecs(rng, N)).as_matrix()
    ours = so3.log(r)
    theirs = Rotation.from_matrix(r).as_rotvec()
    assert ours.shape == (N, 3)
    assert np.max(np.abs(ours - theirs)) < TOL


def test_log_inverts_exp_on_random_rotations(rng):
    v = random_rotvecs(rng, N)
    assert np.max(np.abs(so3.log(so3.exp(v)) - v)) < TOL


@pytest.mark.parametrize("v", list(special_rotvecs()), ids=lambda v: f"theta={np.linalg.norm(v):.10g}")
def test_exp_and_log_match_scipy_at_special_angles(v):
    r = so3.exp(v)
    assert np.max(np.abs(r - Rotation.from_rotvec(v).as_matrix())) < TOL
    assert same_rotvec(so3.log(r), v) < TOL
    assert same_rotvec(so3.log(r), Rotation.from_matrix(r).as_rotvec()) < TOL


def test_log_at_tiny_angle_keeps_relative_precision():
    v = np.array([1e-8, -2e-8, 0.5e-8])
    assert np.max(np.abs(so3.log(so3.exp(v)) - v)) < 1e-22


def test_log_at_half_turn_returns_the_axis_with_its_largest_component_positive():
    r = np.diag([-1.0, -1.0, 1.0])  # π about z
    np.testing.assert_allclose(so3.log(r), [0.0, 0.0, math.pi], atol=1e-15)
    np.testing.assert_allclose(so3.log(np.diag([1.0, -1.0, -1.0])), [math.pi, 0.0, 0.0], atol=1e-15)


def test_angle_matches_scipy_magnitude(rng):
    r = Rotation.from_rotvec(random_rotvecs(rng, 1000))
    assert np.max(np.abs(so3.angle(r.as_matrix()) - r.magnitude())) < TOL
    assert isinstance(so3.angle(np.eye(3)), float)


# --- hat / vee -----------------------------------------------------------------------


def test_hat_is_the_cross_product_and_vee_inverts_it(rng):
    a = rng.normal(size=(100, 3))
    b = rng.normal(size=(100, 3))
    np.testing.assert_allclose(np.einsum("nij,nj->ni", so3.hat(a), b), np.cross(a, b), atol=1e-14)
    np.testing.assert_array_equal(so3.vee(so3.hat(a)), a)
    h = so3.hat(a)
    np.testing.assert_array_equal(h, -np.swapaxes(h, 1, 2))


def test_vee_takes_the_skew_part(rng):
    m = rng.normal(size=(3, 3))
    np.testing.assert_allclose(so3.vee(m), so3.vee((m - m.T) / 2), atol=1e-15)


# --- quaternions -----------------------------------------------------------------------


def test_as_quat_matches_scipy_up_to_order_and_sign(rng):
    rot = Rotation.from_rotvec(random_rotvecs(rng, N))
    ours = so3.as_quat(rot.as_matrix(), scalar_first=False)
    theirs = rot.as_quat()
    theirs = np.where(theirs[:, 3:] < 0, -theirs, theirs)
    assert np.max(np.abs(ours - theirs)) < TOL
    first = so3.as_quat(rot.as_matrix())
    assert np.all(first[:, 0] >= 0)
    np.testing.assert_array_equal(first, so3.to_scalar_first(ours))
    np.testing.assert_array_equal(so3.to_scalar_last(first), ours)


def test_from_quat_matches_scipy_in_both_orders(rng):
    q = rng.normal(size=(1000, 4))  # not normalized: both normalize
    expect = Rotation.from_quat(q).as_matrix()
    assert np.max(np.abs(so3.from_quat(q, scalar_first=False) - expect)) < TOL
    assert np.max(np.abs(so3.from_quat(so3.to_scalar_first(q)) - expect)) < TOL


def test_quaternion_round_trip_is_exact_to_rounding(rng):
    r = so3.exp(random_rotvecs(rng, 1000))
    assert np.max(np.abs(so3.from_quat(so3.as_quat(r)) - r)) < TOL


def test_nearest_rotation_repairs_a_perturbed_matrix(rng):
    r = so3.exp(random_rotvecs(rng, 10))
    fixed = so3.nearest_rotation(r + 1e-6 * rng.normal(size=r.shape))
    assert np.max(np.abs(np.einsum("nji,njk->nik", fixed, fixed) - np.eye(3))) < 1e-14
    assert np.max(np.abs(fixed - r)) < 1e-5


# --- error functions ---------------------------------------------------------------------


def test_half_angle_error_vector_is_the_scipy_quaternion_vector_part(rng):
    ri = so3.exp(random_rotvecs(rng, N))
    rj = so3.exp(random_rotvecs(rng, N))
    e = so3.half_angle_error(ri, rj)
    q = (Rotation.from_matrix(ri).inv() * Rotation.from_matrix(rj)).as_quat()  # (x, y, z, w)
    q = np.where(q[:, 3:] < 0, -q, q)
    assert np.max(np.abs(e.vector - q[:, :3])) < TOL
    assert np.max(np.abs(e.value - (2 - 2 * q[:, 3]))) < TOL


def test_half_angle_error_near_pi_keeps_full_precision():
    theta = math.pi - 1e-8
    rj = Rotation.from_rotvec([0, 0, theta]).as_matrix()
    e = so3.half_angle_error(np.eye(3), rj)
    assert abs(e.vector[2] - math.sin(theta / 2)) < 1e-15
    assert abs(np.linalg.norm(e.vector) - math.sin(theta / 2)) < 1e-15


def test_half_angle_error_at_exactly_pi_follows_the_policy():
    rj = np.diag([-1.0, -1.0, 1.0])
    np.testing.assert_array_equal(so3.half_angle_error(np.eye(3), rj).vector, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(
        so3.half_angle_error(np.eye(3), rj, antipodal="axis").vector, [0.0, 0.0, 1.0], atol=1e-15
    )
    with pytest.raises(ValueError, match='antipodal must be "printed" or "axis", got "nope"'):
        so3.half_angle_error(np.eye(3), rj, antipodal="nope")


def test_trace_error_value_vector_and_norm(rng):
    ri = so3.exp(random_rotvecs(rng, 1000))
    rj = so3.exp(random_rotvecs(rng, 1000))
    e = so3.trace_error(ri, rj)
    q = np.einsum("nji,njk->nik", ri, rj)
    np.testing.assert_allclose(e.value, 0.5 * (3 - np.trace(q, axis1=1, axis2=2)), atol=1e-13)
    np.testing.assert_allclose(e.vector, so3.vee(q), atol=1e-15)
    theta = so3.angle(q)
    np.testing.assert_allclose(np.linalg.norm(e.vector, axis=1), np.sin(theta), atol=1e-13)


@pytest.mark.parametrize("fn", [so3.trace_error, so3.half_angle_error])
def test_error_rate_is_the_time_derivative_along_the_kinematics(rng, fn):
    ri, rj = so3.exp(random_rotvecs(rng, 2))
    wi, wj = rng.normal(size=(2, 3))
    e = fn(ri, rj, wi, wj)
    h = 1e-6
    plus = fn(ri @ so3.exp(h * wi), rj @ so3.exp(h * wj)).vector
    minus = fn(ri @ so3.exp(-h * wi), rj @ so3.exp(-h * wj)).vector
    np.testing.assert_allclose(e.rate, (plus - minus) / (2 * h), atol=1e-8)


def test_error_functions_broadcast_a_single_attitude_against_a_stack(rng):
    rj = so3.exp(random_rotvecs(rng, 5))
    one = so3.half_angle_error(np.eye(3), rj)
    many = so3.half_angle_error(np.broadcast_to(np.eye(3), (5, 3, 3)), rj)
    np.testing.assert_array_equal(one.vector, many.vector)
    np.testing.assert_array_equal(one.value, many.value)
    single = so3.half_angle_error(np.eye(3), rj[0])
    assert isinstance(single.value, float) and single.vector.shape == (3,)


# --- vectorized == element-wise --------------------------------------------------------


def test_vectorized_calls_equal_the_element_wise_loop(rng):
    v = random_rotvecs(rng, 200)
    r = so3.exp(v)
    rj = so3.exp(random_rotvecs(rng, 200))
    w = rng.normal(size=(200, 3))
    np.testing.assert_array_equal(r, np.array([so3.exp(x) for x in v]))
    np.testing.assert_array_equal(so3.log(r), np.array([so3.log(x) for x in r]))
    np.testing.assert_array_equal(so3.hat(v), np.array([so3.hat(x) for x in v]))
    np.testing.assert_array_equal(so3.vee(r), np.array([so3.vee(x) for x in r]))
    np.testing.assert_array_equal(so3.as_quat(r), np.array([so3.as_quat(x) for x in r]))
    q = so3.as_quat(r)
    np.testing.assert_array_equal(so3.from_quat(q), np.array([so3.from_quat(x) for x in q]))
    np.testing.assert_array_equal(so3.angle(r), np.array([so3.angle(x) for x in r]))
    for fn in (so3.trace_error, so3.half_angle_error):
        stacked = fn(r, rj, w, w[::-1])
        loop = [fn(a, b, x, y) for a, b, x, y in zip(r, rj, w, w[::-1])]
        np.testing.assert_array_equal(stacked.value, [e.value for e in loop])
        np.testing.assert_array_equal(stacked.vector, [e.vector for e in loop])
        np.testing.assert_array_equal(stacked.rate, [e.rate for e in loop])


def test_non_contiguous_and_non_float_inputs_are_accepted(rng):
    v = random_rotvecs(rng, 10)
    r = so3.exp(v)
    np.testing.assert_array_equal(so3.log(np.asfortranarray(r)), so3.log(r))
    np.testing.assert_array_equal(so3.log(r[::2]), so3.log(r)[::2])
    np.testing.assert_array_equal(so3.hat([1, 2, 3]), so3.hat(np.array([1.0, 2.0, 3.0])))
    np.testing.assert_allclose(so3.exp(v.astype(np.float32)), so3.exp(v.astype(np.float32).astype(float)))


def test_empty_stacks_give_empty_results():
    assert so3.log(np.zeros((0, 3, 3))).shape == (0, 3)
    assert so3.exp(np.zeros((0, 3))).shape == (0, 3, 3)


# --- bad input -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("fn", "arg", "message"),
    [
        (so3.exp, np.zeros(4), r"rotvec must have shape \(3,\) or \(N, 3\), got \(4,\)"),
        (so3.hat, np.zeros((2, 2, 3)), r"x must have shape \(3,\) or \(N, 3\), got \(2, 2, 3\)"),
        (so3.log, np.zeros((3, 4)), r"R must have shape \(3, 3\) or \(N, 3, 3\), got \(3, 4\)"),
        (so3.log, np.zeros(9), r"R must have shape \(3, 3\) or \(N, 3, 3\), got \(9,\)"),
        (so3.from_quat, np.zeros(3), r"q must have shape \(4,\) or \(N, 4\), got \(3,\)"),
    ],
)
def test_wrong_shapes_raise_value_error_naming_the_argument(fn, arg, message):
    with pytest.raises(ValueError, match=message):
        fn(arg)


def test_nan_raises_value_error_with_the_index(rng):
    r = so3.exp(random_rotvecs(rng, 5))
    r[3, 1, 2] = np.nan
    with pytest.raises(ValueError, match=r"^R\[3\] has a NaN or infinite entry$"):
        so3.log(r)
    with pytest.raises(ValueError, match=r"^rotvec has a NaN or infinite entry$"):
        so3.exp([0.0, np.inf, 0.0])
    with pytest.raises(ValueError, match=r"^R\[3\] has a NaN or infinite entry$"):
        so3.log(r, check=False)


def test_non_rotations_raise_rotation_error(rng):
    r = so3.exp(random_rotvecs(rng, 4))
    r[2] *= 2.0
    with pytest.raises(formation.RotationError, match=r"^R\[2\] is not a rotation: matrix is not orthogonal"):
        so3.log(r)
    with pytest.raises(ValueError, match=r"is not a rotation: matrix is a reflection"):
        so3.as_quat(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(formation.RotationError, match=r"^R_j\[1\] is not a rotation"):
        so3.half_angle_error(np.eye(3), r[:2] * np.array([1.0, 2.0])[:, None, None])
    with pytest.raises(formation.RotationError, match=r"q\[1\] is not a rotation: quaternion has zero"):
        so3.from_quat([[1.0, 0, 0, 0], [0, 0, 0, 0]])
    with pytest.raises(formation.RotationError):
        so3.nearest_rotation(np.zeros((3, 3)))
    assert issubclass(formation.RotationError, ValueError)


def test_check_false_accepts_slightly_non_orthogonal_matrices(rng):
    r = so3.exp(random_rotvecs(rng, 3)) * (1 + 1e-6)
    with pytest.raises(formation.RotationError):
        so3.log(r)
    np.testing.assert_allclose(so3.log(r, check=False), so3.log(so3.nearest_rotation(r)), atol=1e-5)


def test_mismatched_stacks_raise_value_error(rng):
    with pytest.raises(ValueError, match=r"R_i is a stack of 3 and R_j a stack of 2"):
        so3.trace_error(so3.exp(random_rotvecs(rng, 3)), so3.exp(random_rotvecs(rng, 2)))
    with pytest.raises(ValueError, match=r"omega_i must have shape \(3,\) or \(N, 3\)"):
        so3.trace_error(np.eye(3), np.eye(3), np.zeros(2))


def test_unconvertible_input_raises():
    with pytest.raises((TypeError, ValueError)):
        so3.exp(["a", "b", "c"])
    with pytest.raises((TypeError, ValueError)):
        so3.exp(None)


KP = np.diag([1.0, 2.0, 3.5])


def test_weighted_error_matches_its_definition(rng):
    r = so3.exp(random_rotvecs(rng, 100))
    rr = so3.exp(random_rotvecs(rng, 100))
    w = rng.normal(size=(100, 3))
    wr = rng.normal(size=(100, 3))
    e = so3.weighted_error(KP, r, rr, w, wr)
    q = np.einsum("nji,njk->nik", rr, r)  # R_rᵀ R
    np.testing.assert_allclose(e.value, 0.5 * np.trace(KP @ (np.eye(3) - q), axis1=1, axis2=2), atol=1e-13)
    kq = KP @ q
    np.testing.assert_allclose(e.vector, 0.5 * so3.vee(kq - np.swapaxes(kq, 1, 2)), atol=1e-13)
    np.testing.assert_allclose(e.e_omega, w - np.einsum("nji,nj->ni", q, wr), atol=1e-13)


def test_weighted_error_rate_is_the_time_derivative(rng):
    r, rr = so3.exp(random_rotvecs(rng, 2))
    w, wr = rng.normal(size=(2, 3))
    e = so3.weighted_error(KP, r, rr, w, wr)
    h = 1e-6
    plus = so3.weighted_error(KP, r @ so3.exp(h * w), rr @ so3.exp(h * wr)).vector
    minus = so3.weighted_error(KP, r @ so3.exp(-h * w), rr @ so3.exp(-h * wr)).vector
    np.testing.assert_allclose(e.rate, (plus - minus) / (2 * h), atol=1e-8)


def test_weighted_error_value_at_undesired_equilibria_is_trace_minus_eigenvalue():
    """(3.130)–(3.131): at R = R_r exp(π e_j), Ψ = tr K_p − λ_j and e_R = 0."""
    for j, lam in enumerate(np.diag(KP)):
        axis = np.zeros(3)
        axis[j] = math.pi
        e = so3.weighted_error(KP, so3.exp(axis), np.eye(3))
        assert abs(e.value - (np.trace(KP) - lam)) < 1e-12
        assert np.max(np.abs(e.vector)) < 1e-12


def test_weighted_error_rejects_bad_weights():
    with pytest.raises(formation.GainError, match=r"K_p needs three distinct eigenvalues"):
        so3.weighted_error(np.eye(3), np.eye(3), np.eye(3))
    with pytest.raises(formation.GainError, match=r"K_p is not positive definite"):
        so3.weighted_error(-KP, np.eye(3), np.eye(3))
    with pytest.raises(ValueError, match=r"K_p must have shape \(3, 3\)"):
        so3.weighted_error(np.stack([KP, KP]), np.eye(3), np.eye(3))
