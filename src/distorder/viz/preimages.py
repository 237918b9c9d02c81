"""Preimages of the distance-ordering sensor (the paper's Fig. 2), and the landmarks.

The perpendicular bisectors of all pairs of landmarks split the plane into polygons on
which the reading is constant. The arrangement is built honestly: every pair of bisectors
is intersected in exact rational arithmetic, so the three bisectors of a triple meet in one
point (their circumcenter) rather than in a float sliver; each bisector is cut at its
crossings inside the view box, and shapely's ``polygonize`` turns the noded segments into
faces. Each face is labelled with the exact reading at an interior point.

Examples
--------
>>> from distorder.world.landmarks import generate
>>> L = generate(4, seed=1)
>>> len(preimage_faces(L)) == arrangement_face_count(L)
True
"""

from __future__ import annotations

import colorsys
import math
from collections.abc import Sequence
from fractions import Fraction
from functools import cache, lru_cache
from itertools import combinations
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from numpy.typing import NDArray
from shapely.geometry import LineString, Point, Polygon, box
from shapely.ops import polygonize, polylabel

from ..progress import Bar, progress
from ..robot.sensor import Reading
from ..world import World
from ..world.landmarks import Landmarks, sample
from ._figure import drawn_landmarks, fit_figure, legend_outside, new_axes
from .labels import CENTRE, MIN_SIZE, Labels, add_labels

__all__ = [
    "SAMPLE_AXES",
    "Box",
    "arrangement_face_count",
    "axis_names",
    "bisectors",
    "drawable",
    "face_colour",
    "label_axes",
    "landmark_handle",
    "hull_outward",
    "plot_landmarks",
    "plot_preimages",
    "preimage_faces",
    "view_box",
]

Box = tuple[float, float, float, float]
ExactLine = tuple[Fraction, Fraction, Fraction]  # a x + b y = c
ExactPoint = tuple[Fraction, Fraction]

FACE_SIZES = (12.0, 10.5, 9.0, 7.5, 6.5, 5.5)
"""The font sizes of a face's reading, tried largest first: a large face is read at 12
points (the faces of 3 landmarks are large: at 8.5 points their readings were small beside
the map), and only a face too small for 6.5 gets the smallest (a map of 5 landmarks has
about 25 faces, many of them slivers; at the 9 points of a landmark's label half would show
none)."""
KEY_SIZE = 9.0
"""The font size of the colour key (its title and entries), in points."""
SAMPLE_AXES = {"european-capitals": ("longitude (degrees east)", "latitude (degrees north)")}
"""What the axes of each shipped sample (:data:`distorder.world.landmarks.SAMPLES`) measure."""


def view_box(landmarks: Landmarks, margin: float = 0.25) -> Box:
    """A box around the landmarks, ``margin`` times their extent on each side.

    Examples
    --------
    >>> view_box(Landmarks.from_points([(0, 0), (4, 0), (1, 2)]), 0.5)
    (-2.0, -1.0, 6.0, 3.0)
    """
    xs, ys = landmarks.xy[:, 0], landmarks.xy[:, 1]
    w = float(xs.max() - xs.min()) or 1.0
    h = float(ys.max() - ys.min()) or 1.0
    return (
        float(xs.min()) - margin * w,
        float(ys.min()) - margin * h,
        float(xs.max()) + margin * w,
        float(ys.max()) + margin * h,
    )


SPREAD = 1e8
"""The largest ratio of the landmarks' extent to their nearest pair's distance a preimage
map is drawn for: beyond it, no picture shows the faces near both."""


