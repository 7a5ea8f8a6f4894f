"""Where the walk's time goes: a diagnostic of the speed on Table 4's courses.

Runs the spline walk (`hw`) on Table 4's easy and hard courses (family B, 6.4 and 10.4 cm, 10
seeds each, as experiments/table4.toml does), with and without the load hand-over (as Table
2's last column), and adds up each run's control cycles by phase (`WalkController.time_s`):
the plan clock running through COG shifts and swings, or standing still while a foot whose
swing is over is lowered until it touches down, while a support foot is not down, or while
the foot about to lift still carries load. The share of each phase is over the successful
runs.

Run: python experiments/time_budget.py   (about 3 min on 2 cores; writes
experiments/reports/time_budget/report.md)
"""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np
from dev_walks import write_report

COURSES_CM = (6.4, 10.4)
SEEDS = 10
CONFIGS = {
    "all elements": {},
    "without the load hand-over": {"unload_s": 0.0, "liftoff_max_n": 0.0,
                                   "load_gain_m_s_per_n": 0.0},
}


def one_run(args: tuple[float, str, int]) -> tuple[bool, float, dict[str, float]]:
    """(crossed, speed cm/s, seconds by phase) of one run."""
    from roughdog.experiments.courses import CourseSpec, load_course
    from roughdog.experiments.trial import TrialConfig, run_trial

    height_cm, config, seed = args
    course = load_course(CourseSpec("rocks", height_cm, 0, "B"))
    run = run_trial(course, seed=seed, config=TrialConfig.from_dict(
        config, {"behaviour": "walk", "profile": "hw", **CONFIGS[config]}))
    return run.result.success, run.result.speed_cm_s, dict(run.controller.time_s)


def main() -> None:
    from roughdog.control.walk.controller import PHASES

    jobs = [(h, c, s) for h in COURSES_CM for c in CONFIGS for s in range(SEEDS)]
    with cf.ProcessPoolExecutor(2) as pool:
        runs = dict(zip(jobs, pool.map(one_run, jobs)))
    lines = ["# Where the walk's time goes", "",
             f"The spline walk, `hw`, on Table 4's courses (family B board 0), {SEEDS} seeds "
             "each. Seconds a run in each phase, and their share of the run, averaged over "
             "the runs that crossed. Regenerate with `python experiments/time_budget.py`.", "",
             "| course | walk | crossed | speed cm/s | "
             + " | ".join(PHASES) + " |", "|---|---|---|---|" + "---|" * len(PHASES)]
    for h in COURSES_CM:
        for c in CONFIGS:
            done = [runs[(h, c, s)] for s in range(SEEDS) if runs[(h, c, s)][0]]
            if not done:
                lines.append(f"| {h:g} cm | {c} | 0 / {SEEDS} | | " + " | " * len(PHASES))
                continue
            t = np.array([[r[2][p] for p in PHASES] for r in done])
            share = 100 * t.sum(axis=0) / t.sum()
            cells = [f"{m:.2f} s ({q:.0f} %)" for m, q in zip(t.mean(axis=0), share)]
            speed = np.mean([r[1] for r in done])
            lines.append(f"| {h:g} cm | {c} | {len(done)} / {SEEDS} | {speed:.2f} | "
                         + " | ".join(cells) + " |")
    write_report("time_budget", lines + [""])


if __name__ == "__main__":
    main()
