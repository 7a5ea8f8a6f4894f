"""A first-order low-pass filter of the estimated body pose, for the feedback loops.

Motion capture is noisy (the `hw` profile: 2 mm, 0.5 deg); closed-loop foot placement and
body stabilisation feed that noise straight into joint set-points, and near full leg
extension IK amplifies it. Smoothing with a time constant of a few control cycles removes most
of it for a lag the static walk does not notice.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.conventions import CONTROL_DT_S
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import (
    exp_so3,
    inverse_transform_points,
    log_so3,
    transform_points,
)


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
        self.R = self.R @ exp_so3(g * log_so3(self.R.T @ np.asarray(R_WB)))
        return self.p.copy(), self.R.copy()

    def filtered(self, est: StateEstimate) -> StateEstimate:
        """The estimate with its body pose smoothed (`update`), and feet from that pose."""
        p, R = self.update(est.p_WB, est.R_WB)
        feet = transform_points(p, R, inverse_transform_points(est.p_WB, est.R_WB, est.p_W_feet))
        return dataclasses.replace(est, p_WB=p, R_WB=R, p_W_feet=feet)
