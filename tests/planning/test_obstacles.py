"""The obstacle ahead, read from generated boards whose geometry is known."""

import numpy as np
import pytest

from roughdog.planning.obstacles import find_obstacle, squared, start_before
from roughdog.terrain.boards import BARRIER_THICKNESS_M, GAP_WIDTH_M
from roughdog.terrain.generators import make_course


def _ahead(course):
    return find_obstacle(course, course.start[:2], look_m=1.6)


def test_gap_width_and_landing():
    c = make_course("gap", height_m=0.042, seed=0, family="A")
    o = _ahead(c)
    assert o.kind == "gap"
    assert o.width_m == pytest.approx(GAP_WIDTH_M, abs=0.011)
    assert o.rise_m == pytest.approx(0.042, abs=1e-6)
    # the near edge is where the ground drops (the map says so)
    x_edge = o.point(o.near_s_m[0], 0.0)[0]
    assert c.height(x_edge - 0.01, 0.0) == pytest.approx(0.0)
    assert c.height(x_edge + 0.01, 0.0) < -0.1


def test_barrier_height_thickness_and_slant():
    o = _ahead(make_course("barrier", height_m=0.108, seed=1, family="A"))
    assert o.kind == "barrier"
    assert o.top_z_m - o.near_z_m == pytest.approx(0.108)
    assert o.width_m == pytest.approx(BARRIER_THICKNESS_M, abs=0.011)
    assert o.yaw_rad == pytest.approx(0.0, abs=1e-9)
    slanted = _ahead(make_course("barrier", height_m=0.108, seed=1, family="A", shape="slanted"))
    assert slanted.kind == "barrier" and abs(slanted.yaw_rad) > 0.05


def test_a_slanted_barrier_read_square_to_it_lies_across_its_normal():
    """Oracle: the beam's long axis from its cells (principal axis of their centres)."""
    c = make_course("barrier", height_m=0.108, seed=1, family="A", shape="slanted")
    ob = _ahead(c)
    X, Y = np.meshgrid(c.x_m, c.y_m)
    top = np.asarray(c.heights) > 0.05
    xy = np.column_stack([X[top], Y[top]])
    _, _, vt = np.linalg.svd(xy - xy.mean(axis=0), full_matrices=False)
    normal = np.array([vt[0, 1], -vt[0, 0]]) * np.sign(vt[0, 1])  # across the long axis, +x
    sq = squared(c, ob, look_m=1.6)
    assert sq.kind == "barrier"
    turned = np.arccos(np.clip(sq.direction @ normal, -1.0, 1.0))
    assert turned < 0.02 < abs(float(np.arccos(ob.direction @ normal)))
    one_cell = np.arctan2(c.resolution, sq.lines_m[1] - sq.lines_m[2])
    assert abs(sq.yaw_rad) <= one_cell + 1e-9 < abs(ob.yaw_rad)
    assert sq.width_m < ob.width_m  # across the beam, not along the course
    straight = _ahead(make_course("barrier", height_m=0.108, seed=1, family="A"))
    again = squared(
        make_course("barrier", height_m=0.108, seed=1, family="A"), straight, look_m=1.6
    )
    np.testing.assert_allclose(again.direction, straight.direction)


def test_step_up_and_nothing_on_flat():
    o = _ahead(make_course("scaled_steps", height_m=0.108, seed=0, family="A"))
    assert o.kind == "step_up" and o.rise_m > 0.05
    assert _ahead(make_course("flat", height_m=0.05, seed=0)) is None


def test_start_before_puts_the_front_feet_short_of_the_edge():
    c = start_before(make_course("barrier", height_m=0.078, seed=2, family="A"), feet_clear_m=0.04)
    o = find_obstacle(c, c.start[:2], look_m=0.5)
    assert o.kind == "barrier"
    assert np.min(o.near_s_m) == pytest.approx(0.0667 + 0.04, abs=0.006)
