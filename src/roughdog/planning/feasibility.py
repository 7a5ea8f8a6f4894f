"""Batched stance checks for the footstep planner: body poses, workspaces, default-pose collision.

Everything works on N candidate stances at once, (N, 4, 3) foot centres in W, so a search box
of a few hundred footholds is scored with a handful of array operations.

Default-pose collision (a cheap, slightly conservative point test): in the nominal body pose
over the stance (`stance.body_pose_over`), the terrain must stay `margin_m` below
  * a grid of points on the bottom face of the trunk box (the highest terrain within
    `body_radius_m` of each), and
  * each knee and each shin midpoint (knee-foot), less the shin capsule radius,
where the knees come from the analytic IK of the stance (home-pose knee branch).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from roughdog.robot.kinematics import leg_constants
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.workspace import leg_workspaces
from roughdog.terrain.cache import per_map
from roughdog.terrain.features import disc_footprint
from roughdog.terrain.heightmap import HeightMap


def to_body(p_WB: np.ndarray, R_WB: np.ndarray, p_W: np.ndarray) -> np.ndarray:
    """Points (N, k, 3) in W -> B for N poses."""
    return (p_W - p_WB[:, None, :]) @ R_WB


def to_world(p_WB: np.ndarray, R_WB: np.ndarray, p_B: np.ndarray) -> np.ndarray:
    """Points (N, k, 3) (or (k, 3), the same for every pose) in B -> W for N poses."""
    return p_B @ R_WB.transpose(0, 2, 1) + p_WB[:, None, :]


def knees_B(p_B_feet: np.ndarray, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Knee positions (N, 4, 3) in B for foot centres (N, 4, 3) (home knee branch; clamped
    where out of reach)."""
    c = leg_constants(params)
    r = p_B_feet - c.p_B_hip
    rx, ry, rz = r[..., 0], r[..., 1], r[..., 2]
    dy = c.dy
    wz = -np.sqrt(np.maximum(ry * ry + rz * rz - c.dy2, 1e-12))
    q0 = np.arctan2(dy * rz - wz * ry, dy * ry + wz * rz)
    dist = np.maximum(np.hypot(rx, wz), 1e-9)
    ux, uz = rx / dist, wz / dist
    a = (c.l1**2 - c.l2**2 + dist * dist) / (2.0 * dist)
    h = np.sqrt(np.maximum(c.l1**2 - a * a, 0.0))
    side = -np.array([1.0, 1.0, -1.0, -1.0])  # knees point toward the body centre
    kx, kz = a * ux - side * h * uz, a * uz + side * h * ux
    s0, c0 = np.sin(q0), np.cos(q0)
    return c.p_B_hip + np.stack([kx, c0 * dy - s0 * kz, s0 * dy + c0 * kz], axis=-1)


@dataclasses.dataclass(frozen=True)
class CollisionSpec:
    margin_m: float = 0.01  # terrain must stay this far below the checked points
    body_grid: tuple[int, int] = (5, 3)  # points along x and y on the trunk's bottom face
    shin_fractions: tuple[float, ...] = (0.15, 0.375, 0.6)  # along knee -> foot: the capsule
    # The trunk's bottom points clear the highest terrain within this radius of each (0: the
    # terrain under each): it covers part of the gaps between the points and the body's
    # travel between the checked poses, which put the trunk's nose into the first tall rock
    # of some boards. On the development boards (walk, `hw`) against 0: 11.7 cm 48/96
    # against 47/96 (early falls 9 against 17), 10.5 cm 93/128 against 86/128, 8 and 6.4 cm
    # the same runs; 3.5 cm did as well as 2 cm on 64 boards at 11.7 cm
    body_radius_m: float = 0.02


_DILATED: dict = {}


def dilated_heights(hm: HeightMap, radius_m: float) -> np.ndarray:
    """The highest terrain within `radius_m` of each cell (a grey dilation), cached per map."""
    from scipy.ndimage import maximum_filter

    return per_map(
        _DILATED,
        hm,
        radius_m,
        lambda: maximum_filter(
            np.asarray(hm.heights),
            footprint=disc_footprint(radius_m, hm.resolution),
            mode="nearest",
        ),
    )


def _nearest_height(hm: HeightMap, H: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return H[hm.nearest_cell(x, y)]


def _bottom_grid(params: LittleDogParams, shape: tuple[int, int]) -> np.ndarray:
    """Points (nx * ny, 3) in B spread evenly over the trunk box's bottom face."""
    hx, hy, hz = params.body_box_half_m
    gx, gy = np.meshgrid(np.linspace(-hx, hx, shape[0]), np.linspace(-hy, hy, shape[1]))
    return np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, -hz)])


