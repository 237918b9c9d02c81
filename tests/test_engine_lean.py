"""The exact engine's lean paths give what its general loop gives, and the truth.

Runs among at most four tracked landmarks with no trajectory kept take lean paths: one
primitive is computed at once (every crossing up front), Proposition 1 at one tied pair
skips the general enumeration, and a policy is asked once per preimage in a run. Each is
checked here against the general loop (``SMALL = 0`` turns the lean paths off) and against
the exact rational brute force of ``conftest.true_reading``.
"""

from __future__ import annotations

from fractions import Fraction as F
from itertools import permutations

from hypothesis import assume, given
from hypothesis import strategies as st

from distorder.robot import AWAY, TOWARD, Equidistant, MotionError, Reading
from distorder.world import Landmarks, World

from .conftest import grid, landmark_sets, points, true_reading

# float coordinates, and small integers (where bisectors, directions and crossings coincide)
small_sets = st.one_of(
    landmark_sets(min_n=3, max_n=4), landmark_sets(min_n=3, max_n=4, values=grid)
)

steps = st.lists(
    st.tuples(
        st.integers(0, 3),
        st.integers(0, 3),
        st.sampled_from(["toward", "away", "acute", "obtuse"]),
        st.booleans(),
    ),
    min_size=1,
    max_size=6,
)


def _drive(L, start, plan, small):
    """Run ``plan`` (targets, kinds, stops) among the first four landmarks: every reading
    returned or error raised, every position, the counters and the path length."""
    world = World(L)
    robot = world.robot(start=start, keep_trajectory=False)
    if not small:
        world._body(robot).SMALL = 0
    tracked = tuple(L.labels[:4])
    a, b, c = tracked[:3]
    seen = []
    for i, j, kind, stop in plan:
        x, y = tracked[i % len(tracked)], tracked[j % len(tracked)]
        until = Equidistant(x, y) if stop and x != y else None
        try:
            if kind == "toward":
                got = robot.toward(x, until=until, track=tracked)
            elif kind == "away":
                got = robot.away(x, until=until, track=tracked)
            elif kind == "acute":  # Algorithm 3's policy
                got = robot.run(
                    lambda r: TOWARD(r.last_of((a, b, c))), Equidistant(a, b, c), track=tracked
                )
            else:  # Algorithm 4's policy, with x in the middle

                def policy(r: Reading, x: str = x) -> object:
                    others = [v for v in (a, b, c) if v != x] or [a, b]
                    if all(r.closer(x, v) for v in others):
                        return AWAY(x)
                    return TOWARD(r.last_of((a, b, c)))

                got = robot.run(policy, Equidistant(a, b, c), track=tracked)
            seen.append(got)
            p = world.position(robot)
            assert got == true_reading(L, p, list(tracked))  # the truth, by brute force
        except MotionError as e:
            seen.append(f"{type(e).__name__}: {e}")
        seen.append(world.position(robot))
    return seen, robot.counters.as_dict(), world.path_length(robot)


@given(
    st.one_of(landmark_sets(min_n=3, max_n=6), landmark_sets(min_n=3, max_n=6, values=grid)),
    st.one_of(points, st.tuples(grid, grid)),
    steps,
)
def test_lean_runs_agree_with_the_general_loop_and_the_truth(L, start, plan):
    assert _drive(L, start, plan, small=True) == _drive(L, start, plan, small=False)


def test_three_swaps_at_a_circumcenter_are_one_sensor_event():
    # from (4, 2) toward a the robot crosses the circumcenter (2, 1) of a, b, c at s = 1/2,
    # where all three pairs swap at once: one change of reading, not three
    L = Landmarks.from_points([(0, 0), (4, 0), (0, 2)], labels="abc")
    for small in (True, False):
        world = World(L)
        robot = world.robot(start=(4, 2), keep_trajectory=False)
        if not small:
            world._body(robot).SMALL = 0
        assert robot.toward("a").order == ("a", "c", "b")
        assert robot.counters.sensor_events == 1
        robot = world.robot(start=(4, 2), keep_trajectory=False)
        assert str(robot.toward("a", until=Equidistant("b", "c"))) == "a = b = c"
        assert world.position(robot) == (2, 1)
        assert robot.counters.sensor_events == 1


