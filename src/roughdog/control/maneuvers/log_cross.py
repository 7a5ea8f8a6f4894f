"""`log_cross`: over a row of round logs statically, feet on the crests and in the slots.

A log as tall as Table 8's (10.8 cm, about a half-cylinder 20-25 cm wide) is longer than the
robot's stance (13 cm) and the slot between two logs shorter than it, and the flanks between
crest and floor are too steep to stand on (the walk's feet slide off them). So each foot
steps only on a log's crest (within `crest_fore_m` of it) or on the floor of a slot (clear
of the logs' walls), and the stance goes through the same four shapes at each log:

1. the front feet on the crest, the back feet in the slot behind the log;
2. all four feet on the crest, the front ones ahead of it, the back ones behind;
3. the front feet down in the slot ahead, the back feet still on the crest;
4. the front feet up on the next log's crest (a long stance, both pairs on crests), then the
   back feet down into the slot: shape 1 at the next log. After the last log the front feet
   and then the back feet step down and out to the home stance.

Every step is one foot at a time, after a body shift to the pose, searched on a grid, that
best keeps the COG inside the other three feet's triangle, every foot within reach, the
trunk clear of the logs and the knees and shins clear of the terrain (`_Plan.pose_for` of
the barrier cross, scored here with the legs too). A swing rises straight up to clear the
ground along its way, travels, and comes straight down.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.maneuvers.barrier_cross import HOME_X_M, LEG_NAMES, _Plan
from roughdog.control.maneuvers.keyframes import Keyframe, ScriptedManeuver, along, keyframe
from roughdog.planning.feasibility import CollisionSpec, dilated_heights, knees_B
from roughdog.planning.obstacles import Obstacle
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import StateEstimate
from roughdog.terrain.heightmap import HeightMap

FRONT, BACK = (0, 1), (2, 3)


@dataclasses.dataclass(frozen=True)
class LogCrossConfig:
    max_start_m: float = 0.3  # refuse a log whose near base is farther than this ahead
    look_m: float = 1.5  # logs are read this far ahead of the front feet
    min_rise_m: float = 0.04  # a log: ground at least this far above the floor
    floor_m: float = 0.01  # ... and the floor, within this of the lowest ground near it
    crest_fore_m: float = 0.055  # feet on a crest stand within this of it
    wall_m: float = 0.03  # feet in a slot stand this far (at least) from a log's base
    close_step_m: float = 0.07  # steps up to a log no longer than this
    close_span_m: float = 0.09  # the back feet this far behind the front ones, closed up
    trunk_clear_m: float = 0.015  # the trunk's bottom above the terrain
    trunk_around_m: float = 0.02  # ... the highest within this of it
    leg_clear_m: float = 0.0  # knees and shin axes above the terrain within their radius
    lift_m: float = 0.02  # a swing clears the ground along its way by this
    cog_margin_m: float = 0.015  # COG inside the support triangle by this
    reach_max: float = 0.98  # of the leg's full reach, hip to foot centre
    body_height_m: float = 0.12  # nominal body origin above the mean foot centre
    trunk_high_m: float = 0.03  # the body searched up to this above what clears the logs
    pitches_rad: tuple[float, ...] = (
        0.0,
        -0.15,
        -0.3,
        -0.45,
        0.15,
        0.3,
        0.45,
    )  # body pitches searched (+: nose down)
    shift_s: float = 1.2  # a body shift
    swing_s: float = 1.0  # a step

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {  # inclusive, checked on options
        "max_start_m": (0.05, 1.0),
        "look_m": (0.3, 5.0),
        "min_rise_m": (0.01, 0.3),
        "floor_m": (0.0, 0.05),
        "crest_fore_m": (0.0, 0.1),
        "wall_m": (0.0, 0.1),
        "close_step_m": (0.01, 0.2),
        "close_span_m": (0.03, 0.3),
        "trunk_clear_m": (0.0, 0.05),
        "trunk_around_m": (0.0, 0.05),
        "leg_clear_m": (0.0, 0.05),
        "lift_m": (0.005, 0.1),
        "cog_margin_m": (0.0, 0.05),
        "reach_max": (0.5, 1.0),
        "body_height_m": (0.08, 0.16),
        "trunk_high_m": (0.0, 0.1),
        "shift_s": (0.1, 5.0),
        "swing_s": (0.1, 5.0),
    }


@dataclasses.dataclass(frozen=True)
class Log:
    """One log across a foot line, by distance along the course: its base on the near and
    far side, its crest, and the crest's height."""

    near_s_m: float
    crest_s_m: float
    far_s_m: float
    top_z_m: float


