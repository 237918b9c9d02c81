"""The HTML viewer in a real browser: Debian's headless Chromium driven by Selenium.

.ci/run (and the README's test command) installs chromium and chromium-driver.
"""

from __future__ import annotations

import shutil
import time

import pytest

from distorder.robot.strategies import learn
from distorder.viz import animate, read_viewer_data
from distorder.world import World
from distorder.world.landmarks import default_landmarks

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
        items = [li.text for li in browser.find_elements("css selector", "#reading li")]
        assert items == [" = ".join(g) for g in world.record(robot).trajectory[vertex].at.groups()]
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
