"""The robot's path: a polyline coloured by the primitive in force (Figs. 4 and 5)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle
from numpy.typing import NDArray

from ..robot.motion import Slide
from ..world import World
from ..world.landmarks import Landmarks
from ..world.record import RunRecord
from ._figure import figure_of, new_axes
from .preimages import plot_landmarks, plot_preimages

MOTION_COLOURS = {"toward": "#1f62b4", "away": "#e4740f", "slide": "#2a9d3a"}
MOTION_NAMES = {"toward": "TOWARD", "away": "AWAY", "slide": "slide along a bisector (Prop. 1)"}


def motion_kind(motion: Any) -> str | None:
    """``"toward"``, ``"away"``, ``"slide"`` or None for a recorded motion."""
    if motion is None:
        return None
    return "slide" if isinstance(motion, Slide) else str(motion.kind)


def segments(world: World, record: RunRecord) -> tuple[NDArray[np.float64], list[str], list[int]]:
    """The recorded polyline as segments ``(m, 2, 2)``, their motion kinds and, for each,
    the index of the vertex it leaves."""
    pts = world.trajectory_points(record)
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
    """Index of the last vertex of every announced navigation (where its circumcenter is)."""
    return [end for _, start, end in record.navigations if end >= start]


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
) -> list[Any]:
    """Draw the trajectory coloured by primitive, start and stop marked, the circumcenters
    reached (ends of navigations), and optionally the circle of the triangle ``circle``.
    ``upto`` draws only the part up to that vertex. Returns the artists drawn."""
    ax = ax or new_axes()
    artists: list[Any] = []
    segs, kinds, starts = segments(world, record)
    if upto is not None:
        keep = [i for i, s in enumerate(starts) if s < upto]
        segs, kinds = segs[keep], [kinds[i] for i in keep]
    if len(segs):
        lc = LineCollection(
            list(segs), colors=[MOTION_COLOURS[k] for k in kinds], linewidths=1.6, zorder=3
        )
        ax.add_collection(lc)
        artists.append(lc)
    pts = world.trajectory_points(record)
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
                    pts[ends, 0], pts[ends, 1], marker="*", ms=11, color="#c2185b", ls="", zorder=7
                )[0]
            )
    if circle is not None:
        artists.append(_circle(world.landmarks, circle, ax))
    if landmarks:
        artists.extend(plot_landmarks(world.landmarks, ax))
    if legend:
        used = sorted(set(kinds), key=list(MOTION_COLOURS).index)
        handles = [
            Line2D([], [], color=MOTION_COLOURS[k], lw=2, label=MOTION_NAMES[k]) for k in used
        ]
        handles += [
            Line2D([], [], marker="o", mfc="white", mec="black", ls="", label="start"),
            Line2D([], [], marker="s", color="black", ls="", label="stop"),
        ]
        if navigations and navigation_ends(record):
            handles.append(
                Line2D(
                    [], [], marker="*", color="#c2185b", ls="", ms=10, label="circumcenter reached"
                )
            )
        artists.append(ax.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.85))
    ax.set_aspect("equal")
    ax.autoscale_view()
    return artists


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
    plot_preimages(L, ax, bx=bx, label_faces=True, alpha=0.35)
    plot_trajectory(world, world.record(robot), ax, circle=("A", "B", "C"), landmarks=False)
    ax.set_xlim(bx[0], bx[2])
    ax.set_ylim(bx[1], bx[3])
    kind = "obtuse" if obtuse else "acute"
    alg = 4 if obtuse else 3
    ax.set_title(f"Algorithm {alg}: the circumcenter of an {kind} triangle", fontsize=10)
    return figure_of(ax)


def figure_acute() -> Figure:
    """Fig. 4: Algorithm 3 (TOWARD(LAST)) reaching the circumcenter of an acute triangle."""
    return _situation([(20.0, 20.0), (80.0, 25.0), (45.0, 75.0)], (95.0, 90.0), obtuse=False)


def figure_obtuse() -> Figure:
    """Fig. 5: Algorithm 4 reaching the circumcenter of an obtuse triangle (∠ABC > π/2)."""
    return _situation([(15.0, 45.0), (50.0, 62.0), (88.0, 40.0)], (30.0, 95.0), obtuse=True)
