"""What the walk's and the trot's planners share: following the value-function route."""

from __future__ import annotations

import numpy as np


class FollowsRoute:
    """A gait planner with a `route`, an optional `route_planner` (a value function), the
    `footsteps` planner that reads the route, and a count of `route_replans`."""

    def _follow_route(self, stance_W: np.ndarray) -> bool:
        """Descend the value function anew when the feet's centre has drifted off the route;
        whether it did."""
        new = (
            None
            if self.route_planner is None
            else self.route_planner.replanned(self.route, stance_W)
        )
        if new is None:
            return False
        self.route = self.footsteps.route = new
        self.route_replans += 1
        return True


__all__ = ["FollowsRoute"]
