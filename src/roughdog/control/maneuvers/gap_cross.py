"""`gap_cross`: a static crossing of a gap too wide for the walk's steps, one foot at a time,
on the feet only.

From a four-foot stance before the gap the feet first close up to the near lip, in steps of
at most `approach_step_m`, a front foot first in each round so that the stance lengthens
before the back feet follow. In the last round the back feet come near the front ones and
the second front foot is drawn in towards the centre line, so that the COG can sit just
behind the lip while the first front foot reaches across. The second front foot follows, the
back feet come up to the near lip, the front feet step on to the far side, the back feet
cross, one at a time, with the body far forward over the far side, and the front feet step
out to the home span for the walk to go on from. Every body pose is searched for (on a grid,
coarse then fine, and again from where the feet really stand as each swing begins): the COG at
least `cog_margin_m` inside the support triangle all through the swing, every leg in reach of
its foothold with the joint limits kept, the trunk clear of the ground; among those, the most
reach slack, then the most COG margin. Footholds follow each foot line's own lips (a slanted
gap's too), at least `lip_margin_m` from either; a foot that lands more than `restep_m` from a
foothold at a lip steps there once more before the script goes on.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.maneuvers.keyframes import Keyframe, ScriptedManeuver, ScriptState, keyframe
from roughdog.control.support import triangle_margin_m
from roughdog.conventions import mirrored
from roughdog.planning.obstacles import Obstacle, obstacle_ahead
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_B, leg_constants
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import rpy_to_R
from roughdog.terrain.heightmap import HeightMap

FL, FR, BL, BR = 0, 1, 2, 3
SIDE = np.array([1.0, -1.0, 1.0, -1.0])  # left +, right -
NAMES = ("front left", "front right", "back left", "back right")


@dataclasses.dataclass(frozen=True)
class GapCrossConfig:
    max_ahead_m: float = 0.3  # refuse a gap whose near lip is farther from the feet's centre
    lip_margin_m: float = 0.02  # a foothold's centre from either lip, along the course
    restep_m: float = 0.015  # a foot landed this far off its foothold at a lip steps again
    pre_span_m: float = 0.12  # back feet this far behind the front feet before the reach
    inner_y_m: float = 0.02  # the second front foot's lateral offset while the first reaches
    back_inner_y_m: float = 0.02  # the first back foot across lands here (left +), then out
    foot_y_m: float = 0.074  # the feet's lateral offset elsewhere (home spread)
    far_span_m: float = 0.10  # front feet this far ahead of the back feet's far footholds ...
    end_span_m: float = 0.133  # ... and this far once the back feet are across (home span)
    approach_step_m: float = 0.12  # longest step while closing up to the lip
    cog_margin_m: float = 0.04  # COG inside each swing's support triangle by this much ...
    cog_min_m: float = 0.01  # ... where it can be, and never by less than this
    slack_m: float = 0.02  # each leg this far inside its reach where it can be
    trunk_clear_m: float = 0.015  # trunk box above the ground by this much
    clear_m: float = 0.03  # a swing's travel height above the higher foothold
    body_low_m: float = 0.06  # body heights searched, above the feet's mean
    body_high_m: float = 0.125
    pitch_up_rad: float = 0.3  # nose-up pitches searched, from level up to this
    yaw_max_rad: float = 0.25  # body yaws searched, either way from the course's heading
    roll_max_rad: float = 0.2  # body rolls searched, either way
    tilt_cost_m: float = 0.02  # a pose's score lost per rad of pitch or yaw off the course
    body_height_m: float = 0.12  # the final stance's body height
    shift_s: float = 1.0  # four-foot body shift before each swing
    swing_s: float = 0.8
    reach_s: float = 1.1  # a swing across the gap
    settle_s: float = 1.0

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "max_ahead_m": (0.05, 1.0),
        "lip_margin_m": (0.0, 0.06),
        "restep_m": (0.0, 0.1),
        "pre_span_m": (0.03, 0.2),
        "inner_y_m": (-0.02, 0.1),
        "back_inner_y_m": (-0.06, 0.1),
        "foot_y_m": (0.03, 0.12),
        "far_span_m": (0.05, 0.2),
        "end_span_m": (0.05, 0.2),
        "approach_step_m": (0.02, 0.15),
        "cog_margin_m": (0.0, 0.05),
        "cog_min_m": (0.0, 0.05),
        "slack_m": (0.0, 0.05),
        "trunk_clear_m": (0.0, 0.05),
        "clear_m": (0.005, 0.1),
        "body_low_m": (0.05, 0.15),
        "body_high_m": (0.05, 0.16),
        "pitch_up_rad": (0.0, 0.6),
        "yaw_max_rad": (0.0, 0.5),
        "roll_max_rad": (0.0, 0.4),
        "tilt_cost_m": (0.0, 0.2),
        "body_height_m": (0.08, 0.15),
        "shift_s": (0.1, 5.0),
        "swing_s": (0.1, 5.0),
        "reach_s": (0.1, 5.0),
        "settle_s": (0.1, 5.0),
    }


@dataclasses.dataclass(frozen=True)
class Swing:
    """One foot's move: where to, how high, and the body pose held while it swings."""

    leg: int
    p_W_foot: np.ndarray
    clear_z_m: float
    p_WB: np.ndarray
    rpy: np.ndarray
    cog_margin_m: float
    slack_m: float  # the least reach slack of any leg along the swing
    label: str


