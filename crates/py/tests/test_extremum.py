"""formation.extremum: fields (tables and callables), dithers, filters, the seeking and
camouflage laws, and the Chapter 4 scenarios run from Python."""

import numpy as np
import pytest

import formation
from formation import extremum as es
from formation import sim

THESIS = dict(centre=[1.0, 1.0], hessian=[[-2.0, 0.0], [0.0, -2.4]], value=1.0)


def thesis_field() -> es.Field:
    return es.Field.quadratic(**THESIS)


def test_fields_evaluate_like_their_formulas_one_point_or_a_stack():
    f = thesis_field()
    assert f.dimension == 2
    assert f.value([0.0, 0.0]) == pytest.approx(1.0 - 1.0 - 1.2)
    pts = np.array([[1.0, 1.0], [2.0, 1.0], [1.0, 0.0]])
    np.testing.assert_allclose(f.value(pts), [1.0, 0.0, -0.2])
    g = es.Field.gaussian(2.0, [0.0, 0.0], width=0.5)
    assert g.value([0.5, 0.0]) == pytest.approx(2.0 * np.exp(-0.5))
    s = es.Field.sum(f, g)
    assert s.value([0.3, 0.2]) == pytest.approx(f.value([0.3, 0.2]) + g.value([0.3, 0.2]))
    point, value = f.extremum()
    np.testing.assert_allclose(point, [1.0, 1.0])
    assert value == 1.0


def test_a_grid_interpolates_bilinearly_and_is_nan_outside_its_box():
    x = np.linspace(0.0, 2.0, 3)
    y = np.linspace(0.0, 1.0, 2)
    X, Y = np.meshgrid(x, y, indexing="ij")
    f = es.Field.grid([0.0, 0.0], [2.0, 1.0], X + 2.0 * Y)
    assert f.value([1.5, 0.25]) == pytest.approx(2.0)
    assert np.isnan(f.value([2.5, 0.0]))
    assert f.spec is not None and f.spec["kind"] == "grid"


def test_a_callable_field_is_sampled_into_a_grid_a_scenario_carries():
    f = es.Field.from_callable(lambda p: float(1.0 - (p[0] - 1.0) ** 2 - 1.2 * (p[1] - 1.0) ** 2), 2)
    assert f.spec is None
    assert f.value([0.0, 0.0]) == pytest.approx(-1.2)
    with pytest.raises(TypeError):
        f.extremum()
    g = es.Field.sampled(lambda p: float(-(p[0] ** 2) - p[1] ** 2), [-1.0, -1.0], [1.0, 1.0], (41, 41))
    point, value = g.extremum()
    np.testing.assert_allclose(point, [0.0, 0.0], atol=1e-12)
    assert value == pytest.approx(0.0)


def test_bad_fields_raise_scenario_errors_naming_the_key():
    with pytest.raises(formation.ScenarioError, match="field.hessian"):
        es.Field.quadratic([0.0, 0.0], [[1.0, 2.0], [0.0, 1.0]])
    with pytest.raises(formation.ScenarioError, match="field.covariance"):
        es.Field.gaussian(1.0, [0.0, 0.0], covariance=[[1.0, 2.0], [2.0, 1.0]])
    with pytest.raises(ValueError, match="dimension"):
        es.Field.from_callable(lambda p: 0.0, 4)


def test_filters_match_their_continuous_and_exact_discrete_forms():
    lp = es.Filter("low_pass", 2.0)
    assert lp.rate(0.0, 1.0) == 2.0
    x, y = lp.step(0.1, 0.0, 1.0)
    assert x == pytest.approx(1.0 - np.exp(-0.2), abs=1e-16) and y == x
    hp = es.Filter("high_pass", 1.0)
    assert hp.output(hp.at_rest(3.0), 3.0) == 0.0
    with pytest.raises(formation.GainError, match="cutoff"):
        es.Filter("low_pass", -1.0)


def test_dithers_demodulate_to_one_and_split_ones_pass_the_network_check():
    d = es.Dither(x=es.tone(0.1, 20.0), y=es.tone(0.1, 20.0, waveform="cosine"))
    t = np.linspace(0.0, 2 * np.pi / 20.0, 4096, endpoint=False)
    s, m = d.probe(t), d.demodulation(t)
    assert s.shape == (4096, 2)
    pi = (m[:, :, None] * s[:, None, :]).mean(axis=0)
    np.testing.assert_allclose(pi, np.eye(2), atol=1e-9)
    np.testing.assert_allclose(d.excitation(), [0.005, 0.005])
    a, b = es.Dither(x=es.tone(2.0, 20.0)), es.Dither(y=es.tone(2.0, 20.0))
    es.network_excitation([a, b])
    with pytest.raises(ValueError, match="coordinate 1"):
        es.network_excitation([a, a])


