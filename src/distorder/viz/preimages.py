"""Preimages of the distance-ordering sensor (the paper's Fig. 2).

The perpendicular bisectors of all pairs of landmarks split the plane into polygons on
which the reading is constant. The arrangement is built honestly: every pair of bisectors
is intersected in exact rational arithmetic, so the three bisectors of a triple meet in one
point (their circumcenter) rather than in a float sliver; each bisector is cut at its
crossings inside the view box, and shapely's ``polygonize`` turns the noded segments into
faces. Each face is labelled with the exact reading at an interior point.
"""

from __future__ import annotations

import colorsys
from collections.abc import Sequence
from fractions import Fraction
from itertools import combinations
from typing import Any

from matplotlib.axes import Axes
from matplotlib.patches import Polygon as MplPolygon
from shapely.geometry import LineString, Point, Polygon, box
from shapely.ops import polygonize

from ..robot.sensor import Reading
from ..world import World
from ..world.landmarks import Landmarks
from ._figure import new_axes

Box = tuple[float, float, float, float]
ExactLine = tuple[Fraction, Fraction, Fraction]  # a x + b y = c


def view_box(landmarks: Landmarks, margin: float = 0.25) -> Box:
    """A box around the landmarks, ``margin`` times their extent on each side."""
    xs, ys = landmarks.xy[:, 0], landmarks.xy[:, 1]
    w = float(xs.max() - xs.min()) or 1.0
    h = float(ys.max() - ys.min()) or 1.0
    return (
        float(xs.min()) - margin * w,
        float(ys.min()) - margin * h,
        float(xs.max()) + margin * w,
        float(ys.max()) + margin * h,
    )


def bisectors(landmarks: Landmarks) -> list[tuple[str, str, ExactLine]]:
    """The perpendicular bisector of every pair, as an exact line ``a x + b y = c``."""
    out = []
    for (la, pa), (lb, pb) in combinations(
        zip(landmarks.labels, landmarks.points(), strict=True), 2
    ):
        ax, ay = map(Fraction, pa)
        bx, by = map(Fraction, pb)
        out.append((la, lb, (2 * (bx - ax), 2 * (by - ay), bx * bx + by * by - ax * ax - ay * ay)))
    return out


