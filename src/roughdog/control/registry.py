"""Behaviours by name: each a frozen config class and a controller built from it.

Walking gaits join this registry as they land; unknown names fail listing the known ones.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable, NamedTuple

from roughdog import RoughdogError
from roughdog.control.base import Controller
from roughdog.control.stand import StandConfig, StandController
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.controller import WalkController
from roughdog.terrain import HeightMap


class Behaviour(NamedTuple):
    config_cls: type
    make: Callable[[Any, HeightMap], Controller]  # (config, course) -> controller
    crosses: bool  # success is crossing the goal line (else: finishing without a fall)


BEHAVIOURS: dict[str, Behaviour] = {
    "stand": Behaviour(StandConfig, lambda config, course: StandController(config),
                       crosses=False),
    "walk": Behaviour(WalkConfig, lambda config, course: WalkController(config, course),
                      crosses=True),
}


def get_behaviour(name: str) -> Behaviour:
    try:
        return BEHAVIOURS[name]
    except KeyError:
        raise RoughdogError(f"unknown behaviour {name!r}; known: {', '.join(BEHAVIOURS)}") from None


def make_behaviour_config(name: str, options: dict[str, Any]):
    """The behaviour's frozen config with `options` replacing defaults; unknown keys fail."""
    cls = get_behaviour(name).config_cls
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(options) - set(fields))
    if unknown:
        raise RoughdogError(f"unknown option(s) {', '.join(unknown)} for behaviour {name!r}; "
                            f"known: {', '.join(fields)}")
    cfg = cls()
    for key, value in options.items():
        default = getattr(cfg, key)
        if isinstance(default, bool) and not isinstance(value, bool):
            raise RoughdogError(f"option {key!r} of {name!r} must be true or false, got {value!r}")
        if isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if type(default) is not type(value):
            raise RoughdogError(f"option {key!r} of {name!r} must be "
                                f"{type(default).__name__}, got {value!r}")
    return dataclasses.replace(cfg, **options)
