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
  inward), stop the run with :class:`~distorder.engine.base.StuckError`.

Crossing a bisector with one side's direction pointing out and the other's in (case 2) is
the consistent option on the far side.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from itertools import combinations, permutations, product
from typing import TYPE_CHECKING

from ..sensor import Reading
from .base import (
    Budget,
    BudgetError,
    EscapeError,
    MotionError,
    Policy,
    RunResult,
    Stop,
    StuckError,
)
from .record import Primitive, RunRecord, Slide, Vertex

if TYPE_CHECKING:
    from ..world import World

Homogeneous = tuple[int, int, int]
_EMPTY: frozenset[int] = frozenset()
# an internal motion: (kind, D_x, D_y, ends at its target, recorded motion, slide pair or None)
_Move = tuple[str, int, int, bool, Primitive | Slide, tuple[int, int] | None]


def _normalise(X: int, Y: int, W: int) -> Homogeneous:
    if W < 0:
        X, Y, W = -X, -Y, -W
    g = math.gcd(math.gcd(X, Y), W)
    if g > 1:
        return X // g, Y // g, W // g
    return X, Y, W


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

    def __init__(self, world: World, pos: Homogeneous, budget: Budget, record: RunRecord) -> None:
        self.labels: tuple[str, ...] = world.landmarks.labels
        self._index = {lab: i for i, lab in enumerate(self.labels)}
        self._ix, self._iy = world.ix, world.iy
        self._scale = world.scale
        self.pos: Homogeneous = _normalise(*pos)
        self.budget = budget
        self.record = record

    # -- sensing -------------------------------------------------------------------------------
    @staticmethod
    def _order_at(
        X: int, Y: int, W: int, lx: Sequence[int], ly: Sequence[int]
    ) -> tuple[list[int], list[int], set[int]]:
        """Local indices in reading order at a point, their ``G0`` and the tied positions."""
        G0 = [(X - ax * W) ** 2 + (Y - ay * W) ** 2 for ax, ay in zip(lx, ly, strict=True)]
        order = sorted(range(len(G0)), key=lambda j: (G0[j], j))
        ties = {p + 1 for p in range(len(order) - 1) if G0[order[p]] == G0[order[p + 1]]}
        return order, G0, ties

    def sense(self, track: Sequence[int] | None = None) -> Reading:
        """The exact reading at the robot's position (restricted to ``track``)."""
        T = range(len(self.labels)) if track is None else sorted(track)
        lx = [self._ix[g] for g in T]
        ly = [self._iy[g] for g in T]
        order, _, ties = self._order_at(*self.pos, lx, ly)
        labs = [self.labels[g] for g in T]
        return Reading._trusted(tuple(labs[j] for j in order), frozenset(ties))

    # -- deciding a direction ----------------------------------------------------------------
    def _direction(self, prim: Primitive, X: int, Y: int, W: int) -> tuple[int, int] | None:
        """The direction of ``prim`` at a point (None: TOWARD(l) at l, the primitive is done)."""
        try:
            g = self._index[prim.label]
        except (KeyError, AttributeError, TypeError):
            raise MotionError(f"the policy returned {prim!r}, not TOWARD/AWAY of a known label") from None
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
        constant = getattr(policy, "constant", None)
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
            raise StuckError(f"{n_res} preimages meet where the robot is; the direction is undefined")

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
                rate(a, *d) < rate(b, *d) for perm in combo for a, b in zip(perm, perm[1:])
            ):
                options[prim] = (prim.kind, d[0], d[1], prim.kind == "toward", prim, None)

        for _, members in groups:
            for x, y in combinations(members, 2):
                nx, ny = lx[y] - lx[x], ly[y] - ly[x]
                for sigma in (1, -1):
                    Dx, Dy = -ny * sigma, nx * sigma
                    o = list(order)
                    ok = True
                    for start, m in groups:
                        rs = sorted(m, key=lambda j: (rate(j, Dx, Dy), j))
                        for a, b in zip(rs, rs[1:]):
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
                    if out1 and out2 and _proj_sign(Dx, Dy, d1, d2) > 0:
                        sl = Slide(labs[x], labs[y], p1, p2)
                        options[(x, y, sigma)] = ("slide", Dx, Dy, False, sl, (x, y))
        tied = "; ".join("=".join(labs[j] for j in m) for _, m in groups)
        if len(options) == 1:
            return next(iter(options.values()))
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

    # -- running -------------------------------------------------------------------------------
    def run(self, policy: Policy, stop: Stop, track: Sequence[int] | None) -> RunResult:
        """Execute ``policy`` until ``stop`` holds or a TOWARD terminates."""
        T = list(range(len(self.labels))) if track is None else sorted(set(track))
        k = len(T)
        lx = [self._ix[g] for g in T]
        ly = [self._iy[g] for g in T]
        labs = [self.labels[g] for g in T]
        rec = self.record
        cnt = rec.counters
        run_id = cnt.runs
        cnt.runs += 1
        max_events = self.budget.max_events
        max_path = self.budget.max_path if self.budget.max_path is not None else math.inf
        X, Y, W = self.pos
        events = 0
        path = 0.0
        order, _, ties = self._order_at(X, Y, W, lx, ly)
        at = Reading._trusted(tuple(labs[j] for j in order), frozenset(ties))
        if stop(at):
            rec.add(Vertex(X, Y, W, at, None, None, run_id))
            return RunResult("stopped", at, 0)
        move = self._decide(X, Y, W, lx, ly, labs, policy, order, ties)
        previous: Primitive | Slide | None = None
        heappush, heappop = heapq.heappush, heapq.heappop
        while True:
            if move is None:  # TOWARD(l) at l: the primitive terminated
                rec.add(Vertex(X, Y, W, at, None, None, run_id))
                self.pos = (X, Y, W)
                cnt.path_length += path
                return RunResult("arrived", at, events)
            kind, DX, DY, to_target, motion, _ = move
            if motion != previous:  # a slide that goes on past a crossing is one slide
                if kind == "slide":
                    cnt.slides += 1
                else:
                    cnt.primitives += 1
            previous = motion
            G0 = [(X - ax * W) ** 2 + (Y - ay * W) ** 2 for ax, ay in zip(lx, ly, strict=True)]
            G1 = [DX * (X - ax * W) + DY * (Y - ay * W) for ax, ay in zip(lx, ly, strict=True)]
            order = sorted(range(k), key=lambda j: (G0[j], G1[j], j))
            ptie = {
                p
                for p in range(k - 1)
                if G0[order[p]] == G0[order[p + 1]] and G1[order[p]] == G1[order[p + 1]]
            }
            after = Reading._trusted(
                tuple(labs[j] for j in order), frozenset(p + 1 for p in ptie) if ptie else _EMPTY
            )
            rec.add(Vertex(X, Y, W, at, motion, after, run_id))
            step = math.hypot(DX / W, DY / W) / self._scale  # world units
            heap: list[tuple[float, int, int, int, int]] = []
            stamp = [0] * max(k - 1, 0)

            def push(p: int) -> None:
                a, b = order[p], order[p + 1]
                d1 = G1[b] - G1[a]
                stamp[p] += 1
                if d1 < 0:
                    num, den = G0[b] - G0[a], -2 * d1
                    heappush(heap, (num / den, num, den, p, stamp[p]))

            for p in range(k - 1):
                push(p)

            while True:
                # -- the next event: the exact minimum over the heap -------------------------
                while heap and stamp[heap[0][3]] != heap[0][4]:
                    heappop(heap)
                if heap:
                    f = heap[0][0]
                    group = []
                    while heap and heap[0][0] == f:
                        e = heappop(heap)
                        if stamp[e[3]] == e[4]:
                            group.append(e)
                    best = group[0]
                    for e in group[1:]:
                        if e[1] * best[2] < best[1] * e[2]:
                            best = e
                    num, den = best[1], best[2]
                    hits = []
                    for e in group:
                        if e[1] * den == num * e[2]:
                            hits.append(e[3])
                        else:
                            heappush(heap, e)
                else:
                    num = den = 0
                    hits = []
                if to_target and (not hits or num > den):
                    # arrival at the target landmark at s = 1
                    path += step
                    X, Y, W = _normalise(X + DX, Y + DY, W)
                    order, _, ties = self._order_at(X, Y, W, lx, ly)
                    at = Reading._trusted(tuple(labs[j] for j in order), frozenset(ties))
                    move = None
                    break
                if not hits:
                    what = f"sliding along the bisector of {motion[0]} and {motion[1]}" if kind == "slide" else str(motion)
                    raise EscapeError(
                        f"{what} meets no further bisector: the robot would move away forever"
                    )
                events += 1
                cnt.sensor_events += 1
                travelled = path + step * (num / den)
                if events > max_events:
                    raise BudgetError(f"run exceeded its budget of {max_events} sensor events")
                if travelled > max_path:
                    raise BudgetError(f"run exceeded its path budget of {max_path:g}")
                # -- the tied blocks at the event point ---------------------------------------
                def tied(p: int) -> bool:
                    a, b = order[p], order[p + 1]
                    return (G0[b] - G0[a]) * den + 2 * num * (G1[b] - G1[a]) == 0

                hits.sort()
                blocks: list[tuple[int, int]] = []
                for p in hits:
                    if blocks and p < blocks[-1][1]:
                        continue
                    lo, hi = p, p + 1
                    while lo > 0 and tied(lo - 1):
                        lo -= 1
                    while hi < k - 1 and tied(hi):
                        hi += 1
                    blocks.append((lo, hi))
                at_ties = {p + 1 for p in ptie}
                at_order = list(order)
                for lo, hi in blocks:
                    at_ties.update(range(lo + 1, hi + 1))
                    at_order[lo : hi + 1] = sorted(order[lo : hi + 1])
                    order[lo : hi + 1] = sorted(order[lo : hi + 1], key=lambda j: (G1[j], j))
                    for p in range(lo, hi):
                        if G1[order[p]] == G1[order[p + 1]]:
                            ptie.add(p)
                        else:
                            ptie.discard(p)
                    for p in range(max(lo - 1, 0), min(hi, k - 2) + 1):
                        push(p)
                at = Reading._trusted(tuple(labs[j] for j in at_order), frozenset(at_ties))
                after = Reading._trusted(
                    tuple(labs[j] for j in order), frozenset(p + 1 for p in ptie) if ptie else _EMPTY
                )
                EX, EY, EW = X * den + num * DX, Y * den + num * DY, W * den
                if stop(at) or stop(after):
                    path = travelled
                    X, Y, W = _normalise(EX, EY, EW)
                    rec.add(Vertex(X, Y, W, at, None, None, run_id))
                    self.pos = (X, Y, W)
                    cnt.path_length += path
                    return RunResult("stopped", at, events)
                if kind != "slide" and policy(after) == motion:
                    rec.add(Vertex(EX, EY, EW, at, motion, after, run_id))
                    continue
                path = travelled
                X, Y, W = _normalise(EX, EY, EW)
                move = self._decide(X, Y, W, lx, ly, labs, policy, at_order, at_ties)
                break
