"""The key-frame engine's set-points stay continuous: a foot raised behind its hip past the
hip's limit, which the IK answers with the same hip angle one turn away, is held at the limit
instead (the servo would reach that angle only by swinging the leg round)."""

import numpy as np

from roughdog.control.maneuvers.keyframes import ScriptedManeuver, ScriptState, keyframe
from roughdog.conventions import Leg
from roughdog.robot.kinematics import feet_ik_B, feet_positions_B
from roughdog.robot.params import LITTLEDOG

FL = int(Leg.FL)
HIP_MAX = float(LITTLEDOG.q_max_all[FL, 1])
# FL's set-points at the limit, and a turn away, as a barrier cross's front foot rising
# behind its hip over the top commanded them (board B2, traced).
Q_AT_LIMIT = np.array([0.23, HIP_MAX, -2.64])
Q_TURN_AWAY = np.array([0.45, -3.46, -2.8])


def _feet_B(q_fl: np.ndarray) -> np.ndarray:
    q = LITTLEDOG.q_home_all.copy()
    q[FL] = q_fl
    return feet_positions_B(q)


def test_the_ik_reaches_the_raised_foot_only_a_turn_away():
    """The oracle for the case below: the path's feet past the limit have no angle beside
    it, and its end only the one a turn away."""
    start, end = _feet_B(Q_AT_LIMIT), _feet_B(Q_TURN_AWAY)
    q, ok = feet_ik_B(end)
    assert ok[FL]
    np.testing.assert_allclose(q[FL], Q_TURN_AWAY, atol=1e-9)
    q, ok = feet_ik_B(0.5 * (start + end))
    assert not ok[FL] and q[FL, 1] == HIP_MAX  # out of range between: clamped at the limit


def test_a_set_point_a_turn_away_is_held_at_the_limit_beside_the_last():
    start = keyframe(0.0, np.zeros(3), np.zeros(3), _feet_B(Q_AT_LIMIT))
    rise = keyframe(0.5, np.zeros(3), np.zeros(3), _feet_B(Q_TURN_AWAY))
    maneuver, state = ScriptedManeuver(), ScriptState([rise], start)
    hips = []
    for _ in range(80):  # the blend, then held at its end
        state, command = maneuver.step(state, None)
        hips.append(command.q_des[FL, 1])
    assert state.finished
    assert min(hips) >= HIP_MAX - 1e-9  # never swung round to the far side
    assert hips[-1] == HIP_MAX
    q_other, _ = feet_ik_B(_feet_B(Q_AT_LIMIT))  # the other legs follow their targets
    np.testing.assert_allclose(command.q_des[1:], q_other[1:], atol=1e-9)
    # Without the hold, the same blend would have commanded the angle a turn away.
    assert maneuver.command(rise, None, 1.0).q_des[FL, 1] < -np.pi
