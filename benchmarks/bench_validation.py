"""Validation of general position: wall time of each exact check for n landmarks (and the
CPU time of all three), and the agreement with a brute force over Fractions on random
near-degenerate sets. Prints numbers; asserts nothing.

    python benchmarks/bench_validation.py [--sizes 2000 10000 100000] [--sets 2000]
"""

from __future__ import annotations

import argparse
import itertools
import time
from fractions import Fraction

import numpy as np

from distorder.world.landmarks import (
    LandmarkError,
    Landmarks,
    find_collinear,
    find_empty_cocircular,
    find_equidistant,
    violation,
)


def timings(n: int) -> dict[str, float]:
    """Wall seconds of each check on ``n`` uniform landmarks, and the CPU seconds of all
    three (on a shared machine the CPU time is the fairer number)."""
    L = _uniform(n)
    out: dict[str, float] = {}
    cpu = time.process_time()
    for name, check in (
        ("collinear", find_collinear),
        ("equidistant", find_equidistant),
        ("cocircular", find_empty_cocircular),
    ):
        t0 = time.perf_counter()
        assert check(L) is None
        out[name] = time.perf_counter() - t0
    out["cpu"] = time.process_time() - cpu
    return out


def _uniform(n: int) -> Landmarks:
    # what generate(n, seed=1) draws, without the validation generate does itself
    return Landmarks.from_points(np.random.default_rng(1).uniform(0.0, 100.0, size=(n, 2)))


def brute_force_ok(pts: list[tuple[float, float]]) -> bool:
    P = [(Fraction(x), Fraction(y)) for x, y in pts]
    n = len(P)
    if len(set(P)) < n:
        return False

    def orient(a: int, b: int, c: int) -> Fraction:
        return (P[b][0] - P[a][0]) * (P[c][1] - P[a][1]) - (P[b][1] - P[a][1]) * (P[c][0] - P[a][0])

    def d2(a: int, b: int) -> Fraction:
        return (P[a][0] - P[b][0]) ** 2 + (P[a][1] - P[b][1]) ** 2

    if any(orient(*t) == 0 for t in itertools.combinations(range(n), 3)):
        return False
    for a in range(n):
        others = [i for i in range(n) if i != a]
        if any(d2(a, b) == d2(a, c) for b, c in itertools.combinations(others, 2)):
            return False
    for a, b, c in itertools.combinations(range(n), 3):
        (ax, ay), (bx, by), (cx, cy) = P[a], P[b], P[c]
        d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
        s = [ax * ax + ay * ay, bx * bx + by * by, cx * cx + cy * cy]
        ux = (s[0] * (by - cy) + s[1] * (cy - ay) + s[2] * (ay - by)) / d
        uy = (s[0] * (cx - bx) + s[1] * (ax - cx) + s[2] * (bx - ax)) / d
        r2 = (ax - ux) ** 2 + (ay - uy) ** 2
        dist = [(p[0] - ux) ** 2 + (p[1] - uy) ** 2 for p in P]
        if all(v >= r2 for v in dist) and sum(v == r2 for v in dist) >= 4:
            return False
    return True


def near_degenerate(rng: np.random.Generator) -> list[tuple[float, float]]:
    """A small set from one of the families of issue 10, at a random magnitude."""
    kind = rng.integers(5)
    m = int(rng.integers(4, 8))
    if kind == 0:  # on a lattice circle, one moved by 1e-9 .. 1e-15
        circle = [(x, y) for x in range(-25, 26) for y in range(-25, 26) if x * x + y * y == 625]
        pts = [tuple(map(float, circle[i])) for i in rng.choice(len(circle), m, replace=False)]
        k = int(rng.integers(m))
        pts[k] = (pts[k][0] + 25 * 10.0 ** -int(rng.integers(9, 16)), pts[k][1])
    elif kind == 1:  # near-collinear
        t = rng.choice(np.arange(-6, 7), m, replace=False)
        pts = [
            (float(v), 2.0 * v + 1 + (10.0 ** -int(rng.integers(9, 16)) if v == t[0] else 0))
            for v in t
        ]
    elif kind == 2:  # jittered grid
        cells = rng.choice(16, m, replace=False)
        jit = rng.choice([0.0, 1e-15, 1e-12, 1e-9, 2.0**-52], size=(m, 2))
        pts = [(c // 4 + jit[i, 0], c % 4 + jit[i, 1]) for i, c in enumerate(cells.tolist())]
    elif kind == 3:  # near-equidistant from the first
        pts = [(0.0, 0.0), (3.0, 4.0), (5.0, 10.0 ** -int(rng.integers(9, 16)))]
        pts += [tuple(rng.integers(-6, 7, 2).astype(float)) for _ in range(m - 3)]
    else:  # mixed magnitudes
        e = rng.choice([-200, -100, 0, 100, 200], size=(m, 2))
        pts = [tuple(rng.integers(-9, 10, 2) * 10.0 ** e[i]) for i in range(m)]
    scale = 10.0 ** -int(rng.integers(0, 200)) if kind != 4 and rng.random() < 0.5 else 1.0
    offset = float(rng.choice([0.0, 1e9, 1e15])) if kind != 4 else 0.0
    return [(x * scale + offset, y * scale + offset) for x, y in pts]


def agreement(sets: int) -> dict[str, int]:
    rng = np.random.default_rng(10)
    counts = {"sets": 0, "valid": 0, "refused": 0, "wrong": 0, "crashes": 0}
    for _ in range(sets):
        pts = near_degenerate(rng)
        counts["sets"] += 1
        try:
            ok = violation(Landmarks.from_points(pts)) is None
        except LandmarkError:
            counts["crashes"] += 1  # a refusal that is not a violation: cannot decide
            continue
        counts["valid" if ok else "refused"] += 1
        counts["wrong"] += ok != brute_force_ok(pts)
    return counts


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="*", default=[2000, 10000, 100000])
    ap.add_argument("--sets", type=int, default=2000)
    args = ap.parse_args()
    print(f"{'n':>8} {'collinear':>10} {'equidist.':>10} {'cocircular':>10} {'CPU':>8}  (s)")
    for n in args.sizes:
        t = timings(n)
        print(
            f"{n:>8} {t['collinear']:>10.2f} {t['equidistant']:>10.2f} "
            f"{t['cocircular']:>10.2f} {t['cpu']:>8.2f}",
            flush=True,
        )
    print("near-degenerate sets against Fractions:", agreement(args.sets))


if __name__ == "__main__":
    main()
