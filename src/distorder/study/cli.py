"""The ``distorder study`` and ``distorder report`` commands.

``distorder study SPEC --out DIR`` runs every run of the spec that ``DIR`` does not hold
yet (on an embedded LocalCluster, an existing Dask cluster with ``--scheduler``, SLURM
with ``--cluster slurm``, or in this process with ``--workers 0``) and prints how long it
took. ``distorder report DIR --out report.html`` draws what ``DIR`` holds. Dask, pyarrow
and pandas (``pip install '.[study]'`` in the checkout) are imported only when a command runs;
a report, a dry run and a plain loop need no Dask.

Every option is checked before any work, one line naming the culprit, exit 2: the SLURM
options without ``--cluster slurm``, ``--memory`` without a unit or below
:data:`MIN_WORKER_MEMORY` a worker, ``--walltime`` not ``HH:MM:SS``, more ``--workers`` than
:data:`WORKERS_PER_CORE` a core, a ``--scheduler`` that is no ``tcp://HOST:PORT`` (one
that does not answer within :data:`~distorder.study.runner.SCHEDULER_TIMEOUT` seconds is
exit 2 too: the address names nothing, as a missing file would), a report that is no
``.html`` or ``.htm`` file, a ``--png`` folder that is a file or whose own folder is missing,
a study's ``--out`` that is a file or inside another study's results.

Examples
--------
>>> import argparse
>>> p = argparse.ArgumentParser()
>>> add_study_commands(p.add_subparsers(dest="command"))
>>> args = p.parse_args(["study", "s.toml", "--out", "runs", "--workers", "0"])
>>> args.spec, args.out, args.workers, args.cluster
('s.toml', 'runs', 0, 'local')
>>> _memory("16")
Traceback (most recent call last):
...
distorder.study.spec.StudyError: --memory 16: give a unit, as in 16GB
>>> _memory("16GB"), _memory("1.5 GiB")
(16000000000, 1610612736)
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import sys
import time
from pathlib import Path
from typing import Any

from .._signals import sigterm_raises
from .._words import many
from ..robot.strategies import STRATEGIES
from .runner import SCHEDULER_TIMEOUT
from .spec import StudyError, load_spec

__all__ = [
    "MIN_WORKER_MEMORY",
    "REPORTS",
    "SLURM_DEFAULTS",
    "WORKERS_PER_CORE",
    "add_study_commands",
    "cmd_report",
    "cmd_study",
    "integer",
]

#: The options that configure SLURM jobs (``--cluster slurm`` only), with their defaults.
SLURM_DEFAULTS: dict[str, Any] = {
    "cores": 4,
    "memory": "8GB",
    "walltime": "01:00:00",
    "jobs": 1,
    "queue": None,
    "account": None,
}
#: The least ``--memory`` per worker process: one takes about 94 MB before its first run
#: (measured, distorder imported) and Dask pauses a worker at 80% of its share.
MIN_WORKER_MEMORY = 256 * 2**20
#: At most this many local ``--workers`` per core: more processes only compete for the
#: cores (and each takes its ~94 MB).
WORKERS_PER_CORE = 4
#: What ``distorder report --out`` writes.
REPORTS = (".html", ".htm")
_UNITS = {"k": 10**3, "m": 10**6, "g": 10**9, "t": 10**12}


def integer(text: str) -> int:
    """An integer option (``--polls``, ``--workers``, ``random N``, ...): decimal digits,
    as a landmark file's numbers (Python's ``int`` takes ``1_0`` for 10).

    Examples
    --------
    >>> integer(" 12"), integer("-3")
    (12, -3)
    >>> integer("1_0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: invalid int value: '1_0'
    """
    if not re.fullmatch(r"[+-]?[0-9]+", text.strip()):
        raise argparse.ArgumentTypeError(f"invalid int value: {text!r}")
    return int(text)


def add_study_commands(sub: Any) -> None:
    """Add ``study`` and ``report`` to the subcommands ``sub`` of the ``distorder`` parser."""
    sp = sub.add_parser("study", help="every run of a TOML grid, on Dask: one Parquet row each")
    sp.add_argument("spec", help="the study's TOML file (see studies/readme.toml)")
    sp.add_argument("--out", required=True, metavar="DIR", help="the Parquet dataset to fill")
    sp.add_argument(
        "--workers",
        type=integer,
        default=None,
        help="local worker processes (default: one per core); 0: a plain loop in this process",
    )
    sp.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="send the runs to an existing Dask scheduler, tcp://HOST:PORT (default: none, a "
        f"local cluster); it must answer within {SCHEDULER_TIMEOUT} s",
    )
    sp.add_argument(
        "--cluster",
        choices=("local", "slurm"),
        default="local",
        help="an embedded LocalCluster, or SLURM jobs through dask-jobqueue (default: local)",
    )
    slurm = {
        "cores": (int, "worker processes per job"),
        "memory": (str, "memory per job, with a unit"),
        "walltime": (str, "time per job, HH:MM:SS"),
        "jobs": (int, "jobs to submit"),
        "queue": (str, "the partition"),
        "account": (str, "the account to charge"),
    }
    for name, (kind, words) in slurm.items():
        default = SLURM_DEFAULTS[name]
        shown = {"queue": "the site's", "account": "yours"}.get(name, default)
        sp.add_argument(f"--{name}", type=kind, help=f"slurm: {words} (default: {shown})")
    sp.add_argument("--batch-size", type=integer, help="runs per task (default: by their cost)")
    limits = [f"{s.name} above {s.force_above:,}" for s in STRATEGIES.values() if s.force_above]
    sp.add_argument(
        "--force",
        action="store_true",
        help="run a strategy on more landmarks than it allows "
        f"({', '.join(limits) or 'none limits them'})",
    )
    sp.add_argument(
        "--dry-run",
        action="store_true",
        help="count the runs to do (and print the SLURM job script); run nothing",
    )
    sp.add_argument("--quiet", action="store_true", help="no progress bar")
    sp.set_defaults(func=cmd_study)
    rp = sub.add_parser("report", help="plots and a table of a study's results, in one HTML file")
    rp.add_argument("directory", metavar="DIR", help="a folder written by distorder study")
    rp.add_argument("--out", required=True, metavar="REPORT.html", help="the HTML report to write")
    rp.add_argument(
        "--png",
        metavar="FOLDER",
        help="also write each plot as a PNG there; the folder is made if missing, in a folder "
        "that exists (default: none)",
    )
    # the command line checks --out as it checks every output (suffix, folder, writable),
    # and --png as an output folder (it, or the folder it is made in, exists and is writable)
    rp.set_defaults(func=cmd_report, outputs={"--out": REPORTS}, folders=("--png",))


def _memory(text: str) -> int:
    """``--memory``: a number and a unit (``16GB``, ``1.5 GiB``, ``500M``), in bytes, as
    Dask reads it."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d*)?|\.\d+)\s*([kmgt])?(i?)b?\s*", text, re.IGNORECASE)
    if m is None:
        raise StudyError(f"--memory {text}: expected a size such as 16GB or 1.5GiB")
    number, unit, binary = m.groups()
    if unit is None:
        raise StudyError(f"--memory {text}: give a unit, as in {number}GB")
    power = "kmgt".index(unit.lower()) + 1
    return int(float(number) * (1024**power if binary else _UNITS[unit.lower()]))


