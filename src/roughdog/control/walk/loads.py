"""The walk's load hand-over and rolling feet: functions of its state.

Beyond the paper, the load is handed from foot to foot rather than switched: the
feed-forward takes a foot's share off it before its swing, on four feet the stance is
twisted until each foot carries its share, and a stance foot that lost the ground is pressed
down until it finds it. Without this the stiff, position-controlled stance rests on a
diagonal pair on uneven ground, and a lift drops the body onto feet that carried nothing.
A stance foot's held position also follows its ball as it rolls.
"""

from __future__ import annotations

import numpy as np

from roughdog.control.feedforward import vertical_force_shares
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.plan import StepPlan
from roughdog.control.walk.state import WalkState
from roughdog.conventions import CONTROL_DT_S
from roughdog.robot.kinematics import lower_leg_rotations_B
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import log_so3_batch
from roughdog.terrain import HeightMap

TWIST = np.array([1.0, -1.0, -1.0, 1.0])  # FL, FR, BL, BR: the stance's one free load mode


def roll_stance_feet(
    s: WalkState, est: StateEstimate, stance: np.ndarray, course: HeightMap, radius_m: float
) -> None:
    """Move each stance foot's held position as its ball rolls: the centre of a ball that
    rolls without slipping moves by r (dphi x n) when it turns by dphi. Over a stance the
    lower leg turns by up to a radian, and a centre held where it came down would be out
    by a centimetre, which the servos fight and the support triangle misplaces."""
    s.roll_on &= stance
    start = stance & est.contact & ~s.roll_on
    rolling = s.roll_on & est.contact
    if not (start.any() or rolling.any()):
        return
    R_W_lower = est.R_WB @ lower_leg_rotations_B(est.q)
    if start.any():  # the first cycle on the ground: roll on from here
        s.roll_p0[start] = s.stance_W[start]
        s.roll_R0[start] = R_W_lower[start]
        s.roll_n[start] = course.normal(s.stance_W[start, 0], s.stance_W[start, 1])
        s.roll_on |= start
    if rolling.any():
        M = R_W_lower[rolling] @ s.roll_R0[rolling].transpose(0, 2, 1)
        dphi = log_so3_batch(M)
        n = s.roll_n[rolling]
        r_x_n = np.column_stack(
            [
                dphi[:, 1] * n[:, 2] - dphi[:, 2] * n[:, 1],
                dphi[:, 2] * n[:, 0] - dphi[:, 0] * n[:, 2],
                dphi[:, 0] * n[:, 1] - dphi[:, 1] * n[:, 0],
            ]
        )
        s.stance_W[rolling] = s.roll_p0[rolling] + radius_m * r_x_n


def restart_rolling(s: WalkState, leg: int | slice) -> None:
    """The held position of `leg` was set anew: roll on from there."""
    s.roll_on[leg] = False


def load_weights(s: WalkState, plan: StepPlan, stance: np.ndarray, cfg: WalkConfig) -> np.ndarray:
    """Per-foot weights of the feed-forward's load shares: a foot about to lift hands its
    load over in the last `unload_s` before its swing, a foot just down takes it back
    over `settle_s`; a step in the torques would jolt the body at each lift-off."""
    w = stance.astype(float)
    if cfg.execution.settle_s > 0:
        w *= 1.0 - s.settle_s / cfg.execution.settle_s
    if cfg.execution.unload_s > 0:
        for leg, t0 in zip(plan.legs, plan.swing_start_s):
            if t0 > s.t_plan and stance[leg] and leg not in s.touched:
                w[leg] *= min((t0 - s.t_plan) / cfg.execution.unload_s, 1.0)
                break  # only the next swing's foot
    return np.clip(w, 0.05, 1.0) * stance


def balance_loads(
    s: WalkState,
    est: StateEstimate,
    stance: np.ndarray,
    load_w: np.ndarray,
    cog_xy: np.ndarray,
    cfg: WalkConfig,
    weight_n: float,
) -> None:
    """On four feet, twist the stance (one diagonal pair down, the other up) until the
    feet carry their planned shares of the weight. Statics fix every other part of
    the load distribution; this one is set by millimetres of height-map and servo
    error, and a stiff stance on uneven ground otherwise rests on a diagonal pair, so
    that lifting a foot drops the body onto feet that carried nothing. `cog_xy`: where
    the last command put the COG, at the plan's desired body pose."""
    if not stance.all():
        s.level_m[~stance] = 0.0
        return
    share = vertical_force_shares(s.stance_W[:, :2], load_w, cog_xy, weight_n)
    twist = TWIST @ (share - est.f_W_feet[:, 2]) / 4.0  # > 0: FL, BR carry too little
    s.level_m = np.clip(
        s.level_m + cfg.execution.load_gain_m_s_per_n * CONTROL_DT_S * twist * TWIST,
        -cfg.execution.load_level_max_m,
        cfg.execution.load_level_max_m,
    )


def press_unloaded_feet(
    s: WalkState, est: StateEstimate, stance: np.ndarray, cfg: WalkConfig, on_ground
) -> None:
    """A stance foot that lost the ground is pressed down until it finds it again."""
    for leg in np.flatnonzero(stance):
        if est.contact[leg]:
            if s.press_m[leg] > 0:  # found the ground again: stand where it is
                s.stance_W[leg] = on_ground(est.p_W_feet[leg])
                restart_rolling(s, leg)
                s.press_m[leg] = 0.0
        else:
            s.press_m[leg] = min(
                s.press_m[leg] + cfg.swing.late_touchdown_speed_m_s * CONTROL_DT_S,
                cfg.swing.late_touchdown_depth_m,
            )


def unsupported(est: StateEstimate, lifting: int | None) -> list[int]:
    """Before a swing starts: the other feet that are not on the ground to take its load."""
    if lifting is None:
        return []
    return [i for i in range(4) if i != lifting and not est.contact[i]]


def still_loaded(est: StateEstimate, lifting: int | None, cfg: WalkConfig) -> bool:
    """Before a swing starts: its foot still carries weight the others have not taken."""
    if lifting is None or cfg.execution.liftoff_max_n <= 0:
        return False
    return float(est.f_W_feet[lifting, 2]) > cfg.execution.liftoff_max_n
