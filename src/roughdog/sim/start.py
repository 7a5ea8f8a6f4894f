"""Can the robot stand where a course puts it? Checked before a trial, so that a map the
robot cannot start on is bad input (a one-line reason), not a fall at 0.0 s."""

from __future__ import annotations

import numpy as np

from roughdog import RoughdogError
from roughdog.robot.kinematics import feet_positions_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.transforms import Rz
from roughdog.terrain import HeightMap

MAX_START_STEP_M = 0.05  # most the ground under the home stance's four feet may differ
PLACEMENT_CLEARANCE_M = 0.001  # the feet's lowest point this far above the ground at placement


def start_pose(course: HeightMap, params: LittleDogParams = LITTLEDOG):
    """The home stance at the course's start: body position (3,), R_WB, feet xy (4, 2)."""
    x, y, yaw = (float(v) for v in course.start)
    R_WB = Rz(yaw)
    p_B_feet = feet_positions_B(params.q_home_all)
    p_W_feet_xy = (R_WB @ p_B_feet.T).T[:, :2] + [x, y]
    z_ground = float(np.max(course.height(p_W_feet_xy[:, 0], p_W_feet_xy[:, 1])))
    z_body = z_ground - float(p_B_feet[:, 2].min()) + params.foot_radius_m + PLACEMENT_CLEARANCE_M
    return np.array([x, y, z_body]), R_WB, p_W_feet_xy


def _trunk_points_W(p_WB: np.ndarray, R_WB: np.ndarray, params: LittleDogParams) -> np.ndarray:
    hx, hy, _ = params.body_box_half_m
    gx, gy = np.meshgrid(np.linspace(-hx, hx, 13), np.linspace(-hy, hy, 5))
    p_B = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    return (R_WB @ p_B.T).T + p_WB


def check_start(course: HeightMap, params: LittleDogParams = LITTLEDOG) -> None:
    """Refuse a start the robot does not fit on: its stance or trunk off the map, the ground
    under its feet too uneven to stand on, or terrain rising into its trunk."""
    p_WB, R_WB, feet_xy = start_pose(course, params)
    trunk = _trunk_points_W(p_WB, R_WB, params)
    where = f"start ({course.start[0]:.3g}, {course.start[1]:.3g}) m"
    points = np.vstack([feet_xy, trunk[:, :2]])
    if not np.all(course.contains(points[:, 0], points[:, 1])):
        raise RoughdogError(f"{where}: the robot's stance there does not fit on the map")
    z_feet = course.height(feet_xy[:, 0], feet_xy[:, 1])
    if np.ptp(z_feet) > MAX_START_STEP_M:
        raise RoughdogError(
            f"{where}: the ground under the four feet differs by "
            f"{100 * np.ptp(z_feet):.1f} cm (at most "
            f"{100 * MAX_START_STEP_M:g}); the robot cannot stand there"
        )
    bottom = p_WB[2] - params.body_box_half_m[2]
    rise = float(np.max(course.height(trunk[:, 0], trunk[:, 1]))) - bottom
    if rise > 0:
        raise RoughdogError(f"{where}: the terrain rises {100 * rise:.1f} cm into the trunk")
