"""The gait selector: its options, its rules on known ground, and a run the rules keep walking
that is the walk's own, cycle for cycle."""

import dataclasses

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.control.gait import GaitConfig, GaitSelector
from roughdog.control.registry import make_behaviour_config
from roughdog.control.telemetry import Telemetry, merged
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.controller import WalkController
from roughdog.experiments.trial import TrialConfig, run_trial
from roughdog.planning.stance import home_offsets_B
from roughdog.sim.simulator import Simulator
from roughdog.terrain import HeightMap, make_course


def stance_at(course, x_m: float) -> np.ndarray:
    """The home stance (4, 3) centred at (x, 0), the feet on the ground."""
    xy = home_offsets_B()[:, :2] + [x_m, 0.0]
    return np.column_stack([xy, course.height(xy[:, 0], xy[:, 1])])


def test_options_name_the_rules_the_walk_and_the_trot_apart():
    cfg = make_behaviour_config(
        "auto", {"max_trot_risk": 0.2, "trot_step_s": 0.3, "alpha": 0.4, "route": "straight"}
    )
    assert cfg.rules.max_trot_risk == 0.2 and cfg.trot.step_s == 0.3
    assert cfg.walk.execution.alpha == 0.4
    assert cfg.walk.footsteps.route == "straight" and cfg.trot.route == "straight"  # shared
    flat = cfg.flat()
    assert flat["trot_step_s"] == 0.3 and flat["alpha"] == 0.4 and flat["max_trot_risk"] == 0.2


def test_each_maneuver_takes_its_options_by_its_name_and_they_identify_the_trial():
    """A maneuver's setting reaches the maneuver the selector hands over to, and a campaign
    trial run with it is not taken for one run with the default (its identity differs)."""
    options = {"barrier_cross_shift_s": 1.2, "gap_cross_reach_s": 1.0, "back_climb_swing_s": 0.9}
    cfg = make_behaviour_config("auto", options)
    assert (cfg.barrier_cross.shift_s, cfg.gap_cross.reach_s, cfg.back_climb.swing_s) == (
        1.2,
        1.0,
        0.9,
    )
    assert cfg.walk == WalkConfig() and cfg.rules == GaitConfig().rules
    course = make_course("barrier", height_m=0.108, seed=0, family="A")
    selector = GaitSelector(cfg, course)
    assert selector.behaviours["barrier_cross"].config.shift_s == 1.2
    assert selector.behaviours["gap_cross"].config.reach_s == 1.0
    assert selector.behaviours["back_climb"].config.swing_s == 0.9
    plain = TrialConfig("a", "auto", "hw").resolved()["config"]
    tuned = TrialConfig("a", "auto", "hw", options=(("barrier_cross_shift_s", 1.2),)).resolved()
    assert plain["barrier_cross_shift_s"] == 1.5 and tuned["config"]["barrier_cross_shift_s"] == 1.2
    assert {k for k in plain if plain[k] != tuned["config"][k]} == {"barrier_cross_shift_s"}


@pytest.mark.parametrize(
    "options, words",
    [
        ({"barrier_cross_shift_s": 0.0}, "barrier_cross_shift_s"),
        ({"gap_cross_nonsense": 1.0}, "unknown option"),
        ({"trot_nonsense": 1.0}, "unknown option"),
        ({"max_trot_risk": -1.0}, "max_trot_risk"),
        ({"max_trot_risk": 0.01, "resume_trot_risk": 0.02}, "resume_trot_risk"),
        ({"gait_model": "/nonexistent/model.json"}, "not a gait model"),
        ({"trot_step_s": 0.0}, "trot_step_s"),
    ],
)
def test_bad_options_are_refused_in_one_line(options, words):
    with pytest.raises(RoughdogError, match=words) as info:
        make_behaviour_config("auto", options)
    assert "\n" not in str(info.value)


def test_the_rules_walk_where_the_class_says_and_trot_on_smooth_ground():
    rocks = make_course("rocks", height_m=0.078, seed=0, family="A")
    flat = make_course("flat", height_m=0.05, seed=0, family="A")
    assert GaitSelector(GaitConfig(), rocks).choose(stance_at(rocks, 0.25), current=None) == "walk"
    assert GaitSelector(GaitConfig(), flat).choose(stance_at(flat, 1.0), current=None) == "trot"
    steps = make_course("steps", height_m=0.108, seed=0, family="A")  # walked even where flat
    assert GaitSelector(GaitConfig(), steps).choose(stance_at(steps, 0.25), current=None) == "walk"


def test_a_course_with_no_class_is_judged_by_its_ground_alone():
    mixed = make_course("mixed", height_m=0.078, seed=0, family="A")
    assert mixed.terrain_id == ""
    selector = GaitSelector(GaitConfig(), mixed)
    assert selector.choose(stance_at(mixed, 0.3), current=None) == "trot"  # the start platform
    x = mixed.x_m
    rocks = x[np.argmax(mixed.heights.max(axis=0))]  # the tallest rock's x
    assert selector.choose(stance_at(mixed, rocks), current="trot") == "walk"


