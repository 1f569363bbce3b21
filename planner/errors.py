"""Errors of the planner layer."""

from __future__ import annotations

from domain.errors import BadInputError


class PlannerError(BadInputError):
    """A bad planner option (unknown planner name, bad budget)."""
