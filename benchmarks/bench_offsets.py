"""Do Algorithms 1-5 still terminate when beacons have static transmit offsets? (issue 15)

With offsets ``P_i`` (dB) and no temporal noise the RSS order is that of the weighted
distances ``w_i d_i``, ``w_i = 10^(-P_i / (10 gamma))``: a bisector becomes an Apollonius
circle, and a triple's "circumcenter" (where ``w_A d_A = w_B d_B = w_C d_C``) is a point
where two of those circles cross: two points, one, or none at all. Algorithm 5 stops where
the three labels are tied, so it can only stop at such a point.

For every triple of uniform sets of ``--n`` landmarks (``--seeds`` sets, the offsets drawn
from N(0, sigma_P^2) with the same seed) the robot runs Algorithm 5
(:func:`distorder.robot.strategies.paper.circumcenter`) on the polling engine with the
offsets-only sensor, from the landmark where the previous run left it, as Algorithm 7
would. A run ends by its stop condition, the tie (reached), or is stopped by its budget
(``--reach`` extents of travel: the noisy sensors' default of two would also stop runs to
the far circumcenters of nearly collinear triples) or by the engine (stuck, escape). Printed
per sigma_P: the share of triples reached, stopped, the median spread of the three
weighted distances where a run stopped (``max / min - 1``, world side: how close to a
weighted circumcenter the polling stop is), and, on the world side, the share with no
weighted circumcenter at all (two Apollonius circles that do not cross: computed in floats, a
measurement, not a decision of the system), and how often "reached" and "exists" agree.

    python benchmarks/bench_offsets.py [--n 10] [--seeds 3] [--sigmas 0,1,3,6] [--reach 20]
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import time

import numpy as np

from distorder import generate
from distorder.robot import MotionError
from distorder.robot.strategies.paper import circumcenter
from distorder.world import World
from distorder.world.engine import Budget
from distorder.world.sensors import RSSISensor


def weighted_centers(pts: np.ndarray, w: np.ndarray) -> int:
    """How many points have ``w_0 d_0 = w_1 d_1 = w_2 d_2`` (0, 1 or 2; floats).

    ``F_i(x) = w_i^2 |x - l_i|^2``; ``F_0 = F_1`` and ``F_0 = F_2`` are two circles (or
    lines): ``a |x|^2 - 2 b.x + c = 0``. A combination without ``|x|^2`` is a line; the
    answer is the number of its crossings with one of them.
    """
    w2 = w * w
    eqs = []
    for i in (1, 2):
        a = w2[0] - w2[i]
        b = w2[0] * pts[0] - w2[i] * pts[i]
        c = w2[0] * pts[0] @ pts[0] - w2[i] * pts[i] @ pts[i]
        eqs.append((a, b, c))
    (a1, b1, c1), (a2, b2, c2) = eqs
    # the line a2 (eq1) - a1 (eq2): -2 (a2 b1 - a1 b2).x + (a2 c1 - a1 c2) = 0
    nb, nc = a2 * b1 - a1 * b2, a2 * c1 - a1 * c2
    a, b, c = (a1, b1, c1) if abs(a1) >= abs(a2) else (a2, b2, c2)
    if abs(a) < 1e-12 * (abs(a1) + abs(a2) + 1e-300):  # equal weights: the ordinary center
        return 1
    # points of the line: x = p + t u, with -2 nb.p + nc = 0, u perpendicular to nb
    nn = float(nb @ nb)
    if nn == 0:
        return 0
    p = nb * (nc / (2 * nn))
    u = np.array([-nb[1], nb[0]]) / math.sqrt(nn)
    # a |p + t u|^2 - 2 b.(p + t u) + c = 0: a t^2 + 2 (a p.u - b.u) t + (a |p|^2 - 2 b.p + c)
    B = a * (p @ u) - b @ u
    C = a * (p @ p) - 2 * (b @ p) + c
    disc = B * B - a * C
    scale = max(abs(B * B), abs(a * C), 1e-300)
    if disc > 1e-12 * scale:
        return 2
    return 1 if disc > -1e-12 * scale else 0


def measure(n: int, seeds: int, sigma_p: float, gamma: float, reach: float) -> dict[str, float]:
    reached = stopped = none = agree = 0
    total = 0
    spreads: list[float] = []
    t0 = time.process_time()
    for s in range(seeds):
        L = generate(n, seed=s)
        offsets = np.random.default_rng(s).normal(0.0, sigma_p, n) if sigma_p else np.zeros(n)
        sensor = RSSISensor(gamma=gamma, offsets=tuple(float(x) for x in offsets), seed=s)
        world = World(L, sensor=sensor)
        budget = Budget(max_path=reach * world.extent)
        robot = world.robot(keep_trajectory=False, budget=budget)
        pts = L.xy
        w = 10.0 ** (-offsets / (10.0 * gamma))
        for a, b, c in itertools.combinations(range(n), 3):
            A, B, C = (L.labels[i] for i in (a, b, c))
            idx = [a, b, c]
            exists = weighted_centers(pts[idx], w[idx]) > 0
            try:
                circumcenter(robot, A, B, C)  # ended by its stop condition: the tie
                ok = True
                x, y = (float(v) for v in world.position(robot))
                wd = w[idx] * np.hypot(pts[idx, 0] - x, pts[idx, 1] - y)
                spreads.append(float(wd.max() / wd.min() - 1.0))
            except MotionError:
                ok = False
                # the next triple starts afresh, at a landmark
                robot = world.robot(A, keep_trajectory=False, budget=budget)
            total += 1
            reached += ok
            stopped += not ok
            none += not exists
            agree += ok == exists
    return {
        "sigma_p": sigma_p,
        "triples": total,
        "reached": reached / total,
        "stopped": stopped / total,
        "none": none / total,
        "agree": agree / total,
        "spread": float(np.median(spreads)) if spreads else math.nan,
        "cpu": time.process_time() - t0,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--sigmas", default="0,1,3,6", help="sigma_P values, dB")
    ap.add_argument("--gamma", type=float, default=2.5)
    ap.add_argument(
        "--reach", type=float, default=20.0, help="a run's budget of travel, in extents (20)"
    )
    args = ap.parse_args()
    print(f"load average at start: {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores)\n")
    print(
        f"Algorithm 5 on every triple, uniform n = {args.n}, seeds 0-{args.seeds - 1}, "
        f"gamma {args.gamma:g}, offsets only (no temporal noise), polling engine, "
        f"budget {args.reach:g} extents of travel a run\n"
    )
    print(
        "| σ_P | triples | reached the tie | stopped (budget, stuck) "
        "| no weighted circumcenter | reached = one exists | spread at the stop | CPU |"
    )
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for sp in (float(x) for x in args.sigmas.split(",")):
        r = measure(args.n, args.seeds, sp, args.gamma, args.reach)
        print(
            f"| {sp:g} dB | {r['triples']:,} | {r['reached']:.1%} | {r['stopped']:.1%} "
            f"| {r['none']:.1%} | {r['agree']:.1%} | {r['spread']:.2%} | {r['cpu']:.0f} s |",
            flush=True,
        )


if __name__ == "__main__":
    main()
