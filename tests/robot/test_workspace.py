"""The convex foot workspace: reachable by IK everywhere, walking-sized, exact distances."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from roughdog.conventions import LEGS
from roughdog.robot import transforms as tf
from roughdog.robot.kinematics import feet_positions_B, leg_ik_B
from roughdog.robot.params import LITTLEDOG as P
from roughdog.robot.workspace import feet_sq_distance, leg_workspaces

WS = leg_workspaces()


def _interior(ws, rng, n):
    lo, hi = ws.vertices_B.min(axis=0), ws.vertices_B.max(axis=0)
    pts = rng.uniform(lo, hi, size=(20 * n, 3))
    return pts[ws.contains(pts)][:n]


def _reachable(p, leg, atol=1e-9):
    res = leg_ik_B(p, leg)
    lo, hi = P.q_limits(leg)
    return (
        res.ok
        and ((res.q >= lo) & (res.q <= hi)).all()
        and np.allclose(feet_positions_B(np.tile(res.q, (4, 1)))[int(leg)], p, atol=atol)
    )


def test_halfspaces_are_unit_normals_and_built_once():
    assert leg_workspaces() is WS
    for ws in WS:
        np.testing.assert_allclose(np.linalg.norm(ws.A, axis=1), 1.0, atol=1e-12)
        assert ws.A.shape == (ws.b.size, 3) and ws.contains(ws.vertices_B, tol=1e-9).all()


@pytest.mark.parametrize("leg", LEGS, ids=lambda leg: leg.name)
def test_vertices_and_interior_are_reachable(leg):
    ws = WS[int(leg)]
    rng = np.random.default_rng(int(leg))
    pts = np.vstack([ws.vertices_B, _interior(ws, rng, 1500)])
    unreachable = [p for p in pts if not _reachable(p, leg)]
    assert not unreachable, f"{len(unreachable)} of {len(pts)} points unreachable"


def test_home_inside_with_margin_and_walking_extent():
    home = feet_positions_B(P.q_home_all)
    for ws in WS:
        leg = ws.leg
        np.testing.assert_allclose(ws.p_B_home, home[int(leg)])
        assert ws.margin(ws.p_B_home) > 0.02  # 2 cm from every face
        # Gait excursions about home: +-6 cm fore-aft, +-3 cm sideways, 5 cm up, 2 cm down.
        for d in [
            (0.06, 0, 0),
            (-0.06, 0, 0),
            (0, 0.03, 0),
            (0, -0.03, 0),
            (0, 0, 0.05),
            (0, 0, -0.02),
            (0.05, 0, 0.03),
            (-0.05, 0, 0.03),
        ]:
            assert ws.contains(ws.p_B_home + np.array(d)), (leg.name, d)
        ext = ws.vertices_B.max(axis=0) - ws.vertices_B.min(axis=0)
        assert ext[0] > 0.12 and ext[1] > 0.08 and ext[2] > 0.07
    # Regions of different legs stay apart (no two feet asked into one place).
    for a, b in itertools.combinations(WS, 2):
        pts = np.vstack([a.vertices_B, _interior(a, np.random.default_rng(9), 500)])
        assert not b.contains(pts).any()


def _brute_force_sq_distance(A, b, p):
    """Enumerate active sets of up to 3 faces: nearest feasible projection onto their span."""
    best = np.inf
    for k in (1, 2, 3):
        for S in itertools.combinations(range(len(b)), k):
            As = A[list(S)]
            G = As @ As.T
            if abs(np.linalg.det(G)) < 1e-12:
                continue
            x = p - As.T @ np.linalg.solve(G, As @ p - b[list(S)])
            if (A @ x <= b + 1e-12).all():
                best = min(best, float((x - p) @ (x - p)))
    return best


def test_sq_distance_zero_inside_exact_outside():
    rng = np.random.default_rng(3)
    for ws in WS:
        for p in np.vstack([ws.p_B_home, _interior(ws, rng, 50)]):
            assert ws.sq_distance(p) == 0.0
            d2, g = ws.sq_distance_and_grad(p)
            assert d2 == 0.0 and not g.any()
    ws = WS[1]
    n_out = 0
    for p in ws.p_B_home + rng.normal(scale=0.06, size=(40, 3)):
        d2 = ws.sq_distance(p)
        if ws.contains(p):
            assert d2 == 0.0
            continue
        n_out += 1
        assert d2 > 0.0
        assert d2 == pytest.approx(_brute_force_sq_distance(ws.A, ws.b, p), rel=1e-9, abs=1e-15)
        x = ws.project(p)
        assert ws.contains(x, tol=1e-12)
        # Gradient 2 (p - proj p) against central differences.
        _, g = ws.sq_distance_and_grad(p)
        h = 1e-7
        g_fd = [
            (ws.sq_distance(p + h * e) - ws.sq_distance(p - h * e)) / (2 * h) for e in np.eye(3)
        ]
        np.testing.assert_allclose(g, g_fd, atol=1e-7)
    assert n_out >= 15


def test_feet_sq_distance_and_world_halfspaces():
    home = feet_positions_B(P.q_home_all)
    np.testing.assert_array_equal(feet_sq_distance(home), np.zeros(4))
    shifted = home + np.array([0.0, 0.0, -0.1])  # 10 cm below home: out of reach
    assert (feet_sq_distance(shifted) > 0.0).all()
    rng = np.random.default_rng(4)
    p_WB = rng.normal(size=3)
    R_WB = tf.rpy_to_R(0.2, -0.1, 1.3)
    for ws in WS:
        A_W, b_W = ws.halfspaces_W(p_WB, R_WB)
        pts_B = np.vstack(
            [_interior(ws, rng, 20), ws.p_B_home + rng.normal(scale=0.08, size=(20, 3))]
        )
        pts_W = tf.transform_points(p_WB, R_WB, pts_B)
        np.testing.assert_array_equal(
            (pts_W @ A_W.T <= b_W + 1e-12).all(axis=1), ws.contains(pts_B, tol=1e-12)
        )
