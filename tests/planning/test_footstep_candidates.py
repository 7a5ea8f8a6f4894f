"""The search box's footing rules: no spot with ground far below close by (a wall's top, a
gap's lip), none at a face's foot, never on ground steeper than the cap; and the body raised
where its trunk would pass too close over the terrain, within its cap."""

import dataclasses

import numpy as np
import pytest

from roughdog.conventions import Leg
from roughdog.planning.feasibility import stance_checker
from roughdog.planning.footsteps import FootstepConfig, FootstepPlanner
from roughdog.planning.route import Route
from roughdog.planning.stance import home_feet_W
from roughdog.robot.params import LITTLEDOG
from roughdog.terrain import make_course
from roughdog.terrain.features import compute_foothold_relief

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


def test_relief_is_the_fall_and_rise_of_the_ground_within_the_radius():
    rng = np.random.default_rng(0)
    h = rng.uniform(0.0, 0.1, (30, 40))
    drop, rise = compute_foothold_relief(h, 0.005, 0.012)
    j, i = 15, 20
    near = [
        h[j + dj, i + di]
        for dj in range(-3, 4)
        for di in range(-3, 4)
        if (dj * dj + di * di) * 0.005**2 <= 0.012**2 + 1e-12
    ]
    assert drop[j, i] == pytest.approx(h[j, i] - min(near))
    assert rise[j, i] == pytest.approx(max(near) - h[j, i])
    assert (drop >= 0).all() and (rise >= 0).all()


def test_no_foothold_on_a_narrow_wall_top_when_the_drop_is_limited():
    wall = _with_wall()
    leg = Leg.FL
    feet = _stance(wall, 0.50)  # FL's box about x = 0.50 + 0.08 + 0.067: over the wall
    free = _planner(wall).evaluate(feet, leg)
    on_top = (free.p_W[:, 0] >= WALL_X0) & (free.p_W[:, 0] < WALL_X1)
    assert on_top.any() and free.feasible[on_top].any()  # without the rule it may stand there
    ruled = _planner(wall, max_drop_m=0.02).evaluate(feet, leg)
    assert not ruled.feasible[on_top].any()
    cells = wall.nearest_cell(ruled.p_W[ruled.feasible, 0], ruled.p_W[ruled.feasible, 1])
    drop, _ = compute_foothold_relief(wall.heights, wall.resolution, 0.02)
    assert (drop[cells] <= 0.02).all()


def test_no_foothold_at_a_faces_foot_when_the_rise_is_limited():
    wall = _with_wall()
    feet = _stance(wall, 0.50)
    ruled = _planner(wall, max_drop_m=0.02, max_rise_m=0.02).evaluate(feet, Leg.FL)
    x = ruled.p_W[ruled.feasible, 0]
    assert x.size and np.all((x < WALL_X0 - 0.02 + 1e-9) | (x >= WALL_X1 + 0.02 - 0.005))


def test_the_slope_cap_holds_even_when_nothing_gentler_is_in_the_box():
    # Ground of 45 deg facets everywhere (2 cm ridges 4 cm apart): the 30 deg limit relaxes
    # to the gentlest spots of the box; a 40 deg cap leaves none.
    X = np.broadcast_to(FLAT.x_m[None, :], FLAT.heights.shape)
    ridges = FLAT.with_heights(0.02 * np.abs((X * 50.0) % 2.0 - 1.0))
    feet = _stance(ridges, 0.40)
    relaxed = _planner(ridges).evaluate(feet, Leg.FL)
    capped = _planner(ridges, slope_cap_deg=40.0).evaluate(feet, Leg.FL)
    assert relaxed.feasible.any() and not capped.feasible.any()


def test_the_body_is_raised_over_a_barrier_under_its_trunk_and_no_more_than_the_cap():
    wall = _with_wall()
    feet = _stance(wall, 0.615)[None]  # the trunk right over the wall
    checker = stance_checker()
    p0, R0 = _planner(wall).body_poses(feet, 0.0)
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
        _planner(FLAT).body_poses(on_flat, 0.0)[0],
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
