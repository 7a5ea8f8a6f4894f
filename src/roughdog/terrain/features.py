"""Map-wide local height-map features (paper sec. 6): 5 per square window, 4 windows, 20 maps.

For each window of w = 5, 7, 11, 21 cells centred on a cell:
  * `std_{w}_m`      standard deviation of the heights in the window (the paper's feature: a
                     slope counts as rough, which keeps feet off steep rock shoulders where
                     they slip);
  * `slope_x_{w}`    x slope dz/dx of that least-squares plane (its mean slope; dimensionless);
  * `slope_y_{w}`    y slope dz/dy of the plane;
  * `max_rel_{w}_m`  highest height in the window minus the centre cell's (>= 0);
  * `min_rel_{w}_m`  lowest height in the window minus the centre cell's (<= 0).
Beyond the map edge the heights are replicated (the `HeightMap` clamps the same way).
Everything is a separable filter over the whole map (no per-cell loop), computed once per
map and cached: the maps are frozen, so the planner looks features up instead of computing.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np
from scipy import ndimage

from roughdog.terrain.cache import per_map
from roughdog.terrain.heightmap import HeightMap

WINDOWS_CELLS: tuple[int, ...] = (5, 7, 11, 21)
_KINDS: tuple[str, ...] = (
    "std_{w}_m",
    "slope_x_{w}",
    "slope_y_{w}",
    "max_rel_{w}_m",
    "min_rel_{w}_m",
)
FEATURE_NAMES: tuple[str, ...] = tuple(k.format(w=w) for w in WINDOWS_CELLS for k in _KINDS)
N_FEATURES = len(FEATURE_NAMES)


@dataclasses.dataclass(frozen=True, eq=False)
class FeatureMaps:
    """The 20 feature maps of one height map, `data[k, j, i]` at cell [j, i] (read-only)."""

    data: np.ndarray  # (20, ny, nx)
    resolution: float
    origin: np.ndarray  # (2,) world (x, y) of cell [0, 0]'s centre
    names: tuple[str, ...] = FEATURE_NAMES

    def __post_init__(self) -> None:
        self.data.setflags(write=False)
        cells_last = np.ascontiguousarray(np.moveaxis(self.data, 0, -1))
        cells_last.setflags(write=False)
        object.__setattr__(self, "_cells_last", cells_last)  # (ny, nx, 20) for fast gathers

    def channel(self, name: str) -> np.ndarray:
        """One feature map (ny, nx) by name."""
        return self.data[self.names.index(name)]

    def at(
        self, x: np.ndarray | float, y: np.ndarray | float, *, bilinear: bool = False
    ) -> np.ndarray:
        """Features at world points (x, y), shape (..., 20): nearest cell, or bilinear between
        cell centres; clamped to the map outside it."""
        ny, nx = self.data.shape[1:]
        u = (np.asarray(x, dtype=float) - self.origin[0]) / self.resolution
        v = (np.asarray(y, dtype=float) - self.origin[1]) / self.resolution
        u, v = np.broadcast_arrays(u, v)
        f = self._cells_last
        if not bilinear:
            i = np.clip(np.rint(u).astype(np.intp), 0, nx - 1)
            j = np.clip(np.rint(v).astype(np.intp), 0, ny - 1)
            return f[j, i]
        u, v = np.clip(u, 0, nx - 1), np.clip(v, 0, ny - 1)
        i0 = np.clip(np.floor(u).astype(np.intp), 0, nx - 2)
        j0 = np.clip(np.floor(v).astype(np.intp), 0, ny - 2)
        fx, fy = (u - i0)[..., None], (v - j0)[..., None]
        return (1 - fy) * ((1 - fx) * f[j0, i0] + fx * f[j0, i0 + 1]) + fy * (
            (1 - fx) * f[j0 + 1, i0] + fx * f[j0 + 1, i0 + 1]
        )


def compute_feature_maps(
    heights: np.ndarray, resolution: float, origin: np.ndarray = np.zeros(2)
) -> FeatureMaps:
    """All 20 feature maps of a height grid (ny, nx), row j = y, column i = x (uncached)."""
    h = np.asarray(heights, dtype=float)
    h = h - h.mean()  # conditioning for the E[h^2] - E[h]^2 variance
    out = np.empty((N_FEATURES, *h.shape))
    k = 0
    for w in WINDOWS_CELLS:
        r = w // 2
        ramp = np.arange(-r, r + 1, dtype=float)
        s_uu = float(ramp @ ramp)  # sum of u^2 along one axis
        mean = ndimage.uniform_filter(h, size=w, mode="nearest")
        mean_sq = ndimage.uniform_filter(h * h, size=w, mode="nearest")
        # Least-squares plane over the square: the x and y ramps are orthogonal to each other
        # and to the constant, so each slope is a separable correlation.
        sum_ux = (
            ndimage.uniform_filter1d(
                ndimage.correlate1d(h, ramp, axis=1, mode="nearest"), w, axis=0, mode="nearest"
            )
            * w
        )
        sum_uy = (
            ndimage.uniform_filter1d(
                ndimage.correlate1d(h, ramp, axis=0, mode="nearest"), w, axis=1, mode="nearest"
            )
            * w
        )
        bx, by = sum_ux / (w * s_uu), sum_uy / (w * s_uu)  # height per cell
        out[k] = np.sqrt(np.maximum(mean_sq - mean * mean, 0.0))
        out[k + 1] = bx / resolution
        out[k + 2] = by / resolution
        out[k + 3] = ndimage.maximum_filter(h, size=w, mode="nearest") - h
        out[k + 4] = ndimage.minimum_filter(h, size=w, mode="nearest") - h
        k += 5
    return FeatureMaps(out, float(resolution), np.array(origin, dtype=float))


def disc_footprint(radius_m: float, resolution_m: float) -> np.ndarray:
    """Boolean (2k+1, 2k+1) footprint of the grid cells within `radius_m` of the centre one."""
    r = radius_m / resolution_m
    k = int(np.ceil(r))
    u = np.arange(-k, k + 1)
    return (u[:, None] ** 2 + u[None, :] ** 2) <= r * r + 1e-9


def compute_foothold_slope(heights: np.ndarray, resolution: float, radius_m: float) -> np.ndarray:
    """(ny, nx) steepest terrain slope (rise over run) within `radius_m` of each cell centre.

    A foot sphere comes to rest where the ground meets it, which on a rock shoulder can be a
    face steeper than the friction cone even when the centre cell is level; the steepest
    edge of the height grid (the heightfield's triangles) near the spot bounds the contact's
    tilt. Each cell takes the largest height step to its 4 neighbours; a disc maximum
    spreads that over the radius."""
    h = np.asarray(heights, dtype=float)
    step = np.zeros_like(h)
    dx, dy = np.abs(np.diff(h, axis=1)), np.abs(np.diff(h, axis=0))
    step[:, :-1] = np.maximum(step[:, :-1], dx)
    step[:, 1:] = np.maximum(step[:, 1:], dx)
    step[:-1] = np.maximum(step[:-1], dy)
    step[1:] = np.maximum(step[1:], dy)
    disc = disc_footprint(radius_m, resolution)
    return ndimage.maximum_filter(step, footprint=disc, mode="nearest") / resolution


class SphereRest(NamedTuple):
    z: np.ndarray  # height of the resting centre
    edge_sin_tilt: np.ndarray  # sine of the tilt of its contact's normal where the sphere
    # rests on a grid node off the centre (a rock's edge), else 0


def sphere_rest(
    hm: HeightMap, x: np.ndarray | float, y: np.ndarray | float, radius_m: float
) -> SphereRest:
    """Where a sphere of `radius_m` rests on the terrain over (x, y): its centre is at the
    highest of h + sqrt(r^2 - d^2) over the grid nodes within r and of the surface below the
    centre + r. Beside a rock the sphere rests on its edge, not at the ground's height there
    plus r, and it touches it along a normal tilted by asin(d / r). (The faces between nodes
    are not tested: by a steep one the sphere can rest a little higher.)"""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    res, H = hm.resolution, np.asarray(hm.heights)
    k = int(np.ceil(radius_m / res))
    u = np.arange(-k, k + 1)
    i = np.rint((x - hm.origin[0]) / res).astype(int)[..., None, None] + u[None, :]
    j = np.rint((y - hm.origin[1]) / res).astype(int)[..., None, None] + u[:, None]
    d2 = (hm.origin[0] + res * i - x[..., None, None]) ** 2 + (
        hm.origin[1] + res * j - y[..., None, None]
    ) ** 2
    h = H[np.clip(j, 0, H.shape[0] - 1), np.clip(i, 0, H.shape[1] - 1)]
    z = np.where(
        d2 <= radius_m * radius_m, h + np.sqrt(np.maximum(radius_m * radius_m - d2, 0.0)), -np.inf
    )
    flat = z.reshape(*z.shape[:-2], -1)
    best = flat.argmax(axis=-1)
    z_node = np.take_along_axis(flat, best[..., None], axis=-1)[..., 0]
    d_node = np.sqrt(np.take_along_axis(d2.reshape(flat.shape), best[..., None], axis=-1)[..., 0])
    z_below = hm.height(x, y) + radius_m
    on_edge = z_node > z_below
    return SphereRest(np.where(on_edge, z_node, z_below), np.where(on_edge, d_node / radius_m, 0.0))


_SLOPES: dict = {}
_FEATURES: dict = {}


def foothold_slope(hm: HeightMap, radius_m: float) -> np.ndarray:
    """The cached `compute_foothold_slope` of a (frozen) height map (read-only)."""

    def compute() -> np.ndarray:
        out = compute_foothold_slope(hm.heights, hm.resolution, radius_m)
        out.setflags(write=False)
        return out

    return per_map(_SLOPES, hm, float(radius_m), compute)


def feature_maps(hm: HeightMap) -> FeatureMaps:
    """The cached `FeatureMaps` of a (frozen) height map, computed on first use."""
    return per_map(
        _FEATURES, hm, None, lambda: compute_feature_maps(hm.heights, hm.resolution, hm.origin)
    )


__all__ = [
    "FEATURE_NAMES",
    "N_FEATURES",
    "WINDOWS_CELLS",
    "FeatureMaps",
    "compute_feature_maps",
    "compute_foothold_slope",
    "disc_footprint",
    "feature_maps",
    "foothold_slope",
    "SphereRest",
    "sphere_rest",
]
