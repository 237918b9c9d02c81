"""Animations of a whole run: GIF (Pillow, no ffmpeg), MP4 (ffmpeg), or the HTML viewer.

Frames are rendered one at a time on a headless canvas and streamed to the file: a GIF is
written frame by frame against one fixed palette, an MP4 is piped to ffmpeg, so memory does
not grow with the length of the run. Long runs are subsampled to a frame budget; the
circumcenters reached are drawn as markers that stay, so every navigation's end is visible
even when its own frame was skipped.

A long run stays readable: the path of the navigation under way is bold, the last few
navigations before it (:data:`RECENT`) are drawn faded in their primitives' colours, and
everything earlier is a thin grey trace, its circumcenters small. A patrol's set ``W`` is
drawn as the still picture draws it (:func:`~distorder.viz.tasks.plot_patrol_set`) from
the moment the robot knows it, and the protected landmarks ``M`` are ringed throughout.

Each frame says in words where the run is ("navigation 12 of 46: circumcenter of a, b, c")
and what the robot does; a legend sits beside the map. The map keeps the landmarks' frame,
so they stay readable; when the path runs far outside it, an inset beside the map shows the
whole run, the map's frame in it, and the robot wherever it is.

See :func:`animate` for an example.
"""

from __future__ import annotations

import contextlib
import io
import shutil
import struct
import subprocess
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, BinaryIO, NamedTuple

import numpy as np
from matplotlib.artist import Artist
from matplotlib.collections import LineCollection
from matplotlib.legend_handler import HandlerTuple
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle
from numpy.typing import NDArray
from PIL import Image

from ..progress import progress
from ..world import World
from ..world.record import RunRecord
from ._figure import atomic_path, drawn_landmarks, glyph_notice, new_figure
from .html import write_viewer
from .labels import SIZES, short
from .preimages import label_axes, plot_landmarks
from .result import EDGE, EDGE_WORDS, ERROR, PROTECTED, edges_found, plot_protected
from .tasks import GREEDY, plot_patrol_set
from .trajectory import (
    EARLIER_WORDS,
    MOTION_COLOURS,
    MOTION_NAMES,
    NAVIGATION_COLOUR,
    drawn_points,
    frame_indices,
    legend_handles,
    map_view,
    motion_words,
    navigation_at,
    navigation_ends,
    segments,
)

__all__ = [
    "FFMPEG_HINT",
    "RECENT",
    "GifStream",
    "Mp4Stream",
    "Patrol",
    "animate",
    "ffmpeg_executable",
]

RECENT = 3
"""How many navigations before the one under way keep their colours (faded)."""


class Patrol(NamedTuple):
    """A patrol to draw over an animation: the set ``W``, its cycle (the hull of ``W``),
    the protected landmarks ``M`` and after how many of the record's navigations the robot
    knows ``W`` (drawn from then on; None: at the end of the run).

    Examples
    --------
    >>> Patrol(["a", "b", "c"], ["a", "b", "c"], ["d"], 12).known
    12
    """

    W: Sequence[str]
    cycle: Sequence[str]
    protect: Sequence[str] = ()
    known: int | None = None


