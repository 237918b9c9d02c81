"""The exact event-driven engine: readings, trajectories, Proposition 1, guards."""

from __future__ import annotations

import math
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from distorder.robot import (
    AWAY,
    TOWARD,
    BudgetError,
    Equidistant,
    EscapeError,
    MotionError,
    Slide,
    StuckError,
)
from distorder.world import Budget, World
from distorder.world.landmarks import Landmarks, generate

from .conftest import exact_circumcenter, general_position, landmark_sets, points, true_reading


@given(landmark_sets(max_n=9), points)
def test_reading_is_the_true_order(L, p):
    robot = World(L).robot(start=p)
    assert robot.sense() == true_reading(L, p)


@given(landmark_sets(min_n=3, max_n=7), st.data())
def test_ties_are_exact_on_bisectors(L, data):
    a, b = data.draw(st.sampled_from([(x, y) for x in L.labels for y in L.labels if x < y]))
    (ax, ay), (bx, by) = (tuple(map(F, L[x])) for x in (a, b))
    t = F(data.draw(st.integers(-50, 50)), data.draw(st.integers(1, 7)))
    p = ((ax + bx) / 2 - t * (by - ay), (ay + by) / 2 + t * (bx - ax))  # on the bisector
    r = World(L).robot(start=p).sense()
    assert r.equidistant(a, b)
    assert r == true_reading(L, p)


def _check_trajectory(world: World, robot, tracked) -> None:
    L = world.landmarks
    traj = world.record(robot).trajectory
    for k, v in enumerate(traj):
        q = world.vertex_point(v)
        labs = [lab for lab in L.labels if lab in set(tracked)]
        assert v.at == true_reading(L, q, labs), f"vertex {k}"
        if v.after is not None and k + 1 < len(traj) and traj[k + 1].run == v.run:
            q2 = world.vertex_point(traj[k + 1])
            if q2 != q:
                mid = ((q[0] + q2[0]) / 2, (q[1] + q2[1]) / 2)
                assert v.after == true_reading(L, mid, labs), f"segment {k}"
                # consecutive segment readings differ only where the next vertex has ties
                nxt = traj[k + 1]
                if nxt.after is not None:
                    for x in labs:
                        for y in labs:
                            if v.after.closer(x, y) != nxt.after.closer(x, y):
                                assert nxt.at.equidistant(x, y)


@given(
    landmark_sets(min_n=3, max_n=8), points, st.lists(st.integers(0, 100), min_size=1, max_size=6)
)
def test_segments_have_constant_readings(L, start, targets):
    world = World(L)
    robot = world.robot(start=start)
    for t in targets:
        lab = L.labels[t % len(L)]
        robot.toward(lab)
        assert world.position(robot) == tuple(map(F, L[lab]))  # TOWARD ends exactly at l
    _check_trajectory(world, robot, L.labels)


@given(landmark_sets(min_n=4, max_n=8), points)
def test_feedback_runs_record_exact_trajectories(L, start):
    # TOWARD(LAST) among three tracked landmarks: policy changes, slides, exact stop
    world = World(L)
    robot = world.robot(start=start)
    a, b, c = L.labels[:3]

    def run():
        robot.run(lambda r: TOWARD(r.last), Equidistant(a, b, c), track=[a, b, c])

    if acute(L, a, b, c):  # Lemma 3: TOWARD(LAST) ends exactly at the circumcenter
        run()
        assert world.position(robot) == exact_circumcenter(L, a, b, c)
    else:
        # not acute: the descent of d(r, LAST) may pass the circumcenter (and stop there)
        # or come to rest sliding on the bisector of the longest side, toward its midpoint
        try:
            run()
        except StuckError as e:
            assert "comes to rest" in str(e)
            trajectory = world.record(robot).trajectory
            last = next(v for v in reversed(trajectory) if v.motion is not None)
            x, y = longest_side(L, a, b, c)
            assert isinstance(last.motion, Slide) and {last.motion.a, last.motion.b} == {x, y}
            # the run ends where the engine refused to go on: on that bisector, recorded
            q = world.position(robot)
            assert world.vertex_point(trajectory[-1]) == q
            assert true_reading(L, q, [x, y]).equidistant(x, y)
        else:
            assert world.position(robot) == exact_circumcenter(L, a, b, c)
    _check_trajectory(world, robot, [a, b, c])


def longest_side(L, a, b, c) -> tuple[str, str]:
    def d2(x, y):
        (xx, xy), (yx, yy) = (tuple(map(F, L[z])) for z in (x, y))
        return (xx - yx) ** 2 + (xy - yy) ** 2

    return max(((a, b), (a, c), (b, c)), key=lambda e: d2(*e))


