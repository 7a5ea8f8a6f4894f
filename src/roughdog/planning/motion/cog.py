"""Body (COG) trajectory for the next two foot moves (paper eqs. 30-36).

Nine waypoints, knot times: 0, shift/2, shift (waypoints 0..2 move the COG into the support
region), then three per swing at 1/3, 2/3, 3/3 of it (3..5, 6..8). The QP is over the xy of
the body origin; body z and roll/pitch are interpolated linearly in time between
`body_pose_over` the start footholds and over the footholds after the moves (yaw fixed).
The COG projection is body xy + (R_WB(t) cog_B)_xy, cog_B at the home joint angles.

Constraints: C2 relations; waypoint 0 at the current COG with its velocity; waypoint 2 fixed
to the entry point, the last waypoint to the end point; waypoints 2..K-2 with the COG inside
the support triangle(s) inset by `margin_m`. For a back-foot-first pair that is the double
support triangle, the intersection of the stance triangle of swing 1 (start feet without the
first mover) and of swing 2 (the first mover at its target, without the second); otherwise
2..5 use swing 1's triangle and 5..7 swing 2's. Entry = the point of the entry region (double
or swing-1 inset) nearest the current COG, moved `entry_toward_centre` of the way to its
centroid; end = the point of the last swing's region nearest the centre of the feet after the
moves (where the next pair's shift starts from, with the least travel).

Objective: squared velocities at the waypoints and the segment midpoints + lambda * sum feas,
feas = |p_foot - p_body - w|^2 with w in the leg's workspace polytope rotated into W
(A R_WB^T w <= b): the squared distance of each foot from its reachable region, for all four
feet (the swing foot on its swing) at waypoints 1..K-1. `plan_cog` falls back to a single-step
plan (one move, one support triangle, six waypoints) when the two-move plan fails.
"""

from __future__ import annotations

import dataclasses
import functools
import time

import numpy as np

from roughdog.planning.motion.cog_data import (
    CogConfig,
    CogData,
    CogProblem,
    cog_B_home,
    cog_data,
    rotations,
)
from roughdog.planning.motion.qp import PlanStatus, QpSettings, StructuredQp
from roughdog.planning.splines import CubicSpline, c2_matrices
from roughdog.robot.workspace import leg_workspaces

_INF = np.inf


