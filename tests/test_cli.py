"""The command line: every command, the JSON shape, every class of bad input."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from distorder.cli import main
from distorder.world.landmarks import generate, sample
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
    assert main(["learn", str(p), "--json", str(out), "--quiet"]) == 0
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
    ]
    assert doc["landmarks"] == [{"label": lab, "x": x, "y": y} for lab, x, y in L]
    assert doc["strategy"] == "paper"
    assert doc["triangles"] == [list(t) for t in true_triangles(L)]
    assert all(t == sorted(t) for t in doc["triangles"]) and doc["triangles"] == sorted(
        doc["triangles"]
    )
    assert doc["edges"] == sorted(sorted(e) for e in doc["edges"])
    assert same_cycle(doc["hull"], true_hull(L))
    assert set(doc["stats"]) == {"navigations", "primitives", "sensor_events", "path_length"}
    assert doc["stats"]["navigations"] == 84 and isinstance(doc["stats"]["path_length"], float)
    assert doc["verification"] == {"matches_qhull": True, "missing": [], "extra": []}


def test_learn_on_the_polling_engine(landmarks_file, capsys):
    _, p = landmarks_file
    assert main(["learn", str(p), "--engine", "polling", "--delta", "0.2", "--quiet"]) == 0
    assert "matches Qhull" in capsys.readouterr().out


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


def test_random_and_validate(tmp_path, capsys):
    out = tmp_path / "g.json"
    assert main(["random", "15", "--seed", "3", "--layout", "clustered", "--out", str(out)]) == 0
    assert main(["validate", str(out)]) == 0
    assert "15 landmarks in general position" in capsys.readouterr().out
    assert main(["random", "5", "--seed", "1"]) == 0
    assert capsys.readouterr().out.startswith("label,x,y\n")


def test_demo_runs_and_verifies(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the demo draws to distorder-demo.png by default
    assert main(["demo", "--quiet"]) == 0
    assert (tmp_path / "distorder-demo.png").stat().st_size > 10_000
    out = capsys.readouterr().out
    assert "matches Qhull" in out and "patrol" in out and "TOWARD(E)" in out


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


@pytest.mark.parametrize(
    "argv, msg",
    [
        (["learn"], "required"),
        (["learn", "x.csv", "--strategy", "nope"], "invalid choice"),
        (["learn", "x.csv", "--engine", "warp"], "invalid choice"),
        (["random", "2"], "at least 3"),
        (["random", "ten"], "invalid int"),
        (["learn", "x.csv", "--delta", "-1"], "--delta"),
        (["frobnicate"], "invalid choice"),
    ],
)
def test_usage_errors(argv, msg, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and msg in err


def test_patrol_errors(landmarks_file, capsys):
    L, p = landmarks_file
    on_hull = true_hull(L)[0]
    assert main(["patrol", str(p), "--protect", on_hull, "--quiet"]) == 2
    assert "convex hull" in capsys.readouterr().err
    assert main(["patrol", str(p), "--protect", "zz", "--quiet"]) == 2
    assert "unknown" in capsys.readouterr().err
    assert main(["learn", str(p), "--start", "nowhere", "--quiet"]) == 2
    assert "no such landmark" in capsys.readouterr().err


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


def test_progress_bar_only_on_a_terminal():
    import io

    from distorder.progress import Progress

    class Tty(io.StringIO):
        def isatty(self):
            return True

    s = Tty()
    bar = Progress(100, "navigations", stream=s, delay=0.0)
    bar._last = -1.0
    bar.update(50)
    bar.close()
    assert "50/100 navigations" in s.getvalue() and " 50.0%" in s.getvalue()
    plain = io.StringIO()
    bar = Progress(100, "navigations", stream=plain, delay=0.0)
    bar.update(50)
    bar.close()
    assert plain.getvalue() == ""
    quiet = Tty()
    bar = Progress(100, "navigations", stream=quiet, delay=0.0, quiet=True)
    bar.update(50)
    assert quiet.getvalue() == ""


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
    assert main(["patrol", str(p), "--protect", inner, "--json", str(pj), "--quiet"]) == 0
    paper = json.loads(pj.read_text())
    assert walked["W"] == paper["W"] and walked["cycle"] == paper["cycle"]  # same Algorithm 9
    assert walked["check"] == {"valid": True, "minimal": True} == paper["check"]
    assert walked["stats"]["patrol_navigations"] > 0 == paper["stats"]["patrol_navigations"]


def test_learn_walk_on_the_shipped_real_world_sample(tmp_path, capsys):
    out = tmp_path / "capitals.json"
    args = ["learn", "sample:european-capitals", "--strategy", "walk", "--json", str(out)]
    assert main([*args, "--quiet"]) == 0
    doc = json.loads(out.read_text())
    L = sample("european-capitals")
    assert doc["strategy"] == "walk"
    assert doc["triangles"] == [list(t) for t in true_triangles(L)]
    assert same_cycle(doc["hull"], true_hull(L))
    assert doc["verification"] == {"matches_qhull": True, "missing": [], "extra": []}


def test_a_coarse_polling_rate_is_reported_not_hidden(tmp_path, capsys):
    # at delta = 0.1 the readings near one circumcenter of this set mislead the robot: the
    # learned triangles then do not tile a disk; verification says so (exit 1) with a hint
    p = tmp_path / "u15.csv"
    generate(15, seed=0).save(p)
    args = ["learn", str(p), "--strategy", "walk", "--engine", "polling", "--delta", "0.1"]
    assert main([*args, "--quiet"]) == 1
    out = capsys.readouterr().out
    assert "DIFFERS from Qhull" in out and "smaller one is more exact" in out


def test_an_event_budget_on_the_polling_engine_says_what_to_change(tmp_path, capsys, monkeypatch):
    import distorder.cli as cli
    from distorder.robot import BudgetError

    def exhausted(robot, progress=None):
        raise BudgetError("run exceeded its budget of 1000000 sensor events")

    monkeypatch.setattr(cli, "get", lambda name: exhausted)
    p = tmp_path / "l.csv"
    generate(8, seed=2).save(p)
    assert main(["learn", str(p), "--engine", "polling", "--delta", "0.05", "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "budget" in err[0] and "a larger --delta" in err[0]
    assert main(["learn", str(p), "--quiet"]) == 2  # the exact engine: no polling hint
    assert "--delta" not in capsys.readouterr().err
