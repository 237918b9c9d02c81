"""The report of a study: plots and a table of aggregated numbers in one HTML file.

The plots answer a study's usual questions: navigations per Delaunay triangle against
``n`` (by strategy, layout and every other parameter that varies; the band is the spread
over seeds), the path length over its lower bound, the wall time against ``n`` on log-log
axes with fitted slopes, and the share of correct results against each numeric parameter
that varies (sensor noise, the polling step) or else against ``n``. Images are embedded as
base64 PNG: the file needs nothing else. The table groups the runs that differ only by
seed; its ``per triangle`` is total navigations over total triangles.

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
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .spec import StudyError
from .store import RESULT_COLUMNS

__all__ = ["aggregate", "figures", "load_results", "parameters", "render", "write_report"]


def load_results(directory: str | Path) -> pd.DataFrame:
    """The rows of the study in ``directory`` (``pandas.read_parquet`` of it)."""
    d = Path(directory)
    if not d.is_dir() or not any(d.glob("part-*.parquet")):
        raise StudyError(f"{directory}: no study results there")
    return pd.read_parquet(d)


def parameters(df: pd.DataFrame) -> list[str]:
    """The parameter columns of the rows: all but ``run_id`` and the measurements."""
    return [c for c in df.columns if c != "run_id" and c not in RESULT_COLUMNS]


def _series(df: pd.DataFrame) -> list[str]:
    """The parameters (other than n and the seed) that vary: one curve per combination."""
    keys = [c for c in parameters(df) if c not in ("n", "seed")]
    varying = [c for c in keys if df[c].nunique(dropna=False) > 1]
    return varying or ["strategy"]


def _label(keys: list[str], values: Any) -> str:
    vals = values if isinstance(values, tuple) else (values,)
    return ", ".join(
        f"{v}" if k in ("strategy", "layout", "landmarks", "engine") else f"{k} {v}"
        for k, v in zip(keys, vals, strict=True)
        if not pd.isna(v)
    )


def aggregate(df: pd.DataFrame) -> pd.DataFrame:
    """One row per combination of parameters other than the seed: runs, errors, share
    correct, mean triangles and navigations, navigations per triangle (their totals'
    ratio), mean path over bound, mean wall time and the largest peak memory."""
    keys = [c for c in parameters(df) if c != "seed" and df[c].notna().any()]
    ok = df[df["error"].isna()].copy()
    for col in ("correct", "path_length", "path_bound", "wall_time", "peak_memory"):
        if col not in ok:
            ok[col] = np.nan
    ok["ratio"] = ok["path_length"] / ok["path_bound"]
    runs = df.groupby(keys, dropna=False, sort=True).agg(
        runs=("run_id", "size"), errors=("error", lambda e: int(e.notna().sum()))
    )
    good = ok.groupby(keys, dropna=False, sort=True).agg(
        **{
            "correct": ("correct", "mean"),
            "triangles": ("triangles", "mean"),
            "navigations": ("navigations", "mean"),
            "nav_sum": ("navigations", "sum"),
            "tri_sum": ("triangles", "sum"),
            "path / bound": ("ratio", "mean"),
            "wall time (s)": ("wall_time", "mean"),
            "peak memory (MB)": ("peak_memory", lambda m: m.max() / 2**20),
        }
    )
    good["per triangle"] = good.pop("nav_sum") / good.pop("tri_sum").replace(0, np.nan)
    out = runs.join(good, how="left").reset_index()
    order = [*keys, "runs", "errors", "correct", "triangles", "navigations", "per triangle"]
    return out[order + [c for c in out.columns if c not in order]]


def _fig(title: str, xlabel: str, ylabel: str) -> tuple[Figure, Any]:
    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.add_subplot()
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


def _band(ax: Any, df: pd.DataFrame, y: pd.Series, keys: list[str], x: str = "n") -> None:
    """Per curve: the mean of ``y`` over seeds against ``x``, shaded from min to max."""
    data = df.assign(_y=y).dropna(subset=["_y"])
    for values, g in data.groupby(keys, dropna=False, sort=True):
        s = g.groupby(x)["_y"].agg(["mean", "min", "max"]).sort_index()
        (line,) = ax.plot(s.index, s["mean"], marker="o", ms=3, label=_label(keys, values))
        ax.fill_between(s.index, s["min"], s["max"], color=line.get_color(), alpha=0.2)


def figures(df: pd.DataFrame) -> dict[str, Figure]:
    """The report's plots, by file name (without ``.png``)."""
    ok = df[df["error"].isna()]
    keys = _series(df)
    out: dict[str, Figure] = {}
    if ok.empty:
        return out
    fig, ax = _fig("navigations per Delaunay triangle (band: spread over seeds)", "n", "")
    _band(ax, ok, ok["navigations"] / ok["triangles"], keys)
    ax.set_xscale("log")
    ax.set_yscale("log")
    out["per_triangle"] = fig
    fig, ax = _fig("path length over its lower bound", "n", "path / bound")
    _band(ax, ok, ok["path_length"] / ok["path_bound"].where(ok["path_bound"] > 0), keys)
    ax.set_xscale("log")
    ax.set_yscale("log")
    out["path_ratio"] = fig
    fig, ax = _fig("wall time (log-log; slope fitted per curve)", "n", "wall time (s)")
    for values, g in ok[ok["wall_time"] > 0].groupby(keys, dropna=False, sort=True):
        s = g.groupby("n")["wall_time"].mean().sort_index()
        label = _label(keys, values)
        x = s.index.to_numpy(float)
        fit = np.polyfit(np.log(x), np.log(s.to_numpy(float)), 1) if len(s) >= 2 else None
        if fit is not None:
            label += f": slope {fit[0]:.2f}"
        (dots,) = ax.plot(g["n"], g["wall_time"], "o", ms=3, label=label)
        if fit is not None:
            ax.plot(x, np.exp(np.polyval(fit, np.log(x))), "--", lw=1, color=dots.get_color())
    ax.set_xscale("log")
    ax.set_yscale("log")
    out["wall_time"] = fig
    numeric = [
        c
        for c in parameters(df)
        if c not in ("n", "seed") and pd.api.types.is_numeric_dtype(df[c]) and df[c].nunique() > 1
    ]
    for x in numeric or ["n"]:
        fig, ax = _fig(f"share of correct results against {x}", x, "correct")
        rest = [k for k in keys if k != x] or ["strategy"]
        _band(ax, ok.dropna(subset=[x]), ok["correct"].astype(float), rest, x=x)
        ax.set_ylim(-0.05, 1.05)
        out[f"correct_{x}"] = fig
    for fig in out.values():
        for ax in fig.axes:
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7)
    return out


