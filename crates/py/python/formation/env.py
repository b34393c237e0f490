"""A Gymnasium-compatible environment on one simulator run: train a policy against the laws.

One agent of a scenario (the *controlled* agent) takes its command from the policy — a
body torque [N·m] for rigid bodies, a turning rate [rad/s] for unicycles, a velocity for
single integrators: the kind's command words — while every other agent runs the law of
the scenario. The run is the simulator's own (the Rust runner, stepped one step at a
time through :class:`formation._formation.Stepper`): stepping with ``action=None``
throughout gives :func:`formation.sim.run` bit for bit.

- observation: the controlled agent's state words followed by those of its neighbours
  (in ascending index order), ``(1 + neighbours) · S`` floats; a neighbour that is gone
  reads as zeros (``info["alive"]`` says which);
- action: the kind's command words, ``(C,)``, held over the next step of ``h``
  seconds (a zero-order hold, as a flight computer applies it; the laws themselves
  are evaluated at every Runge–Kutta stage);
- reward: minus a network metric of the kind after the step (``"disagreement"`` by
  default), so a policy that synchronizes the network faster earns more;
- terminated: the kind's end condition (a capture), the controlled agent killed by the
  scenario, or a state that stopped being finite (``info["diverged"]``); truncated:
  the scenario's duration reached.

With ``gymnasium`` installed, :class:`FormationEnv` is a ``gymnasium.Env`` with
``gymnasium.spaces.Box`` spaces (so its checker, wrappers and vectorizers take it);
without it the module still imports and the environment has the same methods and
attributes, its spaces a small ``Box`` of this module.

Examples
--------
>>> from formation.env import FormationEnv
>>> env = FormationEnv("fig3_06_complete3_trace_adaptive", agent=0)
>>> obs, info = env.reset(seed=0)
>>> obs.shape, env.action_space.shape
((21,), (3,))
>>> obs, reward, terminated, truncated, info = env.step([0.0, 0.0, 0.1])
>>> bool(reward <= 0.0), terminated, truncated
(True, False, False)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._formation import Stepper
from .sim import Scenario, _toml

__all__ = ["Box", "FormationEnv", "HAS_GYMNASIUM"]

_Obs = npt.NDArray[np.float64]

if TYPE_CHECKING:
    _EnvBase = object
    _gymnasium: Any
    HAS_GYMNASIUM: bool
else:
    try:
        import gymnasium as _gymnasium

        _EnvBase = _gymnasium.Env
        HAS_GYMNASIUM = True
    except ImportError:  # the duck-typed environment
        _gymnasium = None
        _EnvBase = object
        HAS_GYMNASIUM = False


class Box:
    """A box of real vectors, ``low ≤ x ≤ high`` (``gymnasium.spaces.Box``'s API, in short)."""

    def __init__(self, low: float, high: float, shape: Tuple[int, ...], seed: Optional[int] = None) -> None:
        self.shape = shape
        self.dtype = np.dtype(np.float64)
        self.low = np.full(shape, low, dtype=np.float64)
        self.high = np.full(shape, high, dtype=np.float64)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed: Optional[int] = None) -> None:
        """Reseed :meth:`sample`."""
        self._rng = np.random.default_rng(seed)

    def sample(self) -> _Obs:
        """A point of the box: uniform where bounded, standard normal where not."""
        x = self._rng.standard_normal(self.shape)
        bounded = np.isfinite(self.low) & np.isfinite(self.high)
        u = self._rng.uniform(np.where(bounded, self.low, 0.0), np.where(bounded, self.high, 1.0))
        out: _Obs = np.where(bounded, u, x)
        return out

    def contains(self, x: Any) -> bool:
        """Whether ``x`` has the box's shape and lies in it."""
        a = np.asarray(x, dtype=np.float64)
        return bool(a.shape == self.shape and np.all(a >= self.low) and np.all(a <= self.high))

    def __repr__(self) -> str:
        return f"Box({self.low.flat[0] if self.low.size else 0}, {self.high.flat[0] if self.high.size else 0}, {self.shape}, float64)"


def _box(low: float, high: float, shape: Tuple[int, ...]) -> Any:
    if HAS_GYMNASIUM:
        return _gymnasium.spaces.Box(low=low, high=high, shape=shape, dtype=np.float64)
    return Box(low, high, shape)


