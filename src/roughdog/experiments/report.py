"""Tables from trial results: terminal text and markdown with 95 % confidence intervals."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

from roughdog.experiments.metrics import mean_ci95, rate
from roughdog.experiments.trial import TrialResult


@dataclasses.dataclass(frozen=True)
class SummaryRow:
    terrain: str
    config: str
    n: int
    success_pct: float
    fell_pct: float
    speed_cm_s: tuple[float, float]  # mean, 95 % half-width, over successful trials
    time_s: tuple[float, float]
    recoveries: float
    tracking_cm: float
    realtime_factor: float


def summarize(results: Sequence[TrialResult],
              pool: dict[str, str] | None = None) -> list[SummaryRow]:
    """One row per (terrain, config), in first-seen order; `pool` maps terrain labels to the
    row they join (several boards of one kind pooled into one row)."""
    pool = pool or {}
    groups: dict[tuple[str, str], list[TrialResult]] = {}
    for r in results:
        groups.setdefault((pool.get(r.terrain, r.terrain), r.config), []).append(r)
    rows = []
    for (terrain, config), rs in groups.items():
        ok = [r for r in rs if r.success]
        tracking = [r.foot_tracking_error_cm for r in rs if r.foot_tracking_error_cm is not None]
        rows.append(SummaryRow(
            terrain, config, len(rs),
            rate([r.success for r in rs]), rate([r.fell for r in rs]),
            mean_ci95([r.speed_cm_s for r in ok]), mean_ci95([r.time_s for r in ok]),
            sum(r.recoveries for r in rs) / len(rs),
            sum(tracking) / len(tracking) if tracking else float("nan"),
            sum(r.realtime_factor for r in rs) / len(rs)))
    return rows


def _pm(v: tuple[float, float], digits: int = 2) -> str:
    mean, half = v
    if math.isnan(mean):
        return "-"
    return f"{mean:.{digits}f}" if math.isnan(half) else f"{mean:.{digits}f} ± {half:.{digits}f}"


def _num(x: float, digits: int = 2) -> str:
    return "-" if math.isnan(x) else f"{x:.{digits}f}"


HEADER = ("terrain", "config", "n", "success %", "fell %", "speed cm/s", "time s",
          "recoveries", "track cm", "RTF")


def _cells(row: SummaryRow) -> tuple[str, ...]:
    return (row.terrain, row.config, str(row.n), f"{row.success_pct:.0f}", f"{row.fell_pct:.0f}",
            _pm(row.speed_cm_s), _pm(row.time_s, 1), _num(row.recoveries),
            _num(row.tracking_cm), _num(row.realtime_factor, 1))


def markdown_table(rows: Sequence[SummaryRow]) -> str:
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    lines += ["| " + " | ".join(_cells(r)) + " |" for r in rows]
    return "\n".join(lines)


def text_table(rows: Sequence[SummaryRow]) -> str:
    table = [HEADER] + [_cells(r) for r in rows]
    widths = [max(len(r[i]) for r in table) for i in range(len(HEADER))]
    fmt = lambda r: "  ".join(c.ljust(w) for c, w in zip(r, widths))  # noqa: E731
    return "\n".join([fmt(table[0]), "  ".join("-" * w for w in widths)] + [fmt(r) for r in table[1:]])


def campaign_report(name: str, rows: Sequence[SummaryRow], *, command: str,
                    results: Sequence[TrialResult] = ()) -> str:
    text = (f"# Campaign: {name}\n\nRegenerate with `{command}`. Speed and time are over "
            f"successful trials, mean ± 95 % Student-t half-width.\n\n{markdown_table(rows)}\n")
    beside = paper_comparison(name, rows, results) if results else ""
    if beside:
        text += ("\n## Beside the paper\n\nThe paper's numbers are from the real LittleDog; "
                 "ours from this simulation under the `hw` profile (the courses are named "
                 "above: family A boards are for development and training, B for "
                 "evaluation).\n\n" + beside + "\n")
    return text


def _height_of(results: Sequence[TrialResult], terrain: str) -> float:
    return next(r.max_height_cm for r in results if r.terrain == terrain)


def _table2_line(row: SummaryRow, h: float, paper) -> str | None:
    ref = paper.TABLE2_SUCCESS.get((h, row.config))
    return (f"| {h:g} | {row.config} | {row.success_pct:.0f} | "
            f"{'-' if ref is None else f'{ref:.0f}'} |")


def _table4_line(row: SummaryRow, h: float, paper) -> str | None:
    ref = paper.TABLE4.get((h, row.config))
    if ref is None:
        return None
    return (f"| {h:g} | {row.config} | {row.success_pct:.0f} / {ref['success']:.0f} | "
            f"{_pm(row.speed_cm_s)} / {ref['speed']:.2f} ± {ref['speed_ci']:.2f} | "
            f"{_num(row.tracking_cm)} / {ref['track']:.2f} | "
            f"{_num(row.recoveries)} / {ref['rec']:.2f} |")


def _table6_line(row: SummaryRow, h: float, paper) -> str | None:
    ref = paper.TABLE6_TIME_S.get((h, row.config), "n/a")
    ref_txt = "fell" if ref is None else (ref if ref == "n/a" else f"{ref:.2f}")
    ours = _pm(row.time_s) if row.success_pct > 0 else "fell"
    return f"| {row.terrain} | {row.config} | {row.success_pct:.0f} | {ours} | {ref_txt} |"


# campaign name -> (header lines, one line per summary row or None to leave the row out)
_PAPER_TABLES = {
    "table2": (["| max height cm | config | success % (ours) | success % (paper) |",
                "|---|---|---|---|"], _table2_line),
    "table4": (["| max height cm | planner | success % ours / paper | speed cm/s ours / paper "
                "| track cm ours / paper | recoveries ours / paper |", "|---|---|---|---|---|---|"],
               _table4_line),
    "table6": (["| board | weights | success % (ours) | crossing time s (ours) "
                "| crossing time s (paper) |", "|---|---|---|---|---|"], _table6_line),
}


def paper_comparison(name: str, rows: Sequence[SummaryRow],
                     results: Sequence[TrialResult]) -> str:
    """A markdown table of ours beside the paper's, for the campaigns that reproduce one."""
    from roughdog.experiments import paper

    if name not in _PAPER_TABLES:
        return ""
    header, line_of = _PAPER_TABLES[name]
    lines = list(header)
    for row in rows:
        line = line_of(row, round(_height_of(results, row.terrain), 1), paper)
        if line is not None:
            lines.append(line)
    return "\n".join(lines)
