"""The walk's motions that save path: the side test by a slide along an edge's bisector
(Navigator.cross), the circumcenter from where the robot stands (Lemma 3',
Navigator._from_here), the midpoint by a slide that comes to rest (Lemma 1'), the
crossing from the center (Fact 14, Navigator.from_center) and the short motion that tells
which end of two edges is nearer (Navigator.nearer_to, for walk.longer_first), each
checked against exact rational geometry (orientations, circumcenters and midpoints in
fractions), not the code under test."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from distorder import learn
from distorder.robot.strategies import walk as walk_module
from distorder.robot.strategies.navigate import Inside, Navigator
from distorder.robot.strategies.result import Triangle
from distorder.robot.strategies.walk import (
    WalkState,
    descend,
    first_triangle,
    longer_first,
    walk,
)
from distorder.world import World
from distorder.world.bounds import walk_lower_bound
from distorder.world.landmarks import Landmarks, generate
from distorder.world.verify import true_triangles

from .conftest import _small, general_position, grid, landmark_sets, mirrored_sets

Point = tuple[Fraction, Fraction]


def _points(L: Landmarks) -> dict[str, Point]:
    pts = zip(L.labels, L.points(), strict=True)
    return {lab: (Fraction(p[0]), Fraction(p[1])) for lab, p in pts}


def _orient(p: Point, q: Point, r: Point) -> Fraction:
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


def _center(a: Point, b: Point, c: Point) -> Point:
    d = 2 * _orient(a, b, c)
    sa, sb, sc = (p[0] ** 2 + p[1] ** 2 for p in (a, b, c))
    x = (sa * (b[1] - c[1]) + sb * (c[1] - a[1]) + sc * (a[1] - b[1])) / d
    y = (sa * (c[0] - b[0]) + sb * (a[0] - c[0]) + sc * (b[0] - a[0])) / d
    return x, y


class _Checked(Navigator):
    """A navigator that checks every verdict of :meth:`Navigator.cross` as it is given."""

    def __init__(self, world: World) -> None:
        super().__init__(world.robot(keep_trajectory=False), farthest_start=True)
        self.world = world
        self.P = _points(world.landmarks)
        self.verdicts = 0
        self.short = 0  # C's side told by a pair's tie, short of the center of ABC

    def cross(self, A, B, C, D, near, more=(), known=(), swaps=False):  # type: ignore[no-untyped-def]
        got = super().cross(A, B, C, D, near, more, known, swaps)
        if got is not None:
            _check_verdict(self.world, self.P, self.robot, (A, B, C, D), got)
            self.verdicts += 1
            if swaps and not got[0] and _short_of_center(self.world, self.P, self.robot, A, B, C):
                self.short += 1
        return got


def _check_verdict(world, P, robot, abcd, got) -> None:  # type: ignore[no-untyped-def]
    """A verdict of :meth:`Navigator.cross` against the exact orientations."""
    A, B, C, D = abcd
    side_c = _orient(P[A], P[B], P[C]) > 0
    far_side, what = got
    assert far_side == ((_orient(P[A], P[B], P[D]) > 0) != side_c), (A, B, C, D)
    if far_side:  # the robot stands at the center of a circle through A, B and X
        assert isinstance(what, tuple)
        (X,) = set(what) - {A, B}
        assert (_orient(P[A], P[B], P[X]) > 0) != side_c
        assert world.position(robot) == _center(P[A], P[B], P[X])
    elif isinstance(what, Inside):  # all inside the circle where it stopped: C's side,
        for x in [*what, *what.abc]:  # and so is the landmark that joined, if one did
            if x not in (A, B):
                assert (_orient(P[A], P[B], P[x]) > 0) == side_c, x


def _short_of_center(world, P, robot, A, B, C) -> bool:  # type: ignore[no-untyped-def]
    """Whether the robot stands on the bisector of ``AB`` strictly between the midpoint
    and the center of ``ABC`` (where step (5) of Navigator._cross stops a slide)."""
    o = _center(P[A], P[B], P[C])
    m = ((P[A][0] + P[B][0]) / 2, (P[A][1] + P[B][1]) / 2)
    x = world.position(robot)
    d = (o[0] - m[0], o[1] - m[1])
    along = (x[0] - m[0]) * d[0] + (x[1] - m[1]) * d[1]
    off = (x[0] - m[0]) * d[1] - (x[1] - m[1]) * d[0]
    return off == 0 and 0 < along < d[0] ** 2 + d[1] ** 2


def _checked_walk(L: Landmarks) -> tuple[set[Triangle], _Checked]:
    nav = _Checked(World(L))
    plan = WalkState(slides=True)
    return walk(nav, plan, plan.add(first_triangle(nav))), nav


@settings(max_examples=60, deadline=None)
@given(st.one_of(landmark_sets(min_n=4, max_n=16), landmark_sets(min_n=4, max_n=16, values=grid)))
def test_every_side_test_by_a_slide_matches_the_exact_orientation(L):
    # arbitrary sets and near-degenerate small-integer grids (general position only)
    triangles, _ = _checked_walk(L)
    assert triangles == set(true_triangles(L))


@settings(max_examples=60, deadline=None)
@given(landmark_sets(min_n=5, max_n=14), st.data())
def test_a_slide_may_track_any_landmarks(L, data):
    # proof (4) of Navigator._cross: whichever landmarks are tracked beside C and D, and
    # whatever true subset of C's side is named known, the verdict is the exact side; so
    # too where step (5), a pair's tie, may end the slide (swaps)
    P = _points(L)
    t = data.draw(st.sampled_from(sorted(true_triangles(L))))
    A, B, C = data.draw(st.permutations(t))
    others = [x for x in L.labels if x not in t]
    D = data.draw(st.sampled_from(others))
    more = data.draw(st.lists(st.sampled_from(others), max_size=6, unique=True))
    side_c = _orient(P[A], P[B], P[C]) > 0
    c_side = [x for x in others if (_orient(P[A], P[B], P[x]) > 0) == side_c]
    known = data.draw(st.lists(st.sampled_from(c_side), unique=True)) if c_side else []
    world = World(L)
    nav = Navigator(world.robot(keep_trajectory=False))
    nav.midpoint(A, B)
    near = nav.circumcenter(A, B, C)
    swaps = data.draw(st.booleans())
    got = nav.cross(A, B, C, D, near, [x for x in more if x != D], set(known), swaps)
    if got is not None:  # None: the premise of Fact 13 fails (decided another way)
        _check_verdict(world, P, nav.robot, (A, B, C, D), got)
        assert (D in nav.same_side(A, B, C)) == (not got[0])


def test_pairs_ties_end_the_hull_tests_near_the_hull_in_convex_position():
    L = generate(80, seed=1, layout="convex")
    nav = _Checked(World(L))
    plan = WalkState(slides=True)
    assert walk(nav, plan, plan.add(first_triangle(nav))) == set(true_triangles(L))
    assert nav.short > 10  # Fact 10's tests, told short of the triangle's center


# a fuzz run's mirrored integer parabola: points of y = x^2, nearly collinear along the hull,
# with right angles (on y = x^2 the angle at (c, c^2) over (1 - c, .) and (-1 - c, .) is right)
MIRRORED_PARABOLA = [
    (-103, 10609), (-87, 7569), (-85, 7225), (-83, 6889), (-82, 6724), (-53, 2809),
    (-52, 2704), (-49, 2401), (-29, 841), (-26, 676), (-20, 400), (20, 400), (29, 841),
    (37, 1369), (49, 2401), (53, 2809), (62, 3844), (82, 6724), (85, 7225), (86, 7396),
    (87, 7569), (101, 10201), (103, 10609),
]  # fmt: skip


def test_right_angles_along_the_hull_are_told_by_slides(monkeypatch):
    # (3c) of Navigator._cross in a walk: on a mirrored integer parabola, whose hull has
    # right angles at the vertex across a short edge, the side tests across those edges are
    # slides from the midpoint (each verdict checked), where before they were navigations to
    # circle(ABD), far out for three nearly collinear hull vertices
    L = Landmarks.from_points(MIRRORED_PARABOLA)
    cross = Navigator._cross

    def no_right_angle(self, abcd, near, more, known, swaps=False):  # type: ignore[no-untyped-def]
        m = self.midpoint_reading(abcd[0], abcd[1])
        if m is not None and m.equidistant(abcd[0], abcd[2]):
            return None  # (the premise as it was: a right angle at C excluded)
        return cross(self, abcd, near, more, known, swaps)

    nav, _ = walked(_Checked, L)
    path = nav.world.path_length(nav.robot)
    monkeypatch.setattr(Navigator, "_cross", no_right_angle)
    nav, _ = walked(_Checked, L)
    assert 10 * path < nav.world.path_length(nav.robot)


# another fuzz run's mirrored integer parabola, where the walk probes deferred edges with
# landmarks no known triangle holds yet
PROBED_PARABOLA = [
    (16, 256), (-16, 256), (-20, 400), (30, 900), (-30, 900), (31, 961), (33, 1089),
    (-33, 1089), (38, 1444), (40, 1600), (-40, 1600), (48, 2304), (55, 3025), (-55, 3025),
    (75, 5625), (81, 6561), (-81, 6561), (-83, 6889), (86, 7396), (-86, 7396), (102, 10404),
    (103, 10609), (-103, 10609),
]  # fmt: skip


def test_a_probe_tests_its_side_by_a_slide_near_the_edge(monkeypatch):
    # walk.probe_side: the side test of a missing landmark M across a deferred edge AB is
    # the slide of Fact 13 from the midpoint of AB (each verdict checked), not a navigation
    # to circle(ABM), whose center is far out when M is nearly collinear with A and B
    L = Landmarks.from_points(PROBED_PARABOLA)
    probe_side = walk_module.probe_side
    probes: list[str] = []

    def by_navigation(nav, plan, A, B, C, M):  # type: ignore[no-untyped-def]
        probes.append(M)
        plan.slides = False  # (Fact 3 at the center of circle(ABM), as before)
        try:
            return probe_side(nav, plan, A, B, C, M)
        finally:
            plan.slides = True

    nav, _ = walked(_Checked, L)
    path = nav.world.path_length(nav.robot)
    monkeypatch.setattr(walk_module, "probe_side", by_navigation)
    nav, _ = walked(_Checked, L)
    assert probes and 5 * path < nav.world.path_length(nav.robot)


def test_slides_decide_sides_on_larger_sets():
    for layout, n in (("uniform", 150), ("clustered", 150)):
        L = generate(n, seed=3, layout=layout)
        triangles, nav = _checked_walk(L)
        assert triangles == set(true_triangles(L))
        assert nav.verdicts > n  # most crossings are side tests by a slide


def _dist2(p: Point, q: Point) -> Fraction:
    return (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2


def _mid(p: Point, q: Point) -> Point:
    return (p[0] + q[0]) / 2, (p[1] + q[1]) / 2


def _obtuse_at(P: dict[str, Point], x: str, y: str, z: str) -> bool:
    """Whether the angle at ``y`` of ``xyz`` is obtuse: a negative dot product."""
    (ax, ay), (bx, by), (cx, cy) = P[x], P[y], P[z]
    return (ax - bx) * (cx - bx) + (ay - by) * (cy - by) < 0


def _start_off_landmarks(P: dict[str, Point], start: tuple[float, float]) -> tuple[float, float]:
    if any(start == (float(p[0]), float(p[1])) for p in P.values()):
        return start[0] + 0.5, start[1]
    return start


@settings(max_examples=100, deadline=None)
@given(landmark_sets(min_n=3, max_n=3, values=grid), st.tuples(grid, grid))
def test_algorithm3_from_anywhere_ends_at_the_smallest_enclosing_circle(L, start):
    # Lemma 3': TOWARD(LAST) until the three are tied or the robot rests ends exactly at the
    # circumcenter, or at rest exactly at the midpoint of the side opposite an obtuse angle
    # (the centre of the smallest disk holding the three), after at most one straight
    # segment and one slide; then Algorithm 4 reaches the circumcenter
    from distorder.robot import TOWARD, Equidistant

    world = World(L)
    P = _points(L)
    abc = L.labels
    robot = world.robot(start=_start_off_landmarks(P, start), keep_trajectory=False)
    r = robot.run(lambda r: TOWARD(r.last_of(abc)), Equidistant(*abc, rest=True), track=abc)
    center = _center(*(P[x] for x in abc))
    where = world.position(robot)
    if r.equidistant(*abc):
        assert where == center
    else:
        y = r.first
        x, z = (v for v in abc if v != y)
        assert where == _mid(P[x], P[z]) and _obtuse_at(P, x, y, z)
    assert robot.counters.primitives <= 1 and robot.counters.slides <= 1
    nav = Navigator(world.robot(start=_start_off_landmarks(P, start)), farthest_start=True)
    nav.circumcenter(*abc)
    assert world.position(nav.robot) == center


@settings(max_examples=100, deadline=None)
@given(landmark_sets(min_n=2, max_n=5, values=grid), st.tuples(grid, grid), st.data())
def test_lemma1_prime_rests_at_the_midpoint_within_the_farther_ones_distance(L, start, data):
    # from anywhere (a landmark too), the slide to rest ends exactly at the midpoint of XZ,
    # and its path is at most the distance to the farther of X and Z
    P = _points(L)
    X, Z = data.draw(st.permutations(L.labels))[:2]
    world = World(L)
    robot = world.robot(start=start, keep_trajectory=False)
    nav = Navigator(robot, farthest_start=True)
    p = world.position(robot)
    nav._goto_midpoint(X, Z, (X, Z))
    assert world.position(robot) == _mid(P[X], P[Z])
    far = max(_dist2(p, P[X]), _dist2(p, P[Z]))
    assert world.path_length(robot) <= float(far) ** 0.5 * (1 + 1e-9) + 1e-9


@settings(max_examples=60, deadline=None)
@given(landmark_sets(min_n=4, max_n=14), st.data())
def test_the_crossing_from_the_center_ends_at_the_neighbour_or_the_midpoint(L, data):
    # Fact 14: from the center of a Delaunay triangle ABC, tracking any landmarks, the
    # slide toward the midpoint of AB ends at the center of the Delaunay triangle across
    # AB (after the slides back), or the robot stands at the midpoint of AB; never wrong
    P = _points(L)
    truth = set(true_triangles(L))
    t = data.draw(st.sampled_from(sorted(truth)))
    A, B, C = data.draw(st.permutations(t))
    others = [x for x in L.labels if x not in t]
    watch = data.draw(st.lists(st.sampled_from(others), max_size=8, unique=True))
    world = World(L)
    robot = world.robot(start=_center(P[A], P[B], P[C]), keep_trajectory=False)
    nav = Navigator(robot, farthest_start=True)
    near = nav.sense()
    got = nav.from_center(A, B, C, near, watch)
    if got is None:
        assert world.position(robot) == _mid(P[A], P[B])
        assert nav.midpoint_reading(A, B) is not None
    else:
        (X,) = set(got) - {A, B}
        assert (_orient(P[A], P[B], P[X]) > 0) != (_orient(P[A], P[B], P[C]) > 0)
        assert world.position(robot) == _center(P[A], P[B], P[X])
        if not nav.circle(*got):  # an empty circle: the neighbour across AB
            assert got in truth


def test_the_crossing_from_the_center_needs_the_center_and_exact_readings():
    L = Landmarks.from_points([(0, 0), (6, 0), (2, 5), (2, -4)])
    world = World(L)
    robot = world.robot(start=(1, 1))
    nav = Navigator(robot, farthest_start=True)
    assert nav.from_center("l1", "l2", "l3", nav.sense(), ["l4"]) is None
    assert robot.counters.primitives + robot.counters.slides == 0  # it did not move


@settings(max_examples=25, deadline=None)
@given(
    st.one_of(landmark_sets(min_n=3, max_n=14), landmark_sets(min_n=3, max_n=14, values=grid)),
    st.tuples(st.floats(-120, 120), st.floats(-120, 120)),
)
def test_the_walks_path_is_at_least_its_bound_from_any_start(L, start):
    res = learn(L, "walk", start=start)
    assert res.triangles == true_triangles(L)
    assert res.path_length >= walk_lower_bound(L, start) * (1 - 1e-9)


@pytest.mark.slow
def test_navigations_per_triangle_stay_under_the_target():
    # issue 13: at most 2.2 per Delaunay triangle on uniform sets (a failed side test by a
    # slide reaches no new circumcenter: it is no navigation)
    for seed in (1, 2):
        L = generate(300, seed=seed)
        res = learn(L, "walk")
        assert res.triangles == true_triangles(L)
        assert res.counters["navigations"] / len(res.triangles) <= 2.2


def test_a_pair_mirrored_across_the_bisector_is_tracked_once():
    # l4 (-1, 1) and l5 (-1, 6) are mirror images across the bisector of l1 l2 (y = 3.5 in
    # both sets): tied all along it, and they join a circle through l1, l2 together;
    # tracking both would leave no defined slide (found by hypothesis)
    for y1, y2 in ((-6, 13), (-3, 10)):
        L = Landmarks.from_points([(0, y1), (0, y2), (1, 0), (-1, 1), (-1, 6)])
        for objective in ("path", "navigations"):
            res = learn(L, "walk", objective=objective, start=L.labels[-1])
            assert res.triangles == true_triangles(L)


def test_a_tracked_landmark_inside_where_the_slide_starts_is_not_taken_for_a_join():
    # A, B = (-10, 0), (10, 0); C = (1, 2), obtuse, circle(ABC) centred at (0, -23.75); Y =
    # (7, 5) inside the circle on diameter AB, on C's side; D = (30, -5) on the far side.
    # The slide starts at (0, -1.107...), where Y and C are inside; going away from M, Y
    # leaves (at y = -2.6) long before C does (y = -23.75): Y leaving must not read as a join
    L = Landmarks.from_points([(-10, 0), (10, 0), (1, 2), (7, 5), (30, -5)])
    A, B, C, Y, D = L.labels
    world = World(L)
    nav = Navigator(world.robot(keep_trajectory=False))
    nav.midpoint(A, B)
    got = nav.cross(A, B, C, D, nav.circumcenter(A, B, C), [Y])
    assert got is not None
    _check_verdict(world, _points(L), nav.robot, (A, B, C, D), got)
    assert got[0]  # D is on the far side


@settings(max_examples=60, deadline=None)
@given(landmark_sets(min_n=4, max_n=14), st.data())
def test_the_first_circle_on_a_side_of_an_empty_diametral_circle(L, data):
    # open_side: from the midpoint of AB whose circle on diameter AB is empty (a Gabriel
    # edge, as Fact 1's nearest pair is), the robot ends at the center of a circle through
    # A, B and a landmark on D's side, holding only landmarks of D's side: if it is empty,
    # it is the Delaunay triangle on AB on that side
    P = _points(L)
    labels = list(L.labels)
    gabriel = [
        (a, b)
        for i, a in enumerate(labels)
        for b in labels[i + 1 :]
        if all(
            _dist2(P[x], _mid(P[a], P[b])) > _dist2(P[a], _mid(P[a], P[b]))
            for x in labels
            if x not in (a, b)
        )
    ]
    A, B = data.draw(st.permutations(data.draw(st.sampled_from(gabriel))))
    D = data.draw(st.sampled_from([x for x in labels if x not in (A, B)]))
    world = World(L)
    robot = world.robot(start=A, keep_trajectory=False)
    nav = Navigator(robot, farthest_start=True)
    got = nav.open_side(A, B, D)
    assert got is not None
    (X,) = set(got) - {A, B}
    side = _orient(P[A], P[B], P[D]) > 0
    assert (_orient(P[A], P[B], P[X]) > 0) == side
    assert world.position(robot) == _center(P[A], P[B], P[X])
    inside = nav.inside(*got)
    assert all((_orient(P[A], P[B], P[y]) > 0) == side for y in inside)
    if not inside:
        assert got in set(true_triangles(L))


def test_fact14_a_right_angle_across_where_the_slide_rests_ends_at_the_midpoint():
    # Fact 14 from the center of ABC: X = l4 sees AB at a right angle (on the circle on
    # diameter AB, its tie with A comes exactly at the midpoint M, where the slide rests)
    # and Y = l5, unwatched, is inside that circle on the far side: the robot rests at M,
    # the center of circle(ABX) (exact rationals), and the descent is the caller's; no
    # slide back from M, where AWAY from A and B would cancel
    L = Landmarks.from_points([(0, 0), (20, 0), (9, 30), (16, -8), (11, -5)])
    pts = _points(L)
    M = ((pts["l1"][0] + pts["l2"][0]) / 2, (pts["l1"][1] + pts["l2"][1]) / 2)
    r2 = [(pts[x][0] - M[0]) ** 2 + (pts[x][1] - M[1]) ** 2 for x in ("l1", "l4", "l5")]
    assert r2[0] == r2[1] > r2[2]  # X on the circle on diameter AB, Y inside it
    world = World(L)
    nav = Navigator(world.robot("l3"), farthest_start=True)
    near = nav.circumcenter("l1", "l2", "l3")
    assert nav.from_center("l1", "l2", "l3", near, ["l4"]) == ("l1", "l2", "l4")
    assert world.position(nav.robot) == M


_legs = st.tuples(st.integers(-12, 12), st.integers(-12, 12)).filter(lambda v: v != (0, 0))


@settings(max_examples=80, deadline=None)
@given(_legs, st.integers(1, 3), st.lists(st.tuples(_small, _small), min_size=1, max_size=4))
def test_fact13_decides_a_side_across_the_hypotenuse_of_a_right_angle(leg, k, others):
    # (3c) of Navigator._cross: a right angle at C puts the center of ABC at the midpoint
    # M of AB; the slide from M still tells every other landmark's side of AB, checked
    # against the exact orientation (a navigation to circle(ABD) was the only test before)
    p, q = leg
    A, B, C = (p, q), (-k * q, k * p), (0, 0)
    L = general_position([(float(x), float(y)) for x, y in dict.fromkeys([A, B, C, *others])])
    assume(L is not None and len(L) >= 4)
    assert L is not None
    P = _points(L)
    a, b, c = (next(x for x in L.labels if P[x] == v) for v in (A, B, C))
    assume(tuple(sorted((a, b, c))) in set(true_triangles(L)))  # circle(ABC) empty
    nav = _Checked(World(L))
    at_c = nav.circumcenter(a, b, c)
    assert nav.world.position(nav.robot) == ((p - k * q) / 2, (q + k * p) / 2)  # M
    nav.midpoint(a, b)
    for d in (x for x in L.labels if x not in (a, b, c)):
        assert nav.cross(a, b, c, d, at_c) is not None  # a verdict, checked by _Checked
    assert nav.verdicts == len(L) - 3


def test_the_descent_from_a_circle_centred_at_a_midpoint_is_not_a_slide():
    # D = l3 (16, 8) sees A = l1 (0, 0) and B = l2 (20, 0) at a right angle: the center of
    # circle(ABD) is their midpoint M (exact rationals), where AWAY from the nearer of A, B
    # (and TOWARD the farther) cancel; Y = l4 (12, 5) is inside, on D's side. The descent
    # (Fact 5) goes on by a navigation, not a slide that would come to rest at once
    L = Landmarks.from_points([(0, 0), (20, 0), (16, 8), (12, 5), (7, -30)])
    P = _points(L)
    M = _mid(P["l1"], P["l2"])
    assert _center(P["l1"], P["l2"], P["l3"]) == M
    assert _dist2(P["l4"], M) < _dist2(P["l1"], M)
    world = World(L)
    nav = Navigator(world.robot("l5", keep_trajectory=False), farthest_start=True)
    nav.midpoint("l1", "l2")  # the angle at D known: right
    nav.circumcenter("l1", "l2", "l3")
    assert world.position(nav.robot) == M
    moves = nav.robot.counters.primitives + nav.robot.counters.slides
    assert nav.slide_out("l1", "l2", "l3") is None
    assert nav.robot.counters.primitives + nav.robot.counters.slides == moves  # not moved
    end = descend(nav, "l1", "l2", "l3")
    assert end == ("l1", "l2", "l4") and end in set(true_triangles(L))
    assert world.position(nav.robot) == _center(P["l1"], P["l2"], P["l4"])


@settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(mirrored_sets())
def test_side_tests_by_a_slide_with_mirrored_pairs_and_right_angles(L):
    # landmarks tied all along an edge's bisector are tracked once (step (5) of
    # Navigator._cross), every verdict against the exact orientations
    triangles, _ = _checked_walk(L)
    assert triangles == set(true_triangles(L))


SMALL_SETS = st.one_of(
    landmark_sets(min_n=3, max_n=14), landmark_sets(min_n=3, max_n=14, values=grid)
)
"""Random and small-integer sets of 3 to 14 landmarks (for motions from a triangle's center)."""


@settings(max_examples=80, deadline=None)
@given(SMALL_SETS, st.data())
def test_nearer_to_tells_the_nearer_end_without_leaving_the_center(L, data):
    # from the center of any triangle VPQ (Delaunay or not): the end of VP and VQ nearer to
    # V, as exact distances say, told by a glance: the robot never leaves the center
    P = _points(L)
    V, Pq, Q = data.draw(st.permutations(data.draw(st.sampled_from(sorted(_triples(L))))))
    world = World(L)
    center = _center(P[V], P[Pq], P[Q])
    robot = world.robot(start=center, keep_trajectory=False)
    nav = Navigator(robot, farthest_start=True)
    got = nav.nearer_to(V, Pq, Q)
    assert got == (Pq if _dist2(P[V], P[Pq]) < _dist2(P[V], P[Q]) else Q)
    assert world.position(robot) == center and world.path_length(robot) == 0
    assert robot.counters.navigations == 0 and robot.counters.sensor_events == 0


def _triples(L: Landmarks) -> list[tuple[str, str, str]]:
    labels = L.labels
    return [
        (a, b, c)
        for i, a in enumerate(labels)
        for j, b in enumerate(labels[i + 1 :], i + 1)
        for c in labels[j + 1 :]
    ][:60]


def test_nearer_to_needs_the_center_and_exact_readings():
    L = Landmarks.from_points([(0, 0), (6, 0), (1, 4), (9, 9)])
    world = World(L)
    nav = Navigator(world.robot(start=(1, 1)), farthest_start=True)
    assert nav.nearer_to("l1", "l2", "l3") is None
    assert nav.robot.counters.primitives + nav.robot.counters.slides == 0  # it did not move
    nav = Navigator(world.robot(start=(3, Fraction(11, 8))))  # at the center, no resting
    assert nav.nearer_to("l1", "l2", "l3") is None


class _Ordered(_Checked):
    """A navigator that checks every answer of :meth:`Navigator.nearer_to` (and every
    verdict of :meth:`Navigator.cross`) as it is given."""

    asked = 0

    def nearer_to(self, V, P, Q):  # type: ignore[no-untyped-def]
        at = self.world.position(self.robot)
        got = super().nearer_to(V, P, Q)
        if got is not None:
            self.asked += 1
            assert got == (P if _dist2(self.P[V], self.P[P]) < _dist2(self.P[V], self.P[Q]) else Q)
            assert self.world.position(self.robot) == at  # where it asked
        return got


def walked(checked: type[_Checked], L: Landmarks) -> tuple[_Checked, WalkState]:
    """The walk on ``L`` with a checking navigator (exact triangulation asserted)."""
    nav = checked(World(L))
    plan = WalkState(slides=True)
    assert walk(nav, plan, plan.add(first_triangle(nav))) == set(true_triangles(L))
    return nav, plan


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_walk_in_convex_position_crosses_the_longer_sibling_first(seed):
    # in convex mode the walk asks which of two edges found together is longer, crosses it
    # first, and is exact; on a uniform set it never asks (no convex mode for good)
    nav, plan = walked(_Ordered, generate(80, seed=seed, layout="convex"))
    assert isinstance(nav, _Ordered) and nav.asked > 10 and plan.convex
    nav, plan = walked(_Ordered, generate(80, seed=seed))
    assert isinstance(nav, _Ordered) and nav.asked == 0 and not plan.convex


@settings(max_examples=40, deadline=None)
@given(landmark_sets(min_n=4, max_n=14), st.data())
def test_longer_first_takes_the_longer_of_two_edges_of_one_triangle(L, data):
    P = _points(L)
    truth = sorted(true_triangles(L))
    A, B, C = data.draw(st.permutations(data.draw(st.sampled_from(truth))))
    world = World(L)
    nav = Navigator(world.robot(start=_center(P[A], P[B], P[C])), farthest_start=True)
    nav.circumcenter(A, B, C)  # remembered where the robot stands: no motion
    plan = WalkState(slides=True)
    e, sibling = (A, B, C), (A, C, B)  # edges AB and AC, at A
    pending = [sibling]
    assert longer_first(nav, plan, e, pending) == e and pending == [sibling]  # not convex
    plan.convex = True
    plan.hull, plan.interior = 4, 6  # convex mode: 4 of 10 settled edges on the hull
    got = longer_first(nav, plan, e, pending)
    longer = e if _dist2(P[A], P[B]) > _dist2(P[A], P[C]) else sibling
    assert got == longer and pending == [e if longer == sibling else sibling]


def test_convex_mode_holds_for_good_once_hull_edges_were_common():
    plan = WalkState(slides=True)
    plan.hull, plan.interior = 9, 21  # 0.3 of 30: not more than CONVEX_SURE
    assert plan.convex_mode() and not plan.convex
    plan.hull, plan.interior = 9, 11  # 0.45 of 20, but fewer than 10 hull edges
    assert plan.convex_mode() and not plan.convex
    plan.hull, plan.interior = 10, 20  # 0.33 of 30
    assert plan.for_good() and plan.convex
    plan.interior = 100  # hull edges rare since: still convex mode
    assert plan.convex_mode()
    plan = WalkState(slides=True)
    plan.hull, plan.interior = 4, 6  # 0.4 of 10: convex mode, not for good (too few)
    assert plan.convex_mode() and not plan.for_good()
    plan.interior = 100
    assert not plan.convex_mode()


def test_a_closed_fan_ends_convex_mode_for_good():
    # a landmark whose known triangles close around it is inside the hull: not convex
    plan = WalkState(slides=True)
    plan.hull, plan.interior = 10, 20
    assert plan.for_good()
    ring = ["a", "b", "c", "d", "e"]
    for i, x in enumerate(ring):
        plan.add(tuple(sorted(("o", x, ring[(i + 1) % 5]))))  # type: ignore[arg-type]
        assert plan.inner == (i == 4)
    assert not plan.convex and not plan.for_good()
    plan.interior = 10  # 0.5 of 20: the first rule still holds, the second never again
    assert plan.convex_mode() and not plan.for_good()
    plan.hull, plan.interior = 30, 30
    assert not plan.for_good()


def test_a_deferred_edge_is_taken_back_at_a_pinch_of_the_known_boundary_first():
    # WalkState.resume: two known triangles meet at v only, so the boundary passes v twice;
    # of the deferred edges, one at v is taken back, though another was deferred last
    plan = WalkState(slides=True)
    for t in (("a", "b", "v"), ("c", "d", "v")):
        plan.add(t)  # type: ignore[arg-type]
    assert plan.pinches() == {"v"}
    plan.defer("a", "v", "b")
    plan.defer("c", "d", "v")  # the last, not at v
    assert "v" in plan.resume()[:2]
    plan = WalkState(slides=True)
    plan.add(("a", "b", "v"))  # type: ignore[arg-type]
    plan.defer("a", "v", "b")
    plan.defer("a", "b", "v")  # no pinch: the last deferred, as before
    assert plan.resume()[:2] == ("a", "b")


class _NoPinch(WalkState):
    """The walk's plan as it was: deferred edges taken back without regard to a pinch."""

    def resume(self, within=()):  # type: ignore[no-untyped-def]
        rim, self.rim = self.rim, {}
        try:
            return super().resume(within)
        finally:
            self.rim = rim


def test_a_pinched_boundary_is_closed_before_hull_edges_are_certified_one_by_one():
    # uniform n = 40, seed 28: every landmark placed, the known boundary pinched at one
    # vertex; taken back at the pinch, the missing triangles there are found and Fact 10
    # certifies the hull at once, where before each hull edge was certified by an ascent
    L = generate(40, seed=28)
    paths = []
    for plan in (WalkState(slides=True), _NoPinch(slides=True)):
        nav = _Checked(World(L))
        assert walk(nav, plan, plan.add(first_triangle(nav))) == set(true_triangles(L))
        paths.append(nav.world.path_length(nav.robot))
    assert paths[0] < 0.6 * paths[1]


@pytest.mark.parametrize(("layout", "n", "seed"), [("uniform", 20, 15), ("clustered", 30, 37)])
def test_small_sets_not_in_convex_position_do_not_ask_which_edge_is_longer(layout, n, seed):
    # found by a review: uniform n = 20, seed 15 went into convex mode for good and its path
    # grew fourfold (a deferred interior edge, crossed at last by an ascent far out)
    L = generate(n, seed=seed, layout=layout)
    nav = _Ordered(World(L))
    plan = WalkState(slides=True)
    assert walk(nav, plan, plan.add(first_triangle(nav))) == set(true_triangles(L))
    assert nav.asked == 0
