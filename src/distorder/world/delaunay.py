"""The exact Delaunay triangulation of landmark positions (ground-truth side of the wall).

Qhull (through ``scipy.spatial.Delaunay``) computes in floating point. Its triangulation is
taken as a starting point and repaired by Lawson edge flips decided with the exact
:func:`~distorder.world.predicates.incircle`, so the result is the exact Delaunay triangulation of
the float input. For points in general position it is unique; when four points are
cocircular on an empty circle the quadruple is reported as :attr:`ExactDelaunay.degenerate`.

Only validation and verification use this module; strategies never do.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay

from .predicates import incircle, orient

Triangle = tuple[int, int, int]


@dataclass(frozen=True)
class ExactDelaunay:
    """Result of :func:`exact_delaunay`.

    Attributes
    ----------
    triangles
        Index triples, each sorted, the list sorted.
    flips
        How many flips the exact repair of Qhull's output needed (0 when Qhull was right).
    degenerate
        Four indices cocircular on an empty circle, or None.
    """

    triangles: tuple[Triangle, ...]
    flips: int
    degenerate: tuple[int, int, int, int] | None

    def edges(self) -> list[tuple[int, int]]:
        """All edges, each as a sorted pair, sorted."""
        out: set[tuple[int, int]] = set()
        for a, b, c in self.triangles:
            out.update({(a, b), (a, c), (b, c)})
        return sorted(out)


def exact_delaunay(points: Sequence[tuple[float, float]]) -> ExactDelaunay:
    """The exact Delaunay triangulation of ``points`` (no three collinear, at least 3).

    Examples
    --------
    >>> exact_delaunay([(0.0, 0.0), (4.0, 0.0), (0.0, 3.0), (4.0, 4.0)]).triangles
    ((0, 1, 2), (1, 2, 3))
    """
    pts = [(float(x), float(y)) for x, y in points]
    if len(pts) == 3:
        return ExactDelaunay(((0, 1, 2),), 0, None)
    qh = Delaunay(np.asarray(pts, dtype=np.float64))
    tris: dict[int, list[int]] = {}
    owner: dict[tuple[int, int], int] = {}  # directed edge -> triangle id (left of the edge)

    def add(tid: int, a: int, b: int, c: int) -> None:
        tris[tid] = [a, b, c]
        owner[(a, b)] = tid
        owner[(b, c)] = tid
        owner[(c, a)] = tid

    for tid, simplex in enumerate(qh.simplices.tolist()):
        a, b, c = simplex
        s = orient(pts[a], pts[b], pts[c])
        if s == 0:
            raise ValueError(f"points {a}, {b}, {c} are collinear")
        add(tid, a, b, c) if s > 0 else add(tid, a, c, b)

    def illegal(a: int, b: int) -> tuple[int, int, int, int] | None:
        t1, t2 = owner.get((a, b)), owner.get((b, a))
        if t1 is None or t2 is None:
            return None
        c = _third(tris[t1], a, b)
        d = _third(tris[t2], b, a)
        return (a, b, c, d) if incircle(pts[a], pts[b], pts[c], pts[d]) > 0 else None

    # Qhull may leave out points it deems coincident with others ("coplanar"): insert each
    # exactly, into the triangle that contains it or onto the hull edges it sees
    used = {v for t in tris.values() for v in t}
    stack = [(a, b) for (a, b) in owner if a < b]
    next_id = len(tris)
    for p in range(len(pts)):
        if p in used:
            continue
        home = next(
            (
                tid
                for tid, (a, b, c) in tris.items()
                if orient(pts[a], pts[b], pts[p]) > 0
                and orient(pts[b], pts[c], pts[p]) > 0
                and orient(pts[c], pts[a], pts[p]) > 0
            ),
            None,
        )
        if home is not None:
            a, b, c = tris.pop(home)
            for e in ((a, b), (b, c), (c, a)):
                owner.pop(e)
            for x, y in ((a, b), (b, c), (c, a)):
                add(next_id, x, y, p)
                next_id += 1
                stack.append((x, y))
        else:
            visible = [
                (a, b)
                for (a, b) in list(owner)
                if (b, a) not in owner and orient(pts[a], pts[b], pts[p]) < 0
            ]
            if not visible:
                raise ValueError(f"point {p} lies on an edge: collinear points")
            for a, b in visible:
                add(next_id, a, p, b)
                next_id += 1
                stack.append((a, b))
        used.add(p)
    flips = 0
    while stack:
        a, b = stack.pop()
        quad = illegal(a, b)
        if quad is None:
            continue
        _, _, c, d = quad
        t1 = owner.pop((a, b))
        t2 = owner.pop((b, a))
        for e in ((b, c), (c, a), (a, d), (d, b)):
            owner.pop(e, None)
        del tris[t1], tris[t2]
        add(t1, d, b, c)
        add(t2, d, c, a)
        flips += 1
        stack.extend([(a, d), (d, b), (b, c), (c, a)])

    degenerate = None
    for (a, b), t1 in owner.items():
        twin = owner.get((b, a))
        if a < b and twin is not None:
            c, d = _third(tris[t1], a, b), _third(tris[twin], b, a)
            if incircle(pts[a], pts[b], pts[c], pts[d]) == 0:
                degenerate = tuple(sorted((a, b, c, d)))
                break
    triangles = tuple(sorted(tuple(sorted(t)) for t in tris.values()))
    return ExactDelaunay(triangles, flips, degenerate)  # type: ignore[arg-type]


def _third(tri: list[int], a: int, b: int) -> int:
    for v in tri:
        if v != a and v != b:
            return v
    raise AssertionError("degenerate triangle")  # pragma: no cover
