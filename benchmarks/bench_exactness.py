"""Exact everywhere: validation, the robot and the ground truth against a brute force.

For random sets (uniform, clustered, circle layouts) and near-degenerate ones (points on
a circle with one moved by 1e-9..1e-15, integer lattice circles, near-collinear sets,
jittered grids, offsets 1e9..1e15, spreads 1e-9..1e-200, mixed magnitudes, near-equidistant
triples, and the exact ties general position allows that random sets never have: small
integer sets with landmarks mirrored across a line, whose pairs make isosceles trapezoids,
cocircular where the circle holds a landmark, and with right angles, a circle's center at
a midpoint), every set is decided three ways:

* the validator's verdict against a brute force over Python Fractions (general position:
  no three collinear, no landmark equidistant from two others, no four cocircular on an
  empty circle): a *false refusal* or a *false acceptance* is counted;
* for accepted sets, the walk learns the triangulation and ``distorder.learn`` verifies it;
  the learned triangles are compared with the brute-force Delaunay triangulation (empty
  circumcircles over all triples, Fractions): *wrong* when they differ, *false alarm* when
  they agree but the verification says they differ;
* anything that raises is a *crash*.

    python benchmarks/bench_exactness.py [--random 10000] [--degenerate 2000] [--seed 1]
"""

from __future__ import annotations

import argparse
import time
import traceback
from collections import Counter
from fractions import Fraction
from itertools import combinations

import numpy as np

from distorder import learn
from distorder.world import LandmarkError, Landmarks, generate, validate

Pt = tuple[Fraction, Fraction]


