"""The paper's tasks on the command line: routes, the smallest W, the patrol drive, graphs."""

from __future__ import annotations

import json

import pytest

from distorder.cli import main
from distorder.world import generate
from distorder.world.landmarks import Landmarks
from distorder.world.verify import true_hull


@pytest.fixture
def lfile(tmp_path):
    p = tmp_path / "l.csv"
    p.write_text(generate(30, seed=7).to_csv())
    return p


def _inner(n=30, seed=7):
    L = generate(n, seed=seed)
    return sorted(set(L.labels) - set(true_hull(L)))


def test_route_json_has_the_route_and_the_world_side_lengths(lfile, tmp_path, capsys):
    out = tmp_path / "r.json"
    assert (
        main(["route", str(lfile), "--from", "l1", "--to", "l20", "--json", str(out), "--quiet"])
        == 0
    )
    doc = json.loads(out.read_text())
    assert doc["route"][0] == "l1" and doc["route"][-1] == "l20"
    assert doc["straight"] <= doc["shortest_in_graph"] + 1e-9 <= doc["length"] + 2e-9
    assert "hops" in capsys.readouterr().out


@pytest.mark.parametrize("rule", ["greedy", "short"])
def test_both_routing_rules_arrive(lfile, rule, capsys):
    assert main(["route", str(lfile), "--from", "l3", "--to", "l9", "--rule", rule, "--quiet"]) == 0
    assert f"route ({rule}" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["route", "{f}", "--from", "zz", "--to", "l2"], "--from 'zz'"),
        (["route", "{f}", "--from", "l1", "--to", "zz"], "--to 'zz'"),
        (["route", "{f}", "--from", "l1", "--to", "l2", "--rule", "compass"], "--rule"),
        (["patrol", "{f}", "--protect", "{inner}", "--laps", "-2"], "--laps"),
        (["learn", "{f}", "--graphs", "mst"], "minimum spanning tree"),
        (["learn", "{f}", "--graphs", "nn,knn"], "unknown graph 'knn'"),
    ],
)
def test_task_mistakes_are_one_line_and_exit_2(lfile, argv, message, capsys):
    argv = [a.format(f=lfile, inner=_inner()[0]) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]


@pytest.mark.slow
def test_patrol_smallest_and_laps(lfile, tmp_path, capsys):
    inner = _inner()[:2]
    out = tmp_path / "p.json"
    assert (
        main(
            [
                "patrol",
                str(lfile),
                "--protect",
                ",".join(inner),
                "--smallest",
                "--laps",
                "2",
                "--json",
                str(out),
                "--quiet",
            ]
        )
        == 0
    )
    doc = json.loads(out.read_text())
    assert set(inner) <= set(doc["W"]) and len(doc["W"]) <= len(doc["greedy_W"])
    assert doc["laps"] == 2 and doc["lap_length"] > 0 and doc["laps_check"]["inside"]
    assert doc["check"]["valid"]
    assert "strictly inside every lap" in capsys.readouterr().out


def test_a_greedy_w_as_small_as_the_smallest_is_the_one_patrolled(tmp_path):
    """On 40 landmarks protecting l38 the greedy W (around l38) has the smallest size: it is
    the W patrolled, not another as small across the set, and the picture draws it once."""
    p, out, svg = tmp_path / "l.csv", tmp_path / "p.json", tmp_path / "p.svg"
    p.write_text(generate(40, seed=2).to_csv())
    argv = ["patrol", str(p), "--protect", "l38", "--smallest", "--quiet"]
    assert main([*argv, "--json", str(out), "--plot", str(svg)]) == 0
    doc = json.loads(out.read_text())
    assert doc["W"] == doc["greedy_W"] and doc["cycle"] == doc["greedy_cycle"]
    assert doc["check"] == {"valid": True, "minimal": True}
    text = svg.read_text()
    assert "smallest W, the greedy one (Algorithm 9)" in text and "<pattern" not in text


def test_learn_graphs_in_the_json(lfile, tmp_path):
    out = tmp_path / "g.json"
    assert (
        main(["learn", str(lfile), "--graphs", "nn,gabriel,rng", "--json", str(out), "--quiet"])
        == 0
    )
    doc = json.loads(out.read_text())
    assert set(doc["graphs"]) == {"nn", "gabriel", "rng"}
    assert all(v["matches"] for v in doc["graphs_verification"].values())
    edges = {tuple(e) for e in doc["edges"]}
    assert {tuple(e) for e in doc["graphs"]["rng"]} <= {tuple(e) for e in doc["graphs"]["gabriel"]}
    assert {tuple(e) for e in doc["graphs"]["gabriel"]} <= edges
    assert doc["stats"]["graph_navigations"] > 0


