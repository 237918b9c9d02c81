"""The command line: every command, the JSON shape, every class of bad input."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from distorder.cli import main
from distorder.robot.strategies.result import edges_of
from distorder.world import World
from distorder.world.landmark_files import parse_csv
from distorder.world.landmarks import Landmarks, generate, load, sample
from distorder.world.verify import same_cycle, true_hull, true_triangles


@pytest.fixture
def landmarks_file(tmp_path):
    L = generate(9, seed=4)
    p = tmp_path / "l.csv"
    L.save(p)
    return L, p


def test_learn_prints_summary_and_writes_the_documented_json(landmarks_file, tmp_path, capsys):
    L, p = landmarks_file
    out = tmp_path / "r.json"
    assert main(["learn", str(p), "--strategy", "paper", "--json", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    for key in (
        "landmarks",
        "triangles",
        "hull",
        "navigations",
        "primitives",
        "sensor events",
        "path length",
        "wall time",
        "verification",
    ):
        assert key in text
    doc = json.loads(out.read_text())
    assert list(doc) == [
        "landmarks",
        "strategy",
        "triangles",
        "edges",
        "hull",
        "stats",
        "verification",
        "sensor",
        "engine",
    ]
    assert doc["sensor"] == {"model": "exact"}
    assert doc["engine"] == {"name": "exact", "delta": None}
    assert doc["verification"]["edges"]["f1"] == 1.0
    assert doc["landmarks"] == [{"label": lab, "x": x, "y": y} for lab, x, y in L]
    assert doc["strategy"] == "paper"
    assert doc["triangles"] == [list(t) for t in true_triangles(L)]
    assert all(t == sorted(t) for t in doc["triangles"]) and doc["triangles"] == sorted(
        doc["triangles"]
    )
    assert doc["edges"] == sorted(sorted(e) for e in doc["edges"])
    assert same_cycle(doc["hull"], true_hull(L))
    assert set(doc["stats"]) == {
        "navigations",
        "primitives",
        "sensor_events",
        "slides",
        "runs",
        "glances",
        "path_length",
    }
    assert doc["stats"]["navigations"] == 84 and isinstance(doc["stats"]["path_length"], float)
    assert doc["verification"]["truth"].startswith("exact (")  # which exact truth was used
    ver = {k: doc["verification"][k] for k in ("matches_qhull", "missing", "extra")}
    assert ver == {"matches_qhull": True, "missing": [], "extra": []}


def test_the_json_says_how_the_run_was_made_and_is_strict_json(tmp_path, capsys):
    """The JSON could not reproduce a run (no engine, no polling step, no slides, a noisy
    walk without its objective), and a path beyond the float range (a sliver's circle
    1e398 away) was written ``Infinity``, which strict parsers refuse."""
    far = tmp_path / "far.json"
    pts = [(9.145297958284514e198, -9.307518444611334e-06), (-3.227503941919347e199, 0.937)]
    pts.append((-4.993803823000385e-201, 0.4705979705826304))
    Landmarks.from_points(pts).save(far)
    out = tmp_path / "r.json"
    assert main(["learn", str(far), "--json", str(out), "--quiet"]) == 0
    strict = json.loads(out.read_text(), parse_constant=lambda c: pytest.fail(c))
    assert strict["stats"]["path_length"] is None  # beyond the float range
    assert "path length: inf" in capsys.readouterr().out  # as the summary says
    small = tmp_path / "s.csv"
    generate(9, seed=4).save(small)
    assert main(["learn", str(small), "--engine", "polling", "--json", str(out), "--quiet"]) == 0
    doc = json.loads(out.read_text())
    assert doc["engine"]["name"] == "polling" and doc["engine"]["delta"] > 0
    assert doc["stats"]["slides"] == 0 and doc["stats"]["runs"] > 0  # polling slides none
    args = ["learn", str(small), "--sensor", "flip", "--p", "0.05", "--json", str(out), "--quiet"]
    assert main(args) == 0
    doc = json.loads(out.read_text())
    assert doc["objective"] == "navigations" and doc["engine"]["name"] == "polling"


def test_learn_on_the_polling_engine(landmarks_file, capsys):
    _, p = landmarks_file
    assert main(["learn", str(p), "--engine", "polling", "--delta", "0.2", "--quiet"]) == 0
    assert "matches the exact Delaunay triangulation" in capsys.readouterr().out


def test_hull_and_patrol(landmarks_file, tmp_path, capsys):
    L, p = landmarks_file
    hull_json = tmp_path / "h.json"
    assert main(["hull", str(p), "--json", str(hull_json), "--quiet"]) == 0
    assert same_cycle(capsys.readouterr().out.splitlines()[0].split(), true_hull(L))
    assert json.loads(hull_json.read_text())["matches_qhull"] is True
    inner = next(lab for lab in L.labels if lab not in true_hull(L))
    pj = tmp_path / "p.json"
    assert main(["patrol", str(p), "--protect", inner, "--json", str(pj), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "patrol cycle" in out and "valid and minimal" in out
    doc = json.loads(pj.read_text())
    assert (
        inner in doc["W"]
        and inner not in doc["cycle"]
        and doc["check"] == {"valid": True, "minimal": True}
    )


def test_the_summary_gives_each_lower_bound_it_can_and_says_why_not(
    landmarks_file, monkeypatch, capsys
):
    """``--start 1e300,1e300``: the walk's own bound overflowed squaring the start and the
    circumcenter MST, which counts no start, was dropped with it; the paper's own bound
    was left out without a word above 20,000 navigations (n = 60, C(60, 3) = 34,220).
    Each bound is computed on its own, and where one is not given the summary says why."""
    import distorder.cli as cli
    from distorder.robot.strategies import LearnResult
    from distorder.world import bounds
    from distorder.world.verify import Verification, path_lower_bound

    L, p = landmarks_file
    assert main(["learn", str(p), "--start", "1e300,1e300", "--quiet"]) == 0
    row = next(x for x in capsys.readouterr().out.splitlines() if "path length:" in x)
    mst = path_lower_bound(L, true_triangles(L))
    assert f"circumcenter MST {cli._length(mst)}, ratio " in row
    far = cli._length(float(np.hypot(1e300, 1e300)))  # the start to the landmarks near 0
    assert f"the walk's own lower bound from its start {far}, ratio 1.0" in row

    big = generate(52, seed=1)  # C(52, 3) = 22,100 navigations
    truth = true_triangles(big)
    ver = Verification(True, [], [], True, 0, "exact")
    result = LearnResult("paper", list(big.labels), truth, [], [], {}, path_length=1e9)
    own = bounds.paper_lower_bound(big, (0.0, 0.0))
    text = cli._bound(big, result, ver, (0.0, 0.0))
    assert f"the paper's own lower bound from its start {cli._length(own)}, ratio" in text
    monkeypatch.setattr(bounds, "PAPER_TRIPLES_MAX", 20_000)
    text = cli._bound(big, result, ver, (0.0, 0.0))
    assert "the paper's own lower bound: not computed (22,100 triples, more than the 20,000" in text
    assert f"circumcenter MST {cli._length(path_lower_bound(big, truth))}" in text


def test_a_hull_that_cannot_be_read_says_why(landmarks_file, tmp_path, monkeypatch, capsys):
    """Triangles that close on themselves (the four faces of a tetrahedron, as a misled
    polling robot learned on ``random 8 --seed 1`` at ``--delta`` a tenth of the extent)
    have no boundary: ``hull`` printed an empty line and ``0 hull landmarks``. It says
    why, in its output and its JSON, and the summary's hull row too."""
    import distorder.cli as cli
    from distorder.learning import attach
    from distorder.robot.strategies import LearnResult

    L, p = landmarks_file
    four = sorted(L.labels)[:4]
    closed = list(itertools.combinations(four, 3))
    real = cli._learn_with_robot

    def misled(world, args, strategy):
        _, robot, _ = real(world, args, strategy)
        own = LearnResult.build("walk", L.labels, closed, robot)
        return attach(world, robot, own), robot, own

    monkeypatch.setattr(cli, "_learn_with_robot", misled)
    out = tmp_path / "h.json"
    assert main(["hull", str(p), "--json", str(out), "--quiet"]) == 1
    first = capsys.readouterr().out.splitlines()[0]
    assert first == (
        "no hull: the 4 triangles learned do not tile a disk (no boundary edges: every edge "
        "is in two triangles, which close on themselves)"
    )
    doc = json.loads(out.read_text())
    assert doc["hull"] == [] and doc["hull_error"] == first.removeprefix("no hull: ")
    assert main(["learn", str(p), "--quiet"]) == 1
    assert "hull: (the 4 triangles learned do not tile a disk (no boundary" in (
        capsys.readouterr().out
    )


