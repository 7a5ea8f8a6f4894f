"""Foot swing QP: every constraint holds on the returned spline, cvxpy (true SOC cone,
Clarabel) agrees, the swing clears real courses, and impossible swings are a status."""

from __future__ import annotations

import cvxpy as cp
import numpy as np
import pytest

from roughdog.planning.motion import foot
from roughdog.planning.motion.foot import (
    SwingConfig,
    plan_swing,
    plan_swing_with_fallback,
    terrain_max_near,
)
from roughdog.planning.motion.qp import PlanStatus, QpSettings, StructuredQp
from roughdog.planning.splines import c2_matrices, knot_acceleration_weights, spline_weights
from roughdog.terrain import HeightMap, make_course

R = SwingConfig().foot_radius_m
TOL = 5e-4


def _foothold(course, x, y):
    return np.array([x, y, float(course.height(x, y)) + R])


def _swings(course, rng, n, x_range=(0.6, 1.5)):
    out = []
    for _ in range(n):
        x0, y0 = rng.uniform(*x_range), rng.uniform(-0.25, 0.25)
        step = rng.uniform(0.04, 0.12)
        ang = rng.uniform(-0.4, 0.4) + (np.pi if rng.uniform() < 0.15 else 0.0)
        x1, y1 = x0 + step * np.cos(ang), y0 + step * np.sin(ang)
        out.append((_foothold(course, x0, y0), _foothold(course, x1, y1)))
    return out


def _check_constraints(plan, course, config=SwingConfig()):
    pr, s = plan.problem, plan.spline
    K, knots = pr.n_waypoints, s.knots
    np.testing.assert_allclose(s.position(0.0), pr.p_start_W, atol=TOL)
    np.testing.assert_allclose(s.position(s.duration), pr.p_target_W, atol=TOL)
    np.testing.assert_allclose(s.velocity(np.array([0.0, s.duration])), 0.0, atol=TOL)
    H1, H2 = c2_matrices(knots)
    np.testing.assert_allclose(H1 @ s.v, H2 @ s.x, atol=1e-2)  # m/s, unscaled rows
    # Acceleration rows are solved to ~1e-4 after scaling by their largest weight (~12/h^2):
    # compare in that position-equivalent unit, a(t_k) h^2 / 12 (h: the shorter neighbour).
    h = np.diff(knots)
    unit = np.minimum(np.r_[h[0], h], np.r_[h, h[-1]]) ** 2 / 12.0
    acc = s.acceleration(knots) * unit[:, None]  # C2: unambiguous at the interior knots
    along = acc[:, :2] @ pr.along_xy
    assert np.all(along[[0, 1]] >= -TOL)
    assert np.all(along[[K - 2, K - 1]] <= TOL)
    assert np.all(np.diff(along[2 : K - 3]) <= TOL)
    assert np.all(acc[2 : K - 2, 2] <= TOL)
    xy = s.x[:, :2]
    assert np.linalg.norm(xy[2] - xy[0]) <= config.ramp_cone_m + TOL
    assert np.linalg.norm(xy[K - 3] - xy[K - 1]) <= config.ramp_cone_m + TOL
    assert s.x[:, 2].max() <= pr.z_cap + TOL
    # The sphere clears the terrain under its actual path at the check points ...
    p = s.position(plan.check_t)
    ground = terrain_max_near(course, p[:, :2], R)
    assert np.all(p[:, 2] - R - ground >= config.clearance_m - TOL)
    # ... and never touches it anywhere along the top.
    t = np.linspace(plan.check_t[0], plan.check_t[-1], 200)
    p = s.position(t)
    assert np.all(p[:, 2] - R - terrain_max_near(course, p[:, :2], R) >= 0.5 * config.clearance_m)


@pytest.mark.parametrize("name", ["flat", "rocks", "steps", "barrier"])
def test_constraints_hold_on_courses(name):
    course = make_course(name, height_m=0.08, seed=0)
    for start, target in _swings(course, np.random.default_rng(1), 25):
        plan = plan_swing(start, target, course)
        assert plan.status is PlanStatus.SOLVED, (start, target)
        _check_constraints(plan, course)