@pytest.mark.parametrize(
    "terrain, height", [("gap", 0.042), ("barrier", 0.108), ("scaled_steps", 0.078)]
)
def test_with_no_class_the_trot_gives_way_to_the_walk_before_a_gap_a_wall_or_a_step(
    terrain, height
):
    """The trot's model knows rough ground, not gaps, walls and steps: on flat floor that the
    model would trot, a gap, a wall or a block's 2-3 cm step within two strides and a
    stopping distance (0.35 m) of the front feet means the walk; farther off, the trot."""
    course = dataclasses.replace(
        make_course(terrain, height_m=height, seed=0, family="A"), terrain_id=""
    )
    x_edge = float(course.x_m[np.argmax(np.abs(course.heights).max(axis=0) > 0.015)])
    selector = GaitSelector(GaitConfig(), course)
    front_x = home_offsets_B()[0, 0]
    near = stance_at(course, x_edge - front_x - 0.3)  # the front feet 30 cm short
    far = stance_at(course, x_edge - front_x - 0.45)
    assert selector.choose(near, current="trot") == "walk"
    assert selector.choose(far, current="trot") == "trot"


def test_the_walk_takes_over_from_a_trot_brought_to_rest_on_a_square_stance():
    """On a barrier board of no class the selector trots the flat approach, then, short of the
    wall, the trot squares its stance and stands before the walk starts from it."""
    course = dataclasses.replace(
        make_course("barrier", height_m=0.108, seed=1, family="A"), terrain_id=""
    )
    selector = GaitSelector(GaitConfig(), course)
    sim = Simulator(course, profile="hw", seed=0)
    est = sim.estimate()
    selector.reset(est)
    while selector.state.gait != "walk" and selector.state.t_s < 8.0:
        est = sim.cycle(selector(est))
    assert [g for _, g in selector.state.gaits] == ["trot", "walk"]
    assert selector.state.finished[0].time_by_phase_s["stopped"] > 0.0  # it stood first
    feet = est.p_W_feet[:, :2]
    off = feet - feet.mean(axis=0) - home_offsets_B()[:, :2]
    assert np.abs(off).max() < 0.012, off
    x_wall = float(course.x_m[np.argmax(course.heights.max(axis=0) > 0.05)])
    assert 0.2 < x_wall - feet[:2, 0].max() < 0.4  # short of the wall, by the rule's 35 cm


def test_where_the_rules_walk_the_run_is_the_walks_own():
    course = make_course("rocks", height_m=0.078, seed=1, family="A")
    runs = []
    for controller in (
        GaitSelector(GaitConfig(), course),
        WalkController(WalkConfig(), course),
    ):
        rollout = Simulator(course, profile="hw", seed=3).run(controller, time_limit_s=3.0)
        runs.append((rollout.qpos, controller.telemetry()))
    (q_auto, tel_auto), (q_walk, tel_walk) = runs
    np.testing.assert_array_equal(q_auto, q_walk)
    assert tel_auto.gaits == ((0.0, "walk"),) and tel_walk.gaits == ()
    assert tel_auto.steps == tel_walk.steps > 0


def test_accounts_of_gaits_in_turn_add_up():
    a = Telemetry(recoveries=1, steps=4, foot_tracking_error_m=0.01, time_by_phase_s={"swing": 1.0})
    b = Telemetry(
        recoveries=2, steps=12, foot_tracking_error_m=0.03, time_by_phase_s={"swing": 2.0}
    )
    m = merged([a, b], gaits=((0.0, "walk"), (5.0, "trot")))
    assert (m.recoveries, m.steps) == (3, 16)
    assert m.foot_tracking_error_m == pytest.approx((0.01 * 4 + 0.03 * 12) / 16)
    assert m.time_by_phase_s == {"swing": 3.0}
    assert list(m.gait_at([0.0, 4.99, 5.0, 9.0])) == ["walk", "walk", "trot", "trot"]
    assert m.stopped_for == ""


def test_a_stop_after_a_maneuver_gave_up_names_both_reasons():
    walk = Telemetry(stopped_for="needs a maneuver: a gap")
    cross = Telemetry(stopped_for="gap_cross: no statically stable pose")
    m = merged([walk, cross, walk], gaits=((0.0, "walk"), (5.0, "gap_cross"), (5.0, "walk")))
    assert m.stopped_for == "needs a maneuver: a gap; gap_cross: no statically stable pose"
    crossed = merged([walk, Telemetry(), Telemetry()], gaits=((0.0, "walk"),))
    assert crossed.stopped_for == "", "a stop the run got past is not its reason"


def _flat_with_rocks(x0_m: float, x1_m: float) -> HeightMap:
    """A flat course of no class but for a patch of 5 cm rocks over x in [x0, x1)."""
    rocks = make_course("rocks", height_m=0.05, seed=0, family="A")
    patch = (rocks.x_m >= x0_m) & (rocks.x_m < x1_m)
    heights = np.where(patch[None, :], rocks.heights, 0.0)
    return HeightMap(
        heights, rocks.resolution, rocks.origin, rocks.start, rocks.goal, terrain_id=""
    )