class GifStream:
    """A GIF written one frame at a time, every frame mapped onto one palette.

    Pillow encodes each frame (LZW in C) as a one-frame GIF; its image block is appended to
    the file after a graphic-control extension carrying the frame delay. After the first,
    a frame is only the rectangle where it differs from the one before, placed at its
    offset and drawn over it (disposal "do not dispose"): a run's frames differ in the
    path's new segment, the robot and the caption, so the file is a fraction of the size.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "two.gif"
    >>> frames = [Image.new("RGB", (8, 8), c) for c in ("red", "blue")]
    >>> gif = GifStream(out, frames[0].quantize(colors=4), fps=2)
    >>> for f in frames:
    ...     gif.add(f)
    >>> gif.close()
    >>> Image.open(out).n_frames
    2
    """

    def __init__(self, path: str | Path, palette: Image.Image, fps: float) -> None:
        self._f: BinaryIO = open(path, "wb")  # noqa: SIM115 - closed in close()
        self._palette = palette
        self._delay = max(1, round(100 / fps))
        self._started = False
        self._prev: NDArray[np.uint8] | None = None
        self.frames = 0

    def add(self, frame: Image.Image) -> None:
        q = frame.convert("RGB").quantize(palette=self._palette, dither=Image.Dither.NONE)
        now = np.asarray(q)
        left = top = 0
        if self._prev is not None and self._prev.shape == now.shape:
            rows, cols = np.nonzero(now != self._prev)
            if len(rows):
                top, left = int(rows.min()), int(cols.min())
                box = (left, top, int(cols.max()) + 1, int(rows.max()) + 1)
            else:  # the same picture: one pixel, drawn again
                box = (0, 0, 1, 1)
            part = q.crop(box)
        else:
            part = q
        self._prev = now
        buf = io.BytesIO()
        part.save(buf, format="GIF", optimize=False)
        data = buf.getvalue()
        packed = data[10]
        gct = 3 * (2 ** ((packed & 7) + 1)) if packed & 0x80 else 0
        head, body = data[: 13 + gct], data[13 + gct :]
        if not self._started:
            self._f.write(b"GIF89a" + head[6:])
            self._f.write(b"\x21\xff\x0bNETSCAPE2.0\x03\x01\x00\x00\x00")  # loop forever
            self._started = True
        i = 0
        while body[i] == 0x21:  # skip Pillow's own extensions
            i += 2
            while body[i]:
                i += body[i] + 1
            i += 1
        if body[i] != 0x2C or body[-1] != 0x3B:
            raise ValueError("unexpected GIF layout from Pillow")
        # graphic control: disposal 1 (keep the frame for the next to draw over), the delay
        self._f.write(b"\x21\xf9\x04\x04" + struct.pack("<H", self._delay) + b"\x00\x00")
        self._f.write(b"\x2c" + struct.pack("<HH", left, top) + body[i + 5 : -1])
        self.frames += 1

    def close(self) -> None:
        self._f.write(b"\x3b")
        self._f.close()

    def abort(self) -> None:
        """Stop writing (the file is left unfinished: the caller removes it)."""
        self._f.close()


class Mp4Stream:
    """Raw RGB frames piped to ffmpeg (from imageio-ffmpeg, or on the PATH).

    ffmpeg runs in a session of its own, so Ctrl-C at the terminal reaches only this
    process, which stops ffmpeg (:meth:`abort`) rather than see it fail. A frame of odd
    width or height is padded white to the even size H.264 needs."""

    def __init__(self, path: str | Path, size: tuple[int, int], fps: float) -> None:
        exe = ffmpeg_executable()
        if exe is None:
            raise RuntimeError(f"MP4 needs ffmpeg: {FFMPEG_HINT}")
        w, h = size
        self._p = subprocess.Popen(
            [
                exe,
                "-y",
                "-loglevel",
                "error",
                "-f",
                "rawvideo",
                "-pix_fmt",
                "rgb24",
                "-s",
                f"{w}x{h}",
                "-r",
                str(fps),
                "-i",
                "-",
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2:color=white",
                "-pix_fmt",
                "yuv420p",
                "-vcodec",
                "libx264",
                "-f",
                "mp4",  # the file's name may not say so (animate writes a temporary file)
                str(path),
            ],
            stdin=subprocess.PIPE,
            start_new_session=True,
        )
        self.frames = 0

    def add(self, frame: Image.Image) -> None:
        assert self._p.stdin is not None
        self._p.stdin.write(frame.convert("RGB").tobytes())
        self.frames += 1

    def close(self) -> None:
        assert self._p.stdin is not None
        self._p.stdin.close()
        if self._p.wait() != 0:
            raise RuntimeError("ffmpeg failed to write the video")

    def abort(self) -> None:
        """Stop ffmpeg (the file is left unfinished: the caller removes it)."""
        self._p.kill()
        with contextlib.suppress(OSError):
            assert self._p.stdin is not None
            self._p.stdin.close()
        self._p.wait()


