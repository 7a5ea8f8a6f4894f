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
from roughdog.experiments.courses import CourseSpec, load_course
from roughdog.learning.demos import (Demonstrations, FootstepAdvice, RouteAdvice,
                                     load_demonstrations, save_demonstrations)
from roughdog.learning.hal import (WALK_FOOTSTEPS, advised_course, expert_path, footstep_rows,
                                   learn_costs, route_counts)
from roughdog.planning.footstep_cost import CostWeights
from roughdog.planning.preview import PlannedStep, preview_crossing
from roughdog.planning.stance import home_offsets_B


class TeachSession:
    """One course, one demonstrations file. Thread-safe: the web server calls it per request."""

    def __init__(self, spec: CourseSpec, demos_path: str | Path,
                 weights: CostWeights = CostWeights()):
        self.spec, self.path = spec, Path(demos_path)
        self.course = load_course(spec)
        self.label = spec.label
        if not self.path.parent.is_dir():
            raise RoughdogError(f"-o {self.path}: directory {self.path.parent} does not exist")
        self.demos = (load_demonstrations(self.path) if self.path.exists()
                      else Demonstrations()).with_course(self.label, spec)
        self.weights = weights
        self.lock = threading.Lock()
        self.message = ""
        self._replan()

    # ----- planning -----
    def _replan(self) -> None:
        preview = preview_crossing(self.course, self.weights, config=WALK_FOOTSTEPS,
                                   features=advised_course(self.spec).features)
        self.route, self.steps, self._box_half = preview.route, preview.steps, preview.box_half_m

    # ----- what the page draws -----
    def state(self) -> dict[str, Any]:
        c = self.course
        mine = [a for a in self.demos.route_advice if a.course == self.label]
        return {
            "course": self.label,
            "map": {"origin": c.origin.tolist(), "resolution": c.resolution,
                    "nx": c.nx, "ny": c.ny},
            "start": c.start[:2].tolist(), "goal": c.goal.tolist(),
            "direction": c.direction.tolist(),
            "route": self.route.waypoints_xy.round(4).tolist(),
            "steps": [{"index": i, "leg": s.leg, "xy": s.target_W[:2].round(4).tolist(),
                       "box": self._box_corners(s).round(4).tolist()}
                      for i, s in enumerate(self.steps)],
            "advice": {"route": len(mine),
                       "footstep": sum(a.course == self.label for a in self.demos.footstep_advice)},
            "expert_routes": [a.path_xy_m.round(4).tolist() for a in mine],
            "corrections": [a.foothold_xy_m.round(4).tolist()
                            for a in self.demos.footstep_advice if a.course == self.label],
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
        p = np.asarray(path_xy, dtype=float)
        if p.ndim != 2 or p.shape[1] != 2 or len(p) < 2 or not np.isfinite(p).all():
            raise RoughdogError("a route needs at least two points (x, y)")
        advice = RouteAdvice(self.label, p)
        course = advised_course(self.spec)
        cut = expert_path(advice, course)  # raises unless it reaches the goal line
        try:
            route_counts(advice, course, cut)
        except RoughdogError:
            raise RoughdogError("the route leaves the positions the body can take") from None
        self._keep(self.demos.add(advice))
        return f"route advice saved ({len(p)} points)"

    def add_footstep(self, index: int, foothold_xy: Any) -> str:
        if not 0 <= int(index) < len(self.steps):
            raise RoughdogError(f"no planned footstep {index}")
        s = self.steps[int(index)]
        advice = FootstepAdvice(self.label, Leg(s.leg), s.stance_W.copy(), s.box_centre_xy.copy(),
                                float(s.box_yaw_rad), np.asarray(foothold_xy, dtype=float)[:2])
        footstep_rows(advice, advised_course(self.spec))  # inside the search box?
        self._keep(self.demos.add(advice))
        return f"footstep advice saved ({Leg(s.leg).name} of step {index})"

    def _keep(self, demos: Demonstrations) -> None:
        save_demonstrations(demos, self.path)
        self.demos = demos

    def retrain(self) -> str:
        result = learn_costs(self.demos)
        if not result.ok:
            raise RoughdogError(f"HAL was not solved (status {result.status})")
        self.weights = result.weights
        self._replan()
        return (f"retrained on {len(self.demos.footstep_advice)} footstep and "
                f"{len(self.demos.route_advice)} route advice ({result.rounds} rounds)")


__all__ = ["TeachSession"]
