"""Running a study: every run on a Dask cluster, in batches, each committed as it finishes.

The cluster is an embedded ``dask.distributed.LocalCluster`` (one single-threaded worker
process per core) unless the caller passes a client of another one (``--scheduler``) or a
SLURM cluster from ``dask-jobqueue`` (:func:`slurm_cluster`). Runs are grouped into batches
(:func:`batches`; by an estimate of their cost, the most expensive first, the batches
shrinking from five seconds of work to a fifth of one as the study nears its end) so that
the scheduler handles tens of tasks, not thousands, and no worker idles long at the end. A run that
raises is a row with its error and traceback; a worker that dies (killed, out of memory)
costs its batch a retry, run by run, and the run that kills it gets an error row. The
cluster started here runs without Dask's statistical profiler and with its monitors
ticking once a second (:data:`WORKER_CONFIG`; the SLURM job script exports the same); a
cluster of one's own does best with those settings too.

Examples
--------
>>> from distorder.study.spec import parse_spec
>>> spec = parse_spec('[grid]\\nstrategy = "walk"\\nn = [10, 12]\\nseeds = [1, 2]')
>>> rows = run_batch(list(spec.runs))
>>> [(r["n"], r["seed"], r["triangles"], r["correct"]) for r in rows]
[(10, 1, 11, True), (10, 2, 13, True), (12, 1, 13, True), (12, 2, 16, True)]
>>> [len(b) for b in batches(list(spec.runs), workers=2, size=3)]
[3, 1]
>>> out = Outcome(done=4, skipped=0, errors=0, seconds=2.0, workers=2, times=(1.0,) * 4)
>>> out.ratio, out.efficiency, out.best
(0.5, 1.0, 2.0)
"""

from __future__ import annotations

import math
import os
import resource
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .._words import many
from ..learning import learn
from ..progress import progress
from ..world.verify import path_lower_bound, true_triangles
from .spec import RESULT_COLUMNS, Run, StudyError, step_refusal

if TYPE_CHECKING:  # a worker needs no pyarrow: only this process commits
    from .store import Store

__all__ = [
    "SCHEDULER_TIMEOUT",
    "WORKER_CONFIG",
    "Outcome",
    "batches",
    "connect",
    "cost",
    "execute",
    "local_cluster",
    "run_batch",
    "run_one",
    "slurm_cluster",
]

#: Dask settings for the cluster a study starts: no statistical profiler, whose thread
#: samples the stack every 10 ms and takes the GIL from the runs (pure Python), and the
#: event loops' tick (default every 20 ms), system monitor (500 ms) and memory monitor
#: (100 ms) once a second: an idle 2-worker cluster took 6% of a core, now 1.5%.
WORKER_CONFIG: dict[str, Any] = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
}
#: How long to wait for a running scheduler (``--scheduler``) to answer, in seconds: it
#: answers in milliseconds if it is there; Dask's own default is 30 s.
SCHEDULER_TIMEOUT = 10
SECONDS_PER_COST = 3e-4  # a rough calibration of :func:`cost` (walk, n = 20: ~0.04 s)
POLLING_COST = 20.0  # the polling engine (a noisy sensor's) against the exact one, n = 20
TARGET_RATIO = 0.6  # issue 16: 2 workers take at most 0.6 of one process's time
TARGET_EFFICIENCY = 0.8  # issue 16: runs/s per worker at least 80% of a plain loop's


def cost(run: Run) -> float:
    """A rough estimate of a run's work: ``C(n, 3)`` navigations for the paper's strategy
    (Algorithm 7), ``n`` for walk (about 2.4 ms a landmark, measured for n = 20 to 1,000),
    :data:`POLLING_COST` times as much on the polling engine.

    Examples
    --------
    >>> from distorder.study.spec import parse_spec
    >>> a, b = parse_spec('[grid]\\nstrategy = ["walk", "paper"]\\nn = 50\\nseeds = 1').runs
    >>> cost(a) < cost(b)
    True
    """
    n = int(run.params["n"])
    work = 1.5 * math.comb(n, 3) if run.params["strategy"] == "paper" else 8.0 * n
    return work * (POLLING_COST if run.params.get("engine") == "polling" else 1.0)


def batches(
    runs: Sequence[Run], workers: int, *, size: int | None = None, per_worker: int = 4
) -> list[list[Run]]:
    """The runs in batches, the most expensive first: ``size`` runs each if given, else
    (guided self-scheduling) each batch about ``left / (workers * per_worker)`` of the
    estimated cost still left, between a fifth of a second and five seconds of work (a
    long run is a batch of its own), so that the last batches are short."""
    order = sorted(runs, key=cost, reverse=True)
    if size is not None:
        return [order[i : i + size] for i in range(0, len(order), size)]
    lo, hi = 0.2 / SECONDS_PER_COST, 5.0 / SECONDS_PER_COST
    left = sum(cost(r) for r in order)
    share = max(1, workers) * per_worker
    out: list[list[Run]] = []
    current: list[Run] = []
    spent = 0.0
    for r in order:
        current.append(r)
        spent += cost(r)
        if spent >= min(max(left / share, lo), hi):
            out.append(current)
            left -= spent
            current, spent = [], 0.0
    if current:
        out.append(current)
    return out


