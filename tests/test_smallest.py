"""The smallest patrol set: a shortest cycle of side tests, against brute force over subsets
(exact orientation over Fractions, written here)."""

from __future__ import annotations

import random
from fractions import Fraction
from itertools import combinations

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from distorder.cli import main
from distorder.robot.strategies import learn
from distorder.robot.strategies.navigate import Navigator
from distorder.robot.strategies.patrol import patrol_walk
from distorder.robot.strategies.smallest import Sides, shortest_cycle, smallest_patrol
from distorder.world import World, generate
from distorder.world.landmarks import Landmarks, default_landmarks

from .test_paper import cocircular_sets


def _orient(L, a, b, c):
    (ax, ay), (bx, by), (cx, cy) = (tuple(map(Fraction, L[x])) for x in (a, b, c))
    d = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    return (d > 0) - (d < 0)


def _strictly_inside_hull(L, W, m):
    """m is strictly inside hull(W) iff no line through two points of W has all of W on
    one closed side with m on it or beyond (exact brute force)."""
    W = list(W)
    for p, q in combinations(W, 2):
        sides = {_orient(L, p, q, w) for w in W} - {0}
        if len(sides) <= 1:  # pq is a hull edge (W in general position)
            s = sides.pop() if sides else 0
            if _orient(L, p, q, m) != s:
                return False
    return True


def _valid(L, M, W):
    return set(M) <= set(W) and all(_strictly_inside_hull(L, set(W) - {m}, m) for m in M)


def _brute_smallest(L, M):
    rest = [lab for lab in sorted(L.labels) if lab not in M]
    for k in range(3, len(rest) + 1):
        for S in combinations(rest, k):
            if _valid(L, M, set(S) | set(M)):
                return k + len(M)
    return None


@pytest.mark.slow
@settings(max_examples=20, deadline=None)
@given(n=st.integers(6, 11), seed=st.integers(0, 10_000), k=st.integers(1, 3))
def test_smallest_patrol_set_is_smallest(n, seed, k):
    L = generate(n, seed=seed)
    labels = set(L.labels)
    interior = sorted(m for m in labels if _strictly_inside_hull(L, labels - {m}, m))
    assume(interior)
    M = random.Random(seed).sample(interior, min(k, len(interior)))
    best = _brute_smallest(L, M)
    assert best is not None  # W = L surrounds every interior landmark
    robot = World(L).robot(keep_trajectory=False)
    res = learn(robot, "walk")
    W, _ = smallest_patrol(robot, M, memory=res.memory)
    assert _valid(L, M, W) and len(W) == best
    greedy, _ = patrol_walk(robot, res, M)
    assert len(greedy) >= len(W)


def test_side_tests_agree_with_exact_orientation():
    L = generate(9, seed=3)
    robot = World(L).robot(keep_trajectory=False)
    sides = Sides(Navigator(robot), ("l1", "l2", "l3"))
    ref = _orient(L, "l1", "l2", "l3")
    for p, q, r in combinations(sorted(L.labels), 3):
        assert sides.orient(p, q, r) == _orient(L, p, q, r) * ref
        assert sides.orient(q, p, r) == -_orient(L, p, q, r) * ref
    assert robot.counters.navigations > 0  # circumcenters were reached by navigation
    assert sides.tests > 0


@settings(max_examples=15, deadline=None)
@given(L=cocircular_sets(), strategy=st.sampled_from(["walk", "paper"]), pick=st.randoms())
def test_four_on_a_circle_around_a_landmark(L, strategy, pick):
    """Valid input (the circle holds a landmark) whose four cocircular landmarks have no
    unique Delaunay triangulation: the side tests are the pencil's, exact for every
    quadruple, and W is a smallest one (it raised 'no patrol set exists' where the four
    were the hull)."""
    robot = World(L).robot(keep_trajectory=False)
    res = learn(robot, strategy)
    sides = Sides(Navigator(robot, memory=res.memory), ("l1", "l2", "l3"))
    labels = sorted(L.labels)
    for p, q in combinations(labels, 2):
        for x, y in combinations([z for z in labels if z not in (p, q)], 2):
            exact = _orient(L, p, q, x) == _orient(L, p, q, y)
            assert sides.same_side(p, q, x, y) == exact, (p, q, x, y)
    inner = [m for m in labels if _strictly_inside_hull(L, set(labels) - {m}, m)]
    assume(inner)
    M = [pick.choice(inner)]
    W, _ = smallest_patrol(robot, M, memory=res.memory)
    assert _valid(L, M, W) and len(W) == _brute_smallest(L, M)


def test_the_four_on_a_circle_may_be_the_hull():
    """The newcomer's set: a, b, c, d on a circle around e, the hull."""
    from distorder.world import Landmarks

    L = Landmarks.from_points([(5, 0), (4, 3), (-3, 4), (0, -5), (0.3, 0.2)], list("abcde"))
    robot = World(L).robot(keep_trajectory=False)
    res = learn(robot, "walk")
    W, cycle = smallest_patrol(robot, ["e"], memory=res.memory)
    assert _valid(L, ["e"], W) and len(W) == _brute_smallest(L, ["e"]) == 4 and len(cycle) == 3


