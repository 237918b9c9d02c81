"""Engine throughput: sensor events per second for k tracked landmarks, Algorithm 5
navigations per second, the paper's Algorithm 7 at n = 20, 50, 100 (uniform, seed 1), and
the exact engine against the polling engine on the same work. Prints numbers and the
targets of issue 11; asserts nothing. Times are CPU times of this process
(``time.process_time``), so other jobs on the machine disturb them less; the load average
is printed at the start and the end, to say how loaded the machine was.

Exact against polling: a strategy learns small uniform sets (seeds 1-3) on both engines.
The polling step ``delta`` doubles from 1 while polling still learns the exact
triangulation of every seed, or halves from 1 until it does (a seed that fails ends that
step's trial); the ratio is the polling engine's time over the exact engine's on all seeds
at the largest such ``delta``. The default work is the walk on 20 and on 50 landmarks and
Algorithm 7 on 10 and 20: the ratio depends on how fine a step the sets need (on the
walk's three sets of 20 a coarse one does; on those of 50 polling needs a step 32 times
finer, and each poll sorts more landmarks), so one size alone would say little (about 6
minutes of CPU for walk n = 50, 4 for paper n = 20).

Accuracy of the polling engine (``--accuracy``, off by default: about 150 s of CPU for
walk:20:40): a strategy learns ``generate(n, seed=s)`` for seeds 1 to ``k`` on the polling
engine at its default step with the ideal sensor; it prints how many sets it got wrong (or
could not finish) and the sensor events it took. The stops' refinement
(:class:`~distorder.world.engine.polling.PollingEngine`) is what it measures.

    python benchmarks/bench_engine.py [--seconds 3] [--paper 20,50,100]
        [--polling walk:20,walk:50,paper:10,paper:20] [--accuracy walk:20:40,paper:8:20]
"""

from __future__ import annotations

import argparse
import itertools
import os
import random
import time
from typing import NamedTuple

from distorder.robot import MotionError
from distorder.robot.strategies import learn
from distorder.robot.strategies.paper import circumcenter
from distorder.world import World
from distorder.world.landmarks import generate
from distorder.world.verify import true_triangles

clock = time.process_time


def events_per_second(k: int, seconds: float) -> tuple[float, int]:
    L = generate(max(k, 3), seed=3)
    world = World(L, check=False)
    track = list(L.labels[:k])
    robot = world.robot(keep_trajectory=False)
    rng = random.Random(1)
    here = None
    t0 = clock()
    while clock() - t0 < seconds:
        # a real move each time: never TOWARD the landmark the robot stands on
        here = rng.choice([lab for lab in track if lab != here])
        robot.toward(here, track=track)
    dt = clock() - t0
    return robot.counters.sensor_events / dt, robot.counters.sensor_events


def navigations_per_second(n: int, seconds: float) -> tuple[float, float]:
    L = generate(n, seed=5)
    world = World(L, check=False)
    robot = world.robot(keep_trajectory=False)
    triples = list(itertools.combinations(L.labels, 3))
    t0 = clock()
    i = 0
    while clock() - t0 < seconds:
        circumcenter(robot, *triples[i % len(triples)])
        i += 1
    dt = clock() - t0
    return i / dt, robot.counters.sensor_events / dt


def paper(n: int) -> tuple[float, dict[str, int]]:
    """Algorithm 7 on ``generate(n, seed=1)``: CPU seconds and the counters."""
    robot = World(generate(n, seed=1)).robot(keep_trajectory=False)
    t0 = clock()
    res = learn(robot, "paper")
    return clock() - t0, res.counters


class Learned(NamedTuple):
    """One run of :func:`_learned`: its CPU seconds, whether it learned the truth, whether
    it stopped with an error (the polling engine could not finish it), its sensor events."""

    seconds: float
    ok: bool
    failed: bool
    events: int


def _learned(world: World, strategy: str, truth: object, **engine: object) -> Learned:
    """``strategy`` on a fresh robot of ``world``, checked against ``truth`` (a run the
    polling engine cannot finish has not learned it)."""
    robot = world.robot(keep_trajectory=False, **engine)  # type: ignore[arg-type]
    t0 = clock()
    try:
        ok, failed = learn(robot, strategy).triangles == truth, False
    except MotionError:
        ok, failed = False, True
    return Learned(clock() - t0, ok, failed, robot.counters.sensor_events)


class PollingTrial(NamedTuple):
    """The search of :func:`polling_against_exact`: the largest correct ``delta`` (None if
    none), the CPU seconds of both engines there, and the seeds polling got wrong at twice
    that ``delta`` (the first step that fails; empty if the search stopped at 64)."""

    delta: float | None
    exact: float
    polling: float
    wrong_coarser: tuple[int, ...]