def acute(L, a, b, c) -> bool:
    P = {x: tuple(map(F, L[x])) for x in (a, b, c)}
    for x, y, z in ((a, b, c), (b, a, c), (c, a, b)):
        (xx, xy), (yx, yy), (zx, zy) = P[x], P[y], P[z]
        if (yx - xx) * (zx - xx) + (yy - xy) * (zy - xy) <= 0:
            return False
    return True


def test_toward_lands_exactly_even_for_awkward_floats():
    L = Landmarks.from_points([(0.1, 0.2), (1e-9, 3.3), (7.77, 1e6 / 3), (2.0**-30, -0.3)])
    world = World(L)
    robot = world.robot(start=(0.3, 0.7))
    for lab in ("l3", "l1", "l4", "l2"):
        robot.toward(lab)
        assert world.position(robot) == tuple(map(F, L[lab]))
        assert robot.sense().first == lab


# -- Proposition 1 ------------------------------------------------------------------------------
TWO = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (1.0, 3.0)], labels=["a", "b", "c"])


def test_case1_both_outward_slides_to_the_circumcenter():
    world = World(TWO)
    robot = world.robot(start=(2.0, 9.0))  # on the bisector of a and b, c the closest

    def policy(r):  # TOWARD the last of the three: outward on both sides of a bisector
        return TOWARD(r.last)

    robot.run(policy, Equidistant("a", "b", "c"))
    assert world.position(robot) == exact_circumcenter(TWO, "a", "b", "c")
    assert any(isinstance(v.motion, Slide) for v in world.record(robot).trajectory)
    assert robot.counters.slides >= 1


def test_case1_slide_direction_follows_the_larger_projection():
    # on the bisector x = 2 of a and b; side a: AWAY(c) (c = (1, 3) above), side b:
    # TOWARD(a); both point out of their side. At (2, 0.5) the projections on the bisector
    # are -2.5/sqrt(7.25) = -0.93 and -0.5/sqrt(4.25) = -0.24: the robot must slide down,
    # where it crosses bisectors with d = (2.5, -6) (an event) and stops when d is first.
    L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (1.0, 3.0), (2.5, -6.0)], labels="abcd")
    world = World(L)
    robot = world.robot(start=(2.0, 0.5))

    def policy(r):
        return AWAY("c") if r.closer("a", "b") else TOWARD("a")

    robot.run(policy, lambda r: r.first == "d")
    first = world.record(robot).trajectory[0]
    assert isinstance(first.motion, Slide) and {first.motion.a, first.motion.b} == {"a", "b"}
    pts = world.trajectory_points(world.record(robot))
    assert (pts[:, 0] == 2.0).all() and pts[-1][1] < pts[0][1]
    end = world.position(robot)
    assert true_reading(L, end).equidistant("a", "b")


def test_case2_one_outward_is_followed():
    world = World(TWO)
    robot = world.robot(start=(2.0, -1.0))

    def policy(r):  # side a: TOWARD(b) points out of it; side b: AWAY(a) points into it
        return TOWARD("b") if r.closer("a", "b") else AWAY("a")

    with pytest.raises(EscapeError, match="AWAY"):  # AWAY(a) leaves for good in the end
        robot.run(policy, track=["a", "b", "c"])
    first = world.record(robot).trajectory[0]
    assert first.motion == AWAY("a")
    assert first.after.closer("b", "a")  # it left into b's side


def test_case3_both_inward_is_an_error_naming_the_landmarks():
    world = World(TWO)
    robot = world.robot(start=(2.0, -1.0))

    def policy(r):  # each side pulls toward its own nearest landmark
        return TOWARD(r.first)

    with pytest.raises(StuckError, match=r"a=b.*case 3"):
        robot.run(policy, Equidistant("a", "b", "c"), track=["a", "b", "c"])


def test_slide_that_comes_to_rest_is_stuck():
    world = World(TWO)
    robot = world.robot(start=(2.0, -5.0))
    with pytest.raises(StuckError, match="comes to rest"):
        robot.run(lambda r: TOWARD("b") if r.closer("a", "b") else TOWARD("a"), track=["a", "b"])


# -- guards -------------------------------------------------------------------------------------
def test_away_into_empty_space_is_an_error():
    robot = World(TWO).robot(start=(1.0, 1.0))
    with pytest.raises(EscapeError, match="AWAY"):
        robot.away("b", until=lambda r: r.first == "b")


def test_away_at_its_landmark_is_undefined():
    robot = World(TWO).robot(start="a")
    with pytest.raises(MotionError, match="undefined"):
        robot.away("a")


