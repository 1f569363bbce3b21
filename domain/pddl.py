"""Skill declarations + world + goal -> a unified-planning problem, PDDL files, and back.

Robots' capabilities shape the domain: a schema whose static preconditions cannot hold for any
acting robot (drive while holding, pick from a platform) is left out, so the planner only plans
what the robots can do. Existential goal clauses become one 0-ary ``goal_K`` fluent each, reached
by one ``achieve_goal_K_J`` action per option, so the problem stays STRIPS for every planner.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import unified_planning.model as upm
from unified_planning.io import PDDLWriter
from unified_planning.shortcuts import BoolType, Fluent, InstantaneousAction, Object, UserType

from domain.actions import ActionSchema
from domain.goal import AnyOf, Goal
from domain.pddl_names import NameMap
from domain.predicates import ENTITY_TYPES, OFF_STATION, PREDICATES, Atom
from domain.world import World


@dataclass
class Export:
    """A built problem and what is needed to read its plans back."""

    problem: upm.Problem
    names: NameMap
    schemas: dict[str, ActionSchema]  # PDDL action name -> schema
    goal_actions: dict[str, Atom] = field(default_factory=dict)  # dummy action -> chosen option
    robots: tuple[str, ...] = ()
    init: frozenset[Atom] = frozenset()  # the true facts of the initial state


@dataclass(frozen=True)
class PlannedAction:
    """One step of a plan read back: a schema and its entity arguments (world ids)."""

    schema: ActionSchema
    binding: dict[str, str]


def _entities(world: World, robots: Sequence[str]) -> dict[str, list[str]]:
    stations = sorted(world.stations)
    if len(robots) > 1 or any(world.robots[r].station is None for r in robots):
        stations.append(OFF_STATION)  # with several robots, one may park to make way
    return {
        "robot": list(robots),
        "station": stations,
        "surface": sorted(world.surfaces),
        "item": sorted(world.objects),
    }


def _true_facts(world: World, entities: dict[str, list[str]]) -> list[Atom]:
    """Every predicate atom true in the world over the exported entities."""
    facts = []
    for pred in PREDICATES.values():
        pools = [entities[t] for t in pred.params]
        for args in itertools.product(*pools):
            atom = Atom(pred.name, tuple(args))
            if atom.holds(world):
                facts.append(atom)
    return facts


def _applicable(schema: ActionSchema, facts: set[str]) -> bool:
    """False when some static precondition has no true fact at all (no robot can do it)."""
    return all(not PREDICATES[lit.predicate].static or lit.predicate in facts for lit in schema.pre)


def build_problem(
    world: World,
    goal: Goal,
    schemas: Iterable[ActionSchema],
    robots: Sequence[str] | None = None,
    name: str = "skillplan",
) -> Export:
    """The unified-planning problem for ``goal`` in ``world``, acted on by ``robots`` (all robots
    when None)."""
    acting = tuple(sorted(robots if robots is not None else world.robots))
    names = NameMap()
    types: dict[str, UserType] = {t: UserType(t) for t in ENTITY_TYPES}
    entities = _entities(world, acting)
    facts = _true_facts(world, entities)
    used = {f.predicate for f in facts}
    chosen = [s for s in schemas if _applicable(s, used)]
    problem = upm.Problem(names.add(name))
    fluents = {}
    for pred in PREDICATES.values():
        params = {f"a{i}": types[t] for i, t in enumerate(pred.params)}
        fluents[pred.name] = Fluent(pred.name, BoolType(), **params)
        problem.add_fluent(fluents[pred.name], default_initial_value=False)
    objects = {}
    for kind, ids in entities.items():
        for ident in ids:
            objects[ident] = Object(names.add(ident), types[kind])
            problem.add_object(objects[ident])
    for atom in facts:
        problem.set_initial_value(fluents[atom.predicate](*(objects[a] for a in atom.args)), True)
    export = Export(problem, names, {}, robots=acting, init=frozenset(facts))
    for schema in chosen:
        problem.add_action(_action(schema, types, fluents, names))
        export.schemas[names.pddl(schema.name)] = schema
    _add_goal(export, goal, fluents, objects)
    return export


def _action(
    schema: ActionSchema, types: dict[str, UserType], fluents: dict, names: NameMap
) -> InstantaneousAction:
    params = {p.name: types[p.type] for p in schema.entity_params}
    act = InstantaneousAction(names.add(schema.name), **params)
    for lit in schema.pre:
        expr = fluents[lit.predicate](*(act.parameter(a) for a in lit.args))
        act.add_precondition(expr if lit.positive else ~expr)
    for lit in schema.effects:
        act.add_effect(fluents[lit.predicate](*(act.parameter(a) for a in lit.args)), lit.positive)
    return act


def _add_goal(export: Export, goal: Goal, fluents: dict, objects: dict) -> None:
    def expr(atom: Atom) -> upm.FNode:
        e = fluents[atom.predicate](*(objects[a] for a in atom.args))
        return e if atom.positive else ~e

    for k, clause in enumerate(goal.clauses):
        if isinstance(clause, Atom):
            export.problem.add_goal(expr(clause))
            continue
        assert isinstance(clause, AnyOf)
        flag = Fluent(f"goal_{k}", BoolType())
        export.problem.add_fluent(flag, default_initial_value=False)
        for j, option in enumerate(clause.options):
            act = InstantaneousAction(f"achieve_goal_{k}_{j}")
            act.add_precondition(expr(option))
            act.add_effect(flag(), True)
            export.problem.add_action(act)
            export.goal_actions[act.name] = option
        export.problem.add_goal(flag())


def write_pddl(export: Export, out_dir: Path) -> tuple[Path, Path]:
    """Write domain.pddl and problem.pddl with unified-planning's PDDL writer."""
    out_dir.mkdir(parents=True, exist_ok=True)
    writer = PDDLWriter(export.problem)
    domain_path, problem_path = out_dir / "domain.pddl", out_dir / "problem.pddl"
    writer.write_domain(str(domain_path))
    writer.write_problem(str(problem_path))
    return domain_path, problem_path


