"""The body cost map of the route planner (paper sec. 3.1 and eq. 38).

A route cell is a body-centre position (x, y) on the height map's own grid, the body yawed
along the course direction. Its feature vector mu is the mean, over the four legs, of the
footstep features averaged within `radius_m` (3 cm) of that leg's default foot spot (the
home offset from the centre): the 20 terrain features, slopes turned into the route frame and
mirrored per foot exactly as the footstep planner does, and the constant. The features that
depend on a whole stance (collision, distance from nominal, support triangle) drop out (0).
So the cell cost w . mu is linear in the footstep weights w, which is what lets HAL learn both
levels with one weight vector. Cells whose default foot spots come within `edge_margin_m` of
the map's edge are invalid.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy import signal

from roughdog import RoughdogError
from roughdog.conventions import Leg
from roughdog.planning.footstep_cost import FOOTSTEP_FEATURES, N_FOOTSTEP_FEATURES, CostWeights
from roughdog.planning.stance import home_offsets_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.terrain.features import FEATURE_NAMES, feature_maps
from roughdog.terrain.heightmap import HeightMap

ROUTE_RADIUS_M = 0.03
EDGE_MARGIN_M = 0.08  # default foot spots keep this far inside the map: the ground ends
# there, and the widest (21-cell) feature windows must not reach past it, where the replicated
# edge would make the terrain look smoother than it is
LATERAL_COST = 1.0  # a metre of sideways travel costs this many metres of forward travel over
# the course's average cell: the walk goes forward far better than it sidesteps
COST_FLOOR = 1e-3  # per m: the shortest-path solver needs positive cell costs
_SLOPE_X = np.array([n.startswith("slope_x") for n in FEATURE_NAMES])
_SLOPE_Y = np.array([n.startswith("slope_y") for n in FEATURE_NAMES])
_CONST = FOOTSTEP_FEATURES.index("const")


def disc_kernel(radius_cells: float) -> np.ndarray:
    """A normalised disc of cells whose centres lie within `radius_cells` of the middle one."""
    r = int(math.floor(radius_cells))
    u = np.arange(-r, r + 1)
    k = (u[None, :] ** 2 + u[:, None] ** 2 <= radius_cells**2 + 1e-9).astype(float)
    return k / k.sum()


@dataclasses.dataclass(frozen=True, eq=False)
class RouteFeatures:
    """mu per body cell: `mu[j, i]` (ny, nx, 25) on the height map's grid, `valid` (ny, nx)."""

    mu: np.ndarray
    valid: np.ndarray
    resolution: float
    origin: np.ndarray  # world (x, y) of cell [0, 0]
    yaw_rad: float

    def __post_init__(self) -> None:
        for a in (self.mu, self.valid):
            a.setflags(write=False)
        mean = self.mu[self.valid].mean(axis=0) if self.valid.any() else np.zeros(self.mu.shape[-1])
        mean.setflags(write=False)
        object.__setattr__(self, "_mean_mu", mean)

    @property
    def shape(self) -> tuple[int, int]:
        return self.valid.shape

    def cost_map(self, weights: CostWeights, *, floor: float = COST_FLOOR) -> np.ndarray:
        """Cell costs per m (ny, nx): w . mu clipped below at `floor`; inf where invalid."""
        c = np.maximum(self.mu @ weights.to_vector(), floor)
        return np.where(self.valid, c, np.inf)

    def cell_of(self, p_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row j, column i) of the cells nearest to world points (..., 2), not clamped."""
        p = np.asarray(p_xy, dtype=float)
        i = np.rint((p[..., 0] - self.origin[0]) / self.resolution).astype(np.intp)
        j = np.rint((p[..., 1] - self.origin[1]) / self.resolution).astype(np.intp)
        return j, i

    def centre_of(self, j: np.ndarray, i: np.ndarray) -> np.ndarray:
        """World (x, y) (..., 2) of cell centres."""
        return np.stack(
            [
                self.origin[0] + np.asarray(i) * self.resolution,
                self.origin[1] + np.asarray(j) * self.resolution,
            ],
            axis=-1,
        )

    @property
    def mean_mu(self) -> np.ndarray:
        """mu (25,) averaged over the valid cells: w . mean_mu is the map's mean cell cost."""
        return self._mean_mu

    def lateral_m(self, d_xy: np.ndarray) -> np.ndarray:
        """Sideways part |d . n| of displacements (..., 2), n across the course direction."""
        n = np.array([-np.sin(self.yaw_rad), np.cos(self.yaw_rad)])
        return np.abs(np.asarray(d_xy, dtype=float) @ n)

    def step_extra(self, weights: CostWeights, lateral_cost: float = LATERAL_COST) -> np.ndarray:
        """The added cost (8,) of the grid's moves (value_function.NEIGHBOURS order): their
        sideways length times `lateral_cost` times the mean cell cost."""
        from roughdog.planning.value_function import NEIGHBOURS

        price = lateral_cost * max(float(self.mean_mu @ weights.to_vector()), COST_FLOOR)
        return price * self.lateral_m(NEIGHBOURS[:, ::-1] * self.resolution)

    def path_counts(
        self,
        p_xy: np.ndarray,
        *,
        spacing_m: float | None = None,
        lateral_cost: float = LATERAL_COST,
    ) -> np.ndarray:
        """Feature counts (25,) of a body path (K, 2): the integral of mu along it (trapezoid
        rule at the nearest cells, the path resampled every `spacing_m`, by default one
        diagonal cell step, so that a grid path is counted exactly as the route solver prices
        it), plus the sideways travel priced as the planner prices it, so that w . counts is
        the path's cost. Raises if it leaves the valid cells."""
        spacing = spacing_m or self.resolution * math.sqrt(2.0) * (1.0 + 1e-9)
        pts = _resample(np.asarray(p_xy, dtype=float), spacing)
        j, i = self.cell_of(pts)
        ny, nx = self.shape
        inside = (j >= 0) & (j < ny) & (i >= 0) & (i < nx)
        if not inside.all() or not self.valid[j, i].all():
            raise RoughdogError("path: leaves the course's valid body positions")
        mu = self.mu[j, i]
        d = np.diff(pts, axis=0)
        seg = np.linalg.norm(d, axis=1)
        along = ((mu[1:] + mu[:-1]) * 0.5 * seg[:, None]).sum(axis=0)
        return along + lateral_cost * float(self.lateral_m(d).sum()) * self.mean_mu


