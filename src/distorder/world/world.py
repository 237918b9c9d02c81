"""The world: true landmark positions and the robot's true position.

The world turns the float input into an exact integer frame (every float is ``m * 2**e``,
so one power of two scales all coordinates to integers, :class:`~distorder.world.frame.Frame`),
builds robots on either engine, and keeps, for each robot it built, what the robot cannot
know: where it is, the trajectory it drove and the length of its path. Verification and
pictures ask the world for them; strategies never import this package.
"""

from __future__ import annotations

import math
import numbers
import weakref
from collections.abc import Sequence
from fractions import Fraction

import numpy as np
from numpy.typing import NDArray

from ..robot.robot import Robot
from ..robot.sensor import Reading
from . import nearest
from .engine import Budget, ExactEngine, PollingEngine
from .frame import Frame, Homogeneous
from .landmarks import Landmarks, as_landmarks, validate
from .record import RunRecord, Vertex
from .sensors import ExactSensor, FlipSensor, RSSISensor, Sensor

__all__ = ["DELTA_MAX", "DELTA_MIN", "FLOAT_STEP", "World", "step_problem"]

DELTA_MIN, DELTA_MAX = 1e-5, 0.1
"""A polling step is refused outside these fractions of the landmarks' extent (the command
line's ``--delta``, a study's ``delta``): finer, a run takes millions of polls per
navigation; coarser, the robot jumps across whole preimages."""
FLOAT_STEP = 1e-9
"""...and below this fraction of the largest coordinate: a float position holds about 16
digits, so a step finer than this keeps fewer than 7 of them, and the polling robot's many
steps drift with rounding (at 1e-16 a step is lost entirely and the robot stands still)."""

DEFAULT_STEP = 0.002  # the polling step, as a fraction of the landmarks' extent


def _point(start: Sequence[float | Fraction]) -> Sequence[float | Fraction]:
    """``start`` if it is a point of the plane: two finite coordinates (a third was ignored,
    NaN and infinity failed in ``Fraction`` with words about integer ratios).

    Examples
    --------
    >>> _point((1.5, 2))
    (1.5, 2)
    >>> _point((1.0, float("nan")))
    Traceback (most recent call last):
    ...
    ValueError: start must be a landmark's label or a point (x, y) with finite ...
    """
    try:
        ok = len(start) == 2 and all(
            isinstance(v, numbers.Rational) or (isinstance(v, numbers.Real) and math.isfinite(v))
            for v in start
        )
    except TypeError:  # no length
        ok = False
    if not ok:
        raise ValueError(
            "start must be a landmark's label or a point (x, y) with finite coordinates, "
            f"got {start!r}"
        )
    return start


