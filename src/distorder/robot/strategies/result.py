"""What a learning strategy returns, and the robot's memory of circumcenter readings.

Nothing here knows a coordinate: results are labels, triangles of labels, cyclic orders of
labels and counters.
"""

from __future__ import annotations

import functools
import math
import time
from array import array
from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from .. import Robot
from ..sensor import Reading

__all__ = [
    "CLOSED",
    "LearnResult",
    "Memory",
    "Progress",
    "Triangle",
    "chain_cycle",
    "edge",
    "edges_of",
    "empty_circle",
    "hull_from_triangles",
    "not_a_string",
    "oriented",
    "pencil_same_side",
    "timed",
    "triple",
]

Triangle = tuple[str, str, str]


class Progress(Protocol):
    """Anything with tqdm's ``update(n)``: a strategy ticks it once per navigation."""

    def update(self, n: int = 1) -> object: ...


def pencil_same_side(
    x: str,
    y: str,
    inside: Callable[[str, str], bool],
    on: Callable[[str, str], bool],
    others: Iterable[str],
) -> bool:
    """Whether landmarks ``x`` and ``y`` lie on the same side of a line ``ab``, from the
    circles of the pencil through ``a`` and ``b``: ``inside(p, q)`` tells whether ``q`` is
    strictly inside circle(abp), ``on(p, q)`` whether it is on it (both read at that
    circle's center; ``on`` holds for ``a`` and ``b``). Where ``a, b, x, y`` are
    cocircular, the first landmark ``z`` of ``others`` off their circle decides: ``x`` and
    ``y`` are on one side iff both are on ``z``'s side or neither is.

    *Proof (ours).* The circles through ``a`` and ``b`` form a pencil, their centers
    ``c(t)`` on the bisector, ``t`` signed positive toward ``x``'s side. A point on that
    side is inside circle ``c(t)`` iff ``t > t_p``, one on the other side iff ``t < t_p``,
    where ``c(t_p)`` is the center of the circle through ``a, b, p``. On the same side,
    ``y`` is inside circle(abx) iff ``t_x > t_y`` and ``x`` inside circle(aby) iff
    ``t_y > t_x``: exactly one holds unless ``t_x = t_y``. On opposite sides both read
    ``t_x < t_y``: both hold or neither. So exactly one inside means the same side; both,
    opposite sides; neither, opposite sides unless ``t_x = t_y``, where ``x`` lies on
    circle(aby). No three landmarks are collinear, so none lies on line ``ab``. A ``z`` off
    the circle has ``t_z`` other than ``t_x = t_y``, so neither test against it ties.

    Examples
    --------
    Line ``ab`` the x-axis; circle(abp) holds ``inner[p]``, passes through ``cocircular[p]``:

    >>> inner = {"x": set(), "y": {"x"}, "z": set(), "w": set()}
    >>> cocircular = {"x": {"w"}, "y": set(), "z": set(), "w": {"x"}}
    >>> inside, on = (lambda p, q: q in inner[p]), (lambda p, q: q in cocircular[p])
    >>> pencil_same_side("x", "y", inside, on, "xyzw")
    True
    """
    if x == y:
        return True
    y_in, x_in = inside(x, y), inside(y, x)
    if y_in != x_in:
        return True
    if y_in or not on(y, x):
        return False
    z = next(z for z in others if z not in (x, y) and not on(x, z))

    def side(p: str) -> bool:
        return pencil_same_side(p, z, inside, on, others)

    return side(x) == side(y)


def triple(a: str, b: str, c: str) -> Triangle:
    """The triangle ``abc`` as its labels in sorted order (one key per triangle).

    Examples
    --------
    >>> triple("c", "a", "b")
    ('a', 'b', 'c')
    """
    x, y, z = sorted((a, b, c))
    return x, y, z


def edge(a: str, b: str) -> tuple[str, str]:
    """The edge ``ab`` as its labels in sorted order (one key per edge).

    Examples
    --------
    >>> edge("b", "a")
    ('a', 'b')
    """
    return (a, b) if a < b else (b, a)


