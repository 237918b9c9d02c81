"""Studies: the spec's grid, one row per run, atomic commits, resuming, Dask, the report.

The rows of a study on a real LocalCluster of two workers, and of a study killed with
SIGKILL part-way and run again, are checked against the same study run as a plain loop in
one process; the numbers in a row against a run made by hand.
"""

from __future__ import annotations

import contextlib
import itertools
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

pytest.importorskip("distributed")
pd = pytest.importorskip("pandas")

import distorder  # noqa: E402
from distorder.cli import main  # noqa: E402
from distorder.study.runner import batches, cost, run_one  # noqa: E402
from distorder.study.spec import Run, StudyError, load_spec, parse_spec  # noqa: E402
from distorder.study.store import RESULT_COLUMNS, Store  # noqa: E402
from distorder.world.landmarks import generate, load, sample  # noqa: E402
from distorder.world.verify import path_lower_bound, true_triangles  # noqa: E402

SMALL = """
[study]
name = "small"

[[grid]]
strategy = ["walk", "paper"]
layout = ["uniform", "circle"]
n = [8, 12]
seeds = [1, 2]

[[grid]]
strategy = "walk"
landmarks = ["sample:european-capitals", "square.csv"]

[[grid]]                # a start that is a label of every set (l1 to l8 and l1 to l12)
strategy = "walk"
n = [8, 12]
seeds = 3
start = "l8"
"""
SQUARE = "x,y,label\n0,0,a\n10,1,b\n9,13,c\n-3,10,d\n4,7,e\n"
TIMINGS = ["wall_time", "cpu_time", "peak_memory", "traceback"]


def write_spec(folder: Path, text: str = SMALL) -> Path:
    (folder / "square.csv").write_text(SQUARE)
    path = folder / "small.toml"
    path.write_text(text)
    return path


