"""Errors of the planner layer."""

from __future__ import annotations

from domain.errors import BadInputError, UnreachableError


class PlannerError(BadInputError):
    """A bad planner option (unknown planner name, bad budget)."""


class GoalUnreachable(UnreachableError):
    """The goal cannot be reached from the current world, or execution failed. Exit code 3."""
