"""The walk's two ways out of trouble, as functions of its state and planner.

Recovery (paper section 4.1): when the COG leaves the support triangle of a swing, the
swinging foot is put down on a foothold already known to be good and the COG is shifted
again. Repair: a support foot that found no ground (a shin on a rock, say) is stepped again,
under the feet rather than a stride ahead, before the walk goes on.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.planner import WalkPlanner
from roughdog.control.walk.state import WalkState
from roughdog.robot.state import StateEstimate


def put_down_and_reshift(
    s: WalkState, planner: WalkPlanner, cfg: WalkConfig, est: StateEstimate, moving: int
) -> None:
    """Put the swinging foot down, then re-shift the COG over the new stance.

    The foot goes to the planned foothold if the swing is past half way, else to the one it
    left; straight down where it is only if neither can be reached in time."""
    plan = s.plan
    k, tau = plan.swing_at(s.t_plan)
    p_now = est.p_W_feet[moving].copy()
    if k is not None and tau > 0.5 * plan.swings[k].duration:
        spot = plan.targets_W[k].copy()
    else:
        spot = s.stance_W[moving].copy()  # the foothold it lifted from
    spot[2] -= cfg.execution.preload_m
    lower = planner.put_down(p_now, spot, cfg.execution.recovery_lower_s)
    _, R_planned = plan.body_pose(s.t_plan)
    s.begin(planner.recovery(s.stance_W, moving, lower, est.p_WB, est.R_WB, est.q, R_planned))


def replace_foot(s: WalkState, planner: WalkPlanner, est: StateEstimate, leg: int) -> None:
    """Plan a new step, in place under the feet, for a support foot that found no ground."""
    s.wait_s = 0.0
    s.press_m[leg] = 0.0
    p_WB, R_WB = s.plan.body_pose(s.t_plan)
    plan = planner.plan(
        s.stance_W,
        (leg,),
        p_WB=p_WB,
        R_WB=R_WB,
        v_body_xy=np.zeros(2),
        q=est.q,
        horizon=1,
        fresh=True,
        in_place=True,
    )
    if plan is None:
        s.begin(planner.hold(s.stance_W, p_WB, R_WB))
    else:
        s.begin(dataclasses.replace(plan, kind="repair"))
