"""The patrol drive: laps of hull(W) with TOWARD alone; the world checks the loop."""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from distorder.robot.strategies import learn
from distorder.robot.strategies.drive import drive_patrol
from distorder.robot.strategies.patrol import patrol_walk
from distorder.world import World, generate
from distorder.world.drive import check_laps
from distorder.world.verify import true_hull


@pytest.mark.slow
@settings(max_examples=15, deadline=None)
@given(n=st.integers(8, 25), seed=st.integers(0, 10_000), laps=st.integers(1, 3))
def test_every_protected_landmark_stays_inside_every_lap(n, seed, laps):
    L = generate(n, seed=seed)
    inner = sorted(set(L.labels) - set(true_hull(L)))
    M = random.Random(seed).sample(inner, min(2, len(inner)))
    world = World(L)
    robot = world.robot()
    res = learn(robot, "walk")
    if not M:  # every landmark on the hull: patrol the hull itself around nothing
        cycle = res.hull
    else:
        _, cycle = patrol_walk(robot, res, M)
    before = world.path_length(robot)
    legs = drive_patrol(robot, cycle, laps)
    assert legs == 1 + laps * len(cycle)
    check = check_laps(world, robot, cycle, laps, M)
    assert check.inside and check.laps == laps, check
    total = world.path_length(robot) - before
    assert check.lap_length * laps <= total + 1e-6 * (1 + total)


def test_a_loop_that_misses_a_landmark_is_caught():
    L = generate(20, seed=3)
    world = World(L)
    robot = world.robot()
    hull = true_hull(L)
    inner = sorted(set(L.labels) - set(hull))
    drive_patrol(robot, hull[:3], 1)  # a triangle of three hull vertices
    check = check_laps(world, robot, hull[:3], 1, inner)
    outside = [m for m in inner if any(m in f for f in check.failures)]
    assert not check.inside and outside


def test_bad_cycles_are_refused():
    robot = World(generate(6, seed=1)).robot()
    with pytest.raises(ValueError, match="three"):
        drive_patrol(robot, ["l1", "l2"], 1)
    with pytest.raises(ValueError, match="laps"):
        drive_patrol(robot, ["l1", "l2", "l3"], 0)


@pytest.mark.parametrize("e", [-250, -160, 0, 160, 250])
def test_the_lap_length_is_right_at_every_magnitude(e):
    """A lap's length squared its sides in floats: beyond about 1e154 ``OverflowError`` (a
    traceback from ``patrol --laps``), below about 1e-154 a lap of length 0."""
    from fractions import Fraction

    from distorder.world.landmarks import Landmarks

    s = 10.0**e
    P = {"a": (-8 * s, -3 * s), "b": (9 * s, -1 * s), "c": (1 * s, 7 * s), "m": (0.2 * s, 0.3 * s)}
    world = World(Landmarks(tuple(P), [P[k] for k in P]))
    robot = world.robot("a")
    cycle = ["a", "b", "c"]
    drive_patrol(robot, cycle, 1)
    check = check_laps(world, robot, cycle, 1, ["m"])
    exact = 0.0
    for u, v in zip(cycle, [*cycle[1:], cycle[0]], strict=True):
        (ux, uy), (vx, vy) = (tuple(map(Fraction, P[k])) for k in (u, v))
        exact += float(((vx - ux) ** 2 + (vy - uy) ** 2) / Fraction(s) ** 2) ** 0.5 * s
    assert check.inside and check.lap_length == pytest.approx(exact, rel=1e-12)
