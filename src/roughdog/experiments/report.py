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


def summarize(results: Sequence[TrialResult]) -> list[SummaryRow]:
    """One row per (terrain, config), in first-seen order."""
    groups: dict[tuple[str, str], list[TrialResult]] = {}
    for r in results:
        groups.setdefault((r.terrain, r.config), []).append(r)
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


def campaign_report(name: str, rows: Sequence[SummaryRow], *, command: str) -> str:
    return (f"# Campaign: {name}\n\nRegenerate with `{command}`. Speed and time are over "
            f"successful trials, mean ± 95 % Student-t half-width.\n\n{markdown_table(rows)}\n")
