"""Pictures of the robot at work, drawn from recorded runs and results (never inside the
engine or a strategy). Every plotting function takes an optional matplotlib ``ax`` and
returns the artists it drew; figures render headless on Agg. Without an ``ax`` the figure
is sized to the data, legends sit outside the data, labels that have no room beside their
dot sit farther out with a leader, or are left out and counted under the axes, rather than
piled up, and :func:`save` writes at least 800 pixels on the long side.

Examples
--------
>>> from distorder import World, generate
>>> from distorder.robot.strategies import learn
>>> world = World(generate(8, seed=1))
>>> robot = world.robot()
>>> res = learn(robot, "walk")
>>> png = RunView(world, world.record(robot))._repr_png_()
>>> png[:4]
b'\x89PNG'
"""

from __future__ import annotations

import io
from typing import Any

from ..world import World
from ..world.landmarks import Landmarks
from ..world.record import RunRecord
from ._figure import MIN_PIXELS, fit_figure, glyph_notice, new_axes, new_figure, save
from .animate import animate
from .html import read_viewer_data, viewer_data, write_viewer
from .preimages import (
    arrangement_face_count,
    plot_landmarks,
    plot_preimages,
    preimage_faces,
    view_box,
)
from .result import plot_result
from .trajectory import (
    figure_acute,
    figure_obtuse,
    frame_indices,
    navigation_ends,
    plot_trajectory,
)


class RunView:
    """A run that displays itself in Jupyter (``_repr_png_``): the trajectory over the
    landmarks. ``RunView(world, world.record(robot))``.

    Examples
    --------
    >>> from distorder import World, default_landmarks
    >>> world = World(default_landmarks())
    >>> robot = world.robot()
    >>> _ = robot.toward("K")
    >>> len(RunView(world, world.record(robot)).figure().axes)
    1
    """

    def __init__(self, world: World, record: RunRecord) -> None:
        self.world, self.record = world, record

    def figure(self) -> Any:
        """The figure shown."""
        ax = new_axes()
        plot_trajectory(self.world, self.record, ax)
        return ax.figure

    def _repr_png_(self) -> bytes:
        return _png(self.figure())


class ResultView:
    """A learned result that displays itself in Jupyter: triangulation, hull, errors in red
    (from the result's verification). ``ResultView(landmarks, result, patrol=W, protect=M)``;
    the options are :func:`plot_result`'s.

    Examples
    --------
    >>> from distorder import learn, default_landmarks
    >>> ResultView(default_landmarks(), learn(default_landmarks(), "walk"))._repr_png_()[:4]
    b'\x89PNG'
    """

    def __init__(self, landmarks: Landmarks, result: Any, **options: Any) -> None:
        self.landmarks, self.result, self.options = landmarks, result, options

    def figure(self) -> Any:
        """The figure shown."""
        ax = new_axes()
        plot_result(self.landmarks, self.result, ax, **self.options)
        return ax.figure

    def _repr_png_(self) -> bytes:
        return _png(self.figure())


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    with glyph_notice(fig):
        fig.savefig(buf, format="png", bbox_inches="tight", dpi=80)
    return buf.getvalue()


__all__ = [
    "MIN_PIXELS",
    "ResultView",
    "RunView",
    "animate",
    "arrangement_face_count",
    "figure_acute",
    "figure_obtuse",
    "fit_figure",
    "frame_indices",
    "navigation_ends",
    "new_axes",
    "new_figure",
    "plot_landmarks",
    "plot_preimages",
    "plot_result",
    "plot_trajectory",
    "preimage_faces",
    "read_viewer_data",
    "save",
    "view_box",
    "viewer_data",
    "write_viewer",
]