def read_up_plan(export: Export, plan: upm.Plan) -> tuple[list[PlannedAction], list[Atom]]:
    """A unified-planning plan -> skill steps and the existential options it chose."""
    steps = [
        (a.action.name, [str(p.object().name) for p in a.actual_parameters]) for a in plan.actions
    ]
    return read_steps(export, steps)


def read_plan_text(export: Export, text: str) -> tuple[list[PlannedAction], list[Atom]]:
    """A plan printed by a PDDL planner ("(pick r o s st)" lines; ';' comments) -> steps."""
    steps = []
    for line in text.splitlines():
        line = line.split(";")[0].strip()
        if line.startswith("(") and line.endswith(")"):
            head, *args = line[1:-1].split()
            steps.append((head.lower(), [a.lower() for a in args]))
    return read_steps(export, steps)


def read_steps(
    export: Export, steps: Sequence[tuple[str, Sequence[str]]]
) -> tuple[list[PlannedAction], list[Atom]]:
    actions, chosen = [], []
    for name, args in steps:
        if name in export.goal_actions:
            chosen.append(export.goal_actions[name])
            continue
        schema = export.schemas[name]
        ids = [export.names.ident(a) for a in args]
        actions.append(
            PlannedAction(
                schema, {p.name: i for p, i in zip(schema.entity_params, ids, strict=True)}
            )
        )
    return actions, chosen


Step = tuple[frozenset[Atom], frozenset[Atom], frozenset[Atom], frozenset[Atom]]


def _ground(action: PlannedAction) -> Step:
    """(positive pre, negative pre, add, delete) atoms of a planned step."""
    b = action.binding
    pre, eff = action.schema.preconditions(b), action.schema.postconditions(b)

    def plain(atoms: Iterable[Atom]) -> frozenset[Atom]:
        return frozenset(Atom(a.predicate, a.args) for a in atoms)

    return (
        plain(a for a in pre if a.positive),
        plain(a for a in pre if not a.positive),
        plain(a for a in eff if a.positive),
        plain(a for a in eff if not a.positive),
    )


def _reaches(init: frozenset[Atom], steps: Sequence[Step], goal: Goal) -> bool:
    state = set(init)
    for pos, neg, add, delete in steps:
        if not pos <= state or neg & state:
            return False
        state -= delete
        state |= add
    return all(_clause_holds(c, state) for c in goal.clauses)


def _clause_holds(clause: Atom | AnyOf, state: set[Atom]) -> bool:
    options = clause.options if isinstance(clause, AnyOf) else (clause,)
    return any((Atom(a.predicate, a.args) in state) == a.positive for a in options)


def eliminate_redundant(
    export: Export, actions: list[PlannedAction], goal: Goal
) -> list[PlannedAction]:
    """Greedy action elimination: drop every step the plan reaches the goal without (satisficing
    planners leave detours, e.g. an idle robot driving somewhere)."""
    plan = list(actions)
    steps = [_ground(a) for a in plan]
    i = 0
    while i < len(plan):
        if _reaches(export.init, steps[:i] + steps[i + 1 :], goal):
            del plan[i], steps[i]
            continue
        merged = _merge(plan[i], plan[i + 1]) if i + 1 < len(plan) else None
        if merged is not None:
            trial = [*steps[:i], _ground(merged), *steps[i + 2 :]]
            if _reaches(export.init, trial, goal):
                plan[i : i + 2], steps = [merged], trial
                continue
        i += 1
    return plan


def _merge(a: PlannedAction, b: PlannedAction) -> PlannedAction | None:
    """The composition of two consecutive calls of a chained schema, or None."""
    chain = a.schema.chain
    if chain is None or a.schema != b.schema:
        return None
    src, dst = chain
    same = all(a.binding[k] == b.binding[k] for k in a.binding if k not in chain)
    if not same or a.binding[dst] != b.binding[src]:
        return None
    return PlannedAction(a.schema, {**a.binding, dst: b.binding[dst]})
