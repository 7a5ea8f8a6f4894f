"""gap_cross: footholds on solid ground clear of the lips, the COG inside every swing's support
triangle, a refusal where there is no gap, and one simulated crossing."""

import numpy as np
import pytest

from roughdog.control.maneuvers.gap_cross import GapCross, GapCrossConfig
from roughdog.control.support import triangle_margin_m
from roughdog.planning.obstacles import start_before
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W
from roughdog.robot.transforms import rpy_to_R
from roughdog.sim.simulator import Outcome, Simulator
from roughdog.terrain.generators import make_course


def _course(terrain="gap", seed=0):
    return start_before(make_course(terrain, height_m=0.042, seed=seed, family="A"))


@pytest.fixture(scope="module")
def scripted():
    course = _course()
    sim = Simulator(course, profile="hw", seed=0)
    maneuver = GapCross(GapCrossConfig(), course)
    frames = maneuver.script(sim.estimate())
    assert not isinstance(frames, str), frames
    return course, maneuver, frames


def test_footholds_on_solid_ground_clear_of_the_lips(scripted):
    course, maneuver, frames = scripted
    o, clear = maneuver.obstacle, 0.015
    assert o.kind == "gap"
    for sw in maneuver.swings:
        s, lat = o.frame(sw.p_W_foot[:2])
        before = s <= o.near_s_at(lat) - clear
        beyond = s >= o.far_s_at(lat) + clear
        assert before or beyond, (sw.label, s, o.near_s_at(lat), o.far_s_at(lat))
        ground = float(course.height(*sw.p_W_foot[:2]))
        assert ground == pytest.approx(o.near_z_m if before else o.far_z_m, abs=1e-3)
    feet_s, _ = o.frame(frames[-1].p_W_feet[:, :2])
    assert np.all(feet_s > o.far_s_m.max()), "all four feet end beyond the gap"


def test_cog_inside_each_swings_support_triangle(scripted):
    _, maneuver, frames = scripted
    config = maneuver.config
    swings = [f for f in frames if f.swing]
    assert len(swings) == len(maneuver.swings) >= 8
    for frame in swings:
        (leg,) = frame.swing
        stance = [k for k in range(4) if k != leg]
        R = rpy_to_R(*frame.rpy)
        q, ok = feet_ik_W(frame.p_WB, R, frame.p_W_feet, maneuver.params)
        assert ok.all(), frame.label
        cog = frame.p_WB + R @ cog_B(q, maneuver.params)
        margin = triangle_margin_m(cog[:2], frame.p_W_feet[stance, :2])
        assert margin >= config.cog_min_m - 1e-6, (frame.label, margin)
    for sw in maneuver.swings:  # all through each swing, as the search saw it
        assert sw.cog_margin_m >= config.cog_min_m - 1e-6, sw.label


@pytest.mark.parametrize("terrain", ["flat", "steps"])
def test_refuses_without_a_gap_ahead(terrain):
    course = _course(terrain)
    sim = Simulator(course, profile="hw", seed=0)
    maneuver = GapCross(GapCrossConfig(), course)
    maneuver.reset(sim.estimate())
    state = maneuver.state
    assert state.stopped_for.startswith("gap_cross: ")
    assert "gap" in state.stopped_for or "no obstacle" in state.stopped_for
    assert maneuver.done


def test_refuses_a_gap_too_far_ahead():
    course = make_course("gap", height_m=0.042, seed=0, family="A")  # the gap 0.35 m or more on
    sim = Simulator(course, profile="hw", seed=0)
    frames = GapCross(GapCrossConfig(max_ahead_m=0.1), course).script(sim.estimate())
    assert isinstance(frames, str) and "ahead" in frames


def test_crosses_a_family_a_board(scripted):
    course, _, frames = scripted
    sim = Simulator(course, profile="hw", seed=0)
    maneuver = GapCross(GapCrossConfig(), course)
    duration = sum(f.duration_s for f in frames)
    rollout = sim.run(maneuver, time_limit_s=duration + 2.0, stop_at_goal=False)
    assert rollout.outcome is Outcome.DONE, rollout.fall_reason
    o = maneuver.obstacle
    feet_s, _ = o.frame(rollout.p_W_feet[-1][:, :2])
    assert np.all(feet_s > o.far_s_m.max() + 0.01)
    assert np.all(rollout.contact[-1])
