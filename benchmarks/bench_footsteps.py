"""Footstep planning speed (medians): feature maps of a 440 x 160 course, and one plan at
horizon 1 (the synchronous replan after a failure) and horizon 3, branching 3 (background).

Run: `python benchmarks/bench_footsteps.py`.
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.dirname(__file__))

from _timing import median_time_s, row  # noqa: E402

from roughdog.conventions import WALK_CYCLE, Leg  # noqa: E402
from roughdog.planning.footsteps import FootstepPlanner  # noqa: E402
from roughdog.planning.route import Route  # noqa: E402
from roughdog.planning.stance import home_feet_W  # noqa: E402
from roughdog.terrain import make_course  # noqa: E402
from roughdog.terrain.features import compute_feature_maps  # noqa: E402


def main() -> None:
    course = make_course("rocks", height_m=0.108, seed=0)
    ny, nx = course.heights.shape
    t_maps = median_time_s(
        lambda: compute_feature_maps(course.heights, course.resolution, course.origin), repeats=15
    )
    row(f"feature maps, {nx}x{ny} rocks course (median)", 1e3 * t_maps, "ms")
    planner = FootstepPlanner(course, Route.straight(course))
    feet = home_feet_W(course.start[:2], 0.0, 0.0)
    feet[:, 2] = course.height(feet[:, 0], feet[:, 1]) + planner.params.foot_radius_m
    stances = []  # a kinematic walk onto the board: plans from realistic stances
    for k in range(60):
        stances.append((feet.copy(), WALK_CYCLE[k % 4]))
        res = planner.plan(feet, WALK_CYCLE[k % 4], horizon=1)
        if res.ok:
            feet[int(res.leg)] = res.p_W_target
    on_board = stances[20:]
    n = len(planner.evaluate(*on_board[0]).p_W)
    for h, reps in ((1, 21), (3, 7)):
        t = median_time_s(
            lambda h=h: [planner.plan(f, leg, horizon=h) for f, leg in on_board], repeats=reps
        ) / len(on_board)
        row(f"plan, horizon {h}, branching 3, {n} candidates/box (median)", 1e3 * t, "ms")
    t = median_time_s(
        lambda: [planner.plan_trot_pair(f, (Leg.FL, Leg.BR)) for f, _ in on_board], repeats=21
    ) / len(on_board)
    row("trot pair plan, greedy one step (median)", 1e3 * t, "ms")


if __name__ == "__main__":
    main()
