"""Fact 15 (ours): a landmark seen from the center of a triangle with ``C`` farther than
``A`` and ``B``, the angle at ``C`` obtuse, lies across ``AB``; the robot reads what a
landmark sees by a glance toward it (Navigator.seen_from), and crosses such an edge
outward from the center (Navigator.past_center, the walk). Each checked
against exact rational geometry (orientations, circumcenters, distances in fractions), not
the code under test."""

from __future__ import annotations

import math
import random
from fractions import Fraction

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from distorder.robot.strategies.navigate import Navigator
from distorder.robot.strategies.walk import SIGHT_RATE, SIGHT_TRIAL, WalkState, descend
from distorder.world import World
from distorder.world.landmarks import Landmarks, generate
from distorder.world.verify import true_triangles

from .conftest import grid, landmark_sets, mirrored_sets
from .test_slides import (
    SMALL_SETS,
    Point,
    _center,
    _Checked,
    _dist2,
    _orient,
    _points,
    _triples,
    walked,
)

small = st.integers(min_value=-50, max_value=50).map(Fraction)
point = st.tuples(small, small)


def _obtuse_at(P: dict[str, Point], A: str, B: str, C: str) -> int:
    """The sign of the dot product of ``A - C`` and ``B - C``: -1 obtuse, 0 right, 1 acute."""
    a, b, c = P[A], P[B], P[C]
    d = (a[0] - c[0]) * (b[0] - c[0]) + (a[1] - c[1]) * (b[1] - c[1])
    return (d > 0) - (d < 0)


@settings(max_examples=300, deadline=None)
@given(point, point, point, point)
def test_fact15_seen_past_an_obtuse_vertex_is_across_the_edge(a, b, c, e):
    # the lemma alone, in exact arithmetic. C is made obtuse by inversion in the circle on
    # diameter AB (inside it the angle at C is obtuse), X is drawn near the ray from the
    # center O away from C; where X sees C farther than A and B, X is strictly on the
    # other side of line AB (wherever it is)
    assume(a != b and _orient(a, b, c) != 0)
    m = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
    r2, cm = _dist2(a, m), _dist2(c, m)
    if cm >= r2:  # invert: |c' - m|^2 = r2^2 / (4 cm) < r2
        k = r2 / (2 * cm)
        c = (m[0] + k * (c[0] - m[0]), m[1] + k * (c[1] - m[1]))
    P = {"A": a, "B": b, "C": c}
    assert _obtuse_at(P, "A", "B", "C") < 0
    o = _center(a, b, c)
    x = (o[0] + (o[0] - c[0]) + e[0] / 10, o[1] + (o[1] - c[1]) + e[1] / 10)
    assume(_dist2(x, c) > _dist2(x, a) and _dist2(x, c) > _dist2(x, b))
    assert _orient(a, b, x) * _orient(a, b, c) < 0


def test_fact15_needs_the_obtuse_angle():
    # with the angle at C acute, a landmark outside circle(ABC), on C's side of AB, may see
    # C farther than A and B: why past_center first tells the angle
    a, b, c, x = (0, 0), (6, 0), (-1, 1), (8, 1)
    P = {"A": a, "B": b, "C": c}
    assert _obtuse_at(P, "A", "B", "C") > 0  # acute
    o = _center(*(tuple(map(Fraction, p)) for p in (a, b, c)))
    assert _dist2(x, o) > _dist2(a, o)  # outside the circle
    assert _dist2(x, c) > _dist2(x, a) and _dist2(x, c) > _dist2(x, b)
    assert _orient(a, b, x) * _orient(a, b, c) > 0  # the same side as C


