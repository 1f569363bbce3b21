"""Plans as sequences of ground steps: replayed on the exported facts, trimmed of redundant steps,
and read for the existential options they end with. Goals are checked in the final state.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from domain.goals.goal import AnyOf, Goal, options_of
from domain.goals.matching import assign
from domain.pddl.export import PlannedAction
from domain.predicates import Atom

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


def _replay(init: frozenset[Atom], steps: Sequence[Step]) -> set[Atom] | None:
    """The state after ``steps`` from ``init``, or None if a step is not applicable."""
    state = set(init)
    for pos, neg, add, delete in steps:
        if not pos <= state or neg & state:
            return None
        state -= delete
        state |= add
    return state


def _reaches(init: frozenset[Atom], steps: Sequence[Step], goal: Goal) -> bool:
    state = _replay(init, steps)
    return state is not None and goal.holds_in(state)


def chosen_options(
    init: frozenset[Atom], actions: Sequence[PlannedAction], goal: Goal
) -> list[Atom]:
    """For each existential clause that holds, an option true in the plan's final state (from
    the true facts ``init``), the first where it can be; in a ``distinct`` group, options about
    different things (:func:`domain.goals.matching.assign`)."""
    state = _replay(init, [_ground(a) for a in actions]) or set()
    true = {
        k: [o for o in options_of(c) if _clause_holds(o, state)] for k, c in enumerate(goal.clauses)
    }
    picked = assign(true, goal.distinct)
    return [picked[k] for k, c in enumerate(goal.clauses) if isinstance(c, AnyOf) and k in picked]


def _clause_holds(clause: Atom | AnyOf, state: set[Atom]) -> bool:
    options = clause.options if isinstance(clause, AnyOf) else (clause,)
    return any((Atom(a.predicate, a.args) in state) == a.positive for a in options)


def eliminate_redundant(
    init: frozenset[Atom], actions: Sequence[PlannedAction], goal: Goal
) -> list[PlannedAction]:
    """Greedy action elimination: drop every step the plan reaches the goal without (satisficing
    planners leave detours, e.g. an idle robot driving somewhere); ``init``: the true facts."""
    plan = list(actions)
    steps = [_ground(a) for a in plan]
    i = 0
    while i < len(plan):
        if _reaches(init, steps[:i] + steps[i + 1 :], goal):
            del plan[i], steps[i]
            continue
        merged = _merge(plan[i], plan[i + 1]) if i + 1 < len(plan) else None
        if merged is not None:
            trial = [*steps[:i], _ground(merged), *steps[i + 2 :]]
            if _reaches(init, trial, goal):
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
