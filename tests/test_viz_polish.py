"""The pictures' polish: notes and legends of bounded size, one notice of missing glyphs,
labels clear of the hull and the circle, colours told apart, sizes that read."""

from __future__ import annotations

import warnings

import numpy as np
from PIL import Image

from distorder import learn
from distorder.viz import _figure, plot_result, save
from distorder.viz._figure import MissingGlyphs
from distorder.world.landmarks import Landmarks, generate


def _relabelled(L: Landmarks, names: dict[int, str]) -> Landmarks:
    labels = [names.get(i, lab) for i, lab in enumerate(L.labels)]
    return Landmarks(labels, L.xy)


def _saved_width(L: Landmarks, tmp_path, name: str) -> tuple[int, str]:
    artists = plot_result(L, learn(L, "walk"))
    fig = artists[0].figure
    out = save(fig, tmp_path / name)
    labels = next(a for a in artists if hasattr(a, "omitted"))
    note = labels.note.get_text() if labels.note is not None else ""
    return Image.open(out).size[0], note


def test_a_long_label_left_out_is_cut_in_the_note_and_the_picture_keeps_its_size(tmp_path):
    L = generate(30, seed=3)
    long = "L" * 300  # no room for it at any spot: left out, and named in the note
    w_long, note = _saved_width(_relabelled(L, {0: long}), tmp_path, "long.png")
    w_short, _ = _saved_width(_relabelled(L, {0: "l1"}), tmp_path, "short.png")
    assert long not in note and "L" * 23 + "…" in note, note
    assert len(note) < 80
    assert w_long <= w_short + 10, (w_long, w_short)  # was 2459 px against about 1000


def test_labels_no_font_has_give_one_notice_not_one_warning_a_glyph(tmp_path, monkeypatch):
    monkeypatch.setattr(_figure, "_REPORTED", set())
    # Hangul and Han characters: DejaVu Sans (matplotlib's default) has none of them
    names = {0: "서울", 1: "東京都", 2: "北京市", 3: "부산", 4: "大阪"}
    L = _relabelled(generate(12, seed=2), names)
    chars = {c for n in names.values() for c in n}
    for k in range(2):  # a second picture with the same characters says nothing more
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            artists = plot_result(L, learn(L, "walk"))
            save(artists[0].figure, tmp_path / f"cjk{k}.png")
        glyphs = [w for w in seen if "missing from font" in str(w.message)]
        assert not glyphs, [str(w.message) for w in glyphs[:3]]
        notices = [w for w in seen if issubclass(w.category, MissingGlyphs)]
        if _figure.fallback_fonts() or k:  # an installed font may have them all
            assert len(notices) <= int(k == 0)
        else:
            (notice,) = notices
            named = set(str(notice.message).split(":")[1].split(";")[0].split())
            assert named == chars


def _label_boxes(artists):
    fig = artists[0].figure
    fig.canvas.draw()
    return next(a for a in artists if hasattr(a, "omitted")), fig.axes[0]


def test_hull_labels_sit_outside_the_hull_and_no_label_crosses_its_line():
    from matplotlib.path import Path as MplPath

    from distorder.viz.labels import _hits

    crossing = outside = on_hull = 0
    for seed in range(1, 5):
        L = generate(30, seed=seed)
        res = learn(L, "walk")
        labels, ax = _label_boxes(plot_result(L, res))
        ring = np.array([L[x] for x in res.hull])
        edges = np.concatenate([ring, np.roll(ring, -1, axis=0)], axis=1).reshape(-1, 2)
        segs = ax.transData.transform(edges).reshape(-1, 4)
        crossing += int(_hits(segs, np.array(labels.boxes)).any(axis=0).sum())
        hull = MplPath(ax.transData.transform(ring))
        for p in labels.placed:
            if labels.texts[p.i] in res.hull:
                on_hull += 1
                outside += not hull.contains_point(
                    ((p.box[0] + p.box[2]) / 2, (p.box[1] + p.box[3]) / 2)
                )
    # before: 15 labels crossed the hull's line in these four pictures, and 11 of the 33
    # hull landmarks' labels sat inside it
    assert crossing == 0
    assert on_hull >= 30 and outside == on_hull


def test_labels_of_a_set_on_a_circle_sit_outside_it():
    """On a circle every landmark is on the hull: each label outside the disk, its leader
    (if any) pointing out of it, none across the hull's line."""
    from matplotlib.path import Path as MplPath

    inside = shown = 0
    for n, seed in ((40, 1), (24, 2)):
        L = generate(n, seed=seed, layout="circle")
        res = learn(L, "walk")
        assert len(res.hull) == n
        labels, ax = _label_boxes(plot_result(L, res))
        ring = ax.transData.transform(np.array([L[x] for x in res.hull]))
        disk = MplPath(ring)
        centre = ring.mean(axis=0)
        for p in labels.placed:
            shown += 1
            box = np.array(p.box).reshape(2, 2)
            inside += disk.contains_point(box.mean(axis=0))
            if p.leader is not None:  # from the dot outward: its end farther from the centre
                a, b = np.array(p.leader).reshape(2, 2)
                assert np.hypot(*(b - centre)) > np.hypot(*(a - centre)), labels.texts[p.i]
        assert not labels.omitted
    # before: 16 of the 40 labels of the first circle sat inside it, 11 of the 24 of the
    # second, and 2 of the first one's 4 leaders pointed inward
    assert shown == 64 and inside == 0
