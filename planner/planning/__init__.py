"""Goal -> plan: the planning engines, ``auto``, and plans bound to skill calls."""

from planner.planning.engines import (
    AUTO_FD_ABOVE,
    ENGINE_PARAMS,
    ENGINES,
    PLANNERS,
    PlanResult,
    PlanStatus,
    ground_size,
)
from planner.planning.makespan import plan

__all__ = [
    "AUTO_FD_ABOVE",
    "ENGINES",
    "ENGINE_PARAMS",
    "PLANNERS",
    "PlanResult",
    "PlanStatus",
    "ground_size",
    "plan",
]
