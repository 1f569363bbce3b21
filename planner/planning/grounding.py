"""World + skill schemas + goal -> a ground STRIPS task, straight from the world model.

The same task the PDDL export describes (domain/pddl.py), grounded without the PDDL round trip:
static predicates (``surface_at``, ``carries``, ``may_reach``, ...) are joined first, so a pick is
only grounded at the station its surface is worked from; then a relaxed reachability fixpoint
drops every operator whose preconditions can never hold. Existential goal clauses get the same
final phase as the export (``acting`` / ``finish`` / ``finished`` / ``achieve_goal_K_J``), and the
goal-wide constraints the same compilation (tokens of ``distinct`` groups, static facts left out
for cleared surfaces and addressed objects, ``platform_free`` of a cleared platform), so the two
agree on what a plan means.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace

from domain.actions import ActionSchema, Lit
from domain.goals.check import conflict
from domain.goals.goal import Goal, options_of
from domain.pddl.export import (
    PlannedAction,
    extra_goals,
    phased,
    problem_facts,
    tokens,
    usable_schemas,
)
from domain.pddl.names import ACTING, FINISHED, GOAL_FLAG
from domain.predicates import PREDICATES, Atom
from domain.world.model import World

ACTING_FACT, FINISHED_FACT = Atom(ACTING, ()), Atom(FINISHED, ())


@dataclass(frozen=True)
class GroundOp:
    """One ground operator: a skill step (``action``), the phase switch, or an achieve step
    that certifies ``option`` of an existential clause. Atoms are positive."""

    name: str
    pre: frozenset[Atom]
    neg: frozenset[Atom]  # atoms that must be false
    add: frozenset[Atom]
    delete: frozenset[Atom]
    action: PlannedAction | None = None
    option: Atom | None = None


@dataclass(frozen=True)
class GroundTask:
    init: frozenset[Atom]  # the true fluent atoms (static ones left out)
    goal: frozenset[Atom]  # positive goal atoms
    neg_goal: frozenset[Atom]  # goal atoms that must be false
    ops: tuple[GroundOp, ...]
    world_facts: frozenset[Atom] = frozenset()  # every true atom of the world, static ones too
    fallback: GroundTask | None = None  # the full task when this one commits to a choice

    @property
    def strips(self) -> bool:
        """Positive preconditions and goals only."""
        return not self.neg_goal and not any(op.neg for op in self.ops)

    def facts(self) -> frozenset[Atom]:
        """Every atom the task mentions."""
        out = set(self.init) | self.goal | self.neg_goal
        for op in self.ops:
            out |= op.pre | op.neg | op.add | op.delete
        return frozenset(out)


def ground(
    world: World, goal: Goal, schemas: Iterable[ActionSchema], robots: Sequence[str] | None = None
) -> GroundTask:
    """The ground task of ``goal`` in ``world`` for the acting ``robots`` (all when None).

    A goal with ``distinct`` groups (counts, "the other") is first grounded as it is, then
    committed to one choice of things per group (:func:`commit`): the task returned is the
    committed one, with the full task as its ``fallback`` (searched when the committed one is
    unsolvable). The delete relaxation's heuristic cannot tell one box from two, so searching
    the full task for "four boxes on the table" wanders; the committed one is a set of atoms.
    """
    schemas = tuple(schemas)
    full = _ground(world, goal, schemas, robots)
    if not goal.distinct:
        return full
    chosen = commit(goal, world, full)
    return replace(_ground(world, chosen, schemas, robots), fallback=full)


def commit(goal: Goal, world: World, task: GroundTask) -> Goal:
    """``goal`` with each clause of a ``distinct`` group replaced by one option, pairwise about
    different things, free of conflicts with the goal's atoms: options already true first, then
    those the delete relaxation reaches, then the rest (each in the clause's order)."""
    reached = _reachable(set(task.init), task.ops)
    atoms = [c for c in goal.clauses if isinstance(c, Atom)]
    clauses = list(goal.clauses)
    for group in goal.distinct:
        used: set[str] = set()
        for k in sorted(group, key=lambda k: len(options_of(goal.clauses[k]))):
            ranked = sorted(
                options_of(goal.clauses[k]),
                key=lambda o: (o not in task.init, o not in reached),
            )
            free = [o for o in ranked if o.args[0] not in used and _free(o, atoms, world, k, goal)]
            pick = (free or ranked)[0]
            used.add(pick.args[0])
            clauses[k] = pick
    return Goal(tuple(clauses), goal.text, (), goal.cleared, goal.handlers)


def _free(option: Atom, atoms: Sequence[Atom], world: World, k: int, goal: Goal) -> bool:
    return all(a is goal.clauses[k] or conflict(a, option, world) is None for a in atoms)


def _ground(
    world: World, goal: Goal, schemas: tuple[ActionSchema, ...], robots: Sequence[str] | None
) -> GroundTask:
    acting = tuple(sorted(robots if robots is not None else world.robots))
    entities, facts = problem_facts(world, acting, goal)
    static = {f for f in facts if PREDICATES[f.predicate].static}
    init = {f for f in facts if not PREDICATES[f.predicate].static}
    in_phase = phased(goal)
    usable = tuple(usable_schemas(schemas, facts))
    pools = tuple((t, tuple(ids)) for t, ids in entities.items())
    ops = list(_skill_ops(usable, pools, frozenset(static), bool(in_phase)))
    goal_pos: set[Atom] = set(extra_goals(world, goal))
    goal_neg: set[Atom] = set()
    if in_phase:
        init.add(ACTING_FACT)
        ops.append(GroundOp("finish", frozenset({ACTING_FACT}), frozenset(), frozenset({FINISHED_FACT}), frozenset({ACTING_FACT})))  # fmt: skip
    token = tokens(goal)
    init |= {Atom(t, ()) for names in token.values() for t in names.values()}
    for k, clause in enumerate(goal.clauses):
        if k not in in_phase:
            atom = options_of(clause)[0]
            (goal_pos if atom.positive else goal_neg).add(_plain(atom))
            continue
        flag = Atom(f"{GOAL_FLAG}{k}", ())
        goal_pos.add(flag)
        ops += _achieve_ops(k, options_of(clause), flag, token.get(k, {}))
    reachable = _reachable(init, ops)
    kept = tuple(op for op in ops if op.pre <= reachable)
    return GroundTask(
        frozenset(init), frozenset(goal_pos), frozenset(goal_neg), kept, frozenset(facts)
    )


def _achieve_ops(
    k: int, options: Sequence[Atom], flag: Atom, token: Mapping[str, str]
) -> list[GroundOp]:
    """The achieve operators of phased clause ``k``: one per option, each consuming the token
    of its option's thing when the clause is in a ``distinct`` group."""
    out = []
    for j, option in enumerate(options):
        pre: set[Atom] = {FINISHED_FACT}
        neg: set[Atom] = set()
        (pre if option.positive else neg).add(_plain(option))
        used = {Atom(token[option.args[0]], ())} if option.args[0] in token else set()
        name = f"achieve_{GOAL_FLAG}{k}_{j}"
        out.append(GroundOp(name, frozenset(pre | used), frozenset(neg), frozenset({flag}), frozenset(used), option=option))  # fmt: skip
    return out


def clear_cache() -> None:
    """Forget the skill operators kept between replans (benchmarks measure cold plans)."""
    _skill_ops.cache_clear()


@functools.lru_cache(maxsize=8)
def _skill_ops(
    schemas: tuple[ActionSchema, ...],
    pools: tuple[tuple[str, tuple[str, ...]], ...],
    static: frozenset[Atom],
    phase: bool,
) -> tuple[GroundOp, ...]:
    """The skill operators; kept between the replans of a run (same entities and static facts,
    only the fluent facts changed)."""
    entities = {t: list(ids) for t, ids in pools}
    ops: list[GroundOp] = []
    for schema in schemas:
        template = _Template.of(schema)
        for binding in _bindings(schema, entities, set(static)):
            op = _op(schema, template, binding, static, len(ops))
            if op is not None:
                ops.append(_in_phase(op) if phase else op)
    return tuple(ops)


def _plain(atom: Atom) -> Atom:
    return atom if atom.positive else Atom(atom.predicate, atom.args)


def _in_phase(op: GroundOp) -> GroundOp:
    return GroundOp(op.name, op.pre | {ACTING_FACT}, op.neg, op.add, op.delete, op.action)


def _bindings(
    schema: ActionSchema, entities: Mapping[str, list[str]], static: set[Atom]
) -> Iterable[dict[str, str]]:
    """Parameter bindings that satisfy the schema's positive static preconditions (a join over
    the static facts, most constraining first), the free parameters from their types."""
    by_pred: dict[str, list[tuple[str, ...]]] = {}
    for f in sorted(static, key=lambda a: (a.predicate, a.args)):
        by_pred.setdefault(f.predicate, []).append(f.args)
    lits = [lit for lit in schema.pre if lit.positive and PREDICATES[lit.predicate].static]
    lits.sort(key=lambda lit: len(by_pred.get(lit.predicate, ())))
    partial: list[dict[str, str]] = [{}]
    for lit in lits:
        partial = [b for p in partial for b in _extend(p, lit, by_pred.get(lit.predicate, []))]
    params = schema.entity_params
    for b in partial:
        free = [p for p in params if p.name not in b]
        pools = [entities[p.type] for p in free]
        for values in itertools.product(*pools):
            yield {**b, **{p.name: v for p, v in zip(free, values, strict=True)}}


def _extend(
    binding: dict[str, str], lit: Lit, rows: list[tuple[str, ...]]
) -> Iterable[dict[str, str]]:
    for row in rows:
        if all(binding.get(a, v) == v for a, v in zip(lit.args, row, strict=True)):
            new = dict(binding)
            new.update(zip(lit.args, row, strict=True))
            yield new


_Lits = tuple[tuple[str, tuple[str, ...]], ...]  # (predicate, argument names) each


@dataclass(frozen=True)
class _Template:
    """A schema's literals split for fast grounding: (predicate, argument names) each."""

    static_pos: _Lits
    static_neg: _Lits
    pre: _Lits
    neg: _Lits
    add: _Lits
    delete: _Lits

    @classmethod
    def of(cls, schema: ActionSchema) -> _Template:
        def pick(lits: Iterable[Lit], static: bool | None, positive: bool) -> _Lits:
            return tuple(
                (lit.predicate, lit.args)
                for lit in lits
                if lit.positive == positive
                and (static is None or PREDICATES[lit.predicate].static == static)
            )

        return cls(
            pick(schema.pre, True, True),
            pick(schema.pre, True, False),
            pick(schema.pre, False, True),
            pick(schema.pre, False, False),
            pick(schema.effects, None, True),
            pick(schema.effects, None, False),
        )


def _op(
    schema: ActionSchema, t: _Template, b: dict[str, str], static: frozenset[Atom], k: int
) -> GroundOp | None:
    def atoms(lits: _Lits) -> frozenset[Atom]:
        return frozenset(Atom(p, tuple(b[a] for a in args)) for p, args in lits)

    if t.static_neg and atoms(t.static_neg) & static:
        return None  # (the positive static conditions hold: the bindings come from their join)
    pre, neg = atoms(t.pre), atoms(t.neg)
    if pre & neg:
        return None
    add = atoms(t.add)
    delete = atoms(t.delete) - add  # PDDL: an atom both added and deleted is added
    return GroundOp(f"a{k}", pre, neg, add, delete, PlannedAction(schema, b))


def _reachable(init: set[Atom], ops: Sequence[GroundOp]) -> set[Atom]:
    """The atoms of the delete relaxation's fixpoint from ``init``."""
    reached = set(init)
    waiting = list(ops)
    while True:
        later = []
        for op in waiting:
            if op.pre <= reached:
                reached |= op.add
            else:
                later.append(op)
        if len(later) == len(waiting):
            return reached
        waiting = later
