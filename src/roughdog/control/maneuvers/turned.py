"""A static script for the way down a step, from the script for the way up it.

Turned end for end, the robot is the same robot: the front legs' knees bend back as the hind
legs' bend forward, the hips sit at +-x alike, and the COG is at the hips' centre. So the
course turned half about a vertical axis (`TurnedAbout`), with FL and BR, FR and BL named for
each other, shows the climb up a step where the real robot stands at its top facing down.
A static script run backwards is static too (every key frame is balanced), so the climb up
that step, played from its end to its start (`run_backwards`), takes the robot down.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np

from roughdog.control.maneuvers.keyframes import Keyframe
from roughdog.terrain.heightmap import HeightMap

TURNED_LEG = (3, 2, 1, 0)  # FL <-> BR, FR <-> BL
_NAMES = {"FL": "BR", "BR": "FL", "FR": "BL", "BL": "FR"}
_WORDS = {"onto the nose": "off the tail", "off the nose": "onto the tail", "nose": "tail"}


class TurnedAbout:
    """A course turned half about the vertical through its grid's centre (so that the grid
    maps onto itself), with the direction of travel kept: the start and the goal trade places.
    Points, key frames and legs map the same way both ways."""

    def __init__(self, course: HeightMap):
        x0, x1, y0, y1 = course.extent_m
        self.centre = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)])
        start, goal = self.xy(course.goal), self.xy(course.start[:2])
        yaw = float(np.arctan2(*(goal - start)[::-1]))
        self.course = dataclasses.replace(
            course,
            heights=np.asarray(course.heights)[::-1, ::-1],
            start=np.array([*start, yaw]),
            goal=goal,
        )

    def xy(self, p_xy) -> np.ndarray:
        """Points (..., 2) turned about the centre."""
        return 2.0 * self.centre - np.asarray(p_xy, dtype=float)

    def points(self, p_W) -> np.ndarray:
        """Points (..., 3): turned about, heights kept."""
        p = np.array(p_W, dtype=float)
        p[..., :2] = self.xy(p[..., :2])
        return p

    def feet(self, p_W_feet) -> np.ndarray:
        """Four foot centres, turned and renamed (FL of one is BR of the other)."""
        return self.points(np.asarray(p_W_feet, dtype=float)[list(TURNED_LEG)])

    def frame(self, k: Keyframe) -> Keyframe:
        """A key frame turned about: the body keeps its yaw (its front is the other end) and
        takes the opposite pitch and roll."""
        return dataclasses.replace(
            k,
            p_WB=self.points(k.p_WB),
            rpy=np.array([-k.rpy[0], -k.rpy[1], k.rpy[2]]),
            p_W_feet=self.feet(k.p_W_feet),
            swing=tuple(TURNED_LEG[leg] for leg in k.swing),
            path=None if k.path is None else self.points(k.path),
            rest_xy=None if k.rest_xy is None else self.xy(k.rest_xy),
            label=re.sub(r"\b(FL|FR|BL|BR)\b", lambda m: _NAMES[m.group(1)], k.label),
        )


def run_backwards(first: Keyframe, frames: list[Keyframe]) -> list[Keyframe]:
    """The script `frames`, begun from the pose `first`, played from its end back to `first`:
    each phase reaches the pose the one before it reached, with that one's rest, by the same
    motion (duration, swinging legs, their way reversed) as the phase it undoes."""
    poses = [first, *frames]
    out = []
    for j in range(len(frames), 0, -1):
        motion, pose = poses[j], poses[j - 1]
        label = motion.label
        for old, new in _WORDS.items():
            label = label.replace(old, new)
        out.append(
            dataclasses.replace(
                pose,
                duration_s=motion.duration_s,
                swing=motion.swing,
                clear_z_m=motion.clear_z_m,
                gravity_ff=motion.gravity_ff,
                path=None if motion.path is None else motion.path[::-1].copy(),
                label=label,
            )
        )
    return out


__all__ = ["TURNED_LEG", "TurnedAbout", "run_backwards"]
