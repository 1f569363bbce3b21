"""A sequential plan checked by unified-planning's plan validator on the real PDDL problem:
every planner's plan (the fleet model's, ``auto``'s own search's, the unified-planning
engines') before it is bound (:func:`planner.planning.engines.plan`,
:func:`planner.planning.fleet.plan.fleet_plan`).

A goal with existential clauses (or a ``distinct`` group) has a final phase in the problem
(:mod:`domain.pddl.export`): the check appends ``finish`` and, per phased clause, one of its
``achieve`` actions whose conditions hold, the option the plan chose for it first (``chosen``:
the clause certified by the option the planner meant), the clauses of a ``distinct`` group by
different things (:func:`domain.goals.matching.assign`).

The problem of a goal in a world (:func:`domain.pddl.export.build_problem`) is kept for the
next check (a replan's, or the next plan of the goal) and reused when only its initial state
differs: the same entities, acting robots, goal, usable schemas and goal atoms; the initial
values are then set to the new world's facts (a quarter of a check's time saved where the world
changed by a few facts).

The check is the loop of unified-planning's ``SequentialPlanValidator`` (each step's
conditions, then its effects, on unified-planning's sequential simulator; the goals at the
end) on a simulator kept with the problem: the validator builds a simulator per validation,
and its grounder grounds every step anew (two thirds of a check's time; a replan's plan shares
most of its ground steps with the plan before). The simulator is built again when the value of
a static fluent changes (its grounder simplified the steps it keeps with them); the initial
state is the problem's current one at every check.
"""

from __future__ import annotations

import logging
import threading
from collections import OrderedDict
from collections.abc import Hashable, Sequence
from dataclasses import dataclass

from unified_planning.engines.sequential_simulator import UPSequentialSimulator
from unified_planning.exceptions import (
    UPConflictingEffectsException,
    UPInvalidActionError,
    UPUsageError,
)
from unified_planning.model import Problem, UPState
from unified_planning.plans import ActionInstance

from domain.goals.goal import AnyOf, Goal
from domain.goals.matching import assign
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
from domain.pddl.names import FINISH
from domain.predicates import Atom
from domain.world.model import World
from skills.library import planning_schemas

log = logging.getLogger(__name__)


def fault(
    world: World,
    goal: Goal,
    robots: Sequence[str],
    actions: Sequence[PlannedAction],
    facts: Facts | None = None,
    chosen: Sequence[Atom] = (),
) -> str | None:
    """Why ``actions`` in order do not reach ``goal`` from ``world`` with the acting ``robots``
    (the first step whose conditions do not hold, or the goals unmet; checked by the sequential
    plan validator on the problem of :func:`domain.pddl.export.build_problem`, every
    precondition declared by the skills), or None when they do; ``facts``: the world's
    :func:`~domain.pddl.export.problem_facts` with the sorted ``robots``, if known; ``chosen``:
    the options of the existential clauses the plan reaches them by (see the module)."""
    with _LOCK:  # the kept problem's initial values are this check's until it is done
        why = _fault(_kept(world, goal, robots, facts), goal, actions, chosen)
    if why is not None:
        log.warning("plan not valid: %s", why)
    return why


def _fault(
    kept: _Kept, goal: Goal, actions: Sequence[PlannedAction], chosen: Sequence[Atom]
) -> str | None:
    export = kept.export
    problem = export.problem
    steps = []
    for a in actions:
        if not problem.has_action(a.schema.name):
            return f"step {a.schema.name}: no such action in the problem"
        args = [
            problem.object(export.names.pddl(a.binding[p.name])) for p in a.schema.entity_params
        ]
        steps.append(ActionInstance(problem.action(a.schema.name), args))
    if kept.simulator is None:
        kept.simulator = UPSequentialSimulator(problem, error_on_failed_checks=False)
    simulator = kept.simulator
    state = UPState(problem.explicit_initial_values, problem)
    for i, step in enumerate(steps, 1):
        try:
            unsatisfied, _ = simulator.get_unsatisfied_conditions(state, step)
            if unsatisfied:
                return f"step {i} {step}: {unsatisfied} not satisfied"
            state = simulator.apply_unsafe(state, step)
        except (UPUsageError, UPInvalidActionError, UPConflictingEffectsException) as e:
            return f"step {i} {step}: {e}"
    if problem.has_action(FINISH):
        state = _certify(export, goal, simulator, state, chosen)
    unmet = simulator.get_unsatisfied_goals(state)
    if unmet:
        return f"goals {unmet} not satisfied"
    return None


