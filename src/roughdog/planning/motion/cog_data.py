"""The data of the COG QP (see `cog`): timing, feet along the plan, body pose, support regions."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from roughdog.conventions import LEGS, Leg
from roughdog.planning.motion.polygon import (
    clip_polygon,
    nearest_in_polygon,
    polygon_area,
    polygon_centroid,
    triangle_halfplanes,
)
from roughdog.planning.motion.qp import QpSettings
from roughdog.planning.splines import CubicSpline
from roughdog.planning.stance import StanceConfig, body_pose_over
from roughdog.robot.cog import cog_B
from roughdog.robot.params import LITTLEDOG

_INF = np.inf


@dataclasses.dataclass(frozen=True)
class CogConfig:
    margin_m: float = 0.015  # support triangle inset
    lambda_feas: float = 100.0
    entry_toward_centre: float = 0.5
    shift_speed_m_s: float = 0.0  # the shift lasts at least distance / this (0: no minimum)
    swing_lift_m: float = 0.03  # arch assumed for a move given without its swing spline
    min_region_m2: float = 1e-6  # a smaller inset support region counts as empty
    workspace_faces: int = 12  # facets per foot point in the QP (all 24 if the solution
    workspace_tol_m: float = 1e-4  # leaves a dropped one by more than this)
    stance: StanceConfig = StanceConfig()
    qp: QpSettings = QpSettings()


@dataclasses.dataclass(frozen=True, eq=False)
class CogProblem:
    """Footholds at the plan start, the moves (in order), the COG state and the timing."""

    p_W_feet: np.ndarray  # (4, 3)
    legs: tuple[Leg, ...]  # 1 or 2 moving legs
    p_W_targets: np.ndarray  # (n, 3)
    p_W_cog_xy: np.ndarray  # (2,) current COG projection
    v_W_cog_xy: np.ndarray  # (2,)
    yaw_rad: float
    shift_s: float = 0.5
    swing_s: tuple[float, ...] = (0.4, 0.4)
    swings: tuple[CubicSpline | None, ...] = ()  # foot splines, t from each swing's start
    # The body's attitude and height when the plan starts (the last plan's end), so that the
    # desired pose is continuous from plan to plan; None: the nominal pose over p_W_feet.
    # Feet rarely come down exactly where planned, and the nominal pose over where they did
    # can be 10 degrees of roll away from where the last plan left the body.
    R_W_body0: np.ndarray | None = None
    z_body0_m: float | None = None
    z_body1_m: float | None = None  # the body's height at the end; None: the nominal pose's

    def single_step(self) -> CogProblem:
        return dataclasses.replace(
            self,
            legs=self.legs[:1],
            p_W_targets=self.p_W_targets[:1],
            swing_s=self.swing_s[:1],
            swings=self.swings[:1],
        )


@dataclasses.dataclass(frozen=True, eq=False)
class CogData:
    """The named data of one COG QP (K = 3 + 3 n waypoints, P = (K-1) * 4 feet points)."""

    knots: np.ndarray  # (K,)
    body0_xy: np.ndarray  # (2,) waypoint 0 (body origin)
    v0_xy: np.ndarray  # (2,)
    entry_xy: np.ndarray  # (2,) body origin at waypoint 2
    end_xy: np.ndarray  # (2,) body origin at waypoint K-1
    off_xy: np.ndarray  # (K, 2) COG - body origin, horizontal
    z_body: np.ndarray  # (K,)
    R_WB: np.ndarray  # (K, 3, 3)
    p_feet: np.ndarray  # (K, 4, 3) feet at the waypoint times
    tri_n: np.ndarray  # (K, 3n, 2) support halfplanes n . cog >= beta per waypoint
    tri_beta: np.ndarray  # (K, 3n) -inf where inactive (and at waypoints 0, 1, K-1)
    roll_pitch: np.ndarray  # (2, 2) start and end (roll, pitch) rad
    yaw_rad: float
    lambda_feas: float


@functools.lru_cache(maxsize=1)
def cog_B_home() -> np.ndarray:
    return cog_B(LITTLEDOG.q_home_all)


def rotations(yaw: float, rp: np.ndarray) -> np.ndarray:
    """Rz(yaw) Ry(pitch) Rx(roll) for rows of rp (n, 2) = (roll, pitch): (n, 3, 3)."""
    rp = np.atleast_2d(rp)
    cr, sr, cp, sp = np.cos(rp[:, 0]), np.sin(rp[:, 0]), np.cos(rp[:, 1]), np.sin(rp[:, 1])
    cy, sy = np.cos(yaw), np.sin(yaw)
    R = np.empty((len(rp), 3, 3))  # Rz [[cp, sp sr, sp cr], [0, cr, -sr], [-sp, cp sr, cp cr]]
    R[:, 0, 0], R[:, 1, 0] = cy * cp, sy * cp
    R[:, 0, 1], R[:, 1, 1] = cy * sp * sr - sy * cr, sy * sp * sr + cy * cr
    R[:, 0, 2], R[:, 1, 2] = cy * sp * cr + sy * sr, sy * sp * cr - cy * sr
    R[:, 2, 0], R[:, 2, 1], R[:, 2, 2] = -sp, cp * sr, cp * cr
    return R


def _roll_pitch(R: np.ndarray, yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    Rl = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]) @ R  # Ry(pitch) Rx(roll)
    return np.array([np.arctan2(Rl[2, 1], Rl[2, 2]), -np.arcsin(np.clip(Rl[2, 0], -1, 1))])


def _foot_on_swing(pb: CogProblem, j: int, t: np.ndarray, lift_m: float) -> np.ndarray:
    """Move j's foot (n, 3) at times t from its swing start (clamped to the swing)."""
    spl = pb.swings[j] if j < len(pb.swings) else None
    if spl is not None:
        return spl.position(t)
    a, b = pb.p_W_feet[int(pb.legs[j])], pb.p_W_targets[j]
    s = np.clip(t / pb.swing_s[j], 0.0, 1.0)[:, None]
    return a + s * (b - a) + 4.0 * s * (1 - s) * np.array([0.0, 0.0, lift_m])


