"""Behaviours by name: each a frozen config class and a controller built from it.

Gaits and maneuvers join this registry as they land; unknown names fail listing the known ones.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any, NamedTuple

from roughdog import RoughdogError, is_finite_number, show_value
from roughdog.control.base import Behaviour
from roughdog.control.gait import GaitConfig, GaitSelector
from roughdog.control.maneuvers import back_climb, barrier_cross, front_jump, gap_cross
from roughdog.control.stand import StandConfig, StandController
from roughdog.control.trot import TrotConfig, TrotController
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.controller import WalkController
from roughdog.terrain import HeightMap


class Registered(NamedTuple):
    config_cls: type
    make: Callable[[Any, HeightMap], Behaviour]  # (config, course) -> behaviour
    crosses: bool  # success is crossing the goal line (else: finishing without a fall)


BEHAVIOURS: dict[str, Registered] = {
    "stand": Registered(StandConfig, lambda config, course: StandController(config), crosses=False),
    "walk": Registered(
        WalkConfig, lambda config, course: WalkController(config, course), crosses=True
    ),
    "trot": Registered(
        TrotConfig, lambda config, course: TrotController(config, course), crosses=True
    ),
    "auto": Registered(
        GaitConfig, lambda config, course: GaitSelector(config, course), crosses=True
    ),
    # Maneuvers alone (start the robot before the obstacle): success is ending on four feet.
    "front_jump": Registered(front_jump.FrontJumpConfig, front_jump.FrontJump, crosses=False),
    "back_climb": Registered(back_climb.BackClimbConfig, back_climb.BackClimb, crosses=False),
    "gap_cross": Registered(gap_cross.GapCrossConfig, gap_cross.GapCross, crosses=False),
    "barrier_cross": Registered(
        barrier_cross.BarrierCrossConfig, barrier_cross.BarrierCross, crosses=False
    ),
}


def get_behaviour(name: str) -> Registered:
    try:
        return BEHAVIOURS[name]
    except (KeyError, TypeError):
        raise RoughdogError(
            f"unknown behaviour {show_value(name)}; known: {', '.join(BEHAVIOURS)}"
        ) from None


def _options(cls) -> dict[str, tuple[Any, tuple[float, float] | None]]:
    """A behaviour config's options: name -> (default, range or None)."""
    if hasattr(cls, "options"):
        return cls.options()
    ranges, default = getattr(cls, "RANGES", {}), cls()
    return {f.name: (getattr(default, f.name), ranges.get(f.name)) for f in dataclasses.fields(cls)}


def make_behaviour_config(name: str, options: dict[str, Any]):
    """The behaviour's frozen config with `options` (flat names) replacing defaults. Unknown
    keys, wrong types (a bool for a number, 1.7 for an integer), non-finite numbers and
    numbers outside the config's ranges are refused, naming the option."""
    cls = get_behaviour(name).config_cls
    known = _options(cls)
    unknown = sorted(set(options) - set(known), key=str)
    if unknown:
        raise RoughdogError(
            f"unknown option(s) {', '.join(map(show_value, unknown[:5]))} for behaviour "
            f"{name!r}; known: {', '.join(known)}"
        )
    values = {}
    for key, value in options.items():
        default, span = known[key]
        where = f"option {key!r} of {name!r}"
        if isinstance(default, bool):
            if not isinstance(value, bool):
                raise RoughdogError(f"{where} must be true or false, got {show_value(value)}")
        elif isinstance(default, (int, float)):
            kinds = (int,) if isinstance(default, int) else (int, float)
            if isinstance(value, bool) or not isinstance(value, kinds):
                kind = "an integer" if kinds == (int,) else "a number"
                raise RoughdogError(f"{where} must be {kind}, got {show_value(value)}")
            lo, hi = span  # every number has a range (tested)
            if not (is_finite_number(value) and lo <= value <= hi):
                raise RoughdogError(f"{where} must be in [{lo:g}, {hi:g}], got {show_value(value)}")
            value = type(default)(value)
        elif type(default) is not type(value):
            raise RoughdogError(
                f"{where} must be {type(default).__name__}, got {show_value(value)}"
            )
        values[key] = value
    cfg = cls.of(**values) if hasattr(cls, "of") else dataclasses.replace(cls(), **values)
    if hasattr(cfg, "validate"):
        cfg.validate()
    return cfg