def drawable(landmarks: Landmarks) -> tuple[Landmarks, str | None]:
    """The landmarks as the preimage map is drawn, and a note saying how, as every picture
    draws them (:func:`~distorder.viz._figure.shift_for`): themselves where floats draw
    them well (None), else relative to an origin near them and in units of a power of ten
    where their extent needs it. The preimages of such a copy are the images of the
    originals (the distance ordering is invariant under translation and scaling), so the
    picture is the same map.

    Raises
    ------
    ValueError
        Where the nearest two landmarks are more than :data:`SPREAD` times closer than
        the extent: the faces near one pair and the map as a whole fit in no picture.

    Examples
    --------
    >>> tiny = Landmarks.from_points([(0, 0), (4e-200, 0), (1e-200, 3e-200)])
    >>> copy, note = drawable(tiny)
    >>> copy.xy.round(9).tolist(), note
    ([[0.0, 0.0], [4.0, 0.0], [1.0, 3.0]], 'coordinates drawn as x / 1e-200, y / 1e-200')
    >>> west = Landmarks.from_points([(-1e15, 0), (-1e15 + 4, 0), (-1e15, 3)])
    >>> drawable(west)[1]
    'coordinates drawn as x + 1e15, y'
    >>> drawable(Landmarks.from_points([(0, 0), (4, 0), (1, 3)]))[1] is None
    True
    """
    xy = landmarks.xy
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    with np.errstate(over="ignore"):
        span = float(np.max(hi - lo))
        d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    nearest = float(np.min(d[np.triu_indices(len(xy), 1)]))
    if not math.isfinite(span) or nearest == 0.0 or span / nearest > SPREAD:
        raise ValueError(
            f"the landmarks' distances span from {nearest:.3g} to {span:.3g}: no picture "
            f"shows the preimages of both (it is drawn for a ratio of at most {SPREAD:.0e})"
        )
    drawn, shift = drawn_landmarks(landmarks)
    if shift is None:
        return landmarks, None
    return drawn, f"coordinates drawn as {shift.label('x')}, {shift.label('y')}"


@lru_cache(maxsize=len(SAMPLE_AXES))
def _sample_points(name: str) -> dict[str, tuple[float, float]]:
    return {lab: (x, y) for lab, x, y in sample(name)}


def axis_names(landmarks: Landmarks) -> tuple[str, str] | None:
    """What the x and y axes measure, when the landmarks come from a shipped sample (all
    their labels and coordinates are the sample's); None for sets without units.

    Examples
    --------
    >>> axis_names(sample("european-capitals").subset(["Paris", "Rome", "Oslo"]))
    ('longitude (degrees east)', 'latitude (degrees north)')
    >>> axis_names(Landmarks.from_points([(0, 0), (4, 0), (1, 2)])) is None
    True
    """
    for name, axes in SAMPLE_AXES.items():
        pts = _sample_points(name)
        if all(pts.get(lab) == (x, y) for lab, x, y in landmarks):
            return axes
    return None


def label_axes(
    ax: Axes, landmarks: Landmarks, xlabel: str | None = None, ylabel: str | None = None
) -> None:
    """Name the axes: ``xlabel``/``ylabel`` if given, else what the sample's axes measure
    (:func:`axis_names`); sets without units keep bare numbers.

    Examples
    --------
    >>> ax = new_axes()
    >>> label_axes(ax, sample("european-capitals"))
    >>> ax.get_xlabel()
    'longitude (degrees east)'
    """
    names = axis_names(landmarks) or ("", "")
    x, y = xlabel if xlabel is not None else names[0], ylabel if ylabel is not None else names[1]
    if x:
        ax.set_xlabel(x, fontsize=9)
    if y:
        ax.set_ylabel(y, fontsize=9)


def bisectors(landmarks: Landmarks) -> list[tuple[str, str, ExactLine]]:
    """The perpendicular bisector of every pair, as an exact line ``a x + b y = c``.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (2, 0)])
    >>> [(a, b, tuple(map(int, ln))) for a, b, ln in bisectors(L)]
    [('l1', 'l2', (4, 0, 4))]
    """
    out = []
    for (la, pa), (lb, pb) in combinations(
        zip(landmarks.labels, landmarks.points(), strict=True), 2
    ):
        ax, ay = map(Fraction, pa)
        bx, by = map(Fraction, pb)
        out.append((la, lb, (2 * (bx - ax), 2 * (by - ay), bx * bx + by * by - ax * ax - ay * ay)))
    return out


