"""The motion strategies of Katsev & LaValle (2011), Sections III and IV.

Each function drives a :class:`~distorder.robot.Robot` with labels, readings and the
primitives TOWARD/AWAY only. Navigations (reaching one circumcenter, Algorithm 5) are
counted on the robot; the trajectory and the path length stay on the world side. A
triangle with a repeated vertex is a ``ValueError`` before any motion.
Algorithm 9 (patrolling) is in :mod:`distorder.robot.strategies.patrol`.

Examples
--------
>>> from distorder.world.landmarks import default_landmarks
>>> from distorder.world import World
>>> robot = World(default_landmarks()).robot()
>>> angle_type(robot, "A", "B", "E")
'obtuse'
>>> is_delaunay(robot, "D", "E", "K")
True
"""

from __future__ import annotations

from collections.abc import Iterable
from itertools import combinations

from .. import AWAY, TOWARD, Equidistant, Primitive, Robot
from ..sensor import Reading
from .result import LearnResult, Memory, Progress, Triangle, hull_from_triangles

__all__ = [
    "ACUTE",
    "OBTUSE",
    "RIGHT",
    "angle_type",
    "circumcenter",
    "circumcenter_acute",
    "circumcenter_obtuse",
    "circumcenter_right",
    "convex_hull",
    "is_delaunay",
    "learn_paper",
    "obtuse_from_midpoint",
    "triangle_is_delaunay",
    "type_at_midpoint",
]

ACUTE, RIGHT, OBTUSE = "acute", "right", "obtuse"


def _distinct(A: str, B: str, C: str) -> tuple[str, str, str]:
    """``(A, B, C)``, or a ValueError if a vertex repeats: such a "triangle" has no angle
    and no circumcenter, and the motions below would answer anyway (a midpoint read as a
    right angle, a pair's midpoint as its circumcenter, a Delaunay triangle).

    Examples
    --------
    >>> _distinct("a", "b", "a")
    Traceback (most recent call last):
    ...
    ValueError: a triangle needs three distinct landmarks, got a, b, a
    """
    if len({A, B, C}) < 3:
        raise ValueError(f"a triangle needs three distinct landmarks, got {A}, {B}, {C}")
    return A, B, C


def angle_type(robot: Robot, A: str, B: str, C: str) -> str:
    """Algorithm 1: the type of the angle ∠ABC, by visiting the midpoint of AC.

    The robot executes TOWARD(A), then TOWARD(C) until A and C switch places; it stops at
    the midpoint ``M`` of AC (Lemma 1). ``B`` is outside the circle on diameter AC (the
    angle is acute) iff it is the most distant of the three at ``M``, inside (obtuse) iff it
    is the closest, and on it (right) iff all three are equidistant.

    Parameters
    ----------
    robot
        The robot; it ends at the midpoint of AC.
    A, B, C
        Labels of the angle's end, vertex and other end.

    Returns
    -------
    str
        ``"acute"``, ``"right"`` or ``"obtuse"``.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> L = Landmarks.from_points([(0, 0), (6, 0), (2, 1)])
    >>> robot = World(L).robot()
    >>> angle_type(robot, "l1", "l3", "l2"), angle_type(robot, "l3", "l1", "l2")
    ('obtuse', 'acute')
    """
    track = _distinct(A, B, C)
    robot.toward(A, track=track)
    r = robot.toward(C, until=Equidistant(A, C), track=track)
    return type_at_midpoint(r, A, B, C)


def type_at_midpoint(r: Reading, X: str, Y: str, Z: str) -> str:
    """The type of ∠XYZ from the reading ``r`` at the midpoint of XZ (Lemma 1).

    ``Y`` is inside the circle on diameter XZ (obtuse) iff it is closer than ``X`` and ``Z``
    there, on it (right) iff the three are tied, outside (acute) iff it is farther.

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> type_at_midpoint(Reading(("b", "a", "c"), {2}), "a", "b", "c")
    'obtuse'
    >>> type_at_midpoint(Reading(("a", "c", "b"), {1}), "a", "b", "c")
    'acute'
    """
    if r.equidistant(X, Y, Z):
        return RIGHT
    if r.closer(Y, X) and r.closer(Y, Z):
        return OBTUSE
    if r.closer(X, Y) and r.closer(Z, Y):
        return ACUTE
    # the polling engine stops just past the midpoint, where X and Z are no longer tied and
    # Y may fall between them only for an angle within O(delta) of a right angle
    return RIGHT


