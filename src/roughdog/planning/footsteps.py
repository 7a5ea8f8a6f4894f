"""Walking footstep planner (paper sec. 3.3.1).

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
  The cost is w . phi (`footstep_cost`).
A branching search of depth `horizon` follows the walk cycle (BR, FR, BL, FL), expanding at
each node the `branching` cheapest feasible candidates at least `min_separation_m` apart
(greedy); the first step of the cheapest branch is taken (branches that reach the full depth
beat those that dead-end earlier).

The search box is not given in the paper: +-4 cm fore-aft, +-3 cm lateral at 5 mm (the height
map's resolution) by default, 17 x 13 = 221 candidates.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import time

import numpy as np

from roughdog.conventions import TROT_PAIRS, WALK_CYCLE, Leg
from roughdog.planning.feasibility import CollisionSpec, stance_checker, to_body
from roughdog.planning.footstep_cost import N_FOOTSTEP_FEATURES, CostWeights, footstep_features
from roughdog.planning.route import Route
from roughdog.planning.stance import StanceConfig, body_poses_over, home_offsets_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.terrain.features import feature_maps, foothold_slope
from roughdog.terrain.heightmap import HeightMap


class FootstepStatus(enum.Enum):
    OK = "ok"
    NO_FEASIBLE = "no_feasible"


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


@dataclasses.dataclass(frozen=True, eq=False)
class FootstepResult:
    """The planned step. On NO_FEASIBLE, p_W_target is the foot's current place, cost inf."""

    status: FootstepStatus
    leg: Leg
    p_W_target: np.ndarray  # (3,) foot centre
    cost: float  # total cost of the chosen branch
    n_evaluated: int  # candidates scored over the whole search
    plan_time_s: float
    p_W_nominal: np.ndarray  # (3,) the nominal spot of this step
    phi: np.ndarray  # (25,) features of the chosen foothold (nan on NO_FEASIBLE)
    branch_legs: tuple[Leg, ...] = ()  # the chosen branch, first step first (for plots)
    branch_p_W: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((0, 3)))

    @property
    def ok(self) -> bool:
        return self.status is FootstepStatus.OK


@dataclasses.dataclass(frozen=True, eq=False)
class TrotPairResult:
    """A planned trot pair; on NO_FEASIBLE the targets are the feet's current places."""

    status: FootstepStatus
    legs: tuple[Leg, Leg]
    p_W_targets: np.ndarray  # (2, 3) foot centres, in the order of `legs`
    cost: float
    n_evaluated: int
    plan_time_s: float

    @property
    def ok(self) -> bool:
        return self.status is FootstepStatus.OK


def next_leg(leg: Leg) -> Leg:
    """The leg after `leg` in the walk cycle BR, FR, BL, FL."""
    return WALK_CYCLE[(WALK_CYCLE.index(leg) + 1) % 4]


def _rot2(yaw_rad: float) -> np.ndarray:
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return np.array([[c, -s], [s, c]])


def separated_best(p_xy: np.ndarray, k: int, min_sep_m: float) -> list[int]:
    """Greedy: indices of up to k rows of p_xy (sorted best first) at least min_sep_m apart."""
    allowed = np.ones(len(p_xy), dtype=bool)
    out: list[int] = []
    while len(out) < k and allowed.any():
        i = int(np.argmax(allowed))
        out.append(i)
        allowed &= np.linalg.norm(p_xy - p_xy[i], axis=1) >= min_sep_m
    return out


