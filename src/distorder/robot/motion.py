"""The motion vocabulary a strategy speaks: primitives, policies, stop conditions, errors.

Section II-A of the paper gives the robot two primitives, ``TOWARD(l)`` and ``AWAY(l)``; a
strategy combines them into feedback policies (reading -> primitive) that run until a stop
condition on the reading holds. Nothing here refers to a coordinate: these are the words a
strategy uses to tell its robot what to do, and the world's engines carry them out.

Examples
--------
>>> TOWARD("a"), str(AWAY("b"))
(Primitive(kind='toward', label='a'), 'AWAY(b)')
>>> from distorder.robot.sensor import Reading
>>> Equidistant("a", "b")(Reading(("a", "b", "c"), {1}))
True
>>> Constant(TOWARD("c"))(Reading(("a", "b", "c")))
Primitive(kind='toward', label='c')
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

from .sensor import Reading

__all__ = [
    "AWAY",
    "TOWARD",
    "BudgetError",
    "ContradictionError",
    "DegenerateError",
    "Constant",
    "Equidistant",
    "EscapeError",
    "Joins",
    "Motion",
    "MotionError",
    "Never",
    "Policy",
    "Primitive",
    "Rest",
    "Slide",
    "Stop",
    "StuckError",
    "UntrackedError",
    "When",
    "untracked_target",
]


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

Policy = Callable[[Reading], Primitive]
"""A strategy's feedback law: the primitive to execute, given the (strict) reading.

