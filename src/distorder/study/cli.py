"""The ``distorder study`` and ``distorder report`` commands.

``distorder study SPEC --out DIR`` runs every run of the spec that ``DIR`` does not hold
yet (on an embedded LocalCluster, an existing Dask cluster with ``--scheduler``, SLURM
with ``--cluster slurm``, or in this process with ``--workers 0``) and prints how long it
took. ``distorder report DIR --out report.html`` draws what ``DIR`` holds. Dask, pyarrow
and pandas (``pip install 'distorder[study]'``) are imported only when a command runs.

Examples
--------
>>> import argparse
>>> p = argparse.ArgumentParser()
>>> add_study_commands(p.add_subparsers(dest="command"))
>>> args = p.parse_args(["study", "s.toml", "--out", "runs", "--workers", "0"])
>>> args.spec, args.out, args.workers, args.cluster
('s.toml', 'runs', 0, 'local')
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Any

from .spec import StudyError, load_spec

__all__ = ["add_study_commands", "cmd_report", "cmd_study"]


def add_study_commands(sub: Any) -> None:
    """Add ``study`` and ``report`` to the subcommands ``sub`` of the ``distorder`` parser."""
    sp = sub.add_parser("study", help="every run of a TOML grid, on Dask: one Parquet row each")
    sp.add_argument("spec", help="the study's TOML file (see studies/readme.toml)")
    sp.add_argument("--out", required=True, metavar="DIR", help="the Parquet dataset to fill")
    sp.add_argument(
        "--workers",
        type=int,
        default=None,
        help="local worker processes (default: one per core); 0: a plain loop in this process",
    )
    sp.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="send the runs to an existing Dask scheduler (default: none, a local cluster)",
    )
    sp.add_argument(
        "--cluster",
        choices=("local", "slurm"),
        default="local",
        help="an embedded LocalCluster, or SLURM jobs through dask-jobqueue (default: local)",
    )
    sp.add_argument(
        "--cores", type=int, default=4, help="slurm: worker processes per job (default: 4)"
    )
    sp.add_argument("--memory", default="8GB", help="slurm: memory per job (default: 8GB)")
    sp.add_argument(
        "--walltime", default="01:00:00", help="slurm: time per job, HH:MM:SS (default: 01:00:00)"
    )
    sp.add_argument("--jobs", type=int, default=1, help="slurm: jobs to submit (default: 1)")
    sp.add_argument("--queue", help="slurm: the partition (default: the site's)")
    sp.add_argument("--account", help="slurm: the account to charge (default: yours)")
    sp.add_argument("--batch-size", type=int, help="runs per task (default: by their cost)")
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
        "--png", metavar="FOLDER", help="also write each plot as a PNG there (default: none)"
    )
    rp.set_defaults(func=cmd_report)


def _check(args: argparse.Namespace) -> None:
    for name in ("workers", "batch_size", "cores", "jobs"):
        v = getattr(args, name)
        if v is not None and v < (0 if name == "workers" else 1):
            raise StudyError(f"--{name.replace('_', '-')} must be positive, got {v}")
    if args.scheduler and (args.workers is not None or args.cluster != "local"):
        raise StudyError("--scheduler names a running cluster: drop --workers and --cluster")
    if args.cluster == "slurm" and args.workers is not None:
        raise StudyError("--cluster slurm: the workers are --jobs x --cores, drop --workers")


def _require() -> None:
    try:
        import distributed  # noqa: F401
        import pandas  # noqa: F401
        import pyarrow  # noqa: F401
    except ImportError as e:
        raise StudyError(f"{e.name} is not installed: pip install 'distorder[study]'") from None


def cmd_study(args: argparse.Namespace) -> int:
    """Run the spec's missing runs into ``--out``; exit code 1 if any run has an error."""
    _check(args)
    spec = load_spec(args.spec)
    _require()
    from .runner import connect, execute, slurm_cluster
    from .store import Store

    with Store(args.out, spec.columns) as store:
        have = store.ids()
        todo = sum(r.run_id not in have for r in spec.runs)
        print(f"{spec.name}: {len(spec.runs)} runs, {todo} to do in {args.out}")
        cluster = None
        if args.cluster == "slurm":
            cluster = slurm_cluster(
                cores=args.cores,
                memory=args.memory,
                walltime=args.walltime,
                queue=args.queue,
                account=args.account,
            )
        try:
            if cluster is not None and args.dry_run:
                print(cluster.job_script(), end="")
            if args.dry_run or not todo:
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
                    where = f"on {workers} Dask worker" + ("s" if workers != 1 else "")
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


def _exit(directory: str, spec: Any) -> int:
    """1 if a run of the spec has an error row in ``directory`` (said on stderr), else 0."""
    import pandas as pd

    if not any(n.startswith("part-") for n in os.listdir(directory)):
        return 0
    df = pd.read_parquet(directory, columns=["run_id", "error"])
    ids = {r.run_id for r in spec.runs}
    bad = df[df["run_id"].isin(ids) & df["error"].notna()]
    if len(bad):
        print(f"{len(bad)} runs failed, first: {bad['error'].iloc[0]}", file=sys.stderr)
    return 1 if len(bad) else 0


def cmd_report(args: argparse.Namespace) -> int:
    """Write the HTML report of ``DIR`` (and the PNGs)."""
    _require()
    from .report import write_report

    n = write_report(args.directory, args.out, png=args.png)
    print(f"{n} runs from {args.directory}: wrote {args.out}")
    return 0
