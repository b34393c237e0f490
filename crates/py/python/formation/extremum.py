"""Extremum seeking, cooperative source seeking and motion camouflage (Sections 4.3–4.6).

The same laws, fields and dithers as the simulator's seeking kinds, from Python:

- **fields** (:class:`Field`): a quadratic with any Hessian, a Gaussian plume, values on a
  grid, sums of them, or any Python callable; ``field.spec`` is the ``[field]`` table
  of a scenario (a callable is put into a scenario as a grid: :meth:`Field.sampled`);
- **building blocks**: :class:`Filter` (first-order low- and high-pass, continuous and
  exactly discretized), :class:`Dither` (a tone per coordinate: probe, demodulation,
  Hessian demodulation), :func:`network_excitation` (the condition Σχᵢ > 0 of (4.112),
  Σ Πᵢ > 0 of (4.117)), :func:`bessel_j0`, :func:`bessel_j1`, :func:`camouflage_index`
  (4.131), :func:`averaged_orbit` (4.128), :func:`camouflage_gain` (4.146);
- **laws**: :class:`GradientSeeker` (4.113)–(4.117), :class:`NewtonSeeker` (Remark 4.6),
  :class:`AdaptiveSeeker` (4.83)–(4.112), :class:`SourceSeeking` (4.118)–(4.120) on a
  unicycle, :class:`SpatialSourceSeeking` on a vehicle in space,
  :class:`CamouflageSeeker`, :class:`SpatialCamouflageSeeker` (Fig. 4.18, 4.22) and
  :class:`CamouflageChaser` (4.139), (4.142). Each is built from the ``[law]`` table a
  scenario has (``law.spec``), evaluates its command on flat word arrays named by
  ``law.names`` (the simulator's word order), steps one agent's computer at a time
  (:meth:`Law.step`: state and measured value in, command and next estimates out),
  and runs one vehicle closed loop in a field (:meth:`Law.run`, the field read at
  every Runge–Kutta stage).

Networks of seekers and the bundled scenarios of the chapter run through
:func:`formation.sim.run` (a scenario dict takes ``field.spec`` and ``law.spec``).

Bad gains raise :class:`formation.GainError`, bad fields :class:`formation.ScenarioError`
(both ``ValueError``), naming the parameter.

Examples
--------
>>> from formation import extremum as es
>>> field = es.Field.quadratic(centre=[1.0, 1.0], hessian=[[-2.0, 0.0], [0.0, -2.4]], value=1.0)
>>> dither = es.Dither(x=es.tone(0.1, 20.0), y=es.tone(0.1, 20.0, waveform="cosine"))
>>> law = es.GradientSeeker(gain=1.0, dither=dither, high_pass=1.0, tracking=5.0)
>>> run = law.run(field, [0.0, 0.1], duration=30.0, step=0.01, every=100)
>>> bool(abs(run["estimate"][-1, :2] - [1.0, 1.0]).max() < 0.05)
True
"""

from __future__ import annotations

import json
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._formation import Dither as _Dither
from ._formation import Field as _Field
from ._formation import Filter
from ._formation import SeekingLaw as _SeekingLaw
from ._formation import averaged_orbit, bessel_j0, bessel_j1, camouflage_gain, camouflage_index
from ._formation import network_excitation as _network_excitation

__all__ = [
    "AdaptiveSeeker",
    "CamouflageChaser",
    "CamouflageSeeker",
    "Dither",
    "Field",
    "Filter",
    "GradientSeeker",
    "Law",
    "NewtonSeeker",
    "SourceSeeking",
    "SpatialCamouflageSeeker",
    "SpatialSourceSeeking",
    "averaged_orbit",
    "bessel_j0",
    "bessel_j1",
    "camouflage_gain",
    "camouflage_index",
    "network_excitation",
    "tone",
]

Spec = Dict[str, Any]
Array = npt.NDArray[np.float64]


def _floats(x: npt.ArrayLike) -> List[Any]:
    """A nested list of floats (for a table)."""
    out: List[Any] = np.asarray(x, dtype=float).tolist()
    return out


