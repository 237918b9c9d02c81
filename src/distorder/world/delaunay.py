"""The exact Delaunay triangulation of landmark positions (ground-truth side of the wall).

Every decision is an exact orientation or in-circle sign
(:mod:`distorder.world.predicates`), so the result is the Delaunay triangulation of the
float input at every magnitude. Two routes lead there:

* **Qhull, certified or repaired.** ``scipy.spatial.Delaunay`` (Qhull, floating point) gives
  a first guess. It is accepted as a triangulation only after exact checks: every triangle
  strictly counter-clockwise, no directed edge twice, and a boundary that is exactly the
  convex hull of its vertices (near-flat hull triangles Qhull dropped are added back first,
  as ears at every reflex boundary vertex). Such a set of triangles covers the hull exactly
  once (the number of triangles over a point is the winding number of the boundary about
  it), so it is a triangulation. Lawson flips, decided by the exact in-circle test, then
  make every edge locally Delaunay, which makes the triangulation Delaunay (Delaunay's
  lemma); points Qhull left out are inserted exactly (Bowyer-Watson).
* **Incremental, exact.** When Qhull fails (``QhullError``) or its output fails a check,
  the triangulation is built from scratch: Bowyer-Watson insertion in a biased randomised
  order (rounds of doubling size, each along a Hilbert curve), each point located by a
  visibility walk from the previous one, the outside of the hull closed by ghost
  triangles (Shewchuk's convention). Expected ``O(n log n)``.

For points in general position (no three collinear, no four cocircular) the result is
unique. When four points are cocircular on an empty circle the quadruple is reported as
:attr:`ExactDelaunay.degenerate`.

Only validation and verification use this module; strategies never do.

Examples
--------
>>> dt = exact_delaunay([(0.0, 0.0), (4.0, 0.0), (0.0, 3.0), (4.0, 4.0)])
>>> dt.triangles, dt.truth
(((0, 1, 2), (1, 2, 3)), 'exact (Qhull confirmed)')
>>> exact_delaunay([(0.0, 0.0), (4.0, 0.0), (0.0, 3.0), (4.0, 4.0)], qhull=False).truth
'exact (incremental)'
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import Delaunay, QhullError

from .predicates import Point, incircle, incircle_signs, orient, orient_signs

__all__ = ["ExactDelaunay", "Triangle", "exact_delaunay", "exact_hull"]

Triangle = tuple[int, int, int]
GHOST = -1  # the vertex at infinity of the ghost triangles outside the hull
_DEAD = -2  # first vertex of a triangle slot that is free for reuse


@dataclass(frozen=True)
class ExactDelaunay:
    """Result of :func:`exact_delaunay`.

    Attributes
    ----------
    triangles
        Index triples, each sorted, the list sorted.
    flips
        How many Lawson flips the exact repair of Qhull's output needed (0 when Qhull was
        right or was not used).
    degenerate
        Four indices cocircular on an empty circle, or None.
    inserted
        How many points Qhull left out and the repair inserted exactly.
    truth
        Which truth this is: ``"exact (Qhull confirmed)"``, ``"exact (Qhull repaired: k
        flips, m inserted, h hull triangles added)"``, ``"exact (incremental)"``, or
        ``"exact (incremental; Qhull ...)"`` naming why Qhull's output was not used.
    """

    triangles: tuple[Triangle, ...]
    flips: int
    degenerate: tuple[int, int, int, int] | None
    inserted: int = 0
    truth: str = "exact (incremental)"


def exact_delaunay(points: Sequence[tuple[float, float]], *, qhull: bool = True) -> ExactDelaunay:
    """The exact Delaunay triangulation of ``points`` (distinct, no three collinear, at
    least 3).

    Parameters
    ----------
    points
        The sites, as floats: each is taken as the exact rational it is.
    qhull
        Start from Qhull's triangulation, certified and repaired exactly (the default,
        fast); ``False`` builds it by exact incremental insertion alone.

    Raises
    ------
    ValueError
        If fewer than three points are given, two coincide or three collinear ones meet
        in a triangle or on the hull (an input outside the contract).

    Examples
    --------
    >>> exact_delaunay([(0.0, 0.0), (4.0, 0.0), (0.0, 3.0), (4.0, 4.0)]).triangles
    ((0, 1, 2), (1, 2, 3))
    """
    pts = [(float(x), float(y)) for x, y in points]
    if len(pts) < 3:
        raise ValueError(f"a triangulation needs at least 3 points, got {len(pts)}")
    seen: dict[Point, int] = {}
    for i, p in enumerate(pts):
        j = seen.setdefault(p, i)
        if j != i:
            raise ValueError(f"points {j} and {i} coincide")
    if qhull and len(pts) > 3:
        guess = _qhull_guess(pts)
        if isinstance(guess, _Mesh):
            return guess.result("Qhull repaired")
        mesh = _incremental(pts)
        return mesh.result(f"incremental; Qhull {guess}")
    return _incremental(pts).result("incremental")


def exact_hull(points: Sequence[Point]) -> list[int]:
    """Indices of the convex hull's vertices, counter-clockwise from the lowest-leftmost
    point: Andrew's monotone chain with the exact orientation predicate (points distinct;
    collinear points on a hull edge are left out).

    Examples
    --------
    >>> exact_hull([(0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (1.0, 3.0), (1.0, 0.0)])
    [0, 2, 3]
    """
    idx = sorted(range(len(points)), key=lambda i: points[i])
    if len(idx) < 3:
        return idx

    def chain(seq: list[int]) -> list[int]:
        out: list[int] = []
        for i in seq:
            while len(out) >= 2 and orient(points[out[-2]], points[out[-1]], points[i]) <= 0:
                out.pop()
            out.append(i)
        return out

    lower, upper = chain(idx), chain(idx[::-1])
    return lower[:-1] + upper[:-1]


class _Mesh:
    """A triangulation with ghost triangles: triangle ``t`` has vertices ``v[3t:3t+3]``
    counter-clockwise and ``nb[3t+i]``, the triangle across the edge ``v[3t+i] ->
    v[3t+(i+1)%3]``. Each hull edge ``a -> b`` has a ghost triangle ``(b, a, GHOST)``
    across it."""

    def __init__(self, pts: list[Point]) -> None:
        self.pts = pts
        self.v: list[int] = []
        self.nb: list[int] = []
        self.free: list[int] = []
        self.last = 0  # a live real triangle near the last insertion
        self.flips = 0
        self.inserted = 0
        self.ears = 0
        self.ghosts = 0  # hull edges, right after build

    # -- construction --------------------------------------------------------------------
    def build(self, triangles: NDArray[np.int64]) -> str | None:
        """Link counter-clockwise triangles (an ``(m, 3)`` array) and close the hull with
        ghosts; a reason when no directed edge may appear twice or the boundary would
        pass twice through a point."""
        m = len(triangles)
        n = len(self.pts) + 1
        tail = triangles.reshape(-1)
        head = triangles[:, [1, 2, 0]].reshape(-1)
        key = tail * n + head
        order = np.argsort(key, kind="stable")
        dup = np.flatnonzero(key[order][1:] == key[order][:-1])
        if len(dup):
            k = int(order[dup[0]])
            return f"output has the edge {int(tail[k])} -> {int(head[k])} twice"
        twin_key = head * n + tail
        pos = np.minimum(np.searchsorted(key[order], twin_key), len(key) - 1)
        found = key[order][pos] == twin_key
        nb = np.where(found, order[pos] // 3, GHOST)
        hull = np.flatnonzero(~found)  # directed boundary edges tail -> head
        for role in (tail[hull], head[hull]):
            once, count = np.unique(role, return_counts=True)
            if (count > 1).any():
                return f"boundary passes twice through point {int(once[count > 1][0])}"
        g = m + np.arange(len(hull))
        nb[hull] = g
        by_first = np.full(n, GHOST)  # hull vertex b -> the ghost (b, a, GHOST)
        by_first[head[hull]] = g
        by_second = np.full(n, GHOST)  # hull vertex a -> the ghost (b, a, GHOST)
        by_second[tail[hull]] = g
        ghosts = np.column_stack([head[hull], tail[hull], np.full(len(hull), GHOST)])
        ghost_nb = np.column_stack(
            [hull // 3, by_first[tail[hull]], by_second[head[hull]]]
        )  # across b -> a, a -> GHOST (the ghost (a, x, GHOST)), GHOST -> b ((x, b, GHOST))
        self.ghosts = len(hull)
        self.v = np.concatenate([tail, ghosts.reshape(-1)]).tolist()
        self.nb = np.concatenate([nb, ghost_nb.reshape(-1)]).tolist()
        self.last = 0
        return None

    def hull_cycle(self) -> list[int]:
        """The boundary vertices in counter-clockwise order, following the ghosts (right
        after :meth:`build`, while every ghost is ``(b, a, GHOST)``)."""
        v, nb = self.v, self.nb
        start = next(t for t in range(len(v) // 3) if v[3 * t + 2] == GHOST)
        out, g = [], start
        while True:
            out.append(v[3 * g + 1])
            g = nb[3 * g + 2]  # the ghost of the next hull edge
            if g == start or len(out) > len(v):
                return out

    # -- queries -------------------------------------------------------------------------
    def is_ghost(self, t: int) -> bool:
        v = self.v
        return GHOST in (v[3 * t], v[3 * t + 1], v[3 * t + 2])

    def _collinear(self, *idx: int) -> ValueError:
        return ValueError(f"points {', '.join(map(str, sorted(idx)))} are collinear")

    def conflict(self, t: int, p: int) -> bool:
        """Whether triangle ``t``'s open circumdisk holds ``p``; for a ghost, whether ``p``
        lies strictly beyond its hull edge."""
        v, pts = self.v, self.pts
        a, b, c = v[3 * t], v[3 * t + 1], v[3 * t + 2]
        if GHOST in (a, b, c):
            x, y = (b, c) if a == GHOST else (c, a) if b == GHOST else (a, b)
            s = orient(pts[x], pts[y], pts[p])
            if s == 0:
                raise self._collinear(x, y, p)
            return s > 0
        return incircle(pts[a], pts[b], pts[c], pts[p]) > 0

    def locate(self, p: int) -> int:
        """A triangle in conflict with ``p``: the real triangle holding it, or the ghost
        beyond the first hull edge it sees (a visibility walk, which terminates in a
        Delaunay triangulation)."""
        v, nb, pts = self.v, self.nb, self.pts
        q = pts[p]
        t = self.last
        turn = 0
        while True:
            if self.is_ghost(t):
                return t
            turn = (turn + 1) % 3
            for i in (turn, (turn + 1) % 3, (turn + 2) % 3):
                x, y = v[3 * t + i], v[3 * t + (i + 1) % 3]
                if orient(pts[x], pts[y], q) < 0:
                    t = nb[3 * t + i]
                    break
            else:
                for i in range(3):
                    x, y = v[3 * t + i], v[3 * t + (i + 1) % 3]
                    if orient(pts[x], pts[y], q) == 0:
                        raise self._collinear(x, y, p)
                return t

    # -- changes -------------------------------------------------------------------------
    def _new(self, a: int, b: int, c: int) -> int:
        if self.free:
            t = self.free.pop()
            self.v[3 * t : 3 * t + 3] = (a, b, c)
            return t
        self.v.extend((a, b, c))
        self.nb.extend((GHOST, GHOST, GHOST))
        return len(self.v) // 3 - 1

    def _across(self, t: int, x: int, y: int, new: int) -> None:
        """Point the edge ``x -> y`` of triangle ``t`` at triangle ``new``."""
        v = self.v
        for i in range(3):
            if v[3 * t + i] == x and v[3 * t + (i + 1) % 3] == y:
                self.nb[3 * t + i] = new
                return
        raise AssertionError("broken adjacency")  # pragma: no cover

    def insert(self, p: int) -> None:
        """Bowyer-Watson: remove the triangles in conflict with ``p`` (a connected cavity,
        star-shaped from ``p``) and join ``p`` to the cavity's boundary."""
        v, nb = self.v, self.nb
        first = self.locate(p)
        dead = {first}
        stack = [first]
        boundary: list[tuple[int, int, int]] = []
        tested: dict[int, bool] = {}
        while stack:
            s = stack.pop()
            for i in range(3):
                u = nb[3 * s + i]
                if u in dead:
                    continue
                hit = tested.get(u)
                if hit is None:
                    hit = tested[u] = self.conflict(u, p)
                if hit:
                    dead.add(u)
                    stack.append(u)
                else:
                    boundary.append((v[3 * s + i], v[3 * s + (i + 1) % 3], u))
        for s in dead:
            v[3 * s] = _DEAD
        self.free.extend(dead)
        starting: dict[int, int] = {}
        ending: dict[int, int] = {}
        for a, b, outer in boundary:
            t = self._new(a, b, p)
            nb[3 * t] = outer
            self._across(outer, b, a, t)
            starting[a] = ending[b] = t
            if a != GHOST and b != GHOST:
                self.last = t
        for a, t in starting.items():
            nb[3 * t + 1] = starting[v[3 * t + 1]]  # across b -> p: the new (b, x, p)
            nb[3 * t + 2] = ending[a]  # across p -> a: the new (x, a, p)

    def flip_to_delaunay(self, stack: list[tuple[int, int]]) -> None:
        """Lawson's algorithm from the edges ``(triangle, index)`` in ``stack`` (every
        edge not in it being locally Delaunay): flip an edge between two real triangles
        whose opposite vertex lies inside the other's circumcircle, until none does. In a
        triangulation such a quadrilateral is convex, so a flip keeps a triangulation."""
        v, nb, pts = self.v, self.nb, self.pts
        while stack:
            t, i = stack.pop()
            u = nb[3 * t + i]
            if self.is_ghost(u):
                continue
            a, b, c = v[3 * t + i], v[3 * t + (i + 1) % 3], v[3 * t + (i + 2) % 3]
            j = next(k for k in range(3) if v[3 * u + k] == b)
            d = v[3 * u + (j + 2) % 3]
            if incircle(pts[a], pts[b], pts[c], pts[d]) <= 0:
                continue
            # (a, b, c) + (b, a, d) -> (d, c, a) + (c, d, b)
            n_bc, n_ca = nb[3 * t + (i + 1) % 3], nb[3 * t + (i + 2) % 3]
            n_ad, n_db = nb[3 * u + (j + 1) % 3], nb[3 * u + (j + 2) % 3]
            v[3 * t : 3 * t + 3] = (d, c, a)
            v[3 * u : 3 * u + 3] = (c, d, b)
            nb[3 * t : 3 * t + 3] = (u, n_ca, n_ad)
            nb[3 * u : 3 * u + 3] = (t, n_db, n_bc)
            self._across(n_bc, c, b, u)
            self._across(n_ad, d, a, t)
            self.flips += 1
            stack.extend(((t, 1), (t, 2), (u, 1), (u, 2)))

    # -- results -------------------------------------------------------------------------
    def arrays(self) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.bool_]]:
        """Vertices and neighbours as ``(m, 3)`` arrays, and which rows are real triangles."""
        V = np.asarray(self.v, dtype=np.int64).reshape(-1, 3)
        NB = np.asarray(self.nb, dtype=np.int64).reshape(-1, 3)
        return V, NB, (V != GHOST).all(axis=1) & (V[:, 0] != _DEAD)

    def incircle_edges(self) -> tuple[NDArray[np.int8], NDArray[np.int64], NDArray[np.int64]]:
        """For every edge between two real triangles, once: the exact in-circle sign of
        the far vertex against the near triangle (negative: locally Delaunay), the near
        triangle and the edge's index in it; and, packed beside, the four vertices."""
        V, NB, real = self.arrays()
        T = np.flatnonzero(real)
        signs, where, quads = [], [], []
        xy = np.asarray(self.pts, dtype=np.float64)
        for i in range(3):
            u = NB[T, i]
            keep = real[u] & (u > T)
            t, u = T[keep], u[keep]
            a, b, c = V[t, i], V[t, (i + 1) % 3], V[t, (i + 2) % 3]
            d = V[u].sum(axis=1) - a - b
            signs.append(incircle_signs(xy, a, b, c, d))
            where.append(np.column_stack([t, np.full(len(t), i)]))
            quads.append(np.column_stack([a, b, c, d]))
        return np.concatenate(signs), np.concatenate(where), np.concatenate(quads)

    def result(self, how: str) -> ExactDelaunay:
        """The triangles, sorted, and the first empty cocircular quadruple if any."""
        signs, _, quads = self.incircle_edges()
        zero = np.flatnonzero(signs == 0)
        degenerate = tuple(sorted(quads[zero[0]].tolist())) if len(zero) else None
        V, _, real = self.arrays()
        tris = np.sort(V[real], axis=1)
        tris = tris[np.lexsort((tris[:, 2], tris[:, 1], tris[:, 0]))]
        if how == "Qhull repaired":
            done = [
                f"{k} {what}"
                for k, what in (
                    (self.flips, "flips"),
                    (self.inserted, "inserted"),
                    (self.ears, "hull triangles added"),
                )
                if k
            ]
            how = f"Qhull repaired: {', '.join(done)}" if done else "Qhull confirmed"
        return ExactDelaunay(
            tuple(map(tuple, tris.tolist())),
            self.flips,
            degenerate,
            self.inserted,
            f"exact ({how})",
        )


