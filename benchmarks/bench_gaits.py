"""Trot and gait-selector timing (medians): the trot's 100 Hz tick on flat ground, one pair
step's plan, the selector's decision at a step boundary, and a trotted crossing's realtime
factor beside its own physics.

Run: `python benchmarks/bench_gaits.py`. One core; other load on the machine inflates them.
"""

from __future__ import annotations

import os
import statistics
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")
sys.path.insert(0, os.path.dirname(__file__))

from _timing import median_time_s, row  # noqa: E402

from roughdog.control.gait import GaitConfig, GaitSelector  # noqa: E402
from roughdog.control.trot import TrotConfig, TrotController  # noqa: E402
from roughdog.experiments.trial import TrialConfig, run_trial  # noqa: E402
from roughdog.sim.simulator import Simulator  # noqa: E402
from roughdog.terrain import make_course  # noqa: E402


def main() -> None:
    flat = make_course("flat", height_m=0.05, seed=0)
    sim = Simulator(flat, profile="hw", seed=0)
    trot = TrotController(TrotConfig(), flat)
    est = sim.estimate()
    trot.reset(est)
    ticks = []
    for _ in range(400):  # 4 s of trotting
        t0 = time.perf_counter()
        cmd = trot(est)
        ticks.append(time.perf_counter() - t0)
        est = sim.cycle(cmd)
        if sim.fall_reason() or sim.crossed_goal():
            break
    row(
        "trot tick, median",
        1e3 * statistics.median(ticks),
        "ms",
        f"(p95 {1e3 * sorted(ticks)[int(0.95 * len(ticks))]:.2f} ms, ticks that plan included)",
    )
    mixed = make_course("mixed", height_m=0.078, seed=0)
    selector = GaitSelector(GaitConfig(), mixed)
    stance = Simulator(mixed, profile="hw", seed=0).estimate().p_W_feet
    t_choose = median_time_s(lambda: selector.choose(stance, current="trot"), repeats=21, number=20)
    row("gait selector decision, mixed course (median)", 1e3 * t_choose, "ms")
    runs = sorted(
        (
            run_trial(flat, seed=s, config=TrialConfig("trot", "trot", "hw")).rollout
            for s in range(3)
        ),
        key=lambda r: r.realtime_factor,
    )
    mid = runs[1]
    row(
        "trotted flat crossing, realtime factor (median of 3)",
        mid.realtime_factor,
        "x",
        f"(its own physics alone: {mid.physics_realtime_factor:.1f}x)",
    )


if __name__ == "__main__":
    main()
