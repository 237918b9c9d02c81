"""Headless figures: matplotlib's Agg canvas, no pyplot state, no display needed."""

from __future__ import annotations

from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure, FigureBase


def new_figure(width: float = 6.4, height: float = 6.0, dpi: int = 100) -> Figure:
    """A figure on an Agg canvas (renders without a display)."""
    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def new_axes(width: float = 6.4, height: float = 6.0, dpi: int = 100) -> Axes:
    """A single equal-aspect axes on a new headless figure."""
    ax = new_figure(width, height, dpi).add_subplot()
    ax.set_aspect("equal")
    return ax


def figure_of(ax: Axes) -> Figure:
    """The top-level figure that holds ``ax``."""
    fig = ax.get_figure(root=True)
    assert isinstance(fig, Figure)
    return fig


def save(fig: FigureBase, path: str | Path, dpi: int | None = None) -> Path:
    """Write ``fig`` to ``path`` (the format follows the suffix)."""
    p = Path(path)
    fig.savefig(p, dpi=dpi or fig.dpi, bbox_inches="tight")  # type: ignore[attr-defined]
    return p