def _meet(l1: ExactLine, l2: ExactLine) -> tuple[Fraction, Fraction] | None:
    a1, b1, c1 = l1
    a2, b2, c2 = l2
    det = a1 * b2 - a2 * b1
    if det == 0:
        return None
    return (c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det


def _inside(p: tuple[Fraction, Fraction], bx: Box) -> bool:
    return bx[0] < p[0] < bx[2] and bx[1] < p[1] < bx[3]


def _clip(line: ExactLine, bx: Box) -> tuple[tuple[float, float], tuple[float, float]] | None:
    a, b, c = (float(v) for v in line)
    big = 4 * max(abs(v) for v in bx) + 1.0
    if abs(b) > abs(a):
        p, q = (-big, (c + a * big) / b), (big, (c - a * big) / b)
    else:
        p, q = ((c + b * big) / a, -big), ((c - b * big) / a, big)
    seg = LineString([p, q]).intersection(box(*bx))
    if seg.is_empty or seg.length == 0:
        return None
    (x0, y0), (x1, y1) = list(seg.coords)[0], list(seg.coords)[-1]
    return (x0, y0), (x1, y1)


def arrangement_face_count(landmarks: Landmarks, bx: Box | None = None) -> int:
    """The number of faces of the bisector arrangement inside the box, by counting alone:
    ``1 + L + sum over crossing points of (lines through it - 1)`` for the ``L`` bisectors
    that cross the box (inserting a line cut into ``k + 1`` pieces adds ``k + 1`` faces)."""
    bx = bx or view_box(landmarks)
    lines = [ln for _, _, ln in bisectors(landmarks) if _clip(ln, bx) is not None]
    through: dict[tuple[Fraction, Fraction], set[int]] = {}
    for (i, l1), (j, l2) in combinations(enumerate(lines), 2):
        p = _meet(l1, l2)
        if p is not None and _inside(p, bx):
            through.setdefault(p, set()).update((i, j))
    return 1 + len(lines) + sum(len(s) - 1 for s in through.values())


def preimage_faces(landmarks: Landmarks, bx: Box | None = None) -> list[tuple[Polygon, Reading]]:
    """The faces of the arrangement inside the box, each with its (exact) reading."""
    bx = bx or view_box(landmarks)
    world = World(landmarks, check=False)
    lines = [ln for _, _, ln in bisectors(landmarks)]
    segments: list[LineString] = []
    for i, li in enumerate(lines):
        ends = _clip(li, bx)
        if ends is None:
            continue
        cuts = {
            p
            for j, lj in enumerate(lines)
            if j != i and (p := _meet(li, lj)) is not None and _inside(p, bx)
        }
        (x0, y0), (x1, y1) = ends
        dx, dy = x1 - x0, y1 - y0
        pts = sorted(
            [(x0, y0), (x1, y1)] + [(float(p[0]), float(p[1])) for p in cuts],
            key=lambda q: (q[0] - x0) * dx + (q[1] - y0) * dy,
        )
        segments.extend(LineString([p, q]) for p, q in zip(pts, pts[1:], strict=False) if p != q)
    frame = box(*bx).exterior
    corners = list(frame.coords)
    on_frame = sorted(
        {
            c
            for s in segments
            for c in (s.coords[0], s.coords[-1])
            if not _inside((Fraction(c[0]), Fraction(c[1])), bx)
        }
        | set(corners[:-1]),
        key=lambda c: frame.project(Point(c)),
    )
    ring = on_frame + on_frame[:1]
    segments.extend(LineString([p, q]) for p, q in zip(ring, ring[1:], strict=False) if p != q)
    faces = []
    for poly in polygonize(segments):
        p = poly.representative_point()
        faces.append((poly, world.reading_at((p.x, p.y))))
    return faces


def face_colour(reading: Reading, labels: Sequence[str]) -> tuple[float, float, float]:
    """A colour per preimage: hue from the nearest landmark (its Voronoi cell), lightness
    and saturation from the next two, so that neighbouring faces differ."""
    k = len(labels)
    index = {lab: i for i, lab in enumerate(labels)}
    h = index[reading.order[0]] / k
    l2 = index[reading.order[1]] / k if len(reading) > 1 else 0.5
    l3 = index[reading.order[2]] / k if len(reading) > 2 else 0.5
    return colorsys.hls_to_rgb(h, 0.62 + 0.25 * l2, 0.35 + 0.5 * l3)


def plot_preimages(
    landmarks: Landmarks,
    ax: Axes | None = None,
    *,
    bx: Box | None = None,
    label_faces: bool | None = None,
    alpha: float = 0.55,
) -> list[Any]:
    """Draw the preimage map (Fig. 2): faces coloured, bisectors, landmarks labelled.

    ``label_faces`` writes each face's reading inside it (default: for at most 5 landmarks).
    Returns the artists drawn.
    """
    ax = ax or new_axes()
    bx = bx or view_box(landmarks)
    labels = list(landmarks.labels)
    label_faces = len(labels) <= 5 if label_faces is None else label_faces
    artists: list[Any] = []
    for poly, reading in preimage_faces(landmarks, bx):
        patch = MplPolygon(
            list(poly.exterior.coords),
            closed=True,
            facecolor=face_colour(reading, labels),
            edgecolor="0.35",
            linewidth=0.5,
            alpha=alpha,
        )
        ax.add_patch(patch)
        artists.append(patch)
        if label_faces and poly.area > 1e-4 * (bx[2] - bx[0]) * (bx[3] - bx[1]):
            p = poly.representative_point()
            artists.append(
                ax.text(p.x, p.y, "".join(reading.order), fontsize=6, ha="center", va="center")
            )
    artists.extend(plot_landmarks(landmarks, ax))
    ax.set_xlim(bx[0], bx[2])
    ax.set_ylim(bx[1], bx[3])
    ax.set_aspect("equal")
    return artists


def plot_landmarks(landmarks: Landmarks, ax: Axes, *, labels: bool = True, **kw: Any) -> list[Any]:
    """Landmarks as black dots with their labels."""
    style: dict[str, Any] = {"s": 28, "c": "black", "zorder": 5} | kw
    out: list[Any] = [ax.scatter(landmarks.xy[:, 0], landmarks.xy[:, 1], **style)]
    if labels:
        for lab, x, y in landmarks:
            out.append(
                ax.annotate(
                    lab, (x, y), xytext=(4, 4), textcoords="offset points", fontsize=8, zorder=6
                )
            )
    return out
