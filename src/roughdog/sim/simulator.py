"""The simulation protocol: place the robot, run 500 Hz physics under a 100 Hz controller.

After the initial placement only joint set-points (and a profile's push) move the robot. The
simulator also referees: a fall is the trunk touching the terrain (unless the command in force
declares a trunk rest) or roll/pitch beyond 60 deg; success is the body centre crossing the
goal line.
"""

from __future__ import annotations

import collections
import dataclasses
import enum
import time

import numpy as np

from roughdog.conventions import CONTROL_DT_S, PHYSICS_STEPS_PER_CONTROL
from roughdog.robot.params import LITTLEDOG, LittleDogParams
from roughdog.robot.state import Controller, JointCommand, StateEstimate
from roughdog.robot.transforms import R_to_quat_wxyz
from roughdog.sim.estimator import estimate_state
from roughdog.sim.physics import Physics
from roughdog.sim.profiles import Profile, get_profile
from roughdog.sim.start import start_pose
from roughdog.sim.world import build_model
from roughdog.terrain import HeightMap

FALL_TILT_RAD = np.deg2rad(60.0)


class Outcome(enum.Enum):
    RUNNING = "running"
    CROSSED = "crossed"
    FELL = "fell"
    DONE = "done"  # the behaviour finished by itself (e.g. stand)
    TIMEOUT = "timeout"
    ERROR = "error"  # the simulation blew up (NaN, Inf, a MuJoCo warning): not a result


@dataclasses.dataclass
class Rollout:
    """What happened in one run: outcome, timing, and per-cycle logs (true state)."""

    outcome: Outcome
    time_s: float
    wall_s: float
    t_s: np.ndarray  # (T,)
    p_WB: np.ndarray  # (T, 3) true body position
    rpy: np.ndarray  # (T, 3) true roll, pitch, yaw
    cog_W: np.ndarray  # (T, 3) true whole-robot centre of mass
    p_W_feet: np.ndarray  # (T, 4, 3) true foot centres
    contact: np.ndarray  # (T, 4) foot contacts
    shin_contact: np.ndarray  # (T, 4) lower legs (shins) touching the terrain
    trunk_rest: np.ndarray  # (T,) the trunk on the terrain under a declared rest
    q_des: np.ndarray  # (T, 4, 3) commanded set-points
    qpos: np.ndarray  # (T, nq) full simulator state, for rendering
    fall_reason: str = ""
    error: str = ""  # why the run is not a result (Outcome.ERROR)
    physics_wall_s: float = 0.0  # the part of wall_s spent in MuJoCo's steps

    @property
    def realtime_factor(self) -> float:
        return self.time_s / self.wall_s if self.wall_s > 0 else float("inf")

    @property
    def physics_realtime_factor(self) -> float:
        """The realtime factor the run's physics alone would have had."""
        return self.time_s / self.physics_wall_s if self.physics_wall_s > 0 else float("inf")


