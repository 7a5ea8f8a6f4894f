"""Configuration of the trot (paper sec. 3.4): one frozen config, options named flat as
campaign specs and the CLI give them (`make_behaviour_config("trot", {...})`)."""

from __future__ import annotations

import dataclasses
from typing import ClassVar

from roughdog import RoughdogError
from roughdog.planning.footsteps import FootstepConfig
from roughdog.planning.stance import StanceConfig

ROUTES = ("value", "straight")


@dataclasses.dataclass(frozen=True)
class TrotConfig:
    """The trot: diagonal pairs (FL, BR) then (FR, BL), each pair one greedy footstep search
    and one step; the body moves at constant velocity between the step centres.

    Each pair step lasts `step_s`: its feet swing for `swing_fraction` of it, then all four
    feet stand. Step length and pace come from the ground ahead (`cadence`): where the
    terrain under the next footholds departs from its local planes by `smooth_height_m` or less the
    `d_body_m` / `step_s` pair applies, from `rough_height_m` on the `_rough` pair, and in
    between a linear blend."""

    # Cadence and step length (target centre `d_body_m` ahead of the feet's centre per pair).
    d_body_m: float = 0.1
    step_s: float = 0.12
    d_body_rough_m: float = 0.04
    step_rough_s: float = 0.32
    smooth_height_m: float = 0.005
    rough_height_m: float = 0.04
    max_d_change_m: float = 0.02  # the step length changes by at most this a pair step ...
    max_step_change_s: float = 0.03  # ... and its duration by at most this
    swing_fraction: float = 0.8  # of a step spent with the pair in the air
    ramp_steps: int = 3  # the first steps lengthen from a third of d_body_m up to it
    # The feet's arcs and the body over a stance.
    swing_height_m: float = 0.02  # apex over the straight line between the step's ends ...
    clearance_m: float = 0.01  # ... and at least this over the terrain along the arc
    max_swing_height_m: float = 0.08
    swing_lead_s: float = 0.02  # command a swinging foot this much ahead on its arc
    reach_down_m: float = 0.01  # arcs end this far below the foothold, so that a foot
    # lagging its servos or a body pitched up still meets the ground on time; touchdown
    # (contact) ends the arc where the foot is
    body_height_m: float = 0.12  # body origin above the feet's centre
    tilt_gain: float = 0.2  # body roll/pitch: this share of the feet plane's (less than the
    # walk's 0.5: a trotting body rolled further over a side slope tipped over downhill)
    preload_m: float = 0.002  # stance feet commanded this far into the ground
    foothold_tolerance_m: float = 0.04  # a foot down this close to its planned foothold is
    # taken to stand there (the next pair is planned from the plan), else where it landed ...
    level_side_slope: float = 0.05  # ... where the side slope is at most this; on ground
    # tilted across the route, where it landed (errors there add up and tip the body)
    # The footstep search (paper: smaller box than the walk's, one step deep).
    half_fore_m: float = FootstepConfig.trot_half_fore_m
    half_lat_m: float = FootstepConfig.trot_half_lat_m
    top_k: int = FootstepConfig.trot_top_k
    route: str = "value"  # the walk's route (value function descent) or "straight"
    route_replan_m: float = 0.04
    costs: str = ""  # a JSON file of footstep cost weights; empty: the hand-set defaults
    # Set-points: plain PD, optionally with the IK's joint rates as velocity set-points and
    # the static gravity torques of the stance legs added (no feedback on the body pose).
    velocity_setpoints: bool = True
    feedforward: float = 0.6  # share of the stance legs' static gravity torques added
    start_s: float = 0.3  # from the stance it was handed to the trot's body pose
    # Failure: the trot stops on four feet and asks to hand over.
    max_tilt_deg: float = 20.0  # body roll or pitch this far from the plan's
    late_touchdown_depth_m: float = 0.02  # a foot not down at its swing's end is lowered ...
    late_touchdown_speed_m_s: float = 0.2  # ... at this speed by at most this much
    max_late_s: float = 0.1  # the step's end waits this long for a late foot
    stop_s: float = 0.4  # time to come to rest on four feet after a failure
    resume_s: float = 0.5  # trot on again after standing this long (0: stay stopped, done)

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {  # inclusive, checked on options
        "d_body_m": (0.0, 0.15),
        "step_s": (0.08, 2.0),
        "d_body_rough_m": (0.0, 0.15),
        "step_rough_s": (0.08, 2.0),
        "smooth_height_m": (0.0, 0.2),
        "rough_height_m": (0.0, 0.2),
        "max_d_change_m": (0.001, 0.15),
        "max_step_change_s": (0.001, 2.0),
        "swing_fraction": (0.3, 1.0),
        "ramp_steps": (0, 20),
        "swing_height_m": (0.0, 0.1),
        "clearance_m": (0.0, 0.1),
        "max_swing_height_m": (0.0, 0.15),
        "swing_lead_s": (0.0, 0.2),
        "reach_down_m": (0.0, 0.05),
        "body_height_m": (0.08, 0.16),
        "tilt_gain": (0.0, 1.0),
        "preload_m": (0.0, 0.02),
        "foothold_tolerance_m": (0.0, 0.2),
        "level_side_slope": (0.0, 2.0),
        "half_fore_m": (0.0, 0.06),
        "half_lat_m": (0.0, 0.05),
        "top_k": (1, 50),
        "feedforward": (0.0, 1.5),
        "route_replan_m": (0.001, 1.0),
        "start_s": (0.01, 5.0),
        "max_tilt_deg": (1.0, 60.0),
        "late_touchdown_depth_m": (0.0, 0.1),
        "late_touchdown_speed_m_s": (0.0, 2.0),
        "max_late_s": (0.0, 2.0),
        "stop_s": (0.05, 5.0),
        "resume_s": (0.0, 10.0),
    }

    def validate(self) -> None:
        """Refuse combinations no single range catches, each in one line."""
        if self.route not in ROUTES:
            raise RoughdogError(f"route {self.route!r} unknown; known: {', '.join(ROUTES)}")
        if self.rough_height_m <= self.smooth_height_m:
            raise RoughdogError(
                f"rough_height_m ({self.rough_height_m:g}) must exceed "
                f"smooth_height_m ({self.smooth_height_m:g})"
            )
        if self.max_swing_height_m < self.swing_height_m:
            raise RoughdogError(
                f"max_swing_height_m ({self.max_swing_height_m:g}) must be at least "
                f"swing_height_m ({self.swing_height_m:g})"
            )
        if self.costs:
            from roughdog.planning.footstep_cost import load_weights

            load_weights(self.costs)  # refused now, not in the first trial

    def footstep_config(self) -> FootstepConfig:
        """The footstep planner's configuration: the walk's, with the trot's box and stance."""
        return dataclasses.replace(
            FootstepConfig(),
            trot_d_body_m=self.d_body_m,
            trot_half_fore_m=self.half_fore_m,
            trot_half_lat_m=self.half_lat_m,
            trot_top_k=self.top_k,
            stance=StanceConfig(body_height_m=self.body_height_m, tilt_gain=self.tilt_gain),
        )


__all__ = ["ROUTES", "TrotConfig"]
