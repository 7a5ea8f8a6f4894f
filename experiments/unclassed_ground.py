"""Generated boards crossed as courses of no class, as a user's own terrain file would be:
the gait selector then reads every obstacle ahead from the height map alone, so a rock or a
log that reads as a barrier or a step up on the centre line could hand over to a maneuver
made for walls and steps; and a wall, a trench or a block must still hand over to its
maneuver. Evaluation family B, boards 10..10+N-1 (no table uses them), each class's first
shape at 10.8 cm (the gap's landing 4.2 cm higher, as in Table 8; the scaled steps' blocks
up to 7.8 cm, which the back-leg climb climbs), through the selector (`auto`, `hw`, 120 s).

Writes experiments/reports/unclassed_ground/report.md (one line a board, a tally a class).

Run: python experiments/unclassed_ground.py [--boards 8] [--workers 2] [--out PATH]
(`--family A --first 0 --classes gap,barrier --out ...`: development boards instead.)
"""

from __future__ import annotations

import argparse
import dataclasses
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

REPORT = Path("experiments/reports/unclassed_ground/report.md")
HEIGHTS_M = {  # class -> board height
    **dict.fromkeys(("rocks", "modular_rocks", "sloped_rocks", "logs", "steps", "mixed"), 0.108),
    "barrier": 0.108,
    "gap": 0.042,
    "scaled_steps": 0.078,
}
CLASSES = tuple(HEIGHTS_M)
FIRST_BOARD = 10


def cross(job: tuple[str, str, int]) -> tuple[str, int, str, float, str]:
    """(class, board, outcome, time s, time by gait and maneuver) through the selector."""
    from roughdog.experiments.trial import TrialConfig, run_trial
    from roughdog.terrain.generators import make_course

    terrain, family, seed = job
    course = make_course(terrain, height_m=HEIGHTS_M[terrain], seed=seed, family=family)
    course = dataclasses.replace(course, terrain_id="")
    config = TrialConfig.from_dict("auto", {"gait": "auto", "profile": "hw", "time_limit_s": 120.0})
    r = run_trial(course, seed=0, config=config).result
    parts = ", ".join(f"{k} {v:.1f}" for k, v in r.time_by_gait_s.items())
    return terrain, seed, r.outcome, r.time_s, parts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--boards", type=int, default=8, help="boards FIRST..FIRST+N-1")
    ap.add_argument("--family", default="B", choices=("A", "B"))
    ap.add_argument("--first", type=int, default=FIRST_BOARD)
    ap.add_argument("--classes", default=",".join(CLASSES), help="comma-separated")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=REPORT)
    args = ap.parse_args()
    classes = [t for t in args.classes.split(",") if t]
    unknown = sorted(set(classes) - set(CLASSES))
    if unknown:
        ap.error(f"--classes: unknown {', '.join(unknown)}; known: {', '.join(CLASSES)}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    boards = range(args.first, args.first + args.boards)
    jobs = [(t, args.family, s) for t in classes for s in boards]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(cross, jobs))
    lines = [
        f"# The selector on boards of no class (family {args.family}, `hw`)",
        "",
        "Made by `python experiments/unclassed_ground.py --boards "
        f"{args.boards} --family {args.family} --first {args.first}`.",
        "",
        "| class | cm | crossed | maneuvers begun | outcomes |",
        "|---|---|---|---|---|",
    ]
    for t in classes:
        mine = [r for r in rows if r[0] == t]
        won = sum(r[2] == "success" for r in mine)
        began = sum(any(m in r[4] for m in ("cross", "climb", "jump")) for r in mine)
        tally = ", ".join(
            f"{o} {sum(r[2] == o for r in mine)}" for o in sorted({r[2] for r in mine})
        )
        height = f"{100 * HEIGHTS_M[t]:.1f}"
        lines.append(f"| {t} | {height} | {won} of {len(mine)} | {began} | {tally} |")
    lines += [
        "",
        "| class | board | outcome | time s | time by gait s |",
        "|---|---|---|---|---|",
        *(f"| {t} | {args.family}{s} | {o} | {x:.1f} | {p} |" for t, s, o, x, p in rows),
    ]
    args.out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
