"""The walk strategy: each of its facts, and the exact result with linearly many navigations."""

from __future__ import annotations

import itertools
import math
import random
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull
from shapely.geometry import Polygon
from shapely.ops import unary_union

from distorder.robot.strategies import learn, patrol
from distorder.robot.strategies import walk as walk_module
from distorder.robot.strategies.navigate import Navigator
from distorder.robot.strategies.patrol import patrol_walk, without
from distorder.robot.strategies.result import triple as triple_of
from distorder.robot.strategies.walk import (
    WalkState,
    across,
    boundary_cycle,
    certify_hull,
    descend,
    first_triangle,
    known_sides,
)
from distorder.world import World
from distorder.world.landmarks import Landmarks, generate, validate
from distorder.world.predicates import incircle, orient
from distorder.world.verify import same_cycle, true_hull, true_triangles, verify_patrol

from .conftest import exact_circumcenter, grid, landmark_sets, mirrored_sets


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


@settings(max_examples=20)
@given(landmark_sets(min_n=4, max_n=10))
def test_fact11_the_diametral_circle_tells_sides(L):
    nav = Navigator(World(L).robot())
    for a, b, c in _delaunay_edge_cases(L):
        nav._midpoint(a, b, (a, b))
        _, far = known_sides(nav, a, b, c)
        m = nav.midpoints[frozenset((a, b))]
        inside = m.order[: min(m.position(a), m.position(b))]
        exact = {
            w
            for w in L.labels
            if w not in (a, b)
            and (F(L[w][0]) - (F(L[a][0]) + F(L[b][0])) / 2) ** 2
            + (F(L[w][1]) - (F(L[a][1]) + F(L[b][1])) / 2) ** 2
            < ((F(L[a][0]) - F(L[b][0])) ** 2 + (F(L[a][1]) - F(L[b][1])) ** 2) / 4
        }
        assert set(inside) == exact  # the reading at the midpoint is the diametral test
        if c in inside:  # obtuse at c: all inside on c's side
            assert all(side(L, a, b, w) == side(L, a, b, c) for w in inside)
        else:  # acute at c: all inside across ab, and one of them is offered for the descent
            assert all(side(L, a, b, w) != side(L, a, b, c) for w in inside)
            if inside:
                assert far is not None and side(L, a, b, far) != side(L, a, b, c)


@settings(max_examples=25)
@given(landmark_sets(min_n=5, max_n=11))
def test_fact7_the_descent_in_one_slide(L):
    world = World(L)
    robot = world.robot()
    nav = Navigator(robot)
    tris = set(true_triangles(L))
    for a, b, c in _delaunay_edge_cases(L):
        other = [t for t in tris if a in t and b in t and c not in t]
        far = [d for d in L.labels if d not in (a, b, c) and side(L, a, b, d) != side(L, a, b, c)]
        for d in far:
            if tuple(sorted((a, b, d))) in nav.memory:
                continue
            nav.circumcenter(a, b, d)
            before = robot.counters.navigations
            inside = nav.inside(a, b, d)
            end = nav.slide_out(a, b, d, track=len(L))
            if end is None:
                assert robot.counters.navigations == before  # nothing done
                continue
            assert inside and robot.counters.navigations == before + 1
            assert [end] == other  # the empty circle: the neighbour across ab
            (x,) = set(end) - {a, b}
            assert world.position(robot) == exact_circumcenter(L, a, b, x)
            assert not nav.inside(*end)


def test_fact7_slides_happen_and_keep_the_result_exact(monkeypatch):
    ends = []
    slide_out = Navigator.slide_out

    def counted(self, *args, **kwargs):
        end = slide_out(self, *args, **kwargs)
        ends.append(end)
        return end

    monkeypatch.setattr(Navigator, "slide_out", counted)
    # a robot that does not feel rest (Navigator's default): no crossing from the center
    # (Fact 14), whose slides back do most descents where the robot can rest
    made = []
    for seed in (1, 2):
        ends.clear()
        L = generate(200, seed=seed)
        world = World(L)
        robot = world.robot(keep_trajectory=False)
        nav = Navigator(robot)
        plan = WalkState(slides=True)
        triangles = walk_module.walk(nav, plan, plan.add(first_triangle(nav)))
        truth = set(true_triangles(L))
        assert triangles == truth
        for t in [e for e in ends if e is not None]:  # where the slide stopped: the circle's
            assert (t in truth) == (not nav.memory.inside(t))  # reading says if it is empty
            made.append(t)
    assert len(made) >= 5
    names = [name for name, _, _ in world.record(robot).navigations]
    assert len(names) == len(set(names)) == robot.counters.navigations


