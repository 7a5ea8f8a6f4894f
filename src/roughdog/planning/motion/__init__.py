"""Motion planning of the static walk: foot swing and COG spline QPs, and the box baseline.

`motion_planner(name)` gives the pair of planners a walking controller calls: "cso" (cubic
spline optimisation, paper sec. 5) or "box" (the paper's previous method, Table 4).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from roughdog import RoughdogError
from roughdog.planning.motion.box import BoxConfig, plan_box_cog, plan_box_swing
from roughdog.planning.motion.cog import CogConfig, CogData, CogPlan, CogProblem, plan_cog
from roughdog.planning.motion.foot import (
    SwingConfig,
    SwingPlan,
    SwingProblem,
    plan_swing,
    plan_swing_with_fallback,
)
from roughdog.planning.motion.qp import PlanStatus, QpSettings


@dataclasses.dataclass(frozen=True)
class MotionPlanner:
    """plan_swing(p_start_W, p_target_W, course, *, duration_s=None) -> SwingPlan;
    plan_cog(problem) -> CogPlan."""

    name: str
    plan_swing: Callable[..., SwingPlan]
    plan_cog: Callable[..., CogPlan]


MOTION_PLANNERS: dict[str, MotionPlanner] = {
    "cso": MotionPlanner("cso", plan_swing_with_fallback, plan_cog),
    "box": MotionPlanner("box", plan_box_swing, plan_box_cog),
}


def motion_planner(name: str) -> MotionPlanner:
    if name not in MOTION_PLANNERS:
        known = ", ".join(MOTION_PLANNERS)
        raise RoughdogError(f"motion_planner: unknown {name!r}; known: {known}")
    return MOTION_PLANNERS[name]


__all__ = [
    "BoxConfig",
    "CogConfig",
    "CogData",
    "CogPlan",
    "CogProblem",
    "MOTION_PLANNERS",
    "MotionPlanner",
    "PlanStatus",
    "QpSettings",
    "SwingConfig",
    "SwingPlan",
    "SwingProblem",
    "motion_planner",
    "plan_box_cog",
    "plan_box_swing",
    "plan_cog",
    "plan_swing",
    "plan_swing_with_fallback",
]
