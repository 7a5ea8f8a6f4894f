"""The barrier cross's script: footholds beside the barrier, COG over each swing's support
triangle, refusal where there is no barrier."""

import numpy as np
import pytest

from roughdog.control.maneuvers.barrier_cross import BarrierCross, BarrierCrossConfig
from roughdog.control.support import triangle_margin_m
from roughdog.planning.obstacles import start_before
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W
from roughdog.robot.transforms import rpy_to_R
from roughdog.sim.simulator import Simulator
from roughdog.terrain.generators import make_course


@pytest.fixture(scope="module")
def scripted():
    course = start_before(make_course("barrier", height_m=0.078, seed=0, family="A"))
    est = Simulator(course, profile="hw", seed=0).estimate()
    maneuver = BarrierCross(BarrierCrossConfig(), course)
    frames = maneuver.script(est)
    assert not isinstance(frames, str), frames
    return maneuver, frames


def test_footholds_on_the_ground_clear_of_the_faces(scripted):
    maneuver, frames = scripted
    ob, c = maneuver.obstacle, maneuver.config  # the start stance: 4 cm from the face
    for f in frames:
        s, lat = ob.frame(f.p_W_feet[:, :2])
        before = s <= ob.near_s_at(lat) - 0.035
        after = s >= ob.far_s_at(lat) + c.far_clear_min_m - 1e-6
        assert np.all(before | after), f.label
        ground = maneuver.course.height(f.p_W_feet[:, 0], f.p_W_feet[:, 1])
        np.testing.assert_allclose(f.p_W_feet[:, 2] - ground, 0.0103, atol=2e-3)
    s_end, lat_end = ob.frame(frames[-1].p_W_feet[:, :2])
    assert np.all(s_end > ob.far_s_at(lat_end))


def test_cog_inside_each_swing_triangle(scripted):
    maneuver, frames = scripted
    swings = [f for f in frames if f.swing]
    assert len(swings) >= 8
    for f in swings:
        leg = f.swing[0]
        R = rpy_to_R(*f.rpy)
        q, _ = feet_ik_W(f.p_WB, R, f.p_W_feet)
        cog_xy = (f.p_WB + R @ cog_B(q))[:2]
        tri = np.delete(f.p_W_feet, leg, axis=0)[:, :2]
        assert triangle_margin_m(cog_xy, tri) > 0.015, f.label


def test_refuses_without_a_barrier():
    course = make_course("flat", height_m=0.05, seed=0, family="A")
    est = Simulator(course, profile="hw", seed=0).estimate()
    why = BarrierCross(BarrierCrossConfig(), course).script(est)
    assert isinstance(why, str) and "obstacle" in why
    step = start_before(make_course("gap", height_m=0.078, seed=0, family="A"))
    est = Simulator(step, profile="hw", seed=0).estimate()
    why = BarrierCross(BarrierCrossConfig(), step).script(est)
    assert isinstance(why, str) and "not a barrier" in why


def test_a_crossing_foot_is_over_the_top_before_and_past_each_face(scripted):
    maneuver, frames = scripted
    ob, c = maneuver.obstacle, maneuver.config
    r = maneuver.params.foot_radius_m
    crossings = [f for f in frames if f.path is not None and len(f.path) > 4]
    assert crossings
    for f in crossings:
        s, lat = ob.frame(f.path[:, :2])
        near, far = ob.near_s_at(lat), ob.far_s_at(lat)
        low = f.path[:, 2] < ob.top_z_m + r + c.foot_clear_m - 1e-9  # below the pass height
        outside = (s <= near - r - c.edge_m + 1e-9) | (s >= far + r + c.edge_m - 1e-9)
        assert np.all(outside[low]), f.label
        # Each stretch of the path between waypoints over the barrier stays above the top.
        for p0, p1 in zip(f.path[:-1], f.path[1:]):
            for u in np.linspace(0.0, 1.0, 21):
                p = p0 + u * (p1 - p0)
                su, lu = ob.frame(p[:2])
                if ob.near_s_at(lu) - r < su < ob.far_s_at(lu) + r:
                    assert p[2] >= ob.top_z_m + r, f.label
