"""Realtime factor of the LittleDog simulation on a 10.8 cm rocks course (one core).

Prints medians: physics alone (500 Hz PD, set-points held), the full 100 Hz loop with state
estimation, and the `stand` behaviour end to end. Run: `python benchmarks/bench_physics.py`.
"""

from __future__ import annotations

import os
import sys

os.environ.setdefault("MUJOCO_GL", "egl")
sys.path.insert(0, os.path.dirname(__file__))

from _timing import median_time_s, row  # noqa: E402

from roughdog.conventions import CONTROL_DT_S, PHYSICS_STEPS_PER_CONTROL  # noqa: E402
from roughdog.experiments.trial import TrialConfig, run_trial  # noqa: E402
from roughdog.robot.params import LITTLEDOG  # noqa: E402
from roughdog.robot.state import JointCommand  # noqa: E402
from roughdog.sim.simulator import Simulator  # noqa: E402
from roughdog.terrain import make_course  # noqa: E402

SIM_S = 2.0


def physics_only_rtf() -> float:
    """Median realtime factor of the physics alone (500 Hz PD, set-points held), standing on
    the 10.8 cm rocks course."""
    ideal = Simulator(make_course("rocks", height_m=0.108, seed=0))
    n_cycles = int(SIM_S / CONTROL_DT_S)

    def physics_only():
        ideal.reset()
        for _ in range(n_cycles):
            ideal.physics.step(PHYSICS_STEPS_PER_CONTROL)

    return SIM_S / median_time_s(physics_only, repeats=7)


def main() -> None:
    course = make_course("rocks", height_m=0.108, seed=0)
    print(f"course {course.name}: {course.nx} x {course.ny} heightfield cells")
    home = JointCommand(LITTLEDOG.q_home_all)
    n_cycles = int(SIM_S / CONTROL_DT_S)
    hw = Simulator(course, profile="hw")

    def full_loop():
        hw.reset()
        for _ in range(n_cycles):
            hw.cycle(home)

    row("physics only, realtime factor (median)", physics_only_rtf(), "x")
    row(
        "100 Hz loop + hw estimate, realtime factor (median)",
        SIM_S / median_time_s(full_loop, repeats=7),
        "x",
    )
    rtfs = [
        run_trial(course, seed=s, config=TrialConfig("stand", "stand", "hw"))[0].realtime_factor
        for s in range(3)
    ]
    rtfs.sort()
    row("stand behaviour end to end, realtime factor (median)", rtfs[1], "x")


if __name__ == "__main__":
    main()
