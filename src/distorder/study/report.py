"""The report of a study: plots and a table of aggregated numbers in one HTML file.

The plots answer a study's usual questions: navigations per Delaunay triangle against
``n`` (by strategy, layout and every other parameter that varies; the band is the spread
over seeds), the path length over the circumcenter MST (the common yardstick, a lower
bound for a strategy that visits every Delaunay circumcenter), the wall time against ``n``
on log-log axes with fitted slopes and the share of correct results against ``n`` (when ``n``
varies), and the F1 score of the learned edges against each real-valued parameter with two
values or more (sensor noise ``sigma`` or ``p``, the polling step ``delta``) and each
integer one with three or more, with how many runs failed in each curve's label; a report
without plots says why (:func:`absent`). Images are embedded as base64 PNG: the file needs
nothing else. The table groups the runs that differ only by seed; its ``per triangle`` is
total navigations over total triangles. The rows are those the study counts
(:func:`~distorder.study.store.read_results`: each run once); the title and description
are the ``[study]`` table's.

Examples
--------
>>> import pandas as pd
>>> df = pd.DataFrame({"run_id": ["a", "b"], "strategy": ["walk"] * 2, "n": [10, 10],
...     "seed": [1, 2], "navigations": [30, 36], "triangles": [11, 13], "error": [None] * 2})
>>> aggregate(df)[["strategy", "n", "runs", "per triangle"]].to_dict("records")
[{'strategy': 'walk', 'n': 10, 'runs': 2, 'per triangle': 2.75}]
"""

from __future__ import annotations

import base64
import html
import io
import textwrap
from collections.abc import Container
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter, NullLocator
from matplotlib.transforms import offset_copy

from .._words import many
from .spec import StudyError, parameter_columns
from .store import RESULT_COLUMNS, read_results, studies

__all__ = [
    "REPLICATES",
    "Written",
    "absent",
    "aggregate",
    "figures",
    "load_results",
    "noise_axes",
    "parameters",
    "render",
    "write_report",
]


def load_results(directory: str | Path) -> pd.DataFrame:
    """The rows of the study in ``directory``, each run once, as the study counts them
    (:func:`~distorder.study.store.read_results`)."""
    d = Path(directory)
    if not d.is_dir() or not any(d.glob("part-*.parquet")):
        raise StudyError(f"{directory}: no study results there")
    return read_results(d).to_pandas()


def parameters(df: pd.DataFrame) -> list[str]:
    """The parameter columns of the rows: all but ``run_id`` and the measurements."""
    return [c for c in df.columns if c != "run_id" and c not in RESULT_COLUMNS]


#: The parameters that only replicate a run (another draw of the same experiment).
REPLICATES = ("seed", "sensor_seed")


def _series(df: pd.DataFrame, *, besides: tuple[str, ...] = ("n",)) -> list[str]:
    """The parameters (other than ``besides`` and the seeds) that vary among the rows:
    one curve per combination."""
    keys = [c for c in parameters(df) if c not in (*besides, *REPLICATES)]
    varying = [c for c in keys if df[c].nunique(dropna=False) > 1]
    return varying or ["strategy"]


def noise_axes(df: pd.DataFrame) -> list[str]:
    """The numeric parameters (other than ``n`` and the seeds) that are the x axis of an
    F1 plot: a real-valued one (a study's ``float64`` column: sensor noise ``sigma`` or
    ``p``, a polling step) with two values or more, an integer one (``polls``) with three
    or more (with two it is a curve each).

    Examples
    --------
    >>> noise_axes(pd.DataFrame({"run_id": list("abc"), "n": [20] * 3, "seed": [1, 2, 3],
    ...     "sigma": [0.0, 4.0, 4.0], "polls": [1, 9, 9], "error": [None] * 3}))
    ['sigma']
    """
    kinds = parameter_columns()
    return [
        c
        for c in parameters(df)
        if c not in ("n", *REPLICATES)
        and pd.api.types.is_numeric_dtype(df[c])
        and df[c].nunique() >= (2 if kinds.get(c) == "float64" else 3)
    ]


