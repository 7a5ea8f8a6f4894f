"""What the teaching page shows and changes: the current weights' route and footsteps over one
course, the advice given so far (saved after every change), and retraining."""

from __future__ import annotations

import io
import threading
from pathlib import Path
from typing import Any

import numpy as np

from roughdog import RoughdogError
from roughdog.conventions import Leg
from roughdog.learning.demos import (
    Demonstrations,
    FootstepAdvice,
    RouteAdvice,
    load_demonstrations,
    save_demonstrations,
)
from roughdog.learning.hal import (
    advised_course,
    expert_path,
    footstep_rows,
    learn_costs,
    route_counts,
)
from roughdog.planning.footstep_cost import CostWeights
from roughdog.planning.footsteps import FootstepConfig
from roughdog.planning.preview import PlannedStep, preview_crossing
from roughdog.planning.stance import home_offsets_B
from roughdog.terrain.courses import CourseSpec, load_course

MAX_ROUTE_POINTS = 1000  # a drawn route has tens; this bounds one request's work


def _is_integer(v: Any) -> bool:
    return isinstance(v, (int, np.integer)) and not isinstance(v, bool)


def _is_real(v: Any) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def _is_sequence(v: Any) -> bool:
    return isinstance(v, (list, tuple)) or (isinstance(v, np.ndarray) and v.ndim > 0)


def _kind(v: Any) -> str:
    return "null" if v is None else type(v).__name__


