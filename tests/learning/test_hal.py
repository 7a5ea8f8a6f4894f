"""HAL: advice made by a known weight vector is learned back (the plans under the learned
weights agree with it), every constraint is accounted for, and advice that is bad or would
teach nothing is refused by its place in the file."""

import dataclasses

import numpy as np
import pytest

from roughdog import RoughdogError
from roughdog.control.walk.config import WalkConfig
from roughdog.conventions import WALK_CYCLE
from roughdog.learning.demos import Demonstrations, FootstepAdvice, RouteAdvice
from roughdog.learning.hal import advised_course, expert_path, learn_costs
from roughdog.planning.footstep_cost import CostWeights
from roughdog.planning.footsteps import FootstepConfig, FootstepPlanner
from roughdog.planning.route import Route
from roughdog.planning.route_planner import RoutePlanner
from roughdog.planning.stance import home_feet_W
from roughdog.terrain.courses import CourseSpec, load_course

WALK = WalkConfig().footstep_config()  # the walk being taught
SPEC = CourseSpec("rocks", 8.0, 3, "A")
TRUE_W = CostWeights.only(
    std_7_m=150.0,
    dist_nominal_m=30.0,
    max_rel_7_m=20.0,
    min_rel_11_m=-20.0,
    slope_out_x_11=-1.0,
    const=1.0,
)


def synthetic_demos(n_steps=20):
    """Footstep advice: the cheapest reachable candidate under TRUE_W at stances of a
    kinematic walk; route advice: the route planner's path under TRUE_W."""
    course = load_course(SPEC)
    # The walk being taught decides which candidates are feasible; its pace is the planner's
    # default, shorter one, so that the 70 stances stay on the board.
    config = dataclasses.replace(WALK, d_body_m=FootstepConfig().d_body_m)
    fp = FootstepPlanner(course, Route.straight(course), config=config, weights=TRUE_W)
    feet = home_feet_W(course.start[:2], 0.0, 0.0)
    feet[:, 2] = course.height(feet[:, 0], feet[:, 1]) + fp.params.foot_radius_m
    advice = []
    for k in range(30 + 2 * n_steps):
        leg = WALK_CYCLE[k % 4]
        if k >= 30 and k % 2 == 0:
            centre, yaw = fp.box_frame(feet)
            cand = fp.evaluate(feet, leg, frame=(centre, yaw))
            best = np.flatnonzero(cand.feasible)[np.argmin(cand.cost[cand.feasible])]
            advice.append(
                FootstepAdvice(SPEC.label, leg, feet.copy(), centre, yaw, cand.p_W[best, :2])
            )
        feet[int(leg)] = fp.plan(feet, leg, horizon=1).p_W_target
    path = RoutePlanner(course, TRUE_W).cells_from(course.start[:2])
    return Demonstrations({SPEC.label: SPEC}, (RouteAdvice(SPEC.label, path),), tuple(advice))


@pytest.fixture(scope="module")
def learned():
    demos = synthetic_demos()
    return demos, learn_costs(demos, footsteps=WALK)


def test_learned_weights_reproduce_the_advice(learned):
    demos, result = learned
    assert result.ok and result.converged
    w = result.weights.to_vector()
    fp = advised_course(SPEC, WALK).footsteps
    for a in demos.footstep_advice:
        cand = fp.evaluate(a.stance_W_m, a.leg, frame=(a.box_centre_xy_m, a.box_yaw_rad))
        ok = np.flatnonzero(cand.feasible)
        best = ok[np.argmin(cand.phi[ok] @ w)]
        assert np.linalg.norm(cand.p_W[best, :2] - a.foothold_xy_m) < 1e-9
    course = load_course(SPEC)
    path = RoutePlanner(course, result.weights).cells_from(course.start[:2])
    expert = demos.route_advice[0].path_xy_m
    d = np.linalg.norm(path[:, None] - expert[None], axis=2)
    assert max(d.min(axis=0).max(), d.min(axis=1).max()) <= 0.02


