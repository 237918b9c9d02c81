"""The robot's path: a polyline coloured by the primitive in force (Figs. 4 and 5).

See :func:`plot_trajectory` for an example.
"""

from __future__ import annotations

import math
from bisect import bisect_left
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Rectangle
from numpy.typing import NDArray

from ..robot.motion import Slide
from ..world import World
from ..world.landmarks import Landmarks
from ..world.record import RunRecord
from ._figure import (
    Shift,
    drawn_landmarks,
    figure_of,
    fit_figure,
    legend_outside,
    new_axes,
)
from .labels import SIZES
from .preimages import Box, label_axes, landmark_handle, plot_landmarks, plot_preimages, view_box

__all__ = [
    "EARLIER_WORDS",
    "MOTION_COLOURS",
    "MOTION_NAMES",
    "NAVIGATION_COLOUR",
    "figure_acute",
    "figure_obtuse",
    "drawn_points",
    "frame_indices",
    "legend_handles",
    "map_view",
    "motion_kind",
    "motion_words",
    "navigation_at",
    "navigation_ends",
    "plot_trajectory",
    "segments",
]

MOTION_COLOURS = {"toward": "#1f62b4", "away": "#e4740f", "slide": "#2a9d3a"}
MOTION_NAMES = {
    "toward": "path: TOWARD a landmark",
    "away": "path: AWAY from a landmark",
    "slide": "path: along a bisector (Prop. 1)",
}
NAVIGATION_COLOUR = "#c2185b"
EARLIER_WORDS = "earlier path, its circumcenters small"
"""The legend's words for the thin grey trace of an animation's earlier path (GIF, MP4 and
the HTML viewer alike)."""


def motion_kind(motion: Any) -> str | None:
    """``"toward"``, ``"away"``, ``"slide"`` or None for a recorded motion.

    Examples
    --------
    >>> from distorder.robot.motion import TOWARD
    >>> motion_kind(TOWARD("a")), motion_kind(None)
    ('toward', None)
    """
    if motion is None:
        return None
    return "slide" if isinstance(motion, Slide) else str(motion.kind)


def drawn_points(world: World, record: RunRecord, shift: Shift | None) -> NDArray[np.float64]:
    """The recorded polyline as drawn, ``(m, 2)``: its vertices' exact coordinates less the
    origin ``shift`` (:func:`~distorder.viz._figure.shift_for`), then rounded; without a
    shift, :meth:`World.trajectory_points`.

    Examples
    --------
    >>> from distorder.world.landmarks import Landmarks
    >>> far = [(1e15, 1e15), (1e15 + 0.125, 1e15), (1e15, 1e15 + 0.5)]
    >>> world = World(Landmarks.from_points(far))
    >>> robot = world.robot("l1")
    >>> _ = robot.toward("l2")
    >>> _, shift = drawn_landmarks(world.landmarks)
    >>> drawn_points(world, world.record(robot), shift)[1].tolist()  # the bisector of l1, l2
    [0.0625, 0.0]
    >>> world.trajectory_points(world.record(robot))[1].tolist() == [1e15, 1e15]
    True
    """
    if shift is None:
        return world.trajectory_points(record)
    return shift.points(world.vertex_point(v) for v in record.trajectory)


def segments(
    world: World, record: RunRecord, pts: NDArray[np.float64] | None = None
) -> tuple[NDArray[np.float64], list[str], list[int]]:
    """The recorded polyline as segments ``(m, 2, 2)``, their motion kinds and, for each,
    the index of the vertex it leaves; ``pts``: its vertices as drawn
    (:func:`drawn_points`), by default :meth:`World.trajectory_points`.

    Examples
    --------
    >>> from distorder.world.landmarks import Landmarks
    >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    >>> robot = world.robot("l2")
    >>> _ = robot.toward("l3")
    >>> segs, kinds, starts = segments(world, world.record(robot))
    >>> segs.shape[1:], set(kinds)
    ((2, 2), {'toward'})
    """
    pts = world.trajectory_points(record) if pts is None else pts
    traj = record.trajectory
    segs, kinds, starts = [], [], []
    for k in range(len(traj) - 1):
        kind = motion_kind(traj[k].motion)
        if kind is None or traj[k + 1].run != traj[k].run:
            continue
        if pts[k, 0] == pts[k + 1, 0] and pts[k, 1] == pts[k + 1, 1]:
            continue
        segs.append((pts[k], pts[k + 1]))
        kinds.append(kind)
        starts.append(k)
    return np.asarray(segs, dtype=np.float64).reshape(-1, 2, 2), kinds, starts