def _reset_peak() -> int:
    """Reset the process's peak resident set size to the present one (Linux) and return
    the peak as it is now, in bytes."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        pass  # elsewhere the peak is the process's own since it started
    return _peak()


def _peak() -> int:
    """The process's peak resident set size, in bytes (since the last reset on Linux)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(peak) * (1 if sys.platform == "darwin" else 1024)


def run_one(run: Run) -> dict[str, Any]:
    """One run as one row: its parameters and what it measured, or its error.

    ``path_bound`` is :func:`~distorder.world.verify.path_lower_bound` over the true
    Delaunay triangles (the learned ones when they are right); ``f1``, ``precision`` and
    ``recall`` score the learned Delaunay edges against the true ones
    (:mod:`distorder.world.scores`; all 1 for a correct run); ``wall_time`` is the
    strategy's own, ``cpu_time`` the CPU seconds of the whole row (landmarks, learning,
    verification, bound) in its thread, what it costs in a plain loop; ``peak_memory`` is
    by how much the run raised the worker's resident set at its peak, in bytes.
    """
    row = _blank(run)
    base = _reset_peak()
    t0, c0 = time.perf_counter(), time.thread_time()
    try:
        L = run.landmarks()
        # a generated set's extent is known only now (a read set's step was checked)
        why = None if run.landmark_set is not None else step_refusal(L, run.params)
        if why is not None:
            raise ValueError(why)
        t1 = time.perf_counter()
        res = learn(L, run.params["strategy"], **run.options())
        took = time.perf_counter() - t1
        correct = bool(res.verification.matches_qhull)
        bound = path_lower_bound(L, res.triangles if correct else true_triangles(L))
    except Exception as e:  # the study goes on: a failed run is a row with its error
        row.update(error=f"{type(e).__name__}: {e}", traceback=traceback.format_exc())
        row.update(wall_time=time.perf_counter() - t0, peak_memory=_peak() - base)
        row.update(cpu_time=time.thread_time() - c0)
        return row
    c = res.counters
    tri = len(res.triangles)
    edges = res.extra["scores"]["edges"]
    row.update(
        triangles=tri,
        navigations=c["navigations"],
        per_triangle=c["navigations"] / tri if tri else None,
        primitives=c["primitives"],
        sensor_events=c["sensor_events"],
        slides=c["slides"],
        glances=c.get("glances", 0),
        path_length=res.path_length,
        path_bound=bound,
        correct=correct,
        f1=edges["f1"],
        precision=edges["precision"],
        recall=edges["recall"],
        wall_time=res.wall_time or took,  # a noisy run's result has no time of its own
        cpu_time=time.thread_time() - c0,
        peak_memory=_peak() - base,
    )
    return row


def run_batch(runs: Sequence[Run]) -> list[dict[str, Any]]:
    """The rows of a batch of runs, in order."""
    return [run_one(r) for r in runs]


def _task(runs: Sequence[Run]) -> tuple[list[dict[str, Any]], float]:
    """The task a worker is given: the rows of a batch and the seconds they took there."""
    t0 = time.perf_counter()
    rows = run_batch(runs)
    return rows, time.perf_counter() - t0


def _blank(run: Run) -> dict[str, Any]:
    """A row with the run's parameters and nothing measured."""
    return {"run_id": run.run_id, **run.params, **dict.fromkeys(RESULT_COLUMNS)}


def _lost(run: Run, error: BaseException) -> dict[str, Any]:
    """The row of a run whose worker died under it."""
    return {**_blank(run), "error": f"{type(error).__name__}: {error}"}


