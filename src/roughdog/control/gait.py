"""The gait selector (paper sec. 3.2): before every step, rules choose the walk or the trot.

At each step boundary of the gait under way (its `can_hand_over`), a course of a known class
trots if the class is one the trot is trusted on (`trot_classes`, those it crossed on every
development board) and walks otherwise. On a course with no class (or one the rules do not
know) the ground under the present footholds and the next two strides decides, the paper's
"preliminary result" of a learned selector: a model fitted to where the trot failed
(`planning.gait_model`: the shipped one unless `gait_model` names another file; `roughdog
learn-gait` retrains it) gives the chance that the trot fails there from four features of the
height map (among them the paper's height differential of the legs), and the selector trots
where that is at most `max_trot_risk` (once walking, below `resume_trot_risk`), here and where
a trot stopping now would stand; an edge of 2 cm or more across the path in that stretch (a
gap, a wall, a step: `planning.obstacles`, `Obstacle.spans`), ground the model was never shown,
means the walk. A trot that stops after a failure hands over to the walk, which then keeps
going for `walk_after_failure_m` before the trot is tried again. Each switch starts the next
gait from the four-foot stance the last one left; a trot that gives way to the walk is first
brought to rest on a square stance (`TrotController.come_to_rest`), so the walk starts from its
own rectangle, not from one diagonal pair half a stride ahead of the other. Every switch is in
the telemetry (`gaits`).
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

import numpy as np

from roughdog import RoughdogError
from roughdog.control.base import Driven
from roughdog.control.maneuvers.back_climb import BackClimb, BackClimbConfig
from roughdog.control.maneuvers.barrier_cross import BarrierCross, BarrierCrossConfig
from roughdog.control.maneuvers.gap_cross import GapCross, GapCrossConfig
from roughdog.control.maneuvers.selection import ManeuverRules, ahead_of_front_feet, maneuver_for
from roughdog.control.support import polygon_margin_m
from roughdog.control.telemetry import CycleRecord, Telemetry, merged
from roughdog.control.trot import TrotConfig, TrotController
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.controller import WalkController
from roughdog.conventions import CONTROL_DT_S, Leg
from roughdog.planning.gait_model import SHIPPED, GaitModel, ground_features
from roughdog.planning.obstacles import ObstacleConfig
from roughdog.planning.stance import home_offsets_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import JointCommand, StateEstimate
from roughdog.terrain import HeightMap
from roughdog.terrain.generators import TERRAIN_CLASSES

STOPPED_LOOK_M = 0.3  # a gait that stopped short of an obstacle finds it this far ahead
TROT_EDGES = ObstacleConfig(min_rise_m=0.02)  # an edge the trot is not trusted on
GAITS = ("walk", "trot")  # the selector's gaits; its other behaviours are maneuvers
TROT_PREFIX = "trot_"  # the trot's options, as the selector's config names them
SHARED = ("costs", "route")  # options the walk and the trot take together
MANEUVERS = {  # the maneuvers the selector hands over to: name (its options' prefix) -> class
    "back_climb": BackClimb,
    "gap_cross": GapCross,
    "barrier_cross": BarrierCross,
}


@dataclasses.dataclass(frozen=True)
class GaitRules:
    """When the selector trots (lengths in m)."""

    # Classes the trot is used on: those whose every development board it crossed at 7.8 and
    # 10.8 cm (experiments/gait_dev.toml); every other known class walks.
    trot_classes: tuple[str, ...] = ("flat", "slope", "side_slope", "v_ditch")
    ahead_m: float = 0.1  # the two strides read ahead of the feet, this far apart
    stopping_m: float = 0.15  # ... and the ground read again this much further on, where a
    # trot coming to rest would stand
    walk_after_failure_m: float = 0.2  # after the trot stops for a failure, walk this far
    min_segment_s: float = 0.5  # a gait runs at least this long before the next switch
    gait_model: str = ""  # the learned model of where the trot fails ("": the shipped one)
    max_trot_risk: float = 0.1  # trot where its chance of failing is at most this ...
    resume_trot_risk: float = 0.05  # ... and, once walking, go back to it below this
    # (experiments/gait_risk_dev.toml, 6 development mixed courses: 0.1 crossed 5 at 11.6
    # cm/s, 0.05 4, 0.03 5 at 8.9, 0.02 none, the walk alone 3)

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "ahead_m": (0.01, 0.5),
        "stopping_m": (0.0, 1.0),
        "walk_after_failure_m": (0.0, 5.0),
        "min_segment_s": (0.0, 10.0),
        "max_trot_risk": (0.0, 1.0),
        "resume_trot_risk": (0.0, 1.0),
    }


@dataclasses.dataclass(frozen=True)
class GaitConfig:
    """The selector: its rules, the walk and the trot it switches between, and the maneuvers
    it hands over to. Flat option names: the rules' fields, the walk's options as the walk
    names them, the trot's with a `trot_` prefix, each maneuver's with its name as a prefix
    (`barrier_cross_shift_s`); `costs` and `route` go to both gaits unless `trot_costs` /
    `trot_route` say otherwise."""

    rules: GaitRules = GaitRules()
    walk: WalkConfig = WalkConfig()
    trot: TrotConfig = TrotConfig()
    maneuver: ManeuverRules = ManeuverRules()
    back_climb: BackClimbConfig = BackClimbConfig()
    gap_cross: GapCrossConfig = GapCrossConfig()
    barrier_cross: BarrierCrossConfig = BarrierCrossConfig()

    @classmethod
    def options(cls) -> dict[str, tuple[Any, tuple[float, float] | None]]:
        """Every flat option: name -> (default, range or None)."""
        rules = GaitRules()
        out = {
            f.name: (getattr(rules, f.name), GaitRules.RANGES.get(f.name))
            for f in dataclasses.fields(GaitRules)
            if f.name != "trot_classes"
        }
        man = ManeuverRules()
        for f in dataclasses.fields(ManeuverRules):
            out[f.name] = (getattr(man, f.name), ManeuverRules.RANGES.get(f.name))
        out.update(WalkConfig.options())
        trot = TrotConfig()
        for f in dataclasses.fields(TrotConfig):
            out[TROT_PREFIX + f.name] = (getattr(trot, f.name), TrotConfig.RANGES.get(f.name))
        for name, own in cls().maneuver_configs().items():
            for f in dataclasses.fields(own):
                out[f"{name}_{f.name}"] = (getattr(own, f.name), own.RANGES.get(f.name))
        return out

    @classmethod
    def of(cls, **options: Any) -> GaitConfig:
        """The default selector with `options` (flat names) replaced."""
        rule_names = {f.name for f in dataclasses.fields(GaitRules)}
        rules = {k: v for k, v in options.items() if k in rule_names}
        man_names = {f.name for f in dataclasses.fields(ManeuverRules)}
        man = {k: v for k, v in options.items() if k in man_names}
        trot = {k[len(TROT_PREFIX) :]: v for k, v in options.items() if k.startswith(TROT_PREFIX)}
        maneuvers, taken = {}, set()
        for name, own in cls().maneuver_configs().items():
            names = {f"{name}_{f.name}": f.name for f in dataclasses.fields(own)}
            mine = names.keys() & options.keys()
            taken |= mine
            maneuvers[name] = dataclasses.replace(own, **{names[k]: options[k] for k in mine})
        walk = {
            k: v
            for k, v in options.items()
            if k not in rules and k not in man and k not in taken and not k.startswith(TROT_PREFIX)
        }
        for name in SHARED:
            if name in walk:
                trot.setdefault(name, walk[name])
        return cls(
            dataclasses.replace(GaitRules(), **rules),
            WalkConfig.of(**walk),
            dataclasses.replace(TrotConfig(), **trot),
            dataclasses.replace(ManeuverRules(), **man),
            **maneuvers,
        )

    def flat(self) -> dict[str, Any]:
        """Every option by its flat name: what identifies the selector in a campaign."""
        out = dataclasses.asdict(self.rules)
        out.update(self.walk.flat())
        out.update({TROT_PREFIX + k: v for k, v in dataclasses.asdict(self.trot).items()})
        out.update(dataclasses.asdict(self.maneuver))
        for name, own in self.maneuver_configs().items():
            out.update({f"{name}_{k}": v for k, v in dataclasses.asdict(own).items()})
        return out

    def maneuver_configs(self) -> dict[str, Any]:
        """Each maneuver's config by the maneuver's name."""
        return {name: getattr(self, name) for name in MANEUVERS}

    def validate(self) -> None:
        r = self.rules
        if r.gait_model:
            GaitModel.load(r.gait_model)  # refused now, not in the first trial
        if r.resume_trot_risk > r.max_trot_risk:
            raise RoughdogError(
                f"resume_trot_risk ({r.resume_trot_risk:g}) must not exceed "
                f"max_trot_risk ({r.max_trot_risk:g})"
            )
        self.walk.validate()
        self.trot.validate()


@dataclasses.dataclass(eq=False)
class GaitState:
    """The selector's run: the gait under way and its own state, and the gaits before it."""

    gait: str
    inner: Any  # the state of the gait under way
    t_s: float = 0.0  # control time so far
    segment_start_s: float = 0.0
    gaits: list = dataclasses.field(default_factory=list)  # (start time s, gait) of each
    finished: list = dataclasses.field(default_factory=list)  # Telemetry of each gait before
    failed_at_xy: np.ndarray | None = None  # where the trot last stopped for a failure
    handled_s_m: float = -np.inf  # obstacles before this (along the course) are behind us


