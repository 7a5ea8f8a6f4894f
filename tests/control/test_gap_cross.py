"""gap_cross: footholds on solid ground clear of the lips, the COG inside every swing's support
triangle, a stance that never shortens on the way to the lip and ends at the home span, a foot
that missed its foothold at a lip stepped again, a refusal where there is no gap, and simulated
crossings, alone and handed over by the gait selector from the walk."""

import dataclasses

import numpy as np
import pytest

from roughdog.control.maneuvers.gap_cross import GapCross, GapCrossConfig
from roughdog.control.maneuvers.keyframes import ScriptState, held
from roughdog.control.support import triangle_margin_m
from roughdog.experiments.trial import TrialConfig, run_trial
from roughdog.planning.obstacles import find_obstacle, start_before
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W
from roughdog.robot.transforms import rpy_to_R
from roughdog.sim.simulator import Outcome, Simulator
from roughdog.terrain.generators import make_course


def _course(terrain="gap", seed=0, feet_clear_m=0.04):
    board = make_course(terrain, height_m=0.042, seed=seed, family="A")
    return start_before(board, feet_clear_m=feet_clear_m)


def _turned(slant_rad: float, seed: int = 0):
    """A family A gap board (+4.2 cm) with its trench turned by `slant_rad` about its middle
    (positive: its normal turned to the left, the lip nearer on the left), the start moved
    up to it."""
    from roughdog.terrain.boards import GAP_FLOOR_Z_M, GAP_WIDTH_M

    board = make_course("gap", height_m=0.042, seed=seed, family="A")
    z = np.asarray(board.heights)
    X, Y = np.meshgrid(board.x_m, board.y_m)
    x_mid = float(X[z < -0.05].min()) + 0.5 * GAP_WIDTH_M
    d = (X - x_mid) * np.cos(slant_rad) + Y * np.sin(slant_rad)
    turned = np.where(d < -0.5 * GAP_WIDTH_M, 0.0, 0.042)
    turned = np.where(np.abs(d) <= 0.5 * GAP_WIDTH_M, GAP_FLOOR_Z_M, turned)
    near = np.abs(X - x_mid) < 0.35
    return start_before(board.with_heights(np.where(near, turned, z)), feet_clear_m=0.04)


def test_a_slanted_gap_is_led_by_the_front_foot_whose_lip_is_nearer():
    """As written, the left front foot reaches across first; where the near lip is nearer
    on the right line the script is its mirror image (oracle: the plan on the board mirrored
    left for right, from the stance mirrored, is the plan mirrored, leg for leg)."""
    course = _turned(-0.15)  # its left line's lip is the farther
    est = Simulator(course, profile="ideal", seed=0).estimate()
    maneuver = GapCross(GapCrossConfig(), course)
    frames = maneuver.script(est)
    assert not isinstance(frames, str), frames
    o = maneuver.obstacle
    assert o.yaw_rad > 0.05
    first = next(sw for sw in maneuver.swings if sw.label.endswith("across"))
    assert first.label == "front right across" and first.leg == 1
    mirror = course.with_heights(np.asarray(course.heights)[::-1])
    flip = np.array([1.0, -1.0, 1.0])
    feet = est.p_W_feet * flip
    feet_m = feet[[1, 0, 3, 2]]
    m_maneuver = GapCross(GapCrossConfig(), mirror)
    o_m = find_obstacle(mirror, feet_m[:, :2].mean(axis=0), look_m=0.6)
    assert o_m.yaw_rad == pytest.approx(-o.yaw_rad)
    plan, plan_m = maneuver.plan(o, est.p_W_feet), m_maneuver.plan(o_m, feet_m)
    assert [leg for leg, _, _ in plan_m] == [(0, 1, 2, 3)[leg ^ 1] for leg, _, _ in plan]
    for (_, p, _), (_, p_m, _) in zip(plan, plan_m):
        np.testing.assert_allclose(p_m, p * flip, atol=1e-9)
    straight = GapCross(GapCrossConfig(), _course())
    s_est = Simulator(_course(), profile="ideal", seed=0).estimate()
    assert not isinstance(straight.script(s_est), str)
    lead = next(sw for sw in straight.swings if sw.label.endswith("across"))
    assert lead.label == "front left across"  # square to the course: as written


def _span_m(o, p_W_feet):
    """The stance's length along the course: the leading front foot to the farther back foot."""
    s, _ = o.frame(p_W_feet[:, :2])
    return float(max(s[0], s[1]) - max(s[2], s[3]))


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