def test_event_and_path_budgets():
    L = generate(60, seed=2)
    world = World(L)
    robot = world.robot(budget=Budget(max_events=5))
    with pytest.raises(BudgetError, match="budget of sensor events"):
        robot.toward(L.labels[0])
    robot = world.robot(budget=Budget(max_path=1.0))
    with pytest.raises(BudgetError, match="path budget"):
        robot.toward(L.labels[0])


def test_unknown_labels_are_errors():
    robot = World(TWO).robot()
    with pytest.raises(MotionError):
        robot.toward("zz")
    with pytest.raises(MotionError):
        robot.run(lambda r: TOWARD("zz"))
    with pytest.raises(MotionError):
        robot.toward("a", until=Equidistant("a", "c"), track=["a", "b"])


def test_equidistant_needs_two_distinct_labels():
    # Equidistant("a", "a") held everywhere: a run with it stopped where it began
    with pytest.raises(ValueError, match="two distinct labels"):
        Equidistant("a", "a")
    assert Equidistant("a", "b", "a").labels == ("a", "b")


# -- ignoring landmarks costs only the tracked ones -------------------------------------
def test_tracked_runs_see_only_tracked_events():
    L = generate(200, seed=9)
    world = World(L)
    a, b, c = L.labels[:3]
    full = world.robot(start=a)
    full.toward(b)
    part = world.robot(start=a)
    part.toward(b, track=[a, b, c])
    # count the swaps among a, b, c along the segment independently
    (ax, ay), (bx, by) = (tuple(map(F, L[x])) for x in (a, b))
    from itertools import combinations

    swaps = 0
    for x, y in combinations([a, b, c], 2):
        (xx, xy), (yx, yy) = (tuple(map(F, L[z])) for z in (x, y))

        def g(s, xx=xx, xy=xy, yx=yx, yy=yy):
            px, py = ax + s * (bx - ax), ay + s * (by - ay)
            return (px - xx) ** 2 + (py - xy) ** 2 - (px - yx) ** 2 - (py - yy) ** 2

        swaps += (g(F(0)) > 0) != (g(F(1)) > 0) and g(F(1)) != 0
    assert part.counters.sensor_events == swaps
    assert full.counters.sensor_events > 20 * max(1, part.counters.sensor_events)
    assert world.path_length(full) == pytest.approx(world.path_length(part))


def test_near_degenerate_circumcenters_are_read_exactly():
    """Perturbations of ~1e-12 around a cocircular configuration: a float reading at the
    circumcenter gets the order of the fourth landmark wrong, the robot's does not."""
    import math
    import random

    from distorder.robot.strategies.paper import circumcenter
    from distorder.world.landmarks import LandmarkError

    rng = random.Random(7)
    float_wrong = 0
    for _ in range(60):
        angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(4))
        pts = [(1000 + 1000 * math.cos(t), 1000 + 1000 * math.sin(t)) for t in angles]
        x, y = pts[3]
        eps = rng.uniform(-2e-12, 2e-12)  # move D off the circle by about 1e-12
        pts[3] = (x + eps * (x - 1000) / 1000, y + eps * (y - 1000) / 1000)
        L = Landmarks.from_points(pts, labels=["A", "B", "C", "D"])
        try:
            world = World(L)
        except LandmarkError:
            continue  # exactly cocircular after rounding: rejected, as it must be
        robot = world.robot()
        circumcenter(robot, "A", "B", "C")
        o = exact_circumcenter(L, "A", "B", "C")
        assert world.position(robot) == o
        truth = true_reading(L, o)
        assert robot.sense() == truth
        # what a coordinate-based prototype would read: float circumcenter, float distances
        (ax, ay), (bx, by), (cx, cy) = L["A"], L["B"], L["C"]
        dd = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
        ux = (
            (ax * ax + ay * ay) * (by - cy)
            + (bx * bx + by * by) * (cy - ay)
            + (cx * cx + cy * cy) * (ay - by)
        ) / dd
        uy = (
            (ax * ax + ay * ay) * (cx - bx)
            + (bx * bx + by * by) * (ax - cx)
            + (cx * cx + cy * cy) * (bx - ax)
        ) / dd
        d = {lab: math.hypot(ux - L[lab][0], uy - L[lab][1]) for lab in L.labels}
        float_order = sorted(L.labels, key=d.__getitem__)
        inside = truth.closer("D", "A")  # the truth: D before the tied A = B = C
        float_right = float_order[0] == "D" if inside else float_order[-1] == "D"
        float_wrong += not float_right
    assert float_wrong >= 5, f"only {float_wrong} sets where float readings fail"