def _png(fig: Figure) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return buf.getvalue()


def render(df: pd.DataFrame, title: str, images: dict[str, bytes]) -> str:
    """The report as one self-contained HTML page (images inline, no external URL)."""
    table = aggregate(df).to_html(index=False, float_format=lambda v: f"{v:.4g}", na_rep="")
    errors = df[df["error"].notna()]
    shown = [c for c in ["run_id", *parameters(df), "error"] if errors[c].notna().any()]
    err_html = (
        f"<h2>Errors ({len(errors)} runs)</h2>"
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
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{html.escape(title)}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; }}
figure {{ display: inline-block; margin: 0.5em; }}
table {{ border-collapse: collapse; font-size: 0.85em; }}
td, th {{ border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }}
</style></head><body>
<h1>{html.escape(title)}</h1>
<p>{len(df)} runs, {ok} without error. Load them with
<code>pandas.read_parquet(DIR)</code>: one row per run.</p>
{imgs}
<h2>Aggregated over seeds</h2>
{table}
{err_html}
</body></html>
"""


def write_report(directory: str | Path, out: str | Path, *, png: str | Path | None = None) -> int:
    """Write the report of ``directory`` to ``out`` (and each plot to ``png``/NAME.png);
    returns the number of runs."""
    df = load_results(directory)
    images = {name: _png(fig) for name, fig in figures(df).items()}
    try:
        if png is not None:
            Path(png).mkdir(parents=True, exist_ok=True)
            for name, data in images.items():
                (Path(png) / f"{name}.png").write_bytes(data)
        Path(out).write_text(render(df, f"distorder study: {Path(directory).name}", images))
    except OSError as e:
        raise StudyError(f"cannot write the report: {e.strerror} ({e.filename})") from None
    return len(df)
