"""Walking footstep planner (paper sec. 3.3.1): the search over candidate footholds.

The candidates of one step, their feasibility and their cost are in `footstep_candidates`.
A branching search of depth `horizon` follows the walk cycle (BR, FR, BL, FL), expanding at
each node the `branching` cheapest feasible candidates at least `min_separation_m` apart
(greedy); the first step of the cheapest branch is taken (branches that reach the full depth
beat those that dead-end earlier). A trot's diagonal pair is planned greedily, one step deep,
both feet together (paper sec. 3.4, `plan_trot_pair`).
"""

from __future__ import annotations

import dataclasses
import enum
import math
import time

import numpy as np

from roughdog.conventions import TROT_PAIRS, Leg
from roughdog.planning.footstep_candidates import (
    Candidates,
    CandidateScorer,
    FootstepConfig,
    box_offsets,
    next_leg,
)
from roughdog.planning.footstep_cost import N_FOOTSTEP_FEATURES


class FootstepStatus(enum.Enum):
    OK = "ok"
    NO_FEASIBLE = "no_feasible"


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


def separated_best(p_xy: np.ndarray, k: int, min_sep_m: float) -> list[int]:
    """Greedy: indices of up to k rows of p_xy (sorted best first) at least min_sep_m apart."""
    allowed = np.ones(len(p_xy), dtype=bool)
    out: list[int] = []
    while len(out) < k and allowed.any():
        i = int(np.argmax(allowed))
        out.append(i)
        allowed &= np.linalg.norm(p_xy - p_xy[i], axis=1) >= min_sep_m
    return out


class FootstepPlanner(CandidateScorer):
    """Plans walking footsteps over one course (feature maps computed once, here)."""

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
            ok, collides = self._check(feet, stances, yaw0, yaw, [int(a), int(b)])
            if cfg.forbid_collision:
                ok &= ~collides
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