@given(small_sets, st.data())
def test_a_lean_toward_lands_on_its_landmark_and_a_midpoint_exactly(L, data):
    x, y = data.draw(st.permutations(L.labels))[:2]
    world = World(L)
    robot = world.robot(start=x, keep_trajectory=False)
    r = robot.toward(y, until=Equidistant(x, y))
    (ax, ay), (bx, by) = L[x], L[y]
    assert world.position(robot) == ((F(ax) + F(bx)) / 2, (F(ay) + F(by)) / 2)
    assert r == true_reading(L, world.position(robot))
    assert robot.toward(x) == true_reading(L, (F(ax), F(ay)))
    assert world.position(robot) == (F(ax), F(ay))


# -- Proposition 1 at one tied pair ------------------------------------------------------------
def _pair_options(L, x, y, t, policy, check=True):
    """Proposition 1's options at the point ``t`` along the bisector of ``x`` and ``y``,
    by the pair path and by the general enumeration (None if the point has other ties)."""
    from distorder.world.engine.exact import _Choices, _Proposition1
    from distorder.world.frame import rank

    world = World(L, check=check)
    engine = world._body(world.robot(keep_trajectory=False))
    (ax, ay), (bx, by) = (tuple(map(F, L[v])) for v in (x, y))
    # a point of the bisector of x and y: the midpoint, moved t along the perpendicular
    X, Y, W = engine._frame.to_frame((ax + bx) / 2 - t * (by - ay), (ay + by) / 2 + t * (bx - ax))
    tr = engine._tracked_set(None)
    G = [(X - lx * W) ** 2 + (Y - ly * W) ** 2 for lx, ly in zip(tr.lx, tr.ly, strict=True)]
    order, ties = rank(G)
    if len(ties) != 1:
        return None
    choices = _Choices(policy, tr.labs, engine._index)

    def options(fast):
        p1 = _Proposition1(engine, (X, Y, W), tr, choices, order, ties)
        try:
            if fast:
                ((start, (u, v)),) = p1.groups
                p1.pair(start, u, v)
            else:
                p1.consistent()
                p1.slides()
        except MotionError as e:
            return str(e)
        return list(p1.options.items()), p1.cancel

    return options(True), options(False)


@given(small_sets, st.data(), st.fractions(min_value=-50, max_value=50, max_denominator=8))
def test_proposition1_at_one_tied_pair_matches_the_general_enumeration(L, data, t):
    labs = list(L.labels)
    x, y = data.draw(st.permutations(labs))[:2]
    # any policy: a primitive for each strict reading, drawn
    table = {
        o: data.draw(st.sampled_from([TOWARD(v) for v in labs] + [AWAY(v) for v in labs]))
        for o in permutations(labs)
    }
    got = _pair_options(L, x, y, t, lambda r: table[r.order])
    assume(got is not None)  # x and y tied, nothing else
    assert got[0] == got[1]


def test_proposition1_where_a_direction_follows_the_bisector():
    # c and d lie on the bisector of a and b (not in general position, which the engine
    # does not need): TOWARD(c) or AWAY(d) there keeps a and b tied, into neither side
    L = Landmarks.from_points([(-2, 0), (2, 0), (0, 3), (0, -5)], labels="abcd")
    policies = [lambda r, p=p: p for v in "abcd" for p in (TOWARD(v), AWAY(v))]
    policies += [lambda r: TOWARD(r.last_of("abc")), lambda r: AWAY(r.first)]
    for t in (F(1, 3), F(1, 5), F(-1, 7), F(2)):
        for policy in policies:
            got = _pair_options(L, "a", "b", t, policy, check=False)
            assert got is not None and got[0] == got[1]