class Field:
    """A scalar field in the plane or in space.

    ``spec`` is its ``[field]`` table (``None`` for a callable), ``dimension`` 2 or 3.
    Build one with :meth:`quadratic`, :meth:`gaussian`, :meth:`grid`, :meth:`sum`,
    :meth:`from_callable` or :meth:`sampled`.
    """

    def __init__(self, spec: Optional[Spec], native: _Field) -> None:
        self.spec = spec
        self._native = native

    @property
    def dimension(self) -> int:
        """The number of coordinates."""
        return self._native.dimension

    @classmethod
    def _of(cls, spec: Spec) -> "Field":
        return cls(spec, _Field(json.dumps(spec), _dimension_of(spec)))

    @classmethod
    def quadratic(
        cls, centre: npt.ArrayLike, hessian: npt.ArrayLike, value: float = 0.0
    ) -> "Field":
        """``f* + ½ (p − p*)ᵀ H (p − p*)``: ``value`` f*, ``centre`` p* [m], ``hessian`` H."""
        return cls._of(
            {"kind": "quadratic", "value": float(value), "centre": _floats(centre), "hessian": _floats(hessian)}
        )

    @classmethod
    def gaussian(
        cls,
        amplitude: float,
        centre: npt.ArrayLike,
        width: Optional[float] = None,
        covariance: Optional[npt.ArrayLike] = None,
    ) -> "Field":
        """``A exp(−½ (p − c)ᵀ Σ⁻¹ (p − c))``, ``Σ = width² I`` or ``covariance``."""
        spec: Spec = {"kind": "gaussian", "amplitude": float(amplitude), "centre": _floats(centre)}
        if width is not None:
            spec["width"] = float(width)
        if covariance is not None:
            spec["covariance"] = _floats(covariance)
        return cls._of(spec)

    @classmethod
    def grid(cls, lower: npt.ArrayLike, upper: npt.ArrayLike, values: npt.ArrayLike) -> "Field":
        """Values on the regular grid over ``[lower, upper]``, ``values[i, j] = f(xᵢ, yⱼ)``
        (numpy's ``meshgrid(..., indexing="ij")``), interpolated multilinearly; NaN
        outside the box (a dropout for the laws)."""
        return cls._of(
            {"kind": "grid", "lower": _floats(lower), "upper": _floats(upper), "values": _floats(values)}
        )

    @classmethod
    def sum(cls, *terms: "Field") -> "Field":
        """The sum of fields given by tables (not callables)."""
        specs = []
        for t in terms:
            if t.spec is None:
                raise TypeError("a sum takes fields given by tables; sample a callable first")
            specs.append(t.spec)
        return cls._of({"kind": "sum", "terms": specs})

    @classmethod
    def from_callable(cls, f: Callable[[Array], float], dimension: int) -> "Field":
        """``f(point) -> float`` (``point`` a ``(dimension,)`` array), called at every
        Runge–Kutta stage of :meth:`Law.run`; a failed call is raised after the run."""
        return cls(None, _Field.from_callable(f, dimension))

    @classmethod
    def sampled(
        cls,
        f: Callable[[Array], float],
        lower: npt.ArrayLike,
        upper: npt.ArrayLike,
        shape: Sequence[int],
    ) -> "Field":
        """``f`` sampled on the grid of ``shape`` points over ``[lower, upper]``: a grid
        field that a scenario can carry."""
        lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        axes = [np.linspace(a, b, n) for a, b, n in zip(lo, hi, shape)]
        mesh = np.meshgrid(*axes, indexing="ij")
        points = np.stack([m.ravel() for m in mesh], axis=-1)
        values = np.array([float(f(p)) for p in points]).reshape(tuple(shape))
        return cls.grid(lo, hi, values)

    def value(self, points: npt.ArrayLike) -> Union[float, Array]:
        """The value at one point ``(D,)`` or at each of ``(M, D)``."""
        out: Union[float, Array] = self._native.value(points)
        return out

    def extremum(self, goal: str = "maximize") -> Tuple[Array, float]:
        """The extremum ``(point, value)`` (not for a callable)."""
        return self._native.extremum(goal)

    def __repr__(self) -> str:
        return f"Field({self.spec!r})" if self.spec is not None else repr(self._native)


def _dimension_of(spec: Spec) -> int:
    if spec["kind"] == "sum":
        return _dimension_of(spec["terms"][0]) if spec["terms"] else 2
    return len(spec["centre"]) if "centre" in spec else len(spec["lower"])


