"""The LittleDog: parameters, MJCF, kinematics, workspace and centre of gravity."""

from roughdog.robot.params import LITTLEDOG, LittleDogParams

__all__ = ["LITTLEDOG", "LittleDogParams"]
