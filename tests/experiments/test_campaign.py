"""Campaigns: spec validation, parallel runs, atomic lines, resume after a kill."""

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.experiments.campaign import (
    TRIALS_FILE,
    load_spec,
    parse_spec,
    read_results,
    run_campaign,
)
from roughdog.experiments.metrics import mean_ci95
from roughdog.experiments.report import summarize, text_table
from roughdog.experiments.trial import TrialResult, course_identity
from roughdog.sim.profiles import PROFILES
from roughdog.terrain.courses import load_course, pool_labels

SPEC = """
name = "t"
seeds = [0, 1]
[[courses]]
terrain = "flat"
height_cm = 5
[configs.quick]
behaviour = "stand"
profile = "ideal"
time_limit_s = 8.0
hold_s = 0.2
shift_s = 0.6
"""

KEYS = [
    "terrain",
    "terrain_id",
    "max_height_cm",
    "seed",
    "config",
    "success",
    "fell",
    "timeout",
    "time_s",
    "distance_m",
    "speed_cm_s",
    "recoveries",
    "foot_tracking_error_cm",
    "steps",
    "wall_s",
    "realtime_factor",
    "error",
    "identity",
    "stopped_for",
    "time_by_gait_s",
    "analyses",
]


def test_trial_json_has_exactly_the_documented_keys(tmp_path):
    results = run_campaign(parse_spec(SPEC), tmp_path, workers=1, progress=False)
    assert len(results) == 2
    line = (tmp_path / TRIALS_FILE).read_text().splitlines()[0]
    assert list(json.loads(line)) == KEYS
    assert all(r.success and not r.fell for r in results)


def test_parallel_campaign_equals_serial(tmp_path):
    serial = run_campaign(parse_spec(SPEC), tmp_path / "a", workers=1, progress=False)
    parallel = run_campaign(parse_spec(SPEC), tmp_path / "b", workers=2, progress=False)
    strip = lambda rs: sorted((r.seed, r.time_s, r.distance_m, r.success) for r in rs)  # noqa
    assert strip(serial) == strip(parallel)


