"""Lower bounds on the path a strategy travels, each proved for the strategy it names.

A robot's path through a set of points it must visit is a spanning tree of them (with its
start), so it is at least their minimum spanning tree (:func:`~distorder.world.verify.mst_length`).
Which points a strategy must visit depends on the strategy:

* every strategy that learns each Delaunay triangle at the center of its empty circle
  reaches every Delaunay circumcenter: :func:`~distorder.world.verify.path_lower_bound`, the
  common yardstick of the benchmarks (the walk and the paper's Algorithm 7 both do);
* the paper's Algorithm 7 reaches the circumcenter of *every* triple and visits landmarks:
  :func:`paper_lower_bound`;
* the walk also certifies the hull, at a flat hull vertex in a far wedge or from the
  midpoint of a hull edge there: :func:`walk_lower_bound`.

These are float yardsticks for benchmarks, not decisions: nothing here is read by a robot.

Examples
--------
>>> from distorder.world.landmarks import generate
>>> L = generate(30, seed=1)
>>> common = path_lower_bound(L, true_triangles(L))
>>> common <= walk_lower_bound(L) and common <= paper_lower_bound(L)
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from fractions import Fraction
from itertools import combinations
from math import comb

import numpy as np
from numpy.typing import NDArray

from .landmarks import Landmarks
from .verify import circumcenters, mst_length, path_lower_bound, true_hull, true_triangles
from .world import World

__all__ = [
    "BOUNDS",
    "BoundTooLarge",
    "PAPER_TRIPLES_MAX",
    "flat_vertex_excursion",
    "paper_lower_bound",
    "strategy_lower_bound",
    "walk_lower_bound",
    "wedge_distance",
]

Start = Sequence[float | Fraction] | None

PAPER_TRIPLES_MAX = 3_000_000
"""Above this many triples :func:`paper_lower_bound` refuses (its point set is C(n, 3))."""


class BoundTooLarge(ValueError):
    """A bound refuses a set too large for it (its message says how large, and the limit)."""


def _start(landmarks: Landmarks, start: Start) -> NDArray[np.float64]:
    """The robot's start as a float point (the world's default when None)."""
    if start is None:
        start = World(landmarks, check=False).default_start
    return np.array([[float(start[0]), float(start[1])]])


def _unit_frame(landmarks: Landmarks, start: Start) -> tuple[Landmarks, Start, float]:
    """The landmarks and the start scaled by the power of two ``f`` that brings the largest
    landmark coordinate into ``[0.5, 1)``, and ``f``: a bound there, times ``f``, is the
    bound here. A power of two scales floats exactly (the same circumcenters, wedges and
    trees, scaled; but for coordinates below 1e-308 of the largest), and there the squares
    of coordinates neither overflow (landmarks near 1e300) nor underflow (near 1e-300).

    Raises
    ------
    FloatingPointError
        If the start, so scaled, is beyond the float range (a start near 1e300 from
        landmarks near 1e-300).

    Examples
    --------
    >>> L, s, f = _unit_frame(Landmarks.from_points([(0, 0), (6, 0), (2, 1)]), (-24, 8))
    >>> L.points()[1], s, f
    ((0.75, 0.0), (-3.0, 1.0), 8.0)
    """
    big = float(np.abs(landmarks.xy).max()) if len(landmarks) else 0.0
    f = math.ldexp(1.0, math.frexp(big)[1]) if big > 0 else 1.0
    x, y = (float(v) / f for v in _start(landmarks, start)[0])
    if not (math.isfinite(x) and math.isfinite(y)):
        raise FloatingPointError("the start is too far from landmarks this small for floats")
    return Landmarks(landmarks.labels, landmarks.xy / f), (x, y), f


def wedge_distance(
    x: NDArray[np.float64], v: NDArray[np.float64], u: NDArray[np.float64], w: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Distance from each row of ``x`` to the wedge ``W = {p : |pv| >= |pu|, |pv| >= |pw|}``
    (two closed half-planes bounded by the bisectors of ``vu`` and ``vw``).

    The distance to an intersection of two half-planes is 0 inside it, else the distance to
    whichever boundary line's nearest point lies in the other half-plane, else the distance
    to the corner where the lines meet.

    Examples
    --------
    >>> v, u, w = np.array([0.0, 0.0]), np.array([-2.0, 0.0]), np.array([2.0, 0.0])
    >>> wedge_distance(np.array([[0.0, 5.0], [-3.0, 0.0]]), v, u, w).tolist()  # W is empty
    [inf, inf]
    >>> wedge_distance(np.array([[0.0, 5.0], [-3.0, 0.0]]), u, v, w).tolist()  # a half-plane
    [0.0, 3.0]
    >>> u, w = np.array([-2.0, -1.0]), np.array([2.0, -1.0])  # W opens downward from (0, -2.5)
    >>> wedge_distance(np.array([[0.0, 0.0], [0.0, 9.0], [0.0, -9.0]]), v, u, w).tolist()
    [2.5, 11.5, 0.0]
    """
    x = np.asarray(x, dtype=np.float64).reshape(-1, 2)
    # half-plane {p : |pv| >= |pq|}  <=>  (q - v) . p >= (|q|^2 - |v|^2) / 2
    planes = []
    for q in (u, w):
        n = q - v
        planes.append((n, (q @ q - v @ v) / 2.0))
    (n1, c1), (n2, c2) = planes
    det = n1[0] * n2[1] - n1[1] * n2[0]
    if det == 0:  # parallel bisectors (u, v, w on a line): a half-plane, a strip or nothing
        k = (n2 @ n1) / (n1 @ n1)  # n2 = k n1
        s = x @ n1
        norm = float(np.sqrt(n1 @ n1))
        if k > 0:
            return np.maximum(0.0, max(c1, c2 / k) - s) / norm
        lo, hi = c1, c2 / k  # c1 <= n1 . p <= c2 / k
        if lo > hi:
            return np.full(len(x), np.inf)
        return np.maximum(0.0, np.maximum(lo - s, s - hi)) / norm
    corner = np.array([c1 * n2[1] - c2 * n1[1], n1[0] * c2 - n2[0] * c1]) / det
    inside1 = x @ n1 - c1 >= 0
    inside2 = x @ n2 - c2 >= 0
    best = np.hypot(*(x - corner).T)  # (a far start's squares would overflow)
    for (n, c), (m, d) in (((n1, c1), (n2, c2)), ((n2, c2), (n1, c1))):
        t = (c - x @ n) / (n @ n)
        foot = x + t[:, None] * n  # the nearest point of the line n . p = c
        ok = foot @ m - d >= 0
        best = np.where(ok, np.minimum(best, np.abs(t) * np.linalg.norm(n)), best)
    return np.where(inside1 & inside2, 0.0, best)