def not_a_string(labels: Iterable[str], what: str) -> None:
    """A TypeError if ``labels``, a collection of labels named ``what`` in the message, is
    a string: its characters would be taken for the labels (``"l12"``: "l", "1", "2").

    Examples
    --------
    >>> not_a_string("l1", "subset")
    Traceback (most recent call last):
    ...
    TypeError: subset is a collection of labels, not the string 'l1'; one landmark: ['l1']
    """
    if isinstance(labels, str):
        raise TypeError(
            f"{what} is a collection of labels, not the string {labels!r}; "
            f"one landmark: [{labels!r}]"
        )


def _tri(t: Iterable[str]) -> Triangle:
    a, b, c = t
    return triple(a, b, c)


def edges_of(triangles: Iterable[Triangle]) -> list[tuple[str, str]]:
    """All edges of the triangles, each a sorted pair, sorted: the Delaunay graph of a
    Delaunay triangulation.

    Examples
    --------
    >>> edges_of([("a", "b", "c"), ("b", "c", "d")])
    [('a', 'b'), ('a', 'c'), ('b', 'c'), ('b', 'd'), ('c', 'd')]
    """
    out: set[tuple[str, str]] = set()
    for t in triangles:
        a, b, c = sorted(t)
        out.update({(a, b), (a, c), (b, c)})
    return sorted(out)


CLOSED = "no boundary edges: every edge is in two triangles, which close on themselves"
"""Why triangles without a boundary have no hull: :func:`hull_from_triangles` reads none
from them (the four faces of a tetrahedron, as a misled polling robot learned)."""


def hull_from_triangles(triangles: Iterable[Triangle]) -> list[str]:
    """Algorithm 8: chain the edges that belong to exactly one triangle into a cycle.

    Starts at the smallest label and continues to the smaller of its two neighbours (the
    sensor cannot distinguish a landmark set from its mirror image, so no orientation can
    be learned).

    Raises
    ------
    ValueError
        If the boundary edges do not form a single cycle (not a triangulation of a disk).

    Examples
    --------
    >>> hull_from_triangles([("a", "b", "c"), ("b", "c", "d")])
    ['a', 'b', 'd', 'c']
    >>> hull_from_triangles([("a", "b", "c"), ("a", "d", "e")])
    Traceback (most recent call last):
    ...
    ValueError: boundary edges do not form a simple cycle
    """
    count: dict[tuple[str, str], int] = {}
    for t in triangles:
        a, b, c = sorted(t)
        for e in ((a, b), (a, c), (b, c)):
            count[e] = count.get(e, 0) + 1
    nbrs: dict[str, list[str]] = {}
    for (u, v), m in count.items():
        if m == 1:
            nbrs.setdefault(u, []).append(v)
            nbrs.setdefault(v, []).append(u)
    return chain_cycle(nbrs)


def chain_cycle(nbrs: Mapping[str, Collection[str]]) -> list[str]:
    """The cycle through the boundary edges given as each vertex's neighbours, from the
    smallest label to the smaller of its two (:func:`hull_from_triangles`' convention).

    Raises
    ------
    ValueError
        If some vertex has other than two neighbours, or the edges form several cycles.

    Examples
    --------
    >>> chain_cycle({"a": {"b", "c"}, "b": {"a", "c"}, "c": {"a", "b"}})
    ['a', 'b', 'c']
    """
    if not nbrs:
        return []
    if any(len(v) != 2 for v in nbrs.values()):
        raise ValueError("boundary edges do not form a simple cycle")
    start = min(nbrs)
    prev, cur = start, min(nbrs[start])
    cycle = [start]
    while cur != start:
        cycle.append(cur)
        a, b = nbrs[cur]
        prev, cur = cur, (b if a == prev else a)
        if len(cycle) > len(nbrs):
            raise ValueError("boundary edges do not form a simple cycle")  # pragma: no cover
    if len(cycle) != len(nbrs):
        raise ValueError("boundary edges form more than one cycle")
    return cycle


