"""Skill declarations + world + goal -> a unified-planning problem, PDDL files, and back.

Robots' capabilities shape the domain: a schema whose static preconditions cannot hold for any
acting robot (drive while holding, pick from a platform) is left out, so the planner only plans
what the robots can do.

Existential goal clauses hold in the final state, jointly. They are compiled to STRIPS (so every
planner reads them) with a final phase: every skill action needs the 0-ary fluent ``acting``,
which is true initially; the action ``finish`` ends the acting phase (deletes ``acting``, adds
``finished``); then one ``achieve_goal_K_J`` action per option J of clause K, which needs
``finished`` and the option, adds the flag ``goal_K``. The goal is every flag and every named
atom. Nothing changes the world after ``finish``, so each flag certifies its option in the final
state, and options of different clauses are true together (two clauses about one box's place
need two boxes). A goal without existential clauses has no phase.

The goal-wide constraints (domain/goals/goal.py) compile to STRIPS as well:

- ``distinct`` groups: a token fluent ``goal_tG_I`` per group G and thing I, true initially;
  each achieve action of a clause of group G needs its option's thing's token and deletes it,
  so no thing certifies two clauses of one group (a clause of a group is phased even when it
  is one atom);
- ``cleared`` surfaces: the static ``may_place(r, s)`` facts of a cleared surface are left
  out (nothing is put there), and a cleared platform adds the goal ``platform_free(p)``;
- ``handlers``: the static ``may_reach(r, o)`` facts of an addressed object are kept for its
  robot only (the others may not pick it).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import unified_planning.model as upm
from unified_planning.io import PDDLWriter

from domain.actions import ActionSchema
from domain.goals.goal import AnyOf, Goal, options_of
from domain.pddl.names import ACTING, FINISH, FINISHED, GOAL_FLAG, TOKEN, NameMap, sanitize
from domain.pddl.up import BoolType, Fluent, InstantaneousAction, Object, UserType
from domain.predicates import ENTITY_TYPES, OFF_STATION, PREDICATES, Atom
from domain.world.model import World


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


Facts = tuple[dict[str, list[str]], list[Atom]]  # entities by type, the atoms true over them


def problem_facts(world: World, robots: Sequence[str], goal: Goal | None = None) -> Facts:
    """The exported entities by type and the atoms true over them (``robots``: the acting ones),
    without the static facts ``goal``'s cleared surfaces and addressed objects rule out."""
    entities = _entities(world, robots)
    facts = _true_facts(world, entities)
    return entities, facts if goal is None else [f for f in facts if allowed(f, goal)]


def allowed(fact: Atom, goal: Goal) -> bool:
    """False for ``may_place(r, s)`` of a cleared surface s and ``may_reach(r, o)`` of an
    object o addressed to a robot other than r."""
    if fact.predicate == "may_place":
        return fact.args[1] not in goal.cleared
    if fact.predicate == "may_reach":
        robot, item = fact.args
        return all(r == robot for o, r in goal.handlers if o == item)
    return True


def phased(goal: Goal) -> tuple[int, ...]:
    """The clauses certified in the final phase: the existential ones and those of a group."""
    grouped = {k for g in goal.distinct for k in g}
    return tuple(k for k, c in enumerate(goal.clauses) if isinstance(c, AnyOf) or k in grouped)


def extra_goals(world: World, goal: Goal) -> tuple[Atom, ...]:
    """Goal atoms besides the clauses: ``platform_free(p)`` of each cleared platform."""
    return tuple(
        Atom("platform_free", (s,))
        for s in goal.cleared
        if world.surfaces[s].carried_by is not None
    )


def tokens(goal: Goal) -> dict[int, dict[str, str]]:
    """Per phased clause of a ``distinct`` group: thing -> the name of its token fluent."""
    out: dict[int, dict[str, str]] = {}
    for g, group in enumerate(goal.distinct):
        things = sorted({o.args[0] for k in group for o in options_of(goal.clauses[k])})
        names = {t: f"{TOKEN}{g}_{i}" for i, t in enumerate(things)}
        for k in group:
            out.setdefault(k, {}).update(names)
    return out