def _qhull_guess(pts: list[Point]) -> _Mesh | str:
    """Qhull's triangulation checked exactly and repaired (ears on the hull, Lawson flips,
    missing points inserted), or why it could not be used."""
    try:
        simplices = Delaunay(np.asarray(pts, dtype=np.float64)).simplices
    except QhullError as err:
        code = str(err).split()[0] if str(err).split() else ""
        return f"failed: {type(err).__name__} {code}".rstrip()
    return _repair(pts, simplices)


def _repair(pts: list[Point], guess: NDArray[np.int64]) -> _Mesh | str:
    """The exact Delaunay triangulation from a guess (triangles as index triples, any
    orientation): checked to be a triangulation of the points it uses, its boundary made
    convex, flipped to Delaunay, the points it lacks inserted; or why the guess is not a
    triangulation (a flat triangle, an edge twice, a boundary that is not the convex hull).

    Examples
    --------
    >>> pts = [(0.0, 0.0), (4.0, 0.0), (0.0, 3.0), (4.0, 4.0), (1.0, 1.0)]
    >>> _repair(pts, np.array([(0, 1, 2), (1, 3, 2)])).result("Qhull repaired").truth
    'exact (Qhull repaired: 1 inserted)'
    >>> _repair(pts, np.array([(0, 1, 2), (0, 1, 3)]))
    'output rejected: output has the edge 0 -> 1 twice'
    """
    xy = np.asarray(pts, dtype=np.float64)
    simplices = np.asarray(guess, dtype=np.intp).reshape(-1, 3)
    a, b, c = simplices[:, 0], simplices[:, 1], simplices[:, 2]
    s = orient_signs(xy, a, b, c)
    if (s == 0).any():
        k = int(np.flatnonzero(s == 0)[0])
        return f"output rejected: flat triangle {a[k]} {b[k]} {c[k]}"
    tris = np.column_stack([a, np.where(s > 0, b, c), np.where(s > 0, c, b)]).astype(np.int64)
    mesh = _Mesh(pts)
    problem = mesh.build(tris)
    if problem is None:
        ears = _ears(pts, mesh.hull_cycle())
        if isinstance(ears, str):
            problem = ears
        elif ears:
            mesh = _Mesh(pts)
            mesh.ears = len(ears)
            problem = mesh.build(np.concatenate([tris, np.asarray(ears, dtype=np.int64)]))
    if problem is None:
        cycle = mesh.hull_cycle()
        problem = (
            _not_convex(pts, cycle)
            if len(cycle) == mesh.ghosts
            else f"boundary is {len(cycle)} of {mesh.ghosts} edges: more than one cycle"
        )
    if problem is not None:
        return f"output rejected: {problem}"
    signs, where, _ = mesh.incircle_edges()
    mesh.flip_to_delaunay([(t, i) for t, i in where[signs > 0].tolist()])
    missing = sorted(set(range(len(pts))) - set(np.unique(simplices).tolist()))
    for p in missing:
        mesh.insert(p)
    mesh.inserted = len(missing)
    return mesh


