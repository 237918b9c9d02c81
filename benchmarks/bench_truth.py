"""The ground truth's cost: exact Delaunay by both routes, and the path's lower bound.

For uniform random points (n = 1,000, 10,000, 100,000) prints wall time and peak traced
memory (``tracemalloc``, a separate run) of ``exact_delaunay`` on its default route (Qhull
certified and repaired exactly) and on the exact incremental route alone, whether both
agree, and the time of ``path_lower_bound`` over the true triangles. With ``--count K`` it
then checks both routes against the rational brute force of ``tests/test_truth.py`` on K
uniform and K near-degenerate sets and prints the counts (target: 0 wrong, 0 crashes).

    python benchmarks/bench_truth.py [--sizes 1000 10000 100000] [--count 2000]
"""

from __future__ import annotations

import argparse
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from distorder.world.delaunay import exact_delaunay
from distorder.world.landmarks import Landmarks
from distorder.world.verify import path_lower_bound, true_triangles


def measure(fn: Callable[[], Any]) -> tuple[Any, float, float]:
    """``fn()``'s result, wall time in seconds (untraced) and peak traced memory in MB."""
    t0 = time.perf_counter()
    out = fn()
    wall = time.perf_counter() - t0
    tracemalloc.start()
    fn()
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return out, wall, peak


def rows(sizes: list[int]) -> None:
    print("| n | route | truth | triangles | wall time | peak memory |")
    print("|---:|---|---|---:|---:|---:|")
    for n in sizes:
        pts = np.random.default_rng(n).uniform(0.0, 100.0, (n, 2)).tolist()
        results = []
        for route, qhull in (("Qhull + exact repair", True), ("exact incremental", False)):
            dt, wall, peak = measure(lambda p=pts, q=qhull: exact_delaunay(p, qhull=q))
            results.append(dt.triangles)
            print(
                f"| {n:,} | {route} | {dt.truth} | {len(dt.triangles):,} "
                f"| {wall:.2f} s | {peak:.0f} MB |"
            )
        if results[0] != results[1]:
            raise SystemExit(f"n={n}: the two routes DIFFER")
    print()
    print("| n | path_lower_bound | wall time | peak memory |")
    print("|---:|---:|---:|---:|")
    for n in sizes:
        L = Landmarks.from_points(np.random.default_rng(n).uniform(0.0, 100.0, (n, 2)).tolist())
        tris = true_triangles(L)
        bound, wall, peak = measure(lambda L=L, tris=tris: path_lower_bound(L, tris))
        print(f"| {n:,} | {bound:,.1f} | {wall:.2f} s | {peak:.0f} MB |")


def counts(k: int) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from tests.test_truth import count_wrong, random_sets

    t0 = time.perf_counter()
    c = count_wrong(random_sets(k, seed=2026))
    print()
    print(
        f"{c['sets']:,} sets ({k:,} uniform, {k:,} near-degenerate), "
        f"{c['general position']:,} in general position: {c['wrong']} wrong, "
        f"{c['crashes']} crashes ({time.perf_counter() - t0:.0f} s)"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    ap.add_argument("--count", type=int, default=0, help="sets of each kind for the counts")
    args = ap.parse_args()
    rows(args.sizes)
    if args.count:
        counts(args.count)


if __name__ == "__main__":
    main()
