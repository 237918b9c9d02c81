"""Ground truth: compare what the robot learned with the exact truth on the true positions.

This is the world side of the wall. The Delaunay triangulation is
:func:`~distorder.world.delaunay.exact_delaunay`: Qhull's (``scipy.spatial.Delaunay``)
triangulation certified by exact orientation and in-circle tests, and repaired exactly
where its floating point went wrong, or, when Qhull fails, an exact incremental
triangulation; :attr:`Verification.truth` says which. The hull is Andrew's monotone chain
with the exact orientation test (:func:`~distorder.world.delaunay.exact_hull`);
``scipy.spatial.ConvexHull`` is only offered for comparison (:func:`qhull_hull`). Patrol
sets are checked against their definition with exact orientation tests.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import ConvexHull, Delaunay, QhullError

from .delaunay import exact_delaunay, exact_hull
from .landmarks import Landmarks
from .predicates import circumcenter_float

__all__ = [
    "Verification",
    "circumcenters",
    "exact_hull",
    "mst_length",
    "on_hull_boundary",
    "path_lower_bound",
    "qhull_hull",
    "same_cycle",
    "true_hull",
    "true_triangles",
    "verify_patrol",
    "verify_triangulation",
]

Triangle = tuple[str, str, str]


@dataclass(frozen=True)
class Verification:
    """The comparison of learned triangles with the ground truth.

    ``matches_qhull`` (the name the CLI's JSON has always used) is true when the learned
    triangles are exactly the exact Delaunay triangles; ``qhull_flips`` counts the flips
    the exact repair of Qhull's output needed; ``truth`` says which truth was used, e.g.
    ``"exact (Qhull confirmed)"`` or ``"exact (incremental; Qhull failed: ...)"``.
    """

    matches_qhull: bool
    missing: list[list[str]]
    extra: list[list[str]]
    hull_matches: bool
    qhull_flips: int
    truth: str

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def true_triangles(landmarks: Landmarks) -> list[Triangle]:
    """The exact Delaunay triangles of the landmarks, as sorted label triples, sorted.

    Examples
    --------
    >>> L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (0.0, 3.0), (4.0, 4.0)])
    >>> true_triangles(L)
    [('l1', 'l2', 'l3'), ('l2', 'l3', 'l4')]
    """
    dt = exact_delaunay(landmarks.points())
    labs = landmarks.labels
    return sorted(tuple(sorted((labs[a], labs[b], labs[c]))) for a, b, c in dt.triangles)  # type: ignore[misc]


def true_hull(landmarks: Landmarks, subset: Iterable[str] | None = None) -> list[str]:
    """Labels of the convex hull of ``subset`` (default all), counter-clockwise, by the
    exact monotone chain (Qhull's ``ConvexHull`` agrees except where it merges nearly
    coincident points; see :func:`qhull_hull`).

    Examples
    --------
    >>> L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (1.0, 1.0), (0.0, 3.0)])
    >>> true_hull(L)
    ['l1', 'l2', 'l4']
    """
    labs = list(landmarks.labels if subset is None else subset)
    pts = [landmarks[lab] for lab in labs]
    return [labs[i] for i in exact_hull(pts)]


def qhull_hull(landmarks: Landmarks) -> list[str]:
    """Labels of the hull vertices as ``scipy.spatial.ConvexHull`` gives them."""
    return [landmarks.labels[i] for i in ConvexHull(landmarks.xy).vertices.tolist()]


def same_cycle(a: Sequence[str], b: Sequence[str]) -> bool:
    """True when ``a`` and ``b`` are the same cyclic order up to rotation and direction."""
    if len(a) != len(b) or set(a) != set(b):
        return False
    if not a:
        return True
    k = list(b).index(a[0])
    rot = list(b[k:]) + list(b[:k])
    return list(a) == rot or list(a) == [rot[0]] + rot[1:][::-1]


def verify_triangulation(
    landmarks: Landmarks, triangles: Iterable[Iterable[str]], hull: Sequence[str] | None = None
) -> Verification:
    """Compare learned triangles (and hull cycle) with the exact Delaunay triangulation.

    Examples
    --------
    >>> L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (0.0, 3.0), (4.0, 4.0)])
    >>> v = verify_triangulation(L, [("l1", "l2", "l3"), ("l1", "l3", "l4")])
    >>> v.matches_qhull, v.missing, v.extra, v.truth
    (False, [['l2', 'l3', 'l4']], [['l1', 'l3', 'l4']], 'exact (Qhull confirmed)')
    """
    dt = exact_delaunay(landmarks.points())
    labs = landmarks.labels
    truth = {tuple(sorted((labs[a], labs[b], labs[c]))) for a, b, c in dt.triangles}
    got = {tuple(sorted(t)) for t in triangles}
    missing = sorted(list(t) for t in truth - got)
    extra = sorted(list(t) for t in got - truth)
    hull_ok = True if hull is None else same_cycle(list(hull), true_hull(landmarks))
    return Verification(not missing and not extra, missing, extra, hull_ok, dt.flips, dt.truth)


def circumcenters(landmarks: Landmarks, triangles: Iterable[Iterable[str]]) -> NDArray[np.float64]:
    """Circumcenters of the given triangles, one row each: exact, then rounded to floats.

    Examples
    --------
    >>> L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)])
    >>> circumcenters(L, [("l1", "l2", "l3")]).tolist()
    [[2.0, 1.5]]
    """
    pts, index = landmarks.points(), landmarks.index
    out = []
    for t in triangles:
        a, b, c = (pts[index(x)] for x in t)
        out.append(circumcenter_float(a, b, c))
    return np.asarray(out, dtype=np.float64).reshape(-1, 2)


def path_lower_bound(landmarks: Landmarks, triangles: Iterable[Iterable[str]]) -> float:
    """A lower bound on the path of any strategy that reaches the circumcenter of every
    Delaunay triangle: the length of a minimum spanning tree over those circumcenters
    (a path through points is a spanning tree of them). A float yardstick, in
    ``O(T log T)`` (:func:`mst_length`).

    Examples
    --------
    >>> L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (0.0, 4.0), (4.0, 4.0), (2.0, 5.0)])
    >>> path_lower_bound(L, true_triangles(L))
    0.5
    """
    return mst_length(circumcenters(landmarks, triangles))


_DENSE = 2000  # up to this many points a complete graph is cheap enough


def mst_length(xy: NDArray[np.float64]) -> float:
    """Length of a Euclidean minimum spanning tree of the rows of ``xy`` (coincident
    points joined at no cost). The tree is a subgraph of the points' Delaunay graph, so
    the MST is taken over Qhull's Delaunay edges (``O(n log n)``); where Qhull cannot
    triangulate (collinear or too few points) or leaves points out, over all pairs (up to
    2,000 points) or a k-nearest-neighbour graph (beyond).

    Examples
    --------
    >>> mst_length(np.array([(0.0, 0.0), (3.0, 0.0), (3.0, 4.0), (3.0, 4.0)]))
    7.0
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import minimum_spanning_tree

    pts = np.unique(np.asarray(xy, dtype=np.float64).reshape(-1, 2), axis=0)
    m = len(pts)
    if m < 2:
        return 0.0
    i, j = _mst_candidates(pts)
    w = np.hypot(pts[i, 0] - pts[j, 0], pts[i, 1] - pts[j, 1])
    w[w == 0] = 1e-300  # distinct points closer than the smallest float: a positive weight
    graph = coo_matrix((w, (i, j)), shape=(m, m)).tocsr()
    return float(minimum_spanning_tree(graph).sum())


