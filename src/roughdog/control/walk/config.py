"""Configuration of the static walk: one frozen dataclass, variants by `dataclasses.replace`."""

from __future__ import annotations

import dataclasses
from typing import ClassVar

from roughdog.planning.feasibility import CollisionSpec
from roughdog.planning.footsteps import FootstepConfig
from roughdog.planning.stance import StanceConfig

MOTION_PLANNERS = ("cso", "box")
ROUTES = ("value", "straight")


@dataclasses.dataclass(frozen=True)
class WalkConfig:
    """Switches and gains of the walking controller (paper section 4) and its planners."""

    # The three closed-loop elements of the paper, each can be switched off for ablations.
    recovery: bool = True  # stability detection and recovery
    stabilization: bool = True  # body stabilisation, alpha-blended T_des^-1 T_cur
    foot_feedback: bool = True  # closed-loop foot placement (IK from the current body pose)
    alpha: float = 0.1  # body stabilisation blend
    pose_filter_s: float = 0.03  # low-pass time constant of the body pose used for feedback
    motion_planner: str = "cso"  # "cso": cubic spline optimisation; "box": the older box steps
    feedforward: bool = True  # gravity torques on stance legs (the simulated servos sag)
    velocity_setpoints: bool = False  # send the plan's joint velocities with the angles, so
    # the servos damp the velocity error rather than the velocity: without them a foot lags its
    # swing by kd/kp = 43 ms (about 1 cm at touchdown). Off by default: on the development
    # boards the walk fell more often with them
    # Route: "value": greedy descent on the value function of the body cost map (paper
    # sec. 3.1), descended anew when the feet's centre drifts `route_replan_m` off it;
    # "straight": the line from start to goal.
    route: str = "value"
    route_replan_m: float = 0.04
    # Footstep planning.
    horizon: int = 3
    branching: int = 3
    d_body_m: float = 0.08  # target centre this far ahead: a stride of about 13 cm. On the
    # development boards (family A, boards 0-127), 10.5 and 11.7 cm: 115/128 and 89/128
    # against 105/128 and 75/128 with 0.09, about 6 % slower (experiments/stride.toml)
    cog_margin_m: float = 0.015  # COG waypoints this far inside the support triangles
    zmp: bool = False  # ... and the zero-moment point of the planned motion as well. Off:
    # on the development boards it made no difference (10.5 cm: 19/64 with and without)
    max_foothold_slope_deg: float = 30.0  # no foothold on ground steeper than this within
    foothold_slope_radius_m: float = 0.005  # ... this radius of the spot (unless none is)
    foot_rests_on_edges: bool = False  # plan a foot's centre where its sphere rests (on a
    # rock's edge when one is within its radius; the edge's tilt counts toward the slope
    # limit), not at the ground's height there plus the radius. Off: on the development
    # boards, with the knock rule below, against neither: 14/16, 22/32, 20/64 and 2/32 at
    # 6.4, 8, 10.5 and 11.7 cm against 15/16, 25/32, 18/64 and 4/32; and on board A0 at
    # 8 cm 4/10 against 7/10 (10 seeds) with or without the knock rule. With the stiffer
    # contacts and the 9 cm stride, 10.5 and 11.7 cm: 48/64 and 31/64 against 49/64 and 40/64
    # Body pose over a stance: origin this high above the feet's centre, roll and pitch this
    # fraction of the feet plane's tilt (planning.stance).
    body_height_m: float = StanceConfig.body_height_m
    tilt_gain: float = StanceConfig.tilt_gain
    lift_body: bool = False  # raise that pose until the trunk's bottom clears the terrain by
    # the collision margin (within the legs' reach: the footstep search checks the raised pose).
    # Off: it keeps the trunk's nose off the first tall rocks of an 11.7 cm board, but those
    # walks fell further on; on the development boards 11.7 cm 15/64 and 10.5 cm 40/64 with
    # it, against 15/64 and 43/64 without (tilt gain 0.7); with the tilt gain 0.5, 11.7 cm
    # 28/64 against 30/64
    trunk_clearance_radius_m: float = CollisionSpec.body_radius_m  # the default-pose
    # collision check: the trunk's bottom clears the highest terrain within this radius of
    # its points (0: the terrain under them)
    continuous_body: bool = True  # a plan starts the body's attitude and height where the
    # last one left them (False: at the nominal pose over the feet as they came down, which
    # can step the desired roll by 10 degrees). On the development boards, with the swing
    # lead: 10.5 cm 47/128 against 32/128, 8 cm 53/64 against 54/64, 6.4 cm 29/30 against 27/30
    # Timing.
    shift_s: float = 0.3  # COG shift into the (double) support triangle before a swing pair
    shift_speed_m_s: float = 0.0  # ... lasting at least its distance / this (0: fixed)
    swing_lead_s: float = 0.06  # command a swinging foot where its plan will be this much
    # later, so the lagging servos put it where the plan is now (0: no lead). Without it a
    # foot descending onto a rock is about 2 cm high when its swing's time is up, and the
    # plan waits while it is lowered: on the development boards the lead makes the walk
    # about 10 % faster at the same success (6.4, 8 and 10.5 cm: 27/30, 54/64 and 16/64
    # against 29/30, 54/64 and 21/64)
    swing_ramp_cone_m: float = 0.03  # a swing's last (first) ramp waypoint lies this close
    # horizontally to its foothold (start): the descent's steepness
    swing_speed_m_s: float = 1.0  # nominal foot speed along a swing's path (most swings
    # then take the swing planner's minimum of 0.25 s)
    # Touchdown.
    touchdown_force_n: float = 1.0  # contact force that counts as touchdown
    early_touchdown_after: float = 0.6  # fraction of a swing after which contact ends it
    early_touchdown_radius_m: float = 0.0  # ... if the foot is this close to its foothold;
    # further off, the contact is a knock against a rock on the way (the lagging foot cuts
    # the swing's corner) and the swing goes on (0: any contact ends it). In falls on the
    # development boards such a knock, 2 cm above the foothold on a 60-70 degree face, was
    # often the last touchdown. Off: with 1 cm, 10.5 cm 20/64 against 18/64, within the noise
    swing_press_m: float = 0.0  # a swing's command ends this far below its foothold, pressed
    # in over the swing's last 30 % (0: off), so that the lagging foot touches down as the
    # swing's time is up instead of being lowered after it. Off: the walk is faster with it
    # (experiments/reports/time_budget) but falls more (experiments/precursors.toml)
    late_touchdown_speed_m_s: float = 0.08  # keep lowering a foot that has not touched down
    late_touchdown_depth_m: float = 0.04  # ... by at most this much below its target
    settle_s: float = 0.4  # a touched-down foot's command moves from the current body pose
    # to the desired one over this long (0: at once)
    unload_s: float = 0.2  # the feed-forward moves a foot's load off it this long before its
    # swing
    load_gain_m_s_per_n: float = 0.0025  # on four feet, the diagonal pair carrying less than
    # its share is lowered (the other raised) at this rate per newton (0: off). The loop's gain
    # grows with the contacts' stiffness: 0.01 was chosen with MuJoCo's default contacts; with
    # the 4 times stiffer ones (sim.world), on the development boards at 10.5 and 11.7 cm,
    # 0.01: 44/64 and 16/32; 0.005: 45/64 and 37/64; 0.0025: 49/64 and 40/64; 0.00125: 48/64
    # and 34/64
    load_level_max_m: float = 0.01  # ... by at most this much
    preload_m: float = 0.002  # stance feet are held this far into the ground
    rolling_feet: bool = True  # a stance foot's held position follows its ball rolling as its
    # lower leg turns (about 1 cm over a stance); False: held where it came down
    liftoff_max_n: float = 3.0  # a swing waits (up to max_wait_s) for its foot's load to
    # fall below this (0: lifts on time)
    max_wait_s: float = 0.6  # before a swing, wait at most this long for the others to be down
    replace_in_place: bool = True  # ... then step the missing foot to its spot under the
    # feet's centre (False: a step ahead, as in the walk, which can leave a hind foot beside
    # a front one and the stance with no feasible next step)
    # Recovery.
    recovery_margin_m: float = 0.02  # COG this far outside its support triangle triggers
    # recovery: noise and the static model make smaller excursions common and harmless
    recovery_lower_s: float = 0.3  # time to put a swinging foot down
    replan_tolerance_m: float = 0.015  # a background plan is reused if feet are within this
    costs: str = ""  # a JSON file of footstep cost weights; empty: the hand-set defaults

    # Each number's allowed range (inclusive), checked wherever a config is made from options.
    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "alpha": (0.0, 1.0), "pose_filter_s": (0.0, 1.0), "route_replan_m": (0.001, 1.0),
        "horizon": (1, 6), "branching": (1, 10), "d_body_m": (0.01, 0.2),
        "cog_margin_m": (0.0, 0.05), "max_foothold_slope_deg": (1.0, 90.0),
        "foothold_slope_radius_m": (0.001, 0.05), "body_height_m": (0.05, 0.3),
        "tilt_gain": (0.0, 1.0), "trunk_clearance_radius_m": (0.0, 0.1),
        "shift_s": (0.01, 5.0), "shift_speed_m_s": (0.0, 1.0), "swing_lead_s": (0.0, 0.5),
        "swing_ramp_cone_m": (0.001, 0.1), "swing_speed_m_s": (0.01, 5.0),
        "touchdown_force_n": (0.0, 50.0), "early_touchdown_after": (0.0, 1.0),
        "early_touchdown_radius_m": (0.0, 0.1), "swing_press_m": (0.0, 0.05),
        "late_touchdown_speed_m_s": (0.0, 1.0), "late_touchdown_depth_m": (0.0, 0.1),
        "settle_s": (0.0, 5.0), "unload_s": (0.0, 2.0), "load_gain_m_s_per_n": (0.0, 0.1),
        "load_level_max_m": (0.0, 0.05), "preload_m": (0.0, 0.02), "liftoff_max_n": (0.0, 50.0),
        "max_wait_s": (0.0, 10.0), "recovery_margin_m": (0.0, 0.1),
        "recovery_lower_s": (0.01, 5.0), "replan_tolerance_m": (0.0, 0.1),
    }

    def footstep_config(self) -> FootstepConfig:
        """The footstep planner's configuration for this walk: what the walk plans, and so
        what a preview of it (the teaching page, the Table 6 figure) and HAL must use."""
        stance = StanceConfig(body_height_m=self.body_height_m, tilt_gain=self.tilt_gain)
        return dataclasses.replace(FootstepConfig(), d_body_m=self.d_body_m,
                                   horizon=self.horizon, branching=self.branching,
                                   max_slope_deg=self.max_foothold_slope_deg,
                                   slope_radius_m=self.foothold_slope_radius_m,
                                   rest_on_edges=self.foot_rests_on_edges,
                                   lift_body=self.lift_body, stance=stance,
                                   collision=CollisionSpec(
                                       body_radius_m=self.trunk_clearance_radius_m))

    def validate(self) -> None:
        from roughdog import RoughdogError

        if self.motion_planner not in MOTION_PLANNERS:
            raise RoughdogError(f"motion_planner {self.motion_planner!r} unknown; "
                                f"known: {', '.join(MOTION_PLANNERS)}")
        if self.route not in ROUTES:
            raise RoughdogError(f"route {self.route!r} unknown; known: {', '.join(ROUTES)}")
        if not 0.0 <= self.alpha <= 1.0:
            raise RoughdogError(f"alpha must be in [0, 1], got {self.alpha}")
        if self.horizon < 1 or self.branching < 1:
            raise RoughdogError("horizon and branching must be at least 1")
        if not 0.0 < self.max_foothold_slope_deg <= 90.0:
            raise RoughdogError(f"max_foothold_slope_deg must be in (0, 90], "
                                f"got {self.max_foothold_slope_deg}")
        for name in ("foothold_slope_radius_m", "swing_ramp_cone_m"):
            if not getattr(self, name) > 0.0:
                raise RoughdogError(f"{name} must be positive, got {getattr(self, name)}")
        for name in ("early_touchdown_radius_m", "trunk_clearance_radius_m", "swing_press_m"):
            if getattr(self, name) < 0.0:
                raise RoughdogError(f"{name} must be at least 0, got {getattr(self, name)}")
