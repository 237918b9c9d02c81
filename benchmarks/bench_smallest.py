"""Greedy W (Algorithm 9) against the smallest W (a shortest cycle of side tests).

On random sets with random protected interior landmarks, how often is the greedy minimal
W larger than the smallest, and by how much; and what the smallest costs in navigations
beyond the walk that learned the triangulation.

    python benchmarks/bench_smallest.py [--sets 60] [--n 14] [--protect 3]
"""

from __future__ import annotations

import argparse
import random
import time
from collections import Counter

from distorder.robot.strategies import learn
from distorder.robot.strategies.patrol import patrol_walk
from distorder.robot.strategies.smallest import smallest_patrol
from distorder.world import World, generate
from distorder.world.verify import true_hull, verify_patrol


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sets", type=int, default=60)
    ap.add_argument("--n", type=int, nargs="+", default=[14, 30])
    ap.add_argument("--protect", type=int, default=3)
    args = ap.parse_args()
    print(
        "| n | sets | greedy larger | by 1 | by 2+ | mean |W| smallest | mean |W| greedy "
        "| navigations for the smallest (mean) | wall time |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in args.n:
        diffs: Counter[int] = Counter()
        sizes, greedy_sizes, navs = [], [], []
        t0 = time.perf_counter()
        seed = 0
        while sum(diffs.values()) < args.sets:
            seed += 1
            L = generate(n, seed=seed)
            inner = sorted(set(L.labels) - set(true_hull(L)))
            if len(inner) < args.protect:
                continue
            M = random.Random(seed).sample(inner, args.protect)
            robot = World(L).robot(keep_trajectory=False)
            res = learn(robot, "walk")
            greedy, _ = patrol_walk(robot, res, M)
            before = robot.counters.navigations
            W, _ = smallest_patrol(robot, M, memory=res.memory)
            navs.append(robot.counters.navigations - before)
            assert verify_patrol(L, M, W)["valid"], (n, seed)
            diffs[len(greedy) - len(W)] += 1
            sizes.append(len(W))
            greedy_sizes.append(len(greedy))
        wall = time.perf_counter() - t0
        larger = sum(v for d, v in diffs.items() if d > 0)
        more = sum(v for d, v in diffs.items() if d >= 2)
        assert min(diffs) >= 0, "a greedy W smaller than the smallest: a bug"
        print(
            f"| {n} | {args.sets} | {larger} | {diffs[1]} | {more} "
            f"| {sum(sizes) / len(sizes):.2f} | {sum(greedy_sizes) / len(greedy_sizes):.2f} "
            f"| {sum(navs) / len(navs):.0f} | {wall:.1f} s |",
            flush=True,
        )


if __name__ == "__main__":
    main()
