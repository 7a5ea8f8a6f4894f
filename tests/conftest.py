"""Tests render headless: choose MuJoCo's GL backend before anything imports mujoco. Fixtures
shared by more than one test module."""

import dataclasses
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import pytest  # noqa: E402


@pytest.fixture
def on_the_middle_block():
    """A scaled-steps board (family A, 10.8 cm) started on its middle block, the front feet
    4 cm short of the floor before the tallest block; and the middle block's near edge along
    the course (the obstacle a climb onto it handled)."""
    from roughdog.planning.obstacles import find_obstacle
    from roughdog.terrain.generators import make_course

    board = make_course("scaled_steps", height_m=0.108, seed=0, family="A")
    xy, middle = board.start[:2], None
    while (ob := find_obstacle(board, xy, look_m=5.0)).kind != "gap":
        middle = float(board.direction @ ob.point(float(np.max(ob.far_s_m)), 0.0))
        xy = ob.point(float(np.max(ob.far_s_m)) + 0.02, 0.0)
    x, y = ob.point(float(np.min(ob.near_s_m)) - 0.04 - 0.0667, 0.0)
    return dataclasses.replace(board, start=np.array([x, y, board.start[2]])), middle