class TeachSession:
    """One course, one demonstrations file. Thread-safe: the web server calls it per request."""

    def __init__(
        self,
        spec: CourseSpec,
        demos_path: str | Path,
        weights: CostWeights = CostWeights(),
        *,
        footsteps: FootstepConfig,
    ):
        """`footsteps`: the footstep configuration of the walk being taught, whose steps the
        page previews and against whose candidates advice is weighed."""
        self.spec, self.path = spec, Path(demos_path)
        self.footsteps = footsteps
        self.course = load_course(spec)
        self.label = spec.label
        if not self.path.parent.is_dir():
            raise RoughdogError(f"-o {self.path}: directory {self.path.parent} does not exist")
        self.demos = (
            load_demonstrations(self.path) if self.path.exists() else Demonstrations()
        ).with_course(self.label, spec)
        self.weights = weights
        self.lock = threading.Lock()
        self.message = ""
        self._replan()

    # ----- planning -----
    def _replan(self) -> None:
        preview = preview_crossing(
            self.course,
            self.weights,
            config=self.footsteps,
            features=advised_course(self.spec, self.footsteps).features,
        )
        self.route, self.steps, self._box_half = preview.route, preview.steps, preview.box_half_m

    # ----- what the page draws -----
    def state(self) -> dict[str, Any]:
        c = self.course
        mine = [a for a in self.demos.route_advice if a.course == self.label]
        return {
            "course": self.label,
            "map": {
                "origin": c.origin.tolist(),
                "resolution": c.resolution,
                "nx": c.nx,
                "ny": c.ny,
            },
            "start": c.start[:2].tolist(),
            "goal": c.goal.tolist(),
            "direction": c.direction.tolist(),
            "route": self.route.waypoints_xy.round(4).tolist(),
            "steps": [
                {
                    "index": i,
                    "leg": s.leg,
                    "xy": s.target_W[:2].round(4).tolist(),
                    "box": self._box_corners(s).round(4).tolist(),
                }
                for i, s in enumerate(self.steps)
            ],
            "advice": {
                "route": len(mine),
                "footstep": sum(a.course == self.label for a in self.demos.footstep_advice),
            },
            "expert_routes": [a.path_xy_m.round(4).tolist() for a in mine],
            "corrections": [
                a.foothold_xy_m.round(4).tolist()
                for a in self.demos.footstep_advice
                if a.course == self.label
            ],
            "message": self.message,
        }

    def _box_corners(self, s: PlannedStep) -> np.ndarray:
        c, sn = np.cos(s.box_yaw_rad), np.sin(s.box_yaw_rad)
        R = np.array([[c, -sn], [sn, c]])
        nominal = s.box_centre_xy + R @ home_offsets_B()[s.leg, :2]
        hf, hl = self._box_half
        corners = np.array([[-hf, -hl], [hf, -hl], [hf, hl], [-hf, hl]])
        return nominal + corners @ R.T

    def map_png(self) -> bytes:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        buf = io.BytesIO()
        plt.imsave(buf, self.course.heights, cmap="terrain", origin="lower", format="png")
        return buf.getvalue()

    # ----- advice -----
    def add_route(self, path_xy: Any) -> str:
        p = self._points_m(path_xy, "a route")
        if len(p) < 2:
            raise RoughdogError("a route needs at least two points (x, y)")
        if len(p) > MAX_ROUTE_POINTS:
            raise RoughdogError(f"a route has at most {MAX_ROUTE_POINTS} points, got {len(p)}")
        advice = RouteAdvice(self.label, p)
        course = advised_course(self.spec, self.footsteps)
        cut = expert_path(advice, course)  # raises unless it reaches the goal line
        try:
            route_counts(advice, course, cut)
        except RoughdogError:
            raise RoughdogError("the route leaves the positions the body can take") from None
        self._keep(self.demos.add(advice))
        return f"route advice saved ({len(p)} points)"

    def add_footstep(self, index: Any, foothold_xy: Any) -> str:
        if not _is_integer(index):
            raise RoughdogError(f"index: expected an integer, got {_kind(index)}")
        if not 0 <= index < len(self.steps):
            raise RoughdogError(f"no planned footstep {index}")
        xy = self._points_m([foothold_xy], "a foothold")[0]
        s = self.steps[int(index)]
        advice = FootstepAdvice(
            self.label,
            Leg(s.leg),
            s.stance_W.copy(),
            s.box_centre_xy.copy(),
            float(s.box_yaw_rad),
            xy,
        )
        footstep_rows(advice, advised_course(self.spec, self.footsteps))  # inside the search box?
        self._keep(self.demos.add(advice))
        return f"footstep advice saved ({Leg(s.leg).name} of step {index})"

    def _points_m(self, value: Any, what: str) -> np.ndarray:
        """(N, 2) world points from request data, refused unless finite numbers on the map:
        the demonstrations file must stay valid JSON about this course."""
        if not _is_sequence(value) or not all(
            _is_sequence(row) and len(row) == 2 and all(map(_is_real, row)) for row in value
        ):
            raise RoughdogError(f"{what} needs [x, y] pairs of numbers (m), got {_kind(value)}")
        try:
            p = np.array([[float(v) for v in row] for row in value], dtype=float).reshape(-1, 2)
        except OverflowError:
            p = np.full((1, 2), np.inf)
        if not np.isfinite(p).all():
            raise RoughdogError(f"{what} needs finite coordinates")
        if not self.course.contains(p[:, 0], p[:, 1]).all():
            x0, x1, y0, y1 = self.course.extent_m
            raise RoughdogError(
                f"{what} leaves the map (x {x0:.3f} to {x1:.3f} m, y {y0:.3f} to {y1:.3f} m)"
            )
        return p

    def _keep(self, demos: Demonstrations) -> None:
        save_demonstrations(demos, self.path)
        self.demos = demos

    def retrain(self) -> str:
        result = learn_costs(self.demos, footsteps=self.footsteps)
        if not result.ok:
            raise RoughdogError(f"HAL was not solved (status {result.status})")
        self.weights = result.weights
        self._replan()
        return (
            f"retrained on {len(self.demos.footstep_advice)} footstep and "
            f"{len(self.demos.route_advice)} route advice ({result.rounds} rounds)"
        )


__all__ = ["TeachSession"]