def polling_against_exact(
    strategy: str, n: int, seeds: tuple[int, ...] = (1, 2, 3), start: float = 1.0
) -> PollingTrial:
    """The largest ``delta = start * 2**i`` (from 1/1024 to 64) at which the polling engine
    learns the exact triangulation of every seed, and the CPU seconds of both engines on
    all seeds there (the exact engine's: the best of three). From ``start`` the step
    doubles while polling is still right (a coarser step is faster), else it halves until
    polling is right."""
    worlds = [World(generate(n, seed=s), check=False) for s in seeds]
    truths = [true_triangles(w.landmarks) for w in worlds]
    exact = 0.0
    for w, truth in zip(worlds, truths, strict=True):
        runs = [_learned(w, strategy, truth) for _ in range(3)]
        assert all(r.ok for r in runs), f"the exact engine got {strategy} n={n} wrong"
        exact += min(r.seconds for r in runs)

    def polling(delta: float) -> tuple[float, tuple[int, ...]]:
        """CPU seconds of polling on every seed at ``delta``, and the seeds it got wrong."""
        total, wrong = 0.0, []
        for seed, w, truth in zip(seeds, worlds, truths, strict=True):
            run = _learned(w, strategy, truth, engine="polling", delta=delta)
            total += run.seconds
            wrong += [] if run.ok else [seed]
        return total, tuple(wrong)

    delta = start
    secs, wrong = polling(delta)
    if not wrong:
        while delta < 64:
            coarser, wrong = polling(2 * delta)
            if wrong:
                break
            delta, secs = 2 * delta, coarser
        return PollingTrial(delta, exact, secs, wrong)
    while delta > 2.0**-10:
        coarser_wrong = wrong
        delta /= 2
        secs, wrong = polling(delta)
        if not wrong:
            return PollingTrial(delta, exact, secs, coarser_wrong)
    return PollingTrial(None, exact, 0.0, wrong)


def polling_accuracy(strategy: str, n: int, k: int) -> tuple[int, int, int, float]:
    """``strategy`` on the polling engine at its default step, ideal sensor, on
    ``generate(n, seed=s)`` for s = 1..k: the sets learned wrong, the runs that stopped
    with an error, the sensor events of all runs and their CPU seconds."""
    wrong = failed = events = 0
    t0 = clock()
    for seed in range(1, k + 1):
        world = World(generate(n, seed=seed), check=False)
        run = _learned(world, strategy, true_triangles(world.landmarks), engine="polling")
        wrong += not run.ok and not run.failed
        failed += run.failed
        events += run.events
    return wrong, failed, events, clock() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--paper", default="20,50,100", help="sizes for Algorithm 7 ('' for none)")
    ap.add_argument(
        "--polling",
        default="walk:20,walk:50,paper:10,paper:20",
        help="strategy:n pairs for exact against polling ('' for none)",
    )
    ap.add_argument(
        "--accuracy",
        default="",
        help="strategy:n:k triples: polling at its default step on seeds 1..k (e.g. walk:20:40)",
    )
    args = ap.parse_args()
    print(f"load average {_load()}")
    print("exact engine, TOWARD from tracked landmark to another, chosen at random (uniform set)")
    print(f"{'k':>6} {'events/s':>12} {'events':>10}")
    for k in (3, 10, 100, 1000):
        rate, total = events_per_second(k, args.seconds)
        target = "   (target: at least 100,000)" if k == 3 else ""
        print(f"{k:>6} {rate:>12,.0f} {total:>10,}{target}")
    nav, ev = navigations_per_second(30, args.seconds)
    print(
        f"Algorithm 5 (n = 30, all triples in turn): {nav:,.0f} navigations/s, {ev:,.0f} events/s"
    )
    for n in (int(v) for v in args.paper.split(",") if v):
        secs, c = paper(n)
        target = "   (target at n = 100: at most 10 s)" if n == 100 else ""
        print(
            f"paper (Algorithm 7) n = {n}: {secs:.2f} s, {c['navigations']:,} navigations "
            f"({c['navigations'] / secs:,.0f}/s), {c['primitives']:,} primitives, "
            f"{c['sensor_events']:,} sensor events{target}"
        )
    for work in (w for w in args.polling.split(",") if w):
        strategy, n_text = work.split(":")
        trial = polling_against_exact(strategy, int(n_text))
        delta, exact, polling = trial.delta, trial.exact, trial.polling
        head = f"exact against polling, {strategy} n = {n_text} (seeds 1-3):"
        if delta is None:
            print(f"{head} polling wrong at every delta down to 1/1024 (exact: {exact:.3f} s)")
            continue
        ratio = polling / exact
        coarser = (
            f"at {2 * delta:g} wrong on seeds {', '.join(map(str, trial.wrong_coarser))}"
            if trial.wrong_coarser
            else "the search stops there"
        )
        print(
            f"{head} largest correct delta = {delta:g} of those tried ({coarser}); exact "
            f"{exact:.3f} s, polling {polling:.2f} s: {ratio:,.0f} times "
            f"faster   (target: at least 100 times: {'met' if ratio >= 100 else 'NOT met'})"
        )

    for work in (w for w in args.accuracy.split(",") if w):
        strategy, n_text, k_text = work.split(":")
        wrong, failed, events, secs = polling_accuracy(strategy, int(n_text), int(k_text))
        print(
            f"polling at its default step, ideal sensor, {strategy} n = {n_text}, seeds "
            f"1-{k_text}: wrong on {wrong}, stopped by an error on {failed}; {events:,} sensor "
            f"events, {secs:.0f} s"
        )

    print(f"load average {_load()}")


def _load() -> str:
    """The machine's load average over 1, 5 and 15 minutes."""
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


if __name__ == "__main__":
    main()
