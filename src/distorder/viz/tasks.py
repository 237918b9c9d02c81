"""Pictures of the paper's tasks: a route on the learned map, a patrol set and its laps.

Examples
--------
>>> from distorder import generate, learn
>>> L = generate(12, seed=2)
>>> res = learn(L, "walk")
>>> artists = plot_route(L, res.edges, ["l1", "l5", "l9"])
>>> [t.get_text() for t in artists[-1].get_texts()][:2]
['landmark', 'learned Delaunay edges']
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from fractions import Fraction
from typing import Any

import numpy as np
from matplotlib import patheffects
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon as MplPolygon
from numpy.typing import NDArray

from ..world.landmarks import Landmarks
from ._figure import Shift, drawn_landmarks, fit_figure, legend_outside, new_axes
from .labels import SIZES, short
from .preimages import label_axes, landmark_handle, plot_landmarks
from .result import plot_protected

__all__ = ["plot_patrol", "plot_patrol_set", "plot_route"]

Edge = tuple[str, str]
GREEDY, SMALLEST, ROUTE, LAPS = "#6a1b9a", "#00838f", "#1565c0", "#2e7d32"
"""The colours of a patrol set ``W`` (purple: no motion of the robot's path is drawn so,
nor a circumcenter, the protected rings, an error or a learned edge), the smallest ``W``
beside Algorithm 9's, a route, the laps driven."""


def _map(landmarks: Landmarks, edges: Iterable[Edge], ax: Axes) -> list[Any]:
    lines = [[landmarks[a], landmarks[b]] for a, b in edges]
    lc = LineCollection(lines, colors="0.6", linewidths=0.7, zorder=1)
    ax.add_collection(lc)
    return [lc]


def _finish(
    landmarks: Landmarks,
    ax: Axes,
    handles: list[Any],
    artists: list[Any],
    given: Landmarks,
    shift: Shift | None,
    first: Sequence[str] = (),
) -> list[Any]:
    """The landmarks (as drawn), those of ``first`` labelled first (what the picture is
    about), the axes named (after the ``given`` set), the legend."""
    artists.extend(plot_landmarks(landmarks, ax, sizes=SIZES, first=first))
    label_axes(ax, given)
    if shift is not None:
        shift.name_axes(ax)
    ax.set_aspect("equal", adjustable="datalim")
    fit_figure(ax)
    artists.append(legend_outside(ax, handles))
    return artists


def plot_route(
    landmarks: Landmarks,
    edges: Iterable[Edge],
    route: Sequence[str],
    ax: Axes | None = None,
    *,
    rule: str | None = None,
) -> list[Any]:
    """The learned map with a route along its edges, its start and end, and the straight
    line between them.

    Returns the artists drawn, the legend last.
    """
    ax = ax or new_axes()
    given = landmarks  # drawn as shift_for says: from a point near them, in units that fit
    landmarks, shift = drawn_landmarks(given)
    artists = _map(landmarks, edges, ax)
    pts = np.asarray([landmarks[x] for x in route], dtype=float)
    (a,) = ax.plot(pts[:, 0], pts[:, 1], color=ROUTE, lw=2.6, zorder=3)
    (s,) = ax.plot(
        [pts[0, 0], pts[-1, 0]], [pts[0, 1], pts[-1, 1]], color="0.2", lw=1, ls=":", zorder=2
    )
    ends = ax.scatter(
        pts[[0, -1], 0],
        pts[[0, -1], 1],
        s=150,
        c=["#43a047", "#e53935"],
        zorder=6,
        edgecolors="white",
        linewidths=1.5,
    )
    artists += [a, s, ends]
    handles = [
        landmark_handle(),
        Line2D([], [], color="0.6", lw=1, label="learned Delaunay edges"),
        Line2D(
            [],
            [],
            color=ROUTE,
            lw=2.6,
            label=f"route{f' ({rule})' if rule else ''}: {len(route) - 1} hops",
        ),
        Line2D([], [], color="0.2", lw=1, ls=":", label="straight line"),
        Line2D([], [], marker="o", color="#43a047", ls="", ms=9, label=f"from {short(route[0])}"),
        Line2D([], [], marker="o", color="#e53935", ls="", ms=9, label=f"to {short(route[-1])}"),
    ]
    ax.set_title(
        f"routing from {short(route[0])} to {short(route[-1])} on the learned map",
        fontsize=10,
        parse_math=False,
    )
    stops = [route[0], route[-1], *route[1:-1]]  # its ends first, then the stops between
    return _finish(landmarks, ax, handles, artists, given, shift, first=stops)


