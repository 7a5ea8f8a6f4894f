"""`back_climb`: a static climb up (or down) a tall step on the feet alone.

From a four-foot stance in front of a step the script walks the feet up to the edge, puts the
front feet over it one at a time, brings the back feet up to the riser and then over it one
at a time (the back-leg climb), and levels the body at the nominal height over the four feet
on the far level. The same script runs on a step down, but it finds no pose there from 7 cm
on (the front knees point back, into the riser), and no maneuver is chosen for a step down.

Each key frame's body height and pitch are chosen on a grid: nearest the feet's own plane at
the nominal height such that the trunk's belly and its front and back faces clear the height
map (the referee counts any trunk contact as a fall) and every foot, stance or at a swing's
top, lies within the leg's reach. Before each swing the body moves the COG the least way into
the other three feet's support triangle, `cog_margin_m` inside it. The front feet lead well onto the
top (`lead_m`) while the back feet cross, so that the second back foot lifts over a long
triangle. Blocks up to 8.5 cm are climbed so; above that no pose holds the COG over the three
feet on top while the second back foot's knee (the hind knees point forward) clears the riser,
and the back feet cross instead with the trunk's nose resting on the top (`nose_rest`, as the
paper's climb balances partly on the body): 9-10.8 cm.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.maneuvers.keyframes import Keyframe, ScriptedManeuver, keyframe
from roughdog.control.maneuvers.nose_rest import bearing, clear_of, plan_nose_rest
from roughdog.control.maneuvers.selection import ahead_of_front_feet
from roughdog.control.support import incenter, project_into_polygon, triangle_margin_m
from roughdog.conventions import Leg, mirrored
from roughdog.planning.obstacles import find_obstacle
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W, leg_constants
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import rpy_to_R

SWING_ORDER = (3, 1, 2, 0)  # BR, FR, BL, FL: the walk's cycle
BACK_ORDER = (1, 3, 0, 2)  # FR, BR, FL, BL: stepping backwards


def trunk_outline_B(half_m, face_m: float) -> np.ndarray:
    """Points of the trunk box's belly and its front and back faces (body frame, three lines
    along it), the faces moved `face_m` out: where it must clear the ground. A nose pitched
    down ahead of a riser meets the riser with its front face, not its belly."""
    hx, hy, hz = half_m
    belly = [(x, y, -hz) for x in np.linspace(-hx, hx, 17) for y in (-hy, 0.0, hy)]
    faces = [
        (side * (hx + face_m), y, z)
        for side in (-1.0, 1.0)
        for z in np.linspace(-hz, hz, 5)
        for y in (-hy, 0.0, hy)
    ]
    return np.array(belly + faces)


@dataclasses.dataclass(frozen=True)
class BackClimbConfig:
    shift_s: float = 1.0  # move the COG over the next support triangle
    swing_s: float = 0.8  # one foot's swing
    level_s: float = 1.2  # the last blend to the level stance
    look_m: float = 0.3  # the step's edge must lie within this ahead of the feet
    min_rise_m: float = 0.04  # climbed (or descended) step heights
    max_rise_m: float = 0.115
    edge_m: float = 0.02  # foot centres placed this far past an edge
    end_m: float = 0.04  # the back feet end this far past it (the walk goes on from there)
    approach_m: float = 0.05  # front foot centres at least (at most 3 cm more) this far
    # short of the edge before crossing
    riser_m: float = 0.07  # back foot centres this far short of the edge before crossing
    stride_m: float = 0.08  # longest step
    min_step_m: float = 0.015  # shorter moves are not stepped
    lead_m: float = 0.09  # the front feet this far past their first footholds while the back
    # feet cross
    spread_m: float = 0.134  # front to back foot centres (the home stance's)
    half_width_m: float = 0.074  # foot lines either side of the centre line
    clear_m: float = 0.025  # a swing's travel height above the higher foothold
    trunk_clear_m: float = 0.02  # the trunk's belly this far above the ground, ...
    face_clear_m: float = 0.015  # ... its front and back faces this far off it, every way
    reach_margin_m: float = 0.006  # hip to foot this far inside the leg's reach
    height_m: float = 0.12  # the nominal body height over the mean foot centre
    max_pitch_rad: float = 0.5
    leg_m: float = 0.13  # the hip-to-foot length loaded legs are held near ...
    bend_weight: float = 1.0  # ... with this weight against the height's and pitch's
    shin_tries: int = 300  # the best poses tried for the shins' clearance
    cog_margin_m: float = 0.025  # the COG this far inside each swing's support triangle
    # Where the feet alone cannot bring the back feet up (9-10.8 cm), the nose rests on the
    # top (`nose_rest`): pressed this far in, ...
    rest_press_m: float = 0.004
    rest_land_m: float = 0.025  # ... the back feet landing this far past the edge, ...
    rest_margin_m: float = 0.015  # ... the COG this far inside the feet and the nose's contact
    rest_lift_m: float = 0.015  # ... a front foot's rise stepping on along the top
    rest_shift_s: float = 1.5  # onto the nose, and off it
    rest_swing_s: float = 2.0  # a back foot's way over the edge

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "shift_s": (0.1, 5.0),
        "swing_s": (0.1, 5.0),
        "level_s": (0.1, 5.0),
        "look_m": (0.0, 1.0),
        "min_rise_m": (0.0, 0.2),
        "max_rise_m": (0.0, 0.2),
        "edge_m": (0.0, 0.1),
        "end_m": (0.0, 0.1),
        "approach_m": (0.0, 0.2),
        "riser_m": (0.0, 0.2),
        "stride_m": (0.02, 0.15),
        "min_step_m": (0.0, 0.05),
        "lead_m": (0.0, 0.2),
        "spread_m": (0.08, 0.2),
        "half_width_m": (0.04, 0.1),
        "clear_m": (0.0, 0.08),
        "trunk_clear_m": (0.0, 0.08),
        "face_clear_m": (0.0, 0.05),
        "reach_margin_m": (0.0, 0.05),
        "height_m": (0.08, 0.16),
        "max_pitch_rad": (0.0, 0.8),
        "leg_m": (0.06, 0.17),
        "bend_weight": (0.0, 10.0),
        "cog_margin_m": (0.0, 0.05),
        "rest_press_m": (0.0, 0.02),
        "rest_land_m": (0.015, 0.1),
        "rest_margin_m": (0.0, 0.05),
        "rest_lift_m": (0.005, 0.05),
        "rest_shift_s": (0.1, 5.0),
        "rest_swing_s": (0.1, 5.0),
    }


class BackClimb(ScriptedManeuver, Driven):
    """Up (or down) a step, one foot at a time, the body kept clear of the edge."""

    name = "back_climb"

    # ----- the script -----
    def script(self, estimate: StateEstimate) -> list[Keyframe] | str:
        c, course = self.config, self.course
        feet0 = np.asarray(estimate.p_W_feet, dtype=float)
        ob = ahead_of_front_feet(course, feet0, look_m=1.0)
        if ob is None or ob.kind not in ("step_up", "step_down"):
            return f"no step ahead ({'nothing' if ob is None else ob.describe()})"
        s0, lat0 = ob.frame(feet0[:, :2])
        lead = float(np.min(ob.near_s_m) - np.max(s0[:2]))
        if lead > c.look_m:
            return f"{ob.describe()} is {100 * lead:.0f} cm ahead, beyond {100 * c.look_m:.0f} cm"
        if not c.min_rise_m <= abs(ob.rise_m) <= c.max_rise_m:
            return f"{ob.describe()}: only {100 * c.min_rise_m:.0f}-{100 * c.max_rise_m:.1f} cm"
        centre = float(np.mean(lat0))
        lat = centre + c.half_width_m * np.array([1.0, -1.0, 1.0, -1.0])
        edge = ob.near_s_at(lat)  # the edge on each foot's line
        # Room on the far level: up to the next edge beyond this one.
        s_past = float(np.max(ob.near_s_m)) + 0.02
        nxt = find_obstacle(course, ob.point(s_past, centre), look_m=0.5)
        far = np.full(4, np.inf)
        if nxt is not None:
            far = s_past + nxt.near_s_at(lat - centre) - c.edge_m
            if np.min(far - edge) < c.edge_m + c.spread_m - 0.03:
                return f"{ob.describe()}: the far level is too short for the four feet"
        self._ob, self._lat = ob, lat
        s = s0.copy()
        front = np.clip(s[:2], edge[:2] - c.approach_m - 0.03, edge[:2] - c.approach_m)
        front = np.concatenate([front, front])
        frames: list[Keyframe] = []
        targets = [  # (s per leg), in stages
            np.where(np.arange(4) < 2, front, front - c.spread_m),
            None,  # front feet over the edge
            np.concatenate(
                [np.minimum(edge[:2] + c.edge_m + c.lead_m, far[:2]), edge[2:] - c.riser_m]
            ),
            None,  # back feet over the edge
            np.concatenate(
                [np.minimum(edge[:2] + c.end_m + c.spread_m, far[:2]), edge[2:] + c.end_m]
            ),
        ]
        # Over the edge the right feet lead, as written; where the edge is the nearer on
        # the left line (a slanted step), the script is mirrored and the left feet lead.
        flip = mirrored if ob.yaw_rad < 0.0 else tuple
        saved = None
        try:
            for stage, goal in enumerate(targets):
                if stage == 2 and ob.rise_m > 0.0:  # where the nose rest would begin
                    saved = (list(frames), s.copy())
                if goal is not None:
                    back = np.any(goal[:2] - s[:2] < -c.min_step_m)  # the front legs lead
                    while np.max(np.abs(goal - s)) > c.min_step_m:
                        for leg in flip(BACK_ORDER if back else SWING_ORDER):
                            step = np.clip(goal[leg] - s[leg], -c.stride_m, c.stride_m)
                            if abs(step) > c.min_step_m or abs(lat0[leg] - lat[leg]) > 0.01:
                                s[leg] += step
                                lat0[leg] = lat[leg]
                                frames += self._step(frames, estimate, s, leg)
                    continue
                for leg in flip((1, 0) if stage == 1 else (3, 2)):
                    s[leg] = edge[leg] + c.edge_m
                    frames += self._step(frames, estimate, s, leg, "over the edge")
        except ValueError as e:
            if saved is None:
                return f"{ob.describe()}: {e}"
            frames, s = saved
            try:
                frames += self._nose_rest(frames, estimate, s, flip)
            except ValueError as rest:
                return f"{ob.describe()}: {e}; resting on the nose: {rest}"
        feet = self._feet(s)
        body = feet.mean(axis=0) + np.array([0.0, 0.0, c.height_m])
        frames.append(keyframe(c.level_s, body, [0.0, 0.0, self._yaw], feet, label="level"))
        return frames

    def _nose_rest(self, frames, estimate, s, flip) -> list[Keyframe]:
        """The back feet up with the nose resting on the top (`nose_rest`), from the front
        feet just past the edge; `s` is moved on to where the feet end."""
        c = self.config
        order, front_order = flip((3, 2)), flip((1, 0))
        plan = plan_nose_rest(
            self.course, self._ob, self._lat, s[:2].copy(), order, front_order, c, self.params
        )
        if isinstance(plan, str):
            raise ValueError(plan)
        out: list[Keyframe] = []
        for leg in flip(SWING_ORDER):  # the back feet to their places before crossing
            if leg >= 2:
                while abs(plan.s_back_floor[leg - 2] - s[leg]) > c.min_step_m:
                    s[leg] += np.clip(plan.s_back_floor[leg - 2] - s[leg], -c.stride_m, c.stride_m)
                    out += self._step(frames + out, estimate, s, leg)
        pose = plan.cross
        rest = dict(rest=True, rest_xy=bearing(pose))
        out.append(
            keyframe(
                c.rest_shift_s, pose.p_WB, pose.rpy, self._feet(s), label="onto the nose", **rest
            )
        )
        for leg in order:
            s[leg] = plan.s_back_top[leg - 2]
            name = f"{Leg(leg).name} over the edge (resting)"
            out.append(
                keyframe(
                    c.rest_swing_s,
                    pose.p_WB,
                    pose.rpy,
                    self._feet(s),
                    swing=(leg,),
                    path=plan.paths[leg],
                    label=name,
                    **rest,
                )
            )
        for leg, s_to, step_pose in plan.front_steps:
            if step_pose is not pose:
                pose = step_pose
                feet = self._feet(s)
                rest["rest_xy"] = bearing(pose)
                out.append(
                    keyframe(c.rest_shift_s, pose.p_WB, pose.rpy, feet, label="slide", **rest)
                )
            s[leg] = s_to
            feet = self._feet(s)
            out.append(
                keyframe(
                    c.swing_s,
                    pose.p_WB,
                    pose.rpy,
                    feet,
                    swing=(leg,),
                    clear_z_m=float(feet[leg, 2]) + c.rest_lift_m,
                    label=f"{Leg(leg).name} step on (resting)",
                    **rest,
                )
            )
        feet = self._feet(s)
        body = feet.mean(axis=0) + np.array([0.0, 0.0, c.height_m])
        out.append(
            keyframe(c.rest_shift_s, body, [0.0, 0.0, self._yaw], feet, label="off the nose")
        )
        for leg in front_order:  # what the rests left of the front feet's way on
            goal = self._ob.near_s_at(self._lat[leg]) + c.rest_land_m + c.spread_m
            while goal - s[leg] > c.min_step_m:
                s[leg] += min(goal - s[leg], c.stride_m)
                out += self._step(frames + out, estimate, s, leg, "step on")
        return out

    @property
    def _yaw(self) -> float:
        return float(np.arctan2(self._ob.direction[1], self._ob.direction[0]))

    def _feet(self, s: np.ndarray) -> np.ndarray:
        """World foot centres at distances `s` on the foot lines, on the ground."""
        xy = self._ob.point(s, self._lat)
        z = np.asarray(self.course.height(xy[:, 0], xy[:, 1]), dtype=float)
        return np.column_stack([xy, z + self.params.foot_radius_m])

    def _step(self, frames, estimate, s, leg: int, what: str = "step") -> list[Keyframe]:
        """Shift the COG over the other three feet, then swing `leg` to its foothold `s`."""
        c = self.config
        before = frames[-1].p_W_feet if frames else np.asarray(estimate.p_W_feet, dtype=float)
        after = before.copy()
        after[leg] = self._feet(s)[leg]
        clear_z = max(before[leg, 2], after[leg, 2]) + c.clear_m
        hold = [i for i in range(4) if i != leg]
        tri = before[hold, :2]
        inset = min(c.cog_margin_m, 0.8 * triangle_margin_m(incenter(tri), tri))
        stances = [before]
        for foot, z in (
            (before, 0.5 * (before[leg, 2] + clear_z)),
            (before, clear_z),
            (after, clear_z),
            (after, 0.5 * (after[leg, 2] + clear_z)),
        ):
            stances.append(foot.copy())
            stances[-1][leg, 2] = z
        p_WB, rpy = self._pose(stances, tri, inset)
        label = f"{Leg(leg).name} {what}"
        return [
            keyframe(c.shift_s, p_WB, rpy, before, label=f"shift for {label}"),
            keyframe(c.swing_s, p_WB, rpy, after, swing=(leg,), clear_z_m=clear_z, label=label),
        ]

    def _pose(self, stances, tri=None, inset=0.0) -> tuple[np.ndarray, np.ndarray]:
        """The body pose for key frames whose feet are `stances` (the first on the ground):
        the COG `inset` inside the triangle `tri` (else over the feet's centre) the least way
        from the feet's centre, the height and pitch nearest the feet's plane at the nominal
        height, such that the trunk clears the ground and every foot lies in reach."""
        c, feet = self.config, stances[0]
        front, back = feet[:2].mean(axis=0), feet[2:].mean(axis=0)
        pitch0 = -np.arctan2(front[2] - back[2], float(np.linalg.norm(front[:2] - back[:2])))
        z_nom = float(np.mean(feet[:, 2])) + c.height_m
        centre = feet[:, :2].mean(axis=0)
        cog = centre if tri is None else project_into_polygon(centre, tri, inset_m=inset)
        rpy = np.array([0.0, pitch0, self._yaw])
        z = z_nom
        for _ in range(2):  # the COG's offset from the body at the pose found
            R = rpy_to_R(*rpy)
            q, _ = feet_ik_W(np.array([*cog, z]), R, feet, self.params)
            offset = (R @ cog_B(q, self.params))[:2]
            xy, z, pitch = self._search(cog - offset, offset, z_nom, pitch0, stances, tri, inset)
            rpy = np.array([0.0, pitch, self._yaw])
        return np.array([*xy, z]), rpy

    def _search(self, xy0, offset, z_nom, pitch0, stances, tri, inset):
        c = self.config
        u = self._ob.direction
        ds = np.arange(-0.05, 0.0501, 0.01)  # body moves along the course
        zs = z_nom + np.arange(-0.03, 0.1001, 0.005)
        ps = np.unique(
            np.clip(pitch0 + np.arange(-0.4, 0.401, 0.05), -c.max_pitch_rad, c.max_pitch_rad)
        )
        D, Z, P = (a.ravel() for a in np.meshgrid(ds, zs, ps, indexing="ij"))
        X, Y = xy0[0] + D * u[0], xy0[1] + D * u[1]
        ok = np.ones(D.shape, dtype=bool)
        if tri is not None:
            cog = np.column_stack([X, Y]) + offset
            ok &= (
                np.array([triangle_margin_m(p, tri) for p in cog[:: len(zs) * len(ps)]]).repeat(
                    len(zs) * len(ps)
                )
                >= inset - 0.002
            )
        cy, sy = np.cos(self._yaw), np.sin(self._yaw)
        cp, sp = np.cos(P)[:, None], np.sin(P)[:, None]
        hz = self.params.body_box_half_m[2]
        bx, by, bz = trunk_outline_B(self.params.body_box_half_m, c.face_clear_m).T
        wx, wz = cp * bx + sp * bz, -sp * bx + cp * bz  # pitched, in the yawed frame
        px, py = X[:, None] + cy * wx - sy * by, Y[:, None] + sy * wx + cy * by
        ground = np.asarray(self.course.height(px.ravel(), py.ravel())).reshape(px.shape)
        need = np.where(bz > -hz, c.face_clear_m, c.trunk_clear_m)  # the faces' sides too
        ok &= np.all(Z[:, None] + wz - ground >= need, axis=1)
        lc = leg_constants(self.params)
        hip = lc.p_B_hip
        bend = np.zeros(D.shape)
        for n, feet in enumerate(stances):
            dx, dy = feet[:, 0] - X[:, None], feet[:, 1] - Y[:, None]
            fx, fy, fz = cy * dx + sy * dy, -sy * dx + cy * dy, feet[:, 2] - Z[:, None]
            bxf, bzf = cp * fx - sp * fz, sp * fx + cp * fz  # in the body frame
            r = np.sqrt((bxf - hip[:, 0]) ** 2 + (fy - hip[:, 1]) ** 2 + bzf**2)
            m = c.reach_margin_m
            ok &= np.all((r <= lc.r_max - m) & (r >= lc.r_min + m) & (bzf < -0.01), axis=1)
            if n == 0:  # loaded legs neither folded nor straight
                bend = np.sum(((r - c.leg_m) / 0.03) ** 2, axis=1)
        cost = ((Z - z_nom) / 0.03) ** 2 + ((P - pitch0) / 0.15) ** 2 + (D / 0.02) ** 2
        cost += c.bend_weight * bend
        cost[~ok] = np.inf
        for i in np.argsort(cost)[: c.shin_tries]:
            if not np.isfinite(cost[i]):
                break
            p_WB, rpy = np.array([X[i], Y[i], Z[i]]), np.array([0.0, P[i], self._yaw])
            if all(self._shins_clear(p_WB, rpy, feet) for feet in stances):
                return p_WB[:2], float(Z[i]), float(P[i])
        raise ValueError("no body pose clears the trunk and shins with the feet in reach")

    def _shins_clear(self, p_WB, rpy, feet) -> bool:
        """Whether every lower leg (knee to foot) keeps its radius off the ground."""
        lc = leg_constants(self.params)
        R = rpy_to_R(*rpy)
        q, _ = feet_ik_W(p_WB, R, feet, self.params)
        ang = lc.a1 - q[:, 1]
        ux, uz = lc.l1 * np.sin(ang), -lc.l1 * np.cos(ang)
        s0, c0 = np.sin(q[:, 0]), np.cos(q[:, 0])
        knee_B = lc.p_B_hip + np.column_stack([ux, c0 * lc.dy - s0 * uz, s0 * lc.dy + c0 * uz])
        knee = p_WB + knee_B @ R.T
        f = np.array([0.0, 0.25, 0.5])[:, None, None]  # the knee's half of the lower leg
        pts = (knee + f * (feet - knee)).reshape(-1, 3)
        return bool(np.all(clear_of(self.course, pts, self.params.shin_capsule_radius_m + 0.004)))


__all__ = ["BackClimb", "BackClimbConfig"]
