"""What a robot's runs leave behind on the world side: its trajectory and path length.

A trajectory is a polyline. Vertex ``i`` is a point, the reading *at* that point (ties
included), and the motion that leaves it together with the reading in force on the open
segment to vertex ``i + 1`` (strict unless the robot slides along a bisector). Positions
are kept exactly, as homogeneous integer triples in the world's integer frame; the world
turns them into coordinates (see :meth:`distorder.world.World.trajectory_points`).

None of this is reachable from a :class:`~distorder.robot.Robot` by its public interface
or Python's copy and pickle protocols (which a robot refuses): the world keeps one record
per robot (:meth:`distorder.world.World.record`). Private attributes, ``gc`` and frame
inspection reach everything, as in any Python program: the wall is a contract, checked for
the shipped strategies by ``tests/test_wall.py``.

Examples
--------
>>> from distorder.world import Landmarks, World
>>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
>>> robot = world.robot("l1")
>>> _ = robot.toward("l2")
>>> rec = world.record(robot)
>>> rec.path_length, len(rec.trajectory) >= 2
(4.0, True)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

from ..robot.motion import Motion
from ..robot.sensor import Reading

__all__ = ["RunRecord", "Vertex"]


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
class RunRecord:
    """Everything the world saw a robot do: trajectory vertices, navigation marks and the
    length of its path.

    ``navigations`` holds, for each navigation a strategy announced, its name (for example
    the triple whose circumcenter it seeks) and the indices of its first and last
    trajectory vertices (the last is where it arrived). ``path_length`` is in world units.
    """

    trajectory: list[Vertex] = field(default_factory=list)
    navigations: list[tuple[str, int, int]] = field(default_factory=list)
    keep_trajectory: bool = True
    path_length: float = 0.0
    _open: list[int] = field(default_factory=list, repr=False)

    def add(self, v: Vertex) -> None:
        """Append a vertex (if the trajectory is kept)."""
        if self.keep_trajectory:
            self.trajectory.append(v)

    def begin_navigation(self) -> None:
        """A navigation starts at the next vertex."""
        self._open.append(len(self.trajectory))

    def end_navigation(self, name: str) -> None:
        """The navigation begun last ends at the last vertex."""
        start = self._open.pop() if self._open else len(self.trajectory)
        self.navigations.append((name, start, len(self.trajectory) - 1))
