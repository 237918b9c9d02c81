"""Animations of a whole run: GIF (Pillow, no ffmpeg), MP4 (ffmpeg), or the HTML viewer.

Frames are rendered one at a time on a headless canvas and streamed to the file: a GIF is
written frame by frame against one fixed palette, an MP4 is piped to ffmpeg, so memory does
not grow with the length of the run. Long runs are subsampled to a frame budget; the
circumcenters reached are drawn as markers that stay, so every navigation's end is visible
even when its own frame was skipped.
"""

from __future__ import annotations

import io
import shutil
import struct
import subprocess
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import BinaryIO

import numpy as np
from matplotlib.collections import LineCollection
from numpy.typing import NDArray
from PIL import Image

from ..progress import Progress
from ..world import World
from ..world.record import RunRecord
from ._figure import new_axes
from .preimages import plot_landmarks, view_box
from .trajectory import MOTION_COLOURS, navigation_ends, segments


def frame_indices(n_vertices: int, nav_ends: Sequence[int], budget: int) -> list[int]:
    """Which trajectory vertices get a frame: all of them if they fit in ``budget``;
    otherwise exactly ``budget`` frames: the ends of navigations first (all of them if they
    fit), the last vertex, and evenly spaced vertices to fill up."""
    if budget < 2:
        raise ValueError("the frame budget must be at least 2")
    if n_vertices <= budget:
        return list(range(n_vertices))
    chosen = {n_vertices - 1, 0}
    ends = sorted(set(nav_ends))
    if len(ends) <= budget - 2:
        chosen.update(ends)
    else:
        chosen.update(ends[round(k * (len(ends) - 1) / (budget - 3))] for k in range(budget - 2))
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


class GifStream:
    """A GIF written one frame at a time, every frame mapped onto one palette.

    Pillow encodes each frame (LZW in C) as a one-frame GIF; its image block is appended to
    the file after a graphic-control extension carrying the frame delay.
    """

    def __init__(self, path: str | Path, palette: Image.Image, fps: float) -> None:
        self._f: BinaryIO = open(path, "wb")  # noqa: SIM115 - closed in close()
        self._palette = palette
        self._delay = max(1, round(100 / fps))
        self._started = False
        self.frames = 0

    def add(self, frame: Image.Image) -> None:
        q = frame.convert("RGB").quantize(palette=self._palette, dither=Image.Dither.NONE)
        buf = io.BytesIO()
        q.save(buf, format="GIF", optimize=False)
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
        self._f.write(b"\x21\xf9\x04\x00" + struct.pack("<H", self._delay) + b"\x00\x00")
        self._f.write(body[i:-1])
        self.frames += 1

    def close(self) -> None:
        self._f.write(b"\x3b")
        self._f.close()


class Mp4Stream:
    """Raw RGB frames piped to ffmpeg (from imageio-ffmpeg, or on the PATH)."""

    def __init__(self, path: str | Path, size: tuple[int, int], fps: float) -> None:
        exe = ffmpeg_executable()
        if exe is None:
            raise RuntimeError("MP4 needs ffmpeg: pip install 'distorder[video]' or install ffmpeg")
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
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-pix_fmt",
                "yuv420p",
                "-vcodec",
                "libx264",
                str(path),
            ],
            stdin=subprocess.PIPE,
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


def ffmpeg_executable() -> str | None:
    """ffmpeg from imageio-ffmpeg if installed, else from the PATH, else None."""
    try:
        import imageio_ffmpeg

        return str(imageio_ffmpeg.get_ffmpeg_exe())
    except Exception:
        return shutil.which("ffmpeg")


