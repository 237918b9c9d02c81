"""Studies fail clearly, early: bad input or a bad option is one line naming the culprit,
exit 2, before any run; what the spec accepts is what the command line accepts; the report
counts what the study counts.

Every study here is tiny and runs in this process (``--workers 0``).
"""

from __future__ import annotations

import functools
import os
import re
import shutil
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed")
pd = pytest.importorskip("pandas")

from distorder.cli import main  # noqa: E402
from distorder.robot.strategies import info  # noqa: E402
from distorder.study import cli as study_cli  # noqa: E402
from distorder.study import runner, spec  # noqa: E402
from distorder.study.report import figures, load_results, noise_axes  # noqa: E402
from distorder.study.spec import StudyError, parse_spec  # noqa: E402
from distorder.study.store import Store  # noqa: E402
from distorder.world.landmark_set import default_labels  # noqa: E402
from distorder.world.landmarks import generate  # noqa: E402

TINY = "[study]\nname = 'tiny'\n[grid]\nstrategy = 'walk'\nn = [6, 7]\nseeds = 1\n"


def one_line_error(capsys: pytest.CaptureFixture[str], *words: str) -> str:
    """The command's stderr: one line, ``distorder: error: ...``, with every word in it."""
    err = capsys.readouterr().err
    assert err.startswith("distorder: error: ") and err.count("\n") == 1, err
    for w in words:
        assert w in err, (w, err)
    return err


def study(tmp_path: Path, text: str = TINY, *args: str) -> tuple[int, Path]:
    """Run the spec ``text`` into ``tmp_path/runs`` (a plain loop); its exit code, folder."""
    path = tmp_path / "s.toml"
    path.write_text(text)
    out = tmp_path / "runs"
    return main(["study", str(path), "--out", str(out), "--workers", "0", "--quiet", *args]), out


# -- the spec accepts what the command line accepts ----------------------------------------------
GRID = "[grid]\nstrategy = 'walk'\nn = 8\nseeds = 1\n"


@pytest.mark.parametrize(
    ("text", "words"),
    [
        # --delta without --engine polling: the exact engine takes no step
        (GRID + "delta = [0.01]", ["delta = 0.01", "polling engine's step", 'engine = "polling"']),
        (GRID + "engine = ['exact', 'polling']\ndelta = 0.5", ["engine = 'exact'", "delta"]),
        # votes are a noisy sensor's
        (GRID + "votes = 3", ["votes = 3", "noisy sensor only", "rssi"]),
        # a start that is no landmark of a generated set (l1 to ln)
        (GRID + "start = 'zz'", ["start = 'zz'", "no landmark labelled 'zz'", "l1 to l8"]),
        (
            "[grid]\nstrategy = 'walk'\nn = [8, 12]\nseeds = 1\nstart = 'l10'",
            ["start = 'l10'", "n = 8"],
        ),
        # ... or of a landmark file
        (
            "[grid]\nstrategy = 'walk'\nlandmarks = 'sample:european-capitals'\nstart = 'l1'",
            ["start = 'l1'", "sample:european-capitals"],
        ),
        # more landmarks than a set may have
        (
            f"[grid]\nstrategy = 'walk'\nn = {spec.MAX_LANDMARKS + 1}\nseeds = 1",
            [f"n = {spec.MAX_LANDMARKS + 1:,}", f"at most {spec.MAX_LANDMARKS:,}"],
        ),
        # a range of seeds far beyond the most runs a study may have, refused before listed
        (
            "[grid]\nstrategy = 'walk'\nn = 8\nseeds = {from = 1, to = 100000000000}",
            ["100,000,000,000 runs", f"{spec.MAX_RUNS:,}"],
        ),
        ("[grid]\nstrategy = 'walk'\nn = 8\nseeds = {from = -3, to = 2}", ["-3 is negative"]),
        (GRID.replace("seeds = 1", "seeds = [1, -2]"), ["seeds: -2 is negative"]),
        # the sensor's seed as the command line's --seed: numpy takes no negative seed (the
        # runs were rows of "ValueError: expected non-negative integer")
        (GRID + "sensor = 'flip'\nsensor_seed = -3", ["sensor_seed: -3 is negative"]),
        # a seed no int64 column holds (the study ended in a traceback writing its row)
        (GRID.replace("seeds = 1", f"seeds = {2**63}"), [f"seeds = {2**63}", "2^63 - 1"]),
        (
            GRID.replace("seeds = 1", f"seeds = {{from = 1, to = {2**64}}}"),
            [f"seeds: {2**64}", "2^63 - 1"],
        ),
        (GRID + f"sensor = 'rssi'\nsensor_seed = {2**63}", [f"sensor_seed = {2**63}"]),
        ("[study]\nname = 3\n" + GRID, ["[study] name = 3", "expected a string"]),
    ],
)
def test_what_the_command_line_refuses_the_spec_refuses(tmp_path, capsys, text, words):
    code, out = study(tmp_path, text)
    assert code == 2
    one_line_error(capsys, "s.toml", *words)
    assert not out.exists()  # before any work


