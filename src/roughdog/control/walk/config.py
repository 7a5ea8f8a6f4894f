"""Configuration of the static walk: frozen per-part configs composed into one `WalkConfig`,
each quantity defined once. Campaign specs and the CLI name options flat (`d_body_m`,
`recovery`, ...); `WalkConfig.of` and `replaced` route each name to its part."""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

from roughdog import RoughdogError
from roughdog.planning.feasibility import CollisionSpec
from roughdog.planning.footsteps import FootstepConfig
from roughdog.planning.stance import StanceConfig

MOTION_PLANNERS = ("cso", "box")
ROUTES = ("value", "straight")


@dataclasses.dataclass(frozen=True)
class FootstepSettings:
    """The route and the footstep search (paper secs. 3.1, 3.3.1)."""

    # Route: "value": greedy descent on the value function of the body cost map (paper
    # sec. 3.1), descended anew when the feet's centre drifts `route_replan_m` off it;
    # "straight": the line from start to goal.
    route: str = "value"
    route_replan_m: float = 0.04
    horizon: int = 3
    branching: int = 3
    d_body_m: float = 0.08  # target centre this far ahead: a stride of about 13 cm
    # (experiments/stride.toml and stride_fresh.toml measure it against 9 cm)
    max_foothold_slope_deg: float = 30.0  # no foothold on ground steeper than this within
    foothold_slope_radius_m: float = 0.005  # ... this radius of the spot (unless none is)
    max_gap_m: float = 0.06  # a gap wider than this across the route (`planning.gaps`) is
    gap_stop_margin_m: float = 0.03  # not stepped: the walk stops this far short of it. (It
    # walked into a 10 cm one when allowed to; none narrower than 10 cm has been tried.)
    max_trunk_lift_m: float = 0.03  # the body raised by up to this over a stance where its
    trunk_clearance_m: float = 0.025  # trunk would clear the terrain by less than this (a
    # boulder between the feet; docs/results/phase2-development.md)
    # Body pose over a stance: origin this high above the feet's centre, roll and pitch this
    # fraction of the feet plane's tilt (planning.stance).
    body_height_m: float = StanceConfig.body_height_m
    tilt_gain: float = StanceConfig.tilt_gain
    stance_travel_m: float = 0.1  # the stepping leg's knee and shin clear the terrain with
    # the body this much further on, too (where it goes while the foot stands; a stride is
    # about 13 cm): a back foot planted just before a wall or a rock no longer leaves its
    # knee, which points forward, to strike it as the body moves on
    # (docs/results/phase2-development.md, "The knees where the body goes")
    trunk_clearance_radius_m: float = CollisionSpec.body_radius_m  # the default-pose
    # collision check: the trunk's bottom clears the highest terrain within this radius of
    # its points (0: the terrain under them)
    costs: str = ""  # a JSON file of footstep cost weights; empty: the hand-set defaults

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {  # inclusive, checked on options
        "route_replan_m": (0.001, 1.0),
        "horizon": (1, 6),
        "branching": (1, 10),
        "d_body_m": (0.01, 0.2),
        "max_foothold_slope_deg": (1.0, 90.0),
        "foothold_slope_radius_m": (0.001, 0.05),
        "max_gap_m": (0.0, 1.0),
        "gap_stop_margin_m": (0.0, 0.5),
        "max_trunk_lift_m": (0.0, 0.1),
        "trunk_clearance_m": (0.0, 0.1),
        "body_height_m": (0.05, 0.3),
        "tilt_gain": (0.0, 1.0),
        "trunk_clearance_radius_m": (0.0, 0.1),
        "stance_travel_m": (0.0, 0.2),
    }


@dataclasses.dataclass(frozen=True)
class BodySettings:
    """The body (COG) motion between steps (paper eqs. 30-36)."""

    motion_planner: str = "cso"  # "cso": cubic spline optimisation; "box": the older box steps
    cog_margin_m: float = 0.015  # COG waypoints this far inside the support triangles
    shift_s: float = 0.3  # COG shift into the (double) support triangle before a swing pair
    shift_speed_m_s: float = 0.0  # ... lasting at least its distance / this (0: fixed)

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "cog_margin_m": (0.0, 0.05),
        "shift_s": (0.01, 5.0),
        "shift_speed_m_s": (0.0, 1.0),
    }