class World:
    """Landmarks in the plane, in an exact integer frame.

    Parameters
    ----------
    landmarks
        The landmarks, or their points as ``(x, y)`` pairs (labelled ``l1``, ``l2``, ...,
        as :func:`~distorder.learn` takes them); validated for general position unless
        ``check=False``.
    sensor
        The robots' sensor (:mod:`distorder.world.sensors`): the ideal
        :class:`~distorder.world.sensors.ExactSensor` by default; a noisy one runs on the
        polling engine only, each robot with a fresh bound copy (the same seed, the same run).

    Examples
    --------
    >>> from distorder.world.landmarks import Landmarks
    >>> w = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    >>> r = w.robot(start=(1.0, 1.0))
    >>> r.sense().order
    ('l1', 'l3', 'l2')
    """

    def __init__(
        self,
        landmarks: Landmarks | Sequence[Sequence[float]],
        *,
        check: bool = True,
        sensor: Sensor | None = None,
    ) -> None:
        landmarks = as_landmarks(landmarks)
        if check:
            validate(landmarks)
        self.landmarks = landmarks
        self.sensor: Sensor = ExactSensor() if sensor is None else sensor
        fr = [(Fraction(x), Fraction(y)) for x, y in landmarks.points()]
        denom = 1
        for fx, fy in fr:
            denom = max(denom, fx.denominator, fy.denominator)  # all powers of two
        self.scale: int = denom
        self.ix: list[int] = [int(fx * denom) for fx, _ in fr]
        self.iy: list[int] = [int(fy * denom) for _, fy in fr]
        self.frame = Frame(landmarks.labels, tuple(self.ix), tuple(self.iy), denom)
        self._bodies: weakref.WeakKeyDictionary[Robot, ExactEngine | PollingEngine] = (
            weakref.WeakKeyDictionary()
        )
        xy = landmarks.xy
        span = float(np.ptp(xy[:, 0]) + np.ptp(xy[:, 1])) or 1.0
        self.extent: float = span
        #: the polling engine's step when none is given: 0.002 of the extent
        self.default_delta: float = DEFAULT_STEP * span
        self.default_start: tuple[float, float] = (
            float(xy[:, 0].min()) - 0.13 * span,
            float(xy[:, 1].min()) - 0.07 * span,
        )

    # -- frames ------------------------------------------------------------------------------
    def to_frame(self, p: Sequence[float | Fraction]) -> Homogeneous:
        """World coordinates (floats or rationals) to a homogeneous integer triple."""
        return self.frame.to_frame(p[0], p[1])

    def from_frame(self, X: int, Y: int, W: int) -> tuple[Fraction, Fraction]:
        """A homogeneous integer triple to exact world coordinates."""
        return self.frame.from_frame(X, Y, W)

    # -- robots ------------------------------------------------------------------------------
    def robot(
        self,
        start: Sequence[float | Fraction] | str | None = None,
        *,
        engine: str | None = None,
        delta: float | None = None,
        budget: Budget | None = None,
        keep_trajectory: bool = True,
    ) -> Robot:
        """A robot placed at ``start`` (coordinates, a landmark's label, or the default point
        below and left of the landmarks), on the ``exact`` or the ``polling`` engine
        (default: exact for the ideal sensor, polling for a noisy one).

        ``delta`` is the polling engine's travel between sensor refreshes (default: 0.2% of
        the landmarks' extent). A noisy sensor's robot without a ``budget`` gets one that
        ends every run after ``2`` extents of travel (noise can keep a stop condition from
        ever holding); a polling robot's default budget of events grows as ``delta``
        shrinks below its default (:class:`~distorder.world.engine.base.Budget`'s ``scale``).

        Examples
        --------
        >>> from distorder.world.landmarks import Landmarks
        >>> from distorder.world.sensors import FlipSensor
        >>> w = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]), sensor=FlipSensor())
        >>> w.robot(engine="exact")
        Traceback (most recent call last):
        ...
        ValueError: the flip sensor is noisy: it runs on the polling engine, not the exact one
        """
        noisy = self.sensor.noisy
        if engine is None:
            engine = "polling" if noisy else "exact"
        if noisy and engine == "exact":
            raise ValueError(
                f"the {self.sensor.params()['model']} sensor is noisy: it runs on the polling "
                "engine, not the exact one"
            )
        if isinstance(start, str):
            i = self.landmarks.index(start)
            pos: Homogeneous = (self.ix[i], self.iy[i], 1)
        else:
            pos = self.to_frame(self.default_start if start is None else _point(start))
        record = RunRecord(keep_trajectory=keep_trajectory)
        if engine == "exact":
            if delta is not None:  # (it was ignored: a comparison of steps ran exact each time)
                raise ValueError(
                    f"delta = {delta!r} is the polling engine's step; the exact engine moves "
                    "from event to event and takes none (engine='polling')"
                )
            if budget is None:
                budget = Budget()
            eng: ExactEngine | PollingEngine = ExactEngine(self.frame, pos, budget, record)
        elif engine == "polling":
            d = delta if delta is not None else self.default_delta
            if not (d > 0 and math.isfinite(d)):
                raise ValueError(f"polling step delta must be positive and finite, got {d!r}")
            if budget is None:  # the same travel at every delta (Budget's scale)
                scale = self.default_delta / d
                budget = (
                    Budget(max_path=2 * self.extent, scale=scale) if noisy else Budget(scale=scale)
                )
            sensor = self.sensor
            bound = (
                sensor.bind(self.landmarks.points())
                if isinstance(sensor, RSSISensor | FlipSensor)
                else None
            )
            eng = PollingEngine(self.frame, pos, budget, record, d, bound)
        else:
            raise ValueError(f"unknown engine {engine!r}; choose 'exact' or 'polling'")
        robot = Robot(eng)
        self._bodies[robot] = eng
        return robot

    # -- the truth about a robot ---------------------------------------------------------------
    def _body(self, robot: Robot) -> ExactEngine | PollingEngine:
        try:
            return self._bodies[robot]
        except KeyError:
            raise ValueError("this robot was not made by this world") from None

    def engine(self, robot: Robot) -> dict[str, str | float | None]:
        """How ``robot``'s motion is simulated: the engine's name, and its polling step.

        Examples
        --------
        >>> from distorder.world.landmarks import Landmarks
        >>> w = World(Landmarks.from_points([(0, 0), (100, 0), (30, 60)]))
        >>> w.engine(w.robot()), w.engine(w.robot(engine="polling", delta=0.5))
        ({'name': 'exact', 'delta': None}, {'name': 'polling', 'delta': 0.5})
        """
        body = self._body(robot)
        if isinstance(body, PollingEngine):
            return {"name": "polling", "delta": body.delta}
        return {"name": "exact", "delta": None}

    def position(self, robot: Robot) -> tuple[Fraction, Fraction]:
        """Where ``robot`` really is, exactly."""
        return self.from_frame(*self._body(robot).pos)

    def record(self, robot: Robot) -> RunRecord:
        """What ``robot`` did as the world saw it: trajectory, navigation marks, path length."""
        return self._body(robot).record

    def path_length(self, robot: Robot) -> float:
        """The length of the path ``robot`` has driven, in world units."""
        return self._body(robot).record.path_length

    def reading_at(
        self, p: Sequence[float | Fraction], labels: Sequence[str] | None = None
    ) -> Reading:
        """The exact reading at the point ``p`` (of ``labels`` only, if given); of all
        landmarks, computed as far as it is read (:mod:`distorder.world.nearest`)."""
        if labels is None:
            return nearest.reading_at(self.frame, *self.to_frame(p))
        idx = (
            list(range(len(self.ix)))
            if labels is None
            else sorted({self.landmarks.index(x) for x in labels})
        )
        order, ties = self.frame.order_at(*self.to_frame(p), idx)
        return Reading([self.landmarks.labels[idx[j]] for j in order], ties)

    def vertex_point(self, v: Vertex) -> tuple[Fraction, Fraction]:
        """Exact coordinates of a trajectory vertex."""
        return self.from_frame(v.X, v.Y, v.W)

    def trajectory_points(self, record: RunRecord) -> NDArray[np.float64]:
        """The recorded polyline as an ``(m, 2)`` float array."""
        out = np.empty((len(record.trajectory), 2))
        s = self.scale
        for k, v in enumerate(record.trajectory):
            d = v.W * s
            out[k, 0] = v.X / d
            out[k, 1] = v.Y / d
        return out