def test_a_strategy_above_its_size_limit_needs_force_as_on_the_command_line(tmp_path, capsys):
    """The limit is the registry's (``force_above``), as ``distorder learn`` applies it."""
    paper = info("paper")
    assert paper.force_above is not None and paper.navigations is not None
    n = paper.force_above + 1
    text = f"[grid]\nstrategy = 'paper'\nn = [{paper.force_above}, {n}]\nseeds = 1"
    code, out = study(tmp_path, text, "--dry-run")
    assert code == 2
    one_line_error(capsys, f"n = {n:,}", f"{paper.navigations(n):,} navigations", "--force")
    assert not out.exists()
    assert len(parse_spec(text, force=True).runs) == 2
    assert study(tmp_path, text, "--dry-run", "--force")[0] == 0
    assert "2 runs, 2 to do" in capsys.readouterr().out
    # the command line refuses the same set
    landmarks = tmp_path / "big.csv"
    assert main(["random", str(n), "--seed", "1", "--out", str(landmarks)]) == 0
    capsys.readouterr()
    assert main(["learn", str(landmarks), "--strategy", "paper"]) == 2
    assert "--force" in capsys.readouterr().err


def test_a_start_that_every_set_has_is_accepted():
    runs = parse_spec("[grid]\nstrategy = 'walk'\nn = [8, 12]\nseeds = 1\nstart = 'l8'").runs
    assert [r.params["start"] for r in runs] == ["l8", "l8"]
    (capitals,) = parse_spec(
        "[grid]\nstrategy = 'walk'\nlandmarks = 'sample:european-capitals'\nstart = 'Paris'"
    ).runs
    assert "Paris" in capitals.landmarks().labels


@pytest.mark.parametrize("n", [3, 8, 40])
def test_a_generated_set_is_labelled_l1_to_ln(n):
    """What the start check assumes of ``distorder random``'s sets."""
    assert list(generate(n, seed=n).labels) == default_labels(n) == [f"l{i + 1}" for i in range(n)]


def test_the_runs_are_counted_before_they_are_listed(monkeypatch):
    monkeypatch.setattr(spec, "MAX_RUNS", 12)
    grid = "[[grid]]\nstrategy = ['walk', 'paper']\nn = [8, 9]\nseeds = {from = 1, to = 3}\n"
    assert len(parse_spec(grid).runs) == 12
    with pytest.raises(StudyError, match=r"\[\[grid\]\] 2: 12 runs \(with the 12 of the grids"):
        parse_spec(grid + grid.replace("from = 1, to = 3", "from = 4, to = 6"))
    with pytest.raises(StudyError, match=r"\[grid\]: 13 runs, more than the 12"):
        parse_spec("[grid]\nstrategy = 'walk'\nn = 8\nseeds = {from = 0, to = 12}")


def test_delta_on_the_polling_engine_and_votes_with_a_noisy_sensor_are_kept():
    (poll,) = parse_spec(GRID + "engine = 'polling'\ndelta = 0.5").runs
    assert poll.params["delta"] == 0.5 and poll.options()["delta"] == 0.5
    (noisy,) = parse_spec(GRID + "sensor = 'flip'\nvotes = 3").runs
    assert noisy.params["votes"] == 3 and noisy.options()["votes"] == 3
    (exact,) = parse_spec(GRID).runs
    assert exact.params["delta"] is None and exact.params["votes"] is None


# -- options --------------------------------------------------------------------------------------
MOST = study_cli.WORKERS_PER_CORE * (os.cpu_count() or 1)
SLURM = ["--cluster", "slurm"]


