"""Goal -> plan: the planning engines, ``auto``, and plans bound to skill calls."""

from planner.planning.engines import (
    ENGINE_PARAMS,
    ENGINES,
    PLANNERS,
    PlanResult,
    PlanStatus,
    ground_size,
)
from planner.planning.makespan import plan

__all__ = [
    "ENGINES",
    "ENGINE_PARAMS",
    "PLANNERS",
    "PlanResult",
    "PlanStatus",
    "ground_size",
    "plan",
]
