"""The walk's run state: what changes while it walks, as data apart from the controller
(its config, course, robot and planner), as MuJoCo's MjData is apart from its MjModel. The
controller updates a state in place each control cycle. The planner still keeps the route
it follows and its background footstep search: one planner serves one walk at a time."""

from __future__ import annotations

import dataclasses
import enum

import numpy as np

from roughdog.control.walk.filter import PoseFilter
from roughdog.control.walk.plan import StepPlan
from roughdog.conventions import WALK_CYCLE, Leg


class Phase(enum.Enum):
    """What a control cycle of the walk is spent on (its telemetry's `time_by_phase_s`): the
    plan clock running through a COG shift, a swing, a recovery, a repair step or a hold; or
    standing still while a foot whose swing is over is lowered to the ground, while a support
    foot is not down, or while the foot about to lift still carries load."""

    SHIFT = "shift"
    SWING = "swing"
    RECOVERY = "recovery"
    REPAIR = "repair"
    HOLD = "hold"
    LATE_TOUCHDOWN = "late touchdown"
    WAITING_FOR_SUPPORT = "waiting for support"
    WAITING_FOR_UNLOAD = "waiting for unload"


PHASES = tuple(p.value for p in Phase)


@dataclasses.dataclass(eq=False)
class WalkState:
    """One walk's state (world frame W; per-leg arrays in the order FL, FR, BL, BR)."""

    stance_W: np.ndarray  # (4, 3) where each foot is held (its foothold, rolling as it turns)
    q_prev: np.ndarray  # (4, 3) the joint set-points of the last command
    pose_filter: PoseFilter  # the smoothed body pose used for feedback
    cog_prev_B: np.ndarray | None = None  # (3,) the COG of q_prev in B, once computed
    plan: StepPlan | None = None  # the steps being executed
    t_plan: float = 0.0  # the plan's clock (s); it stands still while the walk waits
    cycle_index: int = 0  # position in the walk cycle of the next leg to move
    touched: set = dataclasses.field(default_factory=set)  # legs of the plan already down
    late_drop_m: float = 0.0  # how far a foot whose swing is over has been lowered since
    down_ticks: int = 0  # cycles the moving foot has been in contact
    held: bool = False  # the plan clock stood still last cycle
    phase: Phase = Phase.SHIFT  # what the last cycle was spent on
    moving_leg: int | None = None  # the leg in swing in the last cycle
    wait_s: float = 0.0  # time waited for support or unloading before the next swing
    # The load hand-over, per foot: pressed in while unloaded, levelled to share the load,
    # and the time left of a touched-down foot's move to the desired pose.
    press_m: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(4))
    level_m: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(4))
    settle_s: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(4))
    # Rolling feet: which stance feet roll from a reference (position, normal, lower-leg R).
    roll_on: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(4, dtype=bool))
    roll_p0: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((4, 3)))
    roll_n: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((4, 3)))
    roll_R0: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((4, 3, 3)))
    # The run's account, read through the controller's telemetry.
    stopped_for: str = ""  # why the walk stopped short of the goal (a gap it cannot step)
    recoveries: int = 0
    steps: int = 0
    err_sum: float = 0.0  # summed distance of a moving foot from its plan (m), and cycles
    err_n: int = 0
    footholds_W: list = dataclasses.field(default_factory=list)  # every planned foothold
    touchdowns_W: list = dataclasses.field(default_factory=list)  # where feet came down
    time_s: dict = dataclasses.field(default_factory=lambda: dict.fromkeys(PHASES, 0.0))

    def next_legs(self) -> tuple[int, ...]:
        """The next one or two legs: a back leg and the front leg after it, else one."""
        a = WALK_CYCLE[self.cycle_index % 4]
        b = WALK_CYCLE[(self.cycle_index + 1) % 4]
        return (int(a), int(b)) if not Leg(a).is_front else (int(a),)

    def begin(self, plan: StepPlan) -> None:
        """A new plan starts: no foot of it down yet, no late lowering, its clock at 0."""
        self.plan = plan
        self.touched = set()
        self.late_drop_m = 0.0
        self.t_plan = 0.0


__all__ = ["PHASES", "Phase", "WalkState"]
