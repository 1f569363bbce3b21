"""``auto``'s own route: ground the task straight from the world model (planner/planning/grounding.py),
then search it in process (pyperplan's greedy best-first search with h_FF, on integer facts) when
it is small, or with the Fast Downward search binary on a SAS+ task written straight from the
world model (planner/planning/sas.py) when it is large. No PDDL is written or parsed, and no
translator runs.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

from pyperplan.heuristics.relaxation import hFFHeuristic
from pyperplan.search import greedy_best_first_search
from pyperplan.task import Operator, Task

from domain.pddl.export import PlannedAction
from domain.predicates import Atom
from planner.planning.grounding import GroundOp, GroundTask
from planner.planning.sas import DOWNWARD, search

log = logging.getLogger(__name__)

IN_PROCESS_OPS = 100
"""Ground operators up to which ``auto`` searches in process (no process to start); above it the
search binary wins. Measured (median of 5, same process): 52 ops 12 ms in process vs 22 ms
binary; 150 ops 93 ms vs 10 ms; 432 ops 0.81 s vs 0.03 s."""


@dataclass(frozen=True)
class DirectOutcome:
    status: str  # "solved" | "unsolvable" | "timeout" | "error"
    engine: str
    actions: tuple[PlannedAction, ...] = ()
    message: str = ""


def solve(task: GroundTask, timeout_s: float) -> DirectOutcome:
    """Search ``task`` in process when small, else with the search binary (see the module doc);
    a task committed to a choice (``task.fallback``) that proves unsolvable is searched again
    without the commitment."""
    t0 = time.perf_counter()
    out = _solve(task, timeout_s)
    if out.status == "unsolvable" and task.fallback is not None:
        return _solve(task.fallback, max(timeout_s - (time.perf_counter() - t0), 1.0))
    return out


def _solve(task: GroundTask, timeout_s: float) -> DirectOutcome:
    if (len(task.ops) <= IN_PROCESS_OPS and task.strips) or not DOWNWARD.is_file():
        if not task.strips:
            return DirectOutcome("error", "gbf-hff", message="negative conditions need the search binary")  # fmt: skip
        status, plan = in_process(task)
        return DirectOutcome(status, "gbf-hff", _actions(plan))
    outcome = search(task, timeout_s)
    return DirectOutcome(outcome.status, "fd-search", _actions(outcome.plan), outcome.message)


def _actions(plan: tuple[GroundOp, ...]) -> tuple[PlannedAction, ...]:
    return tuple(op.action for op in plan if op.action is not None)


def in_process(task: GroundTask) -> tuple[str, tuple[GroundOp, ...]]:
    """Greedy best-first search with h_FF (pyperplan's), facts numbered for speed and a
    deterministic order."""
    index = {a: k for k, a in enumerate(sorted(task.facts(), key=lambda a: (a.predicate, a.args)))}

    def ids(atoms: frozenset[Atom]) -> frozenset[int]:
        return frozenset(index[a] for a in atoms)

    ops = [Operator(op.name, ids(op.pre), ids(op.add), ids(op.delete)) for op in task.ops]
    strips = Task("skillplan", set(index.values()), ids(task.init), ids(task.goal), ops)
    found = greedy_best_first_search(strips, hFFHeuristic(strips))
    if found is None:
        return "unsolvable", ()
    by_name = {op.name: op for op in task.ops}
    return "solved", tuple(by_name[o.name] for o in found)