def cog_data(pb: CogProblem, config: CogConfig = CogConfig()) -> CogData | None:
    """The QP's named data, or None when a support region is empty."""
    n = len(pb.legs)
    # Support triangles: stance feet of each swing (the earlier movers at their targets).
    halves, stance = [], pb.p_W_feet[:, :2].astype(float).copy()
    for j, leg in enumerate(pb.legs):
        others = [int(f) for f in LEGS if f != leg]
        halves.append(triangle_halfplanes(stance[others], config.margin_m))
        stance[int(leg)] = pb.p_W_targets[j][:2]
    double = n == 2 and not pb.legs[0].is_front
    entry_poly = clip_polygon(
        np.vstack([h[0] for h in halves[: 1 + double]]),
        np.concatenate([h[1] for h in halves[: 1 + double]]),
    )
    end_poly = entry_poly if double or n == 1 else clip_polygon(*halves[-1])
    if min(polygon_area(entry_poly), polygon_area(end_poly)) < config.min_region_m2:
        return None
    entry = nearest_in_polygon(pb.p_W_cog_xy, entry_poly)
    entry += config.entry_toward_centre * (polygon_centroid(entry_poly) - entry)
    # A longer shift takes longer: a static walk's body must not swing (its inertia moves the
    # zero-moment point out of the triangle it is balanced in).
    shift_s = pb.shift_s
    if config.shift_speed_m_s > 0:
        dist = float(np.linalg.norm(entry - np.asarray(pb.p_W_cog_xy, dtype=float)))
        shift_s = max(shift_s, dist / config.shift_speed_m_s)
    T = np.array((shift_s,) + tuple(pb.swing_s[:n]), dtype=float)
    starts = np.concatenate([[0.0], np.cumsum(T)])  # phase boundaries
    frac = np.concatenate([[0.0, 0.5, 1.0], np.tile([1 / 3, 2 / 3, 1.0], n)])
    knots = starts[np.repeat(np.arange(n + 1), 3)] + frac * T[np.repeat(np.arange(n + 1), 3)]
    K = len(knots)
    feet = np.repeat(pb.p_W_feet[None].astype(float), K, axis=0)
    after = pb.p_W_feet.astype(float).copy()
    for j, leg in enumerate(pb.legs):
        tj = knots - starts[j + 1]
        moving = (tj > 0) & (tj < T[j + 1])
        feet[tj >= T[j + 1], int(leg)] = pb.p_W_targets[j]
        feet[moving, int(leg)] = _foot_on_swing(pb, j, tj[moving], config.swing_lift_m)
        after[int(leg)] = pb.p_W_targets[j]
    (p0, R0), (p1, R1) = (
        body_pose_over(f, pb.yaw_rad, config.stance) for f in (pb.p_W_feet, after)
    )
    if pb.R_W_body0 is not None:
        R0 = np.asarray(pb.R_W_body0, dtype=float)
    z0 = float(p0[2]) if pb.z_body0_m is None else float(pb.z_body0_m)
    rp = np.array([_roll_pitch(R0, pb.yaw_rad), _roll_pitch(R1, pb.yaw_rad)])
    s = knots / knots[-1]
    R = rotations(pb.yaw_rad, (1 - s)[:, None] * rp[0] + s[:, None] * rp[1])
    off = (R @ cog_B_home())[:, :2]
    tri_n = np.zeros((K, 3 * n, 2))
    tri_beta = np.full((K, 3 * n), -_INF)
    for j, (nj, bj) in enumerate(halves):
        first, last = (2, K - 2) if double or n == 1 else ((2, 5) if j == 0 else (5, K - 2))
        tri_n[:, 3 * j : 3 * j + 3] = nj
        tri_beta[first : last + 1, 3 * j : 3 * j + 3] = bj
    end = nearest_in_polygon(after[:, :2].mean(axis=0), end_poly)
    z1 = float(p1[2]) if pb.z_body1_m is None else float(pb.z_body1_m)
    z_body = (1 - s) * z0 + s * z1
    return CogData(
        knots,
        np.asarray(pb.p_W_cog_xy) - off[0],
        np.asarray(pb.v_W_cog_xy, float),
        entry - off[2],
        end - off[-1],
        off,
        z_body,
        R,
        feet,
        tri_n,
        tri_beta,
        rp,
        float(pb.yaw_rad),
        config.lambda_feas,
    )


__all__ = ["CogConfig", "CogData", "CogProblem", "cog_B_home", "cog_data", "rotations"]