class GapCross(ScriptedManeuver, Driven):
    """Across a gap statically, front feet first, back feet last, body between."""

    name = "gap_cross"

    def __init__(
        self, config: GapCrossConfig, course: HeightMap, *, params: LittleDogParams = LITTLEDOG
    ):
        super().__init__(config, course, params=params)
        self.swings: list[Swing] = []
        self.obstacle: Obstacle | None = None
        self.yaw0 = 0.0  # the course's heading

    def script(self, estimate: StateEstimate) -> list[Keyframe] | str:
        c, course = self.config, self.course
        centre = estimate.p_W_feet[:, :2].mean(axis=0)
        o = obstacle_ahead(
            course, centre, "gap", max_ahead_m=c.max_ahead_m, look_m=max(0.6, c.max_ahead_m)
        )
        if isinstance(o, str):
            return o
        self.obstacle = o
        feet = estimate.p_W_feet.copy()
        yaw = self.yaw0 = float(np.arctan2(o.direction[1], o.direction[0]))
        swings = []
        for leg, target, label in self.plan(o, feet):
            found = self.pose_for(feet, leg, target, yaw)
            if found is None:
                return f"no statically stable pose in reach for {label}"
            swings.append(dataclasses.replace(found, label=label))
            feet[leg] = target
        self.swings = swings
        frames = []
        for sw in swings:
            stance = frames[-1].p_W_feet if frames else estimate.p_W_feet
            long = sw.label.endswith("across")
            frames.append(keyframe(c.shift_s, sw.p_WB, sw.rpy, stance, label="shift"))
            feet = stance.copy()
            feet[sw.leg] = sw.p_W_foot
            frames.append(
                keyframe(
                    c.reach_s if long else c.swing_s,
                    sw.p_WB,
                    sw.rpy,
                    feet,
                    swing=(sw.leg,),
                    clear_z_m=sw.clear_z_m,
                    label=sw.label,
                )
            )
        feet = frames[-1].p_W_feet
        p_WB = np.append(feet[:, :2].mean(axis=0), feet[:, 2].mean() + c.body_height_m)
        frames.append(keyframe(c.settle_s, p_WB, (0.0, 0.0, yaw), feet, label="settle"))
        return frames

    def step(self, state: ScriptState, estimate: StateEstimate):
        """As scripted, except that each swing's body pose is searched again, as its shift
        begins, from where the feet really stand: a foot that landed a little short of its
        planned foothold would otherwise leave the COG nearer the triangle's edge than
        planned."""
        if (
            state.frames
            and not state.finished
            and state.t_phase_s == 0.0
            and state.frames[state.k].label == "shift"
        ):
            self.restep(state, state.k, estimate)
            if all(estimate.contact):
                self.refit(state, state.k, estimate.p_W_feet)
        return super().step(state, estimate)

    def lip_distance_m(self, p_W: np.ndarray) -> float:
        """A point's distance along the course from the nearer lip on its line (negative
        over the gap)."""
        o = self.obstacle
        s, lat = o.frame(p_W[:2])
        near, far = float(o.near_s_at(lat)), float(o.far_s_at(lat))
        return float(max(near - s, s - far))

    def restep(self, state: ScriptState, k: int, estimate: StateEstimate) -> None:
        """A foot whose foothold is at a lip and that landed more than `restep_m` from it (a
        foot that may slip in) is stepped there once more, under the pose it swung with (which
        `refit` then re-poses when all four feet are down), before the script goes on."""
        if k < 2 or len(state.frames[k - 1].swing) != 1:
            return
        swing = state.frames[k - 1]
        leg = swing.swing[0]
        others = np.arange(4) != leg
        if swing.label.endswith(" again") or not np.all(estimate.contact[others]):
            return
        p_W_feet = estimate.p_W_feet
        c = self.config
        off_m = float(np.linalg.norm(p_W_feet[leg, :2] - swing.p_W_feet[leg, :2]))
        at_lip = self.lip_distance_m(swing.p_W_feet[leg]) < c.lip_margin_m + c.restep_m
        if off_m <= c.restep_m or not at_lip:
            return
        feet = p_W_feet.copy()
        feet[leg] = swing.p_W_feet[leg]
        again = dataclasses.replace(swing, p_W_feet=feet, label=swing.label + " again")
        state.frames[k:k] = [dataclasses.replace(state.frames[k - 2], p_W_feet=p_W_feet), again]

    def refit(self, state: ScriptState, k: int, p_W_feet: np.ndarray) -> None:
        """Frames k (the shift) and k + 1 (the swing) re-posed for the stance `p_W_feet`."""
        shift, swing = state.frames[k], state.frames[k + 1]
        leg = swing.swing[0]
        found = self.pose_for(p_W_feet, leg, swing.p_W_feet[leg], self.yaw0)
        if found is None:  # keep the planned pose: the best known, if no longer proven
            return
        feet = p_W_feet.copy()
        state.frames[k] = dataclasses.replace(shift, p_WB=found.p_WB, rpy=found.rpy, p_W_feet=feet)
        feet = feet.copy()
        feet[leg] = swing.p_W_feet[leg]
        state.frames[k + 1] = dataclasses.replace(
            swing, p_WB=found.p_WB, rpy=found.rpy, p_W_feet=feet, clear_z_m=found.clear_z_m
        )

    # ----- footholds -----
    def plan(self, o: Obstacle, feet: np.ndarray) -> list[tuple[int, np.ndarray, str]]:
        """(leg, world foothold, label) for each swing in turn. The script leads with the
        front foot whose near lip is the nearer: the left as written, the right (the script
        mirrored) where the lip slants away on the left (`o.yaw_rad` > 0)."""
        c = self.config
        side = -1.0 if o.yaw_rad > 0.0 else 1.0  # +1: as written, left leading; -1: mirrored
        fl, fr, bl, br = (FL, FR, BL, BR) if side > 0 else mirrored((FL, FR, BL, BR))
        m = c.lip_margin_m / np.cos(o.yaw_rad)
        lat = SIDE * c.foot_y_m
        near = o.near_s_at(lat) - m  # the last foothold before the gap on each foot's line
        far = o.far_s_at(lat) + m
        pre_lat = lat.copy()
        pre_lat[fr] = -side * c.inner_y_m
        pre_s = np.zeros(4)
        pre_s[fl], pre_s[fr] = near[fl], o.near_s_at(pre_lat[fr]) - m
        pre_s[[bl, br]] = np.min(pre_s[[fl, fr]]) - c.pre_span_m  # behind the nearer front
        s0, y0 = o.frame(feet[:, :2])
        out = []
        n_cycles = max(1, int(np.ceil(np.max(np.abs(pre_s - s0)) / c.approach_step_m - 1e-9)))
        for k in range(1, n_cycles + 1):
            w = k / n_cycles  # partway along the line from where each foot stands
            last = k == n_cycles
            y_to = pre_lat if last else lat  # the stance kept wide until the last cycle
            # a front foot first, so that the stance lengthens before the back feet close
            # up; in the last cycle the second front foot is drawn in last
            for leg in (fl, bl, br, fr) if last else (fl, fr, bl, br):
                s, y = s0[leg] + w * (pre_s[leg] - s0[leg]), y_to[leg]
                out.append((leg, (s, y), f"close up {k}"))
        far_s = far + c.far_span_m
        back_in = side * c.back_inner_y_m
        out += [
            (fl, (far[fl], lat[fl]), f"{NAMES[fl]} across"),
            (fr, (far[fr], lat[fr]), f"{NAMES[fr]} across"),
            (bl, (near[bl], lat[bl]), f"{NAMES[bl]} to the lip"),
            (br, (near[br], lat[br]), f"{NAMES[br]} to the lip"),
            (fl, (far_s[bl], lat[fl]), f"{NAMES[fl]} on"),
            (fr, (far_s[br], lat[fr]), f"{NAMES[fr]} on"),
            (bl, (o.far_s_at(back_in) + m, back_in), f"{NAMES[bl]} across"),
            (br, (far[br], lat[br]), f"{NAMES[br]} across"),
            (bl, (far[bl], lat[bl]), f"{NAMES[bl]} out"),
            (fl, (far[bl] + c.end_span_m, lat[fl]), f"{NAMES[fl]} ahead"),
            (fr, (far[br] + c.end_span_m, lat[fr]), f"{NAMES[fr]} ahead"),
        ]
        result = []
        for leg, (s, y), label in out:
            xy = o.point(s, y)
            z = float(self.course.height(xy[0], xy[1])) + self.params.foot_radius_m
            target = np.array([xy[0], xy[1], z])
            moved = np.linalg.norm(target - feet[leg]) > 0.005
            if moved:
                result.append((leg, target, label))
                feet = feet.copy()
                feet[leg] = target
        return result

    # ----- body poses -----
    def pose_for(self, feet: np.ndarray, leg: int, target: np.ndarray, yaw: float) -> Swing | None:
        """The best body pose to hold while `leg` swings from feet[leg] to `target`: a coarse
        grid over the body's place and height, then a pattern search over place, height,
        pitch and yaw; None if no pose keeps every constraint."""
        c = self.config
        clear_z = max(feet[leg, 2], target[2], self.ground_between(feet[leg], target)) + c.clear_m
        top0, top1 = np.append(feet[leg, :2], clear_z), np.append(target[:2], clear_z)
        path = [feet[leg], top0, 0.5 * (top0 + top1), top1, target]
        stance = [k for k in range(4) if k != leg]
        centre = feet[stance, :2].mean(axis=0)
        z0 = float(feet[:, 2].mean()) + 0.5 * (c.body_low_m + c.body_high_m)
        grid = np.arange(-0.09, 0.09 + 1e-9, 0.03)
        dz = 0.5 * (c.body_high_m - c.body_low_m)
        starts = [
            np.array([centre[0] + gx, centre[1] + gy, z0 + gz, pitch, yaw, 0.0])
            for gx in grid
            for gy in grid
            for gz in (-dz, 0.0, dz)
            for pitch in (0.0, -0.5 * c.pitch_up_rad)
        ]
        scored = sorted(
            ((self.score(x, feet, leg, path, stance)[0], i) for i, x in enumerate(starts)),
            reverse=True,
        )
        lo = np.array(
            [-np.inf, -np.inf, z0 - dz, -c.pitch_up_rad, yaw - c.yaw_max_rad, -c.roll_max_rad]
        )
        hi = np.array([np.inf, np.inf, z0 + dz, 0.0, yaw + c.yaw_max_rad, c.roll_max_rad])
        best = None
        for _, i in scored[:3]:  # a pattern search from each of the best few
            x, got = self.climb(starts[i], feet, leg, path, stance, lo, hi)
            if best is None or got[0] > best[1][0]:
                best = (x, got)
        x, best = best
        if best[0] < 0.0:
            return None
        rpy = np.array([x[5], x[3], x[4]])
        return Swing(leg, target, clear_z, x[:3].copy(), rpy, best[1], best[2], "")

    def climb(self, x, feet, leg, path, stance, lo, hi):
        """Pattern search from x: steps along each coordinate, halved when none improves."""
        best = self.score(x, feet, leg, path, stance)
        steps = np.array([0.01, 0.01, 0.01, 0.1, 0.1, 0.1])
        while steps[0] > 0.0015:
            moved = False
            for d in range(6):
                for sign in (1.0, -1.0):
                    trial = x.copy()
                    trial[d] = np.clip(trial[d] + sign * steps[d], lo[d], hi[d])
                    got = self.score(trial, feet, leg, path, stance)
                    if got[0] > best[0] + 1e-6:
                        x, best, moved = trial, got, True
            if not moved:
                steps = steps * 0.5
        return x, best

    def score(self, x, feet, leg, path, stance) -> tuple[float, float, float]:
        """(score, COG margin, reach slack) of holding the body at x = (position, pitch,
        yaw) through the swing; the score is negative, by how much, where a constraint fails."""
        c, k = self.config, leg_constants(self.params)
        p_WB, R_WB = x[:3], rpy_to_R(x[5], x[3], x[4])
        tri = feet[stance, :2]
        margin, slack, limits = np.inf, np.inf, True
        for point in path:
            f = feet.copy()
            f[leg] = point
            p_B = (f - p_WB) @ R_WB
            q, ok = feet_ik_B(p_B, self.params)
            limits &= bool(ok.all())
            r = np.linalg.norm(p_B - k.p_B_hip, axis=1)
            roll = 0.1 * (self.params.q_max_front_rad[0] - np.abs(q[:, 0]))
            slack = min(slack, float(np.min(k.r_max - r)), float(np.min(r - k.r_min)), roll.min())
            cog = p_WB + R_WB @ cog_B(q, self.params)
            margin = min(margin, triangle_margin_m(cog[:2], tri))
        trunk = self.trunk_clearance(p_WB, R_WB) - c.trunk_clear_m
        short = min(slack, 0.0) + min(margin - c.cog_min_m, 0.0) + min(trunk, 0.0)
        if short < 0.0 or not limits:
            return short - (0.0 if limits else 0.01) - 1.0, margin, slack
        wanted = min(slack, c.slack_m) + min(margin, c.cog_margin_m)
        tilt = abs(x[3]) + abs(x[4] - self.yaw0) + abs(x[5])  # level and on course unless it pays
        return (
            wanted + 0.2 * (min(slack, 0.04) + min(margin, 0.05)) - c.tilt_cost_m * tilt,
            margin,
            slack,
        )

    def trunk_clearance(self, p_WB, R_WB) -> float:
        """The trunk box's lowest face above the ground under it (m)."""
        hx, hy, hz = self.params.body_box_half_m
        u, v = np.meshgrid(np.linspace(-hx, hx, 7), np.linspace(-hy, hy, 3))
        pts = np.stack([u.ravel(), v.ravel(), np.full(u.size, -hz)], axis=1) @ R_WB.T + p_WB
        return float(np.min(pts[:, 2] - self.course.height(pts[:, 0], pts[:, 1])))

    def ground_between(self, p0, p1) -> float:
        xy = p0[:2] + np.linspace(0.0, 1.0, 15)[:, None] * (p1[:2] - p0[:2])
        return float(np.max(self.course.height(xy[:, 0], xy[:, 1]))) + self.params.foot_radius_m


__all__ = ["GapCross", "GapCrossConfig", "Swing"]
