"""A trial reads a behaviour's telemetry, never its internals: what the walk reports of a run
agrees with the run itself."""

import numpy as np
import pytest

from roughdog.experiments.trial import TrialConfig, run_trial
from roughdog.robot.params import LITTLEDOG
from roughdog.terrain import make_course

ROCKS = make_course("rocks", height_m=0.064, seed=0)


@pytest.fixture(scope="module")
def walk():
    return run_trial(ROCKS, seed=0, config=TrialConfig("w", "walk", "ideal", 12.0))


def test_the_walks_telemetry_agrees_with_its_run(walk):
    t, r = walk.telemetry, walk.result
    assert t.steps == r.steps > 10 and t.recoveries == r.recoveries
    assert sum(t.time_by_phase_s.values()) == pytest.approx(r.time_s, abs=0.011)
    assert 100 * t.foot_tracking_error_m == pytest.approx(r.foot_tracking_error_cm, abs=1e-3)
    # Planned footholds are foot centres on the terrain; the feet came down near them.
    p = t.footholds_planned_W
    assert len(p) >= t.steps
    np.testing.assert_allclose(
        p[:, 2], ROCKS.height(p[:, 0], p[:, 1]) + LITTLEDOG.foot_radius_m, atol=1e-9
    )
    e = t.footholds_executed_W
    assert len(e) == t.steps
    gaps = np.min(np.linalg.norm(e[:, None, :2] - p[None, :, :2], axis=2), axis=1)
    assert np.median(gaps) < 0.01
    # The route runs from the start towards the goal.
    assert t.route_xy.shape[1] == 2 and t.route_xy[-1, 0] > t.route_xy[0, 0]


def test_the_stand_reports_no_steps():
    run = run_trial(
        make_course("flat", height_m=0.05, seed=0),
        seed=0,
        config=TrialConfig("s", "stand", "ideal", 8.0, (("hold_s", 0.2), ("shift_s", 0.6))),
    )
    assert run.telemetry.steps == 0 and len(run.telemetry.footholds_planned_W) == 0
    assert run.result.success


def test_a_reset_walk_starts_its_account_afresh():
    from roughdog.control.walk.config import WalkConfig
    from roughdog.control.walk.controller import WalkController
    from roughdog.sim.simulator import Simulator

    sim = Simulator(ROCKS, profile="ideal", seed=0)
    ctrl = WalkController(WalkConfig(), ROCKS)
    est = sim.estimate()
    ctrl.reset(est)
    for _ in range(400):
        est = sim.cycle(ctrl(est))
    before = ctrl.telemetry()
    assert before.steps > 0 and sum(before.time_by_phase_s.values()) > 3.9
    sim.reset()
    ctrl.reset(sim.estimate())
    after = ctrl.telemetry()
    assert after.steps == after.recoveries == 0 and after.foot_tracking_error_m is None
    assert len(after.footholds_executed_W) == 0 and sum(after.time_by_phase_s.values()) == 0
    assert len(after.footholds_planned_W) == len(ctrl.state.plan.targets_W)  # the first plan's


def test_a_trial_keeps_a_record_of_every_cycle_when_asked():
    run = run_trial(
        ROCKS, seed=0, config=TrialConfig("w", "walk", "ideal", 4.0), record_cycles=True
    )
    cycles = run.cycles
    assert len(cycles) == len(run.rollout.t_s) == 400
    phases = [c.phase for c in cycles]
    # The record adds up to the telemetry's account, phase by phase.
    for phase, seconds in run.telemetry.time_by_phase_s.items():
        assert phases.count(phase) * 0.01 == pytest.approx(seconds, abs=1e-6)
    # No leg moves in a COG shift, and some do in swings; the plan clock stands still while
    # the walk waits.
    assert all(c.moving_leg is None for c in cycles if c.phase == "shift")
    assert {c.moving_leg for c in cycles if c.phase == "swing"} >= {0, 1, 2, 3}
    waits = [i for i, c in enumerate(cycles) if c.phase.startswith("waiting") and i > 0]
    assert all(cycles[i].plan_clock_s == cycles[i - 1].plan_clock_s for i in waits)
    assert run_trial(ROCKS, seed=0, config=TrialConfig("w", "walk", "ideal", 0.5)).cycles == ()