@pytest.mark.parametrize(
    ("args", "words"),
    [
        ([*SLURM, "--memory", "16"], ["--memory 16", "give a unit", "16GB"]),
        ([*SLURM, "--memory", "abc"], ["--memory abc"]),
        ([*SLURM, "--memory=-1GB"], ["--memory -1GB"]),
        ([*SLURM, "--memory", "1GB", "--cores", "8"], ["--memory 1GB", "--cores 8", "256 MiB"]),
        ([*SLURM, "--walltime", "25"], ["--walltime 25", "HH:MM:SS"]),
        ([*SLURM, "--walltime", "99:99:99"], ["--walltime 99:99:99", "00 to 59"]),
        ([*SLURM, "--walltime", "00:00:00"], ["--walltime 00:00:00"]),
        (["--memory", "16GB"], ["--memory applies to --cluster slurm only"]),
        (["--walltime", "02:00:00"], ["--walltime applies to --cluster slurm only"]),
        (["--jobs", "2"], ["--jobs applies to --cluster slurm only"]),
        (["--queue", "long"], ["--queue applies"]),
        (["--account", "me"], ["--account applies"]),
        (["--cores", "2"], ["--cores applies"]),
        (["--workers", "-1"], ["--workers must be 0 or more, got -1"]),
        (["--workers", str(MOST + 1)], [f"--workers {MOST + 1}", f"at most {MOST}"]),
        (["--batch-size", "0"], ["--batch-size must be at least 1, got 0"]),
        (["--scheduler", "nonsense"], ["--scheduler nonsense", "tcp://HOST:PORT"]),
        (["--scheduler", "tcp://host"], ["--scheduler tcp://host"]),
        (["--scheduler", "tcp://host:99999"], ["port 99999"]),
        (["--scheduler", "tls://host:8786"], ["only tcp://"]),
    ],
)
def test_a_bad_option_is_one_line_naming_it_before_any_work(tmp_path, capsys, args, words):
    path = tmp_path / "s.toml"
    path.write_text(TINY)
    out = tmp_path / "runs"
    assert main(["study", str(path), "--out", str(out), "--dry-run", *args]) == 2
    one_line_error(capsys, *words)
    assert not out.exists()


