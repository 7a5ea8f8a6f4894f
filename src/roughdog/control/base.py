"""The behaviour interface every gait and maneuver shares.

A behaviour is a frozen config plus explicit state: `start` makes a state from a statically
stable four-foot stance (whichever behaviour left it), `step` takes one control cycle
(state, estimate) -> (state, joint set-points), `can_hand_over` says, given the estimate the
next step would take, whether another behaviour may take over here (at a step boundary, on
four feet), and `telemetry_of` reports a state's run
(`control.telemetry`). The simulator drives a `robot.state.Controller`; a behaviour is one,
through `reset` / `__call__`, which keep the state for it.
"""

from __future__ import annotations

from typing import Any, Protocol

from roughdog.control.telemetry import CycleRecord, Telemetry
from roughdog.robot.state import Controller, JointCommand, StateEstimate


class Behaviour(Controller, Protocol):
    state: Any  # the run's state, kept by reset / __call__ for the simulator

    def start(self, estimate: StateEstimate) -> Any: ...

    def step(self, state: Any, estimate: StateEstimate) -> tuple[Any, JointCommand]: ...

    def can_hand_over(self, state: Any, estimate: StateEstimate) -> bool: ...

    def telemetry_of(self, state: Any) -> Telemetry: ...

    def cycle_record(self, state: Any) -> CycleRecord:
        """The cycle just stepped, as a trial keeps it when asked."""
        ...

    def telemetry(self) -> Telemetry:
        """The run so far, as trials, plots and analyses read it."""
        ...


class Driven:
    """A behaviour as the simulator drives it (`robot.state.Controller`): `reset` starts a
    state and keeps it, each call steps it. Mixed into each behaviour's class."""

    state: Any = None

    def reset(self, estimate: StateEstimate) -> None:
        self.state = self.start(estimate)

    def __call__(self, estimate: StateEstimate) -> JointCommand:
        self.state, command = self.step(self.state, estimate)
        return command

    def telemetry(self) -> Telemetry:
        """The run so far (an empty account before the first reset)."""
        return Telemetry() if self.state is None else self.telemetry_of(self.state)


__all__ = ["Behaviour", "Controller", "Driven"]
