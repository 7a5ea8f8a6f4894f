"""The behaviour interface: explicit state stepped per cycle, and the hand-over contract (a
behaviour starts from the four-foot stance another left, and says when it can hand over)."""

import numpy as np

from roughdog.control.stand import StandConfig, StandController
from roughdog.control.support import polygon_margin_m
from roughdog.control.walk.config import WalkConfig
from roughdog.control.walk.controller import WalkController
from roughdog.sim.simulator import Simulator
from roughdog.terrain import make_course

ROCKS = make_course("rocks", height_m=0.064, seed=0)
QUICK_STAND = StandConfig(settle_s=0.2, shift_s=0.5, lift_s=0.2, hold_s=0.2, lower_s=0.2)


def test_the_walk_starts_from_the_stance_the_stand_left_and_walks_on():
    sim = Simulator(ROCKS, profile="hw", seed=0)
    stand = StandController(QUICK_STAND)
    est = sim.estimate()
    state = stand.start(est)
    lifted = []
    while not state.done:
        ok = stand.can_hand_over(state, est)  # for the cycle about to be commanded
        state, command = stand.step(state, est)
        lifted.append((state.lifted_leg, ok))
        est = sim.cycle(command)
    assert {leg for leg, _ in lifted} == {None, 0, 1, 2, 3}
    assert not any(ok for leg, ok in lifted if leg is not None)  # never with a foot up
    assert est.contact.all()
    walk = WalkController(WalkConfig(), ROCKS)
    x0 = est.p_WB[0]
    state = walk.start(est)
    for _ in range(800):
        state, command = walk.step(state, est)
        est = sim.cycle(command)
        assert sim.fall_reason() == ""
    assert est.p_WB[0] - x0 > 0.2 and walk.telemetry_of(state).steps >= 12


def test_the_walk_hands_over_only_at_step_boundaries_on_four_feet():
    sim = Simulator(ROCKS, profile="ideal", seed=0)
    walk = WalkController(WalkConfig(), ROCKS)
    est = sim.estimate()
    state = walk.start(est)
    boundaries = 0
    for _ in range(1000):
        if walk.can_hand_over(state, est):
            boundaries += 1
            k, _ = state.plan.swing_at(state.t_plan)
            assert k is None  # no swing under way
            # Statically stable: every foot on the ground, the true COG over their polygon.
            assert sim.physics.foot_contacts()[0].all()
            feet = sim.physics.foot_positions_W()[:, :2]
            assert polygon_margin_m(sim.physics.cog_W()[:2], feet) > 0.0
        state, command = walk.step(state, est)
        est = sim.cycle(command)
    steps = walk.telemetry_of(state).steps
    assert boundaries >= steps // 3 > 5  # most plans (a pair of steps, or one) begin one


def test_two_walks_keep_their_states_apart():
    """One controller, two states: stepping one leaves the other as it was."""
    sim_a, sim_b = (Simulator(ROCKS, profile="ideal", seed=0) for _ in range(2))
    walk = WalkController(WalkConfig(), ROCKS)
    a = walk.start(sim_a.estimate())
    b = walk.start(sim_b.estimate())
    b_before = (b.t_plan, b.stance_W.copy(), b.steps)
    est = sim_a.estimate()
    for _ in range(150):
        a, command = walk.step(a, est)
        est = sim_a.cycle(command)
    assert a.t_plan != b_before[0] or a.steps > 0
    assert (b.t_plan, b.steps) == (b_before[0], b_before[2])
    np.testing.assert_array_equal(b.stance_W, b_before[1])