def tone(amplitude: float, frequency: float, *, waveform: str = "sine", phase: float = 0.0) -> Spec:
    """A dither tone ``a w(ωt + φ)``, ``waveform`` ``"sine"``, ``"cosine"`` or ``"square"``."""
    return {"waveform": waveform, "amplitude": float(amplitude), "frequency": float(frequency), "phase": float(phase)}


class Dither:
    """One agent's dither: a tone per coordinate (``None``: no tone there).

    ``spec`` is its entry of a scenario's ``law.dither`` list.
    """

    def __init__(
        self,
        x: Optional[Spec] = None,
        y: Optional[Spec] = None,
        z: Optional[Spec] = None,
        *,
        dimension: Optional[int] = None,
    ) -> None:
        self.spec: Spec = {k: v for k, v in (("x", x), ("y", y), ("z", z)) if v is not None}
        self.dimension = dimension if dimension is not None else (3 if z is not None else 2)
        self._native = _Dither(json.dumps(self.spec), self.dimension)

    def probe(self, t: npt.ArrayLike) -> Array:
        """``S(t)``: ``(D,)`` for a float, ``(T, D)`` for ``(T,)`` times."""
        return self._native.probe(t)

    def probe_rate(self, t: npt.ArrayLike) -> Array:
        """``Ṡ(t)``."""
        return self._native.probe_rate(t)

    def demodulation(self, t: npt.ArrayLike) -> Array:
        """``M(t)``, with ``avg M Sᵀ = Π`` (ones where a tone is)."""
        return self._native.demodulation(t)

    def hessian_demodulation(self, t: npt.ArrayLike) -> Array:
        """``N(t)``, whose average against the reading is the Hessian (Newton seeking)."""
        return self._native.hessian_demodulation(t)

    def excitation(self) -> Array:
        """The diagonal of ``χ = avg S Sᵀ`` (4.110)."""
        return self._native.excitation()

    def check_hessian_estimation(self) -> None:
        """Raises :class:`formation.GainError` unless the tones allow Hessian estimation."""
        self._native.check_hessian_estimation()


def network_excitation(dithers: Sequence[Dither]) -> None:
    """Raises ``ValueError`` naming a coordinate no agent of the network dithers."""
    _network_excitation([d._native for d in dithers])


