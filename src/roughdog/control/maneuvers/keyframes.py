"""Scripted maneuvers: a sequence of key frames (body pose and four footholds at each phase's
end), followed by minimum-jerk blends, IK to joint set-points and the stance legs' gravity
torques.

The static maneuvers (back-leg climb, gap cross, barrier cross) are each a script of key
frames made once at their start from the stance they are handed and the obstacle ahead; the
front-leg jump uses the same engine for its fast phases. A swinging foot rises straight up to
its phase's clearance height, travels there and comes straight down, so that it clears a step
edge, a gap's lip or a barrier's top. Only joint set-points move the robot.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from roughdog.control.feedforward import gravity_torques
from roughdog.control.support import min_jerk
from roughdog.control.telemetry import CycleRecord, Telemetry, points
from roughdog.conventions import CONTROL_DT_S
from roughdog.robot.cog import cog_B
from roughdog.robot.kinematics import feet_ik_W
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import JointCommand, StateEstimate
from roughdog.robot.transforms import rpy_to_R
from roughdog.terrain.heightmap import HeightMap

RISE, TRAVEL_END = 0.3, 0.7  # a swing's share of its phase: up until RISE, over until TRAVEL_END


@dataclasses.dataclass(frozen=True, eq=False)
class Keyframe:
    """Where the body and the feet are at the end of one phase, reached in `duration_s`."""

    duration_s: float
    p_WB: np.ndarray  # (3,) body origin, m
    rpy: np.ndarray  # (3,) body roll, pitch, yaw, rad
    p_W_feet: np.ndarray  # (4, 3) foot centres, m
    swing: tuple[int, ...] = ()  # legs in the air during the phase
    clear_z_m: float | None = None  # the swinging feet's travel height (None: a blend)
    label: str = ""  # what the phase is for (telemetry, logs)
    gravity_ff: bool = True  # carry the weight on the stance legs with gravity torques
    rest: bool = False  # the trunk rests on the terrain at this frame (into and out of it too)
    path: np.ndarray | None = None  # (k, 3) the one swinging foot's waypoints, start to end
    rest_xy: np.ndarray | None = None  # (k, 2) where a resting trunk bears: with gravity_ff
    # the stance legs carry only their share of the weight (else the legs sag or lift it off)


def keyframe(
    duration_s: float,
    p_WB,
    rpy,
    p_W_feet,
    *,
    swing: tuple[int, ...] = (),
    clear_z_m: float | None = None,
    label: str = "",
    gravity_ff: bool = True,
    rest: bool = False,
    path=None,
    rest_xy=None,
) -> Keyframe:
    """A key frame from anything array-like (copied, as floats)."""
    return Keyframe(
        float(duration_s),
        np.array(p_WB, dtype=float),
        np.array(rpy, dtype=float),
        np.array(p_W_feet, dtype=float).reshape(4, 3),
        tuple(int(k) for k in swing),
        clear_z_m,
        label,
        gravity_ff,
        rest,
        None if path is None else np.array(path, dtype=float).reshape(-1, 3),
        None if rest_xy is None else np.array(rest_xy, dtype=float).reshape(-1, 2),
    )


def along(path: np.ndarray, u: float) -> np.ndarray:
    """The point at fraction `u` of a polyline's length."""
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    d = u * seg.sum()
    i = int(np.searchsorted(np.cumsum(seg), d, side="left"))
    i = min(i, len(seg) - 1)
    t = (d - seg[:i].sum()) / max(seg[i], 1e-12)
    return path[i] + min(max(t, 0.0), 1.0) * (path[i + 1] - path[i])


def swing_point(p0: np.ndarray, p1: np.ndarray, clear_z_m: float | None, s: float) -> np.ndarray:
    """A swinging foot at phase fraction `s`: up to `clear_z_m`, across, down to `p1`."""
    if clear_z_m is None:
        return p0 + min_jerk(s) * (p1 - p0)
    top = max(clear_z_m, p0[2], p1[2])
    out = np.empty(3)
    out[:2] = p0[:2] + min_jerk((s - RISE) / (TRAVEL_END - RISE)) * (p1[:2] - p0[:2])
    if s < RISE:
        out[2] = p0[2] + min_jerk(s / RISE) * (top - p0[2])
    elif s < TRAVEL_END:
        out[2] = top
    else:
        out[2] = top + min_jerk((s - TRAVEL_END) / (1.0 - TRAVEL_END)) * (p1[2] - top)
    return out


@dataclasses.dataclass(eq=False)
class ScriptState:
    """A scripted maneuver's run: its key frames, where it began, the clock."""

    frames: list[Keyframe]
    start: Keyframe  # the pose it was handed (duration 0)
    stopped_for: str = ""  # why it could not be scripted here (then it does nothing)
    k: int = 0  # the phase under way
    t_phase_s: float = 0.0
    t_s: float = 0.0
    steps: int = 0  # feet moved so far
    finished: bool = False
    touchdowns: list = dataclasses.field(default_factory=list)  # where swung feet landed
    time_by_phase_s: dict = dataclasses.field(default_factory=dict)
    extra: dict = dataclasses.field(default_factory=dict)  # a maneuver's own record
    q_last: np.ndarray | None = None  # (4, 3) the last set-points commanded

    @property
    def label(self) -> str:
        if self.finished or not self.frames:
            return "done"
        return self.frames[self.k].label or f"phase {self.k}"


def held(estimate: StateEstimate) -> Keyframe:
    """The pose an estimate shows, as a key frame of no duration."""
    return keyframe(0.0, estimate.p_WB, estimate.rpy, estimate.p_W_feet)


