"""The barrier cross: a script whose trunk rests on the barrier's top only where it says so,
feet on the ground clear of the faces or over them, COG over each feet-only swing's support
triangle; the referee's part (a declared rest is not a fall, an undeclared touch is); the
crossing simulated; refusal where there is no barrier; a slanted barrier crossed square to it."""

import dataclasses

import numpy as np
import pytest

from roughdog.control.maneuvers.barrier_cross import BarrierCross, BarrierCrossConfig
from roughdog.control.support import triangle_margin_m
from roughdog.planning.obstacles import start_before
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W
from roughdog.robot.transforms import rpy_to_R
from roughdog.sim.simulator import Outcome, Simulator
from roughdog.terrain.generators import make_course

H_M = 0.108  # Table 8's barrier


def _course(seed: int = 0, slant_rad: float = 0.0):
    """A family A barrier board; with `slant_rad`, its 3 cm wall turned by that much about
    its middle (its normal at `slant_rad` from the course's direction, +x)."""
    course = make_course("barrier", height_m=H_M, seed=seed, family="A")
    if slant_rad:
        X, Y = np.meshgrid(course.x_m, course.y_m)
        x_mid = float(X[np.asarray(course.heights) > 0.5 * H_M].mean())
        d = (X - x_mid) * np.cos(slant_rad) + Y * np.sin(slant_rad)
        course = course.with_heights(np.where(np.abs(d) <= 0.015, H_M, 0.0))
    return start_before(course, feet_clear_m=0.05)


SLANT_RAD = 0.25


@pytest.fixture(scope="module", params=[0.0, SLANT_RAD], ids=["square", "slanted"])
def scripted(request):
    course = _course(slant_rad=request.param)
    est = Simulator(course, profile="hw", seed=0).estimate()
    maneuver = BarrierCross(BarrierCrossConfig(), course)
    frames = maneuver.script(est)
    assert not isinstance(frames, str), frames
    return maneuver, frames


def test_turns_square_to_a_slanted_barrier_and_crosses_with_the_feet_on_home_lines():
    """The walk's stance is skewed to a slanted barrier, and a script square to the course
    cannot reach across it; turned to the barrier's normal, the body heads across it from
    the trunk's rise on, every foot on its home line about the body's."""
    from roughdog.control.maneuvers.barrier_plan import HOME_Y_M

    course = _course(slant_rad=SLANT_RAD)
    est = Simulator(course, profile="hw", seed=0).estimate()
    never = BarrierCross(BarrierCrossConfig(square_min_rad=1.0), course).script(est)
    assert isinstance(never, str) and "cannot reach across" in never
    maneuver = BarrierCross(BarrierCrossConfig(), course)
    frames = maneuver.script(est)
    assert not isinstance(frames, str), frames
    ob = maneuver.obstacle
    heading = float(np.arctan2(ob.direction[1], ob.direction[0]))
    assert heading == pytest.approx(SLANT_RAD, abs=0.03)  # the wall's normal, read off the map
    raised = [f.label for f in frames].index("raise")
    assert all(f.rpy[2] == pytest.approx(heading) for f in frames[raised:])
    rest = frames[[f.label for f in frames].index("rest")]
    _, lat = ob.frame(rest.p_W_feet[:, :2])
    body = float(ob.frame(est.p_W_feet[:, :2].mean(axis=0))[1])
    lines = body + np.array([1.0, -1.0, 1.0, -1.0]) * HOME_Y_M
    assert np.all(np.abs(lat - lines) <= maneuver.config.tidy_m + 1e-9)


def _trunk_gap_m(maneuver, frame) -> float:
    hx, hy, hz = maneuver.params.body_box_half_m
    gx, gy = np.meshgrid(np.linspace(-hx, hx, 25), np.linspace(-hy, hy, 5))
    p_B = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, -hz)])
    p_W = p_B @ rpy_to_R(*frame.rpy).T + frame.p_WB
    return float(np.min(p_W[:, 2] - maneuver.course.height(p_W[:, 0], p_W[:, 1])))


