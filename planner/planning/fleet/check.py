"""A sequential plan checked by unified-planning's plan validator on the real PDDL problem.

The problem of a goal in a world (:func:`domain.pddl.export.build_problem`) is kept for the
next check (a replan's, or the next plan of the goal) and reused when only its initial state
differs: the same entities, acting robots, goal, usable schemas and goal atoms; the initial
values are then set to the new world's facts (a quarter of a check's time saved where the world
changed by a few facts; the validator grounds and runs the plan as on a freshly built problem).
"""

from __future__ import annotations

import logging
import threading
from collections import OrderedDict
from collections.abc import Hashable, Sequence

from unified_planning.engines import ValidationResultStatus
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from domain.goals.goal import Goal
from domain.pddl.export import (
    Export,
    Facts,
    PlannedAction,
    allowed,
    build_problem,
    extra_goals,
    problem_facts,
    usable_schemas,
)
from domain.predicates import Atom
from domain.world.model import World
from skills.library import planning_schemas

log = logging.getLogger(__name__)


def valid(
    world: World,
    goal: Goal,
    robots: Sequence[str],
    actions: Sequence[PlannedAction],
    facts: Facts | None = None,
) -> bool:
    """Whether ``actions`` in order reach ``goal`` from ``world`` with the acting ``robots``
    (every precondition declared by the skills, checked by the sequential plan validator on the
    problem of :func:`domain.pddl.export.build_problem`); ``facts``: the world's
    :func:`~domain.pddl.export.problem_facts` with the sorted ``robots``, if known."""
    with _LOCK:  # the kept problem's initial values are this check's until it is done
        return _valid(problem_of(world, goal, robots, facts), actions)


def _valid(export: Export, actions: Sequence[PlannedAction]) -> bool:
    problem = export.problem
    steps = []
    for a in actions:
        if not problem.has_action(a.schema.name):
            log.warning("plan step %s: no such action in the problem", a.schema.name)
            return False
        args = [
            problem.object(export.names.pddl(a.binding[p.name])) for p in a.schema.entity_params
        ]
        steps.append(ActionInstance(problem.action(a.schema.name), args))
    with PlanValidator(name="sequential_plan_validator") as validator:
        # the export is always a problem this validator takes (classical, typed, negative
        # conditions): computing the problem's kind to say so took a third of a validation
        validator.skip_checks = True
        result = validator.validate(problem, SequentialPlan(steps))
    if result.status is not ValidationResultStatus.VALID:
        log.warning("plan not valid: %s at %s", result.reason, result.inapplicable_action)
        return False
    return True


KEPT = 4  # problems kept (the most recently checked)
_KEPT: OrderedDict[Hashable, Export] = OrderedDict()
_LOCK = threading.RLock()  # one check at a time on the kept problems (the console's threads)


def problem_of(
    world: World, goal: Goal, robots: Sequence[str], known: Facts | None = None
) -> Export:
    """:func:`~domain.pddl.export.build_problem` of ``goal`` in ``world`` with the planning
    schemas and the acting ``robots``: a kept one with its initial values set to ``world``'s
    facts when only those differ (see the module docstring). ``known``: the world's
    :func:`~domain.pddl.export.problem_facts` with the sorted ``robots`` (computed if None).
    A kept problem is the caller's until the next call (:func:`valid` holds a lock over both)."""
    schemas = planning_schemas()
    acting = tuple(sorted(robots))
    entities, true = known if known is not None else problem_facts(world, acting)
    facts = [f for f in true if allowed(f, goal)]
    chosen = tuple(s.name for s in usable_schemas(schemas, facts))
    layout = tuple((kind, tuple(ids)) for kind, ids in entities.items())
    key = (acting, goal, schemas, layout, chosen, extra_goals(world, goal))
    export = _KEPT.pop(key, None)
    if export is None:
        export = build_problem(world, goal, schemas, acting)
    else:
        _set_init(export, frozenset(facts))
    _KEPT[key] = export
    while len(_KEPT) > KEPT:
        _KEPT.popitem(last=False)
    return export


def _set_init(export: Export, facts: frozenset[Atom]) -> None:
    """Set the initial values of ``export``'s problem to ``facts`` (the others false)."""
    problem = export.problem
    for atom, value in [*((a, False) for a in export.init - facts), *((a, True) for a in facts - export.init)]:  # fmt: skip
        args = [problem.object(export.names.pddl(a)) for a in atom.args]
        problem.set_initial_value(problem.fluent(atom.predicate)(*args), value)
    export.init = facts
