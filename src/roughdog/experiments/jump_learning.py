"""Learning the front-leg jump by PGSD in simulation: the rollout, the initial states it
draws, and the evaluation of a learned policy (paper sec. 7.2).

Each trial puts the robot before a single step up (height and distance drawn), lets it sway
towards a drawn body offset and starts the jump part way through that sway, so that the
jump begins from a varied state (COG shift, forward velocity, pitch, pitch rate). The cost is
`|beta - beta*|` on the largest nose-up pitch beta of the jump, with S = 1 (shifting further
back pitches the robot more), and a landed jump counts as on target (no update), the paper's
H = 1 rule: short of the step, shift further back; flipped over, shift less.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np

from roughdog.control.base import Driven
from roughdog.control.maneuvers.front_jump import (
    FEATURE_SCALE,
    FRONT,
    FrontJump,
    FrontJumpConfig,
)
from roughdog.control.maneuvers.keyframes import ScriptedManeuver, keyframe
from roughdog.learning.pgsd import Episode, LearningCurve, PgsdConfig, learn
from roughdog.planning.obstacles import start_before
from roughdog.sim.simulator import Outcome, Simulator
from roughdog.terrain import HeightMap
from roughdog.terrain.layout import CourseGrid

S_JUMP = np.array([[1.0]])  # d(pitch)/d(shift back) > 0


@dataclasses.dataclass(frozen=True)
class JumpSetup:
    """The range of initial states and what counts as a jump on target."""

    step_height_m: tuple[float, float] = (0.05, 0.08)  # obstacles start at 5 cm
    feet_clear_m: tuple[float, float] = (0.02, 0.05)  # front feet short of the edge
    sway_x_m: tuple[float, float] = (-0.02, 0.02)  # the body's drawn offset before the jump
    sway_z_m: tuple[float, float] = (-0.01, 0.01)
    sway_s: tuple[float, float] = (0.3, 0.6)
    jump_at: tuple[float, float] = (0.3, 0.8)  # the jump starts this far through the sway
    beta_target_rad: float = np.deg2rad(30.0)  # between landed jumps (12-22 deg) and flips (60)
    profile: str = "hw"


@dataclasses.dataclass(frozen=True)
class JumpStart:
    """One drawn initial state."""

    step_height_m: float
    feet_clear_m: float
    sway_xz_m: tuple[float, float]
    sway_s: float
    jump_after_s: float
    seed: int


def draw_start(setup: JumpSetup, rng: np.random.Generator) -> JumpStart:
    u = lambda span: float(rng.uniform(*span))  # noqa: E731
    sway_s = u(setup.sway_s)
    return JumpStart(
        u(setup.step_height_m),
        u(setup.feet_clear_m),
        (u(setup.sway_x_m), u(setup.sway_z_m)),
        sway_s,
        sway_s * u(setup.jump_at),
        int(rng.integers(2**31)),
    )


def step_course(height_m: float, feet_clear_m: float) -> HeightMap:
    """A flat start, one step up of `height_m` 0.3 m into the board, the robot before it."""
    grid = CourseGrid(0.005)
    z = np.where(grid.X >= grid.board_x0_m + 0.3, height_m, 0.0)
    course = grid.heightmap(grid.assemble(z, goal_z_m=height_m), terrain_id="steps", name="step")
    return start_before(course, feet_clear_m=feet_clear_m)


class _Sway(ScriptedManeuver, Driven):
    name = "sway"

    def __init__(self, offset_xz_m: tuple[float, float], duration_s: float):
        super().__init__()
        self.offset, self.duration_s = offset_xz_m, duration_s

    def script(self, estimate):
        yaw = estimate.rpy[2]
        shift = np.array(
            [np.cos(yaw) * self.offset[0], np.sin(yaw) * self.offset[0], self.offset[1]]
        )
        return [keyframe(self.duration_s, estimate.p_WB + shift, [0, 0, yaw], estimate.p_W_feet)]


class _SwayThenJump(Driven):
    """Sway for a while, then jump from wherever the sway has got to."""

    def __init__(self, sway: _Sway, jump: FrontJump, jump_after_s: float):
        self.sway, self.jump, self.after = sway, jump, jump_after_s
        self.phi: np.ndarray | None = None
        self.started = False
        self.t_jump_s = np.inf

    @property
    def done(self) -> bool:
        return self.started and self.jump.done

    def reset(self, estimate):
        self.sway.reset(estimate)
        self.phi, self.started = None, False

    def __call__(self, estimate):
        if not self.started and estimate.t_s >= self.after:
            self.started = True
            self.jump.reset(estimate)
        if not self.started:
            return self.sway(estimate)
        command = self.jump(estimate)
        if self.phi is None and self.jump.jumped:
            self.phi, self.t_jump_s = self.jump.state.extra["phi"], estimate.t_s
        return command


@dataclasses.dataclass(frozen=True)
class JumpTrial:
    """How one jump went."""

    start: JumpStart
    phi: np.ndarray
    shift_m: float
    beta_rad: float  # largest nose-up pitch after the jump began
    outcome: str  # landed, short, flipped, fell (not backwards) or error
    success: bool


def jump_trial(theta: np.ndarray, start: JumpStart, setup: JumpSetup = JumpSetup()) -> JumpTrial:
    """Run one jump with policy `theta` from `start` in the simulator."""
    course = step_course(start.step_height_m, start.feet_clear_m)
    jump = FrontJump(FrontJumpConfig(), course, theta=theta)
    driven = _SwayThenJump(_Sway(start.sway_xz_m, start.sway_s), jump, start.jump_after_s)
    sim = Simulator(course, profile=setup.profile, seed=start.seed)
    edge_x = float(course.start[0]) + 0.0667 + start.feet_clear_m
    r = sim.run(driven, time_limit_s=start.jump_after_s + 4.0, stop_at_goal=False)
    after = r.t_s >= driven.t_jump_s
    beta = float(np.max(-r.rpy[after, 1])) if driven.phi is not None and after.any() else 0.0
    feet = r.p_W_feet[-1]
    on_top = bool(
        np.all(feet[list(FRONT), 2] > start.step_height_m + 0.005)
        and np.all(feet[list(FRONT), 0] > edge_x + 0.01)
    )
    if r.outcome is Outcome.ERROR:
        outcome = "error"
    elif r.outcome is Outcome.FELL:
        outcome = "flipped" if beta > setup.beta_target_rad else "fell"
    else:
        outcome = "landed" if on_top else "short"
    phi = driven.phi if driven.phi is not None else np.full(5, np.nan)
    return JumpTrial(start, phi, jump.shift_m(phi), beta, outcome, outcome == "landed")


def jump_rollout(setup: JumpSetup = JumpSetup(), *, trials: list | None = None):
    """The rollout PGSD is handed: draw a start, jump, and return the episode (H = 1); each
    trial is also appended to `trials` when given."""

    def rollout(theta: np.ndarray, rng: np.random.Generator) -> Episode:
        trial = jump_trial(theta, draw_start(setup, rng), setup)
        if trials is not None:
            trials.append(trial)
        if trial.outcome == "error":
            grad = 0.0  # a blow-up is no evidence either way
        elif trial.success:
            grad = 0.0  # on target: keep the policy
        else:
            grad = 1.0 if trial.beta_rad > setup.beta_target_rad else -1.0
        cost = abs(trial.beta_rad - setup.beta_target_rad) if not trial.success else 0.0
        return Episode(trial.phi[None, :], np.array([[grad]]), trial.success, cost)

    return rollout


@dataclasses.dataclass(frozen=True, eq=False)
class JumpLearning:
    """A learning run and the learned policy's evaluation on fresh starts."""

    curve: LearningCurve
    trials: tuple[JumpTrial, ...]
    evaluation: tuple[JumpTrial, ...]
    alpha: float
    seed: int

    @property
    def theta(self) -> np.ndarray:
        return self.curve.thetas[-1]