# -- exact at every magnitude (issue 10) ---------------------------------------------------
def _orientation(p, q, r) -> F:
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


@st.composite
def far_apart_triangles(draw):
    """Three points at magnitudes from 1e-200 to 1e200, each point at its own magnitude
    or all at one (e.g. 1e-115 and 1e63 in one set), checked in general position exactly."""
    exps = draw(st.lists(st.integers(-200, 200), min_size=1, max_size=3))
    pts = []
    for k in range(3):
        e = exps[k % len(exps)]
        m = draw(st.tuples(st.integers(-999, 999), st.integers(-999, 999)))
        pts.append((m[0] * 10.0**e, m[1] * 10.0**e))
    P = [tuple(map(F, p)) for p in pts]
    assume(len(set(P)) == 3 and _orientation(*P) != 0)
    # nor one equidistant from the other two (on their bisector: general position, which
    # Algorithm 4 needs; found by hypothesis: (1, 102) and (0, 0), (0, 204))
    d2 = [[(p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 for q in P] for p in P]
    assume(all(d2[i][j] != d2[i][k] for i, j, k in ((0, 1, 2), (1, 0, 2), (2, 0, 1))))
    return Landmarks.from_points(pts, labels="abc")


@given(far_apart_triangles(), st.sampled_from("abc"))
def test_midpoints_and_circumcenters_are_exact_at_every_magnitude(L, start):
    from distorder.robot.strategies.paper import circumcenter

    world = World(L, check=False)  # three non-collinear points are in general position here
    robot = world.robot(start=start, keep_trajectory=False)
    a, b, c = L.labels
    robot.toward(a)
    r = robot.toward(c, until=Equidistant(a, c))
    (ax, ay), (cx, cy) = (tuple(map(F, L[x])) for x in (a, c))
    assert world.position(robot) == ((ax + cx) / 2, (ay + cy) / 2)
    assert r == true_reading(L, world.position(robot))
    circumcenter(robot, a, b, c)
    o = exact_circumcenter(L, a, b, c)
    assert world.position(robot) == o
    assert robot.sense() == true_reading(L, o)
    assert 0 < world.path_length(robot) < float("inf")


def test_a_set_spanning_1e_minus_115_to_1e63_is_learned_exactly():
    # the event heap once turned num / den into a float here and raised OverflowError
    from distorder.robot.strategies import learn

    pts = [(1e-115, 2e-115), (3e-115, -1e-115), (1e63, 2e63), (-3e63, 1e63), (2.5e-115, 3e-115)]
    L = Landmarks.from_points(pts)
    world = World(L, check=False)
    robot = world.robot(keep_trajectory=False)
    res = learn(robot, "paper")
    assert res.triangles == brute_force_delaunay(L)
    assert 1e63 < world.path_length(robot) < 1e70


def brute_force_delaunay(L) -> list[tuple[str, ...]]:
    """Delaunay triangles by exact empty-circle tests over all triples (Fractions)."""
    from itertools import combinations

    P = {lab: tuple(map(F, L[lab])) for lab in L.labels}
    out = []
    for t in combinations(sorted(L.labels), 3):
        p, q, r = (P[x] for x in t)
        if _orientation(p, q, r) == 0:
            continue
        o = exact_circumcenter(L, *t)
        R = (p[0] - o[0]) ** 2 + (p[1] - o[1]) ** 2
        if all((s[0] - o[0]) ** 2 + (s[1] - o[1]) ** 2 > R for x, s in P.items() if x not in t):
            out.append(t)
    return out


@st.composite
def many_landmarks_and_a_point(draw):
    """49 to 60 landmarks (the full reading is float-filtered above 48) at one magnitude
    from 1e-200 to 1e200, some on a common circle, and its center or a random point."""
    e = draw(st.integers(-200, 200))
    s = 10.0**e
    n = draw(st.integers(49, 60))
    ints = draw(
        st.lists(st.tuples(st.integers(-60, 60), st.integers(-60, 60)), min_size=n, max_size=n)
    )
    # lattice points on the circle x^2 + y^2 = 25^2 give exact ties at the origin
    circle = [(7, 24), (-24, 7), (15, -20), (-20, -15), (24, 7), (0, 25)]
    pts = [(x * s, y * s) for x, y in circle[: draw(st.integers(0, 6))] + ints]
    assume(len(set(pts)) == len(pts))
    p = draw(st.sampled_from([(0.0, 0.0), (1.5 * s, -2.25 * s), pts[0]]))
    return Landmarks.from_points(pts), p


@given(many_landmarks_and_a_point())
def test_full_readings_are_exact_at_every_magnitude(case):
    L, p = case
    assert World(L, check=False).robot(start=p).sense() == true_reading(L, p)


@given(
    st.integers(1, 10**400),
    st.integers(1, 10**400),
    st.integers(1, 10**400),
    st.integers(1, 10**400),
)
def test_event_time_filter_is_monotone_and_never_raises(a, b, c, d):
    from distorder.world.engine.exact import _ratio

    assume(F(a, b) != F(c, d))
    (lo, hi) = sorted([(a, b), (c, d)], key=lambda t: F(*t))
    assert _ratio(*lo) <= _ratio(*hi)


# -- the small-set order and the lean path give what the heap and full readings give -------
def _drive(world, start, targets, tracked, small):
    from distorder.world.engine import ExactEngine

    robot = world.robot(start=start, keep_trajectory=True)
    body = world._body(robot)
    body.SMALL = ExactEngine.SMALL if small else 0
    out = []
    a, b, c = tracked[:3]
    for t in targets:
        out.append(robot.toward(t, track=tracked))
        try:
            out.append(robot.run(lambda r: TOWARD(r.last), Equidistant(a, b, c), track=tracked))
        except StuckError as e:
            out.append(str(e))
        out.append(world.position(robot))
    return out, robot.counters.as_dict(), world.record(robot).trajectory


@given(landmark_sets(min_n=4, max_n=6), points, st.lists(st.integers(0, 5), min_size=1, max_size=4))
def test_small_order_agrees_with_the_kinetic_heap(L, start, picks):
    world = World(L)
    tracked = list(L.labels[:4])
    targets = [tracked[i % 4] for i in picks]
    small = _drive(world, start, targets, tracked, small=True)
    heap = _drive(world, start, targets, tracked, small=False)
    assert small == heap


@given(landmark_sets(min_n=3, max_n=6), points, st.lists(st.integers(0, 5), min_size=1, max_size=4))
def test_keeping_the_trajectory_changes_nothing_the_robot_sees(L, start, picks):
    def drive(keep):
        world = World(L)
        robot = world.robot(start=start, keep_trajectory=keep)
        seen = []
        for i in picks:
            x, y = L.labels[i % len(L)], L.labels[(i + 1) % len(L)]
            robot.toward(x)
            seen.append(robot.toward(y, until=Equidistant(x, y)))
            seen.append(robot.toward(y, track=[x, y]))
        return seen, robot.counters.as_dict(), world.position(robot), world.path_length(robot)

    assert drive(True) == drive(False)


@given(landmark_sets(min_n=2, max_n=6), points, st.data())
def test_a_slide_toward_a_pair_comes_to_rest_exactly_at_its_midpoint(L, p, data):
    # Rest: TOWARD the farther of a, b slides along their bisector to the midpoint, where
    # the two directions cancel; the run ends there (lean and full loops alike, tracking
    # any others), and without Rest it is a StuckError, as before
    from distorder.robot import Rest

    a, b = data.draw(st.permutations(L.labels))[:2]
    others = [x for x in L.labels if x not in (a, b)]
    more = data.draw(st.lists(st.sampled_from(others), unique=True)) if others else []
    (ax, ay), (bx, by) = (tuple(map(F, L[x])) for x in (a, b))
    mid = ((ax + bx) / 2, (ay + by) / 2)

    def farther(r):  # type: ignore[no-untyped-def]
        return TOWARD(b) if r.closer(a, b) else TOWARD(a)

    world = World(L)
    for keep in (False, True):
        robot = world.robot(start=p, keep_trajectory=keep)
        robot.run(farther, Rest(), track=(a, b, *more))
        assert world.position(robot) == mid
        assert robot.sense(track=(a, b)).equidistant(a, b)
    assume(tuple(map(F, p)) != mid)
    with pytest.raises(StuckError, match="rest"):
        world.robot(start=p).run(farther, None, track=(a, b, *more))


@given(
    st.integers(-6, 6),
    st.integers(1, 6),
    st.integers(-6, 6),
    st.tuples(st.integers(1, 5), st.integers(-5, 5)),
    st.tuples(st.integers(1, 4), st.integers(1, 4)),
)
def test_a_rest_anywhere_but_the_midpoint_stays_stuck(cx, h, t, u, k):
    # Rest accepts only the midpoint of x and y: two other directions TOWARD(c) / TOWARD(d)
    # that cancel on their bisector, at a point that is not the midpoint (exact rationals),
    # leave the robot stuck there (as a slide that meets such a point mid-segment is)
    from distorder.robot import Rest

    (ux, uy), (k1, k2) = u, k
    assume(k1 != k2 and t != 0)
    # x, y on either side of the vertical bisector X = cx; P on it, above the midpoint
    x, y, P = (cx - h, 0), (cx + h, 0), (F(cx), F(t))
    c = (P[0] + k1 * ux, P[1] + k1 * uy)  # TOWARD(c) from x's side points to y's: out
    d = (P[0] - k2 * ux, P[1] - k2 * uy)  # TOWARD(d), the opposite unit vector: they cancel
    L = general_position([x, y, c, d])
    assume(L is not None)
    assert L is not None and t != 0  # P is not the midpoint (cx, 0)

    def pull(r):  # type: ignore[no-untyped-def]
        return TOWARD("l3") if r.closer("l1", "l2") else TOWARD("l4")

    for keep in (False, True):
        with pytest.raises(StuckError, match="rest"):
            World(L).robot(start=P, keep_trajectory=keep).run(pull, Rest(), track=L.labels)


def test_the_polling_robot_feels_rest_near_the_midpoint():
    from distorder.robot import Rest

    world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3), (7, 9)]))

    def farther(r):  # type: ignore[no-untyped-def]
        return TOWARD("l2") if r.closer("l1", "l2") else TOWARD("l1")

    robot = world.robot("l4", engine="polling", delta=0.01)
    robot.run(farther, Rest(), track=("l1", "l2", "l3"))
    x, y = world.position(robot)
    assert abs(x - 2) < 0.05 and 0 <= y < 0.25  # 2 units down the bisector, then at rest