FFMPEG_HINT = (
    "pip install '.[video]' in distorder's folder (or 'distorder[video]' from a package "
    "index), or install ffmpeg"
)
"""How to get the ffmpeg an MP4 needs, as the README's set-up says it."""


def ffmpeg_executable() -> str | None:
    """ffmpeg from imageio-ffmpeg if installed, else from the PATH, else None.

    Examples
    --------
    >>> exe = ffmpeg_executable()
    >>> exe is None or "ffmpeg" in exe
    True
    """
    try:
        import imageio_ffmpeg

        return str(imageio_ffmpeg.get_ffmpeg_exe())
    except Exception:
        return shutil.which("ffmpeg")


class _Renderer:
    """One figure, redrawn for each frame: the map with the path so far (the last
    ``recent`` navigations in colour, the earlier ones a grey trace), the robot, the
    circumcenters reached and a patrol's set; beside it the legend and, if the path runs
    far, the whole run."""

    def __init__(
        self,
        world: World,
        record: RunRecord,
        size: float,
        dpi: int,
        *,
        patrol: Patrol | None = None,
        recent: int = RECENT,
        result: Any = None,
    ) -> None:
        # drawn as shift_for says (near the landmarks, in units that fit; the axes say so)
        L, shift = drawn_landmarks(world.landmarks)
        self.pts = drawn_points(world, record, shift)
        self.record = record
        self.segs, kinds, self.starts = segments(world, record, self.pts)
        self.kinds = kinds
        self.colours = [MOTION_COLOURS[k] for k in kinds]
        self.ends = navigation_ends(record)
        self.recent = recent
        view, whole = map_view(world, self.pts, L)
        self.view = view
        handles = _legend(kinds, bool(self.ends), whole is not None, recent)
        # the learned edges, each from the navigation that finds it (as the viewer draws
        # them), and at the end the Delaunay edges not learned
        self.found, missing = edges_found(record, result)
        handles += _edge_handles(self.found, missing)
        xy = {x: L[x] for x in L.labels}
        self.edge_at = np.array([e.vertex for e in self.found], dtype=int)
        lines = [(xy[e.a], xy[e.b]) for e in self.found]
        self.edge_lines = np.asarray(lines, dtype=np.float64).reshape(-1, 2, 2)
        self.edge_wrong = np.array([e.wrong for e in self.found], dtype=bool)
        self.missing_lines = [(xy[a], xy[b]) for a, b in missing]
        # the patrol's entries join the legend once W and M are drawn
        patrol_rows = 0 if patrol is None else 1 + bool(patrol.protect)
        # layout in inches: the map top left; the inset of the whole run (if the path runs
        # far) beside it; the legend beside the map, or under it if the map is wide
        w, h = view[2] - view[0], view[3] - view[1]
        aw, ah = (size, max(2.5, size * h / w)) if w >= h else (max(2.5, size * w / h), size)
        left, bottom, top = 0.75, 0.55, 0.8
        wide = aw > 1.6 * ah
        rows = -(-(len(handles) + patrol_rows) // 3) if wide else len(handles) + patrol_rows
        legend_h = 0.19 * rows + 0.1
        iw = ih = 0.0
        if whole is not None:
            iw, ih = (min(3.1, 1.2 * ah), ah) if wide else (3.1, min(3.0, ah - legend_h - 0.35))
            ih = max(ih, 1.4)
        if wide:
            fw = left + aw + (0.3 + iw if iw else 0.0) + 0.3
            fh = top + ah + bottom + legend_h + 0.1
        else:
            fw = left + aw + 0.3 + 3.4
            fh = top + max(ah, (ih + 0.35 if ih else 0.0) + legend_h) + bottom
        self.fig = fig = new_figure(fw, fh, dpi)
        self.legend_at = (
            (left / fw, (legend_h + 0.1) / fh)
            if wide
            else ((left + aw + 0.3) / fw, (fh - top - (ih + 0.35 if ih else 0.0)) / fh)
        )
        self.legend_cols = 3 if wide else 1
        ax = fig.add_axes((left / fw, (fh - top - ah) / fh, aw / fw, ah / fh))
        ax.set_xlim(view[0], view[2])
        ax.set_ylim(view[1], view[3])
        ax.set_aspect("equal")
        label_axes(ax, world.landmarks)
        if shift is not None:
            shift.name_axes(ax)
        ax.tick_params(labelsize=8)
        plot_landmarks(L, ax, sizes=SIZES)
        # the dots again, over the path (the labels stay in the background)
        self.dots = ax.scatter(L.xy[:, 0], L.xy[:, 1], s=28, c="black", zorder=5)
        self.edges = LineCollection([], colors=EDGE, linewidths=1.0, zorder=1.2)
        self.wrong = LineCollection([], colors=ERROR, linewidths=2.0, zorder=1.3)
        self.missing = LineCollection(
            [], colors=ERROR, linewidths=2.0, linestyles=(0, (4, 3)), zorder=1.3
        )
        for lc in (self.edges, self.wrong, self.missing):
            ax.add_collection(lc)
        self.faint = LineCollection([], colors=FAINT, linewidths=0.4, alpha=0.3, zorder=1.5)
        self.old = LineCollection([], linewidths=1.0, alpha=0.5, zorder=2)
        self.lines = LineCollection([], linewidths=1.8, zorder=3)
        ax.add_collection(self.faint)
        ax.add_collection(self.old)
        ax.add_collection(self.lines)
        (self.old_stars,) = ax.plot(
            [], [], marker="*", ms=4, color=NAVIGATION_COLOUR, alpha=0.35, ls="", zorder=5.5
        )
        (self.stars,) = ax.plot([], [], marker="*", ms=8, color=NAVIGATION_COLOUR, ls="", zorder=6)
        # a patrol: W as the still picture draws it, once the robot knows it; M throughout
        self.patrol: list[Artist] = []
        self.known = len(record.trajectory) - 1
        if patrol is not None:
            self.patrol, entry = plot_patrol_set(L, patrol.W, patrol.cycle, ax)
            handles.append(entry)
            if patrol.protect:
                rings = plot_protected(L, patrol.protect, ax)
                handles.append(rings[1])
            navs = record.navigations
            if patrol.known is not None and patrol.known <= len(navs):
                self.known = navs[patrol.known - 1][2] if patrol.known > 0 else 0
        (self.robot,) = ax.plot([], [], marker="o", ms=10, mfc=ROBOT, mec="black", ls="", zorder=8)
        (self.beyond,) = ax.plot(
            [], [], marker="D", ms=9, mfc=ROBOT, mec="black", ls="", zorder=8, clip_on=False
        )
        x_side = (left + aw + 0.3) / fw
        self.inset = None
        if whole is not None:
            inset = fig.add_axes((x_side, (fh - top - ih) / fh, iw / fw, ih / fh))
            inset.set_aspect("equal", adjustable="box")
            # the whole run, centred, with the inset's own aspect
            s = max((whole[2] - whole[0]) / iw, (whole[3] - whole[1]) / ih) / 2
            cx, cy = (whole[0] + whole[2]) / 2, (whole[1] + whole[3]) / 2
            inset.set_xlim(cx - s * iw, cx + s * iw)
            inset.set_ylim(cy - s * ih, cy + s * ih)
            inset.set_xticks([])
            inset.set_yticks([])
            inset.set_title("the whole run", fontsize=8)
            inset.add_collection(LineCollection(list(self.segs), colors="0.85", linewidths=0.6))
            inset.scatter(L.xy[:, 0], L.xy[:, 1], s=3, c="black", zorder=3)
            inset.add_patch(
                Rectangle(
                    (view[0], view[1]), w, h, fill=False, ec=FRAME, ls=FRAME_STYLE, lw=1.0, zorder=4
                )
            )
            self.inset_lines = LineCollection([], linewidths=0.8, zorder=3)
            inset.add_collection(self.inset_lines)
            (self.inset_robot,) = inset.plot(
                [], [], marker="o", ms=6, mfc=ROBOT, mec="black", ls="", zorder=6
            )
            self.inset = inset
        # each entry of the legend from the frame that first draws what it names (the
        # patrol's W from the navigation after which the robot knows it, the edges not
        # learned at the end); the room is kept for all of them
        self.handles = handles
        self.since = [self._since(h) for h in handles]
        self.legend: Any = None
        self.shown_entries: tuple[int, ...] | None = None
        self.ax = ax
        mid = (left + aw / 2) / fw
        # the title and the subtitle name landmarks (and their readings): text as written
        self.title = fig.text(
            mid, 1 - 0.1 / fh, "", ha="center", va="top", fontsize=10.5, parse_math=False
        )
        self.subtitle = fig.text(
            mid,
            1 - 0.4 / fh,
            "",
            ha="center",
            va="top",
            fontsize=8.5,
            color="0.25",
            parse_math=False,
        )
        # drawn in this order: W's fill under the path, its outline over all but the
        # navigation under way (a faded lap along it would tint it)
        fill, outline = self.patrol or (None, None)
        self.moving: list[Artist] = [self.edges, self.wrong, self.missing]
        self.moving += [a for a in (fill, self.faint, self.old, outline) if a is not None]
        self.moving += [self.lines, self.dots, self.old_stars, self.stars, self.robot]
        self.moving += [self.beyond, self.title, self.subtitle]
        if self.inset is not None:
            self.moving += [self.inset_lines, self.inset_robot]
        for a in self.moving:
            a.set_animated(True)
        self.background: Any = None

    def _since(self, handle: Any) -> int:
        """The first trajectory vertex whose frame draws what a legend entry names (past
        the last vertex: none does)."""
        label = (handle[0] if isinstance(handle, tuple) else handle).get_label()
        never = len(self.record.trajectory)
        ends = self.ends
        if label in MOTION_NAMES.values():  # a segment is drawn once the robot passes it
            kind = next(k for k, w in MOTION_NAMES.items() if w == label)
            drawn = [s + 1 for s, k in zip(self.starts, self.kinds, strict=True) if k == kind]
            return min(drawn, default=never)
        if label == "circumcenter reached":
            return ends[0] if ends else never
        if isinstance(handle, tuple):  # the faded path of the last navigations done
            return ends[0] if ends else never
        if label == EARLIER_WORDS:  # the path before them
            return ends[self.recent] if len(ends) > self.recent else never
        if label in (BEYOND, "robot"):  # the diamond beyond the map, the dot on it
            v = self.view
            x, y = self.pts[:, 0], self.pts[:, 1]
            out = (x < v[0]) | (x > v[2]) | (y < v[1]) | (y > v[3])
            at = np.flatnonzero(out if label == BEYOND else ~out)
            return int(at[0]) if len(at) else never
        if label == EDGE_WORDS["learned"]:
            return min((e.vertex for e in self.found if not e.wrong), default=never)
        if label == EDGE_WORDS["wrong"]:
            return min((e.vertex for e in self.found if e.wrong), default=never)
        if label == EDGE_WORDS["missing"]:
            return never - 1
        if label.startswith("patrol set W"):
            return self.known
        return 0  # the robot, the landmarks, the protected rings, the inset's frame

    def _show_legend(self, idx: int) -> None:
        """The legend of the entries whose marks frame ``idx`` draws (redrawn, with the
        still background, when that set changes)."""
        entries = tuple(i for i, f in enumerate(self.since) if f <= idx)
        if entries == self.shown_entries:
            return
        if self.legend is not None:
            self.legend.remove()
        handles = [self.handles[i] for i in entries]
        self.legend = self.fig.legend(
            handles=handles,
            labels=[(h[0] if isinstance(h, tuple) else h).get_label() for h in handles],
            handler_map={tuple: HandlerTuple(ndivide=None, pad=0.0)},
            loc="upper left",
            bbox_to_anchor=self.legend_at,
            ncols=self.legend_cols,
            fontsize=8,
            frameon=False,
            borderaxespad=0.0,
        )
        self.shown_entries = entries
        self.background = None  # the legend is part of the still background

    def frame(self, idx: int, shown: tuple[int, int] | None = None) -> Image.Image:
        """The picture at trajectory vertex ``idx``; ``shown`` is ``(k, n)`` when it is the
        ``k``-th of ``n`` frames (counted from 1, as the HTML viewer counts)."""
        self._show_legend(idx)
        k = int(np.searchsorted(self.starts, idx))
        ends = [e for e in self.ends if e <= idx]
        # the path since the last circumcenter reached is bold, the last few navigations
        # before it faded, the earlier path a thin grey trace with small circumcenters
        recent = ends[len(ends) - min(self.recent, len(ends)) :]
        older = ends[: len(ends) - len(recent)]
        cut = int(np.searchsorted(self.starts, ends[-1])) if ends else 0
        far = int(np.searchsorted(self.starts, older[-1])) if older else 0
        self.faint.set_segments(list(self.segs[:far]))
        self.old.set_segments(list(self.segs[far:cut]))
        self.old.set_colors(self.colours[far:cut])
        self.lines.set_segments(list(self.segs[cut:k]))
        self.lines.set_colors(self.colours[cut:k])
        self.stars.set_data(self.pts[recent, 0], self.pts[recent, 1])
        self.old_stars.set_data(self.pts[older, 0], self.pts[older, 1])
        for a in self.patrol:
            a.set_visible(idx >= self.known)
        found = self.edge_at <= idx
        self.edges.set_segments(list(self.edge_lines[found & ~self.edge_wrong]))
        self.wrong.set_segments(list(self.edge_lines[found & self.edge_wrong]))
        end = idx == len(self.record.trajectory) - 1
        self.missing.set_segments(self.missing_lines if end else [])
        x, y = float(self.pts[idx, 0]), float(self.pts[idx, 1])
        v = self.view
        inside = v[0] <= x <= v[2] and v[1] <= y <= v[3]
        self.robot.set_data([x] if inside else [], [y] if inside else [])
        self.beyond.set_data(
            [] if inside else [min(max(x, v[0]), v[2])], [] if inside else [min(max(y, v[1]), v[3])]
        )
        if self.inset is not None:
            self.inset_lines.set_segments(list(self.segs[:k]))
            self.inset_lines.set_colors(self.colours[:k])
            self.inset_robot.set_data([x], [y])
        vertex = self.record.trajectory[idx]
        self.title.set_text(navigation_at(self.record, idx, short))
        groups = vertex.at.groups()
        reading = " < ".join(" = ".join(map(short, g)) for g in groups[:3]) + (
            " < ..." if len(groups) > 3 else ""
        )
        # the reading of the landmarks the robot tracks, not the nearest of all (the
        # viewer lists those apart); steps and frames counted from 1, the last = the total
        step = f"step {idx + 1} of {len(self.record.trajectory)}"
        self.subtitle.set_text(
            f"{motion_words(vertex.motion, short)}   ·   reading (tracked): {reading}   ·   "
            + (f"frame {shown[0]} of {shown[1]} ({step})" if shown else step)
        )
        # blitting: the still parts (axes, labels, legend) are drawn once, then each frame
        # restores them and draws only what moves
        canvas: Any = self.fig.canvas  # Agg (new_figure)
        if self.background is None:
            canvas.draw()
            self.background = canvas.copy_from_bbox(self.fig.bbox)
        canvas.restore_region(self.background)
        for a in self.moving:
            a.axes.draw_artist(a) if a.axes is not None else self.fig.draw_artist(a)
        rgba: NDArray[np.uint8] = np.asarray(canvas.buffer_rgba())
        return Image.fromarray(rgba[..., :3].copy())


BEYOND = "robot beyond the map's edge"
"""The legend's words for the robot drawn at the map's edge (a diamond), beyond it."""
ROBOT = "#ffeb3b"
FRAME = "#000000"
FRAME_STYLE = (0, (3.0, 2.0))
"""The inset's frame of the map: black, dashed (in the blue of TOWARD it read as a path)."""
FAINT = "#9e9e9e"


def _legend(kinds: list[str], navigations: bool, inset: bool, recent: int) -> list[Any]:
    """The animation's legend: the robot, the path by primitive, what is marked."""
    robot = Line2D([], [], marker="o", ms=9, mfc=ROBOT, mec="black", ls="", label="robot")
    handles: list[Any] = [robot]
    if inset:
        handles.append(
            Line2D(
                [],
                [],
                marker="D",
                ms=7,
                mfc=ROBOT,
                mec="black",
                ls="",
                label=BEYOND,
            )
        )
    marks = legend_handles(kinds, navigations=navigations)
    handles += [h for h in marks if h.get_label() not in ("start", "stop")]
    last = "the last navigation" if recent == 1 else f"the last {recent} navigations"
    # drawn in the colours of their primitives, faded: the swatch shows those colours
    faded = tuple(
        Line2D([], [], color=MOTION_COLOURS[k], lw=1.6, alpha=0.5, solid_capstyle="butt")
        for k in MOTION_COLOURS
        if k in kinds
    ) or (Line2D([], [], color=FAINT, lw=1.0, alpha=0.5),)
    faded[0].set_label(f"path of {last}, faded")
    handles += [faded] if recent else []
    handles.append(Line2D([], [], color=FAINT, lw=0.6, alpha=0.5, label=EARLIER_WORDS))
    if inset:
        handles.append(
            Line2D(
                [], [], color=FRAME, lw=1, ls=FRAME_STYLE, label="the map's frame (in the inset)"
            )
        )
    return handles


def _edge_handles(found: Sequence[Any], missing: Sequence[Any]) -> list[Line2D]:
    """The legend's entries for the edges drawn as they are found (the viewer's words)."""
    handles = []
    if found:
        handles.append(Line2D([], [], color=EDGE, lw=1.0, label=EDGE_WORDS["learned"]))
    if any(e.wrong for e in found):
        handles.append(Line2D([], [], color=ERROR, lw=2.0, label=EDGE_WORDS["wrong"]))
    if missing:
        handles.append(
            Line2D([], [], color=ERROR, lw=2.0, ls=(0, (4, 3)), label=EDGE_WORDS["missing"])
        )
    return handles


def _palette(frame: Image.Image) -> Image.Image:
    """One palette for the whole GIF: the last frame's colours, with the colours of the
    primitives, marks and robot kept exact (a block of each weighs in the median cut)."""
    keys = [*MOTION_COLOURS.values(), NAVIGATION_COLOUR, ROBOT, FRAME, GREEDY, PROTECTED, EDGE]
    keys += [ERROR]
    keys += ["#000000", "#ffffff"]
    strip = Image.new("RGB", (frame.width, 60 * len(keys)), "white")
    for k, c in enumerate(keys):
        strip.paste(c, (0, 60 * k, frame.width, 60 * (k + 1)))
    both = Image.new("RGB", (frame.width, frame.height + strip.height))
    both.paste(frame, (0, 0))
    both.paste(strip, (0, frame.height))
    return both.quantize(colors=255, method=Image.Quantize.MEDIANCUT)


def animate(
    world: World,
    record: RunRecord,
    path: str | Path,
    *,
    budget: int = 200,
    fps: float = 15.0,
    size: float = 6.4,
    dpi: int = 100,
    quiet: bool = True,
    result: object = None,
    patrol: Patrol | None = None,
    recent: int = RECENT,
) -> int:
    """Write an animation of ``record`` to ``path`` (``.gif``, ``.mp4`` or ``.html``) and
    return the number of frames.

    Parameters
    ----------
    world, record
        The world and the record of one of its robots (kept with ``keep_trajectory``).
    path
        ``.gif`` (Pillow), ``.mp4`` (ffmpeg) or ``.html``
        (:func:`~distorder.viz.html.write_viewer`).
    budget
        At most this many frames of a GIF or MP4 (see
        :func:`~distorder.viz.trajectory.frame_indices`); the HTML viewer keeps up to
        :data:`~distorder.viz.html.MAX_FRAMES`.
    fps
        Frames per second.
    size, dpi
        The map's long side in inches, and pixels per inch (the legend and the inset of
        the whole run add a panel beside it).
    quiet
        No progress bar (one is shown on a terminal only).
    result
        The learned result: its edges are drawn as they are found, each from the end of
        the first navigation to a learned triangle that has it
        (:func:`~distorder.viz.result.edges_found`), wrong ones in red, and at the end the
        Delaunay edges not learned, dashed.
    patrol
        A patrol whose set ``W`` and protected ``M`` are drawn over the run (see
        :class:`Patrol`).
    recent
        How many navigations before the one under way keep their colours; the path
        before them is a thin grey trace.

    Returns
    -------
    int
        The number of frames written.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from distorder.world import World
    >>> from distorder.world.landmarks import Landmarks
    >>> world = World(Landmarks.from_points([(0, 0), (6, 1), (2, 5)]))
    >>> robot = world.robot("l3")
    >>> _ = robot.toward("l1")
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "run.gif"
    >>> n = animate(world, world.record(robot), out)
    >>> from PIL import Image
    >>> Image.open(out).n_frames == n > 1
    True
    """
    p = Path(path)
    if not record.trajectory:
        raise ValueError("the run recorded no trajectory (was keep_trajectory off?)")
    if not (isinstance(recent, int) and recent >= 0):
        raise ValueError(f"recent: a count of navigations, 0 or more, not {recent!r}")
    if p.suffix.lower() in (".html", ".htm"):
        return write_viewer(p, world, record, result=result, patrol=patrol, recent=recent)
    frames = frame_indices(len(record.trajectory), navigation_ends(record), budget)
    r = _Renderer(world, record, size, dpi, patrol=patrol, recent=recent, result=result)
    with glyph_notice(r.fig):  # one notice of characters no font has, not one per glyph
        return _write(p, r, frames, fps, quiet)


def _write(p: Path, r: _Renderer, frames: list[int], fps: float, quiet: bool) -> int:
    """Render the frames into the GIF or MP4 at ``p``; the number written."""
    last = r.frame(frames[-1], (len(frames), len(frames)))
    if p.suffix.lower() not in (".gif", ".mp4"):
        raise ValueError(f"{p}: animations are .gif, .mp4 or .html")
    render: Callable[[int, tuple[int, int]], Image.Image] = r.frame
    # written to a temporary file that replaces p when done: Ctrl-C, SIGTERM or an error
    # leave p as it was, not a part of the new animation
    with atomic_path(p) as tmp:
        writer: GifStream | Mp4Stream
        if p.suffix.lower() == ".gif":
            writer = GifStream(tmp, _palette(last), fps)
        else:
            writer = Mp4Stream(tmp, last.size, fps)
        bar = progress(len(frames), "frames", quiet=quiet, delay=1.0)
        try:
            for k, idx in enumerate(frames, 1):
                writer.add(render(idx, (k, len(frames))))
                bar.update(1)
        except BaseException:
            writer.abort()  # not close(): ffmpeg's own failure would hide why it stopped
            raise
        finally:
            bar.close()
        writer.close()
    return writer.frames