def flat_vertex_excursion(
    landmarks: Landmarks,
    points: NDArray[np.float64],
    triangles: Sequence[Sequence[str]] | None = None,
    midpoints: bool = False,
) -> float:
    """The largest distance from ``points`` to a wedge the walk must enter (see
    :func:`walk_lower_bound`): over the hull vertices ``v`` whose hull neighbours ``u, w``
    do not form a Delaunay triangle with it, the distance from the nearest of ``points`` to
    ``{p : |pv| >= |pu|, |pv| >= |pw|}``, or (``midpoints``) to that wedge or the midpoint
    of ``uv`` or of ``vw``, whichever is nearest. ``triangles``: the Delaunay triangles, if
    the caller has them (else computed).

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (10, 0), (10, 10), (0, 10), (4, 5)])
    >>> flat_vertex_excursion(L, np.array([[5.0, 5.0]]))  # every hull corner's fan has 2
    0.0
    >>> L = Landmarks.from_points([(0, 0), (10, -1), (20, 0), (10, 9)])  # (10, -1) is flat
    >>> far = flat_vertex_excursion(L, np.array([[10.0, 5.0]]))
    >>> near = flat_vertex_excursion(L, np.array([[10.0, 5.0]]), midpoints=True)
    >>> round(far, 1), round(near, 2)  # the wedge's apex (10, 49.5), the midpoint (5, -0.5)
    (44.5, 7.43)
    """
    hull = true_hull(landmarks)
    if len(hull) < 3:
        return 0.0
    known = {tuple(sorted(t)) for t in (triangles or true_triangles(landmarks))}
    xy = {
        lab: np.asarray(p, dtype=np.float64)
        for lab, p in zip(landmarks.labels, landmarks.points(), strict=True)
    }
    far = 0.0
    for i, v in enumerate(hull):
        u, w = hull[i - 1], hull[(i + 1) % len(hull)]
        if tuple(sorted((u, v, w))) in known:
            continue  # the fan at v is one triangle: nothing to certify there
        d = float(wedge_distance(points, xy[v], xy[u], xy[w]).min())
        if midpoints:
            for q in ((xy[u] + xy[v]) / 2, (xy[v] + xy[w]) / 2):
                d = min(d, float(np.hypot(*(points - q).T).min()))
        far = max(far, d)
    return far


