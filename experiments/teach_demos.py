"""Give the shipped demonstrations through the teaching page, as a person would, by rule.

This drives `roughdog teach` in headless Chromium (Playwright), starting from the untrained
uniform weights as the paper's teacher did: it clicks a body route and then corrects planned
footsteps one by one, retraining after every ten, exactly through the page's buttons and
canvas. The expert here is a written rule, not a person, so that the
demonstrations can be made again and read:

* route: down the course through the smoothest ground, a point every 10 cm: the body's 16 x 20
  cm footprint judged by the mean height spread over 5.5 cm squares in it, and a sideways
  move paid for at 2 cm of spread per m;
* footsteps: each spot is judged by its badness: the height spread over 3.5 cm (rock
  shoulders, where feet slip; 100 per m), the drop within 5.5 cm (edges; 30 per m), the
  wall within 3.5 cm (toe and shin strikes; 20 per m), plus 10 per m of distance from the
  planned spot. A planned foothold on the board whose box holds a spot better by 0.1 is
  moved there.

Run: python experiments/teach_demos.py   (writes experiments/demos/ and experiments/costs/)
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from roughdog.planning.footstep_cost import FOOTSTEP_FEATURES, CostWeights, save_weights
from roughdog.terrain.courses import CourseSpec, load_course
from roughdog.terrain.features import feature_maps

HERE = Path(__file__).resolve().parent
TRAIN = CourseSpec("rocks", 8.0, 0, "A")
DEMOS = HERE / "demos" / "train-rocks-A0-8cm.json"
N_CORRECTIONS = 24
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def expert_route(course) -> list[list[float]]:
    h = feature_maps(course).channel("std_11_m")
    y = course.y_m
    band = np.abs(y) <= 0.22  # keep the feet well on the board
    pts = [course.start[:2].tolist()]
    for x in np.arange(0.55, 1.75, 0.1):
        cols = np.abs(course.x_m - x) <= 0.1
        best, best_cost = 0.0, np.inf
        for yc in y[band][::4]:
            rows = np.abs(y - yc) <= 0.08
            c = h[np.ix_(rows, cols)].mean() + 0.02 * abs(yc - pts[-1][1])  # m of spread
            if c < best_cost:
                best, best_cost = float(yc), c
        pts.append([float(x), best])
    pts.append([course.goal[0] + 0.1, pts[-1][1]])
    return pts


def badness(fm, xy) -> np.ndarray:
    f = fm.at(xy[..., 0], xy[..., 1])
    n = fm.names
    return (
        100.0 * f[..., n.index("std_7_m")]
        - 30.0 * f[..., n.index("min_rel_11_m")]
        + 20.0 * f[..., n.index("max_rel_7_m")]
    )


def better_spot(fm, step, res) -> list[float] | None:
    """The expert's spot in the step's box, if it beats the planned one clearly."""
    box = np.array(step["box"])
    lo, hi = box.min(axis=0), box.max(axis=0)
    gx, gy = np.meshgrid(np.arange(lo[0], hi[0] + 1e-9, res), np.arange(lo[1], hi[1] + 1e-9, res))
    cand = np.column_stack([gx.ravel(), gy.ravel()])
    planned = np.asarray(step["xy"])
    score = badness(fm, cand) + 10.0 * np.linalg.norm(cand - planned, axis=1)
    k = int(np.argmin(score))
    if score[k] > badness(fm, planned[None])[0] - 0.1:
        return None
    return cand[k].tolist()


def to_px(state, x, y, scale=2):
    m = state["map"]
    return {
        "x": ((x - m["origin"][0]) / m["resolution"] + 0.5) * scale,
        "y": (m["ny"] - 0.5 - (y - m["origin"][1]) / m["resolution"]) * scale,
    }


def main() -> None:
    from playwright.sync_api import sync_playwright

    course = load_course(TRAIN)
    fm = feature_maps(course)
    DEMOS.unlink(missing_ok=True)
    costs = HERE / "costs"
    save_weights(CostWeights(tuple(1.0 for _ in FOOTSTEP_FEATURES)), costs / "uniform.json")
    save_weights(CostWeights(), costs / "hand-set.json")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "roughdog.cli",
            "teach",
            TRAIN.terrain,
            "--height-cm",
            str(TRAIN.height_cm),
            "-o",
            str(DEMOS),
            "--costs",
            str(costs / "uniform.json"),
            "--no-browser",
        ],
        stdout=subprocess.PIPE,
        text=True,
    )
    url = re.search(r"http://\S+/", proc.stdout.readline()).group(0)
    try:
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=shutil.which("chromium"), args=ARGS)
            page = browser.new_page(viewport={"width": 1000, "height": 700})
            page.goto(url)
            page.wait_for_function(
                "document.getElementById('counts').textContent.includes('planned')"
            )
            state = lambda: page.evaluate("fetch('/api/state').then(r => r.json())")  # noqa
            canvas = page.locator("#map")
            s = state()
            page.click("#draw")
            for x, y in expert_route(course)[1:]:
                canvas.click(position=to_px(s, x, y))
            page.click("#finish")
            page.wait_for_function(
                "document.getElementById('status').textContent.includes('saved')"
            )
            page.screenshot(path=str(HERE / "demos" / "teach-route.png"))
            done, skip = 0, set()
            while done < N_CORRECTIONS:
                s = state()
                todo = [
                    st for st in s["steps"] if 0.55 < st["xy"][0] < 1.7 and st["index"] not in skip
                ]
                if not todo:
                    break
                step = todo[0]
                spot = better_spot(fm, step, course.resolution)
                skip.add(step["index"])
                if spot is None:
                    continue
                canvas.click(position=to_px(s, *step["xy"]))
                page.wait_for_function(
                    "document.getElementById('status').textContent.includes('better spot')"
                )
                canvas.click(position=to_px(s, *spot))
                page.wait_for_function(
                    "/advice saved|outside/.test(document.getElementById('status').textContent)"
                )
                if "saved" in page.text_content("#status"):
                    done += 1
                if done and done % 10 == 0 and "saved" in page.text_content("#status"):
                    page.click("#retrain")
                    page.wait_for_function(
                        "document.getElementById('status').textContent.includes('retrained')",
                        timeout=300_000,
                    )
                    skip = set()  # a new plan: new step numbers
            page.click("#retrain")
            page.wait_for_function(
                "document.getElementById('status').textContent.includes('retrained')",
                timeout=300_000,
            )
            page.screenshot(path=str(HERE / "demos" / "teach-retrained.png"))
            browser.close()
    finally:
        proc.terminate()
        proc.wait(timeout=10)
    doc = json.loads(DEMOS.read_text())
    print(
        f"{len(doc['route_advice'])} route and {len(doc['footstep_advice'])} footstep advice "
        f"in {DEMOS.relative_to(HERE.parent)}"
    )
    for name, only in (
        ("hal", []),
        ("footstep-only", ["--only", "footstep"]),
        ("route-only", ["--only", "route"]),
    ):
        subprocess.run(
            [
                sys.executable,
                "-m",
                "roughdog.cli",
                "learn-costs",
                str(DEMOS),
                "-o",
                str(costs / f"{name}.json"),
                *only,
            ],
            check=True,
        )


if __name__ == "__main__":
    main()