def test_the_trunk_rests_on_the_top_only_in_frames_that_declare_it(scripted):
    maneuver, frames = scripted
    ob, c = maneuver.obstacle, maneuver.config
    resting = [f for f in frames if f.rest]
    assert resting and len(resting) < len(frames)
    for f in frames:
        gap = _trunk_gap_m(maneuver, f)
        if f.rest:  # pressed onto the top by at most `rest_press_m`, or lifted off it
            assert gap >= -c.rest_press_m - 1e-6, f.label
        else:
            assert gap > 0.0, f.label
    for f in resting:
        if _trunk_gap_m(maneuver, f) < 0.0:  # where it presses, it presses on the top
            s, _ = ob.frame(f.p_WB[:2])
            hx = maneuver.params.body_box_half_m[0]
            assert s - hx < float(np.max(ob.far_s_m)) and s + hx > float(np.min(ob.near_s_m))


def test_on_a_coarse_map_every_rest_bears_on_the_top_not_on_a_face_or_the_floor():
    """At 1 cm a cell the 3 cm wall's top is 2 cm wide and its faces slope over a cell each;
    the slide on past the top once rested the trunk's rear end low on the far face, the body
    planned 5.6 cm above the floor (family A boards at 1 cm: 3 of 8 crossed, 6 with this)."""
    course = make_course("barrier", height_m=H_M, seed=1, family="B", resolution_m=0.01)
    course = start_before(course, feet_clear_m=0.05)
    est = Simulator(course, profile="hw", seed=0).estimate()
    maneuver = BarrierCross(BarrierCrossConfig(), course)
    frames = maneuver.script(est)
    assert not isinstance(frames, str), frames
    top = maneuver.obstacle.top_z_m
    hx, hy, hz = maneuver.params.body_box_half_m
    gx, gy = np.meshgrid(np.linspace(-hx, hx, 49), np.linspace(-hy, hy, 5))
    p_B = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, -hz)])
    pressing = [f for f in frames if f.rest and _trunk_gap_m(maneuver, f) < 0.0]
    assert len(pressing) >= 5
    for f in pressing:
        p_W = p_B @ rpy_to_R(*f.rpy).T + f.p_WB
        ground = course.height(p_W[:, 0], p_W[:, 1])
        k = int(np.argmin(p_W[:, 2] - ground))
        assert ground[k] >= top - maneuver.config.rest_on_m - 1e-9, f.label
        assert f.p_WB[2] > top, f.label


def test_after_the_lift_off_the_trunk_end_stays_well_past_the_barrier(scripted):
    """The feet step on short and the body lags its plan by 2-3 cm: from the last rest on,
    wherever the trunk is low enough to touch the top, its end is kept `trunk_pass_m -
    tidy_short_m` past the far face, while feet are re-placed and as the body comes down
    (else a lag set the trunk's end onto the barrier)."""
    maneuver, frames = scripted
    ob, c, hx = maneuver.obstacle, maneuver.config, maneuver.params.body_box_half_m[0]
    last_rest = max(i for i, f in enumerate(frames) if f.rest)
    tail = frames[last_rest + 1 :]
    assert any(f.swing for f in tail)  # feet are re-placed here
    far, hz = float(np.max(ob.far_s_m)), maneuver.params.body_box_half_m[2]
    low = [f for f in tail if f.p_WB[2] - hz < ob.top_z_m + c.trunk_clear_m - 1e-3]
    assert low and low[-1] is tail[-1]  # (frames held above the top clear it at any lag)
    for f in low:
        s, _ = ob.frame(f.p_WB[:2])
        assert s - hx >= far + c.trunk_pass_m - c.tidy_short_m - 1e-3, f.label
    assert tail[-1].label == "lower"  # the descent comes after the feet are re-placed


def test_feet_stand_clear_of_the_faces_and_end_past_the_barrier(scripted):
    maneuver, frames = scripted
    ob = maneuver.obstacle
    r = maneuver.params.foot_radius_m
    for f in frames:
        s, lat = ob.frame(f.p_W_feet[:, :2])
        before = s <= ob.near_s_at(lat) - 0.03
        after = s >= ob.far_s_at(lat) + r
        assert np.all(before | after), f.label
        ground = maneuver.course.height(f.p_W_feet[:, 0], f.p_W_feet[:, 1])
        np.testing.assert_allclose(f.p_W_feet[:, 2] - ground, r, atol=2e-3)
    s_end, lat_end = ob.frame(frames[-1].p_W_feet[:, :2])
    assert np.all(s_end > ob.far_s_at(lat_end))
    s_body, _ = ob.frame(frames[-1].p_WB[:2])
    hx = maneuver.params.body_box_half_m[0]
    assert s_body - hx > float(np.max(ob.far_s_m))  # the trunk down past the barrier