def test_resume_skips_finished_trials_and_drops_a_torn_line(tmp_path):
    spec = parse_spec(SPEC)
    first = run_campaign(spec, tmp_path, workers=1, progress=False)
    path = tmp_path / TRIALS_FILE
    lines = path.read_text().splitlines()
    # As if killed while writing the second line.
    path.write_text(lines[0] + "\n" + lines[1][: len(lines[1]) // 2])
    again = run_campaign(spec, tmp_path, workers=1, progress=False)
    assert len(again) == 2
    assert sorted(r.seed for r in again) == [0, 1]
    assert path.read_text().count("\n") == 2
    assert again[0] == first[0]  # the finished trial was kept, not redone


def test_killed_campaign_resumes_without_redoing_or_losing_a_trial(tmp_path):
    spec_path = tmp_path / "spec.toml"
    spec_path.write_text(SPEC.replace("seeds = [0, 1]", "seeds = 6"))
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "roughdog.cli",
        "campaign",
        str(spec_path),
        "--out",
        str(out),
        "--workers",
        "1",
        "--quiet",
    ]
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    path = out / TRIALS_FILE
    deadline = time.time() + 60
    while time.time() < deadline and (not path.exists() or path.read_text().count("\n") < 2):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    n_before = path.read_text().count("\n")
    assert 2 <= n_before < 6
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    results = read_results(path)
    assert sorted(r.seed for r in results) == list(range(6))
    assert (out / "report.md").exists()


@pytest.mark.parametrize(
    "bad, message",
    [
        ("seeds = [0]\n[configs.a]\nbehaviour='stand'", "missing 'courses'"),
        ("seeds = 'x'\n[[courses]]\nterrain='flat'\n[configs.a]", "'seeds' must be"),
        ("seeds = 1\n[[courses]]\nterrain='lava'\n[configs.a]", "unknown 'lava'"),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nbehaviour='fly'",
            "unknown behaviour",
        ),
        ("seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nprofile='moon'", "unknown profile"),
        ("seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nwobble=1", "unknown option"),
        ("seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nhold_s='long'", "must be a number"),
        # Types and ranges are checked when the spec is read, never coerced (issue 22's list).
        ("seeds = 1\ncourses = 5\n[configs.a]", "'courses' must be a non-empty list"),
        ("seeds = 1\ncourses = [1]\n[configs.a]", "expected a table"),
        ("seeds = 1\n[[courses]]\nterrain='flat'\n[configs]\na = 5", "configs.a must be a table"),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nbehaviour = []",
            "'behaviour' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nheight_cm='abc'\n[configs.a]",
            "'height_cm' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nheight_cm=true\n[configs.a]",
            "'height_cm' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nheight_cm=nan\n[configs.a]",
            "'height_cm' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nheight_cm=1e6\n[configs.a]",
            "'height_cm' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nboard_seed='x'\n[configs.a]",
            "'board_seed' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nboard_seed=1.7\n[configs.a]",
            "'board_seed' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nboard_seed=-1\n[configs.a]",
            "'board_seed' must be",
        ),
        ("seeds = 1\n[[courses]]\nterrain=5\n[configs.a]", "'terrain' must be"),
        ("seeds = 1\n[[courses]]\nterrain='rocks'\nfamily='C'\n[configs.a]", "'family' must be"),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\ntime_limit_s='x'",
            "'time_limit_s' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\ntime_limit_s=-5.0",
            "'time_limit_s' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\ntime_limit_s=nan",
            "'time_limit_s' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\ntime_limit_s=inf",
            "'time_limit_s' must be",
        ),
        ("seeds = [-1]\n[[courses]]\nterrain='flat'\n[configs.a]", "'seeds' must be"),
        ("seeds = [0, 0]\n[[courses]]\nterrain='flat'\n[configs.a]", "listed twice"),
        ("seeds = 100000000\n[[courses]]\nterrain='flat'\n[configs.a]", "at most 10000"),
        (
            "seeds = {first = 0, count = 100000000}\n[[courses]]\nterrain='flat'\n[configs.a]",
            "at most 10000",
        ),
        ("seeds = [1.5]\n[[courses]]\nterrain='flat'\n[configs.a]", "'seeds' must be"),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\n[[courses]]\nterrain='rocks'\n[configs.a]",
            "listed twice",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nboard_seeds=[3, 3]\n[configs.a]",
            "listed twice",
        ),
        (
            "seeds = 10000\n[[courses]]\nterrain='flat'\nboard_seeds=20\n[configs.a]",
            "trials, at most",
        ),
        (
            "name = '../../../x'\nseeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]",
            "'name' must be",
        ),
        ("name = 5\nseeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]", "'name' must be"),
        ("nmae = 'x'\nseeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]", "unknown key"),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nbehaviour='walk'\nd_body_m=-5.0",
            "d_body_m",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nbehaviour='walk'\nhorizon=2.0",
            "must be an integer",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nbehaviour='walk'\nalpha=nan",
            "alpha",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nbehaviour='walk'\nrecovery=1",
            "true or false",
        ),
        ("seeds = 1\n[[courses]]\nterrain='flat'\ncolour='red'\n[configs.a]", "unknown key"),
        ("seeds = [0\n", "not valid TOML"),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nboard_seed=1\nboard_seeds=2\n[configs.a]",
            "not both",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='rocks'\nboard_seeds=0\n[configs.a]",
            "'board_seeds' must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nprofile={base='hw', lag=1}",
            "unknown key 'lag'",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\nprofile={base='mars'}",
            "unknown profile",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\n"
            "profile={base='hw', friction_range=[0.9]}",
            "friction_range must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\n"
            "profile={base='hw', latency_cycles=0.5}",
            "latency_cycles must be",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\n"
            "profile={base='hw', shin_collisions=0}",
            "shin_collisions must be true or false",
        ),
        ("seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\ngait='gallop'", "'gait' must be"),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\ngait='trot'\nbehaviour='walk'",
            "disagree",
        ),
        (
            "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\ngait='trot'\nalpha=0.5",
            "unknown option",  # a walk option, not the trot's
        ),
    ],
)
def test_bad_specs_are_refused_with_a_reason(bad, message):
    with pytest.raises(RoughdogError, match=message):
        parse_spec(bad)