def test_every_constraint_is_accounted_for(learned):
    demos, result = learned
    fp = advised_course(SPEC, WALK).footsteps
    for a, n in zip(demos.footstep_advice, result.footstep_constraints):
        cand = fp.evaluate(a.stance_W_m, a.leg, frame=(a.box_centre_xy_m, a.box_yaw_rad))
        assert n == cand.feasible.sum() - 1  # every other reachable candidate of the box
    assert len(result.footstep_slack) == len(demos.footstep_advice)
    assert len(result.route_slack) == len(demos.route_advice) == len(result.route_constraints)
    assert result.route_constraints[0] >= 1  # the first weights' route was beaten at least once


def test_uniform_weights_disagree_with_the_advice():
    """The check above can fail: weights that were not learned miss the advice."""
    demos = synthetic_demos(n_steps=8)
    fp = advised_course(SPEC, WALK).footsteps
    w = CostWeights.only(const=1.0, dist_nominal_m=1.0).to_vector()
    misses = 0
    for a in demos.footstep_advice:
        cand = fp.evaluate(a.stance_W_m, a.leg, frame=(a.box_centre_xy_m, a.box_yaw_rad))
        ok = np.flatnonzero(cand.feasible)
        misses += (
            np.linalg.norm(cand.p_W[ok[np.argmin(cand.phi[ok] @ w)], :2] - a.foothold_xy_m) > 1e-9
        )
    assert misses >= 2


def test_one_kind_of_advice_alone_is_enough_to_run():
    demos = synthetic_demos(n_steps=4)
    steps_only = Demonstrations(demos.courses, (), demos.footstep_advice)
    route_only = Demonstrations(demos.courses, demos.route_advice, ())
    assert learn_costs(steps_only, footsteps=WALK).ok and learn_costs(route_only, footsteps=WALK).ok
    with pytest.raises(RoughdogError, match="no advice"):
        learn_costs(Demonstrations(demos.courses), footsteps=WALK)


def test_bad_advice_is_refused_by_name():
    demos = dataclasses.replace(synthetic_demos(n_steps=1), source="d.json")
    a = demos.footstep_advice[0]

    def refused(message, steps=(), routes=()):
        with pytest.raises(RoughdogError, match=message) as info:
            learn_costs(
                dataclasses.replace(demos, route_advice=routes, footstep_advice=steps),
                footsteps=WALK,
            )
        assert str(info.value).startswith("d.json: ") and "\n" not in str(info.value)

    far = dataclasses.replace(a, foothold_xy_m=a.foothold_xy_m + 0.2)
    refused(r"footstep_advice\[1\]: .*outside that step's search box", (a, far))
    short = RouteAdvice(SPEC.label, np.array([[0.3, 0.0], [1.0, 0.0]]))
    refused(r"route_advice\[0\]: .*does not reach the goal", routes=(short,))
    cut = expert_path(
        RouteAdvice(SPEC.label, np.array([[0.3, 0.0], [2.1, 0.0]])), advised_course(SPEC, WALK)
    )
    assert cut[-1] == pytest.approx([load_course(SPEC).goal[0], 0.0])


