"""The back feet onto a tall step with the trunk's nose resting on its top (paper sec. 3.5.2:
the back-leg climb balances partly on the body).

On the feet alone a 9-10.8 cm step has no pose for the second back foot's crossing: the hind
knees point forward, into the riser, and a hind foot ahead of its hip must stay well below it
(hip_ry's limit), so the hips must stand high over the edge while the COG stands over the
three feet on top. With the body pitched nose down and its nose resting on the top, the back
hips stand high over the edge and the nose widens the support far ahead, so each back foot
crosses in turn while the other three feet and the nose hold the body. The front feet stand
just past the edge meanwhile (further on, the nose-down trunk leaves their knees no room),
then step on, one at a time, still resting; then the body lifts off over the four feet.

Each back foot's way over the edge is planned on a grid in the vertical plane of its line
(`swing_path`): cells where the foot is in reach and within the joint limits, its sphere clears
the terrain and its knee and shin clear it too; the way is the shortest through cells whose
neighbours are all such cells, so that it keeps a cell's margin from every limit.
"""

from __future__ import annotations

import dataclasses
import heapq
from typing import TYPE_CHECKING

import numpy as np

from roughdog.control.support import polygon_margin_m
from roughdog.planning.feasibility import knees_B
from roughdog.planning.obstacles import Obstacle
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W, leg_constants, leg_ik_rows_B
from roughdog.robot.transforms import rpy_to_R

if TYPE_CHECKING:
    from roughdog.control.maneuvers.back_climb import BackClimbConfig
    from roughdog.robot.params import LittleDogParams
    from roughdog.terrain.heightmap import HeightMap

_BELLY_X, _BELLY_Y = np.meshgrid(np.linspace(-1.0, 1.0, 49), [-1.0, 0.0, 1.0])
AROUND = np.array([[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1]], dtype=float)  # a disc's probes
PITCHES_RAD = np.arange(-0.3, 0.301, 0.025)  # the rest poses searched (> 0: nose down)
AHEAD_M = np.arange(-0.03, 0.15, 0.005)  # ... the body this far past the edge
FLOOR_M = np.arange(0.05, 0.121, 0.01)  # the back feet this far short of it before crossing


@dataclasses.dataclass(frozen=True)
class RestPose:
    """A body pose whose trunk bottom rests on the terrain, and where it bears."""

    p_WB: np.ndarray  # (3,) m
    rpy: np.ndarray  # (3,) rad
    touch_xy: np.ndarray  # (k, 2) the trunk bottom's points within a few mm of the terrain


def rest_pose(
    course: HeightMap, p_xy, pitch_rad: float, yaw_rad: float, box_half_m, press_m: float
) -> RestPose:
    """The body at `p_xy` with this pitch and yaw, lowered until the trunk bottom's lowest point
    lies `press_m` into the terrain (so that it bears weight)."""
    rpy = np.array([0.0, pitch_rad, yaw_rad])
    R = rpy_to_R(*rpy)
    hx, hy, hz = box_half_m
    x, y = hx * _BELLY_X.ravel(), hy * _BELLY_Y.ravel()
    pts_B = np.column_stack([x, y, np.full(x.size, -hz)])
    pts = np.array([*p_xy, 0.0]) + pts_B @ R.T
    gap = pts[:, 2] - np.asarray(course.height(pts[:, 0], pts[:, 1]))
    z = -float(np.min(gap)) - press_m
    touch = pts[gap + z <= 0.004 - press_m][:, :2]
    return RestPose(np.array([*p_xy, z]), rpy, touch)


def bearing(pose: RestPose) -> np.ndarray:
    """Where a rest bears, as the ends of its contact across the body (2, 2)."""
    R = rpy_to_R(*pose.rpy)
    across = (pose.touch_xy - pose.p_WB[:2]) @ R[:2, 1]
    return pose.touch_xy[[int(np.argmin(across)), int(np.argmax(across))]]


class LegCheck:
    """Whether one leg's foot centres are in reach and within the joint limits, and clear the
    terrain with foot, knee and shin, for one body pose."""

    def __init__(self, course, pose: RestPose, params: LittleDogParams, margin_m: float):
        self.course, self.params, self.margin = course, params, margin_m
        self.p, self.R = pose.p_WB, rpy_to_R(*pose.rpy)
        self.lc = leg_constants(params)

    def ok(self, leg: int, feet_W: np.ndarray, *, on_ground: bool = False) -> np.ndarray:
        """(n,) for foot centres (n, 3); `on_ground`: they stand on the terrain (the foot's own
        clearance is not asked)."""
        lc, feet_W = self.lc, np.atleast_2d(feet_W)
        p_B = (feet_W - self.p) @ self.R
        q, good = leg_ik_rows_B(p_B, leg, self.params)
        r = np.linalg.norm(p_B - lc.p_B_hip[leg], axis=1)
        good &= (r >= lc.r_min[leg] + self.margin) & (r <= lc.r_max[leg] - self.margin)
        if not on_ground:
            good &= clear_of(self.course, feet_W, self.params.foot_radius_m + 0.002)
        n = len(feet_W)
        stack = np.zeros((n, 4, 3))
        stack[:, leg] = p_B
        knee = self.p + knees_B(stack, self.params)[:, leg] @ self.R.T
        rad = self.params.shin_capsule_radius_m + 0.004
        for f in (0.0, 0.25, 0.5):  # the knee's half of the lower leg
            good &= clear_of(self.course, knee + f * (feet_W - knee), rad)
        return good


