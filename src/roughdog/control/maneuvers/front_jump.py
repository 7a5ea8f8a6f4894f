"""The front-leg jump (paper sec. 3.5.1): both front legs onto a step, or across a gap, at once.

The robot cannot push its front legs off the ground; instead the body is shifted back until
the front legs unload and it starts to fall back, then shifted forward fast while the front
legs are raised and carried onto the step, landing together as the body falls forward. How
far back to shift decides the jump (too little: the front legs never leave the ground; too
much: the robot flips over backwards) and depends on the state it starts from, so the shift
is a policy, linear in five features of that state (`jump_features`): the paper's
`u = theta^T phi(s)`, learned by PGSD (`learning.pgsd`, `roughdog learn-jump`).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import ClassVar

import numpy as np

from roughdog import RoughdogError
from roughdog.control.base import Driven
from roughdog.control.maneuvers.keyframes import Keyframe, ScriptedManeuver, keyframe
from roughdog.control.support import incenter
from roughdog.conventions import WALK_CYCLE, Leg
from roughdog.planning.obstacles import Obstacle, find_obstacle
from roughdog.planning.stance import home_offsets_B
from roughdog.robot.cog import cog_B
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import StateEstimate
from roughdog.robot.transforms import Rz
from roughdog.terrain import HeightMap

SHIPPED_POLICY = Path(__file__).with_name("front_jump_policy.json")
N_FEATURES = 5
FRONT = (int(Leg.FL), int(Leg.FR))
# Each feature in units of its typical spread over the starting states, so that one PGSD
# step moves each feature's weight alike: 1 cm, 5 cm/s, 0.02 rad, 0.1 rad/s, 1.
FEATURE_SCALE = np.array([0.01, 0.05, 0.02, 0.1, 1.0])


def jump_features(estimate: StateEstimate, params: LittleDogParams = LITTLEDOG) -> np.ndarray:
    """phi(s) (5,): the COG's shift ahead of the feet's centre along the heading, the forward
    velocity, the pitch (nose down positive), the pitch rate, and 1, each over its
    `FEATURE_SCALE`."""
    yaw = estimate.rpy[2]
    heading = np.array([np.cos(yaw), np.sin(yaw)])
    cog_W = estimate.p_WB + estimate.R_WB @ cog_B(estimate.q, params)
    shift = float((cog_W[:2] - estimate.p_W_feet[:, :2].mean(axis=0)) @ heading)
    raw = [shift, float(estimate.v_WB[:2] @ heading), estimate.rpy[1], estimate.w_B[1], 1.0]
    return np.array(raw) / FEATURE_SCALE


def load_policy(path: str | Path) -> np.ndarray:
    """theta (5,) from a policy file written by `roughdog learn-jump`."""
    try:
        theta = np.asarray(json.loads(Path(path).read_text())["theta"], dtype=float)
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise RoughdogError(f"jump policy {path}: cannot read it ({err})") from None
    if theta.shape != (N_FEATURES,) or not np.all(np.isfinite(theta)):
        raise RoughdogError(f"jump policy {path}: 'theta' must be {N_FEATURES} finite numbers")
    return theta


@dataclasses.dataclass(frozen=True)
class FrontJumpConfig:
    """The jump's timing and geometry; its shift back comes from the policy."""

    shift_back_s: float = 0.3  # the body moved back by the policy's shift
    lift_s: float = 0.4  # front feet up, over the edge and down; body forward again
    settle_s: float = 0.8  # body centred and levelled over the new stance
    clearance_m: float = 0.06  # front feet travel this far above the landing
    land_past_m: float = 0.05  # front feet land this far past the edge they cross
    forward_m: float = 0.03  # body this far ahead of where it started, at landing
    catch_pitch_rad: float = 0.0  # body pitch (nose down) commanded during the lift
    max_shift_m: float = 0.12  # the policy's shift is clipped to [0, this]
    reach_m: float = 0.3  # the obstacle's near edge at most this far ahead of the front feet
    square_tol_m: float = 0.015  # feet farther than this from home are stepped there first
    square_shift_s: float = 0.7
    square_swing_s: float = 0.5
    body_height_m: float = 0.12  # the squared-up body above the mean foot centre
    policy: str = ""  # a policy file (`roughdog learn-jump`); "": the shipped one

    RANGES: ClassVar[dict[str, tuple[float, float]]] = {
        "shift_back_s": (0.05, 2.0),
        "lift_s": (0.05, 2.0),
        "settle_s": (0.05, 5.0),
        "clearance_m": (0.0, 0.1),
        "land_past_m": (0.02, 0.15),
        "forward_m": (-0.05, 0.15),
        "catch_pitch_rad": (-0.5, 0.5),
        "max_shift_m": (0.0, 0.2),
        "reach_m": (0.05, 1.0),
        "square_tol_m": (0.0, 0.1),
        "square_shift_s": (0.05, 5.0),
        "square_swing_s": (0.05, 5.0),
        "body_height_m": (0.05, 0.2),
    }

    def validate(self) -> None:
        if self.policy:
            load_policy(self.policy)


