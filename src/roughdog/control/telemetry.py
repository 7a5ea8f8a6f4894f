"""What a behaviour reports of its run: the one record trials, plots and analyses read, so
that none of them reaches into a controller."""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass(frozen=True, eq=False)
class Telemetry:
    """A behaviour's account of a run so far (a snapshot; arrays are copies)."""

    recoveries: int = 0  # stability-recovery triggers
    steps: int = 0  # footsteps taken
    foot_tracking_error_m: float | None = None  # mean distance of a moving foot from its plan
    footholds_planned_W: np.ndarray = dataclasses.field(
        default_factory=lambda: np.zeros((0, 3))
    )  # (N, 3) every foothold planned, in order
    footholds_executed_W: np.ndarray = dataclasses.field(
        default_factory=lambda: np.zeros((0, 3))
    )  # (M, 3) where the feet came down
    route_xy: np.ndarray | None = None  # (K, 2) waypoints of the route last followed
    route_replans: int = 0  # descents of the value function after drifting off the route
    time_by_phase_s: dict[str, float] = dataclasses.field(default_factory=dict)  # control
    # time spent in each phase (they add up to the run's time)
    stopped_for: str = ""  # why the behaviour stopped short of the goal, e.g. a gap that
    # needs a maneuver (empty: it did not)
    gaits: tuple[tuple[float, str], ...] = ()  # (start time s, gait) of each gait in turn,
    # when a gait selector ran (empty: one behaviour throughout)

    def gait_at(self, t_s: np.ndarray) -> np.ndarray:
        """The gait under way at each time (s) of `t_s` ("" where no selector ran)."""
        t_s = np.asarray(t_s, dtype=float)
        if not self.gaits:
            return np.full(t_s.shape, "", dtype=object)
        starts = np.array([t for t, _ in self.gaits])
        names = np.array([g for _, g in self.gaits], dtype=object)
        return names[np.clip(np.searchsorted(starts, t_s, side="right") - 1, 0, None)]


@dataclasses.dataclass(frozen=True)
class CycleRecord:
    """One control cycle of a behaviour, as a trial keeps it when asked (`record_cycles`)."""

    phase: str  # what the cycle was spent on (the walk's `Phase` values)
    plan_clock_s: float  # the plan's clock after the cycle
    moving_leg: int | None  # the leg in swing, if any (0..3, FL FR BL BR)
    recoveries: int  # so far
    gait: str = ""  # the gait under way, when a gait selector runs


def account(state, planner, *, recoveries: int) -> Telemetry:
    """A gait's account from its run state (steps, tracking sums, footholds, touchdowns,
    phase times, why it stopped) and its planner (route, replans)."""
    return Telemetry(
        recoveries=recoveries,
        steps=state.steps,
        foot_tracking_error_m=state.err_sum / state.err_n if state.err_n else None,
        footholds_planned_W=points(state.footholds_W),
        footholds_executed_W=points(state.touchdowns_W),
        route_xy=planner.route.waypoints_xy.copy(),
        route_replans=planner.route_replans,
        time_by_phase_s=dict(state.time_s),
        stopped_for=state.stopped_for,
    )


def merged(parts: list[Telemetry], *, gaits: tuple[tuple[float, str], ...]) -> Telemetry:
    """One account of a run made of several behaviours in turn (`parts`, in order): counts
    and times summed, footholds concatenated, the tracking error weighted by steps, the route
    and the reason for stopping those of the last; where the last stopped, the reason the one
    before it gave up too, if it did (a maneuver that found no script, handing back to a walk
    that stops again)."""
    last = parts[-1]
    stopped_for = last.stopped_for
    if stopped_for and len(parts) > 1 and parts[-2].stopped_for not in ("", stopped_for):
        stopped_for = f"{stopped_for}; {parts[-2].stopped_for}"
    errors = [(p.foot_tracking_error_m, max(p.steps, 1)) for p in parts]
    errors = [(e, w) for e, w in errors if e is not None]
    phases: dict[str, float] = {}
    for p in parts:
        for name, t in p.time_by_phase_s.items():
            phases[name] = phases.get(name, 0.0) + t
    return Telemetry(
        recoveries=sum(p.recoveries for p in parts),
        steps=sum(p.steps for p in parts),
        foot_tracking_error_m=(
            sum(e * w for e, w in errors) / sum(w for _, w in errors) if errors else None
        ),
        footholds_planned_W=np.vstack([p.footholds_planned_W for p in parts]),
        footholds_executed_W=np.vstack([p.footholds_executed_W for p in parts]),
        route_xy=last.route_xy,
        route_replans=sum(p.route_replans for p in parts),
        time_by_phase_s=phases,
        stopped_for=stopped_for,
        gaits=gaits,
    )


def points(rows) -> np.ndarray:
    """A list of 3-vectors as an (N, 3) array, (0, 3) when empty."""
    return np.array(rows, dtype=float).reshape(-1, 3)


__all__ = ["CycleRecord", "Telemetry", "account", "merged", "points"]
