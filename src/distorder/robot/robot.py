"""The robot: the wall between strategies and the world.

A strategy holds a :class:`Robot` and nothing else. It may read the landmark labels, take
readings with :meth:`Robot.sense`, execute the primitives TOWARD(l) and AWAY(l) (alone or
through a feedback policy) and read the :class:`Counters` of what it has done: navigations,
primitives, sensor events, slides and runs. It never sees a coordinate, a distance, a path
length (the paper's robot has no odometry) or the ground truth: the robot's position, its
trajectory and the length of its path live on the world side
(:meth:`distorder.world.World.record`), and are attached to a result only after the
strategy has returned (:func:`distorder.learn`).

Examples
--------
>>> from distorder.world import Landmarks, World
>>> robot = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])).robot(start=(1.0, 1.0))
>>> robot.toward("l2", until=Equidistant("l1", "l2")).order   # stops on the bisector of l1, l2
('l1', 'l2', 'l3')
>>> robot.sense().equidistant("l1", "l2")
True
>>> robot.counters.primitives, robot.counters.sensor_events
(1, 2)
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from contextlib import AbstractContextManager
from dataclasses import dataclass
from types import TracebackType
from typing import NoReturn, Protocol, SupportsIndex

from .motion import (
    AWAY,
    TOWARD,
    Constant,
    Equidistant,
    Joins,
    MotionError,
    Never,
    Policy,
    Primitive,
    Stop,
    When,
)
from .sensor import Reading

__all__ = ["Body", "Counters", "Robot"]

StopLike = Stop | Callable[[Reading], bool] | None


@dataclass(frozen=True, slots=True)
class Counters:
    """What a strategy has done, counted (the costs the paper and its successors compare).

    Counts only: no path length, which the robot cannot measure (it lives on the world
    side, :meth:`distorder.world.World.path_length`). A snapshot, taken when
    :attr:`Robot.counters` is read: the running tally is the world's, and a strategy
    cannot change it.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> robot = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])).robot()
    >>> before = robot.counters
    >>> _ = robot.toward("l2")
    >>> before.primitives, robot.counters.primitives
    (0, 1)
    >>> before.primitives = 0
    Traceback (most recent call last):
    ...
    dataclasses.FrozenInstanceError: cannot assign to field 'primitives'
    """

    navigations: int = 0
    primitives: int = 0
    sensor_events: int = 0
    slides: int = 0
    runs: int = 0
    glances: int = 0

    def as_dict(self) -> dict[str, int]:
        """The counts by name."""
        return {
            "navigations": self.navigations,
            "primitives": self.primitives,
            "sensor_events": self.sensor_events,
            "slides": self.slides,
            "runs": self.runs,
            "glances": self.glances,
        }


class Body(Protocol):
    """What a robot needs of the world: an engine that senses and moves it.

    The world's engines (:mod:`distorder.world.engine`) implement it; the robot keeps its
    body private and hands a strategy nothing of it but labels, readings and counts.
    """

    labels: tuple[str, ...]

    def counts(self) -> Counters: ...

    def sense(self, track: Sequence[int] | None = None) -> Reading: ...

    def run(self, policy: Policy, stop: Stop, track: Sequence[int] | None) -> Reading: ...

    def glance(self, policy: Policy, track: Sequence[int] | None) -> Reading: ...

    def begin_navigation(self) -> None: ...  # counts it

    def end_navigation(self, name: str) -> None: ...


_NEVER = Never()


def _as_stop(until: StopLike) -> Stop:
    if until is None:
        return _NEVER
    if isinstance(until, Stop):
        return until
    return When(until)


def _uncopyable() -> TypeError:
    return TypeError(
        "a robot cannot be copied or pickled: it is one body in one world "
        "(ask the world for another robot)"
    )


class Robot:
    """A point robot with a distance-ordering sensor and the primitives TOWARD/AWAY
    (Section II of the paper). Worlds make robots (:meth:`distorder.world.World.robot`).

    Parameters
    ----------
    body
        What senses and moves it: one of the world's engines.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> robot = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])).robot()
    >>> robot.labels, robot.sense().first
    (('l1', 'l2', 'l3'), 'l1')
    >>> robot.toward("l3").first  # TOWARD terminates on arrival
    'l3'
    """

    __slots__ = ("_body", "_index", "_tracks", "_const", "__weakref__")

    # tracked label sequences whose indices are kept (a strategy tracks a few again and again)
    _TRACKS = 4096

    def __init__(self, body: Body) -> None:
        self._body = body
        self._index = {lab: i for i, lab in enumerate(body.labels)}
        self._tracks: dict[tuple[str, ...], tuple[int, ...]] = {}
        self._const: dict[tuple[str, str], Constant] = {}

    # One body in one world: a copy would move where the world does not see it, at no cost,
    # and a pickle would hold the world (positions, coordinates). Python's protocols for
    # both stop here; introspection (gc, frames, object.__getattribute__) is beyond any
    # wall Python can build.
    def __copy__(self) -> NoReturn:
        raise _uncopyable()

    def __deepcopy__(self, memo: object) -> NoReturn:
        raise _uncopyable()

    def __reduce__(self) -> NoReturn:
        raise _uncopyable()

    def __reduce_ex__(self, protocol: SupportsIndex) -> NoReturn:
        raise _uncopyable()

    def __getstate__(self) -> NoReturn:
        raise _uncopyable()

    @property
    def labels(self) -> tuple[str, ...]:
        """The landmark labels (in no meaningful order)."""
        return self._body.labels

    @property
    def counters(self) -> Counters:
        """Navigations, primitives, sensor events, slides, runs and glances so far (a
        snapshot)."""
        return self._body.counts()

    def _track(self, track: Iterable[str] | None) -> tuple[int, ...] | None:
        if track is None:
            return None
        key = track if type(track) is tuple else tuple(track)
        got = self._tracks.get(key)
        if got is None:
            try:
                got = tuple([self._index[lab] for lab in key])
            except KeyError as e:
                raise MotionError(f"cannot track unknown label {e.args[0]!r}") from None
            if len(key) <= 8:  # few labels, tracked again and again (Algorithms 1-5)
                if len(self._tracks) >= self._TRACKS:
                    self._tracks.clear()
                self._tracks[key] = got
        return got

    def sense(self, track: Iterable[str] | None = None) -> Reading:
        """The distance ordering at the robot's position (of ``track`` only, if given)."""
        return self._body.sense(self._track(track))

    def run(
        self, policy: Policy, until: StopLike = None, *, track: Iterable[str] | None = None
    ) -> Reading:
        """Follow ``policy`` (reading -> primitive) until ``until`` holds at a change of
        reading, or a TOWARD terminates. Landmarks outside ``track`` are ignored (Lemma 5):
        the run costs only the tracked ones. Returns the reading where the run ended
        (restricted to ``track``).

        Examples
        --------
        Algorithm 3 (Lemma 3): TOWARD the most distant of three until all are equidistant.

        >>> from distorder.world import Landmarks, World
        >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
        >>> robot = world.robot()
        >>> abc = ("l1", "l2", "l3")
        >>> print(robot.run(lambda r: TOWARD(r.last_of(abc)), Equidistant(*abc), track=abc))
        l1 = l2 = l3
        >>> world.position(robot)  # exactly the circumcenter
        (Fraction(2, 1), Fraction(1, 1))
        """
        return self._run(policy, until, track)

    def _run(self, policy: Policy, until: StopLike, track: Iterable[str] | None) -> Reading:
        """:meth:`run`, the one path of every run (a strategy runs many: few layers)."""
        stop = _NEVER if until is None else _as_stop(until)
        if track is not None and type(track) is not tuple:
            track = tuple(track)
        if isinstance(stop, Equidistant | Joins):
            seen = self._index if track is None else track
            named = stop.labels if isinstance(stop, Equidistant) else (stop.a,)
            missing = [lab for lab in named if lab not in seen]
            if isinstance(stop, Joins):
                missing += [lab for lab in stop.labels if lab not in self._index]
            if missing:
                raise MotionError(
                    f"stop condition names untracked or unknown labels: {', '.join(missing)}"
                )
        if track is None:
            return self._body.run(policy, stop, None)
        return self._body.run(policy, stop, self._tracks.get(track) or self._track(track))

    def glance(self, motion: Policy | Primitive, *, track: Iterable[str] | None = None) -> Reading:
        """The reading just after the robot begins ``motion`` (a primitive, or a policy
        as :meth:`run` follows it) where it stands; the robot does not move.

        The sensor reports the order all along a motion. Where tracked landmarks are tied,
        the order changes the moment the robot leaves the point, and until the next event
        it stays as it was then: the robot begins the motion, reads that order, and gives
        the motion up before anything else changes, back where it stood (the ties it left
        say where: this is the limit of a motion stopped at its first change of reading).
        It tells the sign in which the motion changes the distances of tied landmarks
        against each other (their directions, as seen from the point), never a distance,
        a coordinate or a path length. Where no tracked landmarks are tied, the reading is
        the one where the robot stands. A motion that does not start (TOWARD a landmark
        the robot stands on, a slide at rest) leaves the reading as it is. Counted as a
        glance (not as a run, a primitive or a slide: nothing moved), with no sensor event;
        no path.

        Examples
        --------
        At the center of the circle through three landmarks, all three are tied; a glance
        TOWARD the fourth orders them as seen from it (the seen-from order of
        :meth:`~distorder.robot.strategies.navigate.Navigator.seen_from`).

        >>> from distorder.world import Landmarks, World
        >>> world = World(Landmarks.from_points([(0, 0), (6, 0), (1, 4), (9, 9)]))
        >>> robot = world.robot()
        >>> abc = ("l1", "l2", "l3")
        >>> _ = robot.run(lambda r: TOWARD(r.last_of(abc)), Equidistant(*abc), track=abc)
        >>> print(robot.glance(TOWARD("l4"), track=(*abc, "l4")))  # from (9, 9): 89 < 90 < 162
        l3 < l2 < l1 < l4
        >>> world.position(robot), robot.counters.glances  # not moved
        ((Fraction(3, 1), Fraction(11, 8)), 1)
        """
        if isinstance(motion, Primitive):
            policy: Policy = self._constant(motion.kind, motion.label)
        else:
            policy = motion
        return self._body.glance(policy, self._track(track))

    def toward(
        self, label: str, until: StopLike = None, *, track: Iterable[str] | None = None
    ) -> Reading:
        """TOWARD(label), until ``until`` holds or the robot arrives at the landmark."""
        policy = self._const.get(("toward", label)) or self._constant("toward", label)
        return self._run(policy, until, track)

    def away(
        self, label: str, until: StopLike = None, *, track: Iterable[str] | None = None
    ) -> Reading:
        """AWAY(label), until ``until`` holds (an error if the reading stops changing)."""
        policy = self._const.get(("away", label)) or self._constant("away", label)
        return self._run(policy, until, track)

    def _constant(self, kind: str, label: str) -> Constant:
        """The policy of TOWARD(label) or AWAY(label) alone (one for each, kept)."""
        policy = self._const.get((kind, label))
        if policy is None:
            if label not in self._index:
                raise MotionError(f"no landmark labelled {label!r}")
            prim = TOWARD(label) if kind == "toward" else AWAY(label)
            policy = self._const[kind, label] = Constant(prim)
        return policy

    def navigation(self, name: str | Callable[[], str]) -> _Navigation:
        """Mark a navigation (a strategy's unit of cost, e.g. reaching one circumcenter).
        ``name`` may be a function, asked at the end (for a motion whose goal the reading
        tells only on arrival).

        Examples
        --------
        >>> from distorder.world import Landmarks, World
        >>> robot = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])).robot()
        >>> with robot.navigation("to l2"):
        ...     _ = robot.toward("l2")
        >>> robot.counters.navigations
        1
        """
        return _Navigation(self._body, name)


class _Navigation(AbstractContextManager[None]):
    """One navigation of a robot, as a context: counted and begun on entry, ended (and
    named) on a normal exit; a navigation an error interrupts is left open."""

    __slots__ = ("_body", "_name")

    def __init__(self, body: Body, name: str | Callable[[], str]) -> None:
        self._body, self._name = body, name

    def __enter__(self) -> None:
        self._body.begin_navigation()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc_type is None:
            name = self._name
            self._body.end_navigation(name if isinstance(name, str) else name())
