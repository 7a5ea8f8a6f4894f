"""Which maneuver an obstacle ahead calls for (paper sec. 3.2: the gait selector triggers the
specialised maneuvers at their obstacles).

The obstacle is read from the height map ahead of the front feet (`planning.obstacles`). On a
course of a known class only that class's obstacles count (a tall rock is not a barrier); on
a course with no class every obstacle that spans the path does (`Obstacle.spans`: on rough
ground a rock or a log reads as a barrier or a step on the centre line). A gap calls for the
gap cross, a barrier taller than the walk steps over for the barrier cross, a step up taller
than the walk climbs for the back-leg climb, which puts the front feet and then the back feet
on the step. The front-leg jump is not chosen: it leaves the back feet below the step, and
the climb alone did better (scaled steps at 7.8 cm, family A: the climb 5 of 8, the jump then
the walk 2, the jump then the climb 3; `docs/results/maneuvers.md`).
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from roughdog.conventions import Leg
from roughdog.planning.obstacles import Obstacle, ObstacleConfig, find_obstacle
from roughdog.terrain import HeightMap

# The obstacles each class's maneuvers are for; classes not named have none.
CLASS_OBSTACLES: dict[str, tuple[str, ...]] = {
    "gap": ("gap",),
    "barrier": ("barrier",),
    "steps": ("step_up",),
    "scaled_steps": ("step_up", "gap"),  # the floor between two blocks reads as a gap
}
ANY_OBSTACLE = ("gap", "barrier", "step_up")  # a course with no class
FRONT = [int(Leg.FL), int(Leg.FR)]


@dataclasses.dataclass(frozen=True)
class ManeuverRules:
    """When the selector hands over to a maneuver (lengths in m)."""

    maneuvers: bool = True  # False: the walk and the trot only
    trigger_m: float = 0.12  # an obstacle whose near edge is this close to the front feet
    barrier_min_m: float = 0.07  # barriers at least this tall are crossed by the maneuver;
    # the walk steps over lower ones (6.4 cm: the cross 0 of 16, the walk 11; barrier_threshold)
    step_min_m: float = 0.06  # steps up at least this tall are climbed by the back climb

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "trigger_m": (0.0, 0.5),
        "barrier_min_m": (0.0, 0.3),
        "step_min_m": (0.0, 0.3),
    }


def ahead_of_front_feet(
    course: HeightMap,
    p_W_feet: np.ndarray,
    look_m: float,
    config: ObstacleConfig = ObstacleConfig(),
) -> Obstacle | None:
    """The first obstacle within `look_m` ahead of the front feet."""
    front = p_W_feet[FRONT, :2].mean(axis=0)
    return find_obstacle(
        course, front - 0.02 * course.direction, look_m=look_m + 0.02, config=config
    )


def maneuver_for(
    course: HeightMap,
    p_W_feet: np.ndarray,
    rules: ManeuverRules,
    *,
    after_s_m: float = -np.inf,
    available=None,
    look_m: float | None = None,
) -> tuple[str, Obstacle] | None:
    """The maneuver for the obstacle within `trigger_m` of the front feet, if one is called
    for (None: walk on). Obstacles whose near edge lies before `after_s_m` along the course
    (one already handled) are passed by; so are maneuvers not in `available` (None: all).
    `look_m` replaces `trigger_m` (a walk that stopped short of a gap looks farther)."""
    if not rules.maneuvers:
        return None
    kinds = CLASS_OBSTACLES.get(course.terrain_id, ()) if course.terrain_id else ANY_OBSTACLE
    if not kinds:
        return None
    found = ahead_of_front_feet(course, p_W_feet, rules.trigger_m if look_m is None else look_m)
    if found is None or found.kind not in kinds or not (course.terrain_id or found.spans):
        return None
    if float(course.direction @ found.point(found.near_s_m[0], 0.0)) < after_s_m:
        return None
    if found.kind == "gap":
        name = "gap_cross"
    elif found.kind == "barrier":
        name = "barrier_cross" if found.top_z_m - found.near_z_m >= rules.barrier_min_m else ""
    elif found.rise_m >= rules.step_min_m:
        name = "back_climb"
    else:
        name = ""
    if not name or (available is not None and name not in available):
        return None
    return name, found


__all__ = ["CLASS_OBSTACLES", "ManeuverRules", "maneuver_for", "ahead_of_front_feet"]
