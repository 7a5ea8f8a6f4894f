"""Simulation: the only package that imports mujoco (world, physics adapter, loop, video).

Rendering is headless by default: MuJoCo picks its GL backend when first imported, so the
default (EGL) is set here, before any submodule imports mujoco. Set MUJOCO_GL to override.
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