def test_cog_inside_each_feet_only_swing_triangle(scripted):
    maneuver, frames = scripted
    swings = [f for f in frames if f.swing and not f.rest]
    assert swings
    for f in swings:
        leg = f.swing[0]
        R = rpy_to_R(*f.rpy)
        q, _ = feet_ik_W(f.p_WB, R, f.p_W_feet)
        cog_xy = (f.p_WB + R @ cog_B(q))[:2]
        tri = np.delete(f.p_W_feet, leg, axis=0)[:, :2]
        assert triangle_margin_m(cog_xy, tri) > 0.015, f.label


def test_the_trunk_lifts_off_the_top_with_the_cog_well_inside_the_four_feet():
    from roughdog.control.support import polygon_margin_m

    # The default's margin is met where the body ends; a larger one makes the body stop
    # short of its end, the front feet step on again, and the body go on.
    for seed, config in ((0, BarrierCrossConfig()), (1, BarrierCrossConfig(off_margin_m=0.055))):
        course = _course(seed)
        est = Simulator(course, profile="hw", seed=0).estimate()
        frames = BarrierCross(config, course).script(est)
        assert not isinstance(frames, str), frames
        off = next(f for f in frames if f.label == "off the barrier")
        R = rpy_to_R(*off.rpy)
        q, _ = feet_ik_W(off.p_WB, R, off.p_W_feet)
        cog_xy = (off.p_WB + R @ cog_B(q))[:2]
        margin = polygon_margin_m(cog_xy, off.p_W_feet[:, :2])
        assert margin >= config.off_margin_m - 1e-9, (seed, margin)
        on_past = [f.label for f in frames].count("on past the barrier")
        assert on_past == (config.off_margin_m > BarrierCrossConfig().off_margin_m)


@pytest.mark.slow
def test_crosses_a_family_a_barrier_resting_on_its_top(scripted):
    """Square to the course, and slanted (turned square to it)."""
    maneuver, frames = scripted
    course = maneuver.course
    sim = Simulator(course, profile="hw", seed=0)
    crossing = BarrierCross(BarrierCrossConfig(), course)
    duration = sum(f.duration_s for f in frames)
    rollout = sim.run(crossing, time_limit_s=duration + 2.0, stop_at_goal=False)
    assert rollout.outcome is Outcome.DONE, rollout.fall_reason
    assert not crossing.state.stopped_for
    assert rollout.trunk_rest.any()  # it did rest on the top, and said so
    ob = crossing.obstacle
    s, lat = ob.frame(rollout.p_W_feet[-1][:, :2])
    assert np.all(s > ob.far_s_at(lat) + 0.01)
    assert np.all(rollout.contact[-1])


def test_the_referee_counts_a_trunk_touch_as_a_fall_unless_a_rest_is_declared():
    course = _course()
    est = Simulator(course, profile="hw", seed=0).estimate()
    frames = BarrierCross(BarrierCrossConfig(), course).script(est)
    k = next(i for i, f in enumerate(frames) if f.rest and f.label == "rest")
    touching = frames[: k + 1]  # up to the trunk coming down on the top

    def run(declare: bool):
        sim = Simulator(course, profile="hw", seed=0)
        m = BarrierCross(BarrierCrossConfig(), course)
        m.script = lambda e: [dataclasses.replace(f, rest=f.rest and declare) for f in touching]
        return sim.run(m, time_limit_s=sum(f.duration_s for f in touching) + 1.0)

    declared, undeclared = run(True), run(False)
    assert declared.outcome is Outcome.DONE, declared.fall_reason
    assert declared.trunk_rest.any()
    assert undeclared.outcome is Outcome.FELL
    assert undeclared.fall_reason == "trunk touched the terrain"


def test_refuses_without_a_barrier():
    course = make_course("flat", height_m=0.05, seed=0, family="A")
    est = Simulator(course, profile="hw", seed=0).estimate()
    why = BarrierCross(BarrierCrossConfig(), course).script(est)
    assert isinstance(why, str) and "obstacle" in why
    step = start_before(make_course("gap", height_m=0.078, seed=0, family="A"))
    est = Simulator(step, profile="hw", seed=0).estimate()
    why = BarrierCross(BarrierCrossConfig(), step).script(est)
    assert isinstance(why, str) and "not a barrier" in why