@pytest.mark.slow
def test_pictures_of_the_tasks(lfile, tmp_path):
    from PIL import Image

    route_png, patrol_png = tmp_path / "r.png", tmp_path / "p.svg"
    assert (
        main(
            [
                "route",
                str(lfile),
                "--from",
                "l1",
                "--to",
                "l20",
                "--plot",
                str(route_png),
                "--quiet",
            ]
        )
        == 0
    )
    assert max(Image.open(route_png).size) >= 800
    inner = "l15,l16"  # the greedy W has 6 landmarks, the smallest 5
    assert (
        main(
            [
                "patrol",
                str(lfile),
                "--protect",
                inner,
                "--smallest",
                "--laps",
                "1",
                "--plot",
                str(patrol_png),
                "--quiet",
            ]
        )
        == 0
    )
    svg = patrol_png.read_text()
    assert "greedy W (Algorithm 9)" in svg and "smallest W" in svg and "laps driven" in svg
    assert "<pattern" in svg  # the smallest hatched over the greedy


def test_dpi_sets_the_picture_size(lfile, tmp_path):
    from PIL import Image

    small, large = tmp_path / "s.png", tmp_path / "l.png"
    assert main(["learn", str(lfile), "--plot", str(small), "--dpi", "40", "--quiet"]) == 0
    assert main(["learn", str(lfile), "--plot", str(large), "--quiet"]) == 0
    w40, w = Image.open(small).size[0], Image.open(large).size[0]
    assert max(Image.open(large).size) >= 800 and w40 < w / 2
    assert main(["learn", str(lfile), "--plot", str(small), "--dpi", "5000"]) == 2


def test_a_patrol_from_a_memory_misled_by_polling_is_one_line_exit_3(tmp_path, capsys):
    """Algorithm 7 on the polling engine at a coarse step learned this set's triangulation
    exactly, but its memory's triangles of all six landmarks do not tile a disk (found by a
    fuzz): 'patrol --strategy paper' ended in a traceback ('ValueError: boundary edges do
    not form a simple cycle'). Exact readings, the same set: a valid minimal W."""
    p = tmp_path / "l.csv"
    Landmarks.from_points([(33, 23), (-40, -15), (-39, 46), (-11, -25), (7, -39), (-19, -4)]).save(
        p
    )
    argv = ["patrol", str(p), "--protect", "l6,l4", "--strategy", "paper", "--quiet"]
    assert main([*argv, "--engine", "polling", "--delta", "7.9"]) == 3
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "do not tile a disk (inexact readings" in err, err
    assert main(argv) == 0
    assert "valid and minimal" in capsys.readouterr().out


def test_a_patrols_summary_names_its_picture_and_animation_alike(lfile, tmp_path, capsys):
    """patrol's lines are ``name: value``; its animation's line was indented as learn's
    right-aligned summary (``     animation: p.gif``) under ``plot: p.png``."""
    png, gif = tmp_path / "p.png", tmp_path / "p.gif"
    argv = ["patrol", str(lfile), "--protect", _inner()[0], "--quiet"]
    assert main([*argv, "--plot", str(png), "--animate", str(gif), "--frames", "5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert f"plot: {png}" in lines and f"animation: {gif} (5 frames)" in lines, lines


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (["learn"], "{:>14}: {}"),
        (["hull"], "{}: {}"),
        (["route", "--from", "l1", "--to", "l20"], "{}: {}"),
        (["patrol", "--protect", "INNER"], "{}: {}"),
    ],
)
def test_the_json_written_is_said_as_the_pictures_are(lfile, tmp_path, capsys, argv, line):
    """``--plot`` and ``--animate`` say what they wrote; ``--json`` wrote its file without a
    word (and not at all to standard output, ``--json -``, where the JSON is the output)."""
    out = tmp_path / "r.json"
    command, *rest = [_inner()[0] if a == "INNER" else a for a in argv]
    assert main([command, str(lfile), *rest, "--json", str(out), "--quiet"]) == 0
    assert line.format("json", out) in capsys.readouterr().out.splitlines()
    assert json.loads(out.read_text())
    assert main([command, str(lfile), *rest, "--json", "-", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out) and "json:" not in captured.err
