"""The CLI as a user runs it: a subprocess, exit codes 0 / 1 / 2, one-line errors."""

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from roughdog.terrain import TERRAIN_CLASSES, load_npz

ROOT = pathlib.Path(__file__).resolve().parents[1]


def roughdog(*args, cwd=None):
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    return subprocess.run(
        [sys.executable, "-m", "roughdog.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=300,
    )


def test_help_for_every_command():
    for args in (
        [],
        ["terrain"],
        ["terrain", "make"],
        ["terrain", "show"],
        ["stand"],
        ["campaign"],
        ["demo"],
        ["cross"],
        ["teach"],
        ["learn-costs"],
    ):
        r = roughdog(*args, "--help")
        assert r.returncode == 0 and "usage" in r.stdout


def test_terrain_list_names_every_class_and_its_shapes():
    r = roughdog("terrain", "list")
    assert r.returncode == 0
    classes = [line for line in r.stdout.splitlines() if not line.startswith(" ")]
    assert classes == list(TERRAIN_CLASSES)
    shapes = [line.split()[0] for line in r.stdout.splitlines() if line.startswith("  ")]
    assert shapes.count("boulders") == 2 and "stones" in shapes and "slanted" in shapes


def test_terrain_make_takes_a_shape(tmp_path):
    out = tmp_path / "stones.npz"
    r = roughdog("terrain", "make", "rocks", "--shape", "stones", "--height-cm", 7.8, "-o", out)
    assert r.returncode == 0, r.stderr
    assert "rocks-stones-A0-7.8cm" in r.stdout and load_npz(out).terrain_id == "rocks"


def test_terrain_make_with_no_class_writes_a_course_of_no_class(tmp_path):
    out = tmp_path / "gap.npz"
    r = roughdog("terrain", "make", "gap", "--height-cm", 4.2, "--no-class", "-o", out)
    assert r.returncode == 0, r.stderr
    assert "gap-A0-4.2cm-noclass" in r.stdout and load_npz(out).terrain_id == ""


def test_terrain_make_writes_a_loadable_course_and_show_draws_it(tmp_path):
    out = tmp_path / "steps.npz"
    r = roughdog("terrain", "make", "steps", "--height-cm", 8, "--seed", 2, "-o", out)
    assert r.returncode == 0, r.stderr
    course = load_npz(out)
    assert course.terrain_id == "steps"
    assert 100 * course.max_height_m == pytest.approx(8.0, abs=0.1)
    png = tmp_path / "steps.png"
    r = roughdog("terrain", "show", out, "-o", png)
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    r = roughdog("terrain", "show", "barrier", "--height-cm", 5, "-o", tmp_path / "b.png")
    assert r.returncode == 0 and (tmp_path / "b.png").exists()


@pytest.mark.parametrize(
    "args, needle",
    [
        (["terrain", "make", "lava", "-o", "x.npz"], "lava"),
        (["terrain", "make", "rocks", "--height-cm", "-3", "-o", "x.npz"], "height"),
        (["terrain", "make", "rocks", "-o", "x.txt"], ".npz"),
        (["terrain", "make", "rocks", "--shape", "pebbles", "-o", "x.npz"], "pebbles"),
        (["terrain", "show", "missing.npz", "-o", "x.png"], "missing.npz"),
        (["stand", "--profile", "moon"], "moon"),
        (["stand", "--height-cm", "abc"], "abc"),
        (["campaign", "nope.toml"], "nope.toml"),
        (["frobnicate"], "frobnicate"),
    ],
)
def test_bad_input_exits_2_with_one_line_and_no_traceback(tmp_path, args, needle):
    r = roughdog(*args, cwd=tmp_path)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert needle in r.stderr


def test_a_malformed_course_file_is_refused_and_an_existing_output_survives(tmp_path):
    bad = tmp_path / "bad.npz"
    np.savez(
        bad,
        heights=np.full((10, 10), np.nan),
        resolution=0.005,
        origin=[0, 0],
        start=[0.01, 0.01, 0],
        goal=[0.04, 0.01],
    )
    keep = tmp_path / "keep.png"
    keep.write_bytes(b"precious")
    r = roughdog("terrain", "show", bad, "-o", keep)
    assert r.returncode == 2 and "heights" in r.stderr
    assert keep.read_bytes() == b"precious"


def test_stand_runs_and_writes_its_trial_result(tmp_path):
    out = tmp_path / "stand.json"
    r = roughdog("stand", "flat", "--json", out)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("done:")
    result = json.loads(out.read_text())
    assert result["success"] is True and result["fell"] is False
    assert result["config"] == "stand"


def test_campaign_cli_prints_a_summary_and_writes_a_report(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text(
        'name = "c"\nseeds = 2\n[[courses]]\nterrain = "flat"\n'
        '[configs.fast]\nbehaviour = "stand"\nhold_s = 0.2\n'
    )
    r = roughdog("campaign", spec, "--workers", 2, "--out", tmp_path / "o", "--quiet")
    assert r.returncode == 0, r.stderr
    assert "success %" in r.stdout and "flat-A0" in r.stdout
    report = (tmp_path / "o" / "report.md").read_text()
    assert "| flat-A0 | fast | 2 | 100 |" in report


def test_cross_walks_or_by_default_selects_the_gait_and_writes_json_and_plot(tmp_path):
    runs = {}
    for gait in ("walk", None):
        out, png = tmp_path / f"{gait}.json", tmp_path / f"{gait}.png"
        extra = ("--gait", gait) if gait else ()
        r = roughdog("cross", "flat", *extra, "--json", out, "--plot", png)
        assert r.returncode == 0, r.stderr
        assert r.stdout.splitlines()[-1].startswith("crossed:")
        assert png.read_bytes()[:4] == b"\x89PNG"
        runs[gait] = json.loads(out.read_text())
    walk, auto = runs["walk"], runs[None]
    assert walk["success"] and walk["config"] == "walk" and walk["steps"] > 10
    assert auto["success"] and auto["config"] == "auto"
    assert auto["speed_cm_s"] > 2 * walk["speed_cm_s"]  # the selector trots on flat ground


@pytest.mark.parametrize(
    "args, words",
    [
        (("--without", "wings"), "wings"),
        (("--gait", "trot", "--without", "recovery"), "--gait trot"),
        (("--gait", "trot", "--motion-planner", "box"), "--gait trot"),
        (("--gait", "gallop"), "gallop"),
    ],
)
def test_cross_refuses_options_that_do_not_apply(args, words):
    r = roughdog("cross", "flat", *args)
    assert r.returncode == 2 and words in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) <= 2  # argparse adds its usage line


def test_learn_costs_writes_weights_that_cross_loads(tmp_path):
    demos = tmp_path / "demos.json"
    shipped = json.loads((ROOT / "experiments/demos/train-rocks-A0-8cm.json").read_text())
    shipped["footstep_advice"] = shipped["footstep_advice"][:3]
    demos.write_text(json.dumps(shipped))
    out = tmp_path / "w.json"
    r = roughdog("learn-costs", demos, "-o", out, "--only", "footstep")
    assert r.returncode == 0, r.stderr
    assert "learned from 3 footstep and 0 route advice" in r.stdout
    assert len(json.loads(out.read_text())["weights"]) == 25
    r = roughdog("cross", "flat", "--costs", out, "--time-limit", "3")
    assert r.returncode == 1 and r.stdout.splitlines()[-1].startswith("timeout:"), r.stderr


@pytest.mark.parametrize(
    "args, message",
    [
        (["learn-costs", "{tmp}/missing.json", "-o", "{tmp}/w.json"], "cannot read"),
        (["learn-costs", "{root}/experiments/costs/hal.json", "-o", "{tmp}/w.json"], "format"),
        (
            ["teach", "rocks", "-o", "{tmp}/no/such/dir/demos.json", "--no-browser"],
            "does not exist",
        ),
        (
            ["cross", "flat", "--costs", "{root}/experiments/demos/train-rocks-A0-8cm.json"],
            "weights",
        ),
    ],
)
def test_learning_commands_refuse_bad_input(args, message, tmp_path):
    r = roughdog(*(a.format(tmp=tmp_path, root=ROOT) for a in args))
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "w.json").exists()
