"""COG QP: support constraints and fixed waypoints hold, cvxpy (Clarabel) agrees, the feas
term is the workspace distance, and empty support regions are a status or a single step."""

from __future__ import annotations

import dataclasses

import cvxpy as cp
import numpy as np
import pytest

from roughdog.control.support import triangle_margin_m
from roughdog.conventions import LEGS, Leg
from roughdog.planning.motion.cog import CogConfig, CogProblem, plan_cog
from roughdog.planning.motion.polygon import clip_polygon, polygon_area, triangle_halfplanes
from roughdog.planning.motion.qp import PlanStatus
from roughdog.planning.splines import c2_matrices, spline_weights
from roughdog.planning.stance import home_feet_W
from roughdog.robot.workspace import leg_workspace

R_FOOT = 0.0103
TOL = 5e-4


def _problem(step_m=0.06, legs=(Leg.BR, Leg.FR), rng=None, yaw=0.0, **kw):
    rng = rng or np.random.default_rng(0)
    feet = home_feet_W(np.array([0.3, 0.0]), R_FOOT, yaw)
    feet += rng.uniform(-0.01, 0.01, (4, 3)) * [1, 1, 0.5]
    fwd = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    targets = feet[list(legs)] + step_m * fwd
    cog = feet[:, :2].mean(axis=0) + rng.uniform(-0.01, 0.01, 2)
    return CogProblem(feet, tuple(legs), targets, cog, rng.uniform(-0.02, 0.02, 2), yaw, **kw)


def _triangles(pb):
    """Stance triangles (3, 2) of each swing, computed independently of the planner."""
    feet, out = pb.p_W_feet.copy(), []
    for leg, target in zip(pb.legs, pb.p_W_targets):
        out.append(feet[[int(f) for f in LEGS if f != leg], :2].copy())
        feet[int(leg)] = target
    return out


@pytest.mark.parametrize("seed", range(6))
def test_constraints_hold(seed):
    rng = np.random.default_rng(seed)
    pb = _problem(rng.uniform(0.03, 0.09), rng=rng, yaw=rng.uniform(-0.5, 0.5))
    plan = plan_cog(pb)
    assert plan.status is PlanStatus.SOLVED and plan.n_moves == 2
    d, s = plan.data, plan.spline
    T = pb.shift_s, *pb.swing_s
    np.testing.assert_allclose(
        plan.knots,
        [
            0,
            T[0] / 2,
            T[0],
            T[0] + T[1] / 3,
            T[0] + 2 * T[1] / 3,
            T[0] + T[1],
            T[0] + T[1] + T[2] / 3,
            T[0] + T[1] + 2 * T[2] / 3,
            sum(T),
        ],
    )
    np.testing.assert_allclose(plan.cog_xy(0.0), pb.p_W_cog_xy, atol=TOL)
    np.testing.assert_allclose(s.velocity(0.0), pb.v_W_cog_xy, atol=TOL)
    np.testing.assert_allclose(s.x[2], d.entry_xy, atol=TOL)
    np.testing.assert_allclose(s.x[-1], d.end_xy, atol=TOL)
    H1, H2 = c2_matrices(s.knots)
    np.testing.assert_allclose(H1 @ s.v, H2 @ s.x, atol=1e-3)
    margin = CogConfig().margin_m
    for k in range(2, 8):  # back foot first: the double support triangle
        cog = plan.cog_xy(s.knots[k])
        for tri in _triangles(pb):
            assert triangle_margin_m(cog, tri) >= margin - TOL
    for k in (2, 8):  # the fixed entry and end points too
        assert (
            min(triangle_margin_m(plan.cog_xy(s.knots[k]), t) for t in _triangles(pb))
            >= margin - TOL
        )
    p_WB, R_WB = plan.pose(0.0)
    assert p_WB[2] == pytest.approx(d.z_body[0]) and np.allclose(R_WB, d.R_WB[0])