def absent(df: pd.DataFrame) -> str | None:
    """Why the report of these rows has no plot (``None`` if it has one).

    Examples
    --------
    >>> print(absent(pd.DataFrame({"run_id": ["a"], "n": [20], "seed": [1], "sigma": [1.0],
    ...     "error": [None]})))
    no plots: n takes one value (20), and no noise parameter (sigma, p, delta, ...) takes two ...
    """
    ok = df[df["error"].isna()]
    if ok.empty:
        return "no plots: no run succeeded (see the errors)"
    if ok["n"].nunique() >= 2 or noise_axes(df):
        return None
    return (
        f"no plots: n takes one value ({ok['n'].iloc[0]}), and no noise parameter "
        "(sigma, p, delta, ...) takes two or more"
    )


def _label(keys: list[str], values: Any, shown: Container[str] | None = None) -> str:
    """A curve's legend entry: its values of ``keys`` (those in ``shown``, default all),
    numbers as written (``polls 9``, not ``polls 9.0``), a missing value left out.

    Examples
    --------
    >>> _label(["strategy", "polls", "sigma"], ("walk", 9.0, 0.5))
    'walk, polls 9, sigma 0.5'
    """
    vals = values if isinstance(values, tuple) else (values,)
    return ", ".join(
        f"{v}" if k in ("strategy", "layout", "landmarks", "engine") else f"{k} {_value(v)}"
        for k, v in zip(keys, vals, strict=True)
        if not pd.isna(v) and (shown is None or k in shown)
    )


def _value(v: Any) -> str:
    """A parameter's value as written: a whole float as an integer, another as Python
    writes it (the shortest that reads back the same: two values never look alike).

    >>> _value(9.0), _value(0.1000001), _value("walk")
    ('9', '0.1000001', 'walk')
    """
    if isinstance(v, float) and v.is_integer():
        return f"{int(v)}"
    return f"{v}"


def _telling(keys: list[str], groups: list[tuple[Any, ...]]) -> list[str]:
    """The keys worth a word in the legend: those whose values (missing ones aside) differ
    among the curves; all keys if fewer would leave two curves with one entry.

    Examples
    --------
    >>> nan = float("nan")
    >>> _telling(["engine", "gamma"], [("exact", nan), ("polling", 2.5)])
    ['engine']
    """
    telling = [
        k for i, k in enumerate(keys) if len({g[i] for g in groups if not pd.isna(g[i])}) > 1
    ] or keys[:1]
    labels = [_label(keys, g, telling) for g in groups]
    return telling if len(set(labels)) == len(labels) else keys


def aggregate(df: pd.DataFrame) -> pd.DataFrame:
    """One row per combination of parameters other than the seed: runs, errors, share
    correct, mean F1 of the edges, mean triangles and navigations, navigations per
    triangle (their totals' ratio), mean path over bound, mean wall time and the largest
    rise of a worker's peak memory."""
    keys = [c for c in parameters(df) if c not in REPLICATES and df[c].notna().any()]
    ok = df[df["error"].isna()].copy()
    for col in ("correct", "f1", "path_length", "path_bound", "wall_time", "peak_memory"):
        if col not in ok:
            ok[col] = np.nan
    ok["ratio"] = ok["path_length"] / ok["path_bound"]
    runs = df.groupby(keys, dropna=False, sort=True).agg(
        runs=("run_id", "size"), errors=("error", lambda e: int(e.notna().sum()))
    )
    good = ok.groupby(keys, dropna=False, sort=True).agg(
        **{
            "correct": ("correct", "mean"),
            "F1": ("f1", "mean"),
            "triangles": ("triangles", "mean"),
            "navigations": ("navigations", "mean"),
            "nav_sum": ("navigations", "sum"),
            "tri_sum": ("triangles", "sum"),
            "path / circumcenter MST": ("ratio", "mean"),
            "wall time (s)": ("wall_time", "mean"),
            "peak memory rise (MB)": ("peak_memory", lambda m: m.max() / 2**20),
        }
    )
    good["per triangle"] = good.pop("nav_sum") / good.pop("tri_sum").replace(0, np.nan)
    out = runs.join(good, how="left").reset_index()
    order = [*keys, "runs", "errors", "correct", "F1", "triangles", "navigations", "per triangle"]
    return out[order + [c for c in out.columns if c not in order]]


FIGSIZE = (8.0, 5.0)
"""A plot's size in inches before its legend (which adds a row for every line of it)."""
DPI = 120
"""The pixels per inch of the report's PNGs: 960 pixels wide, and a legend entry's 9
points are 15 pixels (at 6.4 inches, 100 dpi and 7 points they were 640 and 10)."""
FONTS = {"title": 11.0, "label": 10.0, "ticks": 9.0, "legend": 9.0}
"""The font sizes of a plot, in points."""
ASIDE = "(where curves meet, each is drawn a little aside)"
"""The title's last line where curves are drawn aside (:func:`_nudge`)."""
TITLE_WIDTH = 90
"""The most characters of a line of a plot's title (about the width of the plot)."""