def navigation_ends(record: RunRecord) -> list[int]:
    """Index of the last vertex of every announced navigation (where its circumcenter is).

    Examples
    --------
    >>> rec = RunRecord(navigations=[("a,b,c", 0, 4), ("a,b,d", 5, 9)])
    >>> navigation_ends(rec)
    [4, 9]
    """
    return [end for _, start, end in record.navigations if end >= start]


def frame_indices(n_vertices: int, nav_ends: Sequence[int], budget: int) -> list[int]:
    """Which trajectory vertices get a frame (in an animation or the HTML viewer): all of
    them if they fit in ``budget``; otherwise exactly ``budget`` frames: the ends of
    navigations first (all of them if they fit), the last vertex, and evenly spaced
    vertices to fill up.

    Examples
    --------
    >>> frame_indices(5, [2], 10)
    [0, 1, 2, 3, 4]
    >>> frame_indices(100, [10, 20, 30], 5)
    [0, 10, 20, 30, 99]
    """
    if budget < 2:
        raise ValueError("the frame budget must be at least 2")
    if n_vertices <= budget:
        return list(range(n_vertices))
    chosen = {n_vertices - 1, 0}
    ends = sorted(set(nav_ends))
    room = budget - 2  # beside the first and the last vertex
    if len(ends) <= room:
        chosen.update(ends)
    elif room == 1:  # one end: the middle one (spacing over room - 1 gaps divided by zero)
        chosen.add(ends[len(ends) // 2])
    else:
        chosen.update(ends[round(k * (len(ends) - 1) / (room - 1))] for k in range(room))
    grid = np.linspace(0, n_vertices - 1, num=budget).round().astype(int).tolist()
    for g in grid:
        if len(chosen) >= budget:
            break
        chosen.add(int(g))
    k = 1
    while len(chosen) < budget:  # rounding collisions: fill from the start
        chosen.add(k)
        k += 1
    return sorted(chosen)[:budget] if len(chosen) > budget else sorted(chosen)


def navigation_at(record: RunRecord, idx: int, name: Callable[[str], str] = str) -> str:
    """In words, which navigation vertex ``idx`` belongs to: "navigation 12 of 46:
    circumcenter of a, b, c", or where it is between them; labels written by ``name``
    (as :func:`motion_words`).

    Examples
    --------
    >>> rec = RunRecord(navigations=[("a,b,c", 2, 4), ("a,b,d", 5, 9)])
    >>> navigation_at(rec, 0)
    'before the first of 2 navigations'
    >>> navigation_at(rec, 3)
    'navigation 1 of 2: circumcenter of a, b, c'
    >>> navigation_at(rec, 12)
    'after the last of 2 navigations'

    """
    navs = record.navigations
    n = len(navs)
    if not n:
        return "no navigations"
    k = bisect_left([end for _, _, end in navs], idx)
    if k == n:
        return "after the one navigation" if n == 1 else f"after the last of {n} navigations"
    triple, start, _ = navs[k]
    if idx < start:
        if k:
            return f"on the way to navigation {k + 1} of {n}"
        return "before the one navigation" if n == 1 else f"before the first of {n} navigations"
    parts = triple.split(",")
    what = "circumcenter of " + ", ".join(map(name, parts)) if len(parts) == 3 else triple
    return f"navigation {k + 1} of {n}: {what}"


def motion_words(motion: Any, name: Callable[[str], str] = str) -> str:
    """A recorded motion in words, its labels written by ``name`` (as they are, or cut:
    :func:`~distorder.viz.labels.short`).

    Examples
    --------
    >>> from distorder.robot.motion import AWAY, TOWARD, Slide
    >>> motion_words(AWAY("E")), motion_words(Slide("a", "b", TOWARD("a"), TOWARD("b")))
    ('AWAY from E', 'along the bisector of a and b')
    """
    kind = motion_kind(motion)
    if kind is None:
        return "stopped"
    if kind == "slide":
        return f"along the bisector of {name(motion.a)} and {name(motion.b)}"
    label = name(motion.label)
    return f"TOWARD {label}" if kind == "toward" else f"AWAY from {label}"


def legend_handles(kinds: Iterable[str], *, navigations: bool = True) -> list[Line2D]:
    """Legend entries for a drawn run: the primitives used, start, stop (or the robot),
    circumcenters reached, landmarks.

    Examples
    --------
    >>> [h.get_label() for h in legend_handles(["away"], navigations=False)]
    ['path: AWAY from a landmark', 'start', 'stop', 'landmark']
    """
    used = sorted(set(kinds), key=list(MOTION_COLOURS).index)
    handles = [Line2D([], [], color=MOTION_COLOURS[k], lw=2, label=MOTION_NAMES[k]) for k in used]
    handles += [
        Line2D([], [], marker="o", mfc="white", mec="black", ls="", label="start"),
        Line2D([], [], marker="s", color="black", ls="", label="stop"),
    ]
    if navigations:
        handles.append(
            Line2D(
                [],
                [],
                marker="*",
                color=NAVIGATION_COLOUR,
                ls="",
                ms=10,
                label="circumcenter reached",
            )
        )
    return handles + [landmark_handle()]


def map_view(
    world: World, points: NDArray[np.float64], landmarks: Landmarks | None = None
) -> tuple[Box, Box | None]:
    """The map of an animation and, when the path runs far, the box of the whole run
    (``landmarks``: the world's as drawn, by default the world's own).

    The map is the landmarks' frame (:func:`~distorder.viz.preimages.view_box`), grown to
    hold the path when that costs at most half the frame again on each side; otherwise it
    stays the landmarks' frame and the second box holds everything, for an inset.

    Examples
    --------
    >>> from distorder.world.landmarks import Landmarks
    >>> world = World(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))
    >>> near, far = np.array([[1.0, 1.0]]), np.array([[100.0, 1.0]])
    >>> map_view(world, near)[1] is None, map_view(world, far)[1] is not None
    (True, True)
    """
    L = world.landmarks if landmarks is None else landmarks
    bx = view_box(L, 0.12)
    allpts = np.vstack([points, L.xy]) if len(points) else L.xy
    lo, hi = allpts.min(axis=0), allpts.max(axis=0)
    pad = 0.04 * float(max(hi - lo))
    whole = (float(lo[0]) - pad, float(lo[1]) - pad, float(hi[0]) + pad, float(hi[1]) + pad)
    w, h = bx[2] - bx[0], bx[3] - bx[1]
    if (
        whole[0] >= bx[0] - w / 2
        and whole[2] <= bx[2] + w / 2
        and whole[1] >= bx[1] - h / 2
        and whole[3] <= bx[3] + h / 2
    ):
        return (
            min(bx[0], whole[0]),
            min(bx[1], whole[1]),
            max(bx[2], whole[2]),
            max(bx[3], whole[3]),
        ), None
    return bx, whole


def plot_trajectory(
    world: World,
    record: RunRecord,
    ax: Axes | None = None,
    *,
    circle: tuple[str, str, str] | None = None,
    landmarks: bool = True,
    navigations: bool = True,
    upto: int | None = None,
    legend: bool = True,
    inset: bool = True,
) -> list[Any]:
    """Draw the trajectory coloured by primitive, start and stop marked, the circumcenters
    reached (ends of navigations), and optionally the circle of the triangle ``circle``.

    Parameters
    ----------
    world, record
        The world and the record of one of its robots (:meth:`World.record`).
    ax
        Where to draw; a new figure fitted to the path by default.
    circle
        A triple whose circumcircle is drawn dashed.
    landmarks, navigations, legend
        Draw the landmarks, the circumcenters reached, a legend outside the data.
    inset
        When the path runs far (see :func:`map_view`), keep the view on the landmarks'
        frame and show the whole run in an inset beside it, under the legend.
    upto
        Draw only the part up to that vertex.

    Returns
    -------
    list
        The artists drawn.

    Examples
    --------
    >>> from distorder.world.landmarks import Landmarks
    >>> world = World(Landmarks.from_points([(0, 0), (5, 1), (1, 4), (6, 5)]))
    >>> robot = world.robot("l4")
    >>> _ = robot.toward("l1")
    >>> legend = plot_trajectory(world, world.record(robot))[-1]
    >>> [t.get_text() for t in legend.get_texts()]
    ['path: TOWARD a landmark', 'start', 'stop', 'landmark']
    """
    ax = ax or new_axes()
    artists: list[Any] = []
    # drawn as shift_for says (near the landmarks, in units that fit; the axes say so)
    L, shift = drawn_landmarks(world.landmarks)
    pts = drawn_points(world, record, shift)
    segs, kinds, starts = segments(world, record, pts)
    if upto is not None:
        keep = [i for i, s in enumerate(starts) if s < upto]
        segs, kinds = segs[keep], [kinds[i] for i in keep]
    if len(segs):
        lc = LineCollection(
            list(segs), colors=[MOTION_COLOURS[k] for k in kinds], linewidths=1.6, zorder=3
        )
        ax.add_collection(lc)
        artists.append(lc)
    last = len(pts) - 1 if upto is None else min(upto, len(pts) - 1)
    if len(pts):
        artists.append(
            ax.plot(*pts[0], marker="o", ms=8, mfc="white", mec="black", zorder=6, ls="")[0]
        )
        artists.append(
            ax.plot(*pts[last], marker="s", ms=8, mfc="black", mec="black", zorder=6, ls="")[0]
        )
    if navigations:
        ends = [e for e in navigation_ends(record) if e <= last]
        if ends:
            artists.append(
                ax.plot(
                    pts[ends, 0],
                    pts[ends, 1],
                    marker="*",
                    ms=11,
                    color=NAVIGATION_COLOUR,
                    ls="",
                    zorder=7,
                )[0]
            )
    if circle is not None:
        artists.append(_circle(L, circle, ax))
    if landmarks:
        artists.extend(plot_landmarks(L, ax, sizes=SIZES))
    ax.set_aspect("equal")
    ax.autoscale_view()
    if landmarks:
        label_axes(ax, world.landmarks)
    if shift is not None:
        shift.name_axes(ax)
    view, whole = map_view(world, pts[: last + 1], L) if inset and len(pts) else (None, None)
    if view is not None and whole is not None:
        ax.set_xlim(view[0], view[2])
        ax.set_ylim(view[1], view[3])
    if legend:
        handles = legend_handles(kinds, navigations=navigations and bool(navigation_ends(record)))
        artists.append(legend_outside(ax, handles))
    fit_figure(ax, legend=legend or whole is not None)
    if view is not None and whole is not None:
        artists.append(_whole_run(ax, L, segs, kinds, view, whole))
    return artists


def _whole_run(
    ax: Axes, L: Landmarks, segs: NDArray[np.float64], kinds: list[str], view: Box, whole: Box
) -> Axes:
    """An inset beside ``ax``, under its legend: the whole run, and the frame ``ax`` shows."""
    w, h = whole[2] - whole[0], whole[3] - whole[1]
    box = ax.get_position()
    fig = figure_of(ax)
    fw, fh = fig.get_size_inches()
    side = min(0.45 * box.height * fh, 2.6)  # inches: the inset's long side
    iw, ih = (side, side * h / w) if w >= h else (side * w / h, side)
    inset = ax.inset_axes((1.04, 0.0, iw / (box.width * fw), ih / (box.height * fh)))
    inset.set_xlim(whole[0], whole[2])
    inset.set_ylim(whole[1], whole[3])
    inset.set_xticks([])
    inset.set_yticks([])
    inset.set_title("the whole run", fontsize=8)
    inset.add_collection(
        LineCollection(list(segs), colors=[MOTION_COLOURS[k] for k in kinds], linewidths=0.6)
    )
    inset.scatter(L.xy[:, 0], L.xy[:, 1], s=2, c="black", zorder=3)
    inset.add_patch(
        Rectangle(
            (view[0], view[1]), view[2] - view[0], view[3] - view[1], fill=False, ec="0.2", lw=0.8
        )
    )
    return inset


def _circle(landmarks: Landmarks, triple: tuple[str, str, str], ax: Axes) -> Circle:
    from ..world.predicates import circumcenter, exact

    a, b, c = (exact(landmarks[x]) for x in triple)
    o = circumcenter(a, b, c)
    r = math.dist((float(o[0]), float(o[1])), landmarks[triple[0]])
    patch = Circle(
        (float(o[0]), float(o[1])), r, fill=False, ls="--", lw=1.0, color="0.3", zorder=2
    )
    ax.add_patch(patch)
    return patch


def _situation(
    points: list[tuple[float, float]], start: tuple[float, float], obtuse: bool
) -> Figure:
    from ..robot.strategies.paper import circumcenter_acute, circumcenter_obtuse

    L = Landmarks.from_points(points, labels=["A", "B", "C"])
    world = World(L)
    robot = world.robot(start=start)
    (circumcenter_obtuse if obtuse else circumcenter_acute)(robot, "A", "B", "C")
    from ..world.predicates import circumcenter, exact

    o = circumcenter(*(exact(p) for p in points))
    ox, oy = float(o[0]), float(o[1])
    r = math.dist((ox, oy), points[0])
    xs = [ox - r, ox + r, start[0]] + [p[0] for p in points]
    ys = [oy - r, oy + r, start[1]] + [p[1] for p in points]
    m = 0.06 * max(max(xs) - min(xs), max(ys) - min(ys))
    bx = (min(xs) - m, min(ys) - m, max(xs) + m, max(ys) + m)
    ax = new_axes(6.0, 6.0)
    plot_preimages(L, ax, bx=bx, label_faces=True, alpha=0.35, key=False)
    plot_trajectory(
        world, world.record(robot), ax, circle=("A", "B", "C"), landmarks=False, inset=False
    )
    ax.set_xlim(bx[0], bx[2])
    ax.set_ylim(bx[1], bx[3])
    kind = "obtuse" if obtuse else "acute"
    alg = 4 if obtuse else 3
    ax.set_title(f"Algorithm {alg}: the circumcenter of an {kind} triangle", fontsize=10)
    return figure_of(ax)


def figure_acute() -> Figure:
    """Fig. 4: Algorithm 3 (TOWARD(LAST)) reaching the circumcenter of an acute triangle.

    Examples
    --------
    >>> figure_acute().axes[0].get_title()
    'Algorithm 3: the circumcenter of an acute triangle'
    """
    return _situation([(20.0, 20.0), (80.0, 25.0), (45.0, 75.0)], (95.0, 90.0), obtuse=False)


def figure_obtuse() -> Figure:
    """Fig. 5: Algorithm 4 reaching the circumcenter of an obtuse triangle (∠ABC > π/2).

    Examples
    --------
    >>> figure_obtuse().axes[0].get_title()
    'Algorithm 4: the circumcenter of an obtuse triangle'
    """
    return _situation([(15.0, 45.0), (50.0, 62.0), (88.0, 40.0)], (30.0, 95.0), obtuse=True)
