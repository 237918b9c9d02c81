"""Sections III and IV of the paper, lemma by lemma, against independent ground truth."""

from __future__ import annotations

import itertools
import math
import random
import re
from fractions import Fraction as F

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from distorder.robot import DegenerateError
from distorder.robot.strategies import learn
from distorder.robot.strategies.paper import (
    angle_type,
    circumcenter,
    circumcenter_right,
    convex_hull,
    is_delaunay,
    learn_paper,
)
from distorder.robot.strategies.patrol import patrol, patrol_walk
from distorder.world import World
from distorder.world.landmark_set import LandmarkError
from distorder.world.landmarks import Landmarks, generate
from distorder.world.predicates import incircle, orient
from distorder.world.verify import qhull_hull, same_cycle, true_hull, true_triangles, verify_patrol

from .conftest import exact_circumcenter, landmark_sets, points


def true_angle(L, a, b, c) -> str:
    (ax, ay), (bx, by), (cx, cy) = (tuple(map(F, L[x])) for x in (a, b, c))
    dot = (ax - bx) * (cx - bx) + (ay - by) * (cy - by)
    return "acute" if dot > 0 else "right" if dot == 0 else "obtuse"


@given(landmark_sets(min_n=3, max_n=6), points, st.data())
def test_algorithm1_angle_type(L, start, data):
    a, b, c = data.draw(st.permutations(L.labels))[:3]
    robot = World(L).robot(start=start)
    assert angle_type(robot, a, b, c) == true_angle(L, a, b, c)


def test_algorithm1_and_2_right_angles():
    L = Landmarks.from_points([(0.0, 0.0), (4.0, 0.0), (0.0, 3.0), (9.0, 7.0)], labels="BACD")
    world = World(L)
    robot = world.robot(start=(7.0, -2.0))
    assert angle_type(robot, "A", "B", "C") == "right"
    assert world.position(robot) == exact_circumcenter(L, "A", "B", "C")  # Lemma 2
    circumcenter(robot, "C", "A", "B")
    assert world.position(robot) == exact_circumcenter(L, "A", "B", "C")


@given(
    st.tuples(st.integers(-30, 30), st.integers(-30, 30)),
    st.tuples(st.integers(-9, 9), st.integers(-9, 9)).filter(lambda d: d != (0, 0)),
    st.integers(2, 5),  # not 1: B equidistant from A and C is not in general position
    points,
)
def test_algorithm2_at_a_right_angle_the_circumcenter_is_the_midpoint(b, d, k, start):
    # a right angle at B, any orientation: A = B + d, C = B + k * d rotated by 90 degrees
    (bx, by), (u, v) = b, d
    a, c = (bx + u, by + v), (bx - k * v, by + k * u)
    L = Landmarks.from_points([a, b, c], labels="ABC")
    assert true_angle(L, "A", "B", "C") == "right"
    world = World(L)
    robot = world.robot(start=start)
    r = circumcenter_right(robot, "A", "B", "C")
    assert r.equidistant("A", "B", "C")
    midpoint = (F(a[0] + c[0]) / 2, F(a[1] + c[1]) / 2)
    assert world.position(robot) == midpoint == exact_circumcenter(L, "A", "B", "C")  # Lemma 2


@given(landmark_sets(min_n=3, max_n=7), points, st.data())
def test_algorithm5_reaches_the_circumcenter_exactly(L, start, data):
    a, b, c = data.draw(st.permutations(L.labels))[:3]
    world = World(L)
    robot = world.robot(start=start)
    r = circumcenter(robot, a, b, c)
    assert r.equidistant(a, b, c)
    assert world.position(robot) == exact_circumcenter(L, a, b, c)  # exact, not 1e-9
    assert robot.counters.navigations == 1


@pytest.mark.parametrize("seed", range(12))
def test_algorithm5_polling_ends_within_a_few_delta(seed):
    L = generate(5, seed=seed)
    world = World(L)
    delta = 0.05
    rng = random.Random(seed)
    for a, b, c in rng.sample(list(itertools.combinations(L.labels, 3)), 4):
        o = exact_circumcenter(L, a, b, c)
        radius = math.dist((float(o[0]), float(o[1])), L[a])
        robot = world.robot(
            engine="polling", delta=delta, start=(rng.uniform(0, 100), rng.uniform(0, 100))
        )
        circumcenter(robot, a, b, c)
        p = world.position(robot)
        err = math.hypot(float(p[0] - o[0]), float(p[1] - o[1]))
        # O(delta): the constant grows for very flat triangles, whose circumcenter is far
        assert err < 10 * delta * max(1.0, radius / 50), (a, b, c, err, radius)


