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


def _shaped(profile_m, *, half_width_m=1.0, x0_m=1.0):
    """A flat course with `profile_m(d)` (heights, d the distance past x0 along the course)
    raised across |y| < half_width_m."""
    c = make_course("flat", height_m=0.05, seed=0)
    X, Y = np.meshgrid(c.x_m, c.y_m)
    z = np.where(np.abs(Y) < half_width_m, profile_m(X - x0_m), 0.0)
    return c.with_heights(z)


def _read(course):
    return find_obstacle(course, np.array([0.9, 0.0]), look_m=0.3)


def test_walls_trenches_and_level_steps_span_the_path():
    wall = _read(_shaped(lambda d: np.where((d >= 0) & (d < 0.03), 0.108, 0.0)))
    trench = _read(_shaped(lambda d: np.where((d >= 0) & (d < 0.145), -0.2, 0.0)))
    step = _read(_shaped(lambda d: np.where(d >= 0, 0.08, 0.0)))
    assert (wall.kind, trench.kind, step.kind) == ("barrier", "gap", "step_up")
    assert wall.spans and trench.spans and step.spans
    for terrain, shape in (("barrier", "slanted"), ("gap", "slanted")):
        c = make_course(terrain, height_m=0.108, seed=3, family="B", shape=shape)
        assert _ahead(c).spans


def test_a_post_a_log_a_row_of_rocks_and_a_rough_top_do_not_span_the_path():
    """Each reads as a barrier or a step on the centre line: a post 6 cm wide (the side
    lines see flat ground), round logs (their flanks rise gradually), the
    straight front row of a rock patch (a wall 8 cm high with rocks of 1-4 cm beyond it, not
    a floor), a block whose top carries 4 cm ridges (not level for a stance)."""
    post = _read(_shaped(lambda d: np.where((d >= 0) & (d < 0.03), 0.108, 0.0), half_width_m=0.03))
    r = 0.11
    log = _read(_shaped(lambda d: np.sqrt(np.clip(r**2 - (d - r) ** 2, 0.0, None)) - 0.002))
    low = make_course("logs", height_m=0.078, seed=6, family="A")  # a log with a 6.2 cm crest
    low_log = find_obstacle(low, np.array([0.78, 0.0]), look_m=0.14)
    assert low_log.kind == "barrier" and not low_log.spans
    ridges = _read(_shaped(lambda d: np.where(d >= 0, 0.08 + 0.04 * (np.sin(40.0 * d) > 0), 0.0)))
    rocks = _read(
        _shaped(
            lambda d: np.where(
                (d >= 0) & (d < 0.05),
                0.08,
                np.where(d >= 0.05, 0.01 + 0.03 * (np.sin(60 * d) > 0), 0),
            )
        )
    )
    assert rocks.kind == "barrier" and not rocks.spans
    assert post.kind == "barrier" and not post.spans
    assert log.kind in ("barrier", "step_up") and not log.spans
    assert ridges.kind == "step_up" and not ridges.spans


def test_a_floor_too_short_for_the_stance_between_blocks_reads_as_a_gap():
    """From a 7 cm block: 12 cm of floor before a 10.8 cm block is a gap (the feet cross
    it, landing 3.8 cm higher); 30 cm of floor, or a block no higher than 4 cm beyond, is a
    step down; a drop too shallow for an edge is no obstacle at all."""

    def block(floor_m, far_m):
        return _shaped(lambda d: np.where(d < 0.0, 0.07, np.where(d < floor_m, 0.0, far_m)))

    def ahead(course):  # from the block's top
        return find_obstacle(course, np.array([0.85, 0.0]), look_m=0.3)

    trench = ahead(block(0.12, 0.108))
    assert trench.kind == "gap" and trench.spans
    assert trench.width_m == pytest.approx(0.12, abs=0.011)
    assert trench.rise_m == pytest.approx(0.038, abs=1e-6)
    r = 0.08  # the same trench before a round log: no level top beyond it, so it does not span
    log = _shaped(
        lambda d: np.where(d < 0.0, 0.07, np.sqrt(np.clip(r**2 - (d - 0.2) ** 2, 0, None)))
    )
    before_log = ahead(log)
    assert before_log.kind == "gap" and not before_log.spans
    assert ahead(block(0.30, 0.108)).kind == "step_down"
    assert ahead(block(0.12, 0.04)).kind == "step_down"
    shallow = _shaped(lambda d: np.where(d < 0.0, 0.04, np.where(d < 0.12, 0.0, 0.108)))
    assert ahead(shallow).kind == "step_up"  # the drop is under an edge's 5 cm
    # the boards' own: between the middle and the tallest block of every scaled-steps board
    for seed in range(4):
        c = make_course("scaled_steps", height_m=0.108, seed=seed, family="A")
        kinds, xy = [], c.start[:2]
        while (ob := find_obstacle(c, xy, look_m=5.0)) is not None:
            kinds.append(ob.kind)
            xy = ob.point(float(np.max(ob.far_s_m)) + 0.02, 0.0)
        assert kinds[-3:] == ["step_up", "gap", "step_down"], kinds