def _meet(l1: ExactLine, l2: ExactLine) -> ExactPoint | None:
    a1, b1, c1 = l1
    a2, b2, c2 = l2
    det = a1 * b2 - a2 * b1
    if det == 0:
        return None
    return (c1 * b2 - c2 * b1) / det, (a1 * c2 - a2 * c1) / det


def _exact_box(bx: Box) -> tuple[Fraction, Fraction, Fraction, Fraction]:
    return (Fraction(bx[0]), Fraction(bx[1]), Fraction(bx[2]), Fraction(bx[3]))


def _inside(p: ExactPoint, bx: tuple[Fraction, Fraction, Fraction, Fraction]) -> bool:
    return bx[0] < p[0] < bx[2] and bx[1] < p[1] < bx[3]


def _clip(line: ExactLine, bx: Box) -> tuple[tuple[float, float], tuple[float, float]] | None:
    a, b, c = (float(v) for v in line)
    big = 4 * max(abs(v) for v in bx) or 1.0  # relative: the line ends beyond the box
    if abs(b) > abs(a):
        p, q = (-big, (c + a * big) / b), (big, (c - a * big) / b)
    else:
        p, q = ((c + b * big) / a, -big), ((c - b * big) / a, big)
    seg = LineString([p, q]).intersection(box(*bx))
    if seg.is_empty or seg.length == 0:
        return None
    (x0, y0), (x1, y1) = list(seg.coords)[0], list(seg.coords)[-1]
    return (x0, y0), (x1, y1)


def _crossings(
    lines: list[ExactLine], bx: Box, bar: Bar | None = None
) -> dict[int, set[ExactPoint]]:
    """For each line, its exact crossings with the others strictly inside the box (each
    pair intersected once)."""
    ex = _exact_box(bx)
    out: dict[int, set[ExactPoint]] = {i: set() for i in range(len(lines))}
    for i, li in enumerate(lines):
        for j in range(i + 1, len(lines)):
            p = _meet(li, lines[j])
            if p is not None and _inside(p, ex):
                out[i].add(p)
                out[j].add(p)
        if bar is not None:
            bar.update(1)
    return out


def arrangement_face_count(landmarks: Landmarks, bx: Box | None = None) -> int:
    """The number of faces of the bisector arrangement inside the box, by counting alone:
    ``1 + L + sum over crossing points of (lines through it - 1)`` for the ``L`` bisectors
    that cross the box (inserting a line cut into ``k + 1`` pieces adds ``k + 1`` faces).

    Examples
    --------
    >>> arrangement_face_count(Landmarks.from_points([(0, 0), (4, 0.5), (1, 3)]))
    6
    """
    bx = bx or view_box(landmarks)
    lines = [ln for _, _, ln in bisectors(landmarks) if _clip(ln, bx) is not None]
    through: dict[ExactPoint, set[int]] = {}
    for i, cuts in _crossings(lines, bx).items():
        for p in cuts:
            through.setdefault(p, set()).add(i)
    return 1 + len(lines) + sum(len(s) - 1 for s in through.values())


def preimage_faces(
    landmarks: Landmarks, bx: Box | None = None, *, quiet: bool = False
) -> list[tuple[Polygon, Reading]]:
    """The faces of the arrangement inside the box, each with its (exact) reading.

    Parameters
    ----------
    landmarks
        The landmarks.
    bx
        The box ``(x0, y0, x1, y1)``; by default :func:`view_box`.
    quiet
        No progress bar (one is shown on a terminal only, for runs longer than a second).

    Examples
    --------
    >>> faces = preimage_faces(Landmarks.from_points([(0, 0), (4, 0.5), (1, 3)]))
    >>> sorted("".join(r.order) for _, r in faces)[:3]
    ['l1l2l3', 'l1l3l2', 'l2l1l3']
    """
    bx = bx or view_box(landmarks)
    return list(_faces(landmarks, bx, quiet))


