"""Routes on the learned map: how far from straight and from the best Delaunay path?

The paper (Section V) asks whether a robot that can only compare the lengths of intervals
with a common endpoint can plan well. Here it learns the Delaunay triangulation with the
walk, then drives between random pairs of landmarks with each routing rule of
:mod:`distorder.robot.strategies.graphs`; the world measures every route. Prints, per rule
and n, the stretch over the straight-line distance and over the shortest path in the
Delaunay graph: mean, 95th percentile and max.

    python benchmarks/bench_routes.py [--pairs 200] [--n 50 100 200 500 1000]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from distorder.robot.strategies import learn
from distorder.robot.strategies.graphs import ROUTING_RULES, LandmarkReadings, route
from distorder.world import World, generate
from distorder.world.graphs import route_metrics


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pairs", type=int, default=200)
    ap.add_argument("--n", type=int, nargs="+", default=[50, 100, 200, 500, 1000])
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    print(
        "| rule | n | pairs | hops (mean) | over straight: mean | p95 | max "
        "| over Delaunay shortest: mean | p95 | max | wall time |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in args.n:
        L = generate(n, seed=args.seed)
        rng = np.random.default_rng(args.seed)
        labs = sorted(L.labels)
        pairs = []
        while len(pairs) < args.pairs:
            s, t = rng.choice(n, 2, replace=False)
            pairs.append((labs[s], labs[t]))
        for rule in ROUTING_RULES:
            world = World(L)
            robot = world.robot(keep_trajectory=False)
            res = learn(robot, "walk")
            at = LandmarkReadings(robot)
            t0 = time.perf_counter()
            straight, graph, hops = [], [], []
            for s, t in pairs:
                path = route(robot, res.edges, s, t, rule=rule, at=at)
                m = route_metrics(L, path, res.edges)
                straight.append(m["length"] / m["straight"])
                graph.append(m["length"] / m["shortest_in_graph"])
                hops.append(len(path) - 1)
            wall = time.perf_counter() - t0
            a, g = np.asarray(straight), np.asarray(graph)
            print(
                f"| {rule} | {n} | {len(pairs)} | {np.mean(hops):.1f} | {a.mean():.3f} "
                f"| {np.percentile(a, 95):.3f} | {a.max():.3f} | {g.mean():.3f} "
                f"| {np.percentile(g, 95):.3f} | {g.max():.3f} | {wall:.1f} s |",
                flush=True,
            )


if __name__ == "__main__":
    main()