def test_a_selectors_time_in_each_gait_is_summed_and_reported_as_a_trot_share():
    from roughdog.experiments.trial import time_by_gait_s

    split = time_by_gait_s(((0.0, "walk"), (2.0, "trot"), (5.0, "walk")), 6.0)
    assert split == {"walk": 3.0, "trot": 3.0}
    assert time_by_gait_s((), 6.0) == {}
    base = dict(
        terrain="x", terrain_id="", max_height_cm=1.0, seed=0, success=True, fell=False,
        timeout=False, time_s=6.0, distance_m=1.0, speed_cm_s=10.0, recoveries=0,
        foot_tracking_error_cm=None, steps=4, wall_s=1.0, realtime_factor=6.0,
    )  # fmt: skip
    runs = [
        TrialResult(config="auto", time_by_gait_s=split, **base),
        TrialResult(config="auto", time_by_gait_s={"trot": 6.0}, **base),
        TrialResult(config="walk", **base),
    ]
    rows = summarize(runs)
    assert [r.trot_pct for r in rows] == [75.0, None]
    table = text_table(rows)
    assert "trot %" in table.splitlines()[0]
    assert table.splitlines()[2].split()[-1] == "75" and table.splitlines()[3].split()[-1] == "-"


def test_a_gait_names_its_behaviour():
    spec = parse_spec(
        "seeds = 1\n[[courses]]\nterrain='flat'\n[configs.a]\ngait='auto'\ntrot_step_s=0.3\n"
        "[configs.b]\ngait='walk'\nbehaviour='walk'"
    )
    a, b = spec.configs
    assert (a.behaviour, dict(a.options)) == ("auto", {"trot_step_s": 0.3})
    assert b.behaviour == "walk"
    assert a.resolved()["config"]["trot_step_s"] == 0.3


def test_summary_reports_success_and_speed_with_a_t_interval():
    base = dict(
        terrain="x",
        terrain_id="rocks",
        max_height_cm=6.4,
        config="c",
        fell=False,
        timeout=False,
        time_s=10.0,
        distance_m=0.7,
        recoveries=0,
        foot_tracking_error_cm=None,
        steps=10,
        wall_s=1.0,
        realtime_factor=10.0,
    )
    rs = [
        TrialResult(seed=i, success=i < 3, speed_cm_s=s, **base)
        for i, s in enumerate([6.0, 7.0, 8.0, 1.0])
    ]
    (row,) = summarize(rs)
    assert row.n == 4 and row.success_pct == 75.0
    mean, half = row.speed_cm_s
    assert mean == pytest.approx(7.0)
    assert half == pytest.approx(4.302653 * 1.0 / 3**0.5, rel=1e-5)  # t(0.975, 2) s/sqrt(n)
    assert "75" in text_table([row])
    assert mean_ci95([]) != mean_ci95([])  # NaN for no data


