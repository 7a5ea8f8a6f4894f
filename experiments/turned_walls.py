"""Development boards for the barrier cross on a slanted barrier: family A barrier boards
(the 3 cm wall, 10.8 cm high) with the wall turned about its middle by a slant drawn per
board, uniform in +-0.35 rad. The barrier class's own slanted shape (a 5-9 cm beam) is held
out of every choice; these boards are not it (the wall keeps its 3 cm).

Each board is crossed through the gait selector (`auto`, `hw`, 120 s), as in Table 8. Writes
experiments/reports/turned_walls/trials.md (one line a board, and the tally).

Run: python experiments/turned_walls.py [--boards 36] [--workers 2]
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

HEIGHT_M = 0.108
THICKNESS_M = 0.03
SLANT_MAX_RAD = 0.35
REPORT = Path("experiments/reports/turned_walls")


def turned_wall(seed: int):
    """(course, slant in rad): family A barrier board `seed` with its wall turned."""
    from roughdog.terrain.generators import make_course

    course = make_course("barrier", height_m=HEIGHT_M, seed=seed, family="A")
    X, Y = np.meshgrid(course.x_m, course.y_m)
    z = np.asarray(course.heights)
    x_mid = float(X[z > 0.5 * HEIGHT_M].mean())
    slant = float(np.random.default_rng([7, seed]).uniform(-SLANT_MAX_RAD, SLANT_MAX_RAD))
    d = (X - x_mid) * np.cos(slant) + Y * np.sin(slant)
    turned = np.where(np.abs(d) <= 0.5 * THICKNESS_M, HEIGHT_M, 0.0)
    return course.with_heights(np.where(np.abs(X - x_mid) < 0.3, turned, z)), slant


def cross(seed: int) -> tuple[int, float, str, float, float]:
    """(board, slant, outcome, time s, speed cm/s) through the selector."""
    from roughdog.experiments.trial import TrialConfig, run_trial

    course, slant = turned_wall(seed)
    config = TrialConfig.from_dict("auto", {"gait": "auto", "profile": "hw", "time_limit_s": 120.0})
    r = run_trial(course, seed=0, config=config).result
    return seed, slant, r.outcome, r.time_s, r.speed_cm_s


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--boards", type=int, default=36, help="family A boards 0..N-1")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    REPORT.mkdir(parents=True, exist_ok=True)
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(cross, range(args.boards)))
    crossed = [r for r in rows if r[2] == "success"]
    lines = [
        "# The barrier cross on turned 3 cm walls (family A, 10.8 cm, `hw`, the selector)",
        "",
        "Made by `python experiments/turned_walls.py`.",
        "",
        "| board | slant rad | outcome | time s | cm/s |",
        "|---|---|---|---|---|",
        *(f"| A{s} | {a:+.2f} | {o} | {t:.1f} | {v:.2f} |" for s, a, o, t, v in rows),
        "",
        f"Crossed {len(crossed)} of {len(rows)}"
        + (f", median {np.median([r[4] for r in crossed]):.2f} cm/s." if crossed else "."),
    ]
    (REPORT / "trials.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
