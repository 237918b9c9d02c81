"""How far the robot travels: the walk's path over its lower bounds, over seeds.

For the walk on uniform, clustered and convex sets (``--layouts``), n = 50 to 1,000 (and
10,000 with ``--big``), seeds 1-10 (``--seeds``), each objective (``--objectives``), it
prints the median and the largest path over the common yardstick (the minimum spanning tree
over the Delaunay circumcenters, :func:`~distorder.world.verify.path_lower_bound`), the
largest over the median (the lottery), the path over the bound proved for the walk
(:func:`~distorder.world.bounds.walk_lower_bound`), navigations per Delaunay triangle and
the share of the path spent on the farthest tenth of the navigations; then the paper's
Algorithm 7 over both of its bounds, and where the path goes: inside the landmarks' convex
hull and outside it, where the circumcenters of sliver triangles on the hull lie, each over
its part of the MST, and what one side test by a slide per hull edge costs over the MST
(:func:`hull_slides`: in convex position it grows with n, the MST does not). Every
run is checked against the exact ground truth.
The issue's targets are printed last, each with whether it is met.

    python benchmarks/bench_paths.py                 # about 15 minutes on one core
    python benchmarks/bench_paths.py --sizes 50,300 --seeds 3 --objectives path
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import numpy as np

from distorder.robot.strategies import learn
from distorder.robot.strategies.walk import OBJECTIVES
from distorder.world import World
from distorder.world.bounds import paper_lower_bound, walk_lower_bound
from distorder.world.landmarks import generate
from distorder.world.verify import (
    circumcenters,
    mst_length,
    path_lower_bound,
    true_hull,
    true_triangles,
)

TARGETS = {"uniform": 3.0, "clustered": 3.0, "convex": 5.0, "circle": 5.0}
"""Largest path over the circumcenter MST the issue asks for, by layout (n up to 1,000)."""
LOTTERY = 1.5  # largest over median, over the seeds
PER_TRIANGLE = 2.2  # navigations per Delaunay triangle, uniform


def navigation_paths(world: World, robot: Any) -> list[float]:
    """The path of each navigation, counted from the end of the one before (so the moves
    between navigations, such as a visit to a midpoint, belong to the next one)."""
    rec = world.record(robot)
    pts = np.array([(v.X / v.W, v.Y / v.W) for v in rec.trajectory], dtype=np.float64)
    if len(pts) < 2:
        return []
    seg = np.hypot(*np.diff(pts, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    cum *= world.path_length(robot) / cum[-1] if cum[-1] > 0 else 1.0  # frame units -> world
    ends = [end for _, _, end in rec.navigations]
    return [float(cum[b] - cum[a]) for a, b in zip([0, *ends[:-1]], ends, strict=True)]


def far_tenth_share(paths: list[float]) -> float:
    """The share of the path spent on the farthest tenth of the navigations."""
    if not paths:
        return 0.0
    top = sorted(paths, reverse=True)[: max(1, len(paths) // 10)]
    return sum(top) / sum(paths)


def inside_outside(world: World, robot: Any, L: Any, truth: Any) -> dict[str, float]:
    """Where the path goes (a float diagnostic, not a bound): the share of the circumcenter
    MST that lies outside the landmarks' convex hull (the MST less the MST of the centers
    inside it; the circumcenters of sliver triangles on the hull can be many extents away),
    the path inside the hull over the MST of the centers inside, and the path outside over
    the MST's part outside (a far center that is a leaf of the MST costs any tour there and
    back, twice its edge)."""
    import shapely

    hull = shapely.MultiPoint(np.asarray(L.points(), dtype=np.float64)).convex_hull
    centers = circumcenters(L, truth)
    inner = shapely.covers(hull, shapely.points(centers))
    mst, mst_in = mst_length(centers), mst_length(centers[inner])
    # segment by segment: the path goes out and back along the same lines, and one line's
    # intersection with the hull would count a stretch travelled twice once
    pts = world.trajectory_points(world.record(robot))
    segments = shapely.linestrings(np.stack([pts[:-1], pts[1:]], axis=1))
    lengths = shapely.length(segments)
    inside = shapely.length(shapely.intersection(segments, hull))
    total = float(lengths.sum())
    path_in = float(inside.sum()) * (world.path_length(robot) / total if total > 0 else 1.0)
    out = mst - mst_in
    return {
        "mst_out": out / mst if mst > 0 else 0.0,
        "in": path_in / mst_in if mst_in > 0 else float("inf"),
        "out": (world.path_length(robot) - path_in) / out if out > 0 else float("inf"),
    }


def hull_slides(L: Any, truth: Any) -> float:
    """What one side test by a slide per hull edge costs (a float diagnostic, not a bound):
    the sum over the hull edges ``uv`` of twice the distance from the midpoint of ``uv`` to
    the center of its Delaunay triangle ``uvX``. Fact 13's test that puts a landmark on
    ``X``'s side of ``uv`` (the angle at ``X`` acute, case (3a) of
    :meth:`~distorder.robot.strategies.navigate.Navigator.cross`) starts at that midpoint
    and ends where ``X`` joins the circle, at that center, when the walk tries a hull
    edge; Fact 10's corner tests end sooner, at a pair's tie (step (5) there). In convex
    position every landmark is on the hull: the MST stays about the set's width, this sum
    grows as n times it, and the walk's tries of hull edges pay about half of it."""
    xy = {lab: np.asarray(p, dtype=np.float64) for lab, p in zip(L.labels, L.points(), strict=True)}
    hull = true_hull(L)
    centers = circumcenters(L, truth)
    on_edge = {}
    for i, t in enumerate(truth):
        for e in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2])):
            on_edge.setdefault(frozenset(e), []).append(i)
    total = 0.0
    for i, v in enumerate(hull):
        u = hull[i - 1]
        (k,) = on_edge[frozenset((u, v))]
        total += 2 * float(np.hypot(*((xy[u] + xy[v]) / 2 - centers[k])))
    return total