def walk_lower_bound(
    landmarks: Landmarks, start: Start = None, triangles: Sequence[Sequence[str]] | None = None
) -> float:
    """A lower bound on the path of the ``walk`` strategy
    (:func:`~distorder.robot.strategies.walk.learn_walk`), from ``start``.

    **What the walk must visit.** (1) Every Delaunay circumcenter: each triangle it returns
    was read at the center of its empty circle (a descent or a slide ends there, Facts 2,
    5 and 7). (2) The landmark nearest the start, if it is strictly nearest (its first
    motion, :func:`~distorder.robot.strategies.walk.first_triangle`). (3) For every hull
    vertex ``v`` whose hull neighbours ``u, w`` do not make a Delaunay triangle with it, a
    point of the wedge ``W_v = {p : |pv| >= |pu|, |pv| >= |pw|}`` or the midpoint of ``uv``
    or of ``vw``. *Proof of (3):* the walk ends either when Fact 10 certifies the hull, or
    when every boundary edge was settled by
    :func:`~distorder.robot.strategies.walk.across`. In the first case, at ``v`` (whose fan
    has more than one triangle) Fact 10 either read a reading with ``v`` last or tied last
    (Fact 12: ``v`` is then at least as far as every landmark from that point), or reached
    the center of circle(uvw), where the three are tied, or proved ``w`` on the inner side
    of ``uv`` by a slide (:meth:`~distorder.robot.strategies.navigate.Navigator.cross`),
    which starts with the robot at the midpoint of ``uv``. In the second, the hull edge
    ``uv`` was settled with ``w`` eliminated (or ``vw`` with ``u``): ``w`` was tried (the
    center of circle(uvw) reached), or lay inside a circle through ``u`` and ``v`` about a
    point the robot reached (Facts 4 and 11, and the circles where a slide stops: there
    ``|pw| < |pu| = |pv|``), or a slide from the midpoint of ``uv`` proved it on the inner
    side (:meth:`~distorder.robot.strategies.navigate.Navigator.same_side` keeps it), ``w``
    being the third vertex of the triangle on ``uv`` being ruled out by the premise. Each
    such point is in ``W_v`` or is the midpoint. (Before the slides, the wedge alone; at a
    flat vertex the wedge's apex, the center of circle(uvw), is far away, the midpoints are
    not, so the bound is now little more than the circumcenter MST.)

    **The bound.** Let ``X`` be the points of (1) and (2) with the start, ``m`` the length
    of their minimum spanning tree, ``D`` the largest, over the vertices of (3), distance from
    ``X`` to the nearest of their certificate points (wedge or midpoints) and ``d`` the
    diameter of ``X``. The path, as a sequence of the points it visits, costs
    at least as much as the same sequence with the visits outside ``X`` left out (triangle
    inequality) plus what leaving out the run of them that reaches the farthest of those
    sets saves: at least ``2 D - d`` if ``X``-points come before and after that run, at least
    ``D`` if it ends the path. The shortened sequence visits all of ``X``, so it is a
    spanning tree of ``X``: the path is at least ``m + min(D, 2 D - d)`` (and ``m``).

    ``triangles``: the Delaunay triangles, if the caller has them (else computed). The bound
    is computed with the landmarks scaled by a power of two into ``[-1, 1]`` (exactly,
    :func:`_unit_frame`): at 1e300 their squares overflowed, and so did a start's at 1e300
    from landmarks near 0.

    Examples
    --------
    >>> from distorder.world.landmarks import generate
    >>> L = generate(200, seed=3)
    >>> walk_lower_bound(L) > path_lower_bound(L, true_triangles(L))
    True
    """
    unit, start, f = _unit_frame(landmarks, start)
    if f != 1.0:  # (in the unit frame f is 1)
        return f * walk_lower_bound(unit, start, triangles)
    s = _start(landmarks, start)
    truth = triangles or true_triangles(landmarks)
    pts = [s, circumcenters(landmarks, truth)]
    xy = np.asarray(landmarks.points(), dtype=np.float64)
    d = np.hypot(*(xy - s).T)  # distances, which order as their squares do
    order = np.argsort(d)
    if len(order) == 1 or d[order[0]] < d[order[1]]:
        pts.append(xy[order[:1]])
    X = np.concatenate(pts)
    m = mst_length(X)
    D = flat_vertex_excursion(landmarks, X, truth, midpoints=True)
    if not np.isfinite(D) or D <= 0:
        return m
    lo, hi = X.min(axis=0), X.max(axis=0)
    diameter = float(np.hypot(*(hi - lo)))  # at least the diameter of X
    return m + max(0.0, min(D, 2 * D - diameter))


