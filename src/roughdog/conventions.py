"""Project-wide conventions: leg order, gait cycles, frames, gravity, loop rates.

Frames: W is the world (x forward along the course, y left, z up); B is the body frame at the
centre of the four hip_rx joints, x forward. Quaternions are `quat_wxyz`. Per-leg arrays are
shaped (4, ...) in the order FL, FR, BL, BR.
"""

from __future__ import annotations

import enum

import numpy as np


class Leg(enum.IntEnum):
    """The four legs in the canonical order (the paper's appendix order)."""

    FL = 0
    FR = 1
    BL = 2
    BR = 3

    @property
    def is_front(self) -> bool:
        return self in (Leg.FL, Leg.FR)

    @property
    def side_sign(self) -> float:
        """+1 for left legs (positive y), -1 for right legs."""
        return 1.0 if self in (Leg.FL, Leg.BL) else -1.0

    @property
    def fore_sign(self) -> float:
        """+1 for front legs (positive x), -1 for back legs."""
        return 1.0 if self.is_front else -1.0


def mirrored(legs) -> tuple[int, ...]:
    """Legs (indices) left for right: FL <-> FR, BL <-> BR (a script written for one side,
    made for the other)."""
    return tuple(int(k) ^ 1 for k in legs)


LEGS: tuple[Leg, ...] = tuple(Leg)
WALK_CYCLE: tuple[Leg, ...] = (Leg.BR, Leg.FR, Leg.BL, Leg.FL)
TROT_PAIRS: tuple[tuple[Leg, Leg], ...] = ((Leg.FL, Leg.BR), (Leg.FR, Leg.BL))
GAITS: tuple[str, ...] = ("walk", "trot")  # what the gait selector switches between
GAIT_CHOICES: tuple[str, ...] = ("auto", *GAITS)  # `cross --gait`, a configuration's `gait`:
# auto is the selector (behaviour "auto"), the others a gait throughout
JOINTS_PER_LEG = 3
JOINT_NAMES: tuple[str, ...] = ("hip_rx", "hip_ry", "knee_ry")

GRAVITY_M_S2 = 9.81
GRAVITY_W = np.array([0.0, 0.0, -GRAVITY_M_S2])

PHYSICS_DT_S = 0.002  # on-board PD servo loop, 500 Hz
CONTROL_DT_S = 0.010  # host control loop, 100 Hz
PHYSICS_STEPS_PER_CONTROL = round(CONTROL_DT_S / PHYSICS_DT_S)
