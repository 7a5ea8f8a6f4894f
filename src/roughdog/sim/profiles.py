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
    except KeyError:
        raise RoughdogError(f"unknown profile {name!r}; known: {', '.join(PROFILES)}") from None
