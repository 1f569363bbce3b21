"""skillplan's top floor: goal -> plan -> execution, benchmarks, and the command line.

The Python API is here: ``from planner import open_session`` (a scenario and robot choice, the
world a command works on), ``from planner import plan`` and ``RunOptions`` (how a goal is run), ``from planner import open_fleet`` (a long-lived fleet that takes orders while it works). They load on first use, so the
benchmark shims (``python -m planner.bench.planning.limits``) start without them.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from planner.execution.options import RunOptions
    from planner.execution.session import Session, open_session
    from planner.orders import Fleet, open_fleet
    from planner.planning import PlanResult, PlanStatus, plan

_EXPORTS = {
    "RunOptions": "planner.execution.options",
    "Session": "planner.execution.session",
    "open_session": "planner.execution.session",
    "Fleet": "planner.orders",
    "open_fleet": "planner.orders",
    "PlanResult": "planner.planning",
    "PlanStatus": "planner.planning",
    "plan": "planner.planning",
}
__all__ = [
    "Fleet",
    "PlanResult",
    "PlanStatus",
    "RunOptions",
    "Session",
    "open_fleet",
    "open_session",
    "plan",
]


def __getattr__(name: str) -> object:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'planner' has no attribute {name!r}")
    return getattr(importlib.import_module(_EXPORTS[name]), name)
