"""Route polyline: arc length, projection, the point ahead, headings, the straight route."""

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.planning.route import Route
from roughdog.terrain import make_course


def l_route() -> Route:
    return Route(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]))


def test_length_and_point_at():
    r = l_route()
    assert r.length_m == pytest.approx(2.0)
    np.testing.assert_allclose(r.s_m, [0.0, 1.0, 2.0])
    np.testing.assert_allclose(r.point_at(0.5), [0.5, 0.0])
    np.testing.assert_allclose(r.point_at(1.25), [1.0, 0.25])
    np.testing.assert_allclose(r.point_at(-1.0), [0.0, 0.0])
    np.testing.assert_allclose(r.point_at(9.0), [1.0, 1.0])


def test_nearest_and_point_ahead():
    r = l_route()
    s, q = r.nearest([0.3, -0.2])
    assert s == pytest.approx(0.3)
    np.testing.assert_allclose(q, [0.3, 0.0])
    s, q = r.nearest([1.4, 0.6])
    assert s == pytest.approx(1.6)
    np.testing.assert_allclose(r.point_ahead([0.3, -0.2], 0.9), [1.0, 0.2])  # turns the corner
    np.testing.assert_allclose(r.point_ahead([0.9, 0.0], 5.0), [1.0, 1.0])  # clamped at the end
    s, q = r.nearest([-1.0, 0.0])
    assert s == 0.0


def test_heading():
    r = l_route()
    assert r.heading_at(0.5) == pytest.approx(0.0)
    assert r.heading_at(1.5) == pytest.approx(np.pi / 2)
    assert r.heading_at(5.0) == pytest.approx(np.pi / 2)


def test_straight_route_passes_the_goal():
    course = make_course("flat", height_m=0.05, seed=0)
    r = Route.straight(course)
    np.testing.assert_allclose(r.waypoints_xy[0], course.start[:2])
    assert r.length_m == pytest.approx(np.linalg.norm(course.goal - course.start[:2]) + 0.25)
    assert course.crossed_goal(r.point_at(r.length_m))
    assert r.heading_at(0.0) == pytest.approx(np.arctan2(*course.direction[::-1]))


def test_bad_waypoints_refused():
    with pytest.raises(RoughdogError, match="waypoints_xy"):
        Route(np.zeros((1, 2)))
    with pytest.raises(RoughdogError, match="distinct"):
        Route(np.zeros((3, 2)))
    with pytest.raises(RoughdogError, match="waypoints_xy"):
        Route(np.array([[0.0, np.nan], [1.0, 0.0]]))
    assert len(Route(np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0]])).s_m) == 2