@pytest.mark.parametrize(
    "name, x0, x1",
    [("barrier", 1.22, 1.34), ("steps", 0.58, 0.68), ("steps", 1.40, 1.30), ("rocks", 0.74, 0.84)],
)
def test_clears_obstacles(name, x0, x1):
    course = make_course(name, height_m=0.08, seed=0)
    plan = plan_swing(_foothold(course, x0, 0.05), _foothold(course, x1, 0.05), course)
    assert plan.status is PlanStatus.SOLVED
    _check_constraints(plan, course)
    assert 0.2 < plan.duration_s < 1.0


def _cvxpy_swing(pr, config=SwingConfig()):
    """The same swing QP with the true second-order cones (an independent formulation)."""
    K, knots = pr.n_waypoints, pr.knots
    x, v = cp.Variable((K, 3)), cp.Variable((K, 3))
    H1, H2 = c2_matrices(knots)
    Ax, Av = knot_acceleration_weights(knots)
    acc = Ax @ x + Av @ v
    along = acc[:, :2] @ pr.along_xy
    perp = np.array([-pr.along_xy[1], pr.along_xy[0]])
    Px, Pv = spline_weights(knots, pr.t_check, 0)
    pc = Px @ x + Pv @ v
    Vx, Vv = spline_weights(knots, pr.t_ramp_mid, 1)
    s_chk = pr.xy_check_W @ pr.along_xy
    n0 = pr.p_start_W[:2] @ perp
    cons = [
        H1 @ v == H2 @ x,
        x[0] == pr.p_start_W,
        x[K - 1] == pr.p_target_W,
        v[0] == 0,
        v[K - 1] == 0,
        along[0:2] >= 0,
        along[K - 2 : K] <= 0,
        along[3 : K - 3] <= along[2 : K - 4],
        acc[2 : K - 2, 2] <= 0,
        cp.norm(x[2, :2] - x[0, :2]) <= config.ramp_cone_m,
        cp.norm(x[K - 3, :2] - x[K - 1, :2]) <= config.ramp_cone_m,
        pc[:, 2] >= pr.z_check_min,
        pc[:, 2] <= pr.z_cap,
        cp.abs(pc[:, :2] @ pr.along_xy - s_chk) <= config.xy_slack_m,
        cp.abs(pc[:, :2] @ perp - n0) <= config.perp_slack_m,
        x[:, 2] <= pr.z_cap,
    ]
    obj = cp.sum_squares(v) + cp.sum_squares(Vx @ x + Vv @ v)
    prob = cp.Problem(cp.Minimize(obj), cons)
    prob.solve(solver=cp.CLARABEL)
    return prob, x.value, v.value


def test_matches_cvxpy_with_true_cones():
    course = make_course("rocks", height_m=0.08, seed=0)
    for start, target in _swings(course, np.random.default_rng(2), 8):
        plan = plan_swing(start, target, course)
        prob, x, v = _cvxpy_swing(plan.problem)
        assert prob.status == cp.OPTIMAL
        s = plan.spline
        ours = float(np.sum(s.v**2) + np.sum(s.velocity(plan.problem.t_ramp_mid) ** 2))
        assert ours == pytest.approx(prob.value, rel=0.01)
        ref = type(s)(s.knots, x, v)
        t = np.linspace(0.0, s.duration, 100)
        assert np.abs(s.position(t) - ref.position(t)).max() < 0.002


def _wall_course(height_m):
    h = np.zeros((40, 80))
    h[:, 38:42] = height_m  # a 2 cm thick wall across x = 0.19..0.21 m
    return HeightMap(
        h, 0.005, np.array([0.0, -0.1]), np.array([0.05, 0.0, 0.0]), np.array([0.35, 0.0])
    )


