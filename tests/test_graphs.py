"""Proximity graphs and routes the robot learns, against an exact brute force written here
(squared distances of integer points; no code under test decides the truth)."""

from __future__ import annotations

from fractions import Fraction
from itertools import combinations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from distorder.robot.strategies import learn
from distorder.robot.strategies.graphs import (
    LandmarkReadings,
    emst_is_not_local,
    gabriel_graph,
    nearest_neighbour_graph,
    relative_neighbourhood_graph,
    route,
)
from distorder.world import Landmarks, World, generate
from distorder.world.graphs import (
    check_graph,
    route_metrics,
    true_emst,
    true_gabriel_graph,
    true_nearest_neighbour_graph,
    true_rng,
)


def _d2(L: Landmarks, a: str, b: str) -> Fraction:
    (ax, ay), (bx, by) = (tuple(map(Fraction, L[x])) for x in (a, b))
    return (ax - bx) ** 2 + (ay - by) ** 2


def brute_nn(L):
    return sorted(
        {
            tuple(sorted((a, min((b for b in L.labels if b != a), key=lambda b: _d2(L, a, b)))))
            for a in L.labels
        }
    )


def brute_gabriel(L):
    out = []
    for a, b in combinations(sorted(L.labels), 2):
        if all(_d2(L, a, c) + _d2(L, b, c) > _d2(L, a, b) for c in L.labels if c not in (a, b)):
            out.append((a, b))
    return out


def brute_rng(L):
    out = []
    for a, b in combinations(sorted(L.labels), 2):
        ab = _d2(L, a, b)
        if not any(max(_d2(L, a, c), _d2(L, b, c)) < ab for c in L.labels if c not in (a, b)):
            out.append((a, b))
    return out


def brute_emst(L):
    """Prim's algorithm over all pairs, exact."""
    labs = sorted(L.labels)
    inside, out = {labs[0]}, []
    while len(inside) < len(labs):
        d, a, b = min((_d2(L, a, b), a, b) for a in inside for b in labs if b not in inside)
        inside.add(b)
        out.append(tuple(sorted((a, b))))
    return sorted(out)


@pytest.mark.slow
@settings(max_examples=25, deadline=None)
@given(
    n=st.integers(4, 22),
    seed=st.integers(0, 10_000),
    layout=st.sampled_from(["uniform", "clustered", "circle"]),
)
def test_the_graphs_the_robot_learns_are_the_true_ones(n, seed, layout):
    L = generate(n, seed=seed, layout=layout)
    robot = World(L).robot(keep_trajectory=False)
    res = learn(robot, "walk")
    at = LandmarkReadings(robot)
    assert nearest_neighbour_graph(at) == brute_nn(L)
    assert at.visits == n  # one navigation per landmark
    gg, spent = gabriel_graph(robot, res.edges)
    assert gg == brute_gabriel(L) and spent == len(res.edges)
    assert relative_neighbourhood_graph(at, res.edges) == brute_rng(L)
    assert at.visits == n  # the RNG reused the readings at the landmarks
    # the world-side truth used by the CLI agrees with the brute force
    assert true_nearest_neighbour_graph(L) == brute_nn(L)
    assert true_gabriel_graph(L, res.edges) == brute_gabriel(L)
    assert true_rng(L, res.edges) == brute_rng(L)
    assert true_emst(L, res.edges) == brute_emst(L)


def test_a_wrong_graph_is_reported():
    L = generate(12, seed=4)
    truth = brute_gabriel(L)
    c = check_graph(truth[1:] + [("l1", "zz")], truth)
    assert not c.matches and c.missing == truth[:1] and c.extra == [("l1", "zz")]
    assert c.recall == pytest.approx((len(truth) - 1) / len(truth))


@settings(max_examples=20, deadline=None)
@given(
    n=st.integers(5, 30),
    seed=st.integers(0, 10_000),
    rule=st.sampled_from(["greedy", "short"]),
    pick=st.tuples(st.integers(0, 10**6), st.integers(0, 10**6)),
)
def test_routes_on_the_learned_map_arrive_getting_closer_at_every_hop(n, seed, rule, pick):
    """Bose & Morin's lemma: on a Delaunay triangulation every landmark other than the
    target has a neighbour closer to it, so a rule that always steps closer arrives."""
    L = generate(n, seed=seed)
    world = World(L)
    robot = world.robot(keep_trajectory=False)
    res = learn(robot, "walk")
    labs = sorted(L.labels)
    s, t = labs[pick[0] % n], labs[pick[1] % n]
    before = robot.counters.navigations
    path = route(robot, res.edges, s, t, rule=rule)
    assert path[0] == s and path[-1] == t and len(set(path)) == len(path)
    edges = set(res.edges)
    for u, v in zip(path, path[1:], strict=False):
        assert tuple(sorted((u, v))) in edges
        assert _d2(L, v, t) < _d2(L, u, t)
    if rule == "greedy":  # each hop goes to the neighbour nearest the target
        for u, v in zip(path, path[1:], strict=False):
            nbrs = {x for e in edges if u in e for x in e} - {u}
            assert v == min(nbrs, key=lambda x: _d2(L, x, t))
    else:  # each hop is the shortest among those that get closer
        for u, v in zip(path, path[1:], strict=False):
            nbrs = {x for e in edges if u in e for x in e} - {u}
            closer = [x for x in nbrs if _d2(L, x, t) < _d2(L, u, t)]
            assert v == min(closer, key=lambda x: _d2(L, u, x))
    assert world.position(robot) == tuple(map(Fraction, L[t]))
    reading = 1 if s != t else 0  # a route to itself reads nothing at its end
    assert robot.counters.navigations - before == len(path) + reading  # reading, to s, hops
    m = route_metrics(L, path, res.edges)
    assert m["straight"] <= m["shortest_in_graph"] + 1e-9 <= m["length"] + 2e-9


