"""What the robot learned: the triangulation, the hull, a patrol set; errors in red."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon as MplPolygon

from ..robot.strategies.result import LearnResult, edges_of
from ..world.landmarks import Landmarks
from ..world.verify import true_hull, true_triangles
from ._figure import new_axes
from .preimages import plot_landmarks

ERROR = "#d62728"


def _lines(
    landmarks: Landmarks, edges: Iterable[tuple[str, str]]
) -> list[list[tuple[float, float]]]:
    return [[landmarks[a], landmarks[b]] for a, b in edges]


def plot_result(
    landmarks: Landmarks,
    result: LearnResult | None = None,
    ax: Axes | None = None,
    *,
    triangles: Iterable[Sequence[str]] | None = None,
    hull: Sequence[str] | None = None,
    patrol: Sequence[str] | None = None,
    protect: Sequence[str] = (),
    compare: bool = True,
) -> list[Any]:
    """Draw learned Delaunay edges, the hull cycle and, if given, a patrol set ``W`` with its
    hull around the protected landmarks. With ``compare`` (default), edges that Qhull's
    triangulation lacks (extra) or has and the result lacks (missing) are drawn in red, and
    a hull that differs from the true one too; the legend lists them."""
    ax = ax or new_axes()
    tris = [
        tuple(sorted(t))
        for t in (triangles if triangles is not None else (result.triangles if result else []))
    ]
    cyc = list(hull if hull is not None else (result.hull if result else []))
    learned = set(edges_of(tris))  # type: ignore[arg-type]
    artists: list[Any] = []
    handles: list[Any] = []
    extra: set[tuple[str, str]] = set()
    missing: set[tuple[str, str]] = set()
    if compare:
        truth = set(edges_of(true_triangles(landmarks)))
        extra, missing = learned - truth, truth - learned
    good = sorted(learned - extra)
    lc = LineCollection(_lines(landmarks, good), colors="0.25", linewidths=0.9, zorder=2)
    ax.add_collection(lc)
    artists.append(lc)
    handles.append(Line2D([], [], color="0.25", lw=1, label=f"Delaunay edges ({len(learned)})"))
    if extra:
        artists.append(
            ax.add_collection(
                LineCollection(
                    _lines(landmarks, sorted(extra)), colors=ERROR, linewidths=2.0, zorder=4
                )
            )
        )
        handles.append(
            Line2D([], [], color=ERROR, lw=2, label=f"extra: not in Qhull ({len(extra)})")
        )
    if missing:
        artists.append(
            ax.add_collection(
                LineCollection(
                    _lines(landmarks, sorted(missing)),
                    colors=ERROR,
                    linewidths=2.0,
                    linestyles="--",
                    zorder=4,
                )
            )
        )
        handles.append(
            Line2D([], [], color=ERROR, lw=2, ls="--", label=f"missing: in Qhull ({len(missing)})")
        )
    if cyc:
        from ..world.verify import same_cycle

        ok = not compare or same_cycle(cyc, true_hull(landmarks))
        colour = "#1565c0" if ok else ERROR
        ring = [landmarks[x] for x in cyc] + [landmarks[cyc[0]]]
        artists.append(
            ax.plot(*zip(*ring, strict=True), color=colour, lw=2.4, zorder=3, alpha=0.8)[0]
        )
        handles.append(
            Line2D(
                [],
                [],
                color=colour,
                lw=2.4,
                label="convex hull" + ("" if ok else " (differs from Qhull)"),
            )
        )
    if patrol:
        from ..world.verify import true_hull as hull_of

        ring = [landmarks[x] for x in hull_of(landmarks, patrol)]
        patch = MplPolygon(
            ring, closed=True, facecolor="#ffd54f", edgecolor="#f57f17", alpha=0.45, lw=2, zorder=1
        )
        ax.add_patch(patch)
        artists.append(patch)
        handles.append(
            MplPolygon(
                [(0, 0)],
                facecolor="#ffd54f",
                edgecolor="#f57f17",
                label=f"patrol set W ({len(patrol)}), its hull",
            )
        )
    artists.extend(plot_landmarks(landmarks, ax))
    if protect:
        P = landmarks.subset(protect)
        artists.append(
            ax.scatter(
                P.xy[:, 0],
                P.xy[:, 1],
                s=140,
                facecolors="none",
                edgecolors="#f57f17",
                linewidths=2,
                zorder=6,
            )
        )
        handles.append(
            Line2D([], [], marker="o", mfc="none", mec="#f57f17", ls="", ms=10, label="protected M")
        )
    artists.append(ax.legend(handles=handles, loc="best", fontsize=7, framealpha=0.85))
    ax.set_aspect("equal")
    ax.autoscale_view()
    return artists
