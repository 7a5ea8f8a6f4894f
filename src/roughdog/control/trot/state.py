"""The trot's run state and its step plans: what changes while it trots, as data apart from
the controller (config, course, robot, planner)."""

from __future__ import annotations

import dataclasses
import enum

import numpy as np

from roughdog.control.trot.arcs import BodyLine, FootArc
from roughdog.control.trot.cadence import Cadence


class TrotPhase(enum.Enum):
    """What a control cycle of the trot is spent on (telemetry's `time_by_phase_s`)."""

    START = "start"  # from the stance it was handed to the trot's body pose, four feet down
    SWING = "swing"  # a diagonal pair in the air
    DOUBLE = "double support"  # all four feet down between two pairs
    LATE_TOUCHDOWN = "late touchdown"  # a pair's step is over, a foot of it not down yet
    STOP = "stop"  # coming to rest on four feet after a failure
    STOPPED = "stopped"  # standing on four feet, asking to hand over
    HOLD = "hold"  # no feasible pair step from here: standing a moment before retrying


PHASES = tuple(p.value for p in TrotPhase)


@dataclasses.dataclass(frozen=True, eq=False)
class TrotStep:
    """One step of the trot, times from its start: the moving legs' arcs over [0, swing_s],
    the body's line over [0, duration_s]. A start, stop or hold moves no leg, or (a stop)
    puts the legs in the air down."""

    kind: str  # "trot", "start", "stop", "stopped" or "hold"
    legs: tuple[int, ...]  # the moving legs
    feet_start_W: np.ndarray  # (4, 3) the feet where the step starts
    targets_W: np.ndarray  # (n, 3) where the moving legs go
    arcs: tuple[FootArc, ...]
    body: BodyLine
    swing_s: float
    duration_s: float
    cadence: Cadence | None = None

    @property
    def feet_end_W(self) -> np.ndarray:
        feet = self.feet_start_W.copy()
        feet[list(self.legs)] = self.targets_W
        return feet


@dataclasses.dataclass(eq=False)
class TrotState:
    """One trot's state (world frame W; per-leg arrays in the order FL, FR, BL, BR)."""

    stance_W: np.ndarray  # (4, 3) where each foot down is held (its foothold)
    step: TrotStep | None = None
    t_step: float = 0.0  # the step's clock (s)
    pair_index: int = 0  # which of TROT_PAIRS moves next
    touched: set = dataclasses.field(default_factory=set)  # legs of the step already down
    late_drop_m: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(4))
    late_s: float = 0.0  # time the step's end has waited for a late foot
    q_prev: np.ndarray | None = None  # (4, 3) the last joint set-points
    phase: TrotPhase = TrotPhase.START
    moving_legs: tuple[int, ...] = ()  # the legs in the air in the last cycle
    ramp_k: int = 0  # pair steps since the last start from rest
    # Failure and hand-over: the trot stops on four feet and says so.
    handover_wanted: bool = False  # stopped (or stopping) after a failure: a gait selector
    # should hand over to the walk
    stopped_for: str = ""  # why the trot stopped (empty while it trots)
    stopped_s: float = 0.0  # how long it has stood after a stop
    squaring_left: int = 0  # pair steps left that square the stance before it comes to rest
    squared: bool = False  # at rest on the square stance they left
    # The run's account, read through the controller's telemetry.
    stops: int = 0  # failures it stopped for
    steps: int = 0  # footsteps taken (two per pair step)
    pair_steps: int = 0
    err_sum: float = 0.0  # summed distance of a moving foot from its arc (m), and samples
    err_n: int = 0
    footholds_W: list = dataclasses.field(default_factory=list)  # every planned foothold
    touchdowns_W: list = dataclasses.field(default_factory=list)  # where feet came down
    cadences: list = dataclasses.field(default_factory=list)  # each pair step's Cadence
    time_s: dict = dataclasses.field(default_factory=lambda: dict.fromkeys(PHASES, 0.0))

    def begin(self, step: TrotStep) -> None:
        """A new step starts: no foot of it down yet, its clock at 0."""
        self.step = step
        self.t_step = 0.0
        self.touched = set()
        self.late_drop_m = np.zeros(4)
        self.late_s = 0.0


__all__ = ["PHASES", "TrotPhase", "TrotState", "TrotStep"]