@settings(max_examples=80, deadline=None)
@given(SMALL_SETS.filter(lambda L: len(L) >= 4), st.data())
def test_seen_from_gives_the_order_seen_from_the_landmark_without_moving(L, data):
    # from the center of any triple (Delaunay or not), toward any other landmark: the three
    # in the order of their exact distances from it, by a glance: the robot stays at the
    # exact center, with no path, no sensor event and no navigation
    P = _points(L)
    abc = data.draw(st.permutations(data.draw(st.sampled_from(_triples(L)))))
    others = [x for x in L.labels if x not in abc]
    X = data.draw(st.sampled_from(others))
    world = World(L)
    center = _center(*(P[v] for v in abc))
    robot = world.robot(start=center, keep_trajectory=False)
    r = Navigator(robot, farthest_start=True).seen_from(X, tuple(abc))
    assert r is not None
    seen = r.in_order(list(abc))
    d = [_dist2(P[X], P[v]) for v in seen]
    assert d == sorted(d) and len(set(d)) == 3  # strict: X equidistant from two is excluded
    assert world.position(robot) == center and world.path_length(robot) == 0
    assert robot.counters.navigations == 0 and robot.counters.sensor_events == 0


def test_seen_from_needs_the_center_and_exact_readings():
    L = Landmarks.from_points([(0, 0), (6, 0), (1, 4), (9, 9)])
    world = World(L)
    nav = Navigator(world.robot(start=(1, 1)), farthest_start=True)
    assert nav.seen_from("l4", ("l1", "l2", "l3")) is None
    assert nav.robot.counters.primitives + nav.robot.counters.slides == 0  # it did not move
    nav = Navigator(world.robot(start=(3, Fraction(11, 8))))  # at the center, no resting
    assert nav.seen_from("l4", ("l1", "l2", "l3")) is None


def _on_segment(x: Point, p: Point, q: Point) -> bool:
    """Whether ``x`` lies on the segment from ``p`` to ``q`` (ends included)."""
    d = (q[0] - p[0], q[1] - p[1])
    along = (x[0] - p[0]) * d[0] + (x[1] - p[1]) * d[1]
    off = (x[0] - p[0]) * d[1] - (x[1] - p[1]) * d[0]
    return off == 0 and 0 <= along <= d[0] ** 2 + d[1] ** 2


@settings(max_examples=80, deadline=None)
@given(
    st.one_of(
        landmark_sets(min_n=4, max_n=14),
        landmark_sets(min_n=4, max_n=14, values=grid),
        mirrored_sets().filter(lambda L: len(L) >= 4),
    ),
    st.data(),
)
def test_past_center_crosses_only_past_an_obtuse_angle_and_only_across(L, data):
    # from the center O of a Delaunay triangle ABC: with the angle at C acute or right, False
    # with the robot still at O; obtuse, either a circle through A, B and a landmark across AB,
    # holding only landmarks across it, whose descent is the true neighbour (robot at its exact
    # center), or None at O, when none of the candidates sighted sees C farther than A and B
    P = _points(L)
    truth = set(true_triangles(L))
    A, B, C = data.draw(st.permutations(data.draw(st.sampled_from(sorted(truth)))))
    world = World(L)
    o = _center(P[A], P[B], P[C])
    robot = world.robot(start=o, keep_trajectory=False)
    nav = Navigator(robot, farthest_start=True)
    at_c = nav.circumcenter(A, B, C)  # remembered where the robot stands: no motion
    others = [x for x in L.labels if x not in (A, B, C)]
    cands = data.draw(st.permutations(others))
    tries = data.draw(st.integers(1, len(others)))
    got = nav.past_center(A, B, C, lambda: others, cands, tries)
    here = world.position(robot)
    side_c = _orient(P[A], P[B], P[C]) > 0
    kind = _obtuse_at(P, A, B, C)
    if got is False:
        assert kind >= 0 and here == o and world.path_length(robot) == 0
    elif got is None:
        assert kind < 0 and here == o and world.path_length(robot) == 0
        for x in cands[:tries]:  # no sighted landmark sees C farther than A and B
            assert not (_dist2(P[x], P[C]) > max(_dist2(P[x], P[A]), _dist2(P[x], P[B])))
    else:
        assert kind < 0
        (W,) = set(got) - {A, B}
        assert (_orient(P[A], P[B], P[W]) > 0) != side_c
        assert here == _center(P[A], P[B], P[W])
        r2 = _dist2(here, P[A])
        for x in others:  # inside that circle: only landmarks across AB
            if _dist2(here, P[x]) < r2:
                assert (_orient(P[A], P[B], P[x]) > 0) != side_c
        t = descend(nav, A, B, W, at_c)
        assert t in truth and set(t) >= {A, B} and C not in t


