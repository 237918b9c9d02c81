"""Noisy sensors (issue 15): the ideal sensor unchanged, noisy ones seeded, filtered by the
median, with hysteresis, never crashing or hanging a strategy, and the scores of what is
learned (precision, recall, F1) against hand-made truths."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from distorder import generate, learn
from distorder.robot import Equidistant
from distorder.robot.strategies.noisy import navigation_budget
from distorder.world import Landmarks, World
from distorder.world.engine.polling import PollingEngine
from distorder.world.landmarks import default_landmarks, load
from distorder.world.scores import (
    boundary_vertices,
    edges_of_triangles,
    score,
    score_learned,
    weighted_dual_edges,
)
from distorder.world.sensors import ExactSensor, FlipSensor, RSSISensor, make_sensor
from distorder.world.verify import true_triangles


def _doc(res):
    d = res.to_dict()
    d["extra"] = {k: v for k, v in res.extra.items()}
    return d


def test_the_exact_sensor_is_unchanged():
    L = generate(15, seed=4)
    for strategy in ("walk", "paper"):
        a = learn(L, strategy)
        b = learn(World(L, sensor=ExactSensor()), strategy)
        assert a.to_dict() == b.to_dict()
        assert a.verification.matches_qhull
        assert a.extra["scores"]["edges"]["f1"] == 1.0
        assert a.extra["scores"]["hull"]["f1"] == 1.0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ideal_sensor_scores_exactly_one(seed):
    L = generate(20, seed=seed)
    s = score_learned(L, learn(L, "walk").triangles)
    assert (s["edges"].precision, s["edges"].recall, s["edges"].f1) == (1.0, 1.0, 1.0)
    assert s["hull"].f1 == 1.0


@pytest.mark.parametrize(
    "sensor", [RSSISensor(sigma=3.0, polls=3, seed=5), FlipSensor(p=0.1, polls=3, seed=5)]
)
def test_a_seed_gives_identical_runs(sensor):
    L = generate(8, seed=2)
    a, b = learn(L, "walk", sensor=sensor), learn(L, "walk", sensor=sensor)
    assert _doc(a) == _doc(b)
    assert a.path_length == b.path_length


def test_different_seeds_give_different_readings():
    pts = [(0.0, 0.0), (4.0, 0.0), (1.0, 3.0), (5.0, 5.0)]
    a = RSSISensor(sigma=4.0, seed=1).bind(pts).scores(1.0, 1.0, [0, 1, 2, 3])
    b = RSSISensor(sigma=4.0, seed=2).bind(pts).scores(1.0, 1.0, [0, 1, 2, 3])
    assert not np.array_equal(a, b)


@pytest.mark.parametrize("K", [1, 4, 9, 25])
def test_the_filter_is_the_median_of_K_polls(K):
    pts = [(0.0, 0.0), (4.0, 0.0), (1.0, 3.0)]
    sensor = RSSISensor(gamma=2.0, sigma=3.0, polls=K, seed=11)
    got = sensor.bind(pts).scores(1.0, 1.0, [0, 1, 2])
    # the truth, independently: path loss by hand, the same generator, numpy's median
    d = [math.dist((1.0, 1.0), p) for p in pts]
    base = np.array([-10 * 2.0 * math.log10(di) for di in d])
    eps = np.random.default_rng(11).normal(0.0, 3.0, (K, 3))
    assert np.allclose(got, base + np.median(eps, axis=0))


def test_offsets_shift_the_rss():
    pts = [(0.0, 0.0), (4.0, 0.0)]
    b = RSSISensor(offsets=(0.0, 10.0)).bind(pts)
    s = b.scores(1.0, 0.0, [0, 1])
    assert s[1] - s[0] == pytest.approx(10.0 - 25.0 * math.log10(3.0))


def test_flip_with_p_zero_is_the_exact_order():
    L = generate(9, seed=3)
    b = FlipSensor(p=0.0).bind(L.points())
    w = World(L)
    for x, y in [(0.1, 0.2), (0.7, 0.4), (0.33, 0.9)]:
        order = [L.labels[i] for i in np.argsort(-b.scores(x, y, range(len(L))))]
        assert tuple(order) == w.reading_at((x, y)).order


def test_the_flip_sensor_without_flips_does_not_lag():
    """With nothing to filter (p = 0) there is no moving window: "until l1 and l2 switch"
    stops at the first poll past the bisector (x = 5), not ``polls // 2`` polls later (as it
    would with ``p > 0``). The ideal sensor's stop, refined, is nearer still."""
    L = Landmarks.from_points([(0, 0), (10, 0), (3, 20)])
    stops = []
    for sensor in (None, FlipSensor(p=0.0, polls=9), FlipSensor(p=0.0, polls=9, window=9)):
        world = World(L, sensor=sensor)
        robot = world.robot("l1", engine="polling", delta=0.01)
        robot.toward("l2", until=Equidistant("l1", "l2"))
        stops.append(world.position(robot)[0])
    delta = 0.01
    assert 5 < stops[0] < stops[1] <= 5 + delta < stops[2]  # the window of 9 lags
    assert stops[0] - 5 <= delta / PollingEngine.REFINE**PollingEngine.PAIR_LEVELS
    assert FlipSensor(p=0.1, polls=9).width == 9


