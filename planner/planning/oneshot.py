"""unified-planning's one-shot planners, imported when first asked for.

``unified_planning.shortcuts`` imports every installed engine, ConfigSpace and scipy.stats (about
90 MB of a process's memory): a run whose planner is ``auto`` never loads them.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Mapping
from typing import Any

from domain.pddl.up import environment

# the Fast Downward engines by name, and their classes in up_fast_downward
FAST_DOWNWARD = {
    "fast-downward": "FastDownwardPDDLPlanner",
    "fast-downward-opt": "FastDownwardOptimalPDDLPlanner",
}


def oneshot_planner(name: str, params: Mapping[str, str] | None = None) -> Any:
    """unified-planning's ``OneshotPlanner`` of engine ``name`` with ``params``, used as a context
    manager; the engine's credits are not printed (the CLI's JSON goes to stdout)."""
    from unified_planning.shortcuts import OneshotPlanner

    environment().credits_stream = None
    if name in FAST_DOWNWARD:
        engine = _fast_downward(name)(**(params or {}))
        engine.error_on_failed_checks = False  # as the factory makes an engine asked by name
        return engine
    return OneshotPlanner(name=name, params=params)


@functools.cache
def _fast_downward(name: str) -> Any:
    """The engine class of up_fast_downward for ``name``, its translation written beside the
    plan file in the engine's temporary folder: Fast Downward's driver writes it to
    ``output.sas`` in the working directory unless told, so two plans at once in one folder
    (pytest's workers, ``bench --jobs 2``, the console's threads) read each other's (5-8 of 30
    rotor_press plans of two processes side by side came back "unsolvable")."""
    import up_fast_downward.fast_downward as fd

    base = getattr(fd, FAST_DOWNWARD[name])

    class PrivateSas(base):  # type: ignore[misc, valid-type]
        def _base_cmd(self, plan_filename: str) -> list[str]:
            cmd: list[str] = super()._base_cmd(plan_filename)
            sas = os.path.join(os.path.dirname(plan_filename), "output.sas")
            return [*cmd[:2], "--sas-file", sas, *cmd[2:]]  # after the interpreter, the driver

    return PrivateSas


def result_status() -> Any:
    """unified-planning's ``PlanGenerationResultStatus`` enum."""
    from unified_planning.engines import PlanGenerationResultStatus

    return PlanGenerationResultStatus
