"""What a robot learns with a noisy sensor (issue 15): edge F1 against the noise.

Prints, for uniform sets of ``--n`` landmarks (``--paper-n`` for ``paper``) and ``--seeds``
seeds (the set's seed and the sensor's): edge F1 (mean and standard deviation), navigations
and path length, against the RSSI noise ``sigma`` (dB) for polls K = 1, 9, 25; the same
against ``p`` for the flip sensor; and, for static transmit offsets ``sigma_P`` (dB), F1
against the Delaunay graph and against the multiplicatively weighted dual (a raster of
600 x 600 pixels, :func:`distorder.world.scores.weighted_dual_edges`). Every run ends (the
noisy runs' budgets); the same arguments print the same numbers.

Usage: ``python benchmarks/bench_noise.py [--seeds 10] [--n 30] [--paper-n 12] [--quick]``
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from distorder import generate, learn
from distorder.world.scores import edges_of_triangles, score, weighted_dual_edges
from distorder.world.sensors import FlipSensor, RSSISensor, Sensor


def _row(label: str, runs: list[tuple[float, int, float]]) -> str:
    f1 = [r[0] for r in runs]
    sd = statistics.pstdev(f1) if len(f1) > 1 else 0.0
    nav = statistics.mean(r[1] for r in runs)
    path = statistics.mean(r[2] for r in runs)
    mean = statistics.mean(f1)
    return f"| {label} | {mean:.3f} ± {sd:.3f} | {min(f1):.3f} | {nav:.0f} | {path:.1f} |"


def _runs(strategy: str, n: int, seeds: int, make: object) -> list[tuple[float, int, float]]:
    out = []
    for s in range(seeds):
        L = generate(n, seed=s)
        sensor: Sensor = make(s)  # type: ignore[operator]
        res = learn(L, strategy, sensor=sensor)
        out.append(
            (res.extra["scores"]["edges"]["f1"], res.counters["navigations"], res.path_length)
        )
    return out


HEAD = "| run | edge F1 (mean ± sd) | min F1 | navigations | path length |\n|---|---|---|---|---|"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--n", type=int, default=30)
    ap.add_argument("--paper-n", type=int, default=12)
    ap.add_argument("--quick", action="store_true", help="K = 9 only, fewer rows")
    a = ap.parse_args()
    t0 = time.process_time()
    sigmas = [0.0, 1.0, 2.0, 4.0, 8.0]
    Ks = [9] if a.quick else [1, 9, 25]
    print(f"## RSSI sensor (gamma 2.5), uniform sets, {a.seeds} seeds\n\n{HEAD}")
    for strategy, n in (("walk", a.n), ("paper", a.paper_n)):
        for K in Ks:
            for sg in sigmas:
                runs = _runs(
                    strategy,
                    n,
                    a.seeds,
                    lambda s, sg=sg, K=K: RSSISensor(sigma=sg, polls=K, seed=s),
                )
                print(_row(f"{strategy} n={n} K={K} σ={sg:g} dB", runs), flush=True)
    print(f"\n## flip sensor\n\n{HEAD}")
    for strategy, n in (("walk", a.n), ("paper", a.paper_n)):
        for p in [0.0, 0.05, 0.1, 0.3]:
            runs = _runs(strategy, n, a.seeds, lambda s, p=p: FlipSensor(p=p, polls=9, seed=s))
            print(_row(f"{strategy} n={n} K=9 p={p:g}", runs), flush=True)
    print("\n## static offsets (no temporal noise), walk\n")
    print("| σ_P dB | F1 vs Delaunay | F1 vs weighted dual (raster 600²) |\n|---|---|---|")
    for sp in [0.0, 1.0, 3.0, 6.0]:
        fd, fw = [], []
        for s in range(a.seeds):
            L = generate(a.n, seed=s)
            sensor = RSSISensor(offset_sigma=sp, seed=s)
            res = learn(L, "walk", sensor=sensor)
            fd.append(res.extra["scores"]["edges"]["f1"])
            P = np.random.default_rng(s).normal(0.0, sp, a.n) if sp > 0 else np.zeros(a.n)
            dual = weighted_dual_edges(L, P.tolist(), 2.5, pixels=600)
            fw.append(score(edges_of_triangles(res.triangles), dual).f1)
        print(
            f"| {sp:g} | {statistics.mean(fd):.3f} ± {statistics.pstdev(fd):.3f} "
            f"| {statistics.mean(fw):.3f} ± {statistics.pstdev(fw):.3f} |",
            flush=True,
        )
    print(f"\nCPU time {time.process_time() - t0:.0f} s")


if __name__ == "__main__":
    main()