def test_bessel_functions_and_the_averaged_orbit_of_4_128():
    assert es.bessel_j0(0.0) == 1.0
    np.testing.assert_allclose(es.bessel_j1(np.array([0.0, 1.0])), [0.0, 0.44005058574493355], atol=1e-12)
    o = es.averaged_orbit(
        speed=0.1, amplitude=1.0, steering=10.0, damping=300.0, high_pass=1.0, curvature=1.0, offset=0.1
    )
    assert o["radius"] == pytest.approx(0.294863, abs=1e-6)
    assert o["stable"] and o["jacobian"].shape == (3, 3)


def test_the_camouflage_index_is_zero_along_the_line_of_sight_and_raises_at_capture():
    p, i = es.camouflage_index([2.0, 0.0], [-1.0, 0.0])
    assert (p, i) == (-1.0, 0.0)
    p, i = es.camouflage_index(np.array([[2.0, 0.0, 0.0], [2.0, 0.0, 0.0]]), [0.0, 3.0, 0.0])
    np.testing.assert_allclose(i, [1.0, 1.0])
    with pytest.raises(ValueError, match="relative velocity"):
        es.camouflage_index([1.0, 0.0], [0.0, 0.0])
    assert es.camouflage_gain(0.5, 1.0, 1.0) == pytest.approx(3.0 * (1.5 + 1.0))


def test_gradient_seeking_from_python_climbs_a_callable_field_read_at_every_stage():
    calls = []

    def z(p: np.ndarray) -> float:
        calls.append(1)
        return float(1.0 - (p[0] - 1.0) ** 2 - 1.2 * (p[1] - 1.0) ** 2)

    dither = es.Dither(x=es.tone(0.1, 20.0), y=es.tone(0.1, 20.0, waveform="cosine"))
    law = es.GradientSeeker(gain=1.0, dither=dither, high_pass=1.0, tracking=5.0)
    assert law.names["estimate"][:2] == ["theta_x", "theta_y"]
    run = law.run(es.Field.from_callable(z, 2), [0.0, 0.1], duration=30.0, step=0.01, every=10)
    assert len(calls) > 4 * 3000  # four stages per step
    np.testing.assert_allclose(run["estimate"][-1, :2], [1.0, 1.0], atol=0.02)
    # the same law on the table field gives the same run
    again = law.run(thesis_field(), [0.0, 0.1], duration=30.0, step=0.01, every=10)
    np.testing.assert_allclose(again["state"], run["state"], atol=1e-12)


def test_a_failing_callable_is_raised_after_the_run():
    def broken(p: np.ndarray) -> float:
        raise RuntimeError("sensor offline")

    law = es.GradientSeeker(gain=1.0, dither=es.Dither(x=es.tone(0.1, 20.0)))
    with pytest.raises(RuntimeError, match="sensor offline"):
        law.run(es.Field.from_callable(broken, 2), [0.0, 0.0], duration=1.0, step=0.01)


def test_one_step_of_an_agent_is_rk4_on_its_estimates_with_the_reading_held():
    dither = es.Dither(x=es.tone(0.1, 20.0), y=es.tone(0.1, 20.0, waveform="cosine"))
    law = es.GradientSeeker(gain=1.0, dither=dither, high_pass=1.0, tracking=5.0)
    x, y, t, h = np.array([0.2, -0.1]), [0.7], 0.3, 0.01
    e = law.initial_estimate(x, [0.5])
    u, e1 = law.step(t, x, y, e, step=h)
    # the command is the law's at the start of the step
    np.testing.assert_array_equal(u, law.output(t, x, y, e)[0])
    # the estimates move by classic RK4, the state and the reading held
    rate = lambda s, est: law.output(s, x, y, est)[1]  # noqa: E731
    k1 = rate(t, e)
    k2 = rate(t + h / 2, e + h / 2 * k1)
    k3 = rate(t + h / 2, e + h / 2 * k2)
    k4 = rate(t + h, e + h * k3)
    np.testing.assert_allclose(e1, e + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), rtol=0, atol=1e-14)
    with pytest.raises(ValueError, match="step"):
        law.step(t, x, y, e, step=0.0)
    with pytest.raises(ValueError, match="state must have 2 words"):
        law.step(t, [0.0], y, e, step=h)


