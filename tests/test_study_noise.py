"""Studies over sensor noise: the sensor and its parameters as grid axes, the F1 column,
a row equal to the same run by hand on the command line, a tiny version of
studies/noise.toml on a real LocalCluster of two workers, and its F1-against-noise plots.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

pytest.importorskip("distributed")
pd = pytest.importorskip("pandas")

from distorder.cli import main  # noqa: E402
from distorder.study.report import figures  # noqa: E402
from distorder.study.runner import run_one  # noqa: E402
from distorder.study.spec import StudyError, load_spec, parse_spec, sensor_axes  # noqa: E402
from distorder.world.sensors import FlipSensor, RSSISensor  # noqa: E402

ROOT = Path(__file__).parents[1]
BASE = "[grid]\nstrategy = 'walk'\nn = 10\nseeds = [1, 2]\n"
TINY = "[study]\nname = 'tiny-noise'\n" + "".join(
    f"[[grid]]\nstrategy = 'walk'\nn = 8\nseeds = [1, 2]\nsensor = '{model}'\n{axis} = {values}\n"
    for model, axis, values in (("rssi", "sigma", [0, 2, 8]), ("flip", "p", [0, 0.05, 0.1]))
)


def test_each_scalar_parameter_of_each_sensor_model_is_an_axis():
    # the sensors' own dataclass fields, independently of how the spec reads them
    rssi = {f for f in RSSISensor.__dataclass_fields__ if f not in ("noisy", "offsets")}
    flip = {f for f in FlipSensor.__dataclass_fields__ if f != "noisy"}
    rename = {"seed": "sensor_seed"}
    assert set(sensor_axes()["rssi"]) == {rename.get(f, f) for f in rssi - {"shadowing"}}
    assert set(sensor_axes()["flip"]) == {rename.get(f, f) for f in flip}
    assert sensor_axes()["exact"] == {}


def test_a_noisy_grid_is_every_combination_on_the_polling_engine():
    runs = parse_spec(BASE + "sensor = 'rssi'\nsigma = [1, 4]\npolls = [1, 9]").runs
    got = sorted((r.params["sigma"], r.params["polls"], r.params["seed"]) for r in runs)
    assert got == sorted((s, k, seed) for s in (1.0, 4.0) for k in (1, 9) for seed in (1, 2))
    for r in runs:
        assert r.params["sensor"] == "rssi" and r.params["engine"] == "polling"
        assert r.params["sensor_seed"] == r.params["seed"] and r.params["p"] is None
        assert r.params["gamma"] == RSSISensor().gamma  # the model's defaults, filled in
        sensor = r.options()["sensor"]
        assert sensor == RSSISensor(
            sigma=r.params["sigma"], polls=r.params["polls"], seed=r.params["seed"]
        )
    assert len({r.run_id for r in runs}) == len(runs)
    # the exact runs of a study keep their ids: no sensor parameter in their rows
    exact = parse_spec(BASE).runs[0]
    assert exact.params["sensor"] == "exact" and "sensor" not in exact.options()
    assert exact.run_id == parse_spec(BASE + "sensor = 'exact'").runs[0].run_id
    named = parse_spec(BASE + "sensor = 'flip'\np = 0.05\nsensor_seed = 9").runs
    assert {r.params["sensor_seed"] for r in named} == {9}
    assert named[0].run_id == parse_spec(BASE + "sensor = 'flip'\nsensor_seed = 9").runs[0].run_id


@pytest.mark.parametrize(
    ("axes", "message"),
    [
        ("sensor = 'flip'\nsigma = [1, 2]", "sigma: the flip sensor has no such parameter"),
        ("sensor = ['rssi', 'flip']\np = 0.1", "p: the rssi sensor has no such parameter"),
        ("sigma = 4", "sigma: the exact sensor has no such parameter; it takes none"),
        ("sensor = 'flip'\nnoise = 0.1", "noise: no such parameter"),
        ("sensor = 'flip'\nshadowing = 1", "shadowing: no such parameter"),
        ("sensor = 'sonar'", "sensor = 'sonar': choose one of exact, rssi, flip"),
        ("sensor = 'flip'\np = 0.7", "p = 0.7: p must be in [0, 0.5], got 0.7"),
        ("sensor = 'rssi'\nsigma = -1", "sigma must be finite and at least 0"),
        ("sensor = 'rssi'\npolls = 0", "polls must be an integer from 1 to"),
        ("sensor = 'rssi'\npolls = 1.5", "polls = 1.5: expected an integer"),
        ("sensor = 'rssi'\nengine = 'exact'", "runs on the polling engine, not the exact one"),
        ("sensor = 'rssi'\nvotes = 0", "votes must be an integer from 1 to 1,000"),
    ],
)
def test_a_parameter_the_sensor_does_not_have_is_a_one_line_error(tmp_path, capsys, axes, message):
    spec = tmp_path / "noise.toml"
    spec.write_text(BASE + axes)
    with pytest.raises(StudyError, match=re.escape(message)):
        load_spec(spec)
    assert main(["study", str(spec), "--out", str(tmp_path / "runs"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("distorder: error: ") and err.count("\n") == 1 and message in err
    assert not (tmp_path / "runs").exists()


def test_a_noisy_row_is_the_run_distorder_learn_makes_by_hand(tmp_path, capsys):
    (run,) = parse_spec(
        "[grid]\nstrategy = 'walk'\nn = 12\nseeds = 3\nsensor = 'rssi'\nsigma = 4\npolls = 9"
    ).runs
    row = run_one(run)
    F, doc = tmp_path / "F.csv", tmp_path / "run.json"
    assert main(["random", "12", "--seed", "3", "--out", str(F)]) == 0
    argv = ["learn", str(F), "--sensor", "rssi", "--sigma", "4", "--polls", "9", "--seed", "3"]
    main([*argv, "--json", str(doc)])
    capsys.readouterr()
    got = json.loads(doc.read_text())
    edges = got["verification"]["edges"]
    assert row["error"] is None
    assert (row["f1"], row["precision"], row["recall"]) == (
        edges["f1"],
        edges["precision"],
        edges["recall"],
    )
    assert row["navigations"] == got["stats"]["navigations"]
    assert row["correct"] == got["verification"]["matches_qhull"]
    assert len(got["triangles"]) == row["triangles"]


def test_an_exact_run_scores_f1_one():
    (run,) = parse_spec("[grid]\nstrategy = 'walk'\nn = 15\nseeds = 4").runs
    row = run_one(run)
    assert row["correct"] and row["f1"] == row["precision"] == row["recall"] == 1.0


def test_the_noise_study_is_small_and_over_sigma_and_p():
    spec = load_spec(ROOT / "studies" / "noise.toml")
    df = pd.DataFrame([r.params for r in spec.runs])
    assert 50 <= len(df) <= 150 and set(df["sensor"]) == {"rssi", "flip"}
    assert df.loc[df["sensor"] == "rssi", "sigma"].nunique() >= 3
    assert df.loc[df["sensor"] == "flip", "p"].nunique() >= 3
    assert set(df["engine"]) == {"polling"}


@pytest.mark.slow
def test_a_tiny_noise_study_on_a_local_cluster_of_two_workers(tmp_path, capsys):
    spec = tmp_path / "tiny.toml"
    spec.write_text(TINY)
    loop, cluster = tmp_path / "loop", tmp_path / "cluster"
    main(["study", str(spec), "--out", str(loop), "--workers", "0", "--quiet"])
    main(["study", str(spec), "--out", str(cluster), "--workers", "2", "--quiet"])
    out = capsys.readouterr().out
    assert "on 2 Dask workers" in out and "runs/s, " in out and "per worker" in out
    timings = ["wall_time", "cpu_time", "peak_memory", "traceback"]
    a, b = (
        pd.read_parquet(d).drop(columns=timings).sort_values("run_id").reset_index(drop=True)
        for d in (loop, cluster)
    )
    assert len(a) == 12 and a.equals(b)  # the same rows, in a loop or on two workers
    ok = a[a["error"].isna()]
    assert ok["f1"].between(0, 1).all() and len(ok) >= 6
    exact = ok[(ok["sigma"] == 0) & (ok["sensor"] == "rssi")]
    assert (exact["f1"] >= ok["f1"].min()).all()
    html, png = tmp_path / "noise.html", tmp_path / "png"
    assert main(["report", str(cluster), "--out", str(html), "--png", str(png)]) == 0
    names = {p.stem for p in png.glob("*.png")}
    assert names == {"f1_sigma", "f1_p"}  # n is one value: no plot against n
    assert html.read_text().count('src="data:image/png;base64,') == 2


def test_f1_is_plotted_against_each_noise_parameter_with_its_failed_runs():
    rows = [
        {"run_id": f"r{s}{i}", "strategy": "walk", "n": 20, "seed": i, "sensor": "rssi"}
        | {"sigma": s, "p": None, "polls": k, "f1": 1 - s / 10, "error": None}
        for s in (0.0, 2.0, 4.0)
        for k in (1, 9)
        for i in (1, 2)
    ]
    rows[-1] |= {"f1": None, "error": "KeyError: lost"}
    figs = figures(pd.DataFrame(rows))
    assert list(figs) == ["f1_sigma"]
    (ax,) = figs["f1_sigma"].axes
    assert ax.get_xlabel().startswith("sigma") and ax.get_ylabel().startswith("F1")
    (legend,) = figs["f1_sigma"].legends  # below the axes, not over the data
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels == ["polls 1", "polls 9 (1 failed)"]
    for line in ax.get_lines():
        assert list(line.get_xdata()) == [0.0, 2.0, 4.0]
    means = {t: list(line.get_ydata()) for t, line in zip(labels, ax.get_lines(), strict=True)}
    assert means["polls 1"] == pytest.approx([1.0, 0.8, 0.6])
