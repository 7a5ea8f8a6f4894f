"""Which footholds slide: a diagnostic of the walk on the development boards.

Runs the default walk (`hw`) once on each of the first `dev_walks.BOARDS` family A boards
at 10.5 and 11.7 cm and cuts every foot's recorded true trajectory into stances
(`experiments.metrics.stance_sinks`). A stance *slid* if the foot's centre sank more than
1.5 cm below where it came down. Stances in a fall's last second are left out (the fall
itself moves the feet). For the planned foothold nearest each touchdown (within 2 cm) it
tabulates the slide rate against two measures of steepness there: the one the footstep
planner limits (the steepest ground within 0.5 cm, `foothold_slope`), and the slope of the
plane fitted over 2.5 cm (`slope_x_5`, `slope_y_5` of `terrain.features`), with each
measure's ROC area for telling slides apart.

Run: python experiments/slides.py   (about 5 min on 2 cores; writes
experiments/reports/slides/report.md)
"""

from __future__ import annotations

import math

import numpy as np
from dev_walks import over_boards, setting, walk, write_report

SLID_M = 0.015
BINS_DEG = (0, 10, 20, 30, 40, 90)


def one_board(args: tuple[float, int]) -> list[tuple[bool, float, float]]:
    """(slid, local slope deg, plane slope deg) per stance with a plan."""
    from roughdog.experiments.metrics import stance_sinks
    from roughdog.terrain.features import feature_maps, foothold_slope

    course, run = walk(*args)
    ro, planned = run.rollout, run.telemetry.footholds_planned_W[:, :2]
    end = ro.time_s if run.result.success else ro.time_s - 1.0
    local = foothold_slope(course, 0.005)
    fm = feature_maps(course)
    plane = np.hypot(fm.channel("slope_x_5"), fm.channel("slope_y_5"))
    rows = []
    for _, xy, sink in stance_sinks(ro.t_s, ro.contact, ro.p_W_feet, end_s=end):
        d = np.linalg.norm(planned - xy, axis=1)
        if d.min() > 0.02:  # the start stance, or a foot that came down far from any plan
            continue
        j, i = course.nearest_cell(*planned[int(np.argmin(d))])
        rows.append(
            (
                sink > SLID_M,
                math.degrees(math.atan(local[j, i])),
                math.degrees(math.atan(plane[j, i])),
            )
        )
    return rows


def roc_area(score: np.ndarray, positive: np.ndarray) -> float:
    """Chance that a random positive scores above a random negative (ties count half)."""
    from scipy.stats import mannwhitneyu

    u = mannwhitneyu(score[positive], score[~positive]).statistic
    return float(u / (positive.sum() * (~positive).sum()))


def table(name: str, deg: np.ndarray, slid: np.ndarray) -> list[str]:
    lines = [f"| {name} | footholds | slid | rate |", "|---|---|---|---|"]
    for lo, hi in zip(BINS_DEG[:-1], BINS_DEG[1:]):
        m = (deg >= lo) & (deg < hi)
        rate = f"{100 * slid[m].mean():.1f} %" if m.any() else "-"
        lines.append(f"| {lo}-{hi} deg | {m.sum()} | {slid[m].sum()} | {rate} |")
    return lines


def main() -> None:
    rows = [r for board in over_boards(one_board) for r in board]
    a = np.array(rows, dtype=float)
    slid, local, plane = a[:, 0] > 0, a[:, 1], a[:, 2]
    text = [
        "# Which footholds slide",
        "",
        f"Regenerate with `python experiments/slides.py`. {setting()} A stance slid if its "
        f"foot sank more than {100 * SLID_M:g} cm below where it came down. Steepness is taken "
        "at the planned foothold nearest the touchdown.",
        "",
        f"{len(a)} stances, {slid.sum()} slid ({100 * slid.mean():.1f} %).",
        "",
        f"ROC area for telling slides apart: the planner's limit measure (steepest ground within "
        f"0.5 cm) {roc_area(local, slid):.2f}; the plane over 2.5 cm "
        f"{roc_area(plane, slid):.2f}.",
        "",
        *table("steepest ground within 0.5 cm", local, slid),
        "",
        *table("plane over 2.5 cm", plane, slid),
        "",
    ]
    write_report("slides", text)


if __name__ == "__main__":
    main()