def test_an_agent_stepped_once_per_reading_finds_the_source():
    # GIVEN a vehicle ẋ = u whose computer reads the field once per step of 5 ms
    field = thesis_field()
    dither = es.Dither(x=es.tone(0.1, 20.0), y=es.tone(0.1, 20.0, waveform="cosine"))
    law = es.GradientSeeker(gain=1.0, dither=dither, high_pass=1.0, tracking=5.0)
    x, h = np.array([0.0, 0.1]), 0.005
    e = law.initial_estimate(x, [field.value(x)])
    # WHEN it steps 30 s, one call per reading
    for k in range(6000):
        u, e = law.step(k * h, x, [field.value(x)], e, step=h)
        x = x + h * u
    # THEN its estimate and the vehicle are at the maximum
    np.testing.assert_allclose(e[:2], [1.0, 1.0], atol=0.02)
    np.testing.assert_allclose(x, [1.0, 1.0], atol=0.2)
    # AND a Newton seeker's step keeps its Hessian estimate and inverse symmetric
    newton = es.NewtonSeeker(
        gain=0.5,
        dither=es.Dither(x=es.tone(0.1, 50.0), y=es.tone(0.1, 70.0)),
        hessian_cutoff=0.5,
        riccati_rate=2.0,
        inverse_scale=0.5,
        high_pass=0.5,
    )
    e = newton.initial_estimate([0.7, 0.6], [0.3])
    _, e = newton.step(0.1, [0.7, 0.6], [0.3], e, step=0.01)
    names = newton.names["estimate"]
    assert e[names.index("h_xy")] == e[names.index("h_yx")]
    assert e[names.index("gamma_xy")] == e[names.index("gamma_yx")]


def test_the_unicycle_law_steps_on_words_and_circles_at_the_averaged_orbit():
    law = es.SourceSeeking(
        amplitude=1.0, frequency=60.0, steering=10.0, damping=300.0, sensor_offset=0.1, high_pass=1.0
    )
    assert law.names["state"] == ["x", "y", "theta"]
    e = law.initial_estimate([0.0, 0.0, 0.0], [0.5])
    u, rate = law.output(0.0, [0.0, 0.0, 0.0], [0.5], e)
    assert u[0] == 60.0 and rate.shape == (2,)
    field = es.Field.quadratic([0.0, 0.0], [[-2.0, 0.0], [0.0, -2.0]])
    run = law.run(field, [1.0, 0.5, 2.0], duration=400.0, step=0.002, every=50, speed=0.1)
    r = np.linalg.norm(run["state"][:, :2], axis=1)
    assert np.mean(r[-2000:]) == pytest.approx(0.294863, rel=0.02)
    with pytest.raises(ValueError, match="speed"):
        law.run(field, [1.0, 0.5, 2.0], duration=1.0, step=0.002)


def test_newton_and_adaptive_laws_reach_their_extrema():
    d = es.Dither(x=es.tone(0.1, 50.0), y=es.tone(0.1, 70.0))
    newton = es.NewtonSeeker(
        gain=0.5, dither=d, hessian_cutoff=0.5, riccati_rate=2.0, inverse_scale=0.5, high_pass=0.5, tracking=5.0
    )
    run = newton.run(thesis_field(), [0.7, 0.6], duration=40.0, step=0.0025, every=40)
    np.testing.assert_allclose(run["estimate"][-1, :2], [1.0, 1.0], atol=0.02)
    source = np.array([2.0, -1.0])
    d2 = es.Field.quadratic(source, [[2.0, 0.0], [0.0, 2.0]])
    adaptive = es.AdaptiveSeeker(
        adaptation=50.0,
        cutoff=1.0,
        position_gain=[1.0, 1.0],
        dither=es.Dither(x=es.tone(2.0, 10.0), y=es.tone(2.0, 10.0, waveform="cosine")),
    )
    run = adaptive.run(d2, [0.0, 0.0], duration=30.0, step=0.01)
    theta = adaptive.names["estimate"].index("theta_x")
    np.testing.assert_allclose(run["estimate"][-1, theta : theta + 2], source, atol=1e-6)


