"""Tables from trial results: terminal text and markdown with 95 % confidence intervals."""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Sequence

from roughdog.experiments.metrics import mcnemar_p, mean_ci95, rate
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
    errors: int = 0  # trials whose simulation blew up: not results, so not in n or the rates
    stopped_pct: float = 0.0  # stopped short of the goal, e.g. at a gap that needs a maneuver
    trot_pct: float | None = None  # share of the time trotting, where a gait selector ran


def summarize(
    results: Sequence[TrialResult], pool: dict[str, str] | None = None
) -> list[SummaryRow]:
    """One row per (terrain, config), in first-seen order; `pool` maps terrain labels to the
    row they join (several boards of one kind pooled into one row)."""
    pool = pool or {}
    groups: dict[tuple[str, str], list[TrialResult]] = {}
    for r in results:
        groups.setdefault((pool.get(r.terrain, r.terrain), r.config), []).append(r)
    rows = []
    for (terrain, config), all_rs in groups.items():
        rs = [r for r in all_rs if not r.error]
        ok = [r for r in rs if r.success]
        tracking = [r.foot_tracking_error_cm for r in rs if r.foot_tracking_error_cm is not None]
        rows.append(
            SummaryRow(
                terrain,
                config,
                len(rs),
                rate([r.success for r in rs]),
                rate([r.fell for r in rs]),
                mean_ci95([r.speed_cm_s for r in ok]),
                mean_ci95([r.time_s for r in ok]),
                sum(r.recoveries for r in rs) / len(rs) if rs else float("nan"),
                sum(tracking) / len(tracking) if tracking else float("nan"),
                sum(r.realtime_factor for r in rs) / len(rs) if rs else float("nan"),
                len(all_rs) - len(rs),
                rate([bool(r.stopped_for) for r in rs]),
                _trot_pct(rs),
            )
        )
    return rows


def _trot_pct(rs: Sequence[TrialResult]) -> float | None:
    """The mean share (%) of a run's time spent trotting, over the runs a selector made."""
    shares = [
        100.0 * r.time_by_gait_s.get("trot", 0.0) / sum(r.time_by_gait_s.values())
        for r in rs
        if r.time_by_gait_s and sum(r.time_by_gait_s.values()) > 0
    ]
    return sum(shares) / len(shares) if shares else None


@dataclasses.dataclass(frozen=True)
class PairedRow:
    """A configuration against its row's first one, run for run (same course, same seed)."""

    terrain: str
    config: str
    baseline: str
    pairs: int
    successes: int
    baseline_successes: int
    gained: int  # succeeded here, failed under the baseline
    lost: int
    p_value: float  # exact two-sided McNemar test on the gained and lost pairs


def paired_rows(
    results: Sequence[TrialResult], rows: Sequence[SummaryRow], pool: dict[str, str] | None = None
) -> list[PairedRow]:
    """Each configuration of a summary row's terrain against the first one listed there.
    Single runs of a chaotic walk flip on millimetres; pairing by course and seed counts only
    the runs whose outcome changed, which separates a real difference from that noise far
    better than comparing two success rates."""
    pool = pool or {}
    outcome: dict[tuple[str, str], dict[tuple[str, int], bool]] = {}
    for r in (r for r in results if not r.error):
        row_key = (pool.get(r.terrain, r.terrain), r.config)
        outcome.setdefault(row_key, {})[(r.terrain, r.seed)] = r.success
    first: dict[str, str] = {}
    out = []
    for row in rows:
        base = first.setdefault(row.terrain, row.config)
        if base == row.config:
            continue
        mine = outcome.get((row.terrain, row.config), {})
        theirs = outcome.get((row.terrain, base), {})
        keys = [k for k in mine if k in theirs]
        if not keys:
            continue
        gained = sum(mine[k] and not theirs[k] for k in keys)
        lost = sum(theirs[k] and not mine[k] for k in keys)
        out.append(
            PairedRow(
                row.terrain,
                row.config,
                base,
                len(keys),
                sum(mine[k] for k in keys),
                sum(theirs[k] for k in keys),
                gained,
                lost,
                mcnemar_p(gained, lost),
            )
        )
    return out


PAIRED_HEADER = (
    "terrain",
    "config",
    "against",
    "pairs",
    "successes",
    "theirs",
    "gained",
    "lost",
    "p",
)


