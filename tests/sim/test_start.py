"""A start the robot cannot stand on is refused before a trial, with its reason."""

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.sim.start import check_start
from roughdog.terrain import TERRAIN_CLASSES, HeightMap, make_course


def flat(heights=None, start=(0.55, 0.65, 0.0), res=0.005):
    h = np.zeros((300, 400)) if heights is None else heights
    return HeightMap(h, res, np.zeros(2), np.array(start), np.array([1.8, 0.65]))


@pytest.mark.parametrize("name", TERRAIN_CLASSES)
def test_every_generated_board_starts_cleanly(name):
    check_start(make_course(name, height_m=0.105, seed=0, family="B"))


def test_a_column_under_the_trunk_is_refused():
    h = np.zeros((300, 400))
    h[125:135, 105:115] = 0.5  # 5 cm square, 50 cm tall, under the body centre
    with pytest.raises(RoughdogError, match="rises .* into the trunk"):
        check_start(flat(h))


def test_a_stance_that_does_not_fit_on_the_map_is_refused():
    with pytest.raises(RoughdogError, match="does not fit on the map"):
        check_start(flat(start=(0.02, 0.65, 0.0)))


def test_feet_on_ground_too_uneven_to_stand_on_are_refused():
    h = np.zeros((300, 400))
    h[:130, :] = -0.2  # the right-hand feet stand 20 cm lower than the left
    with pytest.raises(RoughdogError, match="differs by"):
        check_start(flat(h))


def test_a_turned_start_is_checked_in_its_own_frame():
    check_start(flat(start=(0.55, 0.65, np.pi / 2)))
