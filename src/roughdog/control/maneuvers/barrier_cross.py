"""`barrier_cross`: over a barrier statically, one foot at a time, on the feet alone.

From a four-foot stance in front of a barrier the body rises until the trunk's bottom clears
the barrier's top, and crawls over it: front feet across (lifted clear of the top), back feet
up to the near face, front feet on to their final places, back feet across, body past the
barrier and down to its nominal height, then any foot far from its home spread re-placed.
Footholds keep `near_clear_m` / `far_clear_m` from the faces on each foot's own line (a
slanted barrier's edges by lateral offset), so the shins stay off the edges. Before each lift
the body moves to the pose, searched on a grid, that best keeps the COG inside the other
three feet's triangle and every foot (start, top of the swing, landing) within reach.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.maneuvers.keyframes import Keyframe, ScriptedManeuver, along, keyframe
from roughdog.control.support import triangle_margin_m
from roughdog.planning.obstacles import Obstacle, obstacle_ahead
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_B, leg_constants
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import Rz, rpy_to_R
from roughdog.terrain.heightmap import HeightMap

HOME_X_M, HOME_Y_M = 0.0667, 0.0735  # the home stance's feet about the body, m
APEX_Y_M = 0.06  # a crossing foot's offset from the body's centre line over the barrier
LEG_NAMES = ("FL", "FR", "BL", "BR")


@dataclasses.dataclass(frozen=True)
class BarrierCrossConfig:
    max_start_m: float = 0.3  # refuse a barrier farther than this from the feet's centre
    trunk_clear_m: float = 0.015  # the trunk's bottom above the barrier's top while over it
    trunk_pass_m: float = 0.02  # the trunk's end past a face before the body lowers
    foot_clear_m: float = 0.015  # a crossing foot's bottom above the barrier's top
    near_clear_m: float = 0.05  # foot centre before the near face (on its own line)
    far_clear_m: float = 0.04  # foot centre past the far face
    far_clear_min_m: float = 0.04  # the least a back foot may land past the far face
    lift_m: float = 0.03  # a swing's first rise, and its last descent
    edge_m: float = 0.01  # a crossing foot's sphere this far outside the faces at the top
    pitch_rad: float = 0.1  # the body tilted up the way a crossing foot goes (its hip higher)
    cog_margin_m: float = 0.02  # COG inside the support triangle by this
    reach_max: float = 0.96  # of the leg's full reach, hip to foot centre
    body_height_m: float = 0.12  # nominal body origin above the mean foot centre
    tidy_m: float = 0.015  # re-place a foot this far from its home place at the end
    shift_s: float = 1.0  # body shift before each lift
    swing_s: float = 0.8
    cross_swing_s: float = 1.0  # a swing over the barrier
    lower_s: float = 1.0

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {  # inclusive, checked on options
        "max_start_m": (0.05, 1.0),
        "trunk_clear_m": (0.0, 0.05),
        "trunk_pass_m": (0.0, 0.1),
        "foot_clear_m": (0.005, 0.08),
        "near_clear_m": (0.015, 0.12),
        "far_clear_m": (0.015, 0.12),
        "far_clear_min_m": (0.015, 0.12),
        "lift_m": (0.005, 0.1),
        "edge_m": (0.0, 0.05),
        "pitch_rad": (0.0, 0.4),
        "cog_margin_m": (0.0, 0.05),
        "reach_max": (0.5, 1.0),
        "body_height_m": (0.08, 0.16),
        "tidy_m": (0.0, 0.1),
        "shift_s": (0.1, 5.0),
        "swing_s": (0.1, 5.0),
        "cross_swing_s": (0.1, 5.0),
        "lower_s": (0.1, 5.0),
    }


class BarrierCross(ScriptedManeuver, Driven):
    """The barrier cross as a key-frame script (`keyframes.ScriptedManeuver`)."""

    name = "barrier_cross"

    def __init__(
        self, config: BarrierCrossConfig, course: HeightMap, *, params: LittleDogParams = LITTLEDOG
    ):
        super().__init__(config, course, params=params)
        self.obstacle: Obstacle | None = None

    def script(self, estimate: StateEstimate) -> list[Keyframe] | str:
        c = self.config
        if self.course is None:
            return "no course to read the barrier from"
        centre_xy = estimate.p_W_feet[:, :2].mean(axis=0)
        ob = obstacle_ahead(self.course, centre_xy, "barrier", max_ahead_m=c.max_start_m)
        if isinstance(ob, str):
            return ob
        self.obstacle = ob
        return _Plan(self, ob, estimate).build()


def _with(feet: np.ndarray, leg: int, p: np.ndarray) -> np.ndarray:
    out = feet.copy()
    out[leg] = p
    return out


class _Plan:
    """The script under construction: feet and body as they will be, the frames so far."""

    def __init__(self, maneuver: BarrierCross, ob: Obstacle, estimate: StateEstimate):
        self.c, self.params, self.course, self.ob = (
            maneuver.config,
            maneuver.params,
            maneuver.course,
            ob,
        )
        self.yaw = float(np.arctan2(ob.direction[1], ob.direction[0]))
        self.R_WB = Rz(self.yaw)
        self.feet = estimate.p_W_feet.copy()
        self.p_WB = estimate.p_WB.copy()
        self.frames: list[Keyframe] = []
        s, lat = ob.frame(self.feet[:, :2])
        self.l_feet = lat  # each foot keeps its line
        self.l_body = float(lat.mean())
        trunk_l = self.l_body + np.array([-1.0, 1.0]) * self.params.body_box_half_m[1]
        self.near_min = float(np.min(ob.near_s_at(trunk_l)))
        self.far_max = float(np.max(ob.far_s_at(trunk_l)))
        self.z_foot = float(self.feet[:, 2].mean())
        hz = self.params.body_box_half_m[2]
        self.z_high = max(
            ob.top_z_m + self.c.trunk_clear_m + hz, self.z_foot + self.c.body_height_m
        )
        self.consts = leg_constants(self.params)

    def foothold(self, leg: int, s_m: float) -> np.ndarray:
        """The W foot centre at distance `s_m` on the leg's line, on the ground."""
        xy = self.ob.point(s_m, self.l_feet[leg])
        z = float(self.course.height(xy[0], xy[1])) + self.params.foot_radius_m
        return np.array([xy[0], xy[1], z])

    def build(self) -> list[Keyframe] | str:
        c, ob = self.c, self.ob
        near = ob.near_s_at(self.l_feet)
        far = ob.far_s_at(self.l_feet)
        hx = self.params.body_box_half_m[0]
        b_end = self.far_max + hx + c.trunk_pass_m
        b_end = max(b_end, float(np.max(far[2:])) + c.far_clear_min_m + HOME_X_M)
        home = [b_end + HOME_X_M] * 2 + [b_end - HOME_X_M] * 2
        steps = [  # (leg, foothold candidates along its line): the first reachable one is taken
            (0, [far[0] + c.far_clear_m]),
            (1, [far[1] + c.far_clear_m]),
            (2, [near[2] - c.near_clear_m, near[2] - c.near_clear_m - 0.03]),
            (3, [near[3] - c.near_clear_m, near[3] - c.near_clear_m - 0.03]),
            (0, [0.5 * (home[0] + far[0] + c.far_clear_m)]),  # room for the back feet
            (1, [0.5 * (home[1] + far[1] + c.far_clear_m)]),
            (2, [far[2] + c.far_clear_m, far[2] + c.far_clear_min_m]),
            (3, [far[3] + c.far_clear_m, far[3] + c.far_clear_min_m]),
        ]
        for leg, options in steps:
            s_now = float(ob.frame(self.feet[leg, :2])[0])
            if leg >= 2 and s_now < near[leg] and abs(s_now - options[0]) < c.tidy_m:
                continue  # a back foot already at the near face
            if not any(self.swing(leg, s, self.z_high) for s in options):
                return f"no statically stable pose for the {LEG_NAMES[leg]} swing"
        # Body over the feet's centre, still high, then down to the nominal height.
        self.shift(self._centre(), self.z_high, c.shift_s, "past the barrier")
        if self.trunk_clearance(self.p_WB, self.R_WB) < c.trunk_clear_m:
            return "the trunk does not clear the barrier over the feet's centre"
        z_nom = float(self.feet[:, 2].mean()) + c.body_height_m
        self.shift(self._centre(), z_nom, c.lower_s, "lower")
        for leg in range(4):
            if abs(self._s(leg) - home[leg]) > c.tidy_m and not self.swing(leg, home[leg], z_nom):
                return f"no statically stable pose to re-place the {LEG_NAMES[leg]} foot"
        self.shift(self._centre(), z_nom, c.shift_s, "centre")
        return self.frames

    def _s(self, leg: int) -> float:
        return float(self.ob.frame(self.feet[leg, :2])[0])

    def _centre(self) -> np.ndarray:
        return self.feet[:, :2].mean(axis=0)

    def shift(self, xy, z: float, duration_s: float, label: str, pitch: float = 0.0):
        self.p_WB = np.array([xy[0], xy[1], z])
        self.pitch = pitch
        self.frames.append(
            keyframe(duration_s, self.p_WB, [0.0, pitch, self.yaw], self.feet, label=label)
        )

    def path(self, leg: int, start: np.ndarray, target: np.ndarray, crosses: bool) -> np.ndarray:
        """A swing's waypoints: up `lift_m`, (over the top, clear of both faces,) down."""
        c, ob, r = self.c, self.ob, self.params.foot_radius_m
        up = np.array([0.0, 0.0, c.lift_m])
        if not crosses:
            return np.array([start, start + up, target + up, target])
        lat = self.l_feet[leg]
        top = ob.top_z_m + r + c.foot_clear_m
        sign = 1.0 if self._s(leg) < ob.near_s_at(lat) else -1.0
        first, last = (ob.near_s_at(lat), ob.far_s_at(lat))[:: int(sign)]
        # Over the top the foot comes in under its hip (the hip's roll would pass its limit
        # holding it out at the stance line so high).
        lat_top = self.l_body + np.sign(lat - self.l_body) * APEX_Y_M
        over = [
            ob.point(e + d * (r + c.edge_m), lat_top) for e, d in ((first, -sign), (last, sign))
        ]
        mid = np.array([[*xy, top] for xy in over])
        return np.vstack([start, start + up, mid, target + up, target])

    def swing(self, leg: int, s_to: float, z_body: float) -> bool:
        """Shift to a stable pose, then swing `leg` to `s_to` on its line; False if no pose."""
        c, ob = self.c, self.ob
        target = self.foothold(leg, s_to)
        start = self.feet[leg].copy()
        s0, lat = self._s(leg), self.l_feet[leg]
        crosses = min(s0, s_to) < ob.near_s_at(lat) and max(s0, s_to) > ob.far_s_at(lat)
        path = self.path(leg, start, target, crosses)
        pitch = (-c.pitch_rad if leg < 2 else c.pitch_rad) if crosses else 0.0
        pose = self.pose_for(leg, path, z_body, pitch)
        if pose is None:
            return False
        name = LEG_NAMES[leg]
        self.shift(pose[:2], pose[2], c.shift_s, f"shift for {name}", pitch)
        self.feet[leg] = target
        frame = keyframe(
            c.cross_swing_s if crosses else c.swing_s,
            self.p_WB,
            [0.0, pitch, self.yaw],
            self.feet,
            swing=(leg,),
            clear_z_m=float(path[:, 2].max()),
            label=f"{name} over" if crosses else f"{name} step",
            path=path,
        )
        self.frames.append(frame)
        return True

    def pose_for(self, leg, path, z_body, pitch) -> np.ndarray | None:
        """The body position (on a grid about the feet, no higher than `z_body`) with the
        most slack in COG margin, reach and trunk clearance over the swing of `leg` along
        `path`; None if none has any."""
        others = [k for k in range(4) if k != leg]
        samples = np.vstack([path, [along(path, u) for u in np.linspace(0.0, 1.0, 8)]])
        centre = 0.25 * (self.feet[others].sum(axis=0) + 0.5 * (path[0] + path[-1]))[:2]
        n = np.array([-self.ob.direction[1], self.ob.direction[0]])
        R = rpy_to_R(0.0, pitch, self.yaw)
        z_low = min(z_body, float(self.feet[:, 2].mean()) + self.c.body_height_m - 0.02)
        best, best_score = None, 0.0
        for z in np.linspace(z_low, z_body, 5):
            for ds in np.arange(-0.08, 0.0801, 0.01):
                for dl in np.arange(-0.04, 0.0401, 0.02):
                    p_WB = np.array([*(centre + ds * self.ob.direction + dl * n), z])
                    score = self._score(p_WB, R, leg, samples, others)
                    if score > best_score:
                        best, best_score = p_WB, score
        return best

    def _score(self, p_WB, R, leg, samples, others) -> float:
        """Least slack over the swing's samples: COG margin beyond `cog_margin_m`, reach
        short of `reach_max`, trunk bottom above the ground by `trunk_clear_m`."""
        c, k = self.c, self.consts
        slack = self.trunk_clearance(p_WB, R) - c.trunk_clear_m
        tri = self.feet[others, :2]
        for p in samples:
            feet = _with(self.feet, leg, p)
            p_B = (feet - p_WB) @ R
            q, ok = feet_ik_B(p_B, self.params)
            if not ok.all() or slack <= 0.0:
                return -1.0
            r = np.linalg.norm(p_B - k.p_B_hip, axis=1)
            slack = min(slack, float(np.min(c.reach_max * k.r_max - r)))
            slack = min(slack, float(np.min(r - 1.2 * k.r_min)))
            cog_xy = (p_WB + R @ cog_B(q, self.params))[:2]
            slack = min(slack, triangle_margin_m(cog_xy, tri) - c.cog_margin_m)
        return slack

    def trunk_clearance(self, p_WB, R) -> float:
        """The trunk box's bottom above the terrain under it (least, m)."""
        hx, hy, hz = self.params.body_box_half_m
        gx, gy = np.meshgrid(np.linspace(-hx, hx, 25), np.linspace(-hy, hy, 5))
        p_B = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, -hz)])
        p_W = p_B @ R.T + p_WB
        return float(np.min(p_W[:, 2] - self.course.height(p_W[:, 0], p_W[:, 1])))


__all__ = ["BarrierCross", "BarrierCrossConfig"]
