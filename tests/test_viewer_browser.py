"""The HTML viewer in a real browser: Debian's headless Chromium driven by Selenium.

.ci/run (and the README's test command) installs chromium and chromium-driver.
"""

from __future__ import annotations

import base64
import io
import shutil
import time

import numpy as np
import pytest
from PIL import Image

from distorder.robot.strategies import learn
from distorder.viz import animate, read_viewer_data
from distorder.viz.result import PROTECTED_WORDS
from distorder.viz.trajectory import EARLIER_WORDS, MOTION_NAMES
from distorder.world import World
from distorder.world.landmarks import default_landmarks, sample

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"


@pytest.fixture(scope="module")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    opts = Options()
    opts.binary_location = CHROMIUM
    for a in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1000,700",
    ):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    yield driver
    driver.quit()


@pytest.mark.slow
def test_viewer_loads_plays_and_shows_the_recorded_reading(browser, tmp_path):
    world = World(default_landmarks())
    robot = world.robot()
    res = learn(robot, "walk")
    page = tmp_path / "viewer.html"
    animate(world, world.record(robot), page, result=res)
    data = read_viewer_data(page)
    browser.get(page.as_uri())
    assert browser.execute_script("return window.distorderViewer.ready") is True
    assert browser.execute_script("return window.distorderViewer.frames") == len(data["frames"])
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors
    # it plays
    browser.find_element("id", "play").click()
    time.sleep(0.6)
    assert browser.execute_script("return window.distorderViewer.current") > 0
    browser.find_element("id", "play").click()  # pause
    # scrub to chosen frames: the reading shown is the recorded one
    scrub = browser.find_element("id", "scrub")
    for k in (0, 17, len(data["frames"]) // 2, len(data["frames"]) - 1):
        browser.execute_script(
            "arguments[0].value = arguments[1]; arguments[0].dispatchEvent(new Event('input'));",
            scrub,
            k,
        )
        shown = browser.find_element("id", "reading-text").text
        vertex = data["frames"][k]["vertex"]
        assert shown == str(world.record(robot).trajectory[vertex].at)
        items = [li.text for li in browser.find_elements("css selector", "#reading .names")]
        assert items == [" = ".join(g) for g in world.record(robot).trajectory[vertex].at.groups()]
        # counted from 1, as the command line counts frames and the record counts steps
        label = browser.find_element("id", "frame-label").text
        n, steps = len(data["frames"]), len(world.record(robot).trajectory)
        assert label == f"frame {k + 1} of {n} (step {vertex + 1} of {steps})"
    # step buttons move one frame
    browser.find_element("id", "next").click()
    assert (
        browser.execute_script("return window.distorderViewer.current") == len(data["frames"]) - 1
    )
    browser.find_element("id", "prev").click()
    assert (
        browser.execute_script("return window.distorderViewer.current") == len(data["frames"]) - 2
    )
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


ROBOT = (0xFF, 0xEB, 0x3B)


def _canvas_pixels(browser):
    """The canvas as the page drew it, decoded here (not the viewer's own arithmetic)."""
    url = browser.execute_script("return document.getElementById('stage').toDataURL('image/png')")
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB"))


def _robot_pixels(img):
    return np.argwhere(np.abs(img.astype(int) - np.array(ROBOT)).sum(axis=2) < 30)


def _scrub(browser, k):
    browser.execute_script(
        "const s = document.getElementById('scrub'); s.value = arguments[0];"
        "s.dispatchEvent(new Event('input'));",
        k,
    )


@pytest.fixture(scope="module")
def europe_page(tmp_path_factory):
    world = World(sample("european-capitals"))
    robot = world.robot()
    res = learn(robot, "walk")
    page = tmp_path_factory.mktemp("viewer") / "europe.html"
    animate(world, world.record(robot), page, result=res)
    return page, read_viewer_data(page)


@pytest.mark.slow
def test_the_robot_is_on_the_canvas_in_both_views_and_the_toggle_switches(browser, europe_page):
    page, data = europe_page
    browser.get(page.as_uri())
    assert browser.execute_script("return window.distorderViewer.ready") is True
    n = len(data["frames"])
    h, w = _canvas_pixels(browser).shape[:2]
    spans = {}
    for view in ("path", "landmarks"):
        if browser.execute_script("return window.distorderViewer.view") != view:
            browser.find_element("id", "fit").click()
        assert browser.execute_script("return window.distorderViewer.view") == view
        assert browser.find_element("id", "fit").text.startswith(view.replace("path", "whole path"))
        for k in (0, n // 3, n - 1):
            _scrub(browser, k)
            img = _canvas_pixels(browser)
            robot = _robot_pixels(img)
            assert len(robot) > 20, (view, k)  # drawn, so on the canvas
            ys, xs = robot[:, 0], robot[:, 1]
            assert xs.min() > 0 and xs.max() < w - 1 and ys.min() > 0 and ys.max() < h - 1
            if view == "path":  # the whole path is in view: the robot is where it is
                cx, cy = browser.execute_script(
                    "return window.distorderViewer.toCanvas(arguments[0], arguments[1])",
                    data["frames"][k]["x"],
                    data["frames"][k]["y"],
                )
                assert abs(xs.mean() - cx) < 3 and abs(ys.mean() - cy) < 3
        # how far apart the landmarks are drawn in this view
        pts = [
            browser.execute_script(
                "return window.distorderViewer.toCanvas(arguments[0], arguments[1])",
                lm["x"],
                lm["y"],
            )
            for lm in data["landmarks"]
        ]
        spans[view] = max(p[0] for p in pts) - min(p[0] for p in pts)
        img = _canvas_pixels(browser)
        for x, y in pts:  # a black dot at each landmark
            assert img[int(round(y)), int(round(x))].sum() < 200
    assert spans["landmarks"] > 2 * spans["path"]  # this run goes far: the views differ
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def test_play_and_pause_leave_the_other_controls_where_they_are(browser, europe_page):
    page, _ = europe_page
    browser.get(page.as_uri())
    assert browser.execute_script("return window.distorderViewer.ready") is True
    where = [browser.find_element("id", b).location["x"] for b in ("next", "fit")]
    play = browser.find_element("id", "play")
    play.click()
    assert play.text == "pause"
    assert [browser.find_element("id", b).location["x"] for b in ("next", "fit")] == where
    play.click()


def test_ranks_are_never_clipped_and_the_legend_names_the_marks(browser, tmp_path):
    # the walk tracks a few landmarks at a time and records the readings it takes of them;
    # a primitive that tracks them all records all 49 ranks
    world = World(sample("european-capitals"))
    robot = world.robot()
    robot.toward("Paris")
    robot.toward("Oslo")
    page = tmp_path / "ranks.html"
    animate(world, world.record(robot), page)
    data = read_viewer_data(page)
    browser.get(page.as_uri())
    k = 0
    ol = browser.find_element("id", "reading")
    left = ol.rect["x"]
    ranks = browser.find_elements("css selector", "#reading .rank")
    assert len(ranks) == len(data["frames"][k]["groups"]) >= 10
    for r in ranks[8:12]:
        assert r.rect["x"] >= left
        width = browser.execute_script("return arguments[0].scrollWidth", r)
        assert width <= r.rect["width"] + 0.5  # the whole number fits in its box
    assert ranks[9].text == "10."
    legend = browser.find_element("id", "legend").text
    for mark in ("landmark", "robot", "circumcenter reached", *MOTION_NAMES.values()):
        assert mark in legend
    assert EARLIER_WORDS in legend  # the GIF's words (test_viz)


@pytest.mark.slow
def test_a_noisy_run_shows_the_true_order_beside_the_reading(browser, tmp_path):
    from distorder.viz import write_viewer
    from distorder.world.landmarks import generate
    from distorder.world.sensors import RSSISensor

    world = World(generate(8, seed=4), sensor=RSSISensor(sigma=4.0, seed=2))
    robot = world.robot()
    for lab in ("l1", "l5", "l3"):
        robot.toward(lab, track=("l1", "l3", "l5"))
    page = tmp_path / "noisy.html"
    write_viewer(page, world, world.record(robot))
    data = read_viewer_data(page)
    browser.get(page.as_uri())
    assert browser.execute_script("return window.distorderViewer.ready") is True
    differ = [k for k, f in enumerate(data["frames"]) if f["true"] != f["reading"]]
    assert differ
    for k in (0, differ[0], len(data["frames"]) - 1):
        _scrub(browser, k)
        v = world.record(robot).trajectory[data["frames"][k]["vertex"]]
        true = world.reading_at(world.vertex_point(v), v.at.order)  # exact, recomputed here
        assert browser.find_element("id", "true-text").text == str(true)
        shown = [li.text for li in browser.find_elements("css selector", "#reading .true")][1:]
        assert shown == [" = ".join(g) for g in true.groups()]
        rows = browser.find_elements("css selector", "#reading li.differs")
        assert bool(rows) == (str(true) != str(v.at))
    assert "noisy sensor (rssi" in browser.find_element("id", "sensor-line").text
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def _labels(browser):
    return browser.execute_script("return window.distorderViewer.labels")


def _note(browser):
    note = browser.find_element("id", "label-note")
    counts = {k: int(note.get_attribute(f"data-{k}")) for k in ("placed", "omitted", "leaders")}
    return note.text, counts


def _box_distance(b, x, y):
    return float(np.hypot(max(b[0] - x, 0, x - b[2]), max(b[1] - y, 0, y - b[3])))


@pytest.fixture(scope="module")
def crowded_page(tmp_path_factory):
    """300 landmarks, one short move: more labels than the canvas has room for."""
    from distorder.viz import write_viewer
    from distorder.world.landmarks import generate

    world = World(generate(300, seed=1))
    robot = world.robot()
    robot.toward("l1", track=("l1", "l2"))  # a short record: the labels are the point
    page = tmp_path_factory.mktemp("viewer") / "crowded.html"
    write_viewer(page, world, world.record(robot))
    return page, read_viewer_data(page)


@pytest.mark.slow
@pytest.mark.parametrize("pages", ["crowded_page", "europe_page"])
def test_labels_keep_the_pictures_rules_and_the_note_counts_those_left_out(browser, pages, request):
    page, data = request.getfixturevalue(pages)
    browser.get(page.as_uri())
    assert browser.execute_script("return window.distorderViewer.ready") is True
    n = len(data["landmarks"])
    width, height = browser.execute_script(
        "const c = document.getElementById('stage'); return [c.width, c.height]"
    )
    counts = {}
    for view in ("landmarks", "path"):
        browser.execute_script("window.distorderViewer.setView(arguments[0])", view)
        got = _labels(browser)
        text, note = _note(browser)
        placed, omitted = got["placed"], got["omitted"]
        counts[view] = len(placed)
        # every label is shown or named as left out, and the note says how many
        assert len(placed) + len(omitted) == n == len({p["label"] for p in placed} | set(omitted))
        assert note == {
            "placed": len(placed),
            "omitted": len(omitted),
            "leaders": sum(p["leader"] is not None for p in placed),
        }
        if omitted:
            many = "label" if len(omitted) == 1 else "labels"
            named = (
                ", ".join(omitted)
                if len(omitted) <= 5
                else ", ".join(omitted[:3]) + f" and {len(omitted) - 3} more"
            )  # as the PNGs name them
            assert text.startswith(f"{len(omitted)} {many} not shown (no room): {named}")
        else:
            assert text == ""
        if pages == "crowded_page":  # some labels left out, some farther out on a leader
            assert omitted and got["leaders"] > 0
        # checked here, against the dots where the page draws them
        where = browser.execute_script(
            "return arguments[0].map(l => window.distorderViewer.toCanvas(l.x, l.y))",
            data["landmarks"],
        )
        xy = {lm["label"]: p for lm, p in zip(data["landmarks"], where, strict=True)}
        boxes = np.array([p["box"] for p in placed])
        assert (boxes[:, :2] >= 0).all() and (boxes[:, 2] <= width).all()
        assert (boxes[:, 3] <= height).all()
        a, b = boxes[:, None, :], boxes[None, :, :]
        overlap = (a[..., 0] < b[..., 2]) & (b[..., 0] < a[..., 2])
        overlap &= (a[..., 1] < b[..., 3]) & (b[..., 1] < a[..., 3])
        assert not (overlap & ~np.eye(len(boxes), dtype=bool)).any()  # no two overlap
        for p in placed:
            x, y = xy[p["label"]]
            own = _box_distance(p["box"], x, y)
            others = [
                (_box_distance(p["box"], u, v), float(np.hypot(u - x, v - y)))
                for lab, (u, v) in xy.items()
                if lab != p["label"]
            ]
            assert own >= 4 and all(d >= 4 for d, _ in others)  # it covers no dot
            if p["leader"] is None:  # next to its dot: plainly the nearest to it
                assert all(d >= own + 3.9 for d, apart in others if apart > 4.5), p
            else:  # far out: its leader runs from beside its own dot to its box
                x0, y0, x1, y1 = p["leader"]
                assert abs(np.hypot(x0 - x, y0 - y) - 4.5) < 0.01
                assert _box_distance(p["box"], x1, y1) < 1e-6
    # in the view of the whole path, the note points to the landmarks' view if it shows more
    more = "the view of the landmarks shows more" in _note(browser)[0]
    assert more == (counts["path"] < counts["landmarks"])
    if pages == "europe_page":  # this run goes far: the whole path squeezes the landmarks
        assert more
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def _four(page):
    """A viewer of four landmarks and one move."""
    from distorder.viz import write_viewer
    from distorder.world.landmarks import Landmarks

    world = World(Landmarks.from_points([(0, 0), (5, 1), (2, 4), (7, 5)]))
    robot = world.robot("l1")
    robot.toward("l2")
    write_viewer(page, world, world.record(robot))
    return page


def test_a_set_with_room_for_every_label_has_no_note(browser, tmp_path):
    browser.get(_four(tmp_path / "few.html").as_uri())
    text, note = _note(browser)
    assert note == {"placed": 4, "omitted": 0, "leaders": 0} and text == ""


def test_an_old_payload_without_patrol_or_recent_still_plays(browser, tmp_path):
    """A viewer written before the patrol and the fading were embedded (no such keys)."""
    import json

    page = _four(tmp_path / "old.html")
    data = read_viewer_data(page)
    del data["patrol"], data["recent"]
    text = page.read_text()
    start = text.index('type="application/json">') + len('type="application/json">')
    end = text.index("</script>", start)
    page.write_text(text[:start] + json.dumps(data) + text[end:])
    browser.get(page.as_uri())
    assert browser.execute_script("return window.distorderViewer.ready") is True
    assert browser.execute_script("return window.distorderViewer.patrol") is None
    _scrub(browser, len(data["frames"]) - 1)
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def _colour_pixels(img, colour, tol):
    rgb = np.array([int(colour[k : k + 2], 16) for k in (1, 3, 5)])
    return int((np.abs(img.astype(int) - rgb).sum(axis=2) < tol).sum())


@pytest.fixture(scope="module")
def patrol_page(tmp_path_factory):
    """``distorder patrol --animate out.html``, as a user writes it."""
    from distorder.cli import main
    from distorder.world.landmarks import generate
    from distorder.world.verify import true_hull

    L = generate(30, seed=3)
    centre = L.xy.mean(axis=0)
    inside = [x for x in L.labels if x not in true_hull(L)]
    protect = min(inside, key=lambda x: np.hypot(*(np.array(L[x]) - centre)))
    folder = tmp_path_factory.mktemp("viewer")
    L.save(folder / "l.csv")
    page = folder / "patrol.html"
    args = ["patrol", str(folder / "l.csv"), "--protect", protect, "--laps", "1"]
    assert main([*args, "--animate", str(page), "--quiet"]) == 0
    return page, read_viewer_data(page)


@pytest.mark.slow
def test_a_patrol_viewer_draws_W_from_the_frame_the_robot_knows_it(browser, patrol_page):
    from distorder.viz.result import PROTECTED
    from distorder.viz.tasks import GREEDY

    page, data = patrol_page
    P = data["patrol"]
    assert P is not None and P["W"] and P["protect"]
    browser.get(page.as_uri())
    frames = [f["vertex"] for f in data["frames"]]
    known = next(k for k, v in enumerate(frames) if v >= P["vertex"])
    assert 0 < known < len(frames) - 1  # W is found during the run, then the laps
    for k, shown in ((0, False), (known - 1, False), (known, True), (len(frames) - 1, True)):
        _scrub(browser, k)
        drawn = browser.execute_script("return window.distorderViewer.patrol")
        assert drawn == {"W": len(P["cycle"]) if shown else 0, "M": len(P["protect"])}, k
        img = _canvas_pixels(browser)
        outline = _colour_pixels(img, GREEDY, 12)  # W's outline, in the pictures' colour
        assert (outline > 50) == shown, (k, outline)
        assert _colour_pixels(img, PROTECTED, 20) > 20  # M ringed throughout
    legend = browser.find_element("id", "legend").text
    assert f"patrol set W: {len(P['W'])} landmarks (from frame {known + 1}" in legend
    assert PROTECTED_WORDS in legend and "(M)" not in legend
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


@pytest.mark.slow
def test_the_path_fades_as_the_gif_fades_it(browser, patrol_page):
    page, data = patrol_page
    browser.get(page.as_uri())
    recent = data["recent"]
    ends = sorted(c["vertex"] for c in data["centers"])
    n = len(data["frames"])
    assert "path of the last 3 navigations" in browser.find_element("id", "legend").text
    for k in np.linspace(0, n - 1, 9).round().astype(int):
        _scrub(browser, int(k))
        got = browser.execute_script("return window.distorderViewer.path")
        v = data["frames"][k]["vertex"]
        done = [e for e in ends if e <= v]
        assert got["faint"] + got["old"] + got["bold"] == k  # every segment, once
        assert got["stars"] == min(recent, len(done)) and got["small"] == len(done) - got["stars"]
        # the faded segments start within the last `recent` navigations before this one
        starts = [f["vertex"] for f in data["frames"][:k]]
        faded = [s for s in starts if got["far"] <= s < got["cut"]]
        assert len(faded) == got["old"]
        assert all(sum(1 for e in done if e > s) <= recent for s in faded)
        assert all(sum(1 for e in done if e > s) > recent for s in starts if s < got["far"])


def test_the_red_of_tied_readings_has_a_key(browser, tmp_path):
    """Tied landmarks are listed in red; while any are, a key beside the list says what
    red means, in the same red; without a tie it is not shown."""
    world = World(default_landmarks())
    robot = world.robot()
    learn(robot, "walk")
    page = tmp_path / "ties.html"
    animate(world, world.record(robot), page)
    frames = read_viewer_data(page)["frames"]
    tied = next(k for k, f in enumerate(frames) if any(len(g) > 1 for g in f["groups"]))
    untied = next(k for k, f in enumerate(frames) if all(len(g) == 1 for g in f["groups"]))
    browser.get(page.as_uri())
    _scrub(browser, tied)
    key = browser.find_element("id", "reading-key")
    assert key.is_displayed() and "tied" in key.text and "equal distance" in key.text
    red = browser.find_element("css selector", "#reading li.tied").value_of_css_property("color")
    word = browser.find_element("css selector", "#reading-key .tied")
    assert word.value_of_css_property("color") == red and "red" in word.text
    _scrub(browser, untied)
    assert not key.is_displayed()


def _inner_size(browser, w, h):
    """Resize the window so that its viewport (not the outer window) is ``w`` x ``h``."""
    browser.set_window_size(w, h)
    iw, ih = browser.execute_script("return [window.innerWidth, window.innerHeight]")
    browser.set_window_size(2 * w - iw, 2 * h - ih)


def _rect(browser, element_id):
    return browser.execute_script(
        "const b = document.getElementById(arguments[0]).getBoundingClientRect();"
        "return [b.left, b.top, b.right, b.bottom];",
        element_id,
    )


@pytest.mark.slow
@pytest.mark.parametrize("size", [(800, 600), (1280, 800), (420, 700)])
def test_the_controls_and_the_canvas_fit_the_window_narrow_or_wide(browser, europe_page, size):
    page, _ = europe_page
    w, h = size
    try:
        _inner_size(browser, w, h)
        browser.get(page.as_uri())
        assert browser.execute_script("return window.distorderViewer.ready") is True
        assert browser.execute_script("return [innerWidth, innerHeight]") == [w, h]
        stage = _rect(browser, "stage")
        # every control is on screen without scrolling, and none lies over the canvas
        for c in ("prev", "play", "next", "speed", "fit", "scrub"):
            x0, y0, x1, y1 = _rect(browser, c)
            assert 0 <= x0 < x1 <= w and 0 <= y0 < y1 <= h, (c, (x0, y0, x1, y1))
            apart = x1 <= stage[0] or x0 >= stage[2] or y1 <= stage[1] or y0 >= stage[3]
            assert apart, (c, stage)
        # the whole canvas and its legend are in view; no sideways scrolling
        assert stage[0] >= 0 and stage[2] <= w and stage[3] <= h, stage
        assert _rect(browser, "legend")[3] <= h
        assert browser.execute_script("return document.documentElement.scrollWidth") <= w
        canvas_w = browser.execute_script("return document.getElementById('stage').width")
        if w >= 1000:  # room for the panel beside a canvas wider than the window's half
            assert _rect(browser, "controls")[0] >= stage[2] and canvas_w > w / 2
        else:  # stacked: the controls above the canvas, which takes the window's width
            assert _rect(browser, "scrub")[3] <= stage[1] and canvas_w >= w - 60
        # scrolled down to the reading, the controls stay in view
        browser.execute_script("document.getElementById('nearest').scrollIntoView()")
        _, y0, _, y1 = _rect(browser, "play")
        assert 0 <= y0 < y1 <= h
        assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    finally:
        browser.set_window_size(1000, 700)


@pytest.mark.slow
def test_a_long_label_left_out_is_cut_in_the_note_and_the_page_keeps_its_width(browser, tmp_path):
    from distorder.viz import write_viewer
    from distorder.world.landmarks import Landmarks, generate

    L = generate(60, seed=2)
    long = "L" * 300  # wider than any canvas: left out, and named in the note
    L = Landmarks([long, *L.labels[1:]], L.xy)
    world = World(L)
    robot = world.robot()
    robot.toward(L.labels[1], track=(L.labels[1], L.labels[2]))
    page = tmp_path / "long.html"
    write_viewer(page, world, world.record(robot))
    browser.get(page.as_uri())
    assert browser.execute_script("return window.distorderViewer.ready") is True
    assert long in _labels(browser)["omitted"]
    text, _ = _note(browser)
    assert long not in text and "L" * 23 + "\u2026" in text, text
    width = browser.execute_script("return document.documentElement.clientWidth")
    assert browser.execute_script("return document.documentElement.scrollWidth") <= width


def test_one_navigation_done_is_said_in_the_singular(browser, tmp_path):
    """The panel said '1 navigations done' (and 'before the first of 1 navigations')."""
    from distorder.world.landmarks import Landmarks

    world = World(Landmarks.from_points([(0, 0), (4, 0.5), (1, 3)], ["a", "b", "c"]))
    robot = world.robot()
    res = learn(robot, "walk")
    page = tmp_path / "one.html"
    animate(world, world.record(robot), page, result=res)
    browser.get(page.as_uri())
    assert browser.find_element("id", "caption").text == "before the one navigation"
    assert browser.find_element("id", "nav-label").text == "0 navigations done"
    last = len(read_viewer_data(page)["frames"]) - 1
    scrub = browser.find_element("id", "scrub")
    browser.execute_script(
        "arguments[0].value = arguments[1]; arguments[0].dispatchEvent(new Event('input'));",
        scrub,
        last,
    )
    assert browser.find_element("id", "nav-label").text == "1 navigation done"
    assert browser.find_element("id", "caption").text == "after the one navigation"