def test_paper_tables_are_set_beside_ours():
    from roughdog.experiments.report import campaign_report

    base = dict(
        terrain_id="rocks",
        fell=False,
        timeout=False,
        time_s=30.0,
        distance_m=1.7,
        recoveries=1,
        foot_tracking_error_cm=1.5,
        steps=40,
        wall_s=5.0,
        realtime_factor=6.0,
        speed_cm_s=5.0,
        success=True,
    )
    rs = [
        TrialResult(terrain="rocks-B0-10.5cm", max_height_cm=10.5, seed=s, config="all", **base)
        for s in range(2)
    ]
    text = campaign_report("table2", summarize(rs), command="x", results=rs)
    assert "| 10.5 | all | 100 | 95 |" in text  # ours 100 %, the paper's 95 %
    rs4 = [
        dataclasses.replace(r, terrain="rocks-B0-6.4cm", max_height_cm=6.4, config="box")
        for r in rs
    ]
    text4 = campaign_report("table4", summarize(rs4), command="x", results=rs4)
    assert "5.99 ± 0.07" in text4 and "| 6.4 | box | 100 / 100 |" in text4
    rs6 = [
        dataclasses.replace(
            r,
            terrain="rocks-B0-11.7cm",
            max_height_cm=11.7,
            config=c,
            success=(c == "hal"),
            fell=(c != "hal"),
        )
        for r in rs
        for c in ("hal", "uniform", "hand-set")
    ]
    text6 = campaign_report("table6", summarize(rs6), command="x", results=rs6)
    assert "| rocks-B0-11.7cm | hal | 100 | 30.00 ± 0.00 | 33.46 |" in text6
    assert "| rocks-B0-11.7cm | uniform | 0 | fell | fell |" in text6
    assert "| rocks-B0-11.7cm | hand-set | 0 | fell | n/a |" in text6
    rs8 = [
        dataclasses.replace(
            r, terrain="v_ditch-Bx10-10.8cm", max_height_cm=10.8, config="auto",
            time_by_gait_s={"trot": 30.0},
        )
        for r in rs
    ]  # fmt: skip
    rs8 = [dataclasses.replace(r, terrain=f"v_ditch-B{r.seed}-10.8cm") for r in rs8]
    pool = {r.terrain: "v_ditch-Bx10-10.8cm" for r in rs8}  # boards pooled into one row
    text8 = campaign_report("table8_trot", summarize(rs8, pool), command="x", results=rs8)
    assert "| v_ditch | 10.8 | auto | 100 | 5.00 ± 0.00 | 100 | 16.8 (3 of 3) |" in text8


def test_trials_run_seed_major_so_a_stopped_campaign_is_balanced():
    spec = parse_spec(
        SPEC.replace("[configs.quick]", '[configs.other]\nbehaviour = "stand"\n[configs.quick]')
    )
    order = spec.trials()
    cells = len(spec.courses) * len(spec.configs)
    assert cells == 2
    assert [s for _, s, _ in order[:cells]] == [0] * cells
    assert {k.name for _, _, k in order[:cells]} == {"other", "quick"}


def test_board_seeds_give_one_course_per_board():
    spec = parse_spec(
        "seeds = [0]\n[[courses]]\nterrain = 'rocks'\nheight_cm = 8.0\n"
        "board_seeds = 3\n[[courses]]\nterrain = 'rocks'\nfamily = 'B'\n"
        "board_seeds = [5, 9]\n[configs.a]\nbehaviour = 'stand'\n"
    )
    assert [(c.board_seed, c.family, c.height_cm) for c in spec.courses] == [
        (0, "A", 8.0),
        (1, "A", 8.0),
        (2, "A", 8.0),
        (5, "B", 6.4),
        (9, "B", 6.4),
    ]
    assert len({c.label for c in spec.courses}) == 5  # each board its own row of the report