def test_hull_plot_draws_the_true_hull(landmarks_file, tmp_path, monkeypatch):
    """``hull --plot``: the picture's title names the hull's size, its thick cycle runs
    through the true hull's landmarks (the truth: a float-free hull of the file's points)."""
    import distorder.cli as cli

    L, p = landmarks_file
    drawn: list[object] = []
    save = cli._save
    monkeypatch.setattr(cli, "_save", lambda ax, path, dpi: drawn.append(ax) or save(ax, path, dpi))
    out = tmp_path / "hull.png"
    assert main(["hull", str(p), "--plot", str(out), "--quiet"]) == 0
    assert out.stat().st_size > 10_000
    (ax,) = drawn
    hull = true_hull(L)
    assert f"convex hull of {len(hull)} landmarks" in ax.get_title()
    thick = [ln for ln in ax.get_lines() if ln.get_linewidth() >= 2 and len(ln.get_xydata()) > 3]
    assert thick, "no hull cycle drawn"
    xy = {tuple(map(float, L[lab])) for lab in hull}
    assert {tuple(map(float, q)) for q in thick[0].get_xydata()} == xy


def test_random_and_validate(tmp_path, capsys):
    out = tmp_path / "g.json"
    assert main(["random", "15", "--seed", "3", "--layout", "clustered", "--out", str(out)]) == 0
    assert main(["validate", str(out)]) == 0
    assert "15 landmarks in general position" in capsys.readouterr().out
    assert main(["random", "5", "--seed", "1"]) == 0
    assert capsys.readouterr().out.startswith("label,x,y\n")


def test_random_without_a_seed_says_the_seed_it_drew(tmp_path, capsys):
    """Without ``--seed`` the set could not be made again: the seed drawn is said (on
    standard error when the set goes to standard output) and kept in a JSON file; that
    seed makes the same set."""
    import re

    out = tmp_path / "g.json"
    assert main(["random", "7", "--layout", "circle", "--out", str(out)]) == 0
    line = capsys.readouterr().out
    seed = int(
        re.fullmatch(
            r"wrote 7 landmarks \(circle, drawn seed (\d+)\) to .*; --seed \1 "
            r"makes it again\n",
            line,
        ).group(1)
    )
    doc = json.loads(out.read_text())
    assert doc["generated"] == {"layout": "circle", "seed": seed}
    assert load(out) == generate(7, seed=seed, layout="circle")
    assert main(["random", "6"]) == 0
    printed, err = capsys.readouterr()
    seed = int(
        re.fullmatch(r"distorder: the seed drawn was (\d+); --seed \1 makes it again\n", err).group(
            1
        )
    )
    assert main(["random", "6", "--seed", str(seed)]) == 0
    assert capsys.readouterr() == (printed, "")  # the same set, and nothing more said


def test_counts_are_written_with_thousands_separators(tmp_path, capsys):
    """The summary's triangles and edges, 'wrote 1001 landmarks', '1001 landmarks in
    general position' had none (the navigations had them)."""
    L = generate(600, seed=1)
    p = tmp_path / "l.csv"
    L.save(p)
    assert main(["learn", str(p), "--quiet"]) == 0
    rows = dict(x.strip().split(": ", 1) for x in capsys.readouterr().out.splitlines())
    truth = true_triangles(L)
    assert rows["triangles"] == f"{len(truth):,}" and "," in rows["triangles"]
    assert rows["edges"] == f"{len(edges_of(truth)):,}"
    big = tmp_path / "big.csv"
    assert main(["random", "1001", "--seed", "1", "--out", str(big)]) == 0
    assert capsys.readouterr().out.startswith("wrote 1,001 landmarks (uniform, seed 1)")
    assert main(["validate", str(big)]) == 0
    assert capsys.readouterr().out == f"{big}: 1,001 landmarks in general position\n"


