"""A kinematic preview of a crossing: the route and the footsteps the planners would take if
every step landed where planned (what the teaching page and the Table 6 figure draw)."""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.conventions import WALK_CYCLE
from roughdog.planning.footstep_cost import CostWeights
from roughdog.planning.footsteps import FootstepConfig, FootstepPlanner
from roughdog.planning.route import Route
from roughdog.planning.route_costs import RouteFeatures
from roughdog.planning.route_planner import RoutePlanner
from roughdog.planning.stance import home_feet_W
from roughdog.terrain.heightmap import HeightMap

MAX_STEPS = 400


@dataclasses.dataclass(frozen=True, eq=False)
class PlannedStep:
    leg: int
    stance_W: np.ndarray  # (4, 3) before the step
    box_centre_xy: np.ndarray  # the target centre and yaw that framed its search box
    box_yaw_rad: float
    target_W: np.ndarray  # (3,)


@dataclasses.dataclass(frozen=True, eq=False)
class Preview:
    route: Route
    steps: tuple[PlannedStep, ...]
    reached_goal: bool
    box_half_m: tuple[float, float]  # (fore, lateral) half-sizes of the search boxes


def preview_crossing(
    course: HeightMap,
    weights: CostWeights = CostWeights(),
    *,
    config: FootstepConfig = FootstepConfig(),
    features: RouteFeatures | None = None,
    horizon: int = 1,
) -> Preview:
    """Route from the start, then the walk cycle's footsteps along it until the centre of the
    feet crosses the goal line (or no step is found, or MAX_STEPS). `config`: the footstep
    planner's; a walk's is `WalkConfig.footstep_config()`."""
    route = RoutePlanner(course, weights, features=features).route_from(course.start[:2])
    fp = FootstepPlanner(course, route, config=config, weights=weights)
    feet = home_feet_W(course.start[:2], 0.0, float(course.start[2]))
    feet[:, 2] = fp.foot_centre_z(feet[:, 0], feet[:, 1])
    steps: list[PlannedStep] = []
    reached = False
    for k in range(MAX_STEPS):
        if course.crossed_goal(feet[:, :2].mean(axis=0)):
            reached = True
            break
        leg = WALK_CYCLE[k % 4]
        centre, yaw = fp.box_frame(feet)
        res = fp.plan_or_shorter(feet, leg, horizon=horizon)
        if not res.ok:
            break
        steps.append(PlannedStep(int(leg), feet.copy(), centre, yaw, res.p_W_target.copy()))
        feet[int(leg)] = res.p_W_target
    return Preview(route, tuple(steps), reached, (fp.config.half_fore_m, fp.config.half_lat_m))


__all__ = ["Preview", "PlannedStep", "preview_crossing"]
