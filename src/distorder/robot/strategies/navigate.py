"""Navigation with memory: Algorithm 5 that never measures the same thing twice.

A :class:`Navigator` wraps a robot. It reaches the circumcenter of a triple with Algorithm 5
(Theorem 1) and keeps two kinds of memory:

* the full reading at every circumcenter reached (Section IV-A), so a triple is navigated to
  at most once (a :class:`~distorder.robot.strategies.result.Memory`, lean);
* the full reading at every midpoint visited by Algorithm 1. At the midpoint ``M`` of ``XZ``
  the reading tells the type of the angle ``∠XWZ`` for *every* landmark ``W`` (``W`` is
  inside the circle on diameter ``XZ`` iff it comes before ``X`` and ``Z``), so a midpoint
  is visited at most once and later triangles on ``XZ`` skip Algorithm 1 there.

A *navigation* is one circumcenter reached for the first time (what
:attr:`~distorder.robot.Counters.navigations` counts here).

Three motions save path over Algorithm 5 as written, with exact readings and a robot that
feels itself come to rest (:class:`~distorder.robot.motion.Rest`; the walk's choice,
``farthest_start``): Lemma 3' (:meth:`Navigator._from_here`) reaches a circumcenter from
where the robot stands, Algorithm 3 run until the three are tied or the robot rests at a
midpoint, then Algorithm 4, with no angle type known and no landmark visited; Lemma 1'
(:meth:`Navigator._goto_midpoint`) reaches a midpoint from anywhere by a slide that comes to
rest there; :meth:`Navigator.cross` does the walk's side test across an edge by a slide
along the edge's bisector from its midpoint (Fact 13 of
:mod:`~distorder.robot.strategies.walk`). Each is proved in its docstring.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Container, Iterable, Iterator
from itertools import islice
from typing import Literal

from .. import (
    AWAY,
    TOWARD,
    ContradictionError,
    Equidistant,
    Joins,
    Primitive,
    Rest,
    Robot,
    When,
)
from ..sensor import Reading
from .paper import (
    ACUTE,
    OBTUSE,
    RIGHT,
    circumcenter_acute,
    obtuse_from_midpoint,
    type_at_midpoint,
)
from .result import Memory, Progress, Triangle, triple

__all__ = ["Inside", "Navigator", "outside"]

# the vertex orders of Fig. 6: (X, Y, Z) tests the angle at Y by visiting the midpoint of XZ
_ORDERS = ((1, 0, 2), (0, 1, 2), (0, 2, 1))
_RECENT = 512  # reading objects kept at hand


class Inside:
    """The landmarks inside circle(ABC), from the reading at its center (Fact 2: those
    before ``A``, ``B`` and ``C``, nearest to the center first), read only as far as asked:
    a membership test is one comparison, whatever the size of the circle.

    Parameters
    ----------
    reading
        The reading at the center of the circle.
    abc
        The landmarks on the circle (equidistant in ``reading``): three, or the two ends
        of a diameter at its midpoint.

    Examples
    --------
    >>> from distorder.robot import Reading
    >>> inside = Inside(Reading(("d", "a", "b", "c", "e"), {2, 3}), ("a", "b", "c"))
    >>> list(inside), "d" in inside, "e" in inside, bool(inside)
    (['d'], True, False, True)
    """

    __slots__ = ("reading", "abc", "_first")

    def __init__(self, reading: Reading, abc: tuple[str, ...]) -> None:
        self.reading = reading
        self.abc = abc
        self._first = reading.first_of(abc)  # the inside ends where it stands

    def __contains__(self, x: object) -> bool:
        r, f = self.reading, self._first
        if not isinstance(x, str) or x in self.abc or x not in r:
            return False
        if r.closer(x, f):
            return True
        if r.closer(f, x):
            return False
        return r.in_order((x, f))[0] == x  # on the circle: before it in the reading?

    def __bool__(self) -> bool:
        return self.reading.first != self._first

    def __iter__(self) -> Iterator[str]:
        f = self._first
        for x in self.reading:
            if x == f:
                return
            yield x

    def head(self, k: int) -> list[str]:
        """The first ``k`` of them (all, if fewer), nearest to the center first."""
        return list(islice(self, k))

    def upto(self, k: int) -> list[str] | None:
        """All of them if they are at most ``k``, else None (reads at most ``k + 1``)."""
        got = self.head(k + 1)
        return got if len(got) <= k else None

    def nearest(self, near: Reading, k: int, skip: Container[str] = ()) -> list[str]:
        """The first ``k`` of them not in ``skip``, in the order of ``near`` (what
        ``near.in_order([x for x in self if x not in skip])[:k]`` gives): ``near`` is read
        until they are found, unless the circle turns out to hold few, which are then
        compared directly."""
        got: list[str] = []
        scanned, budget = 0, 8
        labels = iter(near)
        while True:
            for x in islice(labels, budget - scanned):
                scanned += 1
                if x in self and x not in skip:
                    got.append(x)
                    if len(got) == k:
                        return got
            if scanned >= len(near):
                return got
            few = self.upto(budget)
            if few is not None:
                return near.in_order([x for x in few if x not in skip])[:k]
            budget *= 2


TRACKED = 64
"""Landmarks tracked by a slide of :meth:`Navigator.cross` beside the candidate and its
caller's, from the first outside the circle where it starts (proof (4) there): on uniform
300-landmark sets, seeds 1-10, the median path over the circumcenter MST went from 6.9 to
6.3 and the largest from 15.2 to 9.3 with 8 (``benchmarks/bench_paths.py``); 4 did less.
Since the side test's first leg ends near the midpoint (:data:`EARLY`), 16 did a little
better than 8 (diagnostic runs, uniform and clustered n = 100, seeds 1-10: medians 2.84 and
3.13 to 2.81 and 3.04, largest 3.35 and 3.81 to 3.11 and 3.70). With 16, a slide out on the
far side could pass the neighbour across ``AB`` unwatched (clustered n = 50, seed 3, with
the pending edges taken in the reverse order: the neighbour ranked 28th where the slide
began, which went on to a center 2.6 extents outside the hull, and the descent came back:
3.93 times the circumcenter MST, 3.14 with 64). 64, of :data:`_SCANNED` = 128 labels, was
no worse on any of uniform and clustered n = 50, 100, 300, seeds 1-10, and shorter on
some: clustered n = 100 largest 3.42 to 3.33, n = 300 median 2.87 to 2.81 (watched
landmarks cost a comparison a segment)."""
_SCANNED = 128  # labels of a reading scanned for them
BEYOND = 160
"""Landmarks outside circle(ABC) watched by the slide of :meth:`Navigator.cross` that goes on
past the center of ``ABC`` to the far side (the angle at ``C`` obtuse): the neighbour across
``AB`` is the first of the far side to join, and it may rank far down the reading at the
center (landmarks join in the order of their power over their distance from line ``AB``);
a slide that misses it goes out to the next watched one and the descent comes back. Watched
landmarks cost one comparison each per segment (:class:`~distorder.robot.motion.Joins`).
On clustered n = 1,000, seed 1 (a diagnostic run), the neighbour ranked 110th there: with 16
watched one such slide went 0.98 times the circumcenter MST out and 0.82 back, and the path
fell from 4.45 to 2.81 times the MST with 160 (n = 2,000 uniform: 7.2 s of CPU, from 6.5)."""
EARLY = 12
"""Landmarks nearest the midpoint tracked on the first leg of a side test by a slide
(:meth:`Navigator.cross`, step (1)): the leg ends at the first change of their reading
once the robot has left the midpoint, so the slide starts near it. On uniform and
clustered sets of 100 and 300 landmarks the path over the circumcenter MST fell by about
a fifth against stopping only where the candidate is as near as an endpoint (diagnostic
runs of five sets: 4.91 to 3.19, 3.71 to 3.04, 4.74 to 3.32); 3 did a little less."""


SWAPS = 256
"""Landmarks nearest the midpoint ``M`` of ``AB`` among which :meth:`Navigator._cross`
looks for pairs whose order at ``M`` and at the center of ``ABC`` differ (step (5)), of
which the slide tracks the pairs of most promise, :data:`SWAP_LABELS` landmarks in all,
and :data:`SWAP_WATCH` of the first landmarks outside its circle beside ``C`` and ``D``:
all tracked, where a slide without pairs watches :data:`TRACKED` at the cost of two
(:class:`~distorder.robot.motion.Joins`). The walk uses them in Fact 10's tests only
(``swaps``), where a pair's tie near ``M`` ends a corner's test near the hull, not back
at the center. Diagnostic runs, convex n = 300, seeds 1-3, path over the circumcenter MST
with 8 of 64 landmarks: 25.9, 30.5, 36.7; 16 of 128: 21.4, 22.0, 29.5; 16 of 256: 21.1,
20.5, 28.8 (no better with 512, or 32 of them); n = 1,000, seed 1: 73.0, 30.6, 23.5 (21.7
with 512, at twice the CPU time), 6.4 s of CPU with 64, 9.5 s with 256 (the pairs found
over ranks read once, not by comparing readings pair by pair: 37 s so); uniform and
clustered n = 50 to 1,000, seeds
1-10: the same paths to two decimals. Earlier, with pairs in every side test (convex n =
300, seed 1: 199 without pairs, 122 with those of 64 landmarks, at ten times the wall
time), 4 watched let a slide on the far side pass the neighbour (uniform n = 100, seed 1,
2.89 to 3.93)."""
SWAP_LABELS = 16
"""See :data:`SWAPS`."""
SWAP_WATCH = 16
"""See :data:`SWAPS`."""


def _swaps(
    m: Reading, at_o: Reading, skip: Container[str], k: int, labels: int = 0
) -> list[tuple[str, str]]:
    """The pairs ``(Y, Z)`` of the first ``k`` labels of ``m`` not in ``skip`` with ``Y``
    strictly nearer than ``Z`` in ``m`` and ``Z`` strictly nearer than ``Y`` in ``at_o``;
    with ``labels``, only the pairs of most promise, of at most that many labels in all.

    Examples
    --------
    >>> _swaps(Reading(("a", "b", "y", "z", "w")), Reading(("z", "a", "b", "w", "y")), "ab", 3)
    [('y', 'z'), ('y', 'w')]
    """
    first = [x for x in islice((x for x in m if x not in skip), k)]
    rank_m = [m.rank(x) for x in first]  # (tied labels share a rank: strict order only)
    rank_o = [at_o.rank(x) for x in first]
    pairs = [
        (i, j)
        for i, (ri, oi) in enumerate(zip(rank_m, rank_o, strict=True))
        for j in range(i + 1, len(first))
        if ri < rank_m[j] and rank_o[j] < oi
    ]
    if not labels:
        return [(first[i], first[j]) for i, j in pairs]
    o = [at_o.position(x) for x in first]
    # nearly tied at M, far apart at O: their tie is nearest M
    pairs.sort(key=lambda p: (p[1] - p[0]) / (o[p[0]] - o[p[1]]))
    got: list[tuple[str, str]] = []
    seen: set[int] = set()
    for i, j in pairs:
        if len(seen | {i, j}) > labels:
            continue
        got.append((first[i], first[j]))
        seen.update((i, j))
    return got


def _away_nearer(A: str, B: str) -> Callable[[Reading], Primitive]:
    """AWAY from the nearer of ``A`` and ``B``: on their bisector, a slide away from their
    midpoint (Proposition 1)."""

    def policy(r: Reading) -> Primitive:
        return AWAY(A) if r.closer(A, B) else AWAY(B)

    return policy


def _toward_farther(A: str, B: str) -> Callable[[Reading], Primitive]:
    """TOWARD the farther of ``A`` and ``B``: on their bisector, a slide toward their
    midpoint, where it comes to rest (Proposition 1, Lemma 1')."""

    def policy(r: Reading) -> Primitive:
        return TOWARD(B) if r.closer(A, B) else TOWARD(A)

    return policy


def _one_of_each_tie(r: Reading, labels: Iterable[str]) -> list[str]:
    """``labels`` (once each, in order) without those tied in ``r`` with one kept before:
    a pair mirrored across a bisector is tied all along it, a tie no slide along it breaks
    (see :meth:`Navigator._outward`)."""
    kept: list[str] = []
    for x in dict.fromkeys(labels):
        if not any(r.equidistant(x, y) for y in kept):
            kept.append(x)
    return kept


def outside(
    r: Reading, on: str, skip: Container[str], known: Container[str], k: int, scan: int = 0
) -> list[str]:
    """The first ``k`` labels of ``r`` strictly farther than ``on``, not in ``skip`` nor
    ``known``, among the ``scan`` (default :data:`_SCANNED`) labels after ``on``.

    Examples
    --------
    >>> r = Reading(("d", "a", "b", "e", "f", "g"), {2})
    >>> outside(r, "a", skip=("f",), known=("e",), k=2)
    ['g']
    """
    got: list[str] = []
    start = r.position(on)  # (those before it are inside the circle: a circle may hold many)
    for x in islice(r, start, start + (scan or _SCANNED)):
        if x in skip or x in known or not r.closer(on, x):
            continue
        got.append(x)
        if len(got) == k:
            break
    return got


class Navigator:
    """Algorithm 5 with memory of circumcenter and midpoint readings (see module docstring).

    Parameters
    ----------
    robot
        The robot to drive.
    progress
        Optional object with ``update(n)``, told of every navigation.
    memory
        Circumcenter readings already taken (a :class:`Memory`), to reuse.
    sees
        The landmarks this navigator sees (default: all); see :meth:`restricted`.
    exact
        Whether the readings are exact (the ideal sensor): only then are the last labels
        of readings kept as hull vertices (:attr:`extreme`) and a midpoint not visited
        again when the robot has not moved since it stopped there.
    farthest_start
        Whether circumcenters and midpoints are reached from where the robot stands, by
        motions that may end at rest (:meth:`_from_here`, Lemma 3', and
        :meth:`_goto_midpoint`, Lemma 1'; only with exact readings): the walk's choice.

    Examples
    --------
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.world import World
    >>> robot = World(default_landmarks()).robot()
    >>> nav = Navigator(robot)
    >>> print(nav.circumcenter("A", "B", "D"))  # one navigation: Algorithm 5
    A = B = D < E < K < G < C < H < F < I < J < L
    >>> nav.circumcenter("D", "B", "A") == nav.circumcenter("A", "B", "D")  # remembered
    True
    >>> robot.counters.navigations, nav.angle_type("A", "B", "D")  # the midpoint of AD
    (1, 'acute')
    """

    def __init__(
        self,
        robot: Robot,
        progress: Progress | None = None,
        memory: Memory | None = None,
        sees: Iterable[str] | None = None,
        exact: bool = True,
        farthest_start: bool = False,
    ) -> None:
        self.robot = robot
        self.exact = exact  # readings exact: Fact 12 and "it has not moved" may be used
        self.farthest_start = farthest_start and exact  # Lemma 3' (see _from_here)
        self._keep = None if sees is None else frozenset(sees)
        self.labels: tuple[str, ...] = tuple(
            lab for lab in robot.labels if self._keep is None or lab in self._keep
        )
        self.memory = memory if memory is not None else Memory(sorted(robot.labels))
        self.midpoints: dict[frozenset[str], Reading] = {}
        # (edge AB, C) -> landmarks a slide (cross) proved on C's side of line AB
        self.sides: dict[tuple[frozenset[str], str], set[str]] = {}
        self.through: dict[frozenset[str], list[str]] = {}  # edge -> third vertices visited
        for a, b, c in self.memory.triples():
            for x, y, z in ((a, b, c), (a, c, b), (b, c, a)):
                self.through.setdefault(frozenset((x, y)), []).append(z)
        self._tick = None if progress is None else progress.update
        self._recent: OrderedDict[Triangle, Reading] = OrderedDict()
        self.extreme: set[str] = set()  # hull vertices: the last label of a reading taken
        # the midpoint the robot last arrived at, with its count of motions then
        self._at: tuple[frozenset[str], int] | None = None

    def restricted(self, labels: Iterable[str]) -> Navigator:
        """The same robot and memory, for the sub-sensor that sees only ``labels`` (Lemma 5:
        its readings are subsequences of the full ones, so everything remembered serves it
        too, and what it measures serves this navigator).

        Examples
        --------
        >>> from distorder.world.landmarks import default_landmarks
        >>> from distorder.world import World
        >>> nav = Navigator(World(default_landmarks()).robot())
        >>> nav.inside("A", "B", "E"), nav.restricted(["A", "B", "E", "K"]).inside("A", "B", "E")
        (['D'], [])
        """
        view = Navigator(
            self.robot, sees=labels, exact=self.exact, farthest_start=self.farthest_start
        )
        view.memory, view.midpoints, view.through = self.memory, self.midpoints, self.through
        return view

    def sense(self) -> Reading:
        """The reading where the robot is, of the landmarks this navigator sees."""
        return self._note(self._seen(self.robot.sense()))

    def _note(self, r: Reading, on: tuple[str, ...] = ()) -> Reading:
        """Keep the last label of a reading of the landmarks this navigator sees, and the
        labels ``on`` the circle about the point if they are tied with it: the landmarks
        farthest from a point are vertices of their convex hull (a disk about the point
        holds them all, and a point on the boundary of a disk that holds a set is an
        extreme point of it), read for free."""
        if not self.exact:  # a noisy reading's last label need not be a hull vertex
            return r
        last = r.last
        self.extreme.add(last)
        if last in on and r.equidistant(*on):
            self.extreme.update(on)
        return r

    def _seen(self, r: Reading) -> Reading:
        return r if self._keep is None else r.restrict(self._keep)

    def angle_type(self, X: str, Y: str, Z: str) -> str | None:
        """The type of ``∠XYZ`` if a visit to the midpoint of ``XZ`` already told it."""
        m = self.midpoints.get(frozenset((X, Z)))
        return None if m is None else type_at_midpoint(m.lean(), X, Y, Z)

    def _moves(self) -> int:
        """The robot's count of motions begun (primitives and slides): the same count, the
        same place."""
        c = self.robot.counters
        return c.primitives + c.slides

    def _goto_midpoint(self, X: str, Z: str, track: tuple[str, ...]) -> None:
        """Reach the midpoint of ``XZ``. Nothing, if the robot has not moved since it last
        arrived there (its own count of motions says so).

        With :attr:`farthest_start`, Lemma 1' (ours): TOWARD the farther of ``X`` and ``Z``
        until the robot comes to rest (:class:`~distorder.robot.motion.Rest`), from
        anywhere. *Proof:* a straight segment toward the farther one meets their bisector
        (at that landmark it is the nearer); on the bisector both sides point out of their
        preimages, and the sum of the two unit vectors, mirror images across it, points
        along it to the midpoint ``M`` and vanishes only there (Proposition 1, case 1): the
        robot slides to ``M`` and rests. The path is at most ``|pe| + |eX| = |pZ|`` (``e``
        the point of the bisector met, ``Z`` the farther; ``|eM| <= |eX|``), with no
        landmark visited.

        Otherwise Algorithm 1's motion: TOWARD one endpoint, then TOWARD the other until
        they are equidistant. Either order ends at the midpoint; the robot starts with
        whichever its reading says is closer, which shortens the path."""
        here = frozenset((X, Z))
        if self.exact and self._at == (here, self._moves()):
            return
        farther = _toward_farther(X, Z)
        if self.farthest_start and self.robot.run(farther, Rest(), track=(X, Z)).equidistant(X, Z):
            self._at = (here, self._moves())
            return  # (the polling engine feels rest near the midpoint: on from there)
        if self.robot.sense(track=(X, Z)).closer(Z, X):
            X, Z = Z, X
        self.robot.toward(X, track=track)
        self.robot.toward(Z, until=Equidistant(X, Z), track=track)
        self._at = (here, self._moves())

    def _rested(self, X: str, Z: str, track: tuple[str, ...]) -> Reading:
        """The robot has come to rest at the midpoint of ``XZ`` by a motion of its own:
        note that it stands there and remember the reading (:meth:`_midpoint`, no motion)."""
        self._at = (frozenset((X, Z)), self._moves())
        return self._midpoint(X, Z, track)

    def _midpoint(self, X: str, Z: str, track: tuple[str, ...]) -> Reading:
        """Visit the midpoint of ``XZ`` and remember the full reading there."""
        self._goto_midpoint(X, Z, track)
        r = self.robot.sense()
        self.midpoints[frozenset((X, Z))] = r.lean()
        self._note(self._seen(r), (X, Z))
        return r

    def midpoint(self, X: str, Z: str) -> Reading:
        """The reading at the midpoint of ``XZ``: remembered, or visited now (Lemma 1)."""
        m = self.midpoint_reading(X, Z)
        return m if m is not None else self._seen(self._midpoint(X, Z, (X, Z)))

    def _from_here(self, abc: tuple[str, str, str]) -> bool:
        """Lemma 3' (Algorithm 3 from anywhere; ours): reach the circumcenter ``O`` of
        ``abc`` from where the robot stands, with no angle type known and no trip to a
        landmark. The robot runs Algorithm 3's policy, ``TOWARD(LAST_abc)``, until the three
        are equidistant or it comes to rest (:class:`~distorder.robot.motion.Rest`); at rest
        it stands at the midpoint of the two farthest, ``X`` and ``Z``, the third ``Y``
        strictly closer, so ``∠XYZ`` is obtuse, and Algorithm 4 goes on from there (the
        midpoint is where Lemma 4 starts it; its reading is kept, as Algorithm 1's is).

        *Proof.* (i) With one farthest ``L`` the robot moves straight toward it; ``|pL|``
        shrinks at unit rate, faster than any other distance, and at ``L`` it is the
        nearest, so another becomes tied with ``L`` first: the robot reaches a point where
        ``L`` and some ``K`` are tied farthest (or all three are: ``O``, and the run stops).
        (ii) With two tied farthest ``X``, ``Z`` and the third closer: on each side of their
        bisector the policy says TOWARD the farther, which points out of that side (moving
        toward it shrinks its distance faster than the other's); the two unit vectors are
        mirror images across the bisector, so their sum lies along it, points to the
        midpoint ``M`` of ``XZ`` and vanishes only at ``M``: the robot slides toward ``M``
        (Proposition 1, case 1). The third becomes tied with ``X`` and ``Z`` on the bisector
        only at ``O``, where the run stops; otherwise the robot comes to rest at ``M`` with
        ``|MY| < |MX|``: ``Y`` is strictly inside the circle on diameter ``XZ``, ``∠XYZ`` is
        obtuse (a right angle puts ``Y`` on that circle: ``M = O``, the stop). So the run is
        at most one straight segment and one slide, and ends at ``O`` or at ``M``: the
        center of the smallest disk holding the three. Lemma 3 is the acute case.

        Returns whether the robot stands at ``O``: False only where a stop is not exact (the
        polling engine feels rest near ``M``, not at it), and Algorithm 5 goes on from there.
        """
        X, Y, Z = abc

        def policy(r: Reading) -> Primitive:
            return TOWARD(r.last_of(abc))

        r = self.robot.run(policy, Equidistant(X, Y, Z, rest=True), track=abc)
        if r.equidistant(X, Y, Z):
            return True
        Y = r.first  # at rest: the two farthest are tied, the third strictly closer
        X, Z = (v for v in abc if v != Y)
        if not r.equidistant(X, Z):
            return False  # not exactly at the midpoint (the polling engine)
        self._rested(X, Z, abc)  # where the robot stands: the reading is free
        obtuse_from_midpoint(self.robot, X, Y, Z)
        return True

    def _reach(self, A: str, B: str, C: str) -> None:
        abc = (A, B, C)
        plan = [(abc[i], abc[j], abc[k]) for i, j, k in _ORDERS]
        if self.farthest_start and self._from_here(abc):
            return
        for X, Y, Z in plan:  # an obtuse or right angle already known: go straight there
            kind = self.angle_type(X, Y, Z)
            if kind in (OBTUSE, RIGHT):
                self._goto_midpoint(X, Z, abc)  # where Algorithm 4 starts, or Lemma 2
                if kind == OBTUSE:
                    obtuse_from_midpoint(self.robot, X, Y, Z)
                return
        for X, Y, Z in plan:
            if self.angle_type(X, Y, Z) == ACUTE:
                continue
            kind = type_at_midpoint(self._midpoint(X, Z, abc), X, Y, Z)
            if kind == OBTUSE:
                obtuse_from_midpoint(self.robot, X, Y, Z)
                return
            if kind == RIGHT:
                return
        circumcenter_acute(self.robot, A, B, C)

    def circumcenter(self, A: str, B: str, C: str) -> Reading:
        """The full reading at the circumcenter of ``ABC``: remembered, or reached now
        (one navigation) by Algorithm 5 with the angle types already known."""
        t = triple(A, B, C)
        r = self._recent.get(t)
        if r is not None:
            self._recent.move_to_end(t)
            return self._seen(r)
        if t in self.memory:
            return self._seen(self._hold(t, self.memory.reading(t)))
        with self.robot.navigation(",".join(t)):
            self._reach(*t)
            r = self.robot.sense()
        self._record(t, r)
        return self._seen(r)

    def _record(self, t: Triangle, r: Reading) -> None:
        """Remember the full reading ``r`` at the circumcenter of ``t``, just reached."""
        self.memory.remember(t, r)
        self._hold(t, r)
        self._note(self._seen(r), t)
        a, b, c = t
        for x, y, z in ((a, b, c), (a, c, b), (b, c, a)):
            self.through.setdefault(frozenset((x, y)), []).append(z)
        if self._tick is not None:
            self._tick(1)

    def _hold(self, t: Triangle, r: Reading) -> Reading:
        """Keep the reading object for ``t`` among the most recently used, with what was
        read of it (memory keeps readings lean: what was read is computed again)."""
        self._recent[t] = r
        if len(self._recent) > _RECENT:
            self._recent.popitem(last=False)
        return r

    def slide_out(
        self, A: str, B: str, D: str, near: Reading | None = None, track: int = 4
    ) -> Triangle | None:
        """The descent of Fact 5 in one motion (Fact 7's shortcut), when it is safe.

        The robot is at the center of circle(ABD), whose inside ``I`` is not empty and lies
        on one side of ``AB``; circles through ``A`` and ``B`` with centers farther toward
        the other side hold ever fewer of ``I``. Sliding along the bisector of ``A`` and
        ``B`` (Proposition 1: TOWARD the farther of the two, or AWAY from the nearer),
        tracking ``A``, ``B`` and (at most ``track`` of) ``I``, the robot stops where the last
        of them leaves: most often the center of the empty circle of the descent's end.
        Returns the triangle reached; one navigation, one full reading there (remembered),
        in place of one per step of the descent.

        The slide's direction keeps to one side of the midpoint of ``AB``, where the two
        directions would cancel, so the motion's end is certain: AWAY when the angle at
        ``D`` is obtuse (the center is strictly on the far side of ``AB`` from ``D`` and
        moves away from the midpoint), TOWARD when it is acute and the remembered reading
        at the midpoint puts every landmark of ``I`` strictly outside the circle on
        diameter ``AB`` (all their centers lie on ``D``'s side). Otherwise, or when the robot
        is not at the center of circle(ABD), or some circle(ABX), X in ``I``, is already
        remembered, returns None and does nothing: the descent goes on by a navigation.

        A right angle at ``D`` is such a case: the center of circle(ABD) is the midpoint
        ``M`` itself, where ``AWAY(A)`` and ``AWAY(B)`` (as ``TOWARD(A)`` and
        ``TOWARD(B)``) are opposite and cancel (Proposition 1, case 1): a slide started there
        comes to rest at once, it leaves ``M`` in neither direction (integer sets have right
        angles: ``l4, l9, l10`` of the first set of ``tests/test_walk.py``'s
        ``STUCK_SETS``, where the descent of Fact 10's corner test started one).
        """
        here = self.robot.sense(track=(A, B, D))
        if not here.equidistant(A, B, D):
            return None
        inside = self.circle(A, B, D)
        # every remembered circle(ABX) is one of circles_through(A, B): _record keeps both
        if not inside or any(x in inside for x in self.circles_through(A, B)):
            return None
        kind = self.angle_type(A, D, B)
        if kind == RIGHT:
            return None  # the robot stands at M, where the slide would rest at once
        if kind == OBTUSE:
            away = True
        else:
            m = self.midpoints.get(frozenset((A, B)))
            others = (self.angle_type(D, A, B), self.angle_type(A, B, D))
            if not (kind == ACUTE or OBTUSE in others) or m is None:
                return None  # the side of the midpoint is not known
            m = m.lean()
            for x in m:  # the landmarks not strictly outside the circle on diameter AB
                if m.closer(A, x):
                    break
                if x in inside:
                    return None
            away = False
        return self._slide(A, B, inside, near, away, track)

    def _slide(
        self, A: str, B: str, inside: Inside, near: Reading | None, away: bool, track: int
    ) -> Triangle:
        """Slide along the bisector of ``A`` and ``B`` (AWAY from the nearer if ``away``,
        else TOWARD the farther) until the last of (at most ``track`` of) ``inside`` that
        is tracked leaves the circle about the robot through ``A`` and ``B``; record the
        reading there (one navigation). The caller has proved that the slide ends, and with
        exact readings one of them is tied with ``A`` and ``B`` where it does; a reading that
        says otherwise (a noisy sensor's fresh reading there) is a
        :class:`~distorder.robot.ContradictionError`."""
        # the slide costs an event at every swap among the tracked landmarks: track only the
        # few most likely to leave last (those first in ``near``, as in Fact 5's descent);
        # if another is still inside where they have left, the descent goes on from there
        tracked = inside.nearest(near, track) if near is not None else inside.head(track)
        tracked = _one_of_each_tie(self.robot.sense(track=tracked), tracked)
        leaving = set(tracked)

        def policy(r: Reading) -> Primitive:
            near, far = (A, B) if r.closer(A, B) else (B, A)
            return AWAY(near) if away else TOWARD(far)

        def emptied(r: Reading) -> bool:
            return (
                r.equidistant(A, B)
                and not any(r.closer(x, A) for x in leaving)
                and any(r.equidistant(x, A) for x in leaving)
            )

        end: list[Triangle] = []
        with self.robot.navigation(lambda: ",".join(end[0])):
            self.robot.run(policy, When(emptied), track=(A, B, *tracked))
            r = self.robot.sense()
            N = next((x for x in tracked if r.equidistant(x, A, B)), None)
            if N is None:  # the stop held, the reading there says otherwise: never exact
                raise ContradictionError(
                    f"a slide along the bisector of {A} and {B} stopped where the last "
                    "landmark it tracked inside their circle left it, and the reading there "
                    f"has {A} and {B} tied with none of them: the readings contradict each other"
                )
            end.append(triple(A, B, N))
        self._record(end[0], r)
        return end[0]

    def cross(
        self,
        A: str,
        B: str,
        C: str,
        D: str,
        near: Reading,
        more: Iterable[str] = (),
        known: Container[str] = (),
        swaps: bool = False,
    ) -> tuple[bool, Triangle | Inside | None] | None:
        """:meth:`_cross`, remembering (Fact 8) the landmarks it proves on ``C``'s side of
        ``AB`` (``D``, and the landmark that joined on ``C``'s side, if one did): :meth:`same_side`
        gives them back, and none is tried again. ``swaps``: step (5) of :meth:`_cross`
        may end a slide on ``C``'s side short of the center of ``ABC``, so that the robot
        may not stand there after it."""
        got = self._cross((A, B, C, D), near, more, known, swaps)
        if got is not None and not got[0]:
            on = self.sides.setdefault((frozenset((A, B)), C), set())
            on.add(D)
            if isinstance(got[1], Inside):
                on.update(x for x in got[1].abc if x not in (A, B))
        return got

    def from_center(
        self, A: str, B: str, C: str, near: Reading, watch: Iterable[str]
    ) -> Triangle | None:
        """Fact 14 (the crossing from the center; ours): from the center ``O`` of the
        Delaunay triangle ``ABC``, slide along the bisector of ``A`` and ``B`` toward their
        midpoint ``M`` (TOWARD the farther of the two), tracking ``watch``, until one of them
        joins the circle through ``A`` and ``B`` about the robot or the robot comes to rest
        at ``M`` (:class:`~distorder.robot.motion.Rest`). If one joined and ``C`` is outside
        that circle, it is on the far side of ``AB`` and the robot stands at the center of
        circle(ABX) (reached, remembered), most often the neighbour across ``AB`` itself;
        if the circle holds others, they joined before ``X``, and slides back (AWAY from
        the nearer of ``A`` and ``B``, tracking them, :meth:`_slide`) end where the last of
        them leaves: the descent of Fact 5, and the midpoint is never visited. Returns the
        triangle where it ends (its circle empty, but for a right angle at ``X``, where the
        robot rests at ``M`` and the descent is the caller's). ``near``: the reading at
        the center of ``ABC``. Otherwise the robot goes on to ``M`` (Lemma 1'), whose
        reading is kept, and returns None: the crossing goes on from ``M`` as before. None
        at once, without moving, if the robot is not at ``O`` or cannot rest (inexact
        readings).

        *Proof.* With ``t`` the signed position of the center on the bisector (positive on
        ``C``'s side, 0 at ``M``; proof of :meth:`_cross`), a landmark ``Y`` on ``C``'s side
        is inside iff ``t > t_Y``, one on the far side iff ``t < t_Y``, and circle(ABC) is
        empty: ``t_Y > t_C`` on ``C``'s side (``Y`` not ``C``), ``t_Y < t_C`` on the far side.
        The slide moves ``t`` monotonically from ``t_C`` toward 0. ``C`` is outside where it
        stops iff ``t < t_C`` there, so then ``t`` decreased all along, and no landmark of
        ``C``'s side was ever tied with ``A`` and ``B`` (that needs ``t = t_Y >= t_C``): the
        one that joined is on the far side, and everything inside that circle is too (Fact
        5's premise): each ``Y`` of them has ``t < t_Y < t_C``, and the neighbour across
        ``AB`` is the one of largest ``t_Y``. Sliding back increases ``t`` from ``t > 0``
        (away from ``M``): landmarks of the far side only leave, at their ``t_Y``, those of
        ``C``'s side join only beyond ``t_C``; so the slide back ends before ``t_C``, where
        the last tracked one leaves, and the inside strictly shrinks. The motion ends: at
        ``M`` at the latest, where the two directions cancel (Lemma 1').
        """
        if not self.at_center(A, B, C):
            return None
        watch = [x for x in dict.fromkeys(watch) if x not in (A, B, C)]
        farther = _toward_farther(A, B)

        # the slide keeps A and B tied: the watched are compared with A only (Joins)
        stop = Joins(A, *watch, rest=True)
        self.robot.run(farther, stop, track=(A, B))
        full = self.robot.sense()
        seen = self._note(self._seen(full))
        on = [x for x in watch if seen.equidistant(x, A)]
        if on and seen.closer(A, C):  # C outside: t < t_C, the far side
            t = self._arrive(triple(A, B, on[0]), full)
            inside = self.circle(*t)
            while inside and stop.joined is not None:  # (not at rest at M): back toward
                # the center of ABC, Fact 5 in slides
                t = self._slide(A, B, inside, near, away=True, track=4)
                inside = self.circle(*t)
            return t
        if not on:  # at rest: at M
            self._rested(A, B, (A, B))
        else:  # C inside: on C's side, short of M: on to it (Lemma 1')
            self._midpoint(A, B, (A, B))
        return None

    def at_center(self, A: str, B: str, C: str) -> bool:
        """Whether the robot can rest (exact readings) and stands exactly at the center of
        circle(ABC), where :meth:`from_center`, :meth:`seen_from` and :meth:`past_center`
        start (one reading of the three)."""
        return self.farthest_start and self.robot.sense(track=(A, B, C)).equidistant(A, B, C)

    def goto_center(self, A: str, B: str, C: str) -> None:
        """Go to the center of circle(ABC) from where the robot stands, by Lemma 3'
        (:meth:`_from_here`: no landmark visited), unless it stands there; nothing where
        the robot cannot rest (inexact readings). No navigation is counted: the reading
        there is remembered (the walk goes back to a triangle it knows, to cross an edge
        of it from its center)."""
        if self.farthest_start and not self.at_center(A, B, C):
            self._from_here((A, B, C))

    def seen_from(self, X: str, abc: tuple[str, str, str]) -> Reading | None:
        """The order of the three landmarks ``abc`` as seen from landmark ``X``, read at
        the center ``O`` of their circle, where the robot stands (ours): a glance TOWARD
        ``X`` (:meth:`~distorder.robot.Robot.glance`), tracking ``abc`` and ``X``; the
        robot does not move. Returns that reading: the three are in it as seen from ``X``.
        None at once if the robot is not at ``O`` or cannot rest (inexact readings).

        *Proof.* With ``O`` as the origin, ``R`` the radius and ``u`` the unit vector toward
        ``X``, at the point ``su`` (``s > 0``) ``|su - V|^2 = R^2 + s^2 - 2s u·V`` for each
        ``V`` of the three: their order is that of ``-u·V``, the same all along the open ray
        (the order just after ``O``, which the glance reads), and at ``s = |X|`` it is the
        order seen from ``X``. (Before glances, the robot went along the ray to its first
        event and back, a trip as long as that event was far: from the far center of a
        sliver on the hull, a trip across the set.)

        Examples
        --------
        >>> from distorder.world import Landmarks, World
        >>> world = World(Landmarks.from_points([(0, 0), (6, 0), (1, 4), (9, 9)]))
        >>> nav = Navigator(world.robot(), farthest_start=True)
        >>> _ = nav.circumcenter("l1", "l2", "l3")
        >>> r = nav.seen_from("l4", ("l1", "l2", "l3"))  # from (9, 9): 89 < 90 < 162
        >>> r.in_order(["l1", "l2", "l3"]), world.position(nav.robot)  # at the center
        (['l3', 'l2', 'l1'], (Fraction(3, 1), Fraction(11, 8)))
        """
        if not self.at_center(*abc):
            return None
        return self._sighted(X, abc)

    def _sighted(self, X: str, abc: tuple[str, str, str]) -> Reading:
        """:meth:`seen_from` where the robot is known to stand at the center of ``abc``."""
        return self.robot.glance(TOWARD(X), track=(*abc, X) if X not in abc else abc)

    def nearer_to(self, V: str, P: str, Q: str) -> str | None:
        """Which of ``P`` and ``Q`` is nearer to ``V``, read at the center ``O`` of the
        Delaunay triangle ``VPQ``, where the robot stands (ours; a planning aid, which
        decides nothing: :func:`~distorder.robot.strategies.walk.walk` orders two pending
        edges by it): :meth:`seen_from` ``V``. None at once, without moving, if the robot
        is not at ``O`` or cannot rest (inexact readings).

        *Proof.* :meth:`seen_from`'s reading gives ``P`` and ``Q`` in the order they have
        as seen from ``V`` (never tied: no landmark is equidistant from two others).

        Examples
        --------
        >>> from distorder.world import Landmarks, World
        >>> world = World(Landmarks.from_points([(0, 0), (6, 0), (1, 4), (9, 9)]))
        >>> nav = Navigator(world.robot(), farthest_start=True)
        >>> _ = nav.circumcenter("l1", "l2", "l3")  # |l1 l3| < |l1 l2|
        >>> nav.nearer_to("l1", "l2", "l3"), world.position(nav.robot)
        ('l3', (Fraction(3, 1), Fraction(11, 8)))
        """
        r = self.seen_from(V, (V, P, Q))
        if r is None:
            return None
        return P if r.closer(P, Q) else Q

    def past_center(
        self,
        A: str,
        B: str,
        C: str,
        beyond: Callable[[], list[str]],
        candidates: Iterable[str],
        tries: int,
    ) -> Triangle | Literal[False] | None:
        """Cross edge ``AB`` of the Delaunay triangle ``ABC`` outward from its center ``O``,
        where the robot stands, if the angle at ``C`` is obtuse (``O`` beyond ``AB``) and a
        landmark is seen to lie across ``AB`` (ours, Fact 15 of
        :mod:`~distorder.robot.strategies.walk`): no visit to the midpoint ``M`` of ``AB``,
        from which the crossing would go back out past ``O``.

        (1) A glance (:meth:`~distorder.robot.Robot.glance`) along the slide from ``O``
        toward ``M`` (TOWARD the farther of ``A`` and ``B``), tracking the three: ``C`` is
        inside the circle through ``A`` and ``B`` just after ``O`` iff the angle at ``C`` is
        obtuse. Acute or right (``O`` is then ``M``, where the slide rests at once):
        False, and :meth:`from_center` goes on from ``O``. (2) Obtuse:
        :meth:`seen_from` each of ``candidates`` in turn, at most ``tries``: a landmark
        ``X`` seen with ``C`` strictly farther than ``A`` and ``B`` lies strictly across
        ``AB``. (3) For the first such ``X``: slide from ``O`` along the bisector away from
        ``M`` until ``X`` or one of ``beyond()`` joins the circle through ``A`` and ``B``; the
        triangle there is returned (reached, remembered), its circle holding only
        landmarks across ``AB`` (Fact 5's premise: the descent from it ends at the
        neighbour across ``AB``). None, at ``O``, if no candidate is so seen; None at once
        if the robot is not at ``O`` or cannot rest (inexact readings). Steps (1) and (2)
        do not move the robot.

        *Proof.* (1) With ``t`` the signed position of the center on the bisector
        (positive on ``C``'s side, 0 at ``M``), ``C`` is inside iff ``t > t_C``, and the
        slide starts at ``t_C``: it moves toward ``M``, so ``t`` increases iff ``t_C < 0``,
        iff ``O`` is on the far side of ``AB``, iff the angle at ``C`` is obtuse. (2) With
        ``O`` as the origin ``|A| = |B| = |C|``, so ``|X - A|^2 - |X - C|^2 = 2 X·(C - A)``:
        ``C`` farther than ``A`` and ``B`` from ``X`` means ``X·(C - A) < 0`` and
        ``X·(C - B) < 0``. The angle at ``C`` obtuse, those at ``A`` and ``B`` are acute, so
        the unit normal ``n`` of ``AB`` toward ``C`` lies between the directions of
        ``C - A`` and ``C - B``: ``n = λ(C - A) + μ(C - B)`` with ``λ, μ >= 0`` not both 0,
        and ``n·X < 0 = n·O < n·A`` (``O`` is on the far side): ``X`` is strictly on the far
        side. (3) Away from ``M`` the circle gains on the far side and loses on ``C``'s: a
        landmark ``Y`` of ``C``'s side is inside iff ``t > t_Y > t_C``, never on this
        slide; one of the far side iff ``t < t_Y``, and ``t_Y < t_C`` (circle(ABC) is
        empty). So only landmarks of the far side join, ``X`` at ``t_X`` at the latest,
        and the circle where the slide stops holds only landmarks of the far side.
        """
        if not self.at_center(A, B, C):
            return None
        abc = (A, B, C)
        q = self.robot.glance(_toward_farther(A, B), track=abc)
        if not q.closer(C, A):
            return False  # acute, or right (O is M, where the slide rests at once)
        for X in islice((x for x in candidates if x not in abc), tries):
            r = self._sighted(X, abc)  # (at O: the glances do not move the robot)
            if r.closer(A, C) and r.closer(B, C):  # X on the far side of AB
                full = self.robot.sense()
                W, full = self._outward(A, B, [X, *beyond()], full)
                assert W is not None  # (no pairs)
                return self._arrive(triple(A, B, W), full)
        return None

    def same_side(self, A: str, B: str, C: str) -> set[str]:
        """The landmarks a slide proved on ``C``'s side of line ``AB`` (see :meth:`cross`)."""
        return self.sides.get((frozenset((A, B)), C), set())

    def _cross(
        self,
        abcd: tuple[str, str, str, str],
        near: Reading,
        more: Iterable[str],
        known: Container[str],
        swaps: bool = False,
    ) -> tuple[bool, Triangle | Inside | None] | None:
        """The side test of Fact 3 for ``D`` across edge ``AB`` of Delaunay triangle
        ``ABC``, and on the far side the crossing, by sliding along the bisector of ``A``
        and ``B`` from the midpoint of ``AB`` (Fact 7's shortcut): no landmark is visited
        and, on ``C``'s side, no new circumcenter is reached.

        Premise: the reading at the midpoint ``M`` of ``AB`` is remembered, ``D`` is outside
        the circle on diameter ``AB`` (its angle is acute; inside, Fact 11 tells its side
        already), and either the angle at ``C`` is obtuse or that circle is empty (it is,
        for a right angle at ``C``: it is circle(ABC), see (3c)); and the robot can stand
        exactly at ``M`` (exact ties: not on the polling engine, where it returns None after
        the visit). Otherwise it returns None. ``near``: the reading at the center of
        ``ABC`` (to choose what to track); ``more``: other landmarks to track (those inside
        the circle where a slide starts are not, see (4)); ``known``: landmarks known to be
        on ``C``'s side (not tracked where they cannot join, (4)); ``swaps``: whether step
        (5) may end a slide on ``C``'s side before ``O``.

        Returns ``(False, inside)``: ``D`` is on ``C``'s side, and so is every landmark of
        ``inside`` (an :class:`Inside`, or None); ``(True, t)``: ``D`` is on the far side and
        the robot stands at the center of circle ``t = ABX`` (reached, remembered), ``X`` on
        the far side: the descent of Fact 5 goes on from there.

        *Motion and proof.* Circles through ``A`` and ``B`` form a pencil: with ``t`` the
        signed position of the center on the bisector (positive on ``C``'s side, 0 at
        ``M``), a landmark ``Y`` on ``C``'s side is inside iff ``t > t_Y``, one on the far
        side iff ``t < t_Y`` (``t_Y``: the center of circle(ABY); inside the circle on
        diameter ``AB`` iff ``t_Y < 0`` on ``C``'s side, ``t_Y > 0`` on the far side).
        circle(ABC) is empty: ``t_Y > t_C`` on ``C``'s side (``Y`` not ``C``), ``t_X < t_C``
        on the far side. (1) TOWARD(``D``) from ``M``, tracking ``A``, ``B``, ``D`` and the
        :data:`EARLY` landmarks nearest ``M``, until the first change of their reading off
        ``M`` (``A`` and ``B`` no longer tied): at the latest where ``D`` is as near as
        ``A`` or ``B`` (it comes: at ``D``, ``D`` is the nearest), so at a point ``q`` of the
        open segment ``MD``: ``q`` lies strictly on ``D``'s side of line ``AB`` (no three
        landmarks are collinear). Nothing below needs more of ``q``. (2) TOWARD the farther
        of ``A``, ``B`` until they are tied: the segment from ``q`` to that landmark meets
        the bisector (at the landmark it is the nearer) at a point ``e`` strictly on ``D``'s
        side, off ``M``. Sliding from a
        point of the bisector, AWAY from the nearer of ``A``, ``B`` moves away from ``M``
        and TOWARD the farther toward it (Proposition 1: both sides point across the
        bisector, the sum of their unit vectors along it), and a slide's events are the
        tracked landmarks joining or leaving the circle, at their ``t_Y``.

        (3a) The angle at ``C`` acute and the circle on diameter ``AB`` empty: ``t_C > 0``,
        ``t_Y > t_C`` on ``C``'s side, ``t_X < 0`` on the far side. At ``e``: if ``C`` is
        inside or on the circle, ``t_e >= t_C > 0``: ``D`` is on ``C``'s side, and so is
        everything inside (the far cap lies in the empty circle on diameter ``AB``). If some
        landmark but not ``C`` is inside, ``t_e < 0`` (for ``0 < t_e < t_C`` the circle lies
        in the union of circle(ABC) and the circle on diameter ``AB``): ``D`` and all of them
        are on the far side; the slide toward ``M`` shrinks the far cap, the tracked ones
        leave at their ``t_X < 0``, before ``M``, and it stops where the last of them does.
        If nothing is inside, the slide away from ``M`` on ``e``'s side, tracking ``C``,
        ``D`` and ``more``, stops where one of them joins: on ``C``'s side ``C`` first, at
        ``t_C`` (the robot is back at the center of ``ABC``); on the far side ``D`` at
        ``t_D`` at the latest, and whichever joins first is on the far side.

        (3c) A right angle at ``C``: ``t_C = 0``, ``M`` is the center of ``ABC`` and the
        circle on diameter ``AB`` is circle(ABC), empty; ``e`` is off ``M``, so ``t_e`` is
        not 0, and (3a) holds as it stands: ``C`` inside at ``e`` iff ``t_e > 0`` (``D`` on
        ``C``'s side, with everything inside: the far cap lies in circle(ABC)); else every
        landmark of ``C``'s side is outside (``t_e < 0 < t_Y``), those inside are on the far
        side and leave before ``M`` (``t_X < 0``), and with none inside the slide away
        from ``M`` meets only the far side (``C`` joins only at ``t = 0``, behind it). (5)
        has no pair: its two points are one.

        (3b) The angle at ``C`` obtuse: ``t_C < 0``; every landmark inside the circle on
        diameter ``AB`` is on ``C``'s side (Fact 11), so ``t_X < t_C`` on the far side. At
        ``e``: if ``C`` is not strictly inside, ``t_e <= t_C``, the far side: if some
        landmark is inside (the near cap lies in circle(ABC): all on the far side) the slide
        toward ``M`` stops where the last tracked one leaves, at some ``t_X < t_C``; else
        the slide away from ``M`` stops where the first tracked one joins, ``D`` at the
        latest. If ``C`` is inside and so is a landmark outside the circle on diameter
        ``AB``, ``t_e > 0`` (for ``t_C < t_e < 0`` the circle holds only landmarks inside
        that one): ``D`` is on ``C``'s side, and so is everything inside (its far cap lies
        in the circle on diameter ``AB``, which holds none of the far side). Else the slide
        away from ``M`` tracking ``C``, ``D`` and ``more``: on ``C``'s side ``C`` stays
        inside and the first event is a tracked landmark joining (``D``, outside, at
        ``t_D`` at the latest): ``D`` is on ``C``'s side, and so is all inside that circle
        (as before); on the far side the first event is ``C`` leaving at ``t_C`` (the far
        side's tracked landmarks join only beyond it, those of ``C``'s side never), and the
        slide goes on from the center of ``ABC`` to the first tracked one to join, ``D`` at
        the latest. Every motion ends where the proof says, so none is started whose end is
        not certain (Fact 7).

        (4) What else is tracked. Along a slide away from ``M`` the cap on the robot's side
        of line ``AB`` grows and the other shrinks: landmarks join only on the robot's side,
        and leave only on the other. Every verdict above holds whichever tracked landmark
        is the first to join, so any landmarks strictly outside the circle where the slide
        starts may be tracked beside ``C`` and ``D`` (one inside could leave first, tied
        with ``A`` and ``B`` there as one that joins is: :meth:`_outward` drops them): in
        (3a) on ``C``'s side none but ``C`` joins before ``t_C`` (``t_Y > t_C``), and on the
        far side only the far side's join; in (3b) before ``C`` leaves only ``C``'s side
        joins (the far side's ``t_X < t_C``), after it only the far side. The slides track
        the first landmarks strictly outside the circle where they start (the growing cap
        reaches them first): on the far side, skipping ``known`` (landmarks the caller knows
        on ``C``'s side, which never join there), and beyond the center of ``ABC`` also the
        first landmarks outside circle(ABC) (the first far-side landmark to join there is
        the neighbour across ``AB``); in (3b) before ``C`` leaves, any of them (one joining
        proves ``C``'s side: a nearly collinear ``D`` joins only far out, and a landmark near
        the circle, often one known on ``C``'s side, ends the slide long before). The
        landmark ``X`` that joined on ``C``'s side is on ``C``'s side too: the returned
        :class:`Inside` names it among its circle's landmarks (``abc``).

        (5) A pair's tie (ours; with ``swaps``). In (3a) on ``C``'s side the slide ends
        where ``C`` joins, back at the center ``O`` of ``ABC``; a tie of two other
        landmarks can end it sooner. For landmarks ``Y``, ``Z``, ``|pY|^2 - |pZ|^2`` is
        affine in ``p``, so along the bisector of ``AB`` it changes sign at most once, at
        a point ``q``. If ``Y`` is strictly nearer than ``Z`` in the reading at ``M`` and
        ``Z`` strictly nearer than ``Y`` in the remembered reading at ``O`` (both points
        of the bisector), ``q`` lies strictly between them: ``0 < t_q < t_C``. So if at
        ``e`` the order of such a pair is not the one at ``M``, ``t_e >= t_q > 0``: ``D`` is
        on ``C``'s side. Else the slide away from ``M`` also stops where the two of such a
        pair are tied: on the far side it never meets such a ``q`` and ends as in (3a)
        (``D`` is tracked); on ``C``'s side nothing joins before ``t_C`` (above), so it
        stops at the first such ``q``, and that tie proves ``C``'s side. The verdict is
        the one ``C`` joining gives, near ``M``, without the trip to ``O`` and back. The
        pairs come from the :data:`SWAPS` landmarks nearest ``M`` (:func:`_swaps`).
        """
        A, B, C, D = abcd
        m = self.midpoint_reading(A, B)
        if m is None:
            return None
        right = m.equidistant(A, C)  # (3c): M is the centre of ABC, t_C = 0
        diametral = Inside(m, (A, B, C) if right else (A, B))
        obtuse = m.closer(C, A)
        if D in diametral or (diametral and not obtuse):
            return None  # D's side is known already (Fact 11)
        self._goto_midpoint(A, B, (A, B))
        if not self.robot.sense(track=(A, B)).equidistant(A, B):
            return None  # not exactly at M (the polling engine): the premise fails

        full, here = self._off_midpoint(A, B, D, m)
        # (4): the first landmarks outside the circle here (on the far side, not known)
        watch = [*dict.fromkeys((D, *more, *outside(here, A, (C, D), known, TRACKED)))]
        watch = [x for x in watch if x != C]
        if not obtuse:
            if not here.closer(A, C):  # C inside or on the circle: t_e >= t_C
                return False, Inside(here, (A, B))
            if here.closer(here.first, A):  # some landmark inside, not C: t_e < 0
                return True, self._slide(A, B, Inside(here, (A, B)), near, away=False, track=4)
            # (5): pairs whose tie lies between M and the center of ABC (remembered)
            known_o = swaps and not right and triple(A, B, C) in self.memory
            at_o = self.circumcenter(A, B, C) if known_o else None
            pairs = [] if at_o is None else _swaps(m, at_o, (A, B), SWAPS, SWAP_LABELS)
            if any(not full.closer(y, z) for y, z in pairs):
                return False, None  # a pair's order here is not the one at M: t_e >= t_q > 0
            X, full = self._outward(A, B, [C, *watch], full, keep=2, pairs=pairs, at_m=m)
            if X is None:  # a pair tied (5): at t_q, between M and the center of ABC
                return False, None
            return (False, None) if X == C else (True, self._arrive(triple(A, B, X), full))
        if not here.closer(C, A):  # C outside or on: t_e <= t_C < 0, the far side
            if here.closer(here.first, A):  # the far cap holds some: shrink it toward M
                return True, self._slide(A, B, Inside(here, (A, B)), near, away=False, track=4)
            X, full = self._outward(A, B, watch, full)
            assert X is not None  # (no pairs)
            return True, self._arrive(triple(A, B, X), full)
        inside = Inside(here, (A, B))
        if any(x not in diametral for x in inside):  # t_e > 0: C's side
            return False, inside
        joins = outside(here, A, (C, D), (), TRACKED)  # (4): on C's side, any may join
        X, full = self._outward(A, B, [C, *dict.fromkeys((*watch, *joins))], full, keep=2)
        assert X is not None  # (no pairs)
        if X != C:  # it joined on C's side, where C stays inside
            t = self._arrive(triple(A, B, X), full)
            return False, Inside(self._seen(full), t)
        beyond = outside(near, C, watch, known, BEYOND, 2 * BEYOND)  # (4): outside circle(ABC)
        X, full = self._outward(A, B, [*watch, *beyond], full)  # past the centre: far side
        assert X is not None  # (no pairs)
        return True, self._arrive(triple(A, B, X), full)

    def _off_midpoint(self, A: str, B: str, D: str, m: Reading) -> tuple[Reading, Reading]:
        """Steps (1) and (2) of :meth:`_cross`, from the midpoint ``M`` of ``AB`` (``m``: the
        reading there): TOWARD(``D``) until the first change of the reading of ``A``, ``B``,
        ``D`` and the :data:`EARLY` landmarks nearest ``M`` off ``M``, then TOWARD the farther
        of ``A`` and ``B`` until they are tied, at a point of their bisector strictly on
        ``D``'s side of line ``AB`` (the proof is there). The full reading there, and it as
        this navigator sees it."""

        def off(r: Reading) -> bool:  # the first event off M (D as near as A or B at last)
            return not r.equidistant(A, B)

        near_m = [x for x in islice(m, EARLY + 3) if x not in (A, B, D)][:EARLY]
        self.robot.toward(D, until=When(off), track=(A, B, D, *near_m))
        r = self.robot.sense(track=(A, B))
        if not r.equidistant(A, B):
            far = B if r.closer(A, B) else A
            self.robot.toward(far, until=Equidistant(A, B), track=(A, B))
        full = self.robot.sense()
        return full, self._note(self._seen(full))

    def open_side(self, A: str, B: str, D: str) -> Triangle | None:
        """From the midpoint ``M`` of ``AB``, whose circle on diameter ``AB`` is empty (Fact 1),
        the first circle through ``A`` and ``B`` on ``D``'s side that a landmark joins:
        the robot goes off ``M`` toward ``D`` and back to the bisector, as :meth:`_cross`'s
        steps (1) and (2) do, and slides away from ``M`` (or, if the circle there holds
        some, toward it) until a tracked landmark joins (or the last tracked one leaves).
        Returns the triangle whose center the robot stands at (reached, remembered): on
        ``D``'s side, most often the Delaunay triangle itself; its circle may hold others,
        on ``D``'s side too (the descent of Fact 5 goes on from there). None, without
        moving, if the robot cannot rest exactly at ``M`` (inexact readings).

        *Proof.* With ``t`` the signed position on the bisector, positive on ``D``'s side,
        a landmark ``Y`` on ``D``'s side is inside iff ``t > t_Y``, one on the other side iff
        ``t < t_Y``; the circle at ``t = 0`` is empty, so ``t_Y >= 0`` on ``D``'s side and
        ``t_Y <= 0`` on the other. The point ``e`` reached is strictly on ``D``'s side:
        ``t_e > 0``. Inside the circle at ``e`` are only landmarks of ``D``'s side with
        ``t_Y < t_e``; sliding toward ``M`` they leave, at their ``t_Y``, and nothing joins
        (the other side's join only at ``t <= t_Y <= 0``), so the slide ends where the last
        tracked one leaves, before ``M``. With the circle at ``e`` empty, sliding away from
        ``M`` only landmarks of ``D``'s side join, ``D`` at ``t_D`` at the latest. Either
        way the circle where it ends passes through a landmark of ``D``'s side and holds
        only landmarks of ``D``'s side.
        """
        if not self.farthest_start:
            return None
        m = self._seen(self._midpoint(A, B, (A, B)))  # (nothing, if it stands there)
        if not self.robot.sense(track=(A, B)).equidistant(A, B):
            return None  # not exactly at M (the polling engine)

        full, here = self._off_midpoint(A, B, D, m)
        if here.closer(here.first, A):  # some inside: toward M until the last tracked leaves
            return self._slide(A, B, Inside(here, (A, B)), None, away=False, track=4)
        watch = [D, *outside(here, A, (D,), (), TRACKED)]
        X, full = self._outward(A, B, watch, full)
        assert X is not None  # (no pairs)
        return self._arrive(triple(A, B, X), full)

    def _outward(
        self,
        A: str,
        B: str,
        watch: list[str],
        full: Reading,
        keep: int = 1,
        pairs: list[tuple[str, str]] | None = None,
        at_m: Reading | None = None,
    ) -> tuple[str | None, Reading]:
        """From a point of the bisector of ``A`` and ``B`` (``full``: the reading there),
        AWAY from the nearer of the two (a slide away from their midpoint, Proposition 1)
        until one of ``watch`` is tied with them (the caller has proved one will be); that
        one, and the full reading where the robot stops. With ``pairs`` (step (5) of
        :meth:`_cross`; ``at_m``: the reading at the midpoint ``M`` of ``AB``), the slide
        also stops where the two of a pair are tied, and None stands for the landmark.
        Where the reading after the stop has none of ``watch`` tied with ``A`` and no pair
        ended it (never with exact stops: the polling engine stops past the tie), it raises
        :class:`~distorder.robot.ContradictionError`.

        With pairs every watched landmark is tracked (its ties are events of the motion),
        and of two *mirrored* ones, tied at ``M`` and here, only the first is: for
        landmarks ``x``, ``y``, ``|px|^2 - |py|^2`` is affine in ``p``, so along the
        bisector it vanishes at most once unless it vanishes all along it; tied at two of
        its points (``M``, and this one off ``M``), ``x`` and ``y`` are tied at every point
        of the slide (mirror images across the bisector: ``A, B, x, y`` an isosceles
        trapezoid, cocircular, which general position allows when the circle holds a
        landmark). Tracked, such a pair makes a tie that no motion along the bisector
        breaks, and no slide is defined where it holds beside ``A = B`` (Proposition 1
        orders each tied group along the motion): the motion's end would not be certain
        (Fact 7). Untracked it loses nothing: ``y`` joins where ``x`` does, at the same
        point, and ``(x, y)`` is no pair (a pair is strictly ordered at ``M``); a pair with
        ``y`` is dropped, and the verdicts of step (5) hold for any subset of the pairs and
        of the landmarks watched beside ``C`` and ``D`` (proof (4)). ``C`` (first) is always
        kept; ``D`` (second) is dropped only as ``C``'s mirror image, on ``C``'s side, where
        ``C`` joining gives that verdict (``tests/test_walk.py``'s ``STUCK_SETS``: the
        second set's ``l2, l4, l6, l7``)."""
        # beside the first ``keep`` (C and D), only those strictly outside the circle here,
        # which can only join it (one inside could leave, and be tied with A and B there as
        # one that joins is: proof (4) of _cross); watched, not tracked (Joins), two
        # mirrored across the bisector, tied all along it, join together, either naming it
        watch = [x for i, x in enumerate(watch) if i < keep or full.closer(A, x)]
        on = [x for x in watch if full.equidistant(x, A)]
        if not on:
            policy = _away_nearer(A, B)
            if pairs:  # the pairs' ties are events among tracked landmarks: all tracked
                paired = [x for pair in pairs for x in pair]
                watch = watch[: keep + SWAP_WATCH]
                assert at_m is not None  # (step (5) of _cross passes it)
                kept: list[str] = []  # of mirrored landmarks, the first (see above)
                for x in dict.fromkeys((*watch, *paired)):
                    if not any(at_m.equidistant(x, y) and full.equidistant(x, y) for y in kept):
                        kept.append(x)
                # (``on`` below reads all of ``watch``: a mirror image joins with its twin)
                watching = [x for x in watch if x in kept]
                pairs = [(y, z) for y, z in pairs if y in kept and z in kept]

                def stop(r: Reading) -> bool:
                    return any(r.equidistant(x, A) for x in watching) or any(
                        r.equidistant(y, z) for y, z in pairs
                    )

                track = tuple(dict.fromkeys((A, B, *kept)))
                self.robot.run(policy, When(stop, "joins or a pair tied"), track=track)
            else:  # the slide keeps A and B tied: the watched are compared with A only (Joins)
                self.robot.run(policy, Joins(A, *watch), track=(A, B))
            full = self.robot.sense()
            self._note(self._seen(full))
            on = [x for x in watch if full.equidistant(x, A)]
            if not on and pairs:
                return None, full  # a pair tied (only pairs end the slide otherwise)
            if not on:  # the stop held, the reading there says otherwise: never exact
                raise ContradictionError(
                    f"a slide along the bisector of {A} and {B} stopped where a landmark it "
                    f"watched joined their circle, and the reading there has {A} and {B} "
                    "tied with none of them: the readings contradict each other"
                )
        return on[0], full  # (two at once only on a circle that holds others: either does)

    def _arrive(self, t: Triangle, full: Reading) -> Triangle:
        """The robot stands at the circumcenter of ``t`` (``full``: the reading there): one
        navigation and the reading remembered, if it is reached for the first time."""
        if t not in self.memory:
            with self.robot.navigation(",".join(t)):  # reached by the motion that just ended:
                self.robot.run(lambda r: TOWARD(t[0]), Equidistant(*t), track=t)  # stops at once
            self._record(t, full)
        return t

    def inside(self, A: str, B: str, C: str) -> list[str]:
        """Fact 2: the landmarks inside circle(ABC), nearest to its center first (read at
        its center, reached if not remembered).

        Examples
        --------
        >>> from distorder.world.landmarks import default_landmarks
        >>> from distorder.world import World
        >>> Navigator(World(default_landmarks()).robot()).inside("A", "B", "K")
        ['D', 'E']
        """
        return list(self.circle(A, B, C))

    def circle(self, A: str, B: str, C: str) -> Inside:
        """Fact 2, read only as far as asked: the landmarks inside circle(ABC) as an
        :class:`Inside` of the reading at its center (reached if not remembered).

        Examples
        --------
        >>> from distorder.world.landmarks import default_landmarks
        >>> from distorder.world import World
        >>> inside = Navigator(World(default_landmarks()).robot()).circle("A", "B", "K")
        >>> bool(inside), "E" in inside, "K" in inside, inside.upto(1), inside.upto(2)
        (True, True, False, None, ['D', 'E'])
        """
        return Inside(self.circumcenter(A, B, C), (A, B, C))

    def circles_through(self, A: str, B: str) -> list[str]:
        """The third vertices ``Z`` of every remembered circle(ABZ)."""
        zs = self.through.get(frozenset((A, B)), ())
        return list(zs) if self._keep is None else [z for z in zs if z in self._keep]

    def midpoint_reading(self, A: str, B: str) -> Reading | None:
        """The reading at the midpoint of ``AB`` if it was visited (Algorithm 1), else None."""
        m = self.midpoints.get(frozenset((A, B)))
        return None if m is None else self._seen(m.lean())
