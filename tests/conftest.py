"""Tests render headless: choose MuJoCo's GL backend before anything imports mujoco."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
