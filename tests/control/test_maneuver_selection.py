"""Which maneuver the selector triggers: by obstacle, by class, and not at all when off."""

import dataclasses

import numpy as np

from roughdog.control.maneuvers.selection import ManeuverRules, maneuver_for
from roughdog.planning.obstacles import start_before
from roughdog.robot.kinematics import feet_positions_B
from roughdog.robot.params import LITTLEDOG
from roughdog.terrain.generators import make_course


def _feet_at_start(course):
    feet = feet_positions_B(LITTLEDOG.q_home_all)
    feet[:, :2] += course.start[:2]
    return feet


def _choice(course, **rules):
    found = maneuver_for(course, _feet_at_start(course), ManeuverRules(**rules))
    return None if found is None else found[0]


def test_each_obstacle_its_maneuver():
    gap = start_before(make_course("gap", height_m=0.042, seed=0, family="A"))
    wall = start_before(make_course("barrier", height_m=0.108, seed=0, family="A"))
    assert _choice(gap) == "gap_cross"
    assert _choice(wall) == "barrier_cross"
    assert _choice(wall, maneuvers=False) is None
    for h_m, name in ((0.04, None), (0.064, None), (0.078, "barrier_cross")):
        wall = start_before(make_course("barrier", height_m=h_m, seed=0, family="A"))
        assert _choice(wall) == name, h_m  # the walk steps over the low ones


def test_a_tall_step_up_calls_for_the_back_climb_and_a_low_one_for_none():
    blocks = start_before(make_course("scaled_steps", height_m=0.065, seed=0, family="A"))
    assert _choice(blocks) == "back_climb"  # the 6.5 cm block (the jump is not chosen)
    assert _choice(blocks, step_min_m=0.07) is None  # the walk climbs it


def test_a_known_class_counts_its_own_obstacles_only():
    wall = start_before(make_course("barrier", height_m=0.108, seed=0, family="A"))
    as_rocks = dataclasses.replace(wall, terrain_id="rocks")
    unclassed = dataclasses.replace(wall, terrain_id="")
    assert _choice(as_rocks) is None
    assert _choice(unclassed) == "barrier_cross"


def test_far_obstacles_and_handled_ones_are_passed_by():
    gap = make_course("gap", height_m=0.042, seed=0, family="A")
    assert _choice(gap) is None  # the gap is far from the start
    near = start_before(gap)
    past = float(near.goal[0])
    assert maneuver_for(near, _feet_at_start(near), ManeuverRules(), after_s_m=past) is None
    assert np.isfinite(past)


def test_a_maneuver_refused_at_its_obstacle_stops_the_run_there_instead_of_walking_on():
    """A 5-9 cm beam is beyond the barrier cross's reach: the run ends stopped before it,
    naming why, rather than the walk going on into a barrier it cannot take."""
    from roughdog.experiments.trial import TrialConfig, run_trial
    from roughdog.planning.obstacles import start_before

    beam = make_course("barrier", height_m=0.108, seed=1, family="B", shape="slanted")
    config = TrialConfig.from_dict("auto", {"gait": "auto", "profile": "hw", "time_limit_s": 60.0})
    r = run_trial(start_before(beam, feet_clear_m=0.1), seed=0, config=config).result
    assert r.outcome == "stopped" and not r.fell
    assert r.stopped_for.startswith("barrier_cross: ") and "reach" in r.stopped_for
    assert "barrier_cross" in r.time_by_gait_s and r.time_s < 5.0


def test_on_a_course_of_no_class_rocks_and_logs_call_for_no_maneuver():
    """Every rock or log that reads as a barrier or a step up on the centre line, all along
    the course: the unclassed selector passes them by (they do not span the path), while a
    wall still calls for the barrier cross."""
    for terrain in ("logs", "modular_rocks", "rocks"):
        for seed in range(3):
            c = dataclasses.replace(
                make_course(terrain, height_m=0.108, seed=seed, family="A"), terrain_id=""
            )
            feet = _feet_at_start(c)
            for dx in np.arange(0.0, 1.4, 0.02):
                shifted = feet + np.array([dx, 0.0, 0.0])
                assert maneuver_for(c, shifted, ManeuverRules()) is None, (terrain, seed, dx)
    wall = start_before(make_course("barrier", height_m=0.108, seed=0, family="A"))
    assert _choice(dataclasses.replace(wall, terrain_id="")) == "barrier_cross"


def test_the_floor_between_two_blocks_calls_for_the_gap_cross(on_the_middle_block):
    course, _ = on_the_middle_block
    assert _choice(course) == "gap_cross"
