"""The smallest patrol set ``W`` (the paper's open question in Section V), from readings.

A set ``W ⊇ M`` lets the robot patrol ``M`` when no landmark of ``M`` lies on the boundary
of ``hull(W)`` (Section IV-B). Algorithm 9 finds a *minimal* such ``W`` greedily; this
module finds a *smallest* one, exactly, in ``O(n^3)`` side tests and time.

**Fact (smallest W as a shortest cycle).** Orient the plane and let ``G`` be the directed
graph on ``L \\ M`` with an edge ``p → q`` whenever every landmark of ``M`` lies strictly
to the left of the directed line ``pq``. Then the smallest valid ``W`` is ``M`` together
with the vertices of a shortest directed cycle of ``G``.

*Proof.* If ``W`` is valid, the vertices of ``∂hull(W)`` are not in ``M`` and, in
counter-clockwise order, each boundary edge ``p → q`` has all of ``hull(W) \\ pq`` — in
particular all of ``M``, which is off the boundary — strictly to its left: the hull
vertices are a directed cycle of ``G`` of length ``h ≤ |W \\ M|``. Conversely, let
``C`` be a directed cycle of ``G``. Every ``m ∈ M`` lies strictly left of every edge, so
going around ``C`` the direction from ``m`` to the moving point turns strictly
counter-clockwise: ``C`` winds around ``m`` a positive number of times. A point around
which a closed polygon winds is in the convex hull of its vertices, and not on the hull's
boundary: a supporting line through ``m`` would keep all vertices of ``C`` in a closed
half-plane, and the edges that lie on the line would have ``m`` on them, not strictly to
their left, while a polygon in a closed half-plane bounded by a line through ``m`` cannot
wind around ``m`` otherwise. So ``W = M ∪ V(C)`` is valid, with ``|W| = |M| + |C|``. ∎

**Side tests by the sensor.** The robot cannot tell an orientation (a landmark set and its
mirror image give the same readings), but it can tell whether two landmarks ``x, y`` lie
on the same side of the line through ``p, q``: from the readings at the centers of
circle(pqx) and circle(pqy), two circles of the pencil through ``p`` and ``q``
(:func:`~distorder.robot.strategies.result.pencil_same_side`, proved there): the same side
iff exactly one of ``x, y`` is inside the other's circle; where the four lie on one circle,
a fifth landmark ``z`` off it decides (``x, y`` on one side iff both or neither are on
``z``'s). Four on a circle are valid input (around a landmark inside it), so the Delaunay
triangulation of the four, which an earlier version read, need not be unique.

Declaring one Delaunay triangle counter-clockwise fixes an orientation; the sign of any
triple then follows by a chain of at most three same-side tests, each changing one vertex
(:meth:`Sides.orient`). The mirror image's answer is the same ``W``.

Examples
--------
>>> from distorder.world import World, default_landmarks
>>> from distorder.robot.strategies import learn
>>> robot = World(default_landmarks()).robot(keep_trajectory=False)
>>> res = learn(robot, "walk")
>>> W, cycle = smallest_patrol(robot, ["K"], memory=res.memory)
>>> "K" in W, len(W) == len(cycle) + 1
(True, True)
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Mapping, Sequence

from .. import ContradictionError, Robot
from .navigate import Navigator
from .patrol import protected
from .result import Memory, oriented, pencil_same_side

__all__ = ["Sides", "hops", "shortest_cycle", "smallest_patrol"]


class Sides:
    """Same-side and orientation tests from circumcenter readings (module docstring).

    Parameters
    ----------
    nav
        The navigator whose circumcenter readings (remembered or reached) decide the tests.
    reference
        A triple declared counter-clockwise.
    """

    def __init__(self, nav: Navigator, reference: Sequence[str]) -> None:
        self.nav = nav
        self.reference = tuple(reference)
        self.tests = 0  # same-side tests decided
        self._same: dict[tuple[frozenset[str], frozenset[str]], bool] = {}

    def same_side(self, p: str, q: str, x: str, y: str) -> bool:
        """True when ``x`` and ``y`` lie on the same side of the line through ``p`` and ``q``
        (module docstring): two circumcenter readings, or four where ``p, q, x, y`` are
        cocircular."""
        if x == y:
            return True
        key = (frozenset((p, q)), frozenset((x, y)))
        hit = self._same.get(key)
        if hit is None:
            self.tests += 1
            nav = self.nav
            hit = self._same[key] = pencil_same_side(
                x,
                y,
                lambda u, v: nav.circumcenter(p, q, u).closer(v, p),
                lambda u, v: nav.circumcenter(p, q, u).equidistant(v, p),
                nav.circumcenter(p, q, x),  # nearest first, p and q on the circle
            )
        return hit

    def orient(self, p: str, q: str, r: str) -> int:
        """The orientation of ``(p, q, r)``: ``+1`` if it turns like the reference triple,
        ``-1`` if the other way (a chain of same-side tests, one vertex changed at a time)."""
        cur = list(self.reference)
        sign = 1
        for i, e in enumerate((p, q, r)):
            if cur[i] == e:
                continue
            if e in cur:  # a transposition flips the orientation
                j = cur.index(e)
                cur[i], cur[j] = cur[j], cur[i]
                sign = -sign
                continue
            # (x, y, cur[i]) is the same permutation of cur as (x, y, e) is of the new
            # triple, so the sign changes exactly when e crosses the line xy
            x, y = (cur[k] for k in range(3) if k != i)
            if not self.same_side(x, y, cur[i], e):
                sign = -sign
            cur[i] = e
        return sign


def shortest_cycle(
    nodes: Iterable[str], succ: dict[str, list[str]], cost: Mapping[str, int] | None = None
) -> list[str] | None:
    """A shortest directed cycle (breadth-first search from every node, ``O(V (V + E))``),
    its vertices in order, or ``None`` if the graph has none.

    With ``cost``, of the shortest cycles found (one through each node, each search taking
    the cheapest successors first) the one of least total cost; without, the first found
    from the nodes in sorted order.

    Examples
    --------
    >>> shortest_cycle("abcd", {"a": ["b"], "b": ["c", "a"], "c": ["d"], "d": ["a"]})
    ['a', 'b']
    >>> succ = {"a": ["b", "x"], "b": ["c"], "c": ["a"], "x": ["y"], "y": ["a"]}
    >>> shortest_cycle("abcxy", succ), shortest_cycle("abcxy", succ, {"b": 5, "c": 5})
    (['a', 'b', 'c'], ['a', 'x', 'y'])
    """

    def weight(c: list[str]) -> tuple[int, int]:
        return len(c), 0 if cost is None else sum(cost.get(v, 0) for v in c)

    def key(v: str) -> tuple[int, str]:
        return (0 if cost is None else cost.get(v, 0)), v

    best: list[str] | None = None
    for s in sorted(nodes, key=key):
        parent: dict[str, str | None] = {s: None}
        queue = deque([s])
        found: str | None = None
        while queue and found is None:
            u = queue.popleft()
            for v in sorted(succ.get(u, ()), key=key):
                if v == s:
                    found = u
                    break
                if v not in parent:
                    parent[v] = u
                    queue.append(v)
        if found is not None:
            cycle = [found]
            while parent[cycle[-1]] is not None:
                cycle.append(parent[cycle[-1]])  # type: ignore[arg-type]
            cycle.reverse()
            if best is None or weight(cycle) < weight(best):
                best = cycle
    return best


def hops(edges: Iterable[tuple[str, str]], sources: Iterable[str]) -> dict[str, int]:
    """The number of edges from the nearest of ``sources`` to each landmark the ``edges``
    reach (breadth-first): in a Delaunay triangulation, a proximity the robot knows from
    what it learned (a landmark's Voronoi neighbours are its Delaunay neighbours).

    Examples
    --------
    >>> hops([("a", "b"), ("b", "c"), ("c", "d")], ["b"])
    {'b': 0, 'a': 1, 'c': 1, 'd': 2}
    """
    adj: dict[str, list[str]] = {}
    for a, b in edges:
        adj.setdefault(a, []).append(b)
        adj.setdefault(b, []).append(a)
    dist = dict.fromkeys(sources, 0)
    queue = deque(dist)
    while queue:
        u = queue.popleft()
        for v in sorted(adj.get(u, ())):
            if v not in dist:
                dist[v] = dist[u] + 1
                queue.append(v)
    return dist


def smallest_patrol(
    robot: Robot,
    protect: Iterable[str],
    *,
    memory: Memory | None = None,
    edges: Iterable[tuple[str, str]] | None = None,
) -> tuple[list[str], list[str]]:
    """A smallest ``W ⊇ M`` with no landmark of ``M`` on ``∂hull(W)`` (module docstring),
    decided by same-side tests on circumcenter readings: remembered ones (``memory``, e.g.
    the walk's or the paper strategy's) are free, others are reached (counted navigations).

    Many ``W`` may be smallest. With the learned Delaunay ``edges``, of those found the one
    whose cycle lies fewest edges from ``M`` (:func:`hops`) is taken, and its laps are
    short: on 40 landmarks protecting one, the first found in label order was a sliver
    across the set, a lap of 173 against 56 for the greedy ``W`` of the same size.

    Returns ``W`` sorted (``M`` and the vertices of the patrol cycle) and the cycle, the
    boundary of ``hull(W)`` in order.

    Raises
    ------
    ValueError
        If ``M`` is empty, names unknown labels, or no ``W`` exists (``M`` touches the hull
        of all landmarks).
    TypeError
        If ``protect`` is a string (:func:`~distorder.robot.strategies.patrol.protected`).
    ContradictionError
        If the side tests contradict each other (a cycle of two landmarks, which exact
        readings never give: the polling engine's inexact stops can).
    """
    labels = sorted(robot.labels)
    # Algorithm 9's checks (one on the hull is found below: then no W exists)
    M = sorted(protected(protect, labels, ()))
    nav = Navigator(robot, memory=memory)
    rest = [lab for lab in labels if lab not in M]
    if len(rest) < 3:
        raise ValueError("fewer than three landmarks outside M: nothing can surround it")
    ref = _reference(memory, labels)
    sides = Sides(nav, ref)
    m0 = M[0]
    succ: dict[str, list[str]] = {}
    for p in rest:
        for q in rest:
            if p == q:
                continue
            if sides.orient(p, q, m0) != 1:
                continue
            if all(sides.same_side(p, q, m0, m) for m in M[1:]):
                succ.setdefault(p, []).append(q)
    cycle = shortest_cycle(rest, succ, None if edges is None else hops(edges, M))
    if cycle is None:
        raise ValueError(f"no patrol set exists: {', '.join(M)} touch the hull of all landmarks")
    if len(cycle) < 3:  # no point is strictly left of both pq and qp: inexact stops misled it
        p, q = cycle
        raise ContradictionError(
            f"the side tests put {', '.join(M)} strictly left of both {p}-{q} and {q}-{p}: "
            "the readings contradict each other"
        )
    return sorted(set(M) | set(cycle)), oriented(cycle)


def _reference(memory: Memory | None, labels: Sequence[str]) -> tuple[str, str, str]:
    """A triple to call counter-clockwise: any will do (the answer is the same for the
    mirror image); the first remembered one, else the first three labels."""
    if memory is not None and len(memory):
        a, b, c = memory.triples()[0]
        return a, b, c
    return labels[0], labels[1], labels[2]
