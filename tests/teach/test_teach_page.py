"""The teaching page used as a person uses it: `roughdog teach` started as a process, the page
opened in a real headless Chromium (Playwright), a route drawn by clicking, a footstep
corrected, retrained; the demonstrations file and the new plan checked."""

import json
import os
import re
import shutil
import subprocess
import sys

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None, reason="Debian's chromium is not installed (.ci/run installs it)"
)
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture()
def teach_server(tmp_path):
    demos = tmp_path / "demos.json"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "roughdog.cli",
            "teach",
            "rocks",
            "--height-cm",
            "8",
            "-o",
            str(demos),
            "--no-browser",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    line = proc.stdout.readline()
    m = re.search(r"(http://127\.0\.0\.1:\d+/)", line)
    if not m:
        proc.kill()
        pytest.fail(f"no URL from roughdog teach: {line!r} {proc.stderr.read()!r}")
    yield m.group(1), demos
    proc.terminate()
    proc.wait(timeout=10)


@pytest.fixture()
def page():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield browser.new_page(viewport={"width": 1100, "height": 800})
        browser.close()


def to_px(state, x, y, scale=2):
    m = state["map"]
    return (
        ((x - m["origin"][0]) / m["resolution"] + 0.5) * scale,
        (m["ny"] - 0.5 - (y - m["origin"][1]) / m["resolution"]) * scale,
    )


def test_draw_route_correct_footstep_retrain(teach_server, page, tmp_path):
    url, demos = teach_server
    page.goto(url)
    page.wait_for_function("document.getElementById('counts').textContent.includes('planned')")
    state = page.evaluate("fetch('/api/state').then(r => r.json())")
    assert state["steps"] and state["route"]
    canvas = page.locator("#map")

    # A body route, clicked point by point, past the goal line.
    page.click("#draw")
    for x, y in [(0.7, -0.1), (1.2, -0.15), (1.7, -0.1), (2.05, -0.1)]:
        px, py = to_px(state, x, y)
        canvas.click(position={"x": px, "y": py})
    page.click("#finish")
    page.wait_for_function(
        "document.getElementById('status').textContent.includes('route advice saved')"
    )

    # Pick a planned footstep on the board and click another spot inside its search box.
    step = next(s for s in state["steps"] if s["xy"][0] > 0.8)
    box = step["box"]
    spot = [sum(c[0] for c in box) / 4, sum(c[1] for c in box) / 4]  # the box's middle
    if abs(spot[1] - step["xy"][1]) < 0.01:
        spot[1] += 0.02
    px, py = to_px(state, *step["xy"])
    canvas.click(position={"x": px, "y": py})
    page.wait_for_function("document.getElementById('status').textContent.includes('better spot')")
    px, py = to_px(state, *spot)
    canvas.click(position={"x": px, "y": py})
    page.wait_for_function(
        "document.getElementById('status').textContent.includes('footstep advice saved')"
    )

    # A bad route (short of the goal) is refused with its reason on the page.
    page.click("#draw")
    px, py = to_px(state, 0.9, 0.0)
    canvas.click(position={"x": px, "y": py})
    page.click("#finish")
    page.wait_for_function("document.getElementById('status').className === 'error'", timeout=5000)
    assert "goal line" in page.text_content("#status")

    saved = json.loads(demos.read_text())
    assert len(saved["route_advice"]) == 1 and len(saved["footstep_advice"]) == 1
    assert saved["footstep_advice"][0]["foothold_xy_m"] == pytest.approx(spot, abs=0.006)

    page.click("#retrain")
    page.wait_for_function(
        "document.getElementById('status').textContent.includes('retrained')", timeout=120_000
    )
    after = page.evaluate("fetch('/api/state').then(r => r.json())")
    assert after["route"] != state["route"]  # the new weights plan a new route
    assert after["advice"] == {"route": 1, "footstep": 1}
    page.screenshot(path=str(tmp_path / "teach.png"))
    assert os.path.getsize(tmp_path / "teach.png") > 10_000
