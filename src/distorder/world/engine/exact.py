"""The exact, event-driven motion engine.

The robot moves on straight segments ``q(s) = (X + s*DX, Y + s*DY) / W`` in the world's
integer frame. For a tracked landmark ``a`` with ``u = X - a_x*W`` and ``v = Y - a_y*W``,

    W^2 |q(s) - a|^2 = G0_a + 2 s G1_a + s^2 |D|^2,   G0_a = u^2 + v^2,   G1_a = DX*u + DY*v,

so two landmarks swap places in the reading exactly where the *linear* function
``(G0_b - G0_a) + 2 s (G1_b - G1_a)`` vanishes: at a rational ``s``. The engine keeps the
tracked landmarks in reading order and a heap of the next swap of every adjacent pair (a
kinetic sorted list): an event costs ``O(log k)`` for ``k`` tracked landmarks, a new
primitive ``O(k log k)``. All arithmetic is on Python integers, so event points, ties,
midpoints and circumcenters are exact; no reading is ever wrong because of rounding.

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
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from itertools import combinations, permutations, product

from ...robot.motion import (
    BudgetError,
    Constant,
    EscapeError,
    MotionError,
    Never,
    Policy,
    Primitive,
    Slide,
    Stop,
    StuckError,
)
from ...robot.robot import Counters
from ...robot.sensor import Reading
from ..frame import Frame, Homogeneous, normalise, rank
from ..nearest import reading_at
from ..record import RunRecord, Vertex
from .base import Budget, target_index

__all__ = ["ExactEngine"]
_EMPTY: frozenset[int] = frozenset()
# an internal motion: (kind, D_x, D_y, ends at its target, recorded motion, slide pair or None)
_Move = tuple[str, int, int, bool, Primitive | Slide, tuple[int, int] | None]


def _proj_sign(Dx: int, Dy: int, d1: tuple[int, int], d2: tuple[int, int]) -> int:
    """Sign of ``D . (d1/|d1| + d2/|d2|)``, exactly (no square root taken)."""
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


class ExactEngine:
    """Event-to-event simulation with exact rational positions (see the module docstring)."""

    def __init__(self, frame: Frame, pos: Homogeneous, budget: Budget, record: RunRecord) -> None:
        self.labels: tuple[str, ...] = frame.labels
        self._frame = frame
        self._index = {lab: i for i, lab in enumerate(self.labels)}
        self._ix, self._iy = frame.ix, frame.iy
        self._scale = frame.scale
        self.pos: Homogeneous = normalise(*pos)
        self.budget = budget
        self.record = record
        self.counters = Counters()
        # tracked subsets seen so far -> their coordinates and labels (a strategy tracks the
        # same few triples again and again)
        self._tracked: dict[tuple[int, ...] | None, tuple[list[int], list[int], list[str]]] = {}

    # -- sensing -------------------------------------------------------------------------------
    @staticmethod
    def _order_at(
        X: int, Y: int, W: int, lx: Sequence[int], ly: Sequence[int]
    ) -> tuple[list[int], list[int], set[int]]:
        """Local indices in reading order at a point, their ``G0`` and the tied positions."""
        G0 = [(X - ax * W) ** 2 + (Y - ay * W) ** 2 for ax, ay in zip(lx, ly, strict=True)]
        order, ties = rank(G0)
        return order, G0, ties

    def begin_navigation(self) -> None:
        """A strategy begins a navigation (the record marks where)."""
        self.record.begin_navigation()

    def end_navigation(self, name: str) -> None:
        """The navigation begun last ends here."""
        self.record.end_navigation(name)

    def sense(self, track: Sequence[int] | None = None) -> Reading:
        """The exact reading at the robot's position (restricted to ``track``)."""
        if track is None:  # all landmarks: computed as far as it is read
            return reading_at(self._frame, *self.pos)
        T = range(len(self.labels)) if track is None else sorted(track)
        lx = [self._ix[g] for g in T]
        ly = [self._iy[g] for g in T]
        order, _, ties = self._order_at(*self.pos, lx, ly)
        labs = [self.labels[g] for g in T]
        return Reading._trusted(tuple(labs[j] for j in order), frozenset(ties))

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
        lx: list[int],
        ly: list[int],
        labs: list[str],
        policy: Policy,
        order: list[int],
        ties: set[int],
    ) -> _Move | None:
        """The motion that leaves the point ``(X, Y, W)`` (Proposition 1, generalised),
        given the reading order of the tracked landmarks there and its tied positions."""
        constant = policy.primitive if isinstance(policy, Constant) else None
        if constant is not None:
            # the same primitive on every side: it is the only consistent option, and no
            # slide exists (a slide needs the two sides to point at each other)
            d = self._direction(constant, X, Y, W)
            if d is None:
                return None
            return (constant.kind, d[0], d[1], constant.kind == "toward", constant, None)
        if not ties:
            prim = policy(Reading._trusted(tuple(labs[j] for j in order), _EMPTY))
            d = self._direction(prim, X, Y, W)
            if d is None:
                return None
            return (prim.kind, d[0], d[1], prim.kind == "toward", prim, None)
        # tie groups as (start position, members)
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

        def rate(j: int, dx: int, dy: int) -> int:
            return dx * (X - lx[j] * W) + dy * (Y - ly[j] * W)

        def reading(o: list[int]) -> Reading:
            return Reading._trusted(tuple(labs[j] for j in o), _EMPTY)

        options: dict[object, _Move | None] = {}
        cache: dict[tuple[int, ...], tuple[Primitive, tuple[int, int] | None]] = {}

        def choice(o: list[int]) -> tuple[Primitive, tuple[int, int] | None]:
            key = tuple(o)
            if key not in cache:
                prim = policy(reading(o))
                cache[key] = (prim, self._direction(prim, X, Y, W))
            return cache[key]

        for combo in product(*(permutations(m) for _, m in groups)):
            o = list(order)
            for (start, m), perm in zip(groups, combo, strict=True):
                o[start : start + len(m)] = perm
            prim, d = choice(o)
            if d is None:
                options[prim] = None
                continue
            if all(
                rate(a, *d) < rate(b, *d)
                for perm in combo
                for a, b in zip(perm, perm[1:], strict=False)
            ):
                options[prim] = (prim.kind, d[0], d[1], prim.kind == "toward", prim, None)

        cancel: list[str] = []
        for _, members in groups:
            for x, y in combinations(members, 2):
                nx, ny = lx[y] - lx[x], ly[y] - ly[x]
                for sigma in (1, -1):
                    Dx, Dy = -ny * sigma, nx * sigma
                    o = list(order)
                    ok = True
                    for start, m in groups:
                        rs = sorted(m, key=lambda j: (rate(j, Dx, Dy), j))
                        for a, b in zip(rs, rs[1:], strict=False):
                            if rate(a, Dx, Dy) == rate(b, Dx, Dy) and {a, b} != {x, y}:
                                ok = False
                        o[start : start + len(m)] = rs
                    if not ok:
                        continue
                    ix_, iy_ = o.index(x), o.index(y)
                    o1, o2 = list(o), list(o)
                    lo = min(ix_, iy_)
                    o1[lo], o1[lo + 1] = x, y
                    o2[lo], o2[lo + 1] = y, x
                    p1, d1 = choice(o1)
                    p2, d2 = choice(o2)
                    if d1 is None or d2 is None:
                        continue
                    out1 = nx * d1[0] + ny * d1[1] > 0
                    out2 = nx * d2[0] + ny * d2[1] < 0
                    if out1 and out2:
                        ps = _proj_sign(Dx, Dy, d1, d2)
                        if ps > 0:
                            sl = Slide(labs[x], labs[y], p1, p2)
                            options[(x, y, sigma)] = ("slide", Dx, Dy, False, sl, (x, y))
                        elif ps == 0:
                            cancel.append(f"{p1} / {p2}")
        tied = "; ".join("=".join(labs[j] for j in m) for _, m in groups)
        if len(options) == 1:
            return next(iter(options.values()))
        if not options and cancel:
            raise StuckError(
                f"the robot comes to rest where {tied}: the directions {cancel[0]} of the two "
                "sides point out of them and cancel along the bisector (Proposition 1, case 1)"
            )
        if not options:
            raise StuckError(
                f"stuck where {tied}: no adjacent preimage's direction leaves the point "
                "consistently and no slide is defined (Proposition 1)"
            )
        names = ", ".join(
            str(v[4]) if v is not None else f"stop at {k}" for k, v in options.items()
        )
        raise StuckError(
            f"direction undefined where {tied}: the adjacent preimages point inward "
            f"(Proposition 1, case 3); candidates {names}"
        )

    def _check_slide(
        self, sl: Slide, X: int, Y: int, W: int, DX: int, DY: int, until: tuple[int, int] | None
    ) -> None:
        """A slide goes on only while the projection of ``d1 + d2`` points along it.

        TOWARD terms of the projection decrease monotonically along a line and AWAY terms
        increase, so the sign at the next event (or far away, if there is none) tells
        whether the robot comes to rest first, at a point where the two directions cancel
        and its reading does not change: it is stuck there. (For a TOWARD/AWAY pair the
        projection could, in principle, vanish twice between two events; only the sign at
        the events is checked.)
        """
        # with no event ahead, look 2**64 world units down the bisector
        num, den = until if until is not None else (W * self._scale << 64, 1)
        PX, PY, PW = X * den + num * DX, Y * den + num * DY, W * den
        d1 = self._direction(sl.first, PX, PY, PW)
        d2 = self._direction(sl.second, PX, PY, PW)
        # at an event the projection may just reach zero (the robot arrives there); with
        # no event ahead, a projection that is not positive far away means it rests first
        bad = -1 if until is not None else 0
        if d1 is None or d2 is None or _proj_sign(DX, DY, d1, d2) <= bad:
            where = (
                "before its next change of reading"
                if until is not None
                else "and its reading never changes again"
            )
            raise StuckError(
                f"{sl} ({sl.first} / {sl.second}) comes to rest where the two directions cancel, "
                f"{where}: the robot is stuck on the bisector of {sl.a} and {sl.b}"
            )

    # -- running -------------------------------------------------------------------------------
    def run(self, policy: Policy, stop: Stop, track: Sequence[int] | None) -> Reading:
        """Execute ``policy`` until ``stop`` holds or a TOWARD terminates."""
        key = None if track is None else tuple(track)
        tracked = self._tracked.get(key)
        if tracked is None:
            T: Sequence[int] = range(len(self.labels)) if track is None else sorted(set(track))
            tracked = (
                [self._ix[g] for g in T],
                [self._iy[g] for g in T],
                [self.labels[g] for g in T],
            )
            if len(self._tracked) > 4096:
                self._tracked.clear()
            self._tracked[key] = tracked
        lx, ly, labs = tracked
        k = len(lx)
        rec = self.record
        keep = rec.keep_trajectory
        cnt = self.counters
        run_id = cnt.runs
        cnt.runs += 1
        max_events = self.budget.events(k)
        max_path = self.budget.max_path if self.budget.max_path is not None else math.inf
        constant = policy.primitive if isinstance(policy, Constant) else None
        never = isinstance(stop, Never)
        trusted = Reading._trusted
        X, Y, W = self.pos
        events = 0
        path = 0.0
        at_order, G0, at_ties = self._order_at(X, Y, W, lx, ly)
        at = trusted(tuple(labs[j] for j in at_order), frozenset(at_ties) if at_ties else _EMPTY)
        if not never and stop(at):
            rec.add(Vertex(X, Y, W, at, None, None, run_id))
            return at
        move: _Move | None
        if constant is not None:  # the fast path of _decide
            d = self._direction(constant, X, Y, W)
            move = (
                None
                if d is None
                else (constant.kind, d[0], d[1], constant.kind == "toward", constant, None)
            )
        else:
            move = self._decide(X, Y, W, lx, ly, labs, policy, at_order, at_ties)
        previous: Primitive | Slide | None = None
        heappush, heappop = heapq.heappush, heapq.heappop
        fresh = True  # G0 holds the squared distances at (X, Y, W)
        try:
            while True:
                if move is None:  # TOWARD(l) at l: the primitive terminated
                    if keep:
                        rec.add(Vertex(X, Y, W, at, None, None, run_id))
                    self.pos = (X, Y, W)
                    rec.path_length += path
                    return at
                kind, DX, DY, to_target, motion, _ = move
                if motion != previous:  # a slide that goes on past a crossing is one slide
                    if kind == "slide":
                        cnt.slides += 1
                    else:
                        cnt.primitives += 1
                previous = motion
                if not fresh:
                    G0 = [
                        (X - ax * W) ** 2 + (Y - ay * W) ** 2 for ax, ay in zip(lx, ly, strict=True)
                    ]
                fresh = False
                G1 = [DX * (X - ax * W) + DY * (Y - ay * W) for ax, ay in zip(lx, ly, strict=True)]
                ptie: set[int] = set()
                if not at_ties:  # the order at the start point holds just after it
                    order = list(at_order)
                else:  # ties at the start are broken by the rate of change along the move
                    order = sorted(range(k), key=lambda j: (G0[j], G1[j], j))
                    for p in range(k - 1):
                        a, b = order[p], order[p + 1]
                        if G0[a] == G0[b] and G1[a] == G1[b]:
                            ptie.add(p)
                if keep:
                    after = trusted(
                        tuple(labs[j] for j in order),
                        frozenset(p + 1 for p in ptie) if ptie else _EMPTY,
                    )
                    rec.add(Vertex(X, Y, W, at, motion, after, run_id))
                ws = W * self._scale
                step = math.hypot(DX / ws, DY / ws)  # world units
                heap: list[tuple[float, int, int, int, int]] = []
                stamp = [0] * k
                for p in range(k - 1):
                    a, b = order[p], order[p + 1]
                    d1 = G1[b] - G1[a]
                    if d1 < 0:
                        num, den = G0[b] - G0[a], -2 * d1
                        heap.append((num / den, num, den, p, 0))
                heapq.heapify(heap)
                at_one = False

                while True:
                    # -- the next event: the exact minimum over the heap -------------------------
                    while heap and stamp[heap[0][3]] != heap[0][4]:
                        heappop(heap)
                    if heap:
                        e = heappop(heap)
                        f, num, den = e[0], e[1], e[2]
                        hits = [e[3]]
                        if heap and heap[0][0] == f:
                            # equal floats: correctly rounded division is monotone, so the exact
                            # minimum is among them; compare their rationals exactly
                            later: list[tuple[float, int, int, int, int]] = []
                            while heap and heap[0][0] == f:
                                e2 = heappop(heap)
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
                                heappush(heap, e2)
                    else:
                        num = den = 0
                        hits = []
                    if to_target and (not hits or num > den):
                        # arrival at the target landmark at s = 1
                        path += step
                        g = self._index[motion[1]]  # exactly the landmark: no gcd needed
                        X, Y, W = self._ix[g], self._iy[g], 1
                        if at_one or ptie:  # ties at l: read them off the distances
                            at_order, _, ties = self._order_at(X, Y, W, lx, ly)
                            at = trusted(tuple(labs[j] for j in at_order), frozenset(ties))
                        else:  # no root at s = 1: the order of the last segment holds at l
                            at = trusted(tuple(labs[j] for j in order), _EMPTY)
                        move = None
                        break
                    if kind == "slide":
                        assert isinstance(motion, Slide)
                        self._check_slide(motion, X, Y, W, DX, DY, (num, den) if hits else None)
                    if not hits:
                        raise EscapeError(
                            f"{motion} meets no further bisector: the robot would move away forever"
                        )
                    events += 1
                    at_one = to_target and num == den
                    travelled = path + step * (num / den)
                    if events > max_events:
                        raise BudgetError(f"run exceeded its budget of {max_events} sensor events")
                    if travelled > max_path:
                        raise BudgetError(f"run exceeded its path budget of {max_path:g}")
                    # -- the tied blocks at the event point ---------------------------------------
                    if len(hits) > 1:
                        hits.sort()
                    at_ties = {p + 1 for p in ptie} if ptie else set()
                    at_order = list(order)
                    last_hi = -1
                    for p in hits:
                        if p < last_hi:
                            continue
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
                                ptie.add(q)
                            else:
                                ptie.discard(q)
                        for q in range(max(lo - 1, 0), min(hi, k - 2) + 1):
                            a, b = order[q], order[q + 1]
                            d1 = G1[b] - G1[a]
                            st = stamp[q] = stamp[q] + 1
                            if d1 < 0:
                                n2, d2 = G0[b] - G0[a], -2 * d1
                                heappush(heap, (n2 / d2, n2, d2, q, st))
                    need_after = keep or constant is None or not never
                    if need_after or not never:
                        at = trusted(tuple(labs[j] for j in at_order), frozenset(at_ties))
                    if need_after:
                        after = trusted(
                            tuple(labs[j] for j in order),
                            frozenset(p + 1 for p in ptie) if ptie else _EMPTY,
                        )
                    if not never and (stop(at) or stop(after)):
                        path = travelled
                        X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
                        rec.add(Vertex(X, Y, W, at, None, None, run_id))
                        self.pos = (X, Y, W)
                        rec.path_length += path
                        return at
                    if kind != "slide" and (constant is not None or policy(after) == motion):
                        if keep:
                            EX, EY, EW = X * den + num * DX, Y * den + num * DY, W * den
                            rec.add(Vertex(EX, EY, EW, at, motion, after, run_id))
                        continue
                    path = travelled
                    X, Y, W = normalise(X * den + num * DX, Y * den + num * DY, W * den)
                    move = self._decide(X, Y, W, lx, ly, labs, policy, at_order, at_ties)
                    break
        finally:
            cnt.sensor_events += events
