"""The walk's two ways out of trouble, as functions of its state and planner.

Recovery (paper section 4.1): when the COG leaves the support triangle of a swing, the
swinging foot is put down on a foothold already known to be good and the COG is shifted
again. Repair: a support foot that found no ground (a shin on a rock, say) is stepped again,
under the feet rather than a stride ahead, before the walk goes on.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.control.support import project_into_polygon
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.plan import ShiftedBody, StepPlan, Trajectory
from roughdog.control.walk.planner import WalkPlanner
from roughdog.control.walk.state import WalkState
from roughdog.robot.cog import cog_B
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
    s.begin(_reshift(s.stance_W, moving, lower, est, R_planned, planner))


def _reshift(
    stance_W: np.ndarray,
    leg: int,
    lower: Trajectory,
    est: StateEstimate,
    R_to_WB: np.ndarray,
    planner: WalkPlanner,
) -> StepPlan:
    """Put `leg` down along `lower` while the COG moves back over the other three feet and
    the body turns from its present attitude to `R_to_WB` (the planned one)."""
    others = [i for i in range(4) if i != leg]
    cog_W = est.p_WB + est.R_WB @ cog_B(est.q, planner.params)
    safe = project_into_polygon(cog_W[:2], stance_W[others, :2], inset_m=planner.margin_m)
    p_to = est.p_WB + np.r_[safe - cog_W[:2], 0.0]
    return StepPlan(
        (leg,),
        stance_W.copy(),
        np.asarray(lower.position(lower.duration))[None],
        (0.0,),
        (lower,),
        ShiftedBody(est.p_WB, p_to, est.R_WB, lower.duration, R_to_WB),
        lower.duration,
        kind="recovery",
    )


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
