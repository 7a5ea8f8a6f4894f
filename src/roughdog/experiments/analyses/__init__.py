"""Per-trial analyses a campaign spec can name (`analyses = ["falls", "slides"]`): each reads
a finished trial (its rollout, telemetry and course), keeps a small JSON summary in the
trial's line, and writes a section of the campaign's report from those summaries. They read
telemetry and the simulator's logs, never a controller."""

from __future__ import annotations

from typing import Any, NamedTuple, Protocol

from roughdog import RoughdogError, show_value


class TrialView(Protocol):
    """What an analysis sees of a finished trial."""

    result: Any  # TrialResult
    rollout: Any  # sim.simulator.Rollout
    telemetry: Any  # control.telemetry.Telemetry


class Analysis(NamedTuple):
    title: str
    per_trial: Any  # (course HeightMap, TrialView) -> JSON-able summary
    report: Any  # (list of (TrialResult, summary), pool: label -> row) -> markdown lines


def _registry() -> dict[str, Analysis]:
    from roughdog.experiments.analyses import falls, slides, time_budget

    return {"falls": falls.ANALYSIS, "slides": slides.ANALYSIS, "time_budget": time_budget.ANALYSIS}


def get_analysis(name: str) -> Analysis:
    known = _registry()
    if not isinstance(name, str) or name not in known:
        raise RoughdogError(f"unknown analysis {show_value(name)}; known: {', '.join(known)}")
    return known[name]


def analysis_names() -> tuple[str, ...]:
    return tuple(_registry())


__all__ = ["Analysis", "TrialView", "analysis_names", "get_analysis"]
