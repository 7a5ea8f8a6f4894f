"""What the walk diagnostics (slides.py, falls.py) share: one default walk (`hw`) on each
of the first BOARDS family A boards at each of HEIGHTS_CM, run in worker processes, and a
report written under experiments/reports/."""

from __future__ import annotations

import concurrent.futures as cf
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

HERE = Path(__file__).resolve().parent
BOARDS = 64
HEIGHTS_CM = (10.5, 11.7)
T = TypeVar("T")


def walk(height_cm: float, board: int):
    """(course, trial run) of the default walk on family A board `board` at `height_cm`."""
    from roughdog.experiments.trial import TrialConfig, run_trial
    from roughdog.terrain.courses import CourseSpec, load_course

    course = load_course(CourseSpec("rocks", height_cm, board, "A"))
    return course, run_trial(
        course, seed=0, config=TrialConfig.from_dict("walk", {"behaviour": "walk", "profile": "hw"})
    )


def over_boards(one_board: Callable[[tuple[float, int]], T]) -> list[T]:
    """`one_board((height_cm, board))` for every height and board, on 2 worker processes."""
    jobs = [(h, b) for h in HEIGHTS_CM for b in range(BOARDS)]
    with cf.ProcessPoolExecutor(2) as pool:
        return list(pool.map(one_board, jobs))


def setting() -> str:
    """The runs, in words, for a report's opening."""
    return (
        f"The default walk, `hw`, one run on each of family A boards 0-{BOARDS - 1} at "
        f"{' and '.join(f'{h:g}' for h in HEIGHTS_CM)} cm."
    )


def write_report(name: str, lines: list[str]) -> None:
    """experiments/reports/`name`/report.md, written atomically."""
    from roughdog.files import write_text_atomic

    out = HERE / "reports" / name / "report.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out, "\n".join(lines))
    print(f"wrote {out.relative_to(HERE.parent)}")