@lru_cache(maxsize=2)  # drawing and counting the same map build it once
def _faces(landmarks: Landmarks, bx: Box, quiet: bool) -> tuple[tuple[Polygon, Reading], ...]:
    world = World(landmarks, check=False)
    lines = [ln for _, _, ln in bisectors(landmarks)]
    bar = progress(2 * len(lines), "bisectors crossed and cut", quiet=quiet, delay=1.0)
    cuts = _crossings(lines, bx, bar)
    segments: list[LineString] = []
    on_frame: set[tuple[float, float]] = set()
    for i, li in enumerate(lines):
        bar.update(1)
        ends = _clip(li, bx)
        if ends is None:
            continue
        on_frame.update(ends)
        (x0, y0), (x1, y1) = ends
        dx, dy = x1 - x0, y1 - y0
        pts = sorted(
            [(x0, y0), (x1, y1)] + [(float(p[0]), float(p[1])) for p in cuts[i]],
            key=lambda q: (q[0] - x0) * dx + (q[1] - y0) * dy,
        )
        segments.extend(LineString([p, q]) for p, q in zip(pts, pts[1:], strict=False) if p != q)
    bar.close()
    frame = box(*bx).exterior
    ring = sorted(on_frame | set(list(frame.coords)[:-1]), key=lambda c: frame.project(Point(c)))
    ring.append(ring[0])
    segments.extend(LineString([p, q]) for p, q in zip(ring, ring[1:], strict=False) if p != q)
    polys = list(polygonize(segments))
    bar = progress(len(polys), "preimage faces read", quiet=quiet, delay=1.0)
    faces = []
    for poly in polys:
        p = poly.representative_point()
        faces.append((poly, world.reading_at((p.x, p.y))))
        bar.update(1)
    bar.close()
    return tuple(faces)


def _extent(poly: Polygon) -> float:
    """The larger side of a polygon's bounding box."""
    x0, y0, x1, y1 = poly.bounds
    return float(max(x1 - x0, y1 - y0))


def face_colour(reading: Reading, labels: Sequence[str]) -> tuple[float, float, float]:
    """A colour per preimage: hue from the nearest landmark (its Voronoi cell), lightness
    and saturation from the next two, so that neighbouring faces differ.

    Examples
    --------
    >>> r = Reading(["b", "a", "c"])
    >>> face_colour(r, "abc") != face_colour(Reading(["b", "c", "a"]), "abc")
    True
    """
    k = len(labels)
    index = {lab: i for i, lab in enumerate(labels)}
    h = _hue(index[reading.order[0]], k)
    l2 = index[reading.order[1]] / k if len(reading) > 1 else 0.5
    l3 = index[reading.order[2]] / k if len(reading) > 2 else 0.5
    return colorsys.hls_to_rgb(h, 0.62 + 0.25 * l2, 0.35 + 0.5 * l3)


def nearest_colour(label: str, labels: Sequence[str]) -> tuple[float, float, float]:
    """The hue of the faces nearest to ``label``, at middle lightness (the colour key)."""
    return colorsys.hls_to_rgb(_hue(list(labels).index(label), len(labels)), 0.72, 0.6)


def _hue(i: int, k: int) -> float:
    """The hue of the ``i``-th of ``k`` labels: the ``k`` hues evenly spaced around the
    colour circle (none nearer to another than ``1/k``), dealt in steps of about 0.38 of the
    circle (the golden section, a step prime to ``k``), so that labels next to each other in
    the list (l3, l4) get hues far apart; a rainbow in label order made them look alike.

    Examples
    --------
    >>> sorted(round(_hue(i, 5), 1) for i in range(5)), round(_hue(1, 5), 1)
    ([0.0, 0.2, 0.4, 0.6, 0.8], 0.4)
    """
    return (i * _hue_step(k) % k) / k if k > 1 else 0.0


