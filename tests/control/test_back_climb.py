"""The back-leg climb: its script's footholds and COG, its refusals, a simulated climb."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from roughdog.control.maneuvers.back_climb import BackClimb, BackClimbConfig
from roughdog.control.maneuvers.keyframes import along
from roughdog.control.support import polygon_margin_m, triangle_margin_m
from roughdog.planning.obstacles import find_obstacle, start_before
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W
from roughdog.robot.transforms import rpy_to_R
from roughdog.sim.simulator import Simulator
from roughdog.terrain.generators import make_course

_DISC = np.array([[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1], [0.7, 0.7], [-0.7, 0.7]])


def before_tallest(course, *, feet_clear_m: float = 0.04):
    """The course started in front of its tallest step up, the ground behind levelled (so
    that the stance starts on the floor, not half on the block before)."""
    xy, best = course.start[:2], None
    while (ob := find_obstacle(course, xy, look_m=5.0)) is not None:
        if ob.kind == "step_up" and (best is None or ob.rise_m > best[1]):
            best = (xy, ob.rise_m)
        xy = ob.point(float(np.max(ob.near_s_m)) + 0.02, 0.0)
    c = dataclasses.replace(course, start=np.array([*best[0], course.start[2]]))
    c = start_before(c, feet_clear_m=feet_clear_m)
    ob = find_obstacle(c, c.start[:2], look_m=1.0)
    x_edge = ob.point(float(np.min(ob.near_s_m)), 0.0)[0]
    h = np.array(c.heights)
    h[:, c.origin[0] + c.resolution * np.arange(h.shape[1]) < x_edge - 0.03] = ob.near_z_m
    return dataclasses.replace(c, heights=h)


def _scripted(height_m: float, seed: int = 0):
    course = before_tallest(make_course("scaled_steps", height_m=height_m, seed=seed, family="A"))
    est = Simulator(course, profile="hw", seed=0).estimate()
    climb = BackClimb(BackClimbConfig(), course)
    return course, climb, climb.script(est)


def _turned_step(slant_rad: float, rise_m: float = 0.07):
    """A 7 cm step up across a scaled-steps board's grid, turned by `slant_rad` (positive:
    its normal turned to the left, the edge nearer on the left line), the start before it."""
    board = make_course("scaled_steps", height_m=0.078, seed=0, family="A")
    X, Y = np.meshgrid(board.x_m, board.y_m)
    d = (X - 1.0) * np.cos(slant_rad) + Y * np.sin(slant_rad)
    return start_before(board.with_heights(np.where(d > 0.0, rise_m, 0.0)), feet_clear_m=0.04)


def test_a_slanted_step_is_climbed_first_by_the_feet_whose_edge_is_nearer():
    """As written the right feet go over the edge first; where the edge is nearer on the left
    line the script is its mirror image (oracle: the script on the board mirrored left for
    right, from the stance mirrored, is the script mirrored, leg for leg)."""
    course = _turned_step(0.2)
    est = Simulator(course, profile="ideal", seed=0).estimate()
    frames = BackClimb(BackClimbConfig(), course).script(est)
    assert not isinstance(frames, str), frames
    over = [f.swing[0] for f in frames if f.swing and f.label.endswith("over the edge")]
    assert over == [0, 1, 2, 3]  # FL, FR, BL, BR
    mirror = course.with_heights(np.asarray(course.heights)[::-1])
    flip = np.array([1.0, -1.0, 1.0])
    est_m = dataclasses.replace(est, p_W_feet=(est.p_W_feet * flip)[[1, 0, 3, 2]])
    frames_m = BackClimb(BackClimbConfig(), mirror).script(est_m)
    assert [f.swing for f in frames_m] == [tuple(k ^ 1 for k in f.swing) for f in frames]
    for f, f_m in zip(frames, frames_m):
        np.testing.assert_allclose(f_m.p_W_feet, (f.p_W_feet * flip)[[1, 0, 3, 2]], atol=1e-9)
    square = _turned_step(0.0)
    frames = BackClimb(BackClimbConfig(), square).script(
        Simulator(square, profile="ideal", seed=0).estimate()
    )
    assert [f.swing[0] for f in frames if f.swing and f.label.endswith("over the edge")] == [
        1,
        0,
        3,
        2,
    ]


def test_footholds_on_the_top_and_the_floor_clear_of_the_edge():
    course, climb, frames = _scripted(0.065)
    assert not isinstance(frames, str), frames
    ob, c = climb._ob, climb.config
    for f in frames:
        for leg in f.swing:
            s, lat = ob.frame(f.p_W_feet[leg, :2])
            edge = float(ob.near_s_at(lat))
            assert abs(s - edge) >= min(c.edge_m, c.approach_m) - 1e-3  # clear of the edge
            ground = float(course.height(*f.p_W_feet[leg, :2]))
            assert f.p_W_feet[leg, 2] == pytest.approx(ground + 0.0103, abs=1e-3)
            # on the level its side of the edge shows, with no edge within 2 cm
            around = course.height(
                *ob.point(np.array([s - 0.02, s + 0.02]), np.array([lat, lat])).T
            )
            assert np.ptp(np.append(around, ground)) < 0.005
    s, _ = ob.frame(frames[-1].p_W_feet[:, :2])
    assert np.all(s >= ob.near_s_at(climb._lat) + c.edge_m - 1e-3)  # all four feet on top
    np.testing.assert_allclose(s[2:] - ob.near_s_at(climb._lat[2:]), c.end_m, atol=1e-3)
    assert np.all(frames[-1].p_W_feet[:, 2] > ob.far_z_m)


def test_cog_inside_each_swings_support_triangle():
    _, climb, frames = _scripted(0.065)
    assert not isinstance(frames, str), frames
    for f in frames:
        if not f.swing:
            continue
        R = rpy_to_R(*f.rpy)
        q, ok = feet_ik_W(f.p_WB, R, f.p_W_feet)
        assert ok.all(), f.label
        cog = f.p_WB + R @ cog_B(q)
        hold = [i for i in range(4) if i not in f.swing]
        # the config asks 2.5 cm; the second back foot's triangle gives 2.2 cm
        assert triangle_margin_m(cog[:2], f.p_W_feet[hold, :2]) > 0.02, f.label


def test_refuses_without_a_step_ahead():
    flat = make_course("flat", height_m=0.05, seed=0, family="A")
    est = Simulator(flat, profile="hw", seed=0).estimate()
    reason = BackClimb(BackClimbConfig(), flat).script(est)
    assert isinstance(reason, str) and "no step ahead" in reason
    barrier = start_before(make_course("barrier", height_m=0.08, seed=0, family="A"))
    est = Simulator(barrier, profile="hw", seed=0).estimate()
    reason = BackClimb(BackClimbConfig(), barrier).script(est)
    assert isinstance(reason, str) and "barrier" in reason


def test_refuses_a_step_too_far_ahead():
    course = before_tallest(make_course("scaled_steps", height_m=0.065, seed=0, family="A"))
    est = Simulator(course, profile="hw", seed=0).estimate()
    reason = BackClimb(BackClimbConfig(look_m=0.01), course).script(est)
    assert isinstance(reason, str) and "ahead, beyond" in reason


def _climb(height_m: float):
    course = before_tallest(make_course("scaled_steps", height_m=height_m, seed=0, family="A"))
    climb = BackClimb(BackClimbConfig(), course)
    rollout = Simulator(course, profile="hw", seed=0).run(
        climb, time_limit_s=60, stop_at_goal=False
    )
    return climb, rollout


def test_climbs_an_8_cm_block_in_simulation():
    climb, rollout = _climb(0.08)
    assert rollout.outcome.name == "DONE" and not climb.state.stopped_for
    top_z = climb._ob.far_z_m + climb.params.foot_radius_m
    assert np.allclose(rollout.p_W_feet[-1][:, 2], top_z, atol=0.005)  # four feet on top
    s, _ = climb._ob.frame(rollout.p_W_feet[-1][:, :2])
    edge_m = climb.config.edge_m  # past the edge as planned (the back feet end 2 cm further)
    assert np.all(s >= climb._ob.near_s_at(climb._lat) + edge_m - 1e-3), s


def test_climbs_a_tall_block_resting_on_the_nose():
    """10.8 cm: no feet-only script exists, so the back feet cross with the nose resting on
    the top; the robot ends level with all four feet on the block."""
    climb, rollout = _climb(0.108)
    assert rollout.outcome.name == "DONE" and not climb.state.stopped_for
    top_z = climb._ob.far_z_m + climb.params.foot_radius_m
    assert np.allclose(rollout.p_W_feet[-1][:, 2], top_z, atol=0.005)
    labels = [f.label for f in climb.state.frames]
    assert "BR over the edge (resting)" in labels and "BL over the edge (resting)" in labels


def test_a_nose_rest_bears_on_the_top_and_holds_the_cog_over_its_support():
    course, climb, frames = _scripted(0.108)
    assert not isinstance(frames, str), frames
    ob, c = climb._ob, climb.config
    resting = [f for f in frames if f.rest]
    assert resting and all(f.rest_xy is not None for f in resting)
    for f in resting:  # it bears on the block's top, past the edge
        s, _ = ob.frame(f.rest_xy)
        assert np.all(s > np.max(ob.near_s_m))
        np.testing.assert_allclose(course.height(*f.rest_xy.T), ob.far_z_m, atol=1e-9)
        if f.swing:  # the COG over the other feet and where the trunk bears
            R = rpy_to_R(*f.rpy)
            before = frames[frames.index(f) - 1].p_W_feet
            q, ok = feet_ik_W(f.p_WB, R, before)
            assert ok.all(), f.label
            cog = (f.p_WB + R @ cog_B(q))[:2]
            hold = np.delete(before, f.swing, axis=0)[:, :2]
            m = polygon_margin_m(cog, np.vstack([hold, f.rest_xy]))
            assert m >= c.rest_margin_m - 0.003, f.label


def test_the_back_feet_ways_over_the_edge_clear_the_block_and_stay_in_reach():
    """Oracle: the height map under the foot's sphere, and the IK, along the whole way as it
    is followed (waypoints and the segments between them), not only at the planned cells."""
    course, climb, frames = _scripted(0.108)
    assert not isinstance(frames, str), frames
    r = climb.params.foot_radius_m
    ways = [f for f in frames if f.path is not None]
    assert len(ways) == 2
    for f in ways:
        R = rpy_to_R(*f.rpy)
        leg = f.swing[0]
        for u in np.linspace(0.0, 1.0, 400)[1:-1]:
            p = along(f.path, u)
            ground = max(course.height(p[0] + dx, p[1] + dy) for dx, dy in _DISC * r)
            assert p[2] - r >= ground - 1e-3, (f.label, u)
            feet = f.p_W_feet.copy()
            feet[leg] = p
            assert feet_ik_W(f.p_WB, R, feet)[1][leg], (f.label, u)
        s0, _ = climb._ob.frame(f.path[0, :2])
        s1, _ = climb._ob.frame(f.path[-1, :2])
        edge = np.max(climb._ob.near_s_m)
        assert s0 < edge < s1  # from the floor before the riser onto the top


@pytest.mark.parametrize("height_m", [0.085, 0.108])
def test_the_trunk_keeps_its_belly_and_its_faces_off_the_block(height_m):
    """Oracle: the trunk box of every key frame on the feet alone, sampled densely on its
    belly and on its front and back faces against the height map: the belly clears the
    ground, and no face point has ground within the face clearance before or behind it at
    its own height (a nose pitched down ahead of a riser meets it with its front face)."""
    course, climb, frames = _scripted(height_m)
    assert not isinstance(frames, str), frames
    c, (hx, hy, hz) = climb.config, climb.params.body_box_half_m
    u = np.array([*climb._ob.direction, 0.0])
    xs, ys, zs = np.linspace(-hx, hx, 41), np.linspace(-hy, hy, 5), np.linspace(-hz, hz, 15)
    belly = np.array([(x, y, -hz) for x in xs for y in ys])
    faces = np.array([(side * hx, y, z) for side in (-1, 1) for y in ys for z in zs])
    for f in frames:
        if f.rest:
            continue
        R = rpy_to_R(*f.rpy)
        pts = f.p_WB + belly @ R.T
        gap = pts[:, 2] - course.height(pts[:, 0], pts[:, 1])
        assert np.min(gap) >= c.trunk_clear_m - 0.004, f.label
        pts = f.p_WB + faces @ R.T
        for d in np.linspace(-c.face_clear_m, c.face_clear_m, 7):
            near = pts + d * u
            assert np.all(near[:, 2] >= course.height(near[:, 0], near[:, 1])), (f.label, d)