def test_a_crossing_foot_that_did_not_land_past_the_barrier_stops_the_script_where_it_stands():
    course = _course()
    est = Simulator(course, profile="hw", seed=0).estimate()
    maneuver = BarrierCross(BarrierCrossConfig(), course)
    state = maneuver.start(est)
    k = 1 + next(i for i, f in enumerate(state.frames) if f.label == "BL over")
    ob = maneuver.obstacle
    for landed_s, stops in ((0.5 * float(ob.near_s_m[0] + ob.far_s_m[0]), True), (None, False)):
        run = maneuver.start(est)
        run.k, run.t_phase_s = k, 0.0
        feet = run.frames[k - 1].p_W_feet.copy()  # where the script put them
        if landed_s is not None:  # BL on the top instead
            feet[2, :2] = ob.point(landed_s, float(ob.frame(feet[2, :2])[1]))
        there = dataclasses.replace(est, p_W_feet=feet)
        run, _ = maneuver.step(run, there)
        if stops:
            assert run.stopped_for == "barrier_cross: the BL foot did not land past the barrier"
            assert run.finished and len(run.frames) == k  # holds the pose reached
        else:
            assert not run.stopped_for and not run.finished and run.k == k


def test_a_back_foot_left_wide_that_cannot_reach_across_is_planned_again_on_its_home_line():
    from roughdog.control.maneuvers.barrier_plan import HOME_Y_M, BarrierPlan

    course = _course()
    est = Simulator(course, profile="hw", seed=0).estimate()
    feet = est.p_W_feet.copy()
    feet[3, 1] -= 0.015  # BR 1.5 cm wider than the walk leaves it here
    wide = dataclasses.replace(est, p_W_feet=feet)
    maneuver = BarrierCross(BarrierCrossConfig(), course)
    frames = maneuver.script(wide)
    assert not isinstance(frames, str), frames
    ob = maneuver.obstacle
    assert BarrierPlan(maneuver, ob, wide).build() == "the BR foot cannot reach across the barrier"
    over = next(f for f in frames if f.label == "BR over")
    body_lateral = float(ob.frame(wide.p_W_feet[:, :2].mean(axis=0))[1])
    lateral = float(ob.frame(over.p_W_feet[3, :2])[1])
    assert lateral == pytest.approx(body_lateral - HOME_Y_M, abs=1e-9)
    as_left = maneuver.script(est)  # a stance that plans as it is keeps the walk's lines
    over = next(f for f in as_left if f.label == "BR over")
    walk_lateral = float(ob.frame(est.p_W_feet[3, :2])[1])
    assert float(ob.frame(over.p_W_feet[3, :2])[1]) == pytest.approx(walk_lateral, abs=1e-9)


def test_a_foot_left_under_the_trunk_side_closes_up_onto_its_home_line():
    """A front foot the walk left 3 cm in would rise into the resting trunk's side: it
    crosses on its home line about the body's. A foot left where it was keeps its line."""
    from roughdog.control.maneuvers.barrier_plan import HOME_Y_M

    course = _course()
    est = Simulator(course, profile="hw", seed=0).estimate()
    feet = est.p_W_feet.copy()
    feet[1, 1] += 0.03  # FR 3 cm in
    narrow = dataclasses.replace(est, p_W_feet=feet)
    maneuver = BarrierCross(BarrierCrossConfig(), course)
    frames = maneuver.script(narrow)
    assert not isinstance(frames, str), frames
    ob = maneuver.obstacle
    body_lateral = float(ob.frame(feet[:, :2].mean(axis=0))[1])
    over = next(f for f in frames if f.label == "fronts over")
    lateral = ob.frame(over.p_W_feet[:, :2])[1]
    assert lateral[1] == pytest.approx(body_lateral - HOME_Y_M, abs=1e-9)
    assert lateral[0] == pytest.approx(float(ob.frame(feet[0, :2])[1]), abs=1e-9)
    side = BarrierCrossConfig().side_clear_m
    hy = maneuver.params.body_box_half_m[1] + maneuver.params.foot_radius_m
    for f in frames:  # from the trunk's rest on, no foot under the trunk's side
        if f.rest:
            off = np.abs(ob.frame(f.p_W_feet[:, :2])[1] - body_lateral)
            assert np.all(off >= hy + side - 1e-9), f.label
