"""The bounded-polling-rate engine justifies Proposition 1 and converges to the exact engine."""

from __future__ import annotations

import contextlib
import math
import random
from fractions import Fraction as F

import pytest

from distorder.robot import AWAY, TOWARD, Equidistant, MotionError, Slide
from distorder.world import Budget, World
from distorder.world.landmarks import Landmarks, generate
from distorder.world.sensors import FlipSensor, RSSISensor


def _unit(v):
    n = math.hypot(*v)
    return v[0] / n, v[1] / n


def _bisector_situations(count: int, seed: int):
    """Random landmark pairs (a, b), a third landmark c, a point q on their bisector and a
    policy on each side, drawn until both sides point outward with a clear projection."""
    rng = random.Random(seed)
    prims = ("toward", "away")
    while count:
        pts = [(rng.uniform(0, 10), rng.uniform(0, 10)) for _ in range(3)]
        L = Landmarks.from_points(pts, labels="abc")
        (ax, ay), (bx, by), _ = pts
        t = F(rng.randint(-300, 300), 100)
        A, B = (tuple(map(F, p)) for p in pts[:2])
        qx = ((A[0] + B[0]) / 2 - t * (B[1] - A[1]), (A[1] + B[1]) / 2 + t * (B[0] - A[0]))
        q = (float(qx[0]), float(qx[1]))
        p1 = (rng.choice(prims), rng.choice("bc"))  # policy where a is closer
        p2 = (rng.choice(prims), rng.choice("ac"))  # policy where b is closer

        def vec(p, L=L, q=q):
            x, y = L[p[1]]
            v = (x - q[0], y - q[1])
            return v if p[0] == "toward" else (-v[0], -v[1])

        n = (bx - ax, by - ay)
        d1, d2 = _unit(vec(p1)), _unit(vec(p2))
        out1 = n[0] * d1[0] + n[1] * d1[1] > 0.2 * math.hypot(*n)
        out2 = n[0] * d2[0] + n[1] * d2[1] < -0.2 * math.hypot(*n)
        tan = _unit((-n[1], n[0]))
        proj = tan[0] * (d1[0] + d2[0]) + tan[1] * (d1[1] + d2[1])
        if not (out1 and out2 and abs(proj) > 0.2):
            continue
        count -= 1
        yield L, qx, p1, p2, tan, proj


def test_polling_motion_along_the_bisector_follows_proposition_1():
    checked = 0
    for L, qx, p1, p2, tan, proj in _bisector_situations(60, seed=3):
        q = (float(qx[0]), float(qx[1]))
        prim = {"toward": TOWARD, "away": AWAY}

        def policy(r, p1=p1, p2=p2, prim=prim):
            p = p1 if r.closer("a", "b") else p2
            return prim[p[0]](p[1])

        # the exact engine slides, in the direction of the projection's sign
        world = World(L, check=False)
        exact = world.robot(start=qx)  # exactly on the bisector
        with contextlib.suppress(MotionError):  # it may end by escaping or coming to rest
            exact.run(policy, lambda r: False, track=["a", "b", "c"])
        first = world.record(exact).trajectory[0]
        assert isinstance(first.motion, Slide)
        # the polling robot zig-zags across the bisector and drifts the same way
        delta = 1e-3
        poll = world.robot(start=q, engine="polling", delta=delta)
        steps = {"n": 0}

        def stop(r, steps=steps):
            steps["n"] += 1
            return steps["n"] > 400

        poll.run(policy, stop, track=["a", "b", "c"])
        end = world.position(poll)
        moved = (float(end[0]) - q[0]) * tan[0] + (float(end[1]) - q[1]) * tan[1]
        assert math.copysign(1, moved) == math.copysign(1, proj)
        assert abs(moved) > 50 * delta  # it really drifts, it does not just chatter
        # and stays within a few steps of the bisector
        (ax, ay), (bx, by) = L["a"], L["b"]
        off = abs(
            math.hypot(float(end[0]) - ax, float(end[1]) - ay)
            - math.hypot(float(end[0]) - bx, float(end[1]) - by)
        )
        assert off < 4 * delta
        checked += 1
    assert checked == 60


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_polling_paths_converge_to_the_exact_path(seed):
    from distorder.robot.strategies.paper import angle_type, circumcenter

    L = generate(6, seed=seed)
    world = World(L)
    a, b, c = L.labels[:3]
    exact = world.robot(start=(5.0, 5.0))
    circumcenter(exact, a, b, c)
    target = world.position(exact)
    ex_pts = world.trajectory_points(world.record(exact))
    errors, dists = [], []
    for delta in (0.5, 0.05, 0.005):
        poll = world.robot(start=(5.0, 5.0), engine="polling", delta=delta)
        circumcenter(poll, a, b, c)
        end = world.position(poll)
        errors.append(math.hypot(float(end[0] - target[0]), float(end[1] - target[1])))
        pts = world.trajectory_points(world.record(poll))
        # directed Hausdorff distance from the polling path's vertices to the exact polyline
        dists.append(max(_dist_to_polyline(p, ex_pts) for p in pts))
    assert errors[-1] < errors[0] and errors[-1] < 20 * 0.005
    assert dists[-1] < dists[0] and dists[-1] < 20 * 0.005
    # at the finest step Algorithm 1 decides the angle types the exact engine decides
    poll = world.robot(start=(5.0, 5.0), engine="polling", delta=0.005)
    for X, Y, Z in ((b, a, c), (a, b, c), (a, c, b)):
        assert angle_type(poll, X, Y, Z) == angle_type(exact, X, Y, Z)


