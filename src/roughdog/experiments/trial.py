"""One trial: (course, seed, configuration) in, a `TrialResult` out."""

from __future__ import annotations

import dataclasses
import json
from typing import Any, NamedTuple

import numpy as np

from roughdog.control.registry import get_behaviour, make_behaviour_config
from roughdog.experiments.metrics import progress_m
from roughdog.sim.profiles import Profile, get_profile, profile_variant
from roughdog.sim.simulator import Outcome, Rollout, Simulator
from roughdog.terrain import HeightMap


@dataclasses.dataclass(frozen=True)
class TrialConfig:
    """A named configuration: which behaviour, under which profile, with which options."""

    name: str = "default"
    behaviour: str = "stand"
    profile: str | Profile = "ideal"  # a profile's name, or a variant of one
    time_limit_s: float = 120.0
    options: tuple[tuple[str, Any], ...] = ()  # behaviour config overrides

    @classmethod
    def from_dict(cls, name: str, table: dict[str, Any]) -> TrialConfig:
        """From a campaign TOML table: known keys here, the rest are behaviour options."""
        table = dict(table)
        behaviour = table.pop("behaviour", "stand")
        profile = table.pop("profile", "ideal")
        if isinstance(profile, dict):
            profile = profile_variant(profile)
        time_limit = float(table.pop("time_limit_s", cls.time_limit_s))
        cfg = cls(name, behaviour, profile, time_limit, tuple(sorted(table.items())))
        cfg.validate()
        return cfg

    def validate(self) -> None:
        get_profile(self.profile)
        make_behaviour_config(self.behaviour, dict(self.options))


@dataclasses.dataclass(frozen=True)
class TrialResult:
    terrain: str
    terrain_id: str
    max_height_cm: float
    seed: int
    config: str
    success: bool
    fell: bool
    timeout: bool
    time_s: float
    distance_m: float
    speed_cm_s: float
    recoveries: int
    foot_tracking_error_cm: float | None
    steps: int
    wall_s: float
    realtime_factor: float

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self), sort_keys=False)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> TrialResult:
        return cls(**{f.name: d[f.name] for f in dataclasses.fields(cls)})


class TrialRun(NamedTuple):
    result: TrialResult
    rollout: Rollout
    controller: Any  # the behaviour's controller, for plots of its plans


def run_trial(course: HeightMap, *, seed: int, config: TrialConfig,
              terrain_label: str | None = None) -> TrialRun:
    """Run one crossing (or behaviour) and measure it."""
    behaviour = get_behaviour(config.behaviour)
    controller = behaviour.make(make_behaviour_config(config.behaviour, dict(config.options)),
                                course)
    sim = Simulator(course, profile=config.profile, seed=seed)
    p0 = sim.physics.body_position()
    rollout = sim.run(controller, time_limit_s=config.time_limit_s,
                      stop_at_goal=behaviour.crosses)
    p1 = sim.physics.body_position()
    crossed = rollout.outcome is Outcome.CROSSED
    success = crossed if behaviour.crosses else rollout.outcome is Outcome.DONE
    distance = (float(np.linalg.norm(course.goal - course.start[:2])) if crossed
                else progress_m(p0[:2], p1[:2], course.direction))
    err = getattr(controller, "foot_tracking_error_m", None)
    result = TrialResult(
        terrain=terrain_label or course.name or "course",
        terrain_id=course.terrain_id,
        max_height_cm=round(100.0 * course.max_height_m, 2),
        seed=seed,
        config=config.name,
        success=bool(success),
        fell=rollout.outcome is Outcome.FELL,
        timeout=rollout.outcome is Outcome.TIMEOUT,
        time_s=round(rollout.time_s, 3),
        distance_m=round(distance, 4),
        speed_cm_s=round(100.0 * distance / rollout.time_s, 3) if rollout.time_s > 0 else 0.0,
        recoveries=int(controller.recoveries),
        foot_tracking_error_cm=None if err is None else round(100.0 * err, 3),
        steps=int(getattr(controller, "steps", 0)),
        wall_s=round(rollout.wall_s, 3),
        realtime_factor=round(rollout.realtime_factor, 2),
    )
    return TrialRun(result, rollout, controller)
