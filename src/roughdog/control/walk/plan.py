"""An executable plan of one or two steps: swing trajectories, body trajectory, timing.

Times are relative to the plan's start. The plan holds a shift phase (all four feet down,
the COG moves into the support triangle), then each swing in turn.
"""

from __future__ import annotations

import dataclasses
from typing import Protocol

import numpy as np

from roughdog.control.support import min_jerk
from roughdog.robot.transforms import exp_so3, log_so3


class Trajectory(Protocol):
    """Anything with positions over [0, duration]: the spline planners' output."""

    @property
    def duration(self) -> float: ...

    def position(self, t: float | np.ndarray) -> np.ndarray: ...

    def velocity(self, t: float | np.ndarray) -> np.ndarray: ...


class BodyTrajectory(Protocol):
    """The desired body pose over a plan (the COG planner's output)."""

    def pose(self, t: float) -> tuple[np.ndarray, np.ndarray]: ...

    def velocity_xy(self, t: float) -> np.ndarray: ...


@dataclasses.dataclass(frozen=True, eq=False)
class StepPlan:
    legs: tuple[int, ...]  # the moving legs, in order
    feet_start_W: np.ndarray  # (4, 3) footholds when the plan starts
    targets_W: np.ndarray  # (n, 3) planned footholds of the moving legs
    swing_start_s: tuple[float, ...]  # when each swing starts
    swings: tuple[Trajectory, ...]  # each over [0, its duration], world frame
    body: BodyTrajectory
    duration_s: float
    kind: str = "walk"  # "walk", "recovery", "repair" or "hold"

    def swing_at(self, t_s: float) -> tuple[int | None, float]:
        """(index of the swing under way or None, time into that swing)."""
        for k, (t0, sw) in enumerate(zip(self.swing_start_s, self.swings)):
            if t0 <= t_s < t0 + sw.duration:
                return k, t_s - t0
        return None, 0.0

    def lifting_at(self, t_s: float, dt_s: float) -> int | None:
        """The leg whose swing starts within one cycle of `dt_s` after `t_s`, if one does."""
        k, tau = self.swing_at(t_s + dt_s)
        return None if k is None or tau >= dt_s - 1e-9 else self.legs[k]

    def body_pose(self, t_s: float) -> tuple[np.ndarray, np.ndarray]:
        return self.body.pose(min(t_s, self.duration_s))

    @property
    def feet_end_W(self) -> np.ndarray:
        feet = self.feet_start_W.copy()
        for leg, p in zip(self.legs, self.targets_W):
            feet[leg] = p
        return feet


@dataclasses.dataclass(frozen=True, eq=False)
class CogBody:
    """A COG plan (`planning.motion.CogPlan`) as a body trajectory."""

    plan: object

    def pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        return self.plan.pose(t)

    def velocity_xy(self, t: float) -> np.ndarray:
        return np.asarray(self.plan.spline.velocity(t), dtype=float)


@dataclasses.dataclass(frozen=True, eq=False)
class ShiftedBody:
    """Moves the body origin from one position to another, and its orientation from `R_WB`
    to `R_to_WB` (held if None) about a fixed axis."""

    p_from: np.ndarray
    p_to: np.ndarray
    R_WB: np.ndarray
    duration: float
    R_to_WB: np.ndarray | None = None

    def pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        s = min_jerk(t / self.duration) if self.duration > 0 else 1.0
        p = self.p_from + s * (self.p_to - self.p_from)
        if self.R_to_WB is None:
            return p, self.R_WB
        return p, self.R_WB @ exp_so3(s * log_so3(self.R_WB.T @ self.R_to_WB))

    def velocity_xy(self, t: float) -> np.ndarray:
        return MinJerkLine(self.p_from, self.p_to, self.duration).velocity(t)[:2]


@dataclasses.dataclass(frozen=True)
class MinJerkLine:
    """A point-to-point move with zero velocity and acceleration at both ends."""

    p_from: np.ndarray
    p_to: np.ndarray
    duration: float

    def position(self, t: float) -> np.ndarray:
        s = min_jerk(float(t) / self.duration) if self.duration > 0 else 1.0
        return self.p_from + s * (self.p_to - self.p_from)

    def velocity(self, t: float) -> np.ndarray:
        if self.duration <= 0 or not 0.0 < t < self.duration:
            return np.zeros_like(self.p_from)
        s = float(t) / self.duration
        ds = 30.0 * s * s * (1.0 - s) ** 2 / self.duration
        return ds * (self.p_to - self.p_from)
