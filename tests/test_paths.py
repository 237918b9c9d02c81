"""Short paths: the walk's path-aware planning, its objectives, and the lower bounds proved
for each strategy (checked against the path the world measured, and against brute force)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon

from distorder import learn
from distorder.robot.strategies import learn_paper
from distorder.robot.strategies.navigate import Navigator
from distorder.robot.strategies.walk import OBJECTIVES, WalkState, first_triangle, walk
from distorder.world import World
from distorder.world.bounds import (
    flat_vertex_excursion,
    paper_lower_bound,
    strategy_lower_bound,
    walk_lower_bound,
    wedge_distance,
)
from distorder.world.landmarks import Landmarks, default_landmarks, generate
from distorder.world.verify import (
    circumcenters,
    mst_length,
    path_lower_bound,
    true_hull,
    true_triangles,
)

from .conftest import grid, landmark_sets


@settings(max_examples=40, deadline=None)
@given(landmark_sets(min_n=3, max_n=16))
def test_fact12_the_last_label_of_every_reading_is_a_hull_vertex(L):
    # the exact hull (monotone chain with exact orientations) is the independent truth
    nav = Navigator(World(L).robot(start=L.labels[0], keep_trajectory=False))
    plan = WalkState()
    walk(nav, plan, plan.add(first_triangle(nav)))
    assert nav.extreme, "every reading names at least one"
    assert nav.extreme <= set(true_hull(L))


@settings(max_examples=40, deadline=None)
@given(
    st.one_of(landmark_sets(min_n=3, max_n=14), landmark_sets(min_n=3, max_n=14, values=grid)),
    st.sampled_from(OBJECTIVES),
)
def test_both_objectives_learn_the_exact_triangulation(L, objective):
    res = learn(L, "walk", objective=objective, start=L.labels[-1])
    assert res.triangles == true_triangles(L)
    assert res.extra["objective"] == objective


def test_an_unknown_objective_is_refused_before_the_robot_moves():
    robot = World(default_landmarks()).robot()
    with pytest.raises(ValueError, match="'fastest'"):
        learn(World(default_landmarks()), "walk", objective="fastest")
    from distorder.robot.strategies.walk import learn_walk

    with pytest.raises(ValueError, match="path, navigations"):
        learn_walk(robot, objective="shortest")  # type: ignore[arg-type]
    assert robot.counters.primitives == 0


@pytest.mark.slow
@pytest.mark.parametrize("layout", ["uniform", "clustered"])
def test_the_path_objective_shortens_the_path_at_about_the_same_navigations(layout):
    # the conflict --objective resolves, on two sets of 400 of each layout: the ascents of
    # the "navigations" objective go out to ever larger circles; since the side tests by a
    # slide (Navigator.cross) certify the deferred hull edges without a new circumcenter,
    # they no longer save navigations either (within a few percent: benchmarks/bench_paths.py)
    path = {o: 0.0 for o in OBJECTIVES}
    navs = {o: 0 for o in OBJECTIVES}
    for seed in (1, 2):
        L = generate(400, seed=seed, layout=layout)
        for o in OBJECTIVES:
            res = learn(L, "walk", objective=o)
            assert res.triangles == true_triangles(L)
            path[o] += res.path_length
            navs[o] += res.counters["navigations"]
    assert path["path"] <= path["navigations"]
    assert navs["path"] <= 1.05 * navs["navigations"]


def test_no_second_trip_to_the_midpoint_the_robot_stands_at():
    world = World(default_landmarks())
    robot = world.robot()
    nav = Navigator(robot)
    nav.midpoint("A", "C")
    p, moves = world.path_length(robot), robot.counters.primitives
    nav._goto_midpoint("A", "C", ("A", "C"))  # already there: nothing
    assert (world.path_length(robot), robot.counters.primitives) == (p, moves)
    robot.toward("A")
    nav._goto_midpoint("A", "C", ("A", "C"))  # it moved since: Algorithm 1's motion again
    assert robot.counters.primitives > moves + 1


@settings(max_examples=20, deadline=None)
@given(
    st.one_of(landmark_sets(min_n=3, max_n=16), landmark_sets(min_n=3, max_n=16, values=grid)),
    st.sampled_from(OBJECTIVES),
    st.booleans(),
)
def test_the_walks_path_is_at_least_its_proved_bound(L, objective, from_a_landmark):
    # the proof of walk_lower_bound fails this if the walk skips a point it claims it visits
    start = L.labels[0] if from_a_landmark else None
    res = learn(L, "walk", objective=objective, start=start)
    point = None if start is None else tuple(float(c) for c in L.points()[L.index(start)])
    assert res.path_length >= walk_lower_bound(L, point) * (1 - 1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("layout, n", [("uniform", 300), ("clustered", 300), ("circle", 120)])
def test_the_walks_bound_holds_on_larger_sets(layout, n):
    for seed in (1, 2):
        L = generate(n, seed=seed, layout=layout)
        res = learn(L, "walk")
        assert res.path_length >= walk_lower_bound(L)


@settings(max_examples=15, deadline=None)
@given(landmark_sets(min_n=3, max_n=7))
def test_the_papers_path_is_at_least_its_proved_bound(L):
    world = World(L)
    robot = world.robot(keep_trajectory=False)
    learn_paper(robot)
    bound = paper_lower_bound(L)
    assert world.path_length(robot) >= bound * (1 - 1e-9)
    assert bound >= path_lower_bound(L, true_triangles(L)) - 1e-9


def test_strategy_lower_bound_falls_back_to_the_common_yardstick():
    L = generate(40, seed=2)
    common = path_lower_bound(L, true_triangles(L))
    assert strategy_lower_bound(L, "no such strategy") == common
    assert strategy_lower_bound(L, "walk") == walk_lower_bound(L)


def _half_plane(n: np.ndarray, c: float, big: float = 1e5) -> Polygon:
    """{p : n . p >= c} clipped to a large square, as a shapely polygon."""
    unit = n / np.linalg.norm(n)
    p0 = unit * c / np.linalg.norm(n)
    d = np.array([-unit[1], unit[0]])
    corners = [p0 - big * d, p0 + big * d, p0 + big * d + big * unit, p0 - big * d + big * unit]
    return Polygon([tuple(q) for q in corners])


@settings(max_examples=80, deadline=None)
@given(
    st.lists(st.tuples(st.integers(-8, 8), st.integers(-8, 8)), min_size=4, max_size=4, unique=True)
)
def test_wedge_distance_against_shapely(pts):
    # the wedge {p : |pv| >= |pu|, |pv| >= |pw|} built by shapely from its two half-planes
    v, u, w, x = (np.array(p, dtype=float) for p in pts)
    got = float(wedge_distance(x[None, :], v, u, w)[0])
    wedge = _half_plane(u - v, (u @ u - v @ v) / 2).intersection(
        _half_plane(w - v, (w @ w - v @ v) / 2)
    )
    if wedge.is_empty or wedge.area == 0:
        assert got == np.inf
    else:
        assert got == pytest.approx(wedge.distance(Point(*x)), abs=1e-6)


def test_a_flat_hull_vertex_is_certified_from_a_midpoint_not_its_far_wedge():
    # l1 = (0, 0) is a hull vertex between l3 = (0, -1) and l4 = (1, 10), nearly straight:
    # its wedge (the region where l1 is the farthest of the three) is 54 units away from
    # every circumcenter. The bound without the slides' certificate (the wedge only) is
    # more than the walk travels: a slide from the midpoint of a hull edge at l1 proved the
    # third landmark on the inner side (Navigator.cross) without going out to the wedge.
    L = Landmarks.from_points([(0, 0), (3, 0), (0, -1), (1, 10)])
    truth = true_triangles(L)
    res = learn(L, "walk")
    assert res.triangles == truth
    start = [float(c) for c in World(L).default_start]
    nearest = min(L.points(), key=lambda p: (p[0] - start[0]) ** 2 + (p[1] - start[1]) ** 2)
    X = np.concatenate([circumcenters(L, truth), [start, [float(c) for c in nearest]]])
    wedge = flat_vertex_excursion(L, X, truth)
    assert wedge > 50
    diameter = float(np.hypot(*np.ptp(X, axis=0)))
    old_bound = mst_length(X) + min(wedge, 2 * wedge - diameter)  # (3) with the wedge only
    assert res.path_length < old_bound
    assert flat_vertex_excursion(L, X, truth, midpoints=True) < 5
    assert res.path_length >= walk_lower_bound(L)


def test_the_command_line_takes_an_objective(tmp_path, capsys):
    import json

    from distorder.cli import main

    p = tmp_path / "l.csv"
    generate(40, seed=4).save(p)
    out = tmp_path / "r.json"
    assert main(["learn", str(p), "--objective", "navigations", "--json", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "objective: navigations" in text and "the walk's own lower bound" in text
    assert json.loads(out.read_text())["objective"] == "navigations"
    assert main(["learn", str(p), "--json", str(out), "--quiet"]) == 0
    assert json.loads(out.read_text())["objective"] == "path"  # the walk's default


def test_an_objective_for_a_strategy_without_one_is_a_usage_error(tmp_path, capsys):
    from distorder.cli import main

    p = tmp_path / "l.csv"
    generate(6, seed=4).save(p)
    assert main(["learn", str(p), "--strategy", "paper", "--objective", "path"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--objective path" in err[0] and "--strategy walk" in err[0]


@settings(max_examples=15, deadline=None)
@given(landmark_sets(min_n=3, max_n=12), st.sampled_from([-990, -300, 300, 990]))
def test_the_walks_bound_scales_with_the_set_at_every_scale(L, k):
    """A power of two scales floats exactly, so the bound of the set scaled by ``2**k``
    is ``2**k`` times the bound; at ``2**990`` (1e298) the squares of coordinates
    overflowed (the command line then gave no bound at all), at ``2**-990`` they
    underflowed. The start, near or at 1e300 from landmarks near 0, too."""
    start = (-7.25, 3.5)
    bound = walk_lower_bound(L, start)
    f = 2.0**k
    scaled = Landmarks(L.labels, L.xy * f)
    with np.errstate(over="raise", invalid="raise"):
        assert walk_lower_bound(scaled, (start[0] * f, start[1] * f)) == bound * f
        far = (1e300, -1e300)
        res = learn(L, "walk", start=far)
        b = walk_lower_bound(L, far)
    nearest = np.hypot(*(circumcenters(L, true_triangles(L)) - far).T).min()
    assert nearest <= b <= res.path_length * (1 + 1e-9)