def oriented(cycle: Sequence[str]) -> list[str]:
    """``cycle`` from its smallest label toward the smaller of that label's two neighbours:
    the one direction every hull and patrol cycle is given in (the sensor cannot tell a
    set from its mirror image, so a direction is a convention; :func:`chain_cycle`'s).

    Examples
    --------
    >>> oriented(["l30", "l11", "l1"]), oriented(["c", "a", "b"])
    (['l1', 'l11', 'l30'], ['a', 'b', 'c'])
    """
    c = list(cycle)
    if len(c) < 3:
        return c
    i = c.index(min(c))
    c = c[i:] + c[:i]
    return c if c[1] < c[-1] else [c[0], *reversed(c[1:])]


def empty_circle(reading: Reading, triple: Iterable[str]) -> bool:
    """Whether no landmark comes strictly before the first of ``triple`` in ``reading``: at
    the circumcenter of the triple, whether its circle is empty (Lemma 5; those tied with
    it lie on the circle, not inside). Reads the first tie group only.

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> empty_circle(Reading(("d", "a", "b", "c"), {2, 3}), ("a", "b", "c"))
    False
    >>> empty_circle(Reading(("d", "a", "b", "c"), {1, 2, 3}), ("c", "b", "a"))  # d on it
    True
    """
    members = set(triple)
    missing = [x for x in members if x not in reading]
    if missing:
        raise KeyError(f"{', '.join(sorted(missing))} not in the reading")
    head, i = reading.head(1), 0
    while head[i] not in members:  # (a member comes later: the reading holds them all)
        head = reading.head(i + 2)
        if not reading.equidistant(head[0], head[i + 1]):
            return False  # the first tie group holds none of them: its labels are inside
        i += 1
    return True


