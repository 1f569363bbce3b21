"""Errors of the order layer: an order refused at submission, an unknown or finished order."""

from __future__ import annotations

from planner.errors import PlannerError


class OrderError(PlannerError):
    """An order the fleet cannot take or change; the message says why and what to do."""


class OrderRefused(OrderError):
    """A goal refused at submission: unparsable, an unknown or ambiguous name, a contradiction
    with an order in hand, or out of every acting robot's reach."""
