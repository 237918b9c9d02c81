"""The exact, event-driven motion engine.

The robot moves on straight segments ``q(s) = (X + s*DX, Y + s*DY) / W`` in the world's
integer frame (:class:`~distorder.world.frame.Frame`). For a tracked landmark ``a`` with
``u = X - a_x*W`` and ``v = Y - a_y*W``,

    W^2 |q(s) - a|^2 = G0_a + 2 s G1_a + s^2 |D|^2,   G0_a = u^2 + v^2,   G1_a = DX*u + DY*v,

so two landmarks swap places in the reading exactly where the *linear* function
``(G0_b - G0_a) + 2 s (G1_b - G1_a)`` vanishes: at a rational ``s`` (the fact every event
rests on). The engine is built from three named parts, read top to bottom:

* the **kinetic sorted order** of the tracked landmarks along one segment
  (:class:`_KineticOrder`, a heap of the next swap of every adjacent pair: ``O(log k)`` an
  event; :class:`_SmallOrder` among ``k <= 4`` tracked landmarks, as Algorithms 1-5 track:
  every pair's swap computed up front, no heap, orders only when asked for). Event times
  are compared as
  integers, ``num1 * den2`` against ``num2 * den1``: every event point, tie, midpoint and
  circumcenter is exact at every magnitude, and no reading is ever wrong because of rounding;
* the **Proposition 1 resolver** (:class:`_Proposition1`), which decides the motion that
  leaves a point where the reading has ties;
* the **run loop** (:meth:`ExactEngine.run`), which follows segments event to event, asking
  the policy once in each preimage it meets (:class:`_Choices`), with **lean paths** for
  runs among ``k <= 4`` tracked landmarks, no trajectory kept and a stop condition that
  reads no reading (what Algorithms 1-5 run): a lone TOWARD or AWAY computed at once, one
  reading built (:meth:`ExactEngine._lean_constant`), and a feedback policy followed in
  plain integers, step for step as the run loop does (:meth:`ExactEngine._lean_policy`;
  Proposition 1 at one tied pair by :meth:`ExactEngine._one_pair`; the arithmetic of three
  landmarks unrolled).

At every event the stop condition sees the reading at the event point (ties included) and
on the segment that follows; the policy sees strict readings only. Where the reading has
ties the next motion is chosen by the rule of Proposition 1, generalised to points where
several bisectors meet:

* a motion is *consistent* with an adjacent preimage ``R`` when it is the policy's choice in
  ``R`` and its direction leads into ``R`` (ties broken by the rate of change of distance);
* a *slide* along the bisector of tied ``x, y`` is possible when the policy's directions on
  both sides point out of their preimages (case 1) and the projection of the sum of their
  unit vectors on the bisector points along the slide;
* exactly one such option must exist; none, or several (case 3: both sides pointing
  inward), stop the run with :class:`~distorder.robot.motion.StuckError`.

Crossing a bisector with one side's direction pointing out and the other's in (case 2) is
the consistent option on the far side.

Examples
--------
>>> from distorder.world import Landmarks, World
>>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
>>> robot = world.robot("l1")
>>> robot.toward("l2", until=lambda r: r.equidistant("l1", "l2")).order
('l1', 'l2', 'l3')
>>> world.position(robot)                  # exactly the midpoint of l1 l2
(Fraction(2, 1), Fraction(0, 1))
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Mapping, Sequence
from itertools import combinations, permutations, product
from typing import NamedTuple

from ...robot.motion import (
    TOWARD,
    BudgetError,
    Constant,
    Equidistant,
    EscapeError,
    Joins,
    MotionError,
    Never,
    Policy,
    Primitive,
    Rest,
    Slide,
    Stop,
    StuckError,
    untracked_target,
)
from ...robot.sensor import Reading
from ..frame import Frame, Homogeneous, normalise, rank
from ..nearest import reading_at
from ..record import RunRecord, Vertex
from .base import EVENT_BUDGET, PATH_BUDGET, Budget, Engine, Tally, target_index

__all__ = ["ExactEngine"]
_EMPTY: frozenset[int] = frozenset()
_trusted = Reading._trusted


class _Move(NamedTuple):
    """A motion leaving a point: its kind, its direction ``(dx, dy)`` in the frame (for a
    TOWARD, the vector to its landmark: the segment ends at ``s = 1``), the motion recorded
    and, for a slide, the pair of local indices whose bisector it follows."""

    kind: str  # "toward" | "away" | "slide"
    dx: int
    dy: int
    to_target: bool
    motion: Primitive | Slide
    pair: tuple[int, int] | None


class _Tracked(NamedTuple):
    """The tracked landmarks of a run (sorted global indices), their coordinates and labels,
    the readings of them at each of them (where a TOWARD arrives) and the local indices of
    the labels Equidistant stops name, kept as computed."""

    lx: tuple[int, ...]
    ly: tuple[int, ...]
    labs: tuple[str, ...]
    at_landmark: dict[int, Reading]
    named: dict[tuple[str, ...], list[int]]

    def members(self, labels: tuple[str, ...]) -> list[int]:
        """The local indices of ``labels`` (an Equidistant stop's), kept as computed."""
        got = self.named.get(labels)
        if got is None:
            got = self.named[labels] = [self.labs.index(lab) for lab in labels]
        return got


# -- exact arithmetic helpers ---------------------------------------------------------------
def _ratio(num: int, den: int) -> float:
    """``num / den`` as a float that never raises: Python's integer true division is
    correctly rounded at any size (so it is monotone: ``a/b < c/d`` implies
    ``_ratio(a, b) <= _ratio(c, d)``), underflows gracefully to subnormals and 0.0, and a
    quotient beyond the float range is ``inf``. Used for path lengths and heap filtering
    only; equal results are compared exactly.

    Examples
    --------
    >>> _ratio(1, 3), _ratio(10**400, 1), _ratio(1, 10**400)
    (0.3333333333333333, inf, 0.0)
    """
    try:
        return num / den
    except OverflowError:
        return math.inf if (num > 0) == (den > 0) else -math.inf


def _length(DX: int, DY: int, d: int) -> float:
    """``|(DX, DY)| / d`` in floats without overflow or underflow of the intermediates
    (the result alone may be ``inf`` or ``0.0`` when it is beyond the float range).

    Examples
    --------
    >>> _length(3, 4, 1), _length(3 * 10**400, 4 * 10**400, 10**400)
    (5.0, 5.0)
    """
    try:
        h = math.hypot(DX / d, DY / d)
        if 1e-290 < h < 1e290:
            return h
    except OverflowError:
        pass
    # scale the integers to about 60 bits, take the hypotenuse, then the powers of two
    e = max(abs(DX).bit_length(), abs(DY).bit_length()) - 60
    f = d.bit_length() - 60
    sx, sy = (DX >> e, DY >> e) if e > 0 else (DX << -e, DY << -e)
    sd = d >> f if f > 0 else d << -f
    try:
        return math.ldexp(math.hypot(sx, sy) / sd, e - f)
    except OverflowError:
        return math.inf


def _travel(step: float, DX: int, DY: int, d: int, num: int, den: int) -> float:
    """The length of ``s * (DX, DY) / d`` for ``s = num / den``, given ``step``, the length
    of ``(DX, DY) / d``: their float product where both factors are comfortably in range,
    else exactly scaled by :func:`_length` (a huge ``s`` along a tiny step is common on
    sets spanning many orders of magnitude).

    Examples
    --------
    >>> _travel(5.0, 3, 4, 1, 1, 2)
    2.5
    >>> _travel(_length(3, 4, 2**1200), 3, 4, 2**1200, 2**1200, 1)
    5.0
    """
    r = _ratio(num, den)
    if 1e-290 < step < 1e290 and 1e-290 < r < 1e290:
        return step * r
    return _length(DX * num, DY * num, d * den)


def _proj_sign(Dx: int, Dy: int, d1: tuple[int, int], d2: tuple[int, int]) -> int:
    """Sign of ``D . (d1/|d1| + d2/|d2|)``, exactly (no square root taken).

    Examples
    --------
    >>> _proj_sign(0, 1, (1, 1), (-1, 2)), _proj_sign(0, 1, (1, -1), (-1, 1))
    (1, 0)
    """
    a1 = Dx * d1[0] + Dy * d1[1]
    a2 = Dx * d2[0] + Dy * d2[1]
    s1 = (a1 > 0) - (a1 < 0)
    s2 = (a2 > 0) - (a2 < 0)
    if s1 == s2 or s2 == 0:
        return s1
    if s1 == 0:
        return s2
    q1 = d1[0] ** 2 + d1[1] ** 2
    q2 = d2[0] ** 2 + d2[1] ** 2
    lhs, rhs = a1 * a1 * q2, a2 * a2 * q1  # compare |a1| sqrt(q2) with |a2| sqrt(q1)
    if lhs == rhs:
        return 0
    return s1 if lhs > rhs else s2


def _reading(
    labs: tuple[str, ...], order: Sequence[int], ties: set[int] | frozenset[int]
) -> Reading:
    """The reading of the tracked labels in ``order`` with 1-based tied positions ``ties``."""
    t = frozenset(ties) if ties else _EMPTY
    if len(order) == 3:
        a, b, c = order
        return _trusted((labs[a], labs[b], labs[c]), t)
    return _trusted(tuple([labs[j] for j in order]), t)


def _start_order(
    G0: list[int], G1: list[int], at_order: list[int], at_ties: set[int]
) -> tuple[list[int], set[int]]:
    """The order just after the start of a segment and its tied positions (1-based): the
    order at the start point holds unless it has ties, which the rate of change of
    distance ``G1`` along the motion breaks; a pair tied in ``G0`` and ``G1`` stays tied
    along the whole segment (the robot moves on their bisector)."""
    if not at_ties:
        return list(at_order), set()
    return _order_after(G0, G1)


def _order_after(G: list[int], G1: list[int]) -> tuple[list[int], set[int]]:
    """The order on the segment just after a point with squared distances ``G``: ties
    broken by the rates ``G1``, then by index; tied positions (1-based) where both agree."""
    if len(G) == 3:  # where at most two are tied, their rates decide
        order, ties = _rank(G)
        if len(ties) <= 1:
            for p in ties:
                a, b = order[p - 1], order[p]
                if G1[b] < G1[a]:
                    order[p - 1], order[p] = b, a
                elif G1[b] == G1[a]:
                    return order, ties
            return order, set()
    order = sorted(range(len(G)), key=lambda j: (G[j], G1[j]))  # stable: then by index
    ptie = set()
    for p in range(len(order) - 1):
        a, b = order[p], order[p + 1]
        if G[a] == G[b] and G1[a] == G1[b]:
            ptie.add(p + 1)
    return order, ptie


class _Choices:
    """A run's policy, asked at most once in each reading of the tracked landmarks: a
    policy is a function of the reading alone (:data:`~distorder.robot.motion.Policy`),
    and a run meets the same few preimages again and again (Proposition 1 asks about the
    preimages around a tie, the run loop about the one it enters)."""

    __slots__ = ("policy", "labs", "known", "_seen")

    def __init__(self, policy: Policy, labs: tuple[str, ...], known: Mapping[str, int]) -> None:
        self.policy, self.labs, self.known = policy, labs, known  # known: every label
        self._seen: dict[tuple[tuple[int, ...], frozenset[int]], Primitive] = {}

    def __call__(self, order: Sequence[int], ties: set[int] | frozenset[int]) -> Primitive:
        """The policy's primitive in the reading ``order`` with tied positions ``ties``."""
        key = (tuple(order), frozenset(ties) if ties else _EMPTY)
        prim = self._seen.get(key)
        if prim is None:
            prim = self.policy(_reading(self.labs, key[0], key[1]))
            _check_tracked(prim, self.labs, self.known)
            self._seen[key] = prim
        return prim


def _check_tracked(prim: object, labs: tuple[str, ...], known: Mapping[str, int]) -> None:
    """An :class:`~distorder.robot.motion.UntrackedError` for a primitive that moves by a
    known landmark the run does not track (``labs``); an unknown label, or no primitive at
    all, is :func:`~distorder.world.engine.base.target_index`'s to report."""
    if isinstance(prim, Primitive) and prim.label in known and prim.label not in labs:
        raise untracked_target(prim)


# -- the kinetic sorted order -----------------------------------------------------------------
class _KineticOrder:
    """The tracked landmarks in reading order along one segment, with a heap of the next
    swap of every adjacent pair (a kinetic sorted list).

    Only adjacent landmarks can swap first (the fact above: distances are continuous along
    the segment), and a swap changes the adjacency of at most three pairs, so an event
    costs ``O(log k)``. Heap entries carry the exact time ``num / den`` and a float filter
    :func:`_ratio` (monotone, never raising); entries with equal filters are compared
    exactly, so the float never decides.

    ``order`` is the order on the open segment after the last event, ``ptie`` its tied
    positions (1-based; pairs tied all along the segment).
    """

    __slots__ = ("G0", "G1", "order", "ptie", "_heap", "_stamp", "_hits", "_at")

    def __init__(
        self, G0: list[int], G1: list[int], at_order: list[int], at_ties: set[int]
    ) -> None:
        self.G0, self.G1 = G0, G1
        self.order, self.ptie = _start_order(G0, G1, at_order, at_ties)
        k = len(G0)
        self._stamp = [0] * k
        self._hits: list[int] = []
        heap: list[tuple[float, int, int, int, int]] = []
        order = self.order
        for p in range(k - 1):
            a, b = order[p], order[p + 1]
            d1 = G1[b] - G1[a]
            if d1 < 0:
                num, den = G0[b] - G0[a], -2 * d1
                heap.append((_ratio(num, den), num, den, p, 0))
        heapq.heapify(heap)
        self._heap = heap

    def next_event(self) -> tuple[int, int] | None:
        """The exact time ``(num, den)`` of the next swap, or None when none comes."""
        heap, stamp = self._heap, self._stamp
        while heap and stamp[heap[0][3]] != heap[0][4]:
            heapq.heappop(heap)
        if not heap:
            return None
        f, num, den, p0, _ = heapq.heappop(heap)
        hits = [p0]
        if heap and heap[0][0] == f:
            # equal filters: the exact minimum is among them; compare their rationals exactly
            later: list[tuple[float, int, int, int, int]] = []
            while heap and heap[0][0] == f:
                e2 = heapq.heappop(heap)
                if stamp[e2[3]] != e2[4]:
                    continue
                c = e2[1] * den - num * e2[2]
                if c == 0:
                    hits.append(e2[3])
                elif c < 0:
                    later.extend((f, num, den, p, stamp[p]) for p in hits)
                    num, den, hits = e2[1], e2[2], [e2[3]]
                else:
                    later.append(e2)
            for e2 in later:
                heapq.heappush(heap, e2)
        self._hits = hits
        return num, den

    def at_event(self) -> tuple[list[int], set[int]]:
        """The order at the last event point passed (tied landmarks in index order) and
        its tied positions (1-based)."""
        return self._at

    def advance(self, num: int, den: int) -> None:
        """Pass the event at ``s = num / den`` returned by :meth:`next_event`: moves
        :attr:`order` past the event (tied landmarks by their rate of change) and keeps the
        order at the event point for :meth:`at_event`."""
        G0, G1, order, stamp, heap = self.G0, self.G1, self.order, self._stamp, self._heap
        k = len(order)
        hits = self._hits
        if len(hits) > 1:
            hits.sort()
        ptie = self.ptie
        at_ties = set(ptie)
        at_order = list(order)
        last_hi = -1
        for p in hits:
            if p < last_hi:
                continue
            # the block of landmarks tied at the event point around the adjacent pair p
            lo, hi = p, p + 1
            while lo > 0:
                a, b = order[lo - 1], order[lo]
                if (G0[b] - G0[a]) * den + 2 * num * (G1[b] - G1[a]) != 0:
                    break
                lo -= 1
            while hi < k - 1:
                a, b = order[hi], order[hi + 1]
                if (G0[b] - G0[a]) * den + 2 * num * (G1[b] - G1[a]) != 0:
                    break
                hi += 1
            last_hi = hi
            at_ties.update(range(lo + 1, hi + 1))
            block = order[lo : hi + 1]
            if hi == lo + 1:
                a, b = block
                if a > b:
                    at_order[lo], at_order[hi] = b, a
                if G1[b] < G1[a] or (G1[b] == G1[a] and b < a):
                    order[lo], order[hi] = b, a
            else:
                at_order[lo : hi + 1] = sorted(block)
                order[lo : hi + 1] = sorted(block, key=lambda j: (G1[j], j))
            for q in range(lo, hi):
                if G1[order[q]] == G1[order[q + 1]]:
                    ptie.add(q + 1)
                else:
                    ptie.discard(q + 1)
            for q in range(max(lo - 1, 0), min(hi, k - 2) + 1):
                a, b = order[q], order[q + 1]
                d1 = G1[b] - G1[a]
                st = stamp[q] = stamp[q] + 1
                if d1 < 0:
                    n2, d2 = G0[b] - G0[a], -2 * d1
                    heapq.heappush(heap, (_ratio(n2, d2), n2, d2, q, st))
        self._at = at_order, at_ties


class _SmallOrder:
    """The kinetic order of a run among ``k <= 4`` tracked landmarks (Algorithms 1-5
    track three). The crossing time of every pair is computed when the segment starts (a
    pair crosses at most once, the fact above); an event takes the exact minimum of at most
    six times, and the orders at and after it are sorted from exact distances only when
    asked for. Same interface and results as :class:`_KineticOrder` (a test compares
    them), with no heap and no float at all; cost per event independent of ``n``."""

    __slots__ = ("G0", "G1", "_order", "_pending", "_last", "_start", "_G")

    def __init__(
        self, G0: list[int], G1: list[int], at_order: list[int], at_ties: set[int]
    ) -> None:
        self.G0, self.G1 = G0, G1
        self._order: tuple[list[int], set[int]] | None = None
        self._last = (0, 1)
        self._G: list[int] | None = None
        self._start = at_order, at_ties
        self._pending = _crossings(G0, G1)

    def next_event(self) -> tuple[int, int] | None:
        """The exact time ``(num, den)`` of the next swap, or None when none comes."""
        pending = self._pending
        if not pending:
            return None
        num, den = pending[0]
        for n2, d2 in pending:
            if n2 * den < num * d2:
                num, den = n2, d2
        self._pending = [(n2, d2) for n2, d2 in pending if n2 * den != num * d2]
        return num, den

    def advance(self, num: int, den: int) -> None:
        """Pass the event at ``s = num / den``; orders are computed when asked for."""
        self._last = num, den
        self._order = None
        self._G = None

    def _at_last(self) -> list[int]:
        """``den`` times the squared distances at the last event (kept until the next)."""
        G = self._G
        if G is None:
            num, den = self._last
            G = self._G = [g0 * den + 2 * num * g1 for g0, g1 in zip(self.G0, self.G1, strict=True)]
        return G

    def at_event(self) -> tuple[list[int], set[int]]:
        """As :meth:`_KineticOrder.at_event`, from the exact distances at the event."""
        return rank(self._at_last())

    def _after(self) -> tuple[list[int], set[int]]:
        if self._order is None:
            if self._last[0]:
                self._order = _order_after(self._at_last(), self.G1)
            else:  # no event passed yet
                self._order = _start_order(self.G0, self.G1, *self._start)
        return self._order

    @property
    def order(self) -> list[int]:
        """The order on the open segment after the last event."""
        return self._after()[0]

    @property
    def ptie(self) -> set[int]:
        """Its tied positions (1-based)."""
        return self._after()[1]


# -- Proposition 1 ----------------------------------------------------------------------------
class _Proposition1:
    """The motion that leaves a point where the tracked reading has ties (Proposition 1,
    generalised to points where several bisectors meet; see the module docstring).

    The options are the primitives consistent with an adjacent preimage
    (:meth:`consistent`) and the slides along a bisector of two tied landmarks whose sides
    both point outward (:meth:`slides`); :meth:`resolve` returns the only one or says why
    there is none.
    """

    def __init__(
        self,
        engine: ExactEngine,
        point: Homogeneous,
        tr: _Tracked,
        policy: _Choices,
        order: list[int],
        ties: set[int],
    ) -> None:
        self.engine, self.point, self.tr, self.policy, self.order = engine, point, tr, policy, order
        self.groups = self._tie_groups(order, ties)
        self.options: dict[object, _Move | None] = {}
        self.cancel: list[str] = []
        # a cancelling pair TOWARD(x) / TOWARD(y) on the bisector of x and y: the point is
        # their midpoint, the one place a Rest stop accepts (elsewhere it stays stuck)
        self.at_midpoint = False
        self._choices: dict[tuple[int, ...], tuple[Primitive, tuple[int, int] | None]] = {}

    @staticmethod
    def _tie_groups(order: list[int], ties: set[int]) -> list[tuple[int, list[int]]]:
        """The groups of tied landmarks as (start position, members in index order)."""
        groups: list[tuple[int, list[int]]] = []
        p = 0
        while p < len(order):
            q = p
            while q + 1 in ties:
                q += 1
            if q > p:
                groups.append((p, order[p : q + 1]))
            p = q + 1
        n_res = 1
        for _, members in groups:
            n_res *= math.factorial(len(members))
        if n_res > 5040:
            raise StuckError(
                f"{n_res} preimages meet where the robot is; the direction is undefined"
            )
        return groups

    def _rates(self, members: Sequence[int], dx: int, dy: int) -> dict[int, int]:
        """How fast the distances to tracked landmarks ``members`` grow along ``(dx, dy)``."""
        X, Y, W = self.point
        lx, ly = self.tr.lx, self.tr.ly
        return {j: dx * (X - lx[j] * W) + dy * (Y - ly[j] * W) for j in members}

    def _choice(self, o: list[int]) -> tuple[Primitive, tuple[int, int] | None]:
        """The policy's primitive in the strict preimage with order ``o``, and its direction."""
        key = tuple(o)
        got = self._choices.get(key)
        if got is None:
            prim = self.policy(o, _EMPTY)
            got = self._choices[key] = (prim, self.engine._direction(prim, *self.point))
        return got

    def consistent(self) -> None:
        """Options of the first kind: the policy's choice in an adjacent preimage whose
        direction leads into that preimage (or a TOWARD that is already done)."""
        groups = self.groups
        for combo in product(*(permutations(m) for _, m in groups)):
            o = list(self.order)
            for (start, m), perm in zip(groups, combo, strict=True):
                o[start : start + len(m)] = perm
            prim, d = self._choice(o)
            if d is None:
                self.options[prim] = None
                continue
            rates = self._rates([j for perm in combo for j in perm], *d)
            if all(
                rates[a] < rates[b] for perm in combo for a, b in zip(perm, perm[1:], strict=False)
            ):
                self.options[prim] = _Move(prim.kind, d[0], d[1], prim.kind == "toward", prim, None)

    def slides(self) -> None:
        """Options of the second kind (case 1): along the bisector of tied ``x, y``, in the
        direction of the projection of the sum of the two sides' unit directions, when
        both point out of their preimages. A projection that vanishes is noted: the robot
        would come to rest."""
        groups, lx, ly, labs = self.groups, self.tr.lx, self.tr.ly, self.tr.labs
        for _, members in groups:
            for x, y in combinations(members, 2):
                nx, ny = lx[y] - lx[x], ly[y] - ly[x]
                for sigma in (1, -1):
                    Dx, Dy = -ny * sigma, nx * sigma
                    o = list(self.order)
                    ok = True
                    for start, m in groups:
                        rate = self._rates(m, Dx, Dy)
                        rs = sorted(m, key=lambda j: (rate[j], j))
                        for a, b in zip(rs, rs[1:], strict=False):
                            if rate[a] == rate[b] and {a, b} != {x, y}:
                                ok = False
                        o[start : start + len(m)] = rs
                    if not ok:
                        continue
                    lo = min(o.index(x), o.index(y))
                    o1, o2 = list(o), list(o)
                    o1[lo], o1[lo + 1] = x, y
                    o2[lo], o2[lo + 1] = y, x
                    p1, d1 = self._choice(o1)
                    p2, d2 = self._choice(o2)
                    if d1 is None or d2 is None:
                        continue
                    out1 = nx * d1[0] + ny * d1[1] > 0
                    out2 = nx * d2[0] + ny * d2[1] < 0
                    if out1 and out2:
                        ps = _proj_sign(Dx, Dy, d1, d2)
                        if ps > 0:
                            sl = Slide(labs[x], labs[y], p1, p2)
                            self.options[(x, y, sigma)] = _Move("slide", Dx, Dy, False, sl, (x, y))
                        elif ps == 0:
                            self.cancel.append(f"{p1} / {p2}")
                            self._note_midpoint(x, y, p1, p2)

    def pair(self, start: int, x: int, y: int) -> None:
        """:meth:`consistent` and :meth:`slides` where only ``x`` and ``y`` (in index
        order, at positions ``start`` and ``start + 1``) are tied, as on every bisector
        Algorithms 3 and 4 meet: the same options in the same order, without the general
        enumeration (two preimages; the rates of ``x`` and ``y`` along the bisector are
        equal, so its preimages are the same two)."""
        X, Y, W = self.point
        lx, ly, options = self.tr.lx, self.tr.ly, self.options
        o1, o2 = list(self.order), list(self.order)
        o2[start], o2[start + 1] = y, x
        p1, d1 = self._choice(o1)
        p2, d2 = self._choice(o2)
        ux, uy, vx, vy = X - lx[x] * W, Y - ly[x] * W, X - lx[y] * W, Y - ly[y] * W
        # consistent: the choice on the side where x is closer leads to where x is closer
        for prim, d, x_first in ((p1, d1, True), (p2, d2, False)):
            if d is None:
                options[prim] = None
                continue
            rx, ry = d[0] * ux + d[1] * uy, d[0] * vx + d[1] * vy  # the rates of x and y
            if rx < ry if x_first else ry < rx:
                options[prim] = _Move(prim.kind, d[0], d[1], prim.kind == "toward", prim, None)
        if d1 is None or d2 is None:
            return
        nx, ny = lx[y] - lx[x], ly[y] - ly[x]
        if nx * d1[0] + ny * d1[1] > 0 and nx * d2[0] + ny * d2[1] < 0:  # both point out
            for sigma in (1, -1):
                Dx, Dy = -ny * sigma, nx * sigma
                ps = _proj_sign(Dx, Dy, d1, d2)
                if ps > 0:
                    sl = Slide(self.tr.labs[x], self.tr.labs[y], p1, p2)
                    options[(x, y, sigma)] = _Move("slide", Dx, Dy, False, sl, (x, y))
                elif ps == 0:
                    self.cancel.append(f"{p1} / {p2}")
                    self._note_midpoint(x, y, p1, p2)

    def _note_midpoint(self, x: int, y: int, p1: Primitive, p2: Primitive) -> None:
        """Note a cancelling pair ``TOWARD(x) / TOWARD(y)``: the robot is at their midpoint
        (:meth:`ExactEngine._check_slide`: their sum vanishes only there)."""
        labs = self.tr.labs
        if {p1, p2} == {TOWARD(labs[x]), TOWARD(labs[y])}:
            self.at_midpoint = True

    def resolve(self, rest: bool = False) -> _Move | None:
        """The one option, or a :class:`StuckError` naming the tied landmarks and the case.
        None: a TOWARD is done here, or (``rest``: the stop condition accepts it) the robot
        comes to rest here, its two directions cancelling along the bisector."""
        groups = self.groups
        if len(groups) == 1 and len(groups[0][1]) == 2:
            start, (x, y) = groups[0]
            self.pair(start, x, y)
        else:
            self.consistent()
            self.slides()
        options = self.options
        if len(options) == 1:
            return next(iter(options.values()))
        tied = "; ".join("=".join(self.tr.labs[j] for j in m) for _, m in self.groups)
        if not options and self.cancel:
            if rest and self.at_midpoint:
                return None
            raise StuckError(
                f"the robot comes to rest where {tied}: the directions {self.cancel[0]} of the two "
                "sides point out of them and cancel along the bisector (Proposition 1, case 1)"
            )
        if not options:
            raise StuckError(
                f"stuck where {tied}: no adjacent preimage's direction leaves the point "
                "consistently and no slide is defined (Proposition 1)"
            )
        names = ", ".join(
            str(v.motion) if v is not None else f"stop at {k}" for k, v in options.items()
        )
        raise StuckError(
            f"direction undefined where {tied}: the adjacent preimages point inward "
            f"(Proposition 1, case 3); candidates {names}"
        )


# -- the engine -------------------------------------------------------------------------------
class ExactEngine(Engine):
    """Event-to-event simulation with exact rational positions (see the module docstring).

    Examples
    --------
    >>> from distorder.world import Landmarks, World
    >>> robot = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)])).robot("l1")
    >>> robot.toward("l2").order, robot.counters.sensor_events
    (('l2', 'l1', 'l3'), 2)
    """

    #: runs tracking at most this many landmarks use :class:`_SmallOrder` (and the lean
    #: paths of :meth:`_lean_constant` and :meth:`_lean_policy`; 0 turns all off)
    SMALL = 4

    def __init__(self, frame: Frame, pos: Homogeneous, budget: Budget, record: RunRecord) -> None:
        super().__init__(frame, budget, record)
        self._frame = frame
        self._scale = frame.scale
        self.pos: Homogeneous = normalise(*pos)
        # tracked subsets seen so far (a strategy tracks the same few triples again and again)
        self._tracked: dict[tuple[int, ...] | None, _Tracked] = {}

    def _tracked_set(self, track: Sequence[int] | None) -> _Tracked:
        """The coordinates and labels of the tracked landmarks, sorted by index (cached)."""
        key = None if track is None else tuple(track)
        tr = self._tracked.get(key)
        if tr is None:
            T: Sequence[int] = range(len(self.labels)) if track is None else sorted(set(track))
            tr = _Tracked(
                tuple(self._ix[g] for g in T),
                tuple(self._iy[g] for g in T),
                tuple(self.labels[g] for g in T),
                {},
                {},
            )
            if len(self._tracked) > 4096:
                self._tracked.clear()
            self._tracked[key] = tr
        return tr

    # -- sensing -------------------------------------------------------------------------------
    def sense(self, track: Sequence[int] | None = None) -> Reading:
        """The exact reading at the robot's position (restricted to ``track``)."""
        if track is None:  # all landmarks: computed as far as it is read
            return reading_at(self._frame, *self.pos)
        tr = self._tracked_set(track)
        order, ties = rank(_squared(tr, *self.pos))
        return _reading(tr.labs, order, ties)

    def glance(self, policy: Policy, track: Sequence[int] | None) -> Reading:
        """The reading of the tracked landmarks just after the robot begins ``policy``'s
        motion where it stands; the robot does not move (see
        :meth:`~distorder.robot.Robot.glance`). Counted as a glance, with no sensor event
        and no path.

        The motion leaving the point is decided as a run decides it (:meth:`_decide`,
        Proposition 1 where tracked landmarks are tied; one that does not start, a TOWARD
        at its landmark or a slide at rest, leaves the reading as it is). Along its
        direction ``D`` the tracked squared distances are ``G0 + 2 s G1 + s^2 |D|^2``, the
        last term alike for all: just after ``s = 0`` they are ordered by ``G0``, ties
        broken by ``G1`` (:func:`_order_after`), and two tied in both stay tied on the
        whole segment. That order holds on an open segment from the point, before the next
        event, so it is a reading the sensor shows along the motion."""
        if type(policy) is Constant and track is not None and len(track) <= self.SMALL:
            return self._lean_glance(policy.primitive, track)
        tr = self._tracked.get(None if track is None else tuple(track)) or self._tracked_set(track)
        if track is not None and isinstance(policy, Constant):
            _check_tracked(policy.primitive, tr.labs, self._index)
        X, Y, W = self.pos
        G0 = _squared(tr, X, Y, W)
        order, ties = rank(G0)
        self.counters.glances += 1
        choices = _Choices(policy, tr.labs, self._index)
        move = self._decide(X, Y, W, tr, policy, choices, order, ties, True)
        if move is None:
            return _reading(tr.labs, order, ties)
        DX, DY = move[1], move[2]
        return _reading(tr.labs, *_order_after(G0, _rates(tr, X, Y, W, DX, DY)))

    def _lean_glance(self, prim: Primitive, track: Sequence[int]) -> Reading:
        """:meth:`glance` of one primitive among ``k <= 4`` tracked landmarks (the walk's
        sightings: three tied at a center and the one sighted), without the tracked set's
        cache or a policy's choices: the same order, from the same integers."""
        T = sorted(set(track))
        labs = tuple(self.labels[g] for g in T)
        _check_tracked(prim, labs, self._index)
        X, Y, W = self.pos
        U, V = _offsets(tuple(self._ix[g] for g in T), tuple(self._iy[g] for g in T), X, Y, W)
        G0 = _norms(U, V)
        self.counters.glances += 1
        d = self._direction(prim, X, Y, W)
        if d is None:  # TOWARD(l) at l: it does not start
            return _reading(labs, *rank(G0))
        return _reading(labs, *_order_after(G0, _dots(U, V, *d)))

    # -- deciding a direction ----------------------------------------------------------------
    def _direction(self, prim: Primitive, X: int, Y: int, W: int) -> tuple[int, int] | None:
        """The direction of ``prim`` at a point (None: TOWARD(l) at l, the primitive is done)."""
        g = target_index(self._index, prim)
        dx, dy = self._ix[g] * W - X, self._iy[g] * W - Y
        if prim.kind == "toward":
            return None if dx == 0 and dy == 0 else (dx, dy)
        if prim.kind == "away":
            if dx == 0 and dy == 0:
                raise MotionError(f"AWAY({prim.label}) is undefined at {prim.label}")
            return -dx, -dy
        raise MotionError(f"unknown primitive kind {prim.kind!r}")

    def _decide(
        self,
        X: int,
        Y: int,
        W: int,
        tr: _Tracked,
        policy: Policy,
        choices: _Choices,
        order: list[int],
        ties: set[int],
        rest: bool = False,
    ) -> _Move | None:
        """The motion that leaves the point ``(X, Y, W)``, given the reading order of the
        tracked landmarks there and its tied positions (None: a TOWARD is done, or with
        ``rest`` the robot comes to rest here).

        The one fast path for a :class:`~distorder.robot.motion.Constant` policy: the same
        primitive on every side is the only consistent option and no slide exists (a slide
        needs the two sides to point out of their preimages, at each other). Without ties
        the policy's choice is the motion; with ties :class:`_Proposition1` resolves it.
        """
        if isinstance(policy, Constant):
            prim = policy.primitive
        elif not ties:
            prim = choices(order, _EMPTY)
        elif len(ties) == 1:
            return self._one_pair(X, Y, W, tr, choices, order, ties, rest)
        else:
            return _Proposition1(self, (X, Y, W), tr, choices, order, ties).resolve(rest)
        d = self._direction(prim, X, Y, W)
        if d is None:
            return None
        return _Move(prim.kind, d[0], d[1], prim.kind == "toward", prim, None)

    def _one_pair(
        self,
        X: int,
        Y: int,
        W: int,
        tr: _Tracked,
        choices: _Choices,
        order: list[int],
        ties: set[int],
        rest: bool = False,
    ) -> _Move | None:
        """Proposition 1 where only two tracked landmarks are tied, as on every bisector
        Algorithms 3 and 4 meet: :meth:`_Proposition1.pair`'s options, counted without its
        objects. The one option is returned; where there is none or several,
        :class:`_Proposition1` says why (it finds the same options)."""
        (p,) = ties
        x, y = order[p - 1], order[p]  # in index order
        o2 = list(order)
        o2[p - 1], o2[p] = y, x
        p1 = choices(order, _EMPTY)
        d1 = self._direction(p1, X, Y, W)
        p2 = choices(o2, _EMPTY)
        d2 = d1 if p2 == p1 else self._direction(p2, X, Y, W)
        lx, ly = tr.lx, tr.ly
        ux, uy, vx, vy = X - lx[x] * W, Y - ly[x] * W, X - lx[y] * W, Y - ly[y] * W
        found: list[object] = []  # the options' keys, as in Proposition 1's dictionary
        move: _Move | None = None
        # consistent: the choice on the side where x is closer leads to where x is closer
        for prim, d, x_first in ((p1, d1, True), (p2, d2, False)):
            if d is not None:
                rx, ry = d[0] * ux + d[1] * uy, d[0] * vx + d[1] * vy  # the rates of x and y
                if not (rx < ry if x_first else ry < rx):
                    continue
            if prim not in found:
                found.append(prim)
            move = (
                None
                if d is None
                else _Move(prim.kind, d[0], d[1], prim.kind == "toward", prim, None)
            )
        if d1 is not None and d2 is not None:
            nx, ny = lx[y] - lx[x], ly[y] - ly[x]
            if nx * d1[0] + ny * d1[1] > 0 and nx * d2[0] + ny * d2[1] < 0:  # both point out
                # the projection is linear in the slide's direction: one sign for both senses
                ps = _proj_sign(-ny, nx, d1, d2)
                if ps:  # (where it vanishes the robot would rest: no option)
                    found.append(ps)
                    sl = Slide(tr.labs[x], tr.labs[y], p1, p2)
                    move = _Move("slide", -ny * ps, nx * ps, False, sl, (x, y))
        if len(found) == 1:
            return move
        return _Proposition1(self, (X, Y, W), tr, choices, order, ties).resolve(rest)

    def _check_slide(
        self,
        sl: Slide,
        X: int,
        Y: int,
        W: int,
        DX: int,
        DY: int,
        until: tuple[int, int] | None,
        rest: bool = False,
    ) -> tuple[int, int] | None:
        """A slide goes on only while the projection of ``d1 + d2`` points along it.

        TOWARD terms of the projection decrease monotonically along a line and AWAY terms
        increase, so the sign at the next event (or far away, if there is none: in the
        limit, :meth:`_far_sign`) tells whether the robot comes to rest first, at a point
        where the two directions cancel and its reading does not change: it is stuck there.
        (For a TOWARD/AWAY pair the projection could, in principle, vanish twice between two
        events; only the sign at the events is checked.)

        With ``rest`` (the stop condition accepts it, :class:`~distorder.robot.motion.Rest`)
        and a slide ``TOWARD(a) / TOWARD(b)`` on the bisector of ``a`` and ``b``, the robot
        comes to rest at their midpoint ``M`` (the two unit vectors are mirror images across
        the bisector, so their sum lies along it, toward ``M``, and vanishes only where they
        are opposite: on segment ``ab``): returns the time ``(num, den)`` of ``M`` on the
        segment, exact. Otherwise None, or a :class:`StuckError`.
        """
        if until is not None:
            num, den = until
            PX, PY, PW = X * den + num * DX, Y * den + num * DY, W * den
            d1 = self._direction(sl.first, PX, PY, PW)
            d2 = self._direction(sl.second, PX, PY, PW)
            # at an event the projection may just reach zero (the robot arrives there)
            ahead = -1 if d1 is None or d2 is None else _proj_sign(DX, DY, d1, d2) + 1
        else:  # no event ahead: the projection's sign far away decides (not positive: rest)
            ahead = self._far_sign(sl, X, Y, W, DX, DY)
        if ahead <= 0:
            at_rest = self._rest_time(sl, X, Y, W, DX, DY, rest)
            if at_rest is not None:
                num, den = at_rest
                if until is None or num * until[1] <= until[0] * den:
                    return num, den
            where = (
                "before its next change of reading"
                if until is not None
                else "and its reading never changes again"
            )
            raise StuckError(
                f"{sl} ({sl.first} / {sl.second}) comes to rest where the two directions cancel, "
                f"{where}: the robot is stuck on the bisector of {sl.a} and {sl.b}"
            )
        return None

    def _far_sign(self, sl: Slide, X: int, Y: int, W: int, DX: int, DY: int) -> int:
        """The sign of a slide's projection (:meth:`_check_slide`) far down its line from
        ``(X, Y, W)`` along ``(DX, DY)``, exactly, in the limit.

        With ``u`` the unit direction, a landmark at signed position ``c`` along the line and
        distance ``h`` from it, TOWARD's term is ``(c - t) / sqrt((t - c)^2 + h^2)`` at ``t``,
        AWAY's the opposite: -1 and +1 far away. Two TOWARD terms: negative (it rests); two
        AWAY terms: positive. TOWARD(T) with AWAY(A): the sum is
        ``(h_T^2 - h_A^2) / 2t^2 + O(1/t^3)``, and with ``h_T = h_A`` it has the sign of
        ``c_T - c_A``; beyond both projections it vanishes at most once (where
        ``(t - c_T) / h_T = (t - c_A) / h_A``, a linear equation), so this sign is the one
        at every far point. (Looking 2**64 world units down the line missed a landmark pair
        near 1e-40 seen from 1e40, and a mixed pair's root lies arbitrarily far.)"""
        kinds = (sl.first.kind, sl.second.kind)
        if kinds == ("toward", "toward"):
            return -1
        if kinds == ("away", "away"):
            return 1
        T, A = (sl.first, sl.second) if kinds[0] == "toward" else (sl.second, sl.first)

        def along_and_off(label: str) -> tuple[int, int]:  # c and h, both times W |D|
            g = self._index[label]
            vx, vy = self._ix[g] * W - X, self._iy[g] * W - Y
            return DX * vx + DY * vy, DX * vy - DY * vx

        cT, hT = along_and_off(T.label)
        cA, hA = along_and_off(A.label)
        d = hT * hT - hA * hA
        if d == 0:
            d = cT - cA
        return (d > 0) - (d < 0)

    def _rest_time(
        self, sl: Slide, X: int, Y: int, W: int, DX: int, DY: int, rest: bool
    ) -> tuple[int, int] | None:
        """With ``rest`` and a slide ``TOWARD(a) / TOWARD(b)``, the time ``(num, den)`` of
        their midpoint ``M`` on the segment, where it comes to rest (:meth:`_check_slide`);
        otherwise None."""
        if not rest or {sl.first, sl.second} != {TOWARD(sl.a), TOWARD(sl.b)}:
            return None
        ga, gb = self._index[sl.a], self._index[sl.b]
        # q(s) = (X + s DX, Y + s DY) / W meets M = (a + b) / 2 where the
        # projection of W M - (X, Y) on (DX, DY) is s |D|^2 (q(0) is on the bisector)
        mx, my = self._ix[ga] + self._ix[gb], self._iy[ga] + self._iy[gb]
        num = (mx * W - 2 * X) * DX + (my * W - 2 * Y) * DY
        return num, 2 * (DX * DX + DY * DY)

    def _rest_before(
        self,
        motion: Primitive | Slide,
        X: int,
        Y: int,
        W: int,
        DX: int,
        DY: int,
        until: tuple[int, int],
        rest: bool,
    ) -> tuple[int, int] | None:
        """Where a slide comes to rest at or before time ``until`` (a watched landmark's
        tie): the midpoint's time (:meth:`_rest_time`), or None (no slide, or one that rests
        later). At the very time of the tie the rest comes first: the run ends at rest, not
        on the tie. A slide stuck before ``until`` is a :class:`StuckError`
        (:meth:`_check_slide`)."""
        if not isinstance(motion, Slide):
            return None
        self._check_slide(motion, X, Y, W, DX, DY, until, rest)
        at_rest = self._rest_time(motion, X, Y, W, DX, DY, rest)
        if at_rest is not None and at_rest[0] * until[1] <= until[0] * at_rest[1]:
            return at_rest
        return None

    def _lean_end(
        self,
        tr: _Tracked,
        X: int,
        Y: int,
        W: int,
        DX: int,
        DY: int,
        num: int,
        den: int,
        path: float,
    ) -> Reading:
        """A lean run ends at time ``num / den`` of its segment from ``(X, Y, W)`` along
        ``(DX, DY)``, having travelled ``path``: the robot stands there; its reading."""
        X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
        self.pos = (X, Y, W)
        self.record.path_length += path
        return _reading(tr.labs, *_rank(_norms(*_offsets(tr.lx, tr.ly, X, Y, W))))

    # -- watched landmarks (a Joins stop) ------------------------------------------------------
    def _join_time(
        self, X: int, Y: int, W: int, DX: int, DY: int, watch: tuple[int, list[int]]
    ) -> tuple[int, int] | None:
        """The first time ``s > 0`` on the segment ``(X + s DX, Y + s DY) / W`` where a
        watched landmark is tied with landmark ``a`` (``watch = (a, watched)``, indices):
        the gap ``W^2 (|q - x|^2 - |q - a|^2) = d0 + 2 s d1`` is linear in ``s`` (the fact
        every event rests on), so each watched landmark costs one root, not events."""
        ga, watched = watch
        ix, iy = self._ix, self._iy
        ua, va = X - ix[ga] * W, Y - iy[ga] * W
        g0, g1 = ua * ua + va * va, DX * ua + DY * va
        best: tuple[int, int] | None = None
        for g in watched:
            u, v = X - ix[g] * W, Y - iy[g] * W
            d0, d1 = u * u + v * v - g0, DX * u + DY * v - g1
            if d0 == 0 or (d0 > 0) == (d1 > 0) or d1 == 0:
                continue  # tied where it starts (decided there), or never tied ahead
            num, den = (d0, -2 * d1) if d1 < 0 else (-d0, 2 * d1)
            if best is None or num * best[1] < best[0] * den:
                best = (num, den)
        return best

    def _tied_with(self, X: int, Y: int, W: int, watch: tuple[int, list[int]]) -> int | None:
        """A watched landmark tied with ``a`` at the point, or None."""
        ga, watched = watch
        ix, iy = self._ix, self._iy
        ga2 = (X - ix[ga] * W) ** 2 + (Y - iy[ga] * W) ** 2
        for g in watched:
            if (X - ix[g] * W) ** 2 + (Y - iy[g] * W) ** 2 == ga2:
                return g
        return None

    # -- running -------------------------------------------------------------------------------
    def _lean_constant(self, tr: _Tracked, prim: Primitive, eq: list[int] | None) -> Reading:
        """A lean run of one primitive among ``k <= 4`` tracked landmarks: no trajectory
        kept, no path budget, and a stop condition that reads no reading (``eq``: the
        tracked landmarks an :class:`~distorder.robot.motion.Equidistant` stop names, None
        for none). The same run as :meth:`run`'s loop, computed at once: every pair's
        crossing time on the segment (a pair crosses at most once, the fact above), the
        stop at the one crossing where the named landmarks are tied, the sensor events the
        distinct crossing times before it, and the one reading where the run ends."""
        cnt = self.counters
        cnt.runs += 1
        labs, lx, ly = tr.labs, tr.lx, tr.ly
        X, Y, W = self.pos
        U, V = _offsets(lx, ly, X, Y, W)
        G0 = _norms(U, V)
        if eq is not None and _tied(G0, eq):
            return _reading(labs, *_rank(G0))  # the stop holds where the run starts
        d = self._direction(prim, X, Y, W)
        if d is None:  # TOWARD(l) at l: done before it starts
            return _reading(labs, *_rank(G0))
        cnt.primitives += 1
        DX, DY = d
        G1 = _dots(U, V, DX, DY)
        toward = prim.kind == "toward"
        end = None if eq is None else _stop_time(G0, G1, eq, toward)
        times = _crossings(G0, G1)
        if end is None:
            if not toward:  # it crosses them all, then nothing: it stops at the last one
                cnt.sensor_events += _distinct(times)
                last = None
                for t in times:
                    if last is None or t[0] * last[1] > last[0] * t[1]:
                        last = t
                step = _length(DX, DY, W * self._scale)
                self._stopped_by_error(tr, X, Y, W, DX, DY, last, 0.0, step, cnt.runs - 1)
                raise EscapeError(
                    f"{prim} meets no further bisector: the robot would move away forever"
                )
            cnt.sensor_events += _distinct([t for t in times if t[0] <= t[1]])
            # arrival at the target landmark at s = 1: its reading is that of the landmark
            self.record.path_length += _length(DX, DY, W * self._scale)
            g = self._index[prim.label]
            self.pos = (self._ix[g], self._iy[g], 1)
            return self._at_landmark(tr, g)
        num, den = end
        cnt.sensor_events += _distinct([t for t in times if t[0] * den <= num * t[1]])
        ws = W * self._scale
        self.record.path_length += _travel(_length(DX, DY, ws), DX, DY, ws, num, den)
        self.pos = normalise(X * den + num * DX, Y * den + num * DY, W * den)
        return _reading(labs, *_rank(_at_time(G0, G1, num, den)))

    def _lean_policy(
        self,
        tr: _Tracked,
        policy: Policy,
        eq: list[int] | None,
        rest: bool = False,
        joins: Joins | None = None,
    ) -> Reading:
        """A lean run of a feedback policy among ``k <= 4`` tracked landmarks (Algorithm 3's
        TOWARD(LAST), Algorithm 4's policy): no trajectory kept, no path budget, and a stop
        condition that reads no reading (``eq`` as in :meth:`_lean_constant`). The same run
        as :meth:`run`'s loop, step for step and with the same exact integers (its segments'
        times, event points, counters and path length), without its objects: a segment is
        the list of its pairs' crossing times, an event the exact minimum of them, and the
        orders at and after an event are sorted from its exact distances only where the
        policy or Proposition 1 reads them. ``rest``: the run also ends where the robot
        comes to rest (:class:`~distorder.robot.motion.Rest`); ``joins``: where a watched
        landmark is tied with its ``a`` (:class:`~distorder.robot.motion.Joins`, one root
        a watched landmark a segment, :meth:`_join_time`)."""
        cnt = self.counters
        cnt.runs += 1
        labs, lx, ly = tr.labs, tr.lx, tr.ly
        X, Y, W = self.pos
        U, V = _offsets(lx, ly, X, Y, W)
        G0 = _norms(U, V)
        at_order, at_ties = _rank(G0)
        if eq is not None and _tied(G0, eq):
            return _reading(labs, at_order, at_ties)
        watch = None
        if joins is not None:
            joins.joined = None
            watch = (self._index[joins.a], [self._index[x] for x in joins.labels])
            g = self._tied_with(X, Y, W, watch)
            if g is not None:
                joins.joined = self.labels[g]
                return _reading(labs, at_order, at_ties)
        choices = _Choices(policy, labs, self._index)
        move = self._decide(X, Y, W, tr, policy, choices, at_order, at_ties, rest)
        if move is None:  # a TOWARD done where it starts (or at rest there)
            return _reading(labs, at_order, at_ties)
        max_events = self.budget.events(len(labs))
        scale, index, ix, iy = self._scale, self._index, self._ix, self._iy
        previous: Primitive | Slide | None = None
        events = 0
        path = 0.0
        reached: tuple[int, int] | None = None  # as in run(): where an error leaves it
        DX = DY = 0
        step = 0.0
        try:
            while True:
                kind, DX, DY, to_target, motion, _ = move
                if motion != previous:  # a slide that goes on past a crossing is one slide
                    _count(cnt, kind)
                previous = motion
                G1 = _dots(U, V, DX, DY)
                pending = _crossings(G0, G1)
                ws = W * scale
                step = _length(DX, DY, ws)  # world units per unit of s
                jt = None if watch is None else self._join_time(X, Y, W, DX, DY, watch)
                while True:
                    if pending:  # the next event: the exact minimum of the crossing times
                        num, den = pending[0]
                        for n2, d2 in pending:
                            if n2 * den < num * d2:
                                num, den = n2, d2
                    # a watched landmark tied with a first (at an event too; not past s = 1)
                    join = jt is not None and (not pending or jt[0] * den <= num * jt[1])
                    join = join and not (to_target and jt is not None and jt[0] > jt[1])
                    if join:
                        assert jt is not None and joins is not None and watch is not None
                        num, den = jt
                        at_rest = self._rest_before(motion, X, Y, W, DX, DY, jt, rest)
                        if at_rest is not None:
                            num, den = at_rest  # at rest at the midpoint first
                        else:
                            reached = (num, den)
                            events += 1
                            if events > max_events:
                                raise BudgetError(EVENT_BUDGET)
                        travelled = path + _travel(step, DX, DY, ws, num, den)
                        end = self._lean_end(tr, X, Y, W, DX, DY, num, den, travelled)
                        if at_rest is None:
                            g = self._tied_with(*self.pos, watch)
                            joins.joined = None if g is None else self.labels[g]
                        return end
                    if to_target and (not pending or num > den):
                        # arrival at the target landmark at s = 1: its reading is that of
                        # the landmark (a tie there is a crossing at s = 1 or a pair tied
                        # all along the segment; without one the last order holds there)
                        g = index[motion[1]]  # exactly the landmark: no gcd needed
                        self.pos = (ix[g], iy[g], 1)
                        self.record.path_length += path + step
                        return self._at_landmark(tr, g)
                    if kind == "slide":
                        assert isinstance(motion, Slide)
                        ahead = (num, den) if pending else None
                        at_rest = self._check_slide(motion, X, Y, W, DX, DY, ahead, rest)
                        if at_rest is not None:  # at rest at the midpoint, before any event
                            num, den = at_rest
                            travelled = path + _travel(step, DX, DY, ws, num, den)
                            return self._lean_end(tr, X, Y, W, DX, DY, num, den, travelled)
                    if not pending:
                        raise EscapeError(
                            f"{motion} meets no further bisector: the robot would move away forever"
                        )
                    reached = (num, den)
                    events += 1
                    if events > max_events:
                        raise BudgetError(EVENT_BUDGET)
                    G = _at_time(G0, G1, num, den)
                    done = eq is not None and _tied(G, eq)
                    if not done and kind != "slide" and choices(*_order_after(G, G1)) == motion:
                        # the motion goes on, and nothing reads the event point
                        pending = [(n2, d2) for n2, d2 in pending if n2 * den != num * d2]
                        continue
                    at_order, at_ties = _rank(G)
                    path += _travel(step, DX, DY, ws, num, den)  # no path budget: only here
                    X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
                    if done:
                        self.pos = (X, Y, W)
                        self.record.path_length += path
                        return _reading(labs, at_order, at_ties)
                    # the policy changes its choice here: Proposition 1 decides what follows
                    reached = None
                    U, V = _offsets(lx, ly, X, Y, W)
                    G0 = _norms(U, V)
                    move = self._decide(X, Y, W, tr, policy, choices, at_order, at_ties, rest)
                    if move is None:  # a TOWARD done where the policy changed (or at rest)
                        self.pos = (X, Y, W)
                        self.record.path_length += path
                        return _reading(labs, at_order, at_ties)
                    break
        except BaseException:
            self._stopped_by_error(tr, X, Y, W, DX, DY, reached, path, step, cnt.runs - 1)
            raise
        finally:
            cnt.sensor_events += events

    def _at_landmark(self, tr: _Tracked, g: int) -> Reading:
        """The reading of the tracked landmarks at landmark ``g`` (kept as computed)."""
        at = tr.at_landmark.get(g)
        if at is None:
            gx, gy = self._ix[g], self._iy[g]
            G = [(gx - ax) ** 2 + (gy - ay) ** 2 for ax, ay in zip(tr.lx, tr.ly, strict=True)]
            at = tr.at_landmark[g] = _reading(tr.labs, *rank(G))
        return at

    def run(self, policy: Policy, stop: Stop, track: Sequence[int] | None) -> Reading:
        """Execute ``policy`` until ``stop`` holds or a TOWARD terminates: the run loop.

        Decide the motion at the start point (:meth:`_decide`), follow its segment in a
        kinetic sorted order event to event, and at every event check ``stop`` on the
        readings at and after the event point (after it: on the motion that follows, the
        one Proposition 1 chose where the policy turns). Where the run starts, ``stop`` is
        asked of the reading there only: a run that starts on a tie goes on while the stop
        holds just after the start (the walk's side tests start so at a midpoint, to leave
        it). Where the policy changes its choice (or a
        slide meets a bisector) the segment ends, and Proposition 1 decides the next motion
        at the event point. Readings nothing reads are not built: in a lean run (a
        constant policy, no trajectory kept, no stop or an Equidistant one) only the
        reading where the run ends.
        """
        tr = self._tracked.get(None if track is None else tuple(track)) or self._tracked_set(track)
        labs = tr.labs
        if track is not None and isinstance(policy, Constant):  # (feedback: _Choices checks)
            _check_tracked(policy.primitive, labs, self._index)
        rec = self.record
        keep = rec.keep_trajectory
        if not keep and len(labs) <= self.SMALL and self.budget.max_path is None:
            # a lean run: a stop condition that reads no reading
            eq = (
                (tr.named.get(stop.labels) or tr.members(stop.labels))
                if isinstance(stop, Equidistant)
                else None
            )
            joins = stop if type(stop) is Joins else None
            if eq is not None or joins is not None or type(stop) is Never or type(stop) is Rest:
                if type(policy) is not Constant:
                    return self._lean_policy(tr, policy, eq, stop.rest, joins)
                max_events = self.budget.max_events
                if joins is None and (max_events is None or max_events >= _PAIRS):
                    return self._lean_constant(tr, policy.primitive, eq)
        cnt = self.counters
        run_id = cnt.runs
        cnt.runs += 1
        max_events = self.budget.events(len(labs))
        max_path = self.budget.max_path if self.budget.max_path is not None else math.inf
        never = isinstance(stop, (Never, Rest, Joins))
        rest = stop.rest
        joins = stop if isinstance(stop, Joins) else None
        watch = None
        if joins is not None:
            joins.joined = None
            watch = (self._index[joins.a], [self._index[x] for x in joins.labels])
        constant = isinstance(policy, Constant)
        # an Equidistant stop is decided on the exact distances at each event (its labels
        # are equidistant on the segment after an event only if they are at the event)
        eq = [labs.index(lab) for lab in stop.labels] if isinstance(stop, Equidistant) else None
        # readings are built only where something reads them
        lean = constant and not keep and (never or eq is not None)
        # few landmarks: every pair's crossing up front, no heap
        Order = _SmallOrder if len(labs) <= self.SMALL else _KineticOrder
        X, Y, W = self.pos
        G0 = _squared(tr, X, Y, W)
        at_order, at_ties = rank(G0)
        at = _reading(labs, at_order, at_ties)
        if eq is not None:
            stopped = all(G0[b] == G0[eq[0]] for b in eq[1:])
        else:
            stopped = not never and stop(at)
        if watch is not None and joins is not None:
            g = self._tied_with(X, Y, W, watch)
            if g is not None:
                joins.joined = self.labels[g]
                stopped = True
        if stopped:
            rec.add(Vertex(X, Y, W, at, None, None, run_id))
            return at
        choices = _Choices(policy, labs, self._index)
        previous: Primitive | Slide | None = None
        events = 0
        path = 0.0
        # where an error leaves the robot: the event reached last on the segment from
        # (X, Y, W), at time reached[0] / reached[1] along (DX, DY), ``step`` a unit of time
        reached: tuple[int, int] | None = None
        DX = DY = 0
        step = 0.0
        try:
            move = self._decide(X, Y, W, tr, policy, choices, at_order, at_ties, rest)
            while move is not None:
                kind, DX, DY, to_target, motion, _ = move
                if motion != previous:  # a slide that goes on past a crossing is one slide
                    _count(cnt, kind)
                previous = motion
                seg = Order(G0, _rates(tr, X, Y, W, DX, DY), at_order, at_ties)
                if keep:
                    rec.add(
                        Vertex(X, Y, W, at, motion, _reading(labs, seg.order, seg.ptie), run_id)
                    )
                ws = W * self._scale
                step = _length(DX, DY, ws)  # world units per unit of s
                at_one = False
                jt = None if watch is None else self._join_time(X, Y, W, DX, DY, watch)
                while True:
                    ev = seg.next_event()
                    # a watched landmark tied with a first (at an event too; not past s = 1)
                    if (
                        jt is not None
                        and (ev is None or jt[0] * ev[1] <= ev[0] * jt[1])
                        and not (to_target and jt[0] > jt[1])
                    ):
                        assert joins is not None and watch is not None
                        num, den = jt
                        at_rest = self._rest_before(motion, X, Y, W, DX, DY, jt, rest)
                        if at_rest is not None:
                            num, den = at_rest  # at rest at the midpoint first
                            jt = None
                        reached = (num, den)
                        if jt is not None:
                            events += 1
                            if events > max_events:
                                raise BudgetError(EVENT_BUDGET)
                        travelled = path + _travel(step, DX, DY, ws, num, den)
                        if travelled > max_path:  # (charged to ``reached`` on the way out)
                            raise BudgetError(PATH_BUDGET)
                        path = travelled
                        X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
                        reached = None  # (where it stands now)
                        at = _reading(labs, *rank(_squared(tr, X, Y, W)))
                        if jt is not None:
                            g = self._tied_with(X, Y, W, watch)
                            joins.joined = None if g is None else self.labels[g]
                        move = None
                        break
                    if to_target and (ev is None or ev[0] > ev[1]):
                        # arrival at the target landmark at s = 1
                        path += step
                        g = self._index[motion[1]]  # exactly the landmark: no gcd needed
                        X, Y, W = self._ix[g], self._iy[g], 1
                        reached = None
                        if at_one or seg.ptie:  # ties at l: read them off the distances
                            at = _reading(labs, *rank(_squared(tr, X, Y, W)))
                        else:  # no root at s = 1: the order of the last segment holds at l
                            at = _reading(labs, seg.order, _EMPTY)
                        move = None
                        break
                    if kind == "slide":
                        assert isinstance(motion, Slide)
                        at_rest = self._check_slide(motion, X, Y, W, DX, DY, ev, rest)
                        if at_rest is not None:  # at rest at the midpoint, before any event
                            num, den = at_rest
                            path += _travel(step, DX, DY, ws, num, den)
                            X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
                            reached = None
                            at = _reading(labs, *rank(_squared(tr, X, Y, W)))
                            move = None
                            break
                    if ev is None:
                        raise EscapeError(
                            f"{motion} meets no further bisector: the robot would move away forever"
                        )
                    num, den = reached = ev
                    events += 1
                    at_one = to_target and num == den
                    travelled = path + _travel(step, DX, DY, ws, num, den)
                    if events > max_events:
                        raise BudgetError(EVENT_BUDGET)
                    if travelled > max_path:
                        raise BudgetError(PATH_BUDGET)
                    seg.advance(num, den)
                    # -- the stop condition at the event ----------------------------------------
                    after: Reading | None = None
                    if eq is not None:
                        done = _tied_at(seg, eq, num, den)
                    elif never:
                        done = False
                    else:
                        done = None  # asked below, of the readings at and after the event
                    if lean and not done:
                        continue
                    if (
                        done is False
                        and not keep
                        and kind != "slide"
                        and (constant or choices(seg.order, seg.ptie) == motion)
                    ):
                        continue  # the motion goes on, and nothing reads the event point
                    at_order, at_ties = seg.at_event()
                    if done is not False or keep:
                        at = _reading(labs, at_order, at_ties)
                    if done is None:
                        after = _reading(labs, seg.order, seg.ptie)
                        done = stop(at) or stop(after)
                    if done:
                        path = travelled
                        X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
                        rec.add(Vertex(X, Y, W, at, None, None, run_id))
                        self.pos = (X, Y, W)
                        rec.path_length += path
                        return at
                    # -- the motion after the event ---------------------------------------------
                    if kind != "slide" and (constant or choices(seg.order, seg.ptie) == motion):
                        if keep:
                            if after is None:
                                after = _reading(labs, seg.order, seg.ptie)
                            EX, EY, EW = X * den + num * DX, Y * den + num * DY, W * den
                            rec.add(Vertex(EX, EY, EW, at, motion, after, run_id))
                        continue
                    # the policy changes its choice here: Proposition 1 decides what follows
                    path = travelled
                    X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
                    reached = None
                    G0 = _squared(tr, X, Y, W)
                    move = self._decide(X, Y, W, tr, policy, choices, at_order, at_ties, rest)
                    if move is None:  # a TOWARD done where the policy changed (or at rest)
                        at = _reading(labs, at_order, at_ties)
                    elif after is not None:
                        # the reading after the event is the one on the motion Proposition 1
                        # chose, not on the old one's continuation: the stop is asked of it
                        G1 = _rates(tr, X, Y, W, move[1], move[2])
                        turned = _reading(labs, *_start_order(G0, G1, at_order, at_ties))
                        if turned != after and stop(turned):
                            rec.add(Vertex(X, Y, W, at, None, None, run_id))
                            self.pos = (X, Y, W)
                            rec.path_length += path
                            return at
                    break
            # a TOWARD(l) arrived at l (or started there): the primitive terminated; or at rest
            if keep:
                rec.add(Vertex(X, Y, W, at, None, None, run_id))
            self.pos = (X, Y, W)
            rec.path_length += path
            return at
        except BaseException:
            self._stopped_by_error(tr, X, Y, W, DX, DY, reached, path, step, run_id)
            raise
        finally:
            cnt.sensor_events += events

    def _stopped_by_error(
        self,
        tr: _Tracked,
        X: int,
        Y: int,
        W: int,
        DX: int,
        DY: int,
        reached: tuple[int, int] | None,
        path: float,
        step: float,
        run_id: int,
    ) -> None:
        """A run that ends in an error (a budget, an escape, a stop condition or a policy
        that raised) leaves the robot where it was when the error came: at the event
        ``reached`` last on its segment from ``(X, Y, W)`` along ``(DX, DY)``, or at the
        segment's start, with the path up to there charged and the point recorded (a
        strategy that catches the error is where it went, at the cost of going there)."""
        if reached is not None:
            num, den = reached
            ws = W * self._scale
            path += _travel(step, DX, DY, ws, num, den)
            X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
        self.pos = (X, Y, W)
        self.record.path_length += path
        if self.record.keep_trajectory:
            at = _reading(tr.labs, *rank(_squared(tr, X, Y, W)))
            self.record.add(Vertex(X, Y, W, at, None, None, run_id))


_PAIRS = ExactEngine.SMALL * (ExactEngine.SMALL - 1) // 2
"""The most crossings one straight motion among ``SMALL`` landmarks meets."""


def _rank(G: list[int]) -> tuple[list[int], set[int]]:
    """:func:`~distorder.world.frame.rank`, unrolled for three landmarks (what Algorithms
    1-5 track): the indices in ascending ``G`` (ties in index order), the tied positions.

    Examples
    --------
    >>> _rank([5, 2, 5]), _rank([1, 2, 3, 0])
    (([1, 0, 2], {2}), ([3, 0, 1, 2], set()))
    """
    if len(G) != 3:
        return rank(G)
    a, b, c = G
    if a <= b:
        if b <= c:
            return [0, 1, 2], _ties3(a == b, b == c)
        if a <= c:
            return [0, 2, 1], _ties3(a == c, False)
        return [2, 0, 1], _ties3(False, a == b)
    if a <= c:
        return [1, 0, 2], _ties3(False, a == c)
    if b <= c:
        return [1, 2, 0], _ties3(b == c, False)
    return [2, 1, 0], set()


def _ties3(first: bool, second: bool) -> set[int]:
    """The tied positions of three landmarks in order: 1 if the first two are tied, 2 if
    the last two."""
    if first:
        return {1, 2} if second else {1}
    return {2} if second else set()


def _count(cnt: Tally, kind: str) -> None:
    """Count a new motion of a run: a slide or a primitive."""
    if kind == "slide":
        cnt.slides += 1
    else:
        cnt.primitives += 1


def _crossings(G0: list[int], G1: list[int]) -> list[tuple[int, int]]:
    """The exact times ``(num, den)``, ``s > 0``, at which two of the landmarks swap on the
    segment, one for each pair that swaps."""
    out = []
    k = len(G0)
    pairs = _PAIRS3 if k == 3 else [(i, j) for i in range(k) for j in range(i + 1, k)]
    for i, j in pairs:
        f0, f1 = G0[j] - G0[i], G1[j] - G1[i]
        if f0 > 0 > f1:
            out.append((f0, -2 * f1))
        elif f0 < 0 < f1:
            out.append((-f0, 2 * f1))
    return out


_PAIRS3 = ((0, 1), (0, 2), (1, 2))


def _distinct(times: list[tuple[int, int]]) -> int:
    """How many different rationals ``times`` holds (the sensor events they are)."""
    if len(times) < 2:
        return len(times)
    seen: list[tuple[int, int]] = []
    for num, den in times:
        for n2, d2 in seen:
            if num * d2 == n2 * den:
                break
        else:
            seen.append((num, den))
    return len(seen)


def _offsets(
    lx: tuple[int, ...], ly: tuple[int, ...], X: int, Y: int, W: int
) -> tuple[list[int], list[int]]:
    """``u = X - a_x W`` and ``v = Y - a_y W`` for the landmarks ``a`` at ``(lx, ly)``
    (unrolled for three)."""
    if len(lx) == 3:
        (ax, bx, cx), (ay, by, cy) = lx, ly
        if W == 1:  # at a landmark
            return [X - ax, X - bx, X - cx], [Y - ay, Y - by, Y - cy]
        return [X - ax * W, X - bx * W, X - cx * W], [Y - ay * W, Y - by * W, Y - cy * W]
    return [X - ax * W for ax in lx], [Y - ay * W for ay in ly]


def _norms(U: list[int], V: list[int]) -> list[int]:
    """``G0 = u^2 + v^2``: ``W^2`` times the squared distances (unrolled for three)."""
    if len(U) == 3:
        (ua, ub, uc), (va, vb, vc) = U, V
        return [ua * ua + va * va, ub * ub + vb * vb, uc * uc + vc * vc]
    return [u * u + v * v for u, v in zip(U, V, strict=True)]


def _dots(U: list[int], V: list[int], DX: int, DY: int) -> list[int]:
    """``G1 = DX u + DY v``: half the rates of change of ``G0`` along ``D`` (unrolled for
    three)."""
    if len(U) == 3:
        (ua, ub, uc), (va, vb, vc) = U, V
        return [DX * ua + DY * va, DX * ub + DY * vb, DX * uc + DY * vc]
    return [DX * u + DY * v for u, v in zip(U, V, strict=True)]


def _at_time(G0: list[int], G1: list[int], num: int, den: int) -> list[int]:
    """``den`` times the squared distances at ``s = num / den`` (unrolled for three)."""
    n2 = 2 * num
    if len(G0) == 3:
        (a, b, c), (ra, rb, rc) = G0, G1
        return [a * den + n2 * ra, b * den + n2 * rb, c * den + n2 * rc]
    return [g0 * den + n2 * g1 for g0, g1 in zip(G0, G1, strict=True)]


def _tied(G: list[int], members: list[int]) -> bool:
    """True when the squared distances ``G`` of landmarks ``members`` are all equal."""
    a = G[members[0]]
    for b in members[1:]:  # noqa: SIM110 - a loop, not a generator: the engine's hot path
        if G[b] != a:
            return False
    return True


def _stop_time(G0: list[int], G1: list[int], eq: list[int], toward: bool) -> tuple[int, int] | None:
    """The time at which the landmarks ``eq`` become equidistant on the segment (None:
    never, or after a TOWARD arrives), given that they are not at its start: that is the
    crossing of any two of them apart at the start, if all are tied there."""
    a = eq[0]
    b = eq[1] if len(eq) == 2 else next(b for b in eq[1:] if G0[b] != G0[a])
    f0, f1 = G0[b] - G0[a], G1[b] - G1[a]
    if not (f0 > 0 > f1 or f0 < 0 < f1):
        return None
    num, den = abs(f0), 2 * abs(f1)
    if toward and num > den:
        return None
    if len(eq) == 2:  # a and b are tied where they cross
        return num, den
    ref = G0[a] * den + 2 * num * G1[a]
    if all(G0[c] * den + 2 * num * G1[c] == ref for c in eq[1:]):
        return num, den
    return None


def _tied_at(
    seg: _KineticOrder | _SmallOrder, members: list[int] | None, num: int, den: int
) -> bool:
    """True when the tracked landmarks ``members`` are equidistant at ``s = num / den``."""
    assert members is not None
    G0, G1 = seg.G0, seg.G1
    a = members[0]
    ref = G0[a] * den + 2 * num * G1[a]
    return all(G0[b] * den + 2 * num * G1[b] == ref for b in members[1:])


def _squared(tr: _Tracked, X: int, Y: int, W: int) -> list[int]:
    """``G0``: ``W^2`` times the squared distances from ``(X, Y, W)`` to the tracked landmarks."""
    return [(X - ax * W) ** 2 + (Y - ay * W) ** 2 for ax, ay in zip(tr.lx, tr.ly, strict=True)]


def _rates(tr: _Tracked, X: int, Y: int, W: int, DX: int, DY: int) -> list[int]:
    """``G1``: half the rate of change of ``W^2 |q(s) - a|^2`` at ``s = 0`` along ``D``."""
    return [DX * (X - ax * W) + DY * (Y - ay * W) for ax, ay in zip(tr.lx, tr.ly, strict=True)]