class Law:
    """An extremum-seeking or camouflage law with validated gains.

    ``spec`` is its ``[law]`` table, ``names`` the names of its ``state``, ``input``,
    ``estimate``, ``message`` and ``command`` words (flat arrays, the simulator's order).
    """

    def __init__(self, spec: Spec, dimension: int, **options: Any) -> None:
        self.spec = spec
        self.dimension = dimension
        self._native = _SeekingLaw(json.dumps(spec), dimension, **options)

    @property
    def kind(self) -> str:
        """The law's name."""
        return self._native.kind

    @property
    def names(self) -> Dict[str, List[str]]:
        """The names of the words."""
        return self._native.names

    def output(
        self,
        t: float,
        state: npt.ArrayLike,
        input: Optional[npt.ArrayLike] = None,
        estimate: Optional[npt.ArrayLike] = None,
        neighbours: Optional[npt.ArrayLike] = None,
        weights: Optional[npt.ArrayLike] = None,
    ) -> Tuple[Array, Array]:
        """``(command, estimate_rate)`` at time ``t`` [s]; ``neighbours`` ``(M, L)``
        messages with their ``weights`` ``(M,)``."""
        return self._native.output(t, state, input, estimate, neighbours, weights)

    def step(
        self,
        t: float,
        state: npt.ArrayLike,
        input: Optional[npt.ArrayLike] = None,
        estimate: Optional[npt.ArrayLike] = None,
        neighbours: Optional[npt.ArrayLike] = None,
        weights: Optional[npt.ArrayLike] = None,
        *,
        step: float,
    ) -> Tuple[Array, Array]:
        """One step of the agent's computer from ``t`` over ``step`` [s]:
        ``(command, estimate)``, the command to apply from ``t`` on and the estimates at
        ``t + step``, integrated by RK4 with the ``state``, the measured ``input`` and
        the ``neighbours`` held over the step — what a vehicle that samples its sensor
        every ``step`` seconds runs, one agent at a time.

        Examples
        --------
        A holonomic vehicle ``ẋ = u`` (integrated here by Euler's rule) that reads the
        field once per step:

        >>> import numpy as np
        >>> from formation import extremum as es
        >>> field = es.Field.quadratic(centre=[1.0, 1.0], hessian=[[-2.0, 0.0], [0.0, -2.4]], value=1.0)
        >>> dither = es.Dither(x=es.tone(0.1, 20.0), y=es.tone(0.1, 20.0, waveform="cosine"))
        >>> law = es.GradientSeeker(gain=1.0, dither=dither, high_pass=1.0, tracking=5.0)
        >>> x, h = np.array([0.0, 0.1]), 0.005
        >>> e = law.initial_estimate(x, [field.value(x)])
        >>> for k in range(6000):
        ...     u, e = law.step(k * h, x, [field.value(x)], e, step=h)
        ...     x = x + h * u
        >>> bool(abs(e[:2] - [1.0, 1.0]).max() < 0.05)
        True
        """
        return self._native.step(t, state, input, estimate, neighbours, weights, step=step)

    def broadcast(
        self,
        state: npt.ArrayLike,
        estimate: Optional[npt.ArrayLike] = None,
        input: Optional[npt.ArrayLike] = None,
    ) -> Array:
        """The message (a sensing law's carries the innovation of its reading ``input``)."""
        return self._native.broadcast(state, estimate, input)

    def initial_estimate(
        self,
        state: npt.ArrayLike,
        input: Optional[npt.ArrayLike] = None,
        guess: Optional[npt.ArrayLike] = None,
        neighbours: Optional[npt.ArrayLike] = None,
        weights: Optional[npt.ArrayLike] = None,
    ) -> Array:
        """The estimates at rest on the first input (``guess``: the initial estimate of
        the extremum, default the position)."""
        return self._native.initial_estimate(state, input, guess, neighbours, weights)

    def run(
        self,
        field: Field,
        state: npt.ArrayLike,
        *,
        duration: float,
        step: float,
        estimate: Optional[npt.ArrayLike] = None,
        every: int = 1,
        speed: Optional[float] = None,
    ) -> Dict[str, Array]:
        """One vehicle under the law in ``field`` (RK4, the field read at every stage),
        its estimates at rest on the first reading unless ``estimate`` is given;
        ``speed`` [m/s] for unicycles and vehicles in space. Returns ``t`` (T,),
        ``state`` (T, S), ``command`` (T, C), ``estimate`` (T, K), ``reading`` (T,)."""
        return self._native.run(
            field._native, state, duration=duration, step=step, estimate=estimate, every=every, speed=speed
        )

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.spec!r})"


def _dithers(dither: Union[Dither, Sequence[Dither]]) -> Tuple[List[Spec], int]:
    ds = [dither] if isinstance(dither, Dither) else list(dither)
    if not ds:
        raise ValueError("dither: at least one dither")
    return [d.spec for d in ds], ds[0].dimension


def _put(spec: Spec, **values: Any) -> Spec:
    spec.update({k: v for k, v in values.items() if v is not None})
    return spec


class GradientSeeker(Law):
    """Perturbation extremum seeking of a holonomic agent (4.113)–(4.117).

    ``gain`` K > 0, ``goal`` ``"maximize"``/``"minimize"``, optional ``high_pass``,
    ``low_pass`` cutoffs [rad/s], ``consensus`` κ ≥ 0, ``tracking`` k_p ≥ 0,
    ``speed_limit`` [m/s]; ``dither`` one :class:`Dither`, or one per agent with
    ``agent`` choosing this agent's.
    """

    def __init__(
        self,
        *,
        gain: float,
        dither: Union[Dither, Sequence[Dither]],
        goal: str = "maximize",
        high_pass: Optional[float] = None,
        low_pass: Optional[float] = None,
        consensus: float = 0.0,
        tracking: float = 0.0,
        speed_limit: Optional[float] = None,
        agent: int = 0,
    ) -> None:
        ds, d = _dithers(dither)
        spec = _put(
            {"kind": "gradient", "gain": gain, "goal": goal, "consensus": consensus, "tracking": tracking, "dither": ds},
            high_pass=high_pass,
            low_pass=low_pass,
            speed_limit=speed_limit,
        )
        super().__init__(spec, d, agent=agent)