def test_impossible_wall_is_infeasible_not_an_exception():
    course = _wall_course(0.30)
    start, target = _foothold(course, 0.15, 0.0), _foothold(course, 0.25, 0.0)
    plan = plan_swing(start, target, course)
    assert plan.status is PlanStatus.INFEASIBLE and plan.spline is None
    fallback = plan_swing_with_fallback(start, target, course)
    assert not fallback.status.usable and fallback.spline is None
    # A low wall is fine, and a repeated plan after the failure solves again (cold restart).
    low = _wall_course(0.06)
    assert plan_swing(start, target, low).status is PlanStatus.SOLVED


def test_osqp_infeasibility_is_a_status():
    """A QP that only OSQP can find infeasible (x0 + x1 >= 1, x0 <= 0, x1 <= 0)."""
    qp = StructuredQp(
        np.eye(2, dtype=bool), np.array([[1, 1], [1, 0], [0, 1]], dtype=bool), QpSettings()
    )
    A = np.array([[1.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    res = qp.solve(
        np.eye(2), np.zeros(2), A, np.array([1.0, -np.inf, -np.inf]), np.array([np.inf, 0.0, 0.0])
    )
    assert res.status is PlanStatus.INFEASIBLE and res.x is None
    res = qp.solve(
        np.eye(2), np.zeros(2), A, np.array([1.0, -np.inf, -np.inf]), np.array([np.inf, 1.0, 1.0])
    )
    assert res.status is PlanStatus.SOLVED
    np.testing.assert_allclose(res.x, [0.5, 0.5], atol=1e-4)


def test_structure_is_built_once_per_waypoint_count():
    course = make_course("flat", height_m=0.05, seed=0)
    start = _foothold(course, 0.3, 0.1)
    first = plan_swing(start, _foothold(course, 0.39, 0.1), course)
    misses = foot._structure.cache_info().misses
    second = plan_swing(start, _foothold(course, 0.385, 0.105), course)  # same K, new numbers
    assert second.problem.n_waypoints == first.problem.n_waypoints
    assert foot._structure.cache_info().misses == misses
    assert not np.allclose(first.spline.x, second.spline.x)


def test_a_reset_solver_solves_as_the_first_time():
    """Warm starts carry over between solves; after `reset_warm_starts` a solve is exactly
    what it was the first time, whatever was solved in between."""
    from roughdog.planning.motion.qp import reset_warm_starts

    rng = np.random.default_rng(3)
    n, m = 12, 20
    M = rng.normal(size=(n, n))
    P, A = M @ M.T + 0.1 * np.eye(n), rng.normal(size=(m, n))
    qp = StructuredQp(np.ones((n, n), dtype=bool), np.ones((m, n), dtype=bool), QpSettings())

    def solve(q):
        return qp.solve(P, q, A, -np.ones(m), np.ones(m))

    q1, q2 = rng.normal(size=n), rng.normal(size=n)
    first = solve(q1)
    solve(q2)
    warm = solve(q1)
    reset_warm_starts()
    again = solve(q1)
    assert first.status is PlanStatus.SOLVED
    assert again.iterations == first.iterations
    np.testing.assert_array_equal(again.x, first.x)
    assert warm.iterations != first.iterations  # the carried-over state the reset removes


def test_duration_and_fallback_on_easy_swing():
    course = make_course("flat", height_m=0.05, seed=0)
    start, target = _foothold(course, 0.3, 0.1), _foothold(course, 0.4, 0.1)
    plan = plan_swing(start, target, course, duration_s=0.5)
    assert plan.status is PlanStatus.SOLVED and plan.spline.duration == pytest.approx(0.5)
    nominal = plan_swing(start, target, course)
    assert 0.3 <= nominal.duration_s <= 0.5  # a 10 cm step
    assert plan_swing_with_fallback(start, target, course).status is PlanStatus.SOLVED
    # Flat ground: the top is as low as allowed (no needlessly high steps).
    top = nominal.spline.position(nominal.check_t)[:, 2]
    assert top.max() - R - SwingConfig().clearance_m < 0.01
