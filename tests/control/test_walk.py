"""The static walk: it crosses, its footholds lie on the terrain, its switches do something,
recovery triggers when the COG leaves the support triangle, and a seed fixes the run."""

import dataclasses

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.control.support import polygon_margin_m
from roughdog.control.walk import loads, recovery
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.controller import WalkController
from roughdog.planning.gaps import find_gaps
from roughdog.planning.route import Route
from roughdog.planning.stance import home_offsets_B
from roughdog.robot.cog import cog_B
from roughdog.robot.params import LITTLEDOG
from roughdog.robot.transforms import Rx
from roughdog.sim.simulator import Outcome, Simulator
from roughdog.terrain import make_course

FLAT = make_course("flat", height_m=0.05, seed=0)
ROCKS = make_course("rocks", height_m=0.04, seed=0)


@pytest.fixture(scope="module")
def flat_crossing():
    sim = Simulator(FLAT, profile="hw", seed=0)
    ctrl = WalkController(WalkConfig(), FLAT)
    return ctrl, sim.run(ctrl, time_limit_s=90.0)


def test_crosses_flat_ground_under_the_hw_profile(flat_crossing):
    ctrl, r = flat_crossing
    assert r.outcome is Outcome.CROSSED
    assert ctrl.state.recoveries == 0
    # Every control cycle is counted in one phase, and the plan clock ran for most of them.
    assert sum(ctrl.state.time_s.values()) == pytest.approx(r.time_s, abs=0.011)
    assert ctrl.state.time_s["recovery"] == 0.0
    assert ctrl.state.time_s["shift"] + ctrl.state.time_s["swing"] > 0.75 * r.time_s
    assert ctrl.state.steps > 20
    # Loose enough for the servos' lag (kd/kp = 43 ms, about 2 cm on a 0.25 s swing) even
    # without the swing lead that makes up for it.
    assert ctrl.telemetry().foot_tracking_error_m < 0.025


def test_footholds_lie_on_the_terrain_and_the_cog_stays_supported(flat_crossing):
    ctrl, r = flat_crossing
    planned = np.array(ctrl.state.footholds_W)
    ground = FLAT.height(planned[:, 0], planned[:, 1]) + LITTLEDOG.foot_radius_m
    np.testing.assert_allclose(planned[:, 2], ground, atol=1e-9)
    done = np.array(ctrl.state.touchdowns_W)
    assert (
        np.abs(done[:, 2] - (FLAT.height(done[:, 0], done[:, 1]) + LITTLEDOG.foot_radius_m)).max()
        < 0.005
    )
    # Whenever exactly three feet stand (the same three for at least 50 ms: not a foot
    # bouncing at touchdown or lift-off), the true COG is over their triangle.
    c = r.contact
    run = np.cumsum(np.r_[True, (c[1:] != c[:-1]).any(axis=1)])  # contact-set run ids
    three = (c.sum(axis=1) == 3) & (np.bincount(run)[run] >= 5)
    assert three.sum() > 500
    margins = [
        polygon_margin_m(p[:2], f[m][:, :2])
        for p, f, m in zip(r.cog_W[three], r.p_W_feet[three], c[three])
    ]
    assert min(margins) > 0.0


def test_crosses_low_rocks():
    sim = Simulator(ROCKS, profile="ideal", seed=0)
    ctrl = WalkController(WalkConfig(), ROCKS)
    assert sim.run(ctrl, time_limit_s=90.0).outcome is Outcome.CROSSED


