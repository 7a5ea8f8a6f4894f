"""Headless MP4 rendering of a logged run with MuJoCo's renderer.

Software rendering pays for every heightfield triangle, so the video uses a coarse copy of
the terrain (same extent) and no shadows; the robot's motion is replayed from the logged qpos.
Without a working GL context the caller gets `RenderUnavailable` with the reason, never a
crash inside a trial.
"""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from roughdog.conventions import CONTROL_DT_S
from roughdog.sim.world import build_model
from roughdog.terrain import HeightMap

VIDEO_CELL_M = 0.02  # terrain cell size in videos


class RenderUnavailable(RuntimeError):
    """No GL context could be created for headless rendering."""


def render_rollout(
    course: HeightMap,
    qpos: np.ndarray,
    path: str | Path,
    *,
    fps: int = 20,
    width: int = 480,
    height: int = 320,
) -> int:
    """Write an MP4 of the logged states (T, nq) at `fps`; returns the number of frames."""
    import imageio.v2 as imageio

    factor = max(1, int(round(VIDEO_CELL_M / course.resolution)))
    model = build_model(course.downsampled(factor))
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    data = mujoco.MjData(model)
    try:
        renderer = mujoco.Renderer(model, height=height, width=width)
    except Exception as exc:  # any GL failure: no context, no EGL, no display
        raise RenderUnavailable(
            f"headless rendering unavailable ({type(exc).__name__}: "
            f"{str(exc).splitlines()[0] if str(exc) else 'no detail'}); "
            "set MUJOCO_GL=egl or osmesa"
        ) from None
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.distance, cam.azimuth, cam.elevation = 0.9, 125.0, -22.0
    stride = max(1, int(round(1.0 / (fps * CONTROL_DT_S))))
    frames = qpos[::stride] if len(qpos) else qpos
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".part" + path.suffix)
    n = 0
    with imageio.get_writer(
        tmp, fps=fps, codec="libx264", quality=6, macro_block_size=8, ffmpeg_log_level="error"
    ) as writer:
        for qp in frames:
            data.qpos[:] = qp
            mujoco.mj_kinematics(model, data)
            cam.lookat[:] = data.qpos[:3]
            renderer.update_scene(data, camera=cam)
            writer.append_data(renderer.render())
            n += 1
    renderer.close()
    os.replace(tmp, path)
    return n
