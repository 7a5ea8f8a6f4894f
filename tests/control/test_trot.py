"""The trot: it crosses flat ground fast under `hw`, its pairs are diagonal and alternate, its
footholds lie on the terrain, its arcs clear what lies under them, it slows down on rough
ground, it stops on four feet when it fails and says so, a seed fixes the run, and bad options
are refused in one line."""

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.control.registry import get_behaviour, make_behaviour_config
from roughdog.control.trot import TrotConfig, TrotController, TrotPhase
from roughdog.control.trot.arcs import BodyLine, arc_over
from roughdog.control.trot.cadence import choose, ground_ahead, roughness_m
from roughdog.control.trot.planner import TrotPlanner
from roughdog.conventions import TROT_PAIRS
from roughdog.experiments.trial import TrialConfig, run_trial
from roughdog.planning.stance import home_offsets_B
from roughdog.robot.params import LITTLEDOG
from roughdog.sim.simulator import Outcome, Simulator
from roughdog.terrain import make_course

FLAT = make_course("flat", height_m=0.05, seed=0, family="B")
ROCKS = make_course("rocks", height_m=0.06, seed=0)


def stance_at(course, x_m: float) -> np.ndarray:
    """The home stance (4, 3) centred at (x, 0), foot centres on the ground."""
    xy = home_offsets_B()[:, :2] + [x_m, 0.0]
    return np.column_stack([xy, course.height(xy[:, 0], xy[:, 1]) + LITTLEDOG.foot_radius_m])


@pytest.fixture(scope="module")
def flat_trot():
    return run_trial(FLAT, seed=3, config=TrialConfig("trot", "trot", "hw", time_limit_s=12.0))


def test_it_is_a_registered_behaviour_that_crosses():
    reg = get_behaviour("trot")
    assert reg.config_cls is TrotConfig and reg.crosses
    assert make_behaviour_config("trot", {"step_s": 0.15}) == TrotConfig(step_s=0.15)


def test_trots_across_flat_ground_under_hw_fast(flat_trot):
    r, tel = flat_trot.result, flat_trot.telemetry
    assert r.success and r.recoveries == 0 and not tel.stopped_for
    # 40 trial seeds measured 30.5 to 35 cm/s (mean 33.4); the bound leaves margin.
    assert r.speed_cm_s > 27.0
    assert sum(tel.time_by_phase_s.values()) == pytest.approx(r.time_s, abs=0.011)
    assert tel.time_by_phase_s["stop"] == tel.time_by_phase_s["stopped"] == 0.0
    assert r.steps >= 60  # two feet a pair step, about 6 cm of progress each
    # Where the feet came down: on the ground, within a few cm of what was planned.
    done = tel.footholds_executed_W
    ground = FLAT.height(done[:, 0], done[:, 1]) + LITTLEDOG.foot_radius_m
    assert np.abs(done[:, 2] - ground).max() < 0.005
    assert r.foot_tracking_error_cm < 5.0


def test_pairs_are_diagonal_and_alternate_and_footholds_lie_on_the_terrain():
    planner = TrotPlanner(ROCKS, TrotConfig())
    feet = stance_at(ROCKS, float(ROCKS.start[0]))
    pose = planner.pose_over(feet)
    for k in range(8):
        step = planner.pair_step(feet, k, pose)
        assert step is not None and step.kind == "trot"
        assert step.legs == tuple(int(g) for g in TROT_PAIRS[k % 2])
        on = ROCKS.height(step.targets_W[:, 0], step.targets_W[:, 1]) + LITTLEDOG.foot_radius_m
        np.testing.assert_allclose(step.targets_W[:, 2], on - TrotConfig().preload_m, atol=1e-9)
        # The body ends over the step centre (the mean of the four footholds after it), in
        # the pose the footstep search assumed there (tilted with the feet, raised over rocks).
        p_end, R_end = step.body.pose(step.duration_s)
        p_over, R_over = planner.pose_over(step.feet_end_W)
        np.testing.assert_allclose(p_end, p_over, atol=1e-12)
        np.testing.assert_allclose(R_end, R_over, atol=1e-12)
        centre = step.feet_end_W.mean(axis=0)
        assert np.linalg.norm(p_end[:2] - centre[:2]) < 0.045  # 12 cm up, tilted <= 0.35 rad
        feet, pose = step.feet_end_W, step.body.pose(step.duration_s)
    assert feet[:, 0].mean() > ROCKS.start[0] + 0.1  # it went forward