@given(landmark_sets(min_n=3, max_n=8), points, st.data())
def test_a_watched_landmark_ends_the_run_where_it_ties_with_its_anchor(L, p, data):
    # Joins: the run along the policy ends at the first point where a watched landmark is
    # tied with a, the same point as a run that tracks them all and stops on that tie (the
    # general loop, every swap an event), in the lean and the full loop alike; the tie is
    # exact (brute force over rationals), and joined names that landmark
    from distorder.robot import Joins, When

    a, b, *others = data.draw(st.permutations(L.labels))
    watch = data.draw(st.lists(st.sampled_from(others), min_size=1, unique=True))

    def farther(r):  # type: ignore[no-untyped-def]
        return TOWARD(b) if r.closer(a, b) else TOWARD(a)

    def tied(r):  # type: ignore[no-untyped-def]
        return any(r.equidistant(x, a) for x in watch)

    world = World(L)
    reference = world.robot(start=p)
    try:
        reference.run(farther, When(tied, rest=True), track=(a, b, *watch))
    except StuckError:
        assume(False)  # two watched mirrored across the bisector: no slide with both tracked
    want = world.position(reference)
    counts = []
    for keep in (False, True):
        robot = world.robot(start=p, keep_trajectory=keep)
        stop = Joins(a, *watch, rest=True)
        robot.run(farther, stop, track=(a, b))
        assert world.position(robot) == want
        r = true_reading(L, want)
        if stop.joined is not None:
            assert stop.joined in watch and r.equidistant(stop.joined, a)
        else:  # at rest at the midpoint of a and b, no watched tied before it
            assert want == tuple((F(u) + F(v)) / 2 for u, v in zip(L[a], L[b], strict=True))
        assert robot.counters.sensor_events <= reference.counters.sensor_events
        counts.append((robot.counters, world.path_length(robot), stop.joined))
    assert counts[0] == counts[1]  # the lean loop and the general one: the same run