@given(landmark_sets(min_n=4, max_n=8), st.data())
def test_algorithm6_is_the_empty_circle_test(L, data):
    a, b, c = data.draw(st.permutations(L.labels))[:3]
    robot = World(L).robot()
    pa, pb, pc = L[a], L[b], L[c]
    s = orient(pa, pb, pc)
    empty = all(s * incircle(pa, pb, pc, L[d]) < 0 for d in L.labels if d not in (a, b, c))
    assert is_delaunay(robot, a, b, c) == empty


@pytest.mark.parametrize(
    ("algorithm", "labels"),
    [
        (angle_type, ("l1", "l1", "l2")),  # it said "right"
        (angle_type, ("l1", "l2", "l1")),  # it said "acute"
        (circumcenter, ("l1", "l1", "l2")),  # it stopped at the midpoint of l1 l2
        (is_delaunay, ("l1", "l2", "l2")),  # it said True
        (circumcenter_right, ("l2", "l1", "l2")),
    ],
)
def test_algorithms_1_to_6_refuse_a_triangle_with_a_repeated_vertex(algorithm, labels):
    L = Landmarks.from_points([(0, 0), (4, 0), (1, 3), (7, 5)])
    robot = World(L).robot()
    with pytest.raises(ValueError, match="three distinct landmarks"):
        algorithm(robot, *labels)
    assert robot.counters.primitives == 0  # refused before any motion


def _sets(count: int):
    layouts = ("uniform", "clustered", "circle")
    for i in range(count):
        n = 4 + i % 27  # n from 4 to 30
        yield generate(n, seed=1000 + i, layout=layouts[i % 3])


@pytest.mark.slow
def test_algorithm7_equals_qhull_on_200_sets():
    for L in _sets(200):
        res = learn_paper(World(L).robot(keep_trajectory=False))
        assert res.triangles == true_triangles(L), len(L)
        assert res.counters["navigations"] == math.comb(len(L), 3)
        assert same_cycle(res.hull, true_hull(L))  # Algorithm 8 against the exact hull
        assert same_cycle(res.hull, qhull_hull(L))  # and against scipy's ConvexHull


@pytest.mark.parametrize(
    "seed", [0] + [pytest.param(s, marks=pytest.mark.slow) for s in range(1, 6)]
)
def test_algorithm7_on_the_polling_engine(seed):
    L = generate(5 + seed % 3, seed=seed)
    res = learn_paper(World(L).robot(engine="polling", delta=0.1, keep_trajectory=False))
    assert res.triangles == true_triangles(L)


def test_algorithm8_hull_from_triangles():
    L = generate(25, seed=3)
    tris = true_triangles(L)
    hull = convex_hull(tris)
    assert same_cycle(hull, true_hull(L))
    assert hull[0] == min(hull) and hull[1] < hull[-1]  # the documented convention
    with pytest.raises(ValueError):
        convex_hull([("a", "b", "c"), ("d", "e", "f")])  # two components


@pytest.fixture(scope="module")
def learned():
    L = generate(16, seed=21)
    res = learn(World(L).robot(keep_trajectory=False), "paper")
    return L, res


def test_memory_gives_subset_triangulations(learned):
    """Section IV-A: from the remembered readings alone, the triangulation of any subset."""
    L, res = learned
    rng = random.Random(5)
    for _ in range(40):
        M = sorted(rng.sample(L.labels, rng.randint(3, len(L))))
        truth = true_triangles(L.subset(M))
        assert res.memory.triangulation(M) == truth
    assert len(res.memory) == math.comb(len(L), 3)


def test_memory_refuses_a_string_and_unknown_labels_as_a_subset(learned):
    """``memory.hull("l1")`` read the string's characters and raised ``KeyError: 'l'``; a
    label the memory does not know was a KeyError of its index too. Found by a fuzz."""
    _, res = learned
    for ask in (res.memory.hull, res.memory.triangulation):
        with pytest.raises(TypeError, match="not the string 'l1'"):
            ask("l1")
        with pytest.raises(ValueError, match="unknown landmark labels: 'zz'"):
            ask(["l1", "l2", "zz"])
    assert res.memory.hull(res.labels) == res.hull  # what a subset of all of them gives