class FrontJump(ScriptedManeuver, Driven):
    """Front legs onto a step up or across a gap, by a policy's shift back."""

    name = "front_jump"

    def __init__(
        self,
        config: FrontJumpConfig,
        course: HeightMap,
        *,
        params: LittleDogParams = LITTLEDOG,
        theta: np.ndarray | None = None,
    ):
        config.validate()
        super().__init__(config, course, params=params)
        self.theta = (
            np.asarray(theta, dtype=float)
            if theta is not None
            else load_policy(config.policy or SHIPPED_POLICY)
        )

    def shift_m(self, phi: np.ndarray) -> float:
        """The policy's shift back for features `phi`, clipped to what the legs allow."""
        return float(np.clip(self.theta @ phi, 0.0, self.config.max_shift_m))

    def script(self, estimate: StateEstimate) -> list[Keyframe] | str:
        """First the stance squared up (each foot stepped to its home place under the body),
        then, from wherever that leaves the robot, the jump (`step`)."""
        found = self._obstacle(estimate.p_W_feet)
        if isinstance(found, str):
            return found
        frames = square_up(estimate, self.course, self.config, self.params)
        return frames or self._jump(estimate, found)

    def start(self, estimate):
        state = super().start(estimate)
        if state.frames and state.frames[0].label == "shift back":  # square already: jump
            self._record(state, estimate)
        return state

    def step(self, state, estimate):
        if state.frames and state.k >= len(state.frames) and "phi" not in state.extra:
            found = self._obstacle(estimate.p_W_feet)
            if isinstance(found, str):
                state.stopped_for = f"{self.name}: {found}"
            else:
                state.frames += self._jump(estimate, found)
                state.finished = False
                self._record(state, estimate)
        return super().step(state, estimate)

    def _record(self, state, estimate) -> None:
        """The jump's features and shift in the run's record (the policy search reads them)."""
        phi = jump_features(estimate, self.params)
        state.extra["phi"], state.extra["shift_m"] = phi, self.shift_m(phi)

    def _obstacle(self, p_W_feet: np.ndarray) -> Obstacle | str:
        c = self.config
        front_mid = p_W_feet[list(FRONT), :2].mean(axis=0)
        found = find_obstacle(
            self.course, front_mid - 0.02 * self.course.direction, look_m=c.reach_m
        )
        if found is None or found.kind not in ("step_up", "gap"):
            what = "nothing" if found is None else found.describe()
            return (
                f"needs a step up or a gap within {c.reach_m:g} m of the front feet, found {what}"
            )
        return found

    def _jump(self, estimate: StateEstimate, found: Obstacle) -> list[Keyframe]:
        c = self.config
        feet = estimate.p_W_feet
        phi = jump_features(estimate, self.params)
        u = self.shift_m(phi)
        yaw = float(estimate.rpy[2])
        heading = np.array([np.cos(yaw), np.sin(yaw), 0.0])
        body0 = estimate.p_WB.copy()
        level = np.array([0.0, 0.0, yaw])
        back = keyframe(c.shift_back_s, body0 - u * heading, level, feet, label="shift back")
        landing = feet.copy()
        for leg in FRONT:
            landing[leg, :2], landing[leg, 2] = self._landing_xy(found, feet[leg, :2])
        top = float(np.max(landing[list(FRONT), 2])) + c.clearance_m
        ahead = body0 + c.forward_m * heading
        ahead[2] = body0[2] + 0.5 * (
            np.mean(landing[list(FRONT), 2]) - np.mean(feet[list(FRONT), 2])
        )
        pitch = -np.arctan2(
            np.mean(landing[list(FRONT), 2]) - np.mean(feet[[2, 3], 2]),
            float(
                (landing[list(FRONT), :2].mean(axis=0) - feet[[2, 3], :2].mean(axis=0))
                @ heading[:2]
            ),
        )
        catch = [0.0, c.catch_pitch_rad, yaw]
        lift = keyframe(c.lift_s, ahead, catch, landing, swing=FRONT, clear_z_m=top, label="lift")
        settle = keyframe(c.settle_s, ahead, [0.0, pitch, yaw], landing, label="land")
        return [back, lift, settle]

    @property
    def jumped(self) -> bool:
        """The jump itself (not only the squaring up) has begun."""
        return self.state is not None and "phi" in self.state.extra

    def _landing_xy(self, found: Obstacle, foot_xy: np.ndarray) -> tuple[np.ndarray, float]:
        """A front foot's landing: `land_past_m` beyond the edge it crosses, on its own line."""
        s, lateral = found.frame(foot_xy)
        edge = found.far_s_at(lateral) if found.kind == "gap" else found.near_s_at(lateral)
        xy = found.point(float(edge) + self.config.land_past_m, float(lateral))
        return xy, float(self.course.height(xy[0], xy[1]))


