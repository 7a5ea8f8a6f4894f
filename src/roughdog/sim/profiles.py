"""Disturbance profiles: named, frozen descriptions of how far the simulation is from ideal.

`hw` was fixed before any controller existed, so no result is tuned to it:
foot-terrain friction drawn per 10 cm x 10 cm patch uniformly in [0.6, 1.0]; state-estimate
noise of body position sigma 2 mm, attitude sigma 0.5 deg, joint angles sigma 0.002 rad; one
control cycle (10 ms) of command latency.

Two faults to measure what the walk survives, both off in `hw` and `ideal`: random pushes (a
horizontal force of `push_force_n` on the trunk for `push_duration_s`, in a random direction, at
random times `push_interval_s` apart on average) and slippery patches (`slip_fraction` of the
friction patches at `slip_friction`). The simulator draws them from generators of their own,
derived from the trial's seed, so turning them on leaves every other draw of a trial as it
was.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from roughdog import RoughdogError, is_finite_number, show_value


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
    push_force_n: float = 0.0  # > 0: random pushes of this size (see RandomPushes)
    push_duration_s: float = 0.1
    push_interval_s: float = 5.0  # mean time from one push's start to the next's
    slip_fraction: float = 0.0  # this share of the friction patches is slippery
    slip_friction: float = 0.3

    def random_pushes(self, rng: np.random.Generator) -> RandomPushes | None:
        """This profile's random pushes, drawn from rng as time goes on; None without them."""
        return RandomPushes(self, rng) if self.push_force_n > 0 else None

    def slippery_patches(self, shape: tuple[int, int], rng: np.random.Generator) -> np.ndarray:
        """A (ny, nx) mask of the slippery patches: round(slip_fraction * ny * nx) of them,
        chosen uniformly."""
        n = shape[0] * shape[1]
        mask = np.zeros(n, dtype=bool)
        mask[rng.choice(n, size=int(round(self.slip_fraction * n)), replace=False)] = True
        return mask.reshape(shape)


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
        raise RoughdogError(
            f"unknown profile {show_value(name)}; known: {', '.join(PROFILES)}"
        ) from None


class RandomPushes:
    """The pushes of a profile with `push_force_n > 0`, drawn as time goes on: each starts
    `push_duration_s` plus an exponential wait after the last one's start (so they never
    overlap and are `push_interval_s` apart on average), the first likewise after t = 0, in a
    direction drawn uniformly in the horizontal plane."""

    def __init__(self, profile: Profile, rng: np.random.Generator):
        if not (profile.push_duration_s > 0 and profile.push_interval_s > profile.push_duration_s):
            raise RoughdogError("profile: push_interval_s must exceed push_duration_s > 0")
        self.force_n = profile.push_force_n
        self.duration_s = profile.push_duration_s
        self._mean_wait_s = profile.push_interval_s - profile.push_duration_s
        self._rng = rng
        self.pushes: list[tuple[float, float, float, float]] = []  # (t_s, fx_N, fy_N, dur_s)
        self._next_t_s = self._gap()

    def _gap(self) -> float:
        return self.duration_s + float(self._rng.exponential(self._mean_wait_s))

    def drawn_until(self, t_s: float) -> list[tuple[float, float, float, float]]:
        """Every push starting at or before t_s, as (t_s, fx_N, fy_N, duration_s)."""
        while self._next_t_s <= t_s:
            angle = float(self._rng.uniform(0.0, 2.0 * np.pi))
            self.pushes.append(
                (
                    self._next_t_s,
                    self.force_n * math.cos(angle),
                    self.force_n * math.sin(angle),
                    self.duration_s,
                )
            )
            self._next_t_s += self._gap()
        return self.pushes

    def force_xy(self, t_s: float) -> np.ndarray:
        """The horizontal force acting at t_s (N), (2,)."""
        pushes = self.drawn_until(t_s)
        if pushes and pushes[-1][0] <= t_s < pushes[-1][0] + self.duration_s:
            return np.array(pushes[-1][1:3])
        return np.zeros(2)


# What a campaign may change, with its type and range: (low, high, low_open) for numbers.
_NUMBERS: dict[str, tuple[float, float, bool]] = {
    "friction_patch_m": (0.01, 10.0, False),
    "noise_position_m": (0.0, 0.05, False),
    "noise_attitude_rad": (0.0, 0.2, False),
    "noise_joint_rad": (0.0, 0.2, False),
    "push_force_n": (0.0, 100.0, False),
    "push_duration_s": (0.0, 2.0, True),
    "push_interval_s": (0.0, 1000.0, True),
    "slip_fraction": (0.0, 1.0, False),
    "slip_friction": (0.0, 5.0, True),
}
_FRICTION_MAX = 5.0
_LATENCY_MAX = 50
_TUNABLE = (
    "friction_range",
    "friction_patch_m",
    "noise_position_m",
    "noise_attitude_rad",
    "noise_joint_rad",
    "latency_cycles",
    "shin_collisions",
    "push_force_n",
    "push_duration_s",
    "push_interval_s",
    "slip_fraction",
    "slip_friction",
)


def _checked(key: str, value):
    """The value as the Profile holds it, or a one-line RoughdogError naming the key."""
    if key == "friction_range":
        ok = isinstance(value, list) and (
            value == []
            or (
                len(value) == 2
                and all(is_finite_number(v) for v in value)
                and 0 < value[0] <= value[1] <= _FRICTION_MAX
            )
        )
        if not ok:
            raise RoughdogError(
                f"profile: friction_range must be [] or [low, high] with "
                f"0 < low <= high <= {_FRICTION_MAX:g}, got {show_value(value)}"
            )
        return tuple(float(v) for v in value) or None
    if key == "shin_collisions":
        if not isinstance(value, bool):
            raise RoughdogError(
                f"profile: shin_collisions must be true or false, got {show_value(value)}"
            )
        return value
    if key == "latency_cycles":
        if not (
            isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= _LATENCY_MAX
        ):
            raise RoughdogError(
                f"profile: latency_cycles must be an integer in "
                f"[0, {_LATENCY_MAX}], got {show_value(value)}"
            )
        return value
    low, high, low_open = _NUMBERS[key]
    if not (
        is_finite_number(value) and (value > low if low_open else value >= low) and value <= high
    ):
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}]"
        raise RoughdogError(
            f"profile: {key} must be a finite number in {interval}, got {show_value(value)}"
        )
    return float(value)


def profile_variant(spec: dict) -> Profile:
    """A named profile with some disturbances changed, from a campaign table such as
    {base = "hw", latency_cycles = 0}: what each disturbance costs. `friction_range = []`
    gives every foot the robot's own friction. Every value is checked against its type and
    range; unknown keys are refused, listing the known."""
    spec = dict(spec)
    base = get_profile(spec.pop("base", "ideal"))
    unknown = [k for k in spec if k not in _TUNABLE]
    if unknown:
        raise RoughdogError(
            f"profile: unknown key{'s' if len(unknown) > 1 else ''} "
            f"{', '.join(show_value(k) for k in unknown[:5])}; known: base, "
            f"{', '.join(_TUNABLE)}"
        )
    changes = {key: _checked(key, value) for key, value in spec.items()}
    profile = dataclasses.replace(base, **changes)
    if profile.push_force_n > 0 and profile.push_interval_s <= profile.push_duration_s:
        raise RoughdogError(
            f"profile: push_interval_s ({profile.push_interval_s:g}) must "
            f"exceed push_duration_s ({profile.push_duration_s:g})"
        )
    name = base.name + "".join(f",{k}={v}" for k, v in sorted(spec.items()))
    return dataclasses.replace(profile, name=name)
