"""The same boards on other maps: turned in the world, or sampled at other resolutions.

`turned`: family B boards of Table 8's classes, the whole course (heights, start, goal) turned
about the world's origin by 90, 180 or 270 degrees and shifted by (0.3, -0.3) m, so that the
course runs along +y, -x or -y with a start yaw of that much, crossed beside the course as made.
`resolution`: family A boards made on 1 cm and 2.5 mm grids instead of 5 mm (the faces of a
wall or the lips of a trench then slope over one cell: a 3 cm wall's top is 2 cm wide at 1 cm).

Each board is crossed through the gait selector (`auto`, `hw`, 120 s), as in Table 8. Writes
experiments/reports/map_variants/VARIANT.md (one line a run, and the tallies).

Run: python experiments/map_variants.py turned|resolution [--boards N] [--workers 2]
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

REPORT = Path("experiments/reports/map_variants")
HEIGHT_M = {"gap": 0.042, "barrier": 0.108, "steps": 0.108, "side_slope": 0.108}
TURNS_DEG = (0, 90, 180, 270)
RESOLUTIONS_M = (0.005, 0.01, 0.0025)
SHIFT_M = np.array([0.3, -0.3])


def turned(course, turn_deg: int):
    """`course` turned about the world's origin by `turn_deg` (a multiple of 90) and shifted
    by SHIFT_M: the height at R p + shift is the old height at p."""
    from roughdog.terrain.heightmap import HeightMap

    if turn_deg == 0:
        return course
    k, th = turn_deg // 90, np.deg2rad(turn_deg)
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    ny, nx = course.heights.shape
    corners = np.array([[0, 0], [nx - 1, 0], [0, ny - 1], [nx - 1, ny - 1]]) * course.resolution
    origin = ((corners + course.origin) @ R.T + SHIFT_M).min(axis=0)
    return HeightMap(
        heights=np.rot90(course.heights, -k),
        resolution=course.resolution,
        origin=origin,
        start=np.r_[R @ course.start[:2] + SHIFT_M, course.start[2] + th],
        goal=R @ course.goal + SHIFT_M,
        terrain_id=course.terrain_id,
        name=course.name,
    )


def cross(job: tuple[str, int, str, float]) -> tuple:
    """(class, board, variant, outcome, time s, time by gait, why stopped) through the
    selector; `variant` is 'turned' (value: degrees) or 'resolution' (value: m)."""
    from roughdog.experiments.trial import TrialConfig, run_trial
    from roughdog.terrain.generators import make_course

    terrain, seed, variant, value = job
    if variant == "turned":
        course = make_course(terrain, height_m=HEIGHT_M[terrain], seed=seed, family="B")
        course = turned(course, int(value))
    else:
        course = make_course(
            terrain, height_m=HEIGHT_M[terrain], seed=seed, family="A", resolution_m=value
        )
    config = TrialConfig.from_dict("auto", {"gait": "auto", "profile": "hw", "time_limit_s": 120.0})
    r = run_trial(course, seed=0, config=config).result
    gaits = ", ".join(f"{g} {t:.1f}" for g, t in r.time_by_gait_s.items())
    return terrain, seed, value, r.outcome, r.time_s, gaits, r.stopped_for


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("variant", choices=("turned", "resolution"))
    ap.add_argument("--boards", type=int, default=None, help="boards 0..N-1 (turned 1, else 8)")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    turning = args.variant == "turned"
    boards = args.boards or (1 if turning else 8)
    classes = tuple(HEIGHT_M) if turning else ("barrier", "gap")
    values = TURNS_DEG if turning else RESOLUTIONS_M
    jobs = [(t, s, args.variant, v) for t in classes for v in values for s in range(boards)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(cross, jobs))
    family, unit = ("B", "deg") if turning else ("A", "cm a cell")
    show = (lambda v: f"{v:g}") if turning else (lambda v: f"{100 * v:g}")
    lines = [
        f"# The selector on {args.variant} maps (family {family}, `hw`)",
        "",
        f"Made by `python experiments/map_variants.py {args.variant} --boards {boards}`.",
        "",
        f"| class | {unit} | crossed |",
        "|---|---|---|",
    ]
    for t in classes:
        for v in values:
            done = [r for r in rows if r[0] == t and r[2] == v]
            ok = sum(r[3] == "success" for r in done)
            lines.append(f"| {t} | {show(v)} | {ok} of {len(done)} |")
    lines += [
        "",
        f"| class | board | {unit} | outcome | time s | time by gait s | stopped for |",
        "|---|---|---|---|---|---|---|",
        *(
            f"| {t} | {family}{s} | {show(v)} | {o} | {ts:.1f} | {g} | {why} |"
            for t, s, v, o, ts, g, why in rows
        ),
    ]
    REPORT.mkdir(parents=True, exist_ok=True)
    (REPORT / f"{args.variant}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