def _not_convex(pts: list[Point], cycle: list[int]) -> str | None:
    """Why the closed polygon ``cycle`` is not a convex polygon traversed once counter-
    clockwise, or None. Exact: every turn strictly left, and exactly one vertex below both
    its neighbours in (y, x) order (a polygon turning left throughout winds once per such
    vertex)."""
    m = len(cycle)
    if m < 3:
        return "boundary has fewer than 3 vertices"
    lows = 0
    for k in range(m):
        p, q, r = cycle[k - 1], cycle[k], cycle[(k + 1) % m]
        if orient(pts[p], pts[q], pts[r]) <= 0:
            return f"boundary does not turn left at point {q}"
        key = (pts[q][1], pts[q][0])
        lows += key < (pts[p][1], pts[p][0]) and key < (pts[r][1], pts[r][0])
    return None if lows == 1 else f"boundary winds {lows} times"


def _ears(pts: list[Point], cycle: list[int]) -> list[Triangle] | str:
    """Triangles that make the counter-clockwise boundary ``cycle`` convex: a Graham scan
    from its lowest-leftmost vertex (a convex one), each reflex vertex cut off as an ear
    ``(prev, next, vertex)``; or why that cannot be done."""
    k = min(range(len(cycle)), key=lambda i: pts[cycle[i]])
    seq = cycle[k:] + cycle[:k] + [cycle[k]]
    out: list[Triangle] = []
    stack = [seq[0]]
    for x in seq[1:]:
        while len(stack) >= 2:
            s = orient(pts[stack[-2]], pts[stack[-1]], pts[x])
            if s > 0:
                break
            if s == 0:
                return f"points {stack[-2]}, {stack[-1]}, {x} collinear on the boundary"
            out.append((stack[-2], x, stack[-1]))
            stack.pop()
        stack.append(x)
    return out