def test_shapes_give_one_course_per_shape_and_the_first_keeps_its_identity():
    spec = parse_spec(
        "seeds = [0]\n[[courses]]\nterrain = 'rocks'\nheight_cm = 7.8\nfamily = 'B'\n"
        "shapes = 'all'\nboard_seeds = 2\n[configs.a]\nbehaviour = 'stand'\n"
    )
    assert [(c.shape, c.board_seed) for c in spec.courses][:3] == [
        (None, 0),
        (None, 1),
        ("boulders", 0),
    ]
    assert len(spec.courses) == 8 and len({c.label for c in spec.courses}) == 8
    labels = pool_labels(spec.courses)
    assert labels["rocks-stones-B1-7.8cm"] == "rocks-stones-Bx2-7.8cm"
    named = parse_spec(
        "seeds = [0]\n[[courses]]\nterrain = 'rocks'\nshape = 'mosaic'\n"
        "[configs.a]\nbehaviour = 'stand'\n"
    )
    plain = parse_spec(
        "seeds = [0]\n[[courses]]\nterrain = 'rocks'\n[configs.a]\nbehaviour = 'stand'\n"
    )
    assert course_identity(named.courses[0]) == course_identity(plain.courses[0])
    assert "shape" not in course_identity(plain.courses[0])  # hashes as before shapes existed


def test_a_course_given_no_class_is_its_own_row_loaded_without_one():
    spec = parse_spec(
        "seeds = [0]\n[[courses]]\nterrain = 'gap'\nheight_cm = 4.2\nboard_seeds = 2\n"
        "[[courses]]\nterrain = 'gap'\nheight_cm = 4.2\nboard_seeds = 2\nclassed = false\n"
        "[configs.a]\nbehaviour = 'stand'\n"
    )
    classed, bare = spec.courses[0], spec.courses[2]
    assert (classed.label, bare.label) == ("gap-A0-4.2cm", "gap-noclass-A0-4.2cm")
    assert load_course(classed).terrain_id == "gap" and load_course(bare).terrain_id == ""
    np.testing.assert_array_equal(load_course(classed).heights, load_course(bare).heights)
    assert set(pool_labels(spec.courses).values()) == {"gap-Ax2-4.2cm", "gap-noclass-Ax2-4.2cm"}
    assert "classed" not in course_identity(classed)  # hashes as before the option existed
    assert course_identity(bare)["classed"] is False
    with pytest.raises(RoughdogError, match="'classed' must be true or false, got 'no'"):
        parse_spec(
            "seeds = [0]\n[[courses]]\nterrain = 'gap'\nclassed = 'no'\n"
            "[configs.a]\nbehaviour = 'stand'\n"
        )


@pytest.mark.parametrize(
    ("courses", "needle"),
    [
        ("terrain = 'rocks'\nshape = 'pebbles'", "rocks has no shape 'pebbles'"),
        ("terrain = 'rocks'\nshape = 'stones'\nshapes = ['blocks']", "not both"),
        ("terrain = 'rocks'\nshapes = ['stones', 'stones']", "listed twice"),
        ("terrain = 'rocks'\nshapes = []", "list of names"),
        ("terrain = 'x.npz'\nshape = 'stones'", "needs a terrain class"),
    ],
)
def test_bad_shapes_are_refused(courses, needle):
    with pytest.raises(RoughdogError, match=needle):
        parse_spec(f"seeds = [0]\n[[courses]]\n{courses}\n[configs.a]\nbehaviour = 'stand'\n")


def test_boards_of_one_kind_pool_into_one_row():
    spec = parse_spec(
        "seeds = [0]\n[[courses]]\nterrain = 'rocks'\nboard_seeds = 3\n"
        "[[courses]]\nterrain = 'rocks'\nboard_seed = 7\nheight_cm = 8.0\n"
        "[configs.a]\nbehaviour = 'stand'\n"
    )
    assert [c.pool_label(3) for c in spec.courses[:3]] == ["rocks-Ax3-6.4cm"] * 3
    assert spec.courses[3].pool_label(1) == spec.courses[3].label == "rocks-A7-8cm"
    base = dict(
        terrain_id="rocks",
        max_height_cm=6.4,
        config="a",
        fell=False,
        timeout=False,
        time_s=10.0,
        distance_m=0.7,
        speed_cm_s=7.0,
        recoveries=0,
        foot_tracking_error_cm=None,
        steps=10,
        wall_s=1.0,
        realtime_factor=10.0,
    )
    rs = [
        TrialResult(terrain=c.label, seed=0, success=k != 1, **base)
        for k, c in enumerate(spec.courses[:3])
    ]
    pool = pool_labels(spec.courses)
    assert pool[spec.courses[3].label] == "rocks-A7-8cm"
    (row,) = summarize(rs, pool)
    assert row.terrain == "rocks-Ax3-6.4cm" and row.n == 3
    assert row.success_pct == pytest.approx(200 / 3)