@given(
    st.tuples(st.integers(-9, 9), st.integers(-9, 9)),
    st.tuples(st.integers(1, 9), st.integers(-9, 9)),
    st.sampled_from([(1, 1), (-1, -1), (1, -1), (-1, 1)]),
    points,
)
def test_a_watched_landmark_tied_at_the_point_of_rest_leaves_the_run_at_rest(m, uv, sg, p):
    # Joins: a tie that comes exactly at the midpoint M of a and b, where the slide comes
    # to rest (x on the circle on diameter ab: a right angle at x), ends the run at rest,
    # joined None, as the docstring says; lean and full loops alike (exact rationals)
    from distorder.robot import Joins

    (mx, my), (u, v), (su, sv) = m, uv, sg
    a, b, x = (mx + u, my + v), (mx - u, my - v), (mx + su * v, my + sv * u)
    L = general_position([a, b, x])
    assume(L is not None)
    assert L is not None
    M = (F(mx), F(my))
    assert true_reading(L, M).equidistant("l1", "l2", "l3")  # x is tied with a at M
    # off line ab, the robot reaches M only by the slide (on it, TOWARD a or b passes M
    # and the tie ends the run before the slide: joined x, as where it starts at M)
    px, py = map(F, p)
    assume((px - a[0]) * (b[1] - a[1]) != (py - a[1]) * (b[0] - a[0]))

    def farther(r):  # type: ignore[no-untyped-def]
        return TOWARD("l2") if r.closer("l1", "l2") else TOWARD("l1")

    world = World(L)
    for keep in (False, True):
        robot = world.robot(start=p, keep_trajectory=keep)
        stop = Joins("l1", "l3", rest=True)
        robot.run(farther, stop, track=("l1", "l2"))
        if world.position(robot) == M:
            assert stop.joined is None
        else:  # x tied with a before M: the run ended there
            assert stop.joined == "l3"
            assert true_reading(L, world.position(robot)).equidistant("l1", "l3")


