"""Regenerate the pictures in the README: python docs/make_figures.py

Each picture is written at the default size (at least 800 pixels on the long side).
"""

from __future__ import annotations

import math
from pathlib import Path

from distorder import learn
from distorder.viz import figure_obtuse, new_axes, plot_preimages, plot_result, save
from distorder.world.landmarks import default_landmarks, generate
from distorder.world.sensors import RSSISensor

OUT = Path(__file__).parent / "img"


def main() -> None:
    OUT.mkdir(exist_ok=True)
    save(figure_obtuse(), OUT / "algorithm4-obtuse.png")
    ax = new_axes()
    plot_preimages(generate(5, seed=3), ax)
    ax.set_title("Fig. 2: preimages of the sensor, 5 landmarks", fontsize=10)
    save(ax.figure, OUT / "preimages.png")
    L = generate(60, seed=4)
    res = learn(L, "walk")
    ax = new_axes()
    plot_result(L, res, ax)
    ax.set_title(
        f"walk: {len(res.triangles)} triangles in {res.counters['navigations']} navigations"
        f" (paper: {math.comb(len(L), 3):,})",
        fontsize=10,
    )
    save(ax.figure, OUT / "walk-result.png")
    L = default_landmarks()
    res = learn(L, "paper")
    ax = new_axes()
    plot_result(L, res, ax, patrol=["E", "H", "I", "K"], protect=["K"])
    ax.set_title("the paper's strategy, and a patrol set protecting K", fontsize=10)
    save(ax.figure, OUT / "demo-result.png")
    L = generate(30, seed=3)
    res = learn(L, "walk", sensor=RSSISensor(sigma=4.0, polls=9, seed=7))
    ax = new_axes()
    plot_result(L, res, ax)
    f1 = res.extra["scores"]["edges"]["f1"]
    ax.set_title(
        f"walk with a radio sensor (σ 4 dB, 9 polls): {len(res.triangles)} triangles learned, "
        f"edge F1 {f1:.3f}",
        fontsize=10,
    )
    save(ax.figure, OUT / "noisy-walk-result.png")


if __name__ == "__main__":
    main()