def test_landmarks_from_standard_input(capsys, monkeypatch):
    """``distorder random 12 | distorder learn -``: the set ``random`` writes, read back
    from a pipe; a terminal (nothing piped in) is one line, not a wait for typing."""
    import io

    assert main(["random", "12", "--seed", "2"]) == 0
    csv = capsys.readouterr().out

    class Piped(io.TextIOWrapper):
        def isatty(self) -> bool:
            return False

    monkeypatch.setattr(sys, "stdin", Piped(io.BytesIO(csv.encode())))
    assert main(["hull", "-"]) == 0
    cycle = capsys.readouterr().out.splitlines()[0].split()
    assert same_cycle(cycle, true_hull(parse_csv(csv)))

    class Terminal(Piped):
        def isatty(self) -> bool:
            return True

    monkeypatch.setattr(sys, "stdin", Terminal(io.BytesIO(csv.encode())))
    assert main(["learn", "-"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "standard input" in err and "terminal" in err


@pytest.mark.parametrize("command", [["learn"], ["hull"], ["route", "--from", "l1", "--to", "l5"]])
def test_json_to_standard_output_is_the_json_alone(tmp_path, capsys, command):
    """``--json -`` for a pipe (``| jq``): standard output holds the document the file
    would, and the summary goes to standard error."""
    L = tmp_path / "s.csv"
    assert main(["random", "12", "--seed", "2", "--out", str(L)]) == 0
    capsys.readouterr()
    name, *rest = command
    assert main([name, str(L), *rest, "--json", str(tmp_path / "r.json")]) == 0
    printed = capsys.readouterr().out
    assert main([name, str(L), *rest, "--json", "-"]) == 0
    out, err = capsys.readouterr()

    def same(doc):  # but for timings, which differ between the two runs
        stats = {k: v for k, v in doc.pop("stats").items() if "time" not in k}
        assert stats
        return doc, stats

    assert same(json.loads(out)) == same(json.loads((tmp_path / "r.json").read_text()))
    assert err.splitlines()[:2] == printed.splitlines()[:2]


def test_a_label_typed_as_macos_types_it_names_the_landmark(tmp_path, capsys):
    """A file's labels are kept in NFC; a label typed on the command line is looked up so
    (e + combining accent, as macOS writes it, names the landmark é)."""
    nfd = "e\u0301"
    p = tmp_path / "accents.csv"
    p.write_text(f"label,x,y\n{nfd},50,50\na,0,0\nb,100,5\nc,40,100\nd,97,90\n")
    assert main(["route", str(p), "--from", nfd, "--to", "a"]) == 0
    assert main(["patrol", str(p), "--protect", nfd]) == 0
    assert main(["learn", str(p), "--start", nfd]) == 0
    assert "\u00e9" in capsys.readouterr().out


def test_json_to_standard_output_beside_a_file_named_dash(tmp_path, capsys, monkeypatch):
    """``--json -`` is standard output even where a file named ``-`` is the landmarks."""
    monkeypatch.chdir(tmp_path)
    generate(12, seed=2).save(tmp_path / "-.csv")
    (tmp_path / "-.csv").rename(tmp_path / "-")
    assert main(["hull", "./-", "--json", "-"]) == 0
    assert "hull" in json.loads(capsys.readouterr().out)


def test_demo_runs_and_verifies(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the demo draws to distorder-demo.png by default
    assert main(["demo", "--quiet"]) == 0
    assert (tmp_path / "distorder-demo.png").stat().st_size > 10_000
    out = capsys.readouterr().out
    assert "matches the exact Delaunay triangulation" in out
    assert "patrol" in out and "TOWARD(E)" in out


BAD = {
    "missing.csv": (None, "no such file"),
    "empty.csv": ("", "empty file"),
    "garbage.json": ("{oops", "malformed JSON"),
    "nonnum.csv": ("x,y\n1,2\n3,abc\n5,1\n", "not a number"),
    "nonfinite.csv": ("x,y\n1,2\n3,nan\n5,1\n", "not finite"),
    "duplabel.csv": ("label,x,y\na,0,0\na,1,0\nb,0,1\n", "duplicate label"),
    "duppos.csv": ("x,y\n0,0\n1,0\n0,0\n2,3\n", "share position"),
    "few.csv": ("x,y\n0,0\n1,0\n", "at least 3"),
    "collinear.csv": ("x,y\n0,0\n1,1\n2,2\n5,0\n", "collinear"),
    "cocircular.csv": ("x,y\n0,0\n4,0\n0,2\n4,2\n", "cocircular"),
    "equidistant.csv": ("x,y\n0,0\n3,4\n5,0\n9,7\n", "equidistant"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_gives_exit_2_and_one_line(name, tmp_path, capsys):
    text, msg = BAD[name]
    p = tmp_path / name
    if text is not None:
        p.write_text(text)
    for cmd in (
        ["learn", str(p)],
        ["hull", str(p)],
        ["patrol", str(p), "--protect", "l1"],
        ["validate", str(p)],
    ):
        assert main(cmd) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and msg in err and "Traceback" not in err


def test_console_script_runs_without_traceback(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("x,y\n0,0\n")
    r = subprocess.run(
        [sys.executable, "-m", "distorder.cli", "learn", str(p)], capture_output=True, text=True
    )
    assert (
        r.returncode == 2
        and r.stderr.startswith("distorder: error:")
        and "Traceback" not in r.stderr
    )


def test_python_m_distorder_is_the_command(tmp_path):
    """``python -m distorder`` runs the command line (it was "No module named
    distorder.__main__"), its exit codes and its one line included."""
    p = tmp_path / "bad.csv"
    p.write_text("x,y\n0,0\n")
    r = subprocess.run([sys.executable, "-m", "distorder", "validate", str(p)], **TEXT)
    assert (
        r.returncode == 2
        and r.stderr == f"distorder: error: {p}: need at least 3 landmarks, got 1\n"
    )
    p.write_text("x,y\n0,0\n4,0\n1,3\n")
    r = subprocess.run([sys.executable, "-m", "distorder", "validate", str(p)], **TEXT)
    assert (r.returncode, r.stdout) == (0, f"{p}: 3 landmarks in general position\n")


TEXT = {"capture_output": True, "text": True}


def test_learn_with_the_walk_strategy(landmarks_file, tmp_path, capsys):
    L, p = landmarks_file
    out = tmp_path / "w.json"
    assert main(["learn", str(p), "--strategy", "walk", "--json", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "lower bound" in text and "ratio" in text
    doc = json.loads(out.read_text())
    assert doc["strategy"] == "walk" and doc["verification"]["matches_qhull"] is True
    assert doc["triangles"] == [list(t) for t in true_triangles(L)]
    assert doc["stats"]["navigations"] < 84
    inner = next(lab for lab in L.labels if lab not in true_hull(L))
    capsys.readouterr()
    pj = tmp_path / "pw.json"
    args = ["patrol", str(p), "--strategy", "walk", "--protect", inner, "--json", str(pj)]
    assert main([*args, "--quiet"]) == 0
    assert "valid and minimal" in capsys.readouterr().out
    walked = json.loads(pj.read_text())
    args = ["patrol", str(p), "--strategy", "paper", "--protect", inner, "--json", str(pj)]
    assert main([*args, "--quiet"]) == 0
    paper = json.loads(pj.read_text())
    assert walked["W"] == paper["W"] and walked["cycle"] == paper["cycle"]  # same Algorithm 9
    assert walked["check"] == {"valid": True, "minimal": True} == paper["check"]
    assert walked["stats"]["patrol_navigations"] > 0 == paper["stats"]["patrol_navigations"]


def test_a_start_below_and_left_is_given_as_the_help_shows_it(landmarks_file, tmp_path):
    """``--start -5,-5``: argparse alone takes a value with a leading dash for an option."""
    L, p = landmarks_file
    out = tmp_path / "s.json"
    assert main(["learn", str(p), "--start", "-5,-5.5", "--json", str(out), "--quiet"]) == 0
    assert json.loads(out.read_text())["verification"]["matches_qhull"] is True
    assert main(["learn", str(p), "--start=-5,-5.5", "--quiet"]) == 0


def test_learn_walk_on_the_shipped_real_world_sample(tmp_path, capsys):
    out = tmp_path / "capitals.json"
    args = ["learn", "sample:european-capitals", "--strategy", "walk", "--json", str(out)]
    assert main([*args, "--quiet"]) == 0
    doc = json.loads(out.read_text())
    L = sample("european-capitals")
    assert doc["strategy"] == "walk"
    assert doc["triangles"] == [list(t) for t in true_triangles(L)]
    assert same_cycle(doc["hull"], true_hull(L))
    assert doc["verification"]["truth"].startswith("exact (")  # which exact truth was used
    ver = {k: doc["verification"][k] for k in ("matches_qhull", "missing", "extra")}
    assert ver == {"matches_qhull": True, "missing": [], "extra": []}


@pytest.mark.slow
def test_a_coarse_polling_rate_is_reported_not_hidden(tmp_path, capsys):
    # at delta = 8 (4% of the extent) the readings near a circumcenter of this set mislead
    # the robot: verification says so (exit 1) with a hint
    p = tmp_path / "u20.csv"
    generate(20, seed=2).save(p)
    args = ["learn", str(p), "--strategy", "walk", "--engine", "polling", "--delta", "8"]
    assert main([*args, "--quiet"]) == 1
    out = capsys.readouterr().out
    assert "DIFFERS from the exact Delaunay triangulation" in out
    assert "moves in straight legs of --delta" in out
    # the differences counted, a few named, all in --json (the line had every triangle)
    assert main([*args, "--quiet", "--json", str(tmp_path / "r.json")]) == 1
    line = next(x for x in capsys.readouterr().out.splitlines() if "verification" in x)
    ver = json.loads((tmp_path / "r.json").read_text())["verification"]
    for what in ("missing", "extra"):
        if ver[what]:
            k = len(ver[what])
            counted = f"{what} {k} triangle{'' if k == 1 else 's'} ("  # the unit named
            assert counted in line and " ".join(ver[what][0]) in line
    assert len(line) < 300


def test_a_polling_run_is_told_before_it_starts_that_a_circumcenter_is_out_of_its_reach(capsys):
    """Twelve landmarks nearly on a parabola: a Delaunay circumcenter about 5e5 beyond them,
    past what a polling run's event budget lets the robot slide (it ran 90 s, then exit 3);
    the exact engine is not warned, nor a set whose circles are near."""
    import argparse
    import random

    from distorder.cli import _check_reach
    from distorder.world import World

    rng = random.Random(1)
    xs = [i * 10 + rng.random() for i in range(12)]
    L = Landmarks.from_points([(x, 1e-6 * x * x + rng.random() * 1e-4) for x in xs])
    _check_reach(World(L), argparse.Namespace(engine="polling", quiet=False))
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "beyond the landmarks" in err and "exit 3" in err
    _check_reach(World(L), argparse.Namespace(engine="exact", quiet=False))
    _check_reach(World(generate(12, seed=1)), argparse.Namespace(engine="polling", quiet=False))
    assert capsys.readouterr().err == ""


def test_a_polling_walk_whose_readings_contradict_each_other_fails_in_one_line(tmp_path, capsys):
    # at delta = 19.21 (the largest allowed is 19.4 for this set) the walk would ask the same
    # side test again, forever and without moving: now a run failure
    p = tmp_path / "u30.csv"
    generate(30, seed=13).save(p)
    args = ["learn", str(p), "--engine", "polling", "--delta", "19.21", "--quiet"]
    assert main(args) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "contradict each other" in err[0] and "smaller --delta" in err[0]


# -- what the registry offers, asked instead of named ----------------------------------------------
def _with(monkeypatch, name, **changes):
    """Register ``name`` as the registered strategy ``name`` (or walk) with ``changes``."""
    import dataclasses

    from distorder.robot.strategies import STRATEGIES

    base = STRATEGIES.get(name, STRATEGIES["walk"])
    monkeypatch.setitem(STRATEGIES, name, dataclasses.replace(base, name=name, **changes))


def test_the_command_line_names_no_strategy():
    import ast
    from pathlib import Path

    import distorder.cli as cli
    from distorder.robot.strategies import STRATEGIES

    tree = ast.parse(Path(cli.__file__).read_text())
    named = [
        n.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and n.value in STRATEGIES
    ]
    assert named == []


def test_walk_is_the_default_and_paper_is_algorithm_7(landmarks_file, tmp_path, capsys):
    _, p = landmarks_file
    out = tmp_path / "r.json"
    assert main(["learn", str(p), "--json", str(out), "--quiet"]) == 0
    assert json.loads(out.read_text())["strategy"] == "walk"
    assert main(["learn", str(p), "--strategy", "paper", "--json", str(out), "--quiet"]) == 0
    assert json.loads(out.read_text())["stats"]["navigations"] == 84  # C(9, 3)


def test_the_registry_says_what_each_strategy_offers():
    from math import comb

    from distorder.cli import NOTICE_SECONDS
    from distorder.robot.strategies import DEFAULT, STRATEGIES, info

    assert DEFAULT == "walk" and DEFAULT in STRATEGIES
    paper, walk = info("paper"), info("walk")
    assert [paper.navigations(n) for n in (3, 9, 2000)] == [comb(n, 3) for n in (3, 9, 2000)]
    assert walk.navigations is None  # depends on the set: a bar without a total
    assert paper.force_above == 2000 and walk.force_above is None
    assert paper.patrol is not None and walk.patrol is not None
    assert all(s.description and s.function for s in STRATEGIES.values())
    # the notice before a long run: Algorithm 7 says how long above 50 landmarks
    assert paper.expected_seconds(50) <= NOTICE_SECONDS < paper.expected_seconds(51)


def test_a_long_run_says_first_how_many_navigations(landmarks_file, monkeypatch, capsys):
    _, p = landmarks_file
    _with(monkeypatch, "paper", rate=1.0)  # 84 navigations would take 84 s at this rate
    assert main(["learn", str(p), "--strategy", "paper"]) == 0
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "C(9, 3) = 84 navigations, about 84 s" in err[0]
    assert "--strategy walk" in err[0]
    assert main(["learn", str(p), "--strategy", "paper", "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    assert main(["learn", str(p), "--quiet"]) == 0  # walk: nothing known in advance, no notice
    assert capsys.readouterr().err == ""


def test_a_strategy_above_its_size_needs_force(landmarks_file, monkeypatch, capsys):
    _, p = landmarks_file
    _with(monkeypatch, "paper", force_above=8)
    assert main(["learn", str(p), "--strategy", "paper", "--quiet"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "C(9, 3) = 84 navigations" in err[0]
    assert "--strategy walk" in err[0] and "--force" in err[0]
    assert main(["learn", str(p), "--strategy", "paper", "--force", "--quiet"]) == 0
    assert "navigations: 84" in capsys.readouterr().out


def test_the_progress_bar_gets_the_registry_total(landmarks_file, monkeypatch, capsys):
    import distorder.cli as cli

    totals = []
    real = cli.progress

    def spy(total, what, **kw):
        totals.append(total)
        return real(total, what, **kw)

    monkeypatch.setattr(cli, "progress", spy)
    _, p = landmarks_file
    assert main(["learn", str(p), "--strategy", "paper", "--quiet"]) == 0
    assert main(["learn", str(p), "--strategy", "walk", "--quiet"]) == 0
    assert totals == [84, None]


class _Terminal:
    """A stream that says it is a terminal."""

    def __init__(self):
        import io

        self.buf = io.StringIO()

    def isatty(self):
        return True

    def write(self, s):
        return self.buf.write(s)

    def flush(self):
        pass


def test_progress_is_tqdm_shown_only_on_a_terminal():
    import io
    import time

    from distorder.progress import progress

    term = _Terminal()
    bar = progress(100, "navigations", stream=term, delay=0.0)
    bar.update(40)
    time.sleep(0.15)  # past tqdm's refresh interval
    bar.update(10)
    shown = term.buf.getvalue()
    bar.close()
    assert "navigations" in shown and "50/100" in shown and "50%" in shown
    assert "<" in shown  # elapsed<remaining: the ETA
    plain = io.StringIO()  # not a terminal
    bar = progress(100, "navigations", stream=plain, delay=0.0)
    bar.update(50)
    bar.close()
    assert plain.getvalue() == ""
    quiet = _Terminal()
    bar = progress(100, "navigations", stream=quiet, delay=0.0, quiet=True)
    bar.update(50)
    bar.close()
    assert quiet.buf.getvalue() == ""
    unknown = _Terminal()  # no total (walk): a count, no percentage
    bar = progress(None, "navigations", stream=unknown, delay=0.0)
    bar.update(7)
    time.sleep(0.15)
    bar.update(1)
    assert "navigations: 8" in unknown.buf.getvalue()
    bar.close()


# -- errors before any work: exit 2 and one line ---------------------------------------------------
MISTAKES = [
    # output paths, checked before the landmarks are even read
    (["learn", "{L}", "--json", "/nonexistent/dir/out.json"], "/nonexistent/dir does not exist"),
    (["learn", "{L}", "--json", "{DIR}"], "is a folder"),
    # an empty name is no file (Path("") is ".", the current folder: "is a folder", it said)
    (["learn", "{L}", "--json", ""], "--json '': the name is empty; name a .json file"),
    (["learn", "{L}", "--plot", ""], "--plot '': the name is empty; name a .png"),
    (["learn", "{L}", "--animate", ""], "--animate '': the name is empty"),
    (["random", "5", "--out", ""], "--out '': the name is empty; name a .csv or .json file"),
    (["learn", "{J}", "--json", "{J}"], "is the landmark file read"),
    (["hull", "{J}", "--json", "{DIR}/../l.json"], "is the landmark file read"),
    # a folder its permission bits call writable but whose file system refuses (Linux's
    # /proc for root; permission denied, or no such folder, elsewhere): refused before work
    (["learn", "{L}", "--json", "/proc/out.json"], "--json /proc/out.json: "),
    (["learn", "{L}", "--json", "{DIR}/out.txt"], "name a .json file"),
    (["learn", "{L}", "--plot", "{DIR}/out.gif"], "name a .png, .svg, .pdf, .jpg or .jpeg"),
    (["learn", "{L}", "--plot", "/nonexistent/p.png"], "does not exist"),
    (["learn", "{L}", "--plot", "{L}/p.png"], "is a file, not a folder"),
    (["learn", "{L}", "--animate", "/nonexistent/a.gif"], "does not exist"),
    (["learn", "{L}", "--animate", "/nonexistent/a.html"], "does not exist"),
    (["learn", "{L}", "--animate", "{DIR}"], "is a folder"),
    (["learn", "{L}", "--animate", "{DIR}/a.avi"], "name a .gif, .mp4, .html or .htm"),
    (["learn", "{L}", "--animate", "{DIR}/a.mp4"], "MP4 needs ffmpeg"),
    (["hull", "{L}", "--json", "/nonexistent/h.json"], "does not exist"),
    (["patrol", "{L}", "--protect", "{INNER}", "--json", "/nonexistent/p.json"], "not exist"),
    (["random", "30", "--out", "{DIR}/x.txt"], "name a .csv or .json file"),
    (["random", "5", "--out", "/nonexistent/x.csv"], "does not exist"),
    (["demo", "--out", "{DIR}/x.bmp"], "name a .png"),
    (["demo", "--out", "/nonexistent/demo.png"], "does not exist"),
    (["preimages", "{L}", "--plot", "{DIR}/x.txt"], "name a .png"),
    # an option given twice kept its last value without a word: l4 was not protected
    (["patrol", "{L}", "--protect", "{INNER}", "--protect", "zz"], "--protect given twice ("),
    (["learn", "{L}", "--plot", "{DIR}/a.png", "--plot", "{DIR}/b.png"], "given twice"),
    (["random", "5", "--seed", "1", "--seed=2"], "--seed given twice ('1', then '2')"),
    (["study", "{DIR}/s.toml", "--out", "a", "--out", "b"], "--out given twice"),
    # the engine and its step
    (["learn", "{L}", "--delta", "0.05"], "add --engine polling"),
    (["demo", "--delta", "0.05"], "add --engine polling"),
    (["learn", "{L}", "--engine", "polling", "--delta", "1e-300"], "give --delta"),
    (["learn", "{L}", "--engine", "polling", "--delta", "1e-3"], "finer than 1e-05 times"),
    (["learn", "{L}", "--engine", "polling", "--delta", "1e6"], "or less"),
    (["learn", "{L}", "--engine", "polling", "--delta", "nan"], "positive and finite"),
    (["learn", "{L}", "--engine", "polling", "--delta", "inf"], "positive and finite"),
    # the rest of what a run is asked
    (["learn", "{L}", "--frames", "1"], "--frames"),
    # a GIF frame takes about 0.1 s: a million frames of a long run, days (the viewer's cap)
    (["learn", "{L}", "--animate", "{DIR}/a.gif", "--frames", "5001"], "from 2 to 5,000, got 5001"),
    (["learn", "{L}", "--frames", "50"], "add --animate"),
    (["learn", ""], "the landmark file's name is empty"),
    (["learn", "{L}", "--dpi", "50", "--json", "{DIR}/x.json"], "add --plot or --animate"),
    (["patrol", "{L}", "--protect", "{INNER}", "--laps", "100000"], "1,000, got 100000\n"),
    (["learn", "{L}", "--sensor", "rssi", "--polls", "1000000"], "from 1 to 1,000"),
    (["random", "1000000000"], "at most 200,000 landmarks are generated, got 1000000000 ("),
    (["random", "300000"], "n^2 log n"),
    (["learn", "{L}", "--start", "1,nan"], "finite"),
    # decimals as in a landmark file: these were read as 25, 10 and 0
    (["learn", "{L}", "--sensor", "rssi", "--gamma", "2_5"], "--gamma: invalid number '2_5'"),
    (["learn", "{L}", "--sensor", "rssi", "--shadowing", "4,1_0"], "invalid shadowing '4,1_0'"),
    (["random", "1_0"], "argument n: invalid int value: '1_0'"),  # (ten landmarks, before)
    (["learn", "{L}", "--sensor", "flip", "--polls", "1_0"], "--polls: invalid int value"),
    (["learn", "{L}", "--sensor", "flip", "--seed", "1_0"], "invalid seed '1_0'"),
    (["learn", "{L}", "--start", "1_0,5"], "--start '1_0,5': '1_0' is not a number; expected X,Y"),
    (["learn", "{L}", "--start", "5,1e-400"], "'1e-400' is too small for a float"),
    (["learn", "{L}", "--start", "1,x"], "expected X,Y"),
    (["learn", "{L}", "--start", "nowhere"], "no such landmark"),
    (["learn", "{L}", "--start", "1,2,3"], "expected X,Y or a landmark label"),
    (["learn", "{L}", "--start", "1.7e308,1.7e308"], "at most 1e+300"),  # a path of inf
    (["route", "{L}", "--from", "l1", "--to", " l1"], "--from 'l1' --to 'l1': the same"),
    (["patrol", "{L}", "--protect", "{HULL}"], "convex hull"),
    (["patrol", "{L}", "--protect", "zz"], "unknown landmark zz\n"),
    (["patrol", "{L}", "--protect", "zz,l1,yy"], "unknown landmarks zz yy\n"),
    (["patrol", "{L}", "--protect", " "], "at least one"),
    (["patrol", "{L}", "--protect", ","], "--protect ',' has an empty item"),
    (["patrol", "{L}", "--protect", "{INNER},,{INNER}"], "' has an empty item: name landmarks"),
    (["patrol", "{L}", "--protect", "{INNER}", "--strategy", "lazy"], "cannot patrol"),
    (["random", "2"], "at least 3"),
    (["preimages", "{L26}", "--plot", "{DIR}/p.png"], "at most 25"),
    (["learn", "{FAR}", "--engine", "polling"], "where float rounding makes finer steps drift"),
    (["learn", "{L}", "--engine", "polling", "--start", "1e300,1e300"], "cannot simulate"),
    # what argparse refuses
    (["learn"], "required"),
    (["learn", "{L}", "--strategy", "nope"], "invalid choice"),
    (["learn", "{L}", "--strategy", "Walk"], "invalid choice: 'Walk' (did you mean walk?)"),
    (["Learn", "{L}"], "invalid choice: 'Learn' (did you mean learn?)"),
    (["learn", "{L}", "--graphs", "nn,,nn"], "'nn,,nn' has an empty item"),
    (["learn", "{L}", "--graphs", ",nn"], "',nn' has an empty item"),
    (["learn", "{L}", "--graphs", "nn,"], "'nn,' has an empty item"),
    (["learn", "{L}", "--graphs", "nn,NN"], "unknown graph 'NN' (did you mean nn?); choose"),
    (["learn", "{L}", "--graphs", "gabrel"], "unknown graph 'gabrel' (did you mean gabriel?)"),
    (["learn", "{L}", "--graphs", "MST"], "mst: the minimum spanning tree cannot be decided"),
    (["learn", "{L}", "--engine", "warp"], "invalid choice"),
    # a number echoed as it was written (it was -2.0, 1e+06, 0.7)
    (["learn", "{L}", "--engine", "polling", "--delta", "-2"], "finite, got -2\n"),
    (["learn", "{L}", "--engine", "polling", "--delta", "1e6"], "--delta 1e6 is more than"),
    (["learn", "{L}", "--plot", "{DIR}/p.png", "--dpi", "5"], "1200, got 5\n"),
    # every frame of a GIF or MP4 at 1200 dpi: 12,769 x 9,300 pixels, 15 s a frame
    (["learn", "{L}", "--animate", "{DIR}/a.gif", "--dpi", "1200"], "--dpi 1200: --animate"),
    (["learn", "{L}", "--animate", "{DIR}/a.gif", "--dpi", "301"], "at most --dpi 300"),
    # the viewer is drawn by the browser: --dpi was accepted and ignored
    (["learn", "{L}", "--animate", "{DIR}/a.html", "--dpi", "200"], "drawn by the browser"),
    (
        ["patrol", "{L}", "--protect", "{INNER}", "--animate", "{DIR}/a.htm", "--dpi", "72"],
        "add --plot OUT, or drop",
    ),
    (["learn", "{L}", "--sensor", "flip", "--p", "0.70"], "in [0, 0.5], got 0.70\n"),
    (["learn", "{L}", "--sensor", "rssi", "--shadowing", "-1,5"], "at least 0, got -1\n"),
    (["learn", "{L}", "--delta", "abc"], "argument --delta: invalid number 'abc'"),
    (["random", "ten"], "invalid int"),
    (["learn", "{L}", "--delta", "-1"], "--delta"),
    (["frobnicate"], "invalid choice"),
    (["learn", "{L}", "--frobnicate"], "--frobnicate (see 'distorder learn --help')"),
]


@pytest.fixture
def mistake_files(tmp_path):
    L = generate(9, seed=4)
    p = tmp_path / "l.csv"
    L.save(p)
    p26 = tmp_path / "l26.csv"
    generate(26, seed=1).save(p26)
    j = tmp_path / "l.json"
    L.save(j)
    far = tmp_path / "far.csv"  # at 1e9, a float position cannot step 0.2% of an extent of 100
    Landmarks(L.labels, L.xy + 1e9).save(far)
    folder = tmp_path / "out"
    folder.mkdir()
    hull = true_hull(L)
    return {
        "L": str(p),
        "J": str(j),
        "L26": str(p26),
        "FAR": str(far),
        "DIR": str(folder),
        "HULL": hull[0],
        "INNER": next(lab for lab in L.labels if lab not in hull),
    }


@pytest.mark.parametrize("argv, msg", MISTAKES, ids=[" ".join(a) for a, _ in MISTAKES])
def test_a_mistake_is_one_line_exit_2_before_any_work(
    argv, msg, mistake_files, monkeypatch, capsys
):
    import importlib

    import distorder.cli as cli

    animate = importlib.import_module("distorder.viz.animate")  # the module, not the function

    def no_work(*args, **kw):
        raise AssertionError("the run started before the mistake was found")

    monkeypatch.setattr(cli, "_learn_with_robot", no_work)
    monkeypatch.setattr(cli, "generate", no_work)
    monkeypatch.setattr(animate, "ffmpeg_executable", lambda: None)
    _with(monkeypatch, "lazy", patrol=None)
    args = [a.format(**mistake_files) for a in argv]
    assert main(args) == 2
    captured = capsys.readouterr()
    err = captured.err
    assert err.startswith("distorder: error: ") and err.count("\n") == 1, err
    assert msg in err and "Traceback" not in err
    assert captured.out == ""
    assert sorted(p.name for p in (Path(mistake_files["DIR"])).iterdir()) == []  # nothing written


def test_distorder_alone_lists_the_commands(capsys):
    assert main([]) == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: distorder")
    for command in ("learn", "preimages", "hull", "patrol", "random", "validate", "demo"):
        assert any(line.split()[:1] == [command] for line in err.splitlines()), command
    assert "exit status" in err


def test_version(capsys):
    import distorder

    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert (
        stop.value.code == 0 and capsys.readouterr().out == f"distorder {distorder.__version__}\n"
    )


@pytest.mark.slow
def test_every_command_s_help_ends_with_examples_that_run(tmp_path, monkeypatch, capsys):
    """Each example in ``COMMAND --help`` runs as written, in a folder where the earlier
    ones made their files (a pipe's output is the next command's standard input); a study
    on a cluster is only parsed."""
    import io
    import shlex

    from distorder.cli import EXAMPLES, build_parser

    monkeypatch.chdir(tmp_path)
    Path("studies").mkdir()
    Path("studies/readme.toml").write_text("[grid]\nstrategy = 'walk'\nn = 6\nseeds = 1\n")
    commands = [
        *EXAMPLES["random"],
        *(x for n, xs in EXAMPLES.items() if n != "random" for x in xs),
    ]
    assert {shlex.split(c)[1] for c in commands} == set(EXAMPLES)
    for line in commands:
        piped = None
        for part in line.split("#")[0].split("|"):
            argv = shlex.split(part)
            if argv[0] == "jq":
                assert piped is not None and "stats" in json.loads(piped)
                continue
            assert argv[0] == "distorder", line
            if piped is not None:
                stdin = io.TextIOWrapper(io.BytesIO(piped.encode()))
                stdin.isatty = lambda: False  # type: ignore[method-assign]
                monkeypatch.setattr(sys, "stdin", stdin)
            if "--workers" in argv and argv[argv.index("--workers") + 1] != "0":
                assert build_parser().parse_args(argv[1:]).command == "study"
                continue
            assert main(argv[1:]) == 0, line
            piped = capsys.readouterr().out


def test_every_option_says_what_it_does_and_its_default():
    import argparse

    from distorder.cli import build_parser

    top = build_parser()
    (sub,) = [a for a in top._actions if isinstance(a, argparse._SubParsersAction)]
    assert set(sub.choices) == {
        "learn",
        "preimages",
        "hull",
        "patrol",
        "route",
        "random",
        "validate",
        "demo",
        "study",
        "report",
    }
    assert all(choice.help for choice in sub._choices_actions)
    for name, parser in sub.choices.items():
        for action in parser._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            where = f"{name} {action.dest}"
            assert action.help and len(action.help) > 10, where
            takes_a_value = action.nargs != 0
            if action.option_strings and takes_a_value and not action.required:
                assert "(default: " in action.help, where


def test_the_polling_summary_says_what_it_counts(landmarks_file, capsys):
    _, p = landmarks_file
    assert main(["learn", str(p), "--engine", "polling", "--delta", "0.2", "--quiet"]) == 0
    rows = dict(line.split(":", 1) for line in capsys.readouterr().out.splitlines())
    assert "between polls" in rows["    primitives"]
    assert "seen at polls" in rows[" sensor events"]
    assert main(["learn", str(p), "--quiet"]) == 0
    rows = dict(line.split(":", 1) for line in capsys.readouterr().out.splitlines())
    assert "TOWARD/AWAY motions" in rows["    primitives"]


@pytest.mark.parametrize(
    "suffix, magic", [(".jpg", b"\xff\xd8"), (".svg", b"<?xml"), (".pdf", b"%PDF")]
)
def test_every_picture_format_is_written(suffix, magic, landmarks_file, tmp_path, capsys):
    _, p = landmarks_file
    out = tmp_path / f"plot{suffix}"
    assert main(["learn", str(p), "--plot", str(out), "--quiet"]) == 0
    assert out.read_bytes().startswith(magic)


def test_demo_draws_a_jpeg_too(tmp_path, capsys):
    out = tmp_path / "demo.jpeg"
    assert main(["demo", "--out", str(out), "--quiet"]) == 0
    assert out.read_bytes().startswith(b"\xff\xd8")


@pytest.mark.slow
def test_a_patrol_is_not_computed_from_a_wrong_triangulation(tmp_path, capsys):
    # delta = 9.52 (5% of the extent) misleads the robot on this set
    p = tmp_path / "u15.csv"
    L = generate(15, seed=9)
    L.save(p)
    inner = next(lab for lab in L.labels if lab not in true_hull(L))
    args = ["patrol", str(p), "--engine", "polling", "--delta", "9.52", "--protect", inner]
    assert main([*args, "--quiet"]) == 1
    assert "no patrol set computed" in capsys.readouterr().out


# -- run failures and bugs -----------------------------------------------------------------------
def _failing(error):
    def strategy(robot, progress=None):
        raise error

    return strategy


def test_an_event_budget_on_the_polling_engine_says_what_to_change(tmp_path, capsys, monkeypatch):
    from distorder.robot import BudgetError

    _with(monkeypatch, "broke", function=_failing(BudgetError("run exceeded its budget of 10")))
    p = tmp_path / "l.csv"
    generate(8, seed=2).save(p)
    argv = ["learn", str(p), "--strategy", "broke", "--quiet"]
    assert main([*argv, "--engine", "polling", "--delta", "0.05"]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "run failed" in err[0] and "budget" in err[0]
    assert "a larger --delta" in err[0]
    assert main(argv) == 3  # the exact engine: no polling hint
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "budget" in err and "--delta" not in err


def test_a_stuck_polling_robot_is_a_run_failure_but_a_stuck_exact_one_is_a_bug(
    tmp_path, capsys, monkeypatch
):
    from distorder.robot import StuckError

    _with(monkeypatch, "stuck", function=_failing(StuckError("undefined direction")))
    p = tmp_path / "l.csv"
    generate(8, seed=2).save(p)
    argv = ["learn", str(p), "--strategy", "stuck", "--quiet"]
    assert main([*argv, "--engine", "polling"]) == 3
    assert capsys.readouterr().err.count("\n") == 1
    with pytest.raises(StuckError):  # exact motion on valid landmarks never gets stuck
        main(argv)


@pytest.mark.parametrize("error", [ValueError("oops"), KeyError("k"), TypeError("t")])
def test_a_bug_stays_a_traceback(error, tmp_path, monkeypatch):
    _with(monkeypatch, "buggy", function=_failing(error))
    p = tmp_path / "l.csv"
    generate(8, seed=2).save(p)
    with pytest.raises(type(error)):
        main(["learn", str(p), "--strategy", "buggy", "--quiet"])


def test_networkx_and_tqdm_are_dependencies():
    import tomllib
    from pathlib import Path

    doc = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())
    names = {d.split(">")[0].split("=")[0].strip() for d in doc["project"]["dependencies"]}
    assert {"networkx", "tqdm"} <= names


def test_the_frames_help_names_the_viewers_own_limit():
    import argparse

    from distorder.cli import build_parser
    from distorder.viz.html import MAX_FRAMES

    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    text = " ".join(sub.choices["learn"].format_help().split())
    assert f"viewer keeps up to {MAX_FRAMES:,}" in text


def test_sensor_options_that_do_not_apply_are_refused(tmp_path, capsys):
    p = tmp_path / "l.csv"
    p.write_text("x,y\n0,0\n5,1\n2,4\n7,6\n")
    for args, culprit in (
        (["--sigma", "4"], "--sigma applies to --sensor rssi only, not --sensor exact"),
        (["--sensor", "flip", "--gamma", "3"], "--gamma applies to --sensor rssi only"),
        (["--sensor", "rssi", "--p", "0.1"], "--p applies to --sensor flip only"),
        (["--sensor", "rssi", "--offset-sigma", "-1"], "--offset-sigma must be finite"),
        (["--sensor", "flip", "--seed", "-2"], "invalid seed -2"),
        (["--sensor", "flip", "--shadowing", "2,5"], "--shadowing applies to --sensor rssi only"),
        (["--votes", "3"], "--votes applies to a noisy --sensor (rssi or flip) only"),
        (["--sensor", "rssi", "--objective", "path"], "--objective path plans on exact readings"),
    ):
        try:
            code = main(["learn", str(p), *args])
        except SystemExit as e:  # argparse's own refusals
            code = e.code
        assert code == 2
        assert culprit in capsys.readouterr().err


def test_a_patrol_misled_by_polling_is_a_run_failure_not_a_traceback(tmp_path, capsys):
    """Patrol by walking on the polling engine learns holes from inexact readings; where
    their triangles do not tile a disk the run fails in one line (exit 3)."""
    from distorder.world.landmarks import generate

    p = tmp_path / "l.csv"
    L = generate(12, seed=9)
    p.write_text("x,y\n" + "\n".join(f"{x!r},{y!r}" for x, y in L.points()) + "\n")
    args = ["patrol", str(p), "--protect", "l2", "--engine", "polling", "--delta", "9.52"]
    code = main([*args, "--quiet"])
    err = capsys.readouterr().err
    assert code == 3  # this set misleads it (a traceback before)
    assert "do not tile a disk" in err and "\n" not in err.strip()


def test_the_float_bounds_hold_at_extreme_magnitudes_with_no_warnings(tmp_path, capsys):
    """At coordinates near 1e300 (or 1e-300) the summary gave no bound ('floats cannot
    square coordinates this large'): the walk's bound squared them. Both are computed now,
    with no numpy warning and no garbage number: a set scaled by ``2**k`` (exactly) has
    ``2**k`` times the bounds of the set itself, and the same ratios."""
    import random
    import re
    import warnings

    from distorder.world.bounds import walk_lower_bound
    from distorder.world.verify import path_lower_bound

    rng = random.Random(1)
    base = Landmarks.from_points([(rng.uniform(0, 9), rng.uniform(0, 9)) for _ in range(12)])
    rows = {}
    for k in (0, 990, -990):
        L = Landmarks(base.labels, base.xy * 2.0**k)
        p = tmp_path / "l.csv"
        L.save(p)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert main(["learn", str(p), "--quiet"]) == 0
        out = capsys.readouterr()
        assert out.err == ""
        rows[k] = next(x for x in out.out.splitlines() if "path length:" in x)
        mst = path_lower_bound(base, true_triangles(base)) * 2.0**k
        own = walk_lower_bound(base) * 2.0**k
        assert f"(circumcenter MST {cli_length(mst)}, ratio " in rows[k], rows[k]
        assert f"the walk's own lower bound from its start {cli_length(own)}, ratio" in rows[k]
    ratios = {k: re.findall(r"ratio ([0-9.,]+)", row) for k, row in rows.items()}
    assert len(ratios[0]) == 2 and ratios[0] == ratios[990] == ratios[-990]


def cli_length(x: float) -> str:
    from distorder.cli import _length

    return _length(x)


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--frames", "1", "--animate", "a.gif"], "from 2 to 5,000, got 1"),
        (["--frames", "100"], "add --animate OUT"),
        (["--frames", "100", "--animate", "a.html"], "a .gif or .mp4: the .html viewer keeps"),
    ],
)
def test_frames_is_refused_where_it_would_be_ignored(
    landmarks_file, tmp_path, capsys, extra, words
):
    """``--frames 100 --animate out.html`` wrote 134 frames without a word."""
    _, p = landmarks_file
    extra = [str(tmp_path / a) if a.endswith((".gif", ".html")) else a for a in extra]
    assert main(["learn", str(p), "--quiet", *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err, err
    assert not list(tmp_path.glob("a.*"))


def test_random_writes_csv_to_standard_output_for_a_dash(capsys):
    """``random 10 --out -`` was refused ("a file without a suffix") while ``--json -`` works."""
    assert main(["random", "5", "--seed", "2", "--out", "-"]) == 0
    out = capsys.readouterr().out
    assert parse_csv(out, "<stdout>") == generate(5, seed=2)


def test_a_pipe_is_read_as_a_landmark_file_and_a_fifo_nobody_writes_is_no_hang(tmp_path, capsys):
    """``validate <(distorder random 10)`` said "/dev/fd/63: not a regular file"; a named
    FIFO that nobody writes to must not make it wait."""
    import os
    import shlex

    csv = tmp_path / "l.csv"
    generate(8, seed=3).save(csv)
    cli = f"{shlex.quote(sys.executable)} -c 'import sys; from distorder.cli import main; "
    cli += "sys.exit(main())'"
    done = subprocess.run(
        ["bash", "-c", f"{cli} validate <(cat {shlex.quote(str(csv))})"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0 and "8 landmarks in general position" in done.stdout, done
    lonely = tmp_path / "lonely"
    os.mkfifo(lonely)
    assert main(["validate", str(lonely)]) == 2  # at once: nobody has it open to write
    assert "empty file" in capsys.readouterr().err


def test_a_label_with_a_comma_can_be_protected_and_is_printed_quoted(tmp_path, capsys):
    """``--protect "d,e"`` split the label in two (unknown landmarks d, e), and lists of
    labels with a comma could not be split back."""
    import csv as csv_module

    p = tmp_path / "c.csv"
    p.write_text('label,x,y\na,0,0\nb,10,1\nc,11,12\nf,1,9\n"d,e",4,5\ng,6,3\n')
    assert main(["patrol", str(p), "--protect", '"d,e"', "--quiet"]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("W ("))
    listed = next(csv_module.reader([line.split(": ", 1)[1]], skipinitialspace=True))
    assert "d,e" in listed and set(listed) <= {"a", "b", "c", "f", "d,e", "g"}


def test_a_label_with_a_comma_is_read_whole_first(tmp_path, capsys):
    """``--protect d,e`` and ``--start d,e`` split on the comma, so the landmark ``d,e``
    could be named only in quotes, and at the start not at all; a whole label is read
    first, before splitting (a label that spells a point too: ``--start 4,5``)."""
    p = tmp_path / "c.csv"
    p.write_text('label,x,y\na,0,0\nb,10,1\nc,11,12\nf,1,9\n"d,e",4,5\ng,6,3\n"4,5",8,6\n')
    capsys.readouterr()
    assert main(["patrol", str(p), "--protect", "d,e", "--quiet"]) == 0
    assert 'protect: "d,e"\n' in capsys.readouterr().out
    assert main(["patrol", str(p), "--protect", '"d,e",g', "--quiet"]) == 0
    assert 'protect: "d,e", g\n' in capsys.readouterr().out
    assert main(["patrol", str(p), "--protect", "d,g", "--quiet"]) == 2  # a list still
    assert "unknown landmark d\n" in capsys.readouterr().err
    from distorder import cli

    world = World(load(p))
    for label in ("d,e", "4,5", " d,e"):  # the label, stripped as labels are
        assert cli._start(label, world) == label.strip()
        assert main(["learn", str(p), "--start", label, "--quiet"]) == 0
    assert cli._start("5,4", world) == (5.0, 4.0)  # no such label: a point


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--seed", "1", "random", "10"], "--seed is an option of 'random'"),
        (["--quiet", "learn", "x.csv"], "'distorder learn ... --quiet'"),
        (["--out=x.csv", "random", "3"], "--out is an option of 'random'"),
        (["--out", "demo", "random", "3"], "'distorder random ... --out demo'"),  # its value
        (["--bogus", "learn", "x.csv"], "unrecognized arguments: --bogus"),  # nobody's option
        (["--plot", "x.png", "random", "3"], "invalid choice: 'x.png'"),  # not random's
    ],
)
def test_an_option_before_its_command_is_named_with_where_it_goes(argv, words, capsys):
    """argparse took the option's value for the command (``invalid choice: '1'``) or said
    the command's own help lacked it; now one line names the option and its place."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and words in err
    for program in (["--hel", "learn"], ["--vers", "learn"]):  # the program's own, abridged
        with pytest.raises(SystemExit) as e:
            main(program)
        assert e.value.code == 0


def test_a_pictures_missing_glyphs_are_one_notice_line_not_a_python_warning(
    tmp_path, capsys, monkeypatch
):
    from distorder.viz import _figure

    monkeypatch.setattr(_figure, "_REPORTED", set())
    monkeypatch.setattr(_figure, "fallback_fonts", lambda: ())  # DejaVu Sans alone: no Hangul
    f = tmp_path / "seoul.csv"
    f.write_text("label,x,y\n서울,0,0\n부산,10,1\n대구,4,9\n인천,-3,12\nl5,12,-7\n")
    assert main(["learn", str(f), "--plot", str(tmp_path / "k.png")]) == 0
    err = capsys.readouterr().err
    notices = [x for x in err.splitlines() if "no installed font has" in x]
    assert notices == [x for x in notices if x.startswith("distorder: notice: ")], err
    (notice,) = notices  # one line, naming the characters
    named = set(notice.split("characters: ")[1].split(";")[0].split())
    assert named == set("서울부산대구인천"), notice
    assert "_figure.py" not in err and "warn" not in err, err  # no file, no source line


# Two sets a fuzz of inexact runs found (stop 28), each pinned to its run: the slide's stop
# held, and the reading after it had no landmark tied where the proof, for exact readings,
# puts one; the navigator said nothing sensible (StopIteration, AssertionError) and the
# command ended in a traceback. Now a ContradictionError: the noisy run reports what it
# learned and why it stopped, the polling run one line and exit 3.
_NOISY_SLIDE = [(-46, -13), (-44, 40), (27, -7), (22, -1), (23, 9), (47, 35), (44, -43)]
_NOISY_SLIDE += [(-1, 38), (18, -14), (29, -40), (29, -21), (-44, -43)]
_POLLING_SLIDE = [(42, -45), (25, -26), (-12, -48), (-14, 36), (50, -13), (-45, 11), (2, 16)]
_POLLING_SLIDE += [(40, 6), (13, -23), (50, -49), (-41, -33), (-1, 28), (44, 24), (-2, 5)]


@pytest.mark.parametrize(
    ("points", "options", "code"),
    [
        (
            _NOISY_SLIDE,
            [
                "--sensor",
                "rssi",
                "--sigma",
                "1",
                "--tie-db",
                "0.1",
                "--polls",
                "9",
                "--seed",
                "1463331109",
            ],
            0,
        ),
        (_POLLING_SLIDE, ["--engine", "polling", "--delta", "1.8"], 3),
    ],
    ids=["noisy", "polling"],
)
def test_an_inexact_slide_that_contradicts_its_stop_ends_the_run_in_words(
    tmp_path, capsys, points, options, code
):
    f = tmp_path / "set.csv"
    f.write_text("x,y\n" + "".join(f"{x},{y}\n" for x, y in points))
    assert main(["learn", str(f), "--quiet", *options]) == code
    out, err = capsys.readouterr()
    said = out + err
    assert "a slide along the bisector of" in said and "contradict each other" in said, said


def test_random_s_help_names_the_most_landmarks_it_draws(capsys):
    """``random N`` refused 300,000 ('at most 200,000 landmarks are generated') that its
    help, 'how many landmarks (at least 3)', allowed."""
    from distorder.world.landmarks import MAX_GENERATED

    with pytest.raises(SystemExit):
        main(["random", "--help"])
    assert f"3 to {MAX_GENERATED:,}" in " ".join(capsys.readouterr().out.split())
    assert main(["random", str(MAX_GENERATED + 1)]) == 2


def test_an_option_given_twice_with_one_value_is_accepted(capsys):
    """Only two different values conflict: ``--seed 1 --seed 1`` is one seed."""
    assert main(["random", "5", "--seed", "1", "--seed", "1"]) == 0
    assert capsys.readouterr().out.count("\n") == 6