def _fig(title: str, xlabel: str, ylabel: str) -> tuple[Figure, Any]:
    fig = Figure(figsize=FIGSIZE, dpi=DPI, layout="constrained")
    ax = fig.add_subplot()
    ax.set_title(title, fontsize=FONTS["title"])
    ax.set_xlabel(xlabel, fontsize=FONTS["label"])
    ax.set_ylabel(ylabel, fontsize=FONTS["label"])
    ax.tick_params(labelsize=FONTS["ticks"])
    ax.tick_params(which="minor", labelsize=FONTS["ticks"])
    ax.grid(True, alpha=0.3)
    return fig, ax


#: The x labels of the sensors' noise parameters (others are labelled by their name).
UNITS = {
    "sigma": "sigma: RSSI noise per poll (dB)",
    "offset_sigma": "offset_sigma: static transmit offsets (dB)",
    "p": "p: probability of swapping each adjacent pair per poll",
    "delta": "delta: the polling engine's travel between polls",
}
MARKERS = "osD^vP*X"  # one per curve, so curves that coincide all stay visible
GAP = 4.0
"""The points between neighbouring curves drawn aside where curves meet (:func:`_nudge`)."""


def _log(ax: Any, *axes: str, ticks: Any = ()) -> None:
    """Log scales on ``axes`` ("x", "y") labelled in plain numbers (1, 2, 5, 10, 20, ...),
    not powers of ten; on x, a tick at each of a few values measured (``ticks``)."""
    plain = FuncFormatter(lambda v, _: f"{v:g}")
    some = FuncFormatter(lambda v, _: f"{v:g}" if f"{v:.0e}"[0] in "25" else "")
    for name in axes:
        getattr(ax, f"set_{name}scale")("log")
        axis = getattr(ax, f"{name}axis")
        axis.set_major_formatter(plain)
        axis.set_minor_formatter(some)
    if "x" in axes:  # a few sizes measured: a tick at each (8 and 12 had none, only 10)
        xs = sorted({float(v) for v in ticks})
        if 2 <= len(xs) <= 12:
            ax.set_xticks(xs)
            ax.xaxis.set_minor_locator(NullLocator())


def _band(
    ax: Any, df: pd.DataFrame, y: pd.Series, keys: list[str], x: str = "n", failed: Any = None
) -> None:
    """Per curve: the mean of ``y`` over seeds against ``x``, shaded from min to max; a
    curve with failed runs (``failed``: their rows) says how many in its label. Entries
    and title as :func:`_entries` writes them; where curves meet at a point, each is
    drawn a little aside (:func:`_nudge`), and the title says so."""
    data = df.assign(_y=y).dropna(subset=["_y"])
    lost = {} if failed is None else failed.groupby(keys, dropna=False).size().to_dict()
    groups = data.groupby(keys, dropna=False, sort=True)
    labels = _entries(ax, keys, [v for v, _ in groups])
    means = [g.groupby(x)["_y"].agg(["mean", "min", "max"]).sort_index() for _, g in groups]
    nudge = _nudge([s["mean"] for s in means])
    if nudge:
        ax.set_title(f"{ax.get_title()}\n{ASIDE}")
    for i, ((vals, _), s) in enumerate(zip(groups, means, strict=True)):
        label = labels[i]
        one = vals[0] if isinstance(vals, tuple) and len(keys) == 1 else vals
        k = lost.get(one, 0) if lost else 0
        if k:
            label += f" ({k} failed)"
        style = {"marker": MARKERS[i % len(MARKERS)], "ms": 6, "mfc": "none"}
        if nudge:
            style["transform"] = _aside(ax, nudge[i])
        (line,) = ax.plot(s.index, s["mean"], label=label, **style)
        band = {"transform": style["transform"]} if nudge else {}
        ax.fill_between(s.index, s["min"], s["max"], color=line.get_color(), alpha=0.2, **band)
        for col in ("min", "max"):  # drawn aside, the data do not set the limits by themselves
            _limits(ax, s.index, s[col])