@cache
def _hue_step(k: int) -> int:
    """The step prime to ``k`` nearest to the golden section of ``k`` (once per ``k``: a
    map colours tens of thousands of faces)."""
    return min(
        (s for s in range(1, max(k, 2)) if math.gcd(s, k) == 1),
        key=lambda s: abs(s / k - 0.381966),
    )


def plot_preimages(
    landmarks: Landmarks,
    ax: Axes | None = None,
    *,
    bx: Box | None = None,
    label_faces: bool | None = None,
    alpha: float = 0.55,
    key: bool = True,
    quiet: bool = False,
) -> list[Any]:
    """Draw the preimage map (Fig. 2): faces coloured, bisectors, landmarks labelled.

    Parameters
    ----------
    landmarks
        The landmarks (at most about 25: the map has on the order of ``n**4`` faces).
    ax
        Where to draw; a new fitted figure by default.
    bx
        The box drawn (in the landmarks' coordinates); :func:`view_box` by default. Far
        from the origin, or at extents beyond 1e50 or below 1e-50, the map is drawn as
        :func:`drawable` says, and the axes say how.
    label_faces
        Write each face's reading inside it where it fits (default: for at most 5
        landmarks).
    alpha
        Opacity of the faces.
    key
        A colour key outside the data: each hue is the region nearest to one landmark.
    quiet
        No progress bar.

    Returns
    -------
    list
        The artists drawn: the faces, the landmarks, their labels, face labels and key.

    Examples
    --------
    >>> from distorder.world.landmarks import generate
    >>> artists = plot_preimages(generate(4, seed=1), quiet=True)
    >>> [type(a).__name__ for a in artists[:3]]
    ['PolyCollection', 'Labels', 'PathCollection']
    """
    ax = ax or new_axes()
    given = landmarks  # drawn as shift_for says, as every picture (see drawable)
    landmarks, shift = drawn_landmarks(given)
    if bx is not None and shift is not None:
        corners = shift.points(
            [(Fraction(bx[0]), Fraction(bx[1])), (Fraction(bx[2]), Fraction(bx[3]))]
        )
        bx = (*corners[0].tolist(), *corners[1].tolist())
    bx = bx or view_box(landmarks)
    labels = list(landmarks.labels)
    label_faces = len(labels) <= 5 if label_faces is None else label_faces
    faces = preimage_faces(landmarks, bx, quiet=quiet)
    coll = PolyCollection(
        [list(poly.exterior.coords) for poly, _ in faces],
        facecolors=[face_colour(r, labels) for _, r in faces],
        edgecolors="0.35",
        linewidths=0.5 if len(labels) <= 8 else 0.25,
        alpha=alpha,
        zorder=1,
    )
    ax.add_collection(coll)
    artists: list[Any] = [coll]
    # the landmarks' labels as in the other pictures, laid out first: the readings keep clear
    marks = plot_landmarks(landmarks, ax, sizes=(10.0, 9.0))
    if label_faces:
        polys = [poly for poly, _ in faces]
        sep = "" if all(len(x) == 1 for x in labels) else " "
        anchors = [polylabel(poly, tolerance=_extent(poly) / 200) for poly in polys]
        artists.append(
            add_labels(
                ax,
                [sep.join(r.order) for _, r in faces],
                np.array([[p.x, p.y] for p in anchors], dtype=np.float64),
                sizes=FACE_SIZES,
                spots=CENTRE,
                obstacles=landmarks.xy,
                within=polys,
                note=False,
                after=marks[1],
                zorder=4,
                color="0.15",
            )
        )
    artists.extend(marks)
    ax.set_xlim(bx[0], bx[2])
    ax.set_ylim(bx[1], bx[3])
    ax.set_aspect("equal")
    label_axes(ax, given)
    if shift is not None:
        shift.name_axes(ax)
    if key:
        handles: list[Any] = [landmark_handle()]
        handles += [
            Patch(facecolor=nearest_colour(x, labels), edgecolor="0.35", label=f"nearest: {x}")
            for x in labels
        ]
        artists.append(
            legend_outside(
                ax,
                handles,
                title="colour: the nearest landmark\nshade: the 2nd and 3rd nearest",
                title_fontsize=KEY_SIZE,
                fontsize=KEY_SIZE,
                ncols=1 if len(labels) <= 14 else 2,
            )
        )
    fit_figure(ax, legend=key)
    return artists


