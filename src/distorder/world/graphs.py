"""The truth about proximity graphs and routes, on the world side (exact integers).

What the robot learns with :mod:`distorder.robot.strategies.graphs` is checked here against
the definitions, decided on the world's exact integer frame: squared distances are
integers, so every comparison is exact. Candidates for the Gabriel graph, the relative
neighbourhood graph and the Euclidean minimum spanning tree are the Delaunay edges, which
contain all three (``EMST ⊆ RNG ⊆ GG ⊆ DT``, Jaromczyk & Toussaint 1992).

Examples
--------
>>> from distorder.world import Landmarks
>>> L = Landmarks.from_points([(0, 0), (4, 0), (1, 1)])
>>> dt = [("l1", "l2"), ("l1", "l3"), ("l2", "l3")]
>>> true_gabriel_graph(L, dt), true_emst(L, dt)
([('l1', 'l3'), ('l2', 'l3')], [('l1', 'l3'), ('l2', 'l3')])
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass

from .landmarks import Landmarks
from .world import World

__all__ = [
    "GraphCheck",
    "check_graph",
    "route_metrics",
    "true_emst",
    "true_gabriel_graph",
    "true_nearest_neighbour_graph",
    "true_rng",
]

Edge = tuple[str, str]


def _exact(landmarks: Landmarks) -> tuple[dict[str, int], list[int], list[int], tuple[str, ...]]:
    """Label -> index, and the integer coordinates and labels of the world's exact frame."""
    f = World(landmarks, check=False).frame
    return {lab: i for i, lab in enumerate(f.labels)}, list(f.ix), list(f.iy), f.labels


def _d2(ix: list[int], iy: list[int], i: int, j: int) -> int:
    return (ix[i] - ix[j]) ** 2 + (iy[i] - iy[j]) ** 2


def _edge(a: str, b: str) -> Edge:
    return (a, b) if a < b else (b, a)


def true_nearest_neighbour_graph(landmarks: Landmarks) -> list[Edge]:
    """Each landmark joined to its nearest neighbour (exact; ``O(n^2)``)."""
    index, ix, iy, labs = _exact(landmarks)
    n = len(labs)
    out = set()
    for i in range(n):
        j = min((k for k in range(n) if k != i), key=lambda k: _d2(ix, iy, i, k))
        out.add(_edge(labs[i], labs[j]))
    return sorted(out)


def true_gabriel_graph(landmarks: Landmarks, delaunay_edges: Iterable[Edge]) -> list[Edge]:
    """Delaunay edges ``AB`` whose diametral circle holds no other landmark: ``C`` is
    inside iff ``∠ACB`` is obtuse, iff ``(A - C) · (B - C) < 0`` (exact)."""
    index, ix, iy, _ = _exact(landmarks)
    n = len(ix)
    out = []
    for a, b in delaunay_edges:
        i, j = index[a], index[b]
        if all(
            (ix[i] - ix[k]) * (ix[j] - ix[k]) + (iy[i] - iy[k]) * (iy[j] - iy[k]) > 0
            for k in range(n)
            if k != i and k != j
        ):
            out.append(_edge(a, b))
    return sorted(out)


def true_rng(landmarks: Landmarks, delaunay_edges: Iterable[Edge]) -> list[Edge]:
    """Delaunay edges ``AB`` with no ``C`` such that ``max(|AC|, |BC|) < |AB|`` (exact)."""
    index, ix, iy, _ = _exact(landmarks)
    n = len(ix)
    out = []
    for a, b in delaunay_edges:
        i, j = index[a], index[b]
        dab = _d2(ix, iy, i, j)
        if not any(
            max(_d2(ix, iy, i, k), _d2(ix, iy, j, k)) < dab for k in range(n) if k != i and k != j
        ):
            out.append(_edge(a, b))
    return sorted(out)


def true_emst(landmarks: Landmarks, delaunay_edges: Iterable[Edge]) -> list[Edge]:
    """The Euclidean minimum spanning tree (Kruskal over the Delaunay edges, exact integer
    weights; unique in general position up to equal edge lengths, which it breaks by
    label)."""
    index, ix, iy, labs = _exact(landmarks)
    edges = sorted((_d2(ix, iy, index[a], index[b]), _edge(a, b)) for a, b in delaunay_edges)
    parent = {lab: lab for lab in labs}

    def root(x: str) -> str:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    out = []
    for _, (a, b) in edges:
        ra, rb = root(a), root(b)
        if ra != rb:
            parent[ra] = rb
            out.append((a, b))
    return sorted(out)


@dataclass(frozen=True)
class GraphCheck:
    """A learned graph against the truth: equal or not, the edges that differ, precision
    and recall."""

    matches: bool
    missing: list[Edge]
    extra: list[Edge]
    precision: float
    recall: float

    def as_dict(self) -> dict[str, object]:
        """JSON-ready fields (edges as lists)."""
        d = asdict(self)
        d["missing"] = [list(e) for e in self.missing]
        d["extra"] = [list(e) for e in self.extra]
        return d


def check_graph(learned: Iterable[Edge], truth: Iterable[Edge]) -> GraphCheck:
    """Compare learned edges with the true ones: ``matches``, ``missing``, ``extra``,
    ``precision``, ``recall``.

    Examples
    --------
    >>> c = check_graph([("a", "b")], [("a", "b"), ("b", "c")])
    >>> c.matches, c.recall
    (False, 0.5)
    """
    got = {_edge(*e) for e in learned}
    true = {_edge(*e) for e in truth}
    hit = len(got & true)
    return GraphCheck(
        matches=got == true,
        missing=sorted(true - got),
        extra=sorted(got - true),
        precision=hit / len(got) if got else 1.0,
        recall=hit / len(true) if true else 1.0,
    )


def route_metrics(
    landmarks: Landmarks, route: Sequence[str], delaunay_edges: Iterable[Edge]
) -> dict[str, float]:
    """The world's measures of a route: its ``length``, the ``straight`` distance between
    its ends and the ``shortest_in_graph`` path between them along the Delaunay edges
    (Dijkstra; floats, for reporting).

    Examples
    --------
    >>> from distorder.world import Landmarks
    >>> L = Landmarks.from_points([(0, 0), (3, 0), (3, 4)])
    >>> m = route_metrics(L, ["l1", "l2", "l3"], [("l1", "l2"), ("l2", "l3"), ("l1", "l3")])
    >>> m["length"], m["straight"], m["shortest_in_graph"]
    (7.0, 5.0, 5.0)
    """

    def dist(a: str, b: str) -> float:
        return math.dist(landmarks[a], landmarks[b])

    length = float(sum(dist(u, v) for u, v in zip(route, route[1:], strict=False)))
    s, t = route[0], route[-1]
    nbrs: dict[str, list[str]] = {}
    for a, b in delaunay_edges:
        nbrs.setdefault(a, []).append(b)
        nbrs.setdefault(b, []).append(a)
    best = {s: 0.0}
    heap = [(0.0, s)]
    while heap:
        d, u = heapq.heappop(heap)
        if u == t:
            break
        if d > best[u]:
            continue
        for v in nbrs.get(u, ()):
            nd = d + dist(u, v)
            if nd < best.get(v, math.inf):
                best[v] = nd
                heapq.heappush(heap, (nd, v))
    return {"length": length, "straight": dist(s, t), "shortest_in_graph": best.get(t, math.inf)}
