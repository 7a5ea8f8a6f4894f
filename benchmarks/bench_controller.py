"""Cost of one 100 Hz controller call and of one state estimate (median microseconds).

Run: `python benchmarks/bench_controller.py`.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")
sys.path.insert(0, os.path.dirname(__file__))

from _timing import median_time_s, row  # noqa: E402

from roughdog.control.stand import StandController  # noqa: E402
from roughdog.sim.simulator import Simulator  # noqa: E402
from roughdog.terrain import make_course  # noqa: E402


def main() -> None:
    course = make_course("rocks", height_m=0.108, seed=0)
    sim = Simulator(course, profile="hw")
    est = sim.estimate()
    ctrl = StandController()
    ctrl.reset(est)
    for _ in range(60):  # into the first COG shift
        ctrl(est)
    t_ctrl = median_time_s(lambda: ctrl(est), repeats=21, number=100)
    t_est = median_time_s(sim.estimate, repeats=21, number=100)
    row("stand controller call (median)", 1e6 * t_ctrl, "us")
    row("state estimate, hw profile (median)", 1e6 * t_est, "us")


if __name__ == "__main__":
    main()
