"""A first-order low-pass filter of the estimated body pose, for the feedback loops.

Motion capture is noisy (the `hw` profile: 2 mm, 0.5 deg); closed-loop foot placement and
body stabilisation feed that noise straight into joint set-points, and near full leg
extension IK amplifies it. Smoothing with a time constant of a few control cycles removes most
of it for a lag the static walk does not notice.
"""

from __future__ import annotations

import numpy as np

from roughdog.conventions import CONTROL_DT_S


def _log_so3(R: np.ndarray) -> np.ndarray:
    c = np.clip((np.trace(R) - 1.0) / 2.0, -1.0, 1.0)
    angle = float(np.arccos(c))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-9:
        return 0.5 * w
    return angle / (2.0 * np.sin(angle)) * w


def _exp_so3(r: np.ndarray) -> np.ndarray:
    angle = float(np.linalg.norm(r))
    K = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    if angle < 1e-12:
        return np.eye(3) + K
    K /= angle
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


class PoseFilter:
    """p and R smoothed with time constant `tau_s` (0: pass-through)."""

    def __init__(self, tau_s: float):
        self.gain = 1.0 if tau_s <= 0 else CONTROL_DT_S / (tau_s + CONTROL_DT_S)
        self.p: np.ndarray | None = None
        self.R: np.ndarray | None = None

    def reset(self, p_WB: np.ndarray, R_WB: np.ndarray) -> None:
        self.p, self.R = np.array(p_WB, dtype=float), np.array(R_WB, dtype=float)

    def update(self, p_WB: np.ndarray, R_WB: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self.p is None:
            self.reset(p_WB, R_WB)
            return self.p.copy(), self.R.copy()
        g = self.gain
        self.p = self.p + g * (np.asarray(p_WB) - self.p)
        self.R = self.R @ _exp_so3(g * _log_so3(self.R.T @ np.asarray(R_WB)))
        return self.p.copy(), self.R.copy()