@dataclasses.dataclass(frozen=True, eq=False)
class CogPlan:
    status: PlanStatus
    spline: CubicSpline | None  # body origin xy in W, t from plan start
    knots: np.ndarray
    n_moves: int
    solve_time_s: float
    feas_sq_m2: np.ndarray | None  # (K-1, 4) squared workspace distances, waypoints 1..K-1
    data: CogData | None = None

    def pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Body pose (p_WB (3,), R_WB (3, 3)) at time t (clamped to the plan)."""
        d = self.data
        s = min(max(float(t / d.knots[-1]), 0.0), 1.0)
        z0, z1 = float(d.z_body[0]), float(d.z_body[-1])
        z = z1 if s >= 1.0 else (z1 - z0) * s + z0  # np.interp's arithmetic
        R = rotations(d.yaw_rad, (1 - s) * d.roll_pitch[0] + s * d.roll_pitch[1])[0]
        return np.r_[self.spline.position(t), z], R

    def cog_xy(self, t: float) -> np.ndarray:
        p, R = self.pose(t)
        return p[:2] + (R @ cog_B_home())[:2]


@dataclasses.dataclass(frozen=True, eq=False)
class _Layout:
    K: int
    m: int  # rows
    nv: int  # variables: x (2K, dim-major), v (2K), w (3 P)
    tri_rows: np.ndarray  # (K-3, 3n) row of each (waypoint 2..K-2, halfplane)
    ws_r: np.ndarray  # (P, faces, 3) row / column of each kept workspace-facet entry
    ws_c: np.ndarray
    ws_A: np.ndarray  # (4, 24, 3) leg polytopes in B, and their b (4, 24)
    ws_b: np.ndarray
    FtF: np.ndarray  # (nv, nv) F'F of the feas residuals r = f - F y
    x_idx: np.ndarray  # (2, 2K) x and v columns of each dim
    q_idx: np.ndarray  # x columns of waypoints 1..K-1, dim-major


@functools.lru_cache(maxsize=16)
def _layout(K: int, n_half: int, faces: int) -> _Layout:
    ws = leg_workspaces()
    ws_A, ws_b = np.stack([w.A for w in ws]), np.stack([w.b for w in ws])
    n_pts = (K - 1) * 4
    nv = 4 * K + 3 * n_pts
    r0 = 2 * (K - 2) + 8
    tri_rows = r0 + np.arange((K - 3) * n_half).reshape(K - 3, n_half)
    r1 = r0 + tri_rows.size
    ws_r = np.broadcast_to(
        (r1 + np.arange(n_pts * faces)).reshape(n_pts, faces, 1), (n_pts, faces, 3)
    )
    ws_c = np.broadcast_to((4 * K + np.arange(3 * n_pts)).reshape(n_pts, 1, 3), ws_r.shape)
    F = np.zeros((3 * n_pts, nv))
    p = np.arange(n_pts)
    for d in range(3):
        F[3 * p + d, 4 * K + 3 * p + d] = 1.0
        if d < 2:
            F[3 * p + d, d * K + 1 + p // 4] = 1.0
    x_idx = np.array(
        [
            np.concatenate([np.arange(d * K, (d + 1) * K), np.arange((2 + d) * K, (3 + d) * K)])
            for d in range(2)
        ]
    )
    q_idx = np.concatenate([np.arange(1, K), np.arange(K + 1, 2 * K)])
    return _Layout(
        K, r1 + n_pts * faces, nv, tri_rows, ws_r, ws_c, ws_A, ws_b, F.T @ F, x_idx, q_idx
    )


def workspace_faces_W(d: CogData) -> tuple[np.ndarray, np.ndarray]:
    """Every foot point's workspace polytope (waypoints 1..K-1 x 4 feet) in W-aligned axes
    about the body: (A R_WB^T (P, 24, 3), b (P, 24))."""
    K = len(d.knots)
    L = _layout(K, d.tri_n.shape[1], 1)
    n_face = L.ws_A.shape[1]
    AW = np.matmul(L.ws_A.reshape(-1, 3), d.R_WB[1:].transpose(0, 2, 1))  # (K-1, 4*24, 3)
    return AW.reshape(-1, n_face, 3), np.tile(L.ws_b, (K - 1, 1))


def _residual_base(d: CogData) -> np.ndarray:
    """f (K-1, 4, 3): foot minus body z; the feas residual is f - (body xy, 0) - w."""
    f = d.p_feet[1:].copy()
    f[:, :, 2] -= d.z_body[1:, None]
    return f


def cog_matrices(
    d: CogData, faces: int = 24, ws_W: tuple[np.ndarray, np.ndarray] | None = None
) -> tuple[np.ndarray, ...]:
    """Dense (P, q, A, l, u) of the COG QP, keeping for each foot point the `faces` workspace
    facets with the least slack at a nominal body path; the pattern depends on K, n, faces.
    `ws_W`: `workspace_faces_W(d)` when already computed."""
    K = len(d.knots)
    L = _layout(K, d.tri_n.shape[1], faces)
    A = np.zeros((L.m, L.nv))
    lo, hi = np.full(L.m, -_INF), np.full(L.m, _INF)
    H1, H2 = c2_matrices(d.knots)
    for dim in range(2):
        r = slice(dim * (K - 2), (dim + 1) * (K - 2))
        A[r, dim * K : (dim + 1) * K] = -H2
        A[r, (2 + dim) * K : (3 + dim) * K] = H1
    lo[: 2 * (K - 2)] = hi[: 2 * (K - 2)] = 0.0
    r0 = 2 * (K - 2)
    cols = np.array([0, K, 2 * K, 3 * K, 2, K + 2, K - 1, 2 * K - 1])
    A[r0 + np.arange(8), cols] = 1.0
    lo[r0 : r0 + 8] = hi[r0 : r0 + 8] = np.concatenate([d.body0_xy, d.v0_xy, d.entry_xy, d.end_xy])
    wp = np.arange(2, K - 1)
    A[L.tri_rows, wp[:, None]] = d.tri_n[wp, :, 0]
    A[L.tri_rows, K + wp[:, None]] = d.tri_n[wp, :, 1]
    lo[L.tri_rows] = d.tri_beta[wp] - np.einsum("kjd,kd->kj", d.tri_n[wp], d.off_xy[wp])
    AW, bW = workspace_faces_W(d) if ws_W is None else ws_W
    f = _residual_base(d)
    if faces < AW.shape[1]:  # nominal body: 0 -> entry (waypoint 2) -> end, linear in index
        nom = np.array(
            [
                np.interp(np.arange(1, K), [0, 2, K - 1], c)
                for c in np.array([d.body0_xy, d.entry_xy, d.end_xy]).T
            ]
        ).T
        rel = f.copy()
        rel[:, :, :2] -= nom[:, None, :]
        slack = bW - np.einsum("pij,pj->pi", AW, rel.reshape(-1, 3))
        n_pts, n_face = slack.shape
        keep = np.argpartition(slack, faces - 1, axis=1)[:, :faces]
        keep += n_face * np.arange(n_pts)[:, None]
        AW, bW = AW.reshape(-1, 3)[keep], bW.reshape(-1)[keep]
    A[L.ws_r, L.ws_c] = AW
    hi[L.ws_r[:, :, 0]] = bW
    V = np.zeros((K - 1, 2 * K))  # velocity at each segment's midpoint (Hermite, u = 1/2)
    seg = np.arange(K - 1)
    V[seg, seg] = -1.5 / np.diff(d.knots)
    V[seg, seg + 1] = -V[seg, seg]
    V[seg, K + seg] = V[seg, K + seg + 1] = -0.25
    VtV = 2.0 * V.T @ V
    P = 2.0 * d.lambda_feas * L.FtF
    for dim in range(2):
        P[np.ix_(L.x_idx[dim], L.x_idx[dim])] += VtV
    P[np.arange(2 * K, 4 * K), np.arange(2 * K, 4 * K)] += 2.0
    q = np.zeros(L.nv)
    q[L.q_idx] = -2.0 * d.lambda_feas * f[:, :, :2].sum(axis=1).T.reshape(-1)
    q[4 * K :] = -2.0 * d.lambda_feas * f.reshape(-1)
    return P, q, A, lo, hi


@functools.lru_cache(maxsize=16)
def _structure(K: int, n_half: int, faces: int, qp: QpSettings) -> StructuredQp:
    """The OSQP instance for K waypoints: its pattern from a generic (random) problem."""
    rng = np.random.default_rng(K)
    R = np.linalg.qr(rng.normal(size=(K, 3, 3)))[0]
    d = CogData(
        np.cumsum(rng.uniform(0.1, 0.3, K)),
        rng.normal(size=2),
        rng.normal(size=2),
        rng.normal(size=2),
        rng.normal(size=2),
        rng.normal(size=(K, 2)),
        rng.normal(size=K),
        R,
        rng.normal(size=(K, 4, 3)),
        rng.normal(size=(K, n_half, 2)),
        rng.normal(size=(K, n_half)),
        np.zeros((2, 2)),
        0.0,
        1.0,
    )
    P, _, A, _, _ = cog_matrices(d, faces)
    return StructuredQp(P != 0, A != 0, qp)


def _solve(d: CogData, config: CogConfig):
    """Solve with the kept facets; if the solution leaves any dropped facet, solve with all
    (a relaxation whose optimum is feasible for the full problem is its optimum)."""
    K, n_half = len(d.knots), d.tri_n.shape[1]
    AW, bW = workspace_faces_W(d)
    faces = min(config.workspace_faces, AW.shape[1])
    while True:
        qp = _structure(K, n_half, faces, config.qp)
        res = qp.solve(*cog_matrices(d, faces, (AW, bW)))
        if res.x is None or faces == AW.shape[1]:
            return res
        w = res.x[4 * K :].reshape(-1, 3)
        if (np.einsum("pij,pj->pi", AW, w) - bW).max() <= config.workspace_tol_m:
            return res
        faces = AW.shape[1]


def _plan_once(pb: CogProblem, config: CogConfig) -> CogPlan:
    t0 = time.perf_counter()
    n = len(pb.legs)
    d = cog_data(pb, config)
    if d is None:
        return CogPlan(
            PlanStatus.INFEASIBLE, None, np.zeros(0), n, time.perf_counter() - t0, None, None
        )
    K = len(d.knots)
    res = _solve(d, config)
    spline, feas = None, None
    if res.x is not None:
        x = res.x
        spline = CubicSpline(d.knots, x[: 2 * K].reshape(2, K).T, x[2 * K : 4 * K].reshape(2, K).T)
        r = _residual_base(d) - x[4 * K :].reshape(K - 1, 4, 3)
        r[:, :, :2] -= spline.x[1:, None, :]
        feas = (r * r).sum(axis=2)
    return CogPlan(res.status, spline, d.knots, n, time.perf_counter() - t0, feas, d)


def plan_cog(problem: CogProblem, *, config: CogConfig = CogConfig()) -> CogPlan:
    """Plan the body over the problem's moves; if a two-move plan fails, plan the first move
    alone (n_moves = 1); if that fails too, the two-move failure is returned."""
    plan = _plan_once(problem, config)
    if plan.status.usable or len(problem.legs) == 1:
        return plan
    single = _plan_once(problem.single_step(), config)
    total = plan.solve_time_s + single.solve_time_s
    return dataclasses.replace(single if single.status.usable else plan, solve_time_s=total)


__all__ = [
    "CogConfig",
    "CogData",
    "CogPlan",
    "CogProblem",
    "cog_matrices",
    "plan_cog",
    "workspace_faces_W",
]
