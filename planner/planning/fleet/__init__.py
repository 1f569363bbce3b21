"""Allocation and scheduling of a fleet's transports by OR-Tools CP-SAT (see ``model``)."""

from planner.planning.fleet.plan import NAME, covers, fleet_plan
from planner.planning.fleet.problem import Fleet, Option, Solution, SolveStatus
from planner.planning.fleet.tasks import Task, tasks

__all__ = [
    "NAME",
    "Fleet",
    "Option",
    "Solution",
    "SolveStatus",
    "Task",
    "covers",
    "fleet_plan",
    "tasks",
]