@dataclass(frozen=True)
class Outcome:
    """What :func:`execute` did: runs done now, runs found done, errors, seconds, on how
    many workers (0: a plain loop in this process), each run's CPU seconds
    (``cpu_time``), the seconds the workers spent on their batches, the load average at
    the start and at the end, and this process's CPU seconds (on a cluster: its
    scheduler, client, nannies and commits)."""

    done: int
    skipped: int
    errors: int
    seconds: float
    workers: int = 0
    times: tuple[float, ...] = ()
    busy: float = 0.0
    load: tuple[float, float] = (math.nan, math.nan)
    own: float = 0.0

    @property
    def rate(self) -> float:
        """Runs per second."""
        return self.done / self.seconds if self.seconds > 0 else math.inf

    @property
    def cpu(self) -> float:
        """The runs' CPU seconds: what one process takes for them in a plain loop."""
        return sum(self.times)

    @property
    def ratio(self) -> float:
        """The time taken over one process's (:attr:`cpu`): ``1 / workers`` at best."""
        return self.seconds / self.cpu if self.cpu > 0 else math.nan

    @property
    def efficiency(self) -> float:
        """Runs per second per worker over a plain loop's (``1 / (ratio * workers)``)."""
        return 1 / (self.ratio * max(1, self.workers)) if self.ratio > 0 else math.nan

    @property
    def best(self) -> float:
        """A lower bound on the seconds any schedule of these runs on the workers takes:
        their total over the workers, the longest run, and (more runs than workers) the
        ``W``-th and ``W+1``-th longest together, which some worker runs both of."""
        t = sorted(self.times, reverse=True)
        w = max(1, self.workers)
        pair = t[w - 1] + t[w] if len(t) > w else 0.0
        return max(sum(t) / w, t[0] if t else 0.0, pair)

    def report(self, where: str, start: float) -> list[str]:
        """What a user needs to judge the run's speed, one line each: how long, runs per
        second (per worker), against one process's plain loop, the targets of issue 16
        (two workers), the best any schedule could do and the machine's load."""
        w = max(1, self.workers)
        lines = [
            f"{many(self.done, 'run')} in {self.seconds:.1f} s {where}: {self.rate:.2f} runs/s"
            + (f", {self.rate / w:.2f} per worker" if self.workers else "")
            + (f" ({start:.1f} s to start the cluster before)" if self.workers else "")
            + f", {many(self.errors, 'error')}"
        ]
        if self.cpu > 0:
            loop = self.done / self.cpu
            lines.append(
                f"one process's plain loop: {self.cpu:.1f} s ({loop:.2f} runs/s; the runs' "
                "CPU time in their threads)"
            )
        if not self.workers and self.own > 0:
            lines.append(
                f"this process took {self.own:.1f} s of CPU, {self.own - self.cpu:.1f} s of it "
                "outside the runs (commits, progress)"
            )
        if self.workers and self.cpu > 0:
            met = {True: "met", False: "NOT met"}
            lines.append(
                f"{self.ratio:.2f} of one process's time (ideal {1 / w:.2f}; "
                f"target <= {TARGET_RATIO} on 2 workers: "
                f"{met[self.ratio <= TARGET_RATIO] if w == 2 else 'not 2 workers'}); per "
                f"worker {self.efficiency:.0%} of a plain loop's runs/s (target >= "
                f"{TARGET_EFFICIENCY:.0%}: {met[self.efficiency >= TARGET_EFFICIENCY]})"
            )
            lines.append(
                f"no schedule of these runs on {w} worker{'s' if w != 1 else ''} takes less "
                f"than {self.best:.1f} s ({self.best / self.cpu:.2f} of one process's time)"
            )
            lines.append(
                f"the workers were busy {self.busy / (w * self.seconds):.0%} of the time "
                f"(the rest: starting, waiting for the scheduler, idle at the end); their "
                f"runs had a core {self.cpu / self.busy:.0%} of their time (the rest: "
                f"other processes, and this one, which took {self.own:.1f} s of CPU for its "
                "scheduler, client and commits)"
            )
        cores = os.cpu_count() or 1
        lines.append(
            f"load average {self.load[0]:.2f} at the start, {self.load[1]:.2f} at the end, on "
            f"{cores} cores (other processes' load slows all of the above)"
        )
        return lines


def _load() -> float:
    """The one-minute load average (``nan`` where there is none)."""
    try:
        return os.getloadavg()[0]
    except OSError:
        return math.nan


def execute(
    runs: Sequence[Run],
    store: Store,
    *,
    client: Any = None,
    workers: int = 1,
    batch_size: int | None = None,
    quiet: bool = False,
) -> Outcome:
    """Run every run whose id is not in ``store`` yet, on the Dask ``client`` (or in this
    process, a plain loop, when it is ``None``), committing each batch as it finishes,
    with a progress bar and its ETA on a terminal."""
    have = store.ids()
    todo = [r for r in runs if r.run_id not in have]
    bar = progress(len(todo), "runs", quiet=quiet)
    errors = 0
    times: list[float] = []
    busy = 0.0
    load = _load()
    t0, c0 = time.perf_counter(), time.process_time()

    def commit(rows: list[dict[str, Any]], seconds: float) -> None:
        nonlocal errors, busy
        busy += seconds
        store.commit(rows)
        errors += sum(r["error"] is not None for r in rows)
        times.extend(r["cpu_time"] for r in rows if r["cpu_time"] is not None)
        bar.update(len(rows))

    try:
        work = batches(todo, workers, size=batch_size)
        if client is None:
            for b in work:
                commit(*_task(b))
        else:
            _on_cluster(client, work, commit)
    finally:
        bar.close()
    seconds = time.perf_counter() - t0
    w = 0 if client is None else workers
    done = len(todo)
    load2, own = (load, _load()), time.process_time() - c0
    return Outcome(done, len(runs) - done, errors, seconds, w, tuple(times), busy, load2, own)


