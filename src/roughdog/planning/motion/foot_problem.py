"""The swing-foot QP (paper eqs. 17-29): its configuration, initial plan and matrices.

`foot` solves the QP, and falls back to a higher arch where the nominal one fails.

Initial plan: a trapezoid from start to target. Each ramp rises (falls) to the top height with
three waypoints (end, middle, corner); the corners sit `ramp_offset_m` toward each other
horizontally, and the top is a line with waypoints every <= `top_spacing_m`. Knot times are
the trapezoid's cumulative path length at `speed_m_s` (a 10 cm step on flat ground is a path
of ~18 cm, ~0.4 s), at least `min_duration_s`, or rescaled to a given duration.

The QP (variables: 3-D waypoint positions and velocities) minimises the squared velocities at
the waypoints and at the 4 ramp-segment midpoints, subject to: C2 relations; x_0, x_T, v_0 =
v_T = 0; along the horizontal direction of travel, acceleration >= 0 at knots 0, 1, <= 0 at
T-1, T and non-increasing over 2..T-3 (one velocity peak, no overshoot); z acceleration <= 0
over 2..T-2 (one arch); the ramp cones |xy_2 - xy_0|, |xy_{T-2} - xy_T| <= `ramp_cone_m`
(inscribed `cone_sides`-gon); clearance at check points spaced `check_spacing_m` along the top
(times fixed by the initial plan); and no needlessly high steps (every waypoint and check point
z <= the highest required clearance + `max_excess_m`, and <= the higher end + `max_rise_m`; a
required clearance above that cap is reported INFEASIBLE without solving).

Clearance is for the foot sphere: its centre z >= (highest terrain within `foot_radius_m +
xy_slack_m` of the planned check xy) + `foot_radius_m` + `clearance_m`, and the check point's
xy is held within `xy_slack_m` along / `perp_slack_m` across the path of the initial plan, so
the terrain numbers are constants and the sphere's bottom really clears by `clearance_m`.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from roughdog.planning.motion.ground import terrain_max_near
from roughdog.planning.motion.qp import QpSettings
from roughdog.planning.splines import c2_matrices, knot_acceleration_weights, spline_weights
from roughdog.robot.params import LITTLEDOG
from roughdog.terrain.heightmap import HeightMap

_INF = np.inf


@dataclasses.dataclass(frozen=True)
class SwingConfig:
    clearance_m: float = 0.02  # sphere bottom above the terrain along the top
    check_spacing_m: float = 0.01
    top_spacing_m: float = 0.02
    ramp_cone_m: float = 0.03
    ramp_offset_m: float = 0.01  # trapezoid corners, horizontally inward from the ends
    lift_m: float = 0.02  # initial top above the highest required clearance height
    max_excess_m: float = 0.04  # z cap above the highest required clearance height
    max_rise_m: float = 0.15  # z cap above the higher end (leg reach)
    fallback_lift_m: float = 0.04  # extra lift and cap of the fallback (higher) arch
    foot_radius_m: float = LITTLEDOG.foot_radius_m
    xy_slack_m: float = 0.015  # check-point xy freedom along the path
    perp_slack_m: float = 0.005  # ... and across it
    speed_m_s: float = 0.45  # nominal speed along the trapezoid path
    min_duration_s: float = 0.25
    cone_sides: int = 12
    qp: QpSettings = QpSettings()


@dataclasses.dataclass(frozen=True, eq=False)
class SwingProblem:
    """The named data of one swing QP (world frame, times from swing start)."""

    knots: np.ndarray  # (K,) s
    p_start_W: np.ndarray  # (3,)
    p_target_W: np.ndarray  # (3,)
    along_xy: np.ndarray  # (2,) unit horizontal direction of travel
    x_init_W: np.ndarray  # (K, 3) trapezoid waypoints
    t_check: np.ndarray  # (N,) s
    xy_check_W: np.ndarray  # (N, 2) check points' xy in the initial plan
    z_check_min: np.ndarray  # (N,) required foot-centre z at the check points
    z_cap: float  # every waypoint and check-point z <= z_cap
    t_ramp_mid: np.ndarray  # (4,) midpoints of the ramp segments (objective)
    config: SwingConfig

    @property
    def n_waypoints(self) -> int:
        return len(self.knots)


def swing_problem(
    p_start_W: np.ndarray,
    p_target_W: np.ndarray,
    course: HeightMap,
    config: SwingConfig = SwingConfig(),
    duration_s: float | None = None,
) -> SwingProblem:
    """The initial trapezoid, its knot times, check points and caps."""
    c = config
    S, G = np.asarray(p_start_W, dtype=float), np.asarray(p_target_W, dtype=float)
    d = G[:2] - S[:2]
    dist = float(np.hypot(*d))
    e = d / dist if dist > 1e-6 else np.array([1.0, 0.0])
    off = min(c.ramp_offset_m, 0.5 * dist)
    U_xy, D_xy = S[:2] + off * e, G[:2] - off * e
    top_len = float(np.hypot(*(D_xy - U_xy)))
    m = max(2, math.ceil(top_len / c.top_spacing_m - 1e-9))  # top segments
    per = _per_segment(c)  # check points per top segment
    s_chk = np.arange(m * per + 1) / (m * per)
    xy_chk = U_xy + s_chk[:, None] * (D_xy - U_xy)
    z_min = (
        terrain_max_near(course, xy_chk, c.foot_radius_m + c.xy_slack_m)
        + c.foot_radius_m
        + c.clearance_m
    )
    z_high = max(float(z_min.max()), S[2], G[2])
    z_top = z_high + c.lift_m
    z_cap = min(z_high + c.max_excess_m, max(S[2], G[2]) + c.max_rise_m)
    U, D = np.append(U_xy, z_top), np.append(D_xy, z_top)
    top = U + (np.arange(m + 1) / m)[:, None] * (D - U)
    x_init = np.vstack([S, 0.5 * (S + U), top, 0.5 * (D + G), G])  # K = m + 5
    seg = np.linalg.norm(np.diff(x_init, axis=0), axis=1)
    seg = np.maximum(seg, 1e-3)
    total = seg.sum()
    T = duration_s if duration_s is not None else max(c.min_duration_s, total / c.speed_m_s)
    knots = np.concatenate([[0.0], np.cumsum(seg)]) * (T / total)
    t_chk, t_mid = _check_and_mid_times(knots, per)
    return SwingProblem(knots, S, G, e, x_init, t_chk, xy_chk, z_min, float(z_cap), t_mid, c)


def _per_segment(config: SwingConfig) -> int:
    return max(1, round(config.top_spacing_m / config.check_spacing_m))


def _check_and_mid_times(knots: np.ndarray, per: int) -> tuple[np.ndarray, np.ndarray]:
    """Check times: `per` evenly spaced per top segment (knots 2..K-3), both corners
    included; and the midpoints of the four ramp segments."""
    K = len(knots)
    top = knots[2 : K - 2]
    frac = np.arange(per) / per
    t_chk = np.append((top[:-1, None] + frac * np.diff(top)[:, None]).reshape(-1), top[-1])
    t_mid = 0.5 * (knots[[0, 1, K - 3, K - 2]] + knots[[1, 2, K - 2, K - 1]])
    return t_chk, t_mid


def _rows(Wx: np.ndarray, Wv: np.ndarray, coef: np.ndarray) -> np.ndarray:
    """Dense rows (M, 6K) over [x (dim-major); v (dim-major)] for weights (M, K), coef (M, 3)."""
    M, K = Wx.shape
    out = np.empty((M, 6 * K))
    out[:, : 3 * K] = (coef[:, :, None] * Wx[:, None, :]).reshape(M, 3 * K)
    out[:, 3 * K :] = (coef[:, :, None] * Wv[:, None, :]).reshape(M, 3 * K)
    return out


@dataclasses.dataclass(frozen=True, eq=False)
class _Layout:
    """Row layout of the swing QP for (K, per, cone_sides): fixed weights, coefficients and
    bounds, and where the per-plan numbers go."""

    K: int
    n_chk: int
    end_Wx: np.ndarray  # (12, K) x_0, x_T, then v_0, v_T rows, per dim
    end_Wv: np.ndarray
    cone_W: np.ndarray  # (2 sides, K) xy_2 - xy_0 and xy_{T-2} - xy_T
    coef: np.ndarray  # (m, 3) with the along / perp rows left to fill
    along: np.ndarray  # row indices taking the along-track coefficient
    perp: np.ndarray
    lo: np.ndarray  # (m,) constant parts of the bounds
    hi: np.ndarray
    sl: dict  # name -> slice of rows


@functools.lru_cache(maxsize=64)
def _layout(K: int, per: int, sides: int, cone_m: float) -> _Layout:
    n_chk, eye, I3, z = (K - 5) * per + 1, np.eye(K), np.eye(3), np.eye(3)[2]
    ends = eye[[0, K - 1]]
    ang = 2 * np.pi * np.arange(sides) / sides
    nrm = np.column_stack([np.cos(ang), np.sin(ang), 0 * ang])
    names = [
        ("c2", 3 * (K - 2)),
        ("ends", 12),
        ("acc_in", 2),
        ("acc_out", 2),
        ("mono", K - 6),
        ("arch", K - 4),
        ("cone", 2 * sides),
        ("clear", n_chk),
        ("s_chk", n_chk),
        ("n_chk", n_chk),
        ("cap", K),
    ]
    sl, at = {}, 0
    for name, n in names:
        sl[name], at = slice(at, at + n), at + n
    coef, lo, hi = np.zeros((at, 3)), np.full(at, -_INF), np.full(at, _INF)
    coef[sl["c2"]] = np.repeat(I3, K - 2, axis=0)
    coef[sl["ends"]] = np.repeat(np.vstack([I3, I3]), 2, axis=0)
    for name in ("arch", "clear", "cap"):
        coef[sl[name]] = z
    coef[sl["cone"]] = np.vstack([nrm, nrm])
    lo[sl["c2"]] = hi[sl["c2"]] = 0.0
    lo[sl["acc_in"]] = 0.0
    for name in ("acc_out", "mono", "arch"):
        hi[sl[name]] = 0.0
    hi[sl["cone"]] = cone_m * math.cos(math.pi / sides)
    rows = np.arange(at)
    along = np.concatenate([rows[sl[n]] for n in ("acc_in", "acc_out", "mono", "s_chk")])
    cone_W = np.vstack(
        [
            np.repeat(eye[2:3] - eye[0:1], sides, 0),
            np.repeat(eye[K - 3 : K - 2] - eye[K - 1 : K], sides, 0),
        ]
    )
    return _Layout(
        K,
        n_chk,
        np.vstack([ends] * 3 + [0 * ends] * 3),
        np.vstack([0 * ends] * 3 + [ends] * 3),
        cone_W,
        coef,
        along,
        rows[sl["n_chk"]],
        lo,
        hi,
        sl,
    )


def swing_matrices(pr: SwingProblem) -> tuple[np.ndarray, ...]:
    """Dense (P, q, A, l, u) of the swing QP over [x - p_start; v] (dim-major); the sparsity
    pattern depends only on K."""
    c, knots, K = pr.config, pr.knots, pr.n_waypoints
    L = _layout(K, _per_segment(c), c.cone_sides, c.ramp_cone_m)
    H1, H2 = c2_matrices(knots)
    Ax, Av = knot_acceleration_weights(knots)
    Px, Pv = spline_weights(knots, pr.t_check, 0)
    acc = [0, 1, K - 2, K - 1]
    Wx = np.vstack(
        [
            np.tile(-H2, (3, 1)),
            L.end_Wx,
            Ax[acc],
            Ax[3 : K - 3] - Ax[2 : K - 4],
            Ax[2 : K - 2],
            L.cone_W,
            Px,
            Px,
            Px,
            np.eye(K),
        ]
    )
    Wv = np.vstack(
        [
            np.tile(H1, (3, 1)),
            L.end_Wv,
            Av[acc],
            Av[3 : K - 3] - Av[2 : K - 4],
            Av[2 : K - 2],
            np.zeros_like(L.cone_W),
            Pv,
            Pv,
            Pv,
            np.zeros((K, K)),
        ]
    )
    ex, ey = pr.along_xy
    coef = L.coef.copy()
    coef[L.along] = (ex, ey, 0.0)
    coef[L.perp] = (-ey, ex, 0.0)
    lo, hi = L.lo.copy(), L.hi.copy()
    S, G = pr.p_start_W, pr.p_target_W
    ends = np.array([S[0], G[0], S[1], G[1], S[2], G[2], 0, 0, 0, 0, 0, 0])
    lo[L.sl["ends"]] = hi[L.sl["ends"]] = ends
    lo[L.sl["clear"]], hi[L.sl["clear"]] = pr.z_check_min, pr.z_cap
    s_chk = pr.xy_check_W @ pr.along_xy
    lo[L.sl["s_chk"]], hi[L.sl["s_chk"]] = s_chk - c.xy_slack_m, s_chk + c.xy_slack_m
    n0 = ex * S[1] - ey * S[0]
    lo[L.sl["n_chk"]], hi[L.sl["n_chk"]] = n0 - c.perp_slack_m, n0 + c.perp_slack_m
    hi[L.sl["cap"]] = pr.z_cap
    shift = Wx.sum(axis=1) * (coef @ S)  # positions relative to the start: x = x_rel + S
    A = _rows(Wx, Wv, coef)
    Vx, Vv = spline_weights(knots, pr.t_ramp_mid, 1)
    M = _rows(np.repeat(Vx, 3, 0), np.repeat(Vv, 3, 0), np.tile(np.eye(3), (4, 1)))
    P = 2.0 * M.T @ M
    P[np.arange(3 * K, 6 * K), np.arange(3 * K, 6 * K)] += 2.0
    return P, np.zeros(6 * K), A, lo - shift, hi - shift


__all__ = ["SwingConfig", "SwingProblem", "swing_matrices", "swing_problem"]