def landmark_handle() -> Line2D:
    """The legend entry of a landmark, as :func:`plot_landmarks` draws it.

    Examples
    --------
    >>> landmark_handle().get_label()
    'landmark'
    """
    return Line2D([], [], marker="o", color="black", ls="", ms=5, label="landmark")


def plot_landmarks(
    landmarks: Landmarks,
    ax: Axes,
    *,
    labels: bool = True,
    sizes: Sequence[float] = (MIN_SIZE,),
    hull: Sequence[str] = (),
    first: Sequence[str] = (),
    **kw: Any,
) -> list[Any]:
    """Landmarks as black dots with their labels, placed where they do not pile up
    (:class:`~distorder.viz.labels.Labels`: far out with a leader if need be, else counted),
    at ``sizes`` (no label at a point is smaller than :data:`~distorder.viz.labels.MIN_SIZE`;
    the pictures of a run try :data:`~distorder.viz.labels.SIZES`). With a ``hull`` (a
    cycle of labels, as drawn), no label crosses its edges where it has room not to, and
    the labels of its vertices are tried outside it first (:func:`hull_outward`). The labels
    of ``first`` (what the picture is about) are laid out before the others.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (4, 0), (1, 2)])
    >>> dots, names = plot_landmarks(L, new_axes())
    >>> names.texts
    ['l1', 'l2', 'l3']
    """
    style: dict[str, Any] = {"s": 28, "c": "black", "zorder": 5} | kw
    out: list[Any] = [ax.scatter(landmarks.xy[:, 0], landmarks.xy[:, 1], **style)]
    if labels:
        around: dict[str, Any] = {}
        if len(hull) >= 3:
            ring = np.array([landmarks[x] for x in hull], dtype=np.float64)
            around = {
                "outward": hull_outward(landmarks, hull),
                "lines": np.stack([ring, np.roll(ring, -1, axis=0)], axis=1),
            }
        index = {x: i for i, x in enumerate(landmarks.labels)}
        around["first"] = [index[x] for x in first if x in index]
        names: Labels = add_labels(ax, list(landmarks.labels), landmarks.xy, sizes=sizes, **around)
        out.append(names)
    return out


def hull_outward(landmarks: Landmarks, hull: Sequence[str]) -> NDArray[np.float64]:
    """For each landmark, the direction out of the hull cycle ``hull`` at it: at a vertex
    the sum of the unit vectors from its two neighbours on the cycle (the bisector of the
    angle outside), ``(0, 0)`` for a landmark not on it.

    Examples
    --------
    >>> L = Landmarks.from_points([(0, 0), (4, 0), (0, 4), (1, 1)])
    >>> hull_outward(L, ["l1", "l2", "l3"]).round(3).tolist()
    [[-1.0, -1.0], [1.707, -0.707], [-0.707, 1.707], [0.0, 0.0]]
    """
    out = np.zeros((len(landmarks), 2))
    index = {lab: k for k, lab in enumerate(landmarks.labels)}
    for j, x in enumerate(hull):
        p = np.asarray(landmarks[x], dtype=np.float64)
        for q in (landmarks[hull[j - 1]], landmarks[hull[(j + 1) % len(hull)]]):
            d = p - np.asarray(q, dtype=np.float64)
            n = float(np.hypot(*d))
            if n > 0:
                out[index[x]] += d / n
    return out