@pytest.mark.parametrize("h", [0.0, 3.0])
def test_hysteresis_delays_a_switch_by_its_margin(h):
    """TOWARD(l2) from l1 until l1 and l2 switch: without noise, the switch counts where
    the RSS gap ``10 gamma log10(d1 / d2)`` first reaches h dB."""
    L = Landmarks.from_points([(0, 0), (10, 0), (3, 20)])
    world = World(L, sensor=RSSISensor(gamma=2.5, hysteresis=h))
    robot = world.robot("l1", delta=0.01)
    robot.toward("l2", until=Equidistant("l1", "l2"))
    x = float(world.position(robot)[0])
    ratio = 10 ** (h / 25.0)  # d1 / d2 at the switch
    expect = 10 * ratio / (1 + ratio)
    assert expect < x <= expect + 0.011 or (h == 0 and 5 < x <= 5.011)


def test_noisy_sensors_refuse_the_exact_engine():
    w = World(default_landmarks(), sensor=RSSISensor(sigma=1.0))
    with pytest.raises(ValueError, match="polling engine"):
        w.robot(engine="exact")
    assert World(default_landmarks()).robot().sense().first  # the ideal one takes either


@pytest.mark.parametrize(
    "bad",
    [
        lambda: RSSISensor(sigma=-1),
        lambda: RSSISensor(polls=0),
        lambda: RSSISensor(gamma=0),
        lambda: FlipSensor(p=0.6),
        lambda: FlipSensor(p=-0.1),
        lambda: make_sensor("exact", sigma=1),
        # numpy takes no negative seed: refused when made, not at the first reading
        lambda: RSSISensor(seed=-1),
        lambda: FlipSensor(seed=-1),
        lambda: FlipSensor(seed=1.5),  # type: ignore[arg-type]
    ],
)
def test_bad_parameters_are_refused(bad):
    with pytest.raises(ValueError):
        bad()


@pytest.mark.slow
@pytest.mark.parametrize("strategy", ["walk", "paper"])
@pytest.mark.parametrize(
    "sensor",
    [
        RSSISensor(sigma=0.0),
        RSSISensor(sigma=4.0, seed=1),
        RSSISensor(sigma=12.0, seed=2),
        RSSISensor(sigma=4.0, polls=9, seed=3),
        RSSISensor(sigma=2.0, offset_sigma=6.0, shadowing=(3.0, 0.2), seed=4),
        FlipSensor(p=0.1, seed=5),
        FlipSensor(p=0.3, polls=3, seed=6),
    ],
)
def test_no_crash_no_hang_over_a_grid_of_noise(strategy, sensor):
    L = generate(7, seed=8)
    res = learn(L, strategy, sensor=sensor)
    s = res.extra["scores"]["edges"]
    assert 0.0 <= s["f1"] <= 1.0
    assert res.counters["navigations"] <= navigation_budget(strategy, 7)
    for a, b, why in res.extra["unsettled"]:
        assert a in L.labels and b in L.labels and why
    for key, c in res.extra["edge_confidence"].items():
        assert c is None or 0.5 < c <= 1.0, key