def test_patrol_sets_satisfy_the_definition_and_are_minimal(learned):
    L, res = learned
    interior = [lab for lab in L.labels if lab not in true_hull(L)]
    rng = random.Random(9)
    for k in (1, 1, 2, 3):
        M = rng.sample(interior, k)
        W = patrol(res.memory, M)
        check = verify_patrol(L, M, W)
        assert check["valid"] and check["minimal"], (M, W)
        assert same_cycle(res.memory.hull(W), true_hull(L, W))
    with pytest.raises(ValueError, match="convex hull"):
        patrol(res.memory, [true_hull(L)[0]])
    with pytest.raises(ValueError, match="unknown"):
        patrol(res.memory, ["nope"])
    one, two = true_hull(L)[:2]
    with pytest.raises(ValueError, match=f"^landmark {one} lies on .*; it cannot"):
        patrol(res.memory, [one])
    with pytest.raises(ValueError, match=f"^landmarks {min(one, two)}, .* lie on .*; they"):
        patrol(res.memory, [one, two])
    # a string is no collection of labels: set("l12") would protect "l", "1" and "2"
    with pytest.raises(TypeError, match=f"not the string '{interior[0]}'"):
        patrol(res.memory, interior[0])


def test_result_as_a_networkx_graph(learned):
    import networkx as nx

    L, res = learned
    g = res.graph()
    assert set(g.nodes) == set(L.labels) and g.number_of_edges() == len(res.edges)
    # the Euclidean minimum spanning tree is a subgraph of the Delaunay graph
    full = nx.Graph()
    for a, b in itertools.combinations(L.labels, 2):
        full.add_edge(a, b, weight=math.dist(L[a], L[b]))
    mst = nx.minimum_spanning_tree(full)
    assert all(g.has_edge(u, v) for u, v in mst.edges)


@settings(max_examples=15)
@given(landmark_sets(min_n=4, max_n=7))
def test_paper_strategy_from_any_start(L):
    world = World(L)
    for start in ((-30.0, 200.0), L.labels[0]):
        res = learn(world.robot(start=start, keep_trajectory=False), "paper")
        assert res.triangles == true_triangles(L)


# -- Algorithm 9's subsets need not be in general position ---------------------------------
# Four landmarks on one circle are accepted when a landmark lies inside it (no Delaunay circle
# of L passes through them), but a subset without that landmark has an empty circle through
# four: its Delaunay triangulation is not unique. Points with integer coordinates on the
# circle of radius 65 about the origin make such sets exactly.
_R = 65
_ON_CIRCLE = [
    (x, y) for x in range(-_R, _R + 1) for y in range(-_R, _R + 1) if x * x + y * y == _R * _R
]


@st.composite
def cocircular_sets(draw: st.DrawFn) -> Landmarks:
    """Four to six landmarks on one circle, one or two inside it, up to two outside."""
    on = draw(st.lists(st.sampled_from(_ON_CIRCLE), min_size=4, max_size=6, unique=True))
    inner = st.tuples(st.floats(-40, 40), st.floats(-40, 40))
    outer = st.tuples(st.floats(-150, 150), st.floats(-150, 150))
    pts = on + draw(st.lists(inner, min_size=1, max_size=2)) + draw(st.lists(outer, max_size=2))
    try:
        L = Landmarks.from_points(pts)
        World(L)  # validates: general position, four on a circle with a landmark inside
    except LandmarkError:
        assume(False)
    return L


def _orient(L: Landmarks, a: str, b: str, c: str) -> int:
    (ax, ay), (bx, by), (cx, cy) = (tuple(map(F, L[x])) for x in (a, b, c))
    v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (v > 0) - (v < 0)


def _power(L: Landmarks, a: str, b: str, c: str, x: str) -> int:
    """Sign of |Ox|^2 - r^2 for the circle through a, b, c (exact): -1 inside, 0 on it."""
    ox, oy = exact_circumcenter(L, a, b, c)
    ax, ay = map(F, L[a])
    px, py = map(F, L[x])
    v = (px - ox) ** 2 + (py - oy) ** 2 - (ax - ox) ** 2 - (ay - oy) ** 2
    return (v > 0) - (v < 0)


