"""formation.env: one run stepped from Python, one agent under a policy (Gymnasium's API)."""

import doctest
import tomllib
import warnings

import numpy as np
import pytest

import formation
from formation import env as fenv
from formation import sim
from formation._formation import Stepper

FIG36 = "fig3_06_complete3_trace_adaptive"


def short(name: str, duration: float) -> str:
    d = tomllib.loads(sim.scenario_text(name))
    d["duration"] = duration
    d.pop("summary", None)  # its times are the full run's
    return sim._toml(d)


def test_stepping_without_actions_gives_the_run_bit_for_bit():
    text = short(FIG36, 0.5)
    run = sim.run(text)
    stepper = Stepper(text, 1)
    d = stepper.reset()
    assert np.array_equal(d["state"], run.state[0])
    steps = 0
    while True:
        d = stepper.step(None)
        steps += 1
        if d["truncated"]:
            break
    assert steps == stepper.total_steps == round(0.5 / stepper.step_size)
    # the run's last row is the final state; the metrics are the run's last too
    assert np.array_equal(d["state"], run.state[-1])
    assert d["metrics"]["disagreement"] == run.disagreement[-1]


def test_an_action_is_the_controlled_agents_command_for_one_step():
    text = short(FIG36, 0.5)
    stepper = Stepper(text, 2)
    stepper.reset()
    free = stepper.step(None)
    stepper.reset()
    pushed = stepper.step([0.0, 0.0, 1.5])
    assert np.array_equal(pushed["command"][2], [0.0, 0.0, 1.5])
    assert np.array_equal(pushed["command"][:2], free["command"][:2])
    assert np.array_equal(pushed["state"][:2], free["state"][:2])
    assert not np.array_equal(pushed["state"][2], free["state"][2])


def test_bad_actions_and_agents_are_named():
    text = short(FIG36, 0.5)
    with pytest.raises(formation.ScenarioError, match=r"agent = 5"):
        Stepper(text, 5)
    stepper = Stepper(text, 0)
    with pytest.raises(ValueError, match=r"reset"):
        stepper.step(None)
    stepper.reset()
    with pytest.raises(ValueError, match=r"2 words.*takes 3"):
        stepper.step([1.0, 2.0])
    with pytest.raises(ValueError, match=r"action\[0\] = inf"):
        stepper.step([float("inf"), 0.0, 0.0])
    with pytest.raises(formation.ScenarioError, match=r"no external action"):
        Stepper(sim.scenario_text("loc4_lines_consensus"), 0)


def test_the_environment_observes_own_and_neighbour_states():
    env = fenv.FormationEnv(short("unicycles_circle4", 1.0), agent=1)
    obs, info = env.reset()
    # three words (x, y, theta) of agent 1 and of its two ring neighbours
    assert env.neighbours == [0, 2]
    assert obs.shape == env.observation_space.shape == (9,)
    assert env.action_space.shape == (1,)
    assert env.observation_names[:3] == ["agent_1.x", "agent_1.y", "agent_1.theta"]
    assert info["alive"].all() and info["steps"] == 0
    obs2, reward, terminated, truncated, info = env.step([0.3])
    assert info["command"].tolist() == [0.3]
    assert reward == -info["metrics"]["disagreement"]
    assert not terminated and not truncated
    assert obs2[2] != obs[2]  # its heading turned


def test_an_episode_truncates_at_the_duration_and_resets_to_the_same_start():
    env = fenv.FormationEnv(short(FIG36, 0.05), agent=0, action_bound=0.5)
    first, _ = env.reset(seed=3)
    done, n = False, 0
    while not done:
        obs, reward, terminated, truncated, info = env.step(np.array([9.0, 0.0, 0.0]))
        assert info["command"].tolist() == [0.5, 0.0, 0.0]  # clipped to the bound
        done, n = terminated or truncated, n + 1
    assert truncated and not terminated and n == env.stepper.total_steps == 50
    again, _ = env.reset(seed=3)
    assert np.array_equal(first, again)


def test_a_diverging_action_terminates_the_episode():
    env = fenv.FormationEnv(short("consensus_ring6_single_integrators", 1.0), agent=0)
    env.reset()
    _, _, terminated, _, info = env.step([1e308, 1e308, 1e308])
    assert terminated and info["diverged"] == 0
    env.reset()  # and a reset recovers
    _, _, terminated, _, _ = env.step(None)
    assert not terminated


def test_unknown_reward_metrics_are_named():
    with pytest.raises(ValueError, match=r"reward 'speed'.*disagreement"):
        fenv.FormationEnv(short(FIG36, 0.1), reward="speed")


def test_the_module_docstring_runs():
    result = doctest.testmod(fenv)
    assert result.attempted > 0 and result.failed == 0


def test_gymnasiums_checker_accepts_the_environment():
    gym = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env

    env = fenv.FormationEnv(short(FIG36, 0.5), agent=0, action_bound=1.0)
    assert isinstance(env, gym.Env) and fenv.HAS_GYMNASIUM
    assert isinstance(env.action_space, gym.spaces.Box)
    with warnings.catch_warnings():
        # advice on normalized spaces and render modes, not errors
        warnings.simplefilter("ignore", UserWarning)
        check_env(env, skip_render_check=True)


def test_the_duck_typed_box_samples_inside_itself():
    box = fenv.Box(-1.0, 1.0, (3,), seed=1)
    assert all(box.contains(box.sample()) for _ in range(20))
    assert not box.contains([2.0, 0.0, 0.0]) and not box.contains([0.0, 0.0])
    free = fenv.Box(-np.inf, np.inf, (2,), seed=1)
    assert free.sample().shape == (2,)