def _entries(ax: Any, keys: list[str], groups: list[Any]) -> list[str]:
    """The curves' legend entries: what tells them apart (:func:`_telling`), plus the
    settings of a curve that :func:`_shared` could not say in the title; and the title
    gets what the entries leave out (:func:`_shared`), a line each."""
    values = [v if isinstance(v, tuple) else (v,) for v in groups]
    shown = _telling(keys, values)
    words, aside = _shared(keys, values, shown)
    if words:  # a line each, none wider than the plot
        lines = [w for said in words for w in textwrap.wrap(said, TITLE_WIDTH)]
        ax.set_title("\n".join([ax.get_title(), *lines]))
    labels = []
    for v, extra in zip(values, aside, strict=True):
        label = _label(keys, v, shown)
        if extra:  # settings of this curve alone that no curve differs in
            label += ", " + _label(extra, tuple(v[keys.index(k)] for k in extra))
        labels.append(label)
    return labels


def _nudge(curves: list[pd.Series]) -> list[float]:
    """How far aside (in points, along x) each curve is drawn so that none hides another
    where they meet (the same mean at the same x, to 1% of the plot's height): the curves
    spread evenly about their true place, :data:`GAP` points between neighbours (24 in
    all at most); none (``[]``) where no two curves meet. The data stay as measured
    (:func:`_aside` moves the drawing only).

    Examples
    --------
    >>> a = pd.Series([1.0, 2.0], index=[10.0, 20.0])
    >>> _nudge([a, a.copy(), a + 1])
    [-4.0, 0.0, 4.0]
    >>> _nudge([a, a + 1])
    []
    """
    if len(curves) < 2:
        return []
    ys = pd.concat(curves)
    tol = 0.01 * (float(ys.max() - ys.min()) or 1.0)
    meet = any(
        abs(float(a[i]) - float(b[i])) <= tol
        for j, a in enumerate(curves)
        for b in curves[j + 1 :]
        for i in a.index.intersection(b.index)
    )
    if not meet:
        return []
    gap = min(GAP, 24.0 / (len(curves) - 1))
    mid = (len(curves) - 1) / 2
    return [gap * (i - mid) for i in range(len(curves))]


def _aside(ax: Any, points: float) -> Any:
    """The axes' data transform, moved ``points`` to the right on the page."""
    fig = ax.get_figure(root=True)
    return offset_copy(ax.transData, fig=fig, x=points, y=0.0, units="points")


def _limits(ax: Any, x: Any, y: Any) -> None:
    """The axes' limits take in these data points (lines drawn aside, :func:`_aside`, are
    not counted by matplotlib)."""
    ax.update_datalim(np.column_stack([np.asarray(x, float), np.asarray(y, float)]))
    ax.autoscale_view()


def _shared(
    keys: list[str], values: list[tuple[Any, ...]], shown: list[str]
) -> tuple[list[str], list[list[str]]]:
    """What the curves' entries leave out (the keys not ``shown``, each with one value
    wherever it is set), for the title: those every curve has, then by the curves that
    have them (the most curves first), named by the values of a shown key that only they have
    (``sensor rssi: gamma 2.5``). Settings whose curves no such value names go into those
    curves' own entries (the second list, a list of keys for each curve).

    Examples
    --------
    >>> nan = float("nan")
    >>> keys = ["sensor", "gamma", "votes"]
    >>> _shared(keys, [("exact", nan, nan), ("flip", nan, 5.0), ("rssi", 2.5, 5.0)], ["sensor"])
    (['sensor flip, rssi: votes 5', 'sensor rssi: gamma 2.5'], [[], [], []])
    """
    aside: list[list[str]] = [[] for _ in values]
    by_curves: dict[tuple[int, ...], list[tuple[str, Any]]] = {}
    for i, k in enumerate(keys):
        if k in shown:
            continue
        where = tuple(j for j, v in enumerate(values) if not pd.isna(v[i]))
        if where:
            by_curves.setdefault(where, []).append((k, values[where[0]][i]))
    words = []
    for where, said in sorted(by_curves.items(), key=lambda w: -len(w[0])):
        text = _label([k for k, _ in said], tuple(v for _, v in said))
        if len(where) == len(values):
            words.append(text)
            continue
        name = _naming(keys, values, shown, set(where))
        if name is None:
            for j in where:
                aside[j] += [k for k, _ in said]
        else:
            words.append(f"{name}: {text}")
    return words, aside