The robot changes behaviour only when its reading changes (Section II-B), so a policy is a
function of the reading alone. Engines call it on strict readings only: on a bisector they
evaluate it on the readings of the adjacent preimages (Proposition 1)."""


class Constant:
    """The policy that always returns one primitive: what ``TOWARD(l)`` and ``AWAY(l)``
    alone are. Engines recognise it and skip Proposition 1's case analysis, since the same
    primitive on every side is the only consistent option and no slide exists."""

    __slots__ = ("primitive",)

    def __init__(self, primitive: Primitive) -> None:
        self.primitive = primitive

    def __call__(self, reading: Reading) -> Primitive:
        return self.primitive

    def __repr__(self) -> str:
        return f"Constant({self.primitive})"


class MotionError(RuntimeError):
    """A run cannot go on; the message says why."""


def untracked_target(prim: Primitive) -> MotionError:
    """The error of a primitive whose landmark the run does not track: the robot moves
    toward or away from a landmark it senses (TOWARD(l) ends on arrival at ``l``, which an
    untracked ``l`` would not tell it), and its sensor events are those of what it tracks.

    Examples
    --------
    >>> untracked_target(TOWARD("l9"))
    UntrackedError('TOWARD(l9) moves by l9, which the run does not track: track it')
    """
    return UntrackedError(f"{prim} moves by {prim.label}, which the run does not track: track it")


class UntrackedError(MotionError):
    """A primitive moves by a landmark its run does not track (:func:`untracked_target`): a
    strategy's mistake, which no reading explains (a noisy run's guard does not take it
    for noise)."""


class StuckError(MotionError):
    """The direction field is undefined or contradictory where the robot is (Proposition 1)."""


class EscapeError(MotionError):
    """The robot would move forever without its reading changing (AWAY into empty space)."""


class BudgetError(MotionError):
    """A run exceeded its budget of sensor events or path length."""


class DegenerateError(MotionError):
    """What the robot read shows four or more landmarks on one circle with none inside (a
    tie at its center), among a subset a strategy works on: that subset's Delaunay
    triangulation is not unique, and a strategy that walks it cannot go on. (Landmarks in
    general position can have such subsets: four on a circle around one left out.)"""


class ContradictionError(MotionError):
    """What the robot has read contradicts itself, so a strategy cannot go on: it would
    repeat a test whose answer it already has. Only where stops or readings are not exact
    (the polling engine, a noisy sensor); with exact ones it is a bug."""


class Stop:
    """A stop condition, checked at every change of reading.

    Called with the reading (restricted to the tracked labels) at every event point and on
    every segment. Subclasses tell the polling engine how to decide them from samples.
    ``rest``: the run also ends, without error, where the robot comes to rest (see
    :class:`Rest`); otherwise coming to rest is a :class:`StuckError`.
    """

    rest: bool = False

    def __call__(self, reading: Reading) -> bool:
        raise NotImplementedError


class Equidistant(Stop):
    """Stop when all ``labels`` are equidistant: a midpoint for two labels, a circumcenter
    for three. Exact engine: the robot stops exactly there. Polling engine, which never
    samples the point itself: for two labels, when their order has switched since the run
    began; for three, when the orders of the three seen within the last few polls could
    only be seen together near their circumcenter (the robot cycles or chatters around it,
    within O(δ))."""

    def __init__(self, *labels: str, rest: bool = False) -> None:
        distinct = tuple(dict.fromkeys(labels))  # a label repeated adds no condition
        if len(distinct) < 2:  # Equidistant("a", "a") held everywhere: no stop at all
            raise ValueError(f"Equidistant needs at least two distinct labels, got {labels!r}")
        self.labels: tuple[str, ...] = distinct
        self.rest = rest

    def __call__(self, reading: Reading) -> bool:
        return reading.equidistant(*self.labels)

    def __repr__(self) -> str:
        return f"Equidistant({', '.join(self.labels)}{', rest=True' if self.rest else ''})"


class Joins(Stop):
    """Stop where one of ``labels`` becomes as near as ``a``: it joins (or leaves) the circle
    about the robot through ``a``. The labels are *watched*, not tracked: the policy never
    sees them, and each costs the run only its ties with ``a`` (one comparison a segment,
    not an event at every swap among them), so a slide along a bisector can watch a dozen
    candidates at the cost of two tracked landmarks. After the run, :attr:`joined` names
    the one tied with ``a`` where it stopped (None if it ended otherwise: at rest, also
    where a tie comes at the point of rest, or a TOWARD arrived). The polling engine tracks
    them (its policies see them too) and stops once one has crossed ``a``.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 5), (1, -1)]))
    >>> robot = world.robot("l3")
    >>> def farther(r):  # TOWARD the farther of l1 and l2, then down their bisector
    ...     return TOWARD("l2") if r.closer("l1", "l2") else TOWARD("l1")
    >>> stop = Joins("l1", "l4", rest=True)
    >>> print(robot.run(farther, stop, track=("l1", "l2")), stop.joined)
    l1 = l2 l4
    >>> world.position(robot)  # the centre of circle(l1 l2 l4), above their midpoint
    (Fraction(2, 1), Fraction(1, 1))
    """

    def __init__(self, a: str, *labels: str, rest: bool = False) -> None:
        self.a = a
        self.labels: tuple[str, ...] = tuple(x for x in dict.fromkeys(labels) if x != a)
        self.rest = rest
        self.joined: str | None = None

    def __call__(self, reading: Reading) -> bool:
        return any(x in reading and reading.equidistant(x, self.a) for x in self.labels)

    def __repr__(self) -> str:
        return f"Joins({self.a}; {', '.join(self.labels)}{'; rest' if self.rest else ''})"


class Rest(Stop):
    """Stop where the robot comes to rest: a slide along the bisector of ``a`` and ``b``
    whose two directions, ``TOWARD(a)`` and ``TOWARD(b)``, cancel at their midpoint
    (Proposition 1, case 1, the projection of their sum vanishing).

    The robot feels that it has stopped moving, as the paper's Algorithm 3 stops "when the
    robot fails to move any significant distance over an extended period of time"; it
    learns no distance. Exact engine: the run ends exactly at the midpoint (a rational
    point), and a rest anywhere else stays a :class:`StuckError`. Polling engine: once the
    robot's net displacement over its last :attr:`~distorder.world.engine.polling.
    PollingEngine.REST` polls is at most two steps (it zig-zags in place).

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    >>> robot = world.robot("l3")
    >>> def farther(r):  # TOWARD the farther of l1 and l2: slides to their midpoint
    ...     return TOWARD("l2") if r.closer("l1", "l2") else TOWARD("l1")
    >>> print(robot.run(farther, Rest(), track=("l1", "l2", "l3")))
    l1 = l2 < l3
    >>> world.position(robot)
    (Fraction(2, 1), Fraction(0, 1))
    """

    rest = True

    def __call__(self, reading: Reading) -> bool:
        return False

    def __repr__(self) -> str:
        return "Rest()"


class When(Stop):
    """Stop when ``predicate(reading)`` is true (or, with ``rest``, at rest: :class:`Rest`)."""

    def __init__(
        self, predicate: Callable[[Reading], bool], name: str = "", rest: bool = False
    ) -> None:
        self.predicate = predicate
        self.name = name or getattr(predicate, "__name__", "predicate")
        self.rest = rest

    def __call__(self, reading: Reading) -> bool:
        return bool(self.predicate(reading))

    def __repr__(self) -> str:
        return f"When({self.name})"


class Never(Stop):
    """Never stop (the run ends when its primitive terminates)."""

    def __call__(self, reading: Reading) -> bool:
        return False

    def __repr__(self) -> str:
        return "Never()"