def test_good_slurm_options_make_the_job_script(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(TINY)
    args = [*SLURM, "--memory", "16 GiB", "--walltime", "36:00:00", "--jobs", "2"]
    assert main(["study", str(path), "--out", str(tmp_path / "runs"), "--dry-run", *args]) == 0
    script = capsys.readouterr().out
    assert "#SBATCH -t 36:00:00" in script and "#SBATCH --mem=16G" in script


def test_slurm_without_sbatch_is_one_line_before_any_work(tmp_path, capsys, monkeypatch):
    """dask-jobqueue submits its jobs with sbatch; without it the study printed five
    tracebacks and hung. The job script of a dry run needs no sbatch."""
    import shutil

    real = shutil.which

    def which(cmd, *args, **kw):
        return None if cmd == "sbatch" else real(cmd, *args, **kw)

    monkeypatch.setattr(shutil, "which", which)
    path = tmp_path / "s.toml"
    path.write_text(TINY)
    out = tmp_path / "runs"
    assert main(["study", str(path), "--out", str(out), *SLURM]) == 2
    one_line_error(capsys, "--cluster slurm", "sbatch", "--cluster local")
    assert not out.exists()
    assert main(["study", str(path), "--out", str(out), *SLURM, "--dry-run"]) == 0


def test_as_many_workers_as_allowed_are_allowed(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(TINY)
    argv = ["study", str(path), "--out", str(tmp_path / "r"), "--dry-run", "--workers", str(MOST)]
    assert main(argv) == 0


def test_a_scheduler_that_does_not_answer_is_one_line_after_a_bounded_wait(
    tmp_path, capsys, monkeypatch
):
    monkeypatch.setattr(runner, "SCHEDULER_TIMEOUT", 1)
    path = tmp_path / "s.toml"
    path.write_text(TINY)
    t0 = time.monotonic()
    code = main(
        ["study", str(path), "--out", str(tmp_path / "runs"), "--scheduler", "tcp://127.0.0.1:1"]
    )
    assert code == 2 and time.monotonic() - t0 < 20
    one_line_error(capsys, "tcp://127.0.0.1:1", "within 1 s")
    assert not (tmp_path / "runs").exists()  # the folder it made, empty but for a lock, is gone
    (tmp_path / "kept").mkdir()  # a folder that was there before stays
    argv = ["study", str(path), "--out", str(tmp_path / "kept"), "--scheduler", "tcp://127.0.0.1:1"]
    assert main(argv) == 2
    capsys.readouterr()
    assert (tmp_path / "kept").is_dir()


# -- the results: what a study wrote, counted once ------------------------------------------------
def test_a_file_that_is_no_parquet_is_one_line_naming_it(tmp_path, capsys):
    code, out = study(tmp_path)
    assert code == 0
    (out / "part-bad.parquet").write_text("x,y\n1,2\n")
    capsys.readouterr()
    assert study(tmp_path)[0] == 2
    one_line_error(capsys, "part-bad.parquet", "not a Parquet file")
    assert main(["report", str(out), "--out", str(tmp_path / "r.html")]) == 2
    one_line_error(capsys, "part-bad.parquet", "not a Parquet file")
    assert not (tmp_path / "r.html").exists()


def test_a_file_of_other_columns_is_one_line_naming_it(tmp_path, capsys):
    code, out = study(tmp_path)
    with Store(tmp_path / "other", {"strategy": "string"}) as other:
        stray = other.commit([{"run_id": "x", "strategy": "walk"}])
    assert stray is not None
    shutil.copy(stray, out / "part-zz.parquet")
    capsys.readouterr()
    assert main(["report", str(out), "--out", str(tmp_path / "r.html")]) == 2
    one_line_error(capsys, "part-zz.parquet", "columns differ")


def test_a_copied_file_counts_once_in_the_report_as_in_the_study(tmp_path, capsys):
    code, out = study(tmp_path, TINY.replace("n = [6, 7]", "n = [6, 7, 8, 9]"), "--batch-size", "2")
    assert code == 0
    first = sorted(out.glob("part-*.parquet"))[0]
    shutil.copy(first, out / "part-zzcopy.parquet")
    assert len(pd.read_parquet(out)) == 6  # what pandas sees: the copy's rows twice
    capsys.readouterr()
    assert study(tmp_path)[0] == 0
    assert "2 runs, 0 to do" in capsys.readouterr().out  # of TINY's two, both there
    assert main(["report", str(out), "--out", str(tmp_path / "r.html")]) == 0
    assert capsys.readouterr().out.startswith("4 runs from")
    assert "<p>4 runs, 4 without error." in (tmp_path / "r.html").read_text()
    assert load_results(out)["run_id"].is_unique


def test_a_failed_run_is_counted_once_and_listed(tmp_path, capsys, monkeypatch):
    def learn(landmarks, strategy, **options):
        raise ZeroDivisionError("a bug in a strategy")  # a row, not the study's end

    monkeypatch.setattr(runner, "learn", learn)
    code, out = study(tmp_path, TINY.replace("n = [6, 7]", "n = 6"))
    assert code == 1
    shutil.copy(next(out.glob("part-*.parquet")), out / "part-zzcopy.parquet")
    capsys.readouterr()
    assert study(tmp_path, TINY.replace("n = [6, 7]", "n = 6"))[0] == 1
    assert "1 run failed, first: ZeroDivisionError: a bug in a strategy" in capsys.readouterr().err
    assert main(["report", str(out), "--out", str(tmp_path / "r.html")]) == 0
    page = (tmp_path / "r.html").read_text()
    assert "Errors (1 run)" in page and "ZeroDivisionError" in page


# -- the report -----------------------------------------------------------------------------------
def test_the_report_is_titled_and_described_by_the_study(tmp_path, capsys):
    text = TINY.replace("name = 'tiny'", "name = 'tiny'\ndescription = 'walk on 6 and 7 <sets>'")
    assert study(tmp_path, text)[0] == 0
    assert main(["report", str(tmp_path / "runs"), "--out", str(tmp_path / "r.htm")]) == 0
    page = (tmp_path / "r.htm").read_text()
    assert "<title>distorder study: tiny</title>" in page
    assert "<h1>distorder study: tiny</h1>" in page
    assert "<p>walk on 6 and 7 &lt;sets&gt;</p>" in page


def test_a_folder_without_the_study_name_is_titled_by_its_name(tmp_path, capsys):
    columns = spec.parameter_columns()
    with Store(tmp_path / "old", columns) as store:  # as written before the name was kept
        store.commit([{"run_id": "a", "strategy": "walk", "n": 6, "seed": 1, "error": None}])
    assert main(["report", str(tmp_path / "old"), "--out", str(tmp_path / "r.html")]) == 0
    assert "<h1>distorder study: old</h1>" in (tmp_path / "r.html").read_text()


@pytest.mark.parametrize("name", ["r.txt", "r", "r.png"])
def test_the_report_is_an_html_file(tmp_path, capsys, name):
    assert study(tmp_path)[0] == 0
    capsys.readouterr()
    assert main(["report", str(tmp_path / "runs"), "--out", str(tmp_path / name)]) == 2
    one_line_error(capsys, f"--out {tmp_path / name}", ".html or .htm")
    assert not (tmp_path / name).exists()


def test_the_plots_go_to_a_folder(tmp_path, capsys):
    assert study(tmp_path)[0] == 0
    (tmp_path / "afile").write_text("")
    capsys.readouterr()
    args = ["report", str(tmp_path / "runs"), "--out", str(tmp_path / "r.html")]
    assert main([*args, "--png", str(tmp_path / "afile")]) == 2
    one_line_error(capsys, "--png", "afile", "is a file")


def test_the_plots_folder_is_made_in_a_folder_that_exists(tmp_path, capsys):
    """``--png /nonexist/plots`` made the whole tree, where every other output whose
    folder is missing is refused: it is refused so too, before the report is drawn; one
    folder (the one named) is made, as mkdir makes it."""
    assert study(tmp_path)[0] == 0
    capsys.readouterr()
    args = ["report", str(tmp_path / "runs"), "--out", str(tmp_path / "r.html")]
    deep = tmp_path / "absent" / "plots"
    assert main([*args, "--png", str(deep)]) == 2
    one_line_error(capsys, f"--png {deep}", f"{tmp_path / 'absent'} does not exist")
    assert not (tmp_path / "absent").exists() and not (tmp_path / "r.html").exists()
    assert main([*args, "--png", str(tmp_path / "plots")]) == 0
    assert {p.suffix for p in (tmp_path / "plots").iterdir()} == {".png"}


def test_two_values_of_a_noise_parameter_are_plotted():
    rows = [
        {"run_id": f"r{s}{k}{i}", "strategy": "walk", "n": 20, "seed": i, "sensor": "rssi"}
        | {"sigma": s, "polls": k, "f1": 1 - s / 10, "error": None}
        for s in (0.0, 4.0)
        for k in (1, 9)
        for i in (1, 2)
    ]
    df = pd.DataFrame(rows)
    assert noise_axes(df) == ["sigma"]  # polls, a count of two values: a curve each
    (ax,) = figures(df)["f1_sigma"].axes
    assert [list(line.get_xdata()) for line in ax.get_lines()] == [[0.0, 4.0]] * 2


def test_one_run_is_one_run(tmp_path, capsys):
    """'1 runs, 1 to do', '1 runs in', '1 runs from': one place writes counts
    (distorder._words.many)."""
    assert study(tmp_path, TINY.replace("n = [6, 7]", "n = 6"))[0] == 0
    out = capsys.readouterr().out
    assert "tiny: 1 run, 1 to do in " in out and "\n1 run in " in out and "0 errors" in out
    assert main(["report", str(tmp_path / "runs"), "--out", str(tmp_path / "r.html")]) == 0
    assert capsys.readouterr().out.startswith("1 run from ")


def test_a_report_without_plots_says_why(tmp_path, capsys):
    assert study(tmp_path, TINY.replace("n = [6, 7]", "n = 6"))[0] == 0
    capsys.readouterr()
    html, png = tmp_path / "r.html", tmp_path / "png"
    assert main(["report", str(tmp_path / "runs"), "--out", str(html), "--png", str(png)]) == 0
    err = capsys.readouterr().err
    assert re.fullmatch(r"distorder: no plots: n takes one value \(6\), .*\n", err)
    assert "no plots: n takes one value (6)" in html.read_text()
    assert list(png.iterdir()) == []


def test_a_dry_run_counts_what_is_to_do_and_creates_nothing(tmp_path, capsys):
    """``--dry-run`` opened the store to count the runs done, and so left an empty folder."""
    code, out = study(tmp_path, TINY, "--dry-run")
    assert code == 0 and not out.exists()
    assert "tiny: 2 runs, 2 to do" in capsys.readouterr().out
    assert study(tmp_path, TINY)[0] == 0  # the runs themselves
    capsys.readouterr()
    more = TINY.replace("n = [6, 7]", "n = [6, 7, 8]")
    before = sorted(p.name for p in out.iterdir())
    assert study(tmp_path, more, "--dry-run")[0] == 0
    assert "tiny: 3 runs, 1 to do" in capsys.readouterr().out
    assert sorted(p.name for p in out.iterdir()) == before  # nothing written, not a lock
    empty = tmp_path / "empty"
    empty.mkdir()
    argv = ["study", str(tmp_path / "s.toml"), "--out", str(empty), "--dry-run"]
    assert main(argv) == 0 and not list(empty.iterdir())


@pytest.mark.parametrize("dry", [False, True])
def test_a_folder_another_version_wrote_is_refused_by_a_run_and_a_dry_run(tmp_path, capsys, dry):
    """Rows with other columns (another version of distorder wrote them) are refused in one
    line before any run; the dry run read only their ``run_id`` and counted them done."""
    out = tmp_path / "runs"
    with Store(out, {"n": "int64", "layout": "string"}) as store:
        store.commit([{"run_id": "x1", "n": 6, "layout": "uniform"}])
    before = sorted(p.name for p in out.iterdir())
    code, _ = study(tmp_path, TINY, *(["--dry-run"] if dry else []))
    assert code == 2
    one_line_error(capsys, str(out), "other columns", "choose a new --out")
    assert sorted(p.name for p in out.iterdir()) == before


def test_a_polling_step_the_command_line_refuses_a_study_refuses_too(tmp_path, capsys):
    """``learn --engine polling --delta 50`` on a set 161 wide is refused (more than 0.1 of
    its extent); a grid with ``delta = 50`` ran and wrote a wrong row without an error. A
    read set's step is refused before any run, in the command line's words; a generated
    set's extent is known only when it is drawn, so its run is a row with that reason."""
    L = generate(10, seed=1)
    L.save(tmp_path / "t.csv")
    cli = ["learn", str(tmp_path / "t.csv"), "--engine", "polling", "--delta", "50", "--quiet"]
    assert main(cli) == 2
    said = capsys.readouterr().err.split(": ", 2)[-1]  # after "distorder: error: "
    grid = "[grid]\nstrategy = 'walk'\nlandmarks = ['t.csv']\nengine = 'polling'\ndelta = 50\n"
    code, out = study(tmp_path, "[study]\nname = 's'\n" + grid)
    assert code == 2 and not out.exists()
    err = one_line_error(capsys, "t.csv", "delta = 50 is more than 0.1 times", "delta = ")
    assert said.replace("--delta 50", "delta = 50").split(":")[0] in err
    grid = "[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\nengine = 'polling'\ndelta = 50\n"
    code, out = study(tmp_path, "[study]\nname = 'g'\n" + grid)
    assert code == 1  # a run failed: it is in its row
    row = pd.read_parquet(out).iloc[0]
    assert "delta = 50 is more than 0.1 times the landmarks' extent" in row.error
    assert row.correct is None or pd.isna(row.correct)


def test_a_fine_polling_step_is_checked_without_a_trial_run_at_it(tmp_path, capsys, monkeypatch):
    """A spec's options are tried on three landmarks before any run; a polling step fine
    for a generated set (``delta = 1e-9``) took that tiny trial, polled every 1e-9, forever:
    ``--dry-run`` hung. The step is checked as a value, the trial learns at the default step
    (a step the value check refuses is still one line); the run itself is its row's error."""
    tried: list[object] = []
    learn = spec.learn

    @functools.wraps(learn)  # (its signature names the axes)
    def trial(*args: object, **options: object) -> object:
        tried.append(options.get("delta"))
        return learn(*args, **options)

    monkeypatch.setattr(spec, "learn", trial)
    grid = "[grid]\nstrategy = 'walk'\nn = 10\nseeds = 1\nengine = 'polling'\ndelta = 1e-9\n"
    code, _ = study(tmp_path, "[study]\nname = 'f'\n" + grid, "--dry-run")
    assert code == 0 and tried == [None] and "1 run, 1 to do" in capsys.readouterr().out
    code, _ = study(tmp_path, "[study]\nname = 'f'\n" + grid.replace("1e-9", "-1.0"))
    assert code == 2
    one_line_error(capsys, "delta = -1.0", "must be positive and finite")


def test_a_folder_given_as_the_spec_is_one_line_saying_so(tmp_path, capsys):
    assert main(["study", str(tmp_path), "--out", str(tmp_path / "runs"), "--dry-run"]) == 2
    one_line_error(capsys, str(tmp_path), "is a directory, not a spec file")


def test_a_spec_saved_with_a_byte_order_mark_and_crlf_is_read(tmp_path, capsys):
    """Windows editors save UTF-8 with a byte-order mark and CRLF; tomllib took the mark for
    a statement ("Invalid statement (at line 1, column 1)"). Landmark files drop it too."""
    bom = "\ufeff" + TINY.replace("\n", "\r\n")
    code, out = study(tmp_path, bom, "--dry-run")
    assert code == 0, capsys.readouterr().err
    assert "tiny: 2 runs, 2 to do" in capsys.readouterr().out


def test_a_spec_that_is_not_utf8_is_one_line_saying_so(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_bytes(TINY.encode("utf-16"))
    assert main(["study", str(path), "--out", str(tmp_path / "runs"), "--dry-run"]) == 2
    one_line_error(capsys, str(path), "not UTF-8")


def test_results_go_to_a_folder_made_with_the_folders_above_it(tmp_path, capsys):
    """The README's ``--out runs/readme`` in a fresh checkout: ``runs`` is made too."""
    path = tmp_path / "s.toml"
    path.write_text(TINY)
    out = tmp_path / "runs" / "readme"
    assert main(["study", str(path), "--out", str(out), "--workers", "0", "--quiet"]) == 0
    assert any(out.glob("part-*.parquet"))


def test_results_into_a_file_are_refused_naming_the_option(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(TINY)
    argv = ["study", str(path), "--out", str(path), "--workers", "0", "--quiet"]
    assert main(argv) == 2
    one_line_error(capsys, f"--out {path}", "is a file", "folder")


def test_results_inside_another_studys_folder_are_refused(tmp_path, capsys):
    """A study written into a folder inside another's results added its rows to that
    dataset (pandas read both, twice the rows) and left the report refusing the folder."""
    code, out = study(tmp_path, TINY)
    assert code == 0
    before = sorted(p.name for p in out.iterdir())
    inner = out / "more"
    argv = ["study", str(tmp_path / "s.toml"), "--out", str(inner), "--workers", "0", "--quiet"]
    assert main(argv) == 2
    one_line_error(capsys, f"--out {inner}", f"inside the study results in {out}")
    assert sorted(p.name for p in out.iterdir()) == before


def test_a_report_and_a_plain_loop_need_no_dask(tmp_path, capsys, monkeypatch):
    """``report`` reads Parquet and draws: it refused to run without ``distributed``, as did
    ``--workers 0`` and ``--dry-run``, which run no Dask either. A study on Dask still says
    what to install, as the README installs it (from the checkout)."""
    import sys

    code, out = study(tmp_path, TINY)
    assert code == 0
    capsys.readouterr()
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed: ImportError
    assert main(["report", str(out), "--out", str(tmp_path / "r.html")]) == 0
    assert "wrote" in capsys.readouterr().out
    more = TINY.replace("n = [6, 7]", "n = [6, 7, 8]")
    assert study(tmp_path, more, "--dry-run")[0] == 0
    assert "1 to do" in capsys.readouterr().out
    assert study(tmp_path, more)[0] == 0
    capsys.readouterr()
    path = tmp_path / "s.toml"
    assert main(["study", str(path), "--out", str(tmp_path / "dask"), "--workers", "1"]) == 2
    one_line_error(capsys, "distributed is not installed", "pip install '.[study]'", "folder")


@pytest.mark.parametrize("argv", [["study", "{S}", "--out", ""], ["report", "{R}", "--out", ""]])
def test_an_empty_output_name_is_refused(tmp_path, capsys, argv):
    """``--out ''`` is Path("."): a study wrote its rows into the current folder."""
    code, out = study(tmp_path, TINY)
    assert code == 0
    capsys.readouterr()
    args = [a.format(S=tmp_path / "s.toml", R=out) for a in argv]
    assert main([*args, "--png", ""] if argv[0] == "report" else args) == 2
    one_line_error(capsys, "''", "the name is empty")


def test_an_empty_plots_folder_is_refused(tmp_path, capsys):
    code, out = study(tmp_path, TINY)
    capsys.readouterr()
    assert main(["report", str(out), "--out", str(tmp_path / "r.html"), "--png", ""]) == 2
    one_line_error(capsys, "--png ''", "the name is empty; name a folder")