@dataclasses.dataclass(frozen=True)
class SwingSettings:
    """The swings and their touchdowns."""

    swing_lead_s: float = 0.06  # command a swinging foot where its plan will be this much
    # later, so the lagging servos put it where the plan is now (0: no lead). Without it a
    # foot descending onto a rock is about 2 cm high when its swing's time is up, and the
    # plan waits while it is lowered
    swing_ramp_cone_m: float = 0.03  # a swing's last (first) ramp waypoint lies this close
    # horizontally to its foothold (start): the descent's steepness
    swing_speed_m_s: float = 1.0  # nominal foot speed along a swing's path (most swings
    # then take the swing planner's minimum of 0.25 s)
    touchdown_force_n: float = 1.0  # contact force that counts as touchdown
    early_touchdown_after: float = 0.6  # fraction of a swing after which contact ends it
    late_touchdown_speed_m_s: float = 0.08  # keep lowering a foot that has not touched down
    late_touchdown_depth_m: float = 0.04  # ... by at most this much below its target

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "swing_lead_s": (0.0, 0.5),
        "swing_ramp_cone_m": (0.001, 0.1),
        "swing_speed_m_s": (0.01, 5.0),
        "touchdown_force_n": (0.0, 50.0),
        "early_touchdown_after": (0.0, 1.0),
        "late_touchdown_speed_m_s": (0.0, 1.0),
        "late_touchdown_depth_m": (0.0, 0.1),
    }


@dataclasses.dataclass(frozen=True)
class ExecutionSettings:
    """The closed loop (paper sec. 4) and the load hand-over."""

    # The three closed-loop elements of the paper, each can be switched off for ablations.
    recovery: bool = True  # stability detection and recovery
    stabilization: bool = True  # body stabilisation, alpha-blended T_des^-1 T_cur
    foot_feedback: bool = True  # closed-loop foot placement (IK from the current body pose)
    alpha: float = 0.1  # body stabilisation blend
    pose_filter_s: float = 0.03  # low-pass time constant of the body pose used for feedback
    feedforward: bool = True  # gravity torques on stance legs (the simulated servos sag)
    # The load handed from foot to foot (the three settings below marked *); False switches
    # all three off: the ablation of Table 2's `no_load_handover`.
    load_handover: bool = True
    settle_s: float = 0.4  # a touched-down foot's command moves from the current body pose
    # to the desired one over this long (0: at once)
    unload_s: float = 0.2  # * the feed-forward moves a foot's load off it this long before its
    # swing
    load_gain_m_s_per_n: float = 0.0025  # * on four feet, the diagonal pair carrying less than
    # its share is lowered (the other raised) at this rate per newton (0: off); the loop's
    # gain grows with the contacts' stiffness (sim.world)
    load_level_max_m: float = 0.01  # ... by at most this much
    preload_m: float = 0.002  # stance feet are held this far into the ground
    liftoff_max_n: float = 3.0  # * a swing waits (up to max_wait_s) for its foot's load to
    # fall below this (0: lifts on time)
    max_wait_s: float = 0.6  # before a swing, wait at most this long for the others to be down
    recovery_margin_m: float = 0.02  # COG this far outside its support triangle triggers
    # recovery: noise and the static model make smaller excursions common and harmless
    recovery_lower_s: float = 0.3  # time to put a swinging foot down
    replan_tolerance_m: float = 0.015  # a background plan is reused if feet are within this

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "alpha": (0.0, 1.0),
        "pose_filter_s": (0.0, 1.0),
        "settle_s": (0.0, 5.0),
        "unload_s": (0.0, 2.0),
        "load_gain_m_s_per_n": (0.0, 0.1),
        "load_level_max_m": (0.0, 0.05),
        "preload_m": (0.0, 0.02),
        "liftoff_max_n": (0.0, 50.0),
        "max_wait_s": (0.0, 10.0),
        "recovery_margin_m": (0.0, 0.1),
        "recovery_lower_s": (0.01, 5.0),
        "replan_tolerance_m": (0.0, 0.1),
    }


