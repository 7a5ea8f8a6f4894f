"""Simulation: the only package that imports mujoco (world, physics adapter, loop, video).

Rendering is headless by default: MuJoCo picks its GL backend when first imported, so the
default (EGL) is set here, before any submodule imports mujoco. Set MUJOCO_GL to override; a
value MuJoCo does not know is refused here, with one line, rather than failing inside it.
"""

import os

from roughdog import RoughdogError

os.environ.setdefault("MUJOCO_GL", "egl")
try:
    import mujoco  # noqa: F401  (imported once here so that a bad MUJOCO_GL is caught here)
except RuntimeError:
    raise RoughdogError(
        f"MUJOCO_GL={os.environ['MUJOCO_GL']!r} is not a GL backend MuJoCo "
        "knows; use egl, osmesa or glfw"
    ) from None