def test_arcs_leave_and_land_vertically_and_clear_the_ground_under_them():
    course = make_course("barrier", height_m=0.04, seed=0)
    x_wall = float(course.x_m[np.argmax(course.heights[course.ny // 2])])
    p0 = np.array([x_wall - 0.06, 0.0, LITTLEDOG.foot_radius_m])
    p1 = np.array([x_wall + 0.06, 0.0, LITTLEDOG.foot_radius_m])
    arc = arc_over(
        course, p0, p1, 0.2, height_m=0.02, clearance_m=0.01, max_height_m=0.1, foot_radius_m=0.0103
    )
    np.testing.assert_allclose(arc.position(0.0), p0, atol=1e-12)
    np.testing.assert_allclose(arc.position(0.2), p1, atol=1e-12)
    for t in (0.0, 0.2):
        v = arc.velocity(t)
        assert abs(v[0]) < 1e-9 and abs(v[2]) > 0.1  # straight up, straight down
    mid = arc.position(0.1)
    assert mid[2] - LITTLEDOG.foot_radius_m >= course.height(mid[0], mid[1]) + 0.01 - 1e-9


def test_a_body_stop_leaves_at_its_speed_and_comes_to_rest():
    R = np.eye(3)
    line = BodyLine(np.zeros(3), R, np.array([0.05, 0.0, 0.0]), R, 0.4, np.array([0.3, 0, 0]))
    eps = 1e-4
    v_start = (line.pose(eps)[0] - line.pose(0.0)[0]) / eps
    v_end = (line.pose(0.4)[0] - line.pose(0.4 - eps)[0]) / eps
    assert v_start[0] == pytest.approx(0.3, abs=1e-3) and abs(v_end[0]) < 1e-3


def test_rough_ground_gets_a_shorter_slower_step_than_slopes_and_ditches():
    cfg = TrotConfig()
    route = TrotPlanner(FLAT, cfg).route
    home = home_offsets_B()[:, :2]
    flat = roughness_m(FLAT, route, stance_at(FLAT, 0.3), home, 0.1)
    tilted = FLAT.with_heights(0.2 * FLAT.heights + 0.25 * (FLAT.x_m[None, :] - 0.2))
    slope = roughness_m(tilted, route, stance_at(tilted, 0.3), home, 0.1)
    rough = roughness_m(ROCKS, route, stance_at(ROCKS, 0.6), home, 0.1)
    assert flat < 1e-9 and slope < 1e-6 and rough > 0.02
    # A side slope, its twisted blend-in and a V-ditch are smooth, each foot on its own plane;
    # the side slope is the rise across the route under the feet.
    for terrain, x, side in (
        ("side_slope", 1.0, 0.27),
        ("side_slope", 0.65, None),
        ("v_ditch", 1.0, 0.34),
    ):
        course = make_course(terrain, height_m=0.108, seed=0)
        r, s = ground_ahead(course, route, stance_at(course, x), home, 0.1)
        assert r < cfg.smooth_height_m
        if side is not None:
            assert s == pytest.approx(side, abs=0.02)
    fast, slow = choose(cfg, flat), choose(cfg, rough)
    assert (fast.d_body_m, fast.step_s) == (cfg.d_body_m, cfg.step_s)
    assert slow.d_body_m < fast.d_body_m and slow.step_s > fast.step_s
    assert slow.swing_s == pytest.approx(cfg.swing_fraction * slow.step_s)


def test_a_foot_landed_short_is_held_where_it_landed_on_a_side_slope_only():
    # Near its foothold on level ground a foot counts as on it (steps stay long and even);
    # across a slope the errors would add up and tip the body, so it stands where it landed.
    held = {}
    for terrain in ("flat", "side_slope"):
        course = make_course(terrain, height_m=0.108, seed=0)
        ctrl = TrotController(TrotConfig(), course)
        feet = stance_at(course, 1.0)
        step = ctrl.planner.pair_step(feet, 0, ctrl.planner.pose_over(feet))
        state = ctrl.start(Simulator(course, profile="ideal", seed=0).estimate())
        state.begin(step)
        leg, target = step.legs[0], step.targets_W[0]
        landed = target - [0.02, 0.0, 0.0]
        est = Simulator(course, profile="ideal", seed=0).estimate()
        est.p_W_feet[leg] = landed
        est.contact[leg] = True
        ctrl._touchdown(state, est, leg)
        held[terrain] = (state.stance_W[leg][:2], target[:2], landed[:2])
    at, planned, _ = held["flat"]
    np.testing.assert_allclose(at, planned)
    at, _, short = held["side_slope"]
    np.testing.assert_allclose(at, short)


def test_a_failing_trot_stops_on_four_feet_and_asks_to_hand_over():
    # Any tilt counts as a failure here, and it stays stopped: the run ends by itself.
    cfg = make_behaviour_config("trot", {"max_tilt_deg": 1.0, "resume_s": 0.0})
    ctrl = TrotController(cfg, FLAT)
    sim = Simulator(FLAT, profile="hw", seed=0)
    r = sim.run(ctrl, time_limit_s=5.0)
    s = ctrl.state
    assert r.outcome is Outcome.DONE and ctrl.done
    assert s.handover_wanted and s.stopped_for.startswith("trot stopped: body tilted")
    assert s.phase is TrotPhase.STOPPED and s.stops == 1
    assert r.contact[-10:].all()  # on four feet, and standing still
    assert np.linalg.norm(r.p_WB[-1] - r.p_WB[-10]) < 0.002
    assert ctrl.can_hand_over(s, sim.estimate())
    assert ctrl.telemetry().stopped_for == s.stopped_for


def _trotting_on_flat(seconds: float):
    """(controller, simulator, estimate) after `seconds` of trotting on flat ground (`hw`)."""
    ctrl = TrotController(TrotConfig(), FLAT)
    sim = Simulator(FLAT, profile="hw", seed=0)
    est = sim.estimate()
    ctrl.reset(est)
    for _ in range(round(seconds * 100)):
        est = sim.cycle(ctrl(est))
    return ctrl, sim, est


def test_brought_to_rest_it_stands_on_four_feet_without_counting_a_failure():
    ctrl, sim, est = _trotting_on_flat(1.5)
    x_asked = est.p_WB[0]
    ctrl.come_to_rest(ctrl.state, est)
    for _ in range(60):  # its stop (0.4 s) and a little standing
        est = sim.cycle(ctrl(est))
    s = ctrl.state
    assert s.phase is TrotPhase.STOPPED and s.stops == 0 and not s.handover_wanted
    assert est.contact.all() and ctrl.can_hand_over(s, est)
    assert np.linalg.norm(est.v_WB[:2]) < 0.05 and est.p_WB[0] - x_asked < 0.12


def test_brought_to_rest_at_a_pair_steps_start_it_stands_square():
    """The pair about to move lands on its home spots about the other pair's centre, so the
    stance it stands on is the home rectangle, not one pair half a stride ahead."""
    ctrl, sim, est = _trotting_on_flat(1.5)
    s = ctrl.state
    while not (s.step.kind == "trot" and s.t_step == 0.0):
        est = sim.cycle(ctrl(est))
    skew = s.stance_W[:, :2] - s.stance_W[:, :2].mean(axis=0) - home_offsets_B()[:, :2]
    ctrl.come_to_rest(s, est)
    for _ in range(80):  # the squaring pair step, the stop, a little standing
        est = sim.cycle(ctrl(est))
    assert s.phase is TrotPhase.STOPPED and s.squared and s.stops == 0
    assert est.contact.all() and ctrl.at_rest(s) and ctrl.can_hand_over(s, est)
    feet = est.p_W_feet[:, :2]
    off = feet - feet.mean(axis=0) - home_offsets_B()[:, :2]
    assert np.abs(skew[:, 0]).max() > 0.02  # a pair was well ahead before
    assert np.abs(off).max() < 0.012, off


def test_it_can_hand_over_only_at_a_pair_boundary_on_four_feet():
    ctrl = TrotController(TrotConfig(), FLAT)
    sim = Simulator(FLAT, profile="ideal", seed=0)
    est = sim.estimate()
    ctrl.reset(est)
    boundaries = 0
    for _ in range(60):
        if ctrl.can_hand_over(ctrl.state, est):
            boundaries += 1
            assert ctrl.state.t_step == 0.0 and est.contact.all()
        est = sim.cycle(ctrl(est))
    assert boundaries >= 3


def test_a_seed_fixes_the_run():
    def run():
        sim = Simulator(FLAT, profile="hw", seed=5)
        return sim.run(TrotController(TrotConfig(), FLAT), time_limit_s=1.5)

    a, b = run(), run()
    np.testing.assert_array_equal(a.p_WB, b.p_WB)
    np.testing.assert_array_equal(a.q_des, b.q_des)


@pytest.mark.parametrize(
    "options, message",
    [
        ({"wobble": 1}, "unknown option(s) 'wobble' for behaviour 'trot'"),
        ({"step_s": "fast"}, "option 'step_s' of 'trot' must be a number"),
        ({"step_s": 0.01}, "option 'step_s' of 'trot' must be in [0.08, 2]"),
        ({"top_k": 2.5}, "option 'top_k' of 'trot' must be an integer"),
        ({"velocity_setpoints": 1}, "option 'velocity_setpoints' of 'trot' must be true or false"),
        ({"route": "zigzag"}, "route 'zigzag' unknown; known: value, straight"),
        ({"rough_height_m": 0.001}, "rough_height_m (0.001) must exceed smooth_height_m"),
        ({"swing_height_m": 0.09}, "max_swing_height_m (0.08) must be at least swing_height_m"),
    ],
)
def test_bad_options_are_refused_in_one_line(options, message):
    with pytest.raises(RoughdogError) as err:
        make_behaviour_config("trot", options)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_every_number_has_a_range():
    cfg = TrotConfig()
    for name, value in vars(cfg).items():
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            assert name in TrotConfig.RANGES, name
