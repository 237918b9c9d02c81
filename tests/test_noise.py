"""Strategies that cope with noise (issue 15): the moving-window filter and hysteresis while
moving, against brute-force truths; the robot-side filter at circumcenters, the planarity
pass, the repairs; every run ends at any noise; a seed gives one run; the pictures mark
what is wrong."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from distorder import generate, learn
from distorder.robot import AWAY, Equidistant, Reading, When
from distorder.robot.strategies.noisy import (
    empty_by_middle,
    euler,
    filtered_at,
    filtered_midpoint,
    navigation_budget,
    planar,
)
from distorder.robot.strategies.paper import circumcenter, circumcenter_acute
from distorder.world import Landmarks, World
from distorder.world.engine.base import Budget
from distorder.world.landmark_set import LandmarkError
from distorder.world.landmarks import default_landmarks
from distorder.world.scores import score_learned
from distorder.world.sensors import STANDING, FlipSensor, MovingMedian, RSSISensor
from distorder.world.verify import true_triangles

ROOT = Path(__file__).resolve().parents[1]

# -- the moving window -------------------------------------------------------------------------


@given(
    st.integers(min_value=1, max_value=9),
    st.lists(
        st.lists(st.floats(-100, 100, allow_nan=False), min_size=3, max_size=3),
        min_size=1,
        max_size=30,
    ),
)
def test_the_moving_window_is_the_median_of_the_last_readings(width, readings):
    """Brute force: the median of the last ``width`` readings pushed, per landmark."""
    f = MovingMedian(width, 3)
    for i, r in enumerate(readings):
        got = f.push(np.array(r))
        last = readings[max(0, i + 1 - width) : i + 1]
        for j in range(3):
            col = sorted(x[j] for x in last)
            m = len(col)
            want = col[m // 2] if m % 2 else (col[m // 2 - 1] + col[m // 2]) / 2
            assert got[j] == pytest.approx(want, abs=1e-12)


def test_a_reset_forgets_the_window():
    f = MovingMedian(3, 1)
    for v in (1.0, 2.0, 3.0):
        f.push(np.array([v]))
    f.reset(1)
    assert f.push(np.array([10.0]))[0] == 10.0


def _gap_db(gamma, p, a, b):
    """The RSS of ``b`` less that of ``a`` at ``p`` (dB): positive once ``b`` is nearer."""
    return 10 * gamma * math.log10(math.dist(p, a) / math.dist(p, b))


@pytest.mark.parametrize("h", [0.5, 3.0])
@pytest.mark.parametrize("width", [1, 5, 9])
def test_hysteresis_and_the_window_while_moving(h, width):
    """TOWARD(l2) from l1 until l1 and l2 switch, without noise: the filtered gap (the
    median of the last ``width`` polls, the gap ``width // 2`` polls back on this monotone
    approach) first reaches h dB. So at the stop the true gap is at least h, and the robot
    is at most ``width // 2 + 1`` polls past the point where it is h (found by bisection)."""
    a, b = (0.0, 0.0), (10.0, 0.0)
    L = Landmarks.from_points([a, b, (3, 20)])
    delta = 0.01
    world = World(L, sensor=RSSISensor(gamma=2.5, hysteresis=h, window=width))
    robot = world.robot("l1", delta=delta)
    robot.toward("l2", until=Equidistant("l1", "l2"))
    x = float(world.position(robot)[0])
    lo, hi = 5.0, 10.0
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if _gap_db(2.5, (mid, 0.0), a, b) < h else (lo, mid)
    assert _gap_db(2.5, (x, 0.0), a, b) >= h - 1e-9
    assert x - hi <= (width // 2 + 1) * delta + 1e-9


@st.composite
def _acute(draw: st.DrawFn) -> list[tuple[float, float]]:
    """Three points on a circle about (10, 10), every arc between them less than pi: an
    acute triangle (inscribed angles are half the arcs), drawn so, not filtered."""
    a = draw(st.floats(0.0, 2 * math.pi))
    g1 = draw(st.floats(0.5, math.pi - 0.2))
    g2 = draw(st.floats(max(0.4, math.pi + 0.2 - g1), math.pi - 0.2))
    r = draw(st.floats(4.0, 10.0))
    return [(10 + r * math.cos(t), 10 + r * math.sin(t)) for t in (a, a + g1, a + g1 + g2)]


@settings(max_examples=25, deadline=None)
@given(_acute(), st.sampled_from([3, 9, 25]))
def test_the_vertex_stop_is_confirmed_standing(pts, width):
    """Algorithm 3 (an acute triangle) with a lagging window and a margin, without noise:
    the stop is confirmed by a standing reading, which has no lag, so the true spread of
    the three RSS where it stopped is within STANDING margins (brute force from the true
    position), however far the window lags."""
    for i in range(3):  # every angle acute (as drawn): Algorithm 3 reaches the circumcenter
        (px, py), (qx, qy), (rx, ry) = pts[i], pts[i - 1], pts[i - 2]
        assert (qx - px) * (rx - px) + (qy - py) * (ry - py) > 0
    try:
        L = Landmarks.from_points(pts)
        world = World(L, sensor=RSSISensor(hysteresis=1.0, window=width))
    except LandmarkError:  # not in general position (an isosceles triangle)
        assume(False)
    robot = world.robot((-3.0, -2.0), delta=0.05, budget=Budget(max_path=1e4))
    r = circumcenter_acute(robot, "l1", "l2", "l3")
    p = tuple(float(c) for c in world.position(robot))
    rss = [-25 * math.log10(math.dist(p, q)) for q in L.points()]
    assert max(rss) - min(rss) <= STANDING * 1.0 + 1e-9, r


def test_on_a_bisector_the_noisy_polling_robot_slides():
    """Proposition 1: between AWAY(l1) and AWAY(l2), nearly opposite just above their
    midpoint, the robot slides up their bisector to where l3 is as near as l1 (the
    circumcenter, at height 5): its path is within 1.6 times that straight distance (it
    slides at every other poll, where the primitive changed). The ideal
    sensor's polling robot zig-zags there as in Fig. 3(c), and travels several times as
    far (brute force: the straight distance, from the true positions)."""
    L = Landmarks.from_points([(0, 0), (10, 0), (5.3, 5 + math.sqrt(49.91))])

    def policy(r):
        return AWAY("l1") if r.closer("l1", "l2") else AWAY("l2")

    paths = []
    for sensor in (RSSISensor(), None):
        world = World(L, sensor=sensor)
        robot = world.robot((5.001, 0.2), engine="polling", delta=0.02)
        robot.run(policy, When(lambda r: not r.closer("l1", "l3")))
        x, y = (float(c) for c in world.position(robot))
        assert abs(x - 5) < 0.05 and abs(y - 5) < 0.05
        paths.append(float(world.path_length(robot)))
    assert paths[0] <= 1.6 * 4.8 < 3 * 4.8 < paths[1]


# -- the robot side ----------------------------------------------------------------------------

labels6 = list("abcdef")


@given(st.permutations(labels6), st.sampled_from([("a", "b", "c"), ("b", "d", "f")]))
def test_the_middle_test_against_brute_force(order, t):
    """Nothing before the middle of the triple, by counting positions."""
    r = Reading(order)
    pos = sorted(order.index(x) for x in t)
    want = all(x in t for x in order[: pos[1]])
    assert empty_by_middle(r, t) == want


def test_at_an_exact_circumcenter_the_filtered_reading_is_the_exact_one():
    world = World(default_landmarks())
    robot = world.robot()
    for t in [("A", "B", "D"), ("A", "B", "K")]:
        circumcenter(robot, *t)
        exact = robot.sense()
        r, yes = filtered_at(robot, t, 3)
        assert r == exact  # the three tied where they are: Theorem 1's reading
        assert yes == (1.0 if tuple(sorted(t)) in set(true_triangles(world.landmarks)) else 0.0)


class _Scripted:
    """A robot that reads the given readings in turn (for the robot-side filters)."""

    def __init__(self, reads):
        self._reads = iter(reads)

    def sense(self):
        return next(self._reads)


@given(st.lists(st.permutations(labels6), min_size=1, max_size=7), st.data())
def test_the_filtered_midpoint_against_brute_force(orders, data):
    """The pair tied, every other landmark before it iff its mean rank is below the pair's
    mean (brute force over the votes), in mean-rank order; none between the two."""
    x, z = data.draw(st.permutations(labels6))[:2]
    r = filtered_midpoint(_Scripted([Reading(o) for o in orders]), x, z, len(orders))
    assert r.equidistant(x, z) and len(r.ties) == 1
    total = {w: sum(o.index(w) for o in orders) for w in labels6}  # the mean, times votes
    for w in labels6:
        if w not in (x, z):
            assert r.closer(w, x) == (2 * total[w] < total[x] + total[z])
    rest = [w for w in r.order if w not in (x, z)]
    assert [total[w] for w in rest] == sorted(total[w] for w in rest)


def test_at_an_exact_midpoint_the_filtered_reading_is_the_exact_one():
    """Lemma 1's reading: at the exact midpoint the filter changes nothing."""
    for x, z in [("A", "K"), ("A", "D"), ("B", "K")]:
        robot = World(default_landmarks()).robot()
        robot.toward(x)
        exact = robot.toward(z, until=Equidistant(x, z))
        assert filtered_midpoint(robot, x, z, 3) == exact


triangles = st.sets(
    st.tuples(*[st.sampled_from(labels6)] * 3)
    .filter(lambda t: len(set(t)) == 3)
    .map(lambda t: tuple(sorted(t))),
    max_size=12,
)


@given(triangles, st.data())
def test_the_planarity_pass(tris, data):
    """Every edge in at most two kept triangles; a triangle is dropped only when one of its
    edges has two kept triangles at least as confident (brute force over the result)."""
    conf = {t: data.draw(st.floats(0, 1)) for t in tris if data.draw(st.booleans())}
    kept, dropped = planar(set(tris), conf)
    assert kept | dropped == set(tris) and not kept & dropped

    def edges(t):
        return {(t[0], t[1]), (t[0], t[2]), (t[1], t[2])}

    for e in {e for t in kept for e in edges(t)}:
        assert sum(e in edges(t) for t in kept) <= 2
    for t in dropped:
        c = conf.get(t, 0.5)
        assert any(
            sum(e in edges(u) and conf.get(u, 0.5) >= c for u in kept) >= 2 for e in edges(t)
        )


def test_euler_counts_of_the_true_triangulation():
    L = generate(25, seed=3)
    tris = {tuple(sorted(t)) for t in true_triangles(L)}
    e = euler(tris, 25)
    assert e["triangles"] == e["expected"] and e["edges"] == e["expected_edges"]


# -- whole runs --------------------------------------------------------------------------------


def _doc(res):
    return json.dumps({**res.to_dict(), "extra": res.extra}, sort_keys=True, default=str)


@pytest.mark.slow
def test_a_seed_gives_one_filtered_run():
    L = generate(12, seed=5)
    s = RSSISensor(sigma=4.0, polls=9, seed=3)
    a, b = learn(L, "walk", sensor=s), learn(L, "walk", sensor=s)
    assert _doc(a) == _doc(b) and a.path_length == b.path_length
    c = learn(L, "walk", sensor=RSSISensor(sigma=4.0, polls=9, seed=4))
    assert _doc(a) != _doc(c)


@pytest.mark.slow
def test_the_ideal_sensor_scores_exactly_one_and_the_filter_does_not_lose_edges():
    L = generate(30, seed=1)
    exact = learn(L, "walk").extra["scores"]["edges"]
    assert (exact["precision"], exact["recall"], exact["f1"]) == (1.0, 1.0, 1.0)
    res = learn(L, "walk", sensor=RSSISensor(sigma=1.0, polls=9, seed=1))
    assert res.extra["scores"]["edges"]["f1"] >= 0.9  # measured 0.98 (bench_noise)
    assert res.extra["euler"]["triangles"] == len(res.triangles)


@pytest.mark.slow
@settings(max_examples=12)
@given(
    st.sampled_from(["walk", "paper"]),
    st.one_of(
        st.builds(
            lambda s, k, seed: RSSISensor(sigma=s, polls=k, seed=seed),
            st.floats(0, 12),
            st.sampled_from([1, 3, 9]),
            st.integers(0, 99),
        ),
        st.builds(
            lambda p, k, seed: FlipSensor(p=p, polls=k, seed=seed),
            st.floats(0, 0.3),
            st.sampled_from([1, 3]),
            st.integers(0, 99),
        ),
    ),
    st.integers(0, 50),
)
def test_no_crash_no_hang_at_any_noise(strategy, sensor, seed):
    """Up to 12 dB or p = 0.3: every run returns a scored result within its budgets."""
    n = 9 if strategy == "walk" else 6
    L = generate(n, seed=seed)
    res = learn(L, strategy, sensor=sensor)
    assert 0.0 <= res.extra["scores"]["edges"]["f1"] <= 1.0
    assert res.counters["navigations"] <= navigation_budget(strategy, n)  # a refused one uncounted
    assert res.extra["stop_reason"] is None or isinstance(res.extra["stop_reason"], str)
    for key, c in res.extra["edge_confidence"].items():
        assert c is None or 0.5 < c <= 1.0, key


@pytest.mark.slow
def test_scores_against_the_truth_are_recomputed_independently():
    L = generate(15, seed=2)
    res = learn(L, "walk", sensor=FlipSensor(p=0.05, polls=3, seed=2))
    assert res.extra["scores"]["edges"] == score_learned(L, res.triangles)["edges"].as_dict()


# -- pictures ----------------------------------------------------------------------------------


def test_the_result_picture_marks_unsettled_edges_and_the_score():
    from distorder.viz import plot_result

    L = generate(12, seed=3)
    res = learn(L, "walk", sensor=RSSISensor(sigma=4.0, polls=9, seed=1))
    texts = [t.get_text() for t in plot_result(L, res)[-1].get_texts()]
    assert any("edge F1" in t and "rssi sensor, σ 4 dB, 9 polls" in t for t in texts)
    if res.extra["unsettled"]:
        assert any(t.startswith("unsettled (") for t in texts)
    exact = [t.get_text() for t in plot_result(L, learn(L, "walk"))[-1].get_texts()]
    assert not any("edge F1" in t or "unsettled" in t for t in exact)


def test_the_viewer_holds_the_true_reading_beside_the_noisy_one():
    from distorder.viz import viewer_data

    L = generate(8, seed=4)
    world = World(L, sensor=RSSISensor(sigma=4.0, seed=2))
    robot = world.robot()
    for lab in ("l1", "l5", "l3"):
        robot.toward(lab, track=("l1", "l3", "l5"))
    record = world.record(robot)
    data = viewer_data(world, record)
    differ = 0
    for f in data["frames"]:
        v = record.trajectory[f["vertex"]]
        true = world.reading_at(world.vertex_point(v), v.at.order)  # the exact reading
        assert f["true"] == str(true) and f["reading"] == str(v.at)
        differ += f["true"] != f["reading"]
    assert differ > 0  # 4 dB of noise misorders some readings
    ideal = World(L)
    r = ideal.robot()
    r.toward("l2")
    assert "true" not in viewer_data(ideal, ideal.record(r))["frames"][0]


def test_bench_noise_draws_its_plot_from_rows(tmp_path):
    rows = [
        {"kind": "rssi", "strategy": "walk", "n": 30, "K": 9, "sigma": s, "f1": f, "sd": 0.01}
        for s, f in ((0.0, 1.0), (1.0, 0.98), (4.0, 0.9))
    ]
    src = tmp_path / "rows.json"
    src.write_text(json.dumps(rows))
    out = tmp_path / "f1.png"
    subprocess.run(
        [sys.executable, str(ROOT / "benchmarks/bench_noise.py"), "--only", "", "--plot"]
        + [str(out), "--merge", str(src)],
        check=True,
        capture_output=True,
    )
    assert out.stat().st_size > 10_000


@given(
    st.lists(st.tuples(*[st.sampled_from("abcdef")] * 3), min_size=1, max_size=8),
    st.data(),
)
def test_an_edge_s_confidence_is_the_best_of_its_visited_triangles(raw, data):
    """The docstring's rule, against a brute force: the best vote fraction of a triangle on
    the edge that was visited, None only if none was (an inferred triangle made it None)."""
    from distorder.robot.strategies.noisy import edge_confidence
    from distorder.robot.strategies.result import triple

    triangles = sorted({triple(*t) for t in raw if len(set(t)) == 3})
    assume(triangles)
    visited = data.draw(st.lists(st.sampled_from(triangles), unique=True))
    conf = {t: data.draw(st.floats(0, 1)) for t in visited}
    got = edge_confidence(triangles, conf)
    edges = {e for a, b, c in triangles for e in ((a, b), (a, c), (b, c))}
    assert set(got) == edges
    for a, b in edges:
        votes = [conf[t] for t in triangles if t in conf and a in t and b in t]
        assert got[(a, b)] == (max(votes) if votes else None)