def _grown(tris, k, rng):
    """``k`` true triangles grown from a random one across shared edges (how the walk grows)."""
    tris = sorted(tris)
    got = [rng.choice(tris)]
    while len(got) < k:
        nxt = [t for t in tris if t not in got and any(len(set(t) & set(g)) == 2 for g in got)]
        got.append(rng.choice(nxt))
    return got


def _notched(tris, k, rng):
    """The true triangles less ``k`` of them, each taken from the current boundary."""
    got = set(tris)
    for _ in range(k):
        outer = {e for e in _edges_once(got)}
        at_edge = sorted(t for t in got if set(itertools.combinations(sorted(t), 2)) & outer)
        if len(at_edge) < 2:
            break
        got.discard(rng.choice(at_edge))
    return got


@settings(max_examples=25)
@given(landmark_sets(min_n=5, max_n=11), st.randoms(use_true_random=False))
def test_fact9_planarity_never_rules_out_the_true_neighbour(L, rng):
    truth = true_triangles(L)
    state = WalkState()
    for t in _grown(truth, rng.randint(1, len(truth)), rng):
        state.add(t)
    for (a, b), on in state.third.items():
        if len(on) != 1:
            continue
        (c,) = on
        other = [t for t in truth if a in t and b in t and c not in t]
        for t in other:
            (d,) = set(t) - {a, b}
            assert state.possible(a, b, d)
        # and what it rules out is truly impossible: an edge in two known triangles
        for d in L.labels:
            if d not in (a, b, c) and not state.possible(a, b, d):
                assert tuple(sorted((a, b, d))) not in truth


def _union_is_a_disk(L, tris):
    poly = unary_union([Polygon([L[v] for v in t]) for t in tris])
    if not isinstance(poly, Polygon) or poly.interiors:
        return False
    ring = list(poly.exterior.coords)[:-1]
    boundary = {v for e in _edges_once(tris) for v in e}
    return len(ring) == len(set(ring)) == len(boundary)


def _edges_once(tris):
    count = {}
    for t in tris:
        for e in itertools.combinations(sorted(t), 2):
            count[e] = count.get(e, 0) + 1
    return [e for e, m in count.items() if m == 1]


@settings(max_examples=30)
@given(landmark_sets(min_n=4, max_n=12), st.randoms(use_true_random=False))
def test_fact10_hull_certificate(L, rng):
    truth = set(true_triangles(L))
    nav = Navigator(World(L).robot())
    assert certify_hull(nav, truth) is True  # the whole triangulation is certified
    hull = true_hull(L)
    assert sorted(boundary_cycle(truth, L.labels)) == sorted(hull)
    if rng.random() < 0.5:
        part = set(_grown(truth, rng.randint(1, len(truth)), rng))
    else:
        part = _notched(truth, rng.randint(1, 3), rng)
    got = certify_hull(nav, part)
    premise = len({v for t in part for v in t}) == len(L) and _union_is_a_disk(L, part)
    if part == truth:
        assert got is True
    elif premise:  # a disk with every landmark: a reflex boundary vertex, a missing triangle
        assert got in truth - part  # never True for an incomplete one: a triangle it lacks
    else:  # the premise fails: a landmark missing, or not a simple disk
        assert got is None


def test_fact10_angle_test_matches_exact_orientation():
    # every boundary vertex of a partial disk: reflex by the robot iff reflex by orient()
    L = generate(40, seed=4)
    truth = set(true_triangles(L))
    rng = random.Random(1)
    checked = 0
    for _ in range(30):
        part = _notched(truth, rng.randint(1, 4), rng)
        if len({v for t in part for v in t}) < len(L) or not _union_is_a_disk(L, part):
            continue
        nav = Navigator(World(L).robot(keep_trajectory=False))
        got = certify_hull(nav, part)
        cycle = boundary_cycle(part, L.labels)
        poly = Polygon([L[v] for v in cycle])
        sign = 1 if poly.exterior.is_ccw else -1
        reflex = [
            v
            for i, v in enumerate(cycle)
            if sign * orient(L[cycle[i - 1]], L[v], L[cycle[(i + 1) % len(cycle)]]) < 0
        ]
        assert (got is True) == (not reflex)
        checked += 1
    assert checked >= 10