def _orient(a: Pt, b: Pt, c: Pt) -> Fraction:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _d2(a: Pt, b: Pt) -> Fraction:
    return (a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2


def _incircle(a: Pt, b: Pt, c: Pt, d: Pt) -> Fraction:
    """Positive when ``d`` is inside the circle through ``a, b, c`` (counter-clockwise)."""
    rows = [(p[0] - d[0], p[1] - d[1]) for p in (a, b, c)]
    m = [(x, y, x * x + y * y) for x, y in rows]
    return (
        m[0][0] * (m[1][1] * m[2][2] - m[2][1] * m[1][2])
        - m[0][1] * (m[1][0] * m[2][2] - m[2][0] * m[1][2])
        + m[0][2] * (m[1][0] * m[2][1] - m[2][0] * m[1][1])
    )


def brute(points: list[tuple[float, float]]) -> tuple[bool, set[tuple[int, int, int]]]:
    """General position and the Delaunay triangles, by brute force over Fractions."""
    P = [(Fraction(x), Fraction(y)) for x, y in points]
    n = len(P)
    if len(set(P)) < n:
        return False, set()
    for a, b, c in combinations(range(n), 3):
        if _orient(P[a], P[b], P[c]) == 0:
            return False, set()
    for i in range(n):
        ds = sorted(_d2(P[i], P[j]) for j in range(n) if j != i)
        if any(x == y for x, y in zip(ds, ds[1:], strict=False)):
            return False, set()
    tris = set()
    for a, b, c in combinations(range(n), 3):
        A, B, C = P[a], P[b], P[c]
        if _orient(A, B, C) < 0:
            B, C = C, B
        s = [_incircle(A, B, C, P[d]) for d in range(n) if d not in (a, b, c)]
        if any(v == 0 for v in s):
            if not any(v > 0 for v in s):  # an empty circle through four: degenerate
                return False, set()
            continue
        if all(v < 0 for v in s):
            tris.add((a, b, c))
    return True, tris


def degenerate_family(rng: np.random.Generator, k: int) -> list[tuple[float, float]]:
    """One near-degenerate set of the ``k``-th family (cycled)."""
    kind = k % 10
    n = int(rng.integers(4, 9))
    if kind >= 8:  # small integers: mirrored pairs (8) or right angles (9), and a few more
        return _integer_ties(rng, right=kind == 9)
    if kind == 0:  # on a circle, one point moved by 1e-9..1e-15
        t = np.sort(rng.uniform(0, 2 * np.pi, n))
        pts = np.column_stack([np.cos(t), np.sin(t)]) * 1000.0
        pts[0] *= 1 + 10.0 ** -rng.uniform(9, 15) * rng.choice([-1, 1])
    elif kind == 1:  # an integer lattice circle, one point nudged inward or not at all
        r2 = 5**2 * 13**2
        cand = [(x, y) for x in range(-65, 66) for y in range(-65, 66) if x * x + y * y == r2]
        idx = rng.choice(len(cand), size=min(n, len(cand)), replace=False)
        pts = np.asarray([cand[i] for i in idx], dtype=float)
        if rng.random() < 0.7:
            pts[0] *= 1 - 2.0**-40
    elif kind == 2:  # near-collinear
        x = rng.uniform(0, 100, n)
        pts = np.column_stack([x, 0.5 * x + rng.normal(0, 1e-9, n)])
    elif kind == 3:  # a jittered grid
        g = np.stack(np.meshgrid(np.arange(3), np.arange(3)), -1).reshape(-1, 2)[:n].astype(float)
        pts = g + rng.normal(0, 1e-10, g.shape)
    elif kind == 4:  # offset far from the origin
        pts = rng.uniform(0, 1, (n, 2)) + 10.0 ** rng.uniform(9, 15)
    elif kind == 5:  # a tiny spread
        pts = rng.uniform(0, 1, (n, 2)) * 10.0 ** -rng.uniform(9, 200)
    elif kind == 6:  # mixed magnitudes
        pts = rng.uniform(-1, 1, (n, 2)) * 10.0 ** rng.uniform(-100, 60, (n, 1))
    else:  # near-equidistant triples: a point on a bisector, moved a hair
        a, b = rng.uniform(0, 10, 2), rng.uniform(0, 10, 2)
        m, d = (a + b) / 2, b - a
        on = m + np.array([-d[1], d[0]]) * rng.uniform(0.2, 2)
        on += 10.0 ** -rng.uniform(9, 14)
        pts = np.vstack([a, b, on, rng.uniform(0, 10, (n - 3, 2))])
    return [(float(x), float(y)) for x, y in pts]


def _integer_ties(rng: np.random.Generator, right: bool) -> list[tuple[float, float]]:
    """Small-integer landmarks (in [-30, 30]) with exact ties that general position allows:
    two to five pairs mirrored across ``x = 0``, ``y = 0`` or ``y = x`` (the bisectors of
    two such pairs coincide: a landmark of one pair is tied with its twin all along the
    other's bisector), or (``right``) one or two right angles ``D, D + (p, q),
    D + k(-q, p)``; beside up to three landmarks anywhere. Most are refused (general
    position fails), which the validator must decide too."""

    def small(size: int) -> list[tuple[int, int]]:
        return [(int(x), int(y)) for x, y in rng.integers(-30, 31, (size, 2))]

    if right:
        pts: list[tuple[int, int]] = []
        for _ in range(int(rng.integers(1, 3))):
            (dx, dy), (p, q) = small(2)
            k = int(rng.choice([1, 2, -1, -2]))
            pts += [(dx, dy), (dx + p, dy + q), (dx - k * q, dy + k * p)]
    else:
        line = int(rng.integers(3))  # across x = 0, y = 0 or y = x

        def mirror(x: int, y: int) -> tuple[int, int]:
            return ((-x, y), (x, -y), (y, x))[line]

        pts = [q for x, y in small(int(rng.integers(2, 6))) for q in ((x, y), mirror(x, y))]
    pts += small(int(rng.integers(0, 4)))
    return [(float(x), float(y)) for x, y in dict.fromkeys(pts)]


def check(points: list[tuple[float, float]], counts: Counter[str]) -> None:
    ok, truth = brute(points)
    L = Landmarks.from_points(points)
    try:
        validate(L)
        accepted = True
    except LandmarkError:
        accepted = False
    if accepted != ok:
        counts["false refusal" if ok else "false acceptance"] += 1
        return
    if not ok:
        counts["refused, rightly"] += 1
        return
    res = learn(L, "walk")
    labs = L.labels
    want = {tuple(sorted((labs[a], labs[b], labs[c]))) for a, b, c in truth}
    got = set(res.triangles)
    if got != want:
        counts["wrong"] += 1
    elif not res.verification.matches_qhull:
        counts["false alarm"] += 1
    else:
        counts["right"] += 1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--random", type=int, default=1000, help="random sets (the target: 10,000)")
    ap.add_argument("--degenerate", type=int, default=400, help="near-degenerate sets (2,000)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    for name, total in (("random", args.random), ("near-degenerate", args.degenerate)):
        counts: Counter[str] = Counter()
        t0 = time.perf_counter()
        for k in range(total):
            try:
                if name == "random":
                    n = int(rng.integers(4, 13))
                    layout = ("uniform", "clustered", "circle")[k % 3]
                    L = generate(n, seed=int(rng.integers(1 << 30)), layout=layout)
                    pts = [(float(x), float(y)) for x, y in L.xy]
                else:
                    pts = degenerate_family(rng, k)
                check(pts, counts)
            except Exception:  # counted and shown: a crash is what this looks for
                counts["crash"] += 1
                if counts["crash"] <= 3:
                    traceback.print_exc()
        wall = time.perf_counter() - t0
        bad = sum(
            counts[k]
            for k in ("wrong", "false alarm", "false refusal", "false acceptance", "crash")
        )
        print(
            f"{name}: {total} sets in {wall:.0f} s: "
            + ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
            + f"; {bad} bad",
            flush=True,
        )


if __name__ == "__main__":
    main()
