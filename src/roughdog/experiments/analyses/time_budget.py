"""Where the walk's time goes: each run's control time by phase (its telemetry's
`time_by_phase_s`), averaged over the runs that crossed, with each phase's share."""

from __future__ import annotations

import numpy as np

from roughdog.experiments.analyses import Analysis


def per_trial(course, run) -> dict[str, float]:
    return {k: round(v, 3) for k, v in run.telemetry.time_by_phase_s.items()}


def report(rows, pool) -> list[str]:
    phases = list(next(iter(doc for _, doc in rows), {}))
    groups: dict[tuple[str, str], list] = {}
    for r, doc in rows:
        groups.setdefault((pool.get(r.terrain, r.terrain), r.config), []).append((r, doc))
    lines = [
        "Seconds a run spent in each phase, and the phase's share of the runs' time, averaged "
        "over the runs that crossed.",
        "",
        "| course | config | crossed | speed cm/s | " + " | ".join(phases) + " |",
        "|---|---|---|---|" + "---|" * len(phases),
    ]
    for (terrain, config), runs in groups.items():
        done = [(r, doc) for r, doc in runs if r.success]
        row = f"| {terrain} | {config} | {len(done)} / {len(runs)} |"
        if not done:
            lines.append(f"{row} - |" + " - |" * len(phases))
            continue
        t = np.array([[doc[p] for p in phases] for _, doc in done])
        share = 100 * t.sum(axis=0) / t.sum()
        cells = [f"{m:.2f} s ({q:.0f} %)" for m, q in zip(t.mean(axis=0), share)]
        speed = np.mean([r.speed_cm_s for r, _ in done])
        lines.append(f"{row} {speed:.2f} | " + " | ".join(cells) + " |")
    return lines


ANALYSIS = Analysis("Where the walk's time goes", per_trial, report)