def rows(directory: Path) -> pd.DataFrame:
    """The rows without what differs from one execution to the next, sorted by run."""
    df = pd.read_parquet(directory).drop(columns=TIMINGS)
    return df.sort_values("run_id").reset_index(drop=True)


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The small study as a plain loop in this process."""
    folder = tmp_path_factory.mktemp("reference")
    out = folder / "runs"
    assert main(["study", str(write_spec(folder)), "--out", str(out), "--workers", "0"]) == 0
    return out


# -- the spec -------------------------------------------------------------------------------------
def test_every_combination_of_the_grid_is_one_run():
    spec = parse_spec(
        "[grid]\nstrategy = ['walk', 'paper']\nlayout = ['uniform', 'clustered']\n"
        "n = [20, 50]\nseeds = {from = 1, to = 3}\nengine = ['exact']\n"
    )
    got = sorted(
        (r.params["strategy"], r.params["layout"], r.params["n"], r.params["seed"])
        for r in spec.runs
    )
    want = sorted(
        itertools.product(["walk", "paper"], ["uniform", "clustered"], [20, 50], [1, 2, 3])
    )
    assert got == want
    assert len({r.run_id for r in spec.runs}) == len(want)
    assert {r.params["engine"] for r in spec.runs} == {"exact"}


def test_grids_unite_and_a_run_named_twice_is_one_run():
    one = "[[grid]]\nstrategy = 'walk'\nn = [10, 20]\nseeds = [1, 2]\n"
    two = one + "[[grid]]\nstrategy = 'walk'\nn = 20\nseeds = [2, 3]\nengine = 'exact'\n"
    assert len(parse_spec(one).runs) == 4
    assert len(parse_spec(two).runs) == 5  # (20, 2) again, the default engine named


def test_the_run_id_is_a_hash_of_the_parameters():
    a = parse_spec("[grid]\nstrategy = ['walk', 'paper']\nn = [10, 11]\nseeds = [1, 2]").runs
    b = parse_spec("[grid]\nstrategy = ['paper', 'walk']\nn = [11, 10]\nseeds = [2, 1]").runs
    assert {r.run_id: r.params for r in a} == {r.run_id: r.params for r in b}
    polling = parse_spec("[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\nengine = 'polling'")
    assert polling.runs[0].run_id not in {r.run_id for r in a}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\nnoise = [0.1]", "noise: no such parameter"),
        ("[grid]\nstrategy = 'fly'\nn = 10\nseeds = 1", "strategy = 'fly'"),
        ("[grid]\nn = 10\nseeds = 1", "no strategy"),
        ("[grid]\nstrategy = 'walk'\nseeds = 1", "no n"),
        ("[grid]\nstrategy = 'walk'\nn = 10", "no seeds"),
        ("[grid]\nstrategy = 'walk'\nn = 2\nseeds = 1", "n = 2: need at least 3"),
        ("[grid]\nstrategy = 'walk'\nn = 10.5\nseeds = 1", "n = 10.5: expected an integer"),
        ("[grid]\nstrategy = 'walk'\nn = []\nseeds = 1", "n: an empty list"),
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = {from = 3, to = 1}", "empty range"),
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = {from = 1}", "seeds: a range is"),
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = -1", "seeds: -1 is negative"),
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\nlayout = 'ring'", "layout = 'ring'"),
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\nengine = 'warp'", "unknown engine"),
        (
            "[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\nengine = 'polling'\ndelta = -1",
            "delta must be positive",
        ),
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\ndelta = 'big'", "expected a finite number"),
        ("[grid]\nstrategy = 'walk'\nlandmarks = 'sample:atlantis'", "landmarks:"),
        ("[grid]\nstrategy = 'walk'\nlandmarks = 'nowhere.csv'", "no such file"),
        ("[grid]\nstrategy = 'walk'\nlandmarks = 'sample:european-capitals'\nn = 5", "drop n"),
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\n[cluster]\nx = 1", "unknown table"),
        ("[study]\nname = 'x'", "no [grid]"),
        ("[grid]\nstrategy = 'walk'\nn = 10\nseeds = ", "small.toml: "),
    ],
)
def test_a_bad_spec_is_one_line_naming_the_culprit_exit_2_before_any_work(
    tmp_path, capsys, text, message
):
    spec = tmp_path / "small.toml"
    spec.write_text(text)
    with pytest.raises(StudyError, match=re.escape(message)):
        load_spec(spec)
    out = tmp_path / "runs"
    assert main(["study", str(spec), "--out", str(out), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("distorder: error: ") and err.count("\n") == 1 and message in err
    assert not out.exists()


@pytest.mark.parametrize(
    "args",
    [["--workers", "-1"], ["--batch-size", "0"], ["--scheduler", "tcp://x:1", "--workers", "2"]],
)
def test_bad_options_are_usage_errors(tmp_path, capsys, args):
    spec = write_spec(tmp_path)
    assert main(["study", str(spec), "--out", str(tmp_path / "runs"), *args]) == 2
    assert capsys.readouterr().err.startswith("distorder: error: ")


def test_a_generated_set_is_what_distorder_random_writes(tmp_path):
    spec = parse_spec(
        "[grid]\nstrategy = 'walk'\nlayout = ['clustered', 'circle']\nn = 15\nseeds = [4]"
    )
    for run in spec.runs:
        f = tmp_path / f"{run.params['layout']}.csv"
        assert (
            main(["random", "15", "--seed", "4", "--layout", run.params["layout"], "--out", str(f)])
            == 0
        )
        assert run.landmarks() == load(f)


def test_landmark_files_and_samples_are_an_axis(tmp_path):
    spec = load_spec(write_spec(tmp_path))
    files = {r.params["landmarks"]: r for r in spec.runs if r.params["landmarks"] is not None}
    assert set(files) == {"sample:european-capitals", "square.csv"}
    capitals = files["sample:european-capitals"]
    assert capitals.landmarks() == sample("european-capitals")
    assert capitals.params["n"] == len(sample("european-capitals"))
    assert capitals.params["layout"] is None and capitals.params["seed"] is None
    # the contents count: another file under the same name is another run
    (tmp_path / "square.csv").write_text(SQUARE.replace("4,7", "5,7"))
    again = load_spec(tmp_path / "small.toml")
    assert files["square.csv"].run_id not in {r.run_id for r in again.runs}


# -- one run, one row -------------------------------------------------------------------------
def test_a_row_holds_what_the_run_measured():
    (run,) = parse_spec("[grid]\nstrategy = 'walk'\nlayout = 'clustered'\nn = 30\nseeds = 7").runs
    row = run_one(run)
    L = generate(30, seed=7, layout="clustered")
    truth = true_triangles(L)
    res = distorder.learn(L, "walk")
    assert row["error"] is None and row["correct"] == (res.triangles == truth) is True
    assert row["triangles"] == len(truth)
    for k in ("navigations", "primitives", "sensor_events", "slides", "glances"):
        assert row[k] == res.counters[k]
    assert row["per_triangle"] == res.counters["navigations"] / len(truth)
    assert row["path_length"] == pytest.approx(res.path_length)
    assert row["path_bound"] == pytest.approx(path_lower_bound(L, truth))
    assert row["wall_time"] > 0 and row["peak_memory"] >= 0
    assert set(RESULT_COLUMNS) <= set(row)


def test_a_run_that_raises_is_a_row_with_its_error():
    (run,) = parse_spec("[grid]\nstrategy = 'walk'\nn = 8\nseeds = 1").runs
    row = run_one(Run(run.run_id, {**run.params, "start": "l10"}))  # the spec refuses it
    assert row["error"].startswith("KeyError") and "l10" in row["error"]
    assert "Traceback" in row["traceback"]
    assert row["triangles"] is None and row["correct"] is None and row["n"] == 8


@given(
    st.lists(st.tuples(st.sampled_from(["walk", "paper"]), st.integers(3, 300)), max_size=40),
    st.integers(1, 8),
    st.one_of(st.none(), st.integers(1, 7)),
)
def test_batches_hold_every_run_once_the_most_expensive_first(items, workers, size):
    text = "".join(
        f"[[grid]]\nstrategy = '{s}'\nn = {n}\nseeds = {i}\n" for i, (s, n) in enumerate(items)
    )
    runs = parse_spec(text).runs if items else ()
    got = batches(runs, workers, size=size)
    flat = [r for b in got for r in b]
    assert sorted(r.run_id for r in flat) == sorted(r.run_id for r in runs)
    assert [cost(r) for r in flat] == sorted((cost(r) for r in runs), reverse=True)
    assert all(b for b in got)
    if size is not None:
        assert all(len(b) <= size for b in got)


# -- the store --------------------------------------------------------------------------------
def test_commits_are_whole_files_and_a_killed_writers_file_is_ignored(tmp_path):
    columns = {"strategy": "string", "n": "int64"}
    with Store(tmp_path, columns) as store:
        store.commit([{"run_id": "a", "strategy": "walk", "n": 5, "error": None}])
        with pytest.raises(StudyError, match="another study"):
            Store(tmp_path, columns)
    (tmp_path / ".part-dead.parquet.tmp").write_bytes(b"PAR1 half a file")
    with Store(tmp_path, columns) as store:
        assert store.ids() == {"a"}
        store.commit([{"run_id": "b", "strategy": "paper", "n": 6, "error": "ValueError: x"}])
    assert not (tmp_path / ".part-dead.parquet.tmp").exists()
    df = pd.read_parquet(tmp_path).sort_values("run_id")
    assert df["run_id"].tolist() == ["a", "b"] and df["n"].tolist() == [5, 6]
    assert df["error"].isna().tolist() == [True, False]


# -- studies ----------------------------------------------------------------------------------
def test_a_study_is_one_row_per_run_and_resumes(reference, tmp_path, capsys):
    spec = load_spec(reference.parent / "small.toml")
    df = pd.read_parquet(reference)
    assert sorted(df["run_id"]) == sorted(r.run_id for r in spec.runs)
    assert df["error"].isna().all() and df["correct"].all()
    for name in ("strategy", "layout", "n", "seed", "landmarks", "engine", "start"):
        assert name in df.columns
    # run again: nothing to do, nothing written; a lost file: only its runs run again
    files = sorted(reference.glob("part-*.parquet"))
    out = tmp_path / "runs"
    for f in files:
        (out / f.name).parent.mkdir(exist_ok=True)
        (out / f.name).write_bytes(f.read_bytes())
    capsys.readouterr()
    assert (
        main(["study", str(reference.parent / "small.toml"), "--out", str(out), "--workers", "0"])
        == 0
    )
    assert "0 to do" in capsys.readouterr().out
    assert sorted(out.glob("part-*.parquet")) == [out / f.name for f in files]
    lost = pd.read_parquet(files[0])
    (out / files[0].name).unlink()
    assert (
        main(["study", str(reference.parent / "small.toml"), "--out", str(out), "--workers", "0"])
        == 0
    )
    assert f"{len(lost)} to do" in capsys.readouterr().out
    assert rows(out).equals(rows(reference))


@pytest.mark.slow
def test_a_study_on_a_local_cluster_of_two_workers(reference, tmp_path, capsys):
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        out = tmp_path / "runs"
        spec = str(reference.parent / "small.toml")
        args = ["study", spec, "--out", str(out), "--scheduler", cluster.scheduler_address]
        assert main([*args, "--batch-size", "3"]) == 0
        assert "on 2 Dask workers" in capsys.readouterr().out
        with Client(cluster) as client:
            ran = client.run(lambda: len(sys.modules))  # both workers are up and alive
        assert len(ran) == 2
    assert rows(out).equals(rows(reference))
    assert len(list(out.glob("part-*.parquet"))) == -(-len(rows(reference)) // 3)


def test_slurm_job_script(tmp_path, capsys):
    spec = write_spec(tmp_path)
    args = ["--cluster", "slurm", "--cores", "4", "--memory", "8GB", "--walltime", "02:00:00"]
    out = tmp_path / "runs"
    assert main(["study", str(spec), "--out", str(out), *args, "--queue", "long", "--dry-run"]) == 0
    script = capsys.readouterr().out
    for line in (
        "#SBATCH -t 02:00:00",
        "#SBATCH --cpus-per-task=4",
        "#SBATCH -p long",
        "#SBATCH --mem=",
    ):
        assert line in script
    assert "--nworkers 4" in script and "--nthreads 1" in script and sys.executable in script
    assert "export DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False" in script
    assert not list(out.glob("part-*"))


def _study_command(spec: Path, out: Path) -> tuple[list[str], dict[str, str]]:
    """``distorder study SPEC --out OUT`` (a run a batch) as a process, and its environment."""
    command = [sys.executable, "-c", "import sys; from distorder.cli import main; sys.exit(main())"]
    command += ["study", str(spec), "--out", str(out), "--batch-size", "1", "--quiet"]
    return command, {**os.environ, "PYTHONPATH": str(Path(distorder.__file__).parents[1])}


@pytest.mark.slow
def test_a_study_killed_part_way_resumes_with_every_run_once(tmp_path):
    """SIGKILL part-way, run the same command again: every run present exactly once, the
    rows those of an uninterrupted study (apart from timings)."""
    spec = tmp_path / "kill.toml"
    spec.write_text("[grid]\nstrategy = 'walk'\nn = 30\nseeds = {from = 1, to = 30}\n")
    out = tmp_path / "runs"
    command, env = _study_command(spec, out)
    proc = subprocess.Popen(command, env=env, start_new_session=True, stdout=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while len(list(out.glob("part-*.parquet"))) < 4 and time.monotonic() < deadline:
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)  # its orphaned worker processes
    committed = len(list(out.glob("part-*.parquet")))
    assert 4 <= committed < 30
    again = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert f"{30 - committed} to do" in again.stdout
    df = pd.read_parquet(out)
    assert df["run_id"].is_unique and len(df) == 30
    whole = tmp_path / "whole"
    assert main(["study", str(spec), "--out", str(whole), "--workers", "0", "--quiet"]) == 0
    assert rows(out).equals(rows(whole))


@pytest.mark.slow
def test_sigterm_stops_a_study_as_ctrl_c_does(tmp_path):
    """``kill``, ``timeout`` or a batch system's end of a job send SIGTERM: the study closes
    its cluster, keeps the runs committed and exits 143 with one line (it ended at once,
    and Python's resource tracker warned of the workers' leaked semaphores)."""
    spec = tmp_path / "term.toml"
    # many more runs than can end between the second commit and the signal (with 40, a
    # fast machine finished them all first, once in a while)
    spec.write_text("[grid]\nstrategy = 'walk'\nn = 30\nseeds = {from = 1, to = 400}\n")
    out = tmp_path / "runs"
    command, env = _study_command(spec, out)
    proc = subprocess.Popen(
        command, env=env, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    try:
        deadline = time.monotonic() + 120
        while len(list(out.glob("part-*.parquet"))) < 2 and time.monotonic() < deadline:
            time.sleep(0.01)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    text = err.decode()
    assert proc.returncode == 143, text
    assert text.strip().splitlines() == ["distorder: terminated (SIGTERM); the runs done are kept"]
    committed = pd.read_parquet(out)
    assert committed["run_id"].is_unique and 2 <= len(committed) < 400


# -- the report -------------------------------------------------------------------------------
@pytest.mark.slow
def test_the_report_is_one_self_contained_html_file(reference, tmp_path, capsys):
    html, png = tmp_path / "report.html", tmp_path / "png"
    assert main(["report", str(reference), "--out", str(html), "--png", str(png)]) == 0
    page = html.read_text()
    pngs = sorted(png.glob("*.png"))
    assert {p.stem for p in pngs} >= {"per_triangle", "path_ratio", "wall_time", "correct_n"}
    assert all(p.read_bytes().startswith(b"\x89PNG") for p in pngs)
    assert page.count('src="data:image/png;base64,') == len(pngs)
    assert not re.search(r"https?://|<link|<script|url\(", page)
    assert re.findall(r'src="([^"]*)"', page) and all(
        s.startswith("data:") for s in re.findall(r'src="([^"]*)"', page)
    )
    # the aggregated navigations per triangle: total navigations over total triangles
    df = pd.read_parquet(reference)
    walk = df[(df["strategy"] == "walk") & (df["layout"] == "circle") & (df["n"] == 12)]
    assert len(walk) == 2
    assert f"{walk['navigations'].sum() / walk['triangles'].sum():.4g}" in page
    assert "<h1>distorder study: small</h1>" in page  # the [study] name


def test_a_report_of_nothing_is_a_usage_error(tmp_path, capsys):
    assert main(["report", str(tmp_path), "--out", str(tmp_path / "r.html")]) == 2
    assert "no study results" in capsys.readouterr().err


def test_the_readme_study_gives_the_readmes_numbers():
    """studies/readme.toml's rows (uniform, seed 1) are README's first Performance table,
    which benchmarks/bench_strategies.py printed (the cheap rows; wall time aside)."""
    root = Path(__file__).parents[1]
    spec = load_spec(root / "studies" / "readme.toml")
    runs = {
        (r.params["strategy"], r.params["n"]): r
        for r in spec.runs
        if r.params["layout"] == "uniform" and r.params["seed"] == 1
    }
    table = re.findall(
        r"^\| (paper|walk) \| (\d+) \| (.*) \|$", (root / "README.md").read_text(), re.M
    )
    cheap = [(s, int(n), cells) for s, n, cells in table if int(n) <= (20 if s == "paper" else 100)]
    assert len(cheap) == 6 and {(s, int(n)) for s, n, _ in table} <= set(runs)
    for strategy, n, cells in cheap:
        row = run_one(runs[strategy, n])
        got = [
            f"{row['triangles']}",
            f"{row['navigations']:,}",
            f"{row['per_triangle']:.2f}",
            f"{row['primitives']:,}",
            f"{row['sensor_events']:,}",
            f"{row['path_length']:,.0f}",
            f"{row['path_bound']:,.0f}",
            f"{row['path_length'] / row['path_bound']:.1f}",
        ]
        assert got == cells.split(" | ")[:8], (strategy, n)


# -- what the study prints ------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("seconds", "met"),
    [(2.2, ("met", "met")), (2.45, ("NOT met", "met")), (2.6, ("NOT met", "NOT met"))],
)
def test_the_printout_judges_the_targets_against_a_plain_loop(seconds, met):
    """4 s of runs in ``seconds`` on 2 workers: ratio seconds / 4 (target <= 0.6) and
    runs/s per worker 4 / (2 seconds) of the loop's (target >= 80%)."""
    from distorder.study.runner import Outcome

    out = Outcome(8, 0, 0, seconds, workers=2, times=(0.5,) * 8, busy=4.2, load=(0.5, 0.7))
    text = "\n".join(out.report("on 2 Dask workers", 1.0))
    assert f"{seconds / 4:.2f} of one process's time" in text
    assert f"target <= 0.6 on 2 workers: {met[0]})" in text
    assert f"per worker {4 / (2 * seconds):.0%} of a plain loop's runs/s" in text
    assert f"(target >= 80%: {met[1]})" in text
    assert f"{8 / seconds:.2f} runs/s, {4 / seconds:.2f} per worker" in text
    assert "plain loop: 4.0 s (2.00 runs/s" in text and "less than 2.0 s" in text
    assert "load average 0.50 at the start, 0.70 at the end" in text
    long = Outcome(3, 0, 0, 130.0, workers=2, times=(63.0, 64.0, 65.0), busy=190.0)
    assert long.best == 127.0  # the 2nd and 3rd longest share a worker: no split beats it


