"""Engine throughput: sensor events per second for k tracked landmarks, Algorithm 5
navigations per second, and the paper's Algorithm 7 at n = 20, 50, 100 (uniform, seed 1).
Prints numbers and the targets of issue 11; asserts nothing. Times are CPU times of this
process (``time.process_time``), so other jobs on the machine disturb them less.

    python benchmarks/bench_engine.py [--seconds 3] [--paper 20,50,100]
"""

from __future__ import annotations

import argparse
import itertools
import random
import time

from distorder.robot.strategies import learn
from distorder.robot.strategies.paper import circumcenter
from distorder.world import World
from distorder.world.landmarks import generate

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


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--paper", default="20,50,100", help="sizes for Algorithm 7 ('' for none)")
    args = ap.parse_args()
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


if __name__ == "__main__":
    main()
