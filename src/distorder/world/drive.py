"""The truth about a patrol drive: did every protected landmark stay inside the loop?

The world reads the robot's recorded trajectory (not the cycle it was told to drive) and
decides, exactly, that each protected landmark lies strictly inside every lap: the winding
number of the closed lap polygon around the landmark is nonzero and the landmark is on
none of its segments (exact orientation on rationals).

Examples
--------
>>> from distorder.world import World, default_landmarks
>>> from distorder.robot.strategies.drive import drive_patrol
>>> world = World(default_landmarks())
>>> robot = world.robot()
>>> _ = drive_patrol(robot, ["E", "H", "I"], laps=2)
>>> check = check_laps(world, robot, ["E", "H", "I"], laps=2, protect=["K"])
>>> check.inside, check.lap_length > 0
(True, True)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from fractions import Fraction

from ..robot import Robot
from .world import World

__all__ = ["LapCheck", "check_laps", "winding_number"]

Point = tuple[Fraction, Fraction]


def _orient(a: Point, b: Point, c: Point) -> int:
    d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (d > 0) - (d < 0)


def winding_number(polygon: Sequence[Point], p: Point) -> int | None:
    """The winding number of the closed ``polygon`` around ``p`` (exact), or ``None`` when
    ``p`` lies on it.

    Examples
    --------
    >>> sq = [(Fraction(x), Fraction(y)) for x, y in [(0, 0), (2, 0), (2, 2), (0, 2)]]
    >>> one, three = Fraction(1), Fraction(3)
    >>> winding_number(sq, (one, one)), winding_number(sq, (three, one))
    (1, 0)
    """
    w = 0
    m = len(polygon)
    for i in range(m):
        a, b = polygon[i], polygon[(i + 1) % m]
        o = _orient(a, b, p)
        if (
            o == 0
            and min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
            and (min(a[1], b[1]) <= p[1] <= max(a[1], b[1]))
        ):
            return None
        if a[1] <= p[1] < b[1] and o > 0:
            w += 1
        elif b[1] <= p[1] < a[1] and o < 0:
            w -= 1
    return w


@dataclass(frozen=True)
class LapCheck:
    """What the world saw of a patrol drive."""

    inside: bool  # every protected landmark strictly inside every lap, all laps driven
    laps: int  # laps counted from the record
    lap_length: float  # mean length of a lap, world units
    failures: list[str]  # "lap k: m outside" or "lap k: m on the loop"

    def as_dict(self) -> dict[str, object]:
        """JSON-ready fields."""
        return asdict(self)


def check_laps(
    world: World, robot: Robot, cycle: Sequence[str], laps: int, protect: Sequence[str]
) -> LapCheck:
    """Check the laps the robot drove (its record must keep the trajectory): each lap's
    polygon from the recorded vertices, every protected landmark strictly inside each.

    Returns ``inside`` (all protected landmarks strictly inside every lap), ``laps``
    (counted from the record), ``lap_length`` (mean, world units) and ``failures``.
    """
    rec = world.record(robot)
    if not rec.trajectory:
        raise ValueError("the robot's trajectory was not kept (keep_trajectory=False)")
    marks = [(name, s, e) for name, s, e in rec.navigations if name.startswith("lap ")]
    by_lap: dict[int, list[tuple[int, int]]] = {}
    for name, s, e in marks:
        k = int(name.split(":")[0].split()[1])
        by_lap.setdefault(k, []).append((s, e))
    failures: list[str] = []
    lengths: list[float] = []
    for k in sorted(by_lap):
        idx = sorted({i for s, e in by_lap[k] for i in range(s, e + 1)})
        pts = [world.vertex_point(rec.trajectory[i]) for i in idx]
        poly = [p for i, p in enumerate(pts) if i == 0 or p != pts[i - 1]]
        if poly and poly[0] == poly[-1]:
            poly.pop()
        # the exact differences, then floats: squaring them in floats (or their squares'
        # sum) overflows beyond about 1e154 and underflows to 0 below about 1e-154
        lengths.append(
            sum(
                math.hypot(float(b[0] - a[0]), float(b[1] - a[1]))
                for a, b in zip(poly, [*poly[1:], poly[0]], strict=True)
            )
        )
        for m in protect:
            x, y = world.landmarks[m]
            wn = winding_number(poly, (Fraction(x), Fraction(y)))
            if not wn:
                failures.append(f"lap {k}: {m} " + ("on the loop" if wn is None else "outside"))
    return LapCheck(
        inside=not failures and len(by_lap) == laps,
        laps=len(by_lap),
        lap_length=sum(lengths) / len(lengths) if lengths else 0.0,
        failures=failures,
    )
