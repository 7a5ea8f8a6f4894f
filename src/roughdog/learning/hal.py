"""Hierarchical apprenticeship learning of the footstep cost weights (paper sec. 6, eq. 37-41).

One weight vector w prices both levels: a footstep by w . phi (`footstep_cost`), a body route
by w . mu(path), the integral of the route features along it (`route_costs`). The expert's
advice becomes margin constraints of one convex QP,

    min 1/2 |v|^2 + lambda_f sum xi + lambda_r sum eta,     w = v / scale,   xi, eta >= 0
    footstep advice i: w . phi(s'_i) <= w . phi(s'') - 1 + xi_i  for every other reachable
                       candidate s'' of that step's search box,
    route advice j:    w . mu(expert path_j) <= w . mu(path) - 1 + eta_j  for every path,

solved offline with cvxpy. The paths are exponentially many, so they come by constraint
generation: solve, plan the route with the current w (the route planner is the high-level
solver), add the planner's path where it beats the expert's without the margin, repeat. The
cells of every advised course also keep a positive route cost (w . mu >= `min_cell_cost`),
so that the route planner's shortest paths stay exactly linear in w.

The features differ in scale by orders of magnitude (slopes of 0.1, areas of 0.01 m^2), so w
is regularised in units of each feature's spread over the advice (`scale`); otherwise |w|^2
would all but forbid weights on the small features.
"""

from __future__ import annotations

import dataclasses
import functools

import cvxpy as cp
import numpy as np

from roughdog import RoughdogError
from roughdog.learning.demos import Demonstrations, FootstepAdvice, RouteAdvice
from roughdog.planning.footstep_cost import N_FOOTSTEP_FEATURES, CostWeights
from roughdog.planning.footsteps import FootstepConfig, FootstepPlanner
from roughdog.planning.route import Route
from roughdog.planning.route_costs import RouteFeatures, route_features
from roughdog.planning.route_planner import RoutePlanner
from roughdog.terrain import HeightMap
from roughdog.terrain.courses import CourseSpec, load_course


@dataclasses.dataclass(frozen=True)
class HalConfig:
    lambda_footstep: float = 10.0  # price of one unit of footstep slack
    lambda_route: float = 100.0  # price of one unit of route slack: one route advice stands
    # against many footstep advice, and a path that differs little must still lose
    margin: float = 1.0
    # Loss-scaled margins: an alternative within `footstep_margin_m` of the expert's foothold,
    # or a path within `route_margin_m` of the expert's path (Hausdorff), need only beat it by
    # that fraction of the margin. The paper asks the full margin of every alternative, which
    # a neighbour 5 mm away can only meet through slack.
    footstep_margin_m: float = 0.02
    route_margin_m: float = 0.05
    min_cell_cost: float = 0.05  # per m, on every `cell_stride`-th cell of advised courses
    cell_stride: int = 4
    max_rounds: int = 100  # of constraint generation (the shipped route advice alone takes 32)
    same_path_m: float = 0.01  # a planned path this close to the expert's reproduces it
    tol: float = 1e-6


@dataclasses.dataclass(frozen=True, eq=False)
class HalResult:
    status: str  # cvxpy's status of the last solve ("optimal", "infeasible", ...)
    weights: CostWeights
    converged: bool  # the route planner's paths violate no route constraint any more
    rounds: int
    footstep_constraints: tuple[int, ...]  # per footstep advice: candidates it is held against
    route_constraints: tuple[int, ...]  # per route advice: planner paths it is held against
    footstep_slack: np.ndarray
    route_slack: np.ndarray
    objective: float

    @property
    def ok(self) -> bool:
        return self.status in ("optimal", "optimal_inaccurate")


# ----------------------------------------------------------------------------- per course
class AdvisedCourse:
    """A course's planners and route features, computed once. `footsteps` is the footstep
    planner's configuration of the walk being taught: advice is weighed against exactly the
    candidates that walk would have."""

    def __init__(self, course: HeightMap, footsteps: FootstepConfig):
        self.course = course
        self.footsteps = FootstepPlanner(course, Route.straight(course), config=footsteps)
        self.features: RouteFeatures = route_features(course)


@functools.lru_cache(maxsize=8)
def advised_course(spec: CourseSpec, footsteps: FootstepConfig) -> AdvisedCourse:
    """The planners and route features of the course a spec names (cached)."""
    return AdvisedCourse(load_course(spec), footsteps)


