"""Development boards for the maneuvers on slanted obstacles: family A boards whose obstacle is
turned about its middle by a slant drawn per board. `barrier`: the 3 cm wall, 10.8 cm high,
slanted up to +-0.35 rad; `gap`: the 14.5 cm trench with its landing 4.2 cm higher, up to
+-0.25 rad; `scaled_steps`: one 7 cm step up (the back-leg climb's), 0.9-1.1 m along the
course, up to +-0.25 rad, the ground beyond it level to the goal. Each class's own slanted
shape (the barrier's 5-9 cm beam, the gap's 10-14.5 cm slanted trench) is held out of every
choice; these boards are not those (the wall keeps its 3 cm, the trench its 14.5 cm).

Each board is crossed through the gait selector (`auto`, `hw`, 120 s), as in Table 8. Writes
experiments/reports/turned_obstacles/TERRAIN.md (one line a board, and the tally).

Run: python experiments/turned_obstacles.py barrier|gap|scaled_steps [--boards N] [--workers 2]
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

REPORT = Path("experiments/reports/turned_obstacles")
# class -> (height m, slant bound rad, random stream, half-width of the turned band m)
TURNED = {
    "barrier": (0.108, 0.35, 7, 0.3),
    "gap": (0.042, 0.25, 9, 0.35),
    "scaled_steps": (0.07, 0.25, 11, np.inf),
}


def turned(terrain: str, seed: int):
    """(course, slant in rad): family A board `seed` of `terrain` with its obstacle turned."""
    from roughdog.terrain.boards import BARRIER_THICKNESS_M, GAP_FLOOR_Z_M, GAP_WIDTH_M
    from roughdog.terrain.generators import make_course

    height, bound, stream, band = TURNED[terrain]
    board_m = 0.078 if terrain == "scaled_steps" else height  # (its blocks are replaced)
    course = make_course(terrain, height_m=board_m, seed=seed, family="A")
    X, Y = np.meshgrid(course.x_m, course.y_m)
    z = np.asarray(course.heights)
    slant = float(np.random.default_rng([stream, seed]).uniform(-bound, bound))
    if terrain == "scaled_steps":
        x_mid = 1.0 + float(np.random.default_rng([stream + 1, seed]).uniform(-0.1, 0.1))
        d = (X - x_mid) * np.cos(slant) + Y * np.sin(slant)
        new = np.where(d > 0.0, height, 0.0)
    elif terrain == "barrier":
        x_mid = float(X[z > 0.5 * height].mean())
        d = (X - x_mid) * np.cos(slant) + Y * np.sin(slant)
        new = np.where(np.abs(d) <= 0.5 * BARRIER_THICKNESS_M, height, 0.0)
    else:
        x_mid = float(X[z < -0.05].min()) + 0.5 * GAP_WIDTH_M
        d = (X - x_mid) * np.cos(slant) + Y * np.sin(slant)
        new = np.where(d < -0.5 * GAP_WIDTH_M, 0.0, height)
        new = np.where(np.abs(d) <= 0.5 * GAP_WIDTH_M, GAP_FLOOR_Z_M, new)
    return course.with_heights(np.where(np.abs(X - x_mid) < band, new, z)), slant


def cross(job: tuple[str, int]) -> tuple[int, float, str, float, float]:
    """(board, slant, outcome, time s, speed cm/s) through the selector."""
    from roughdog.experiments.trial import TrialConfig, run_trial

    terrain, seed = job
    course, slant = turned(terrain, seed)
    config = TrialConfig.from_dict("auto", {"gait": "auto", "profile": "hw", "time_limit_s": 120.0})
    r = run_trial(course, seed=0, config=config).result
    return seed, slant, r.outcome, r.time_s, r.speed_cm_s


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("terrain", choices=sorted(TURNED))
    ap.add_argument("--boards", type=int, default=36, help="family A boards 0..N-1")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    out = REPORT / f"{args.terrain}.md"
    REPORT.mkdir(parents=True, exist_ok=True)
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(cross, [(args.terrain, s) for s in range(args.boards)]))
    crossed = [r for r in rows if r[2] == "success"]
    height = 100 * TURNED[args.terrain][0]
    lines = [
        f"# The selector on turned {args.terrain} boards (family A, {height:.1f} cm, `hw`)",
        "",
        f"Made by `python experiments/turned_obstacles.py {args.terrain} --boards {args.boards}`.",
        "",
        "| board | slant rad | outcome | time s | cm/s |",
        "|---|---|---|---|---|",
        *(f"| A{s} | {a:+.2f} | {o} | {t:.1f} | {v:.2f} |" for s, a, o, t, v in rows),
        "",
        f"Crossed {len(crossed)} of {len(rows)}"
        + (f", median {np.median([r[4] for r in crossed]):.2f} cm/s." if crossed else "."),
    ]
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