@dataclasses.dataclass(frozen=True)
class WalkConfig:
    """The static walk (paper section 4) and its planners, part by part."""

    footsteps: FootstepSettings = FootstepSettings()
    body: BodySettings = BodySettings()
    swing: SwingSettings = SwingSettings()
    execution: ExecutionSettings = ExecutionSettings()

    PARTS: ClassVar[tuple[str, ...]] = ("footsteps", "body", "swing", "execution")

    # ----- flat option names, as specs and the CLI give them -----
    @classmethod
    def part_of(cls, name: str) -> str | None:
        """The part that holds option `name`, or None."""
        walk = cls()
        for part in cls.PARTS:
            if name in {f.name for f in dataclasses.fields(getattr(walk, part))}:
                return part
        return None

    @classmethod
    def options(cls) -> dict[str, tuple[Any, tuple[float, float] | None]]:
        """Every flat option: name -> (default, range or None)."""
        out = {}
        for part in cls.PARTS:
            settings = getattr(cls(), part)
            for f in dataclasses.fields(settings):
                out[f.name] = (getattr(settings, f.name), settings.RANGES.get(f.name))
        return out

    @classmethod
    def of(cls, **options: Any) -> WalkConfig:
        """The default walk with `options` (flat names) replaced."""
        return cls().replaced(**options)

    def replaced(self, **options: Any) -> WalkConfig:
        """This walk with `options` (flat names) replaced; unknown names fail."""
        by_part: dict[str, dict[str, Any]] = {}
        for name, value in options.items():
            part = self.part_of(name)
            if part is None:
                raise RoughdogError(f"unknown walk option {name!r}")
            by_part.setdefault(part, {})[name] = value
        return dataclasses.replace(
            self, **{p: dataclasses.replace(getattr(self, p), **v) for p, v in by_part.items()}
        )

    def flat(self) -> dict[str, Any]:
        """Every option by its flat name: what identifies a walk in a campaign's trials."""
        return {k: v for p in self.PARTS for k, v in dataclasses.asdict(getattr(self, p)).items()}

    # ----- derived configurations -----
    def effective(self) -> WalkConfig:
        """The settings the controller runs: `load_handover = False` zeroes its three."""
        if self.execution.load_handover:
            return self
        return self.replaced(unload_s=0.0, load_gain_m_s_per_n=0.0, liftoff_max_n=0.0)

    def footstep_config(self) -> FootstepConfig:
        """The footstep planner's configuration for this walk: what the walk plans, and so
        what a preview of it (the teaching page, the Table 6 figure) and HAL must use."""
        f = self.footsteps
        stance = StanceConfig(body_height_m=f.body_height_m, tilt_gain=f.tilt_gain)
        return dataclasses.replace(
            FootstepConfig(),
            d_body_m=f.d_body_m,
            horizon=f.horizon,
            branching=f.branching,
            max_slope_deg=f.max_foothold_slope_deg,
            slope_radius_m=f.foothold_slope_radius_m,
            max_trunk_lift_m=f.max_trunk_lift_m,
            trunk_clearance_m=f.trunk_clearance_m,
            stance_travel_m=f.stance_travel_m,
            stance=stance,
            collision=CollisionSpec(body_radius_m=f.trunk_clearance_radius_m),
        )

    def validate(self) -> None:
        f, b, s, e = self.footsteps, self.body, self.swing, self.execution
        if b.motion_planner not in MOTION_PLANNERS:
            raise RoughdogError(
                f"motion_planner {b.motion_planner!r} unknown; known: {', '.join(MOTION_PLANNERS)}"
            )
        if f.route not in ROUTES:
            raise RoughdogError(f"route {f.route!r} unknown; known: {', '.join(ROUTES)}")
        if not 0.0 <= e.alpha <= 1.0:
            raise RoughdogError(f"alpha must be in [0, 1], got {e.alpha}")
        if f.horizon < 1 or f.branching < 1:
            raise RoughdogError("horizon and branching must be at least 1")
        if not 0.0 < f.max_foothold_slope_deg <= 90.0:
            raise RoughdogError(
                f"max_foothold_slope_deg must be in (0, 90], got {f.max_foothold_slope_deg}"
            )
        for name, value in (
            ("foothold_slope_radius_m", f.foothold_slope_radius_m),
            ("swing_ramp_cone_m", s.swing_ramp_cone_m),
        ):
            if not value > 0.0:
                raise RoughdogError(f"{name} must be positive, got {value}")
        if f.costs:
            from roughdog.planning.footstep_cost import load_weights

            load_weights(f.costs)  # refused now, not in the first trial
        if f.trunk_clearance_radius_m < 0.0:
            raise RoughdogError(
                f"trunk_clearance_radius_m must be at least 0, got {f.trunk_clearance_radius_m}"
            )