def _naming(
    keys: list[str], values: list[tuple[Any, ...]], shown: list[str], where: set[int]
) -> str | None:
    """The values of one shown key that exactly the curves ``where`` have, in words
    (``sensor rssi``, ``sensor flip, rssi``), or None."""
    for k in shown:
        i = keys.index(k)
        inside = {values[j][i] for j in where}
        outside = {values[j][i] for j in range(len(values)) if j not in where}
        if any(pd.isna(v) for v in inside) or inside & outside:
            continue
        vals = sorted(map(_value, inside))
        if k in ("strategy", "layout", "landmarks", "engine"):
            return ", ".join(vals)
        return f"{k} {', '.join(vals)}"
    return None


def figures(df: pd.DataFrame) -> dict[str, Figure]:
    """The report's plots, by file name (without ``.png``): against ``n`` when it takes
    two values or more, and the F1 score against each of :func:`noise_axes`."""
    ok = df[df["error"].isna()]
    out: dict[str, Figure] = {}
    if ok.empty:
        return out
    if ok["n"].nunique() >= 2:
        keys = _series(df)
        _against_n(ok, keys, out)
    for x in noise_axes(df):
        sub = df[df[x].notna()]
        keys = _series(sub, besides=("n", x))
        shared = [
            c
            for c in ("strategy", "layout", "sensor", "n")
            if c in sub and sub[c].notna().all() and sub[c].nunique() == 1
        ]
        fixed = ", ".join(f"{c} {sub[c].iloc[0]}" for c in shared)
        fig, ax = _fig(
            f"F1 of the learned Delaunay edges against {x} (band: spread over seeds)"
            + (f"\n{fixed}" if fixed else ""),
            UNITS.get(x, x),
            "F1 (edges)",
        )
        good = sub[sub["error"].isna()]
        _band(ax, good, good["f1"], keys, x=x, failed=sub[sub["error"].notna()])
        ax.set_ylim(-0.05, 1.05)
        out[f"f1_{x}"] = fig
    for fig in out.values():  # the legend below the axes, never over the data
        for ax in fig.axes:
            handles, labels = ax.get_legend_handles_labels()
            if handles:
                cols = 2 if len(labels) > 3 and max(map(len, labels)) < 40 else 1
                rows = -(-len(labels) // cols)
                width, height = fig.get_size_inches()
                fig.set_size_inches(width, height + 0.21 * rows + 0.25)
                fig.legend(
                    handles,
                    labels,
                    loc="outside lower center",
                    ncols=cols,
                    fontsize=FONTS["legend"],
                )
    return out


def _against_n(ok: pd.DataFrame, keys: list[str], out: dict[str, Figure]) -> None:
    """The plots against ``n`` (log axes): navigations per triangle, path over its bound,
    wall time with fitted slopes, and the share of correct results."""
    sizes = ok["n"].unique()
    fig, ax = _fig(
        "navigations per Delaunay triangle (band: spread over seeds)", "n", "navigations / triangle"
    )
    _band(ax, ok, ok["navigations"] / ok["triangles"], keys)
    _log(ax, "x", "y", ticks=sizes)
    out["per_triangle"] = fig
    fig, ax = _fig(
        "path length over the circumcenter MST (band: spread over seeds)",
        "n",
        "path / circumcenter MST",
    )
    _band(ax, ok, ok["path_length"] / ok["path_bound"].where(ok["path_bound"] > 0), keys)
    _log(ax, "x", "y", ticks=sizes)
    out["path_ratio"] = fig
    fig, ax = _fig(
        "wall time of the strategy (dots: runs; dashed: fit of the means, log-log)",
        "n",
        "wall time (s)",
    )
    groups = ok[ok["wall_time"] > 0].groupby(keys, dropna=False, sort=True)
    labels = _entries(ax, keys, [v for v, _ in groups])
    means = [g.groupby("n")["wall_time"].mean().sort_index() for _, g in groups]
    nudge = _nudge(means)
    if nudge:
        ax.set_title(f"{ax.get_title()}\n{ASIDE}")
    for i, ((_, g), s) in enumerate(zip(groups, means, strict=True)):
        label = labels[i]
        x = s.index.to_numpy(float)
        fit = np.polyfit(np.log(x), np.log(s.to_numpy(float)), 1) if len(s) >= 2 else None
        if fit is not None:
            label += f": slope {fit[0]:.2f}"
        aside = {"transform": _aside(ax, nudge[i])} if nudge else {}
        (dots,) = ax.plot(
            g["n"],
            g["wall_time"],
            MARKERS[i % len(MARKERS)],
            ms=4,
            mfc="none",
            label=label,
            **aside,
        )
        _limits(ax, g["n"], g["wall_time"])
        if fit is not None:
            ax.plot(x, np.exp(np.polyval(fit, np.log(x))), "--", lw=1, color=dots.get_color())
    _log(ax, "x", "y", ticks=sizes)
    out["wall_time"] = fig
    fig, ax = _fig("share of correct results against n", "n", "correct")
    _band(ax, ok, ok["correct"].astype(float), keys)
    _log(ax, "x", ticks=sizes)
    ax.set_ylim(-0.05, 1.05)
    out["correct_n"] = fig


def _png(fig: Figure) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return buf.getvalue()


def _number(v: float) -> str:
    """A table cell: four significant digits, or whole with thousands separators from
    10,000 up (never ``1.6e+05``).

    Examples
    --------
    >>> _number(161700.0), _number(2.4567), _number(0.0123456)
    ('161,700', '2.457', '0.01235')
    """
    return f"{v:,.0f}" if abs(v) >= 1e4 else f"{v:.4g}"


def render(
    df: pd.DataFrame,
    title: str,
    images: dict[str, bytes],
    *,
    description: str | None = None,
    notes: tuple[str, ...] = (),
) -> str:
    """The report as one self-contained HTML page (images inline, no external URL): the
    ``title``, the study's ``description`` and ``notes`` (why a plot is absent) under it;
    the parameters every run shares are said once, above the table, not in a column each."""
    agg = aggregate(df)
    same = [c for c in parameters(df) if c in agg and len(agg) > 1 and agg[c].nunique() == 1]
    same = [c for c in same if agg[c].notna().all()]
    shared = ", ".join(f"{c} = {html.escape(str(agg[c].iloc[0]))}" for c in same)
    table = (f"<p>Every run: {shared}.</p>" if shared else "") + agg.drop(columns=same).to_html(
        index=False, float_format=_number, na_rep=""
    )
    errors = df[df["error"].notna()]
    shown = [c for c in ["run_id", *parameters(df), "error"] if errors[c].notna().any()]
    err_html = (
        f"<h2>Errors ({many(len(errors), 'run')})</h2>"
        + errors[shown].head(50).to_html(index=False, na_rep="")
        if len(errors)
        else ""
    )
    imgs = "\n".join(
        f'<figure><img alt="{html.escape(name)}" '
        f'src="data:image/png;base64,{base64.b64encode(png).decode()}"></figure>'
        for name, png in images.items()
    )
    ok = int(df["error"].isna().sum())
    said = "".join(f"<p>{html.escape(t)}</p>\n" for t in (description, *notes) if t)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; }}
