"""What a robot's runs leave behind: its trajectory and its counters.

A trajectory is a polyline. Vertex ``i`` is a point, the reading *at* that point (ties
included), and the motion that leaves it together with the reading in force on the open
segment to vertex ``i + 1`` (strict unless the robot slides along a bisector). Positions
are kept exactly, as homogeneous integer triples in the world's integer frame; the world
turns them into coordinates (see :meth:`distorder.world.World.trajectory_points`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

from ..sensor import Reading


class Primitive(NamedTuple):
    """A motion primitive of Section II-A: ``TOWARD(l)`` or ``AWAY(l)``."""

    kind: str  # "toward" | "away"
    label: str

    def __str__(self) -> str:
        return f"{self.kind.upper()}({self.label})"


def TOWARD(label: str) -> Primitive:  # noqa: N802 - the paper's name
    """TOWARD(l): move straight toward landmark ``l``; terminates on arrival."""
    return Primitive("toward", label)


def AWAY(label: str) -> Primitive:  # noqa: N802 - the paper's name
    """AWAY(l): move straight away from landmark ``l``; undefined at ``l``."""
    return Primitive("away", label)


class Slide(NamedTuple):
    """Motion along the bisector of ``a`` and ``b`` (Proposition 1, case 1).

    ``first`` and ``second`` are the policy's primitives on the sides where ``a``, resp.
    ``b``, is closer; both point out of their preimage, and the robot follows the
    projection of their sum on the bisector.
    """

    a: str
    b: str
    first: Primitive
    second: Primitive

    def __str__(self) -> str:
        return f"SLIDE({self.a}={self.b})"


Motion = Primitive | Slide


class Vertex(NamedTuple):
    """One vertex of a recorded trajectory."""

    X: int
    Y: int
    W: int
    at: Reading  # the reading at the vertex (restricted to the tracked labels)
    motion: Motion | None  # what leaves the vertex (None at the end of a run)
    after: Reading | None  # the reading on the open segment that follows
    run: int  # index of the run this vertex belongs to


@dataclass
class Counters:
    """The costs of a strategy (the quantities the paper and its successors compare)."""

    navigations: int = 0
    primitives: int = 0
    sensor_events: int = 0
    slides: int = 0
    path_length: float = 0.0
    runs: int = 0

    def as_dict(self) -> dict[str, float | int]:
        return {
            "navigations": self.navigations,
            "primitives": self.primitives,
            "sensor_events": self.sensor_events,
            "slides": self.slides,
            "path_length": self.path_length,
            "runs": self.runs,
        }


@dataclass
class RunRecord:
    """Everything a robot has done: trajectory vertices, counters, navigation marks.

    ``navigations`` holds, for each navigation a strategy announced, its name (for example
    the triple whose circumcenter it seeks) and the indices of its first and last
    trajectory vertices (the last is where it arrived).
    """

    trajectory: list[Vertex] = field(default_factory=list)
    counters: Counters = field(default_factory=Counters)
    navigations: list[tuple[str, int, int]] = field(default_factory=list)
    keep_trajectory: bool = True

    def add(self, v: Vertex) -> None:
        if self.keep_trajectory:
            self.trajectory.append(v)
