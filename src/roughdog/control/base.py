"""The controller interface the simulator drives at 100 Hz."""

from __future__ import annotations

from typing import Protocol

from roughdog.control.telemetry import Telemetry
from roughdog.robot.state import JointCommand, StateEstimate


class Controller(Protocol):
    """Maps each cycle's state estimate to joint set-points.

    `done` tells the simulator the behaviour has finished (a stand sequence, say); walking
    controllers stay not-done and the referee ends the run at the goal line. `recoveries`
    counts stability-recovery triggers for the trial metrics. A controller that plans swings may
    also expose `foot_tracking_error_m` (mean distance of the moving foot from its plan).
    """

    done: bool
    recoveries: int

    def reset(self, estimate: StateEstimate) -> None: ...

    def __call__(self, estimate: StateEstimate) -> JointCommand: ...

    def telemetry(self) -> Telemetry:
        """The run so far, as trials, plots and analyses read it."""
        ...