def convex_position_sets(n: int, seed: int) -> dict[str, Landmarks]:
    """Points on a parabola and the vertices of a random convex polygon."""
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-1.0, 1.0, n))
    angles = np.sort(rng.uniform(0.0, 2 * math.pi, n))
    radius = rng.uniform(40.0, 60.0)
    # a convex polygon: points on a circle pushed inward a little at random, then hulled
    pts = np.column_stack([np.cos(angles), np.sin(angles)]) * radius
    pts *= rng.uniform(0.97, 1.0, (n, 1))
    polygon = pts[ConvexHull(pts).vertices]
    return {
        "parabola": validate(Landmarks.from_points(np.column_stack([50 * x, 50 * x * x]))),
        "convex polygon": validate(Landmarks.from_points(polygon)),
    }


@pytest.mark.parametrize("n, seed", [(6, 1), (25, 2), (90, 3)])
def test_walk_in_convex_position(n, seed):
    for name, L in convex_position_sets(n, seed).items():
        res = learn(World(L).robot(keep_trajectory=False), "walk")
        assert res.triangles == true_triangles(L), name
        assert same_cycle(res.hull, true_hull(L)), name


@pytest.mark.parametrize("layout, target", [("uniform", 3.5), ("clustered", 3.5), ("circle", 5.0)])
def test_walk_meets_the_navigation_targets(layout, target):
    # navigations per Delaunay triangle at n = 200: at most 3.5 on uniform and clustered
    # sets, 5 on the circle layout (Algorithm 7 makes C(200, 3) = 1,313,400 in all)
    L = generate(200, seed=5, layout=layout)
    res = learn(World(L).robot(keep_trajectory=False), "walk")
    assert res.triangles == true_triangles(L)
    assert res.counters["navigations"] / len(res.triangles) <= target


def test_first_triangle_is_delaunay():
    for seed in range(10):
        L = generate(25, seed=seed)
        nav = Navigator(World(L).robot(start=(seed * 7.0, -20.0)))
        assert first_triangle(nav) in set(true_triangles(L))


def test_fact8_nothing_is_measured_twice():
    L = generate(60, seed=2)
    world = World(L)
    robot = world.robot()
    res = learn(robot, "walk")
    assert res.counters["navigations"] == len(res.memory)  # one navigation per new triple
    names = [name for name, _, _ in world.record(robot).navigations]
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


@pytest.mark.slow
@pytest.mark.parametrize("layout, n", [("uniform", 1000), ("clustered", 500)])
def test_walk_at_scale(layout, n):
    L = generate(n, seed=11, layout=layout)
    res = learn(World(L).robot(keep_trajectory=False), "walk")
    assert res.triangles == true_triangles(L)


@settings(max_examples=25)
@given(landmark_sets(min_n=4, max_n=12), st.randoms(use_true_random=False))
def test_removing_a_hull_vertex_walks_into_the_hole(L, rng):
    robot = World(L).robot(keep_trajectory=False)
    res = learn(robot, "walk")
    nav = Navigator(robot, memory=res.memory)
    gone = rng.choice(res.hull)
    got = without(nav, set(res.triangles), res.hull, gone)
    rest = [lab for lab in L.labels if lab != gone]
    assert got == set(true_triangles(L.subset(rest)))


@settings(max_examples=15)
@given(landmark_sets(min_n=5, max_n=11), st.randoms(use_true_random=False))
def test_patrol_by_walking_equals_algorithm_9_on_complete_memory(L, rng):
    inner = [lab for lab in L.labels if lab not in true_hull(L)]
    assume(inner)
    M = rng.sample(inner, rng.randint(1, min(2, len(inner))))
    robot = World(L).robot(keep_trajectory=False)
    res = learn(robot, "walk")
    W, cycle = patrol_walk(robot, res, M)
    paper = learn(World(L).robot(keep_trajectory=False), "paper")
    assert patrol(paper.memory, M) == W
    assert same_cycle(cycle, true_hull(L, W))
    assert verify_patrol(L, M, W) == {"valid": True, "minimal": True}