def test_front_first_pair_uses_one_triangle_per_swing():
    pb = _problem(0.06, legs=(Leg.FR, Leg.BR))
    plan = plan_cog(pb)
    assert plan.status is PlanStatus.SOLVED
    tri1, tri2 = _triangles(pb)
    margin = CogConfig().margin_m
    for k in range(2, 6):
        assert triangle_margin_m(plan.cog_xy(plan.knots[k]), tri1) >= margin - TOL
    for k in range(5, 8):
        assert triangle_margin_m(plan.cog_xy(plan.knots[k]), tri2) >= margin - TOL


def _cvxpy_cog(d):
    """The same QP from the named data, with cvxpy (an independent formulation)."""
    K = len(d.knots)
    x, v, w = cp.Variable((K, 2)), cp.Variable((K, 2)), cp.Variable((4 * (K - 1), 3))
    H1, H2 = c2_matrices(d.knots)
    Vx, Vv = spline_weights(d.knots, 0.5 * (d.knots[1:] + d.knots[:-1]), 1)
    cons = [
        H1 @ v == H2 @ x,
        x[0] == d.body0_xy,
        v[0] == d.v0_xy,
        x[2] == d.entry_xy,
        x[K - 1] == d.end_xy,
    ]
    for k in range(2, K - 1):
        act = np.isfinite(d.tri_beta[k])
        cons.append(d.tri_n[k, act] @ (x[k] + d.off_xy[k]) >= d.tri_beta[k, act])
    feas = 0
    for k in range(1, K):
        for leg in LEGS:
            p = 4 * (k - 1) + int(leg)
            ws = leg_workspace(leg)
            cons.append(ws.A @ d.R_WB[k].T @ w[p] <= ws.b)
            body = cp.hstack([x[k], np.array([d.z_body[k]])])
            feas = feas + cp.sum_squares(d.p_feet[k, int(leg)] - body - w[p])
    obj = cp.sum_squares(v) + cp.sum_squares(Vx @ x + Vv @ v) + d.lambda_feas * feas
    prob = cp.Problem(cp.Minimize(obj), cons)
    prob.solve(solver=cp.CLARABEL)
    return prob, x.value, v.value


def _objective(plan):
    s, d = plan.spline, plan.data
    mid = 0.5 * (s.knots[1:] + s.knots[:-1])
    return float(
        np.sum(s.v**2) + np.sum(s.velocity(mid) ** 2) + d.lambda_feas * plan.feas_sq_m2.sum()
    )


@pytest.mark.parametrize("step_m", [0.04, 0.08, 0.16])
def test_matches_cvxpy(step_m):
    plan = plan_cog(_problem(step_m, rng=np.random.default_rng(3)))
    prob, x, v = _cvxpy_cog(plan.data)
    assert prob.status == cp.OPTIMAL
    assert _objective(plan) == pytest.approx(prob.value, rel=0.01, abs=1e-6)
    ref = type(plan.spline)(plan.knots, x, v)
    t = np.linspace(0.0, plan.knots[-1], 100)
    assert np.abs(plan.spline.position(t) - ref.position(t)).max() < 0.002


def test_feas_is_the_workspace_distance():
    comfy = plan_cog(_problem(0.03))
    assert comfy.feas_sq_m2.max() < 1e-9
    far = plan_cog(_problem(0.16))  # 16 cm steps: the moved feet leave their workspaces
    assert far.status.usable and far.feas_sq_m2.max() > 1e-5
    d = far.data
    for k in range(1, len(d.knots)):
        p_WB, R_WB = np.r_[far.spline.x[k], d.z_body[k]], d.R_WB[k]
        for leg in LEGS:
            oracle = leg_workspace(leg).sq_distance(R_WB.T @ (d.p_feet[k, int(leg)] - p_WB))
            assert far.feas_sq_m2[k - 1, int(leg)] == pytest.approx(oracle, rel=1e-3, abs=1e-7)


