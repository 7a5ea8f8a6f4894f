"""The gap cross alone on the floor between scaled steps' middle and tallest blocks (a trench:
`planning.obstacles`), the robot started with its front feet 4 cm short of it (`hw`): whether
it ends with four feet level on the tallest block.

Run: python experiments/trench_cross.py [--family B] [--boards 10] [--height-cm 10.8]
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from roughdog.control.maneuvers.gap_cross import GapCross, GapCrossConfig
from roughdog.planning.obstacles import find_obstacle
from roughdog.sim.simulator import Simulator
from roughdog.terrain.generators import make_course

FEET_CLEAR_M = 0.04  # the front feet this far short of the trench
HOME_X_M = 0.0667  # the home stance's front feet ahead of the body


def before_trench(height_m: float, seed: int, family: str):
    """The board started before its trench, and the trench."""
    board = make_course("scaled_steps", height_m=height_m, seed=seed, family=family)
    xy = board.start[:2]
    while (ob := find_obstacle(board, xy, look_m=5.0)) is not None and ob.kind != "gap":
        xy = ob.point(float(np.max(ob.far_s_m)) + 0.02, 0.0)
    if ob is None:
        return None, None
    x, y = ob.point(float(np.min(ob.near_s_m)) - FEET_CLEAR_M - HOME_X_M, 0.0)
    return dataclasses.replace(board, start=np.array([x, y, board.start[2]])), ob


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--family", default="B", choices=("A", "B"))
    ap.add_argument("--boards", type=int, default=10)
    ap.add_argument("--height-cm", type=float, default=10.8)
    args = ap.parse_args()
    crossed = 0
    for seed in range(args.boards):
        course, ob = before_trench(args.height_cm / 100.0, seed, args.family)
        if course is None:
            print(f"{args.family}{seed}: no trench")
            continue
        cross = GapCross(GapCrossConfig(), course)
        r = Simulator(course, profile="hw", seed=0).run(cross, time_limit_s=90, stop_at_goal=False)
        z = r.p_W_feet[-1][:, 2]
        on_top = np.allclose(z, z.mean(), atol=0.005) and z.mean() > ob.far_z_m
        ok = r.outcome.name == "DONE" and not cross.state.stopped_for and on_top
        crossed += ok
        why = cross.state.stopped_for or r.fall_reason
        print(
            f"{args.family}{seed}: {ob.describe()}: {r.outcome.name.lower()} in "
            f"{r.time_s:.1f} s{', ' + why if why else ''}{'' if ok else ' (not on top)'}"
        )
    print(f"crossed {crossed} of {args.boards}")


if __name__ == "__main__":
    main()
