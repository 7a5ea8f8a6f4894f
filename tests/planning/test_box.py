"""Box-step baseline: vertical lift over the highest obstacle, straight COG shift, and the
planner registry the walking controller switches with."""

from __future__ import annotations

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.control.support import triangle_margin_m
from roughdog.conventions import Leg
from roughdog.planning.motion import MOTION_PLANNERS, motion_planner
from roughdog.planning.motion.box import BoxConfig, plan_box_cog, plan_box_swing
from roughdog.planning.motion.cog import CogProblem
from roughdog.planning.motion.foot import terrain_max_near
from roughdog.planning.motion.qp import PlanStatus
from roughdog.planning.stance import home_feet_W
from roughdog.terrain import make_course

R = BoxConfig().foot_radius_m


def _foothold(course, x, y):
    return np.array([x, y, float(course.height(x, y)) + R])


def test_box_swing_lifts_vertically_over_the_barrier():
    course = make_course("barrier", height_m=0.08, seed=0)
    start, target = _foothold(course, 1.22, 0.05), _foothold(course, 1.34, 0.05)
    plan = plan_box_swing(start, target, course)
    assert plan.status is PlanStatus.SOLVED
    s = plan.spline
    np.testing.assert_allclose(s.position(0.0), start)
    np.testing.assert_allclose(s.position(plan.duration_s), target)
    up = s.position(np.linspace(s.knots[0], s.knots[1], 20))
    np.testing.assert_allclose(up[:, :2], start[:2] + 0 * up[:, :2], atol=1e-12)  # vertical
    top = s.position(np.linspace(s.knots[1], s.knots[2], 50))
    assert np.ptp(top[:, 2]) < 1e-12  # horizontal
    assert np.all(top[:, 2] - R - terrain_max_near(course, top[:, :2], R) >= 0.02 - 1e-9)
    assert top[0, 2] == pytest.approx(0.08 + R + 0.02, abs=0.006)
    np.testing.assert_allclose(s.velocity(s.knots), 0.0, atol=1e-12)
    assert plan_box_swing(start, target, course, duration_s=0.6).duration_s == pytest.approx(0.6)


def test_box_cog_moves_straight_into_the_double_triangle_and_holds():
    feet = home_feet_W(np.array([0.3, 0.0]), R, 0.0)
    targets = feet[[Leg.BR, Leg.FR]] + [0.06, 0.0, 0.0]
    pb = CogProblem(feet, (Leg.BR, Leg.FR), targets, np.array([0.3, 0.0]), np.zeros(2), 0.0)
    plan = plan_box_cog(pb)
    assert plan.status is PlanStatus.SOLVED and plan.n_moves == 2
    t = np.linspace(0.0, pb.shift_s, 30)
    path = plan.spline.position(t)
    d = path - path[0]
    end = d[-1] / np.linalg.norm(d[-1])
    assert np.abs(d[:, 0] * end[1] - d[:, 1] * end[0]).max() < 1e-12  # a straight line
    hold = plan.spline.position(np.linspace(pb.shift_s, plan.knots[-1], 30))
    assert np.ptp(hold, axis=0).max() < 1e-12
    tri1 = feet[[Leg.FL, Leg.FR, Leg.BL], :2]
    tri2 = np.array([feet[Leg.FL, :2], targets[0, :2], feet[Leg.BL, :2]])
    for tri in (tri1, tri2):
        assert triangle_margin_m(plan.cog_xy(pb.shift_s), tri) >= BoxConfig().cog.margin_m


def test_registry_switches_planners_by_name():
    assert set(MOTION_PLANNERS) == {"cso", "box"}
    course = make_course("flat", height_m=0.05, seed=0)
    start, target = _foothold(course, 0.3, 0.1), _foothold(course, 0.4, 0.1)
    for name in MOTION_PLANNERS:
        planner = motion_planner(name)
        plan = planner.plan_swing(start, target, course, duration_s=0.4)
        assert plan.status.usable and plan.spline.duration == pytest.approx(0.4)
    with pytest.raises(RoughdogError, match="cso"):
        motion_planner("rrt")
