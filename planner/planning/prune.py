"""Moves that serve no goal, dropped from a plan.

:func:`domain.pddl.export.eliminate_redundant` drops single steps and merges adjacent drives. A robot
that drives out of another's way and on again leaves a chain of drives none of which can go
alone (the next one starts where it ended, and a station holds one robot): here each robot's own
runs of drives (consecutive in its own sequence, other robots' steps between) are dropped as a
whole where the plan still reaches the goal, or collapsed into one drive from the run's start to
its end.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from domain.goals.goal import Goal
from domain.pddl.export import PlannedAction
from domain.predicates import Atom

Ground = tuple[frozenset[Atom], frozenset[Atom], frozenset[Atom], frozenset[Atom]]


def _plain(atoms: Iterable[Atom], positive: bool) -> frozenset[Atom]:
    return frozenset(Atom(a.predicate, a.args) for a in atoms if a.positive == positive)


def _ground(a: PlannedAction) -> Ground:
    pre, eff = a.schema.preconditions(a.binding), a.schema.postconditions(a.binding)
    return _plain(pre, True), _plain(pre, False), _plain(eff, True), _plain(eff, False)


def reaches(init: frozenset[Atom], plan: Sequence[PlannedAction], goal: Goal) -> bool:
    """Whether ``plan`` is applicable from ``init`` and ends with ``goal`` true."""
    state = set(init)
    for a in plan:
        pos, neg, add, delete = _ground(a)
        if not pos <= state or neg & state:
            return False
        state = (state - delete) | add
    return goal.holds_in(state)


def _runs(plan: Sequence[PlannedAction]) -> list[list[int]]:
    """Per robot, maximal runs of its chained steps (drives) with none of its other steps
    between; indices into ``plan``."""
    runs: list[list[int]] = []
    current: dict[str, list[int]] = {}
    for i, a in enumerate(plan):
        robot = a.binding["robot"]
        if a.schema.chain is None:
            if len(current.get(robot, [])) > 1:
                runs.append(current[robot])
            current[robot] = []
            continue
        current.setdefault(robot, []).append(i)
    runs += [r for r in current.values() if len(r) > 1]
    return runs


def _collapsed(plan: Sequence[PlannedAction], run: list[int]) -> PlannedAction | None:
    first, last = plan[run[0]], plan[run[-1]]
    if first.schema != last.schema or first.schema.chain is None:
        return None
    src, dst = first.schema.chain
    if first.binding[src] == last.binding[dst]:
        return None
    return PlannedAction(first.schema, {**first.binding, dst: last.binding[dst]})


def drop_idle_moves(
    init: frozenset[Atom], plan: list[PlannedAction], goal: Goal
) -> list[PlannedAction]:
    """``plan`` without the runs of drives (or with them collapsed) that no goal needs."""
    changed = True
    while changed:
        changed = False
        for run in _runs(plan):
            for k in range(len(run), 1, -1):  # the longest sub-run first
                for s in range(len(run) - k + 1):
                    sub = run[s : s + k]
                    merged = _collapsed(plan, sub)
                    trials = [_without(plan, sub, None)]
                    if merged is not None:  # one drive, where the run began or where it ended
                        trials += [_without(plan, sub, merged, k) for k in (sub[0], sub[-1])]
                    good = [t for t in trials if reaches(init, t, goal)]
                    if good:
                        plan, changed = good[0], True
                        break
                if changed:
                    break
            if changed:
                break
    return plan


def _without(
    plan: Sequence[PlannedAction],
    drop: list[int],
    put: PlannedAction | None,
    at: int | None = None,
) -> list[PlannedAction]:
    """``plan`` without the steps ``drop``; ``put`` in place of step ``at`` (one of them)."""
    out = []
    for i, a in enumerate(plan):
        if i == at and put is not None:
            out.append(put)
        elif i not in drop:
            out.append(a)
    return out