@settings(max_examples=25, deadline=None)
@given(cocircular_sets())
def test_memory_inside_on_circle_and_sides_are_exact_with_four_on_a_circle(L):
    """Section IV-A's memory with ties: ``inside`` holds exactly the landmarks strictly inside
    a triple's circle (a landmark on it is tied, not inside), ``on_circle`` those on it, and
    ``same_side`` is the orientation test of the pencil through two landmarks, against exact
    rational arithmetic."""
    memory = learn(World(L).robot(keep_trajectory=False), "paper").memory
    labels = L.labels
    for t in itertools.combinations(labels, 3):
        others = [x for x in labels if x not in t]
        assert sorted(memory.inside(t)) == sorted(x for x in others if _power(L, *t, x) < 0)
        assert sorted(memory.on_circle(t)) == sorted(x for x in others if _power(L, *t, x) == 0)
    for a, b in itertools.combinations(labels, 2):
        rest = [x for x in labels if x not in (a, b)]
        for x, y in itertools.combinations(rest, 2):
            assert memory.same_side(a, b, x, y) == (_orient(L, a, b, x) == _orient(L, a, b, y))


@pytest.mark.slow
@settings(max_examples=20, deadline=None)
@given(cocircular_sets(), st.data())
def test_subset_hulls_and_patrol_with_four_on_a_circle(L, data):
    """Algorithm 8 from memory for every subset of at least three landmarks, and Algorithm 9
    (from memory and by walking), on sets whose subsets can have four landmarks on an empty
    circle: the hull against the exact orientation test, W valid and minimal, its cycle the
    hull of W, whose boundary no protected landmark touches."""
    robot = World(L).robot(keep_trajectory=False)
    memory = learn(robot, "paper").memory
    degenerate = 0
    for k in range(3, len(L.labels) + 1):
        for S in itertools.combinations(L.labels, k):
            degenerate += memory.degenerate(S)
            assert same_cycle(memory.hull(S), true_hull(L, S)), S
    assert degenerate > 0  # the subset of the circle's four and nothing else, at least
    interior = [lab for lab in L.labels if lab not in true_hull(L)]
    assume(interior)
    M = data.draw(st.lists(st.sampled_from(interior), min_size=1, unique=True))
    W = patrol(memory, M)
    assert verify_patrol(L, M, W) == {"valid": True, "minimal": True}
    assert not set(M) & set(memory.hull(W))
    walker = World(L).robot(keep_trajectory=False)
    try:  # by walking: the same W, unless a subset it walks has four on an empty circle
        assert patrol_walk(walker, learn(walker, "walk"), M)[0] == W
    except DegenerateError as e:
        named = re.search(r"landmarks (.*) lie on one circle", str(e))
        assert named is not None
        _exactly_cocircular(L, named.group(1).split(", "))


def _exactly_cocircular(L: Landmarks, labels: list[str]) -> None:
    a, b, c, *more = labels
    assert more and all(_power(L, a, b, c, x) == 0 for x in more), labels


