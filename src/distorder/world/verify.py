"""Ground truth: compare what the robot learned with Qhull on the true positions.

This is the world side of the wall. The Delaunay triangulation comes from
``scipy.spatial.Delaunay`` (Qhull), certified by exact in-circle tests (and repaired by
exact flips if Qhull's floating point got an edge wrong: see
:mod:`distorder.world.delaunay`); the hull from ``scipy.spatial.ConvexHull`` checked against an
exact monotone chain; patrol sets against their definition with exact orientation tests.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass

import numpy as np
from scipy.spatial import ConvexHull

from .delaunay import exact_delaunay
from .landmarks import Landmarks
from .predicates import orient

Triangle = tuple[str, str, str]


@dataclass(frozen=True)
class Verification:
    """The comparison of learned triangles with the ground truth."""

    matches_qhull: bool
    missing: list[list[str]]
    extra: list[list[str]]
    hull_matches: bool
    qhull_flips: int

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def true_triangles(landmarks: Landmarks) -> list[Triangle]:
    """The exact Delaunay triangles of the landmarks, as sorted label triples, sorted."""
    dt = exact_delaunay(landmarks.points())
    labs = landmarks.labels
    return sorted(tuple(sorted((labs[a], labs[b], labs[c]))) for a, b, c in dt.triangles)  # type: ignore[misc]


def exact_hull(points: Sequence[tuple[float, float]]) -> list[int]:
    """Indices of the convex hull vertices, counter-clockwise (Andrew's monotone chain with
    the exact orientation predicate; points in general position)."""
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


def true_hull(landmarks: Landmarks, subset: Iterable[str] | None = None) -> list[str]:
    """Labels of the convex hull of ``subset`` (default all), counter-clockwise, by the
    exact monotone chain (Qhull's ``ConvexHull`` agrees except where it merges nearly
    coincident points; see :func:`qhull_hull`)."""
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
    """Compare learned triangles (and hull cycle) with the exact Delaunay triangulation."""
    dt = exact_delaunay(landmarks.points())
    labs = landmarks.labels
    truth = {tuple(sorted((labs[a], labs[b], labs[c]))) for a, b, c in dt.triangles}
    got = {tuple(sorted(t)) for t in triangles}
    missing = sorted(list(t) for t in truth - got)
    extra = sorted(list(t) for t in got - truth)
    hull_ok = True if hull is None else same_cycle(list(hull), true_hull(landmarks))
    return Verification(not missing and not extra, missing, extra, hull_ok, dt.flips)


def circumcenters(landmarks: Landmarks, triangles: Iterable[Iterable[str]]) -> np.ndarray:
    """Float circumcenters of the given triangles, one row each."""
    from .predicates import circumcenter, exact

    out = []
    for t in triangles:
        a, b, c = (exact(landmarks[x]) for x in t)
        o = circumcenter(a, b, c)
        out.append((float(o[0]), float(o[1])))
    return np.asarray(out, dtype=np.float64).reshape(-1, 2)


def path_lower_bound(landmarks: Landmarks, triangles: Iterable[Iterable[str]]) -> float:
    """A lower bound on the path of any strategy that reaches the circumcenter of every
    Delaunay triangle: the length of a minimum spanning tree over those circumcenters
    (a path through points is a spanning tree of them)."""
    from scipy.sparse.csgraph import minimum_spanning_tree
    from scipy.spatial.distance import pdist, squareform

    pts = circumcenters(landmarks, triangles)
    if len(pts) < 2:
        return 0.0
    d = squareform(pdist(pts))
    # coincident circumcenters (cocircular triangles cannot occur, but be safe): tiny weight
    d[d == 0] = 1e-300
    np.fill_diagonal(d, 0.0)
    return float(minimum_spanning_tree(d).sum())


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