def test_no_patrol_set_when_m_touches_the_hull():
    L = generate(8, seed=1)
    from distorder.world.verify import true_hull

    h = true_hull(L)[0]
    with pytest.raises(ValueError, match="hull"):
        smallest_patrol(World(L).robot(), [h])


def _perimeter(L, cycle):
    import math

    pts = [L[x] for x in cycle]
    return sum(math.dist(p, q) for p, q in zip(pts, pts[1:] + pts[:1], strict=True))


def test_of_the_smallest_sets_the_one_near_m_is_taken():
    """Of many smallest W, the first found in label order was a sliver across the set (on
    40 landmarks protecting l38, a lap of 173 against 56 for the greedy W, as small);
    with the learned edges the search takes the one fewest edges from M: as small, and a
    lap no longer than that sliver's."""
    L = generate(40, seed=2)
    M = ["l38"]
    robot = World(L).robot(keep_trajectory=False)
    res = learn(robot, "walk")
    far, far_cycle = smallest_patrol(robot, M, memory=res.memory)
    near, near_cycle = smallest_patrol(robot, M, memory=res.memory, edges=res.edges)
    best = _brute_smallest(L, M)
    assert len(far) == len(near) == best and _valid(L, M, near)
    assert _perimeter(L, near_cycle) < _perimeter(L, far_cycle) / 1.5


def test_shortest_cycle_on_small_graphs():
    assert shortest_cycle("ab", {"a": ["b"]}) is None
    assert shortest_cycle("abc", {"a": ["b"], "b": ["c"], "c": ["a"]}) == ["a", "b", "c"]


@pytest.mark.slow
@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(8, 16))
def test_every_patrol_cycle_is_given_in_the_hulls_one_direction(seed, n):
    """The smallest W's cycle came in whichever direction its side tests' signs gave (the
    walk's robot and the paper's memory gave opposite ones for the same W); every cycle now
    starts at its smallest label and goes on to the smaller of its two neighbours, as the
    hull's does. Checked on the cycle itself, and that it is the boundary of hull(W)."""
    from distorder.robot.strategies import patrol_from_memory

    L = generate(n, seed=seed)
    inner = [x for x in L.labels if _strictly_inside_hull(L, set(L.labels) - {x}, x)]
    assume(inner)
    M = [random.Random(seed).choice(inner)]
    cycles = []
    for strategy in ("walk", "paper"):
        robot = World(L).robot()
        res = learn(robot, strategy)
        W, cycle = (patrol_walk if strategy == "walk" else patrol_from_memory)(robot, res, M)
        cycles.append(cycle)
        memory = res.memory if strategy == "paper" else None
        cycles.append(smallest_patrol(robot, M, memory=memory)[1])
    for cycle in cycles:
        i = cycle.index(min(cycle))
        assert i == 0 and cycle[1] < cycle[-1], cycle  # from the smallest, to the smaller
        for p, q in zip(cycle, [*cycle[1:], cycle[0]], strict=True):  # a boundary, one way
            others = [w for w in cycle if w not in (p, q)]
            assert len({_orient(L, p, q, w) for w in others}) == 1, cycle
    assert cycles[1] == cycles[3]  # the same smallest W, the same cycle, both ways


POLLED = [(42, 26), (14, 24), (41, 40), (-7, -15), (31, -2), (30, 46), (1, 46), (-9, 45)]
POLLED += [(41, -13), (1, 45), (38, 43)]


def test_side_tests_that_contradict_each_other_are_a_contradiction_not_a_cycle_of_two(
    tmp_path, capsys
):
    """On the polling engine at a coarse step (found by a fuzz of the command line), the side
    tests put l10 strictly left of both l2-l8 and l8-l2, which exact readings never do (the
    lines are one); the smallest W was l2, l8, l10, 'CHECK FAILED', and --laps then ended in
    a traceback (ValueError: a patrol cycle needs three or more distinct landmarks). Now the
    readings contradict each other: one line, exit 3."""
    L = Landmarks.from_points(POLLED)
    assert _strictly_inside_hull(L, L.labels, "l10")  # a valid --protect
    p = tmp_path / "l.csv"
    L.save(p)
    argv = ["patrol", str(p), "--protect", "l10", "--smallest", "--laps", "1"]
    assert main([*argv, "--engine", "polling", "--delta", "11.088", "--quiet"]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "l10 strictly left of both" in err and "contradict" in err
    assert main([*argv, "--quiet"]) == 0  # exact readings: a smallest W, its lap driven
    assert "valid and smallest" in capsys.readouterr().out


def test_protect_is_checked_as_algorithm_9_checks_it():
    """The same checks as :func:`patrol` (a string protected its characters)."""
    robot = World(default_landmarks()).robot()
    with pytest.raises(TypeError, match="not the string 'K'"):
        smallest_patrol(robot, "K")
    with pytest.raises(ValueError, match="unknown landmarks to protect: zz"):
        smallest_patrol(robot, ["zz", "K"])
    with pytest.raises(ValueError, match="at least one landmark"):
        smallest_patrol(robot, [])