def _resample(p: np.ndarray, spacing_m: float) -> np.ndarray:
    """The polyline with extra points so that no segment is longer than `spacing_m`."""
    out = [p[:1]]
    for a, b in zip(p[:-1], p[1:]):
        n = max(1, int(math.ceil(np.linalg.norm(b - a) / spacing_m)))
        t = np.arange(1, n + 1)[:, None] / n
        out.append(a + t * (b - a))
    return np.vstack(out)


def route_features(
    course: HeightMap,
    *,
    radius_m: float = ROUTE_RADIUS_M,
    edge_margin_m: float = EDGE_MARGIN_M,
    params: LittleDogParams = LITTLEDOG,
) -> RouteFeatures:
    """mu for every body cell of `course` (the body yawed along the course direction)."""
    fm = feature_maps(course)
    res = fm.resolution
    ker = disc_kernel(radius_m / res)
    r = ker.shape[0] // 2
    padded = np.pad(fm.data, ((0, 0), (r, r), (r, r)), mode="edge")
    disc = signal.fftconvolve(padded, ker[None], mode="valid", axes=(1, 2))  # (20, ny, nx)
    yaw = float(np.arctan2(course.direction[1], course.direction[0]))
    c, s = math.cos(yaw), math.sin(yaw)
    gx, gy = disc[_SLOPE_X], disc[_SLOPE_Y]
    slope_fwd, slope_left = c * gx + s * gy, -s * gx + c * gy
    ny, nx = disc.shape[1:]
    mu = np.zeros((ny, nx, N_FOOTSTEP_FEATURES))
    valid = np.ones((ny, nx), dtype=bool)
    home = home_offsets_B(params)[:, :2] @ np.array([[c, -s], [s, c]]).T
    jj, ii = np.mgrid[0:ny, 0:nx]
    m = max(r, int(math.ceil(edge_margin_m / res)))
    for leg in Leg:
        di, dj = np.rint(home[int(leg)] / res).astype(int)
        # The spot (the body cell shifted by (dj, di)) and its disc must lie well on the map.
        fj, fi = jj + dj, ii + di
        ok = (fj >= m) & (fj < ny - m) & (fi >= m) & (fi < nx - m)
        valid &= ok
        fj, fi = np.clip(fj, 0, ny - 1), np.clip(fi, 0, nx - 1)
        f = disc[:, fj, fi]  # (20, ny, nx)
        f[_SLOPE_X] = leg.fore_sign * slope_fwd[:, fj, fi]
        f[_SLOPE_Y] = leg.side_sign * slope_left[:, fj, fi]
        mu[..., :20] += np.moveaxis(f, 0, -1)
    mu[..., :20] /= 4.0
    mu[..., _CONST] = 1.0
    return RouteFeatures(mu, valid, res, np.asarray(fm.origin, dtype=float), yaw)


__all__ = [
    "COST_FLOOR",
    "LATERAL_COST",
    "ROUTE_RADIUS_M",
    "RouteFeatures",
    "disc_kernel",
    "route_features",
]