def test_precision_and_recall_of_a_hand_made_example():
    truth = {("a", "b"), ("b", "c"), ("a", "c"), ("c", "d")}
    learned = {("a", "b"), ("b", "c"), ("b", "d")}
    s = score(learned, truth)
    assert (s.true_positives, s.learned, s.truth) == (2, 3, 4)
    assert s.precision == pytest.approx(2 / 3) and s.recall == pytest.approx(1 / 2)
    assert s.f1 == pytest.approx(2 * (2 / 3) * (1 / 2) / (2 / 3 + 1 / 2))


def test_hull_vertices_of_a_hand_made_triangulation():
    # a square a b c d with its centre e: four triangles, the hull is the square
    tris = [("a", "b", "e"), ("b", "c", "e"), ("c", "d", "e"), ("a", "d", "e")]
    assert boundary_vertices(tris) == {"a", "b", "c", "d"}
    assert len(edges_of_triangles(tris)) == 8


def test_right_edges_can_bound_a_wrong_triangle():
    """Three Delaunay edges about a landmark of degree three bound a triangle that is not a
    face: the edges score 1, the triangles do not (the summary says both)."""
    L = Landmarks.from_points([(0, 0), (10, 0), (5, 9), (5, 3)], labels="abcd")
    faces = [("a", "b", "d"), ("b", "c", "d"), ("a", "c", "d")]  # d inside abc: by hand
    s = score_learned(L, [*faces, ("a", "b", "c")])
    assert s["edges"].f1 == 1.0 and s["hull"].f1 == 0.0  # every edge in two: no boundary
    assert (s["triangles"].true_positives, s["triangles"].learned) == (3, 4)
    assert s["triangles"].precision == 0.75 and s["triangles"].recall == 1.0
    assert score_learned(L, faces)["triangles"].f1 == 1.0


def test_the_weighted_dual_without_offsets_is_delaunay():
    L = default_landmarks()
    dual = weighted_dual_edges(L, [0.0] * len(L), 2.5, pixels=600)
    delaunay = edges_of_triangles(true_triangles(L))
    assert dual <= delaunay
    assert len(dual) >= len(delaunay) - 3  # only edges shorter than a pixel or off the box


def test_a_heavy_offset_grows_a_cell():
    """A beacon far louder than the others wins a large disk-like cell: more neighbours."""
    L = generate(12, seed=1)
    zero = weighted_dual_edges(L, [0.0] * 12, 2.5, pixels=300)
    loud = weighted_dual_edges(L, [30.0] + [0.0] * 11, 2.5, pixels=300)
    deg = lambda E: sum(1 for e in E if L.labels[0] in e)  # noqa: E731
    assert deg(loud) > deg(zero)