def test_a_watched_landmark_ends_a_polling_run_where_it_crosses():
    from distorder.robot import Joins

    world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 5), (1, -1)]))

    def farther(r):  # type: ignore[no-untyped-def]
        return TOWARD("l2") if r.closer("l1", "l2") else TOWARD("l1")

    robot = world.robot("l3", engine="polling", delta=0.01)
    stop = Joins("l1", "l4", rest=True)
    robot.run(farther, stop, track=("l1", "l2"))
    x, y = world.position(robot)  # the exact engine stops at (2, 1)
    assert stop.joined == "l4" and abs(x - 2) < 0.05 and abs(y - 1) < 0.1


NEWCOMER = [  # four landmarks near 1e-40 and two near 1e40 (a newcomer's set, exit 1 before)
    (5.733827030223086, 8.965657460164286, -1),
    (5.914093121448057, 4.923507504494802, -1),
    (9.379539017823154, 3.9006053876930964, -1),
    (5.041073672458523, 0.17200196723235028, -1),
    (8.575367430429212, 8.111390619505174, 1),
    (5.633405356310336, 1.351431409947249, 1),
]


FUZZ = [  # an outside fuzz run's sets: the same traceback
    [(0, 0), (1, 2), (3, -100000000000), (3, -100000000001)],
    [(-3e20, 1), (1e20, 0), (0, 0.5)],
]


@pytest.mark.parametrize("points", FUZZ)
def test_the_walk_learns_sets_with_far_circumcenters(points):
    from distorder.robot.strategies import learn

    L = Landmarks.from_points(points)
    res = learn(World(L).robot(keep_trajectory=False), "walk")
    assert res.triangles == brute_force_delaunay(L)


@pytest.mark.parametrize("e", [20, 40, 100, 200])
@pytest.mark.parametrize("objective", ["path", "navigations"])
def test_the_walk_learns_clusters_far_apart_in_magnitude(e, objective):
    """A slide to the midpoint of two landmarks near 1e-40, begun 1e40 away, was taken for
    one that never comes to rest: the engine looked 2**64 world units down the bisector for
    the sign that says so (EscapeError, a traceback from ``distorder learn``). Now it looks
    past every landmark's projection on the line."""
    from distorder.robot.strategies import learn

    L = Landmarks.from_points([(x * 10.0 ** (s * e), y * 10.0 ** (s * e)) for x, y, s in NEWCOMER])
    world = World(L, check=False)
    res = learn(world.robot(keep_trajectory=False), "walk", objective=objective)
    assert res.triangles == brute_force_delaunay(L)


@pytest.mark.parametrize(("away_from", "error"), [((11, -10), StuckError), ((5, -10), EscapeError)])
@pytest.mark.parametrize("keep", [True, False])
def test_a_mixed_slide_with_no_event_ahead_is_judged_in_the_limit(away_from, error, keep):
    """A slide up the bisector of l1 (-10, 0) and l2 (10, 0), TOWARD(l2) on one side and
    AWAY(l3) on the other, meets no further event. Far up, TOWARD's term is
    ``-1 + h_T^2 / 2t^2`` and AWAY's ``1 - h_A^2 / 2t^2`` (h: the distance from the line),
    so with l3 farther from the line than l2 (11 > 10) the sum turns negative and the robot
    comes to rest (at y = 100 here; a look 48 units up saw it still positive and said it
    would move away forever), and with l3 nearer (5 < 10) it moves away forever."""
    L = Landmarks.from_points([(-10, 0), (10, 0), away_from])
    robot = World(L, check=False).robot((0, 1), keep_trajectory=keep)

    def policy(r):
        return TOWARD("l2") if r.closer("l1", "l2") else AWAY("l3")

    with pytest.raises(error):
        robot.run(policy, track=("l1", "l2", "l3"))
    # the brute force: the projection of the two unit vectors on (0, 1), far up, in floats
    (tx, ty), (ax, ay) = (10, 0), away_from
    y = 1e6
    f = (ty - y) / math.hypot(tx, ty - y) + (y - ay) / math.hypot(ax, y - ay)
    assert (f > 0) == (error is EscapeError)