def _mst_candidates(pts: NDArray[np.float64]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Pairs of distinct points among which a Euclidean MST lies."""
    m = len(pts)
    if m >= 3:
        try:
            dt = Delaunay(pts)
        except QhullError:
            dt = None
        if dt is not None and not len(dt.coplanar):
            s = dt.simplices
            e = np.concatenate([s[:, [0, 1]], s[:, [1, 2]], s[:, [2, 0]]])
            return e[:, 0], e[:, 1]
    if m <= _DENSE:
        i, j = np.triu_indices(m, 1)
        return i, j
    from scipy.spatial import cKDTree

    # beyond the dense size, only for a point set Qhull cannot triangulate: near neighbours
    # and the chain in sorted order (which keeps the graph connected)
    _, nn = cKDTree(pts).query(pts, k=min(17, m))
    i = np.repeat(np.arange(m), nn.shape[1] - 1)
    j = nn[:, 1:].reshape(-1)
    found = j < m  # a neighbour beyond the float range is reported as index m: none
    chain = np.arange(m - 1)
    return np.concatenate([i[found], chain]), np.concatenate([j[found], chain + 1])


def on_hull_boundary(landmarks: Landmarks, subset: Iterable[str]) -> set[str]:
    """The landmarks of ``subset`` on the boundary of its convex hull (exact)."""
    return set(true_hull(landmarks, subset))


def verify_patrol(
    landmarks: Landmarks, protect: Iterable[str], W: Iterable[str]
) -> dict[str, object]:
    """Check a patrol set against the definition of Section IV-B.

    ``valid``: ``M ⊆ W`` and no landmark of ``M`` on ``∂hull(W)``. ``minimal``: removing any
    single landmark of ``W \\ M`` breaks validity.
    """
    M, Ws = set(protect), set(W)

    def valid(S: set[str]) -> bool:
        return M <= S and len(S) >= 3 and not (M & on_hull_boundary(landmarks, sorted(S)))

    ok = valid(Ws)
    minimal = ok and not any(valid(Ws - {w}) for w in sorted(Ws - M))
    return {"valid": ok, "minimal": minimal}
