"""LittleDog physical parameters: the single source of every number in the model.

Values from the LittleDog's public URDF (masses, inertias and frames), Boston Dynamics'
example PD gains and the paper's torque limits; docs/robot-model.md says where the model
departs from them. Leg geometry is given for FL and mirrored: `side_sign` flips y,
`fore_sign` flips the knee->foot x offset and the sagittal joint limits of the hind legs.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.conventions import LEGS, Leg


@dataclasses.dataclass(frozen=True)
class LinkInertia:
    """Mass (kg), COM in the link frame for a left leg (m), principal inertia (kg m^2)."""

    mass_kg: float
    com_m: tuple[float, float, float]
    inertia_kg_m2: tuple[float, float, float]

    def com_for(self, leg: Leg) -> np.ndarray:
        return np.array(self.com_m) * np.array([1.0, leg.side_sign, 1.0])


@dataclasses.dataclass(frozen=True)
class LittleDogParams:
    """Everything the MJCF, kinematics and controllers need to know about the robot."""

    # Trunk.
    body: LinkInertia = LinkInertia(1.800, (0.0, 0.0, 0.0), (0.001625, 0.009178, 0.008794))
    body_box_half_m: tuple[float, float, float] = (0.12, 0.045, 0.035)  # trunk collision box
    # Leg links (identical legs, mirrored).
    hip_link: LinkInertia = LinkInertia(0.0623, (0.0, 0.0029, 0.0), (4e-6, 1.5e-5, 1.5e-5))
    upper_link: LinkInertia = LinkInertia(0.1279, (0.0, 0.0, -0.0166), (8.2e-5, 8.9e-5, 1.5e-5))
    lower_link: LinkInertia = LinkInertia(0.0464, (0.0, 0.0, -0.0202), (3.8e-5, 3.5e-5, 4e-6))
    # Geometry (FL values; m).
    hip_x_m: float = 0.101  # |x| of every hip_rx axis in B
    hip_y_m: float = 0.03625  # |y| of every hip_rx axis in B
    hip_ry_offset_y_m: float = 0.0236  # hip_rx -> hip_ry, outward
    upper_leg_m: float = 0.0751  # hip_ry -> knee, straight down at zero angle
    foot_offset_x_m: float = -0.0265  # knee -> foot centre, x (front legs; hind legs mirrored)
    foot_offset_z_m: float = -0.0985  # knee -> foot centre, z
    foot_radius_m: float = 0.0103
    shin_capsule_radius_m: float = 0.012
    # Joint limits for a front-left leg (rad): hip_rx, hip_ry, knee_ry.
    q_min_front_rad: tuple[float, float, float] = (-0.6, -3.5, -3.1)
    q_max_front_rad: tuple[float, float, float] = (0.6, 2.4, 1.0)
    # Home pose for FL (rad); the other legs are mirrored.
    q_home_front_rad: tuple[float, float, float] = (0.1, 1.0, -1.55)
    # Actuation: torque-limited PD servos emulating the 500 Hz on-board loop.
    kp_nm_per_rad: tuple[float, float, float] = (7.5, 7.5, 6.7)
    kd_nm_s_per_rad: tuple[float, float, float] = (0.32, 0.32, 0.32)
    torque_limit_nm: tuple[float, float, float] = (1.47, 1.47, 1.02)
    armature_kg_m2: float = 2e-4
    joint_damping_nm_s_per_rad: float = 0.01
    # Contact.
    foot_friction: float = 1.0

    # ----- derived, per leg -----
    def p_B_hip(self, leg: Leg) -> np.ndarray:
        """Position of the hip_rx axis in the body frame (m), shape (3,)."""
        return np.array([leg.fore_sign * self.hip_x_m, leg.side_sign * self.hip_y_m, 0.0])

    def hip_ry_offset(self, leg: Leg) -> np.ndarray:
        """hip_rx frame -> hip_ry frame (m), shape (3,)."""
        return np.array([0.0, leg.side_sign * self.hip_ry_offset_y_m, 0.0])

    def knee_offset(self) -> np.ndarray:
        """hip_ry frame -> knee frame (m), shape (3,)."""
        return np.array([0.0, 0.0, -self.upper_leg_m])

    def foot_offset(self, leg: Leg) -> np.ndarray:
        """knee frame -> foot centre (m), shape (3,); hind knees bend the other way."""
        return np.array([leg.fore_sign * self.foot_offset_x_m, 0.0, self.foot_offset_z_m])

    def _mirror(self, leg: Leg, front: tuple[float, float, float]) -> np.ndarray:
        q = np.array(front, dtype=float)
        if leg.side_sign < 0:
            q[0] = -q[0]
        if not leg.is_front:
            q[1:] = -q[1:]
        return q

    def q_home(self, leg: Leg) -> np.ndarray:
        """Home joint angles of one leg (rad), shape (3,)."""
        return self._mirror(leg, self.q_home_front_rad)

    def q_limits(self, leg: Leg) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) joint limits of one leg (rad), each shape (3,)."""
        lo = self._mirror(leg, self.q_min_front_rad)
        hi = self._mirror(leg, self.q_max_front_rad)
        return np.minimum(lo, hi), np.maximum(lo, hi)

    @property
    def q_home_all(self) -> np.ndarray:
        """Home pose of all legs (rad), shape (4, 3)."""
        return np.stack([self.q_home(leg) for leg in LEGS])

    @property
    def q_min_all(self) -> np.ndarray:
        return np.stack([self.q_limits(leg)[0] for leg in LEGS])

    @property
    def q_max_all(self) -> np.ndarray:
        return np.stack([self.q_limits(leg)[1] for leg in LEGS])

    @property
    def leg_mass_kg(self) -> float:
        return self.hip_link.mass_kg + self.upper_link.mass_kg + self.lower_link.mass_kg

    @property
    def total_mass_kg(self) -> float:
        return self.body.mass_kg + 4 * self.leg_mass_kg


LITTLEDOG = LittleDogParams()
