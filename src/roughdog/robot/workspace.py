"""Convex inner approximation of each leg's reachable foot workspace (the paper's Fig. 7).

The foot positions the IK reaches within joint limits, relative to the hip_rx joint, are (away
from the hip) exactly: a spherical shell r_min <= |r| <= r_max about the hip (the knee angle
fixes |r|), intersected with a wedge about the hip_rx axis (the roll limits; its two faces are
planes tangent to the cylinder of radius |hip_ry offset|), on the knee-bend branch of the home
pose. The hip_ry range is wide enough not to bind in the region used here (the tests check).

`LegWorkspace` is the polytope {p_B : A p_B <= b} made of
  * the two roll-wedge planes, `roll_margin_rad` inside the roll limits;
  * a top plane `z_top_below_hip_m` below the hip (keeps |r| well above r_min and the foot
    below the hip);
  * planes tangent to a sphere about the hip, sized by bisection so that every vertex lies
    within `r_max - reach_margin_m` (the ball is convex, so the whole polytope then does);
  * a walking box about the home foot position (`fore_aft_out_m` / `fore_aft_in_m`,
    `lateral_half_m`), which keeps the four regions disjoint.
It is built once per params (cached) from FL and mirrored to the other legs. `sq_distance`
projects exactly onto the polytope (nearest of the facet-plane projections that are feasible
and the nearest points of the boundary edges), vectorised over the faces and edges.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from scipy.spatial import ConvexHull, HalfspaceIntersection

from roughdog.conventions import LEGS, Leg
from roughdog.robot.kinematics import feet_positions_B, leg_constants
from roughdog.robot.params import LITTLEDOG, LittleDogParams


@dataclasses.dataclass(frozen=True)
class WorkspaceSpec:
    """How the inner approximation is built (margins in rad / m)."""

    roll_margin_rad: float = 0.05
    reach_margin_m: float = 0.004
    z_top_below_hip_m: float = 0.08
    fore_aft_out_m: float = 0.08  # away from the body centre, from the home foot x
    fore_aft_in_m: float = 0.065  # toward the body centre (keeps front and hind regions apart)
    lateral_half_m: float = 0.06  # about the home foot y
    # Sphere-face normals: (polar angle from straight down in deg, count, azimuth phase).
    rings: tuple[tuple[float, int, float], ...] = (
        (0.0, 1, 0.0),
        (15.0, 6, 0.0),
        (30.0, 10, 0.5),
        (45.0, 14, 0.0),
        (60.0, 16, 0.5),
        (75.0, 16, 0.0),
        (90.0, 16, 0.5),
    )


@dataclasses.dataclass(frozen=True, eq=False)
class LegWorkspace:
    """Convex polytope {p_B : A p_B <= b} of foot positions in B (rows of A are unit normals)."""

    leg: Leg
    A: np.ndarray  # (m, 3)
    b: np.ndarray  # (m,)
    vertices_B: np.ndarray  # (k, 3)
    p_B_home: np.ndarray  # (3,) home foot position (inside)
    p_B_hip: np.ndarray  # (3,)
    edge_start_B: np.ndarray  # (e, 3) boundary segments (hull edges) for the projection
    edge_delta_B: np.ndarray  # (e, 3) segment end - start

    def contains(self, p_B: np.ndarray, tol: float = 0.0) -> np.ndarray | bool:
        """Whether p_B (3,) or each row of (n, 3) lies in the region (within tol m)."""
        p = np.asarray(p_B, dtype=float)
        inside = (p @ self.A.T <= self.b + tol).all(axis=-1)
        return bool(inside) if p.ndim == 1 else inside

    def margin(self, p_B: np.ndarray) -> float:
        """Smallest distance from p_B to a face plane (negative outside)."""
        return float((self.b - self.A @ np.asarray(p_B, dtype=float)).min())

    def project(self, p_B: np.ndarray) -> np.ndarray:
        """Closest point of the region to p_B, shape (3,)."""
        p = np.asarray(p_B, dtype=float)
        A, b = self.A, self.b
        viol = A @ p - b
        if viol.max() <= 0.0:
            return p.copy()
        # The projection lies in the relative interior of a facet (its plane projection is then
        # feasible), on an edge, or at a vertex (a segment end). Every candidate below is in the
        # region, so the nearest candidate is the exact projection.
        x_face = p - viol[:, None] * A
        feasible = (x_face @ A.T <= b + 1e-12).all(axis=1)
        d_face = np.where(feasible, viol * viol, np.inf)
        t = np.einsum("ij,ij->i", p - self.edge_start_B, self.edge_delta_B) * self._inv_dd
        np.clip(t, 0.0, 1.0, out=t)
        x_edge = self.edge_start_B + t[:, None] * self.edge_delta_B
        diff = x_edge - p
        d_edge = np.einsum("ij,ij->i", diff, diff)
        i, j = int(np.argmin(d_face)), int(np.argmin(d_edge))
        return x_face[i] if d_face[i] <= d_edge[j] else x_edge[j]

    @functools.cached_property
    def _inv_dd(self) -> np.ndarray:
        return 1.0 / np.einsum("ij,ij->i", self.edge_delta_B, self.edge_delta_B)

    def sq_distance(self, p_B: np.ndarray) -> float:
        """Squared Euclidean distance (m^2) from p_B to the region; 0 inside."""
        d = np.asarray(p_B, dtype=float) - self.project(p_B)
        return float(d @ d)

    def sq_distance_and_grad(self, p_B: np.ndarray) -> tuple[float, np.ndarray]:
        """(squared distance, its gradient 2 (p - proj(p)), shape (3,)); convex and C^1."""
        d = np.asarray(p_B, dtype=float) - self.project(p_B)
        return float(d @ d), 2.0 * d

    def halfspaces_W(self, p_WB: np.ndarray, R_WB: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The same region in W for body pose (p_WB, R_WB): (A_W, b_W), A_W p_W <= b_W."""
        A_W = self.A @ np.asarray(R_WB).T
        return A_W, self.b + A_W @ p_WB


