"""Courses of several kinds of ground in a row, carrying no terrain class: a gait selector must
judge them from the height map alone.

A mixed board is 3 m long: flat floor, low rough ground, flat, rocks, flat, and a step up,
each stretch of jittered length, so no one class's rules fit the whole course.
"""

from __future__ import annotations

import numpy as np

from roughdog.terrain.layout import CourseGrid, rock_mosaic

MIXED_BOARD_LEN_M = 3.0
ROUGH_FRACTION = 0.3  # the low rough ground rises to this share of H
STEP_FRACTION = 0.5  # the step at the end rises this share of H


def mixed(grid: CourseGrid, height_m: float, rng: np.random.Generator) -> np.ndarray:
    """Flat floor (40-60 cm), low rough ground (rocks of 0-0.3 H, 50-60 cm), flat (30-40 cm),
    rocks (0.1-1.0 H, the tallest exactly H, 50-60 cm), flat (30-40 cm), then a step up of
    0.5 H whose top runs on through the goal platform."""
    lengths = rng.uniform([0.4, 0.5, 0.3, 0.5, 0.3], [0.6, 0.6, 0.4, 0.6, 0.4])
    x = grid.board_x0_m + np.concatenate([[0.0], np.cumsum(lengths)])
    rough = rock_mosaic(grid, rng, x[1], x[2], 0.0, ROUGH_FRACTION * height_m)
    rocks = rock_mosaic(grid, rng, x[3], x[4], 0.1 * height_m, height_m)
    rocks *= height_m / rocks.max() if rocks.max() > 0 else 1.0
    step_z = STEP_FRACTION * height_m
    z = np.maximum(rough, rocks)
    z = np.where(grid.X >= x[5], step_z, z)
    return grid.assemble(z, goal_z_m=step_z)


__all__ = ["MIXED_BOARD_LEN_M", "mixed"]
