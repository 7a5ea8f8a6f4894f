"""Bad input to the CLI, as a careless or hostile user gives it: exit 2, one line naming the
problem, checked before any work (so an output path is refused before the simulation), and
nothing already written is touched."""

import os
import subprocess
import sys
import time

import numpy as np
import pytest


def roughdog(*args, env=None, cwd=None):
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"), **(env or {})}
    return subprocess.run(
        [sys.executable, "-m", "roughdog.cli", *map(str, args)],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=120,
    )


def refused(r, needle):
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert needle in lines[0], lines[0]
    assert "crossed" not in r.stdout and "fell" not in r.stdout  # no trial was run


@pytest.fixture()
def regular_file(tmp_path):
    f = tmp_path / "file.txt"
    f.write_text("keep me")
    yield f
    assert f.read_text() == "keep me"


@pytest.mark.parametrize(
    "args, needle",
    [
        (["cross", "flat", "--json", "{tmp}"], "must end in .json"),
        (["cross", "flat", "--json", "{file}/r.json"], "is not a folder"),
        (["cross", "flat", "--json", "/proc/r.json"], "cannot write in /proc"),
        (["cross", "flat", "--video", "{file}/v.mp4"], "is not a folder"),
        (["cross", "flat", "--plot", "p.txt"], "must end in .png"),
        (["cross", "flat", "--plot", "/proc/p.png"], "cannot write in /proc"),
        (["stand", "flat", "--json", "{file}/r.json"], "is not a folder"),
        (["terrain", "make", "flat", "-o", "{file}/x.npz"], "is not a folder"),
        (["terrain", "show", "flat", "-o", "{tmp}/x.txt"], "must end in .png"),
        (["demo", "--out", "{file}"], "not a folder"),
        (["campaign", "{spec}", "--out", "{file}"], "not a folder"),
        (["learn-costs", "{demos}", "-o", "{tmp}"], "must end in .json"),
        (["learn-costs", "{demos}", "-o", "/proc/w.json"], "cannot write in /proc"),
        (["cross", "flat", "--time-limit", "0"], "--time-limit"),
        (["cross", "flat", "--time-limit", "-1"], "--time-limit"),
        (["cross", "flat", "--time-limit", "nan"], "--time-limit"),
        (["cross", "flat", "--time-limit", "inf"], "--time-limit"),
        (["cross", "rocks", "--height-cm", "1e9"], "--height-cm"),
        (["stand", "flat", "--seed", "-1"], "--seed"),
        (["teach", "flat", "--port", "70000", "-o", "{tmp}/d.json", "--no-browser"], "--port"),
        (["campaign", "{spec}", "--workers", "0"], "--workers"),
    ],
)
def test_refused_before_any_work(tmp_path, regular_file, args, needle):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    fill = dict(
        tmp=tmp_path,
        file=regular_file,
        spec=os.path.join(root, "experiments", "stand.toml"),
        demos=os.path.join(root, "experiments", "demos", "train-rocks-A0-8cm.json"),
    )
    t0 = time.perf_counter()
    r = roughdog(*[a.format(**fill) for a in args])
    refused(r, needle)
    assert time.perf_counter() - t0 < 30.0


def test_an_unknown_gl_backend_is_named():
    refused(roughdog("stand", "flat", env={"MUJOCO_GL": "nonsense"}), "MUJOCO_GL='nonsense'")


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda h: h.__setitem__((slice(125, 135), slice(105, 115)), 0.5), "into the trunk"),
        (lambda h: h.__setitem__(slice(None), 1e6), "from zero"),
    ],
)
def test_a_map_the_robot_cannot_start_on_is_bad_input_not_a_fall(tmp_path, make, needle):
    h = np.zeros((300, 400))
    make(h)
    path = tmp_path / "bad.npz"
    np.savez(
        path,
        heights=h,
        resolution=0.005,
        origin=[0.0, 0.0],
        start=[0.55, 0.65, 0.0],
        goal=[1.8, 0.65],
    )
    refused(roughdog("cross", path), needle)


def test_a_campaign_name_cannot_leave_the_campaigns_folder(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('name = "../../../x"\nseeds = 1\n[[courses]]\nterrain = "flat"\n[configs.a]\n')
    refused(roughdog("campaign", spec, cwd=tmp_path), "'name' must be")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]


def test_a_spec_that_is_not_utf8_is_refused(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_bytes(b'name = "\xff\xfe"\n')
    refused(roughdog("campaign", spec), "not UTF-8")
