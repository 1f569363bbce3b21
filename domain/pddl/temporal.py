"""A built problem as a temporal one: PDDL 2.1 durative actions with the skills' durations.

Each skill action becomes a unified-planning ``DurativeAction`` over the same parameters:

- its duration is a static real fluent ``duration_<action>`` over the parameters the duration
  depends on, set in the initial state for every combination of objects from the skills'
  duration models (seconds);
- a precondition its own effects change holds ``at start`` (the state it starts from); every
  other precondition holds over the whole action, ``at start`` to ``at end`` (what it works
  with stays true while it works);
- an effect that makes an atom false happens ``at start`` (a robot leaves its origin, takes the
  station it drives to, closes its gripper, when it starts), one that makes an atom true
  ``at end`` (the robot is at the station, the object on the table, when it is done);
- a robot does one skill at a time: the fluent ``robot_idle`` of the action's robot is needed
  and cleared at start, set again at end.

The goal bookkeeping of existential clauses (``finish``, ``achieve_goal_K_J``, see
:mod:`domain.pddl.export`) stays instantaneous: ``acting`` is a precondition of every skill
action, so it holds over each of them and no skill action spans ``finish``.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import unified_planning.model as upm

from domain.actions import ActionSchema
from domain.pddl.costs import CostParams
from domain.pddl.export import Export, param_name, write_problem
from domain.pddl.up import (
    BoolType,
    ClosedTimeInterval,
    DurativeAction,
    EndTiming,
    Fluent,
    Real,
    RealType,
    StartTiming,
)

IDLE = "robot_idle"  # the fluent: the robot runs no skill now
ROBOT = "robot"  # the schema parameter that names the acting robot
RESOLUTION = Fraction(1, 100)  # [s] durations are rounded to this
SecondsFn = Callable[[ActionSchema, Mapping[str, str]], float]
"""The duration [s] of a schema for a binding of its duration's parameters (world ids)."""


@dataclass
class TemporalExport:
    """The temporal problem and the classical export it was made from (names, schemas)."""

    problem: upm.Problem
    base: Export


def temporal_problem(export: Export, params: CostParams, seconds: SecondsFn) -> TemporalExport:
    """The temporal version of ``export.problem`` (see the module doc); ``params`` gives the
    parameters a schema's duration depends on, ``seconds`` the duration for their values."""
    src = export.problem
    problem = upm.Problem(f"{src.name}_temporal")
    for fluent in src.fluents:
        problem.add_fluent(fluent, default_initial_value=src.fluents_defaults.get(fluent))
    problem.add_objects(src.all_objects)
    for fnode, value in src.explicit_initial_values.items():
        problem.set_initial_value(fnode, value)
    for goal in src.goals:
        problem.add_goal(goal)
    robot_type = next((t for t in src.user_types if t.name == ROBOT), None)
    idle = Fluent(IDLE, BoolType(), r=robot_type) if robot_type is not None else None
    if idle is not None:
        problem.add_fluent(idle, default_initial_value=False)
        for obj in src.objects(robot_type):
            problem.set_initial_value(idle(obj), True)
    for action in src.actions:
        schema = export.schemas.get(action.name)
        if schema is None or not isinstance(action, upm.InstantaneousAction):
            problem.add_action(action)  # goal bookkeeping
            continue
        duration = _duration_fluent(problem, export, schema, params(schema), seconds)
        problem.add_action(_durative(action, duration, idle))
    return TemporalExport(problem, export)


def _duration_fluent(
    problem: upm.Problem,
    export: Export,
    schema: ActionSchema,
    names: tuple[str, ...],
    seconds: SecondsFn,
) -> upm.Fluent:
    types = {
        n: next(t for t in problem.user_types if t.name == schema.param(n).type) for n in names
    }
    fluent = Fluent(
        f"duration_{schema.name}", RealType(0), **{param_name(n): types[n] for n in names}
    )
    problem.add_fluent(fluent, default_initial_value=Real(Fraction(0)))
    for objs in itertools.product(*(problem.objects(types[n]) for n in names)):
        binding = {n: export.names.ident(o.name) for n, o in zip(names, objs, strict=True)}
        value = round(Fraction(max(0.0, seconds(schema, binding))) / RESOLUTION) * RESOLUTION
        problem.set_initial_value(fluent(*objs), Real(value))
    return fluent


def _durative(
    action: upm.InstantaneousAction, duration: upm.Fluent, idle: upm.Fluent | None
) -> DurativeAction:
    """``action`` as a durative action of ``duration`` (see the module doc for the timing)."""
    params = {p.name: p.type for p in action.parameters}
    act = DurativeAction(action.name, **params)
    args = [act.parameter(p.name) for p in duration.signature]
    act.set_fixed_duration(duration(*args))
    touched = {e.fluent for e in action.effects}
    start, end = StartTiming(), EndTiming()
    whole = ClosedTimeInterval(start, end)
    for pre in action.preconditions:
        atom = pre.arg(0) if pre.is_not() else pre
        act.add_condition(start if atom in touched else whole, _renamed(pre, action, act))
    for eff in action.effects:
        fluent = _renamed(eff.fluent, action, act)
        value = eff.value.bool_constant_value()
        act.add_effect(end if value else start, fluent, value)
    robot = param_name(ROBOT)
    if idle is not None and any(p.name == robot for p in action.parameters):
        me = idle(act.parameter(robot))
        act.add_condition(start, me)
        act.add_effect(start, me, False)
        act.add_effect(end, me, True)
    return act


def _renamed(expr: upm.FNode, old: upm.Action, new: upm.Action) -> upm.FNode:
    """``expr`` over ``old``'s parameters rewritten over ``new``'s (same names)."""
    subs = {old.parameter(p.name): new.parameter(p.name) for p in old.parameters}
    return expr.substitute(subs)


def write_temporal(export: TemporalExport, out_dir: Path) -> tuple[Path, Path]:
    """Write domain.pddl and problem.pddl (PDDL 2.1) with unified-planning's PDDL writer."""
    return write_problem(export.problem, out_dir)