def circumcenter_right(robot: Robot, A: str, B: str, C: str) -> Reading:
    """Algorithm 2 (Lemma 2): for ∠ABC = π/2 the circumcenter is the midpoint of AC.

    TOWARD(A), then TOWARD(C) until A and C are equidistant: the robot stops at the midpoint
    of AC (Lemma 1), which for a right angle at B is the circumcenter of ABC.

    Returns
    -------
    Reading
        The reading of A, B, C where the robot stops (all three tied).

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (0, 3)], labels="BAC"))
    >>> robot = world.robot()
    >>> circumcenter_right(robot, "A", "B", "C")
    Reading(['B', 'A', 'C'], ties=[1, 2])
    >>> world.position(robot)
    (Fraction(2, 1), Fraction(3, 2))
    """
    track = _distinct(A, B, C)
    robot.toward(A, track=track)
    return robot.toward(C, until=Equidistant(A, C), track=track)


def circumcenter_acute(robot: Robot, A: str, B: str, C: str) -> Reading:
    """Algorithm 3 (Lemma 3): TOWARD(LAST_ABC(r)) until A, B, C are equidistant.

    The robot descends ``f(r) = d(r, LAST(r))``; on a bisector of the two most distant
    landmarks both sides point outward, so (Proposition 1) it slides along it, and it stops
    exactly at the circumcenter, the only local minimum of ``f`` for an acute triangle.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    >>> robot = world.robot()
    >>> circumcenter_acute(robot, "l1", "l2", "l3").equidistant("l1", "l2", "l3")
    True
    >>> world.position(robot)
    (Fraction(2, 1), Fraction(1, 1))
    """
    abc = _distinct(A, B, C)

    def policy(r: Reading) -> Primitive:
        return TOWARD(r.last_of(abc))

    return robot.run(policy, Equidistant(A, B, C), track=abc)


def circumcenter_obtuse(robot: Robot, A: str, B: str, C: str) -> Reading:
    """Algorithm 4 (Lemma 4), ∠ABC > π/2: from the midpoint of AC, TOWARD(LAST_ABC(r))
    unless B is the closest landmark, else AWAY(B), until A, B, C are equidistant.

    Starting at the midpoint of AC puts the robot where the strategy always terminates;
    Proposition 1 decides the direction on the bisectors where B becomes or stops being
    the closest (Fig. 5).

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> world = World(Landmarks.from_points([(0, 0), (6, 0), (2, 1)]))
    >>> robot = world.robot()
    >>> circumcenter_obtuse(robot, "l1", "l3", "l2").equidistant("l1", "l2", "l3")
    True
    >>> world.position(robot)
    (Fraction(3, 1), Fraction(-7, 2))
    """
    abc = _distinct(A, B, C)
    robot.toward(A, track=abc)
    robot.toward(C, until=Equidistant(A, C), track=abc)
    return obtuse_from_midpoint(robot, A, B, C)


def obtuse_from_midpoint(robot: Robot, A: str, B: str, C: str) -> Reading:
    """Algorithm 4 (Lemma 4) after its first step: the robot is at the midpoint of AC.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> robot = World(Landmarks.from_points([(0, 0), (6, 0), (2, 1)])).robot()
    >>> robot.toward("l2", until=Equidistant("l1", "l2")).order  # the midpoint of l1 l2
    ('l3', 'l1', 'l2')
    >>> print(obtuse_from_midpoint(robot, "l1", "l3", "l2"))
    l1 = l2 = l3
    """
    abc = _distinct(A, B, C)

    def policy(r: Reading) -> Primitive:
        if r.closer(B, A) and r.closer(B, C):
            return AWAY(B)
        return TOWARD(r.last_of(abc))

    return robot.run(policy, Equidistant(A, B, C), track=abc)