def _walltime(text: str) -> None:
    """``--walltime``: ``HH:MM:SS`` (hours may exceed 24), more than none."""
    m = re.fullmatch(r"(\d+):([0-5]\d):([0-5]\d)", text)
    if m is None:
        raise StudyError(
            f"--walltime {text}: expected HH:MM:SS (minutes and seconds 00 to 59), as in 02:30:00"
        )
    if not any(int(g) for g in m.groups()):
        raise StudyError(f"--walltime {text}: a job needs some time")


def _scheduler(address: str) -> None:
    """``--scheduler``: ``tcp://HOST:PORT`` (or ``HOST:PORT``), the address ``dask
    scheduler`` prints."""
    m = re.fullmatch(r"(?:(\w+)://)?(\[[0-9A-Fa-f:.]+\]|[^\s:/\[\]]+):(\d+)", address)
    if m is None:
        raise StudyError(
            f"--scheduler {address}: expected tcp://HOST:PORT (the address 'dask scheduler' prints)"
        )
    if m.group(1) not in (None, "tcp"):
        raise StudyError(f"--scheduler {address}: only tcp:// addresses are supported")
    if not 1 <= int(m.group(3)) <= 65535:
        raise StudyError(f"--scheduler {address}: port {m.group(3)} is not 1 to 65535")


