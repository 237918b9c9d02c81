"""The cost of learning: paper (Algorithm 7) against walk, on the exact engine.

Prints Markdown tables (for the README): navigations, navigations per Delaunay triangle,
primitives, sensor events, path length beside its lower bound (a minimum spanning tree over
the Delaunay circumcenters), and wall time; then walk's navigations per triangle by layout.
Every result is checked against Qhull.

    python benchmarks/bench_strategies.py [--quick]
    python benchmarks/bench_strategies.py --convex   # walk on more sets in convex position
    python benchmarks/bench_strategies.py --patrol   # Algorithm 9 by walking
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.spatial import ConvexHull

from distorder.robot.strategies import learn
from distorder.robot.strategies.patrol import patrol_walk
from distorder.world import World
from distorder.world.landmarks import Landmarks, generate, validate
from distorder.world.verify import path_lower_bound, true_triangles, verify_patrol


def row(strategy: str, n: int, layout: str = "uniform", seed: int = 1) -> dict[str, float]:
    L = generate(n, seed=seed, layout=layout)
    world = World(L)
    robot = world.robot(keep_trajectory=False)
    t0 = time.perf_counter()
    res = learn(robot, strategy)
    wall = time.perf_counter() - t0
    truth = true_triangles(L)
    if res.triangles != truth:
        raise SystemExit(f"{strategy} n={n} {layout}: WRONG triangulation")
    c = res.counters
    return {
        "n": n,
        "triangles": len(truth),
        "navigations": c["navigations"],
        "per_triangle": c["navigations"] / len(truth),
        "primitives": c["primitives"],
        "events": c["sensor_events"],
        "path": world.path_length(robot),
        "bound": path_lower_bound(L, truth),
        "wall": wall,
    }


def convex_sets(n: int, seed: int) -> dict[str, Landmarks]:
    """Points in convex position of two more kinds: on a parabola, and the first ``n``
    vertices of the hull of many random points in a disk (a random convex polygon)."""
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-1.0, 1.0, n))
    parabola = np.column_stack([50 * x, 50 * x * x])
    cloud = rng.normal(size=(20000, 2))
    cloud /= np.linalg.norm(cloud, axis=1)[:, None]
    cloud *= rng.uniform(0.0, 1.0, (20000, 1)) ** 0.02
    polygon = 50 * cloud[ConvexHull(cloud).vertices][:n]
    return {
        "parabola": validate(Landmarks.from_points(parabola)),
        "random convex polygon": validate(Landmarks.from_points(polygon)),
    }


def convex_table() -> None:
    print("| convex set | n | triangles | navigations | per triangle |")
    print("|---|---:|---:|---:|---:|")
    for n in (50, 200):
        for name, L in convex_sets(n, n).items():
            res = learn(World(L).robot(keep_trajectory=False), "walk")
            if res.triangles != true_triangles(L):
                raise SystemExit(f"walk on {name} n={n}: WRONG triangulation")
            nav = res.counters["navigations"]
            print(
                f"| {name} | {n} | {len(res.triangles)} | {nav} | {nav / len(res.triangles):.2f} |"
            )


def patrol_table() -> None:
    """Algorithm 9 by walking: the navigations it adds to the walk's, around the landmark
    nearest the centre of the square, every W checked valid and minimal."""
    print("| n | learn navigations | patrol navigations | per landmark | W | wall time |")
    print("|---:|---:|---:|---:|---:|---:|")
    for n in (50, 100, 200, 500):
        L = generate(n, seed=1)
        robot = World(L).robot(keep_trajectory=False)
        res = learn(robot, "walk")
        learned = robot.counters.navigations
        centre = min(L.labels, key=lambda lab: (L[lab][0] - 50) ** 2 + (L[lab][1] - 50) ** 2)
        t0 = time.perf_counter()
        W, _ = patrol_walk(robot, res, [centre])
        wall = time.perf_counter() - t0
        if verify_patrol(L, [centre], W) != {"valid": True, "minimal": True}:
            raise SystemExit(f"patrol n={n}: W not valid and minimal")
        extra = robot.counters.navigations - learned
        print(
            f"| {n} | {learned:,} | {extra:,} | {extra / n:.1f} | {len(W)} | {wall:.2f} s |",
            flush=True,
        )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="smaller sizes")
    ap.add_argument("--convex", action="store_true", help="only walk on other convex sets")
    ap.add_argument("--patrol", action="store_true", help="only Algorithm 9 by walking")
    args = ap.parse_args()
    if args.convex:
        convex_table()
        return
    if args.patrol:
        patrol_table()
        return
    paper_ns = (10, 20, 50) if args.quick else (10, 20, 50, 100)
    walk_ns = paper_ns + ((200,) if args.quick else (200, 500, 1000))
    print(
        "| strategy | n | triangles | navigations | per triangle | primitives | sensor events "
        "| path length | lower bound | ratio | wall time |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for strategy, ns in (("paper", paper_ns), ("walk", walk_ns)):
        for n in ns:
            r = row(strategy, n)
            print(
                f"| {strategy} | {n} | {r['triangles']} | {r['navigations']:,} | "
                f"{r['per_triangle']:.2f} | {r['primitives']:,} | {r['events']:,} | "
                f"{r['path']:,.0f} | {r['bound']:,.0f} | {r['path'] / r['bound']:.1f} | "
                f"{r['wall']:.2f} s |",
                flush=True,
            )
    print()
    print("walk, navigations per Delaunay triangle (seeds 1-3)")
    print()
    sizes = (50, 200) if args.quick else (50, 200, 1000)
    print("| layout | " + " | ".join(f"n = {n}" for n in sizes) + " |")
    print("|---|" + "---:|" * len(sizes))
    for layout in ("uniform", "clustered", "circle"):
        cells = []
        for n in sizes:
            rs = [row("walk", n, layout, seed) for seed in (1, 2, 3)]
            nav = sum(r["navigations"] for r in rs)
            tri = sum(r["triangles"] for r in rs)
            cells.append(f"{nav / tri:.2f}")
        print(f"| {layout} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