def test_the_walk_stops_short_of_a_gap_it_cannot_step_and_says_so():
    course = make_course("gap", height_m=0.078, seed=0)
    (gap,) = find_gaps(course, Route.straight(course))
    ctrl = WalkController(WalkConfig(), course)
    rollout = Simulator(course, profile="hw", seed=0).run(ctrl, time_limit_s=60.0)
    assert rollout.outcome is Outcome.DONE  # stopped of itself: not a fall, not a time-out
    said = ctrl.telemetry().stopped_for
    assert said.startswith("needs a maneuver: a 14.") and "gap at x = " in said
    edge_x = gap.near_xy[0]
    assert rollout.p_W_feet[-1][:, 0].max() < edge_x - 0.02  # every foot short of the lip
    assert rollout.contact[-1].all()  # on four feet, for a maneuver to take over
    narrower = WalkController(WalkConfig.of(max_gap_m=0.2), course)  # a walk told it can
    rollout = Simulator(course, profile="hw", seed=0).run(narrower, time_limit_s=20.0)
    assert rollout.outcome is not Outcome.DONE and not narrower.telemetry().stopped_for


def _walker(config: WalkConfig, course=FLAT, profile: str = "ideal"):
    """A simulator, and a controller reset on its first estimate."""
    sim = Simulator(course, profile=profile, seed=0)
    ctrl = WalkController(config, course)
    est = sim.estimate()
    ctrl.reset(est)
    return sim, ctrl, est


def _started(config: WalkConfig, t_s: float = 1.0):
    """A controller and simulator some way into the walk (into the first swing)."""
    sim, ctrl, est = _walker(config)
    for _ in range(int(t_s / 0.01)):
        est = sim.cycle(ctrl(est))
    return ctrl, est


def _in_swing(config: WalkConfig, phase: tuple[float, float] = (0.2, 1.0)):
    """A controller and simulator stepped on to the first swing whose clock runs and which is
    within `phase` (fractions of its duration)."""
    sim, ctrl, est = _walker(config)
    for _ in range(300):
        t_before = ctrl.state.t_plan
        est = sim.cycle(ctrl(est))
        k, tau = ctrl.state.plan.swing_at(ctrl.state.t_plan)
        if (
            k is not None
            and ctrl.state.t_plan > t_before
            and phase[0] < tau / ctrl.state.plan.swings[k].duration < phase[1]
        ):
            return ctrl, est
    pytest.fail("no running swing in the first 3 s")


def test_recovery_triggers_when_the_cog_leaves_the_support_triangle():
    ctrl, est = _in_swing(WalkConfig())
    k, _ = ctrl.state.plan.swing_at(ctrl.state.t_plan)
    moving = ctrl.state.plan.legs[k]
    # Pretend the body slid 8 cm away from the swinging foot's side: outside the triangle.
    away = -np.sign(est.p_W_feet[moving, :2] - est.p_WB[:2])
    tilted = est.R_WB @ Rx(0.2)  # ... and rolled by 11 degrees
    slid = dataclasses.replace(est, p_WB=est.p_WB + np.r_[0.08 * away, 0.0], R_WB=tilted)
    _, R_planned = ctrl.state.plan.body_pose(ctrl.state.t_plan)
    before = ctrl.state.recoveries
    ctrl(slid)
    assert ctrl.state.recoveries == before + 1
    assert ctrl.state.plan.kind == "recovery"
    # The recovery turns the body from where it is back to the planned attitude.
    _, R_start = ctrl.state.plan.body_pose(0.0)
    _, R_mid = ctrl.state.plan.body_pose(0.5 * ctrl.state.plan.duration_s)
    _, R_end = ctrl.state.plan.body_pose(ctrl.state.plan.duration_s)
    np.testing.assert_allclose(R_end, R_planned, atol=1e-9)
    assert np.linalg.norm(R_start - R_planned) > 0.05
    np.testing.assert_allclose(R_mid @ R_mid.T, np.eye(3), atol=1e-12)
    without, est2 = _in_swing(WalkConfig.of(recovery=False))
    without(dataclasses.replace(est2, p_WB=est2.p_WB + np.r_[0.08 * away, 0.0]))
    assert without.state.recoveries == 0


