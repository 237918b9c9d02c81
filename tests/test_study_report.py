"""The study report's plots: a title that credits a setting only to the curves that have
it, curves that meet drawn apart, PNGs large enough to read."""

from __future__ import annotations

import io

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

from distorder.study.report import _png, figures

NAN = float("nan")


def _rows(curves, sizes=(10, 20, 40), per_triangle=None):
    """Rows of a study: one curve per dict of parameters, two seeds at each n."""
    out = []
    for c, params in enumerate(curves):
        for n in sizes:
            for seed in (1, 2):
                nav = (per_triangle or (lambda c, n, s: 2 + c + s / 10))(c, n, seed)
                out.append(
                    {"run_id": f"{c}-{n}-{seed}", "strategy": "walk", "n": n, "seed": seed}
                    | params
                    | {"triangles": n, "navigations": nav * n, "path_length": 3.0 * n}
                    | {"path_bound": 1.0 * n, "wall_time": 0.01 * n, "correct": True}
                    | {"f1": 1.0, "error": None}
                )
    return pd.DataFrame(out)


EXACT = {"engine": "exact", "sensor": "exact", "votes": NAN, "gamma": NAN, "d0": NAN}
FLIP = {"engine": "polling", "sensor": "flip", "votes": 5.0, "gamma": NAN, "d0": NAN}
RSSI = {"engine": "polling", "sensor": "rssi", "votes": 5.0, "gamma": 2.5, "d0": 1.0}


def test_the_title_credits_a_setting_only_to_the_curves_that_have_it():
    figs = figures(_rows([EXACT, FLIP, RSSI]))
    for name in ("per_triangle", "wall_time"):
        (ax,) = figs[name].axes
        lines = ax.get_title().split("\n")
        said = [line for line in lines if "gamma" in line or "votes" in line]
        assert said, lines
        for line in said:  # each says whose it is; the exact sensor has neither
            if "gamma" in line:
                assert line.startswith("sensor rssi: ") and "votes" not in line, line
                assert "d0 1" in line
            else:
                assert line.startswith("polling: ") and "votes 5" in line, line
        legend = [t.get_text() for t in figs[name].legends[0].get_texts()]
        assert not any("gamma" in t or "votes" in t for t in legend), legend


def test_curves_that_meet_are_drawn_apart_and_keep_their_data():
    same = lambda c, n, s: 2.0  # noqa: E731  every curve at 2 navigations a triangle
    fig = figures(_rows([EXACT, FLIP, RSSI], per_triangle=same))["per_triangle"]
    (ax,) = fig.axes
    FigureCanvasAgg(fig).draw()
    lines = ax.get_lines()
    assert len(lines) == 3
    for line in lines:  # the data as measured
        assert list(line.get_xdata()) == [10, 20, 40]
        assert list(line.get_ydata()) == [2.0, 2.0, 2.0]
    # on the page, the markers of the three curves at each n are apart by a few pixels
    where = [line.get_transform().transform(line.get_xydata()) for line in lines]
    for k in range(3):
        xs = sorted(float(p[k, 0]) for p in where)
        assert min(np.diff(xs)) >= 4, xs
        assert max(xs) - min(xs) <= 60, xs
    assert "drawn a little aside" in ax.get_title()
    # curves apart everywhere are drawn where they are
    fig = figures(_rows([EXACT, FLIP, RSSI]))["per_triangle"]
    (ax,) = fig.axes
    FigureCanvasAgg(fig).draw()
    for line in ax.get_lines():
        drawn = line.get_transform().transform(line.get_xydata())
        assert np.allclose(drawn, ax.transData.transform(line.get_xydata()))
    assert "aside" not in ax.get_title()


def test_the_pngs_are_large_and_their_text_legible():
    for name, fig in figures(_rows([EXACT, FLIP, RSSI])).items():
        img = Image.open(io.BytesIO(_png(fig)))
        assert img.size[0] >= 900 and img.size[1] >= 550, (name, img.size)
        # measured as drawn at the PNG's resolution: a capital's height in pixels
        dpi = img.size[0] / fig.get_size_inches()[0]
        fig.set_dpi(dpi)
        FigureCanvasAgg(fig).draw()
        r = fig.canvas.get_renderer()
        (ax,) = fig.axes
        texts = [*fig.legends[0].get_texts(), ax.xaxis.label, *ax.get_xticklabels()]
        for t in texts:
            if t.get_text():
                height = t.get_window_extent(r).height
                assert height >= 13, (name, t.get_text(), height)  # 7 points were 10 px
