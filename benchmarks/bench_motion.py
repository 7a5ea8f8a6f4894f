"""Solve times of the motion QPs (median ms) over random realistic problems on a rocks course.

Targets: foot QP <= 1 ms, COG QP <= 1.5 ms, a horizon-1 replan of both <= 5 ms. "plan" is the
whole call (initial plan, terrain look-ups, matrices, OSQP, result); "osqp" is OSQP's own run
time (update + solve + polish) inside it. Run: `python benchmarks/bench_motion.py [n]`.
"""

from __future__ import annotations

import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))

from _timing import row  # noqa: E402

from roughdog.conventions import Leg  # noqa: E402
from roughdog.planning.motion import CogProblem, plan_cog, plan_swing  # noqa: E402
from roughdog.planning.motion.foot import SwingConfig  # noqa: E402
from roughdog.planning.motion.qp import StructuredQp  # noqa: E402
from roughdog.planning.stance import home_feet_W  # noqa: E402
from roughdog.terrain import make_course  # noqa: E402

R = SwingConfig().foot_radius_m
PAIRS = ((Leg.BR, Leg.FR), (Leg.BL, Leg.FL))


def _on_ground(course, xy):
    xy = np.atleast_2d(xy)
    return np.column_stack([xy, course.height(xy[:, 0], xy[:, 1]) + R])


def _random_case(course, rng):
    """Footholds around a board position, a walk pair, its targets and the COG state."""
    yaw = rng.uniform(-0.3, 0.3)
    centre = np.array([rng.uniform(0.6, 1.5), rng.uniform(-0.2, 0.2)])
    feet_xy = home_feet_W(centre, 0.0, yaw)[:, :2] + rng.uniform(-0.015, 0.015, (4, 2))
    feet = _on_ground(course, feet_xy)
    legs = PAIRS[rng.integers(2)]
    fwd = np.array([np.cos(yaw), np.sin(yaw)])
    step = rng.uniform(0.04, 0.10)
    targets = _on_ground(
        course, feet[list(legs), :2] + step * fwd + rng.uniform(-0.01, 0.01, (2, 2))
    )
    cog = feet[:, :2].mean(axis=0) + rng.uniform(-0.015, 0.015, 2)
    return feet, legs, targets, cog, rng.uniform(-0.03, 0.03, 2), yaw


class _OsqpClock:
    """Sums OSQP's own run time over the StructuredQp solves inside a block."""

    def __enter__(self):
        self.total, self._orig = 0.0, StructuredQp.solve
        clock = self

        def solve(qp, *a, **kw):
            res = clock._orig(qp, *a, **kw)
            clock.total += res.osqp_time_s
            return res

        StructuredQp.solve = solve
        return self

    def __exit__(self, *exc):
        StructuredQp.solve = self._orig


def main(n: int = 400) -> None:
    course = make_course("rocks", height_m=0.08, seed=0)
    rng = np.random.default_rng(0)
    cases = [_random_case(course, rng) for _ in range(n)]
    foot_t, foot_osqp, cog_t, cog_osqp, both_t = [], [], [], [], []
    foot_ok = cog_ok = cog_two = 0
    for k, (feet, legs, targets, cog, v, yaw) in enumerate(cases):
        t0 = time.perf_counter()
        with _OsqpClock() as clock:
            swing = plan_swing(feet[int(legs[0])], targets[0], course)
        t1 = time.perf_counter()
        spline = swing.spline if swing.status.usable else None
        pb = CogProblem(
            feet, legs, targets, cog, v, yaw, swing_s=(swing.duration_s, 0.4), swings=(spline, None)
        )
        with _OsqpClock() as cclock:
            plan = plan_cog(pb)
        t2 = time.perf_counter()
        if k < 20:  # warm-up: caches, first OSQP setups
            continue
        foot_t.append(t1 - t0)
        foot_osqp.append(clock.total)
        cog_t.append(t2 - t1)
        cog_osqp.append(cclock.total)
        both_t.append(t2 - t0)
        foot_ok += swing.status.usable
        cog_ok += plan.status.usable
        cog_two += plan.status.usable and plan.n_moves == 2
    m = len(foot_t)
    med = lambda xs: 1e3 * statistics.median(xs)  # noqa: E731
    p95 = lambda xs: 1e3 * float(np.percentile(xs, 95))  # noqa: E731
    row("foot QP plan (median)", med(foot_t), "ms", f"p95 {p95(foot_t):.3f} ms, target <= 1")
    row("foot QP, OSQP run time (median)", med(foot_osqp), "ms")
    row("foot QP solved", foot_ok / m, "frac")
    row("COG QP plan (median)", med(cog_t), "ms", f"p95 {p95(cog_t):.3f} ms, target <= 1.5")
    row("COG QP, OSQP run time (median)", med(cog_osqp), "ms")
    row("COG QP solved", cog_ok / m, "frac", f"two-move plans {cog_two / m:.3f}")
    row(
        "horizon-1 replan, foot + COG (median)",
        med(both_t),
        "ms",
        f"p95 {p95(both_t):.3f} ms, target <= 5",
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 400)