def test_past_center_tells_the_obtuse_angle_where_the_robot_stands():
    # found by a review when the angle was told by a slide to its first event: l4 sees l1 l2
    # at a right angle, so on the slide from O toward the midpoint M of l1 l2 its tie with
    # them came at M itself, where the slide back had no direction. A glance tells the angle
    # at O: l4 does not see l3 farther than l1 and l2, and the robot has not moved
    L = Landmarks.from_points([(-30, 0), (30, 0), (5, 15), (18, 24)])
    world = World(L)
    o = (Fraction(0), Fraction(-65, 3))
    nav = Navigator(world.robot(start=o, keep_trajectory=False), farthest_start=True)
    nav.circumcenter("l1", "l2", "l3")
    assert nav.past_center("l1", "l2", "l3", lambda: ["l4"], ["l4"], 1) is None
    assert world.position(nav.robot) == o and world.path_length(nav.robot) == 0


def test_past_center_needs_the_center_and_exact_readings():
    L = Landmarks.from_points([(0, 0), (10, 0), (4, 1), (6, -9), (21, 5), (-3, 8)])
    world = World(L)
    nav = Navigator(world.robot(start=(1, 1)), farthest_start=True)
    assert nav.past_center("l1", "l2", "l3", lambda: ["l4"], ["l4"], 1) is None
    assert nav.robot.counters.primitives + nav.robot.counters.slides == 0  # it did not move
    o = _center(*(_points(L)[v] for v in ("l1", "l2", "l3")))
    nav = Navigator(world.robot(start=o))  # at the center, no resting
    assert nav.past_center("l1", "l2", "l3", lambda: ["l4"], ["l4"], 1) is None


class _Sighted(_Checked):
    """A navigator that checks every crossing of :meth:`Navigator.past_center` (and every
    verdict of :meth:`Navigator.cross`) as it is made."""

    crossed = 0

    def past_center(self, A, B, C, beyond, candidates, tries):  # type: ignore[no-untyped-def]
        got = super().past_center(A, B, C, beyond, candidates, tries)
        if isinstance(got, tuple):
            self.crossed += 1
            P = self.P
            (W,) = set(got) - {A, B}
            assert _obtuse_at(P, A, B, C) < 0
            assert (_orient(P[A], P[B], P[W]) > 0) != (_orient(P[A], P[B], P[C]) > 0)
            assert self.world.position(self.robot) == _center(P[A], P[B], P[W])
        return got


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_walk_crosses_past_obtuse_centers(seed):
    # the walk crosses edges past the center of their triangle (each crossing checked) and
    # is exact: in convex position, and on a uniform set too, never in convex mode for good
    # (sightings are glances, which cost no path, so they are tried wherever the robot
    # stands at the center)
    nav, plan = walked(_Sighted, generate(80, seed=seed, layout="convex"))
    assert isinstance(nav, _Sighted) and nav.crossed > 5 and plan.convex
    nav, plan = walked(_Sighted, generate(80, seed=seed))
    assert isinstance(nav, _Sighted) and nav.crossed > 0 and not plan.convex


def test_sightings_stop_where_they_do_not_pay():
    plan = WalkState(slides=True)
    assert plan.sightings_pay()  # nothing tried yet
    plan.sight_calls, plan.sight_hits = SIGHT_TRIAL - 1, 0
    assert plan.sightings_pay()  # still on trial
    plan.sight_calls = SIGHT_TRIAL
    assert not plan.sightings_pay()
    plan.sight_hits = math.ceil(SIGHT_RATE * SIGHT_TRIAL)
    assert plan.sightings_pay()


def test_on_an_integer_parabola_no_landmark_is_seen_past_an_obtuse_vertex():
    # found by a review: on points (x, x^2) with integer x the walk saw none across in
    # thousands of sightings; it stops after its trial, and is exact
    rng = random.Random(4060)  # as the review drew them (seed 4, n = 60)
    k = rng.choice([1, 3, 10, 50])
    xs = rng.sample(range(-k * 60, k * 60 + 1), 60)
    L = Landmarks.from_points([(float(x), float(x * x)) for x in xs])
    _, plan = walked(_Sighted, L)
    assert plan.convex and plan.sight_calls == SIGHT_TRIAL and plan.sight_hits == 0