def square_up(
    estimate: StateEstimate, course: HeightMap, config: FrontJumpConfig, params: LittleDogParams
) -> list[Keyframe]:
    """Key frames stepping each foot farther than `square_tol_m` from its home place under
    the body (levelled, same heading) to that place, one at a time with the COG over the
    other three, then the body centred: the stance the jump was learned from."""
    yaw = float(estimate.rpy[2])
    R = Rz(yaw)
    feet = estimate.p_W_feet.copy()
    centre = feet[:, :2].mean(axis=0)
    home = centre + (R[:2, :2] @ home_offsets_B(params)[:, :2].T).T
    body_z = float(np.mean(feet[:, 2])) + config.body_height_m
    level = np.array([0.0, 0.0, yaw])
    offset_xy = (R @ cog_B(params.q_home_all, params))[:2]
    frames: list[Keyframe] = []
    for leg in WALK_CYCLE:
        if np.linalg.norm(feet[leg, :2] - home[leg]) <= config.square_tol_m:
            continue
        others = [k for k in range(4) if k != leg]
        over = incenter(feet[others, :2]) - offset_xy
        body = np.array([over[0], over[1], body_z])
        frames.append(keyframe(config.square_shift_s, body, level, feet, label="square up"))
        target = feet.copy()
        target[leg, :2] = home[leg]
        target[leg, 2] = float(course.height(*home[leg]))
        clear = max(feet[leg, 2], target[leg, 2]) + 0.025
        frames.append(
            keyframe(
                config.square_swing_s,
                body,
                level,
                target,
                swing=(int(leg),),
                clear_z_m=clear,
                label="square up",
            )
        )
        feet = target
    if frames:
        mid = feet[:, :2].mean(axis=0) - offset_xy
        body = np.array([mid[0], mid[1], float(np.mean(feet[:, 2])) + config.body_height_m])
        frames.append(keyframe(config.square_shift_s, body, level, feet, label="square up"))
    return frames


__all__ = ["FrontJump", "FrontJumpConfig", "SHIPPED_POLICY", "jump_features", "load_policy"]
