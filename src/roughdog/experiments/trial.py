"""One trial: (course, seed, configuration) in, a `TrialResult` out."""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from roughdog import RoughdogError, is_finite_number, show_value
from roughdog.control.registry import get_behaviour, make_behaviour_config
from roughdog.control.telemetry import CycleRecord, Telemetry
from roughdog.conventions import GAIT_CHOICES
from roughdog.experiments.metrics import progress_m
from roughdog.planning.gait_model import SHIPPED
from roughdog.sim.profiles import Profile, get_profile, profile_variant
from roughdog.sim.simulator import Outcome, Rollout, Simulator
from roughdog.sim.start import check_start
from roughdog.terrain import HeightMap

MIN_TIME_LIMIT_S = 0.01  # one control cycle
MAX_TIME_LIMIT_S = 3600.0


@dataclasses.dataclass(frozen=True)
class TrialConfig:
    """A named configuration: which behaviour, under which profile, with which options."""

    name: str = "default"
    behaviour: str = "stand"
    profile: str | Profile = "ideal"  # a profile's name, or a variant of one
    time_limit_s: float = 120.0
    options: tuple[tuple[str, Any], ...] = ()  # behaviour config overrides

    @classmethod
    def from_dict(cls, name: str, table: dict[str, Any], *, where: str = "") -> TrialConfig:
        """From a campaign TOML table: known keys here, the rest are behaviour options; every
        value is checked for its type and range (errors name `where`)."""
        try:
            table = dict(table)
            behaviour = table.pop("behaviour", None)
            gait = table.pop("gait", None)
            if gait is not None:  # a gait names its behaviour: auto (the selector), walk, trot
                if gait not in GAIT_CHOICES:
                    raise RoughdogError(
                        f"'gait' must be one of {', '.join(GAIT_CHOICES)}, got {show_value(gait)}"
                    )
                if behaviour is not None and behaviour != gait:
                    raise RoughdogError(
                        f"'gait' {gait!r} and 'behaviour' {show_value(behaviour)} disagree: "
                        "give one"
                    )
                behaviour = gait
            behaviour = "stand" if behaviour is None else behaviour
            if not isinstance(behaviour, str):
                raise RoughdogError(f"'behaviour' must be a name, got {show_value(behaviour)}")
            profile = table.pop("profile", "ideal")
            if isinstance(profile, dict):
                profile = profile_variant(profile)
            elif not isinstance(profile, str):
                raise RoughdogError(
                    f"'profile' must be a name or a table, got {show_value(profile)}"
                )
            time_limit = table.pop("time_limit_s", cls.time_limit_s)
            if not (
                is_finite_number(time_limit) and MIN_TIME_LIMIT_S <= time_limit <= MAX_TIME_LIMIT_S
            ):
                raise RoughdogError(
                    f"'time_limit_s' must be a number in [{MIN_TIME_LIMIT_S:g}, "
                    f"{MAX_TIME_LIMIT_S:g}], got {show_value(time_limit)}"
                )
            cfg = cls(name, behaviour, profile, float(time_limit), tuple(sorted(table.items())))
            cfg.validate()
        except RoughdogError as exc:
            raise RoughdogError(f"{where}: {exc}" if where else str(exc)) from None
        return cfg

    def validate(self) -> None:
        get_profile(self.profile)
        make_behaviour_config(self.behaviour, dict(self.options))

    def resolved(self) -> dict[str, Any]:
        """Everything that decides a trial besides its course and seed, defaults filled in:
        the behaviour's whole config, the whole profile, the time limit (and the contents of
        a costs file it names, or of the gait model the selector reads)."""
        behaviour = make_behaviour_config(self.behaviour, dict(self.options))
        flat = behaviour.flat() if hasattr(behaviour, "flat") else dataclasses.asdict(behaviour)
        doc = {
            "behaviour": self.behaviour,
            "config": flat,
            "profile": dataclasses.asdict(get_profile(self.profile)),
            "time_limit_s": self.time_limit_s,
        }
        costs = doc["config"].get("costs")
        if costs:
            doc["costs_sha256"] = _file_sha256(costs)
        if "gait_model" in doc["config"]:  # the selector: the model it reads decides too
            doc["gait_model_sha256"] = _file_sha256(doc["config"]["gait_model"] or SHIPPED)
        return json.loads(json.dumps(doc))  # tuples as lists, as read back from a file


def _file_sha256(path: str | Path) -> str:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return "unreadable"


def course_identity(spec) -> dict[str, Any]:
    """What decides a course: its spec, and a file course's contents."""
    doc = dataclasses.asdict(spec)
    if doc.get("shape") is None:  # a class's first shape: as before shapes were named
        doc.pop("shape", None)
    if doc.get("classed", True):  # classed: as before courses could be loaded without
        doc.pop("classed", None)
    if spec.is_file:
        doc = {"terrain": Path(spec.terrain).name, "sha256": _file_sha256(spec.terrain)}
        if not spec.classed:
            doc["classed"] = False
    return doc