def test_a_report_legend_names_what_tells_its_curves_apart_below_the_axes():
    """A study mixing the ideal sensor and a noisy one has parameters only the noisy rows
    have (``gamma 2.5``, ``polls 9``, the same in every such row): a curve's entry names
    only what differs among the curves, numbers as written, and the legend lies outside
    the axes (it hid a curve and the tick labels)."""
    from distorder.study.report import figures

    rows = [
        {"run_id": f"{e}{n}{s}", "strategy": "walk", "n": n, "seed": s, "engine": e}
        | {"sensor": "exact" if e == "exact" else "rssi", "gamma": None if e == "exact" else 2.5}
        | {"polls": None if e == "exact" else 9.0, "triangles": n, "navigations": 2 * n}
        | {"path_length": 10.0, "path_bound": 5.0, "wall_time": 0.1, "correct": True}
        | {"f1": 1.0, "error": None}
        for e in ("exact", "polling")
        for n in (10, 20)
        for s in (1, 2)
    ]
    fig = figures(pd.DataFrame(rows))["per_triangle"]
    (legend,) = fig.legends
    got = [t.get_text() for t in legend.get_texts()]
    assert got == ["exact, sensor exact", "polling, sensor rssi"]
    (ax,) = fig.axes
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig).draw()  # lay it out
    box, data = legend.get_window_extent(), ax.get_window_extent()
    assert box.y1 <= data.y0  # below the axes
    # what the entries leave out, the same wherever it is set, is said once in the title
    title = ax.get_title()
    assert "gamma 2.5" in title and "polls 9" in title