def _incremental(pts: list[Point]) -> _Mesh:
    """Bowyer-Watson from scratch in a biased randomised insertion order."""
    order = _brio(pts)
    a, b = order[0], order[1]
    k = next((i for i in range(2, len(order)) if orient(pts[a], pts[b], pts[order[i]])), None)
    if k is None:
        raise ValueError(f"points {', '.join(map(str, sorted(order[:3])))} are collinear")
    c = order[k]
    mesh = _Mesh(pts)
    first = (a, b, c) if orient(pts[a], pts[b], pts[c]) > 0 else (a, c, b)
    mesh.build(np.asarray([first], dtype=np.int64))
    for p in order[2:k] + order[k + 1 :]:
        mesh.insert(p)
    return mesh


def _brio(pts: list[Point], seed: int = 0) -> list[int]:
    """A biased randomised insertion order (Amenta, Choi and Rote): a random permutation
    cut into rounds of doubling size, each round along a Hilbert curve over the points'
    coordinate ranks (ranks keep every magnitude apart)."""
    n = len(pts)
    xy = np.asarray(pts, dtype=np.float64)
    key = _hilbert(_ranks(xy[:, 0]), _ranks(xy[:, 1]))
    perm = list(range(n))
    random.Random(seed).shuffle(perm)
    ends = [n]
    while ends[-1] > 16:
        ends.append(ends[-1] // 2)
    out: list[int] = []
    lo = 0
    for hi in reversed(ends):
        chunk = perm[lo:hi]
        chunk.sort(key=key.__getitem__)
        out.extend(chunk)
        lo = hi
    return out


def _ranks(values: NDArray[np.float64], bits: int = 16) -> NDArray[np.int64]:
    rank = np.empty(len(values), dtype=np.int64)
    rank[np.argsort(values, kind="stable")] = np.arange(len(values))
    return (rank << bits) // max(1, len(values))


def _hilbert(x: NDArray[np.int64], y: NDArray[np.int64], bits: int = 16) -> list[int]:
    """Distances along the Hilbert curve of order ``bits`` of grid points ``(x, y)``."""
    x, y = x.copy(), y.copy()
    d = np.zeros(len(x), dtype=np.int64)
    side = 1 << bits
    s = side >> 1
    while s > 0:
        rx = (x & s) > 0
        ry = (y & s) > 0
        d += s * s * ((3 * rx) ^ ry)
        flip = ~ry & rx
        x[flip] = side - 1 - x[flip]
        y[flip] = side - 1 - y[flip]
        swap = ~ry
        x[swap], y[swap] = y[swap], x[swap].copy()
        s >>= 1
    return d.tolist()