def test_stabilization_and_foot_feedback_react_to_a_body_displacement():
    pushed = lambda est: dataclasses.replace(est, p_WB=est.p_WB + np.array([0.0, 0.01, 0.0]))  # noqa
    cmds = {}
    for name, options in {
        "all": {},
        "no_stab": {"stabilization": False},
        "no_clf": {"foot_feedback": False},
        "none": {"stabilization": False, "foot_feedback": False},
    }.items():
        cfg = WalkConfig.of(recovery=False, **options)  # the push must not trigger a recovery
        ctrl, est = _started(cfg, 0.9)
        ctrl.state.pose_filter.reset(est.p_WB, est.R_WB)  # as below, so only the push differs
        base = ctrl.step(ctrl.state, est)[1].q_des
        ctrl2, est2 = _started(cfg, 0.9)
        est2 = pushed(est2)
        ctrl2.state.pose_filter.reset(est2.p_WB, est2.R_WB)
        moved = ctrl2.step(ctrl2.state, est2)[1].q_des
        cmds[name] = moved - base
    assert np.abs(cmds["none"]).max() < 1e-9  # open loop: the estimate does not matter
    assert np.abs(cmds["all"]).max() > 1e-3
    assert np.abs(cmds["no_stab"]).max() > 1e-3  # the swing foot still follows the body
    assert np.abs(cmds["no_clf"]).max() > 1e-3  # the stance feet still stabilise


def test_same_seed_same_walk():
    """Whatever ran before in the process (solvers stay warm between runs) and however the
    background search is timed."""

    def run(course, seed, t_s=8.0):
        sim = Simulator(course, profile="hw", seed=seed)
        return sim.run(WalkController(WalkConfig(), course), time_limit_s=t_s).qpos

    first = run(ROCKS, 2)
    run(FLAT, 5, 6.0)
    np.testing.assert_array_equal(run(ROCKS, 2), first)


def test_bad_walk_configs_are_refused():
    with pytest.raises(RoughdogError, match="motion_planner"):
        WalkConfig.of(motion_planner="teleport").validate()
    with pytest.raises(RoughdogError, match="alpha"):
        WalkConfig.of(alpha=2.0).validate()
    with pytest.raises(RoughdogError, match="max_foothold_slope_deg"):
        WalkConfig.of(max_foothold_slope_deg=0.0).validate()
    with pytest.raises(RoughdogError, match="swing_ramp_cone_m"):
        WalkConfig.of(swing_ramp_cone_m=-0.01).validate()
    with pytest.raises(RoughdogError, match="trunk_clearance_radius_m"):
        WalkConfig.of(trunk_clearance_radius_m=-0.01).validate()


def _lift_off_loads(config: WalkConfig, t_s: float = 8.0) -> list[float]:
    """The measured load (N) on each walking foot in the cycle before it lifts."""
    sim, ctrl, est = _walker(config, ROCKS)
    loads, was = [], None
    for _ in range(int(t_s / 0.01)):
        before = est
        est = sim.cycle(ctrl(est))
        k, _ = ctrl.state.plan.swing_at(ctrl.state.t_plan)
        moving = (
            ctrl.state.plan.legs[k] if k is not None and ctrl.state.plan.kind == "walk" else None
        )
        if moving is not None and moving != was:
            loads.append(float(before.f_W_feet[moving, 2]))
        was = moving
    return loads


def test_a_foot_lifts_once_its_load_is_handed_over():
    cfg = WalkConfig()
    handed = np.array(_lift_off_loads(cfg))
    abrupt = np.array(
        _lift_off_loads(cfg.replaced(unload_s=0.0, liftoff_max_n=0.0, load_gain_m_s_per_n=0.0))
    )
    assert len(handed) >= 8 and len(abrupt) >= 8
    # Each foot lifts carrying less than the limit, unless the wait for it ran out.
    assert np.mean(handed <= cfg.execution.liftoff_max_n + 0.5) > 0.8
    assert np.median(handed) < 0.5 * np.median(abrupt)