@pytest.mark.slow
def test_patrol_by_walking_at_scale_and_its_errors():
    L = generate(150, seed=6)
    robot = World(L).robot(keep_trajectory=False)
    res = learn(robot, "walk")
    centre = min(L.labels, key=lambda lab: (L[lab][0] - 50) ** 2 + (L[lab][1] - 50) ** 2)
    before = robot.counters.navigations
    W, _ = patrol_walk(robot, res, [centre])
    assert verify_patrol(L, [centre], W) == {"valid": True, "minimal": True}
    assert robot.counters.navigations - before < 20 * len(L)  # not C(n, 3) = 551,300
    with pytest.raises(ValueError, match="convex hull"):
        patrol_walk(robot, res, [res.hull[0]])
    with pytest.raises(ValueError, match="unknown"):
        patrol_walk(robot, res, ["nowhere"])


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 5])
def test_walk_on_the_polling_engine(seed):
    # the sensor polled every delta: no exact ties, so no slide (its stop needs them); the
    # navigations of Algorithm 5 end within a few delta of the circumcenters
    L = generate(10, seed=seed)
    robot = World(L).robot(engine="polling", delta=0.02, keep_trajectory=False)
    res = learn(robot, "walk")
    assert res.triangles == true_triangles(L)


@settings(max_examples=60)
@given(st.one_of(landmark_sets(min_n=3, max_n=14), landmark_sets(min_n=3, max_n=14, values=grid)))
def test_walk_is_exact_on_arbitrary_sets_in_general_position(L):
    # full-precision coordinates and near-degenerate small-integer grids (general position
    # by exact validation), from any start
    res = learn(World(L).robot(start=L.labels[-1], keep_trajectory=False), "walk")
    assert res.triangles == true_triangles(L)
    assert same_cycle(res.hull, true_hull(L))


STUCK_SETS = [
    # l10 (-8, 16) sees l4 (-5, 24) and l9 (-40, 28) at a right angle: the descent of Fact
    # 10's corner test reached the center of circle(l4 l9 l10), their midpoint, and slid
    # AWAY from the nearer of l4, l9 from there, where the two directions cancel
    [(1, 1), (1, -22), (3, 0), (-5, 24), (-10, -12), (-28, 10), (0, 0), (0, 29), (-40, 28),
     (-8, 16)],
    # l6 (-7, 15) and l7 (-13, 9) are mirror images across the bisector x + y = 2 of l2 (1, 0)
    # and l4 (2, 1): the slide of a corner test tracking pairs (step (5) of Navigator._cross)
    # tracked both, tied all along it, and no slide was defined
    [(0, 6), (1, 0), (0, -15), (2, 1), (-1, 1), (-7, 15), (-13, 9)],
    # the same, found by a fuzz: pairs mirrored across y = x and across x = 0, where both
    # objectives came to a stop (the "navigations" one certifies the hull the same way)
    [(1, 18), (18, 1), (-11, -13), (-13, -11), (-20, -2), (-2, -20), (-5, 16), (3, -10)],
    [(-3, 17), (3, 17), (-10, -2), (10, -2), (15, 3), (-15, 3), (11, 16), (-11, 16), (8, 12),
     (6, 18), (7, -15)],
    # fuzz: l4 (-27, -8), l9 (29, -8) mirrored across the bisector x = 1 of l1, l8
    [(0, -30), (-24, -19), (38, 13), (-27, -8), (-13, 27), (-21, -7), (27, 16), (2, -30),
     (29, -8), (25, 19), (4, 30)],
    # fuzz: a right angle at l4 (20, 24) over l5 (11, 23), l6 (18, 42), in the descent
    # from a landmark that memory put across an edge (known_sides), both objectives
    [(17, -13), (12, -17), (25, -23), (20, 24), (11, 23), (18, 42), (23, -31), (22, 26),
     (-29, -4)],
]  # fmt: skip


@pytest.mark.parametrize("objective", walk_module.OBJECTIVES)
@pytest.mark.parametrize("points", STUCK_SETS)
def test_walk_is_exact_where_its_motions_once_had_no_certain_end(points, objective):
    L = Landmarks.from_points(points)
    validate(L)  # in general position
    res = learn(World(L).robot(keep_trajectory=False), "walk", objective=objective)
    assert res.triangles == true_triangles(L)
    assert same_cycle(res.hull, true_hull(L))


@settings(
    max_examples=60, suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow]
)
@given(mirrored_sets(), st.sampled_from(walk_module.OBJECTIVES), st.booleans())
def test_walk_is_exact_on_sets_with_mirrored_pairs_and_right_angles(L, objective, last):
    # ties that random sets almost never have: landmarks tied all along a bisector, circles
    # centred at a midpoint (of 6,000 small integer sets fuzzed, 15 with mirrored pairs were
    # stuck before)
    start = L.labels[-1] if last else None
    res = learn(World(L).robot(start=start, keep_trajectory=False), "walk", objective=objective)
    assert res.triangles == true_triangles(L)
    assert same_cycle(res.hull, true_hull(L))