def trial_identity(course: dict[str, Any], config: dict[str, Any]) -> str:
    """A short hash of a trial's course and resolved configuration (its seed is kept apart)."""
    text = json.dumps({"course": course, "config": config}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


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
    error: str = ""  # not a result: the simulation blew up (NaN, Inf, a MuJoCo warning)
    identity: str = ""  # `trial_identity` of its course and configuration
    stopped_for: str = ""  # why the behaviour stopped short of the goal (not a fall)
    time_by_gait_s: dict[str, float] = dataclasses.field(default_factory=dict)  # time in
    # each gait, when a gait selector ran (empty: one behaviour throughout)
    analyses: dict[str, Any] = dataclasses.field(default_factory=dict)  # name -> summary of
    # the per-trial analyses its campaign named (`experiments.analyses`)

    @property
    def outcome(self) -> str:
        if self.error:
            return "error"
        if self.success:
            return "success"
        return "fell" if self.fell else ("stopped" if self.stopped_for else "timeout")

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self), sort_keys=False)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> TrialResult:
        """From a parsed line; every field's type checked (TypeError or KeyError if wrong)."""
        values = {}
        for f in dataclasses.fields(cls):
            has_default = (
                f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
            )
            if f.name not in d and has_default:
                continue
            v = d[f.name]
            kinds = _FIELD_KINDS.get(str(f.type), (str,))
            if isinstance(v, bool) and bool not in kinds or not isinstance(v, kinds):
                raise TypeError(f"{f.name}: {v!r}")
            values[f.name] = v
        return cls(**values)


_FIELD_KINDS = {
    "str": (str,),
    "bool": (bool,),
    "int": (int,),
    "float": (int, float),
    "float | None": (int, float, type(None)),
    "dict[str, Any]": (dict,),
    "dict[str, float]": (dict,),
}


def time_by_gait_s(gaits: tuple[tuple[float, str], ...], end_s: float) -> dict[str, float]:
    """Seconds spent in each gait of a selector's run ((start time s, gait) in turn)."""
    out: dict[str, float] = {}
    for (t0, gait), t1 in zip(gaits, [t for t, _ in gaits[1:]] + [end_s]):
        out[gait] = round(out.get(gait, 0.0) + max(0.0, t1 - t0), 3)
    return out


class TrialRun(NamedTuple):
    result: TrialResult
    rollout: Rollout
    telemetry: Telemetry  # the behaviour's account of the run, for plots and analyses
    cycles: tuple[CycleRecord, ...] = ()  # one per control cycle, when asked for


class _Recording:
    """A behaviour, as the simulator drives it, keeping each cycle's record."""

    def __init__(self, behaviour):
        self.behaviour, self.cycles = behaviour, []

    @property
    def done(self) -> bool:
        return self.behaviour.done

    def reset(self, estimate) -> None:
        self.behaviour.reset(estimate)

    def __call__(self, estimate):
        command = self.behaviour(estimate)
        self.cycles.append(self.behaviour.cycle_record(self.behaviour.state))
        return command


def run_trial(
    course: HeightMap,
    *,
    seed: int,
    config: TrialConfig,
    terrain_label: str | None = None,
    record_cycles: bool = False,
) -> TrialRun:
    """Run one crossing (or behaviour) and measure it; a start the robot cannot stand on is
    refused (RoughdogError) before anything runs. `record_cycles` keeps a record of every
    control cycle (phase, plan clock, moving leg) in the run."""
    check_start(course)
    behaviour = get_behaviour(config.behaviour)
    controller = behaviour.make(
        make_behaviour_config(config.behaviour, dict(config.options)), course
    )
    sim = Simulator(course, profile=config.profile, seed=seed)
    p0 = sim.physics.body_position()
    driven = _Recording(controller) if record_cycles else controller
    rollout = sim.run(driven, time_limit_s=config.time_limit_s, stop_at_goal=behaviour.crosses)
    p1 = sim.physics.body_position()
    crossed = rollout.outcome is Outcome.CROSSED
    if rollout.outcome is Outcome.ERROR:
        p1 = p0
    telemetry = controller.telemetry()
    # A behaviour that does not cross succeeds by finishing, not by refusing to start.
    finished = rollout.outcome is Outcome.DONE and not telemetry.stopped_for
    success = crossed if behaviour.crosses else finished
    distance = (
        float(np.linalg.norm(course.goal - course.start[:2]))
        if crossed
        else progress_m(p0[:2], p1[:2], course.direction)
    )
    err = telemetry.foot_tracking_error_m
    if err is not None and not np.isfinite(err):
        err = None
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
        recoveries=int(telemetry.recoveries),
        foot_tracking_error_cm=None if err is None else round(100.0 * err, 3),
        steps=int(telemetry.steps),
        wall_s=round(rollout.wall_s, 3),
        realtime_factor=round(rollout.realtime_factor, 2),
        error=rollout.error,
        stopped_for="" if crossed or rollout.outcome is Outcome.FELL else telemetry.stopped_for,
        time_by_gait_s=time_by_gait_s(telemetry.gaits, rollout.time_s),
    )
    return TrialRun(result, rollout, telemetry, tuple(driven.cycles) if record_cycles else ())
