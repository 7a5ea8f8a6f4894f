"""Route planner speed (medians): the values of 10^6 grid states, the body cost map of a
course, and a replan (a new greedy descent on stored values) from points along the course.

Run: `python benchmarks/bench_route.py`.
"""

from __future__ import annotations

import os
import sys

sys.path.insert(0, os.path.dirname(__file__))

import numpy as np  # noqa: E402
from _timing import median_time_s, row  # noqa: E402

from roughdog.planning.route_costs import route_features  # noqa: E402
from roughdog.planning.route_planner import RoutePlanner  # noqa: E402
from roughdog.planning.value_function import solve_values  # noqa: E402
from roughdog.terrain import make_course  # noqa: E402


def main() -> None:
    rng = np.random.default_rng(0)
    side = 1000
    cost = rng.uniform(0.5, 3.0, (side, side))
    cost[rng.random(cost.shape) < 0.05] = np.inf  # scattered cells never to enter
    goal = np.zeros(cost.shape, dtype=bool)
    goal[:, -1] = True
    solve_values(cost, goal)  # warm the neighbour index of this shape
    t = median_time_s(lambda: solve_values(cost, goal), repeats=5)
    row(
        f"values of {side * side:,} states, 8-connected (median)",
        1e3 * t,
        "ms",
        "target <= 300 ms (paper: 5 s)",
    )

    course = make_course("rocks", height_m=0.117, seed=0)
    ny, nx = course.heights.shape
    t = median_time_s(lambda: route_features(course), repeats=5)
    row(f"body cost map features, {nx}x{ny} course (median)", 1e3 * t, "ms")
    planner = RoutePlanner(course)
    row(f"values of the course's {ny * nx:,} states", 1e3 * planner.solve_time_s, "ms")
    starts = [np.array([x, y]) for x in np.linspace(0.3, 1.6, 14) for y in (-0.05, 0.0, 0.05)]
    times = [median_time_s(lambda p=p: planner.route_from(p), repeats=5) for p in starts]
    row(
        "replan: descent + smoothing from a body position (median)",
        1e3 * float(np.median(times)),
        "ms",
        "target <= 1 ms",
    )


if __name__ == "__main__":
    main()
