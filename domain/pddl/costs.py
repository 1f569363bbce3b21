"""Action costs on a built problem: PDDL ``:action-costs`` with ``(increase (total-cost) ...)``.

Each skill schema's cost is a static integer fluent over the parameters it depends on (e.g. a
drive's robot, origin and destination; a pick's robot), set in the initial state for every
combination of objects, and the problem minimises the sum (unified-planning's
``MinimizeActionCosts``; its PDDL writer emits ``:action-costs`` and ``total-cost``). The goal
bookkeeping actions (``finish``, ``achieve_goal_K_J``) cost nothing.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping

import unified_planning.model as upm

from domain.actions import ActionSchema
from domain.pddl.export import Export, param_name
from domain.pddl.up import Fluent, Int, IntType, MinimizeActionCosts

CostParams = Callable[[ActionSchema], tuple[str, ...]]
"""The entity parameters a schema's cost depends on."""
CostFn = Callable[[ActionSchema, Mapping[str, str]], int]
"""The cost (a non-negative integer) of a schema for a binding of those parameters (world ids)."""


def add_action_costs(export: Export, params: CostParams, cost: CostFn) -> None:
    """Give every action of ``export.problem`` a cost and minimise their sum."""
    problem = export.problem
    by_type = {t.name: list(problem.objects(t)) for t in problem.user_types}
    costs: dict[upm.Action, upm.Expression] = {}
    for action in problem.actions:
        schema = export.schemas.get(action.name)
        if schema is None:  # goal bookkeeping
            costs[action] = Int(0)
            continue
        names = params(schema)
        types = {n: schema.param(n).type for n in names}
        fluent = Fluent(
            f"cost_{action.name}",
            IntType(0),
            **{param_name(n): _utype(problem, types[n]) for n in names},
        )
        problem.add_fluent(fluent, default_initial_value=0)
        for objs in itertools.product(*(by_type.get(types[n], []) for n in names)):
            binding = {n: export.names.ident(o.name) for n, o in zip(names, objs, strict=True)}
            problem.set_initial_value(fluent(*objs), Int(max(0, int(cost(schema, binding)))))
        costs[action] = fluent(*(action.parameter(param_name(n)) for n in names))
    problem.add_quality_metric(MinimizeActionCosts(costs))


def _utype(problem: upm.Problem, name: str) -> upm.Type:
    for t in problem.user_types:
        if t.name == name:
            return t
    raise KeyError(name)
