"""Terrain look-ups for the swing planners: how high the ground can be under a foot sphere."""

from __future__ import annotations

import math

import numpy as np

from roughdog.terrain.heightmap import HeightMap


def terrain_max_near(course: HeightMap, xy_W: np.ndarray, radius_m: float) -> np.ndarray:
    """Upper bound (N,) of the terrain height within radius_m of each point (N, 2): the
    highest grid node of every cell the disc touches (the bilinear surface is below it)."""
    res, H = course.resolution, course.heights
    f = (np.asarray(xy_W, dtype=float) - course.origin) / res  # (N, 2) in cell units
    k = int(math.ceil(radius_m / res)) + 1
    off = np.arange(-k, k + 1)
    ci = np.floor(f[:, 0])[:, None] + off  # (N, 2k+1) candidate cells' lower-left nodes
    cj = np.floor(f[:, 1])[:, None] + off
    dx = np.maximum(0.0, np.maximum(ci - f[:, :1], f[:, :1] - ci - 1.0))
    dy = np.maximum(0.0, np.maximum(cj - f[:, 1:], f[:, 1:] - cj - 1.0))
    touch = dx[:, None, :] ** 2 + dy[:, :, None] ** 2 <= (radius_m / res) ** 2  # [N, j, i]
    ny, nx = H.shape
    i0, i1 = np.clip(ci, 0, nx - 1).astype(int), np.clip(ci + 1, 0, nx - 1).astype(int)
    j0, j1 = np.clip(cj, 0, ny - 1).astype(int), np.clip(cj + 1, 0, ny - 1).astype(int)
    col = np.maximum(H[j0[:, :, None], i0[:, None, :]], H[j0[:, :, None], i1[:, None, :]])
    col = np.maximum(
        col, np.maximum(H[j1[:, :, None], i0[:, None, :]], H[j1[:, :, None], i1[:, None, :]])
    )
    return np.where(touch, col, -np.inf).max(axis=(1, 2))


__all__ = ["terrain_max_near"]
