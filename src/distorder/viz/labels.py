"""Labels that do not pile up: placed when the figure is drawn, never over one another,
each read as its own point's.

Each label first tries a few spots next to its point (:data:`AROUND`, upper right first),
at a few font sizes (smaller where it is crowded), none below :data:`MIN_SIZE` (but for
labels inside regions, which fit their region): a label too small to read is no better
than one left out. A spot is taken if it lies inside the
axes, overlaps no label placed before and covers no point, and if the label's own point
is plainly the nearest to it: every other point is at least :data:`NEAR` points farther
from the label (points that coincide on the page excepted), so that no reader gives it
to a neighbour. Crowded points choose first, so isolated points, which have room
anywhere, make way.

A label with no free spot next to its point then tries spots farther out, in rings
(:data:`LEADS`) starting from the side away from its neighbours, and is joined to its
point by a thin leader line, the way ``annotate`` with ``arrowprops`` or adjustText draw
them (grey, in fine round dots, on a white halo: a style no picture draws its data in, so
that it is not read as a line of the map, such as a route's dotted straight line). A far spot
must keep clear of every other point, and its leader must cross no label, no other leader
and pass by no other point. A label that finds no spot even then is left out and named in
:attr:`Labels.omitted`, and the figure says so in a note under the axes ("2 labels not
shown (no room): a, b"). When only a few are left out, the layout is tried again with them
choosing first (:data:`ROUNDS`); a full figure stops searching far out (:data:`FULL`).
The layout is deterministic, and redone whenever the view, the size or the resolution
changes.

Examples
--------
>>> import numpy as np
>>> from distorder.viz import new_axes
>>> ax = new_axes(3, 3)
>>> ax.set_xlim(-1, 11); ax.set_ylim(-1, 11)  # doctest: +ELLIPSIS
(...)
>>> square = [[5.0, 5.0], [5.0, 5.5], [5.5, 5.0], [5.5, 5.5]]
>>> xy = np.array([[0.0, 0.0], *square, [5.25, 5.25]])  # f in the middle of the square
>>> labels = add_labels(ax, ["a", "b", "c", "d", "e", "f"], xy)
>>> ax.figure.canvas.draw()
>>> labels.shown, labels.omitted, [labels.texts[p.i] for p in labels.placed if p.leader]
(6, [], ['f'])
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from matplotlib import patheffects
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backend_bases import RendererBase
from matplotlib.collections import LineCollection
from matplotlib.text import Text
from matplotlib.transforms import Bbox, IdentityTransform
from numpy.typing import NDArray
from shapely.geometry import Polygon, box

from .._words import many
from ._figure import fallback_fonts, with_fallbacks

__all__ = [
    "AROUND",
    "CENTRE",
    "LEADER",
    "LEADS",
    "MIN_SIZE",
    "NAMED",
    "NEAR",
    "SIZES",
    "LONGEST",
    "Labels",
    "Placed",
    "add_labels",
    "omitted_words",
    "short",
]

Spot = tuple[float, float, str, str]  # offset in points, horizontal and vertical alignment
AROUND: tuple[Spot, ...] = (
    (4, 4, "left", "bottom"),
    (-4, 4, "right", "bottom"),
    (4, -4, "left", "top"),
    (-4, -4, "right", "top"),
    (6, 0, "left", "center"),
    (-6, 0, "right", "center"),
    (0, 6, "center", "bottom"),
    (0, -6, "center", "top"),
)
"""Spots next to a point, tried in this order."""
CENTRE: tuple[Spot, ...] = ((0, 0, "center", "center"),)
"""A label centred on its anchor (for labels inside regions)."""
MIN_SIZE = 9.0
"""The smallest font size of a label, in points: smaller sizes asked for are raised to it.
At the pictures' 100 dpi a capital is then 9 pixels tall (at 6 points it was 6, and an
"F" under its halo lost its bars); where 9 points do not fit, the label goes farther out
or is left out and counted in the note."""
SIZES = (10.0, 9.0)
"""The font sizes of landmark labels in the pictures, tried largest first."""
LEADER: dict[str, Any] = {
    "colors": "0.45",
    "linewidths": 1.0,
    "linestyles": (0, (0.01, 2.2)),
    "capstyle": "round",
}
"""How leader lines are drawn: grey round dots, 1 point wide, 2.2 points apart (the dash
pattern scales with the width); no picture draws data so (a route's straight line is dark,
in longer dashes)."""
NEAR = 3.0
"""How much nearer (in points) a label's own point is than any other point, at a spot
next to it; and, beyond the dots' radius, how far a leader's label keeps from other points."""
LEADS: tuple[float, ...] = (10.0, 14.0, 18.0, 24.0, 32.0, 42.0)
"""How far out (in points) the far spots lie, nearest ring first."""
DIRECTIONS = 24
"""Far spots per ring, evenly around the point."""
ROUNDS, RETRY = 6, 12
"""Layouts tried at most, while at most ``RETRY`` labels are left out: each again with the
labels left out so far choosing first (the latest first); the layout that shows the most
is kept."""
FULL = 100
"""After this many labels found no far spot, a layout searches no farther for the rest
(the figure is full: the search would cost much and find little)."""

Box = tuple[float, float, float, float]
Segment = tuple[float, float, float, float]
_X0 = {"left": 0.0, "center": 0.5, "right": 1.0}  # the share of the width left of the anchor
_Y0 = {"bottom": 0.0, "center": 0.5, "top": 1.0}


class Placed(NamedTuple):
    """A label the layout placed: its index ``i``, its box and, at a far spot, its leader line
    (both in display coordinates; the leader runs from beside the point to the box)."""

    i: int
    box: Box
    leader: Segment | None


class _Spot(NamedTuple):
    x: float
    y: float
    ha: str
    va: str
    size: float
    box: Box
    leader: Segment | None


class Labels(Artist):
    """Text labels at data points, laid out at draw time (see the module's docstring).

    Parameters
    ----------
    texts, xy
        The labels and their anchors in data coordinates, ``(n, 2)``.
    sizes
        Font sizes in points, tried largest first; for a label at a point none below
        :data:`MIN_SIZE` (smaller ones are raised to it), while a label inside a region
        (``within``) takes them as they are, to fit its region.
    spots
        Where a label may sit relative to its anchor (:data:`AROUND` or :data:`CENTRE`).
    obstacles
        Points (data coordinates) no label may cover, each a disc of ``radius`` points;
        by default the anchors themselves.
    within
        For each label, a region (data coordinates) the label must fit inside, or None.
        A label with a region gets no leader.
    leaders
        Whether a label with no room next to its point may sit farther out with a leader.
    outward
        For each label, a direction ``(dx, dy)`` (data coordinates: the way out of a hull
        at its vertex), or ``(0, 0)`` for none (the default for all): a label with one
        takes spots on that side of its point only, nearest to it first, next to the
        point or farther out with a leader straight out; with none free there, any spot
        next to the point rather than be left out.
    lines
        Segments ``(m, 2, 2)`` (data coordinates) no label may cross, such as the hull's
        edges, nor a leader; a label that finds no spot clear of them then takes one next
        to its point that crosses them rather than be left out.
    after
        Labels of the same axes laid out first, whose boxes these keep clear of (a
        preimage map's readings clear of its landmarks' labels).
    first
        Indices of the labels that matter most (a patrol's ``W``, a route's stops), laid out
        first, in this order; the others by how crowded their points are.
    note
        Whether the figure says, under the axes, how many labels it left out.
    text
        Further :class:`matplotlib.text.Text` properties (colour, weight, ...).

    Examples
    --------
    >>> import numpy as np
    >>> from distorder.viz import new_axes
    >>> ax = new_axes(2, 2)
    >>> text = "a label far too long to fit in so small a picture, even at nine points"
    >>> labels = add_labels(ax, [text], np.array([[0.5, 0.5]]))
    >>> ax.figure.canvas.draw()
    >>> labels.omitted == [text], labels.shown, labels.note.get_text()[:30]
    (True, 0, '1 label not shown (no room): a')
    """

    def __init__(
        self,
        texts: Sequence[str],
        xy: NDArray[np.float64],
        *,
        sizes: Sequence[float] = (8.0, 7.0, 6.0),
        spots: Sequence[Spot] = AROUND,
        obstacles: NDArray[np.float64] | None = None,
        radius: float = 3.0,
        within: Sequence[Polygon | None] | None = None,
        leaders: bool = True,
        note: bool = True,
        outward: NDArray[np.float64] | None = None,
        lines: NDArray[np.float64] | None = None,
        after: Labels | None = None,
        first: Sequence[int] = (),
        zorder: float = 6,
        **text: Any,
    ) -> None:
        super().__init__()
        self.texts = list(texts)
        self.first = list(dict.fromkeys(first))  # the labels that matter most choose first
        self.xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        # a label inside a region (a preimage's face) is sized to fit it; one at a point
        # is never smaller than MIN_SIZE
        self.region_sizes = sorted({float(z) for z in sizes}, reverse=True)
        self.sizes = sorted({max(z, MIN_SIZE) for z in self.region_sizes}, reverse=True)
        self.spots = list(spots)
        # each label's spots: with an outward direction, those on its side only (nearest
        # to it first), unless no spot there is free (see _layout)
        self.outward = np.zeros((len(self.texts), 2))
        if outward is not None:
            self.outward = np.asarray(outward, dtype=np.float64).reshape(-1, 2)
        self.spot_order = [self.spots] * len(self.texts)
        self.out_spots = [self.spots] * len(self.texts)
        for i, (ux, uy) in enumerate(self.outward):
            if ux or uy:
                cos = [_cosine(sp[0], sp[1], float(ux), float(uy)) for sp in self.spots]
                order = [self.spots[k] for k in np.argsort([-c for c in cos], kind="stable")]
                self.spot_order[i] = order
                self.out_spots[i] = [sp for sp in order if _cosine(sp[0], sp[1], ux, uy) > 0]
        self._strict = True
        self.after = after
        segs = np.empty((0, 2, 2)) if lines is None else np.asarray(lines, np.float64)
        self.lines = segs.reshape(-1, 2, 2)
        self.obstacles = self.xy if obstacles is None else np.asarray(obstacles).reshape(-1, 2)
        self.radius = radius
        self.within = list(within) if within is not None else [None] * len(self.texts)
        self.use_leaders, self.use_note = leaders, note
        # a white halo keeps a label readable where it crosses a line
        halo = [patheffects.withStroke(linewidth=2.2, foreground="white")]
        # (any Text property a caller passes; matplotlib checks them, not this class);
        # not snapped: a text with a halo is drawn as paths, and Agg snaps the straight
        # strokes of "F" or "E" to whole pixels, where the thin bars of a small one vanish
        # characters its font lacks fall back to another installed font (CJK labels)
        fonts = {"fontfamily": with_fallbacks()} if fallback_fonts() else {}
        self.text_props: dict[str, Any] = {
            "color": "black",
            "path_effects": halo,
            "snap": False,
            "parse_math": False,  # a label is text as written: 'a$b$c' is no formula
            **fonts,
        } | text
        self.set_zorder(zorder)
        self.set_clip_on(False)  # the note sits under the axes (and counts in a tight bbox)
        self._key: tuple[Any, ...] | None = None
        self._placed: list[tuple[Text, Placed]] = []
        self._lines: LineCollection | None = None
        self._extent: dict[tuple[str, float, float], tuple[float, float]] = {}  # text, size, px
        self.omitted: list[str] = []
        self.note: Text | None = None

    @property
    def shown(self) -> int:
        """How many labels the last layout placed."""
        return len(self._placed)

    @property
    def placed(self) -> list[Placed]:
        """The labels the last layout placed, with their boxes and leaders."""
        return [p for _, p in self._placed]

    @property
    def boxes(self) -> list[Box]:
        """The display-space boxes ``(x0, y0, x1, y1)`` of the labels the last layout placed."""
        return [p.box for _, p in self._placed]

    @property
    def leaders(self) -> list[Segment]:
        """The leader lines ``(x0, y0, x1, y1)`` of the last layout, in display space."""
        return [p.leader for _, p in self._placed if p.leader is not None]

    def _measure(self, s: str, size: float, renderer: RendererBase) -> tuple[float, float]:
        """The extent of ``s`` in pixels at ``size`` (hinted text does not scale exactly)."""
        key = (s, size, _px(renderer))
        if key not in self._extent:
            t = Text(0, 0, s, fontsize=size, **self.text_props)
            t.set_figure(self.get_figure(root=True))  # type: ignore[arg-type]
            bb = t.get_window_extent(renderer)
            self._extent[key] = (bb.width, bb.height)
        return self._extent[key]

    def _layout(self, renderer: RendererBase) -> list[tuple[Text, Placed]]:
        ax = self.axes
        assert ax is not None
        key = (
            tuple(ax.transData.get_matrix().ravel().tolist()),
            tuple(ax.bbox.bounds),
            _px(renderer),
        )
        if key == self._key:
            return self._placed
        self._key, self._placed = key, []
        px = _px(renderer)
        anchors = ax.transData.transform(self.xy) if len(self.xy) else self.xy
        obst = ax.transData.transform(self.obstacles) if len(self.obstacles) else self.obstacles
        # the points a label must not be read as belonging to: obstacles and anchors
        points = obst if self.obstacles is self.xy else np.concatenate([obst, anchors])
        frame = ax.bbox.bounds
        to_data = ax.transData.inverted()
        m = self.lines.reshape(-1, 2)
        lines = ax.transData.transform(m).reshape(-1, 4) if len(m) else _NO_LINES
        # crowded anchors choose first: count the others within 40 points
        if len(anchors) > 1:
            d = np.hypot(*(anchors[:, None, :] - anchors[None, :, :]).transpose(2, 0, 1))
            near = d < 40 * px
            crowd = near.sum(axis=1)
        else:
            near = np.ones((len(anchors), len(anchors)), dtype=bool)
            crowd = np.zeros(len(anchors), dtype=int)
        rank = {i: k for k, i in enumerate(self.first)}
        order = sorted(
            range(len(self.texts)), key=lambda i: (rank.get(i, len(rank)), -int(crowd[i]), i)
        )

        def attempt(order: list[int]) -> dict[int, _Spot]:
            room = _Room(frame, obst, points, self.radius * px, NEAR * px, lines)
            if self.after is not None:  # the boxes of the labels laid out first
                room.boxes = np.array([p.box for _, p in self.after._layout(renderer)])
                room.boxes = room.boxes.reshape(-1, 4)
            found: dict[int, _Spot] = {}
            failed = 0
            for i in order:  # next to the point, else farther out with a leader
                spot = self._next_to(i, anchors[i], room, px, renderer, to_data)
                if spot is None and self.use_leaders and self.within[i] is None and failed < FULL:
                    away = anchors[i] - anchors[near[i]].mean(axis=0)
                    spot = self._far(i, anchors[i], away, room, px, renderer)
                    failed += spot is None
                if spot is None and (len(lines) or np.any(self.outward[i])):
                    # across a line, or on the inner side, rather than left out
                    room.lines, self._strict = _NO_LINES, False
                    spot = self._next_to(i, anchors[i], room, px, renderer, to_data)
                    room.lines, self._strict = lines, True
                if spot is not None:
                    found[i] = spot
                    room.take(spot)
            return found

        # a few labels left out: again, those first (see ROUNDS)
        def score(got: dict[int, _Spot]) -> tuple[int, int, int]:
            """The labels of ``self.first`` shown, those beside their points, all shown."""
            mine = [got[i] for i in self.first if i in got]
            return len(mine), sum(s.leader is None for s in mine), len(got)

        found = last = attempt(order)
        first: list[int] = []
        for _ in range(ROUNDS - 1):
            missing = [i for i in order if i not in last]
            if not missing or len(missing) > RETRY:
                break
            first = list(dict.fromkeys(missing + first))
            ahead = [i for i in self.first if i in first] + [i for i in first if i not in rank]
            order = ahead + [i for i in order if i not in ahead]
            last = attempt(order)
            if score(last) > score(found):
                found = last
        self.omitted = [t for i, t in enumerate(self.texts) if i not in found]
        fig = self.get_figure(root=True)
        for i in order:
            if i not in found:
                continue
            s = found[i]
            t = Text(
                s.x,
                s.y,
                self.texts[i],
                fontsize=s.size,
                ha=s.ha,
                va=s.va,
                transform=IdentityTransform(),
                **self.text_props,
            )
            t.set_figure(fig)  # type: ignore[arg-type]
            self._placed.append((t, Placed(i, s.box, s.leader)))
        segs = [[(s[0], s[1]), (s[2], s[3])] for s in self.leaders]
        # fine grey dots on a white halo: not to be read as one of the lines of the map
        self._lines = LineCollection(
            segs,
            transform=IdentityTransform(),
            path_effects=[patheffects.withStroke(linewidth=2.4, foreground="white")],
            **LEADER,
        )
        self._lines.set_figure(fig)  # type: ignore[arg-type]
        self.note = None
        if self.use_note and self.omitted:
            self.note = Text(
                0,
                0,
                omitted_words(self.omitted),
                parse_math=False,
                fontsize=8,
                fontfamily=self.text_props.get("fontfamily"),
                color="0.3",
                style="italic",
                ha="right",
                va="top",
                transform=IdentityTransform(),
            )
            self.note.set_figure(fig)  # type: ignore[arg-type]
        return self._placed

    def _next_to(
        self,
        i: int,
        anchor: NDArray[np.float64],
        room: _Room,
        px: float,
        renderer: RendererBase,
        to_data: Any,
    ) -> _Spot | None:
        """The first free spot next to point ``i`` that reads as its own, or None (a size
        at a time, largest first: a smaller size is measured only if needed)."""
        region = self.within[i]
        for size in self.sizes if region is None else self.region_sizes:
            w, h = self._measure(self.texts[i], size, renderer)
            cands: list[_Spot] = []
            for dx, dy, ha, va in (self.out_spots if self._strict else self.spot_order)[i]:
                x, y = float(anchor[0]) + dx * px, float(anchor[1]) + dy * px
                x0, y0 = x - _X0[ha] * w, y - _Y0[va] * h
                cands.append(
                    _Spot(x, y, ha, va, size, (x0 - 1, y0 - 1, x0 + w + 1, y0 + h + 1), None)
                )
            ok = room.free(np.array([c.box for c in cands]), anchor, None)
            for c, good in zip(cands, ok, strict=True):
                if not good:
                    continue
                if region is not None:
                    corners = [(c.box[0], c.box[1]), (c.box[2], c.box[3])]
                    (u0, v0), (u1, v1) = to_data.transform(corners)
                    if not region.contains(box(u0, v0, u1, v1)):
                        continue
                return c
        return None

    def _far(
        self,
        i: int,
        anchor: NDArray[np.float64],
        away: NDArray[np.float64],
        room: _Room,
        px: float,
        renderer: RendererBase,
    ) -> _Spot | None:
        """The first free spot farther out from point ``i`` (nearest ring first, each ring
        from the side away from the neighbours) whose leader is clear, or None."""
        left, bottom, fw, fh = room.frame
        ax_, ay_ = float(anchor[0]), float(anchor[1])
        if not (left <= ax_ <= left + fw and bottom <= ay_ <= bottom + fh):
            return None  # a point out of view gets no leader into the view
        out = self.outward[i]
        if np.any(out):  # straight out (of a hull), and only on that side
            away = out
        phi = math.atan2(float(away[1]), float(away[0])) if np.any(away) else math.pi / 4
        turn = 2 * np.pi * np.arange(DIRECTIONS) / DIRECTIONS
        off = np.abs(np.remainder(turn - phi + np.pi, 2 * np.pi) - np.pi)  # from phi
        by = np.argsort(off, kind="stable")
        turn, off = turn[by], off[by]
        if np.any(out):
            turn = turn[off < np.pi / 2]
        n = len(turn)
        c, s = np.cos(turn), np.sin(turn)
        # the side of the box the spot is on: its left, middle or right; bottom, middle, top
        fx = np.where(c > 0.5, 0.0, np.where(c < -0.5, 1.0, 0.5))
        fy = np.where(s > 0.5, 0.0, np.where(s < -0.5, 1.0, 0.5))
        wh = np.array([self._measure(self.texts[i], size, renderer) for size in self.sizes])
        w = np.repeat(wh[:, 0], n)
        h = np.repeat(wh[:, 1], n)
        fx, fy = np.tile(fx, len(self.sizes)), np.tile(fy, len(self.sizes))
        c, s = np.tile(c, len(self.sizes)), np.tile(s, len(self.sizes))
        for dist in LEADS:  # a ring at a time: most labels find a spot on the first
            x, y = ax_ + dist * px * c, ay_ + dist * px * s
            x0, y0 = x - fx * w, y - fy * h
            boxes = np.stack([x0 - 1, y0 - 1, x0 + w + 1, y0 + h + 1], axis=1)
            leaders = _leaders(anchor, boxes, room.r)
            hit = np.flatnonzero(room.free(boxes, anchor, leaders))
            if len(hit):
                k = int(hit[0])
                size = self.sizes[k // n]
                ha = "left" if fx[k] == 0 else "right" if fx[k] == 1 else "center"
                va = "bottom" if fy[k] == 0 else "top" if fy[k] == 1 else "center"
                b = tuple(float(v) for v in boxes[k])
                lead = tuple(float(v) for v in leaders[k])
                return _Spot(float(x[k]), float(y[k]), ha, va, size, b, lead)  # type: ignore[arg-type]
        return None

    def _note_at(self, renderer: RendererBase) -> None:
        """Put the note under the axes, at their right, below the tick labels."""
        ax = self.axes
        if self.note is None or ax is None:
            return
        below = ax.xaxis.get_tightbbox(renderer)
        y = min(ax.bbox.y0, below.y0 if below is not None else ax.bbox.y0)
        self.note.set_position((ax.bbox.x1, y - 2 * _px(renderer)))

    def draw(self, renderer: RendererBase) -> None:
        if not self.get_visible():
            return
        placed = self._layout(renderer)
        if self._lines is not None and self.leaders:
            self._lines.draw(renderer)
        for t, _ in placed:
            t.draw(renderer)
        if self.note is not None:
            self._note_at(renderer)
            self.note.draw(renderer)

    def get_window_extent(self, renderer: RendererBase | None = None) -> Bbox:
        if renderer is None:
            return Bbox.null()
        placed = self._layout(renderer)
        boxes = [Bbox.from_extents(*p.box) for _, p in placed]
        if self.note is not None:
            self._note_at(renderer)
            boxes.append(self.note.get_window_extent(renderer))
        return Bbox.union(boxes) if boxes else Bbox.null()


NAMED = (5, 3)
"""The labels a note names: all of them up to the first number left out, else the second
number of them and how many more (the HTML viewer's note follows the same rule)."""
LONGEST = 24
"""The most characters of a label a note or a legend writes: a longer one is cut, with an
ellipsis (a 300-character label in full stretched a picture to 2459 pixels)."""


def short(label: str, longest: int = LONGEST) -> str:
    """A label as a note or a legend writes it: at most ``longest`` characters, a longer
    one cut with an ellipsis (the HTML viewer's note cuts alike).

    Examples
    --------
    >>> short("Vaduz"), short("x" * 30)
    ('Vaduz', 'xxxxxxxxxxxxxxxxxxxxxxx…')
    """
    return label if len(label) <= longest else label[: longest - 1] + "…"


def omitted_words(omitted: Sequence[str]) -> str:
    """What a figure says of the labels it left out: how many, and which (:data:`NAMED`).

    Examples
    --------
    >>> omitted_words(["Vaduz", "San Marino"])
    '2 labels not shown (no room): Vaduz, San Marino'
    >>> omitted_words([f"l{k}" for k in range(40)])
    '40 labels not shown (no room): l0, l1, l2 and 37 more'
    >>> omitted_words([f"l{k}" for k in range(2000)])[-17:]
    'l2 and 1,997 more'
    >>> omitted_words(["a" * 300])
    '1 label not shown (no room): aaaaaaaaaaaaaaaaaaaaaaa…'
    """
    n = len(omitted)
    words = f"{many(n, 'label')} not shown (no room): "
    if n <= NAMED[0]:
        return words + ", ".join(map(short, omitted))
    return words + ", ".join(map(short, omitted[: NAMED[1]])) + f" and {n - NAMED[1]:,} more"


_NO_LINES = np.empty((0, 4))


def _cosine(ax_: float, ay: float, bx: float, by: float) -> float:
    """The cosine of the angle between two directions (0 if either is none)."""
    n = math.hypot(ax_, ay) * math.hypot(bx, by)
    return (ax_ * bx + ay * by) / n if n else 0.0


def _px(renderer: RendererBase) -> float:
    """Pixels per point."""
    return float(renderer.points_to_pixels(1.0))  # type: ignore[arg-type]


def _leaders(
    anchor: NDArray[np.float64], boxes: NDArray[np.float64], r: float
) -> NDArray[np.float64]:
    """Leaders ``(x0, y0, x1, y1)`` from just outside the point's dot (``r`` pixels out) to
    the nearest point of each label's box."""
    end = np.clip(anchor, boxes[:, :2], boxes[:, 2:])
    d = end - anchor
    n = np.hypot(d[:, 0], d[:, 1])
    start = anchor + r * d / np.where(n > 0, n, 1.0)[:, None]
    return np.concatenate([start, end], axis=1)


class _Room:
    """What the labels placed so far leave free: boxes, leaders, points (display space)."""

    def __init__(
        self,
        frame: tuple[float, float, float, float],
        obstacles: NDArray[np.float64],
        points: NDArray[np.float64],
        r: float,
        near: float,
        lines: NDArray[np.float64] = _NO_LINES,
    ) -> None:
        self.frame, self.obstacles, self.points = frame, obstacles, points
        self.r, self.near = r, near
        self.lines = lines  # segments no label or leader may cross (display space)
        self.boxes = np.empty((0, 4))
        self.leaders = np.empty((0, 4))

    def take(self, spot: _Spot) -> None:
        self.boxes = np.vstack([self.boxes, spot.box])
        if spot.leader is not None:
            self.leaders = np.vstack([self.leaders, spot.leader])

    def free(
        self,
        boxes: NDArray[np.float64],
        anchor: NDArray[np.float64],
        leaders: NDArray[np.float64] | None,
    ) -> NDArray[np.bool_]:
        """Which candidate boxes (next to ``anchor``, or far with ``leaders``) are free.

        The tests run cheapest first, each on the candidates the ones before left, and
        each against what lies within reach of those only."""
        fx, fy, fw, fh = self.frame
        ok = np.zeros(len(boxes), dtype=bool)
        idx = np.flatnonzero(
            (boxes[:, 0] >= fx)
            & (boxes[:, 1] >= fy)
            & (boxes[:, 2] <= fx + fw)
            & (boxes[:, 3] <= fy + fh)
        )
        reach = self.r + self.near
        own_point = anchor.reshape(1, 2)
        far = leaders is not None

        def near(items: NDArray[np.float64], grow: float, segs: bool = False) -> Any:
            b = boxes[idx]
            lo, hi = b[:, :2].min(axis=0) - grow, b[:, 2:].max(axis=0) + grow
            if segs and leaders is not None:
                s = leaders[idx]
                lo = np.minimum(lo, np.minimum(s[:, :2], s[:, 2:]).min(axis=0) - grow)
                hi = np.maximum(hi, np.maximum(s[:, :2], s[:, 2:]).max(axis=0) + grow)
            if items.shape[1] == 2:
                return items[_within(items, lo, hi)]
            return items[_near_box(items, lo, hi)]

        def keep(mask: Any) -> bool:
            nonlocal idx
            idx = idx[mask]
            return len(idx) > 0

        if not len(idx):
            return ok
        if not keep(~_overlap(boxes[idx], near(self.boxes, 0.0)).any(axis=1)):
            return ok
        if not keep((_box_distance(boxes[idx], near(self.obstacles, reach)) >= self.r).all(1)):
            return ok
        # the label reads as its point's: next to it, every other point is NEAR farther;
        # far out, other points keep clear, and for a short leader stay farther than its
        # own point (a leader too short to see does not tell whose the label is); points
        # that coincide with the anchor on the page cannot be told from it
        pts = near(self.points, 2 * reach)
        pts = pts[np.hypot(*(pts - anchor).T) > self.r]
        own = _box_distance(boxes[idx], own_point)[:, 0]
        d = _box_distance(boxes[idx], pts)
        if far:
            plain = (d >= np.minimum(own + self.near, 2 * reach)[:, None]).all(axis=1)
        else:
            plain = (d >= (own + self.near)[:, None]).all(axis=1) | (own == 0)
        if not keep(plain):
            return ok
        if len(self.leaders) and not keep(~_hits(near(self.leaders, 0.0), boxes[idx]).any(0)):
            return ok
        if len(self.lines) and not keep(~_hits(near(self.lines, 0.0), boxes[idx]).any(0)):
            return ok
        if leaders is not None:  # the leader crosses no label, passes by no point and
            # crosses no other leader
            if not keep(~_hits(leaders[idx], near(self.boxes, 0.0, True)).any(axis=1)):
                return ok
            obst = near(self.obstacles, reach, True)
            obst = obst[np.hypot(*(obst - anchor).T) > self.r]  # it starts at its own
            if not keep((_segment_distance(leaders[idx], obst) >= self.r).all(axis=1)):
                return ok
            if len(self.leaders) and not keep(
                ~_cross(leaders[idx], near(self.leaders, 0.0, True)).any(axis=1)
            ):
                return ok
            if len(self.lines) and not keep(
                ~_cross(leaders[idx], near(self.lines, 0.0, True)).any(axis=1)
            ):
                return ok
        ok[idx] = True
        return ok


def _within(p: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64]) -> Any:
    return (p[:, 0] >= lo[0]) & (p[:, 0] <= hi[0]) & (p[:, 1] >= lo[1]) & (p[:, 1] <= hi[1])


def _near_box(b: NDArray[np.float64], lo: NDArray[np.float64], hi: NDArray[np.float64]) -> Any:
    """Which boxes (or segments' bounding boxes) meet the box ``lo``-``hi``."""
    x0, x1 = np.minimum(b[:, 0], b[:, 2]), np.maximum(b[:, 0], b[:, 2])
    y0, y1 = np.minimum(b[:, 1], b[:, 3]), np.maximum(b[:, 1], b[:, 3])
    return (x0 <= hi[0]) & (lo[0] <= x1) & (y0 <= hi[1]) & (lo[1] <= y1)


def _overlap(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.bool_]:
    """``(len(a), len(b))``: whether the boxes' interiors meet."""
    A, B = a[:, None, :], b[None, :, :]
    return (
        (A[..., 0] < B[..., 2])
        & (B[..., 0] < A[..., 2])
        & (A[..., 1] < B[..., 3])
        & (B[..., 1] < A[..., 3])
    )


def _box_distance(b: NDArray[np.float64], p: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(len(b), len(p))``: the distance from each point to each box (0 inside)."""
    dx = np.maximum(np.maximum(b[:, None, 0] - p[None, :, 0], 0.0), p[None, :, 0] - b[:, None, 2])
    dy = np.maximum(np.maximum(b[:, None, 1] - p[None, :, 1], 0.0), p[None, :, 1] - b[:, None, 3])
    return np.asarray(np.hypot(dx, dy))


def _segment_distance(s: NDArray[np.float64], p: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(len(s), len(p))``: the distance from each point to each segment."""
    a, d = s[:, None, :2], (s[:, 2:] - s[:, :2])[:, None, :]
    q = p[None, :, :] - a
    dd = (d * d).sum(axis=2)
    t = np.clip((q * d).sum(axis=2) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    return np.asarray(np.hypot(*(q - t[..., None] * d).transpose(2, 0, 1)))


def _hits(s: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.bool_]:
    """``(len(s), len(b))``: whether each segment passes through each box's interior
    (Liang and Barsky's clipping: the parameter range left inside the box is not empty)."""
    x, y = s[:, None, 0], s[:, None, 1]
    dx, dy = (s[:, 2] - s[:, 0])[:, None], (s[:, 3] - s[:, 1])[:, None]
    lo = np.zeros((len(s), len(b)))
    hi = np.ones((len(s), len(b)))
    inside = np.ones((len(s), len(b)), dtype=bool)
    for p, q in (
        (-dx, x - b[None, :, 0]),
        (dx, b[None, :, 2] - x),
        (-dy, y - b[None, :, 1]),
        (dy, b[None, :, 3] - y),
    ):
        p = np.broadcast_to(p, lo.shape)
        q = np.broadcast_to(q, lo.shape)
        zero = p == 0
        inside &= ~(zero & (q <= 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(zero, 0.0, q / np.where(zero, 1.0, p))
        lo = np.where(~zero & (p < 0), np.maximum(lo, t), lo)
        hi = np.where(~zero & (p > 0), np.minimum(hi, t), hi)
    return inside & (lo < hi)


def _cross(s: NDArray[np.float64], o: NDArray[np.float64]) -> NDArray[np.bool_]:
    """``(len(s), len(o))``: whether the segments cross (proper crossings)."""

    def side(a: Any, b: Any, c: Any) -> Any:
        return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (
            c[..., 0] - a[..., 0]
        )

    p, q = s[:, None, :2], s[:, None, 2:]
    u, v = o[None, :, :2], o[None, :, 2:]
    return np.asarray((side(p, q, u) * side(p, q, v) < 0) & (side(u, v, p) * side(u, v, q) < 0))


def add_labels(ax: Axes, texts: Sequence[str], xy: NDArray[np.float64], **kw: Any) -> Labels:
    """Add a :class:`Labels` artist to ``ax`` and return it (keywords as for ``Labels``;
    see the examples there and in the module)."""
    labels = Labels(texts, xy, **kw)
    ax.add_artist(labels)
    return labels
