"""`barrier_cross`: over a barrier statically, one foot at a time, on the feet alone.

From a four-foot stance in front of a barrier the robot crawls over it: front feet across,
back feet up to the near face, front feet on to their final places, back feet across, body
past the barrier and down to its nominal height, then any foot far from its home spread
re-placed. A foot crosses a barrier whose top is deep enough to stand on in two steps, onto
the top and off it (one leg cannot lift its foot over a 10.8 cm barrier and reach the ground
on both sides from one body pose); a thin one in a single swing. Footholds on the ground keep
`near_clear_m` / `far_clear_m` from the faces on each foot's own line (a slanted barrier's
edges by lateral offset). Before each lift the body moves to the pose, searched over its
place, height and pitch, that best keeps the COG inside the other three feet's triangle,
every foot within reach and the trunk, knees and shins clear of the barrier, there and on
the way there.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.maneuvers.keyframes import Keyframe, ScriptedManeuver, along, keyframe
from roughdog.control.support import triangle_margin_m
from roughdog.planning.feasibility import dilated_heights, knees_B
from roughdog.planning.obstacles import Obstacle, obstacle_ahead
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_B, leg_constants
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import rpy_to_R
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
    approach_step_m: float = 0.07  # the back feet come up to the near face in steps this long
    back_wait_m: float = 0.03  # the back feet wait this much farther back while the front cross
    raise_m: float = 0.03  # the body may stand this much higher than the trunk needs
    top_min_m: float = 0.025  # a top this deep on a foot's line is stood on on the way over
    lift_m: float = 0.03  # a swing's first rise, and its last descent
    edge_m: float = 0.01  # a crossing foot's sphere this far outside the faces at the top
    pitch_max_rad: float = 0.4  # the body may pitch this far either way to hold a swing
    leg_clear_m: float = 0.005  # knees and shins above the terrain by this (beyond the radius)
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
        "approach_step_m": (0.02, 0.15),
        "back_wait_m": (0.0, 0.1),
        "raise_m": (0.0, 0.06),
        "top_min_m": (0.0, 0.2),
        "pitch_max_rad": (0.0, 0.6),
        "leg_clear_m": (0.0, 0.03),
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


NEAR, TOP, FAR = 0, 1, 2  # where a foot stands: before the barrier, on it, past it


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
        self.feet = estimate.p_W_feet.copy()
        self.p_WB = estimate.p_WB.copy()
        self.pitch = 0.0
        self.frames: list[Keyframe] = []
        s, lat = ob.frame(self.feet[:, :2])
        self.l_feet = lat  # each foot keeps its line
        self.l_body = float(lat.mean())
        trunk_l = self.l_body + np.array([-1.0, 1.0]) * self.params.body_box_half_m[1]
        self.far_max = float(np.max(ob.far_s_at(trunk_l)))
        self.z_foot = float(self.feet[:, 2].mean())
        hz = self.params.body_box_half_m[2]
        self.z_high = max(
            ob.top_z_m + self.c.trunk_clear_m + hz, self.z_foot + self.c.body_height_m
        )
        self.consts = leg_constants(self.params)
        self.h_legs = dilated_heights(self.course, self.params.shin_capsule_radius_m)

    def foothold(self, leg: int, s_m: float, lat_m: float | None = None) -> np.ndarray:
        """The W foot centre at distance `s_m` on the leg's line (or at `lat_m`), on the ground."""
        xy = self.ob.point(s_m, self.l_feet[leg] if lat_m is None else lat_m)
        z = float(self.course.height(xy[0], xy[1])) + self.params.foot_radius_m
        return np.array([xy[0], xy[1], z])

    def lat_top(self, leg: int) -> float:
        """A foot's lateral offset on and over the top: in under its hip (the hip's roll
        would pass its limit holding it out at the stance line so high)."""
        return self.l_body + np.sign(self.l_feet[leg] - self.l_body) * APEX_Y_M

    def region(self, leg: int, s_m: float) -> int:
        lat = self.l_feet[leg]
        if s_m < self.ob.near_s_at(lat):
            return NEAR
        return TOP if s_m <= self.ob.far_s_at(lat) else FAR

    def build(self) -> list[Keyframe] | str:
        c, ob = self.c, self.ob
        near = ob.near_s_at(self.l_feet)
        far = ob.far_s_at(self.l_feet)
        via = (far - near) >= c.top_min_m
        top = 0.5 * (near + far)
        hx = self.params.body_box_half_m[0]
        b_end = self.far_max + hx + c.trunk_pass_m
        b_end = max(b_end, float(np.max(far[2:])) + c.far_clear_min_m + HOME_X_M)
        home = [b_end + HOME_X_M] * 2 + [b_end - HOME_X_M] * 2

        def over(legs, final):  # onto the top (where it is deep enough), then on
            first = [(k, [top[k]]) for k in legs if via[k]]
            return first + [(k, final(k)) for k in legs]

        steps = [  # (leg, foothold candidates along its line): the first reachable one is taken
            *[(k, [top[k]]) for k in (0, 1) if via[k]],
            *self.approach((2, 3), near - c.near_clear_m - c.back_wait_m),  # back feet up
            *[(k, [far[k] + c.far_clear_m]) for k in (0, 1)],
            (0, [0.5 * (home[0] + far[0] + c.far_clear_m)]),  # room for the back feet
            (1, [0.5 * (home[1] + far[1] + c.far_clear_m)]),
            *over((2, 3), lambda k: [far[k] + c.far_clear_m, far[k] + c.far_clear_min_m]),
        ]
        for leg, options in steps:
            s_now = self._s(leg)
            if leg >= 2 and s_now < near[leg] and abs(s_now - options[0]) < c.tidy_m:
                continue  # a back foot already at the near face
            if not any(self.swing(leg, s, self.z_high + c.raise_m) for s in options):
                return f"no statically stable pose for the {LEG_NAMES[leg]} swing"
        # Body over the feet's centre, still high, then down to the nominal height.
        self.shift(self._centre(), self.z_high, c.shift_s, "past the barrier")
        if self.trunk_clearance(self.p_WB[None], self.R(0.0)[None])[0] < c.trunk_clear_m:
            return "the trunk does not clear the barrier over the feet's centre"
        z_nom = float(self.feet[:, 2].mean()) + c.body_height_m
        self.shift(self._centre(), z_nom, c.lower_s, "lower")
        for leg in range(4):
            if abs(self._s(leg) - home[leg]) > c.tidy_m and not self.swing(leg, home[leg], z_nom):
                return f"no statically stable pose to re-place the {LEG_NAMES[leg]} foot"
        self.shift(self._centre(), z_nom, c.shift_s, "centre")
        return self.frames

    def approach(self, legs, goal_s) -> list[tuple[int, list[float]]]:
        """Rounds of steps of `legs` up to `goal_s` (per leg), none longer than
        `approach_step_m`."""
        s0 = np.array([self._s(k) for k in legs])
        goal = np.asarray(goal_s)[list(legs)]
        rounds = int(np.ceil(np.max(goal - s0) / self.c.approach_step_m - 1e-9))
        out = []
        for i in range(1, max(rounds, 0) + 1):
            out += [(k, [s0[j] + i / rounds * (goal[j] - s0[j])]) for j, k in enumerate(legs)]
        return out

    def _s(self, leg: int) -> float:
        return float(self.ob.frame(self.feet[leg, :2])[0])

    def _centre(self) -> np.ndarray:
        return self.feet[:, :2].mean(axis=0)

    def R(self, pitch: float) -> np.ndarray:
        return rpy_to_R(0.0, pitch, self.yaw)

    def shift(self, xy, z: float, duration_s: float, label: str, pitch: float = 0.0):
        self.p_WB = np.array([xy[0], xy[1], z])
        self.pitch = pitch
        self.frames.append(
            keyframe(duration_s, self.p_WB, [0.0, pitch, self.yaw], self.feet, label=label)
        )

    def path(self, leg: int, start: np.ndarray, target: np.ndarray) -> np.ndarray:
        """A swing's waypoints: off the ground `lift_m` (or straight up off the top), over the
        faces it crosses at the top's height plus `foot_clear_m`, down `lift_m` to the ground
        (or straight down onto the top)."""
        c, ob, r = self.c, self.ob, self.params.foot_radius_m
        up = np.array([0.0, 0.0, c.lift_m])
        a, b = self.region(leg, self._s(leg)), self.region(leg, float(ob.frame(target[:2])[0]))
        if a == b:
            return np.array([start, start + up, target + up, target])
        lat, lat_top, sign = self.l_feet[leg], self.lat_top(leg), float(np.sign(b - a))
        faces = {NEAR: float(ob.near_s_at(lat)), FAR: float(ob.far_s_at(lat))}
        z_over = ob.top_z_m + r + c.foot_clear_m

        def at(s_m: float) -> np.ndarray:
            return np.array([*ob.point(s_m, lat_top), z_over])

        out = [start]
        if a == TOP:
            out.append(np.array([*start[:2], z_over]))
        else:
            out += [start + up, at(faces[a] - sign * (r + c.edge_m))]
        if b == TOP:
            out.append(np.array([*target[:2], z_over]))
        else:
            out += [at(faces[b] + sign * (r + c.edge_m)), target + up]
        return np.array([*out, target])

    def swing(self, leg: int, s_to: float, z_body: float) -> bool:
        """Shift to a stable pose, then swing `leg` to `s_to` on its line; False if no pose."""
        c = self.c
        onto_top = self.region(leg, s_to) == TOP
        target = self.foothold(leg, s_to, self.lat_top(leg) if onto_top else None)
        start = self.feet[leg].copy()
        path = self.path(leg, start, target)
        crosses = self.region(leg, self._s(leg)) != self.region(leg, s_to)
        pose = self.pose_for(leg, path, z_body)
        if pose is None:
            return False
        name = LEG_NAMES[leg]
        self.shift(pose[:2], pose[2], c.shift_s, f"shift for {name}", pose[3])
        self.feet[leg] = target
        frame = keyframe(
            c.cross_swing_s if crosses else c.swing_s,
            self.p_WB,
            [0.0, self.pitch, self.yaw],
            self.feet,
            swing=(leg,),
            clear_z_m=float(path[:, 2].max()),
            label=(("%s onto the top" if onto_top else "%s over") if crosses else "%s step") % name,
            path=path,
        )
        self.frames.append(frame)
        return True

    def pose_for(self, leg, path, z_body) -> np.ndarray | None:
        """The body (x, y, z, pitch), no higher than `z_body`, with the most slack in COG
        margin, reach and clearance over the swing of `leg` along `path`: a grid, pruned by
        reach and the trunk's clearance, then a pattern search from its best; None if no
        pose has any slack."""
        c = self.c
        others = [k for k in range(4) if k != leg]
        samples = np.vstack([path, [along(path, u) for u in np.linspace(0.0, 1.0, 8)]])
        centre = 0.25 * (self.feet[others].sum(axis=0) + 0.5 * (path[0] + path[-1]))[:2]
        d, n = self.ob.direction, np.array([-self.ob.direction[1], self.ob.direction[0]])
        z_low = min(z_body, self.z_foot + c.body_height_m - 0.03)
        grid = np.array(
            [
                [*(centre + ds * d + dl * n), z, pitch]
                for z in np.linspace(z_low, z_body, 4)
                for pitch in np.arange(-c.pitch_max_rad, c.pitch_max_rad + 1e-9, 0.1)
                for ds in np.arange(-0.08, 0.0801, 0.02)
                for dl in np.arange(-0.06, 0.0601, 0.02)
            ]
        )
        cheap = self._cheap_slack(grid, leg, samples)
        order = np.argsort(-cheap)[: int(np.count_nonzero(cheap > 0.0))][:400]
        if len(order) == 0:
            return None
        scored = sorted((self._score(grid[i], leg, samples, others), i) for i in order)
        score, i = scored[-1]
        if score <= 0.0:
            return None
        x, steps = grid[i].copy(), np.array([0.01, 0.01, 0.01, 0.05])
        hi = np.array([np.inf, np.inf, z_body, c.pitch_max_rad])
        lo = np.array([-np.inf, -np.inf, z_low, -c.pitch_max_rad])
        while steps[0] > 0.002:  # pattern search: a step along each coordinate, halved
            moved = False
            for k in range(4):
                for sign in (1.0, -1.0):
                    trial = x.copy()
                    trial[k] = np.clip(trial[k] + sign * steps[k], lo[k], hi[k])
                    got = self._score(trial, leg, samples, others)
                    if got > score + 1e-6:
                        x, score, moved = trial, got, True
            if not moved:
                steps = steps * 0.5
        return x

    def _cheap_slack(self, grid: np.ndarray, leg: int, samples: np.ndarray) -> np.ndarray:
        """(N,) the reach and trunk-clearance slack of N poses (x, y, z, pitch), no IK."""
        c, k = self.c, self.consts
        R = np.array([self.R(p) for p in grid[:, 3]])
        pts = np.repeat(self.feet[None], len(samples), axis=0)  # (m, 4, 3)
        pts[:, leg] = samples
        p_B = np.einsum("nji,nmkj->nmki", R, pts[None] - grid[:, None, None, :3])
        r = np.linalg.norm(p_B - k.p_B_hip, axis=-1)  # (n, m, 4)
        slack = np.minimum(c.reach_max * k.r_max - r, r - 1.2 * k.r_min).min(axis=(1, 2))
        return np.minimum(slack, self._trunk_on_the_way(grid[:, :3], R, grid[:, 3]))

    def _trunk_on_the_way(self, p_WB, R, pitch) -> np.ndarray:
        """(N,) the trunk's least clearance beyond `trunk_clear_m` at N poses and on the
        straight way to each from the body's present pose."""
        out = self.trunk_clearance(p_WB, R)
        for u in (0.25, 0.5, 0.75):
            p = self.p_WB + u * (p_WB - self.p_WB)
            Ru = np.array([self.R(self.pitch + u * (pp - self.pitch)) for pp in pitch])
            out = np.minimum(out, self.trunk_clearance(p, Ru))
        return out - self.c.trunk_clear_m

    def _score(self, x, leg, samples, others) -> float:
        """Least slack over the swing's samples at body pose x = (x, y, z, pitch): COG margin
        beyond `cog_margin_m`, reach, and the clearance of the trunk (there and on the way
        there), knees and shins."""
        c, k = self.c, self.consts
        R = self.R(x[3])
        p_WB = x[:3]
        slack = float(self._trunk_on_the_way(p_WB[None], R[None], x[3:4])[0])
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
            slack = min(slack, self._legs_clear(p_WB, R, p_B))
            cog_xy = (p_WB + R @ cog_B(q, self.params))[:2]
            slack = min(slack, triangle_margin_m(cog_xy, tri) - c.cog_margin_m)
        return slack

    def _legs_clear(self, p_WB, R, p_B_feet) -> float:
        """The knees' and shins' least clearance beyond their radius and `leg_clear_m`."""
        knees = knees_B(p_B_feet[None], self.params)[0]
        f = np.array([0.0, 0.2, 0.4, 0.6])[:, None, None]
        legs_W = (knees[None] + f * (p_B_feet - knees)[None]).reshape(-1, 3) @ R.T + p_WB
        ground = self.h_legs[self.course.nearest_cell(legs_W[:, 0], legs_W[:, 1])]
        clear = self.params.shin_capsule_radius_m + self.c.leg_clear_m
        return float(np.min(legs_W[:, 2] - ground)) - clear

    def trunk_clearance(self, p_WB, R) -> np.ndarray:
        """(N,) the trunk box's bottom above the terrain under it (least, m), N poses."""
        hx, hy, hz = self.params.body_box_half_m
        gx, gy = np.meshgrid(np.linspace(-hx, hx, 25), np.linspace(-hy, hy, 5))
        p_B = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, -hz)])
        p_W = np.einsum("nij,kj->nki", R, p_B) + p_WB[:, None, :]
        ground = self.course.height(p_W[..., 0], p_W[..., 1])
        return np.min(p_W[..., 2] - ground, axis=1)


__all__ = ["BarrierCross", "BarrierCrossConfig"]
