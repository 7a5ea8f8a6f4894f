"""The trot (paper sec. 3.4): diagonal pairs (FL, BR) then (FR, BL) stepping together, each
pair planned greedily one step deep with the walk's footstep cost and route, feet on
half-ellipse arcs, the body on straight lines between the step centres, joints by IK and
plain PD."""

from roughdog.control.trot.config import TrotConfig
from roughdog.control.trot.controller import TrotController
from roughdog.control.trot.state import TrotPhase, TrotState

__all__ = ["TrotConfig", "TrotController", "TrotPhase", "TrotState"]