def paired_table(rows: Sequence[PairedRow]) -> str:
    lines = ["| " + " | ".join(PAIRED_HEADER) + " |", "|" + "---|" * len(PAIRED_HEADER)]
    lines += [
        f"| {r.terrain} | {r.config} | {r.baseline} | {r.pairs} | {r.successes} | "
        f"{r.baseline_successes} | +{r.gained} | -{r.lost} | {r.p_value:.2g} |"
        for r in rows
    ]
    return "\n".join(lines)


def _pm(v: tuple[float, float], digits: int = 2) -> str:
    mean, half = v
    if math.isnan(mean):
        return "-"
    return f"{mean:.{digits}f}" if math.isnan(half) else f"{mean:.{digits}f} ± {half:.{digits}f}"


def _num(x: float, digits: int = 2) -> str:
    return "-" if math.isnan(x) else f"{x:.{digits}f}"


HEADER = (
    "terrain",
    "config",
    "n",
    "success %",
    "fell %",
    "speed cm/s",
    "time s",
    "recoveries",
    "track cm",
    "RTF",
)


def _cells(
    row: SummaryRow, errors: bool = False, stopped: bool = False, trot: bool = False
) -> tuple[str, ...]:
    cells = (
        row.terrain,
        row.config,
        str(row.n),
        _num(row.success_pct, 0),
        _num(row.fell_pct, 0),
        _pm(row.speed_cm_s),
        _pm(row.time_s, 1),
        _num(row.recoveries),
        _num(row.tracking_cm),
        _num(row.realtime_factor, 1),
    )
    cells += (_num(row.stopped_pct, 0),) if stopped else ()
    cells += ("-" if row.trot_pct is None else _num(row.trot_pct, 0),) if trot else ()
    return cells + (str(row.errors),) if errors else cells


def _header(rows: Sequence[SummaryRow]) -> tuple[tuple[str, ...], tuple[bool, bool, bool]]:
    """The columns and which optional ones there are: "stopped %" (stopped short, e.g. at a
    gap that needs a maneuver), "trot %" (time trotting, where a gait selector ran) and
    "errors" (blown-up runs, not results), each only when a row has one."""
    errors, stopped = any(r.errors for r in rows), any(r.stopped_pct > 0 for r in rows)
    trot = any(r.trot_pct is not None for r in rows)
    header = (
        HEADER
        + (("stopped %",) if stopped else ())
        + (("trot %",) if trot else ())
        + (("errors",) if errors else ())
    )
    return header, (errors, stopped, trot)


def markdown_table(rows: Sequence[SummaryRow]) -> str:
    header, flags = _header(rows)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_cells(r, *flags)) + " |" for r in rows]
    return "\n".join(lines)


def text_table(rows: Sequence[SummaryRow]) -> str:
    header, flags = _header(rows)
    table = [header] + [_cells(r, *flags) for r in rows]
    widths = [max(len(r[i]) for r in table) for i in range(len(header))]
    fmt = lambda r: "  ".join(c.ljust(w) for c, w in zip(r, widths))  # noqa: E731
    return "\n".join(
        [fmt(table[0]), "  ".join("-" * w for w in widths)] + [fmt(r) for r in table[1:]]
    )


def campaign_report(
    name: str,
    rows: Sequence[SummaryRow],
    *,
    command: str,
    results: Sequence[TrialResult] = (),
    pool: dict[str, str] | None = None,
    analyses: Sequence[str] = (),
) -> str:
    text = (
        f"# Campaign: {name}\n\nRegenerate with `{command}`. Speed and time are over "
        f"successful trials, mean ± 95 % Student-t half-width.\n\n{markdown_table(rows)}\n"
    )
    paired = paired_rows(results, rows, pool)
    if paired:
        text += (
            "\n## Paired with the first configuration\n\nEach run is set against the "
            "first configuration's run on the same course and seed. Gained: succeeded "
            "here and failed there; lost: the other way. p: exact two-sided McNemar test "
            "on those runs, the chance of a split at least this uneven were both "
            "configurations equally good.\n\n" + paired_table(paired) + "\n"
        )
    beside = paper_comparison(name, rows, results) if results else ""
    if beside:
        text += (
            "\n## Beside the paper\n\nThe paper's numbers are from the real LittleDog; "
            "ours from this simulation under the `hw` profile (the courses are named "
            "above: family A boards are for development and training, B for "
            "evaluation).\n\n" + beside + "\n"
        )
    for name in analyses:
        text += analysis_section(name, results, pool or {})
    return text