def _ratio(x: float) -> str:
    """A ratio's cell; "-" where its MST part is empty (no circumcenter there)."""
    return "-" if x == float("inf") else f"{x:.1f}"


def walk_row(layout: str, n: int, seed: int, objective: str) -> dict[str, float]:
    L = generate(n, seed=seed, layout=layout)
    world = World(L)
    robot = world.robot()
    t0 = time.perf_counter()
    res = learn(robot, "walk", objective=objective)
    wall = time.perf_counter() - t0
    truth = true_triangles(L)
    if res.triangles != truth:
        raise SystemExit(f"walk {layout} n={n} seed={seed}: WRONG triangulation")
    path = world.path_length(robot)
    mst = path_lower_bound(L, truth)
    return {
        "mst": path / mst,
        "slides": hull_slides(L, truth) / mst,
        "own": path / walk_lower_bound(L, triangles=truth),
        "per_triangle": res.counters["navigations"] / len(truth),
        "far": far_tenth_share(navigation_paths(world, robot)),
        "wall": wall,
        **(inside_outside(world, robot, L, truth) if n <= 1000 else {}),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--layouts", default="uniform,clustered,convex")
    ap.add_argument("--sizes", default="50,100,300,1000")
    ap.add_argument("--big", action="store_true", help="also n = 10,000 (one seed per cell)")
    ap.add_argument("--seeds", type=int, default=10, help="seeds 1..SEEDS")
    ap.add_argument("--objectives", default=",".join(OBJECTIVES))
    ap.add_argument("--paper", default="8,12,20", help="paper's sizes (empty: none)")
    args = ap.parse_args()
    layouts = args.layouts.split(",")
    sizes = [int(x) for x in args.sizes.split(",")]
    objectives = args.objectives.split(",")
    print(
        "| layout | n | objective | path / MST median | max | max / median "
        "| path / walk's bound median | max | nav per triangle median | max "
        "| farthest tenth's share | wall time per run |"
    )
    print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    worst: dict[tuple[str, str], dict[str, float]] = {}
    where: list[str] = []  # the second table's rows
    cells = [(lay, n, args.seeds) for lay in layouts for n in sizes]
    if args.big:
        cells += [(lay, 10_000, 1) for lay in layouts]
    for layout, n, seeds in cells:
        for objective in objectives:
            rows = [walk_row(layout, n, s, objective) for s in range(1, seeds + 1)]
            med = statistics.median(r["mst"] for r in rows)
            top = max(r["mst"] for r in rows)
            own = [r["own"] for r in rows]
            per = [r["per_triangle"] for r in rows]
            print(
                f"| {layout} | {n:,} | {objective} | {med:.1f} | {top:.1f} | {top / med:.2f} | "
                f"{statistics.median(own):.1f} | {max(own):.1f} | {statistics.median(per):.2f} | "
                f"{max(per):.2f} | {statistics.median(r['far'] for r in rows):.0%} | "
                f"{statistics.mean(r['wall'] for r in rows):.2f} s |",
                flush=True,
            )
            if n <= 1000 and objective == "path":
                worst_run = max(rows, key=lambda r: r["mst"])
                where.append(
                    f"| {layout} | {n:,} | {statistics.median(r['mst_out'] for r in rows):.0%} | "
                    f"{_ratio(statistics.median(r['in'] for r in rows))} | "
                    f"{_ratio(statistics.median(r['out'] for r in rows))} | "
                    f"{_ratio(worst_run['out'])} | "
                    f"{statistics.median(r['slides'] for r in rows):.1f} |"
                )
            if n <= 1000:
                w = worst.setdefault((layout, objective), {"top": 0, "lottery": 0, "per": 0})
                w["top"] = max(w["top"], top)
                w["lottery"] = max(w["lottery"], top / med)
                w["per"] = max(w["per"], max(per))
    if where:
        print()
        print(
            "| where the path goes (path objective) | n | MST outside the hull, median "
            "| path inside / MST inside, median | path outside / MST outside, median "
            "| the same, at the largest path / MST | a slide per hull edge / MST, median |"
        )
        print("|---|---:|---:|---:|---:|---:|---:|")
        print("\n".join(where), flush=True)
    paper_sizes = [int(x) for x in args.paper.split(",") if x]
    if paper_sizes:
        print()
        print("| paper (Algorithm 7), seed 1 | n | path | path / MST | path / paper's bound |")
        print("|---|---:|---:|---:|---:|")
        for n in paper_sizes:
            L = generate(n, seed=1)
            world = World(L)
            robot = world.robot(keep_trajectory=False)
            res = learn(robot, "paper")
            if res.triangles != true_triangles(L):
                raise SystemExit(f"paper n={n}: WRONG triangulation")
            path = world.path_length(robot)
            mst = path_lower_bound(L, res.triangles)
            print(
                f"| uniform | {n} | {path:,.0f} | {path / mst:,.0f} | "
                f"{path / paper_lower_bound(L):.1f} |",
                flush=True,
            )
    print()
    print("targets (n up to 1,000, over the seeds):")
    for (layout, objective), w in worst.items():
        target = TARGETS.get(layout)
        if target is not None:
            ok = "met" if w["top"] <= target else "NOT met"
            print(f"  {layout}, {objective}: largest path / MST {w['top']:.1f} <= {target}: {ok}")
        ok = "met" if w["lottery"] <= LOTTERY else "NOT met"
        print(
            f"  {layout}, {objective}: largest max / median {w['lottery']:.2f} <= {LOTTERY}: {ok}"
        )
        if layout == "uniform":
            ok = "met" if w["per"] <= PER_TRIANGLE else "NOT met"
            print(
                f"  {layout}, {objective}: navigations per triangle {w['per']:.2f} "
                f"<= {PER_TRIANGLE}: {ok}"
            )


if __name__ == "__main__":
    main()