def test_load_balancing_lowers_the_diagonal_that_carries_too_little():
    ctrl, est = _started(WalkConfig(), 0.2)  # in the first shift, all four feet down
    assert ctrl.state.plan.swing_at(ctrl.state.t_plan)[0] is None
    f = np.zeros((4, 3))
    f[[0, 3], 2] = 14.5  # FL and BR carry everything
    diagonal = dataclasses.replace(est, f_W_feet=f)
    four = np.ones(4, dtype=bool)
    cfg, s = ctrl.config, ctrl.state
    p_des, R_des = s.plan.body_pose(s.t_plan)
    cog_xy = (p_des + R_des @ cog_B(s.q_prev))[:2]
    weight_n = LITTLEDOG.total_mass_kg * 9.81
    for _ in range(200):
        w = loads.load_weights(s, s.plan, four, cfg)
        loads.balance_loads(s, diagonal, four, w, cog_xy, cfg, weight_n)
    cap = ctrl.config.execution.load_level_max_m
    np.testing.assert_allclose(ctrl.state.level_m, [-cap, cap, cap, -cap])  # FR, BL down
    three = np.array([True, False, True, True])
    w = loads.load_weights(s, s.plan, three, cfg)
    loads.balance_loads(s, diagonal, three, w, cog_xy, cfg, weight_n)
    assert ctrl.state.level_m[1] == 0.0  # a lifted foot keeps no offset


def test_the_body_pose_settings_reach_both_planners():
    cfg = WalkConfig.of(body_height_m=0.145, tilt_gain=0.5, shift_speed_m_s=0.07, route="straight")
    planner = WalkController(cfg, FLAT).planner
    for stance in (planner.footsteps.config.stance, planner.cog_config.stance):
        assert (stance.body_height_m, stance.tilt_gain) == (0.145, 0.5)
    assert planner.cog_config.shift_speed_m_s == 0.07


def _held_errors(config: WalkConfig, t_s: float) -> tuple[np.ndarray, np.ndarray]:
    """How far each touching stance foot is, each cycle, from where the controller holds it,
    and from where it came down (what a foothold held fixed would be)."""
    sim, ctrl, est = _walker(config)
    rolling, fixed = [], []
    down_at: dict[int, np.ndarray] = {}
    for _ in range(int(t_s / 0.01)):
        est = sim.cycle(ctrl(est))
        k, _ = ctrl.state.plan.swing_at(ctrl.state.t_plan)
        moving = ctrl.state.plan.legs[k] if k is not None else None
        feet = sim.physics.foot_positions_W()
        for leg in range(4):
            if leg != moving and est.contact[leg]:
                down_at.setdefault(leg, ctrl.state.stance_W[leg].copy())
                rolling.append(np.linalg.norm((feet[leg] - ctrl.state.stance_W[leg])[:2]))
                fixed.append(np.linalg.norm((feet[leg] - down_at[leg])[:2]))
            else:
                down_at.pop(leg, None)
    return np.array(rolling), np.array(fixed)


def test_held_stance_feet_roll_with_their_balls():
    """A ball foot rolls as its lower leg turns; held where it came down, the controller's
    foothold would soon be a centimetre off the real one."""
    rolling, fixed = _held_errors(WalkConfig(), 6.0)
    assert np.percentile(fixed, 95) > 0.007
    assert np.percentile(rolling, 95) < 0.6 * np.percentile(fixed, 95)


def _swing_end_heights(config: WalkConfig, t_s: float) -> tuple[np.ndarray, WalkController]:
    """How far above its planned foothold each moving foot really is as its swing's time is
    up (the foot not yet down), and the controller after `t_s`."""
    from roughdog.terrain.courses import CourseSpec, load_course

    sim, ctrl, est = _walker(config, load_course(CourseSpec("rocks", 6.4, 0, "A")), "hw")
    heights, last = [], None
    for _ in range(int(t_s / 0.01)):
        plan, (k, tau) = ctrl.state.plan, ctrl.state.plan.swing_at(ctrl.state.t_plan)
        if (
            k is not None
            and plan.kind == "walk"
            and plan.legs[k] not in ctrl.state.touched
            and tau + 0.01 >= plan.swings[k].duration
            and last != (id(plan), k)
        ):
            last = (id(plan), k)
            heights.append(sim.physics.foot_positions_W()[plan.legs[k], 2] - plan.targets_W[k][2])
        est = sim.cycle(ctrl(est))
    return np.array(heights), ctrl