def paper_lower_bound(landmarks: Landmarks, start: Start = None) -> float:
    """A lower bound on the path of Algorithm 7 (``paper``), from ``start``: the minimum
    spanning tree of the start, the circumcenter of every triple, and every landmark but
    the first and the last in label order.

    *Proof:* Algorithm 7 tests every triple ``(A, B, C)`` (labels in order) with Algorithm 6,
    which reaches its circumcenter (Algorithm 5, Theorem 1), and Algorithm 5 as written
    (:func:`~distorder.robot.strategies.paper.circumcenter`) begins with TOWARD(B), which
    ends on ``B``: every label that is the middle one of some triple is visited. A path
    through points is a spanning tree of them. Refused (:class:`BoundTooLarge`) above
    :data:`PAPER_TRIPLES_MAX` triples.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (4, 0), (0, 4), (5, 5)])
    >>> round(paper_lower_bound(L, start=(2, 2)), 3) > 0
    True
    """
    n = len(landmarks.labels)
    if comb(n, 3) > PAPER_TRIPLES_MAX:
        raise BoundTooLarge(
            f"{comb(n, 3):,} triples, more than the {PAPER_TRIPLES_MAX:,} it is computed over"
        )
    labels = sorted(landmarks.labels)
    xy = np.asarray(landmarks.points(), dtype=np.float64)
    visited = [xy[landmarks.index(lab)] for lab in labels[1:-1]]
    centers = circumcenters(landmarks, combinations(labels, 3))
    X = np.concatenate([_start(landmarks, start), np.asarray(visited).reshape(-1, 2), centers])
    return mst_length(X)


BOUNDS: dict[str, Callable[[Landmarks, Start], float]] = {
    "walk": walk_lower_bound,
    "paper": paper_lower_bound,
}
"""The proved lower bound of each strategy, by its registered name."""


def strategy_lower_bound(landmarks: Landmarks, strategy: str, start: Start = None) -> float:
    """The lower bound proved for ``strategy`` (:data:`BOUNDS`); for a strategy without one,
    the common yardstick :func:`~distorder.world.verify.path_lower_bound`, which holds for
    every strategy that reaches every Delaunay circumcenter.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> L = default_landmarks()
    >>> strategy_lower_bound(L, "walk") >= path_lower_bound(L, true_triangles(L))
    True
    """
    bound = BOUNDS.get(strategy)
    if bound is None:
        return path_lower_bound(landmarks, true_triangles(landmarks))
    return bound(landmarks, start)