def _unmet(simulator: UPSequentialSimulator, state: UPState, problem: Problem, name: str) -> bool:
    """Whether the 0-ary action ``name`` has conditions unmet in ``state``."""
    act = ActionInstance(problem.action(name), [])
    return bool(simulator.get_unsatisfied_conditions(state, act)[0])


def _certify(
    export: Export,
    goal: Goal,
    simulator: UPSequentialSimulator,
    state: UPState,
    chosen: Sequence[Atom],
) -> UPState:
    """``state`` after the final phase: ``finish``, then per phased clause one of its
    ``achieve`` actions whose conditions hold, the option the plan chose for it first
    (``chosen``: one per existential clause, in the goal's order, as
    :func:`domain.pddl.plans.chosen_options` gives them), options about different things in a
    ``distinct`` group (:func:`domain.goals.matching.assign`); a clause no option certifies keeps
    its flag false (the goals then say which)."""
    problem = export.problem
    if _unmet(simulator, state, problem, FINISH):
        return state
    state = simulator.apply_unsafe(state, ActionInstance(problem.action(FINISH), []))
    meant = iter(chosen)
    prefer = {k: next(meant, None) for k, c in enumerate(goal.clauses) if isinstance(c, AnyOf)}
    names: dict[int, dict[Atom, str]] = {}  # clause -> option -> its achieve action
    for name, option in export.goal_actions.items():  # achieve_goal_K_J
        names.setdefault(int(name.rsplit("_", 2)[-2]), {})[option] = name
    holds: dict[int, list[Atom]] = {}  # clause -> its options that hold, the chosen first
    for k, mine in names.items():
        true = [o for o, n in mine.items() if not _unmet(simulator, state, problem, n)]
        holds[k] = [o for o in true if o == prefer.get(k)] + [o for o in true if o != prefer.get(k)]
    for k, option in sorted(assign(holds, goal.distinct).items()):
        state = simulator.apply_unsafe(state, ActionInstance(problem.action(names[k][option]), []))
    return state


@dataclass
class _Kept:
    """A kept problem, its static fluents and its simulator (None: to build)."""

    export: Export
    statics: frozenset[str]
    simulator: UPSequentialSimulator | None = None


KEPT = 4  # problems kept (the most recently checked)
_KEPT: OrderedDict[Hashable, _Kept] = OrderedDict()
_LOCK = threading.RLock()  # one check at a time on the kept problems (the console's threads)


def forget() -> None:
    """Forget the kept problems (a benchmark's planners each check a floor as its first plan)."""
    with _LOCK:
        _KEPT.clear()


def problem_of(
    world: World, goal: Goal, robots: Sequence[str], known: Facts | None = None
) -> Export:
    """:func:`~domain.pddl.export.build_problem` of ``goal`` in ``world`` with the planning
    schemas and the acting ``robots``: a kept one with its initial values set to ``world``'s
    facts when only those differ (see the module docstring). ``known``: the world's
    :func:`~domain.pddl.export.problem_facts` with the sorted ``robots`` (computed if None).
    A kept problem is the caller's until the next call (:func:`valid` holds a lock over both)."""
    return _kept(world, goal, robots, known).export


def _kept(world: World, goal: Goal, robots: Sequence[str], known: Facts | None) -> _Kept:
    schemas = planning_schemas()
    acting = tuple(sorted(robots))
    entities, true = known if known is not None else problem_facts(world, acting)
    facts = [f for f in true if allowed(f, goal)]
    chosen = tuple(s.name for s in usable_schemas(schemas, facts))
    layout = tuple((kind, tuple(ids)) for kind, ids in entities.items())
    key = (acting, goal, schemas, layout, chosen, extra_goals(world, goal))
    kept = _KEPT.pop(key, None)
    if kept is None:
        export = build_problem(world, goal, schemas, acting)
        kept = _Kept(export, frozenset(f.name for f in export.problem.get_static_fluents()))
    elif any(a.predicate in kept.statics for a in _set_init(kept.export, frozenset(facts))):
        kept.simulator = None
    _KEPT[key] = kept
    while len(_KEPT) > KEPT:
        _KEPT.popitem(last=False)
    return kept


def _set_init(export: Export, facts: frozenset[Atom]) -> frozenset[Atom]:
    """Set the initial values of ``export``'s problem to ``facts`` (the others false); the
    atoms whose value changed."""
    problem = export.problem
    changed = export.init ^ facts
    for atom in changed:
        args = [problem.object(export.names.pddl(a)) for a in atom.args]
        problem.set_initial_value(problem.fluent(atom.predicate)(*args), atom in facts)
    export.init = facts
    return changed