def test_the_camouflage_laws_turn_the_chaser_from_the_evaders_position_and_velocity():
    seeker = es.CamouflageSeeker(amplitude=0.3, frequency=10.0, gain=60.0, high_pass=1.0, chaser_speed=0.2)
    target = [5.0, 0.0, 0.1, 0.0]
    e = seeker.initial_estimate([0.0, 0.0, 0.0], target)
    u, _ = seeker.output(0.0, [0.0, 0.0, 0.0], target, e)
    assert u[0] == pytest.approx(3.0)  # aω cos 0
    chaser = es.CamouflageChaser(gain=2.0, chaser_speed=0.2, evader_speed=0.1, robustness={"kind": "sign", "gain": 2.0, "bound": 1.0})
    u, _ = chaser.output(0.0, [0.0, 0.0, 0.0], target)
    assert u[0] == 0.0  # dead ahead, s = 0
    with pytest.raises(formation.GainError, match="evader_speed"):
        es.CamouflageChaser(gain=2.0, chaser_speed=0.2, evader_speed=0.3)
    with pytest.raises(ValueError, match="reads no field"):
        seeker.run(thesis_field(), [0.0, 0.0, 0.0], duration=1.0, step=0.01)
    spatial = es.SpatialCamouflageSeeker(
        amplitude=[0.1, 0.1], frequency=[20.0, 26.0], gain=800.0, high_pass=5.0, chaser_speed=0.2
    )
    assert spatial.names["command"] == ["u", "v"]
    with pytest.raises(formation.GainError, match="distinct"):
        es.SpatialCamouflageSeeker(amplitude=[0.1, 0.1], frequency=[20.0, 20.0], gain=1.0, high_pass=1.0, chaser_speed=0.2)


def test_bad_gains_and_words_are_refused_naming_them():
    with pytest.raises(formation.GainError, match="steering"):
        es.SourceSeeking(amplitude=1.0, frequency=60.0, steering=-1.0, high_pass=1.0)
    with pytest.raises(TypeError, match="one filter"):
        es.SourceSeeking(amplitude=1.0, frequency=60.0, steering=1.0)
    law = es.GradientSeeker(gain=1.0, dither=es.Dither(x=es.tone(0.1, 20.0)))
    with pytest.raises(ValueError, match="state must have 2 words"):
        law.output(0.0, [0.0, 0.0, 0.0], [0.0], law.initial_estimate([0.0, 0.0], [0.0]))
    with pytest.raises(ValueError, match="estimate has a NaN"):
        law.output(0.0, [0.0, 0.0], [0.0], [np.nan] * 5)
    # a NaN reading is a dropout, not an error: the command stays finite
    u, _ = law.output(0.0, [0.0, 0.0], [np.nan], law.initial_estimate([0.0, 0.0], [0.0]))
    assert np.all(np.isfinite(u))


def test_neighbours_enter_the_cooperative_law_as_messages_with_weights():
    law = es.SourceSeeking(
        amplitude=1.0,
        frequency=60.0,
        steering=20.0,
        sensor_offset=0.1,
        high_pass=1.0,
        formation={"kind": "distance", "weight": 5.0, "distance": 0.0},
    )
    own = [0.0, 0.0, 0.0]
    neighbours = np.array([[1.0, 0.0, 0.0]])
    e = law.initial_estimate(own, [0.5], neighbours=neighbours, weights=[1.0])
    assert e[1] == pytest.approx(-5.0 * 0.9**2)  # −β ‖sensor − r₁‖²
    m = law.broadcast(own, e, [0.7])
    np.testing.assert_allclose(m, [0.0, 0.0, 0.7 - 0.5])


@pytest.mark.parametrize(
    "name",
    ["eq4_112_split_dithers_adaptive", "fig4_08_unicycles2_rendezvous_seeking", "fig4_19_camouflage_seeking"],
)
def test_the_bundled_chapter_4_scenarios_run_from_python(name):
    r = sim.run(name)
    assert r.kind in ("holonomic_seeker", "unicycle_seeker", "camouflage")
    if name.startswith("eq4_112"):
        assert r.estimate_error[-1] < 1e-6
    elif name.startswith("fig4_08"):
        assert r.distance[-1] < 0.8
    else:
        # the run ends at capture, with its event in the summary
        assert r.captured[-1] == 1.0
        assert r.summary is not None and r.summary["ended"]["kind"] == "captured"
        assert not r.summary["interrupted"]
        assert r.t_network[-1] == pytest.approx(r.summary["ended"]["time"] + r.summary["step"])


def test_a_scenario_takes_a_python_field_and_law_by_their_tables():
    import tomllib

    d = tomllib.loads(sim.scenario_text("fig4_08_unicycles2_rendezvous_seeking"))
    field = es.Field.sampled(
        lambda p: float(1.0 - (p[0] - 1.0) ** 2 - 1.2 * (p[1] - 1.0) ** 2), [-2.0, -2.0], [3.0, 3.0], (51, 51)
    )
    law = es.SourceSeeking(
        amplitude=1.0,
        frequency=60.0,
        steering=20.0,
        sensor_offset=0.1,
        high_pass=1.0,
        formation={"kind": "distance", "weight": 5.0, "distance": 0.0},
    )
    d["field"], d["law"] = field.spec, law.spec
    r = sim.run(d)
    assert r.distance[-1] < 0.8
    assert r.position.shape[1:] == (2, 2)
