"""A self-contained HTML viewer of a run: one file, no server, no network, data embedded.

Play, pause, step and scrub through the run; the panel shows the current reading as the
sensor's list (ties grouped), the primitive in force and the navigation count; the canvas
shows the landmarks, the path so far, the robot, and the Delaunay edges as they are found.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from ..world import World
from ..world.record import RunRecord
from .animate import frame_indices
from .preimages import view_box
from .trajectory import navigation_ends

MAX_FRAMES = 5000


def viewer_data(
    world: World, record: RunRecord, result: Any = None, budget: int = MAX_FRAMES
) -> dict[str, Any]:
    """The data the viewer embeds: landmarks, frames (position, reading, motion,
    navigations so far) and Delaunay edges with the frame at which each was found."""
    ends = navigation_ends(record)
    idx = frame_indices(len(record.trajectory), ends, budget)
    pts = world.trajectory_points(record)
    frames = []
    for i in idx:
        v = record.trajectory[i]
        frames.append(
            {
                "vertex": i,
                "x": float(pts[i, 0]),
                "y": float(pts[i, 1]),
                "reading": str(v.at),
                "groups": [list(g) for g in v.at.groups()],
                "motion": "" if v.motion is None else str(v.motion),
                "navigations": sum(1 for e in ends if e <= i),
            }
        )
    edges: list[dict[str, Any]] = []
    if result is not None and getattr(result, "triangles", None):
        tris = {tuple(sorted(t)) for t in result.triangles}
        seen: set[tuple[str, str]] = set()
        for name, _start, end in record.navigations:
            t = tuple(sorted(name.split(",")))
            if t in tris:
                a, b, c = t
                for e in ((a, b), (a, c), (b, c)):
                    if e not in seen:
                        seen.add(e)
                        edges.append({"a": e[0], "b": e[1], "vertex": end})
    return {
        "landmarks": world.landmarks.to_records(),
        "bounds": list(view_box(world.landmarks, 0.15)),
        "frames": frames,
        "edges": edges,
        "vertices": len(record.trajectory),
        "strategy": getattr(result, "strategy", None),
    }


def write_viewer(path: str | Path, world: World, record: RunRecord, result: Any = None) -> int:
    """Write the viewer to ``path``; returns the number of frames embedded."""
    data = viewer_data(world, record, result)
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    Path(path).write_text(_PAGE.replace("/*DATA*/null", payload))
    return len(data["frames"])


def read_viewer_data(path: str | Path) -> dict[str, Any]:
    """The data embedded in a viewer file (the inverse of :func:`write_viewer`)."""
    text = Path(path).read_text()
    m = re.search(r'<script id="distorder-data" type="application/json">(.*?)</script>', text, re.S)
    if m is None:
        raise ValueError(f"{path}: not a distorder viewer")
    return json.loads(m.group(1).replace("<\\/", "</"))  # type: ignore[no-any-return]


_PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>distorder: a robot learning the Delaunay triangulation</title>
<style>
 body { font: 14px system-ui, sans-serif; margin: 0; display: flex; gap: 12px; padding: 12px; }
 #stage { border: 1px solid #ccc; background: #fff; }
 #panel { width: 300px; }
 #controls button { font-size: 14px; margin-right: 4px; }
 #scrub { width: 100%; }
 #reading { padding-left: 1.6em; max-height: 420px; overflow: auto; }
 #reading li.tied { color: #b71c1c; }
 .muted { color: #666; }
</style></head>
<body>
<canvas id="stage" width="640" height="600"></canvas>
<div id="panel">
 <div id="controls">
  <button id="prev" title="step back">&#9664;</button>
  <button id="play">play</button>
  <button id="next" title="step forward">&#9654;</button>
  <select id="speed"><option value="1">1x</option><option value="5" selected>5x</option>
   <option value="25">25x</option><option value="100">100x</option></select>
 </div>
 <input id="scrub" type="range" min="0" value="0">
 <p><span id="frame-label"></span> <span class="muted" id="nav-label"></span></p>
 <p>primitive: <b id="motion"></b></p>
 <p>reading: <code id="reading-text"></code></p>
 <ol id="reading"></ol>
</div>
<script id="distorder-data" type="application/json">/*DATA*/null</script>
<script>
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("distorder-data").textContent);
  const canvas = document.getElementById("stage"), ctx = canvas.getContext("2d");
  const scrub = document.getElementById("scrub"), playBtn = document.getElementById("play");
  const frames = data.frames, n = frames.length;
  scrub.max = String(n - 1);
  const [x0, y0, x1, y1] = data.bounds;
  const s = Math.min((canvas.width - 20) / (x1 - x0), (canvas.height - 20) / (y1 - y0));
  const X = x => 10 + (x - x0) * s, Y = y => canvas.height - 10 - (y - y0) * s;
  const pos = {};
  data.landmarks.forEach(l => { pos[l.label] = l; });
  let current = 0, timer = null;

  function draw() {
    const f = frames[current];
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    ctx.strokeStyle = "#555"; ctx.lineWidth = 1;
    data.edges.forEach(e => {
      if (e.vertex > f.vertex) return;
      ctx.beginPath(); ctx.moveTo(X(pos[e.a].x), Y(pos[e.a].y)); ctx.lineTo(X(pos[e.b].x), Y(pos[e.b].y)); ctx.stroke();
    });
    ctx.strokeStyle = "#1f62b4"; ctx.lineWidth = 1.4; ctx.beginPath();
    for (let i = 0; i <= current; i++) {
      const p = frames[i];
      if (i === 0) ctx.moveTo(X(p.x), Y(p.y)); else ctx.lineTo(X(p.x), Y(p.y));
    }
    ctx.stroke();
    ctx.fillStyle = "#000"; ctx.font = "11px sans-serif";
    data.landmarks.forEach(l => {
      ctx.beginPath(); ctx.arc(X(l.x), Y(l.y), 3.5, 0, 2 * Math.PI); ctx.fill();
      ctx.fillText(l.label, X(l.x) + 5, Y(l.y) - 5);
    });
    ctx.fillStyle = "#ffeb3b"; ctx.strokeStyle = "#000";
    ctx.beginPath(); ctx.arc(X(f.x), Y(f.y), 6, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    document.getElementById("frame-label").textContent = "frame " + current + " / " + (n - 1) + " (vertex " + f.vertex + ")";
    document.getElementById("nav-label").textContent = f.navigations + " navigations";
    document.getElementById("motion").textContent = f.motion || "(none: stopped)";
    document.getElementById("reading-text").textContent = f.reading;
    const ol = document.getElementById("reading");
    ol.innerHTML = "";
    f.groups.forEach(g => {
      const li = document.createElement("li");
      li.textContent = g.join(" = ");
      if (g.length > 1) li.className = "tied";
      ol.appendChild(li);
    });
    scrub.value = String(current);
  }
  function show(i) { current = Math.max(0, Math.min(n - 1, i)); draw(); }
  function stop() { if (timer) { clearInterval(timer); timer = null; } playBtn.textContent = "play"; }
  function play() {
    if (timer) { stop(); return; }
    if (current >= n - 1) current = 0;
    playBtn.textContent = "pause";
    timer = setInterval(() => {
      const step = Number(document.getElementById("speed").value);
      if (current >= n - 1) { stop(); return; }
      show(current + step);
    }, 40);
  }
  playBtn.addEventListener("click", play);
  document.getElementById("prev").addEventListener("click", () => { stop(); show(current - 1); });
  document.getElementById("next").addEventListener("click", () => { stop(); show(current + 1); });
  scrub.addEventListener("input", () => { stop(); show(Number(scrub.value)); });
  document.addEventListener("keydown", ev => {
    if (ev.key === " ") { ev.preventDefault(); play(); }
    if (ev.key === "ArrowRight") { stop(); show(current + 1); }
    if (ev.key === "ArrowLeft") { stop(); show(current - 1); }
  });
  window.distorderViewer = { show, play, stop, frames: n, get current() { return current; }, ready: true };
  draw();
})();
</script>
</body></html>
"""