def plot_patrol(
    landmarks: Landmarks,
    edges: Iterable[Edge],
    protect: Sequence[str],
    W: Sequence[str],
    cycle: Sequence[str],
    ax: Axes | None = None,
    *,
    greedy: tuple[Sequence[str], Sequence[str]] | None = None,
    laps: NDArray[np.float64] | None = None,
) -> list[Any]:
    """A patrol set ``W`` and its cycle around the protected ``M``; beside it, if given,
    Algorithm 9's greedy set and its cycle (``greedy = (W, cycle)``), and the laps the robot
    drove (``laps``: the recorded points, from the world's record).

    Returns the artists drawn, the legend last.
    """
    ax = ax or new_axes()
    given = landmarks  # drawn as shift_for says: from a point near them, in units that fit
    landmarks, shift = drawn_landmarks(given)
    if shift is not None and laps is not None:  # the recorded floats, moved likewise
        laps = shift.points((Fraction(x), Fraction(y)) for x, y in laps)
    artists = _map(landmarks, edges, ax)
    handles: list[Any] = [
        landmark_handle(),
        Line2D([], [], color="0.6", lw=1, label="learned Delaunay edges"),
    ]
    if greedy is not None and sorted(greedy[0]) == sorted(W):  # one set: drawn once
        sets = [(W, cycle, GREEDY, "smallest W, the greedy one (Algorithm 9)")]
        greedy = None
    else:
        name = "smallest W" if greedy else "patrol set W"
        sets = [(W, cycle, SMALLEST if greedy else GREEDY, name)]
    if greedy is not None:
        sets.insert(0, (greedy[0], greedy[1], GREEDY, "greedy W (Algorithm 9)"))
    for members, cyc, colour, name in sets:
        # over the greedy set the smallest is hatched, not filled: two fills would blend
        # into a colour neither swatch of the legend shows
        drawn, entry = plot_patrol_set(
            landmarks,
            members,
            cyc,
            ax,
            colour=colour,
            name=name,
            hatched=greedy is not None and colour == SMALLEST,
        )
        artists += drawn
        handles.append(entry)
    if laps is not None and len(laps):  # on W's own cycle: a white halo lifts it off W's edge
        halo = [patheffects.withStroke(linewidth=4.0, foreground="white")]
        (lap,) = ax.plot(
            laps[:, 0], laps[:, 1], color=LAPS, lw=1.8, ls="--", zorder=4, path_effects=halo
        )
        artists.append(lap)
        handles.append(
            Line2D([], [], color=LAPS, lw=1.8, ls="--", label="laps driven", path_effects=halo)
        )
    ring, handle = plot_protected(landmarks, protect, ax)
    artists.append(ring)
    handles.append(handle)
    ax.set_title(f"patrolling {', '.join(map(short, protect))}", fontsize=10, parse_math=False)
    others = [x for x in W if x not in protect]
    return _finish(landmarks, ax, handles, artists, given, shift, first=[*protect, *others])


def plot_patrol_set(
    landmarks: Landmarks,
    W: Sequence[str],
    cycle: Sequence[str],
    ax: Axes,
    *,
    colour: str = GREEDY,
    name: str = "patrol set W",
    hatched: bool = False,
) -> tuple[list[Any], MplPolygon]:
    """A patrol set ``W``: the polygon of its cycle filled (or hatched) and outlined, and
    its legend entry.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (4, 0), (1, 3), (1, 1)])
    >>> drawn, handle = plot_patrol_set(L, ["l1", "l2", "l3"], ["l1", "l2", "l3"], new_axes())
    >>> len(drawn), handle.get_label()
    (2, 'patrol set W: 3 landmarks')
    """
    fill: dict[str, Any] = {"fill": False, "hatch": "////"} if hatched else {"facecolor": colour}
    ring = [landmarks[x] for x in cycle]
    patch = MplPolygon(
        ring,
        closed=True,
        edgecolor=colour,
        alpha=0.35 if hatched else 0.18,
        lw=0.0 if hatched else 2.2,
        zorder=2,
        **fill,
    )
    edge = MplPolygon(ring, closed=True, fill=False, edgecolor=colour, lw=2.2, zorder=3)
    ax.add_patch(patch)
    ax.add_patch(edge)
    handle = MplPolygon(
        [(0, 0)],
        edgecolor=colour,
        alpha=0.6 if hatched else 0.5,
        label=f"{name}: {len(W)} landmarks",
        **fill,
    )
    return [patch, edge], handle
