"""Board generators: every class makes a valid, deterministic course of the requested height."""

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.terrain import TERRAIN_CLASSES, HeightMap, make_course
from roughdog.terrain.generators import BOARD_LEN_M as LONG_BOARDS
from roughdog.terrain.generators import UNCLASSED
from roughdog.terrain.layout import BOARD_LEN_M, GOAL_PLATFORM_LEN_M, START_PLATFORM_LEN_M

PAPER_CLASSES = {
    "flat",
    "rocks",
    "slope",
    "steps",
    "modular_rocks",
    "barrier",
    "modular_logs",
    "logs",
    "gap",
    "sloped_rocks",
    "side_slope",
    "v_ditch",
    "scaled_steps",
}
H = 0.105
BOARD_X0, BOARD_X1 = START_PLATFORM_LEN_M, START_PLATFORM_LEN_M + BOARD_LEN_M


def test_registry_holds_every_class_the_paper_names_and_the_mixed_course():
    assert set(TERRAIN_CLASSES) == PAPER_CLASSES | {"mixed"} and UNCLASSED == {"mixed"}


@pytest.mark.parametrize("terrain_class", TERRAIN_CLASSES)
def test_every_class_makes_a_valid_deterministic_course(terrain_class):
    hm = make_course(terrain_class, height_m=H, seed=7, family="B")
    board_len = LONG_BOARDS.get(terrain_class, BOARD_LEN_M)
    length = START_PLATFORM_LEN_M + board_len + GOAL_PLATFORM_LEN_M
    assert isinstance(hm, HeightMap) and hm.heights.shape == (160, round(length / 0.005))
    assert hm.terrain_id == ("" if terrain_class in UNCLASSED else terrain_class)
    assert hm.name == f"{terrain_class}-B7-10.5cm"
    np.testing.assert_allclose(hm.start, [0.25, 0.0, 0.0], atol=1e-12)
    board_x1 = BOARD_X0 + board_len
    assert board_x1 < hm.goal[0] < hm.extent_m[1] and hm.goal[1] == pytest.approx(0.0)
    again = make_course(terrain_class, height_m=H, seed=7, family="B")
    np.testing.assert_array_equal(again.heights, hm.heights)
    x = hm.x_m
    start_platform = hm.heights[:, x < BOARD_X0]
    goal_platform = hm.heights[:, x >= board_x1]
    assert np.all(start_platform == 0.0)
    assert np.ptp(goal_platform) == 0.0
    assert np.isfinite(hm.heights).all() and hm.heights.max() <= H + 1e-9


@pytest.mark.parametrize("terrain_class", sorted(PAPER_CLASSES - {"flat"}))
@pytest.mark.parametrize("height_m", [0.064, 0.08, 0.117])
def test_board_max_height_is_the_requested_height(terrain_class, height_m):
    for seed in range(2):
        hm = make_course(terrain_class, height_m=height_m, seed=seed)
        assert hm.max_height_m == pytest.approx(height_m, abs=1e-3)


@pytest.mark.parametrize("terrain_class", sorted(PAPER_CLASSES - {"flat"}))
def test_families_and_seeds_give_different_boards(terrain_class):
    a0 = make_course(terrain_class, height_m=H, seed=0, family="A").heights
    b0 = make_course(terrain_class, height_m=H, seed=0, family="B").heights
    a1 = make_course(terrain_class, height_m=H, seed=1, family="A").heights
    assert not np.array_equal(a0, b0) and not np.array_equal(a0, a1)


def test_vertical_faces_are_one_cell_sharp():
    hm = make_course("barrier", height_m=0.08, seed=0)
    row = hm.heights[80]
    jumps = np.flatnonzero(np.diff(row) != 0)
    assert len(jumps) == 2 and np.allclose(np.abs(np.diff(row)[jumps]), 0.08)
    assert (jumps[1] - jumps[0]) * hm.resolution == pytest.approx(0.03)  # wall thickness
    steps = make_course("steps", height_m=0.09, seed=0).heights[80]
    assert np.count_nonzero(np.diff(steps)) == 3 and np.diff(steps).sum() == pytest.approx(0.09)


def test_gap_is_wide_and_deep_with_the_far_side_raised():
    hm = make_course("gap", height_m=0.06, seed=2)
    row = hm.heights[50]
    in_gap = row < -0.1
    assert np.count_nonzero(in_gap) * hm.resolution == pytest.approx(0.145, abs=hm.resolution)
    assert row.min() == pytest.approx(-0.2)
    first, last = np.flatnonzero(in_gap)[[0, -1]]
    assert np.all(row[:first] == 0.0) and np.all(row[last + 1 :] == 0.06)


def test_tilted_boards_are_continuous_with_the_platforms():
    for terrain_class in ("side_slope", "v_ditch", "slope"):
        hm = make_course(terrain_class, height_m=0.1, seed=0)
        assert np.abs(np.diff(hm.heights, axis=1)).max() < 0.01, terrain_class


def test_the_course_can_be_crossed_along_its_centre_line():
    hm = make_course("rocks", height_m=0.08, seed=0)
    assert not hm.crossed_goal(hm.start[:2])
    assert hm.crossed_goal(hm.goal + [0.001, 0.3])
    assert hm.direction == pytest.approx([1.0, 0.0])


def test_resolution_changes_only_the_sampling():
    fine = make_course("barrier", height_m=0.08, seed=0, resolution_m=0.0025)
    coarse = make_course("barrier", height_m=0.08, seed=0)
    assert fine.heights.shape == (320, 880)
    assert fine.max_height_m == pytest.approx(coarse.max_height_m)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        (dict(terrain_class="lava"), "terrain_class"),
        (dict(height_m=0.0), "height_m"),
        (dict(height_m=-0.05), "height_m"),
        (dict(height_m=0.5), "height_m"),
        (dict(height_m=float("nan")), "height_m"),
        (dict(family="C"), "family"),
        (dict(seed=-1), "seed"),
        (dict(seed=1.5), "seed"),
        (dict(resolution_m=0.1), "resolution_m"),
    ],
)
def test_bad_arguments_are_refused(kwargs, key):
    args = dict(terrain_class="rocks", height_m=0.08, seed=0) | kwargs
    with pytest.raises(RoughdogError, match=key) as info:
        make_course(args.pop("terrain_class"), **args)
    if key == "terrain_class":
        assert all(name in str(info.value) for name in TERRAIN_CLASSES)


def test_the_mixed_course_runs_flat_rough_flat_rocks_flat_and_a_step():
    hm = make_course("mixed", height_m=0.08, seed=3, family="A")
    x, z = hm.x_m, hm.heights
    assert hm.terrain_id == "" and hm.max_height_m == pytest.approx(0.08)
    assert np.all(z[:, x < BOARD_X0 + 0.4] == 0.0)  # the first stretch is flat floor
    rough = z[:, (x > BOARD_X0 + 0.6) & (x < BOARD_X0 + 1.0)]  # inside the rough stretch
    assert 0.0 < rough.max() <= 0.3 * 0.08 + 1e-9
    top = z[:, x > BOARD_X0 + 2.6]  # past every stretch: the step's top
    assert np.all(top == pytest.approx(0.04))
