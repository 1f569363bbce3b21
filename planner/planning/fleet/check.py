"""A sequential plan checked by unified-planning's plan validator on the real PDDL problem."""

from __future__ import annotations

import logging
from collections.abc import Sequence

from unified_planning.engines import ValidationResultStatus
from unified_planning.plans import ActionInstance, SequentialPlan
from unified_planning.shortcuts import PlanValidator

from domain.goals.goal import Goal
from domain.pddl.export import PlannedAction, build_problem
from domain.world.model import World
from skills.library import planning_schemas

log = logging.getLogger(__name__)


def valid(
    world: World, goal: Goal, robots: Sequence[str], actions: Sequence[PlannedAction]
) -> bool:
    """Whether ``actions`` in order reach ``goal`` from ``world`` with the acting ``robots``
    (every precondition declared by the skills, checked by the sequential plan validator on the
    problem of :func:`domain.pddl.export.build_problem`)."""
    export = build_problem(world, goal, planning_schemas(), robots)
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