def test_a_route_from_a_landmark_to_itself_is_the_drive_there():
    """It cost two navigations: the reading at the target, then the drive to the source."""
    L = generate(10, seed=2)
    world = World(L)
    robot = world.robot()
    res = learn(robot, "walk")
    before = robot.counters.navigations
    assert route(robot, res.edges, "l4", "l4") == ["l4"]
    assert robot.counters.navigations - before == 1
    assert world.position(robot) == tuple(map(Fraction, L["l4"]))


def test_routing_refuses_what_is_not_a_triangulation():
    L = generate(10, seed=2)
    robot = World(L).robot()
    with pytest.raises(ValueError, match="closer"):
        route(robot, [("l1", "l2")], "l1", "l5")
    with pytest.raises(ValueError, match="rule"):
        route(robot, [("l1", "l2")], "l1", "l2", rule="compass")


def test_the_emst_is_not_decided_by_comparisons_with_a_common_endpoint():
    first, second = (Landmarks.from_points(p, labels="abcd") for p in emst_is_not_local())
    w1, w2 = World(first), World(second)  # both in general position (validated)
    for lab in "abcd":
        assert w1.reading_at(first[lab]) == w2.reading_at(second[lab])
    assert brute_rng(first) == brute_rng(second)
    assert brute_emst(first) != brute_emst(second)


@settings(max_examples=10, deadline=None)
@given(n=st.integers(5, 12), seed=st.integers(0, 10_000))
def test_a_polling_robot_learns_the_gabriel_graph_too(n, seed):
    """A polling robot stops just past a midpoint, where the pair is not tied: the Gabriel
    test must not need the tie (it once found no edge at all there). With the step far
    below every gap of the readings involved, the polled answer is the exact one."""
    L = generate(n, seed=seed)
    world = World(L)
    edges = learn(world.robot(keep_trajectory=False), "walk").edges
    robot = world.robot(engine="polling", delta=1e-4 * world.extent, keep_trajectory=False)
    gg, spent = gabriel_graph(robot, edges)
    assert spent == len(edges)
    assert gg == brute_gabriel(L)


def test_learn_plot_draws_each_graph_learned_as_its_band(tmp_path, monkeypatch):
    """``learn --graphs nn,gabriel,rng --plot``: each graph is a band of its own colour
    beneath the Delaunay edges, through exactly the true graph's edges (brute force over
    Fractions), with its size in the legend; the picture without --graphs has none."""
    from matplotlib.colors import to_hex

    import distorder.cli as cli
    from distorder.viz.result import GRAPH_BANDS

    L = generate(14, seed=4)
    L.save(tmp_path / "l.csv")
    drawn: list[object] = []
    monkeypatch.setattr(cli, "_save", lambda ax, path, dpi: drawn.append(ax))
    argv = ["learn", str(tmp_path / "l.csv"), "--quiet", "--plot", str(tmp_path / "p.png")]
    assert cli.main([*argv, "--graphs", "nn,gabriel,rng"]) == 0
    assert cli.main(argv) == 0
    with_graphs, without = drawn
    truth = {"nn": brute_nn(L), "gabriel": brute_gabriel(L), "rng": brute_rng(L)}
    for name, (words, colour, width) in GRAPH_BANDS.items():
        (band,) = [c for c in with_graphs.collections if list(c.get_linewidths()) == [width]]
        at = {tuple(map(float, L[x])): x for x in L.labels}
        got = sorted(tuple(sorted(at[tuple(p)] for p in seg)) for seg in band.get_segments())
        assert got == truth[name], name
        assert to_hex(band.get_colors()[0]) == colour
        texts = [t.get_text() for t in with_graphs.get_legend().get_texts()]
        assert f"{words} ({len(truth[name])})" in texts
    widths = [[w] for _, _, w in GRAPH_BANDS.values()]
    assert not [c for c in without.collections if list(c.get_linewidths()) in widths]
