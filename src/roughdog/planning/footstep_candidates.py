"""Footstep candidates: one step's search box, its feasibility and its cost (paper sec. 3.3.1).

One step for leg L from stance p_W_feet (4, 3):
  centre = mean of the four feet; target = `route.point_ahead(centre, d_body)`; nominal foot =
  L's home offset (`stance.home_offsets_B`, yawed by the route heading there) from the target;
  candidates on a grid in a box about the nominal spot (fore-aft x lateral in the route frame),
  z = terrain + foot radius (the foot centre, as in the state estimate). Feasibility is checked
  at the step's start and end poses (the nominal body pose `stance.body_pose_over`, route yaw):
  in the pose over the stance after the step every foot must lie in its convex workspace and
  the default pose must not collide (`feasibility`). The start pose is the previous step's end
  pose, checked there; at the root it is the robot's present stance, taken as it is.
  `reach_from_start` adds that the candidate lie in the moving leg's workspace of the start
  pose too (stricter: it blocks tall steps that the COG planner handles by moving the body).
  `stance_travel_m` checks the moving leg's knee and shin once more with that end pose moved
  on along the route: the foot stands while the body walks past it, and a hind knee, which
  points forward, sweeps into a wall or a rock just ahead of its foot.
  The cost is w . phi (`footstep_cost`). The search over these boxes is in `footsteps`.

The search box is not given in the paper: +-4 cm fore-aft, +-3 cm lateral at 5 mm (the height
map's resolution) by default, 17 x 13 = 221 candidates.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from roughdog.conventions import WALK_CYCLE, Leg
from roughdog.planning.feasibility import CollisionSpec, stance_checker, to_body
from roughdog.planning.footstep_cost import CostWeights, footstep_features
from roughdog.planning.route import Route
from roughdog.planning.stance import StanceConfig, body_poses_over, home_offsets_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.terrain.features import feature_maps, foothold_slope
from roughdog.terrain.heightmap import HeightMap


@dataclasses.dataclass(frozen=True)
class FootstepConfig:
    d_body_m: float = 0.05  # target centre ahead of the current one (a 1.6 d = 8 cm stride)
    half_fore_m: float = 0.04  # search box half-sizes in the route frame
    half_lat_m: float = 0.03
    spacing_m: float = 0.005
    horizon: int = 3
    branching: int = 3
    min_separation_m: float = 0.03
    forbid_collision: bool = True  # default-pose collision makes a candidate infeasible ...
    relax_collision: bool = True  # ... unless no candidate of the box is collision-free
    reach_from_start: bool = False  # also: the candidate in the workspace of the start pose
    workspace_tol_m: float = 0.0
    # No foothold where the ground within `slope_radius_m` of the spot is steeper than this
    # (degrees; None: no limit), unless nothing in the box is gentler: then the gentlest.
    max_slope_deg: float | None = 30.0
    slope_radius_m: float = 0.005
    # The body raised over the stance, by up to `max_trunk_lift_m`, until its trunk clears the
    # terrain below by `trunk_clearance_m` (a barrier, a tall boulder between the feet).
    max_trunk_lift_m: float = 0.03
    trunk_clearance_m: float = 0.025
    # The moving leg's knee and shin are checked again with the body this much further on
    # along the route (where it goes while the foot stands; 0: not)
    stance_travel_m: float = 0.0
    stance: StanceConfig = StanceConfig()
    collision: CollisionSpec = CollisionSpec()
    # Trot (paper sec. 3.4): smaller d_body and box, greedy one step, both feet of a pair.
    trot_d_body_m: float = 0.03
    trot_half_fore_m: float = 0.02
    trot_half_lat_m: float = 0.015
    trot_top_k: int = 4  # best spots per foot tried jointly


def box_offsets(half_fore_m: float, half_lat_m: float, spacing_m: float) -> np.ndarray:
    """Grid offsets (M, 2) (fore-aft, lateral) about the nominal spot; (0, 0) is included."""
    nf, nl = round(half_fore_m / spacing_m), round(half_lat_m / spacing_m)
    f, l_ = np.meshgrid(np.arange(-nf, nf + 1) * spacing_m, np.arange(-nl, nl + 1) * spacing_m)
    return np.column_stack([f.ravel(), l_.ravel()])


@dataclasses.dataclass(frozen=True, eq=False)
class Candidates:
    """One search box, fully scored: footholds (N, 3), phi (N, 25), cost (N,), feasible (N,)."""

    leg: Leg
    p_W: np.ndarray
    p_W_nominal: np.ndarray
    yaw_rad: float
    phi: np.ndarray
    cost: np.ndarray
    feasible: np.ndarray


def next_leg(leg: Leg) -> Leg:
    """The leg after `leg` in the walk cycle BR, FR, BL, FL."""
    return WALK_CYCLE[(WALK_CYCLE.index(leg) + 1) % 4]


def _rot2(yaw_rad: float) -> np.ndarray:
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, -s], [s, c]])


class CandidateScorer:
    """Scores footstep search boxes over one course (feature maps computed once, here)."""

    def __init__(
        self,
        course: HeightMap,
        route: Route,
        *,
        config: FootstepConfig = FootstepConfig(),
        weights: CostWeights = CostWeights(),
        params: LittleDogParams = LITTLEDOG,
    ):
        self.course, self.route, self.config, self.weights, self.params = (
            course,
            route,
            config,
            weights,
            params,
        )
        self.features = feature_maps(course)
        self._slope = foothold_slope(course, config.slope_radius_m)
        self.checker = stance_checker(params, config.collision)
        self._home = home_offsets_B(params)[:, :2]
        self._w = weights.to_vector()
        self._walk_box = box_offsets(config.half_fore_m, config.half_lat_m, config.spacing_m)
        self._trot_box = box_offsets(
            config.trot_half_fore_m, config.trot_half_lat_m, config.spacing_m
        )

    @property
    def home_front_m(self) -> float:
        """How far ahead of the feet's centre the front feet's home spots are."""
        return float(self._home[:, 0].max())

    def foot_centre_z(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """The planned height of a foot's centre over (x, y): the ground there plus the
        foot's radius."""
        return self.course.height(x, y) + self.params.foot_radius_m

    # ------------------------------------------------------------------ one search box
    def _frame(self, p_W_feet: np.ndarray, d_m: float) -> tuple[np.ndarray, float, float]:
        """(target centre xy, yaw there, yaw at the current centre)."""
        s0, _ = self.route.nearest(p_W_feet[:, :2].mean(axis=0))
        return (
            self.route.point_at(s0 + d_m),
            self.route.heading_at(s0 + d_m),
            self.route.heading_at(s0),
        )

    def box_frame(self, p_W_feet: np.ndarray) -> tuple[np.ndarray, float]:
        """(target centre xy, yaw) that frames the next step's search box from this stance."""
        target, yaw, _ = self._frame(np.asarray(p_W_feet, dtype=float), self.config.d_body_m)
        return target, yaw

    def nominal_foot(self, p_W_feet: np.ndarray, leg: Leg, *, trot: bool = False) -> np.ndarray:
        """The nominal spot (3,) of `leg` for the stance (foot centre on the terrain)."""
        feet = np.asarray(p_W_feet, dtype=float)
        cfg = self.config
        target, yaw, _ = self._frame(feet, cfg.trot_d_body_m if trot else cfg.d_body_m)
        xy = target + _rot2(yaw) @ self._home[int(leg)]
        return np.r_[xy, self.foot_centre_z(*xy)]

    def evaluate(
        self,
        p_W_feet: np.ndarray,
        leg: Leg,
        *,
        trot: bool = False,
        p_W_stance: np.ndarray | None = None,
        d_body_m: float | None = None,
        frame: tuple[np.ndarray, float] | None = None,
    ) -> Candidates:
        """Score every candidate of `leg`'s box. The nominal spot comes from `p_W_feet` (the
        target centre `d_body_m` ahead, default the config's), or from `frame` = (target centre
        xy, yaw) as `box_frame` gave it; the after-step stance is `p_W_stance` (default
        `p_W_feet`) with `leg` at the candidate."""
        cfg = self.config
        feet = np.asarray(p_W_feet, dtype=float)
        if d_body_m is None:
            d_body_m = cfg.trot_d_body_m if trot else cfg.d_body_m
        if frame is None:
            target, yaw, yaw0 = self._frame(feet, d_body_m)
        else:
            target, yaw = np.asarray(frame[0], dtype=float)[:2], float(frame[1])
            yaw0 = yaw
        R2 = _rot2(yaw)
        nominal_xy = target + R2 @ self._home[int(leg)]
        base = feet if p_W_stance is None else np.asarray(p_W_stance, dtype=float)
        box = self._trot_box if trot else self._walk_box
        p_W, p_nom, stances, reachable, collides = self._score(
            feet, base, leg, nominal_xy + box @ R2.T, nominal_xy, yaw0, yaw
        )
        ok = reachable & ~collides if cfg.forbid_collision else reachable
        if cfg.forbid_collision and cfg.relax_collision and not ok.any():
            ok = reachable  # nothing collision-free: the collision feature's cost decides
        ok = self._gentle(p_W, ok)
        support = stances[:, [k for k in range(4) if k != int(next_leg(leg))], :2]
        phi = footstep_features(self.features, leg, p_W, p_nom, yaw, support, collides)
        return Candidates(leg, p_W, p_nom, yaw, phi, phi @ self._w, ok)

    def _score(self, feet, base, leg, xy, nominal_xy, yaw0, yaw):
        """(spots (N, 3), nominal spot, after-step stances, reachable, collides) of the
        candidate xy (N, 2)."""
        xy = np.vstack([xy, nominal_xy])
        p_W = np.column_stack([xy, self.foot_centre_z(xy[:, 0], xy[:, 1])])
        p_W, p_nom = p_W[:-1], p_W[-1]
        stances = np.repeat(base[None], len(p_W), axis=0)
        stances[:, int(leg)] = p_W
        reachable, collides = self._check(feet, stances, yaw0, yaw, [int(leg)])
        return p_W, p_nom, stances, reachable, collides

    def _gentle(self, p_W: np.ndarray, ok: np.ndarray) -> np.ndarray:
        """`ok` without the spots whose ground is steeper than the limit (the gentlest if
        none is)."""
        cfg = self.config
        if cfg.max_slope_deg is None or not ok.any():
            return ok
        slope = self._slope[self.course.nearest_cell(p_W[:, 0], p_W[:, 1])]
        steep = np.arctan(slope)
        limit = max(math.radians(cfg.max_slope_deg), float(steep[ok].min()))
        return ok & (steep <= limit)

    def body_poses(self, stances: np.ndarray, yaw: float) -> tuple[np.ndarray, np.ndarray]:
        """The body poses (N, 3), (N, 3, 3) the planner assumes over stances (N, 4, 3): the
        nominal ones, raised where their trunk would pass too close over the terrain."""
        p, R = body_poses_over(stances, yaw, self.config.stance)
        cfg = self.config
        if cfg.max_trunk_lift_m > 0:
            gap = self.checker.trunk_gap_m(self.course, p, R)
            p[:, 2] += np.clip(cfg.trunk_clearance_m - gap, 0.0, cfg.max_trunk_lift_m)
        return p, R

    def body_height_after(self, stance_W, legs, targets, yaw: float) -> float | None:
        """The body's height over the stance after `legs` step to `targets`, as the search
        assumes it (raised over tall terrain under the trunk); None: no lift, the nominal."""
        if self.config.max_trunk_lift_m <= 0:
            return None
        after = np.array(stance_W, dtype=float)
        after[list(legs)] = targets
        return float(self.body_poses(after[None], yaw)[0][0, 2])

    def _check(
        self,
        feet_before: np.ndarray,
        stances: np.ndarray,
        yaw0: float,
        yaw: float,
        moving: list[int],
    ) -> tuple[np.ndarray, np.ndarray]:
        """(reachable (N,), collides (N,)) of after-step stances (N, 4, 3): every foot in its
        workspace, and whether the default pose there collides."""
        cfg, chk = self.config, self.checker
        p1, R1 = self.body_poses(stances, yaw)
        p_B = to_body(p1, R1, stances)
        ok = chk.in_workspace_B(p_B, cfg.workspace_tol_m).all(axis=1)
        if cfg.reach_from_start:
            p0, R0 = self.body_poses(feet_before[None], yaw0)
            p_B0 = (stances[:, moving] - p0[0]) @ R0[0]
            ok &= chk.in_workspace_B(p_B0, cfg.workspace_tol_m, legs=moving).all(axis=1)
        collides = chk.collides_B(self.course, p1, R1, p_B)
        if cfg.stance_travel_m > 0.0:
            ahead = cfg.stance_travel_m * np.array([math.cos(yaw), math.sin(yaw), 0.0])
            p2 = p1 + ahead
            collides |= chk.legs_collide_B(
                self.course, p2, R1, to_body(p2, R1, stances), legs=moving
            )
        return ok, collides


__all__ = ["CandidateScorer", "Candidates", "FootstepConfig", "box_offsets", "next_leg"]
