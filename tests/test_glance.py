"""A glance (Robot.glance): the reading just after the robot begins a motion, read without
moving. Checked against exact rational geometry: the order at a point of the motion before
its first event, found by solving for every pair's tie along it in fractions (not the
code under test), and the robot's position, path and counts after it."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from distorder.robot import AWAY, TOWARD, MotionError, Reading, UntrackedError
from distorder.world import World
from distorder.world.landmarks import Landmarks

from .test_slides import SMALL_SETS, Point, _center, _dist2, _mid, _points, _triples


def _order_at(P: dict[str, Point], labels: list[str], q: Point) -> list[list[str]]:
    """The labels grouped by equal exact distance from ``q``, nearest first."""
    d = {x: _dist2(q, P[x]) for x in labels}
    out: list[list[str]] = []
    for x in sorted(labels, key=d.__getitem__):
        if out and d[out[-1][0]] == d[x]:
            out[-1].append(x)
        else:
            out.append([x])
    return [sorted(g) for g in out]


def _just_after(P: dict[str, Point], labels: list[str], p: Point, d: Point) -> Point:
    """A point of the segment ``p + s d`` (``0 < s <= 1/2``) before the first tie of two
    tracked landmarks that are not tied on all of it: along the segment
    ``|p + s d - x|^2 - |p + s d - y|^2`` is linear in ``s``, so each pair has one root."""
    first = Fraction(1)
    for i, x in enumerate(labels):
        for y in labels[i + 1 :]:
            g0 = _dist2(p, P[x]) - _dist2(p, P[y])
            g1 = 2 * ((p[0] - P[x][0]) * d[0] + (p[1] - P[x][1]) * d[1]) - 2 * (
                (p[0] - P[y][0]) * d[0] + (p[1] - P[y][1]) * d[1]
            )
            if g1 != 0 and -g0 / g1 > 0:
                first = min(first, -g0 / g1)
    s = first / 2
    return p[0] + s * d[0], p[1] + s * d[1]


def _groups(r: Reading) -> list[list[str]]:
    return [sorted(g) for g in r.groups()]


@settings(max_examples=120, deadline=None)
@given(SMALL_SETS, st.data())
def test_a_glance_reads_the_order_just_after_the_motion_begins_and_does_not_move(L, data):
    # from a point where landmarks are tied (a circumcenter, a midpoint) or any landmark,
    # TOWARD or AWAY any landmark, tracking any of them with it: the exact order at a point
    # of the motion before its first event; the robot where it was, no path, no event, no
    # run, primitive or slide, one glance more
    P = _points(L)
    labels = list(L.labels)
    where = data.draw(st.sampled_from(["center", "midpoint", "landmark"]))
    if where == "center":
        a, b, c = data.draw(st.sampled_from(_triples(L)))
        p = _center(P[a], P[b], P[c])
    elif where == "midpoint":
        a, b = data.draw(st.permutations(labels))[:2]
        p = _mid(P[a], P[b])
    else:
        p = P[data.draw(st.sampled_from(labels))]
    X = data.draw(st.sampled_from(labels))
    kind = data.draw(st.sampled_from(["toward", "away"]))
    track = sorted(set(data.draw(st.lists(st.sampled_from(labels), min_size=1))) | {X})
    world = World(L)
    robot = world.robot(start=p, keep_trajectory=False)
    before = robot.counters
    d = (P[X][0] - p[0], P[X][1] - p[1])
    if d == (0, 0):  # at X: TOWARD does not start, AWAY is undefined
        if kind == "away":
            with pytest.raises(MotionError):
                robot.glance(AWAY(X), track=track)
            return
        assert _groups(robot.glance(TOWARD(X), track=track)) == _order_at(P, track, p)
        return
    if kind == "away":
        d = (-d[0], -d[1])
    r = robot.glance(TOWARD(X) if kind == "toward" else AWAY(X), track=track)
    assert _groups(r) == _order_at(P, track, _just_after(P, track, p, d))
    assert world.position(robot) == p and world.path_length(robot) == 0
    after = robot.counters
    assert (after.sensor_events, after.runs, after.primitives, after.slides) == (
        before.sensor_events,
        before.runs,
        before.primitives,
        before.slides,
    )
    assert after.glances == before.glances + 1


def test_a_glance_along_a_slide_keeps_the_tie_it_slides_on():
    # at the center O of l1 l2 l3, obtuse at l3: a glance along the slide toward the
    # midpoint of l1 l2 (TOWARD the farther of the two, Proposition 1) keeps l1 and l2 tied
    # and has l3 inside the circle through them just after O; counted as a glance
    L = Landmarks.from_points([(0, 0), (10, 0), (4, 1), (3, 9)])
    P = _points(L)
    o = _center(P["l1"], P["l2"], P["l3"])
    world = World(L)
    robot = world.robot(start=o, keep_trajectory=False)

    def farther(r: Reading) -> object:
        return TOWARD("l2") if r.closer("l1", "l2") else TOWARD("l1")

    r = robot.glance(farther, track=("l1", "l2", "l3"))  # type: ignore[arg-type]
    assert r.equidistant("l1", "l2") and r.closer("l3", "l1")
    assert world.position(robot) == o and robot.counters.glances == 1
    assert robot.counters.slides == robot.counters.primitives == 0


def test_a_glance_needs_its_target_tracked():
    robot = World(Landmarks.from_points([(0, 0), (10, 0), (4, 1)])).robot()
    with pytest.raises(UntrackedError):
        robot.glance(TOWARD("l3"), track=("l1", "l2"))


def test_a_polling_glance_reads_one_step_along_and_goes_back():
    # the polling robot reads at its first poll, a step along the motion, and comes back:
    # where it stood, a path of two steps
    L = Landmarks.from_points([(0, 0), (10, 0), (4, 1), (3, 9)])
    world = World(L)
    robot = world.robot(start=(5, 5), engine="polling", delta=0.5)
    at = world.position(robot)
    r = robot.glance(TOWARD("l4"))
    assert world.position(robot) == at
    assert world.path_length(robot) == pytest.approx(1.0) and robot.counters.glances == 1
    u = 20**0.5  # the step of 0.5 toward l4 = (3, 9) from (5, 5), along (-2, 4)
    there = world.robot(start=(5 - 1 / u, 5 + 2 / u))  # exact, at the polled point
    assert r.order == there.sense().order


def test_a_glance_through_the_noisy_guard_is_the_inner_robots_and_counts_as_a_run():
    from distorder.robot import Robot
    from distorder.robot.strategies.noisy import Guard

    L = Landmarks.from_points([(0, 0), (10, 0), (4, 1), (3, 9)])
    world = World(L)
    inner = world.robot(start=(5, 5))
    guard = Guard(inner, max_navigations=4)
    outer = Robot(guard)
    r = outer.glance(TOWARD("l4"), track=("l1", "l2", "l4"))
    assert r.order == inner.sense(("l1", "l2", "l4")).order  # no ties there: as it stands
    assert guard.runs == 1 and world.position(inner) == (5, 5)
