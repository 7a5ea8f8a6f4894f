"""Which footholds slide: every stance cut from a run's true foot trajectories
(`metrics.stance_sinks`); a stance *slid* if its foot's centre sank more than 1.5 cm below
where it came down (stances in a fall's last second are left out: the fall moves the feet).
Each is set against two measures of steepness at the planned foothold nearest its touchdown
(within 2 cm): the one the footstep planner limits (the steepest ground within 0.5 cm,
`foothold_slope`) and the slope of the plane fitted over 2.5 cm (`slope_x_5`, `slope_y_5`),
with each measure's ROC area for telling slides apart."""

from __future__ import annotations

import math

import numpy as np

from roughdog.experiments.analyses import Analysis

SLID_M = 0.015
NEAR_PLAN_M = 0.02
BINS_DEG = (0, 10, 20, 30, 40, 90)


def per_trial(course, run) -> list[list]:
    """(slid, local slope deg, plane slope deg) per stance near a planned foothold."""
    from roughdog.experiments.metrics import stance_sinks
    from roughdog.terrain.features import feature_maps, foothold_slope

    ro, planned = run.rollout, run.telemetry.footholds_planned_W[:, :2]
    if not len(planned) or not len(ro.t_s):
        return []
    end = ro.time_s if run.result.success else ro.time_s - 1.0
    local = foothold_slope(course, 0.005)
    fm = feature_maps(course)
    plane = np.hypot(fm.channel("slope_x_5"), fm.channel("slope_y_5"))
    rows = []
    for _, xy, sink in stance_sinks(ro.t_s, ro.contact, ro.p_W_feet, end_s=end):
        d = np.linalg.norm(planned - xy, axis=1)
        if d.min() > NEAR_PLAN_M:  # the start stance, or a foot far from any plan
            continue
        j, i = course.nearest_cell(*planned[int(np.argmin(d))])
        rows.append(
            [
                bool(sink > SLID_M),
                round(math.degrees(math.atan(local[j, i])), 3),
                round(math.degrees(math.atan(plane[j, i])), 3),
            ]
        )
    return rows


def roc_area(score: np.ndarray, positive: np.ndarray) -> float:
    """Chance that a random positive scores above a random negative (ties count half)."""
    from scipy.stats import mannwhitneyu

    if not positive.any() or positive.all():
        return float("nan")
    u = mannwhitneyu(score[positive], score[~positive]).statistic
    return float(u / (positive.sum() * (~positive).sum()))


def _table(name: str, deg: np.ndarray, slid: np.ndarray) -> list[str]:
    lines = [f"| {name} | footholds | slid | rate |", "|---|---|---|---|"]
    for lo, hi in zip(BINS_DEG[:-1], BINS_DEG[1:]):
        m = (deg >= lo) & (deg < hi)
        rate = f"{100 * slid[m].mean():.1f} %" if m.any() else "-"
        lines.append(f"| {lo}-{hi} deg | {m.sum()} | {slid[m].sum()} | {rate} |")
    return lines


def report(rows, pool) -> list[str]:
    a = np.array([s for _, doc in rows for s in doc], dtype=float).reshape(-1, 3)
    if not len(a):
        return ["No stances."]
    slid, local, plane = a[:, 0] > 0, a[:, 1], a[:, 2]
    return [
        f"A stance slid if its foot sank more than {100 * SLID_M:g} cm below where it came "
        "down. Steepness is taken at the planned foothold nearest the touchdown.",
        "",
        f"{len(a)} stances over {len(rows)} runs, {slid.sum()} slid ({100 * slid.mean():.1f} %).",
        "",
        f"ROC area for telling slides apart: the planner's limit measure (steepest ground "
        f"within 0.5 cm) {roc_area(local, slid):.2f}; the plane over 2.5 cm "
        f"{roc_area(plane, slid):.2f}.",
        "",
        *_table("steepest ground within 0.5 cm", local, slid),
        "",
        *_table("plane over 2.5 cm", plane, slid),
    ]


ANALYSIS = Analysis("Which footholds slide", per_trial, report)
