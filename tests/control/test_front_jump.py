"""The front-leg jump: its script's geometry, its policy file, and one real jump."""

import json

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.control.maneuvers.front_jump import (
    FRONT,
    SHIPPED_POLICY,
    FrontJump,
    FrontJumpConfig,
    load_policy,
)
from roughdog.experiments.jump_learning import JumpStart, jump_trial, step_course
from roughdog.sim.simulator import Simulator


def _course(h=0.065, clear=0.03):
    return step_course(h, clear)


def test_script_lands_the_front_feet_on_the_step_top():
    course = _course()
    sim = Simulator(course, profile="ideal", seed=0)
    est = sim.estimate()
    jump = FrontJump(FrontJumpConfig(), course, theta=np.array([0, 0, 0, 0, 0.04]))
    frames = jump.script(est)
    assert [f.label for f in frames] == ["shift back", "lift", "land"]
    back, lift, _ = frames
    assert est.p_WB[0] - back.p_WB[0] == pytest.approx(0.04)  # the policy's shift
    landing = lift.p_W_feet[list(FRONT)]
    np.testing.assert_allclose(landing[:, 2], 0.065, atol=1e-9)  # on the top
    assert np.all(course.height(landing[:, 0] - 0.04, landing[:, 1]) > 0.06)
    np.testing.assert_allclose(lift.p_W_feet[2:], est.p_W_feet[2:])  # back feet stay


def test_refuses_without_a_step_or_gap():
    from roughdog.terrain.generators import make_course

    flat = make_course("flat", height_m=0.05, seed=0)
    est = Simulator(flat, profile="ideal", seed=0).estimate()
    assert "needs a step up or a gap" in FrontJump(FrontJumpConfig(), flat).script(est)


def test_shipped_policy_loads_and_a_bad_one_is_refused(tmp_path):
    assert load_policy(SHIPPED_POLICY).shape == (5,)
    bad = tmp_path / "p.json"
    bad.write_text(json.dumps({"theta": [1, 2]}))
    with pytest.raises(RoughdogError, match="5 finite numbers"):
        load_policy(bad)
    with pytest.raises(RoughdogError):
        FrontJumpConfig(policy=str(tmp_path / "missing.json")).validate()


def test_shift_decides_the_jump():
    """No shift: the front legs never unload; the learned shift lands; far too much flips."""
    start = JumpStart(0.065, 0.03, (0.0, 0.0), 0.4, 0.2, 0)
    outcomes = {u: jump_trial(np.array([0, 0, 0, 0, u]), start).outcome for u in (0.0, 0.06)}
    assert outcomes[0.0] in ("short", "fell")
    assert outcomes[0.06] == "flipped"
    assert jump_trial(load_policy(SHIPPED_POLICY), start).outcome == "landed"