def _fl_polytope(params: LittleDogParams, spec: WorkspaceSpec) -> tuple[np.ndarray, np.ndarray]:
    """(A, b) for FL in coordinates relative to its hip_rx joint."""
    c = leg_constants(params)
    i = int(Leg.FL)
    home = feet_positions_B(params.q_home_all, params)[i] - c.p_B_hip[i]
    dy = c.dy[i]
    lo, hi = c.q_min[i, 0] + spec.roll_margin_rad, c.q_max[i, 0] - spec.roll_margin_rad
    # Roll wedge: (ry, rz) = Rx(q0) (dy, wz), wz << 0, so
    # q0 <= hi  <=>  r . (0, cos hi, sin hi) <= dy.
    fixed = [
        ((0.0, np.cos(hi), np.sin(hi)), dy),
        ((0.0, -np.cos(lo), -np.sin(lo)), -dy),
        ((0.0, 0.0, 1.0), -spec.z_top_below_hip_m),
        ((1.0, 0.0, 0.0), home[0] + spec.fore_aft_out_m),
        ((-1.0, 0.0, 0.0), -(home[0] - spec.fore_aft_in_m)),
        ((0.0, 1.0, 0.0), home[1] + spec.lateral_half_m),
        ((0.0, -1.0, 0.0), -(home[1] - spec.lateral_half_m)),
    ]
    A_fix = np.array([a for a, _ in fixed])
    b_fix = np.array([v for _, v in fixed])
    U = []
    for polar_deg, count, phase in spec.rings:
        pol = np.radians(polar_deg)
        for k in range(count):
            az = 2.0 * np.pi * (k + phase) / count
            U.append((np.sin(pol) * np.cos(az), np.sin(pol) * np.sin(az), -np.cos(pol)))
    U = np.array(U)
    A = np.vstack([A_fix, U])
    r_safe = c.r_max[i] - spec.reach_margin_m

    def polytope(rho: float):
        b = np.concatenate([b_fix, np.full(len(U), rho)])
        return b, HalfspaceIntersection(np.hstack([A, -b[:, None]]), home).intersections

    rho_lo, rho_hi = float((U @ home).max()) + 1e-4, r_safe
    if np.linalg.norm(polytope(rho_lo)[1], axis=1).max() > r_safe:
        raise ValueError("workspace: the home foot position is too close to full reach")
    for _ in range(40):
        mid = 0.5 * (rho_lo + rho_hi)
        if np.linalg.norm(polytope(mid)[1], axis=1).max() <= r_safe:
            rho_lo = mid
        else:
            rho_hi = mid
    b, V = polytope(rho_lo)
    supporting = (np.abs(A @ V.T - b[:, None]) < 1e-9).sum(axis=1) >= 3
    return A[supporting], b[supporting]


@functools.lru_cache(maxsize=8)
def leg_workspaces(
    params: LittleDogParams = LITTLEDOG, spec: WorkspaceSpec = WorkspaceSpec()
) -> tuple[LegWorkspace, ...]:
    """The four `LegWorkspace`s (FL, FR, BL, BR), built once per (params, spec)."""
    A_fl, b_fl = _fl_polytope(params, spec)
    home_B = feet_positions_B(params.q_home_all, params)
    out = []
    for leg in LEGS:
        p_hip = params.p_B_hip(leg)
        A = A_fl * np.array([leg.fore_sign, leg.side_sign, 1.0])  # mirror of FL
        b = b_fl + A @ p_hip  # A (p_B - p_hip) <= b_fl
        V = HalfspaceIntersection(np.hstack([A, -b[:, None]]), home_B[int(leg)]).intersections
        edges = {
            tuple(sorted((t[k], t[(k + 1) % 3]))) for t in ConvexHull(V).simplices for k in range(3)
        }
        e = np.array(sorted(edges))
        start, delta = V[e[:, 0]], V[e[:, 1]] - V[e[:, 0]]
        for arr in (A, b, V, start, delta):
            arr.setflags(write=False)
        out.append(LegWorkspace(leg, A, b, V, home_B[int(leg)].copy(), p_hip, start, delta))
    return tuple(out)


def leg_workspace(leg: Leg, params: LittleDogParams = LITTLEDOG) -> LegWorkspace:
    return leg_workspaces(params)[int(leg)]


def feet_sq_distance(p_B_feet: np.ndarray, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """Squared distance of each foot (4, 3) from its leg's workspace, shape (4,)."""
    ws = leg_workspaces(params)
    return np.array([w.sq_distance(p) for w, p in zip(ws, np.asarray(p_B_feet, dtype=float))])


__all__ = ["LegWorkspace", "WorkspaceSpec", "feet_sq_distance", "leg_workspace", "leg_workspaces"]
