"""Walk at scale: wall time and peak memory against n, every row exact.

Prints, per layout, a Markdown table: landmarks, Delaunay triangles, navigations,
navigations per triangle, sensor events, wall and CPU time of the walk (CPU time is what
to read on a loaded machine) and the peak memory of the process; then the exponents of
time and memory in n fitted from n = 1,000 to 10,000 (least squares on log-log). Each
row runs in a fresh interpreter, so its peak memory (``resource.getrusage``, the maximum
resident set) is its own; the memory exponent is fitted on the peak above the
interpreter's baseline before the walk (numpy, scipy, the landmarks), the raw peak is
printed too.

Every row is checked exact: against the ground truth
(:func:`distorder.world.verify.true_triangles`) up to ``--full-check`` landmarks, beyond
by local Delaunay certificates in exact arithmetic (every landmark a vertex, every edge in
one or two triangles, the edges in one triangle exactly the convex hull's, the two triangles
of every other edge on its two sides, the areas summing to the hull's: a triangulation;
and every inner edge locally Delaunay: the Delaunay triangulation, by Delaunay's lemma).

Above 10,000 landmarks the set is drawn as ``generate`` draws it but not validated for
general position (that check grows as n^2; random floats are in general position, and the
certificate's exact tests would see a cocircular quadruple).

    python benchmarks/bench_scale.py                # n = 1,000 .. 10,000; uniform, clustered
    python benchmarks/bench_scale.py --big          # and 20,000, 50,000, 100,000
    python benchmarks/bench_scale.py --sizes 1000,2000 --layouts uniform
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import time

SMALL = (1_000, 2_000, 5_000, 10_000)
BIG = (20_000, 50_000, 100_000)
TARGETS = {10_000: (60.0, 1.5 * 1024), 100_000: (15 * 60.0, 8 * 1024)}  # uniform: s, MB


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # kB on Linux


def landmarks(n: int, seed: int, layout: str):  # type: ignore[no-untyped-def]
    """The landmark set of a row (validated up to 10,000 landmarks; see the docstring)."""
    import distorder.world.landmarks as lm

    if n <= 10_000:
        return lm.generate(n, seed=seed, layout=layout)
    validate = lm.validate
    lm.validate = lambda L, **kw: L  # the same draw as generate, without the n^2 check
    try:
        return lm.generate(n, seed=seed, layout=layout)
    finally:
        lm.validate = validate


def certify(L, triangles, world) -> str | None:  # type: ignore[no-untyped-def]
    """Local Delaunay certificates (see the module docstring): None if ``triangles`` are
    the Delaunay triangulation of ``L``, else what fails."""
    from distorder.world.predicates import incircle, orient
    from distorder.world.verify import exact_hull

    index = {lab: i for i, lab in enumerate(L.labels)}
    pts = L.points()
    ix, iy = world.ix, world.iy
    tris = [tuple(index[x] for x in t) for t in triangles]
    if len({v for t in tris for v in t}) != len(pts):
        return "a landmark is in no triangle"
    opposite: dict[tuple[int, int], list[int]] = {}
    area2 = 0
    for a, b, c in tris:
        det = (ix[b] - ix[a]) * (iy[c] - iy[a]) - (iy[b] - iy[a]) * (ix[c] - ix[a])
        if det == 0:
            return f"degenerate triangle {a, b, c}"
        area2 += abs(det)
        for x, y, z in ((a, b, c), (a, c, b), (b, c, a)):
            opposite.setdefault((min(x, y), max(x, y)), []).append(z)
    hull = exact_hull(pts)
    hull_edges = {(min(u, v), max(u, v)) for u, v in zip(hull, hull[1:] + hull[:1], strict=True)}
    boundary = {e for e, zs in opposite.items() if len(zs) == 1}
    if boundary != hull_edges:
        return "the edges in one triangle are not the convex hull"
    if any(len(zs) > 2 for zs in opposite.values()):
        return "an edge in three triangles"
    hull_area2 = abs(
        sum(ix[u] * iy[v] - ix[v] * iy[u] for u, v in zip(hull, hull[1:] + hull[:1], strict=True))
    )
    if area2 != hull_area2:
        return "the triangles overlap (their areas exceed the hull's)"
    for (a, b), zs in opposite.items():
        if len(zs) == 2:
            c, d = zs
            sc = orient(pts[a], pts[b], pts[c])
            if sc * orient(pts[a], pts[b], pts[d]) >= 0:
                return f"edge {a, b}: both triangles on one side"
            if sc * incircle(pts[a], pts[b], pts[c], pts[d]) >= 0:
                return f"edge {a, b} is not locally Delaunay"
    return None


def row(layout: str, n: int, seed: int, full_check: int) -> dict[str, object]:
    """One row, measured in this process."""
    from distorder.robot.strategies import learn
    from distorder.world import World
    from distorder.world.verify import true_triangles

    L = landmarks(n, seed, layout)
    world = World(L, check=False)  # validated when drawn (see landmarks)
    robot = world.robot(keep_trajectory=False)
    base = _peak_mb()
    t0, c0 = time.perf_counter(), time.process_time()
    res = learn(robot, "walk")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    peak = _peak_mb()
    t1 = time.perf_counter()
    if n <= full_check:
        how, ok = "ground truth", res.triangles == true_triangles(L)
    else:
        why = certify(L, res.triangles, world)
        how, ok = "local certificates", why is None
        if why is not None:
            print(f"{layout} n={n}: {why}", file=sys.stderr)
    c = res.counters
    return {
        "layout": layout,
        "n": n,
        "triangles": len(res.triangles),
        "navigations": c["navigations"],
        "sensor_events": c["sensor_events"],
        "wall": wall,
        "cpu": cpu,
        "peak_mb": peak,
        "base_mb": base,
        "exact": ok,
        "check": how,
        "check_s": time.perf_counter() - t1,
    }


def fit(xs: list[float], ys: list[float]) -> float:
    """The slope of log y against log x (least squares)."""
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly, strict=True)) / sum(
        (a - mx) ** 2 for a in lx
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--big", action="store_true", help="also n = 20,000, 50,000, 100,000")
    ap.add_argument("--sizes", help="comma-separated n (instead of the defaults)")
    ap.add_argument("--layouts", default="uniform,clustered")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--full-check", type=int, default=10_000, help="ground truth up to this n")
    ap.add_argument("--row", nargs=2, metavar=("LAYOUT", "N"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.row:
        print(json.dumps(row(args.row[0], int(args.row[1]), args.seed, args.full_check)))
        return
    sizes = (
        [int(s) for s in args.sizes.split(",")]
        if args.sizes
        else list(SMALL) + (list(BIG) if args.big else [])
    )
    print(f"load average at start: {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores)")
    for layout in args.layouts.split(","):
        rows = []
        print(f"\nwalk, {layout}, seed {args.seed}\n")
        print(
            "| n | triangles | navigations | per triangle | sensor events | wall time "
            "| CPU time | peak memory | exact |"
        )
        print("|---:|---:|---:|---:|---:|---:|---:|---:|---|")
        for n in sizes:
            out = subprocess.run(
                [sys.executable, __file__, "--row", layout, str(n), "--seed", str(args.seed)]
                + ["--full-check", str(args.full_check)],
                check=True,
                capture_output=True,
                text=True,
            )
            r = json.loads(out.stdout.strip().splitlines()[-1])
            rows.append(r)
            tri = r["triangles"]
            print(
                f"| {n:,} | {tri:,} | {r['navigations']:,} | {r['navigations'] / tri:.2f} "
                f"| {r['sensor_events']:,} | {r['wall']:.1f} s | {r['cpu']:.1f} s "
                f"| {r['peak_mb'] / 1024:.2f} GB "
                f"| {'yes' if r['exact'] else 'NO'} ({r['check']}, {r['check_s']:.1f} s) |",
                flush=True,
            )
            if not r["exact"]:
                raise SystemExit(f"walk {layout} n={n}: WRONG triangulation")
        fitted = [r for r in rows if 1_000 <= r["n"] <= 10_000]
        if len(fitted) >= 2:
            ns = [r["n"] for r in fitted]
            t = fit(ns, [r["wall"] for r in fitted])
            tc = fit(ns, [r["cpu"] for r in fitted])
            m = fit(ns, [max(r["peak_mb"] - r["base_mb"], 1.0) for r in fitted])
            raw = fit(ns, [r["peak_mb"] for r in fitted])
            print(
                f"\nfitted from n = {min(ns):,} to {max(ns):,}: time ~ n^{t:.2f} "
                f"(CPU ~ n^{tc:.2f}), memory above the baseline ~ n^{m:.2f} "
                f"(peak ~ n^{raw:.2f}); targets: at most n^1.15"
            )
        if layout == "uniform":
            for n, (secs, mb) in TARGETS.items():
                got = [r for r in rows if r["n"] == n]
                if got:
                    r = got[0]
                    ok = r["wall"] <= secs and r["peak_mb"] <= mb
                    print(
                        f"target n = {n:,}: at most {secs:.0f} s and {mb / 1024:.1f} GB: "
                        f"{r['wall']:.1f} s ({r['cpu']:.1f} s CPU), {r['peak_mb'] / 1024:.2f} GB "
                        f"({'met' if ok else 'NOT met'}"
                        + ("" if ok or r["cpu"] > secs else "; met in CPU time, the machine loaded")
                        + ")"
                    )
    print(f"\nload average at end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