class _Renderer:
    """One figure, redrawn for each frame: the path so far, the robot, the circumcenters."""

    def __init__(
        self, world: World, record: RunRecord, size: tuple[float, float], dpi: int
    ) -> None:
        self.ax = new_axes(size[0], size[1], dpi)
        ax = self.ax
        bx = view_box(world.landmarks, 0.15)
        self.pts = world.trajectory_points(record)
        allpts = np.vstack([self.pts, world.landmarks.xy]) if len(self.pts) else world.landmarks.xy
        lo, hi = allpts.min(axis=0), allpts.max(axis=0)
        pad = 0.05 * float(max(hi - lo))
        # far circumcenters of nearly collinear triples would shrink the landmarks to a dot:
        # keep the view near the landmarks, clip what leaves it
        xa = max(lo[0] - pad, bx[0] - (bx[2] - bx[0]))
        xb = min(hi[0] + pad, bx[2] + (bx[2] - bx[0]))
        ya = max(lo[1] - pad, bx[1] - (bx[3] - bx[1]))
        yb = min(hi[1] + pad, bx[3] + (bx[3] - bx[1]))
        half = max(xb - xa, yb - ya) / 2  # a square view fills the square-ish frame
        cx, cy = (xa + xb) / 2, (ya + yb) / 2
        ax.set_xlim(cx - half, cx + half)
        ax.set_ylim(cy - half, cy + half)
        plot_landmarks(world.landmarks, ax)
        self.segs, kinds, self.starts = segments(world, record)
        self.colours = [MOTION_COLOURS[k] for k in kinds]
        self.lines = LineCollection([], linewidths=1.2, zorder=3)
        ax.add_collection(self.lines)
        self.ends = navigation_ends(record)
        (self.stars,) = ax.plot([], [], marker="*", ms=9, color="#c2185b", ls="", zorder=6)
        (self.robot,) = ax.plot(
            [], [], marker="o", ms=9, mfc="#ffeb3b", mec="black", ls="", zorder=7
        )
        self.title = ax.set_title("", fontsize=9)
        self.record = record

    def frame(self, idx: int) -> Image.Image:
        k = int(np.searchsorted(self.starts, idx))
        self.lines.set_segments(list(self.segs[:k]))
        self.lines.set_colors(self.colours[:k])
        ends = [e for e in self.ends if e <= idx]
        self.stars.set_data(self.pts[ends, 0] if ends else [], self.pts[ends, 1] if ends else [])
        self.robot.set_data([self.pts[idx, 0]], [self.pts[idx, 1]])
        v = self.record.trajectory[idx]
        self.title.set_text(f"vertex {idx}  navigations {len(ends)}\n{v.at}")
        canvas = self.ax.figure.canvas
        canvas.draw()
        rgba: NDArray[np.uint8] = np.asarray(canvas.buffer_rgba())  # type: ignore[attr-defined]
        return Image.fromarray(rgba[..., :3].copy())


def animate(
    world: World,
    record: RunRecord,
    path: str | Path,
    *,
    budget: int = 200,
    fps: float = 15.0,
    size: tuple[float, float] = (6.4, 6.0),
    dpi: int = 100,
    quiet: bool = True,
    result: object = None,
) -> int:
    """Write an animation of ``record`` to ``path`` (``.gif``, ``.mp4`` or ``.html``) and
    return the number of frames. At most ``budget`` frames (see :func:`frame_indices`)."""
    p = Path(path)
    if not record.trajectory:
        raise ValueError("the run recorded no trajectory (was keep_trajectory off?)")
    if p.suffix.lower() in (".html", ".htm"):
        from .html import write_viewer

        return write_viewer(p, world, record, result=result)
    frames = frame_indices(len(record.trajectory), navigation_ends(record), budget)
    r = _Renderer(world, record, size, dpi)
    last = r.frame(frames[-1])
    writer: GifStream | Mp4Stream
    if p.suffix.lower() == ".gif":
        writer = GifStream(p, last.quantize(colors=255, method=Image.Quantize.MEDIANCUT), fps)
    elif p.suffix.lower() == ".mp4":
        writer = Mp4Stream(p, last.size, fps)
    else:
        raise ValueError(f"{p}: animations are .gif, .mp4 or .html")
    bar = Progress(len(frames), "frames", quiet=quiet, delay=1.0)
    render: Callable[[int], Image.Image] = r.frame
    try:
        for idx in frames:
            writer.add(render(idx))
            bar.update(1)
    finally:
        writer.close()
        bar.close()
    return writer.frames
