"""The barrier cross's script under construction (`barrier_cross.BarrierCross.script`):
feet and body as they will be and the key frames so far, with the checks each frame must
pass (reach, COG margin, trunk clearance) and the pose search of the feet-only steps."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from roughdog.control.maneuvers.keyframes import Keyframe, along, keyframe
from roughdog.control.support import polygon_margin_m, triangle_margin_m
from roughdog.planning.feasibility import dilated_heights
from roughdog.planning.obstacles import Obstacle
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_B, leg_constants
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import Rz, rpy_to_R

if TYPE_CHECKING:
    from roughdog.control.maneuvers.barrier_cross import BarrierCross

HOME_X_M, HOME_Y_M = 0.0667, 0.0735  # the home stance's feet about the body, m
LEG_NAMES = ("FL", "FR", "BL", "BR")


def _with(feet: np.ndarray, leg: int, p: np.ndarray) -> np.ndarray:
    out = feet.copy()
    out[leg] = p
    return out


class BarrierPlan:
    """The script under construction: feet and body as they will be, the frames so far."""

    def __init__(
        self,
        maneuver: BarrierCross,
        ob: Obstacle,
        estimate: StateEstimate,
        *,
        home_lines: bool = False,
        square: bool = False,
        lenient: bool = False,
    ):
        self.c, self.params, self.course, self.ob = (
            maneuver.config,
            maneuver.params,
            maneuver.course,
            ob,
        )
        self.heading = float(np.arctan2(ob.direction[1], ob.direction[0]))
        self.yaw = self.heading  # the body's, in the frames being made
        self.R_WB = Rz(self.heading)
        self.feet = estimate.p_W_feet.copy()
        self.p_WB = estimate.p_WB.copy()
        self.frames: list[Keyframe] = []
        self.pitch = 0.0  # the body's pitch
        s, lat = ob.frame(self.feet[:, :2])
        self.l_feet = lat  # each foot keeps its line
        self.l_body = float(lat.mean())
        self.l_home = self.l_body + np.array([1.0, -1.0, 1.0, -1.0]) * HOME_Y_M
        if square:  # turned to a slanted barrier: every foot closes up onto its home line
            self.l_feet = self.l_home
        # A foot the walk left under the trunk's side would rise into the resting trunk:
        # it closes up onto its home line instead.
        side_m = self.params.body_box_half_m[1] + self.params.foot_radius_m
        under = np.abs(self.l_feet - self.l_body) < side_m + maneuver.config.side_clear_m
        self.l_feet = np.where(under, self.l_home, self.l_feet)
        trunk_l = self.l_body + np.array([-1.0, 1.0]) * self.params.body_box_half_m[1]
        self.far_max = float(np.max(ob.far_s_at(trunk_l)))
        self.z_foot = float(self.feet[:, 2].mean())
        hz = self.params.body_box_half_m[2]
        self.z_high = max(
            ob.top_z_m + self.c.trunk_clear_m + hz, self.z_foot + self.c.body_height_m
        )
        self.consts = leg_constants(self.params)
        self.home_lines = home_lines  # the back feet step to their home lines coming up
        self.square = square
        self.lenient = lenient  # the back feet may land nearer, the body settle back less

    def foothold(self, leg: int, s_m: float) -> np.ndarray:
        """The W foot centre at distance `s_m` on the leg's line, on the ground."""
        xy = self.ob.point(s_m, self.l_feet[leg])
        z = float(self.course.height(xy[0], xy[1])) + self.params.foot_radius_m
        return np.array([xy[0], xy[1], z])

    def build(self) -> list[Keyframe] | str:
        b_end = self.far_max + self.params.body_box_half_m[0] + self.c.trunk_pass_m
        home = [b_end + HOME_X_M] * 2 + [b_end - HOME_X_M] * 2
        why = self.cross_resting(b_end, home) or self.finish(b_end, home)
        return why or self.frames

    def finish(self, b_end: float, home) -> str:
        """From the trunk resting on the top with the four feet past the barrier: off the
        top, on to `b_end`, the feet re-placed at `home`, down (frames appended); why not, or
        ''."""
        c = self.c
        # Off the top to the end; but where the COG would then lie outside the feet (the
        # front feet stepped on short), only as far as it stays inside, then the front feet
        # step on to their places on the feet alone before the body goes on.
        s_off = self.cog_limited_s(b_end)
        self.shift(self._at(s_off), self.z_high, c.shift_s, "off the barrier", 0.0, rest=True)
        if s_off < b_end:
            for k in (0, 1):
                if abs(self._s(k) - home[k]) > c.tidy_m and not self.swing(k, home[k], self.z_high):
                    return f"the {LEG_NAMES[k]} foot cannot step on to its place"
            self.shift(self._at(b_end), self.z_high, c.shift_s, "on past the barrier")
        if not self.reachable(self.p_WB, self.R(0.0), self.feet):
            return "the feet cannot hold the body clear of the barrier"
        self.shift(self._centre(), self.z_high, c.shift_s, "past the barrier")
        if self.trunk_clearance(self.p_WB, self.R_WB) < c.trunk_clear_m:
            return "the trunk does not clear the barrier over the feet's centre"
        # Feet that stepped on short are re-placed before the body comes down, the body kept
        # near its end where it can be: lowered over their centre first, or moved back for
        # the swings, the trunk's end came down onto the barrier (the body lags its plan).
        s_min = b_end - c.tidy_short_m
        for leg in range(4):
            if abs(self._s(leg) - home[leg]) > c.tidy_m and not self.swing(
                leg, home[leg], self.z_high, s_min
            ):
                return f"no statically stable pose to re-place the {LEG_NAMES[leg]} foot"
        z_nom = float(self.feet[:, 2].mean()) + c.body_height_m
        self.shift(self._centre(), z_nom, c.shift_s, "lower")
        return ""

    def cross_resting(self, b_end: float, home) -> str:
        """The crossing with the trunk resting on the top, up to the four feet stepped on
        towards `home` past the barrier (frames appended); why not, or ''."""
        c, ob, r = self.c, self.ob, self.params.foot_radius_m
        near, far = ob.near_s_at(self.l_feet), ob.far_s_at(self.l_feet)
        near_min = float(np.min(ob.near_s_m))
        hip_x = float(self.consts.p_B_hip[0, 0])
        z_over = ob.top_z_m + r + c.foot_clear_m  # a crossing foot's travel height
        # Close up, square: the front feet to the near face, the back ones the home span
        # behind, in short steps of a crawl led by the hindmost foot (the nose stays off the
        # near face). Turned to a slanted barrier, the feet first square up about their
        # centre, on their home lines across the barrier's normal (the walk's stance is
        # skewed to it), as far as they can, then close up (still onto those lines).
        z_nom = self.z_foot + c.body_height_m
        if self.square:
            s_mid = float(np.mean([self._s(k) for k in range(4)]))
            turned = s_mid + np.array([1.0, 1.0, -1.0, -1.0]) * HOME_X_M
            self.crawl(turned, np.full(4, c.tidy_m), z_nom)
        goal = near - c.front_wait_m - np.array([0.0, 0.0, 2.0, 2.0]) * HOME_X_M
        slack = np.array([c.tidy_m, c.tidy_m, c.back_slack_m, c.back_slack_m])
        if not self.crawl(goal, slack, z_nom):
            return "no statically stable pose to close up to the barrier"
        self.yaw = self.heading
        s_body = float(self.ob.frame(self.p_WB[:2])[0])
        self.shift(self._at(s_body), self.z_high, c.shift_s, "raise")
        rest_a = self.rest_pose(near_min - hip_x + c.front_hips_in_m, c.front_pitch_rad)
        above = c.rest_press_m + c.trunk_clear_m
        self.shift(rest_a[0][:2], rest_a[0][2] + above, c.shift_s, "nose above the top", rest_a[1])
        self.shift(rest_a[0][:2], rest_a[0][2], c.shift_s, "rest", rest_a[1], rest=True)
        for k in (2, 3):  # resting, the back feet square up with the front ones
            if self._s(k) < goal[k] - c.tidy_m:
                self.to_home_line(k)
                target = self.foothold(k, goal[k])
                clear = target[2] + c.lift_m
                if not self.move((k,), [target], rest_a, clear, f"{LEG_NAMES[k]} closer"):
                    return f"the {LEG_NAMES[k]} foot cannot come up behind the front ones"
        rest_b = self.rest_pose(near_min - hip_x + c.front_hips_out_m, c.front_pitch_rad)
        to = [self.foothold(k, far[k] + c.front_land_m) for k in (0, 1)]
        if not self.move((0, 1), to, rest_b, z_over, "fronts over"):
            return "the front feet cannot reach across the barrier"
        for k in (2, 3):
            if self._s(k) < near[k] - c.back_wait_m - c.tidy_m:
                self.to_home_line(k)
                target = self.foothold(k, near[k] - c.back_wait_m)
                if not self.move(
                    (k,), [target], rest_b, target[2] + c.lift_m, f"{LEG_NAMES[k]} up"
                ):
                    return f"the {LEG_NAMES[k]} foot cannot reach the near face"
        rest_c = self.rest_pose(near_min - hip_x + c.back_hips_in_m, c.back_pitch_rad)
        self.rest_again(rest_c, "off the top", "on", "rest again")
        for k in (2, 3):  # lenient: landing 5 mm nearer the far face where it is out of reach
            lands = [far[k] + c.back_land_m - d for d in ((0.0, 0.005) if self.lenient else (0.0,))]
            label = f"{LEG_NAMES[k]} over"
            if not any(
                self.move((k,), [self.foothold(k, s)], rest_c, z_over, label) for s in lands
            ):
                return f"the {LEG_NAMES[k]} foot cannot reach across the barrier"
        # Still resting: the body back a little, nose up (the COG away from the front feet's
        # edge), the front feet on; the body on over the top; the back feet on. Lenient:
        # where the back feet, just past the barrier, cannot hold the body that far back,
        # it goes back less (in 5 mm steps).
        s_now = float(self.ob.frame(self.p_WB[:2])[0])
        why = ""
        backs = np.arange(c.settle_back_m, -1e-9, -0.005) if self.lenient else [c.settle_back_m]
        for back_m in backs:
            kept = self.snapshot()
            settle = self.rest_pose(s_now - back_m, c.settle_pitch_rad)
            self.shift(settle[0][:2], settle[0][2], c.shift_s, "settle back", settle[1], True)
            stuck = next((k for k in (0, 1) if not self.step_on(k, home[k], settle)), None)
            if stuck is None:
                break
            why = why or f"the {LEG_NAMES[stuck]} foot cannot step on past the barrier"
            self.restore(kept)
        else:
            return why
        slid = self.rest_pose(b_end - c.slide_short_m, 0.0)
        self.rest_again(slid, "up off the top", "on over the top", "rest once more")
        for k in (2, 3):
            if not self.step_on(k, home[k], slid):
                return f"the {LEG_NAMES[k]} foot cannot step on past the barrier"
        return ""

    def snapshot(self) -> tuple:
        """The plan as it stands (for `restore`)."""
        return self.feet.copy(), self.p_WB.copy(), self.pitch, len(self.frames)

    def restore(self, kept: tuple) -> None:
        """Back to a `snapshot`, the frames since dropped."""
        self.feet, self.p_WB, self.pitch, n = kept[0].copy(), kept[1].copy(), kept[2], kept[3]
        del self.frames[n:]

    def crawl(self, goal: np.ndarray, slack: np.ndarray, z_body: float) -> bool:
        """Steps of at most `close_step_m`, led by the hindmost foot, until each foot lies
        within `slack` of its `goal` along the course and on its line (16 rounds at most);
        a foot with no stable pose waits for the next one's step. False if none can step.
        While turning square, the body keeps the heading of the stance."""
        c = self.c
        order, i = ((2, 0, 3, 1) if self._s(2) <= self._s(3) else (3, 1, 2, 0)), 0

        def placed(k: int) -> bool:
            on_line = abs(self._l(k) - self.l_feet[k]) <= c.tidy_m
            return abs(goal[k] - self._s(k)) <= slack[k] and on_line

        for _ in range(16):
            if all(placed(k) for k in range(4)):
                return True
            for j in range(4):
                k = order[(i + j) % 4]
                if placed(k):
                    continue
                step = float(np.clip(goal[k] - self._s(k), -c.close_step_m, c.close_step_m))
                if self.square:
                    self.yaw = self.stance_yaw()
                if any(self.swing(k, self._s(k) + f * step, z_body) for f in (1.0, 0.5)):
                    i = (i + j + 1) % 4
                    break
            else:
                return False
        return True  # 16 rounds: on from where they stand

    def rest_again(self, pose, *labels: str) -> None:
        """Off the top (`rest_lift_m` above it), over to `pose` that high, down onto it."""
        (p, pitch), c = pose, self.c
        up = c.rest_press_m + c.rest_lift_m
        self.shift(self.p_WB[:2], self.p_WB[2] + up, c.shift_s, labels[0], self.pitch, True)
        self.shift(p[:2], p[2] + up, c.shift_s, labels[1], pitch)
        self.shift(p[:2], p[2], c.shift_s, labels[2], pitch, rest=True)

    def step_on(self, leg: int, s_home: float, pose) -> bool:
        """A resting step of `leg` towards `s_home`: as far as it reaches, up to 6 cm short."""
        for s_m in np.arange(s_home, s_home - 0.0601, -0.01):
            to = [self.foothold(leg, s_m)]
            if self.move((leg,), to, pose, to[0][2] + self.c.lift_m, f"{LEG_NAMES[leg]} on"):
                return True
        return False

    def cog_limited_s(self, s_end: float) -> float:
        """`s_end`, or the farthest body place short of it (in 5 mm steps) at which the COG
        over the feet, the body high and level, lies `off_margin_m` inside their polygon."""
        R = self.R(0.0)
        s_now = float(self.ob.frame(self.p_WB[:2])[0])
        for s_m in np.arange(s_end, s_now, -0.005):
            p_WB = np.array([*self._at(s_m), self.z_high])
            q, _ = feet_ik_B((self.feet - p_WB) @ R, self.params)
            cog_xy = (p_WB + R @ cog_B(q, self.params))[:2]
            if polygon_margin_m(cog_xy, self.feet[:, :2]) >= self.c.off_margin_m:
                return float(s_m)
        return s_now

    def to_home_line(self, leg: int) -> None:
        """With `home_lines`, `leg`'s steps from now on keep to its home line about the
        body's (a back foot the walk left 1 cm wide of it cannot reach across)."""
        if self.home_lines:
            self.l_feet[leg] = self.l_home[leg]

    def _at(self, s_m: float) -> np.ndarray:
        return self.ob.point(s_m, self.l_body)

    def R(self, pitch: float) -> np.ndarray:
        return rpy_to_R(0.0, pitch, self.yaw)

    def rest_pose(self, s_m: float, pitch: float) -> tuple[np.ndarray, float]:
        """The body at `s_m` along the course, pitched, with the trunk's bottom pressed
        `rest_press_m` into the top under it: (p_WB, pitch). Where the trunk there would
        bear on the barrier's face or the floor, not on its top (the top narrower than the
        faces' feet, as on a coarse map), the body goes to the nearest place within
        `rest_shift_max_m` where it bears within `rest_on_m` of the top."""
        c, R = self.c, self.R(pitch)
        shifts = np.arange(0.0025, c.rest_shift_max_m + 1e-9, 0.0025)
        first = None
        for s in (s_m, *(s_m + sign * d for d in shifts for sign in (-1.0, 1.0))):
            p = np.array([*self._at(s), 0.0])
            clear, ground = self._resting_on(p, R)
            first = first or (p, clear)
            if ground >= self.ob.top_z_m - c.rest_on_m:
                break
        else:  # nowhere near: as asked
            p, clear = first
        p[2] = -clear - c.rest_press_m
        return p, pitch

    def move(self, legs, targets, pose, clear_z, label: str) -> bool:
        """Swing `legs` to `targets` while the body goes to `pose` (resting on the top); the
        swing rises to `clear_z` (None: a blend), travels, comes down. False if a stance
        foot would leave its reach on the way, or a swinging one at lift-off or landing (in
        the air a leg folds as far as its joints let it)."""
        p_WB, pitch = pose
        feet = self.feet.copy()
        for k, t in zip(legs, targets):
            feet[k] = t
        stance = [k for k in range(4) if k not in legs]
        for u in np.linspace(0.0, 1.0, 11):
            body = self.p_WB + u * (p_WB - self.p_WB)
            R = self.R(self.pitch + u * (pitch - self.pitch))
            now = self.feet if u < 1.0 else feet
            legs_now = stance if 0.0 < u < 1.0 else range(4)
            if not self.reachable(body, R, now, legs_now, self.c.rest_reach_max):
                return False
        self.feet, self.p_WB, self.pitch = feet, p_WB.copy(), pitch
        self.frames.append(
            keyframe(
                self.c.cross_swing_s if clear_z is not None else self.c.shift_s,
                p_WB,
                [0.0, pitch, self.yaw],
                feet,
                swing=tuple(legs),
                clear_z_m=clear_z,
                label=label,
                rest=True,
                gravity_ff=False,
            )
        )
        return True

    def reachable(self, p_WB, R, feet, legs=(0, 1, 2, 3), reach_max=None) -> bool:
        """The feet of `legs` within `reach_max` (default the config's) of their leg's reach,
        and inside the joint limits."""
        k, legs = self.consts, list(legs)
        reach_max = self.c.reach_max if reach_max is None else reach_max
        p_B = (feet - p_WB) @ R
        _, ok = feet_ik_B(p_B, self.params)
        r = np.linalg.norm(p_B - k.p_B_hip, axis=1)
        return bool(ok[legs].all() and np.all(r[legs] <= reach_max * k.r_max[legs]))

    def stance_yaw(self) -> float:
        """The heading of the feet as they stand: from the back pair's middle to the front's."""
        d = self.feet[:2, :2].mean(axis=0) - self.feet[2:, :2].mean(axis=0)
        return float(np.arctan2(d[1], d[0]))

    def _s(self, leg: int) -> float:
        return float(self.ob.frame(self.feet[leg, :2])[0])

    def _l(self, leg: int) -> float:
        return float(self.ob.frame(self.feet[leg, :2])[1])

    def _centre(self) -> np.ndarray:
        return self.feet[:, :2].mean(axis=0)

    def shift(self, xy, z: float, duration_s: float, label: str, pitch=0.0, rest=False):
        """The body to (xy, z) at `pitch`; `rest`: the trunk rests on the top (or leaves it)."""
        self.p_WB = np.array([xy[0], xy[1], z])
        self.pitch = pitch
        self.frames.append(
            keyframe(
                duration_s,
                self.p_WB,
                [0.0, pitch, self.yaw],
                self.feet,
                label=label,
                rest=rest,
                gravity_ff=not rest,  # resting, the top takes part of the weight
            )
        )

    def swing(self, leg: int, s_to: float, z_body: float, s_min: float = -np.inf) -> bool:
        """Shift to a stable pose (the body at `s_min` or past it along the course, if any
        pose there will do), then step `leg` to `s_to` on its line (up `lift_m`, over, down);
        False if no pose."""
        c = self.c
        target = self.foothold(leg, s_to)
        start = self.feet[leg].copy()
        up = np.array([0.0, 0.0, c.lift_m])
        path = np.array([start, start + up, target + up, target])
        pose = self.pose_for(leg, path, z_body, 0.0, s_min)
        if pose is None:
            return False
        name = LEG_NAMES[leg]
        self.shift(pose[:2], pose[2], c.shift_s, f"shift for {name}")
        self.feet[leg] = target
        frame = keyframe(
            c.swing_s,
            self.p_WB,
            [0.0, 0.0, self.yaw],
            self.feet,
            swing=(leg,),
            clear_z_m=float(path[:, 2].max()),
            label=f"{name} step",
            path=path,
        )
        self.frames.append(frame)
        return True

    def pose_for(self, leg, path, z_body, pitch, s_min=-np.inf) -> np.ndarray | None:
        """The body position (on a grid about the feet, no higher than `z_body`, at `s_min`
        or past it if any such will do) with the most slack in COG margin, reach and trunk
        clearance over the swing of `leg` along `path`; None if none has any."""
        others = [k for k in range(4) if k != leg]
        samples = np.vstack([path, [along(path, u) for u in np.linspace(0.0, 1.0, 8)]])
        centre = 0.25 * (self.feet[others].sum(axis=0) + 0.5 * (path[0] + path[-1]))[:2]
        n = np.array([-self.ob.direction[1], self.ob.direction[0]])
        R = rpy_to_R(0.0, pitch, self.yaw)
        z_low = min(z_body, float(self.feet[:, 2].mean()) + self.c.body_height_m - 0.02)
        best = {True: (None, 0.0), False: (None, 0.0)}  # on or past `s_min`, and short of it
        for z in np.linspace(z_low, z_body, 5):
            for ds in np.arange(-0.08, 0.0801, 0.01):
                for dl in np.arange(-0.06, 0.0601, 0.02):
                    p_WB = np.array([*(centre + ds * self.ob.direction + dl * n), z])
                    past = float(self.ob.frame(p_WB[:2])[0]) >= s_min
                    score = self._score(p_WB, R, leg, samples, others)
                    if score > best[past][1]:
                        best[past] = (p_WB, score)
        return best[True][0] if best[True][0] is not None else best[False][0]

    def _score(self, p_WB, R, leg, samples, others) -> float:
        """Least slack over the swing's samples: COG margin beyond `cog_margin_m`, reach
        short of `reach_max`, trunk bottom above the ground by `trunk_clear_m`."""
        c, k = self.c, self.consts
        slack = self.trunk_clearance(p_WB, R, c.trunk_around_m) - c.trunk_clear_m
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

    def _resting_on(self, p_WB, R) -> tuple[float, float]:
        """The trunk box's least clearance above the terrain under it, and the terrain's
        height where it is least (what a lowered trunk comes to bear on), m."""
        p_W = self._trunk_bottom_W(p_WB, R)
        ground = self.course.height(p_W[:, 0], p_W[:, 1])
        k = int(np.argmin(p_W[:, 2] - ground))
        return float(p_W[k, 2] - ground[k]), float(ground[k])

    def _trunk_bottom_W(self, p_WB, R) -> np.ndarray:
        """(125, 3) points on the trunk box's bottom, W."""
        hx, hy, hz = self.params.body_box_half_m
        gx, gy = np.meshgrid(np.linspace(-hx, hx, 25), np.linspace(-hy, hy, 5))
        p_B = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, -hz)])
        return p_B @ R.T + p_WB

    def trunk_clearance(self, p_WB, R, around_m: float = 0.0) -> float:
        """The trunk box's bottom above the terrain under it (least, m); `around_m`: above
        the highest terrain within that distance of each point (so that a face just ahead
        of the nose counts)."""
        if around_m <= 0.0:
            return self._resting_on(p_WB, R)[0]
        p_W = self._trunk_bottom_W(p_WB, R)
        H = dilated_heights(self.course, around_m)
        return float(np.min(p_W[:, 2] - H[self.course.nearest_cell(p_W[:, 0], p_W[:, 1])]))


__all__ = ["HOME_X_M", "HOME_Y_M", "LEG_NAMES", "BarrierPlan"]
