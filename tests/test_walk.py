"""The walk strategy: each of its facts, and the exact result with linearly many navigations."""

from __future__ import annotations

import itertools
import math
import random
from fractions import Fraction as F

import pytest
from hypothesis import given, settings

from distorder.landmarks import generate
from distorder.predicates import incircle, orient
from distorder.strategies import learn
from distorder.strategies.navigate import Navigator
from distorder.strategies.walk import across, descend, first_triangle
from distorder.verify import true_hull, true_triangles
from distorder.world import World

from .conftest import landmark_sets


def side(L, a, b, p) -> int:
    return orient(L[a], L[b], L[p])


def inside_circle(L, a, b, c, d) -> bool:
    return orient(L[a], L[b], L[c]) * incircle(L[a], L[b], L[c], L[d]) > 0


@given(landmark_sets(min_n=3, max_n=9))
def test_fact1_second_label_at_a_landmark_is_a_delaunay_neighbour(L):
    world = World(L)
    edges = {tuple(sorted(e)) for t in true_triangles(L) for e in itertools.combinations(t, 2)}
    for a in L.labels:
        robot = world.robot(start=a)
        b = robot.sense().order[1]
        d = {x: (F(L[x][0]) - F(L[a][0])) ** 2 + (F(L[x][1]) - F(L[a][1])) ** 2 for x in L.labels}
        assert d[b] == min(v for x, v in d.items() if x != a)
        assert tuple(sorted((a, b))) in edges


@settings(max_examples=25)
@given(landmark_sets(min_n=4, max_n=8))
def test_fact2_inside_test_at_a_circumcenter(L):
    nav = Navigator(World(L).robot())
    for a, b, c in itertools.combinations(L.labels, 3):
        got = set(nav.inside(a, b, c))
        want = {d for d in L.labels if d not in (a, b, c) and inside_circle(L, a, b, c, d)}
        assert got == want


def _delaunay_edge_cases(L):
    tris = true_triangles(L)
    for t in tris:
        for a, b in itertools.combinations(t, 2):
            (c,) = set(t) - {a, b}
            yield a, b, c


@settings(max_examples=20)
@given(landmark_sets(min_n=4, max_n=9))
def test_facts3_and_4_side_test_and_elimination(L):
    nav = Navigator(World(L).robot())
    for a, b, c in _delaunay_edge_cases(L):
        for d in L.labels:
            if d in (a, b, c):
                continue
            r = nav.circumcenter(a, b, d)
            same_side = side(L, a, b, d) == side(L, a, b, c)
            assert r.closer(c, a) == same_side  # Fact 3
            if same_side:  # Fact 4
                assert all(side(L, a, b, w) == side(L, a, b, c) for w in nav.inside(a, b, d))
            else:  # Fact 5's premise: the inside of circle(ABD) is on the far side
                assert all(side(L, a, b, w) != side(L, a, b, c) for w in nav.inside(a, b, d))


@settings(max_examples=20)
@given(landmark_sets(min_n=4, max_n=10))
def test_facts5_and_6_descent_finds_the_neighbour_and_hull_edges_are_recognised(L):
    nav = Navigator(World(L).robot())
    tris = set(true_triangles(L))
    hull = true_hull(L)
    hull_edges = {tuple(sorted(e)) for e in zip(hull, hull[1:] + hull[:1], strict=True)}
    for a, b, c in _delaunay_edge_cases(L):
        other = [t for t in tris if a in t and b in t and c not in t]
        got = across(nav, a, b, c)
        if tuple(sorted((a, b))) in hull_edges:
            assert got is None and not other
        else:
            assert [got] == other
            far = [
                d for d in L.labels if d not in (a, b, c) and side(L, a, b, d) != side(L, a, b, c)
            ]
            assert descend(nav, a, b, random.Random(0).choice(far)) == other[0]


def test_first_triangle_is_delaunay():
    for seed in range(10):
        L = generate(25, seed=seed)
        nav = Navigator(World(L).robot(start=(seed * 7.0, -20.0)))
        assert first_triangle(nav) in set(true_triangles(L))


def test_fact8_nothing_is_measured_twice():
    L = generate(60, seed=2)
    robot = World(L).robot()
    res = learn(robot, "walk")
    assert res.counters["navigations"] == len(res.memory)  # one navigation per new triple
    names = [name for name, _, _ in robot.record.navigations]
    assert len(names) == len(set(names))


SETS = [
    (layout, n, seed)
    for layout in ("uniform", "clustered", "circle")
    for n, seed in ((5, 1), (12, 2), (30, 3), (80, 4), (150, 5))
]


@pytest.mark.parametrize("layout, n, seed", SETS)
def test_walk_learns_exactly_the_qhull_triangulation(layout, n, seed):
    L = generate(n, seed=seed, layout=layout)
    res = learn(World(L).robot(keep_trajectory=False), "walk")
    assert res.triangles == true_triangles(L)
    per = res.counters["navigations"] / len(res.triangles)
    # linear, not cubic: a handful of navigations per triangle (C(n, 3) / triangles for the
    # paper's strategy is 1,420 at n = 150)
    assert per < (12 if layout == "circle" else 6), per


def test_walk_on_a_perturbed_grid_and_from_any_start():
    # a city-block layout: a grid nudged off its many collinear and cocircular quadruples
    rng = random.Random(3)
    pts = [
        (10.0 * i + rng.uniform(-0.4, 0.4), 10.0 * j + rng.uniform(-0.4, 0.4))
        for i in range(9)
        for j in range(7)
    ]
    from distorder.landmarks import Landmarks, validate

    L = validate(Landmarks.from_points(pts))
    world = World(L)
    truth = true_triangles(L)
    for start in ((-100.0, 3.0), (45.0, 31.0), L.labels[17]):
        assert learn(world.robot(start=start, keep_trajectory=False), "walk").triangles == truth


def test_walk_navigations_grow_linearly():
    counts = {}
    for n in (50, 200):
        L = generate(n, seed=7)
        counts[n] = learn(World(L).robot(keep_trajectory=False), "walk").counters["navigations"]
    assert counts[200] < 6 * counts[50]  # cubic growth would be 64x
    assert counts[50] < math.comb(50, 3) / 20


@pytest.mark.parametrize("layout, n", [("uniform", 1000), ("clustered", 500)])
def test_walk_at_scale(layout, n):
    L = generate(n, seed=11, layout=layout)
    res = learn(World(L).robot(keep_trajectory=False), "walk")
    assert res.triangles == true_triangles(L)
