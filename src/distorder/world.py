"""The world: true landmark positions and the robot's true position.

This is the only holder of coordinates. It turns the float input into an exact integer
frame (every float is ``m * 2**e``, so one power of two scales all coordinates to integers),
builds robots on either engine, and, for verification and pictures, tells where a robot
really is. Strategies never import this module.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .engine.base import Budget
from .engine.record import RunRecord, Vertex
from .landmarks import Landmarks, validate
from .sensor import Reading

if TYPE_CHECKING:
    from .robot import Robot

Homogeneous = tuple[int, int, int]


class World:
    """Landmarks in the plane, in an exact integer frame.

    Parameters
    ----------
    landmarks
        The landmarks; validated for general position unless ``check=False``.

    Examples
    --------
    >>> from distorder.landmarks import Landmarks
    >>> w = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    >>> r = w.robot(start=(1.0, 1.0))
    >>> r.sense().order
    ('l1', 'l3', 'l2')
    """

    def __init__(self, landmarks: Landmarks, *, check: bool = True) -> None:
        if check:
            validate(landmarks)
        self.landmarks = landmarks
        fr = [(Fraction(x), Fraction(y)) for x, y in landmarks.points()]
        denom = 1
        for fx, fy in fr:
            denom = max(denom, fx.denominator, fy.denominator)  # all powers of two
        self.scale: int = denom
        self.ix: list[int] = [int(fx * denom) for fx, _ in fr]
        self.iy: list[int] = [int(fy * denom) for _, fy in fr]
        xy = landmarks.xy
        span = float(np.ptp(xy[:, 0]) + np.ptp(xy[:, 1])) or 1.0
        self.extent: float = span
        self.default_start: tuple[float, float] = (
            float(xy[:, 0].min()) - 0.13 * span,
            float(xy[:, 1].min()) - 0.07 * span,
        )

    # -- frames ------------------------------------------------------------------------------
    def to_frame(self, p: Sequence[float | Fraction]) -> Homogeneous:
        """World coordinates (floats or rationals) to a homogeneous integer triple."""
        fx, fy = Fraction(p[0]) * self.scale, Fraction(p[1]) * self.scale
        w = fx.denominator * fy.denominator // math.gcd(fx.denominator, fy.denominator)
        return fx.numerator * (w // fx.denominator), fy.numerator * (w // fy.denominator), w

    def from_frame(self, X: int, Y: int, W: int) -> tuple[Fraction, Fraction]:
        """A homogeneous integer triple to exact world coordinates."""
        d = W * self.scale
        return Fraction(X, d), Fraction(Y, d)

    # -- robots ------------------------------------------------------------------------------
    def robot(
        self,
        start: Sequence[float | Fraction] | str | None = None,
        *,
        engine: str = "exact",
        delta: float | None = None,
        budget: Budget | None = None,
        keep_trajectory: bool = True,
    ) -> Robot:
        """A robot placed at ``start`` (coordinates, a landmark's label, or the default point
        below and left of the landmarks), on the ``exact`` or the ``polling`` engine.

        ``delta`` is the polling engine's travel between sensor refreshes (default: 0.2% of
        the landmarks' extent).
        """
        from .engine.exact import ExactEngine
        from .engine.polling import PollingEngine
        from .robot import Robot

        if isinstance(start, str):
            i = self.landmarks.index(start)
            pos: Homogeneous = (self.ix[i], self.iy[i], 1)
        else:
            pos = self.to_frame(self.default_start if start is None else start)
        budget = budget or Budget()
        record = RunRecord(keep_trajectory=keep_trajectory)
        if engine == "exact":
            eng: ExactEngine | PollingEngine = ExactEngine(self, pos, budget, record)
        elif engine == "polling":
            d = delta if delta is not None else 0.002 * self.extent
            if not (d > 0 and math.isfinite(d)):
                raise ValueError(f"polling step delta must be positive and finite, got {d!r}")
            eng = PollingEngine(self, pos, budget, record, d)
        else:
            raise ValueError(f"unknown engine {engine!r}; choose 'exact' or 'polling'")
        return Robot(eng)

    # -- the truth about a robot ---------------------------------------------------------------
    def position(self, robot: Robot) -> tuple[Fraction, Fraction]:
        """Where ``robot`` really is, exactly."""
        X, Y, W = robot._engine.pos  # the world may look behind the wall
        return self.from_frame(X, Y, W)

    def reading_at(
        self, p: Sequence[float | Fraction], labels: Sequence[str] | None = None
    ) -> Reading:
        """The exact reading at the point ``p`` (of ``labels`` only, if given)."""
        X, Y, W = self.to_frame(p)
        idx = range(len(self.ix)) if labels is None else [self.landmarks.index(x) for x in labels]
        d = {i: (X - self.ix[i] * W) ** 2 + (Y - self.iy[i] * W) ** 2 for i in idx}
        order = sorted(d, key=lambda i: (d[i], i))
        ties = [k for k in range(1, len(order)) if d[order[k - 1]] == d[order[k]]]
        return Reading([self.landmarks.labels[i] for i in order], ties)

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
