"""The temporal planner: the PDDL 2.1 problem (:mod:`domain.pddl.temporal`, durations from the
skills' duration models) solved by unified-planning's TAMER engine (``up-tamer`` from PyPI).

TAMER ignores unified-planning's timeout, so it searches in a forked child process that is
killed at the time limit. Its time-triggered plan is read back in order of start time (a valid
sequence: every effect that makes an atom true happens at an action's end, so nothing started
earlier depends on what starts later); the plan's schedule is then the schedule module's, as
for every planner, and the engine's own makespan is reported in the message.
"""

from __future__ import annotations

import logging
import multiprocessing
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from queue import Empty

from domain.actions import ActionSchema
from domain.pddl.export import Export, PlannedAction, read_steps
from domain.pddl.temporal import TemporalExport, temporal_problem
from domain.predicates import Atom
from planner.planning.costs import Durations
from planner.planning.oneshot import oneshot_planner

log = logging.getLogger(__name__)

ENGINE = "tamer"  # the unified-planning engine name of up-tamer
SOLVED = {"SOLVED_SATISFICING", "SOLVED_OPTIMALLY"}
UNSOLVABLE = {"UNSOLVABLE_PROVEN", "UNSOLVABLE_INCOMPLETELY"}


@dataclass(frozen=True)
class Timed:
    """One action of the engine's plan: start [s], name, argument names, duration [s]."""

    start_s: float
    name: str
    args: tuple[str, ...]
    duration_s: float


@dataclass(frozen=True)
class Outcome:
    """What the engine returned: its status name and its time-triggered plan."""

    status: str
    plan: tuple[Timed, ...] = ()
    detail: str = ""

    @property
    def makespan_s(self) -> float:
        """When the engine's last action ends [s]."""
        return max((t.start_s + t.duration_s for t in self.plan), default=0.0)


def build(export: Export, durations: Durations) -> TemporalExport:
    """``export`` as a temporal problem with ``durations`` (each skill's duration model)."""

    def params(schema: ActionSchema) -> tuple[str, ...]:
        names = {p.name for p in schema.entity_params}
        return tuple(n for n in durations.skill(schema.skill).duration_params if n in names)

    return temporal_problem(export, params, lambda s, b: durations.of(s.skill, b))


def run(export: TemporalExport, timeout_s: float) -> Outcome:
    """The engine's outcome within ``timeout_s`` [s] (status ``TIMEOUT`` after it)."""
    ctx = multiprocessing.get_context("fork")
    queue: multiprocessing.Queue[Outcome] = ctx.Queue()
    child = ctx.Process(target=_search, args=(export, queue), daemon=True)
    child.start()
    try:
        return queue.get(timeout=timeout_s)
    except Empty:
        return Outcome("TIMEOUT")
    finally:
        if child.is_alive():
            child.kill()
        child.join()


def _search(export: TemporalExport, queue: multiprocessing.Queue[Outcome]) -> None:
    """In the child: solve and put the outcome (plain values) on ``queue``."""
    try:
        with warnings.catch_warnings(), oneshot_planner(ENGINE) as engine:
            warnings.simplefilter("ignore", UserWarning)  # "Tamer does not support timeout"
            result = engine.solve(export.problem)
        timed: list[Timed] = []
        if result.plan is not None:
            for start, act, dur in result.plan.timed_actions:
                args = tuple(str(p.object().name) for p in act.actual_parameters)
                d = float(dur) if dur is not None else 0.0
                timed.append(Timed(float(start), act.action.name, args, d))
        queue.put(Outcome(result.status.name, tuple(sorted(timed, key=_order))))
    except Exception as e:  # reported to the parent as an outcome
        queue.put(Outcome("ERROR", detail=f"{type(e).__name__}: {e}"))


def _order(t: Timed) -> tuple[float, float]:
    return (t.start_s, t.start_s + t.duration_s)


def read(export: TemporalExport, outcome: Outcome) -> tuple[list[PlannedAction], list[Atom]]:
    """The engine's plan as skill steps (in order of start) and the options it chose."""
    steps: Sequence[tuple[str, Sequence[str]]] = [(t.name, t.args) for t in outcome.plan]
    return read_steps(export.base, steps)
