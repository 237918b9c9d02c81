"""Engine throughput: sensor events per second for k tracked landmarks, and Algorithm 5
navigations per second. Prints numbers; asserts nothing.

    python benchmarks/bench_engine.py [--seconds 3]
"""

from __future__ import annotations

import argparse
import itertools
import random
import time

from distorder.robot.strategies.paper import circumcenter
from distorder.world import World
from distorder.world.landmarks import generate


def events_per_second(k: int, seconds: float) -> tuple[float, int]:
    L = generate(max(k, 3), seed=3)
    world = World(L, check=False)
    track = list(L.labels[:k])
    robot = world.robot(keep_trajectory=False)
    rng = random.Random(1)
    here = None
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        # a real move each time: never TOWARD the landmark the robot stands on
        here = rng.choice([lab for lab in track if lab != here])
        robot.toward(here, track=track)
    dt = time.perf_counter() - t0
    return robot.counters.sensor_events / dt, robot.counters.sensor_events


def navigations_per_second(n: int, seconds: float) -> tuple[float, float]:
    L = generate(n, seed=5)
    world = World(L, check=False)
    robot = world.robot(keep_trajectory=False)
    triples = list(itertools.combinations(L.labels, 3))
    t0 = time.perf_counter()
    i = 0
    while time.perf_counter() - t0 < seconds:
        circumcenter(robot, *triples[i % len(triples)])
        i += 1
    dt = time.perf_counter() - t0
    return i / dt, robot.counters.sensor_events / dt


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=3.0)
    args = ap.parse_args()
    print("exact engine, TOWARD from tracked landmark to another, chosen at random (uniform set)")
    print(f"{'k':>6} {'events/s':>12} {'events':>10}")
    for k in (3, 10, 100, 1000):
        rate, total = events_per_second(k, args.seconds)
        print(f"{k:>6} {rate:>12,.0f} {total:>10,}")
    nav, ev = navigations_per_second(30, args.seconds)
    print(
        f"Algorithm 5 (n = 30, all triples in turn): {nav:,.0f} navigations/s, {ev:,.0f} events/s"
    )


if __name__ == "__main__":
    main()