@pytest.mark.parametrize("keep", [True, False])
def test_a_subclass_of_constant_moves_only_by_what_it_tracks(keep):
    """``Robot._run`` checked ``type(policy) is Constant``; the engine takes any Constant's
    fast path, so a subclass moved the robot by an untracked landmark, with no event."""
    from distorder.robot.motion import Constant, UntrackedError

    class Mine(Constant):
        pass

    world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3), (9, 7)]))
    robot = world.robot((5, -1), keep_trajectory=keep)
    with pytest.raises(UntrackedError):
        robot.run(Mine(TOWARD("l4")), track=("l1", "l2"))
    assert world.position(robot) == (5, -1)
    with pytest.raises(MotionError, match="not TOWARD/AWAY of a known label"):
        robot.run(lambda r: TOWARD("zz"), track=("l1", "l2"))  # unknown: said so first


def test_a_path_budget_met_at_a_join_charges_the_way_once():
    """The join branch added its travel to the path, then the error charged it again: the
    robot stood 3.25 along, its path said 6.5."""
    from distorder.robot.motion import Joins
    from distorder.world.engine.base import Budget

    world = World(Landmarks.from_points([(0, 0), (10, 0), (2, 3)]))
    robot = world.robot("l1", budget=Budget(max_path=1.0))
    with pytest.raises(BudgetError):
        robot.toward("l2", Joins("l1", "l3"), track=("l1", "l2"))
    x, y = world.position(robot)
    assert world.path_length(robot) == pytest.approx(math.hypot(float(x), float(y)), rel=1e-12)


@pytest.mark.parametrize(
    "start",
    [(float("nan"), 0.0), (0.0, float("inf")), (1.0, 2.0, 3.0), (1.0,), 5.0, ("1", "2")],
)
def test_a_start_that_is_no_point_of_the_plane_is_refused_naming_it(start):
    """NaN and infinity failed in Fraction ('cannot convert NaN to integer ratio', an
    OverflowError for infinity), a third coordinate was dropped without a word."""
    world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    with pytest.raises(ValueError, match=r"start must be .* finite coordinates, got "):
        world.robot(start=start)


def test_a_start_of_rationals_integers_or_numpy_floats_is_taken_exactly():
    world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    for start in [(F(1, 3), 10**400), np.array([0.25, 0.5]), (np.float64(1), 2)]:
        robot = world.robot(start=start)
        assert world.position(robot) == (F(start[0]), F(start[1]))


def test_a_polling_step_for_the_exact_engine_is_refused_as_on_the_command_line():
    """``learn(L, delta=0.1)`` ran on the exact engine, the step ignored (the command line
    refuses ``--delta`` without ``--engine polling``)."""
    L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)])
    with pytest.raises(ValueError, match=r"delta = 0.1 is the polling engine's step"):
        World(L).robot(delta=0.1)
    with pytest.raises(ValueError, match="engine='polling'"):
        World(L).robot(engine="exact", delta=0.1)
    w = World(L)
    assert w.engine(w.robot(engine="polling", delta=0.1)) == {"name": "polling", "delta": 0.1}


def test_a_stop_is_asked_of_the_reading_on_the_motion_proposition_1_chose():
    """At an event where the policy turns, the reading just after the event is the one on
    the motion Proposition 1 decides, not on the old motion's continuation. TOWARD(LAST)
    slides along the bisector of l1 and l3 to their circumcenter with l2, where the policy
    turns to TOWARD(l3), and l3 is first from the first point of that segment on: the stop
    "l3 first" holds there, so the run ends at the circumcenter (it drove on to l3). Found
    by a fuzz of user-written policies against an exact brute force."""
    from distorder.robot import When

    L = Landmarks.from_points([(7, 0), (0, 7), (-11, -7)])
    world = World(L)
    S = ["l1", "l2", "l3"]

    def policy(r):
        return TOWARD("l3") if r.first == "l3" else TOWARD(r.last_of(S))

    for keep in (True, False):
        robot = world.robot((F(7, 2), F(7, 2)), keep_trajectory=keep)
        r = robot.run(policy, When(lambda r: r.first == "l3"), track=S)
        assert world.position(robot) == exact_circumcenter(L, *S)
        assert r.equidistant(*S)