def test_it_walks_the_rough_patch_of_unclassed_ground_and_trots_on_at_step_boundaries():
    course = _flat_with_rocks(0.9, 1.2)
    selector = GaitSelector(GaitConfig(), course)
    run = run_trial(course, seed=0, config=TrialConfig("auto", "auto", "ideal"), record_cycles=True)
    gaits = [g for _, g in run.telemetry.gaits]
    assert run.result.success and gaits[:3] == ["trot", "walk", "trot"]
    switches = [
        i for i in range(1, len(run.cycles)) if run.cycles[i].gait != run.cycles[i - 1].gait
    ]
    assert len(switches) == len(gaits) - 1
    for i in switches:  # on four feet, where the last gait's step had ended
        assert run.rollout.contact[i - 1].all()
    walked = run.rollout.p_WB[[i for i, c in enumerate(run.cycles) if c.gait == "walk"], 0]
    assert walked.min() < 0.9 + 0.1 and walked.max() > 1.2 - 0.1  # the walk had the rocks
    assert (
        run.result.time_by_gait_s["trot"] > 0
        and selector.choose(stance_at(course, 0.4), current=None) == "trot"
    )


def test_from_a_trot_stance_the_walk_first_lifts_the_back_leg_with_the_roomier_triangle():
    from roughdog.control.gait import roomier_back_leg
    from roughdog.conventions import Leg

    flat = make_course("flat", height_m=0.05, seed=0)
    est = Simulator(flat, profile="ideal", seed=0).estimate()
    picks = []
    for ahead in ((Leg.FL, Leg.BR), (Leg.FR, Leg.BL)):  # one diagonal pair 4 cm ahead
        feet = stance_at(flat, 0.5)
        feet[[int(g) for g in ahead], 0] += 0.04
        picks.append(roomier_back_leg(dataclasses.replace(est, p_W_feet=feet)))
    # With FL and BR 4 cm ahead the feet's centre is 2 cm ahead of the FR-BL diagonal, so
    # inside FL-FR-BL (lift BR) and 2 cm behind the FL-BR one, outside FL-FR-BR (lift BL).
    assert picks == [int(Leg.BR), int(Leg.BL)]
    walk = WalkController(WalkConfig(), flat)
    state = walk.start(est, lift_first=int(Leg.BL))
    assert state.plan.legs[0] == int(Leg.BL)


def test_a_maneuver_stopped_resting_or_refused_ends_the_run_and_one_on_its_feet_walks_on():
    from roughdog.planning.obstacles import find_obstacle, start_before

    course = start_before(
        make_course("barrier", height_m=0.108, seed=0, family="A"), feet_clear_m=0.05
    )
    est = Simulator(course, profile="hw", seed=0).estimate()
    frames = GaitSelector(GaitConfig(), course).behaviours["barrier_cross"].script(est)
    wall = find_obstacle(course, course.start[:2], look_m=1.0)  # handed over for, so passed by
    past_s_m = float(course.direction @ wall.point(float(np.max(wall.far_s_m)), 0.0)) + 0.01
    resting = 1 + next(i for i, f in enumerate(frames) if f.rest)
    on_feet = 1 + next(i for i, f in enumerate(frames) if not f.rest)
    for held, ends in ((resting, True), (on_feet, False), (0, True)):
        selector = GaitSelector(GaitConfig(), course)
        state = selector.start(est)
        inner = selector.behaviours["barrier_cross"].start(est)
        inner.frames, inner.k, inner.finished = inner.frames[:held], held, True  # 0: refused
        inner.stopped_for = "barrier_cross: the BL foot did not land past the barrier"
        state.gait, state.inner, state.handled_s_m = "barrier_cross", inner, past_s_m
        selector.state = state
        state, _ = selector.step(state, est)
        if ends:
            assert state.gait == "barrier_cross" and selector.done
            assert selector.telemetry().stopped_for.startswith("barrier_cross: the BL foot")
        else:
            assert state.gait == "walk" and not selector.done


def test_a_maneuver_over_hands_straight_to_the_next_obstacles_maneuver(on_the_middle_block):
    """Off the middle block of scaled steps (the back climb over) the floor before the tallest
    block lies 4 cm ahead: the gap cross takes over at once, before the walk's first step
    could put the front feet down on that floor."""
    course, handled_s_m = on_the_middle_block
    est = Simulator(course, profile="hw", seed=0).estimate()
    selector = GaitSelector(GaitConfig(), course)
    state = selector.start(est)
    inner = selector.behaviours["back_climb"].start(est)  # no step ahead: no script ...
    inner.stopped_for, inner.finished = "", True  # ... but as if one had run through
    state.gait, state.inner, state.handled_s_m = "back_climb", inner, handled_s_m + 0.01
    selector.state = state
    state, _ = selector.step(state, est)
    assert state.gait == "gap_cross" and not selector.done
