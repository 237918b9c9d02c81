"""Proximity graphs the robot learns from readings, and routes on the learned map.

Besides the Delaunay triangulation, three classical proximity graphs are decided by
readings the robot can take, and each is a subgraph of the Delaunay graph
(Jaromczyk & Toussaint, *Relative neighborhood graphs and their relatives*, Proc. IEEE 80,
1992: ``NN ⊆ EMST ⊆ RNG ⊆ GG ⊆ DT``):

* **Nearest-neighbour graph.** At landmark ``A`` (reached by ``TOWARD(A)``, which ends
  exactly there) the reading starts with ``A`` itself; its second label is ``A``'s nearest
  neighbour. No other landmark is tied with it: validation refuses a landmark equidistant
  from two others.
* **Gabriel graph.** ``AB`` is a Gabriel edge iff the circle with diameter ``AB`` holds no
  other landmark, iff at the midpoint of ``AB`` (the circle's center, reached exactly by
  Algorithm 1's motion) no landmark comes before ``A`` and ``B``: the reading's first
  group is ``{A, B}``.
* **Relative neighbourhood graph.** ``AB`` is an RNG edge iff no ``C`` has
  ``max(|AC|, |BC|) < |AB|``. The reading at ``A`` orders the distances from ``A``, so
  ``|AC| < |AB|`` iff ``C`` comes before ``B`` there; likewise at ``B``. The test compares
  only intervals with a common endpoint — the paper's question in Section V.

The Euclidean minimum spanning tree is *not* decided by such comparisons: two sets can give
the same reading at every landmark and have different trees (see
:func:`emst_is_not_local` and ``docs/graphs.md``).

Routes (Section V of the paper asks how a robot that "can only compare length of intervals
that have a common endpoint" plans paths): on a Delaunay triangulation every landmark
``u ≠ B`` has a neighbour strictly closer to ``B`` (Bose & Morin, *Online routing in
triangulations*, SIAM J. Comput. 33, 2004, Lemma 1), so any rule that always steps to a
neighbour closer to ``B`` arrives, in at most ``n - 1`` hops since the distance to ``B``
falls at every hop. Two such rules, each a comparison with a common endpoint:

* ``greedy``: the neighbour the reading remembered at ``B`` ranks nearest to ``B``;
* ``short``: of the neighbours closer to ``B`` than ``u`` (reading at ``B``), the one
  nearest to ``u`` (the reading the robot takes standing at ``u``).

Examples
--------
>>> from distorder.world import World, default_landmarks
>>> from distorder.robot.strategies import learn
>>> robot = World(default_landmarks()).robot(keep_trajectory=False)
>>> res = learn(robot, "walk")
>>> at = LandmarkReadings(robot)
>>> len(nearest_neighbour_graph(at)) > 0
True
>>> route(robot, res.edges, "A", "K", at=at)[0]
'A'
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from .. import Equidistant, Robot
from ..sensor import Reading
from .result import edge

__all__ = [
    "ROUTING_RULES",
    "LandmarkReadings",
    "emst_is_not_local",
    "gabriel_graph",
    "nearest_neighbour_graph",
    "relative_neighbourhood_graph",
    "route",
]

Edge = tuple[str, str]
ROUTING_RULES = ("greedy", "short")


class LandmarkReadings:
    """The full reading at each landmark, taken once: ``TOWARD(A)`` and sense there (one
    navigation per landmark not yet visited), then remembered.

    Parameters
    ----------
    robot
        The robot that takes them.
    known
        Readings already taken at landmarks (label -> reading), for free.
    """

    def __init__(self, robot: Robot, known: Mapping[str, Reading] | None = None) -> None:
        self.robot = robot
        self.readings: dict[str, Reading] = dict(known or {})
        self.visits = 0  # navigations spent here

    def __getitem__(self, label: str) -> Reading:
        r = self.readings.get(label)
        if r is None:
            with self.robot.navigation(f"at {label}"):
                self.robot.toward(label, track=(label,))
                r = self.robot.sense()
            self.visits += 1
            self.readings[label] = r
        return r

    def __contains__(self, label: object) -> bool:
        return label in self.readings


def nearest_neighbour_graph(at: LandmarkReadings) -> list[Edge]:
    """The nearest-neighbour graph: each landmark joined to the second label of the reading
    taken at it (see the module docstring). Edges sorted, each a sorted pair.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> w = World(Landmarks.from_points([(0, 0), (1, 0.3), (5, 1.1), (7, 0.2)]))
    >>> nearest_neighbour_graph(LandmarkReadings(w.robot()))
    [('l1', 'l2'), ('l3', 'l4')]
    """
    out = set()
    for a in at.robot.labels:
        r = at[a]
        out.add(edge(a, r.order[1]))
    return sorted(out)


def gabriel_graph(
    robot: Robot,
    delaunay_edges: Iterable[Edge],
    midpoints: Mapping[frozenset[str], Reading] | None = None,
) -> tuple[list[Edge], int]:
    """The Gabriel graph from the readings at the midpoints of the Delaunay edges (it is a
    subgraph of the Delaunay graph). Midpoints already remembered (e.g. by the walk's
    navigator) cost nothing; each other is one navigation (Algorithm 1's motion: TOWARD
    ``A``, then TOWARD ``B`` until ``A`` and ``B`` are equidistant).

    Returns the edges, sorted, and the number of navigations spent.

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> w = World(Landmarks.from_points([(0, 0), (4, 0), (1, 1)]))
    >>> gabriel_graph(w.robot(), [("l1", "l2"), ("l1", "l3"), ("l2", "l3")])
    ([('l1', 'l3'), ('l2', 'l3')], 3)
    """
    known = midpoints or {}
    out, spent = [], 0
    for a, b in delaunay_edges:
        r = known.get(frozenset((a, b)))
        if r is None:
            with robot.navigation(f"midpoint {a},{b}"):
                robot.toward(a, track=(a, b))
                robot.toward(b, until=Equidistant(a, b), track=(a, b))
                r = robot.sense()
            spent += 1
        if _diametral_empty(r, a, b):
            out.append(edge(a, b))
    return sorted(out), spent


def _diametral_empty(r: Reading, a: str, b: str) -> bool:
    """The Gabriel test at the midpoint of ``ab``: ``a`` and ``b`` come first and no third
    landmark is tied with the second (none in the closed circle on diameter ``ab``).

    At the exact midpoint ``a`` and ``b`` are tied; a polling robot stops just past it,
    where they are not, and the same test holds up to its step (a landmark within the step
    of that circle may be misjudged, as every test of a polled reading may).

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> _diametral_empty(Reading(("b", "a", "c"), {1}), "a", "b")  # exactly at the midpoint
    True
    >>> _diametral_empty(Reading(("a", "b", "c"), set()), "a", "b")  # just past it
    True
    >>> _diametral_empty(Reading(("a", "b", "c"), {1, 2}), "a", "b")  # c on the circle
    False
    >>> _diametral_empty(Reading(("a", "c", "b"), set()), "a", "b")  # c inside
    False
    """
    first = r.head(3)
    return set(first[:2]) == {a, b} and (len(first) < 3 or not r.equidistant(first[1], first[2]))


def relative_neighbourhood_graph(
    at: LandmarkReadings, delaunay_edges: Iterable[Edge]
) -> list[Edge]:
    """The relative neighbourhood graph: ``AB`` unless some ``C`` comes before ``B`` in the
    reading at ``A`` and before ``A`` in the reading at ``B`` (module docstring). Only the
    Delaunay edges are candidates (RNG ⊆ DT).

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> w = World(Landmarks.from_points([(0, 0), (4, 0), (1, 1)]))
    >>> at = LandmarkReadings(w.robot())
    >>> relative_neighbourhood_graph(at, [("l1", "l2"), ("l1", "l3"), ("l2", "l3")])
    [('l1', 'l3'), ('l2', 'l3')]
    """
    out = []
    for a, b in delaunay_edges:
        ra, rb = at[a], at[b]
        before_b = set(ra.order[: ra.position(b)])
        if not any(c in before_b for c in rb.order[: rb.position(a)]):
            out.append(edge(a, b))
    return sorted(out)


def route(
    robot: Robot,
    edges: Iterable[Edge],
    source: str,
    target: str,
    *,
    rule: str = "greedy",
    at: LandmarkReadings | None = None,
) -> list[str]:
    """Drive from landmark ``source`` to ``target`` along learned Delaunay edges.

    The robot needs the reading at ``target`` (remembered in ``at``, or taken now: one
    navigation), goes ``TOWARD(source)``, then hops ``TOWARD`` the neighbour the ``rule``
    picks (module docstring) until it stands at ``target``. Each hop is one navigation. A
    route from a landmark to itself is the drive there alone: one navigation, no reading
    of the target and no hop (it cost two, the reading at the landmark then the drive).

    Returns the landmarks visited, ``source`` first and ``target`` last.

    Raises
    ------
    ValueError
        For an unknown rule or label, or if no neighbour is closer to ``target`` (the edges
        are not a Delaunay triangulation).
    """
    if rule not in ROUTING_RULES:
        raise ValueError(f"unknown routing rule {rule!r}; choose one of {', '.join(ROUTING_RULES)}")
    nbrs: dict[str, set[str]] = {}
    for a, b in edges:
        nbrs.setdefault(a, set()).add(b)
        nbrs.setdefault(b, set()).add(a)
    for lab in (source, target):
        if lab not in robot.labels:
            raise ValueError(f"no landmark labelled {lab!r}")
    if source == target:  # the drive there alone: no landmark to rank by the target
        with robot.navigation(f"to {source}"):
            robot.toward(source, track=(source,))
        return [source]
    at = at if at is not None else LandmarkReadings(robot)
    to_target = at[target]  # ranks every landmark by its distance to the target
    with robot.navigation(f"to {source}"):
        robot.toward(source, track=(source,))
    path = [source]
    u = source
    while u != target:
        closer = [v for v in nbrs.get(u, ()) if to_target.closer(v, u)]
        if not closer:
            raise ValueError(f"no learned neighbour of {u} is closer to {target}")
        if rule == "greedy":
            v = to_target.first_of(closer)
        else:
            here = robot.sense(track=closer)  # standing at u: ranks the neighbours by |uv|
            v = here.first
        with robot.navigation(f"hop {u},{v}"):
            robot.toward(v, track=(v,))
        path.append(v)
        u = v
    return path


def emst_is_not_local() -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """Two landmark sets ``a, b, c, d`` with the same reading at every landmark (every
    comparison of two intervals with a common endpoint agrees) whose Euclidean minimum
    spanning trees differ: so no rule that compares only intervals with a common endpoint
    decides the EMST.

    Both are quadrilaterals whose relative neighbourhood graph is the 4-cycle
    ``a b c d``, with the readings ``a d b c``, ``b c a d``, ``c b d a`` and ``d a c b``
    at the four corners in both sets. The tree is the cycle less its longest side, which is
    ``cd`` (101.005 against ``|ab| = 100``) in the first set and ``ab`` (102) in the
    second — and ``|ab|`` and ``|cd|`` share no endpoint, so no reading at a landmark
    compares them.

    Examples
    --------
    >>> first, second = emst_is_not_local()
    >>> first[1], second[1]
    ((100, 0), (102, 0))
    """
    first = [(0, 0), (100, 0), (103, 80), (2, 81)]
    second = [(0, 0), (102, 0), (103, 80), (2, 81)]
    return first, second