class ScriptedManeuver:
    """Key frames in, joint set-points out. A subclass writes `script`; the rest (stepping,
    hand-over, telemetry) is shared. Mixed in with `control.base.Driven`."""

    name = "maneuver"

    def __init__(
        self,
        config: object = None,
        course: HeightMap | None = None,
        *,
        params: LittleDogParams = LITTLEDOG,
    ):
        """`config` and `course`: what a subclass's script reads (a script relative to the
        stance it is handed needs neither)."""
        self.config, self.course, self.params = config, course, params
        self.state: ScriptState | None = None

    def script(self, estimate: StateEstimate) -> list[Keyframe] | str:
        """The key frames from this stance, or why the maneuver cannot be made here."""
        raise NotImplementedError

    # ----- the behaviour interface -----
    @property
    def done(self) -> bool:
        return self.state is not None and self.over(self.state)

    @staticmethod
    def over(state: ScriptState) -> bool:
        """The script has run out, or could not be made."""
        return state.finished or bool(state.stopped_for)

    @staticmethod
    def stopped_resting(state: ScriptState) -> bool:
        """The script stopped where it stood, holding a pose whose trunk rests on the
        terrain (not refused at the start, nor stopped on its feet alone)."""
        return bool(state.stopped_for) and bool(state.frames) and state.frames[-1].rest

    @staticmethod
    def refused(state: ScriptState) -> bool:
        """The script could not be made from the stance it was handed."""
        return bool(state.stopped_for) and not state.frames

    def start(self, estimate: StateEstimate) -> ScriptState:
        frames = self.script(estimate)
        if isinstance(frames, str):
            return ScriptState([], held(estimate), stopped_for=f"{self.name}: {frames}")
        return ScriptState(list(frames), held(estimate))

    def step(self, state: ScriptState, estimate: StateEstimate) -> tuple[ScriptState, JointCommand]:
        state.t_s += CONTROL_DT_S
        label = state.label
        state.time_by_phase_s[label] = state.time_by_phase_s.get(label, 0.0) + CONTROL_DT_S
        if state.finished or not state.frames:
            last = state.frames[-1] if state.frames else state.start
            return state, self.continuous(state, self.command(last, None, 1.0))
        state.t_phase_s += CONTROL_DT_S
        frame = state.frames[state.k]
        before = state.frames[state.k - 1] if state.k else state.start
        s = min(state.t_phase_s / frame.duration_s, 1.0) if frame.duration_s > 0 else 1.0
        command = self.continuous(state, self.command(frame, before, s))
        if s >= 1.0:
            for leg in frame.swing:
                state.steps += 1
                state.touchdowns.append(estimate.p_W_feet[leg].copy())
            state.k += 1
            state.t_phase_s = 0.0
            state.finished = state.k >= len(state.frames)
        return state, command

    def continuous(self, state: ScriptState, command: JointCommand) -> JointCommand:
        """`command`, with a joint whose set-point would jump more than half a turn from the
        last one held at the limit beside the last: past its limit the IK finds a hip angle
        a turn away, which the servo would reach only by swinging the leg round."""
        q, last = command.q_des, state.q_last
        jump = None if last is None else np.abs(q - last) > np.pi
        if jump is not None and jump.any():
            lo, hi = self.params.q_min_all, self.params.q_max_all
            q = np.where(jump, np.where(last - lo < hi - last, lo, hi), q)
            command = dataclasses.replace(command, q_des=q)
        state.q_last = q.copy()
        return command

    def command(self, frame: Keyframe, before: Keyframe | None, s: float) -> JointCommand:
        """The set-points at fraction `s` of the phase from `before` to `frame`."""
        if before is None:
            p_WB, rpy, feet = frame.p_WB, frame.rpy, frame.p_W_feet
        else:
            b = min_jerk(s)
            p_WB = before.p_WB + b * (frame.p_WB - before.p_WB)
            rpy = before.rpy + b * (frame.rpy - before.rpy)
            feet = before.p_W_feet + b * (frame.p_W_feet - before.p_W_feet)
            for leg in frame.swing:
                if frame.path is not None:
                    feet[leg] = along(frame.path, min_jerk(s))
                    continue
                feet[leg] = swing_point(
                    before.p_W_feet[leg], frame.p_W_feet[leg], frame.clear_z_m, s
                )
        R_WB = rpy_to_R(*rpy)
        q, _ = feet_ik_W(p_WB, R_WB, feet, self.params)
        rest = frame.rest or (before is not None and before.rest)
        if not frame.gravity_ff:
            return JointCommand(q_des=q, trunk_rest=rest)
        stance = np.ones(4, dtype=bool)
        stance[list(frame.swing)] = False
        cog_W = p_WB + R_WB @ cog_B(q)
        tau = gravity_torques(q, R_WB, feet, stance, cog_W, self.params, frame.rest_xy)
        return JointCommand(q_des=q, tau_ff=tau, trunk_rest=rest)

    def can_hand_over(self, state: ScriptState, estimate: StateEstimate) -> bool:
        """Once the script has run out (or could not start), on four feet."""
        return (state.finished or bool(state.stopped_for)) and bool(np.all(estimate.contact))

    def telemetry_of(self, state: ScriptState) -> Telemetry:
        return Telemetry(
            steps=state.steps,
            footholds_executed_W=points(state.touchdowns),
            time_by_phase_s=dict(state.time_by_phase_s),
            stopped_for=state.stopped_for,
        )

    def cycle_record(self, state: ScriptState) -> CycleRecord:
        frame = state.frames[state.k] if state.frames and not state.finished else None
        moving = frame.swing[0] if frame is not None and frame.swing else None
        return CycleRecord(state.label, state.t_s, moving, 0)


__all__ = [
    "Keyframe",
    "ScriptState",
    "ScriptedManeuver",
    "held",
    "keyframe",
    "swing_point",
]