def test_a_profile_variant_changes_only_what_it_names():
    spec = parse_spec(
        "seeds = 1\n[[courses]]\nterrain = 'flat'\n[configs.a]\n"
        "profile = {base = 'hw', latency_cycles = 0, friction_range = [], "
        "shin_collisions = false}\n"
    )
    (cfg,) = spec.configs
    hw = PROFILES["hw"]
    assert cfg.profile == dataclasses.replace(
        hw, name=cfg.profile.name, latency_cycles=0, friction_range=None, shin_collisions=False
    )
    assert cfg.profile.name.startswith("hw,")


def test_a_board_range_names_the_same_courses_as_its_list():
    head = "seeds = 1\n[configs.a]\nbehaviour = 'stand'\n[[courses]]\nterrain = 'rocks'\n"
    ranged = parse_spec(head + "board_seeds = {first = 128, count = 3}\n")
    listed = parse_spec(head + "board_seeds = [128, 129, 130]\n")
    assert ranged.courses == listed.courses and len(ranged.courses) == 3
    for bad in (
        "{first = 128}",
        "{first = -1, count = 2}",
        "{first = 0, count = 0}",
        "{first = 0, count = 2, step = 2}",
    ):
        with pytest.raises(RoughdogError, match="'board_seeds' must be"):
            parse_spec(head + f"board_seeds = {bad}\n")


@pytest.mark.parametrize(
    "name",
    [
        "stand",
        "table2",
        "table4",
        "table6",
        "dev_rocks",
        "disturbances",
        "precursors",
        "precursors_eval",
    ],
)
def test_shipped_specs_parse(name):
    root = Path(__file__).resolve().parents[2]
    spec = load_spec(root / "experiments" / f"{name}.toml")
    assert spec.name == name and spec.trials()


def test_each_configuration_is_paired_run_for_run_with_the_first():
    from math import comb

    from roughdog.experiments.report import campaign_report, paired_rows

    base = dict(
        terrain_id="rocks",
        max_height_cm=10.5,
        fell=False,
        timeout=False,
        time_s=30.0,
        distance_m=1.7,
        speed_cm_s=5.7,
        recoveries=0,
        foot_tracking_error_cm=None,
        steps=40,
        wall_s=5.0,
        realtime_factor=6.0,
    )
    boards = [f"rocks-A{b}-10.5cm" for b in range(10)]
    pool = {t: "rocks-Ax10-10.5cm" for t in boards}
    ok_a = {b for b in range(5)}  # the baseline crosses boards 0-4
    ok_b = {b for b in range(2, 10)}  # the other 2-9: gains 5-9, loses 0 and 1
    rs = [
        TrialResult(terrain=t, seed=0, config=c, success=b in ok, **base)
        for c, ok in (("a", ok_a), ("b", ok_b))
        for b, t in enumerate(boards)
    ]
    rs.append(TrialResult(terrain="rocks-A99-10.5cm", seed=0, config="b", success=True, **base))
    pool["rocks-A99-10.5cm"] = "rocks-Ax10-10.5cm"
    rows = summarize(rs, pool)
    (p,) = paired_rows(rs, rows, pool)
    assert (p.config, p.baseline, p.pairs) == ("b", "a", 10)  # A99 has no partner: left out
    assert (p.successes, p.baseline_successes, p.gained, p.lost) == (8, 5, 5, 2)
    # Exact McNemar: two-sided binomial tail of 2 or fewer of 7 changed pairs going one way.
    assert p.p_value == pytest.approx(2 * sum(comb(7, k) for k in range(3)) / 2**7)
    text = campaign_report("t", rows, command="x", results=rs, pool=pool)
    assert "| rocks-Ax10-10.5cm | b | a | 10 | 8 | 5 | +5 | -2 | 0.45 |" in text
    alone = [r for r in rs if r.config == "a"]  # one configuration: nothing to pair
    assert "Paired" not in campaign_report(
        "t", summarize(alone, pool), command="x", results=alone, pool=pool
    )