@pytest.mark.parametrize(
    "args",
    [
        ["--sensor", "rssi", "--sigma", "-1"],
        ["--sensor", "flip", "--p", "0.7"],
        ["--sensor", "rssi", "--polls", "0"],
        ["--sensor", "rssi", "--engine", "exact"],
        ["--sensor", "rssi", "--window", "0"],
        ["--sensor", "flip", "--window", "1001"],
        ["--sensor", "flip", "--tie-db", "-0.5"],
        ["--sensor", "rssi", "--hysteresis", "inf"],
        ["--sensor", "rssi", "--votes", "0"],
        ["--sensor", "rssi", "--shadowing", "4"],
        ["--sensor", "rssi", "--shadowing", "-1,5"],
        ["--sensor", "rssi", "--shadowing", "4,0"],
        ["--sensor", "flip", "--votes", "100000"],
    ],
)
def test_the_cli_refuses_bad_sensor_parameters(args, tmp_path, capsys):
    from distorder.cli import main

    p = tmp_path / "L.csv"
    generate(6, seed=1).save(p)
    assert main(["learn", str(p), "--quiet", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("distorder: error:")


def test_the_cli_learns_with_a_noisy_sensor(tmp_path, capsys):
    import json

    from distorder.cli import main

    p, out = tmp_path / "L.csv", tmp_path / "r.json"
    generate(8, seed=1).save(p)
    argv = ["learn", str(p), "--quiet", "--sensor", "rssi", "--sigma", "2", "--polls", "3"]
    assert main([*argv, "--seed", "7", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "edge F1" in text and "triangle F1" in text and "unsettled" in text
    doc = json.loads(out.read_text())
    scores = score_learned(load(p), doc["triangles"])
    assert doc["verification"]["triangles"] == {
        k: getattr(scores["triangles"], k) for k in ("precision", "recall", "f1")
    }
    assert doc["sensor"]["model"] == "rssi" and doc["sensor"]["sigma"] == 2.0
    edges = doc["verification"]["edges"]
    assert 0 <= edges["precision"] <= 1 and 0 <= edges["recall"] <= 1
    assert set(edges["confidence"]) == {f"{a}-{b}" for a, b in doc["edges"]}


def test_the_cli_sets_every_sensor_parameter_and_the_votes(tmp_path, capsys):
    """Each sensor option reaches the world's sensor (the JSON's ``sensor`` is the bound
    sensor's own record) and ``--votes`` the noisy guard (the result's ``votes``)."""
    import json

    from distorder.cli import main

    p, out = tmp_path / "L.csv", tmp_path / "r.json"
    generate(5, seed=1).save(p)
    flip = ["--sensor", "flip", "--p", "0.02", "--polls", "3", "--window", "2", "--tie-db", "0.5"]
    argv = ["learn", str(p), "--quiet", *flip, "--hysteresis", "0.25", "--votes", "2"]
    assert main([*argv, "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["votes"] == 2 and "2 votes at each point" in capsys.readouterr().out
    got = {k: doc["sensor"][k] for k in ("p", "polls", "window", "tie_db", "hysteresis")}
    assert got == {"p": 0.02, "polls": 3, "window": 2, "tie_db": 0.5, "hysteresis": 0.25}
    rssi = ["--sensor", "rssi", "--sigma", "1", "--window", "4", "--shadowing", "3,20"]
    assert main(["learn", str(p), "--quiet", *rssi, "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["sensor"]["window"] == 4 and doc["votes"] == 5
    assert doc["sensor"]["shadowing"] == [3.0, 20.0]


@settings(max_examples=30, deadline=None)
@given(
    scale=st.sampled_from([1e-300, 1e-200, 1e-160, 1.0, 1e150, 1e160, 1e250, 1e300]),
    seed=st.integers(0, 1000),
    model=st.sampled_from(["flip", "rssi"]),
)
def test_noise_free_sensors_read_the_exact_order_at_every_magnitude(scale, seed, model):
    """flip at p = 0 and rssi at sigma = 0 read the distance order at every magnitude a
    landmark file may hold: squared distances in world units overflowed beyond 1e154 and
    underflowed below 1e-160, and the order was garbage (F1 0.3)."""
    import warnings
    from fractions import Fraction

    rng = np.random.default_rng(seed)
    pts = [(float(x) * scale, float(y) * scale) for x, y in rng.uniform(0, 1, (8, 2))]
    sensor = FlipSensor(p=0.0) if model == "flip" else RSSISensor(sigma=0.0)
    x, y = (float(v) * scale for v in rng.uniform(-0.5, 1.5, 2))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow, underflow or division by zero
        got = np.argsort(-sensor.bind(pts).scores(x, y, range(8)), kind="stable").tolist()
    exact = [
        (Fraction(px) - Fraction(x)) ** 2 + (Fraction(py) - Fraction(y)) ** 2 for px, py in pts
    ]
    assert got == sorted(range(8), key=lambda i: exact[i])


@pytest.mark.parametrize("polls", [True, False, 0, 2.0, "3"])
def test_polls_that_are_no_count_are_refused_when_the_sensor_is_made(polls):
    """``polls=True`` was taken as one poll (a bool is an int to Python)."""
    for make in (RSSISensor, FlipSensor):
        with pytest.raises(ValueError, match=f"polls must be an integer from 1 to .*got {polls!r}"):
            make(polls=polls)