class Simulator:
    """One robot on one course under one disturbance profile; deterministic for a seed."""

    def __init__(
        self,
        course: HeightMap,
        *,
        profile: str | Profile = "ideal",
        seed: int = 0,
        params: LittleDogParams = LITTLEDOG,
    ):
        self.course = course
        self.params = params
        self.profile = get_profile(profile)
        self.seed = seed
        self.physics = Physics(build_model(course, params))
        self.physics.set_shin_collisions(self.profile.shin_collisions)
        self._friction_grid: np.ndarray | None = None
        self.reset()

    # ----- setup -----
    def reset(self) -> StateEstimate:
        """Place the robot standing in the home pose at the course start."""
        self.rng = np.random.default_rng(self.seed)
        # The faults draw from generators of their own, so they leave self.rng's stream as is.
        self._random_pushes = self.profile.random_pushes(np.random.default_rng([self.seed, 1]))
        self._draw_friction()
        q_home = self.params.q_home_all
        p_WB, R_WB, _ = start_pose(self.course, self.params)
        self.physics.place(p_WB, R_to_quat_wxyz(R_WB), q_home)
        self._pending: collections.deque[JointCommand] = collections.deque()
        self.physics_wall_s = 0.0  # wall time in MuJoCo's steps since the reset
        self._last_command = JointCommand(q_home.copy())
        self._update_friction()
        return self.estimate()

    @property
    def friction_grid(self) -> np.ndarray | None:
        """The foot friction of each patch (rows y, columns x), or None (the robot's own)."""
        return None if self._friction_grid is None else self._friction_grid.copy()

    @property
    def random_pushes(self) -> list[tuple[float, float, float, float]]:
        """The random pushes drawn so far: (t_s, fx_N, fy_N, duration_s) each."""
        return [] if self._random_pushes is None else list(self._random_pushes.pushes)

    def _draw_friction(self) -> None:
        fr, slip = self.profile.friction_range, self.profile.slip_fraction
        if fr is None and slip == 0:
            self._friction_grid = None
            return
        x0, x1, y0, y1 = self.course.extent_m
        patch = self.profile.friction_patch_m
        shape = (int(np.ceil((y1 - y0) / patch)) + 1, int(np.ceil((x1 - x0) / patch)) + 1)
        if fr is None:
            self._friction_grid = np.full(shape, self.params.foot_friction)
        else:
            self._friction_grid = self.rng.uniform(fr[0], fr[1], shape)
        if slip > 0:
            slippery = self.profile.slippery_patches(shape, np.random.default_rng([self.seed, 2]))
            self._friction_grid[slippery] = self.profile.slip_friction

    def _update_friction(self) -> None:
        if self._friction_grid is None:
            return
        x0, _, y0, _ = self.course.extent_m
        p = self.physics.foot_positions_W()
        patch = self.profile.friction_patch_m
        ny, nx = self._friction_grid.shape
        i = np.clip(((p[:, 0] - x0) // patch).astype(int), 0, nx - 1)
        j = np.clip(((p[:, 1] - y0) // patch).astype(int), 0, ny - 1)
        self.physics.set_foot_friction(self._friction_grid[j, i])

    # ----- one control cycle -----
    def estimate(self) -> StateEstimate:
        return estimate_state(self.physics, self.profile, self.rng)

    def cycle(self, command: JointCommand) -> StateEstimate:
        """Apply a command (after the profile's latency), run 10 ms of physics, estimate."""
        self._pending.append(command)
        if len(self._pending) > self.profile.latency_cycles:
            self._last_command = self._pending.popleft()
        cmd = self._last_command
        self.physics.set_setpoints(cmd.q_des, cmd.tau_ff, cmd.qd_des)
        self.physics.push_body(self._push_force(self.physics.time_s))
        t0 = time.perf_counter()
        self.physics.step(PHYSICS_STEPS_PER_CONTROL)
        self.physics_wall_s += time.perf_counter() - t0
        self._update_friction()
        return self.estimate()

    def _push_force(self, t_s: float) -> np.ndarray:
        f = np.zeros(3)
        for t0, fx, fy, dur in self.profile.push:
            if t0 <= t_s < t0 + dur:
                f[:2] += (fx, fy)
        if self._random_pushes is not None:
            f[:2] += self._random_pushes.force_xy(t_s)
        return f

    # ----- referee -----
    def fall_reason(self) -> str:
        R = self.physics.body_rotation()
        if self.physics.trunk_touches_terrain() and not self._last_command.trunk_rest:
            return "trunk touched the terrain"
        tilt = np.arccos(min(max(R[2, 2], -1.0), 1.0))  # angle of body z from vertical
        roll = abs(np.arctan2(R[2, 1], R[2, 2]))
        pitch = abs(np.arcsin(min(max(-R[2, 0], -1.0), 1.0)))
        if roll > FALL_TILT_RAD or pitch > FALL_TILT_RAD or tilt > np.pi / 2:
            return "roll or pitch beyond 60 deg"
        return ""

    def crossed_goal(self) -> bool:
        return bool(self.course.crossed_goal(self.physics.body_position()[:2]))

    # ----- a whole run -----
    def run(
        self, controller: Controller, *, time_limit_s: float, stop_at_goal: bool = True
    ) -> Rollout:
        """Drive `controller` from the current state until crossing, fall, done or time-out."""
        est = self.estimate()
        controller.reset(est)
        logs: dict[str, list] = collections.defaultdict(list)
        outcome, reason, error = Outcome.TIMEOUT, "", ""
        t_start = self.physics.time_s
        wall0, physics0 = time.perf_counter(), self.physics_wall_s
        n_cycles = max(1, int(round(time_limit_s / CONTROL_DT_S)))
        for _ in range(n_cycles):
            command = controller(est)
            est = self.cycle(command)
            self._log(logs, command, est)
            error = self.physics.blow_up()
            if error:
                outcome = Outcome.ERROR
                break
            reason = self.fall_reason()
            if reason:
                outcome = Outcome.FELL
                break
            if stop_at_goal and self.crossed_goal():
                outcome = Outcome.CROSSED
                break
            if controller.done:
                outcome = Outcome.DONE
                break
        wall = time.perf_counter() - wall0
        arr = {k: np.array(v) for k, v in logs.items()}
        return Rollout(
            outcome=outcome,
            time_s=self.physics.time_s - t_start,
            wall_s=wall,
            fall_reason=reason,
            error=error,
            physics_wall_s=self.physics_wall_s - physics0,
            **arr,
        )

    def _log(self, logs: dict[str, list], command: JointCommand, est: StateEstimate) -> None:
        ph = self.physics
        R = ph.body_rotation()
        logs["t_s"].append(ph.time_s)
        logs["p_WB"].append(ph.body_position())
        logs["rpy"].append(
            [
                np.arctan2(R[2, 1], R[2, 2]),
                np.arcsin(min(max(-R[2, 0], -1.0), 1.0)),
                np.arctan2(R[1, 0], R[0, 0]),
            ]
        )
        logs["cog_W"].append(ph.cog_W())
        logs["p_W_feet"].append(ph.foot_positions_W())
        logs["contact"].append(est.contact)
        logs["shin_contact"].append(ph.shin_contacts())
        logs["trunk_rest"].append(self._last_command.trunk_rest and ph.trunk_touches_terrain())
        logs["q_des"].append(np.asarray(command.q_des, dtype=float))
        logs["qpos"].append(ph.data.qpos.copy())