class GaitSelector(Driven):
    """Walk and trot over one course, switching between them at step boundaries."""

    def __init__(
        self, config: GaitConfig, course: HeightMap, *, params: LittleDogParams = LITTLEDOG
    ):
        config.validate()
        self.config, self.course = config, course
        self.behaviours = {
            "walk": WalkController(config.walk, course, params=params),
            "trot": TrotController(config.trot, course, params=params),
            **make_maneuvers(config, course, params),
        }
        self._home_xy = home_offsets_B(params)[:, :2]
        self.model = GaitModel.load(config.rules.gait_model or SHIPPED)
        self.state: GaitState | None = None

    @property
    def done(self) -> bool:
        """The gait under way gave up short of the goal (a gap no maneuver takes on), a
        maneuver refused its obstacle (the selector hands over only what the gaits cannot
        take: walked on into it, the robot fell or stood there until its time ran out), or a
        maneuver stopped with its trunk resting, from where no gait goes on."""
        return self.state is not None and (
            _walk_stopped(self.state)
            or self._refused(self.state)
            or self._stopped_resting(self.state)
        )

    def start(self, estimate: StateEstimate) -> GaitState:
        gait = self.choose(estimate.p_W_feet, current=None)
        state = GaitState(gait, self.behaviours[gait].start(estimate))
        state.gaits.append((0.0, gait))
        return state

    def step(self, state: GaitState, estimate: StateEstimate) -> tuple[GaitState, JointCommand]:
        current = self.behaviours[state.gait]
        if state.gait not in GAITS:
            if current.over(state.inner) and not (
                self._refused(state) or self._stopped_resting(state)
            ):
                if not self._maybe_maneuver(state, estimate):  # the next obstacle's, or
                    self._switch(state, estimate, "walk")  # walk on
        elif state.t_s > 0.0 and current.can_hand_over(state.inner, estimate):
            if not self._maybe_maneuver(state, estimate):
                self._maybe_switch(state, estimate)
        elif state.gait == "trot" and self._trot_should_rest(state):
            current.come_to_rest(state.inner, estimate)  # then hand over once it stands
        state.inner, command = self.behaviours[state.gait].step(state.inner, estimate)
        state.t_s += CONTROL_DT_S
        if _walk_stopped(state):
            self._maybe_maneuver(state, estimate, look_m=STOPPED_LOOK_M)  # stopped short
        return state, command

    def can_hand_over(self, state: GaitState, estimate: StateEstimate) -> bool:
        return self.behaviours[state.gait].can_hand_over(state.inner, estimate)

    def telemetry_of(self, state: GaitState) -> Telemetry:
        now = self.behaviours[state.gait].telemetry_of(state.inner)
        return merged([*state.finished, now], gaits=tuple(state.gaits))

    def cycle_record(self, state: GaitState) -> CycleRecord:
        record = self.behaviours[state.gait].cycle_record(state.inner)
        return dataclasses.replace(record, gait=state.gait)

    def _refused(self, state: GaitState) -> bool:
        """A maneuver could not be made at its obstacle: the run stops before it."""
        return state.gait not in GAITS and self.behaviours[state.gait].refused(state.inner)

    def _stopped_resting(self, state: GaitState) -> bool:
        """A maneuver under way stopped where it stood with its trunk resting on the terrain
        (a crossing foot short of the barrier's far face, say): the walk's first command
        would count that contact as a fall, so the run ends there, stopped. A maneuver that
        stopped on its feet alone hands back to the walk."""
        if state.gait in GAITS:
            return False
        return self.behaviours[state.gait].stopped_resting(state.inner)

    # ----- the rules -----
    def choose(self, p_W_feet: np.ndarray, *, current: str | None) -> str:
        """The gait for the next strides from this stance (`current`: the one under way)."""
        rules = self.config.rules
        terrain = self.course.terrain_id
        if terrain in TERRAIN_CLASSES:  # the paper's rule: the terrain's class decides
            return "trot" if terrain in rules.trot_classes else "walk"
        look_m = 2.0 * rules.ahead_m + rules.stopping_m
        ob = ahead_of_front_feet(self.course, p_W_feet, look_m, TROT_EDGES)
        if ob is not None and ob.spans:
            return "walk"  # the model knows rough ground, not gaps, walls and steps
        route = self.behaviours["walk"].planner.route
        risk = rules.max_trot_risk if current == "trot" else rules.resume_trot_risk
        s0, _ = route.nearest(p_W_feet[:, :2].mean(axis=0))
        for d in (0.0, rules.stopping_m):  # here, and where a trot stopping now would stand
            shift = route.point_at(s0 + d) - route.point_at(s0)
            stance = p_W_feet + np.array([shift[0], shift[1], 0.0])
            if d > 0:
                stance[:, 2] = self.course.height(stance[:, 0], stance[:, 1])
            x = ground_features(self.course, route, stance, self._home_xy, rules.ahead_m)
            if self.model.p_fail(x) > risk:
                return "walk"
        return "trot"

    def _trot_should_rest(self, state: GaitState) -> bool:
        """At a pair step's start where four feet are not all down (so no hand-over now): is
        the ground ahead of the trot's footholds the walk's?"""
        inner = state.inner
        if inner.t_step != 0.0 or inner.step.kind != "trot":
            return False
        if state.t_s - state.segment_start_s < self.config.rules.min_segment_s:
            return False
        return self.choose(inner.stance_W, current="trot") == "walk"

    def _maybe_switch(self, state: GaitState, estimate: StateEstimate) -> None:
        rules = self.config.rules
        inner = state.inner
        failed = state.gait == "trot" and inner.handover_wanted
        if failed:
            state.failed_at_xy = estimate.p_W_feet[:, :2].mean(axis=0)
            wanted = "walk"
        elif state.t_s - state.segment_start_s < rules.min_segment_s:
            return
        else:
            wanted = self.choose(estimate.p_W_feet, current=state.gait)
            if wanted == "trot" and state.failed_at_xy is not None:
                moved = np.linalg.norm(estimate.p_W_feet[:, :2].mean(axis=0) - state.failed_at_xy)
                if moved < rules.walk_after_failure_m:
                    wanted = "walk"
        if wanted == "walk" and state.gait == "trot" and not failed:
            trot = self.behaviours["trot"]
            if not trot.at_rest(inner):  # square the stance and stand first
                trot.come_to_rest(inner, estimate)
                return
        if wanted != state.gait:
            self._switch(state, estimate, wanted)

    def _maybe_maneuver(
        self, state: GaitState, estimate: StateEstimate, look_m: float | None = None
    ) -> bool:
        """Hand over to the maneuver an obstacle just ahead calls for, if any."""
        found = maneuver_for(
            self.course,
            estimate.p_W_feet,
            self.config.maneuver,
            after_s_m=state.handled_s_m,
            available=self.behaviours,
            look_m=look_m,
        )
        if found is None:
            return False
        name, obstacle = found
        far = obstacle.point(float(np.max(obstacle.far_s_m)), 0.0)
        state.handled_s_m = float(self.course.direction @ far) + 0.01  # tried once only
        self._switch(state, estimate, name)
        return True

    def _switch(self, state: GaitState, estimate: StateEstimate, wanted: str) -> None:
        squared = state.gait == "trot" and state.inner.squared  # the walk's own stance
        state.finished.append(self.behaviours[state.gait].telemetry_of(state.inner))
        state.gait, state.segment_start_s = wanted, state.t_s
        behaviour = self.behaviours[wanted]
        if wanted == "walk" and not squared:
            # from another's stance: lift first the back leg that leaves the roomier triangle
            state.inner = behaviour.start(estimate, lift_first=roomier_back_leg(estimate))
        else:
            state.inner = behaviour.start(estimate)
        state.gaits.append((round(state.t_s, 6), wanted))


def _walk_stopped(state: GaitState) -> bool:
    """The walk under way has stopped short (of a gap it cannot step)."""
    return state.gait == "walk" and bool(state.inner.stopped_for)


def make_maneuvers(
    config: GaitConfig, course: HeightMap, params: LittleDogParams
) -> dict[str, Any]:
    """The maneuvers the selector hands over to, each with its config in `config` (the
    front-leg jump is not one: `maneuvers.selection` says why)."""
    own = config.maneuver_configs()
    return {name: cls(own[name], course, params=params) for name, cls in MANEUVERS.items()}


def roomier_back_leg(estimate: StateEstimate) -> int:
    """The back leg whose lift leaves the feet's centre deeper inside the other three feet's
    triangle (a trot's stance has one diagonal pair ahead of the other, so one back leg's
    triangle is much narrower than the other's)."""
    feet = estimate.p_W_feet[:, :2]
    centre = feet.mean(axis=0)
    margins = {
        int(leg): polygon_margin_m(centre, feet[[k for k in range(4) if k != int(leg)]])
        for leg in (Leg.BR, Leg.BL)
    }
    return max(margins, key=margins.get)


__all__ = ["GaitConfig", "GaitRules", "GaitSelector", "GaitState", "roomier_back_leg"]
