"""Static-walk timing targets (medians): a whole replan after a failure (horizon-1 footstep
search, swing QPs, COG QP), the 100 Hz controller tick, and a full crossing's realtime factor
beside the physics-only one (`bench_physics.py`) and the crossing's own physics, from one run.

Run: `python benchmarks/bench_walk.py`. One core; other load on the machine inflates them.
"""

from __future__ import annotations

import os
import statistics
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")
sys.path.insert(0, os.path.dirname(__file__))

from _timing import row  # noqa: E402
from bench_physics import physics_only_rtf  # noqa: E402

from roughdog.control.walk.config import WalkConfig  # noqa: E402
from roughdog.control.walk.controller import WalkController  # noqa: E402
from roughdog.experiments.trial import TrialConfig, run_trial  # noqa: E402
from roughdog.sim.simulator import Simulator  # noqa: E402
from roughdog.terrain import make_course  # noqa: E402


def main() -> None:
    course = make_course("rocks", height_m=0.064, seed=0)
    sim = Simulator(course, profile="hw", seed=0)
    ctrl = WalkController(WalkConfig(), course)
    est = sim.estimate()
    ctrl.reset(est)
    ticks, replans, singles = [], [], []
    for n in range(3000):  # 30 s of walking: ticks, and a forced replan every 0.5 s
        t0 = time.perf_counter()
        cmd = ctrl(est)
        ticks.append(time.perf_counter() - t0)
        if n % 50 == 25:
            p_WB, R_WB = ctrl.state.plan.body_pose(ctrl.state.t_plan)
            legs = ctrl.state.next_legs()
            for moving, times in ((legs, replans), (legs[:1], singles)):
                t0 = time.perf_counter()
                ctrl.planner.plan(
                    ctrl.state.stance_W,
                    moving,
                    p_WB=p_WB,
                    R_WB=R_WB,
                    v_body_xy=est.v_WB[:2],
                    q=est.q,
                    horizon=1,
                    fresh=True,
                )
                times.append(time.perf_counter() - t0)
        est = sim.cycle(cmd)
        if sim.fall_reason() or sim.crossed_goal():
            break
    row(
        "controller tick, median",
        1e3 * statistics.median(ticks),
        "ms",
        f"(p95 {1e3 * sorted(ticks)[int(0.95 * len(ticks))]:.2f} ms, ticks that plan included)",
    )
    row(
        "replan after a failure, one step (footstep h=1, swing, COG)",
        1e3 * statistics.median(singles),
        "ms",
        "target <= 5",
    )
    row(
        "replan after a failure, a two-step pair, median",
        1e3 * statistics.median(replans),
        "ms",
        f"({len(replans)} replans)",
    )
    runs = sorted(
        (
            run_trial(course, seed=s, config=TrialConfig("walk", "walk", "hw")).rollout
            for s in range(3)
        ),
        key=lambda r: r.realtime_factor,
    )
    physics_only = physics_only_rtf()
    crossing = runs[1].realtime_factor
    row("physics only (bench_physics), realtime factor", physics_only, "x")
    row(
        "full crossing (rocks 6.4 cm, hw), realtime factor, median",
        crossing,
        "x",
        f"({100 * crossing / physics_only:.0f} % of physics only; target >= 40 %)",
    )
    row(
        "  its physics alone, realtime factor",
        runs[1].physics_realtime_factor,
        "x",
        f"(the physics' share of its wall time: {crossing / runs[1].physics_realtime_factor:.0%})",
    )


if __name__ == "__main__":
    main()