def logs_on_line(s_m: np.ndarray, h_m: np.ndarray, c: LogCrossConfig) -> list[Log]:
    """The logs along one line's height profile (heights `h_m` at distances `s_m`): runs
    of ground more than `min_rise_m` above the floor, each from base to base."""
    floor = float(np.min(h_m)) + c.floor_m
    above = h_m > floor
    logs, i, n = [], 0, len(h_m)
    while i < n:
        if not above[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and above[j + 1]:
            j += 1
        k = i + int(np.argmax(h_m[i : j + 1]))
        if h_m[k] - floor >= c.min_rise_m and i > 0 and j < n - 1:
            logs.append(Log(float(s_m[i]), float(s_m[k]), float(s_m[j]), float(h_m[k])))
        i = j + 1
    return logs


class LogCross(ScriptedManeuver, Driven):
    """The log cross as a key-frame script (`keyframes.ScriptedManeuver`)."""

    name = "log_cross"

    def __init__(
        self, config: LogCrossConfig, course: HeightMap, *, params: LittleDogParams = LITTLEDOG
    ):
        super().__init__(config, course, params=params)

    def script(self, estimate: StateEstimate) -> list[Keyframe] | str:
        if self.course is None:
            return "no course to read the logs from"
        return _LogPlan(self, estimate).build()


class _LogPlan(_Plan):
    """The barrier cross's plan under construction, stepping by the logs on each foot's line."""

    def __init__(self, maneuver: LogCross, estimate: StateEstimate):
        course = maneuver.course
        front = estimate.p_W_feet[list(FRONT), :2].mean(axis=0)
        ob = Obstacle(
            kind="log",
            near_s_m=np.zeros(3),
            far_s_m=np.zeros(3),
            near_z_m=0.0,
            far_z_m=0.0,
            top_z_m=0.0,
            origin_xy=front,
            direction=np.asarray(course.direction, dtype=float),
            lines_m=(0.0, 0.074, -0.074),
        )
        super().__init__(maneuver, ob, estimate)
        self.logs = [self._line_logs(k) for k in range(4)]

    def _line_logs(self, leg: int) -> list[Log]:
        c, ds = self.c, self.course.resolution
        s = np.arange(-0.3, self.c.look_m, ds)
        xy = self.ob.point(s, self.l_feet[leg])
        return logs_on_line(s, np.asarray(self.course.height(xy[:, 0], xy[:, 1]), float), c)

    def build(self) -> list[Keyframe] | str:
        c = self.c
        n_logs = min(len(logs) for logs in self.logs)
        if n_logs == 0 or any(len(logs) != n_logs for logs in self.logs):
            return "no row of logs across every foot's line ahead"
        if min(self.logs[k][0].near_s_m for k in FRONT) - max(self._s(k) for k in FRONT) > (
            c.max_start_m
        ):
            return "the first log is too far ahead to start"
        for k in range(4):  # every foot before the first log, in its slot or on the floor
            if self._s(k) > self.logs[k][0].near_s_m - 0.5 * c.wall_m:
                return f"the {LEG_NAMES[k]} foot is not before the first log"
        for i in range(n_logs):
            last = i == n_logs - 1
            why = self.over_log(i, last)
            if why:
                return f"log {i + 1}: {why}"
        return self.frames

    # ----- the four stances at log i -----
    def over_log(self, i: int, last: bool) -> str:
        c = self.c
        log = [self.logs[k][i] for k in range(4)]
        crest = lambda k, d: log[k].crest_s_m + d  # noqa: E731
        # 1. the front feet up to the log's wall, then onto the crest.
        for k in FRONT:
            near = log[k].near_s_m - c.wall_m
            if self._s(k) < near - 0.02:
                if not self.step(k, [near, near - 0.02]):
                    return f"the {LEG_NAMES[k]} foot cannot come up to the log"
        # The back feet close up behind the front ones, the front feet step up onto the
        # crest, the back feet come up to the log's wall.
        fronts_s = min(self._s(k) for k in FRONT)
        for k in BACK:
            if not self.approach(k, min(log[k].near_s_m - c.wall_m, fronts_s - c.close_span_m)):
                return f"the {LEG_NAMES[k]} foot cannot close up"
        for k in FRONT:
            if abs(self._s(k) - log[k].crest_s_m) > c.crest_fore_m:
                if not self.step(k, [crest(k, d) for d in (0.0, -0.015, -0.03, 0.015)]):
                    return f"the {LEG_NAMES[k]} foot cannot step onto the crest"
        for k in BACK:
            if not self.approach(k, log[k].near_s_m - c.wall_m):
                return f"the {LEG_NAMES[k]} foot cannot come up to the log"
        # 2. the front feet to the crest's front, the back feet onto its back.
        f = c.crest_fore_m
        for k in FRONT:
            if not self.step(k, [crest(k, d) for d in (f, 0.5 * f, 0.0)]):
                return f"the {LEG_NAMES[k]} foot cannot step ahead on the crest"
        for k in BACK:
            if not self.step(k, [crest(k, -d) for d in (f, 0.5 * f, 0.0)]):
                return f"the {LEG_NAMES[k]} foot cannot step onto the crest"
        # 3. the front feet down past the log.
        for k in FRONT:
            far = log[k].far_s_m + c.wall_m
            if last:
                to = [far + d for d in (0.06, 0.04, 0.02, 0.0)]
            else:
                room = self.logs[k][i + 1].near_s_m - c.wall_m
                to = [s for s in (far, far + 0.015, far + 0.03) if s <= room] or [far]
            if not self.step(k, to):
                return f"the {LEG_NAMES[k]} foot cannot step down past the log"
        if last:  # the front feet out, the back feet down behind them: done
            for k in FRONT:
                home = log[k].far_s_m + c.wall_m + 2.0 * HOME_X_M
                if self._s(k) < home - 0.02 and not self.step(k, [home, home - 0.03]):
                    return f"the {LEG_NAMES[k]} foot cannot step out past the log"
            for k in BACK:
                far = log[k].far_s_m + c.wall_m
                home = self._s(k - 2) - 2.0 * HOME_X_M
                to = [s for s in (home, home - 0.02, far + 0.02) if s >= far] or [far]
                if not self.step(k, to):
                    return f"the {LEG_NAMES[k]} foot cannot step down past the log"
            return ""
        # 4. the front feet up onto the next crest (a long stance, crest to crest), then the
        # back feet down into the slot: stance 1 at the next log.
        nxt = [self.logs[k][i + 1] for k in range(4)]
        for k in FRONT:
            if not self.step(k, [nxt[k].crest_s_m + d for d in (0.0, -0.015, -0.03, 0.015)]):
                return f"the {LEG_NAMES[k]} foot cannot step onto the next log"
        for k in BACK:
            far = log[k].far_s_m + c.wall_m
            room = nxt[k].near_s_m - c.wall_m
            to = [s for s in (room, room - 0.02, room - 0.04) if s >= far] or [far]
            if not self.step(k, to):
                return f"the {LEG_NAMES[k]} foot cannot step down into the slot"
        return ""

    # ----- one step -----
    def approach(self, leg: int, s_goal: float) -> bool:
        """Bring `leg` to within 2 cm behind `s_goal` on its line, in steps no longer than
        `close_step_m` (half as long where a full one finds no pose)."""
        c = self.c
        for _ in range(8):
            gap = s_goal - self._s(leg)
            if gap <= 0.02:
                return True
            d = min(gap, c.close_step_m)
            if not self.step(leg, [self._s(leg) + d, self._s(leg) + 0.5 * d]):
                return False
        return False

    def step(self, leg: int, s_choices) -> bool:
        """Step `leg` to the first of the distances `s_choices` on its line from which a
        stable pose is found (shift, then swing); False if none."""
        for s_to in s_choices:
            if self._step_to(leg, float(s_to)):
                return True
        return False

    def _step_to(self, leg: int, s_to: float) -> bool:
        c = self.c
        target = self.foothold(leg, s_to)
        start = self.feet[leg].copy()
        path = self._path(leg, start, target)
        after = self.feet.copy()
        after[leg] = target
        self._ends = (start, target)
        found = self._pose(leg, path, self._z_body(after))
        if found is None:
            return False
        pose, pitch = found
        name = LEG_NAMES[leg]
        self.shift(pose[:2], pose[2], c.shift_s, f"shift for {name}", pitch)
        self.feet[leg] = target
        self.frames.append(
            keyframe(
                c.swing_s,
                self.p_WB,
                [0.0, pitch, self.yaw],
                self.feet,
                swing=(leg,),
                clear_z_m=float(path[:, 2].max()),
                label=f"{name} step",
                path=path,
            )
        )
        return True

    def _path(self, leg: int, start: np.ndarray, target: np.ndarray) -> np.ndarray:
        """A swing from `start` to `target` on the leg's line: up, along the ground `lift_m`
        above the highest of it within 3 cm, and down."""
        c, r = self.c, self.params.foot_radius_m
        s0, s1 = self._s(leg), float(self.ob.frame(target[:2])[0])
        s = np.linspace(s0, s1, 8)
        window = np.linspace(-0.03, 0.03, 7)
        xy = self.ob.point(s[:, None] + window[None, :], self.l_feet[leg])
        ground = np.asarray(self.course.height(xy[..., 0], xy[..., 1]), float).max(axis=1)
        z = np.maximum(ground + r, min(start[2], target[2])) + c.lift_m
        z[0] = max(z[0], start[2] + c.lift_m)
        z[-1] = max(z[-1], target[2] + c.lift_m)
        above = np.column_stack([self.ob.point(s, self.l_feet[leg]), z])
        above[0, :2], above[-1, :2] = start[:2], target[:2]
        return np.vstack([start, above, target])

    def _pose(self, leg: int, path: np.ndarray, z_body: float):
        """The body (position, pitch) with the most slack over the swing (`_score`): a
        coarse grid about the feet, then a finer one about its best; None if none has any."""
        c = self.c
        others = [k for k in range(4) if k != leg]
        samples = np.vstack([path, [along(path, u) for u in np.linspace(0.0, 1.0, 8)]])
        centre = 0.25 * (self.feet[others].sum(axis=0) + 0.5 * (path[0] + path[-1]))[:2]
        n = np.array([-self.ob.direction[1], self.ob.direction[0]])
        z_low = min(z_body, float(self.feet[:, 2].mean()) + c.body_height_m) - 0.03

        def best_of(dss, dls, zs, pitches, best):
            for pitch in pitches:
                R = self.R(pitch)
                for z in zs:
                    for ds in dss:
                        for dl in dls:
                            p = np.array([*(centre + ds * self.ob.direction + dl * n), z])
                            score = self._score(p, R, leg, samples, others)
                            if score > best[0]:
                                score = min(score, self._passage(p, pitch))
                            if score > best[0]:
                                best = (score, ds, dl, z, pitch)
            return best

        best = best_of(
            np.arange(-0.14, 0.1401, 0.02),
            np.arange(-0.04, 0.0401, 0.02),
            np.linspace(z_low, z_body, 4),
            c.pitches_rad,
            (-np.inf, 0.0, 0.0, z_body, 0.0),
        )
        _, ds, dl, z, pitch = best
        dz = (z_body - z_low) / 3.0
        best = best_of(
            ds + np.linspace(-0.01, 0.01, 5),
            dl + np.linspace(-0.01, 0.01, 3),
            (z - 0.5 * dz, z, z + 0.5 * dz),
            (pitch - 0.075, pitch, pitch + 0.075),
            best,
        )
        score, ds, dl, z, pitch = best
        if score <= 0.0:
            return None
        return np.array([*(centre + ds * self.ob.direction + dl * n), z]), float(pitch)

    def _passage(self, p_WB: np.ndarray, pitch: float) -> float:
        """How far the trunk clears the terrain beyond `trunk_clear_m` on its way from
        the present body pose to (`p_WB`, `pitch`) (its ends are scored on their own)."""
        c, slack = self.c, np.inf
        for u in (0.25, 0.5, 0.75):
            p = self.p_WB + u * (p_WB - self.p_WB)
            R = self.R(self.pitch + u * (pitch - self.pitch))
            slack = min(slack, self.trunk_clearance(p, R, c.trunk_around_m) - c.trunk_clear_m)
        return slack

    def _z_body(self, feet: np.ndarray) -> float:
        """The highest body searched over `feet`: their nominal height, or clear of the
        highest ground under the trunk about them, and `trunk_high_m` more."""
        c = self.c
        centre = feet[:, :2].mean(axis=0)
        hx = self.params.body_box_half_m[0]
        s0 = float(self.ob.frame(centre)[0])
        xy = self.ob.point(np.linspace(s0 - hx - 0.05, s0 + hx + 0.05, 30), self.l_body)
        top = float(np.max(self.course.height(xy[:, 0], xy[:, 1])))
        hz = self.params.body_box_half_m[2]
        nominal = float(feet[:, 2].mean()) + c.body_height_m
        return max(nominal, top + hz + c.trunk_clear_m) + c.trunk_high_m

    def _score(self, p_WB, R, leg, samples, others) -> float:
        """The barrier cross's score (COG margin, reach, trunk), and the knees and shins
        clear of the terrain at the swing's ends."""
        slack = super()._score(p_WB, R, leg, samples, others)
        if slack <= 0.0:
            return slack
        return min(
            slack,
            self._leg_slack(p_WB, R, self._ends[0], leg),
            self._leg_slack(p_WB, R, self._ends[1], leg),
        )

    def _leg_slack(self, p_WB, R, p_leg, leg) -> float:
        """How far the knees and shin axes (at the walk's check points) clear, beyond
        `leg_clear_m`, the highest terrain within the shin's radius, with `leg`'s foot at
        `p_leg`."""
        feet = self.feet.copy()
        feet[leg] = p_leg
        p_B = (feet - p_WB) @ R
        knees = knees_B(p_B[None], self.params)[0]
        f = np.array(CollisionSpec().shin_fractions)[:, None, None]
        points = np.concatenate([knees[None], knees + f * (p_B - knees)]).reshape(-1, 3)
        points = points @ R.T + p_WB
        r = self.params.shin_capsule_radius_m
        ground = dilated_heights(self.course, r)[
            self.course.nearest_cell(points[:, 0], points[:, 1])
        ]
        return float(np.min(points[:, 2] - ground)) - self.c.leg_clear_m


__all__ = ["Log", "LogCross", "LogCrossConfig", "logs_on_line"]
