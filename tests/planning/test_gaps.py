"""Gaps across a route: found where the ground is out of reach, measured along the route."""

import numpy as np
import pytest

from roughdog.planning.gaps import find_gaps, gap_within
from roughdog.planning.route import Route
from roughdog.terrain import make_course
from roughdog.terrain.boards import GAP_WIDTH_M


def _edge_x(course) -> float:
    row = course.heights[course.ny // 2]
    return float(course.x_m[np.flatnonzero(row < -0.1)[0]])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_trench_is_one_gap_of_its_width_at_its_edge(seed):
    course = make_course("gap", height_m=0.078, seed=seed)
    gaps = find_gaps(course, Route.straight(course))
    assert len(gaps) == 1
    assert gaps[0].width_m == pytest.approx(GAP_WIDTH_M, abs=1.5 * course.resolution)
    assert gaps[0].near_xy[0] == pytest.approx(_edge_x(course), abs=1.5 * course.resolution)
    assert "cm gap at x =" in gaps[0].describe()


def test_a_slanted_gap_is_measured_along_the_route_on_every_foot_line():
    for seed in range(4):
        course = make_course("gap", height_m=0.078, seed=seed, family="B", shape="slanted")
        (gap,) = find_gaps(course, Route.straight(course))
        assert 0.10 - 2 * course.resolution <= gap.width_m <= GAP_WIDTH_M / np.cos(0.25) + 0.01


@pytest.mark.parametrize(
    ("terrain", "shape"),
    [("rocks", None), ("rocks", "stones"), ("barrier", None), ("steps", None), ("slope", "hill")],
)
def test_ground_within_reach_has_no_gap(terrain, shape):
    course = make_course(terrain, height_m=0.108, seed=0, shape=shape)
    assert find_gaps(course, Route.straight(course)) == []


def test_a_gap_is_ahead_only_within_reach_and_not_once_behind():
    course = make_course("gap", height_m=0.078, seed=0)
    route = Route.straight(course)
    (gap,) = find_gaps(course, route)
    edge_x = float(gap.near_xy[0])
    near = np.array([edge_x - 0.15, 0.0])
    assert gap_within([gap], route, near, 0.2) == gap
    assert gap_within([gap], route, near, 0.1) is None
    assert gap_within([gap], route, np.array([edge_x + 0.3, 0.0]), 0.2) is None
    assert gap_within([], route, near, 0.2) is None
