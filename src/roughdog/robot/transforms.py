"""Small rigid-body helpers: elementary rotations, quaternions (`quat_wxyz`), roll-pitch-yaw.

Conventions: `R_WB` maps body-frame vectors to world-frame vectors, p_W = p_WB + R_WB p_B.
Roll-pitch-yaw is R = Rz(yaw) Ry(pitch) Rx(roll). Quaternions are unit, scalar first.
Points may be one (3,) vector or a stack (n, 3).
"""

from __future__ import annotations

import math

import numpy as np


def Rx(angle_rad: float) -> np.ndarray:
    """Rotation about +x, shape (3, 3)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def Ry(angle_rad: float) -> np.ndarray:
    """Rotation about +y, shape (3, 3)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def Rz(angle_rad: float) -> np.ndarray:
    """Rotation about +z, shape (3, 3)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def quat_wxyz_to_R(quat_wxyz: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (normalised here), shape (3, 3)."""
    w, x, y, z = (float(v) for v in quat_wxyz)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def R_to_quat_wxyz(R: np.ndarray) -> np.ndarray:
    """Unit quaternion of a rotation matrix with w >= 0 (Shepperd's method), shape (4,)."""
    m = np.asarray(R, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > max(m[0, 0], m[1, 1], m[2, 2]):
        s = 2.0 * math.sqrt(1.0 + tr)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] >= m[1, 1] and m[0, 0] >= m[2, 2]:
        s = 2.0 * math.sqrt(max(1.0 + m[0, 0] - m[1, 1] - m[2, 2], 0.0))
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] >= m[2, 2]:
        s = 2.0 * math.sqrt(max(1.0 + m[1, 1] - m[0, 0] - m[2, 2], 0.0))
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(max(1.0 + m[2, 2] - m[0, 0] - m[1, 1], 0.0))
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    quat = np.array(q)
    quat /= np.linalg.norm(quat)
    return -quat if quat[0] < 0 else quat


def rpy_to_R(roll_rad: float, pitch_rad: float, yaw_rad: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll), shape (3, 3)."""
    cr, sr = math.cos(roll_rad), math.sin(roll_rad)
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def R_to_rpy(R: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) with pitch in [-pi/2, pi/2], shape (3,). At pitch = +-pi/2, roll = 0."""
    m = np.asarray(R, dtype=float)
    pitch = math.atan2(-m[2, 0], math.hypot(m[0, 0], m[1, 0]))
    if math.hypot(m[2, 1], m[2, 2]) < 1e-12:  # gimbal lock: only roll -+ yaw is defined
        return np.array([0.0, pitch, math.atan2(-m[0, 1], m[1, 1])])
    return np.array([math.atan2(m[2, 1], m[2, 2]), pitch, math.atan2(m[1, 0], m[0, 0])])


def quat_wxyz_to_rpy(quat_wxyz: np.ndarray) -> np.ndarray:
    return R_to_rpy(quat_wxyz_to_R(quat_wxyz))


def rpy_to_quat_wxyz(roll_rad: float, pitch_rad: float, yaw_rad: float) -> np.ndarray:
    return R_to_quat_wxyz(rpy_to_R(roll_rad, pitch_rad, yaw_rad))


def transform_points(p_WB: np.ndarray, R_WB: np.ndarray, p_B: np.ndarray) -> np.ndarray:
    """p_W = p_WB + R_WB p_B for one point (3,) or a stack (n, 3)."""
    return np.asarray(p_B) @ np.asarray(R_WB).T + p_WB


def inverse_transform_points(p_WB: np.ndarray, R_WB: np.ndarray, p_W: np.ndarray) -> np.ndarray:
    """p_B = R_WB^T (p_W - p_WB) for one point (3,) or a stack (n, 3)."""
    return (np.asarray(p_W) - p_WB) @ np.asarray(R_WB)


def invert_pose(p_WB: np.ndarray, R_WB: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(p_BW, R_BW) of the inverse transform."""
    R_BW = np.asarray(R_WB).T
    return -(R_BW @ p_WB), R_BW


def exp_so3(rotvec: np.ndarray) -> np.ndarray:
    """The rotation by |r| rad about r (Rodrigues' formula), (3, 3)."""
    x, y, z = (float(v) for v in np.asarray(rotvec, dtype=float).reshape(3))
    angle = math.sqrt(x * x + y * y + z * z)
    if angle < 1e-12:
        return np.array([[1.0, -z, y], [z, 1.0, -x], [-y, x, 1.0]])
    x, y, z = x / angle, y / angle, z / angle
    s, c = math.sin(angle), 1.0 - math.cos(angle)  # R = I + s K + c K^2, K = [axis]x
    return np.array(
        [
            [1.0 - c * (y * y + z * z), c * x * y - s * z, c * x * z + s * y],
            [c * x * y + s * z, 1.0 - c * (x * x + z * z), c * y * z - s * x],
            [c * x * z - s * y, c * y * z + s * x, 1.0 - c * (x * x + y * y)],
        ]
    )


def log_so3(R: np.ndarray) -> np.ndarray:
    """The rotation vector (3,) of a rotation matrix (angles below pi)."""
    R = np.asarray(R, dtype=float)
    c = min(max((float(R[0, 0] + R[1, 1] + R[2, 2]) - 1.0) / 2.0, -1.0), 1.0)
    angle = math.acos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-9:
        return 0.5 * w
    return angle / (2.0 * math.sin(angle)) * w


def log_so3_batch(R: np.ndarray) -> np.ndarray:
    """Rotation vectors (n, 3) of rotation matrices (n, 3, 3) (angles below pi)."""
    R = np.asarray(R, dtype=float)
    w = 0.5 * np.column_stack(
        [R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]]
    )  # sin(angle) * axis
    s = np.sqrt((w * w).sum(axis=1))
    angle = np.arctan2(s, 0.5 * (R[:, 0, 0] + R[:, 1, 1] + R[:, 2, 2] - 1.0))
    scale = np.ones_like(s)
    big = s > 1e-12
    scale[big] = angle[big] / s[big]
    return scale[:, None] * w
