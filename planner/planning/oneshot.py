"""unified-planning's one-shot planners, imported when first asked for.

``unified_planning.shortcuts`` imports every installed engine, ConfigSpace and scipy.stats (about
90 MB of a process's memory): a run whose planner is ``auto`` never loads them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from domain.pddl.up import environment


def oneshot_planner(name: str, params: Mapping[str, str] | None = None) -> Any:
    """unified-planning's ``OneshotPlanner`` of engine ``name`` with ``params``, used as a context
    manager; the engine's credits are not printed (the CLI's JSON goes to stdout)."""
    from unified_planning.shortcuts import OneshotPlanner

    environment().credits_stream = None
    return OneshotPlanner(name=name, params=params)


def result_status() -> Any:
    """unified-planning's ``PlanGenerationResultStatus`` enum."""
    from unified_planning.engines import PlanGenerationResultStatus

    return PlanGenerationResultStatus
