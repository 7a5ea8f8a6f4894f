"""Where the walk's time goes: a diagnostic of the speed on Table 4's courses.

Runs the spline walk (`hw`) on Table 4's easy and hard courses with its seeds (family B, 6.4
and 10.4 cm, 10 seeds: experiments/table4.toml's `cso`), and without the load hand-over
(experiments/table2.toml's `no_load_handover`), and adds up each run's control cycles by
phase (`WalkController.time_s`):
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
from dev_walks import HERE, write_report

# Row label -> (spec, configuration in it).
CONFIGS = {
    "all elements": ("table4", "cso"),
    "without the load hand-over": ("table2", "no_load_handover"),
}


def one_run(job) -> tuple[bool, float, dict[str, float]]:
    """(crossed, speed cm/s, seconds by phase) of one (course spec, seed, trial config)."""
    from roughdog.experiments.trial import run_trial
    from roughdog.terrain.courses import load_course

    course, seed, config = job
    run = run_trial(load_course(course), seed=seed, config=config)
    return run.result.success, run.result.speed_cm_s, dict(run.telemetry.time_by_phase_s)


def main() -> None:
    from roughdog.control.walk.controller import PHASES
    from roughdog.experiments.campaign import load_spec

    table4 = load_spec(HERE / "table4.toml")
    configs = {
        label: next(c for c in load_spec(HERE / f"{spec}.toml").configs if c.name == name)
        for label, (spec, name) in CONFIGS.items()
    }
    courses, seeds = table4.courses, table4.seeds
    jobs = [(course, c, s) for course in courses for c in configs for s in seeds]
    with cf.ProcessPoolExecutor(2) as pool:
        runs = dict(zip(jobs, pool.map(one_run, [(k, s, configs[c]) for k, c, s in jobs])))
    lines = [
        "# Where the walk's time goes",
        "",
        "The spline walk, `hw`, on Table 4's courses (family B board 0), "
        f"{len(seeds)} seeds each. Seconds a run in each phase, and their share of the "
        "run, averaged over the runs that crossed. Regenerate with "
        "`python experiments/time_budget.py`.",
        "",
        "| course | walk | crossed | speed cm/s | " + " | ".join(PHASES) + " |",
        "|---|---|---|---|" + "---|" * len(PHASES),
    ]
    for course in courses:
        for c in configs:
            row = f"| {course.height_cm:g} cm | {c} |"
            done = [runs[(course, c, s)] for s in seeds if runs[(course, c, s)][0]]
            if not done:
                lines.append(f"{row} 0 / {len(seeds)} | | " + " | " * len(PHASES))
                continue
            t = np.array([[r[2][p] for p in PHASES] for r in done])
            share = 100 * t.sum(axis=0) / t.sum()
            cells = [f"{m:.2f} s ({q:.0f} %)" for m, q in zip(t.mean(axis=0), share)]
            speed = np.mean([r[1] for r in done])
            lines.append(
                f"{row} {len(done)} / {len(seeds)} | {speed:.2f} | " + " | ".join(cells) + " |"
            )
    write_report("time_budget", lines + [""])


if __name__ == "__main__":
    main()