def circumcenter(robot: Robot, A: str, B: str, C: str) -> Reading:
    """Algorithm 5 (Theorem 1): reach the circumcenter of any triangle ABC.

    Runs Algorithm 1 at the vertices, as in the pseudocode of Fig. 6: for each vertex Y
    with the other two X, Z, visit the midpoint of XZ; if Y is not farther than X there,
    the angle at Y is obtuse (Y closer) or right (Y tied) and the robot is already at the
    midpoint where Algorithm 4, resp. 2, begins. If every angle is acute, Algorithm 3 runs
    from the last midpoint. Counts as one navigation; the landmarks other than A, B, C are
    ignored throughout (Lemma 5).

    Returns
    -------
    Reading
        The reading of A, B, C where the robot stops: all three tied.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> world = World(Landmarks.from_points([(0, 0), (6, 0), (2, 1), (9, 9)]))
    >>> robot = world.robot()
    >>> print(circumcenter(robot, "l1", "l2", "l3"))
    l1 = l2 = l3
    >>> world.position(robot), robot.counters.navigations
    ((Fraction(3, 1), Fraction(-7, 2)), 1)
    """
    abc = _distinct(A, B, C)
    with robot.navigation(f"{A},{B},{C}"):
        for X, Y, Z in ((B, A, C), (A, B, C), (A, C, B)):
            robot.toward(X, track=abc)
            r = robot.toward(Z, until=Equidistant(X, Z), track=abc)
            kind = type_at_midpoint(r, X, Y, Z)
            if kind == OBTUSE:
                return obtuse_from_midpoint(robot, X, Y, Z)
            if kind == RIGHT:
                return r
        return circumcenter_acute(robot, A, B, C)


def triangle_is_delaunay(reading: Reading, triple: Iterable[str]) -> bool:
    """Lemma 5: at the circumcenter of a triple, the triple is Delaunay iff its three
    labels come first in the full reading (no landmark inside the circle).

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> triangle_is_delaunay(Reading(("a", "b", "c", "d"), {1, 2}), ("c", "b", "a"))
    True
    >>> triangle_is_delaunay(Reading(("d", "a", "b", "c"), {2, 3}), ("a", "b", "c"))
    False
    """
    t = set(triple)
    head = reading.head(len(t) + 1)
    return set(head[: len(t)]) == t and (
        len(head) == len(t) or not reading.equidistant(head[len(t) - 1], head[len(t)])
    )


def is_delaunay(robot: Robot, A: str, B: str, C: str, memory: Memory | None = None) -> bool:
    """Algorithm 6 (Fig. 6, Lemma 5): the Delaunay test of triangle ABC.

    Navigates to the circumcenter ignoring all other landmarks (Algorithm 5), then takes
    the one full reading there. If ``memory`` is given the reading is kept in it
    (Section IV-A).

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> L = Landmarks.from_points([(0, 0), (5, 0), (1, 4), (6, 6)])
    >>> robot = World(L).robot()
    >>> [is_delaunay(robot, "l1", b, c) for b, c in (("l2", "l3"), ("l2", "l4"), ("l3", "l4"))]
    [True, False, False]
    """
    circumcenter(robot, A, B, C)
    r = robot.sense()
    if memory is not None:
        memory.remember((A, B, C), r)
    return triangle_is_delaunay(r, (A, B, C))


def learn_paper(robot: Robot, *, progress: Progress | None = None) -> LearnResult:
    """Algorithm 7: the Delaunay triangulation from the Delaunay test of every triple.

    Costs exactly C(n, 3) navigations. The robot remembers the full reading at every
    circumcenter (Section IV-A), so the triangulation of any subset can be computed later
    without moving (:meth:`Memory.triangulation`).

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> res = learn_paper(World(default_landmarks()).robot())
    >>> len(res.triangles), res.counters["navigations"], res.hull
    (15, 220, ['A', 'B', 'C', 'F', 'L', 'J', 'G'])
    >>> res.memory.triangulation(["A", "B", "C", "D"])  # any subset, without moving
    [('A', 'B', 'D'), ('B', 'C', 'D')]
    """
    if len(robot.labels) < 3:  # (as the walk: no triple to test, no triangulation)
        raise ValueError("need at least 3 landmarks")
    labels = sorted(robot.labels)
    memory = Memory(labels)
    triangles: list[Triangle] = []
    tick = None if progress is None else progress.update
    for A, B, C in combinations(labels, 3):
        if is_delaunay(robot, A, B, C, memory):
            triangles.append((A, B, C))
        if tick is not None:
            tick(1)
    return LearnResult.build("paper", labels, triangles, robot, memory)


def convex_hull(triangles: Iterable[Triangle]) -> list[str]:
    """Algorithm 8 (Fig. 7): the convex hull as a cyclic order of labels.

    The hull boundary is formed by the edges that belong to exactly one triangle; they are
    chained into a cycle. ``O(n)`` with hashing (the paper's balanced trees give
    ``O(n log n)``). The sensor cannot tell a set from its mirror image, so the cycle's
    direction is fixed by convention: it starts at the smallest label and continues to the
    smaller of its two neighbours.

    Examples
    --------
    >>> convex_hull([("a", "b", "c"), ("b", "c", "d")])
    ['a', 'b', 'd', 'c']
    """
    return hull_from_triangles(triangles)
