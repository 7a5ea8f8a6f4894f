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
from roughdog.robot.transforms import Rx, Ry, Rz


@dataclasses.dataclass(frozen=True)
class StanceConfig:
    body_height_m: float = 0.135  # body origin above the mean foot centre
    max_tilt_rad: float = 0.35  # body roll/pitch follows the feet plane, up to this


@functools.lru_cache(maxsize=8)
def _home_offsets(params: LittleDogParams) -> np.ndarray:
    p = feet_positions_B(params.q_home_all, params)
    return p - p.mean(axis=0)


def home_offsets_B(params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Each foot's home position relative to the centre of the four, in B (m), (4, 3)."""
    return _home_offsets(params).copy()


def home_feet_W(centre_xy: np.ndarray, ground_z: float, yaw_rad: float,
                params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Home footholds (4, 3) around a centre, yawed; z is left at `ground_z`."""
    off = home_offsets_B(params)[:, :2] @ Rz(yaw_rad)[:2, :2].T
    feet = np.zeros((4, 3))
    feet[:, :2] = np.asarray(centre_xy)[:2] + off
    feet[:, 2] = ground_z
    return feet


def feet_plane_tilt(p_W_feet: np.ndarray, yaw_rad: float) -> tuple[float, float]:
    """(roll, pitch) rad of the least-squares plane through the feet, in the yawed frame."""
    R = Rz(yaw_rad)
    local = (p_W_feet - p_W_feet.mean(axis=0)) @ R  # rows: feet in the yawed frame
    A = np.column_stack([local[:, 0], local[:, 1], np.ones(len(local))])
    (gx, gy, _), *_ = np.linalg.lstsq(A, local[:, 2], rcond=None)
    pitch = -np.arctan(gx)  # nose up when the front feet are higher
    roll = np.arctan(gy)
    return float(roll), float(pitch)


def body_pose_over(p_W_feet: np.ndarray, yaw_rad: float,
                   config: StanceConfig = StanceConfig()) -> tuple[np.ndarray, np.ndarray]:
    """Nominal body pose (p_WB (3,), R_WB (3, 3)) for a set of footholds (4, 3)."""
    roll, pitch = feet_plane_tilt(p_W_feet, yaw_rad)
    lim = config.max_tilt_rad
    roll, pitch = float(np.clip(roll, -lim, lim)), float(np.clip(pitch, -lim, lim))
    R_WB = Rz(yaw_rad) @ Ry(pitch) @ Rx(roll)
    centre = p_W_feet.mean(axis=0)
    p_WB = centre + R_WB @ np.array([0.0, 0.0, config.body_height_m])
    return p_WB, R_WB