def test_advice_off_the_map_is_refused_not_ignored():
    """The issue's file: four stance feet at (100, 100) m gave exit 0 with no constraint."""
    demos = dataclasses.replace(synthetic_demos(n_steps=1), source="d.json")
    a, r = demos.footstep_advice[0], demos.route_advice[0]
    stance = a.stance_W_m.copy()
    stance[:, :2] = 100.0
    path = r.path_xy_m.copy()
    path[3] = [1.0, 0.6]
    for steps, routes, where in [
        (
            (a, dataclasses.replace(a, stance_W_m=stance)),
            (),
            r"footstep_advice\[1\].stance_W_m\[0\]",
        ),
        (
            (dataclasses.replace(a, foothold_xy_m=np.array([-1.0, 0.0])),),
            (),
            r"footstep_advice\[0\].foothold_xy_m",
        ),
        ((), (r, RouteAdvice(r.course, path)), r"route_advice\[1\].path_xy_m\[3\]"),
    ]:
        with pytest.raises(
            RoughdogError,
            match=f"^d.json: {where}: .* m is off the map of course "
            f"'{SPEC.label}' \\(x 0.003 to 2.197 m",
        ):
            learn_costs(
                dataclasses.replace(demos, route_advice=routes, footstep_advice=steps),
                footsteps=WALK,
            )


def test_advice_with_nothing_to_beat_is_refused():
    """A stance the robot cannot stand in (feet a metre above the ground) reaches no foothold
    of the box: the advice would add no constraint, so it is refused, not counted as taught."""
    demos = synthetic_demos(n_steps=1)
    a = demos.footstep_advice[0]
    floating = dataclasses.replace(a, stance_W_m=a.stance_W_m + [0.0, 0.0, 1.0])
    with pytest.raises(
        RoughdogError,
        match=r"footstep_advice\[0\]: .*no other foothold of that "
        r"step's search box is reachable",
    ):
        learn_costs(
            dataclasses.replace(demos, route_advice=(), footstep_advice=(floating,)),
            footsteps=WALK,
        )


def test_a_missing_course_file_is_refused_by_its_label(tmp_path):
    board = CourseSpec(str(tmp_path / "board.npz"))
    route = RouteAdvice("board", np.array([[0.3, 0.0], [2.0, 0.0]]))
    with pytest.raises(RoughdogError, match="^demonstrations: courses.board: .*no such terrain"):
        learn_costs(Demonstrations({"board": board}, (route,)), footsteps=WALK)


def test_the_shipped_footstep_weights_are_what_the_shipped_demonstrations_teach():
    """Table 6 is made with the weights in experiments/costs/; they must be what this code
    learns from the shipped demonstrations. A planner change that moves the features or the
    feasible footholds makes them stale: relearn them (`python experiments/teach_demos.py`,
    or its last step, `roughdog learn-costs ... --only footstep`) and rerun Table 6."""
    import dataclasses
    import pathlib

    from roughdog.learning.demos import load_demonstrations
    from roughdog.planning.footstep_cost import load_weights

    root = pathlib.Path(__file__).resolve().parents[2] / "experiments"
    demos = load_demonstrations(root / "demos" / "train-rocks-A0-8cm.json")
    result = learn_costs(dataclasses.replace(demos, route_advice=()), footsteps=WALK)
    assert result.ok
    shipped = load_weights(root / "costs" / "footstep-only.json").to_vector()
    learned = result.weights.to_vector()
    assert np.linalg.norm(learned - shipped) <= 1e-4 * np.linalg.norm(shipped)


def test_the_shipped_route_advice_is_learned_to_convergence():
    """The route advice alone needs more rounds of constraint generation than any other part
    of Table 6 (32): stopped early, the route planner still prefers a path the constraints do
    not yet hold, and the weights are not those of the HAL problem. The shipped route-only
    weights are the converged ones."""
    import dataclasses
    import pathlib

    from roughdog.learning.demos import load_demonstrations
    from roughdog.planning.footstep_cost import load_weights

    root = pathlib.Path(__file__).resolve().parents[2] / "experiments"
    demos = load_demonstrations(root / "demos" / "train-rocks-A0-8cm.json")
    result = learn_costs(dataclasses.replace(demos, footstep_advice=()), footsteps=WALK)
    assert result.ok and result.converged
    shipped = load_weights(root / "costs" / "route-only.json").to_vector()
    learned = result.weights.to_vector()
    assert np.linalg.norm(learned - shipped) <= 1e-4 * np.linalg.norm(shipped)