def learn_jump(
    *,
    trials: int = 60,
    alpha: float = PgsdConfig.alpha,
    seed: int = 0,
    eval_trials: int = 20,
    setup: JumpSetup = JumpSetup(),
    theta0: np.ndarray | None = None,
    on_trial=None,
) -> JumpLearning:
    """PGSD from `theta0` (zeros: no shift at all) over `trials` jumps, then the learned
    policy on `eval_trials` fresh starts (a generator of their own, no updates)."""
    record: list[JumpTrial] = []
    curve = learn(
        jump_rollout(setup, trials=record),
        np.zeros(5) if theta0 is None else theta0,
        S_JUMP,
        PgsdConfig(alpha=alpha, trials=trials),
        np.random.default_rng([seed, 0]),
        on_trial=on_trial,
    )
    fresh = np.random.default_rng([seed, 1])
    theta = curve.thetas[-1]
    evaluation = tuple(
        jump_trial(theta, draw_start(setup, fresh), setup) for _ in range(eval_trials)
    )
    return JumpLearning(curve, tuple(record), evaluation, alpha, seed)


def policy_json(run: JumpLearning, command: str) -> str:
    """The learned policy as the jump reads it, with how it was made and how it did."""
    curve = run.curve
    doc = {
        "theta": [round(float(v), 8) for v in run.theta],
        "features": ["cog_shift", "forward_velocity", "pitch", "pitch_rate", "constant"],
        "feature_scale": FEATURE_SCALE.tolist(),
        "alpha": run.alpha,
        "seed": run.seed,
        "trials": len(run.trials),
        "failures_before_first_success": curve.failures_before_first_success,
        "failures_until_converged": curve.failures_until_converged(),
        "evaluation": f"{sum(t.success for t in run.evaluation)} of {len(run.evaluation)}",
        "command": command,
    }
    return json.dumps(doc, indent=2) + "\n"


def curve_markdown(run: JumpLearning, paper: str) -> str:
    """The learning curve as a table beside the paper's figures, then every trial."""
    curve = run.curve
    ev = run.evaluation
    first = curve.failures_before_first_success
    conv = curve.failures_until_converged()
    lines = [
        "| | ours (simulation) | paper (LittleDog) |",
        "|---|---|---|",
        f"| failures before the first success | {first if first is not None else 'none'} | 28 |",
        f"| failures until converged (9 of 10 in a row) | {conv if conv is not None else 'not'} "
        "| 59 |",
        f"| successes on fresh starts once learned | {sum(t.success for t in ev)} of {len(ev)} "
        "| 13 of 20 |",
        "",
        paper,
        "",
        "| trial | step cm | shift back cm | nose-up pitch deg | outcome |",
        "|---|---|---|---|---|",
    ]
    for k, t in enumerate(run.trials, 1):
        lines.append(
            f"| {k} | {100 * t.start.step_height_m:.1f} | {100 * t.shift_m:.2f} | "
            f"{np.degrees(t.beta_rad):.1f} | {t.outcome} |"
        )
    return "\n".join(lines) + "\n"


__all__ = [
    "S_JUMP",
    "JumpLearning",
    "JumpSetup",
    "JumpStart",
    "JumpTrial",
    "curve_markdown",
    "draw_start",
    "jump_rollout",
    "jump_trial",
    "learn_jump",
    "policy_json",
    "step_course",
]