def test_a_swing_lead_makes_up_for_the_servo_lag():
    """The hw servos lag a swing's descent onto a rock, so a foot commanded along its plan is
    still well above its foothold when the swing's time is up, and the plan waits while it is
    lowered; commanded ahead of the plan, it is nearly there."""
    plain, plain_ctrl = _swing_end_heights(WalkConfig.of(swing_lead_s=0.0), 14.0)
    led, led_ctrl = _swing_end_heights(WalkConfig.of(swing_lead_s=0.08), 14.0)
    assert len(plain) > 10 and len(led) > 10
    assert np.median(plain) > 0.01
    assert np.median(led) < 0.4 * np.median(plain)
    # The controller's own account of its time agrees: without the lead, more of it goes on
    # lowering feet whose swing is over.
    for ctrl in (plain_ctrl, led_ctrl):
        assert sum(ctrl.state.time_s.values()) == pytest.approx(14.0, abs=0.011)
    late = "late touchdown"
    assert plain_ctrl.state.time_s[late] > 1.5 * led_ctrl.state.time_s[late] > 0.0


def _touch(ctrl, est, offset_W: np.ndarray, ticks: int = 2):
    """Feed `ticks` estimates with the swinging foot pressed on the ground at its foothold
    plus `offset_W`; the number of touchdowns the controller counted meanwhile."""
    k, _ = ctrl.state.plan.swing_at(ctrl.state.t_plan)
    leg = ctrl.state.plan.legs[k]
    feet, contact, f = est.p_W_feet.copy(), est.contact.copy(), est.f_W_feet.copy()
    feet[leg] = ctrl.state.plan.targets_W[k] + offset_W
    contact[leg] = True
    f[leg] = (0.0, 0.0, 5.0)
    before = ctrl.state.steps
    for _ in range(ticks):
        ctrl(dataclasses.replace(est, p_W_feet=feet, contact=contact, f_W_feet=f))
    return ctrl.state.steps - before


def test_contact_late_in_a_swing_ends_it_wherever_the_foot_is():
    """Past `early_touchdown_after` of a swing, two cycles of contact are its touchdown, at
    the foothold or 2.5 cm from it (on a rock's edge 2 cm above it, say); earlier, none is."""
    ctrl, est = _in_swing(WalkConfig(), phase=(0.7, 0.8))
    assert _touch(ctrl, est, np.array([0.015, 0.0, 0.02])) == 1
    ctrl, est = _in_swing(WalkConfig(), phase=(0.7, 0.8))
    assert _touch(ctrl, est, np.zeros(3)) == 1
    ctrl, est = _in_swing(WalkConfig(), phase=(0.1, 0.3))
    assert _touch(ctrl, est, np.zeros(3)) == 0


def test_a_re_placed_foot_steps_under_the_feet_rather_than_ahead():
    # A support foot that found no ground is stepped again before the walk goes on: to its
    # spot under the feet's present centre, not a stride ahead as in the walk.
    ctrl, est = _started(WalkConfig(), t_s=2.0)
    recovery.replace_foot(ctrl.state, ctrl.planner, est, 2)  # BL
    assert ctrl.state.plan.kind == "repair" and ctrl.state.plan.legs == (2,)
    target = ctrl.state.plan.targets_W[0]
    centre_x = ctrl.state.stance_W[:, 0].mean()
    home_x = home_offsets_B()[2, 0]  # BL's place relative to the feet's centre (yaw ~ 0)
    assert abs(target[0] - (centre_x + home_x)) < 0.045  # within the search box, not a
    # stride (8 cm) ahead
