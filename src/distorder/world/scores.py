"""Scores of what a robot learned: precision, recall and F1 of edges and hull vertices.

With the ideal sensor the learned triangulation is exact, and every score is exactly 1 (as
:func:`~distorder.world.verify.verify_triangulation` checks). With a noisy sensor
(:mod:`distorder.world.sensors`) a robot learns part of the Delaunay graph and a few wrong
edges; these scores say how much. The truth is the exact Delaunay triangulation, or, for
static transmit offsets ``P_i``, the dual of the multiplicatively weighted Voronoi diagram
(:func:`weighted_dual_edges`): with offsets and no other noise the RSS order is that of the
weighted distances ``d_i * 10^(-P_i / (10 gamma))``, whose cells are bounded by Apollonius
circles. That dual is computed on a raster (approximate: cells thinner than a pixel are
missed), not exactly.

Examples
--------
>>> s = score({("a", "b"), ("b", "c"), ("a", "d")}, {("a", "b"), ("b", "c"), ("c", "d")})
>>> s.precision, s.recall, round(s.f1, 4)
(0.6666666666666666, 0.6666666666666666, 0.6667)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass

import numpy as np

from .landmarks import Landmarks
from .verify import true_hull, true_triangles

__all__ = [
    "Score",
    "boundary_vertices",
    "edges_of_triangles",
    "score",
    "score_learned",
    "weighted_dual_edges",
]

Edge = tuple[str, str]


@dataclass(frozen=True)
class Score:
    """Precision, recall and F1 of a learned set against the truth, with the counts."""

    precision: float
    recall: float
    f1: float
    true_positives: int
    learned: int
    truth: int

    def as_dict(self) -> dict[str, float | int]:
        """The score by name (for JSON)."""
        return asdict(self)


def score(learned: Iterable[object], truth: Iterable[object]) -> Score:
    """Precision ``|L & T| / |L|``, recall ``|L & T| / |T|`` and their harmonic mean, F1.
    An empty set scores 1 against an empty truth, 0 otherwise.

    Examples
    --------
    >>> score([], []).f1, score([], [1]).f1, score([1, 2], [1]).precision
    (1.0, 0.0, 0.5)
    """
    L, T = set(learned), set(truth)
    tp = len(L & T)
    p = tp / len(L) if L else (1.0 if not T else 0.0)
    r = tp / len(T) if T else (1.0 if not L else 0.0)
    f1 = 2 * p * r / (p + r) if p + r > 0 else 0.0
    return Score(p, r, f1, tp, len(L), len(T))


def edges_of_triangles(triangles: Iterable[Sequence[str]]) -> set[Edge]:
    """The edges of triangles, as sorted label pairs.

    Examples
    --------
    >>> sorted(edges_of_triangles([("a", "b", "c")]))
    [('a', 'b'), ('a', 'c'), ('b', 'c')]
    """
    out: set[Edge] = set()
    for t in triangles:
        a, b, c = sorted(t)
        out |= {(a, b), (a, c), (b, c)}
    return out


def boundary_vertices(triangles: Iterable[Sequence[str]]) -> set[str]:
    """The vertices of edges in exactly one triangle: the hull vertices of a triangulation
    of a disk, and a robust stand-in for them when noisy triangles do not tile one.

    Examples
    --------
    >>> sorted(boundary_vertices([("a", "b", "c"), ("b", "c", "d")]))
    ['a', 'b', 'c', 'd']
    """
    count: dict[Edge, int] = {}
    for t in triangles:
        for e in edges_of_triangles([t]):
            count[e] = count.get(e, 0) + 1
    return {v for e, k in count.items() if k == 1 for v in e}


def score_learned(landmarks: Landmarks, triangles: Iterable[Sequence[str]]) -> dict[str, Score]:
    """Edges (against the exact Delaunay graph), triangles (against the exact Delaunay
    triangles) and hull vertices (against the exact hull) of learned ``triangles``.

    The edges can all be right while a triangle is not: three Delaunay edges about a
    landmark of degree three bound a triangle that is not a face.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> L = default_landmarks()
    >>> s = score_learned(L, true_triangles(L))
    >>> s["edges"].f1, s["triangles"].f1, s["hull"].f1
    (1.0, 1.0, 1.0)
    """
    tris = [tuple(sorted(t)) for t in triangles]
    truth = true_triangles(landmarks)
    return {
        "edges": score(edges_of_triangles(tris), edges_of_triangles(truth)),
        "triangles": score(tris, [tuple(sorted(t)) for t in truth]),
        "hull": score(boundary_vertices(tris), true_hull(landmarks)),
    }


def weighted_dual_edges(
    landmarks: Landmarks, offsets: Sequence[float], gamma: float, *, pixels: int = 800
) -> set[Edge]:
    """Adjacency of the multiplicatively weighted Voronoi cells (cell ``i``: where
    ``d_i * 10^(-P_i / (10 gamma))`` is least, i.e. the RSS ``P_i - 10 gamma log10 d_i``
    is greatest), on a ``pixels x pixels`` raster of the landmarks' box grown by half its
    size each way; two cells are adjacent when they meet at neighbouring pixels.
    Approximate (a raster, not exact arithmetic). With zero offsets it is the Delaunay
    graph, less edges whose Voronoi edge is shorter than a pixel or outside the box.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> L = default_landmarks()
    >>> dual = weighted_dual_edges(L, [0.0] * len(L), 2.5, pixels=400)
    >>> dual <= edges_of_triangles(true_triangles(L))
    True
    """
    xy = np.asarray(landmarks.points(), dtype=float)
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    pad = 0.5 * (hi - lo)
    xs = np.linspace(lo[0] - pad[0], hi[0] + pad[0], pixels)
    ys = np.linspace(lo[1] - pad[1], hi[1] + pad[1], pixels)
    w = np.asarray(offsets, dtype=float) / (10.0 * gamma)  # log10 of the weights
    best = np.full((pixels, pixels), -np.inf)
    cell = np.zeros((pixels, pixels), dtype=np.int64)
    for i, (x, y) in enumerate(xy):
        d2 = (xs[None, :] - x) ** 2 + (ys[:, None] - y) ** 2
        val = w[i] - 0.5 * np.log10(np.maximum(d2, 1e-300))
        better = val > best
        best[better] = val[better]
        cell[better] = i
    labs = landmarks.labels
    out: set[Edge] = set()
    for a, b in ((cell[:, 1:], cell[:, :-1]), (cell[1:, :], cell[:-1, :])):
        diff = a != b
        for i, j in set(zip(a[diff].tolist(), b[diff].tolist(), strict=True)):
            u, v = labs[i], labs[j]
            out.add((u, v) if u < v else (v, u))
    return out
