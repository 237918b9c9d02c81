"""Strategies that cope with a noisy sensor: every run bounded, every decision voted on.

The registered strategies (``paper``, ``walk``) are exact algorithms: with the ideal sensor
each run ends where Theorem 1 says and each Delaunay test (Lemma 5) is one reading. With a
noisy sensor a stop condition may never hold (the run meets its budget), a reading at a
circumcenter may list the triple first by chance, and a strategy's invariants may break.
:func:`learn_noisy` runs a registered strategy unchanged behind a :class:`Guard`, a
robot-side body over the robot that

- ends a run that fails (a :class:`~distorder.robot.motion.MotionError`: its budget, an
  escape, a stuck robot) where it is, and abandons the rest of that navigation, whose
  triple is recorded as *unsettled* with the reason;
- filters the full reading at a circumcenter (:func:`filtered_at`): ``votes`` fresh
  readings there, more while they disagree (re-voting), ordered by mean rank with the
  triple tied where the middle of them stands; the strategy reads that one, and the
  fraction of the readings that pass Lemma 5's test made robust to where the robot
  stopped (:func:`empty_by_middle`) is the triangle's confidence (the mean over visits);
- filters the full reading at a midpoint likewise (:func:`filtered_midpoint`, Lemma 1): the
  two tied where the mean of their ranks stands, so the angle read there is acute or
  obtuse by the votes, never "right" because the robot stopped a little past the midpoint;
- caps the whole run: at most ``max_navigations`` navigations (scaled with ``n``), ``20``
  runs, ``50`` readings and ``2000`` sensor events per navigation, past which the strategy
  is stopped with a reason (:class:`GlobalBudgetError`).

The learned triangles are those whose votes say "empty" by a majority, and, among those the
strategy kept without visiting, the strategy's own, less those a final consistency pass
drops (:func:`planar`, Fact 9: an edge in at most two triangles, the most confident kept).
While a landmark is in no learned triangle, the walk is repaired (:func:`rewalk`: a fresh
walk across every edge with one triangle, up to ``repairs`` times). A triple is
*unsettled* when its votes are between 1/3 and 2/3, its navigation failed or the pass
dropped it; its edges are listed as unsettled unless a confidently learned triangle holds
them; :func:`euler` counts what a triangulation of the hull would have. Everything here is
read from readings and counts: nothing crosses the wall.

Examples
--------
>>> from distorder.world import World
>>> from distorder.world.landmarks import default_landmarks
>>> from distorder.world.sensors import FlipSensor
>>> from distorder.robot.strategies.walk import learn_walk
>>> robot = World(default_landmarks(), sensor=FlipSensor(p=0.0)).robot()
>>> res = learn_noisy(robot, learn_walk, "walk")
>>> len(res.triangles), res.extra["stop_reason"], res.extra["unsettled"]  # every run ended
(15, None, [])
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import AbstractContextManager

from ..._words import many
from .. import Robot
from ..motion import (
    BudgetError,
    Constant,
    ContradictionError,
    Equidistant,
    MotionError,
    Never,
    Policy,
    Stop,
    UntrackedError,
)
from ..robot import Counters
from ..sensor import Reading
from .result import LearnResult, Progress, Triangle, edge, triple
from .walk import WalkState

__all__ = [
    "VOTES",
    "GlobalBudgetError",
    "Guard",
    "check_votes",
    "edge_confidence",
    "empty_by_middle",
    "euler",
    "filtered_at",
    "filtered_midpoint",
    "learn_noisy",
    "navigation_budget",
    "planar",
]

Edge = tuple[str, str]


class GlobalBudgetError(BudgetError):
    """The whole noisy run met its budget of navigations or runs."""


def navigation_budget(strategy: str, n: int) -> int:
    """The global budget of navigations for ``strategy`` on ``n`` landmarks: ``C(n, 3)``
    plus slack for ``paper``, ``20 n + 20`` otherwise (about six times the ideal walk's: the
    walk and up to :func:`learn_noisy`'s repairs, each a walk again).

    Examples
    --------
    >>> navigation_budget("paper", 12), navigation_budget("walk", 30)
    (340, 620)
    """
    if strategy == "paper":
        return math.comb(n, 3) + 10 * n
    return 20 * n + 20


def _triple_of(name: str, labels: set[str]) -> Triangle | None:
    parts = name.split(",")
    if len(parts) == 3 and len(set(parts)) == 3 and set(parts) <= labels:
        return triple(*parts)
    return None


def empty_by_middle(r: Reading, t: Triangle) -> bool:
    """Lemma 5's test made robust to where the robot stopped: no other landmark comes
    before the middle one of ``t`` in ``r``. At the circumcenter itself the three are tied
    and it is Lemma 5's test; a little off it, the middle of the three distances is the
    radius to first order, where the first (or the last) is off by the whole error.

    Examples
    --------
    >>> empty_by_middle(Reading(("a", "b", "d", "c", "e")), ("a", "b", "c"))
    True
    >>> empty_by_middle(Reading(("a", "d", "b", "c", "e")), ("a", "b", "c"))
    False
    """
    mid = r.in_order(t)[1]
    return all(x in t for x in r.head(r.position(mid)))


def _rank_sums(reads: Sequence[Reading]) -> dict[str, int]:
    """Each label's rank summed over ``reads`` (its mean rank, times their number)."""
    rank: dict[str, int] = {}
    for r in reads:
        for i, x in enumerate(r.order):
            rank[x] = rank.get(x, 0) + i
    return rank


def _mean_rank(reads: Sequence[Reading]) -> list[str]:
    """The labels by their mean rank over ``reads`` (ties by label)."""
    rank = _rank_sums(reads)
    return sorted(rank, key=lambda x: (rank[x], x))


def _first(r: Reading | list[str], x: str) -> Reading:
    """The reading ``r`` with ``x`` moved first, strictly nearest: where the robot stands on
    landmark ``x`` (a noisy model such as the flip sensor may misplace even that one).

    Examples
    --------
    >>> print(_first(Reading(("b", "a", "c")), "a"), _first(Reading(("c", "b")), "a"))
    a < b < c c < b
    """
    order = list(r.order) if isinstance(r, Reading) else r
    if x not in order:  # a reading of other landmarks only: nothing to move
        return r if isinstance(r, Reading) else Reading(order)
    return Reading([x, *(y for y in order if y != x)])


def filtered_at(robot: Robot, t: Triangle, votes: int) -> tuple[Reading, float]:
    """The filtered full reading at the circumcenter of ``t`` (where the robot is) and the
    fraction of votes that say circle(t) is empty (:func:`empty_by_middle`).

    ``votes`` fresh readings are taken; while the fraction is ambiguous (between 0.2 and
    0.8) up to ``4 votes`` more (re-voting). The filtered reading orders the landmarks by
    their mean rank over the readings, and puts the three of ``t`` tied where the middle of
    them stands: at a circumcenter they are equidistant (Theorem 1), so the strategy reads
    what it would at the exact point, the inside of the circle being those before them.

    Examples
    --------
    >>> from distorder.world import World
    >>> from distorder.world.landmarks import default_landmarks
    >>> from distorder.robot.strategies.paper import circumcenter
    >>> robot = World(default_landmarks()).robot()
    >>> _ = circumcenter(robot, "A", "B", "K")  # D and E are inside circle(ABK)
    >>> r, yes = filtered_at(robot, ("A", "B", "K"), 3)
    >>> print(r.restrict("ABDEK"), yes)
    D < E < A = B = K 0.0
    """
    reads = [robot.sense() for _ in range(votes)]
    yes = sum(empty_by_middle(r, t) for r in reads)
    while 0.2 < yes / len(reads) < 0.8 and len(reads) < 5 * votes:
        r = robot.sense()
        reads.append(r)
        yes += empty_by_middle(r, t)
    order = _mean_rank(reads)
    where = {x: i for i, x in enumerate(order)}
    middle = sorted(where[x] for x in t)[1]
    rest = [x for x in order if x not in t]
    j = sum(1 for x in rest if where[x] < middle)
    return Reading([*rest[:j], *t, *rest[j:]], {j + 1, j + 2}), yes / len(reads)


def filtered_midpoint(robot: Robot, x: str, z: str, votes: int) -> Reading:
    """The filtered full reading at the midpoint of ``xz`` (where a run "until ``x`` and
    ``z`` are equidistant" stopped): ``votes`` fresh readings ordered by mean rank, with
    ``x`` and ``z`` tied where the mean of their ranks stands. At the midpoint they are
    equidistant (Lemma 1), and a little off it the mean of their distances is the radius
    to first order, so a landmark comes before them iff it is inside the circle on
    diameter ``xz`` as far as the votes can tell: never between them, which Lemma 1 would
    read as a right angle (a measure-zero case that an overshoot past the midpoint, by the
    hysteresis margin, would otherwise make common).

    Examples
    --------
    >>> from distorder.world import World
    >>> from distorder.world.landmarks import default_landmarks
    >>> robot = World(default_landmarks()).robot()
    >>> _ = robot.toward("A")
    >>> _ = robot.toward("K", until=Equidistant("A", "K"))  # D and E: obtuse angles on AK
    >>> print(filtered_midpoint(robot, "A", "K", 3).restrict("ABDEK"))
    D < E < A = K < B
    """
    reads = [robot.sense() for _ in range(votes)]
    order = _mean_rank(reads)
    rank = _rank_sums(reads)
    pair = rank[x] + rank[z]  # twice the mean rank of the two, summed over the votes
    rest = [w for w in order if w not in (x, z)]
    j = sum(1 for w in rest if 2 * rank[w] < pair)
    return Reading([*rest[:j], x, z, *rest[j:]], {j + 1})


VOTES = 5
"""Readings voted on at each point by default (the median of five)."""
MAX_VOTES = 1000
"""The most fresh readings that vote at one point before re-voting (which reads up to five
times as many while they disagree)."""


def check_votes(votes: int) -> None:
    """Refuse a number of votes that is not an integer from 1 to :data:`MAX_VOTES`.

    >>> check_votes(0)
    Traceback (most recent call last):
    ...
    ValueError: votes must be an integer from 1 to 1,000, got 0
    """
    if not (isinstance(votes, int) and 1 <= votes <= MAX_VOTES):
        raise ValueError(f"votes must be an integer from 1 to {MAX_VOTES:,}, got {votes!r}")


class Guard:
    """A robot-side :class:`~distorder.robot.robot.Body` over a robot: bounded runs,
    abandoned failed navigations, votes at circumcenters (see the module docstring).

    Examples
    --------
    >>> from distorder.world import World
    >>> from distorder.world.landmarks import default_landmarks
    >>> g = Guard(World(default_landmarks()).robot(), max_navigations=1, votes=3)
    >>> r = Robot(g)
    >>> with r.navigation("A,B,D"):
    ...     _ = r.toward("A")
    >>> with r.navigation("B,C,D"):
    ...     pass
    Traceback (most recent call last):
    ...
    distorder.robot.strategies.noisy.GlobalBudgetError: the noisy run met its budget of 1 ...
    """

    def __init__(self, robot: Robot, *, max_navigations: int, votes: int = VOTES) -> None:
        check_votes(votes)
        self.robot = robot
        self.labels: tuple[str, ...] = robot.labels
        self.max_navigations = max_navigations
        self.max_runs = 20 * max_navigations + 100
        self.max_events = 2000 * max_navigations  # sensor events (polls that change it)
        self.votes = votes
        self.max_senses = 50 * max_navigations + 100
        self.navigations = 0
        self.runs = 0
        self.senses = 0
        self.confidence: dict[Triangle, float] = {}  # votes for "empty", by visited triple
        self._visits: dict[Triangle, list[float]] = {}
        self.unsettled: dict[Triangle, str] = {}  # failed navigations, with the reason
        self.stray: list[str] = []  # failed runs outside any navigation
        self._failed: str | None = None
        self._at: Triangle | None = None  # the triple whose circumcenter the robot is at
        self._mid: tuple[str, str] | None = None  # the pair whose midpoint the robot is at
        self._on: str | None = None  # the landmark the robot stands on
        self._held: Reading | None = None  # the filtered reading there
        self._held_conf: float | None = None
        self._open: AbstractContextManager[None] | None = None
        self._name = ""

    def counts(self) -> Counters:
        """What the inner robot did so far (its snapshot)."""
        return self.robot.counters

    def _labels(self, track: Sequence[int] | None) -> list[str] | None:
        return None if track is None else [self.labels[i] for i in track]

    def sense(self, track: Sequence[int] | None = None) -> Reading:
        """The robot's reading (a fresh poll of a noisy sensor), within the budget of
        readings (a strategy misled by noise may loop over remembered readings, sensing)."""
        self.senses += 1
        if self.senses > self.max_senses:
            raise GlobalBudgetError(f"the noisy run met its budget of {self.max_senses} readings")
        if track is None and self._at is not None:
            if self._held is None:
                self._held, self._held_conf = filtered_at(self.robot, self._at, self.votes)
            return self._held
        if track is None and self._mid is not None:
            if self._held is None:
                self._held = filtered_midpoint(self.robot, *self._mid, self.votes)
            return self._held
        if self._on is not None:  # the robot stands on a landmark: it is the nearest
            if track is None:
                if self._held is None:
                    reads = [self.robot.sense() for _ in range(self.votes)]
                    self._held = _first(_mean_rank(reads), self._on)
                return self._held
            return _first(self.robot.sense(self._labels(track)), self._on)
        return self.robot.sense(self._labels(track))

    def glance(self, policy: Policy, track: Sequence[int] | None) -> Reading:
        """The robot's glance (:meth:`~distorder.robot.Robot.glance`), within the budget of
        runs (a glance counts as one here): it does not move the robot, so what is held
        where it stands stays."""
        self._spend_run()
        return self.robot.glance(policy, track=self._labels(track))

    def _spend_run(self) -> None:
        """Count a run (or a glance) against :attr:`max_runs`."""
        self.runs += 1
        if self.runs > self.max_runs:
            raise GlobalBudgetError(f"the noisy run met its budget of {many(self.max_runs, 'run')}")

    def run(self, policy: Policy, stop: Stop, track: Sequence[int] | None) -> Reading:
        """The robot's run, unless the navigation has failed; a failing run ends where the
        robot is, with its reason recorded."""
        self._spend_run()
        if self.robot.counters.sensor_events > self.max_events:
            raise GlobalBudgetError(
                f"the noisy run met its budget of {many(self.max_events, 'sensor event')}"
            )
        labels = self._labels(track)
        self._held = None
        self._at = None
        self._mid = None
        self._on = None
        if isinstance(stop, Equidistant) and len(stop.labels) == 3:
            a, b, c = stop.labels
            self._at = triple(a, b, c)
        if isinstance(stop, Equidistant) and len(stop.labels) == 2:
            x, z = stop.labels
            self._mid = (x, z)
        if self._failed is not None:
            return self.robot.sense(labels)  # the navigation is abandoned: no more moves
        try:
            end = self.robot.run(policy, stop, track=labels)
        except UntrackedError:
            raise  # the strategy's mistake, not noise
        except MotionError as e:
            reason = f"{type(e).__name__}: {e}"
            self._at = self._mid = None  # the run did not end where it should have
            if self._open is not None:
                self._failed = reason
            else:
                self.stray.append(reason)
            return self.robot.sense(labels)
        prim = policy.primitive if isinstance(policy, Constant) else None
        if isinstance(stop, Never) and prim is not None and prim.kind == "toward":
            self._on = prim.label  # TOWARD alone ends on arrival only
            return _first(end, self._on)
        return end

    def begin_navigation(self) -> None:
        """A navigation begins (within the global budget)."""
        self.navigations += 1
        if self.navigations > self.max_navigations:
            raise GlobalBudgetError(
                f"the noisy run met its budget of {many(self.max_navigations, 'navigation')}"
            )
        self._failed = None
        self._open = self.robot.navigation(lambda: self._name)
        self._open.__enter__()  # counted by the inner robot, once

    def end_navigation(self, name: str) -> None:
        """The navigation ends: a circumcenter's triple is voted on, or marked unsettled."""
        self._name = name
        if self._open is not None:
            self._open.__exit__(None, None, None)
            self._open = None
        t = _triple_of(name, set(self.labels))
        if t is not None:
            if self._failed is not None:
                self.unsettled[t] = self._failed
            else:
                if self._at != t or self._held is None:
                    self._at = t
                    self._held, self._held_conf = filtered_at(self.robot, t, self.votes)
                assert self._held_conf is not None
                seen = self._visits.setdefault(t, [])
                seen.append(self._held_conf)
                self.confidence[t] = sum(seen) / len(seen)  # the mean over its visits
        self._failed = None


def _edges(t: Triangle) -> Iterator[Edge]:
    a, b, c = t
    yield edge(a, b)
    yield edge(a, c)
    yield edge(b, c)


def planar(
    triangles: set[Triangle], confidence: dict[Triangle, float]
) -> tuple[set[Triangle], set[Triangle]]:
    """Fact 9 (planarity) as a final consistency pass: Delaunay triangles do not overlap,
    so an edge lies in at most two. The triangles are taken most confident first (those
    never voted on last), each kept unless one of its edges already has two kept
    triangles. Returns the kept and the dropped.

    Examples
    --------
    >>> tris = {("a", "b", "c"), ("a", "b", "d"), ("a", "b", "e")}
    >>> kept, dropped = planar(tris, {("a", "b", "c"): 1.0, ("a", "b", "d"): 0.6})
    >>> sorted(kept), sorted(dropped)
    ([('a', 'b', 'c'), ('a', 'b', 'd')], [('a', 'b', 'e')])
    """
    count: dict[Edge, int] = {}
    kept: set[Triangle] = set()
    dropped: set[Triangle] = set()
    for t in sorted(triangles, key=lambda t: (-confidence.get(t, 0.5), t)):
        es = list(_edges(t))
        if any(count.get(e, 0) >= 2 for e in es):
            dropped.add(t)
            continue
        kept.add(t)
        for e in es:
            count[e] = count.get(e, 0) + 1
    return kept, dropped


def euler(triangles: set[Triangle], n: int) -> dict[str, int]:
    """Euler's count for a triangulation of ``n`` points with ``h`` of them on the hull:
    ``2 n - h - 2`` triangles and ``3 n - h - 3`` edges; ``h`` is read from the edges in
    one triangle only. A shortfall says triangles are missing (a hole), an excess that
    some overlap.

    Examples
    --------
    >>> euler({("a", "b", "c"), ("b", "c", "d")}, 4)
    {'triangles': 2, 'expected': 2, 'edges': 5, 'expected_edges': 5}
    """
    count: dict[Edge, int] = {}
    for t in triangles:
        for e in _edges(t):
            count[e] = count.get(e, 0) + 1
    h = len({v for e, k in count.items() if k == 1 for v in e})
    return {
        "triangles": len(triangles),
        "expected": 2 * n - h - 2,
        "edges": len(count),
        "expected_edges": 3 * n - h - 3,
    }


def _voted(conf: dict[Triangle, float], kept: set[Triangle]) -> set[Triangle]:
    """The triangles the votes call empty, and those kept by the strategy without a vote."""
    return {t for t in conf if conf[t] > 0.5} | {t for t in kept if t not in conf}


def edge_confidence(
    triangles: Iterable[Triangle], confidence: Mapping[Triangle, float]
) -> dict[Edge, float | None]:
    """Each edge of ``triangles``: the best ``confidence`` (vote fraction) of a triangle on
    it that was visited, ``None`` if the strategy inferred every triangle on it without a
    visit (one inferred triangle made the edge ``None`` before, whatever the other's votes).

    Examples
    --------
    >>> conf = {("a", "b", "c"): 0.8}
    >>> edge_confidence([("a", "b", "c"), ("a", "b", "d")], conf)[("a", "b")]
    0.8
    >>> edge_confidence([("a", "b", "c"), ("a", "b", "d")], conf)[("a", "d")] is None
    True
    """
    best: dict[Edge, float | None] = {}
    for t in sorted(triangles):
        c = confidence.get(t)
        for ed in _edges(t):
            old = best.get(ed)
            best[ed] = old if c is None else (c if old is None else max(old, c))
    return best


def rewalk(robot: Robot, triangles: set[Triangle], progress: Progress | None) -> set[Triangle]:
    """A second walk (Facts 3-11) from the triangles learned so far, across every edge that
    has one of them only, with a fresh navigator: every circumcenter is reached and read
    again, so a side test that noise got wrong the first time (and with it a whole region
    wrongly eliminated as beyond the hull) is taken afresh. Returns what the walk holds.

    Examples
    --------
    >>> from distorder.world import World
    >>> from distorder.world.landmarks import default_landmarks
    >>> robot = World(default_landmarks()).robot()
    >>> len(rewalk(robot, {("A", "B", "D")}, None))  # the walk completes from one triangle
    15
    """
    from .navigate import Navigator
    from .walk import walk

    nav = Navigator(robot, progress, exact=False)
    plan = WalkState.inexact()
    pending: list[tuple[str, str, str]] = []
    for t in sorted(triangles):
        pending.extend(plan.add(t))
    return set(walk(nav, plan, pending))


def learn_noisy(
    robot: Robot,
    strategy: Callable[..., LearnResult],
    name: str,
    *,
    votes: int = VOTES,
    max_navigations: int | None = None,
    progress: Progress | None = None,
    repairs: int = 3,
) -> LearnResult:
    """Run ``strategy`` (registered as ``name``) behind a :class:`Guard` and decide its
    triangles by votes (module docstring).

    Returns
    -------
    LearnResult
        The learned triangles, with ``extra``: ``edge_confidence`` (edge ``"A-B"`` -> the
        best vote fraction of a learned triangle on it, ``None`` if the strategy inferred it
        without a visit), ``unsettled`` (``[A, B, reason]`` for each edge it could not
        settle), ``stop_reason`` (why the strategy stopped early, or ``None``), ``votes``.
    """
    t0 = time.perf_counter()
    labels = robot.labels
    budget = max_navigations or navigation_budget(name, len(labels))
    guard = Guard(robot, max_navigations=budget, votes=votes)
    inner = Robot(guard)
    stop_reason: str | None = None
    kept: set[Triangle] = set()
    conf = guard.confidence
    rounds = 0
    try:
        # the walk plans as for inexact readings (learn_walk's ``exact``)
        options = {"exact": False} if name == "walk" else {}
        kept = set(strategy(inner, progress=progress, **options).triangles)
        while name == "walk" and rounds < repairs:
            learned, _ = planar(_voted(conf, kept), conf)
            if len({v for t in learned for v in t}) == len(labels):
                break  # every landmark is in a triangle
            rounds += 1
            kept |= rewalk(inner, learned, progress)
    except GlobalBudgetError as e:
        stop_reason = str(e)
    # an exact strategy's invariant, or the walk's memory, contradicted by noisy readings
    except (ValueError, ContradictionError) as e:
        stop_reason = f"inconsistent readings: {e}"
    learned, dropped = planar(_voted(conf, kept), conf)
    best = edge_confidence(learned, conf)
    doubtful: dict[Edge, str] = {}
    shaky = dict(guard.unsettled)
    shaky.update({t: f"votes {c:.2f}" for t, c in conf.items() if 1 / 3 <= c <= 2 / 3})
    shaky.update({t: "planarity: its edge has two more confident triangles" for t in dropped})
    for t in sorted(shaky):
        for ed in _edges(t):
            c = best.get(ed, 0.0)
            if (c is not None and c <= 2 / 3) and ed not in doubtful:
                doubtful[ed] = f"{','.join(t)}: {shaky[t]}"
    res = LearnResult.build(
        name,
        labels,
        learned,
        inner,
        edge_confidence={f"{a}-{b}": c for (a, b), c in sorted(best.items())},
        unsettled=[[a, b, why] for (a, b), why in sorted(doubtful.items())],
        stop_reason=stop_reason,
        votes=votes,
        stray_failures=len(guard.stray),
        euler=euler(learned, len(labels)),
        repairs=rounds,
    )
    if name == "walk":  # what its planning favoured: the inexact readings' (learn_walk)
        res.extra["objective"] = WalkState.inexact().objective
    res.wall_time = time.perf_counter() - t0
    return res
