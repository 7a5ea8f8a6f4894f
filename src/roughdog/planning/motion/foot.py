"""Foot swing trajectory by cubic spline optimisation (paper eqs. 17-29): solving the QP.

The problem, its initial trapezoid plan and the QP's matrices are built in `foot_problem`; here
OSQP solves it (the sparsity pattern set up once per waypoint count), and where the nominal
arch fails a higher one is tried.
"""

from __future__ import annotations

import dataclasses
import functools
import time

import numpy as np

from roughdog.planning.motion.foot_problem import (
    SwingConfig,
    SwingProblem,
    _check_and_mid_times,
    _per_segment,
    swing_matrices,
    swing_problem,
)
from roughdog.planning.motion.ground import terrain_max_near
from roughdog.planning.motion.qp import PlanStatus, QpSettings, StructuredQp
from roughdog.planning.splines import CubicSpline
from roughdog.terrain.heightmap import HeightMap


@dataclasses.dataclass(frozen=True, eq=False)
class SwingPlan:
    status: PlanStatus
    spline: CubicSpline | None  # foot centre in W, t in [0, duration_s]
    duration_s: float
    solve_time_s: float  # wall time of the whole plan (build + OSQP)
    check_t: np.ndarray  # (N,) check times
    check_z_min: np.ndarray  # (N,) required foot-centre z at them
    problem: SwingProblem | None = None


@functools.lru_cache(maxsize=64)
def _structure(K: int, per: int, cone_sides: int, qp: QpSettings) -> StructuredQp:
    """The OSQP instance for K waypoints: its pattern from a generic (random) problem."""
    rng = np.random.default_rng(K)
    config = SwingConfig(
        check_spacing_m=0.02 / per, top_spacing_m=0.02, cone_sides=cone_sides, qp=qp
    )
    knots = np.cumsum(np.r_[0.0, rng.uniform(0.02, 0.1, K - 1)])
    t_chk, t_mid = _check_and_mid_times(knots, per)
    n, e = len(t_chk), rng.normal(size=2)
    pr = SwingProblem(
        knots,
        rng.normal(size=3),
        rng.normal(size=3),
        e / np.linalg.norm(e),
        np.zeros((K, 3)),
        t_chk,
        rng.normal(size=(n, 2)),
        np.zeros(n),
        1.0,
        t_mid,
        config,
    )
    P, _, A, _, _ = swing_matrices(pr)
    return StructuredQp(P != 0, A != 0, qp)


def plan_swing(
    p_start_W: np.ndarray,
    p_target_W: np.ndarray,
    course: HeightMap,
    *,
    config: SwingConfig = SwingConfig(),
    duration_s: float | None = None,
) -> SwingPlan:
    """Optimise one foot swing; an infeasible problem is a status, never an exception."""
    t0 = time.perf_counter()
    pr = swing_problem(p_start_W, p_target_W, course, config, duration_s)
    K = pr.n_waypoints
    spline = None
    if pr.z_check_min.max() > pr.z_cap:  # the clearance rows' own bounds cross
        return SwingPlan(
            PlanStatus.INFEASIBLE,
            None,
            float(pr.knots[-1]),
            time.perf_counter() - t0,
            pr.t_check,
            pr.z_check_min,
            pr,
        )
    P, q, A, lo, hi = swing_matrices(pr)
    qp = _structure(K, _per_segment(config), config.cone_sides, config.qp)
    res = qp.solve(P, q, A, lo, hi)
    if res.x is not None:
        x = res.x[: 3 * K].reshape(3, K).T + pr.p_start_W
        v = res.x[3 * K :].reshape(3, K).T
        spline = CubicSpline(pr.knots, x, v)
    return SwingPlan(
        res.status,
        spline,
        float(pr.knots[-1]),
        time.perf_counter() - t0,
        pr.t_check,
        pr.z_check_min,
        pr,
    )


def plan_swing_with_fallback(
    p_start_W: np.ndarray,
    p_target_W: np.ndarray,
    course: HeightMap,
    *,
    config: SwingConfig = SwingConfig(),
    duration_s: float | None = None,
) -> SwingPlan:
    """The nominal plan; if it fails, a higher arch (more lift, higher cap); else the failure."""
    plan = plan_swing(p_start_W, p_target_W, course, config=config, duration_s=duration_s)
    if plan.status.usable:
        return plan
    high = dataclasses.replace(
        config,
        lift_m=config.lift_m + config.fallback_lift_m,
        max_excess_m=config.max_excess_m + config.fallback_lift_m,
    )
    second = plan_swing(p_start_W, p_target_W, course, config=high, duration_s=duration_s)
    return second if second.status.usable else plan


__all__ = [
    "SwingConfig",
    "SwingPlan",
    "SwingProblem",
    "plan_swing",
    "plan_swing_with_fallback",
    "swing_matrices",
    "swing_problem",
    "terrain_max_near",
]