class FootstepPlanner:
    """Plans walking footsteps over one course (feature maps computed once, here)."""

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
        xy = nominal_xy + (self._trot_box if trot else self._walk_box) @ R2.T
        xy = np.vstack([xy, nominal_xy])
        p_W = np.column_stack([xy, self.foot_centre_z(xy[:, 0], xy[:, 1])])
        p_W, p_nom = p_W[:-1], p_W[-1]
        base = feet if p_W_stance is None else np.asarray(p_W_stance, dtype=float)
        stances = np.repeat(base[None], len(p_W), axis=0)
        stances[:, int(leg)] = p_W
        ok, collides = self._check(feet, stances, yaw0, yaw, [int(leg)])
        if cfg.forbid_collision and cfg.relax_collision and not ok.any():
            ok = self._reachable  # nothing collision-free: the collision feature's cost decides
        ok = self._gentle(p_W, ok)
        support = stances[:, [k for k in range(4) if k != int(next_leg(leg))], :2]
        phi = footstep_features(self.features, leg, p_W, p_nom, yaw, support, collides)
        return Candidates(leg, p_W, p_nom, yaw, phi, phi @ self._w, ok)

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
        """The body poses (N, 3), (N, 3, 3) the planner assumes over stances (N, 4, 3)."""
        return body_poses_over(stances, yaw, self.config.stance)

    def _check(
        self,
        feet_before: np.ndarray,
        stances: np.ndarray,
        yaw0: float,
        yaw: float,
        moving: list[int],
    ) -> tuple[np.ndarray, np.ndarray]:
        """(feasible (N,), collides (N,)) of after-step stances (N, 4, 3)."""
        cfg, chk = self.config, self.checker
        p1, R1 = self.body_poses(stances, yaw)
        p_B = to_body(p1, R1, stances)
        ok = chk.in_workspace_B(p_B, cfg.workspace_tol_m).all(axis=1)
        if cfg.reach_from_start:
            p0, R0 = self.body_poses(feet_before[None], yaw0)
            p_B0 = (stances[:, moving] - p0[0]) @ R0[0]
            ok &= chk.in_workspace_B(p_B0, cfg.workspace_tol_m, legs=moving).all(axis=1)
        collides = chk.collides_B(self.course, p1, R1, p_B)
        self._reachable = ok.copy()
        if cfg.forbid_collision:
            ok &= ~collides
        return ok, collides

    # ------------------------------------------------------------------ search
    def _search(self, feet: np.ndarray, leg: Leg, depth: int, d_body_m: float | None):
        """(steps reached, total cost, [(leg, p_W, phi, p_nom)], candidates scored)."""
        cand = self.evaluate(feet, leg, d_body_m=d_body_m)
        n_eval = len(cand.p_W)
        idx = np.flatnonzero(cand.feasible)
        if idx.size == 0:
            return 0, 0.0, [], n_eval
        idx = idx[np.argsort(cand.cost[idx], kind="stable")]
        picks = (
            [0]
            if depth == 1
            else separated_best(
                cand.p_W[idx, :2], self.config.branching, self.config.min_separation_m
            )
        )
        best = None
        for i in idx[picks]:
            step = [(leg, cand.p_W[i], cand.phi[i], cand.p_W_nominal)]
            reached, total, rest = 1, float(cand.cost[i]), []
            if depth > 1:
                child = feet.copy()
                child[int(leg)] = cand.p_W[i]
                r, c, rest, ne = self._search(child, next_leg(leg), depth - 1, d_body_m)
                reached, total, n_eval = reached + r, total + c, n_eval + ne
            if best is None or (-reached, total) < (-best[0], best[1]):
                best = (reached, total, step + rest)
        return best[0], best[1], best[2], n_eval

    def plan(
        self,
        p_W_feet: np.ndarray,
        leg: Leg,
        *,
        horizon: int | None = None,
        d_body_m: float | None = None,
    ) -> FootstepResult:
        """Plan `leg`'s next foothold with a branching search of depth `horizon`; `d_body_m`
        overrides how far ahead the target centre lies (a shorter step as a fallback)."""
        t0 = time.perf_counter()
        feet = np.array(p_W_feet, dtype=float).reshape(4, 3)
        leg = Leg(leg)
        reached, total, branch, n_eval = self._search(
            feet, leg, horizon or self.config.horizon, d_body_m
        )
        dt = time.perf_counter() - t0
        if not branch:
            nominal = self.nominal_foot(feet, leg)
            return FootstepResult(
                FootstepStatus.NO_FEASIBLE,
                leg,
                feet[int(leg)].copy(),
                math.inf,
                n_eval,
                dt,
                nominal,
                np.full(N_FOOTSTEP_FEATURES, np.nan),
            )
        _, p, phi, nominal = branch[0]
        return FootstepResult(
            FootstepStatus.OK,
            leg,
            p.copy(),
            total,
            n_eval,
            dt,
            nominal,
            phi,
            tuple(b[0] for b in branch),
            np.array([b[1] for b in branch]),
        )

    def plan_or_shorter(
        self,
        p_W_feet: np.ndarray,
        leg: Leg,
        *,
        horizon: int | None = None,
        shorter: tuple[float, ...] = (0.5, 0.0),
    ) -> FootstepResult:
        """`plan`, and if it finds nothing, one step deep with the target centre only these
        fractions of `d_body_m` ahead (a shorter step, then a step back under the body)."""
        res = self.plan(p_W_feet, leg, horizon=horizon)
        for factor in shorter:
            if res.ok:
                break
            res = self.plan(p_W_feet, leg, horizon=1, d_body_m=factor * self.config.d_body_m)
        return res

    def plan_pair(
        self,
        p_W_feet: np.ndarray,
        legs: tuple[Leg, Leg] = (Leg.BR, Leg.FR),
        *,
        horizon: int | None = None,
    ) -> tuple[FootstepResult, FootstepResult]:
        """Two consecutive steps (the walking controller plans a back/front pair at a time);
        the second is planned from the stance after the first (unchanged if it failed)."""
        feet = np.array(p_W_feet, dtype=float).reshape(4, 3)
        first = self.plan(feet, legs[0], horizon=horizon)
        if first.ok:
            feet[int(first.leg)] = first.p_W_target
        return first, self.plan(feet, legs[1], horizon=horizon)

    def plan_trot_pair(
        self, p_W_feet: np.ndarray, pair: tuple[Leg, Leg] = TROT_PAIRS[0]
    ) -> TrotPairResult:
        """Greedy one-step plan for a diagonal pair moving together (paper sec. 3.4): each foot's
        box (smaller, `trot_d_body_m` ahead) is scored with the other foot at its nominal spot,
        then the `trot_top_k` best of each are checked jointly and the cheapest pair is taken."""
        t0 = time.perf_counter()
        cfg = self.config
        feet = np.array(p_W_feet, dtype=float).reshape(4, 3)
        a, b = Leg(pair[0]), Leg(pair[1])
        _, yaw, yaw0 = self._frame(feet, cfg.trot_d_body_m)
        stance_nom = feet.copy()
        for leg in (a, b):
            stance_nom[int(leg)] = self.nominal_foot(feet, leg, trot=True)
        tops, n_eval = [], 0
        for leg in (a, b):
            cand = self.evaluate(feet, leg, trot=True, p_W_stance=stance_nom)
            n_eval += len(cand.p_W)
            idx = np.flatnonzero(cand.feasible)
            tops.append((cand, idx[np.argsort(cand.cost[idx], kind="stable")][: cfg.trot_top_k]))
        (ca, ia), (cb, ib) = tops
        if ia.size and ib.size:
            ii, jj = (m.ravel() for m in np.meshgrid(ia, ib, indexing="ij"))
            stances = np.repeat(feet[None], len(ii), axis=0)
            stances[:, int(a)], stances[:, int(b)] = ca.p_W[ii], cb.p_W[jj]
            ok, _ = self._check(feet, stances, yaw0, yaw, [int(a), int(b)])
            total = np.where(ok, ca.cost[ii] + cb.cost[jj], np.inf)
            k = int(np.argmin(total))
            if np.isfinite(total[k]):
                return TrotPairResult(
                    FootstepStatus.OK,
                    (a, b),
                    stances[k, [int(a), int(b)]],
                    float(total[k]),
                    n_eval,
                    time.perf_counter() - t0,
                )
        return TrotPairResult(
            FootstepStatus.NO_FEASIBLE,
            (a, b),
            feet[[int(a), int(b)]],
            math.inf,
            n_eval,
            time.perf_counter() - t0,
        )


__all__ = [
    "Candidates",
    "FootstepConfig",
    "FootstepPlanner",
    "FootstepResult",
    "FootstepStatus",
    "TrotPairResult",
    "box_offsets",
    "next_leg",
    "separated_best",
]