class NewtonSeeker(Law):
    """Newton-based extremum seeking (Remark 4.6, after Ghaffari, Krstić and Nešić):
    the averaged error decays at ``gain`` K [1/s] whatever the Hessian.

    ``hessian_cutoff`` ω_H, ``riccati_rate`` ω_R, ``inverse_scale`` γ₀ of Γ(0) = ±γ₀ I;
    the other keywords as :class:`GradientSeeker`.
    """

    def __init__(
        self,
        *,
        gain: float,
        dither: Union[Dither, Sequence[Dither]],
        hessian_cutoff: float,
        riccati_rate: float,
        inverse_scale: Optional[float] = None,
        goal: str = "maximize",
        high_pass: Optional[float] = None,
        consensus: float = 0.0,
        tracking: float = 0.0,
        speed_limit: Optional[float] = None,
        agent: int = 0,
    ) -> None:
        ds, d = _dithers(dither)
        spec = _put(
            {
                "kind": "newton",
                "gain": gain,
                "goal": goal,
                "hessian_cutoff": hessian_cutoff,
                "riccati_rate": riccati_rate,
                "consensus": consensus,
                "tracking": tracking,
                "dither": ds,
            },
            inverse_scale=inverse_scale,
            high_pass=high_pass,
            speed_limit=speed_limit,
        )
        super().__init__(spec, d, agent=agent)


class AdaptiveSeeker(Law):
    """Extremum seeking by adaptive localization (4.83)–(4.112): the agent measures its
    squared distance to the source (``curvature=None``) or an isotropic quadratic of
    known ``curvature`` κ, identifies the source by a filtered regression (``adaptation``
    γ, filter ``cutoff`` α) and steers to it (``position_gain`` K) with a velocity
    ``dither``; ``consensus`` κ blends neighbours' estimates.
    """

    def __init__(
        self,
        *,
        adaptation: float,
        cutoff: float,
        position_gain: Sequence[float],
        dither: Union[Dither, Sequence[Dither]],
        curvature: Optional[float] = None,
        consensus: float = 0.0,
        speed_limit: Optional[float] = None,
        agent: int = 0,
    ) -> None:
        ds, d = _dithers(dither)
        measurement: Spec = (
            {"kind": "squared_distance"} if curvature is None else {"kind": "isotropic", "curvature": curvature}
        )
        spec = _put(
            {
                "kind": "adaptive",
                "adaptation": adaptation,
                "cutoff": cutoff,
                "position_gain": [float(k) for k in position_gain],
                "measurement": measurement,
                "consensus": consensus,
                "dither": ds,
            },
            speed_limit=speed_limit,
        )
        super().__init__(spec, d, agent=agent)


def _cooperative(
    kind: str,
    amplitude: Any,
    frequency: Any,
    steering: float,
    high_pass: Optional[float],
    derivative: Optional[float],
    **rest: Any,
) -> Spec:
    if (high_pass is None) == (derivative is None):
        raise TypeError("give one filter: high_pass=cutoff or derivative=bandwidth")
    filt: Spec = (
        {"kind": "high_pass", "cutoff": high_pass}
        if high_pass is not None
        else {"kind": "derivative", "bandwidth": derivative}
    )
    return _put(
        {"kind": kind, "amplitude": amplitude, "frequency": frequency, "steering": steering, "filter": filt},
        **rest,
    )


class SourceSeeking(Law):
    """Cooperative source seeking of a unicycle (4.118)–(4.120): the heading dither
    ``amplitude`` a [rad] at ``frequency`` ω [rad/s], ``steering`` c, ``damping`` d,
    ``sensor_offset`` q [m], the distributed ``high_pass`` filter (or ``derivative``
    with a bandwidth, for a sensor at the centre), a ``formation`` cost
    (``{"kind": "distance", "weight": β, "distance": δ}`` or an offset table),
    ``cost_point`` ``"sensor"``/``"centre"``, ``blind`` for an agent without a sensor.
    """

    def __init__(
        self,
        *,
        amplitude: float,
        frequency: float,
        steering: float,
        high_pass: Optional[float] = None,
        derivative: Optional[float] = None,
        damping: float = 0.0,
        sensor_offset: float = 0.0,
        formation: Optional[Mapping[str, Any]] = None,
        cost_point: str = "sensor",
        goal: str = "maximize",
        turn_limit: Optional[float] = None,
        blind: bool = False,
        agent: int = 0,
    ) -> None:
        spec = _cooperative(
            "source_seeking",
            amplitude,
            frequency,
            steering,
            high_pass,
            derivative,
            damping=damping,
            sensor_offset=sensor_offset,
            formation=None if formation is None else dict(formation),
            cost_point=cost_point,
            goal=goal,
            turn_limit=turn_limit,
        )
        super().__init__(spec, 2, agent=agent, blind=blind)