def clear_of(course: HeightMap, pts: np.ndarray, rad_m: float) -> np.ndarray:
    """(n,) whether points (n, 3) stand `rad_m` above the highest terrain within `rad_m` of
    them (a sphere's, or a capsule's, clearance, a riser's face included)."""
    ground = np.max(
        [course.height(pts[:, 0] + dx, pts[:, 1] + dy) for dx, dy in AROUND * rad_m], axis=0
    )
    return pts[:, 2] - ground >= rad_m


def swing_path(
    check: LegCheck, leg: int, ob: Obstacle, lat_m: float, starts_W, end_W, cell_m: float = 0.005
) -> tuple[np.ndarray, int] | None:
    """A foot's way (k, 3) to `end_W` from the first of `starts_W` that has one (all on the
    ground), in the vertical plane of its line, through cells at least a cell from any
    infeasible one (but within 2 cm of a foothold, where a foot leaves or meets the ground),
    and that start's index; None if no start has a way."""
    starts_W = np.atleast_2d(starts_W)
    s_all = [float(ob.frame(p[:2])[0]) for p in (*starts_W, end_W)]
    ss = np.arange(min(s_all) - 0.06, max(s_all) + 0.03 + 1e-9, cell_m)
    z_all = [*starts_W[:, 2], end_W[2]]
    zs = np.arange(min(z_all), max(z_all) + 0.09 + 1e-9, cell_m)
    S, Z = np.meshgrid(ss, zs, indexing="ij")
    xy = ob.point(S.ravel(), np.full(S.size, lat_m))
    free = check.ok(leg, np.column_stack([xy, Z.ravel()])).reshape(S.shape)
    inner = free.copy()
    inner[1:] &= free[:-1]
    inner[:-1] &= free[1:]
    inner[:, 1:] &= free[:, :-1]
    inner[:, :-1] &= free[:, 1:]

    def cell(p):  # a foothold's own cell (the foot on the ground there is checked)
        i = int(np.argmin(np.abs(ss - float(ob.frame(p[:2])[0]))))
        return i, int(np.argmin(np.abs(zs - p[2])))

    ends = [cell(p) for p in (*starts_W, end_W)]
    for i, j in ends:
        inner |= free & (np.hypot(S - ss[i], Z - zs[j]) <= 0.02)
        inner[i, j] = True
    goal = ends[-1]
    dist, prev, heap = {goal: 0.0}, {}, [(0.0, goal)]
    steps = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]
    while heap:  # from the landing back to every cell it connects to
        d, u = heapq.heappop(heap)
        if d > dist[u]:
            continue
        for di, dj in steps:
            v = (u[0] + di, u[1] + dj)
            if 0 <= v[0] < len(ss) and 0 <= v[1] < len(zs) and inner[v]:
                nd = d + float(np.hypot(di, dj))
                if nd < dist.get(v, np.inf):
                    dist[v], prev[v] = nd, u
                    heapq.heappush(heap, (nd, v))
    for n, a in enumerate(ends[:-1]):
        if a not in dist:
            continue
        cells = [a]
        while cells[-1] != goal:
            cells.append(prev[cells[-1]])
        way = [np.array([*ob.point(ss[i], lat_m), zs[j]]) for i, j in cells[1:-1][1::2]]
        return np.array([starts_W[n], *way, np.asarray(end_W, float)]), n
    return None


@dataclasses.dataclass(frozen=True)
class NoseRestPlan:
    """The searched rests: one while the back feet cross, and one for each front foot's step
    on (the body sliding on the nose between them); where each foot stands; the back feet's
    ways over the edge."""

    cross: RestPose
    s_back_floor: np.ndarray  # (2,) BL, BR before crossing, along their lines
    s_back_top: np.ndarray  # (2,) ... after
    paths: dict  # leg -> (k, 3) way over the edge
    front_steps: list  # (leg, s along its line, RestPose) in turn