def test_patrol_by_walking_stops_where_a_subset_has_four_on_an_empty_circle(capsys, tmp_path):
    """Found by a fuzz run: walking into the hole a removed landmark leaves, the robot read a
    fourth landmark tied at a circumcenter; it raised that the triangles did not tile a disk
    'as inexact readings' would, or returned another W than the memory's. It now says which
    landmarks are on one circle (exactly so), and the command line exits 3 in one line."""
    from distorder.cli import main

    pts = [(39, -52), (25, -60), (0, -65), (-39, 52), (13.73193, -13.31782), (-4.82406, -198.5611)]
    L = Landmarks.from_points(pts)
    robot = World(L).robot(keep_trajectory=False)
    with pytest.raises(DegenerateError, match="lie on one circle") as e:
        patrol_walk(robot, learn(robot, "walk"), ["l2", "l3"])
    named = re.search(r"landmarks (.*) lie on one circle", str(e.value))
    assert named is not None
    _exactly_cocircular(L, named.group(1).split(", "))
    path = tmp_path / "l.csv"
    L.save(path)
    assert main(["patrol", str(path), "--protect", "l2,l3", "--quiet"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--strategy paper" in err[0]
    assert main(["patrol", str(path), "--protect", "l2,l3", "--strategy", "paper", "--quiet"]) == 0


def test_patrol_by_walking_sees_a_landmark_its_new_triangles_leave_out():
    """Found by a fuzz run: without l1, l2, l3 and l10 (inside their circle), l4, l6, l7 and
    l8 lie on an empty circle. Walking into the hole l10 left, the robot found the triangle
    l4 l6 l8 on it, which closed the hole without l7 (of degree two on the hull, its only
    triangle was at l10); the tie check read only the new triangles' own vertices, so
    patrol_walk went on without l7 and returned another W (l4, l5, l6, l9) than Algorithm 9
    from memory (l4, l5, l7, l9), silently."""
    pts = [
        *[(52, 39), (65, 0), (39, 52), (-65, 0), (-126, -32)],
        *[(-25, -60), (33, -56), (-39, 52), (-78, 104), (0.125, -2.75)],
    ]
    assert "l7" in _walk_names_four_on_a_circle_memory_patrols(pts, ["l4"])


def test_patrol_by_walking_names_four_on_an_empty_circle_where_its_walk_contradicts_itself():
    """Found by a fuzz run: l1, l2 and l4, l5 are mirrored across x = 0 (an isosceles
    trapezoid, cocircular), l10 inside their circle; without l10 the walk into the hole
    met that circle and stopped with ContradictionError ('the hull certificate found
    l1,l2,l5 again: the readings contradict each other'), which exact readings never
    give, instead of naming the four on one circle as patrol_walk documents."""
    pts = [
        *[(-12, -7), (12, -7), (-11, -15), (25, 6), (-25, 6), (20, -14)],
        *[(1, -29), (13, -26), (-4, -18), (9, 7), (7, -20)],
    ]
    _walk_names_four_on_a_circle_memory_patrols(pts, ["l1"])


def _walk_names_four_on_a_circle_memory_patrols(pts: list, M: list[str]) -> list[str]:
    """patrol_walk stops with DegenerateError naming landmarks exactly on one circle, and
    Algorithm 9 from memory gives a valid, minimal W; the named landmarks."""
    L = Landmarks.from_points(pts)
    robot = World(L).robot(keep_trajectory=False)
    with pytest.raises(DegenerateError, match="lie on one circle") as e:
        patrol_walk(robot, learn(robot, "walk"), M)
    named = re.search(r"landmarks (.*) lie on one circle", str(e.value))
    assert named is not None
    labels = named.group(1).split(", ")
    _exactly_cocircular(L, labels)
    memory = learn(World(L).robot(keep_trajectory=False), "paper").memory
    assert verify_patrol(L, M, patrol(memory, M)) == {"valid": True, "minimal": True}
    return labels


def test_patrol_from_memory_where_a_subset_has_four_on_an_empty_circle():
    """Found by a fuzz run: with the landmark inside the circle through four removed, the
    subset's triangles on that circle overlapped; Algorithm 8 raised (the boundary was no
    simple cycle) or, worse, returned a cycle through a protected landmark."""
    cases = [
        (
            [
                (-52, -39),
                (-63, 16),
                (-63, -16),
                (-60, -25),
                (5.81197, -19.90871),
                (-76.7803, -56.8598),
            ],
            ["l3"],
        ),
        (
            [(0, 65), (52, 39), (56, 33), (39, 52), (-0.52366, -17.61653), (106.51305, 32.1922)],
            ["l2", "l3", "l4"],
        ),
        (
            [
                (-65, 0),
                (33, 56),
                (-60, 25),
                (-25, -60),
                (-13.62581, 1.83718),
                (-153.0614, 15.46199),
            ],
            ["l1", "l3"],
        ),
    ]
    for pts, M in cases:
        L = Landmarks.from_points(pts)
        memory = learn(World(L).robot(keep_trajectory=False), "paper").memory
        W = patrol(memory, M)
        assert verify_patrol(L, M, W) == {"valid": True, "minimal": True}, pts
        assert same_cycle(memory.hull(W), true_hull(L, W)) and not set(M) & set(memory.hull(W))


def test_both_strategies_refuse_fewer_than_three_landmarks():
    """On two landmarks (a world built without checks) the paper's strategy returned an
    empty triangulation where the walk raised: both say there is no triangle to learn."""
    L = Landmarks.from_points([(0, 0), (3, 1)])
    for strategy in ("paper", "walk"):
        with pytest.raises(ValueError, match="need at least 3 landmarks"):
            learn(World(L, check=False).robot(), strategy)