class Memory:
    """The full reading at every circumcenter the robot reached (Section IV-A).

    From these alone, without moving, the robot computes the Delaunay triangulation of any
    subset ``M`` of the landmarks: a remembered triple ``t ⊆ M`` is a Delaunay triangle of
    ``M`` iff no landmark of ``M`` came before ``t`` in its reading (Lemma 5 applied to the
    sub-sensor that sees only ``M``). Memory is linear in the number of triples: each
    reading is kept lean (:meth:`~distorder.robot.sensor.Reading.lean`: a reading taken by
    the robot keeps the point where it was taken, on the world side, not its labels) with
    whether its circle is empty, read from the first labels (:func:`empty_circle`). The
    landmarks inside a circle are read from its reading only when they are asked for (a
    subset's triangulation, a side test), and kept if they are at most :attr:`CAP`: the
    robot pays for what it reads (Algorithm 7 at n = 100 read some 30 labels of each of
    its 161,700 readings to list insides nobody asked for).

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> m = Memory(["a", "b", "c", "d"])
    >>> m.remember(("c", "a", "b"), Reading(("d", "a", "b", "c"), {2, 3}))  # d inside
    >>> m.remember(("a", "b", "d"), Reading(("a", "b", "d", "c"), {1, 2}))  # empty
    >>> m.inside(("a", "b", "c")), m.triangulation()
    (['d'], [('a', 'b', 'd')])
    >>> m.triangulation(["a", "b", "c"])  # without d, circle(abc) is empty
    [('a', 'b', 'c')]
    """

    CAP = 256
    """The most landmarks inside a circle that are listed with its reading."""

    def __init__(self, labels: Sequence[str]) -> None:
        self.labels: tuple[str, ...] = tuple(labels)
        self._idx = {lab: i for i, lab in enumerate(self.labels)}
        self._code = "H" if len(self.labels) <= 1 << 16 else "L"  # label indices
        self._readings: dict[Triangle, Reading] = {}
        self._empty: dict[Triangle, bool] = {}  # whether the circle holds no landmark
        self._inside: dict[Triangle, array[int]] = {}  # insides read so far (up to CAP)
        self._sets: dict[Triangle, frozenset[int]] = {}  # insides as sets (same_side)

    def __len__(self) -> int:
        return len(self._readings)

    @property
    def complete(self) -> bool:
        """True when every triple was visited, as Algorithm 7 does: only then is
        :meth:`triangulation` right for every subset."""
        return len(self._readings) == math.comb(len(self.labels), 3)

    def __contains__(self, triple: object) -> bool:
        return isinstance(triple, tuple) and _tri(triple) in self._readings

    def remember(self, triple: Iterable[str], reading: Reading) -> None:
        """Keep the full reading taken at the circumcenter of ``triple``."""
        t = _tri(triple)
        self._readings[t] = reading.lean()
        self._empty[t] = empty_circle(reading, t)
        self._inside.pop(t, None)  # what was read of an earlier reading of t
        self._sets.pop(t, None)

    def _list(self, t: Triangle, reading: Reading) -> array[int]:
        """The indices of the landmarks strictly closer than ``t`` in ``reading`` (strictly
        inside its circle, when taken at the center), sorted."""
        idx, labels = self._idx, self.labels
        out: list[int] = []
        for lab in reading:  # the head, read once as far as the first of t
            if lab in t:  # those just before it and tied with it are on the circle
                while out and reading.equidistant(labels[out[-1]], lab):
                    out.pop()
                return array(self._code, sorted(out))
            out.append(idx[lab])
        raise KeyError(f"{t} is not in the reading")

    def _inside_of(self, t: Triangle) -> array[int]:
        inside = self._inside.get(t)
        if inside is None:
            if self._empty[t]:
                return array(self._code)
            inside = self._list(t, self._readings[t].lean())
            if len(inside) <= self.CAP:
                self._inside[t] = inside
        return inside

    def reading(self, triple: Iterable[str]) -> Reading:
        """The remembered reading at the circumcenter of ``triple``."""
        return self._readings[_tri(triple)].lean()

    def triples(self) -> list[Triangle]:
        """The triples whose circumcenter reading is remembered, sorted."""
        return sorted(self._readings)

    def inside(self, triple: Iterable[str]) -> list[str]:
        """The landmarks strictly inside the circumcircle of ``triple``, from its reading."""
        labels = self.labels
        return [labels[i] for i in self._inside_of(_tri(triple))]

    def mask(self, labels: Iterable[str]) -> int:
        """The bit mask of ``labels`` (bit ``i`` for ``self.labels[i]``)."""
        m = 0
        for lab in labels:
            m |= 1 << self._idx[lab]
        return m

    def _subset(self, subset: Iterable[str]) -> list[str]:
        """The labels of ``subset``, each one this memory knows: a string is a TypeError
        (``"l12"`` would be the labels "l", "1" and "2"), an unknown label a ValueError
        naming it (it was a KeyError of the index)."""
        not_a_string(subset, "subset")
        labels = list(subset)
        unknown = sorted(set(labels).difference(self._idx))
        if unknown:
            raise ValueError(f"unknown landmark labels: {', '.join(map(repr, unknown))}")
        return labels

    def triangulation(self, subset: Iterable[str] | None = None) -> list[Triangle]:
        """Delaunay triangles of ``subset`` (default: all landmarks) from memory alone.

        Exact for every subset when the memory is :attr:`complete`; otherwise only the
        remembered triples can be found (a partial memory, as the walk strategy keeps,
        yields the Delaunay triangles of ``L`` itself but not those of every subset).
        """
        if subset is None:
            return sorted(t for t, empty in self._empty.items() if empty)
        labels = set(self._subset(subset))
        idx = self._idx
        S = {idx[lab] for lab in labels}
        return sorted(
            t
            for t, empty in self._empty.items()
            if t[0] in labels
            and t[1] in labels
            and t[2] in labels
            and (empty or S.isdisjoint(self._inside_of(t)))
        )

    def on_circle(self, triple: Iterable[str]) -> list[str]:
        """The landmarks other than ``triple`` on its circumcircle: those tied with it in
        the reading at the circle's center (the sensor reports ties exactly).

        Examples
        --------
        >>> from distorder.robot import Reading
        >>> m = Memory(["a", "b", "c", "d", "e"])
        >>> m.remember(("a", "b", "c"), Reading(("e", "a", "b", "c", "d"), {2, 3, 4}))
        >>> m.on_circle(("c", "b", "a")), m.inside(("a", "b", "c"))
        (['d'], ['e'])
        """
        t = _tri(triple)
        r = self._readings[t].lean()
        out: list[str] = []
        group = False
        for x in r:  # the inside first, then the circle's tie group, read once
            if not r.equidistant(x, t[0]):
                if group:
                    break
                continue
            group = True
            if x not in t:
                out.append(x)
        return out

    def _inside_set(self, a: str, b: str, x: str) -> frozenset[int]:
        t = triple(a, b, x)
        got = self._sets.get(t)
        if got is None:
            got = self._sets[t] = frozenset(self._inside_of(t))
        return got

    def same_side(self, a: str, b: str, x: str, y: str) -> bool:
        """Whether ``x`` and ``y`` lie on the same side of line ``ab``, from the remembered
        circles through ``a`` and ``b`` (a complete memory: Algorithm 7's): the pencil's
        test, :func:`pencil_same_side`.

        Examples
        --------
        >>> from distorder.world import Landmarks, World
        >>> from distorder.robot.strategies import learn
        >>> L = Landmarks.from_points([(0, 0), (4, 0), (1, 3), (3, -2), (2.5, 5)])
        >>> m = learn(World(L).robot(), "paper").memory
        >>> m.same_side("l1", "l2", "l3", "l5"), m.same_side("l1", "l2", "l3", "l4")
        (True, False)
        """
        idx = self._idx
        return pencil_same_side(
            x,
            y,
            lambda p, q: idx[q] in self._inside_set(a, b, p),
            lambda p, q: q in (a, b) or q in self.on_circle((a, b, p)),
            self.labels,
        )

    def tied(self, triangles: Iterable[Triangle], among: Iterable[str] | None = None) -> list[str]:
        """The first of the remembered ``triangles`` (in sorted order) whose circle has
        another landmark of ``among`` (default: the triangles' vertices) on it, with those
        (:meth:`on_circle`), sorted; empty if there is none. For triangles that are Delaunay
        for ``among``, that is four or more of it on a circle with none inside.

        Examples
        --------
        >>> from distorder.robot import Reading
        >>> m = Memory(["a", "b", "c", "d", "e"])
        >>> m.remember(("a", "b", "c"), Reading(("e", "a", "b", "c", "d"), {2, 3, 4}))
        >>> m.tied([("a", "b", "c"), ("b", "c", "d")]), m.tied([("a", "b", "c")])
        (['a', 'b', 'c', 'd'], [])
        """
        triangles = list(triangles)
        members = {v for t in triangles for v in t} if among is None else set(among)
        for t in sorted(triangles):
            if t in self:
                on = members.intersection(self.on_circle(t))
                if on:
                    return sorted({*t, *on})
        return []

    def degenerate(self, subset: Iterable[str]) -> bool:
        """Whether four or more landmarks of ``subset`` lie on one circle with none of
        ``subset`` inside: then the Delaunay triangulation of ``subset`` is not unique, and
        :meth:`triangulation` lists every triangle on that circle (they overlap)."""
        S = set(subset)
        return bool(self.tied(self.triangulation(S), S))

    def hull(self, subset: Iterable[str] | None = None) -> list[str]:
        """Convex hull of ``subset`` (default: all landmarks), as Algorithm 8's cycle.

        Algorithm 8 on :meth:`triangulation`, unless the subset is :meth:`degenerate` (a
        subset of landmarks in general position need not be: four on a circle around a
        landmark left out, Algorithm 9's subsets among them); then the hull edges are the
        pairs with all of the subset on one side (:meth:`same_side`), chained the same way
        from a hull vertex: the subset's last label in any reading (Fact 12 of
        :mod:`~distorder.robot.strategies.walk`).

        Examples
        --------
        >>> from distorder.world import Landmarks, World
        >>> from distorder.robot.strategies import learn
        >>> # four on a circle of radius 5 about the origin, l5 inside it, l6 far away
        >>> L = Landmarks.from_points([(3, 4), (-3, 4), (-4, -3), (5, 0), (0.7, 0.3), (9, 9)])
        >>> m = learn(World(L).robot(), "paper").memory
        >>> m.degenerate(["l1", "l2", "l3", "l4", "l6"]), m.degenerate(m.labels)
        (True, False)
        >>> m.hull(["l1", "l2", "l3", "l4", "l6"])  # l1 is below the line from l2 to l6
        ['l2', 'l3', 'l4', 'l6']
        """
        S = list(self.labels if subset is None else dict.fromkeys(self._subset(subset)))
        triangles = self.triangulation(S)
        if not self.tied(triangles, S):
            return hull_from_triangles(triangles)
        return self._hull_by_sides(S)

    def _hull_by_sides(self, S: Sequence[str]) -> list[str]:
        """The hull of ``S`` (at least three landmarks) by wrapping: from a hull vertex, the
        next is the one whose line leaves all of ``S`` on one side (:meth:`same_side`)."""
        any_reading = next(iter(self._readings.values())).lean()
        start = any_reading.last_of(S)  # Fact 12: farthest from a point, a hull vertex
        nbrs: dict[str, list[str]] = {}
        prev, a = None, start
        while True:
            b = next(
                b
                for b in S
                if b not in (a, prev) and self._hull_edge(a, b, [x for x in S if x not in (a, b)])
            )
            nbrs.setdefault(a, []).append(b)
            nbrs.setdefault(b, []).append(a)
            if b == start:
                break
            prev, a = a, b
        return chain_cycle(nbrs)

    def _hull_edge(self, a: str, b: str, others: Sequence[str]) -> bool:
        return all(self.same_side(a, b, others[0], x) for x in others[1:])