def _check(args: argparse.Namespace) -> None:
    """Refuse what cannot run as asked (one line each), and fill in the SLURM defaults."""
    for name in ("workers", "batch_size", "cores", "jobs"):
        v = getattr(args, name)
        least = 0 if name == "workers" else 1
        if v is not None and v < least:
            need = "0 or more" if least == 0 else "at least 1"
            raise StudyError(f"--{name.replace('_', '-')} must be {need}, got {v}")
    if args.scheduler and (args.workers is not None or args.cluster != "local"):
        raise StudyError("--scheduler names a running cluster: drop --workers and --cluster")
    if args.cluster == "slurm" and args.workers is not None:
        raise StudyError("--cluster slurm: the workers are --jobs x --cores, drop --workers")
    given = [name for name in SLURM_DEFAULTS if getattr(args, name) is not None]
    if given and args.cluster != "slurm":
        raise StudyError(f"--{given[0]} applies to --cluster slurm only")
    for name, default in SLURM_DEFAULTS.items():
        if getattr(args, name) is None:
            setattr(args, name, default)
    if args.cluster == "slurm":
        share = _memory(args.memory) / args.cores
        if share < MIN_WORKER_MEMORY:
            raise StudyError(
                f"--memory {args.memory} is {share / 2**20:.3g} MiB for each of --cores "
                f"{args.cores} workers: give at least {MIN_WORKER_MEMORY // 2**20} MiB each"
            )
        _walltime(args.walltime)
        if shutil.which("sbatch") is None and not args.dry_run:  # dask-jobqueue's submitter
            raise StudyError(
                "--cluster slurm submits jobs with sbatch, which is not on this machine's "
                "PATH: run on a SLURM login node, or use --cluster local"
            )
    most = WORKERS_PER_CORE * (os.cpu_count() or 1)
    if args.workers is not None and args.workers > most:
        raise StudyError(
            f"--workers {args.workers}: at most {most} ({WORKERS_PER_CORE} per core on this "
            f"machine's {os.cpu_count() or 1}); more processes only compete for the cores"
        )
    if args.scheduler:
        _scheduler(args.scheduler)
    _check_out(args.out)


def _check_out(out: str) -> None:
    """Refuse a results folder ``--out`` that is empty, a file, or inside another study's
    results (pandas would read its rows as that study's). The folders it needs are made
    (the README's ``--out runs/readme`` in a fresh checkout, where ``runs`` is not yet)."""
    if not out.strip():  # Path("") is ".": the results would go to the current folder
        raise StudyError(f"--out {out!r}: the name is empty; name a folder for the results")
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise StudyError(f"--out {out}: is a file; name a folder for the results")
    for above in folder.resolve().parents:
        if any(above.glob("part-*.parquet")):
            raise StudyError(
                f"--out {out}: is inside the study results in {above}; name a folder beside it"
            )


class Terminated(KeyboardInterrupt):
    """SIGTERM (``kill``, ``timeout``, a batch system's end of the job) during a study: it
    stops as at Ctrl-C, its cluster closed; the runs committed stay (exit 143)."""


#: How to get the study's packages, as the README's set-up installs them.
STUDY_HINT = (
    "pip install '.[study]' in distorder's folder (or 'distorder[study]' from a package index)"
)