def _on_cluster(
    client: Any, work: list[list[Run]], commit: Callable[[list[dict[str, Any]], float], None]
) -> None:
    """Submit the batches, most expensive first, and commit each as it completes; a batch
    whose worker died is tried again run by run."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    pending = {client.submit(_task, b, pure=False): b for b in work}
    done = as_completed(list(pending))  # type: ignore[no-untyped-call]
    for fut in done:
        batch = pending.pop(fut)
        try:
            rows, seconds = fut.result()
        except KilledWorker as e:
            if len(batch) == 1:
                rows, seconds = [_lost(batch[0], e)], 0.0
            else:
                for r in batch:
                    again = client.submit(_task, [r], pure=False)
                    pending[again] = [r]
                    done.add(again)  # type: ignore[no-untyped-call]
                continue
        finally:
            fut.release()
        commit(rows, seconds)


@contextmanager
def connect(
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    slurm: Any = None,
    jobs: int = 1,
    cores: int = 1,
) -> Iterator[tuple[Any, int]]:
    """A Dask client and the number of workers to plan batches for: of the running cluster
    at ``scheduler``, of the SLURM cluster ``slurm`` scaled to ``jobs`` jobs of ``cores``
    workers, or of an embedded LocalCluster of ``workers`` processes (default: one per
    core). Closes what it started. A scheduler that does not answer within
    :data:`SCHEDULER_TIMEOUT` seconds is a :class:`StudyError` naming it."""
    from distributed import Client

    cluster = None
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT)  # type: ignore[no-untyped-call]
        except OSError:  # distributed's timeout: nothing answered there
            raise StudyError(
                f"--scheduler {scheduler}: no Dask scheduler answered within "
                f"{SCHEDULER_TIMEOUT} s; is it running, at that host and port?"
            ) from None
        count = len(client.scheduler_info()["workers"])
    elif slurm is not None:
        slurm.scale(jobs=jobs)
        client = Client(slurm)  # type: ignore[no-untyped-call]
        count = jobs * cores  # the workers come as the jobs start
    else:
        cluster = local_cluster(workers or os.cpu_count() or 1)
        client = Client(cluster)  # type: ignore[no-untyped-call]
        count = len(client.scheduler_info()["workers"])
    try:
        yield client, max(1, count)
    finally:
        client.close()  # type: ignore[no-untyped-call]
        if cluster is not None:
            cluster.close()


def local_cluster(workers: int) -> Any:
    """An embedded LocalCluster: ``workers`` single-threaded worker processes."""
    import logging

    import dask
    from distributed import LocalCluster

    with dask.config.set(WORKER_CONFIG):  # the nannies hand it to their workers
        return LocalCluster(  # type: ignore[no-untyped-call]
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            scheduler_kwargs={"dashboard_address": ":0"},  # its health page on any free port
            silence_logs=logging.ERROR,
        )


def _prologue() -> list[str]:
    """The job script's lines that give the workers :data:`WORKER_CONFIG` and this
    process's ``PYTHONPATH``."""
    lines = [
        "export DASK_" + k.upper().replace(".", "__").replace("-", "_") + f"={v}"
        for k, v in WORKER_CONFIG.items()
    ]
    paths = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    if paths:
        lines.append("export PYTHONPATH=" + os.pathsep.join(os.path.abspath(p) for p in paths))
    return lines


def slurm_cluster(
    *,
    cores: int,
    memory: str,
    walltime: str,
    queue: str | None = None,
    account: str | None = None,
    extra: Sequence[str] = (),
) -> Any:
    """A ``dask_jobqueue.SLURMCluster`` whose jobs each run ``cores`` single-threaded worker
    processes with ``memory`` between them for ``walltime`` (``HH:MM:SS``); ``extra`` lines
    go into the job script as ``#SBATCH`` directives. Scale it with ``.scale(jobs=J)``; its
    ``job_script()`` shows what ``sbatch`` is given."""
    from dask_jobqueue.slurm import SLURMCluster

    return SLURMCluster(
        cores=cores,
        processes=cores,
        memory=memory,
        walltime=walltime,
        queue=queue,
        account=account,
        job_extra_directives=list(extra),
        python=sys.executable,
        scheduler_options={"dashboard_address": ":0"},  # any free port
        job_script_prologue=_prologue(),
    )
