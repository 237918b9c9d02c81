"""Patrolling (Section IV-B, Algorithm 9): a set ``W`` whose hull keeps ``M`` inside.

To patrol a set ``M`` of landmarks, the robot circles the boundary of ``hull(W)`` for some
``W ⊇ M`` with no landmark of ``M`` on that boundary. Algorithm 9 starts from ``W = L`` and
greedily removes hull vertices while ``M`` stays off the hull. It needs the hull of many
subsets: :func:`patrol` reads them from the paper strategy's complete memory of C(n, 3)
circumcenter readings, without moving; :func:`patrol_walk` learns each by walking into the
hole that a removed hull vertex leaves (:func:`without`), a few navigations per test, after
the ``walk`` strategy. Both remove in the same order and return the same ``W``, but where a
subset has four landmarks on an empty circle (those on a circle around one removed): the
memory reads its hull from the side of each landmark (:meth:`Memory.hull`), the walk stops
with :class:`~distorder.robot.motion.DegenerateError`.

Examples
--------
>>> from distorder.world.landmarks import default_landmarks
>>> from distorder.world import World
>>> from distorder.robot.strategies import learn
>>> robot = World(default_landmarks()).robot(keep_trajectory=False)
>>> W, cycle = patrol_walk(robot, learn(robot, "walk"), ["K"])
>>> W == patrol(learn(World(default_landmarks()).robot(), "paper").memory, ["K"])
True
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TypeVar

from .. import ContradictionError, DegenerateError, MotionError, Robot
from .navigate import Navigator
from .result import (
    LearnResult,
    Memory,
    Triangle,
    edge,
    hull_from_triangles,
    not_a_string,
    triple,
)
from .walk import WalkState, first_triangle, walk

__all__ = ["patrol", "patrol_walk", "protected", "remove_greedily", "without"]


def patrol(memory: Memory, protect: Iterable[str]) -> list[str]:
    """Algorithm 9: a minimal set ``W ⊇ M`` with ``M ∩ ∂hull(W) = ∅``, by greedy removal.

    Starting from ``W = L``, repeatedly remove a hull vertex ``l`` of ``W`` (not in ``M``)
    such that ``M`` still avoids ``∂hull(W \\ {l})``; stop when none can be removed, and
    drop the landmarks of ``W`` that are neither in ``M`` nor on its hull (they never
    affect it). The robot patrols ``M`` by going around ``∂hull(W)``. Hulls
    of subsets come from the robot's memory of circumcenter readings (Section IV-A), so no
    motion is needed. The result is *minimal* (no single landmark can be removed), not
    necessarily *minimum*: the paper leaves open whether the smallest ``W`` can be found
    efficiently.

    Raises
    ------
    ValueError
        If ``M`` is empty, names unknown labels, or touches the hull of all landmarks.
    ContradictionError
        If the remembered triangles of a subset do not tile a disk (inexact readings).

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> from distorder.robot.strategies import learn
    >>> memory = learn(World(default_landmarks()).robot(), "paper").memory
    >>> patrol(memory, ["K"])  # K is inside triangle EHI
    ['E', 'H', 'I', 'K']
    """
    if not memory.complete:
        raise ValueError(
            "patrol needs the reading at every triple's circumcenter (the paper strategy); "
            "this memory is partial"
        )
    W = frozenset(memory.labels)
    hull = _hull(memory, W)
    M = protected(protect, memory.labels, hull)

    def shrink(W: frozenset[str], lab: str) -> tuple[frozenset[str], list[str]] | None:
        rest = W - {lab}
        return None if len(rest) < 3 else (rest, _hull(memory, rest))

    # landmarks neither protected nor on the final hull do not shape the patrol route;
    # dropping them makes W minimal under inclusion, not only under hull-vertex removal
    return sorted(M.union(remove_greedily(M, W, hull, shrink)))


def _hull(memory: Memory, subset: frozenset[str]) -> list[str]:
    """The hull of ``subset`` read from ``memory``; a :class:`ContradictionError` where the
    remembered triangles do not tile a disk, which only inexact readings (the polling
    engine's) make happen (it was a ``ValueError`` from deep inside, a traceback on the
    command line), as :func:`patrol_walk` says of the triangles it walks."""
    try:
        return memory.hull(subset)
    except ValueError:
        raise ContradictionError(
            f"the triangles remembered for {len(subset)} of the landmarks do not tile a disk "
            "(inexact readings, as the polling engine's, misled the robot)"
        ) from None


def protected(protect: Iterable[str], labels: Iterable[str], hull: Iterable[str]) -> set[str]:
    """Algorithm 9's input ``M``, checked: not empty, known labels, none on the hull of all.

    Raises
    ------
    ValueError
        Naming what is wrong.
    TypeError
        If ``protect`` is a string (its characters would be the labels).

    Examples
    --------
    >>> protected(["K"], "ABCK", ["A", "B", "C"])
    {'K'}
    >>> protected(["A"], "ABCK", ["A", "B", "C"])
    Traceback (most recent call last):
    ...
    ValueError: landmark A lies on the convex hull of all landmarks; it cannot be patrolled around
    """
    not_a_string(protect, "protect")  # set("l12") would protect "l", "1" and "2"
    M = set(protect)
    if not M:
        raise ValueError("patrol needs at least one landmark to protect")
    unknown = M.difference(labels)
    if unknown:
        raise ValueError(f"unknown landmarks to protect: {', '.join(sorted(unknown))}")
    touching = M.intersection(hull)
    if touching:
        one = len(touching) == 1
        raise ValueError(
            f"landmark{'' if one else 's'} {', '.join(sorted(touching))} "
            f"{'lies' if one else 'lie'} on the convex hull of all landmarks; "
            f"{'it' if one else 'they'} cannot be patrolled around"
        )
    return M


S = TypeVar("S")


def remove_greedily(
    M: set[str],
    state: S,
    hull: list[str],
    shrink: Callable[[S, str], tuple[S, list[str]] | None],
) -> list[str]:
    """Algorithm 9's loop: while some hull vertex ``l`` (not in ``M``) can go with ``M``
    still off the hull, remove the first such (in label order); return the final hull.
    ``shrink(state, l)`` gives the state and the hull without ``l`` (None: too few would
    be left); ``state`` is what the caller needs for it (the set ``W``, or its triangles).

    Examples
    --------
    >>> def shrink(W, lab):  # hulls of points on a line, for the example: the two ends
    ...     rest = sorted(set(W) - {lab})
    ...     return None if len(rest) < 2 else (rest, [rest[0], rest[-1]])
    >>> remove_greedily({"c"}, list("abcde"), ["a", "e"], shrink)
    ['b', 'd']
    """
    removed = True
    while removed:
        removed = False
        for lab in sorted(set(hull) - M):
            smaller = shrink(state, lab)
            if smaller is not None and not M.intersection(smaller[1]):
                state, hull = smaller
                removed = True
                break
    return hull


def without(nav: Navigator, triangles: set[Triangle], hull: list[str], gone: str) -> set[Triangle]:
    """The Delaunay triangulation of the landmarks of ``triangles`` less the hull vertex
    ``gone``, by walking into the hole it leaves.

    Removing a landmark leaves every Delaunay triangle not at it Delaunay (its circle stays
    empty), and every hull edge not at it a hull edge; the triangles at ``gone`` leave a
    hole bounded by its neighbours, which the walk fills from the edges facing it, seeing
    only the remaining landmarks (:meth:`Navigator.restricted`). Corners of the old hull
    away from ``gone`` keep their angles, so Fact 10 tests only the new ones.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> from distorder.world.verify import true_triangles
    >>> from distorder.robot.strategies import learn
    >>> L = default_landmarks()
    >>> robot = World(L).robot()
    >>> res = learn(robot, "walk")
    >>> got = without(Navigator(robot, memory=res.memory), set(res.triangles), res.hull, "C")
    >>> sorted(got) == true_triangles(L.subset([x for x in L.labels if x != "C"]))
    True
    """
    rest = {v for t in triangles for v in t} - {gone}
    view = nav.restricted(rest)
    plan = WalkState(midpoints=False)  # filling a hole, candidates near its centers are best
    for t in sorted(triangles):  # a set's order changes with the hash seed: sorted, a run
        if gone not in t:  # is the same in every process
            plan.add(t)
    facing = {edge(*(set(t) - {gone})) for t in triangles if gone in t}
    pending = [
        (a, b, on[0]) for (a, b), on in plan.third.items() if len(on) == 1 and (a, b) in facing
    ]
    m = len(hull)
    corners = frozenset(
        triple(hull[i - 1], hull[i], hull[(i + 1) % m])
        for i in range(m)
        if gone not in (hull[i - 1], hull[i], hull[(i + 1) % m])
    )
    if not plan.triangles:  # every triangle was at ``gone``: start afresh
        pending = plan.add(first_triangle(view))
    return walk(view, plan, pending, corners)


def patrol_walk(
    robot: Robot, result: LearnResult, protect: Iterable[str]
) -> tuple[list[str], list[str]]:
    """Algorithm 9 on a walk's result: a minimal set ``W ⊇ M`` with ``M ∩ ∂hull(W) = ∅``,
    and the patrol cycle ``∂hull(W)``.

    The greedy removal of :func:`patrol`, in the same order, so
    the same ``W``; where the paper reads the hull of each subset from the complete memory
    of C(n, 3) readings, the robot learns the triangulation of ``W`` less a hull vertex by
    walking into the hole it leaves (:func:`without`), a few navigations per test.
    ``robot`` is the robot that made ``result`` (its memory is reused, its counters grow).
    See the module docstring for an example.

    Raises
    ------
    ValueError
        If ``M`` is empty, names unknown labels, or touches the hull of all landmarks.
    DegenerateError
        If a subset it walks has four landmarks or more on one circle with none inside
        (the robot reads the tie at the circle's center; :meth:`Memory.tied`).
    MotionError
        If the triangles learned around a hole do not tile a disk or leave a landmark out,
        which only inexact readings (the polling engine's) can make happen.
    """
    M = protected(protect, result.labels, result.hull)
    nav = Navigator(robot, memory=result.memory)
    State = tuple[set[Triangle], list[str]]

    def degenerate(lab: str, found: Iterable[Triangle], left: set[str]) -> None:
        """A DegenerateError if a landmark of ``left`` lies on the circle of a triangle
        ``found`` (remembered) that is Delaunay for ``left``: four on an empty circle."""
        tied = nav.memory.tied(found, left)
        if tied:
            raise DegenerateError(
                f"without {lab}, landmarks {', '.join(tied)} lie on one circle with none "
                "inside: walking cannot settle the hull of that subset"
            )

    def shrink(state: State, lab: str) -> tuple[State, list[str]] | None:
        triangles, hull = state
        left = {v for t in triangles for v in t} - {lab}
        if len(left) < 3:  # two would remain
            return None
        try:
            rest = without(nav, triangles, hull, lab)
        except ContradictionError:  # a walk on four on an empty circle can contradict itself
            degenerate(lab, nav.memory.triangulation(left), left)
            raise  # (none there: the readings did)
        # a landmark of ``left`` on a new triangle's circle, not only a vertex of the new
        # triangles: one on the circle can be left out of all of them (of degree two on the
        # hull, its only triangle at ``lab``), the hole closed by a triangle on that circle
        degenerate(lab, rest - triangles, left)
        lost = left.difference(*rest)
        if lost:  # exact readings place every landmark where no four are on an empty circle
            raise MotionError(
                f"the triangles learned without {lab} leave out {', '.join(sorted(lost))} "
                "(inexact readings, as the polling engine's, misled the robot)"
            )
        try:
            h = hull_from_triangles(rest)
        except ValueError:  # exact readings always tile a disk: inexact ones misled the robot
            raise MotionError(
                f"the triangles learned without {lab} do not tile a disk (inexact readings, "
                "as the polling engine's, misled the robot)"
            ) from None
        return (rest, h), h

    hull = remove_greedily(M, (set(result.triangles), list(result.hull)), result.hull, shrink)
    return sorted(M.union(hull)), hull