figure {{ display: inline-block; margin: 0.5em; max-width: 100%; }}
figure img {{ max-width: 100%; height: auto; }}
table {{ border-collapse: collapse; font-size: 0.85em; }}
td, th {{ border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }}
</style></head><body>
<h1>{html.escape(title)}</h1>
{said}<p>{len(df)} runs, {ok} without error. Load them with
<code>pandas.read_parquet(DIR)</code>: one row per run.</p>
{imgs}
<h2>Aggregated over seeds</h2>
{table}
{err_html}
</body></html>
"""


class Written(NamedTuple):
    """What :func:`write_report` wrote: the number of runs, and what the report says
    about plots it lacks (for the command to say too)."""

    runs: int
    notes: tuple[str, ...]


def write_report(
    directory: str | Path, out: str | Path, *, png: str | Path | None = None
) -> Written:
    """Write the report of ``directory`` to ``out`` (and each plot to ``png``/NAME.png),
    titled by the ``[study]`` name(s) its files record (the folder's name if none)."""
    df = load_results(directory)
    images = {name: _png(fig) for name, fig in figures(df).items()}
    why = None if images else absent(df)
    notes = (why,) if why else ()
    found = studies(directory)
    name = " + ".join(s["name"] for s in found if "name" in s) or Path(directory).name
    description = " ".join(s["description"] for s in found if "description" in s) or None
    page = render(df, f"distorder study: {name}", images, description=description, notes=notes)
    try:
        if png is not None:
            Path(png).mkdir(parents=True, exist_ok=True)
            for file, data in images.items():
                (Path(png) / f"{file}.png").write_bytes(data)
        Path(out).write_text(page)
    except OSError as e:
        raise StudyError(f"cannot write the report: {e.strerror} ({e.filename})") from None
    return Written(len(df), notes)