def _dist_to_polyline(p, pts) -> float:
    best = math.inf
    for (x1, y1), (x2, y2) in zip(pts[:-1], pts[1:], strict=True):
        dx, dy = x2 - x1, y2 - y1
        L2 = dx * dx + dy * dy
        t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - x1) * dx + (p[1] - y1) * dy) / L2))
        best = min(best, math.hypot(p[0] - x1 - t * dx, p[1] - y1 - t * dy))
    return best


def test_polling_readings_are_exact_at_sampled_points():
    from .conftest import true_reading

    L = generate(12, seed=4)
    world = World(L)
    robot = world.robot(engine="polling", delta=0.7)
    robot.toward("l3")
    robot.toward("l5", until=Equidistant("l3", "l5"))
    for v in world.record(robot).trajectory:
        assert v.at == true_reading(L, world.vertex_point(v))
    assert world.position(robot) != tuple(map(F, L["l5"]))


def test_polling_away_into_empty_space_is_an_error():
    from distorder.robot import EscapeError

    L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (1.0, 3.0)], labels="abc")
    world = World(L)
    robot = world.robot(start=(1.0, 1.0), engine="polling", delta=0.05)
    with pytest.raises(EscapeError, match="AWAY"):
        robot.away("b", until=lambda r: r.first == "b")
    # it said so after a bounded stretch of travel, not after a budget ran out
    assert 64 * 0.05 <= world.path_length(robot) < 100


@pytest.mark.parametrize("scale", [1e-200, 1e-100, 1.0, 1e100, 1e200])
def test_polling_readings_are_exact_at_every_magnitude(scale):
    from .conftest import true_reading

    L = Landmarks.from_points([(x * scale, y * scale) for x, y in generate(12, seed=4).points()])
    world = World(L, check=False)
    robot = world.robot(start=L.labels[0], engine="polling", delta=0.7 * scale)
    robot.toward("l3")
    robot.toward("l5", until=Equidistant("l3", "l5"))
    traj = world.record(robot).trajectory
    assert len(traj) > 10
    for v in traj:
        assert v.at == true_reading(L, world.vertex_point(v))


def test_polling_step_below_float_resolution_is_a_clear_error():
    L = Landmarks.from_points([(1e20, 0.0), (1e20 + 4e6, 0.0), (1e20 + 1e6, 3e6)], labels="abc")
    robot = World(L).robot(start="a", engine="polling", delta=1.0)  # ulp(1e20) = 16384
    with pytest.raises(MotionError, match="does not move the robot"):
        robot.toward("b")


def test_a_correct_slide_at_a_fine_delta_is_within_the_default_budget(monkeypatch):
    """A slide along a bisector meets about one event per step (the polled order of the two
    flips at nearly every poll), so the default event budget covers the same travel at
    every delta: a slide that fits it at the default delta fits it at a tenth of it."""
    from distorder.robot import BudgetError, Rest
    from distorder.world.engine.base import Budget

    monkeypatch.setattr(Budget, "BASE", 3000)
    w = World(Landmarks.from_points([(0, 0), (4, 0), (2.7, 9)], labels="abc"))

    def farther(r):
        return TOWARD("b") if r.closer("a", "b") else TOWARD("a")

    events = []
    for step in (w.default_delta, w.default_delta / 10):
        robot = w.robot(start=(2.3, -30), engine="polling", delta=step)
        robot.run(farther, Rest(), track=("a", "b"))
        events.append(robot.counters.sensor_events)
    assert events[0] < Budget.BASE < events[1]  # the fine slide met more than the base
    robot = w.robot(start=(2.3, -30), engine="polling", delta=w.default_delta / 10, budget=Budget())
    with pytest.raises(BudgetError):  # an unscaled budget ends the same correct slide
        robot.run(farther, Rest(), track=("a", "b"))


