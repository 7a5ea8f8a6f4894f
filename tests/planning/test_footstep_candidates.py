"""The body pose the footstep search assumes: raised where its trunk would pass too close
over the terrain, within its cap; the trunk's clearance it is raised by; and the knees that
the body, moving on over a planted foot, brings onto a wall."""

import dataclasses

import numpy as np
import pytest

from roughdog.conventions import Leg
from roughdog.planning.feasibility import knees_B, stance_checker, to_body, to_world
from roughdog.planning.footsteps import FootstepConfig, FootstepPlanner
from roughdog.planning.route import Route
from roughdog.planning.stance import home_feet_W
from roughdog.robot.params import LITTLEDOG
from roughdog.terrain import make_course

FLAT = make_course("flat", height_m=0.05, seed=0)
WALL_X0, WALL_X1, WALL_Z = 0.60, 0.63, 0.078


def _with_wall(course=FLAT):
    X = np.broadcast_to(course.x_m[None, :], course.heights.shape)
    return course.with_heights(np.where((X >= WALL_X0) & (X < WALL_X1), WALL_Z, 0.0))


def _stance(course, centre_x: float) -> np.ndarray:
    feet = home_feet_W(np.array([centre_x, 0.0]), 0.0, 0.0)
    feet[:, 2] = course.height(feet[:, 0], feet[:, 1]) + LITTLEDOG.foot_radius_m
    return feet


def _planner(course, **options) -> FootstepPlanner:
    config = dataclasses.replace(FootstepConfig(), d_body_m=0.08, **options)
    return FootstepPlanner(course, Route.straight(course), config=config)


def test_the_body_is_raised_over_a_barrier_under_its_trunk_and_no_more_than_the_cap():
    wall = _with_wall()
    feet = _stance(wall, 0.615)[None]  # the trunk right over the wall
    checker = stance_checker()
    p0, R0 = _planner(wall, max_trunk_lift_m=0.0).body_poses(feet, 0.0)
    lifted = _planner(wall, max_trunk_lift_m=0.05, trunk_clearance_m=0.03)
    p1, R1 = lifted.body_poses(feet, 0.0)
    np.testing.assert_array_equal(R1, R0)
    assert checker.trunk_gap_m(wall, p0, R0)[0] < 0.03
    assert checker.trunk_gap_m(wall, p1, R1)[0] == pytest.approx(0.03)
    capped = _planner(wall, max_trunk_lift_m=0.005, trunk_clearance_m=0.03)
    assert capped.body_poses(feet, 0.0)[0][0, 2] == pytest.approx(p0[0, 2] + 0.005)
    on_flat = _stance(FLAT, 0.615)[None]
    np.testing.assert_array_equal(
        _planner(FLAT, max_trunk_lift_m=0.05, trunk_clearance_m=0.03).body_poses(on_flat, 0.0)[0],
        _planner(FLAT, max_trunk_lift_m=0.0).body_poses(on_flat, 0.0)[0],
    )


def test_the_trunk_gap_is_the_lowest_bottom_point_over_the_dilated_terrain():
    wall = _with_wall()
    checker = stance_checker()
    p = np.array([[0.615, 0.0, 0.12]])
    R = np.eye(3)[None]
    hz = LITTLEDOG.body_box_half_m[2]
    assert checker.trunk_gap_m(wall, p, R)[0] == pytest.approx(0.12 - hz - WALL_Z, abs=1e-9)
    away = np.array([[0.40, 0.0, 0.12]])  # the wall 9 cm beyond the trunk's nose
    assert checker.trunk_gap_m(wall, away, R)[0] == pytest.approx(0.12 - hz, abs=1e-9)


def test_a_back_knee_that_the_body_moving_on_brings_onto_a_wall_is_a_collision():
    # Back feet 4.7 cm before a 7.8 cm wall: clear in the pose over their stance, but the hind
    # knees point forward, and with the body 5 cm further on they come over the wall.
    wall = _with_wall()
    feet = _stance(wall, 0.62)[None]
    checker = stance_checker()
    p, R = _planner(wall).body_poses(feet, 0.0)
    on = p + np.array([0.05, 0.0, 0.0])
    back = [2, 3]
    assert not checker.legs_collide_B(wall, p, R, to_body(p, R, feet), legs=back)[0]
    assert checker.legs_collide_B(wall, on, R, to_body(on, R, feet), legs=back)[0]
    knee_W = to_world(on, R, knees_B(to_body(on, R, feet)))[0, 2]
    assert WALL_X0 <= knee_W[0] < WALL_X1 + LITTLEDOG.shin_capsule_radius_m
    assert knee_W[2] < WALL_Z + LITTLEDOG.shin_capsule_radius_m
    assert not checker.legs_collide_B(FLAT, on, R, to_body(on, R, feet), legs=back)[0]


def test_the_stance_travel_check_takes_only_footholds_whose_knee_the_body_brings_onto_a_wall():
    wall = _with_wall()
    feet = _stance(wall, 0.52)  # BL's box runs 1-4 cm to 8 cm short of the wall
    plain = _planner(wall).evaluate(feet, Leg.BL)
    travel = _planner(wall, stance_travel_m=0.1).evaluate(feet, Leg.BL)
    np.testing.assert_array_equal(travel.p_W, plain.p_W)
    lost = plain.feasible & ~travel.feasible
    assert lost.any() and not (travel.feasible & ~plain.feasible).any()
    # What was lost: each, with the body over the stance after the step moved on 10 cm,
    # has BL's knee or shin on the wall.
    stances = np.repeat(feet[None], int(lost.sum()), axis=0)
    stances[:, int(Leg.BL)] = plain.p_W[lost]
    p, R = _planner(wall).body_poses(stances, 0.0)
    on = p + np.array([0.1, 0.0, 0.0])
    assert (
        stance_checker()
        .legs_collide_B(wall, on, R, to_body(on, R, stances), legs=[int(Leg.BL)])
        .all()
    )
    flat = _planner(FLAT, stance_travel_m=0.1).evaluate(_stance(FLAT, 0.52), Leg.BL)
    np.testing.assert_array_equal(
        flat.feasible, _planner(FLAT).evaluate(_stance(FLAT, 0.52), Leg.BL).feasible
    )