def plan_nose_rest(
    course: HeightMap,
    ob: Obstacle,
    lat: np.ndarray,
    s_front: np.ndarray,
    order: tuple[int, int],
    front_order: tuple[int, int],
    config: BackClimbConfig,
    params: LittleDogParams,
) -> NoseRestPlan | str:
    """The rests with the widest COG margins over their swings: each back foot crossing in
    `order` (the first rest with a way over the edge for both), then each front foot stepping
    on in `front_order` as far as the rests allow."""
    c = config
    edge = ob.near_s_at(lat)
    yaw = float(np.arctan2(ob.direction[1], ob.direction[0]))
    r, centre = params.foot_radius_m, float(np.mean(lat))

    def foot(leg, s):
        xy = ob.point(np.array([s]), np.array([lat[leg]]))[0]
        return np.array([*xy, float(course.height(*xy)) + r])

    def margin(pose, four, swing) -> float:
        """The COG's margin inside the feet but `swing` and the trunk's contact."""
        R, four = rpy_to_R(*pose.rpy), np.array(four)
        q, _ = feet_ik_W(pose.p_WB, R, four, params)
        cog = (pose.p_WB + R @ cog_B(q, params))[:2]
        hold = np.delete(four, swing, axis=0)
        return polygon_margin_m(cog, np.vstack([hold[:, :2], pose.touch_xy]))

    rests = []
    for pitch in PITCHES_RAD:
        for ds in AHEAD_M:
            xy = ob.point(float(np.mean(edge)) + ds, centre)
            pose = rest_pose(course, xy, pitch, yaw, params.body_box_half_m, c.rest_press_m)
            rests.append((pose, LegCheck(course, pose, params, c.reach_margin_m)))
    F1 = [foot(k, s_front[k]) for k in (0, 1)]
    top = [foot(k, edge[k] + c.rest_land_m) for k in (2, 3)]
    corner = [foot(k, edge[k] + r) + np.array([0.0, 0.0, 0.005]) for k in (2, 3)]
    # where a back foot may stand before crossing, nearest the edge first
    floor_cands = [np.array([foot(k, edge[k] - b) for b in FLOOR_M]) for k in (2, 3)]
    first, second = order
    crossing = []
    for pose, chk in rests:
        if not all(chk.ok(k, F1[k], on_ground=True)[0] for k in (0, 1)):
            continue
        if not all(chk.ok(k, top[k - 2], on_ground=True)[0] for k in (2, 3)):
            continue
        if not all(chk.ok(k, corner[k - 2])[0] for k in (2, 3)):  # over the edge, at least
            continue
        floors = [cand[chk.ok(k, cand, on_ground=True)] for k, cand in zip((2, 3), floor_cands)]
        if not all(len(f) for f in floors):
            continue
        floor = [f[0] for f in floors]
        half = [top[k - 2] if k == first else floor[k - 2] for k in (2, 3)]
        m = min(margin(pose, [*F1, *floor], first), margin(pose, [*F1, *half], second))
        if m >= c.rest_margin_m:
            crossing.append((m, pose, floors, chk))
    if not crossing:
        cm = 100 * c.rest_margin_m
        return f"no nose rest keeps the COG {cm:.1f} cm inside the support as the back feet cross"
    # The front feet step on in turn, each step as long as some rest allows (a rest reaches
    # only 6-8 cm of a front foot's line), until they stand `spread_m` ahead of the back feet;
    # what is left is stepped on the feet alone once the body is off the nose.
    s_on = edge[:2] + c.rest_land_m + c.spread_m
    s = np.array(s_front, dtype=float)
    lift = np.array([0.0, 0.0, c.rest_lift_m])
    steps = []
    for _ in range(3):
        for leg in front_order:
            before = [foot(k, s[k]) for k in (0, 1)] + top
            goals = np.arange(s_on[leg], s[leg] + c.min_step_m, -0.01)
            if not len(goals):
                continue
            to = np.array([foot(leg, g) for g in goals])
            best = None  # (step length, margin, goal, pose)
            for pose, chk in rests[::2]:
                if not all(chk.ok(k, before[k], on_ground=True)[0] for k in range(4)):
                    continue
                if not chk.ok(leg, before[leg] + lift)[0]:
                    continue
                mids = 0.5 * (before[leg] + to) + lift
                ok = chk.ok(leg, to, on_ground=True)
                ok &= chk.ok(leg, np.vstack([to + lift, mids])).reshape(2, -1).all(axis=0)
                if not ok.any():
                    continue
                i = int(np.flatnonzero(ok)[0])  # the longest step
                m = margin(pose, before, leg)
                key = (goals[i] - s[leg], m)
                if m >= c.rest_margin_m and (best is None or key > best[:2]):
                    best = (*key, float(goals[i]), pose)
            if best is None:
                continue
            s[leg] = best[2]
            steps.append((leg, best[2], best[3]))
    crossing.sort(key=lambda t: -t[0])
    for _, pose, floors, chk in crossing:
        paths, floor = {}, []
        for k in (2, 3):
            found = swing_path(chk, k, ob, float(lat[k]), floors[k - 2], top[k - 2])
            if found is None:
                break
            paths[k] = found[0]
            floor.append(floors[k - 2][found[1]])
        if len(paths) == 2:
            s_floor = np.array([float(ob.frame(p[:2])[0]) for p in floor])
            s_top = edge[2:] + c.rest_land_m
            return NoseRestPlan(pose, s_floor, s_top, paths, steps)
    return "no nose rest gives the back feet a way over the edge"


__all__ = [
    "LegCheck",
    "clear_of",
    "bearing",
    "NoseRestPlan",
    "RestPose",
    "plan_nose_rest",
    "rest_pose",
    "swing_path",
]