def _require(dask: bool = True) -> None:
    """Refuse in one line a command whose packages are missing: pandas and pyarrow always,
    Dask's ``distributed`` only for ``dask`` (not for a report, a dry run or a plain loop)."""
    try:
        import pandas  # noqa: F401
        import pyarrow  # noqa: F401

        if dask:
            import distributed  # noqa: F401
    except ImportError as e:
        raise StudyError(f"{e.name} is not installed: {STUDY_HINT}") from None


def cmd_study(args: argparse.Namespace) -> int:
    """Run the spec's missing runs into ``--out``; exit code 1 if any run has an error."""
    _check(args)
    spec = load_spec(args.spec, force=args.force)
    _require(dask=not args.dry_run and args.workers != 0)
    from .runner import connect, execute
    from .store import Store

    if args.dry_run:  # counts what is done, writes nothing (no store, no lock)
        from .store import committed_ids, schema

        folder = Path(args.out)
        done = committed_ids(folder, schema(spec.columns))
        todo = sum(r.run_id not in done for r in spec.runs)
        where = args.out if folder.exists() else f"{args.out} (not created: --dry-run)"
        print(f"{spec.name}: {many(len(spec.runs), 'run')}, {todo:,} to do in {where}")
        if args.cluster == "slurm":
            print(_job_script(args), end="")
        return _exit(args.out, spec) if folder.exists() else 0
    with (
        sigterm_raises(Terminated),
        Store(args.out, spec.columns, name=spec.name, description=spec.description) as store,
    ):
        have = store.ids()
        todo = sum(r.run_id not in have for r in spec.runs)
        print(f"{spec.name}: {many(len(spec.runs), 'run')}, {todo:,} to do in {args.out}")
        cluster = _slurm(args) if args.cluster == "slurm" else None
        try:
            if not todo:
                return _exit(args.out, spec)
            t0 = time.perf_counter()
            if args.workers == 0:
                out = execute(spec.runs, store, batch_size=args.batch_size, quiet=args.quiet)
                where, start = "in this process", 0.0
            else:
                with connect(
                    workers=args.workers,
                    scheduler=args.scheduler,
                    slurm=cluster,
                    jobs=args.jobs,
                    cores=args.cores,
                ) as (client, workers):
                    start = time.perf_counter() - t0
                    where = f"on {many(workers, 'Dask worker')}"
                    out = execute(
                        spec.runs,
                        store,
                        client=client,
                        workers=workers,
                        batch_size=args.batch_size,
                        quiet=args.quiet,
                    )
        finally:
            if cluster is not None:
                cluster.close()
        print("\n".join(out.report(where, start)))
    return _exit(args.out, spec)


def _slurm(args: argparse.Namespace) -> Any:
    """The dask-jobqueue SLURMCluster the options describe (no job is submitted yet)."""
    from .runner import slurm_cluster

    return slurm_cluster(
        cores=args.cores,
        memory=args.memory,
        walltime=args.walltime,
        queue=args.queue,
        account=args.account,
    )


def _job_script(args: argparse.Namespace) -> str:
    """The SLURM job script of ``--cluster slurm`` (for ``--dry-run``)."""
    cluster = _slurm(args)
    try:
        return str(cluster.job_script())
    finally:
        cluster.close()


def _exit(directory: str, spec: Any) -> int:
    """1 if a run of the spec has an error row in ``directory`` (said on stderr), else 0."""
    from .store import read_results

    df = read_results(directory, ["error"]).to_pandas()
    if df.empty:
        return 0
    ids = {r.run_id for r in spec.runs}
    bad = df[df["run_id"].isin(ids) & df["error"].notna()]
    if len(bad):
        print(f"{many(len(bad), 'run')} failed, first: {bad['error'].iloc[0]}", file=sys.stderr)
    return 1 if len(bad) else 0


def cmd_report(args: argparse.Namespace) -> int:
    """Write the HTML report of ``DIR`` (and the PNGs); say why a plot is absent."""
    _require(dask=False)
    from .report import write_report

    written = write_report(args.directory, args.out, png=args.png)
    for note in written.notes:
        print(f"distorder: {note}", file=sys.stderr)
    print(f"{many(written.runs, 'run')} from {args.directory}: wrote {args.out}")
    return 0
