"""Exact nearest-landmark queries: readings that cost what is read.

A strategy reads the first few labels of a reading, now and then the last, rarely all.
:func:`reading_at` returns a :class:`~distorder.robot.sensor.Reading` computed on demand at a
point ``p = (X / W, Y / W)`` of the world's integer frame (:class:`PointSource`):

* its first ``k`` labels by an exact ``k``-nearest query. A KD-tree on the float
  coordinates (scipy's ``cKDTree``) proposes ``m > k`` candidates; their exact squared
  distances ``(X - x_i W)^2 + (Y - y_i W)^2`` order them, ties in index order, as
  :func:`~distorder.world.frame.rank` does. The floats only filter: every landmark the tree
  did not return has a float distance at least the largest one returned, ``d_m``, so its true
  distance is at least ``T = d_m - eps`` where ``eps`` bounds the rounding of a float
  distance (below). The candidates whose *exact* distance is below ``T`` — an exact integer
  comparison with the rational ``T`` — are therefore the nearest landmarks of all, whole
  groups of equidistant ones included: the certificate that no excluded landmark is nearer.
  If fewer than ``k`` pass, ``m`` doubles (at ``m = n``, the full exact sort).
* its last labels the same way, the candidates the farthest by float distance (the farthest
  landmark is a vertex of the hull; a vectorised pass over all of them finds it).
* the comparison of two labels from their two exact squared distances.

The rounding bound: a float distance ``fl(|fl(p) - l|)`` differs from ``|p - l|`` by at most
a few units in the last place of ``|p| + |l|`` (the rounding of ``p`` to floats, of the
differences, the squares, the sum and the square root); ``eps = 2**-40 (|p|_1 + max|l|_1)``
is thousands of times larger. Near-degenerate sets (coordinates a few ulps apart) only make
the certificate fail more often, and the query fall back to more candidates, then to all.

Examples
--------
>>> from distorder.world.frame import Frame
>>> f = Frame(("a", "b", "c", "d"), (0, 8, 2, 9), (0, 0, 6, 9), 2)
>>> r = reading_at(f, 4, 0, 1)  # the world point (2, 0): equidistant from a and b
>>> r.first, r.head(2), r.last, r.equidistant("a", "b"), r.closer("c", "d")
('a', ('a', 'b'), 'd', True, True)
>>> r == reading_at(f, 8, 0, 2)  # the same point
True
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from ..robot.sensor import Reading
from .frame import Frame, normalise, rank

__all__ = ["EPS", "NearestIndex", "PointSource", "index_of", "reading_at"]

EPS = 2.0**-40
"""Relative bound (of ``|p|_1 + max|l|_1``) on the error of a float distance, generously."""

_BRUTE = 256  # at most this many landmarks: sort them all (as fast as a query)
_NO_TIES: frozenset[int] = frozenset()
_BY_FRAME: dict[int, NearestIndex] = {}


class NearestIndex:
    """The landmarks of a frame, in a KD-tree of floats (to filter) and as exact integers
    (to decide); one per frame, shared by every reading taken in it (:func:`index_of`).

    Examples
    --------
    >>> from distorder.world.frame import Frame
    >>> idx = NearestIndex(Frame(("a", "b", "c"), (0, 4, 1), (0, 0, 3), 1))
    >>> len(idx), idx.index["c"]
    (3, 2)
    """

    def __init__(self, frame: Frame) -> None:
        self.labels: tuple[str, ...] = frame.labels
        self.index: dict[str, int] = {lab: i for i, lab in enumerate(frame.labels)}
        self.ix, self.iy, self.scale = frame.ix, frame.iy, frame.scale
        # world coordinates, exactly (a frame integer is a float times a power of two)
        self.xy: NDArray[np.float64] = np.array(
            [[x / frame.scale, y / frame.scale] for x, y in zip(frame.ix, frame.iy, strict=True)],
            dtype=np.float64,
        ).reshape(-1, 2)
        self.span: float = float(np.abs(self.xy).sum(axis=1).max()) if len(self.xy) else 0.0
        self.x: NDArray[np.float64] = np.ascontiguousarray(self.xy[:, 0])
        self.y: NDArray[np.float64] = np.ascontiguousarray(self.xy[:, 1])
        # the same as Python floats, for one comparison at a time (no numpy scalar)
        self.xs: list[float] = self.x.tolist()
        self.ys: list[float] = self.y.tolist()
        self.label_array: NDArray[np.object_] = np.array(self.labels, dtype=object)
        self._tree: cKDTree | None = None
        self._grid: tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]] | None = None

    def __len__(self) -> int:
        return len(self.labels)

    @property
    def tree(self) -> cKDTree:
        """The KD-tree of the float coordinates (built on first use)."""
        if self._tree is None:
            self._tree = cKDTree(self.xy)
        return self._tree

    def _cells(self) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]]:
        """A grid of about 64 landmarks a cell: the landmark indices sorted by cell, the
        start of each non-empty cell in them (and the end), and each cell's bounding box
        ``(x0, x1, y0, y1)`` of its landmarks."""
        if self._grid is None:
            xy, n = self.xy, len(self.xy)
            g = max(1, math.isqrt(n // 64))
            lo, hi = xy.min(axis=0), xy.max(axis=0)
            span = np.where(hi > lo, hi - lo, 1.0)
            c = np.clip(((xy - lo) / span * g).astype(np.intp), 0, g - 1)
            cell = c[:, 0] * g + c[:, 1]
            order = np.argsort(cell, kind="stable")
            counts = np.bincount(cell, minlength=g * g)
            starts = np.concatenate(([0], np.cumsum(counts)))[:-1]
            used = np.flatnonzero(counts)
            first = starts[used]
            sx, sy = xy[order, 0], xy[order, 1]
            box = np.stack(
                [
                    np.minimum.reduceat(sx, first),
                    np.maximum.reduceat(sx, first),
                    np.minimum.reduceat(sy, first),
                    np.maximum.reduceat(sy, first),
                ],
                axis=1,
            )
            bounds = np.concatenate((first, [n]))
            self._grid = (order, bounds, box)
        return self._grid

    def farthest(
        self, qx: float, qy: float, m: int
    ) -> tuple[NDArray[np.intp], NDArray[np.float64], float]:
        """At least ``m`` candidates for the landmarks farthest from ``(qx, qy)``: their
        indices, float distances, and a float ``low`` such that every other landmark is at
        most ``low`` away (up to a float distance's rounding). Cells of the grid are taken
        by decreasing farthest corner of their box, until ``m`` of the landmarks gathered are
        at least as far as the next cell's farthest corner."""
        order, bounds, box = self._cells()
        dx = np.maximum(np.abs(box[:, 0] - qx), np.abs(box[:, 1] - qx))
        dy = np.maximum(np.abs(box[:, 2] - qy), np.abs(box[:, 3] - qy))
        ub = np.hypot(dx, dy)
        cells = np.argsort(-ub, kind="stable")
        got_i: list[NDArray[np.intp]] = []
        got_d: list[NDArray[np.float64]] = []
        xy = self.xy
        for j, c in enumerate(cells.tolist()):
            idx = order[bounds[c] : bounds[c + 1]]
            d = np.hypot(xy[idx, 0] - qx, xy[idx, 1] - qy)
            got_i.append(idx)
            got_d.append(d)
            if j + 1 == len(cells):
                return np.concatenate(got_i), np.concatenate(got_d), -math.inf
            low = float(ub[cells[j + 1]])
            if sum(int(np.count_nonzero(x >= low)) for x in got_d) >= m:
                return np.concatenate(got_i), np.concatenate(got_d), low
        raise AssertionError("unreachable: the last cell returns")  # pragma: no cover


def index_of(frame: Frame) -> NearestIndex:
    """The :class:`NearestIndex` of ``frame``, built once and kept while the frame lives."""
    key = id(frame)
    idx = _BY_FRAME.get(key)
    if idx is None:
        idx = _BY_FRAME[key] = NearestIndex(frame)
        weakref.finalize(frame, _BY_FRAME.pop, key, None)
    return idx


def reading_at(frame: Frame, X: int, Y: int, W: int) -> Reading:
    """The reading of all landmarks of ``frame`` at the frame point ``(X/W, Y/W)``,
    computed on demand (see the module docstring)."""
    return Reading._lazy(PointSource(index_of(frame), X, Y, W))


class PointSource:
    """The exact reading at one point, computed as far as it is asked for
    (:class:`~distorder.robot.sensor.Source`): first labels, last labels, comparisons.

    Examples
    --------
    >>> from distorder.world.frame import Frame
    >>> s = PointSource(NearestIndex(Frame(("a", "b", "c"), (0, 4, 1), (0, 0, 3), 1)), 1, 1, 1)
    >>> s.prefix(1), s.suffix(1), s.compare("a", "c"), s.sort(["b", "c", "a"])
    ((('a', 'c', 'b'), frozenset()), (('a', 'c', 'b'), frozenset()), -1, ['a', 'c', 'b'])
    """

    __slots__ = ("_at", "_X", "_Y", "_W", "_q", "_d")

    def __init__(self, at: NearestIndex, X: int, Y: int, W: int) -> None:
        self._at = at
        self._X, self._Y, self._W = normalise(X, Y, W)
        self._q: tuple[float, float, float] | None = None
        self._d: dict[int, float] | None = None  # float distances compared (to filter)

    def __len__(self) -> int:
        return len(self._at)

    def __contains__(self, label: object) -> bool:
        return label in self._at.index

    def lean(self) -> PointSource:
        """The same point without the distances compared at it (what a memory keeps): a
        copy of its own, which later comparisons on this one do not fill."""
        out = PointSource.__new__(PointSource)
        out._at, out._X, out._Y, out._W, out._q = self._at, self._X, self._Y, self._W, self._q
        out._d = None  # (made at its first comparison: a memory keeps many)
        return out

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, PointSource):
            return NotImplemented
        return (
            self._at is other._at
            and self._X == other._X
            and self._Y == other._Y
            and self._W == other._W
        )

    __hash__ = None  # type: ignore[assignment]

    # -- exact -------------------------------------------------------------------------------
    def _g(self, i: int) -> int:
        """``W^2`` times the squared frame distance to landmark ``i``: exact."""
        at, W = self._at, self._W
        return (self._X - at.ix[i] * W) ** 2 + (self._Y - at.iy[i] * W) ** 2

    def _i(self, label: str) -> int:
        try:
            return self._at.index[label]
        except KeyError:
            raise KeyError(f"label {label!r} is not in this reading") from None

    def _labelled(
        self, idx: list[int], ties: Iterable[int]
    ) -> tuple[tuple[str, ...], frozenset[int]]:
        labels = self._at.labels
        t = frozenset(ties)
        return tuple([labels[i] for i in idx]), t if t else _NO_TIES

    def _exact_sort(self, idx: list[int]) -> tuple[list[int], set[int]]:
        """Landmarks ``idx`` in exact reading order (ties in index order) and the 1-based
        tied positions among them: exact integers throughout."""
        ix, iy, X, Y, W = self._at.ix, self._at.iy, self._X, self._Y, self._W
        keyed = sorted([((X - ix[i] * W) ** 2 + (Y - iy[i] * W) ** 2, i) for i in idx])
        return [i for _, i in keyed], {
            p for p in range(1, len(keyed)) if keyed[p - 1][0] == keyed[p][0]
        }

    def _arrange(
        self, idx: NDArray[np.intp], dist: NDArray[np.float64], eps: float
    ) -> tuple[list[int], set[int], NDArray[np.bool_]]:
        """Landmarks ``idx`` with float distances ``dist`` in exact reading order.

        Sorted by float distance, two neighbours more than ``2 eps`` apart are in the right
        order (each float is within ``eps`` of the truth); a run of neighbours closer than
        that is sorted by exact distances (ties in index order), and only there can two be
        tied. Returns the order, the tied positions (1-based) and, for each position, whether
        it ends a run: whether everything up to it is certainly nearer than the rest."""
        o = np.argsort(dist, kind="stable")
        idx, dist = idx[o], dist[o]
        out: list[int] = idx.tolist()
        ends = np.ones(len(out), dtype=bool)
        close = np.flatnonzero(dist[1:] - dist[:-1] <= 2 * eps)
        ends[close] = False
        return out, self._runs(out, close.tolist()), ends

    def _runs(self, out: list[int], close: list[int]) -> set[int]:
        """Sort exactly the runs of ``out`` whose neighbours are close in floats (``p`` in
        ``close``: positions ``p`` and ``p + 1``); their tied positions (1-based)."""
        ties: set[int] = set()
        k, m = 0, len(close)
        while k < m:
            lo = hi = close[k]
            while k + 1 < m and close[k + 1] == hi + 1:
                k += 1
                hi += 1
            k += 1
            # positions lo .. hi + 1 form a run: sort it exactly
            run, tied = self._exact_sort(out[lo : hi + 2])
            out[lo : hi + 2] = run
            ties.update(lo + p for p in tied)
        return ties

    def _full(self) -> tuple[tuple[str, ...], frozenset[int]]:
        """The whole reading."""
        q = self._point()
        if q is None:
            return self._labelled(*rank([self._g(i) for i in range(len(self._at))]))
        at = self._at
        dist = np.hypot(at.x - q[0], at.y - q[1])
        o = np.argsort(dist, kind="stable")
        dist = dist[o]
        close = np.flatnonzero(dist[1:] - dist[:-1] <= 2 * q[2])
        names: list[str] = at.label_array[o].tolist()
        if not len(close):
            return tuple(names), _NO_TIES
        # runs of neighbours close in floats: sorted exactly
        out: list[int] = o.tolist()
        near = close.tolist()
        ties = self._runs(out, near)
        labels = at.labels
        for p in near:
            names[p], names[p + 1] = labels[out[p]], labels[out[p + 1]]
        return tuple(names), frozenset(ties) if ties else _NO_TIES

    # -- floats, to filter -------------------------------------------------------------------
    def _point(self) -> tuple[float, float, float] | None:
        """The point in world floats and the error bound of a float distance from it, or
        None if it does not fit a float (then every query sorts exactly)."""
        if self._q is None:
            d = self._W * self._at.scale
            try:
                qx, qy = self._X / d, self._Y / d
            except OverflowError:
                return None
            eps = EPS * (abs(qx) + abs(qy) + self._at.span) + 2.0**-1000
            if not math.isfinite(eps):
                return None
            self._q = (qx, qy, eps)
        return self._q

    # -- the queries of a Source ---------------------------------------------------------------
    def prefix(self, k: int) -> tuple[tuple[str, ...], frozenset[int]]:
        """The first labels (at least ``min(k, n)``, whole groups) and their ties."""
        return self._end(k, nearest=True)

    def suffix(self, k: int) -> tuple[tuple[str, ...], frozenset[int]]:
        """The last labels (at least ``min(k, n)``, whole groups) and their ties."""
        return self._end(k, nearest=False)

    def _end(self, k: int, nearest: bool) -> tuple[tuple[str, ...], frozenset[int]]:
        """The first (or last) labels, certified (see the module docstring)."""
        n = len(self._at)
        q = self._point() if k < n and n > _BRUTE else None
        if q is None:
            return self._full()
        qx, qy, eps = q
        m = max(2 * k, 16)
        while 2 * m < n:
            if nearest:  # every landmark not returned is at least dist[-1] - eps away
                dist, cand = self._at.tree.query((qx, qy), m)
                bound = float(dist[-1])
            else:  # no landmark left out is farther than bound + eps
                cand, dist, bound = self._at.farthest(qx, qy, m)
            out, ties, ends = self._arrange(cand, dist, eps)
            ds = np.sort(dist)
            # the certified part ends (or starts) at a decided position beyond 2 eps of
            # the bound
            if nearest:
                ok = np.flatnonzero(ends & (ds < bound - 2 * eps))
                cut = int(ok[-1]) + 1 if len(ok) else 0
                if cut >= k and cut:
                    return self._labelled(out[:cut], (p for p in ties if p < cut))
            else:
                ok = np.flatnonzero(ends[:-1] & (ds[1:] > bound + 2 * eps))
                cut = int(ok[0]) + 1 if len(ok) else len(out)
                if len(out) - cut >= max(k, 1):
                    return self._labelled(out[cut:], (p - cut for p in ties if p > cut))
            m *= 2
        return self._full()

    def compare(self, a: str, b: str) -> int:
        """-1, 0 or 1 as ``a`` is closer than, as far as, or farther than ``b``: by their
        float distances where these are more than twice their error bound apart, else by
        the exact squared distances (a strategy compares the same few labels many times:
        the float distances are kept)."""
        i, j = self._i(a), self._i(b)
        q = self._q if self._q is not None else self._point()
        if q is not None:
            d = self._d
            if d is None:
                d = self._d = {}
            da = d.get(i)
            if da is None:
                at = self._at
                da = d[i] = math.hypot(at.xs[i] - q[0], at.ys[i] - q[1])
            db = d.get(j)
            if db is None:
                at = self._at
                db = d[j] = math.hypot(at.xs[j] - q[0], at.ys[j] - q[1])
            if abs(da - db) > 2 * q[2]:
                return -1 if da < db else 1
        ga, gb = self._g(i), self._g(j)
        return (ga > gb) - (ga < gb)

    def sort(self, labels: Iterable[str]) -> list[str]:
        """``labels`` in reading order."""
        idx = [self._i(lab) for lab in labels]
        q = self._point()
        labs = self._at.labels
        if q is None or len(idx) < 2:
            return [labs[i] for i in self._exact_sort(idx)[0]]
        xy = self._at.xy
        a = np.array(idx, dtype=np.intp)
        out, _, _ = self._arrange(a, np.hypot(xy[a, 0] - q[0], xy[a, 1] - q[1]), q[2])
        return [labs[i] for i in out]
