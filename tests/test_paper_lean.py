"""Algorithm 7 on the exact engine's lean paths is the same run as on its general loop.

Runs among at most four tracked landmarks with no trajectory kept take lean paths (a lone
TOWARD/AWAY computed at once, a feedback policy followed in plain integers, Proposition 1
at one tied pair without its objects, the arithmetic of three landmarks unrolled). Here the
paper's whole strategy (Algorithms 1-7) runs three ways on the same sets: on the lean
paths, with them turned off (``SMALL = 0``: the general loop and its kinetic heap), and
keeping the trajectory (the general loop, which records every vertex). Every counter, the
path length (as the same float), every remembered reading, every stop and error must
agree, on random sets and on near-degenerate ones (coordinates 1e-12 off a grid, right
angles, points on a circle). The unrolled pieces are checked against the general routines
they stand for.
"""

from __future__ import annotations

import math
from fractions import Fraction as F
from itertools import permutations

from hypothesis import assume, given
from hypothesis import strategies as st

from distorder.robot import AWAY, TOWARD, MotionError
from distorder.robot.strategies.paper import learn_paper
from distorder.world import Landmarks, World
from distorder.world.engine.exact import _Choices, _order_after, _Proposition1, _rank
from distorder.world.frame import rank
from distorder.world.landmarks import generate

from .conftest import landmark_sets, points, true_reading

_TINY = st.sampled_from([0.0, 1e-12, -1e-12, 3e-12])


@st.composite
def near_degenerate(draw: st.DrawFn) -> Landmarks:
    """Four to six landmarks a grid step, or a circle's angle, and ~1e-12 apart from ties:
    right angles, cocircular quadruples, midpoints on a third landmark's circle."""
    n = draw(st.integers(4, 6))
    if draw(st.booleans()):  # a small grid: right angles and cocircular squares
        cells = draw(
            st.lists(
                st.tuples(st.integers(0, 4), st.integers(0, 4)), min_size=n, max_size=n, unique=True
            )
        )
        pts = [(x + draw(_TINY), y + draw(_TINY)) for x, y in cells]
    else:  # on a circle (cocircular up to rounding), some nudged
        steps = draw(st.lists(st.integers(0, 11), min_size=n, max_size=n, unique=True))
        pts = [
            (10 * math.cos(k * math.pi / 6) + draw(_TINY), 10 * math.sin(k * math.pi / 6))
            for k in steps
        ]
    assume(len(set(pts)) == len(pts))
    return Landmarks.from_points(pts)


def _learn(L: Landmarks, start: object, how: str) -> tuple[object, ...]:
    """Algorithm 7 on ``L`` from ``start``, lean (``"lean"``), on the general loop
    (``"general"``) or keeping its trajectory (``"kept"``): all the robot did and read,
    where it ended and how far it went."""
    world = World(L, check=False)
    robot = world.robot(start=start, keep_trajectory=how == "kept")
    if how == "general":
        world._body(robot).SMALL = 0
    try:
        res = learn_paper(robot)
        got: object = (
            res.triangles,
            [(t, res.memory.reading(t), res.memory.inside(t)) for t in res.memory.triples()],
        )
    except MotionError as e:
        got = f"{type(e).__name__}: {e}"
    return got, robot.counters.as_dict(), world.path_length(robot), world.position(robot)


@given(st.one_of(landmark_sets(min_n=3, max_n=6), near_degenerate()), points)
def test_algorithm7_is_the_same_run_on_the_lean_paths(L, start):
    lean = _learn(L, start, "lean")
    assert lean == _learn(L, start, "general")
    assert lean == _learn(L, start, "kept")


def test_algorithm7_lean_on_uniform_landmarks_matches_the_general_loop():
    L = generate(9, seed=4)
    assert _learn(L, None, "lean") == _learn(L, None, "general") == _learn(L, None, "kept")


@given(
    st.lists(st.integers(-3, 3), min_size=3, max_size=3),
    st.lists(st.integers(-3, 3), min_size=3, max_size=3),
)
def test_the_order_after_an_event_among_three_is_the_rate_sorted_order(G, G1):
    order = sorted(range(3), key=lambda j: (G[j], G1[j], j))
    ties = {p for p in (1, 2) if (G[order[p - 1]], G1[order[p - 1]]) == (G[order[p]], G1[order[p]])}
    assert _order_after(G, G1) == (order, ties)
    assert _rank(G) == rank(G)


@given(st.lists(st.integers(-2, 2), min_size=1, max_size=5))
def test_the_rank_of_three_is_the_frame_rank(G):
    assert _rank(G) == rank(G)


# -- Proposition 1 at one tied pair, without its objects --------------------------------------
@given(st.one_of(landmark_sets(min_n=3, max_n=4), near_degenerate()), st.data())
def test_one_tied_pair_resolves_as_proposition1(L, data):
    labs = list(L.labels)[:4]
    x, y = data.draw(st.permutations(labs))[:2]
    table = {
        o: data.draw(st.sampled_from([TOWARD(v) for v in labs] + [AWAY(v) for v in labs]))
        for o in permutations(labs)
    }
    world = World(L, check=False)
    engine = world._body(world.robot(keep_trajectory=False))
    t = data.draw(st.fractions(min_value=-20, max_value=20, max_denominator=6))
    (ax, ay), (bx, by) = (L[v] for v in (x, y))
    mx, my = (F(ax) + F(bx)) / 2 - t * (F(by) - F(ay)), (F(ay) + F(by)) / 2 + t * (F(bx) - F(ax))
    X, Y, W = engine._frame.to_frame(mx, my)
    tr = engine._tracked_set([L.labels.index(v) for v in labs])
    G = [(X - a * W) ** 2 + (Y - b * W) ** 2 for a, b in zip(tr.lx, tr.ly, strict=True)]
    order, ties = rank(G)
    assume(len(ties) == 1)  # x and y tied, nothing else
    policy = _Choices(lambda r: table[r.order], tr.labs, engine._index)

    def outcome(fast: bool, rest: bool) -> object:
        try:
            if fast:
                return engine._one_pair(X, Y, W, tr, policy, order, ties, rest)
            return _Proposition1(engine, (X, Y, W), tr, policy, order, ties).resolve(rest)
        except MotionError as e:
            return str(e)

    for rest in (False, True):  # (with rest, a rest here is no error: None, as a TOWARD done)
        assert outcome(True, rest) == outcome(False, rest)
    assert true_reading(L, (mx, my), [tr.labs[j] for j in order]).ties == frozenset(ties)