@pytest.mark.parametrize(("seed", "delta"), [(22, 20.0), (14, 18.78)])
def test_the_walk_misled_by_a_coarse_delta_stops_with_a_reason(seed, delta):
    """A walk on the polling engine whose stops are so far from the points it means that its
    readings contradict each other stops, with a ContradictionError naming the test it would
    repeat, instead of repeating it forever without moving (seen at these deltas, about a
    tenth of the extent (width plus height), on these sets: the side test of a landmark across an
    edge came back to the same reading, which is remembered; the stops' refinement places
    stops within delta / 512, but a slide's straight legs are still delta long). With exact
    readings a test never repeats (Facts 3-5)."""
    import signal

    from distorder.robot import ContradictionError
    from distorder.robot.strategies import learn

    world = World(generate(30, seed=seed))
    robot = world.robot(keep_trajectory=False, engine="polling", delta=delta)

    def hung(*_):  # pragma: no cover - only if the walk loops again
        raise AssertionError(f"the walk at delta={delta} ran for 60 s")

    old = signal.signal(signal.SIGALRM, hung)
    signal.alarm(60)
    try:
        with pytest.raises(ContradictionError, match="contradict each other"):
            learn(robot, "walk")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def test_a_path_budget_leaves_the_robot_where_it_polled_with_that_reading():
    """The robot stepped, then the budget raised, and the point was recorded with the
    reading of the poll before it (l1 < l2 where l2 was nearer)."""
    from distorder.robot import BudgetError

    from .conftest import true_reading

    L = Landmarks.from_points([(0, 0), (4, 0), (1, 3)])
    world = World(L)
    robot = world.robot("l1", engine="polling", delta=0.3, budget=Budget(max_path=2.0))
    with pytest.raises(BudgetError):
        robot.toward("l2")
    last = world.record(robot).trajectory[-1]
    assert world.vertex_point(last) == world.position(robot)
    assert last.at == true_reading(L, world.vertex_point(last))
    assert world.path_length(robot) <= 2.0


@pytest.mark.parametrize(
    "sensor", [FlipSensor(p=0.05, seed=1), RSSISensor(sigma=2.0, seed=1)], ids=["flip", "rssi"]
)
def test_noisy_away_into_empty_space_ends_and_the_policy_never_sees_the_truth(sensor):
    """Under a noisy sensor the engine asked the strategy's policy about the noise-free
    reading (to decide that AWAY would go on forever), so a policy could keep it: a free
    exact reading. Now it is asked of noisy readings only, and the run still ends."""
    from distorder.robot import EscapeError

    L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (1.0, 3.0)], labels="abc")
    world = World(L, sensor=sensor)
    robot = world.robot(start=(1.0, 1.0), delta=0.05, budget=Budget())
    seen = []

    def policy(r):
        seen.append(r)
        return AWAY("b")

    with pytest.raises(EscapeError, match="AWAY"):
        robot.run(policy, None, track=("a", "b", "c"))
    steps = round(world.path_length(robot) / 0.05)
    assert steps >= 64
    assert len(seen) == steps + 1  # asked once a poll (the truth made one more every 64)


@pytest.mark.parametrize("seed", range(20))
def test_a_two_label_stop_is_refined_to_just_past_the_midpoint(seed):
    """PollingEngine.PAIR_LEVELS: "TOWARD(b) until a and b are equidistant", from a, on the
    ideal sensor, ends on b's side of their bisector (the switch the stop asks for), within
    ``delta / REFINE**PAIR_LEVELS`` of it along the line, not within ``delta`` as an
    unrefined poll does. Checked in exact rationals from the world's position."""
    from distorder.world.engine.polling import PollingEngine

    rng = random.Random(seed)
    pts = [(rng.uniform(0, 100), rng.uniform(0, 100)) for _ in range(3)]
    L = Landmarks.from_points(pts)
    a, b = L.labels[0], L.labels[1]
    w = World(L, check=False)
    delta = rng.choice([0.05, 0.3, 1.0])
    robot = w.robot(a, engine="polling", delta=delta, keep_trajectory=False)
    robot.toward(b, until=Equidistant(a, b), track=(a, b))
    x, y = w.position(robot)
    (ax, ay), (bx, by) = (tuple(map(F, p)) for p in pts[:2])
    gap = ((x - ax) ** 2 + (y - ay) ** 2) - ((x - bx) ** 2 + (y - by) ** 2)
    assert gap >= 0  # past (or on) the bisector: b no farther than a
    # along the line from a to b, the bisector is crossed at t = 1/2 of |ab|
    ab = math.dist(pts[0], pts[1])
    past = float(gap) / (2 * ab)  # signed distance from the bisector, exactly scaled
    assert past <= 1.01 * delta / PollingEngine.REFINE**PollingEngine.PAIR_LEVELS
