"""What a robot learns with a noisy sensor (issue 15): edge F1 against the noise.

Prints, for uniform sets of ``--n`` landmarks (``--paper-n`` for ``paper``) and ``--seeds``
seeds (the set's seed and the sensor's): edge F1 (mean and standard deviation), navigations
and path length, against the RSSI noise ``sigma`` (dB) for polls K = 1, 9, 25 (K polls at
a point ordered by their median, and a moving window of K readings while moving: K = 1 is
the unfiltered sensor); the same against ``p`` for the flip sensor; and, for static
transmit offsets ``sigma_P`` (dB), F1 against the Delaunay graph and against the
multiplicatively weighted dual (a raster of 600 x 600 pixels,
:func:`distorder.world.scores.weighted_dual_edges`). Every run ends (the noisy runs'
budgets); the same arguments print the same numbers.

``--only`` runs some sections (``walk``, ``paper``: the RSSI rows of one strategy; ``flip``;
``offsets``), so that two processes can share the work; ``--json F`` writes the rows,
``--plot PNG --merge A.json B.json ...`` draws F1 against sigma from such files (and from
this run's rows; of rows measured twice, the later) and ``--table`` prints the README's
tables from them; with ``--only ""`` nothing else runs.

Usage: ``python benchmarks/bench_noise.py [--seeds 10] [--n 30] [--paper-n 12] [--quick]
[--only walk,paper,flip,offsets] [--json rows.json] [--plot docs/img/noise-f1.png]``
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from distorder import generate, learn
from distorder.world.scores import edges_of_triangles, score, weighted_dual_edges
from distorder.world.sensors import FlipSensor, RSSISensor, Sensor

Run = tuple[float, int, float]
SECTIONS = ("walk", "paper", "flip", "offsets")


def _row(label: str, runs: list[Run]) -> str:
    f1 = [r[0] for r in runs]
    sd = statistics.pstdev(f1) if len(f1) > 1 else 0.0
    nav = statistics.mean(r[1] for r in runs)
    path = statistics.mean(r[2] for r in runs)
    mean = statistics.mean(f1)
    return f"| {label} | {mean:.3f} ± {sd:.3f} | {min(f1):.3f} | {nav:.0f} | {path:.1f} |"


def _runs(strategy: str, n: int, seeds: int, make: Callable[[int], Sensor]) -> list[Run]:
    out = []
    for s in range(seeds):
        res = learn(generate(n, seed=s), strategy, sensor=make(s))
        out.append(
            (res.extra["scores"]["edges"]["f1"], res.counters["navigations"], res.path_length)
        )
    return out


HEAD = "| run | edge F1 (mean ± sd) | min F1 | navigations | path length |\n|---|---|---|---|---|"


def plot(rows: list[dict[str, Any]], path: str) -> None:
    """Edge F1 (mean, with the spread as a band) against sigma, one line per strategy and
    K, from the RSSI rows (of rows measured twice, the later)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    last = {(r["strategy"], r["n"], r["K"], r["sigma"]): r for r in rows if r["kind"] == "rssi"}
    rows = list(last.values())  # a row measured again (a later file, or this run) wins
    fig, ax = plt.subplots(figsize=(8.0, 5.0), dpi=120)  # 960 x 600 pixels
    keys = sorted({(r["strategy"], r["n"], r["K"]) for r in rows})
    for strategy, n, K in keys:
        pts = sorted(
            (r["sigma"], r["f1"], r["sd"])
            for r in rows
            if r["kind"] == "rssi" and (r["strategy"], r["n"], r["K"]) == (strategy, n, K)
        )
        x = [p[0] for p in pts]
        m = np.array([p[1] for p in pts])
        sd = np.array([p[2] for p in pts])
        style = "-" if strategy == "walk" else "--"
        colour = {1: "0.45", 9: "#1565c0", 25: "#2e7d32"}.get(K)
        (line,) = ax.plot(
            x,
            m,
            style,
            color=colour,
            marker="o" if strategy == "walk" else "s",
            label=f"{strategy} n={n} K={K}" + (" (unfiltered)" if K == 1 else ""),
        )
        ax.fill_between(x, m - sd, np.minimum(m + sd, 1.0), color=line.get_color(), alpha=0.12)
    ax.plot([1, 4], [0.98, 0.90], "k*", markersize=10, label="targets (filtered walk)")
    ax.set_xlabel("RSSI noise σ (dB) per poll")
    ax.set_ylabel("edge F1 (mean ± sd over seeds)")
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title("What the robot learns with a noisy radio sensor (uniform sets)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def table(rows: list[dict[str, Any]]) -> str:
    """The README's tables from rows: edge F1 (mean ± sd) against sigma per strategy and K,
    navigations against sigma, F1 against p (flip), and the offsets (later rows win)."""
    last: dict[tuple[Any, ...], dict[str, Any]] = {}
    for r in rows:
        key = tuple(r.get(k) for k in ("kind", "strategy", "n", "K", "sigma", "p", "sigma_P"))
        last[key] = r
    rs = list(last.values())
    out = []
    rssi = [r for r in rs if r["kind"] == "rssi"]
    sig = sorted({r["sigma"] for r in rssi})
    lines = sorted({(r["strategy"] != "walk", r["strategy"], r["n"], r["K"]) for r in rssi})
    if rssi:
        head = " | ".join(f"σ = {s:g} dB" if i == 0 else f"{s:g}" for i, s in enumerate(sig))
        out += [
            f"| edge F1 | {head} | navigations at σ = 0, 4 |",
            "|---|" + "---:|" * (len(sig) + 1),
        ]
        for _, st, n, K in lines:
            cell = {r["sigma"]: r for r in rssi if (r["strategy"], r["n"], r["K"]) == (st, n, K)}
            f1 = " | ".join(
                f"{cell[s]['f1']:.3f} ± {cell[s]['sd']:.3f}" if s in cell else "" for s in sig
            )
            nav = " / ".join(f"{cell[s]['navigations']:.0f}" for s in (0.0, 4.0) if s in cell)
            name = f"{st}, n = {n}, K = {K}" + (" (unfiltered)" if K == 1 else "")
            out.append(f"| {name} | {f1} | {nav} |")
    flip = [r for r in rs if r["kind"] == "flip"]
    if flip:
        ps = sorted({r["p"] for r in flip})
        out += ["", "| flip, K = 9 | " + " | ".join(f"p = {p:g}" for p in ps) + " |"]
        out.append("|---|" + "---:|" * len(ps))
        for st, n in sorted({(r["strategy"], r["n"]) for r in flip}, reverse=True):
            cell = {r["p"]: r for r in flip if (r["strategy"], r["n"]) == (st, n)}
            vals = " | ".join(f"{cell[p]['f1']:.3f} ± {cell[p]['sd']:.3f}" for p in ps)
            out.append(f"| {st}, n = {n} | {vals} |")
    off = sorted((r for r in rs if r["kind"] == "offsets"), key=lambda r: r["sigma_P"])
    if off:
        out += ["", "| static offsets σ_P (walk, n = 30) | F1 vs Delaunay | F1 vs weighted dual |"]
        out.append("|---|---:|---:|")
        for r in off:
            d, w = r["f1"], r["f1_dual"]
            out.append(
                f"| {r['sigma_P']:g} dB | {statistics.mean(d):.3f} ± {statistics.pstdev(d):.3f} "
                f"| {statistics.mean(w):.3f} ± {statistics.pstdev(w):.3f} |"
            )
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--n", type=int, default=30)
    ap.add_argument("--paper-n", type=int, default=12)
    ap.add_argument("--quick", action="store_true", help="K = 9 only, fewer rows")
    ap.add_argument("--only", default=",".join(SECTIONS), help="sections, comma-separated")
    ap.add_argument("--sigmas", default="0,1,2,4,8", help="the RSSI sigmas, dB, comma-separated")
    ap.add_argument("--json", help="write the rows to this JSON file")
    ap.add_argument("--plot", help="draw F1 against sigma to this PNG")
    ap.add_argument("--merge", nargs="*", default=[], help="JSON rows of other runs to plot")
    ap.add_argument("--table", action="store_true", help="print the README's tables")
    a = ap.parse_args()
    only = set(a.only.split(",")) if a.only else set()
    if not only <= set(SECTIONS):
        ap.error(f"--only takes {', '.join(SECTIONS)}")
    t0 = time.process_time()
    rows: list[dict[str, Any]] = []

    def keep(kind: str, runs: list[Run], **what: Any) -> None:
        f1 = [r[0] for r in runs]
        rows.append(
            {
                "kind": kind,
                **what,
                "f1": statistics.mean(f1),
                "sd": statistics.pstdev(f1),
                "min": min(f1),
                "navigations": statistics.mean(r[1] for r in runs),
                "path": statistics.mean(r[2] for r in runs),
            }
        )

    sigmas = [float(x) for x in a.sigmas.split(",")]
    Ks = [9] if a.quick else [1, 9, 25]
    strategies = [(s, n) for s, n in (("walk", a.n), ("paper", a.paper_n)) if s in only]
    if strategies:
        print(f"## RSSI sensor (gamma 2.5), uniform sets, {a.seeds} seeds\n\n{HEAD}")
    for strategy, n in strategies:
        for K in Ks:
            for sg in sigmas:
                runs = _runs(
                    strategy,
                    n,
                    a.seeds,
                    lambda s, sg=sg, K=K: RSSISensor(sigma=sg, polls=K, seed=s),
                )
                keep("rssi", runs, strategy=strategy, n=n, K=K, sigma=sg)
                print(_row(f"{strategy} n={n} K={K} σ={sg:g} dB", runs), flush=True)
    if "flip" in only:
        print(f"\n## flip sensor\n\n{HEAD}")
        for strategy, n in (("walk", a.n), ("paper", a.paper_n)):
            for p in [0.0, 0.05, 0.1, 0.3]:
                runs = _runs(strategy, n, a.seeds, lambda s, p=p: FlipSensor(p=p, polls=9, seed=s))
                keep("flip", runs, strategy=strategy, n=n, K=9, p=p)
                print(_row(f"{strategy} n={n} K=9 p={p:g}", runs), flush=True)
    if "offsets" in only:
        print("\n## static offsets (no temporal noise), walk\n")
        print("| σ_P dB | F1 vs Delaunay | F1 vs weighted dual (raster 600²) |\n|---|---|---|")
        for sp in [0.0, 1.0, 3.0, 6.0]:
            fd, fw = [], []
            for s in range(a.seeds):
                L = generate(a.n, seed=s)
                res = learn(L, "walk", sensor=RSSISensor(offset_sigma=sp, seed=s))
                fd.append(res.extra["scores"]["edges"]["f1"])
                P = np.random.default_rng(s).normal(0.0, sp, a.n) if sp > 0 else np.zeros(a.n)
                dual = weighted_dual_edges(L, P.tolist(), 2.5, pixels=600)
                fw.append(score(edges_of_triangles(res.triangles), dual).f1)
            rows.append({"kind": "offsets", "sigma_P": sp, "f1": fd, "f1_dual": fw})
            print(
                f"| {sp:g} | {statistics.mean(fd):.3f} ± {statistics.pstdev(fd):.3f} "
                f"| {statistics.mean(fw):.3f} ± {statistics.pstdev(fw):.3f} |",
                flush=True,
            )
    if only:
        print(f"\nCPU time {time.process_time() - t0:.0f} s")
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1))
    merged = [r for f in a.merge for r in json.loads(Path(f).read_text())] + rows
    if a.table:
        print(table(merged))
    if a.plot:
        plot(merged, a.plot)
        print(f"wrote {a.plot}")


if __name__ == "__main__":
    main()