def analysis_section(name: str, results: Sequence[TrialResult], pool: dict[str, str]) -> str:
    """A named per-trial analysis over the trials that carry it (a trial run before the spec
    named the analysis does not)."""
    from roughdog.experiments.analyses import get_analysis

    analysis = get_analysis(name)
    rows = [(r, r.analyses[name]) for r in results if name in r.analyses]
    note = "" if len(rows) == len(results) else f" ({len(rows)} of {len(results)} trials)"
    return f"\n## {analysis.title}{note}\n\n" + "\n".join(analysis.report(rows, pool)) + "\n"


def _height_of(results: Sequence[TrialResult], terrain: str) -> float:
    """A row's obstacle height (cm): its trials', or its label's for a pooled row."""
    for r in results:
        if r.terrain == terrain:
            return r.max_height_cm
    match = re.search(r"-([0-9.]+)cm$", terrain)
    if match is None:
        raise ValueError(f"no trial and no height in the row label {terrain!r}")
    return float(match.group(1))


def _table2_line(row: SummaryRow, h: float, paper) -> str | None:
    ref = paper.TABLE2_SUCCESS.get((h, row.config))
    return (
        f"| {h:g} | {row.config} | {row.success_pct:.0f} | {'-' if ref is None else f'{ref:.0f}'} |"
    )


def _table4_line(row: SummaryRow, h: float, paper) -> str | None:
    ref = paper.TABLE4.get((h, row.config))
    if ref is None:
        return None
    return (
        f"| {h:g} | {row.config} | {row.success_pct:.0f} / {ref['success']:.0f} | "
        f"{_pm(row.speed_cm_s)} / {ref['speed']:.2f} ± {ref['speed_ci']:.2f} | "
        f"{_num(row.tracking_cm)} / {ref['track']:.2f} | "
        f"{_num(row.recoveries)} / {ref['rec']:.2f} |"
    )


def _table6_line(row: SummaryRow, h: float, paper) -> str | None:
    ref = paper.TABLE6_TIME_S.get((h, row.config), "n/a")
    ref_txt = "fell" if ref is None else (ref if ref == "n/a" else f"{ref:.2f}")
    ours = _pm(row.time_s) if row.success_pct > 0 else "fell"
    return f"| {row.terrain} | {row.config} | {row.success_pct:.0f} | {ours} | {ref_txt} |"


def _table8_line(row: SummaryRow, h: float, paper) -> str | None:
    terrain_class = row.terrain.split("-")[0]
    ref = paper.TABLE8_SPEED_CM_S.get(terrain_class)
    ref_txt = (
        "-" if ref is None else (f"{ref:.1f} ({paper.TABLE8_SUCCESSES_OF_3[terrain_class]} of 3)")
    )
    return (
        f"| {terrain_class} | {h:g} | {row.config} | {row.success_pct:.0f} | "
        f"{_pm(row.speed_cm_s)} | {_num(row.trot_pct, 0) if row.trot_pct is not None else '-'} "
        f"| {ref_txt} |"
    )


# campaign name -> (header lines, one line per summary row or None to leave the row out)
_PAPER_TABLES = {
    "table2": (
        ["| max height cm | config | success % (ours) | success % (paper) |", "|---|---|---|---|"],
        _table2_line,
    ),
    "table4": (
        [
            "| max height cm | planner | success % ours / paper | speed cm/s ours / paper "
            "| track cm ours / paper | recoveries ours / paper |",
            "|---|---|---|---|---|---|",
        ],
        _table4_line,
    ),
    "table6": (
        [
            "| board | weights | success % (ours) | crossing time s (ours) "
            "| crossing time s (paper) |",
            "|---|---|---|---|---|",
        ],
        _table6_line,
    ),
    "table8_trot": (
        [
            "| class | max height cm | gait | success % (ours) | speed cm/s (ours) | trot % "
            "| speed cm/s (paper, Phase III) |",
            "|---|---|---|---|---|---|---|",
        ],
        _table8_line,
    ),
}


def paper_comparison(name: str, rows: Sequence[SummaryRow], results: Sequence[TrialResult]) -> str:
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
