"""Terrain: height maps with start and goal, the .npz interchange format, board generators."""

from roughdog.terrain.generators import TERRAIN_CLASSES, make_course
from roughdog.terrain.heightmap import HeightMap
from roughdog.terrain.io import load_npz, save_npz

__all__ = ["TERRAIN_CLASSES", "HeightMap", "load_npz", "make_course", "save_npz"]