def test_patrol_by_walking_is_the_same_run_under_any_hash_seed():
    # a set's iteration order follows PYTHONHASHSEED: a run must not depend on it
    import os
    import subprocess
    import sys

    code = (
        "from distorder.robot.strategies import learn\n"
        "from distorder.robot.strategies.patrol import patrol_walk\n"
        "from distorder.world import World\n"
        "from distorder.world.landmarks import generate\n"
        "L = generate(60, seed=2)\n"
        "robot = World(L).robot(keep_trajectory=False)\n"
        "res = learn(robot, 'walk')\n"
        "W, cycle = patrol_walk(robot, res, ['l1'])\n"
        "print(robot.counters.as_dict(), W, cycle)\n"
    )
    outs = {
        subprocess.run(
            [sys.executable, "-c", code],
            env={**os.environ, "PYTHONHASHSEED": seed},
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for seed in ("1", "2", "3")
    }
    assert len(outs) == 1


@settings(max_examples=60, deadline=None)
@given(landmark_sets(min_n=4, max_n=9, values=grid), st.data())
def test_likely_far_rests_on_the_bisector_of_the_midpoint_and_the_center(L, data):
    # WalkState.likely_far's premise, in exact rationals: M (the midpoint of AB) and O (the
    # center of ABC) lie on the bisector of AB, so a landmark on the far side of AB from O
    # is strictly nearer to M than to O, and one on O's side beyond the parallel halfway
    # to O strictly nearer to O
    A, B, C = data.draw(st.sampled_from(sorted(true_triangles(L))))
    (ax, ay), (bx, by) = L[A], L[B]
    mx, my = (F(ax) + F(bx)) / 2, (F(ay) + F(by)) / 2
    ox, oy = exact_circumcenter(L, A, B, C)
    assume((ox, oy) != (mx, my))  # a right angle at C: M is O
    o_side = (F(bx) - F(ax)) * (oy - F(ay)) - (F(by) - F(ay)) * (ox - F(ax))
    for x in L.labels:
        px, py = (F(v) for v in L[x])
        s = (F(bx) - F(ax)) * (py - F(ay)) - (F(by) - F(ay)) * (px - F(ax))
        to_m = (px - mx) ** 2 + (py - my) ** 2
        to_o = (px - ox) ** 2 + (py - oy) ** 2
        if s * o_side < 0:
            assert to_m < to_o
        if s * o_side > 0 and to_m < to_o:  # O's side, and still nearer to M: the strip
            assert 0 < s / o_side < F(1, 2)


@settings(max_examples=40, deadline=None)
@given(landmark_sets(min_n=5, max_n=14), st.data())
def test_likely_far_takes_an_allowed_candidate_of_the_pool(L, data):
    A, B, C = data.draw(st.permutations(data.draw(st.sampled_from(sorted(true_triangles(L))))))
    nav = Navigator(World(L).robot(keep_trajectory=False))
    rank, at_c = nav.midpoint(A, B), nav.circumcenter(A, B, C)
    plan = WalkState(slides=True)
    plan.add(triple_of(A, B, C))
    eliminated, _ = known_sides(nav, A, B, C)
    allowed = [x for x in rank if x not in eliminated and plan.possible(A, B, x)]
    assume(allowed)
    D = allowed[0]
    got = plan.likely_far(rank, at_c, A, B, C, D, eliminated)
    assert got in allowed[: walk_module.POOL * 5]
    assert plan.tier(A, B, got) <= plan.tier(A, B, D)
    assert rank.position(got) >= rank.position(D)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(4, 40), seed=st.integers(0, 10_000), order=st.randoms(use_true_random=False))
def test_the_boundary_kept_as_triangles_are_added_is_the_one_computed_from_all(n, seed, order):
    """Fact 10's premise, read from the walk's state as triangles arrive in any order (it is
    asked after every triangle it finds), is the cycle computed afresh from all of them:
    the same vertices in the same order, or None alike while it is no simple cycle."""
    L = generate(n, seed=seed)
    tris = true_triangles(L)
    order.shuffle(tris)
    plan = WalkState()
    for k, t in enumerate(tris, start=1):
        plan.add(t)
        assert plan.boundary_cycle(L.labels) == boundary_cycle(set(tris[:k]), L.labels)
    # a noisy memory may put an edge in a third triangle: it stays off the rim
    a, b, c = tris[0]
    extra = triple_of(a, b, next(x for x in L.labels if x not in tris[0]))
    assume(extra not in tris)
    plan.add(extra)
    assert plan.boundary_cycle(L.labels) == boundary_cycle({*tris, extra}, L.labels)