def test_the_stance_never_shortens_on_the_way_to_the_lip_and_ends_at_the_home_span():
    """Each round of steps to the lip leads with a front foot: back feet first left a stance
    7 cm long that tipped forward in `hw`."""
    course = _course(feet_clear_m=0.2)  # two rounds of steps to the lip
    sim = Simulator(course, profile="hw", seed=0)
    maneuver = GapCross(GapCrossConfig(), course)
    estimate = sim.estimate()
    start = estimate.p_W_feet
    frames = maneuver.script(estimate)
    assert not isinstance(frames, str), frames
    o, c = maneuver.obstacle, maneuver.config
    approach = [f for f in frames if f.label.startswith("close up")]
    assert len({f.label for f in approach}) >= 2, "more than one round of steps"
    least = min(c.pre_span_m, _span_m(o, start))
    for f in approach:
        assert _span_m(o, f.p_W_feet) >= least - 1e-6, f.label
    end = frames[-1].p_W_feet
    s, _ = o.frame(end[:, :2])
    assert min(s[0], s[1]) - max(s[2], s[3]) == pytest.approx(c.end_span_m, abs=0.01)


def _restepped(maneuver, frames, label, shift_m):
    """The script's frames after `restep` at the shift that follows the swing `label`, whose
    foot landed `shift_m` along the course from its foothold."""
    k = next(i for i, f in enumerate(frames) if f.label == label) + 1
    leg = frames[k - 1].swing[0]
    feet = frames[k - 1].p_W_feet.copy()
    feet[leg, :2] += shift_m * maneuver.obstacle.direction
    est = Simulator(maneuver.course, profile="hw", seed=0).estimate()
    est = dataclasses.replace(est, p_W_feet=feet, contact=np.ones(4, dtype=bool))
    state = ScriptState(list(frames), held(est), k=k)
    maneuver.restep(state, k, est)
    return state, k, est


def test_a_foot_that_missed_its_foothold_at_a_lip_steps_again(scripted):
    """The back foot's swing to the near lip lands 1.6 cm long, 4 mm from the lip: the script
    gets that swing once more (from where the foot is, to the same foothold, under the
    swing's pose) before it goes on; landed where planned, or already stepped again, it goes
    on, and so does a foot 1.6 cm off a foothold far from the lips."""
    _, maneuver, frames = scripted
    label = "back left to the lip"
    target = next(f for f in frames if f.label == label)
    leg = target.swing[0]
    assert maneuver.lip_distance_m(target.p_W_feet[leg]) < maneuver.config.lip_margin_m + 1e-3
    state, _, _ = _restepped(maneuver, frames, label, 0.0)
    assert len(state.frames) == len(frames)
    state, k, est = _restepped(maneuver, frames, label, 0.016)
    assert len(state.frames) == len(frames) + 2
    shift, again = state.frames[k : k + 2]
    assert again.label == label + " again" and again.swing == (leg,)
    np.testing.assert_allclose(again.p_W_feet[leg], target.p_W_feet[leg])
    np.testing.assert_allclose(shift.p_W_feet, est.p_W_feet)  # from where the foot stands
    np.testing.assert_allclose(shift.p_WB, frames[k - 2].p_WB)  # the swing's own pose
    maneuver.restep(state, k + 2, est)  # the second landing is not stepped again
    assert len(state.frames) == len(frames) + 2
    far = next(f for f in frames if f.label == "front left on")
    assert maneuver.lip_distance_m(far.p_W_feet[far.swing[0]]) > 0.05
    state, _, _ = _restepped(maneuver, frames, "front left on", 0.016)
    assert len(state.frames) == len(frames)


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


def test_a_trial_of_a_maneuver_that_refuses_to_start_is_stopped_not_a_success():
    config = TrialConfig.from_dict("gap_cross", {"behaviour": "gap_cross", "time_limit_s": 2.0})
    result = run_trial(_course("flat"), seed=0, config=config).result
    assert not result.success
    assert result.outcome == "stopped"
    assert result.stopped_for.startswith("gap_cross: ")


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


@pytest.mark.slow
def test_the_selector_hands_a_gap_from_the_walk_to_the_gap_cross_and_walks_on():
    course = make_course("gap", height_m=0.042, seed=1, family="A")
    config = TrialConfig.from_dict("auto", {"gait": "auto", "profile": "hw", "time_limit_s": 90.0})
    run = run_trial(course, seed=0, config=config)
    assert run.result.success, run.result
    gaits = [g for _, g in run.telemetry.gaits]
    assert gaits == ["walk", "gap_cross", "walk"]
