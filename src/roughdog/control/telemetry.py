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


@dataclasses.dataclass(frozen=True)
class CycleRecord:
    """One control cycle of a behaviour, as a trial keeps it when asked (`record_cycles`)."""

    phase: str  # what the cycle was spent on (the walk's `Phase` values)
    plan_clock_s: float  # the plan's clock after the cycle
    moving_leg: int | None  # the leg in swing, if any (0..3, FL FR BL BR)
    recoveries: int  # so far


def points(rows) -> np.ndarray:
    """A list of 3-vectors as an (N, 3) array, (0, 3) when empty."""
    return np.array(rows, dtype=float).reshape(-1, 3)


__all__ = ["CycleRecord", "Telemetry", "points"]