def usable_schemas(schemas: Iterable[ActionSchema], facts: Iterable[Atom]) -> list[ActionSchema]:
    """The schemas some acting robot can do (each static precondition has a true fact)."""
    used = {f.predicate for f in facts}
    return [s for s in schemas if _applicable(s, used)]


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
    schemas = tuple(schemas)
    own = {*PREDICATES, *(s.name for s in schemas), "total-cost", sanitize(name)}
    names = NameMap(taken=frozenset(own))  # an object called "pick" or "on" becomes "pick_"
    types: dict[str, upm.Type] = {t: UserType(t) for t in ENTITY_TYPES}
    entities, facts = problem_facts(world, acting, goal)
    chosen = usable_schemas(schemas, facts)
    problem = upm.Problem(sanitize(name))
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
    phase = _final_phase(problem) if phased(goal) else None
    for schema in chosen:
        act = _action(schema, types, fluents)
        if phase is not None:
            act.add_precondition(phase.acting())
        problem.add_action(act)
        export.schemas[act.name] = schema
    _add_goal(export, goal, fluents, objects, phase)
    for atom in extra_goals(world, goal):
        problem.add_goal(fluents[atom.predicate](*(objects[a] for a in atom.args)))
    return export


def _action(schema: ActionSchema, types: dict[str, upm.Type], fluents: dict) -> InstantaneousAction:
    """A schema as a PDDL action; parameters get PDDL names (``?object`` is a keyword)."""
    pname = {p.name: param_name(p.name) for p in schema.entity_params}
    params = {pname[p.name]: types[p.type] for p in schema.entity_params}
    act = InstantaneousAction(schema.name, **params)
    for lit in schema.pre:
        expr = fluents[lit.predicate](*(act.parameter(pname[a]) for a in lit.args))
        act.add_precondition(expr if lit.positive else ~expr)
    for lit in schema.effects:
        atom = fluents[lit.predicate](*(act.parameter(pname[a]) for a in lit.args))
        act.add_effect(atom, lit.positive)
    return act


def param_name(name: str) -> str:
    """The PDDL variable name of a schema parameter (never a PDDL keyword)."""
    return sanitize(name)


@dataclass(frozen=True)
class _Phase:
    """The final phase's fluents (see the module doc)."""

    acting: upm.Fluent
    finished: upm.Fluent


def _final_phase(problem: upm.Problem) -> _Phase:
    phase = _Phase(Fluent(ACTING, BoolType()), Fluent(FINISHED, BoolType()))
    problem.add_fluent(phase.acting, default_initial_value=False)
    problem.add_fluent(phase.finished, default_initial_value=False)
    problem.set_initial_value(phase.acting(), True)
    finish = InstantaneousAction(FINISH)
    finish.add_precondition(phase.acting())
    finish.add_effect(phase.acting(), False)
    finish.add_effect(phase.finished(), True)
    problem.add_action(finish)
    return phase


def _add_goal(
    export: Export, goal: Goal, fluents: dict, objects: dict, phase: _Phase | None
) -> None:
    def expr(atom: Atom) -> upm.FNode:
        e = fluents[atom.predicate](*(objects[a] for a in atom.args))
        return e if atom.positive else ~e

    token = _token_fluents(export.problem, goal)
    in_phase = phased(goal)
    for k, clause in enumerate(goal.clauses):
        if k not in in_phase:
            export.problem.add_goal(expr(options_of(clause)[0]))
            continue
        assert phase is not None
        flag = Fluent(f"{GOAL_FLAG}{k}", BoolType())
        export.problem.add_fluent(flag, default_initial_value=False)
        mine = tokens(goal).get(k, {})
        for j, option in enumerate(options_of(clause)):
            act = InstantaneousAction(f"achieve_{GOAL_FLAG}{k}_{j}")
            act.add_precondition(phase.finished())
            act.add_precondition(expr(option))
            if option.args[0] in mine:
                act.add_precondition(token[mine[option.args[0]]]())
                act.add_effect(token[mine[option.args[0]]](), False)
            act.add_effect(flag(), True)
            export.problem.add_action(act)
            export.goal_actions[act.name] = option
        export.problem.add_goal(flag())


def _token_fluents(problem: upm.Problem, goal: Goal) -> dict[str, upm.Fluent]:
    out: dict[str, upm.Fluent] = {}
    for names in tokens(goal).values():
        for name in names.values():
            if name not in out:
                out[name] = Fluent(name, BoolType())
                problem.add_fluent(out[name], default_initial_value=False)
                problem.set_initial_value(out[name](), True)
    return out


def write_pddl(export: Export, out_dir: Path) -> tuple[Path, Path]:
    """Write domain.pddl and problem.pddl with unified-planning's PDDL writer."""
    return write_problem(export.problem, out_dir)


def write_problem(problem: upm.Problem, out_dir: Path) -> tuple[Path, Path]:
    """Write ``problem``'s domain.pddl and problem.pddl into ``out_dir`` (made if absent)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    writer = PDDLWriter(problem)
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
        if name == FINISH:
            continue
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
