"""Gravity feed-forward: joint torques that carry the robot's weight on the stance feet.

The PD servos sag by a few hundredths of a radian under load; adding the static torques
tau = -J^T f for the stance feet's share f of the weight removes most of that sag.
"""

from __future__ import annotations

import numpy as np

from roughdog.conventions import GRAVITY_M_S2
from roughdog.robot.kinematics import feet_jacobians_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams


def vertical_force_shares(
    p_xy_feet: np.ndarray,
    stance: np.ndarray,
    cog_xy: np.ndarray,
    weight_N: float,
    rest_xy: np.ndarray | None = None,
) -> np.ndarray:
    """Vertical forces (4,) on the stance feet that balance the weight at the COG, least
    norm. `stance` is a mask, or per-foot weights in [0, 1] (the norm is sum f^2 / w): a
    foot about to lift, or just down, takes a share that shrinks with its weight. `rest_xy`
    (k, 2): where a resting trunk bears too; the feet get only their share."""
    w = np.asarray(stance, dtype=float)
    idx = np.flatnonzero(w > 0)
    f = np.zeros(4)
    if idx.size == 0:
        return f
    pts, root_w = p_xy_feet[idx], np.sqrt(w[idx])
    if rest_xy is not None:
        pts = np.vstack([pts, rest_xy])
        root_w = np.concatenate([root_w, np.ones(len(rest_xy))])
    # Rows: total force, moment about x, moment about y (relative to the COG).
    A = np.vstack([np.ones(len(pts)), (pts - cog_xy).T])
    b = np.array([weight_N, 0.0, 0.0])
    sol, *_ = np.linalg.lstsq(A * root_w, b, rcond=None)
    all_f = np.maximum(root_w * sol, 0.0)
    if all_f.sum() > 0:
        all_f *= weight_N / all_f.sum()
    f[idx] = all_f[: idx.size]
    return f


def gravity_torques(
    q: np.ndarray,
    R_WB: np.ndarray,
    p_W_feet: np.ndarray,
    stance: np.ndarray,
    cog_W: np.ndarray,
    params: LittleDogParams = LITTLEDOG,
    rest_xy: np.ndarray | None = None,
) -> np.ndarray:
    """Feed-forward joint torques (4, 3) Nm for the stance legs (`stance`: a mask or
    per-foot load weights, and `rest_xy`, as in `vertical_force_shares`)."""
    weight = params.total_mass_kg * GRAVITY_M_S2
    fz = vertical_force_shares(p_W_feet[:, :2], stance, cog_W[:2], weight, rest_xy)
    f_B = np.outer(fz, np.asarray(R_WB)[2])  # ground reactions on the feet (4, 3), in B
    return -np.einsum("lji,lj->li", feet_jacobians_B(q, params), f_B)
