"""What both motion engines share: the budget of a run, the tally of what a robot did, the
engine's bookkeeping of both (:class:`Engine`) and the target of a primitive."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ...robot.motion import MotionError, Primitive
from ...robot.robot import Counters
from ..frame import Frame
from ..record import RunRecord

__all__ = ["EVENT_BUDGET", "PATH_BUDGET", "Budget", "Engine", "Tally", "target_index"]

PATH_BUDGET = "run exceeded its path budget"
"""What a run that travels past :attr:`Budget.max_path` raises (a :class:`BudgetError`): no
number, which would tell a strategy that catches it a length in world units (the noisy
sensor's default budget is two extents of the landmarks)."""
EVENT_BUDGET = "run exceeded its budget of sensor events"
"""What a run that meets more than :meth:`Budget.events` raises: no number either (the
polling engine's budget scales with its step, so it would tell the extent in steps)."""


@dataclass(slots=True)
class Tally:
    """The running counts of what a robot did, kept by its engine (the world's side): the
    robot shows a strategy only their :meth:`snapshot`, which it cannot change.

    Examples
    --------
    >>> t = Tally()
    >>> t.primitives += 2
    >>> t.snapshot()
    Counters(navigations=0, primitives=2, sensor_events=0, slides=0, runs=0, glances=0)
    """

    navigations: int = 0
    primitives: int = 0
    sensor_events: int = 0
    slides: int = 0
    runs: int = 0
    glances: int = 0

    def snapshot(self) -> Counters:
        """The counts as they are now."""
        return Counters(
            navigations=self.navigations,
            primitives=self.primitives,
            sensor_events=self.sensor_events,
            slides=self.slides,
            runs=self.runs,
            glances=self.glances,
        )


@dataclass(frozen=True)
class Budget:
    """Limits on one run: at most ``max_events`` sensor events and ``max_path`` of travel
    in world units (``max_path=None``: unlimited; the circumcenter of a nearly collinear
    triple is legitimately far away, and a run that would never end is caught exactly as
    an :class:`~distorder.robot.EscapeError` or by the event budget). ``max_events=None``
    (the default) scales the event budget with what the run tracks (:meth:`events`), and
    with ``scale``: the polling engine's steps per step of its default ``delta``
    (:meth:`~distorder.world.World.robot` sets it for a finer ``delta``), so the budget
    covers the same travel at every ``delta``. Sliding along a bisector, the polled order of
    the two landmarks flips at nearly every step: a correct slide meets about one event
    per ``delta`` of travel, and at a hundredth of the default ``delta`` a correct slide to a
    far circumcenter met the budget of the default.

    Examples
    --------
    >>> Budget(max_events=10).events(1000), Budget().events(3), Budget().events(10_000)
    (10, 1000006, 100990000)
    >>> Budget(scale=100).events(3)
    100000006
    """

    max_events: int | None = None
    max_path: float | None = None
    scale: float = 1.0

    BASE: ClassVar[int] = 1_000_000

    def events(self, k: int) -> int:
        """The event budget of a run tracking ``k`` landmarks: ``max_events`` if given;
        else :attr:`BASE` plus ``k (k - 1)``, twice the most events one straight motion can
        meet (the squared distances of two landmarks differ by a linear function along a
        line, so their order changes at most once). A correct motion through a large set is
        not cut short; a run that has gone wrong, turning without end, still is."""
        if self.max_events is not None:
            return self.max_events
        return int(self.BASE * max(1.0, self.scale)) + k * (k - 1)


class Engine:
    """What the exact and the polling engine keep alike: the landmarks' labels and their
    index, the run budget, the record of the trajectory and the tally of what the robot
    did, with the three calls by which a robot reads and marks them (the world's side of
    :class:`~distorder.robot.Robot`'s counters and navigations)."""

    def __init__(self, frame: Frame, budget: Budget, record: RunRecord) -> None:
        self.labels: tuple[str, ...] = frame.labels
        self._index = {lab: i for i, lab in enumerate(self.labels)}
        self._ix, self._iy = frame.ix, frame.iy
        self.budget = budget
        self.record = record
        self.counters = Tally()

    def counts(self) -> Counters:
        """What the robot did so far (a snapshot of the tally)."""
        return self.counters.snapshot()

    def begin_navigation(self) -> None:
        """A strategy begins a navigation: counted, and the record marks where."""
        self.counters.navigations += 1
        self.record.begin_navigation()

    def end_navigation(self, name: str) -> None:
        """The navigation begun last ends here."""
        self.record.end_navigation(name)


def target_index(index: dict[str, int], prim: Primitive) -> int:
    """The landmark index a primitive names, or a :class:`MotionError` saying what is wrong.

    Examples
    --------
    >>> from distorder.robot import TOWARD
    >>> target_index({"a": 0, "b": 1}, TOWARD("b"))
    1
    """
    try:
        return index[prim.label]
    except (KeyError, AttributeError, TypeError):
        raise MotionError(
            f"the policy returned {prim!r}, not TOWARD/AWAY of a known label"
        ) from None
