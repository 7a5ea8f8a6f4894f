"""`stand` proves model and simulator: no fall, feet stay put, lifted feet leave the ground."""

import numpy as np
import pytest

from roughdog.control.stand import StandConfig, StandController
from roughdog.control.support import triangle_margin_m
from roughdog.conventions import WALK_CYCLE
from roughdog.sim.simulator import Outcome, Simulator
from roughdog.terrain import make_course

COURSES = {
    "flat": make_course("flat", height_m=0.05, seed=0),
    "rocks": make_course("rocks", height_m=0.064, seed=0),
}


def _run(course, profile, seed=0):
    sim = Simulator(course, profile=profile, seed=seed)
    ctrl = StandController()
    rollout = sim.run(ctrl, time_limit_s=30.0, stop_at_goal=False)
    return ctrl, rollout


@pytest.mark.parametrize("profile", ["ideal", "hw"])
@pytest.mark.parametrize("terrain", ["flat", "rocks"])
def test_stand_finishes_without_falling(terrain, profile):
    ctrl, rollout = _run(COURSES[terrain], profile)
    assert rollout.outcome is Outcome.DONE, rollout.fall_reason
    assert ctrl.done


def test_stand_on_flat_ground_feet_stay_put_lift_3_cm_and_cog_stays_supported():
    course = COURSES["flat"]
    ctrl, r = _run(course, "ideal")
    feet0 = r.p_W_feet[0]
    c = StandConfig()
    t_leg0 = c.settle_s
    per_leg = c.shift_s + c.lift_s + c.hold_s + c.lower_s
    for k, leg in enumerate(WALK_CYCLE):
        hold_start = t_leg0 + k * per_leg + c.shift_s + c.lift_s
        hold = (r.t_s > hold_start + 0.1) & (r.t_s < hold_start + c.hold_s - 0.1)
        # The free foot is off the ground, about 3 cm up.
        assert not r.contact[hold, leg].any()
        rise = r.p_W_feet[hold, leg, 2] - feet0[leg, 2]
        assert rise.min() > 0.02 and rise.max() < 0.04
        # The others stand, and the true COG is inside their support triangle.
        others = [i for i in range(4) if i != leg]
        assert r.contact[np.ix_(hold, others)].all()
        tri = feet0[others, :2]
        margins = [triangle_margin_m(p, tri) for p in r.cog_W[hold, :2]]
        assert min(margins) > 0.01
    # Stance feet do not slip: every foot ends within 1 cm of where it started.
    slip = np.linalg.norm(r.p_W_feet[-1, :, :2] - feet0[:, :2], axis=1)
    assert slip.max() < 0.01


def test_stand_is_deterministic_for_a_seed():
    _, a = _run(COURSES["rocks"], "hw", seed=5)
    _, b = _run(COURSES["rocks"], "hw", seed=5)
    np.testing.assert_array_equal(a.qpos, b.qpos)
