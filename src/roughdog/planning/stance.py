"""Stance geometry shared by the planners: home foot offsets and the body pose over footholds.

The paper's planners reason about the "centre" of the robot (the mean of the four feet) and a
fixed "home" position of each foot relative to it, in a box pattern. The body pose that goes
with a set of footholds is the centre raised by the nominal body height, yawed along the
route, and tilted with the plane of the feet.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from roughdog.robot.kinematics import feet_positions_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.transforms import Rz


@dataclasses.dataclass(frozen=True)
class StanceConfig:
    body_height_m: float = 0.12  # body origin above the mean foot centre
    tilt_gain: float = 0.5  # body roll/pitch follow this fraction of the feet plane tilt.
    # On the development boards (walk, `hw`): against 0.7, 11.7 cm 47/96 against 26/96 and
    # 10.5 cm 86/128 against 85/128; 0.7 against 1.0, 10.5 cm 85/128 against 58/128 (two sets
    # of 64 boards, each better alone), 11.7 cm 15/64 against 14/64, 8 cm 30/32 against 29/32,
    # 6.4 cm 15/16 against 16/16. At 10.5 cm, 0.3 to 0.8 all did better than 1.0, and a level
    # body (0.0) worse
    max_tilt_rad: float = 0.35  # ... up to this


@functools.lru_cache(maxsize=8)
def _home_offsets(params: LittleDogParams) -> np.ndarray:
    p = feet_positions_B(params.q_home_all, params)
    return p - p.mean(axis=0)


def home_offsets_B(params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Each foot's home position relative to the centre of the four, in B (m), (4, 3)."""
    return _home_offsets(params).copy()


def home_feet_W(
    centre_xy: np.ndarray, ground_z: float, yaw_rad: float, params: LittleDogParams = LITTLEDOG
) -> np.ndarray:
    """Home footholds (4, 3) around a centre, yawed; z is left at `ground_z`."""
    off = home_offsets_B(params)[:, :2] @ Rz(yaw_rad)[:2, :2].T
    feet = np.zeros((4, 3))
    feet[:, :2] = np.asarray(centre_xy)[:2] + off
    feet[:, 2] = ground_z
    return feet


def body_poses_over(
    p_W_feet: np.ndarray, yaw_rad: float, config: StanceConfig = StanceConfig()
) -> tuple[np.ndarray, np.ndarray]:
    """Nominal body poses for N stances (N, 4, 3): (p_WB (N, 3), R_WB (N, 3, 3)).

    The centre of the feet raised by the body height along the tilted body z; yawed along the
    route; roll and pitch a fraction of the least-squares feet plane's tilt, clipped."""
    feet = np.asarray(p_W_feet, dtype=float)
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    centre = feet.mean(axis=1)
    d = feet - centre[:, None, :]
    lx, ly, lz = c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1], d[..., 2]
    sxx, sxy, syy = (lx * lx).sum(1), (lx * ly).sum(1), (ly * ly).sum(1)
    sxz, syz = (lx * lz).sum(1), (ly * lz).sum(1)
    det = sxx * syy - sxy * sxy
    safe = np.where(np.abs(det) > 1e-12, det, 1.0)
    gx = np.where(np.abs(det) > 1e-12, (syy * sxz - sxy * syz) / safe, 0.0)
    gy = np.where(np.abs(det) > 1e-12, (sxx * syz - sxy * sxz) / safe, 0.0)
    lim, k = config.max_tilt_rad, config.tilt_gain
    pitch = np.clip(-k * np.arctan(gx), -lim, lim)  # nose up when the front feet are higher
    roll = np.clip(k * np.arctan(gy), -lim, lim)
    cp, sp, cr, sr = np.cos(pitch), np.sin(pitch), np.cos(roll), np.sin(roll)
    R = np.empty((len(feet), 3, 3))
    row0 = np.stack([cp, sp * sr, sp * cr], axis=-1)  # rows of Ry(pitch) Rx(roll)
    row1 = np.stack([np.zeros_like(cr), cr, -sr], axis=-1)
    R[:, 0], R[:, 1] = c * row0 - s * row1, s * row0 + c * row1
    R[:, 2] = np.stack([-sp, cp * sr, cp * cr], axis=-1)
    return centre + R[:, :, 2] * config.body_height_m, R


def body_pose_over(
    p_W_feet: np.ndarray, yaw_rad: float, config: StanceConfig = StanceConfig()
) -> tuple[np.ndarray, np.ndarray]:
    """Nominal body pose (p_WB (3,), R_WB (3, 3)) for a set of footholds (4, 3)."""
    p, R = body_poses_over(np.asarray(p_W_feet, dtype=float)[None], yaw_rad, config)
    return p[0], R[0]