class FormationEnv(_EnvBase):
    """One agent of a scenario under a policy, the others under their laws.

    Parameters
    ----------
    scenario : path, str or dict
        As :func:`formation.sim.run`: a TOML file, a bundled name, TOML text or a dict.
    agent : int, default 0
        The controlled agent.
    reward : str, default "disagreement"
        The network metric whose negative is the reward (one of ``metric_names``).
    action_bound : float, optional
        Bound every action word to ``[-action_bound, action_bound]`` (actions are
        clipped to it); unbounded by default.

    Raises
    ------
    formation.ScenarioError
        (a ValueError) the scenario does not validate, ``agent`` is out of range, or
        the kind takes no external action (sensing agents, seekers in ℝⁿ, camouflage,
        linear agents).
    ValueError
        An unknown ``reward`` metric, or ``action_bound ≤ 0``.
    """

    metadata: Dict[str, Any] = {"render_modes": []}
    render_mode: Optional[str] = None

    def __init__(
        self,
        scenario: Scenario,
        agent: int = 0,
        *,
        reward: str = "disagreement",
        action_bound: Optional[float] = None,
    ) -> None:
        self.stepper = Stepper(_toml(scenario), agent)
        names = self.stepper.metric_names
        if reward not in names:
            raise ValueError(f"reward {reward!r}: not a metric of a {self.stepper.kind} run; its metrics are {names}")
        if action_bound is not None and not action_bound > 0:
            raise ValueError(f"action_bound = {action_bound}: must be positive")
        self.reward_metric = reward
        self.action_bound = action_bound
        self.agent = agent
        self.neighbours: List[int] = list(self.stepper.neighbours)
        s = len(self.stepper.state_names)
        c = len(self.stepper.command_names)
        self.observation_space = _box(-np.inf, np.inf, ((1 + len(self.neighbours)) * s,))
        bound = np.inf if action_bound is None else float(action_bound)
        self.action_space = _box(-bound, bound, (c,))
        self._last: _Obs = np.zeros(self.observation_space.shape)
        self._metric = 0.0

    @property
    def observation_names(self) -> List[str]:
        """What each observation word is: ``"agent_k.word"``."""
        return [f"agent_{k}.{w}" for k in [self.agent, *self.neighbours] for w in self.stepper.state_names]

    def _observe(self, d: Dict[str, Any]) -> Tuple[_Obs, Dict[str, Any]]:
        state = np.asarray(d["state"], dtype=np.float64)
        rows = state[[self.agent, *self.neighbours]]
        obs: _Obs = np.nan_to_num(rows, nan=0.0, posinf=0.0, neginf=0.0).reshape(-1)
        metrics: Dict[str, float] = dict(d["metrics"])
        info: Dict[str, Any] = {
            "t": d["t"],
            "steps": d["steps"],
            "alive": np.asarray(d["alive"])[[self.agent, *self.neighbours]],
            "metrics": metrics,
        }
        self._last = obs
        self._metric = float(metrics.get(self.reward_metric, self._metric))
        return obs, info

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None) -> Tuple[_Obs, Dict[str, Any]]:
        """Back to the scenario's initial state; ``seed`` reseeds the scenario (its random
        initial conditions and faults). Returns ``(observation, info)``."""
        base_reset = getattr(super(), "reset", None)
        if base_reset is not None:
            base_reset(seed=seed)
        return self._observe(self.stepper.reset(seed))

    def step(
        self, action: Union[Sequence[float], _Obs, None]
    ) -> Tuple[_Obs, float, bool, bool, Dict[str, Any]]:
        """One step of ``h`` seconds under ``action`` (None: the agent's own law).

        Returns ``(observation, reward, terminated, truncated, info)``; ``info`` holds
        ``t``, ``steps``, ``alive``, ``metrics``, ``command`` (what the controlled agent
        applied), ``events`` and ``diverged``.
        """
        words: Optional[List[float]] = None
        if action is not None:
            a = np.asarray(action, dtype=np.float64).reshape(-1)
            if self.action_bound is not None:
                a = np.clip(a, -self.action_bound, self.action_bound)
            words = [float(x) for x in a]
        d = self.stepper.step(words)
        if d["diverged"] is not None:
            info: Dict[str, Any] = {"t": d["t"], "steps": d["steps"], "metrics": {}, "diverged": d["diverged"]}
            info["command"] = np.asarray(d["command"])[self.agent]
            info["events"] = d["events"]
            return self._last, -self._metric, True, False, info
        obs, info = self._observe(d)
        info["command"] = np.asarray(d["command"])[self.agent]
        info["events"] = d["events"]
        info["diverged"] = None
        terminated = bool(d["ended"] or d["controlled_gone"])
        truncated = bool(d["truncated"]) and not terminated
        return obs, -self._metric, terminated, truncated, info

    def render(self) -> None:
        """Nothing to draw: record the run with :func:`formation.sim.run` for Foxglove."""
        return None

    def close(self) -> None:
        """Nothing to release."""
        return None

    @property
    def unwrapped(self) -> "FormationEnv":
        """The environment itself (Gymnasium's wrappers peel down to this)."""
        return self

    def __repr__(self) -> str:
        return (
            f"<FormationEnv {self.stepper.scenario!r}: agent {self.agent} of {self.stepper.agents} "
            f"({self.stepper.kind}), {len(self.neighbours)} neighbours, reward −{self.reward_metric}>"
        )