def step_problem(
    world: World, delta: float, start: Sequence[float], given: str, option: str
) -> str | None:
    """Why the polling step ``delta`` cannot serve a run from ``start`` in ``world``
    (:data:`DELTA_MIN`, :data:`DELTA_MAX`, :data:`FLOAT_STEP`), as one line naming it as
    ``given`` and suggesting a bound for ``option``; None if it can. The command line and
    a study's spec refuse the same steps with it.

    Examples
    --------
    >>> from distorder.world.landmarks import Landmarks
    >>> w = World(Landmarks.from_points([(0, 0), (100, 0), (30, 60)]))
    >>> step_problem(w, 0.2, (0, 0), "--delta 0.2", "--delta") is None
    True
    >>> step_problem(w, 50, (0, 0), "delta = 50", "delta =")
    "delta = 50 is more than 0.1 times the landmarks' extent 160: give delta = 16 or less"
    """
    extent = world.extent
    own = float(abs(world.landmarks.xy).max())
    largest = max(own, abs(float(start[0])), abs(float(start[1])))  # it steps from there
    lo, hi = max(DELTA_MIN * extent, FLOAT_STEP * largest), DELTA_MAX * extent
    if lo > hi:  # no step is both fine enough to say something and coarse enough for floats
        move = (
            "start the robot nearer the landmarks"
            if largest > own
            else "move the landmarks nearer the origin"
        )
        return (
            f"the polling engine cannot simulate this run: at coordinates near {largest:.3g} "
            f"a polling step must be at least {FLOAT_STEP:g} of them ({lo:.3g}) not to drift "
            f"with float rounding, more than {DELTA_MAX:g} times the landmarks' extent "
            f"{extent:.6g}; use the exact engine, or {move}"
        )
    if delta < lo:
        why = (
            f"{DELTA_MIN:g} times the landmarks' extent {extent:.6g}"
            if lo == DELTA_MIN * extent
            else (
                f"{FLOAT_STEP:g} of the coordinates near {largest:.3g}, where float rounding "
                "makes finer steps drift"
            )
        )
        return f"{given} is finer than {why}: give {option} {_rounded(lo, 1)} or more"
    if delta > hi:
        return (
            f"{given} is more than {DELTA_MAX:g} times the landmarks' extent "
            f"{extent:.6g}: give {option} {_rounded(hi, -1)} or less"
        )
    return None


def _rounded(x: float, way: int) -> str:
    """``x`` to four significant digits, rounded up (``way`` 1) or down (-1), so that the
    bound a message suggests is itself allowed.

    Examples
    --------
    >>> _rounded(12.9974, -1), _rounded(0.0012991, 1)
    ('12.99', '0.0013')
    """
    step = 10.0 ** (math.floor(math.log10(x)) - 3)
    v = (math.ceil(x / step) if way > 0 else math.floor(x / step)) * step
    return f"{v:.4g}"