def footstep_rows(
    advice: FootstepAdvice, course: AdvisedCourse
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(phi of the expert's foothold (25,), phi of every other reachable candidate (M, 25),
    their distances from the expert's (M,) m). The foothold is snapped to the nearest
    candidate of that step's search box; advice outside the box, or with no other reachable
    candidate (M = 0), is refused rather than left to add no constraint."""
    cand = course.footsteps.evaluate(
        advice.stance_W_m, advice.leg, frame=(advice.box_centre_xy_m, advice.box_yaw_rad)
    )
    d = np.linalg.norm(cand.p_W[:, :2] - advice.foothold_xy_m, axis=1)
    k = int(np.argmin(d))
    if d[k] > course.footsteps.config.spacing_m:
        x, y = advice.foothold_xy_m
        raise RoughdogError(
            f"footstep advice for {advice.leg.name} at ({x:.3f}, {y:.3f}) m lies "
            f"outside that step's search box on course {advice.course!r}"
        )
    others = cand.feasible.copy()
    others[k] = False
    if not others.any():  # nothing to prefer it to: the advice would teach nothing
        x, y = advice.foothold_xy_m
        raise RoughdogError(
            f"footstep advice for {advice.leg.name} at ({x:.3f}, {y:.3f}) m: no "
            f"other foothold of that step's search box is reachable from its "
            f"stance on course {advice.course!r}"
        )
    return cand.phi[k], cand.phi[others], d[others]


def expert_path(advice: RouteAdvice, course: AdvisedCourse) -> np.ndarray:
    """The advised body path, cut where it first crosses the goal line."""
    p = advice.path_xy_m
    past = np.asarray(course.course.crossed_goal(p))
    if not past.any():
        raise RoughdogError(
            f"route advice on course {advice.course!r} does not reach the goal line"
        )
    k = int(np.argmax(past))
    if k == 0:
        raise RoughdogError(f"route advice on course {advice.course!r} starts past the goal line")
    g, n = course.course.goal, course.course.direction
    a, b = p[k - 1], p[k]
    t = float((g - a) @ n / ((b - a) @ n))
    return np.vstack([p[:k], a + t * (b - a)])


def route_counts(advice: RouteAdvice, course: AdvisedCourse, path: np.ndarray) -> np.ndarray:
    """Feature counts of the advised path (`expert_path` of the advice)."""
    try:
        return course.features.path_counts(path)
    except RoughdogError as exc:
        raise RoughdogError(f"route advice on course {advice.course!r}: {exc}") from None


def check_advice(demos: Demonstrations, courses: dict[str, AdvisedCourse]) -> None:
    """Refuse, by name, advice whose stance feet, foothold or route points are off its course's
    map: there the planners have no candidates or features, and the advice would be dropped
    or mispriced without a word."""

    def on_map(where: str, name: str, xy: np.ndarray, index: bool = True) -> None:
        course = courses[name].course
        off = ~course.contains(xy[:, 0], xy[:, 1])
        if off.any():
            k = int(np.argmax(off))
            x0, x1, y0, y1 = course.extent_m
            raise RoughdogError(
                f"{demos.source}: {where}{f'[{k}]' if index else ''}: ({xy[k, 0]:.4g}, "
                f"{xy[k, 1]:.4g}) m is off the map of course {name!r} (x {x0:.3f} to {x1:.3f} m,"
                f" y {y0:.3f} to {y1:.3f} m)"
            )

    for i, a in enumerate(demos.footstep_advice):
        on_map(f"footstep_advice[{i}].stance_W_m", a.course, a.stance_W_m[:, :2])
        on_map(f"footstep_advice[{i}].foothold_xy_m", a.course, a.foothold_xy_m[None], False)
    for j, a in enumerate(demos.route_advice):
        on_map(f"route_advice[{j}].path_xy_m", a.course, a.path_xy_m)


def _named(demos: Demonstrations, where: str, fn, *args):
    """fn(*args), its refusal prefixed with the file and the place it was given."""
    try:
        return fn(*args)
    except RoughdogError as exc:
        raise RoughdogError(f"{demos.source}: {where}: {exc}") from None


def _hausdorff_m(a: np.ndarray, b: np.ndarray) -> float:
    d = np.linalg.norm(a[:, None] - b[None], axis=2)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


# ----------------------------------------------------------------------------- the QP
def learn_costs(
    demos: Demonstrations, *, footsteps: FootstepConfig, config: HalConfig = HalConfig()
) -> HalResult:
    """Weights from the demonstrations' footstep and route advice (either may be empty),
    weighed against the candidates of the walk whose footstep configuration is `footsteps`.
    Every advice is checked before solving and refused by its place in the file if it could
    not contribute its constraints (off the map, outside its search box, nothing to beat)."""
    if not demos.footstep_advice and not demos.route_advice:
        raise RoughdogError(f"{demos.source}: no advice to learn from")
    used = {a.course for a in demos.footstep_advice} | {a.course for a in demos.route_advice}
    courses = {
        name: _named(demos, f"courses.{name}", advised_course, spec, footsteps)
        for name, spec in demos.courses.items()
        if name in used
    }
    check_advice(demos, courses)
    steps = [
        _named(demos, f"footstep_advice[{i}]", footstep_rows, a, courses[a.course])
        for i, a in enumerate(demos.footstep_advice)
    ]
    expert_paths = [
        _named(demos, f"route_advice[{j}]", expert_path, a, courses[a.course])
        for j, a in enumerate(demos.route_advice)
    ]
    expert_mu = [
        _named(demos, f"route_advice[{j}]", route_counts, a, courses[a.course], path)
        for j, (a, path) in enumerate(zip(demos.route_advice, expert_paths))
    ]
    s = config.cell_stride
    cells = np.vstack(
        [c.features.mu[::s, ::s][c.features.valid[::s, ::s]] for c in courses.values()]
    )
    scale = _feature_scale(steps, expert_mu, cells)

    diffs = [(e[None] - o) / scale for e, o, _ in steps]  # w.(phi' - phi'') <= -margin + xi
    margins = [
        config.margin * np.minimum(1.0, dist / config.footstep_margin_m) for _, _, dist in steps
    ]
    generated: list[list[tuple[np.ndarray, float]]] = [[] for _ in demos.route_advice]
    v = cp.Variable(N_FOOTSTEP_FEATURES)
    xi = cp.Variable(len(steps), nonneg=True) if steps else None
    eta = cp.Variable(len(expert_mu), nonneg=True) if expert_mu else None
    status, converged, rounds, w = "unsolved", False, 0, np.zeros(N_FOOTSTEP_FEATURES)
    for rounds in range(1, config.max_rounds + 1):  # noqa: B007 (the count is reported)
        cons = [(cells / scale) @ v >= config.min_cell_cost]
        for i, d in enumerate(diffs):  # never empty: footstep_rows refuses such advice
            cons.append(d @ v <= -margins[i] + xi[i])
        for j, paths in enumerate(generated):
            for mu, m in paths:
                cons.append(((expert_mu[j] - mu) / scale) @ v <= -m + eta[j])
        obj = 0.5 * cp.sum_squares(v)
        if xi is not None:
            obj = obj + config.lambda_footstep * cp.sum(xi)
        if eta is not None:
            obj = obj + config.lambda_route * cp.sum(eta)
        problem = cp.Problem(cp.Minimize(obj), cons)
        problem.solve(solver=cp.CLARABEL)
        status = problem.status
        if v.value is None:
            break
        w = v.value / scale
        weights = CostWeights.from_vector(w)
        added = 0
        for j, advice in enumerate(demos.route_advice):
            slack = float(eta.value[j]) if eta.value is not None else 0.0
            found = _beating_path(
                courses[advice.course], weights, expert_paths[j], expert_mu[j], slack, config
            )
            if found is not None and not any(np.allclose(found[0], m) for m, _ in generated[j]):
                generated[j].append(found)
                added += 1
        if added == 0:
            converged = True
            break
    return HalResult(
        status=status,
        weights=CostWeights.from_vector(w),
        converged=converged,
        rounds=rounds,
        footstep_constraints=tuple(len(d) for d in diffs),
        route_constraints=tuple(len(g) for g in generated),
        footstep_slack=np.asarray(xi.value if xi is not None and xi.value is not None else []),
        route_slack=np.asarray(eta.value if eta is not None and eta.value is not None else []),
        objective=float(problem.value) if problem.value is not None else float("nan"),
    )


def _beating_path(
    course: AdvisedCourse,
    weights: CostWeights,
    expert: np.ndarray,
    expert_mu: np.ndarray,
    slack: float,
    config: HalConfig,
) -> tuple[np.ndarray, float] | None:
    """(feature counts, margin) of the route planner's path under `weights` from the expert's
    start, if it violates its margin constraint beyond the current slack; else None."""
    path = RoutePlanner(course.course, weights, features=course.features).cells_from(expert[0])
    dev = _hausdorff_m(path, expert)
    if dev <= config.same_path_m:
        return None  # the planner reproduces the expert's path
    mu = course.features.path_counts(path)
    margin = config.margin * min(1.0, dev / config.route_margin_m)
    if weights.to_vector() @ (expert_mu - mu) > -margin + slack + config.tol:
        return mu, margin
    return None


def _feature_scale(steps, expert_mu, cells) -> np.ndarray:
    """Each feature's spread over the candidates, the route counts and the cells (1 where a
    feature does not vary, e.g. the constant)."""
    rows = [cells]
    rows += [np.vstack([e[None], o]) for e, o, _ in steps]
    if expert_mu:
        rows.append(np.array(expert_mu) / max(1e-9, float(np.mean([m[-1] for m in expert_mu]))))
    spread = np.vstack(rows).std(axis=0)
    return np.where(spread > 1e-12, spread, 1.0)


__all__ = [
    "AdvisedCourse",
    "HalConfig",
    "HalResult",
    "advised_course",
    "check_advice",
    "expert_path",
    "footstep_rows",
    "learn_costs",
    "route_counts",
]
