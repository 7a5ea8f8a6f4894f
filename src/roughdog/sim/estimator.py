"""State estimation: what the controller is allowed to know, with the profile's sensor noise.

Body pose comes from (simulated) motion capture, joint angles from the encoders, foot positions
from forward kinematics of those two (as on the robot), contacts and forces from the foot force
sensors. Velocities are passed through without noise.
"""

from __future__ import annotations

import numpy as np

from roughdog.robot.kinematics import feet_positions_W
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import exp_so3
from roughdog.sim.physics import Physics
from roughdog.sim.profiles import Profile


def estimate_state(physics: Physics, profile: Profile, rng: np.random.Generator) -> StateEstimate:
    p_WB = physics.body_position()
    R_WB = physics.body_rotation()
    q = physics.joint_angles()
    if profile.noise_position_m > 0:
        p_WB = p_WB + rng.normal(0.0, profile.noise_position_m, 3)
    if profile.noise_attitude_rad > 0:
        R_WB = R_WB @ exp_so3(rng.normal(0.0, profile.noise_attitude_rad, 3))
    if profile.noise_joint_rad > 0:
        q = q + rng.normal(0.0, profile.noise_joint_rad, q.shape)
    contact, f_W = physics.foot_contacts()
    return StateEstimate(
        t_s=physics.time_s,
        p_WB=p_WB,
        R_WB=R_WB,
        v_WB=physics.body_velocity_W(),
        w_B=physics.body_angular_velocity_B(),
        q=q,
        qd=physics.joint_rates(),
        p_W_feet=feet_positions_W(p_WB, R_WB, q),
        contact=contact,
        f_W_feet=f_W,
    )
