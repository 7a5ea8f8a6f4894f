"""The paper's "previous method" (Table 4 baseline): box steps and a linear COG shift.

Foot: lift vertically to the highest terrain along the straight start->target path plus the
foot radius and `clearance_m`, move across horizontally, lower vertically. Body: move in a
straight line into the (double) support region, to its centroid, during the shift phase, then
hold still through the swings. Both are `CubicSpline`s through the corners with zero velocity
at every corner (each segment eases in and out), returned as the same `SwingPlan` / `CogPlan`
as the spline optimisation, so a walking controller can switch planners by name.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from roughdog.planning.motion.cog import CogPlan
from roughdog.planning.motion.cog_data import CogConfig, CogProblem, cog_data
from roughdog.planning.motion.foot import SwingPlan, terrain_max_near
from roughdog.planning.motion.qp import PlanStatus
from roughdog.planning.splines import CubicSpline
from roughdog.robot.params import LITTLEDOG
from roughdog.terrain.heightmap import HeightMap


@dataclasses.dataclass(frozen=True)
class BoxConfig:
    clearance_m: float = 0.02  # sphere bottom above the highest terrain along the path
    foot_radius_m: float = LITTLEDOG.foot_radius_m
    sample_spacing_m: float = 0.01
    speed_m_s: float = 0.3  # mean speed of each corner-to-corner segment
    min_segment_s: float = 0.05
    cog: CogConfig = CogConfig()


def box_corners(
    p_start_W: np.ndarray,
    p_target_W: np.ndarray,
    course: HeightMap,
    config: BoxConfig = BoxConfig(),
) -> np.ndarray:
    """The four corners (4, 3): start, above start, above target, target."""
    S, G = np.asarray(p_start_W, dtype=float), np.asarray(p_target_W, dtype=float)
    n = max(2, math.ceil(np.hypot(*(G[:2] - S[:2])) / config.sample_spacing_m) + 1)
    xy = S[:2] + np.linspace(0.0, 1.0, n)[:, None] * (G[:2] - S[:2])
    high = terrain_max_near(course, xy, config.foot_radius_m).max()
    z_top = max(high + config.foot_radius_m + config.clearance_m, S[2], G[2])
    return np.array([S, np.r_[S[:2], z_top], np.r_[G[:2], z_top], G])


def plan_box_swing(
    p_start_W: np.ndarray,
    p_target_W: np.ndarray,
    course: HeightMap,
    *,
    config: BoxConfig = BoxConfig(),
    duration_s: float | None = None,
) -> SwingPlan:
    """Box step; segment times from their lengths at `speed_m_s` (scaled to `duration_s`)."""
    t0 = time.perf_counter()
    x = box_corners(p_start_W, p_target_W, course, config)
    seg = np.maximum(
        np.linalg.norm(np.diff(x, axis=0), axis=1) / config.speed_m_s, config.min_segment_s
    )
    if duration_s is not None:
        seg *= duration_s / seg.sum()
    knots = np.r_[0.0, np.cumsum(seg)]
    spline = CubicSpline(knots, x, np.zeros_like(x))
    return SwingPlan(
        PlanStatus.SOLVED,
        spline,
        float(knots[-1]),
        time.perf_counter() - t0,
        np.zeros(0),
        np.zeros(0),
    )


def plan_box_cog(problem: CogProblem, *, config: BoxConfig = BoxConfig()) -> CogPlan:
    """Straight line to the centroid of the inset support region, then hold; INFEASIBLE
    when the region is empty (the single-step region is tried before giving up)."""
    t0 = time.perf_counter()
    cfg = dataclasses.replace(config.cog, entry_toward_centre=1.0)
    d = cog_data(problem, cfg)
    if d is None and len(problem.legs) > 1:
        problem = problem.single_step()
        d = cog_data(problem, cfg)
    if d is None:
        return CogPlan(
            PlanStatus.INFEASIBLE,
            None,
            np.zeros(0),
            len(problem.legs),
            time.perf_counter() - t0,
            None,
            None,
        )
    knots = d.knots[[0, 2, -1]]
    x = np.array([d.body0_xy, d.entry_xy, d.entry_xy])
    spline = CubicSpline(knots, x, np.zeros_like(x))
    return CogPlan(
        PlanStatus.SOLVED, spline, d.knots, len(problem.legs), time.perf_counter() - t0, None, d
    )


__all__ = ["BoxConfig", "box_corners", "plan_box_cog", "plan_box_swing"]