def test_stances_are_cut_from_contacts_and_their_sink_measured():
    from roughdog.experiments.metrics import stance_sinks

    t = np.arange(300) * 0.01
    contact = np.zeros((300, 4), dtype=bool)
    feet = np.zeros((300, 4, 3))
    feet[:, :, 2] = 0.05
    contact[20:120, 0] = True  # a stance of 1 s ...
    contact[60:65, 0] = False  # ... with a 50 ms slip off the ground in it
    feet[60:120, 0, 2] = 0.03  # the foot came down 2 cm lower after the slip
    contact[150:160, 0] = True  # 0.1 s: a knock during a swing, not a stance
    contact[200:290, 1] = True  # a second foot, still
    out = stance_sinks(t, contact, feet)
    assert [(leg, round(sink, 6)) for leg, _, sink in out] == [(0, 0.02), (1, 0.0)]
    # A longer gap ends the stance: two stances, the second one still.
    contact[60:80, 0] = False
    assert [(leg, round(sink, 6)) for leg, _, sink in stance_sinks(t, contact, feet)] == [
        (0, 0.0),
        (0, 0.0),
        (1, 0.0),
    ]
    assert len(stance_sinks(t, contact, feet, end_s=1.9)) == 2  # the third starts at 2.0 s


def test_a_slide_is_placed_in_the_window_where_the_foot_first_sank():
    from roughdog.experiments.metrics import feet_slid_between

    t = np.arange(300) * 0.01
    contact = np.zeros((300, 4), dtype=bool)
    feet = np.full((300, 4, 3), 0.05)
    contact[20:120, 0] = contact[30:290, 1] = True
    feet[60:120, 0, 2] = 0.03  # foot 0 sinks 2 cm at 0.6 s
    feet[200:, 1, 2] = 0.04  # foot 1 only 1 cm
    assert feet_slid_between(t, contact, feet, 50, 100, 0.015) == {0}
    assert feet_slid_between(t, contact, feet, 0, 60, 0.015) == set()  # not yet
    assert feet_slid_between(t, contact, feet, 70, 120, 0.015) == set()  # already had
    assert feet_slid_between(t, contact, feet, 150, 300, 0.005) == {1}


def test_a_fall_begins_where_the_tilt_last_rose_past_the_threshold():
    from roughdog.experiments.metrics import fall_onset_index, tilt_deg

    roll = np.radians([0, 12, 3, 5, 11, 20, 45])  # a wobble past 10 deg, then the fall
    rpy = np.column_stack([roll, np.zeros(7), np.ones(7)])
    np.testing.assert_allclose(tilt_deg(rpy), np.degrees(roll), atol=1e-9)
    assert fall_onset_index(tilt_deg(rpy)) == 4
    assert fall_onset_index(tilt_deg(rpy), threshold_deg=30) == 6
    # roll and pitch together: the angle between the trunk's z axis and the world's
    from roughdog.robot.transforms import Rx, Ry, Rz

    roll, pitch, yaw = np.radians([30.0, 40.0, 70.0])
    z_B_W = (Rz(yaw) @ Ry(pitch) @ Rx(roll))[:, 2]
    assert tilt_deg(np.array([[roll, pitch, yaw]]))[0] == pytest.approx(
        np.degrees(np.arccos(z_B_W[2]))
    )
    assert fall_onset_index(np.array([1.0, 2.0, 3.0])) is None  # upright at the end
    assert fall_onset_index(np.array([20.0, 30.0])) is None  # never under: no onset seen
