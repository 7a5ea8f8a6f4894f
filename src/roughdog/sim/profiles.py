"""Disturbance profiles: named, frozen descriptions of how far the simulation is from ideal.

`hw` was fixed before any controller existed, so no result is tuned to it:
foot-terrain friction drawn per 10 cm x 10 cm patch uniformly in [0.6, 1.0]; state-estimate
noise of body position sigma 2 mm, attitude sigma 0.5 deg, joint angles sigma 0.002 rad; one
control cycle (10 ms) of command latency.
"""

from __future__ import annotations

import dataclasses

from roughdog import RoughdogError


@dataclasses.dataclass(frozen=True)
class Profile:
    name: str
    friction_range: tuple[float, float] | None = None  # per-patch foot friction; None: robot's own
    friction_patch_m: float = 0.10
    noise_position_m: float = 0.0
    noise_attitude_rad: float = 0.0
    noise_joint_rad: float = 0.0
    latency_cycles: int = 0
    push: tuple[tuple[float, float, float, float], ...] = ()  # (t_s, fx_N, fy_N, duration_s)
    shin_collisions: bool = True  # False: a counterfactual world whose terrain the shins pass
    # through, to measure what a leg leaning on a rock costs (no profile here turns it off)


PROFILES: dict[str, Profile] = {
    "ideal": Profile("ideal"),
    "hw": Profile(
        "hw",
        friction_range=(0.6, 1.0),
        friction_patch_m=0.10,
        noise_position_m=0.002,
        noise_attitude_rad=0.5 * 3.141592653589793 / 180.0,
        noise_joint_rad=0.002,
        latency_cycles=1,
    ),
}


def get_profile(name: str | Profile) -> Profile:
    """The profile of that name; unknown names fail listing the known ones."""
    if isinstance(name, Profile):
        return name
    try:
        return PROFILES[name]
    except (KeyError, TypeError):
        raise RoughdogError(f"unknown profile {name!r}; known: {', '.join(PROFILES)}") from None


_TUNABLE = ("friction_range", "friction_patch_m", "noise_position_m", "noise_attitude_rad",
            "noise_joint_rad", "latency_cycles", "shin_collisions")


def profile_variant(spec: dict) -> Profile:
    """A named profile with some disturbances changed, from a campaign table such as
    {base = "hw", latency_cycles = 0}: what each disturbance costs. `friction_range = []`
    gives every foot the robot's own friction."""
    spec = dict(spec)
    base = get_profile(spec.pop("base", "ideal"))
    changes = {}
    for key, value in spec.items():
        if key not in _TUNABLE:
            raise RoughdogError(f"profile: unknown key {key!r}; known: base, {', '.join(_TUNABLE)}")
        if key == "friction_range":
            ok = isinstance(value, list) and (value == [] or (
                len(value) == 2 and all(isinstance(v, (int, float)) for v in value)
                and 0 < value[0] <= value[1]))
            if not ok:
                raise RoughdogError(f"profile: friction_range must be [] or [low, high] with "
                                    f"0 < low <= high, got {value!r}")
            value = tuple(float(v) for v in value) or None
        elif key == "shin_collisions":
            if not isinstance(value, bool):
                raise RoughdogError(f"profile: shin_collisions must be true or false, "
                                    f"got {value!r}")
        elif key == "latency_cycles":
            if not (isinstance(value, int) and not isinstance(value, bool) and value >= 0):
                raise RoughdogError(f"profile: latency_cycles must be an integer >= 0, "
                                    f"got {value!r}")
        elif not (isinstance(value, (int, float)) and not isinstance(value, bool) and value >= 0):
            raise RoughdogError(f"profile: {key} must be a number >= 0, got {value!r}")
        else:
            value = float(value)
        changes[key] = value
    if changes.get("friction_patch_m", 1.0) <= 0:
        raise RoughdogError("profile: friction_patch_m must be positive")
    name = base.name + "".join(f",{k}={v}" for k, v in sorted(spec.items()))
    return dataclasses.replace(base, name=name, **changes)