def test_swing_splines_are_used_for_the_moving_foot():
    from roughdog.planning.splines import CubicSpline

    pb = _problem(0.06)
    high = [
        CubicSpline(np.array([0.0, s]), np.array([a, b]) + [0, 0, 0.05], np.zeros((2, 3)))
        for s, a, b in zip(pb.swing_s, pb.p_W_feet[list(pb.legs)], pb.p_W_targets)
    ]
    plan = plan_cog(dataclasses.replace(pb, swings=tuple(high)))
    k = 4  # mid swing 1: the first mover is 5 cm above its line
    np.testing.assert_allclose(
        plan.data.p_feet[k, int(pb.legs[0])][2], high[0].position(plan.knots[k] - pb.shift_s)[2]
    )


def test_empty_double_triangle_falls_back_to_a_single_step():
    pb = _problem(0.06)
    tri1, tri2 = _triangles(pb)
    n1, b1 = triangle_halfplanes(tri1, 0.0)
    n2, b2 = triangle_halfplanes(tri2, 0.0)
    margins = np.linspace(0.0, 0.06, 121)
    double = [polygon_area(clip_polygon(np.vstack([n1, n2]), np.r_[b1, b2] + m)) for m in margins]
    single = [polygon_area(clip_polygon(n1, b1 + m)) for m in margins]
    m = next(mm for mm, a2, a1 in zip(margins, double, single) if a2 == 0 and a1 > 2e-5)
    plan = plan_cog(pb, config=CogConfig(margin_m=float(m)))
    assert plan.status is PlanStatus.SOLVED and plan.n_moves == 1 and len(plan.knots) == 6
    for k in range(2, 5):
        assert triangle_margin_m(plan.cog_xy(plan.knots[k]), tri1) >= m - TOL
    none = plan_cog(pb, config=CogConfig(margin_m=0.2))
    assert none.status is PlanStatus.INFEASIBLE and none.spline is None


def test_repeat_solves_agree_regardless_of_warm_start():
    a = plan_cog(_problem(0.05, rng=np.random.default_rng(9)))
    plan_cog(_problem(0.12, rng=np.random.default_rng(10)))
    b = plan_cog(_problem(0.05, rng=np.random.default_rng(9)))
    np.testing.assert_allclose(a.spline.x, b.spline.x, atol=5e-4)


def test_a_long_shift_is_slowed_to_the_shift_speed():
    from roughdog.planning.motion.cog_data import cog_data

    pb = _problem(shift_s=0.3)
    pb = dataclasses.replace(pb, p_W_cog_xy=pb.p_W_cog_xy + np.array([-0.05, 0.03]))
    fast = cog_data(pb, CogConfig())
    slow = cog_data(pb, CogConfig(shift_speed_m_s=0.05))
    assert fast.knots[2] == pytest.approx(0.3)
    dist = np.linalg.norm(slow.entry_xy + slow.off_xy[2] - pb.p_W_cog_xy)
    assert slow.knots[2] == pytest.approx(dist / 0.05) and slow.knots[2] > 0.3
    np.testing.assert_allclose(np.diff(slow.knots)[2:], np.diff(fast.knots)[2:])  # swings
    plan = plan_cog(pb, config=CogConfig(shift_speed_m_s=0.05))
    assert plan.status.usable and plan.knots[2] == pytest.approx(slow.knots[2])


def test_a_given_start_attitude_and_height_begin_the_plan():
    """A plan can start the body where the last one left it, however the feet came down; the
    end is the nominal pose over the final stance either way."""
    from roughdog.robot.transforms import Rx, Ry

    pb = _problem()
    nominal = plan_cog(pb)
    R0 = Ry(-0.1) @ Rx(0.15)  # pitch then roll, as the planner parametrises attitude
    p_end, R_end = nominal.pose(nominal.knots[-1])
    given = plan_cog(dataclasses.replace(pb, R_W_body0=R0, z_body0_m=float(p_end[2]) + 0.02))
    assert given.status is PlanStatus.SOLVED
    p0, R = given.pose(0.0)
    np.testing.assert_allclose(R, R0, atol=1e-9)
    assert p0[2] == pytest.approx(p_end[2] + 0.02)
    p1, R1 = given.pose(given.knots[-1])
    np.testing.assert_allclose(R1, R_end, atol=1e-9)
    assert p1[2] == pytest.approx(p_end[2])
    assert not np.allclose(nominal.pose(0.0)[1], R0, atol=0.05)
