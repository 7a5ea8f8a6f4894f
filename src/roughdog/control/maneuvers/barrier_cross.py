"""`barrier_cross`: over a barrier statically, the trunk resting on its top, as the paper's did.

On the feet alone a front foot cannot cross a 10.8 cm barrier: its knee, which bends
rearward, needs the hip 3-5 cm past the far face as the foot comes down, and the other
feet cannot hold the body there (`docs/results/maneuvers.md`). So, after closing up in a
crawl, the body raises its nose over the barrier and lowers the trunk onto the top; both
front feet lift at once and cross beside the trunk while the body slides on, held by the
back feet and the top; the back feet come up; the body lifts off, moves on nose down and
rests again; each back foot crosses in turn; still resting, the front feet and then the
back feet step on; the body lifts off past the barrier, the feet are re-placed at their home
spread, and the body comes down to its nominal height.

The resting frames declare the rest (`Keyframe.rest` -> `JointCommand.trunk_rest`), so the
referee does not count that trunk contact as a fall, and carry no gravity feed-forward (the
top takes part of the weight; with it the legs lift the trunk off the top). The feet-only
steps (closing up, re-placing at the end) move the body first to the pose, searched on a
grid, that best keeps the COG inside the other three feet's triangle, every foot within
reach and the trunk clear. The trunk lifts off the top only where the COG stays well inside
the four feet. A script refused from the walk's stance is planned once more with the back
feet stepping onto their home lines, and then once more leniently (a back foot landing 5 mm
nearer the far face, the body settling back less), where either is out of reach.

A barrier slanted across the course (more than `square_min_rad`) is read again along its
normal (`planning.obstacles.squared`) and crossed square to it: the feet first square up
about their centre onto their home lines across that normal, the body keeping the heading
of its stance as they go, and from the trunk's rise on the body heads along the normal. At
run time the script stops where it stands if a
crossing foot did not land past the barrier or the trunk has not passed it when the body is
to come down.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.maneuvers.barrier_plan import LEG_NAMES, BarrierPlan
from roughdog.control.maneuvers.keyframes import (
    Keyframe,
    ScriptedManeuver,
    ScriptState,
)
from roughdog.planning.obstacles import Obstacle, obstacle_ahead, squared
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import StateEstimate
from roughdog.terrain.heightmap import HeightMap


@dataclasses.dataclass(frozen=True)
class BarrierCrossConfig:
    max_start_m: float = 0.3  # refuse a barrier farther than this from the feet's centre
    square_min_rad: float = 0.03  # a barrier slanted more than this: turn square to it
    trunk_clear_m: float = 0.015  # the trunk's bottom above the top when it is not resting
    trunk_around_m: float = 0.02  # ... above the terrain this near it, stepping on the ground
    trunk_pass_m: float = 0.04  # the trunk's end past the far face before the body lowers
    rest_press_m: float = 0.004  # a resting trunk's bottom set this far into the top
    rest_lift_m: float = 0.008  # ... and lifted this far above it to move on
    rest_on_m: float = 0.01  # a resting trunk bears on the terrain this near the top ...
    rest_shift_max_m: float = 0.05  # ... moved up to this far along the course to do so
    foot_clear_m: float = 0.02  # a crossing foot's bottom above the barrier's top
    side_clear_m: float = 0.01  # a foot's side outside the trunk's, or onto its home line
    lift_m: float = 0.03  # a step's rise off the ground, and its last descent
    front_wait_m: float = 0.05  # the front feet come up this far before the near face
    close_step_m: float = 0.04  # ... in steps no longer than this
    back_slack_m: float = 0.1  # ... the back feet to within this of the home span behind
    front_pitch_rad: float = -0.25  # nose up while the front feet cross
    front_hips_in_m: float = -0.005  # the front hips past the near face as the trunk rests
    front_hips_out_m: float = 0.1  # ... and as the front feet land (the body slides on)
    front_land_m: float = 0.1  # the front feet land this far past the far face
    back_wait_m: float = 0.06  # the back feet come up this far before the near face
    back_pitch_rad: float = 0.2  # nose down while the back feet cross
    back_hips_in_m: float = 0.17  # the front hips past the near face as the back feet cross
    back_land_m: float = 0.03  # the back feet land this far past the far face
    settle_back_m: float = 0.02  # then the body goes back this much, still resting ...
    settle_pitch_rad: float = -0.1  # ... nose up this much, as the front feet step on
    slide_short_m: float = 0.05  # the body slides on to this short of its end, still resting
    cog_margin_m: float = 0.02  # COG inside the support triangle by this (feet-only steps)
    off_margin_m: float = 0.04  # ... and inside the four feet by this as the trunk lifts off
    reach_max: float = 0.96  # of the leg's full reach, hip to foot centre
    rest_reach_max: float = 0.98  # ... while the trunk rests on the top (it takes weight)
    body_height_m: float = 0.12  # nominal body origin above the mean foot centre
    tidy_m: float = 0.015  # re-place a foot this far from its home place at the end ...
    tidy_short_m: float = 0.01  # ... the body, where a pose allows, at most this short of its end
    shift_s: float = 1.5  # a body shift
    swing_s: float = 0.8  # a step on the ground
    cross_swing_s: float = 3.0  # a swing over the barrier

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {  # inclusive, checked on options
        "max_start_m": (0.05, 1.0),
        "square_min_rad": (0.0, 1.0),
        "trunk_clear_m": (0.0, 0.05),
        "trunk_around_m": (0.0, 0.05),
        "trunk_pass_m": (0.0, 0.1),
        "rest_press_m": (0.0, 0.02),
        "rest_lift_m": (0.0, 0.05),
        "rest_on_m": (0.0, 0.2),
        "rest_shift_max_m": (0.0, 0.2),
        "foot_clear_m": (0.005, 0.08),
        "side_clear_m": (0.0, 0.03),
        "lift_m": (0.005, 0.1),
        "front_wait_m": (0.02, 0.15),
        "close_step_m": (0.01, 0.15),
        "back_slack_m": (0.0, 0.1),
        "front_pitch_rad": (-0.5, 0.5),
        "front_hips_in_m": (-0.1, 0.1),
        "front_hips_out_m": (0.0, 0.2),
        "front_land_m": (0.02, 0.2),
        "back_wait_m": (0.02, 0.15),
        "back_pitch_rad": (-0.5, 0.5),
        "back_hips_in_m": (0.0, 0.3),
        "back_land_m": (0.015, 0.15),
        "settle_back_m": (-0.05, 0.1),
        "settle_pitch_rad": (-0.5, 0.5),
        "slide_short_m": (0.0, 0.15),
        "cog_margin_m": (0.0, 0.05),
        "off_margin_m": (0.0, 0.1),
        "reach_max": (0.5, 1.0),
        "rest_reach_max": (0.5, 1.0),
        "body_height_m": (0.08, 0.16),
        "tidy_m": (0.0, 0.1),
        "tidy_short_m": (0.0, 0.1),
        "shift_s": (0.1, 5.0),
        "swing_s": (0.1, 5.0),
        "cross_swing_s": (0.1, 10.0),
    }


class BarrierCross(ScriptedManeuver, Driven):
    """The barrier cross as a key-frame script (`keyframes.ScriptedManeuver`)."""

    name = "barrier_cross"

    def __init__(
        self, config: BarrierCrossConfig, course: HeightMap, *, params: LittleDogParams = LITTLEDOG
    ):
        super().__init__(config, course, params=params)
        self.obstacle: Obstacle | None = None

    def script(self, estimate: StateEstimate) -> list[Keyframe] | str:
        c = self.config
        if self.course is None:
            return "no course to read the barrier from"
        centre_xy = estimate.p_W_feet[:, :2].mean(axis=0)
        ob = obstacle_ahead(self.course, centre_xy, "barrier", max_ahead_m=c.max_start_m)
        if isinstance(ob, str):
            return ob
        square = abs(ob.yaw_rad) > c.square_min_rad
        if square:
            ob = squared(self.course, ob)
            if ob is None:
                return "the slanted barrier is no barrier read square to it"
        self.obstacle = ob
        if square:
            tries = [{"square": True}, {"square": True, "lenient": True}]
        else:  # then the back feet on their home lines; then lenient too
            tries = [{}, {"home_lines": True}, {"home_lines": True, "lenient": True}]
        first = ""
        for kw in tries:
            frames = BarrierPlan(self, ob, estimate, **kw).build()
            if not isinstance(frames, str):
                return frames
            first = first or frames
        return first

    def step(self, state: ScriptState, estimate: StateEstimate):
        """As scripted, except that the script stops where it stands if a crossing foot did
        not land past the barrier (it would go on to step on from the top) or the trunk has
        not passed it when the body is to come down."""
        if state.frames and not state.finished and state.t_phase_s == 0.0:
            k = state.k
            if k and state.frames[k - 1].swing and state.frames[k - 1].label.endswith(" over"):
                leg = state.frames[k - 1].swing[-1]
                if not self.past(estimate.p_W_feet[leg]):
                    state.stopped_for = (
                        f"{self.name}: the {LEG_NAMES[leg]} foot did not land past the barrier"
                    )
            if state.frames[k].label == "lower" and not self.trunk_past(estimate):
                state.stopped_for = f"{self.name}: the trunk is still over the barrier"
            if state.stopped_for:  # hold the pose reached so far
                state.frames = state.frames[:k] or [state.start]
                state.k, state.finished = len(state.frames), True
        return super().step(state, estimate)

    def trunk_past(self, estimate: StateEstimate) -> bool:
        """Whether the trunk's rear end has passed the barrier's far face."""
        ob, hx = self.obstacle, self.params.body_box_half_m[0]
        rear = estimate.p_WB + estimate.R_WB @ np.array([-hx, 0.0, 0.0])
        s, _ = ob.frame(rear[:2])
        return bool(s > float(np.max(ob.far_s_m)) + 0.005)

    def past(self, p_W: np.ndarray) -> bool:
        """Whether a foot stands past the barrier's far face on its line."""
        s, lat = self.obstacle.frame(p_W[:2])
        return bool(s > self.obstacle.far_s_at(lat) + self.params.foot_radius_m)


__all__ = ["BarrierCross", "BarrierCrossConfig"]
