"""The bounded-polling-rate engine (Section II-B, Fig. 3(c)).

The paper justifies Proposition 1 with a robot whose sensor is refreshed only every so often:
it acts on its last reading, so on a bisector it zig-zags and drifts in the direction of the
larger projection of the two direction fields. This engine models exactly that: the reading
is refreshed every ``delta`` of travel, the robot moves straight with the primitive chosen
from its last reading, and TOWARD(l) ends on arrival at ``l`` (within one step it lands on
``l``). Positions are floats (a float is an exact rational), and every reading is decided
exactly at the sampled position, so motion is approximate but sensing never is.

Stop conditions are decided from samples: :class:`~distorder.robot.motion.Equidistant` of
two labels fires once their order has switched since the run began; of three or more, once
the orders seen within the last :attr:`WINDOW` polls (plus the lag of a noisy sensor's
moving window, below) are three or more, or two that are not
one adjacent swap apart: both happen only within ``O(delta)`` of the point where all of
them are equidistant (their circumcenter), where the robot cycles or chatters.

With the ideal sensor, a stop is then placed finely, at little cost: where it first holds,
the robot goes on at an eighth of its step until it holds again, three times for a vertex
of three or more labels or for rest (:attr:`PollingEngine.LEVELS`), and for two labels under
one primitive it crosses the midpoint back and forth at ever finer steps, four times (an
even number of passes ends past the midpoint, as the stop asks). So a stop lies within
about ``delta / 512`` of its point, not ``delta``: a near-cocircular quadruple a step
``delta`` could not resolve misleads the walk less often (on the 40 sets ``random 20 --seed
1..40`` at the default step the walk was wrong on 20 before, on 4 with it; see the README).
A vertex stop whose finer steps slide away gives up refining (:attr:`PollingEngine.ESCAPE`).
The straight legs of a slide are still ``delta`` long. A noisy sensor's stops are not
refined: its own tolerances decide where it stops (below).

With a noisy sensor (:mod:`distorder.world.sensors`) the reading is the sensor's, and
every decision is taken exactly on filtered values: while the robot moves, each reading
is the median, per landmark, of the sensor's last ``window`` readings in this run
(:class:`~distorder.world.sensors.MovingMedian`); a stop "until A and B switch" counts the
switch only once their filtered scores differ by the sensor's hysteresis margin the other
way; a stop "until A, B, C are equidistant" holds once their filtered scores are within
``VERTEX`` margins of each other (the order-pattern test above would fire on noise far from
the vertex), confirmed standing: the robot stands and reads on ``CONFIRM`` times the polls,
and stops only if that reading, which has no lag and a fifth of the noise, puts them within
``STANDING`` margins (a window that lags
or a chance run of noise no longer ends the motion early; the standing reading restarts the
window); and where the stop's labels are within ``SLOW_DB`` of each other the robot polls
``FINE`` times as often (a quarter of ``delta`` per poll), so the stop is placed finely
where it matters, at little cost elsewhere; where the primitive changes from one poll to
the next (on a bisector, Proposition 1) the robot steps along the sum of the two headings,
the motion's sliding direction, instead of zig-zagging across the bisector (a zig-zag
between nearly opposite headings, as near a sliver triangle's far circumcenter, advances
a small fraction of its path and met the run's path budget); after
:attr:`PollingEngine.REJECTED` stops that
the standing reading did not confirm, every reading there is taken standing (stop and go:
no lag, so the run ends even where the window keeps misleading it). A reading taken
standing (``sense``) is one fresh reading, unfiltered by the window.

Magnitudes: readings are exact at every magnitude (float distances are computed in units
of the largest landmark coordinate, so they neither overflow nor lose the order, and
near-ties are decided on integers). The motion itself is in floats, so a run needs a step
the float position can take: ``delta`` at least about ``1e-15`` times the robot's distance
from the origin, and positions and distances below about ``1e300``. Outside that range a
run stops with a :class:`~distorder.robot.motion.MotionError` saying so, instead of
standing still until its budget runs out; the exact engine has no such limit.

Examples
--------
>>> from distorder.world import Landmarks, World
>>> world = World(Landmarks.from_points([(0, 0), (4e150, 0), (1e150, 3e150)]))
>>> robot = world.robot("l1", engine="polling", delta=1e148)
>>> robot.toward("l2").first
'l2'
>>> robot = world.robot("l2", engine="polling", delta=1e-300)
>>> robot.toward("l1")
Traceback (most recent call last):
...
distorder.robot.motion.MotionError: the polling step delta does not move the robot where it...
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from fractions import Fraction

from ...robot.motion import (
    BudgetError,
    Constant,
    Equidistant,
    EscapeError,
    Joins,
    MotionError,
    Policy,
    Primitive,
    Stop,
    untracked_target,
)
from ...robot.sensor import Reading
from ..frame import Frame, Homogeneous
from ..record import RunRecord, Vertex
from ..sensors import CONFIRM, FINE, BoundSensor, MovingMedian
from .base import EVENT_BUDGET, PATH_BUDGET, Budget, Engine, target_index

__all__ = ["PollingEngine"]


def _near_vertex(orders: set[tuple[str, ...]]) -> bool:
    """True when recently seen orders of the stop's labels can only all be seen near the
    point where they are all equidistant: three or more distinct orders, or two that are
    not one adjacent swap apart (preimages that meet only at that point)."""
    if len(orders) >= 3:
        return True
    if len(orders) == 2:
        a, b = orders
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        return not (len(diff) == 2 and diff[1] == diff[0] + 1)
    return False


class PollingEngine(Engine):
    """Fixed-step simulation of a sensor with bounded polling rate (see module docstring)."""

    WINDOW = 3
    #: with the ideal sensor, a stop is placed finely: where an Equidistant or Rest stop
    #: first holds, the robot goes on at ``1 / REFINE`` of its step until it holds again,
    #: ``LEVELS`` times (see :meth:`run`); a two-label stop under a constant primitive
    #: crosses the midpoint back and forth, ``PAIR_LEVELS`` times (even: it ends past the
    #: midpoint, as the stop asks)
    REFINE = 8
    LEVELS = 3
    PAIR_LEVELS = 4
    #: a vertex stop's refinement gives up, and stops where the robot is, once the robot is
    #: ``ESCAPE`` steps of the coarser level from where it chattered or has gone ``DETOUR``
    #: of them since: finer steps can slide off along a bisector the vertex does not draw
    #: back (Algorithm 3 resumed past an obtuse triangle's vertex slid to the midpoint of
    #: its long edge and zig-zagged there until its budget ran out). So refinement adds at
    #: most ``DETOUR * (1 + 1/8 + 1/64)`` < 73 ``delta`` of path to a stop. Walk n = 20,
    #: seeds 1-40 (``bench_engine.py --accuracy walk:20:40``): wrong on 0 unguarded, 7 with
    #: ESCAPE 2, 3 with 8, 1 with 16, 4 with 16 and DETOUR 64 (the guard bounds the run)
    ESCAPE = 16
    DETOUR = 64
    REJECTED = 8  # after so many unconfirmed stops, the robot stops and goes near the stop
    #: a stop that accepts rest (:class:`~distorder.robot.motion.Rest`) holds once the net
    #: displacement over the last ``REST`` polls is at most two steps: the robot zig-zags
    #: in place, as it does about the midpoint its slide comes to rest at
    REST = 32

    def __init__(
        self,
        frame: Frame,
        pos: Homogeneous,
        budget: Budget,
        record: RunRecord,
        delta: float,
        sensor: BoundSensor | None = None,
    ) -> None:
        super().__init__(frame, budget, record)
        self._f = frame
        self._fx = [x / frame.scale for x in frame.ix]  # the landmarks' own floats
        self._fy = [y / frame.scale for y in frame.iy]
        # one power of two brings every landmark coordinate within [-1, 1] (exactly)
        top = max(max(map(abs, self._fx)), max(map(abs, self._fy)), 2.0**-1000)
        self._unit = 2.0 ** -math.frexp(top)[1]
        self._ux = [x * self._unit for x in self._fx]
        self._uy = [y * self._unit for y in self._fy]
        self.delta = float(delta)
        self._x, self._y = (float(c) for c in frame.from_frame(*pos))
        self.pos = frame.to_frame(self._x, self._y)
        self._sensor = sensor  # a noisy sensor (distorder.world.sensors), or None: exact
        self._scores: dict[str, float] = {}  # the noisy sensor's last scores, by label
        self._win: MovingMedian | None = None

    def _frame(self) -> Homogeneous:
        return self._f.to_frame(self._x, self._y)

    def _end_run(self, reading: Reading, path: float, run_id: int) -> None:
        """A run ends where the robot stands (done, arrived, or stopped by an error):
        there it is, with ``reading``, and ``path`` is charged."""
        self.pos = self._frame()
        self.record.path_length += path
        self.record.add(Vertex(*self.pos, reading, None, None, run_id))

    def _reading(self, T: Sequence[int]) -> Reading:
        """The exact reading at the (float) position: float distances decide every pair
        whose gap exceeds their rounding error; near-ties are decided in integers.

        Distances are taken in units of the largest landmark coordinate (an exact power of
        two), so they overflow nowhere; the position and the landmarks are exact floats,
        so each difference, square and sum carries a relative error of at most ``2**-53``
        unless it falls below the normal range, where integers decide.

        With a noisy sensor, the reading is the sensor's: ordered by descending score,
        neighbours within its tolerance tied (its scores are kept for hysteresis)."""
        if self._sensor is not None:
            return self._noisy_reading(T)
        c = self._unit
        x, y, fx, fy = self._x * c, self._y * c, self._ux, self._uy
        d = [(x - fx[g]) * (x - fx[g]) + (y - fy[g]) * (y - fy[g]) for g in T]
        order = sorted(range(len(T)), key=d.__getitem__)
        for p in range(len(T) - 1):
            a, b = d[order[p]], d[order[p + 1]]
            if not (b - a > 1e-14 * (a + b) and a > 1e-280 and b < 1e300):
                return self._reading_exact(T)  # a near-tie, an underflow or an overflow
        labels = self.labels
        return Reading._trusted(tuple(labels[T[j]] for j in order), frozenset())

    def _noisy_reading(self, T: Sequence[int], polls: int | None = None) -> Reading:
        sensor = self._sensor
        assert sensor is not None
        sc = sensor.scores(self._x, self._y, T, polls)
        win = self._win
        if polls is not None and win is not None:  # a standing reading restarts the window
            win.reset(len(T))
        if win is not None:
            sc = win.push(sc)
        order = sorted(range(len(T)), key=lambda j: -sc[j])
        labels = self.labels
        out = tuple(labels[T[j]] for j in order)
        tie = sensor.tie
        ties = (
            frozenset(p + 1 for p in range(len(T) - 1) if sc[order[p]] - sc[order[p + 1]] <= tie)
            if tie > 0
            else frozenset()
        )
        self._scores = {labels[T[j]]: float(sc[j]) for j in range(len(T))}
        return Reading._trusted(out, ties)

    def _switched(self, a: str, b: str) -> bool:
        """Hysteresis: a switch of ``a`` and ``b`` counts only past the sensor's margin."""
        if self._sensor is None:
            return True
        return abs(self._scores[a] - self._scores[b]) >= self._sensor.margin

    def _spread(self, labels: Sequence[str]) -> float:
        """The spread of the (filtered) scores of ``labels`` at the last reading."""
        v = [self._scores[lab] for lab in labels]
        return max(v) - min(v)

    def _reading_exact(self, T: Sequence[int]) -> Reading:
        order, ties = self._f.order_at(*self._frame(), T)
        labels = self.labels
        return Reading._trusted(tuple(labels[T[j]] for j in order), frozenset(ties))

    def _escapes(self, T: Sequence[int], reading: Reading, ux: float, uy: float) -> bool:
        """True when, moving on along ``(ux, uy)``, the reading can never change again.

        Along ``p + s u`` the gap ``|q - b|^2 - |q - a|^2`` of landmarks ``a`` before ``b``
        changes at the rate ``2 u . (a - b)``; the first change of a sorted order is a swap
        of neighbours, so none comes iff no neighbouring gap shrinks. Decided exactly.
        """
        index = self._index
        fx, fy = Fraction(ux), Fraction(uy)
        order = reading.order
        for a, b in zip(order, order[1:], strict=False):
            ia, ib = index[a], index[b]
            if fx * (self._ix[ia] - self._ix[ib]) + fy * (self._iy[ia] - self._iy[ib]) < 0:
                return False
        return True

    def sense(self, track: Sequence[int] | None = None) -> Reading:
        T = list(range(len(self.labels))) if track is None else sorted(track)
        self._win = None
        return self._reading(T)

    def glance(self, policy: Policy, track: Sequence[int] | None) -> Reading:
        """The reading at the first poll of ``policy``'s motion, one step from where the
        robot stands, which goes back there (a path of two steps, no trajectory point): the
        polling robot's :meth:`~distorder.robot.Robot.glance`. The policy is asked at the
        reading where the robot stands, ties broken by label as at the first poll of a run,
        and its primitive is stepped along, with no slide (Proposition 1 is the exact
        engine's); with a noisy sensor the reading is a fresh poll there. Counted as a
        glance; a TOWARD that arrives within the step reads at its landmark."""
        T = list(range(len(self.labels))) if track is None else sorted(set(track))
        self.counters.glances += 1
        self._win = None  # (a fresh poll, as sense takes)
        reading = self._reading(T)
        strict = reading if reading.is_strict else Reading._trusted(reading.order, frozenset())
        prim = policy(strict)
        g = target_index(self._index, prim)
        if track is not None and g not in T:
            raise untracked_target(prim)
        dx, dy = self._fx[g] - self._x, self._fy[g] - self._y
        dist = math.hypot(dx, dy)
        if prim.kind == "toward" and dist == 0.0:
            return reading
        if prim.kind == "away" and dist == 0.0:
            raise MotionError(f"AWAY({prim.label}) is undefined at {prim.label}")
        step = min(self.delta, dist) if prim.kind == "toward" else self.delta
        sign = 1.0 if prim.kind == "toward" else -1.0
        x0, y0 = self._x, self._y
        self._x, self._y = x0 + sign * step * dx / dist, y0 + sign * step * dy / dist
        try:
            reading = self._reading(T)
        finally:
            self._x, self._y = x0, y0
        self.record.path_length += 2 * step
        return reading

    def run(self, policy: Policy, stop: Stop, track: Sequence[int] | None) -> Reading:
        T = list(range(len(self.labels))) if track is None else sorted(set(track))
        tracked = set(T)  # what the policy may move by (the watched ones are not tracked)
        joins = stop if isinstance(stop, Joins) else None
        if joins is not None:  # watched landmarks are tracked here (the policy sees them)
            joins.joined = None
            T = sorted(set(T) | {self._index[x] for x in joins.labels})
        rec = self.record
        cnt = self.counters
        run_id = cnt.runs
        cnt.runs += 1
        max_path = self.budget.max_path if self.budget.max_path is not None else math.inf
        delta = self.delta
        # the orders seen near a vertex: over the filter's lag too, if readings are filtered
        lag = 0 if self._sensor is None else self._sensor.width - 1
        history: deque[tuple[str, ...]] = deque(maxlen=self.WINDOW + lag)
        eq_labels = stop.labels if isinstance(stop, Equidistant) else None
        if self._sensor is not None:  # the moving window starts afresh with every run
            self._win = MovingMedian(self._sensor.width, len(T))
        reading = self._reading(T)
        initial_pair = None
        if eq_labels is not None and len(eq_labels) == 2:
            initial_pair = reading.closer(*eq_labels)
        last: Reading | None = None
        last_prim: Primitive | None = None
        events = 0
        path = 0.0
        quiet_polls = 0  # polls since the reading last changed
        rejected = 0  # stops the window saw that a standing reading did not confirm
        prev = (0.0, 0.0)  # the heading of the last step
        trail: deque[tuple[float, float]] | None = deque(maxlen=self.REST) if stop.rest else None
        side: dict[str, bool] | None = None  # a Joins stop: watched farther than its a?
        # the stop's refinement (ideal sensor): levels done, and whether the constant
        # primitive is reversed (a pass back across the midpoint of a two-label stop)
        levels = self.LEVELS if self._sensor is None else 0
        pair_levels = self.PAIR_LEVELS if self._sensor is None else 0
        level, reverse = 0, False
        anchor: tuple[float, float, float] | None = None  # where (and at what path) a
        # vertex stop last chattered
        constant = isinstance(policy, Constant)
        try:
            while True:
                changed = reading != last
                quiet_polls = 0 if changed else quiet_polls + 1
                if changed and last is not None:
                    events += 1
                    cnt.sensor_events += 1
                    if events > self.budget.events(len(T)):
                        raise BudgetError(EVENT_BUDGET)
                if joins is not None:  # a watched one has crossed a (or is tied with it)
                    if side is None:
                        side = {x: reading.closer(joins.a, x) for x in joins.labels}
                    flipped = [x for x in joins.labels if reading.closer(joins.a, x) != side[x]]
                    tied = [x for x in joins.labels if reading.equidistant(x, joins.a)]
                    if tied or flipped:
                        joins.joined = (tied or flipped)[0]
                    done = bool(tied or flipped)
                elif eq_labels is None:
                    done = stop(reading)
                elif reading.equidistant(*eq_labels):
                    done = True
                elif len(eq_labels) == 2:
                    done = reading.closer(*eq_labels) != initial_pair and self._switched(*eq_labels)
                elif self._sensor is not None and self._sensor.vertex > 0:
                    done = self._spread(eq_labels) <= self._sensor.vertex
                    if done:  # confirmed standing, on CONFIRM times the polls, without lag
                        reading = self._noisy_reading(T, CONFIRM * self._sensor.polls)
                        cnt.sensor_events += 1
                        done = self._spread(eq_labels) <= self._sensor.standing_vertex
                        rejected += not done
                else:
                    history.append(tuple(lab for lab in reading.order if lab in eq_labels))
                    done = _near_vertex(set(history))
                fine = delta / self.REFINE**level  # the step at this level of refinement
                if trail is not None and not done:  # at rest: it has not moved on for REST polls
                    trail.append((self._x, self._y))
                    x0, y0 = trail[0]
                    moved = math.hypot(self._x - x0, self._y - y0)
                    done = len(trail) == self.REST and moved <= 2 * fine
                    if done and level < levels:  # at rest within a step: finer steps on
                        level, done = level + 1, False
                        trail.clear()
                elif done and eq_labels is not None and not reading.equidistant(*eq_labels):
                    if len(eq_labels) > 2 and level < levels:
                        level, done = level + 1, False  # it chatters near the vertex: finer
                        history.clear()
                        anchor = (self._x, self._y, path)
                    elif len(eq_labels) == 2 and constant and level < pair_levels:
                        # within a step past the midpoint: back across it at a finer step,
                        # and again (an even number of passes ends past it, as one asked)
                        level, done, reverse = level + 1, False, not reverse
                        initial_pair = reading.closer(*eq_labels)
                elif anchor is not None and not done:
                    # finer steps may slide off along a bisector the vertex does not draw
                    # back (Algorithm 3 past an obtuse triangle's vertex), or zig-zag
                    # between nearly opposite headings: ESCAPE coarser steps from where it
                    # chattered, or DETOUR of path since, it stops there
                    coarse = delta / self.REFINE ** (level - 1)
                    away = math.hypot(self._x - anchor[0], self._y - anchor[1])
                    done = away > self.ESCAPE * coarse or path - anchor[2] > self.DETOUR * coarse
                if done:
                    self._end_run(reading, path, run_id)
                    return reading
                strict = (
                    reading if reading.is_strict else Reading._trusted(reading.order, frozenset())
                )
                prim = policy(strict)
                if reverse:  # back along the same line (a constant policy, above)
                    prim = Primitive("away" if prim.kind == "toward" else "toward", prim.label)
                g = target_index(self._index, prim)
                if g not in tracked:
                    raise untracked_target(prim)
                dx, dy = self._fx[g] - self._x, self._fy[g] - self._y
                dist = math.hypot(dx, dy)
                if not math.isfinite(dist):
                    raise MotionError(
                        f"the polling engine cannot move {prim}: the distance overflows floats; "
                        "use the exact engine"
                    )
                if prim != last_prim:
                    cnt.primitives += 1
                if changed or prim != last_prim:
                    rec.add(Vertex(*self._frame(), reading, prim, strict, run_id))
                turned = last_prim is not None and prim != last_prim
                last, last_prim = reading, prim
                # the step of this level of refinement (the level just raised, if it was);
                # near a noisy stop, the robot slows down: more polls, finer steps
                step = delta / self.REFINE**level
                near = None if self._sensor is None else self._sensor.slow_within
                slow = eq_labels is not None and near is not None and self._spread(eq_labels) < near
                if slow:
                    step = delta / FINE
                if prim.kind == "toward":
                    if reverse and dist <= step:  # a pass back toward the midpoint, which
                        step = dist / 2  # lies before the landmark: not arriving at it
                    if dist <= step:  # arrives within this step
                        path += dist
                        self._x, self._y = self._fx[g], self._fy[g]
                        reading = self._reading(T)
                        self._end_run(reading, path, run_id)
                        return reading
                    ux, uy = dx / dist, dy / dist
                elif prim.kind == "away":
                    if dist == 0.0:
                        raise MotionError(f"AWAY({prim.label}) is undefined at {prim.label}")
                    ux, uy = -dx / dist, -dy / dist
                    if self._sensor is not None:  # noisy readings never go quiet: ask the truth
                        escaping = False
                        if round(path / delta) % 64 == 63:  # the truth never changes again,
                            # and the policy chose this AWAY on the true order itself (asked
                            # nothing of the truth: the strategy would see a noise-free
                            # reading; where the orders differ, it is asked again later)
                            true = self._reading_exact(T)
                            escaping = true.order == strict.order and not true.ties
                            escaping = escaping and self._escapes(T, true, ux, uy)
                    else:
                        escaping = bool(quiet_polls) and quiet_polls % 64 == 0
                        escaping = escaping and self._escapes(T, reading, ux, uy)
                    if escaping:
                        raise EscapeError(
                            f"{prim} meets no further bisector: the robot would move away forever"
                        )
                else:
                    raise MotionError(f"unknown primitive kind {prim.kind!r}")
                heading = (ux, uy)
                if turned and self._sensor is not None:  # it turned: slide on (Proposition 1)
                    sx, sy = ux + prev[0], uy + prev[1]
                    norm = math.hypot(sx, sy)
                    if norm > 1e-9:
                        ux, uy = sx / norm, sy / norm
                prev = heading
                x, y = self._x + step * ux, self._y + step * uy
                if x == self._x and y == self._y:
                    raise MotionError(
                        "the polling step delta does not move the robot where it stands, so "
                        "far from the origin that floats step more coarsely: a larger delta or "
                        "the exact engine"
                    )
                if path + step > max_path:  # it stops where it polled last, with that reading
                    raise BudgetError(PATH_BUDGET)
                self._x, self._y = x, y
                path += step
                if slow and rejected >= self.REJECTED and self._sensor is not None:  # stop and go
                    reading = self._noisy_reading(T, self._sensor.polls)
                else:
                    reading = self._reading(T)
        except BaseException:
            # an error (a budget, an escape, a stop or a policy that raised) leaves the robot
            # where it is, the path up to there charged (ExactEngine._stopped_by_error)
            self._end_run(reading, path, run_id)
            raise