@dataclass
class LearnResult:
    """The outcome of a learning strategy.

    Attributes
    ----------
    strategy
        Registry name of the strategy.
    labels
        All landmark labels, sorted.
    triangles
        Delaunay triangles, each sorted, the list sorted.
    edges
        The Delaunay graph's edges, sorted pairs, sorted.
    hull
        The convex hull as a cyclic order (Algorithm 8).
    counters
        What the robot counted: navigations, primitives, sensor_events, slides, runs.
    memory
        Circumcenter readings the robot kept (see :class:`Memory`), if the strategy kept them.
    wall_time
        Seconds the strategy ran.
    extra
        Strategy-specific notes (for example ``hull_error`` when the triangles do not tile
        a disk).
    path_length, verification, landmarks
        Attached on the world side after the strategy has returned
        (:func:`distorder.learning.attach`): the length of the robot's path, the
        :class:`~distorder.world.verify.Verification` against the exact truth, and the
        landmark records. ``None`` in the result a strategy returns: it cannot know them.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> from distorder.robot.strategies.walk import learn_walk
    >>> res = learn_walk(World(default_landmarks()).robot())
    >>> res.hull, res.edges[:3], res.path_length is None
    (['A', 'B', 'C', 'F', 'L', 'J', 'G'], [('A', 'B'), ('A', 'D'), ('A', 'G')], True)
    >>> sorted(res.to_dict()["stats"])
    ['glances', 'navigations', 'path_length', 'primitives', 'runs', 'sensor_events', 'slides']
    """

    strategy: str
    labels: list[str]
    triangles: list[Triangle]
    edges: list[tuple[str, str]]
    hull: list[str]
    counters: dict[str, Any]
    memory: Memory | None = None
    wall_time: float = 0.0
    extra: dict[str, Any] = field(default_factory=dict)
    path_length: float | None = None
    verification: Any = None
    landmarks: list[dict[str, Any]] | None = None

    def to_dict(self) -> dict[str, Any]:
        """The JSON document of ``distorder learn --json``: landmarks, strategy, triangles,
        edges, hull, stats and verification (the last two with what the world attached)."""
        c = self.counters
        ver = self.verification
        return {
            "landmarks": self.landmarks or [],
            "strategy": self.strategy,
            "triangles": [list(t) for t in self.triangles],
            "edges": [list(e) for e in self.edges],
            "hull": list(self.hull),
            "stats": {
                "navigations": int(c["navigations"]),
                "primitives": int(c["primitives"]),
                "sensor_events": int(c["sensor_events"]),
                "slides": int(c.get("slides", 0)),
                "runs": int(c.get("runs", 0)),
                "glances": int(c.get("glances", 0)),
                "path_length": None if self.path_length is None else float(self.path_length),
            },
            "verification": None
            if ver is None
            else {
                "matches_qhull": ver.matches_qhull,
                "missing": ver.missing,
                "extra": ver.extra,
                "truth": ver.truth,
            },
        }

    @classmethod
    def build(
        cls,
        strategy: str,
        labels: Iterable[str],
        triangles: Iterable[Iterable[str]],
        robot: Robot,
        memory: Memory | None = None,
        **extra: Any,
    ) -> LearnResult:
        """The result of ``strategy``: the triangles sorted, their edges, the hull by
        Algorithm 8 (empty, with ``extra["hull_error"]``, when the triangles do not tile a
        disk, or close on themselves: :data:`CLOSED`) and the robot's counts."""
        tris = sorted({_tri(t) for t in triangles})
        try:
            hull = hull_from_triangles(tris)
            if tris and not hull:  # every edge in two triangles (a tetrahedron's four faces)
                raise ValueError(CLOSED)
        except ValueError as e:  # not a triangulation of a disk (the polling engine's
            hull = []  # readings, up to delta off, can mislead a strategy): verification says
            extra = {**extra, "hull_error": str(e)}  # what differs
        return cls(
            strategy=strategy,
            labels=sorted(labels),
            triangles=tris,
            edges=edges_of(tris),
            hull=hull,
            counters=robot.counters.as_dict(),
            memory=memory,
            extra=dict(extra),
        )

    def _repr_html_(self) -> str:
        c = self.counters
        rows = "".join(
            f"<tr><th style='text-align:left'>{k}</th><td>{v}</td></tr>"
            for k, v in (
                ("strategy", self.strategy),
                ("landmarks", len(self.labels)),
                ("Delaunay triangles", len(self.triangles)),
                ("hull", " ".join(self.hull)),
                ("navigations", c.get("navigations")),
                ("primitives", c.get("primitives")),
                ("sensor events", c.get("sensor_events")),
                ("path length", "" if self.path_length is None else f"{self.path_length:.6g}"),
                ("wall time", f"{self.wall_time:.2f} s"),
            )
        )
        return f"<table>{rows}</table>"

    def graph(self) -> Any:
        """The learned triangulation as a ``networkx.Graph`` (needs the ``graph`` extra)."""
        try:
            import networkx as nx
        except ImportError:  # pragma: no cover - depends on the environment
            raise ImportError(
                "LearnResult.graph() needs networkx: pip install 'distorder[graph]'"
            ) from None
        g = nx.Graph()
        g.add_nodes_from(self.labels)
        g.add_edges_from(self.edges)
        return g


def timed(fn: Any) -> Any:
    """Decorate a strategy so that its result carries its wall time.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> from distorder.robot.strategies.walk import learn_walk
    >>> timed(learn_walk)(World(default_landmarks()).robot()).wall_time > 0
    True
    """

    @functools.wraps(fn)
    def wrapper(robot: Robot, **kw: Any) -> LearnResult:
        t0 = time.perf_counter()
        res: LearnResult = fn(robot, **kw)
        res.wall_time = time.perf_counter() - t0
        return res

    return wrapper