class SpatialSourceSeeking(Law):
    """Cooperative source seeking of a vehicle in space (Fig. 4.14–4.15): two heading
    dithers, ``amplitude`` (a₁, a₂) [rad] at distinct ``frequency`` (ω₁, ω₂) [rad/s]; the
    other keywords as :class:`SourceSeeking`. The state is the position and the
    attitude quaternion ``(w, x, y, z)``, x the heading.
    """

    def __init__(
        self,
        *,
        amplitude: Sequence[float],
        frequency: Sequence[float],
        steering: float,
        high_pass: Optional[float] = None,
        derivative: Optional[float] = None,
        damping: float = 0.0,
        sensor_offset: float = 0.0,
        formation: Optional[Mapping[str, Any]] = None,
        cost_point: str = "sensor",
        goal: str = "maximize",
        turn_limit: Optional[float] = None,
        blind: bool = False,
        agent: int = 0,
    ) -> None:
        spec = _cooperative(
            "source_seeking",
            [float(a) for a in amplitude],
            [float(w) for w in frequency],
            steering,
            high_pass,
            derivative,
            damping=damping,
            sensor_offset=sensor_offset,
            formation=None if formation is None else dict(formation),
            cost_point=cost_point,
            goal=goal,
            turn_limit=turn_limit,
        )
        super().__init__(spec, 3, agent=agent, blind=blind)


class CamouflageSeeker(Law):
    """Motion camouflage by extremum seeking (Fig. 4.18): a unicycle chaser at
    ``chaser_speed`` [m/s] high-passes (``high_pass`` h) its camouflage ``cost``
    (``"index"`` I of (4.131), or ``"approach"`` 1 + P) and demodulates it with its
    heading dither (``amplitude`` [rad], ``frequency`` [rad/s]), ``gain`` k. Its input is
    the evader's position and velocity.
    """

    def __init__(
        self,
        *,
        amplitude: float,
        frequency: float,
        gain: float,
        high_pass: float,
        chaser_speed: float,
        cost: str = "index",
    ) -> None:
        spec: Spec = {
            "kind": "seeking",
            "amplitude": amplitude,
            "frequency": frequency,
            "gain": gain,
            "high_pass": high_pass,
            "cost": cost,
        }
        super().__init__(spec, 2, speed=chaser_speed)


class SpatialCamouflageSeeker(Law):
    """Motion camouflage by extremum seeking in space (Fig. 4.22): two heading dithers
    at distinct frequencies; ``cost`` ``"approach"`` (default) or ``"index"``."""

    def __init__(
        self,
        *,
        amplitude: Sequence[float],
        frequency: Sequence[float],
        gain: float,
        high_pass: float,
        chaser_speed: float,
        cost: str = "approach",
    ) -> None:
        spec: Spec = {
            "kind": "seeking",
            "amplitude": [float(a) for a in amplitude],
            "frequency": [float(w) for w in frequency],
            "gain": gain,
            "high_pass": high_pass,
            "cost": cost,
        }
        super().__init__(spec, 3, speed=chaser_speed)


class CamouflageChaser(Law):
    """The analytic motion-camouflage laws of a unicycle chaser: ``u_c = −k₁ s + u_r``
    with ``robustness`` ``None``, ``{"kind": "sign", "gain": k₂, "bound": ū}`` (4.139) or
    ``{"kind": "smooth", "bound": ū, "epsilon": ε}`` (4.142)–(4.143); the evader slower
    than the chaser."""

    def __init__(
        self,
        *,
        gain: float,
        chaser_speed: float,
        evader_speed: float,
        robustness: Optional[Mapping[str, Any]] = None,
    ) -> None:
        spec: Spec = {
            "kind": "analytic",
            "gain": gain,
            "robustness": {"kind": "none"} if robustness is None else dict(robustness),
        }
        super().__init__(spec, 2, speed=chaser_speed, evader_speed=evader_speed)
