"""Headless rendering: an MP4 when GL works, a clear error (never a crash) when it does not."""

import os

import mujoco
import numpy as np
import pytest

from roughdog.robot.params import LITTLEDOG
from roughdog.robot.state import JointCommand
from roughdog.sim import video
from roughdog.sim.simulator import Simulator
from roughdog.terrain import make_course


def _short_log():
    course = make_course("rocks", height_m=0.064, seed=0)
    sim = Simulator(course)
    qpos = []
    for _ in range(20):
        sim.cycle(JointCommand(LITTLEDOG.q_home_all))
        qpos.append(sim.physics.data.qpos.copy())
    return course, np.array(qpos)


def test_render_writes_an_mp4_or_says_why_not(tmp_path):
    os.environ.setdefault("MUJOCO_GL", "egl")
    course, qpos = _short_log()
    out = tmp_path / "run.mp4"
    try:
        n = video.render_rollout(course, qpos, out, fps=20, width=160, height=120)
    except video.RenderUnavailable as exc:
        pytest.skip(f"no GL here: {exc}")
    assert n == 4  # 20 control cycles at 100 Hz, sampled at 20 fps
    data = out.read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 1000
    assert not (tmp_path / "run.part.mp4").exists()


def test_without_gl_rendering_raises_render_unavailable(monkeypatch, tmp_path):
    course, qpos = _short_log()

    def broken(*args, **kwargs):
        raise mujoco.FatalError("gladLoadGL error")

    monkeypatch.setattr(mujoco, "Renderer", broken)
    with pytest.raises(video.RenderUnavailable, match="MUJOCO_GL"):
        video.render_rollout(course, qpos, tmp_path / "x.mp4")
    assert not (tmp_path / "x.mp4").exists()