class StanceChecker:
    """Workspace and default-pose collision checks for one robot (built once, reused)."""

    def __init__(self, params: LittleDogParams = LITTLEDOG, spec: CollisionSpec = CollisionSpec()):
        ws = leg_workspaces(params)
        m = max(len(w.b) for w in ws)
        self.A = np.zeros((4, m, 3))
        self.b = np.full((4, m), np.inf)
        for k, w in enumerate(ws):
            self.A[k, : len(w.b)], self.b[k, : len(w.b)] = w.A, w.b
        self.p_B_bottom = _bottom_grid(params, spec.body_grid)
        self.params, self.spec = params, spec
        self._leg_clear_m = params.shin_capsule_radius_m + spec.margin_m
        self._fractions = np.array(spec.shin_fractions)

    def in_workspace(
        self,
        p_WB: np.ndarray,
        R_WB: np.ndarray,
        p_W_feet: np.ndarray,
        tol_m: float = 0.0,
        legs: slice | list = slice(None),
    ) -> np.ndarray:
        """(N, k) whether each foot (N, k, 3) of `legs` lies in its leg's workspace."""
        p_B = to_body(p_WB, R_WB, p_W_feet)
        return self.in_workspace_B(p_B, tol_m, legs)

    def in_workspace_B(
        self, p_B_feet: np.ndarray, tol_m: float = 0.0, legs: slice | list = slice(None)
    ) -> np.ndarray:
        """(N, k) whether body-frame feet (N, k, 3) of `legs` lie in their workspaces."""
        A, b = self.A[legs], self.b[legs]  # (k, m, 3), (k, m)
        viol = p_B_feet.transpose(1, 0, 2) @ A.transpose(0, 2, 1) - b[:, None, :]  # (k, N, m)
        return (viol <= tol_m).all(axis=-1).T

    def collides(
        self, hm: HeightMap, p_WB: np.ndarray, R_WB: np.ndarray, p_W_feet: np.ndarray
    ) -> np.ndarray:
        """(N,) whether the trunk bottom, knees or shins come within the margin of the terrain."""
        return self.collides_B(hm, p_WB, R_WB, to_body(p_WB, R_WB, p_W_feet))

    def collides_B(
        self, hm: HeightMap, p_WB: np.ndarray, R_WB: np.ndarray, p_B_feet: np.ndarray
    ) -> np.ndarray:
        """`collides` with the feet (N, 4, 3) already in B. The trunk's bottom must clear the
        terrain below it; the knees and shin capsules the highest terrain within their radius."""
        body_gap = self._trunk_gaps(hm, p_WB, R_WB)
        return (body_gap < self.spec.margin_m).any(axis=1) | self.legs_collide_B(
            hm, p_WB, R_WB, p_B_feet
        )

    def legs_collide_B(
        self,
        hm: HeightMap,
        p_WB: np.ndarray,
        R_WB: np.ndarray,
        p_B_feet: np.ndarray,
        legs: slice | list = slice(None),
    ) -> np.ndarray:
        """(N,) whether the knees or shin capsules of `legs` come within the margin of the
        highest terrain within their radius, the feet (N, 4, 3) in B."""
        knees = knees_B(p_B_feet, self.params)[:, legs]
        n = len(p_B_feet)
        f = self._fractions[None, :, None, None]
        shin_B = knees[:, None] + f * (p_B_feet[:, legs] - knees)[:, None]  # (N, F, k, 3)
        legs_B = np.concatenate([knees[:, None], shin_B], axis=1).reshape(n, -1, 3)
        points = to_world(p_WB, R_WB, legs_B)
        H = dilated_heights(hm, self.params.shin_capsule_radius_m)
        gap = points[..., 2] - _nearest_height(hm, H, points[..., 0], points[..., 1])
        return (gap < self._leg_clear_m).any(axis=1)

    def trunk_gap_m(self, hm: HeightMap, p_WB: np.ndarray, R_WB: np.ndarray) -> np.ndarray:
        """(N,) how far the trunk's bottom clears the terrain below it (the highest within
        `body_radius_m` of its points), for body poses (N, 3), (N, 3, 3)."""
        return self._trunk_gaps(hm, p_WB, R_WB).min(axis=1)

    def _trunk_gaps(self, hm: HeightMap, p_WB: np.ndarray, R_WB: np.ndarray) -> np.ndarray:
        n = len(p_WB)
        body = to_world(p_WB, R_WB, np.broadcast_to(self.p_B_bottom, (n, *self.p_B_bottom.shape)))
        if self.spec.body_radius_m > 0.0:
            H_body = dilated_heights(hm, self.spec.body_radius_m)
            return body[..., 2] - _nearest_height(hm, H_body, body[..., 0], body[..., 1])
        return body[..., 2] - hm.height(body[..., 0], body[..., 1])


@functools.lru_cache(maxsize=8)
def stance_checker(
    params: LittleDogParams = LITTLEDOG, spec: CollisionSpec = CollisionSpec()
) -> StanceChecker:
    """The cached checker of (params, spec)."""
    return StanceChecker(params, spec)


__all__ = ["CollisionSpec", "StanceChecker", "knees_B", "stance_checker", "to_body", "to_world"]
