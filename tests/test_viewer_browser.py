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
        assert view.replace("path", "whole path") in browser.find_element("id", "fit").text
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
    for mark in ("landmark", "robot", "TOWARD", "AWAY", "bisector", "circumcenter"):
        assert mark in legend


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
