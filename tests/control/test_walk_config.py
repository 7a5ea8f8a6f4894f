"""The walk's config: parts composed into one, options named flat, each defined once."""

import dataclasses

import pytest

from roughdog import RoughdogError
from roughdog.control.registry import make_behaviour_config
from roughdog.control.walk.config import WalkConfig


def test_each_flat_option_lives_in_exactly_one_part():
    names = [f.name for p in WalkConfig.PARTS for f in dataclasses.fields(getattr(WalkConfig(), p))]
    assert len(names) == len(set(names)) == len(WalkConfig.options())
    assert WalkConfig.part_of("d_body_m") == "footsteps"
    assert WalkConfig.part_of("shift_s") == "body"
    assert WalkConfig.part_of("swing_lead_s") == "swing"
    assert WalkConfig.part_of("recovery") == "execution"
    assert WalkConfig.part_of("wobble") is None


def test_options_named_flat_reach_their_part_and_nothing_else():
    cfg = WalkConfig.of(d_body_m=0.09, recovery=False)
    assert cfg.footsteps.d_body_m == 0.09 and cfg.execution.recovery is False
    assert cfg.body == WalkConfig().body and cfg.swing == WalkConfig().swing
    assert cfg.flat() == {**WalkConfig().flat(), "d_body_m": 0.09, "recovery": False}
    assert cfg.replaced(d_body_m=0.08) == WalkConfig.of(recovery=False)
    with pytest.raises(RoughdogError, match="unknown walk option 'wobble'"):
        WalkConfig.of(wobble=1)


def test_a_campaign_options_table_builds_the_same_walk():
    assert make_behaviour_config("walk", {"d_body_m": 0.09, "load_handover": False}) == (
        WalkConfig.of(d_body_m=0.09, load_handover=False)
    )


def test_without_the_load_handover_its_three_settings_are_off():
    e = WalkConfig.of(load_handover=False).effective().execution
    assert (e.unload_s, e.load_gain_m_s_per_n, e.liftoff_max_n) == (0.0, 0.0, 0.0)
    assert WalkConfig().effective() == WalkConfig()


def test_the_footstep_planner_gets_the_walks_stride_and_pose():
    cfg = WalkConfig.of(d_body_m=0.09, body_height_m=0.13, tilt_gain=0.4)
    fc = cfg.footstep_config()
    assert fc.d_body_m == 0.09
    assert (fc.stance.body_height_m, fc.stance.tilt_gain) == (0.13, 0.4)
