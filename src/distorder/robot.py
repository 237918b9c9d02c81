"""The robot: the wall between strategies and the world.

A strategy holds a :class:`Robot` and nothing else. It may read the landmark labels, take
readings with :meth:`Robot.sense`, execute the primitives TOWARD(l) and AWAY(l) (alone or
through a feedback policy), and read the counters of what it has done. It never sees a
coordinate, a distance, or the ground truth.

Examples
--------
>>> from distorder.landmarks import Landmarks
>>> from distorder.world import World
>>> robot = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])).robot(start=(1.0, 1.0))
>>> robot.toward("l2", until=Equidistant("l1", "l2")).order   # stops on the bisector of l1, l2
('l1', 'l2', 'l3')
>>> robot.sense().equidistant("l1", "l2")
True
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager

from .engine.base import (
    BudgetError,
    Engine,
    Equidistant,
    EscapeError,
    MotionError,
    Never,
    Policy,
    RunResult,
    Stop,
    StuckError,
    When,
)
from .engine.record import AWAY, TOWARD, Counters, Primitive, RunRecord, Slide
from .sensor import Reading

__all__ = [
    "AWAY",
    "TOWARD",
    "BudgetError",
    "Counters",
    "Equidistant",
    "EscapeError",
    "MotionError",
    "Never",
    "Policy",
    "Primitive",
    "Robot",
    "RunRecord",
    "RunResult",
    "Slide",
    "Stop",
    "StuckError",
    "When",
]

StopLike = Stop | Callable[[Reading], bool] | None


class Constant:
    """The policy that always returns one primitive (what TOWARD(l) and AWAY(l) alone are)."""

    __slots__ = ("constant",)

    def __init__(self, prim: Primitive) -> None:
        self.constant = prim

    def __call__(self, reading: Reading) -> Primitive:
        return self.constant


_NEVER = Never()


def _as_stop(until: StopLike) -> Stop:
    if until is None:
        return _NEVER
    if isinstance(until, Stop):
        return until
    return When(until)


class Robot:
    """A point robot with a distance-ordering sensor and the primitives TOWARD/AWAY."""

    __slots__ = ("_engine", "_index")

    def __init__(self, engine: Engine) -> None:
        self._engine = engine
        self._index = {lab: i for i, lab in enumerate(engine.labels)}

    @property
    def labels(self) -> tuple[str, ...]:
        """The landmark labels (in no meaningful order)."""
        return self._engine.labels

    @property
    def record(self) -> RunRecord:
        """Everything this robot has done: trajectory and counters."""
        return self._engine.record

    @property
    def counters(self) -> Counters:
        """Navigations, primitives, sensor events, slides, path length, runs."""
        return self._engine.record.counters

    def _track(self, track: Iterable[str] | None) -> list[int] | None:
        if track is None:
            return None
        try:
            return [self._index[lab] for lab in track]
        except KeyError as e:
            raise MotionError(f"cannot track unknown label {e.args[0]!r}") from None

    def sense(self, track: Iterable[str] | None = None) -> Reading:
        """The distance ordering at the robot's position (of ``track`` only, if given)."""
        return self._engine.sense(self._track(track))

    def run(
        self, policy: Policy, until: StopLike = None, *, track: Iterable[str] | None = None
    ) -> Reading:
        """Follow ``policy`` (reading -> primitive) until ``until`` holds at a change of
        reading, or a TOWARD terminates. Landmarks outside ``track`` are ignored (Lemma 5):
        the run costs only the tracked ones. Returns the reading where the run ended
        (restricted to ``track``)."""
        stop = _as_stop(until)
        if track is not None and not isinstance(track, tuple | list):
            track = list(track)
        if isinstance(stop, Equidistant):
            seen = self._index if track is None else track
            missing = [lab for lab in stop.labels if lab not in seen]
            if missing:
                raise MotionError(
                    f"stop condition names untracked or unknown labels: {', '.join(missing)}"
                )
        return self._engine.run(policy, stop, self._track(track)).reading

    def toward(
        self, label: str, until: StopLike = None, *, track: Iterable[str] | None = None
    ) -> Reading:
        """TOWARD(label), until ``until`` holds or the robot arrives at the landmark."""
        self._check(label)
        return self.run(Constant(TOWARD(label)), until, track=track)

    def away(
        self, label: str, until: StopLike = None, *, track: Iterable[str] | None = None
    ) -> Reading:
        """AWAY(label), until ``until`` holds (an error if the reading stops changing)."""
        self._check(label)
        return self.run(Constant(AWAY(label)), until, track=track)

    def _check(self, label: str) -> None:
        if label not in self._index:
            raise MotionError(f"no landmark labelled {label!r}")

    @contextmanager
    def navigation(self, name: str | Callable[[], str]) -> Iterator[None]:
        """Mark a navigation (a strategy's unit of cost, e.g. reaching one circumcenter).
        ``name`` may be a function, asked at the end (for a motion whose goal the reading
        tells only on arrival)."""
        rec = self._engine.record
        rec.counters.navigations += 1
        start = len(rec.trajectory)
        yield
        label = name if isinstance(name, str) else name()
        rec.navigations.append((label, start, len(rec.trajectory) - 1))
