"""Self-contradicting goals: clauses that can never hold together.

Two atoms conflict when they give one thing two places at once:

    on(o, s1)       and on(o, s2)          an object on two surfaces
    robot_at(r, a)  and robot_at(r, b)     a robot at two stations
    holding(r, o1)  and holding(r, o2)     a robot holding two objects
    holding(r1, o)  and holding(r2, o)     an object in two grippers
    holding(r, o)   and on(o, s)           an object both held and resting on a surface
    on(o1, p)       and on(o2, p)          two objects on one robot's platform (it holds one)
    robot_at(r1, a) and robot_at(r2, a)    two robots at one station (it holds one)

Atoms (definite clauses, including each atom of a universal phrase) are checked pairwise; an
AnyOf contradicts the goal only when every one of its options conflicts with some atom.

Clauses hold jointly in the final state, so existential clauses must be satisfiable by one
choice of options that conflict neither with each other nor with the atoms:
:func:`joint_choice` searches for one (a goal with none is unreachable in any world state).
"""

from __future__ import annotations

from collections.abc import Sequence

from domain.errors import GoalError
from domain.goals.goal import AnyOf, Clause, Goal, options_of
from domain.predicates import Atom
from domain.world.model import World


def check_consistent(goal: Goal | Sequence[Clause], world: World) -> None:
    """Raise :class:`GoalError` naming the first contradiction among a goal's clauses (and,
    for a :class:`Goal`, within its ``distinct`` groups)."""
    clauses = goal.clauses if isinstance(goal, Goal) else tuple(goal)
    atoms = [c for c in clauses if isinstance(c, Atom)]
    for i, later in enumerate(atoms):
        for earlier in atoms[:i]:
            why = conflict(earlier, later, world)
            if why is not None:
                raise GoalError(f"contradictory goal: {why}. Drop or change one of the two")
    for clause in clauses:
        if isinstance(clause, AnyOf):
            _check_any_of(clause, atoms, world)
    if isinstance(goal, Goal):
        for group in goal.distinct:
            _check_distinct(goal, group, atoms, world)


def _check_distinct(goal: Goal, group: Sequence[int], atoms: Sequence[Atom], world: World) -> None:
    """A count or "the other" that needs more different things than the options offer."""

    def free(o: Atom, k: int) -> bool:
        return all(a == goal.clauses[k] or conflict(a, o, world) is None for a in atoms)

    open_ = [tuple(o for o in options_of(goal.clauses[k]) if free(o, k)) for k in group]
    probe = Goal(tuple(AnyOf(o) for o in open_ if o), distinct=(tuple(range(len(open_))),))
    if all(open_) and probe.satisfied(lambda a: True):
        return
    things = sorted({o.args[0] for k in group for o in options_of(goal.clauses[k])})
    said = [c.phrase for k in group if isinstance(c := goal.clauses[k], AnyOf) and c.phrase]
    raise GoalError(
        f"contradictory goal: {' / '.join(dict.fromkeys(said)) or 'the goal'!r} needs"
        f" {len(group)} different objects among {', '.join(things)}, and the rest of the goal"
        " leaves fewer. Ask for fewer, or free one of them"
    )


def _check_any_of(clause: AnyOf, atoms: Sequence[Atom], world: World) -> None:
    reasons = []
    for option in clause.options:
        why = next((w for a in atoms if (w := conflict(a, option, world)) is not None), None)
        if why is None:
            return
        reasons.append(why)
    raise GoalError(
        f"contradictory goal: no way to make {clause.phrase or str(clause)!r} true with the rest"
        f" of the goal ({'; '.join(reasons)})"
    )


def joint_choice(
    clauses: Sequence[Clause], world: World, budget: int = 20000
) -> tuple[Atom, ...] | None:
    """One option per existential clause, pairwise free of conflicts with each other and with
    the atoms, or None if there is none. ``budget`` bounds the options tried; when it runs out
    the search gives up optimistically (returns the options tried so far padded by each clause's
    first option), so None always means no joint choice exists."""
    atoms = [c for c in clauses if isinstance(c, Atom)]
    open_ = [
        [o for o in c.options if all(conflict(a, o, world) is None for a in atoms)]
        for c in clauses
        if isinstance(c, AnyOf)
    ]
    open_.sort(key=len)  # fewest options first
    tried = [0]

    def extend(chosen: list[Atom], k: int) -> list[Atom] | None:
        if k == len(open_):
            return chosen
        for option in open_[k]:
            tried[0] += 1
            if tried[0] > budget:
                return chosen + [o[0] for o in open_[k:] if o]
            if all(conflict(c, option, world) is None for c in chosen):
                found = extend([*chosen, option], k + 1)
                if found is not None:
                    return found
        return None

    found = extend([], 0)
    return None if found is None else tuple(found)


def conflict(a: Atom, b: Atom, world: World) -> str | None:
    """Why atoms ``a`` and ``b`` cannot both hold, or None if they can."""
    if a == b or not (a.positive and b.positive):
        return None
    pair = {a.predicate, b.predicate}
    if pair == {"on"} and a.args[0] == b.args[0]:
        return f"{_name(world, a.args[0])} cannot be on {_places(world, a, b)} at once"
    if pair == {"robot_at"} and a.args[0] == b.args[0]:
        return f"{_name(world, a.args[0])} cannot be at {_places(world, a, b)} at once"
    if pair == {"holding"} and a.args[0] == b.args[0]:
        items = " and ".join(_name(world, x.args[1]) for x in (a, b))
        return f"{_name(world, a.args[0])} cannot hold both {items}"
    if pair == {"holding"} and a.args[1] == b.args[1]:
        robots = " and ".join(_name(world, x.args[0]) for x in (a, b))
        return f"{_name(world, a.args[1])} cannot be held by both {robots}"
    if pair == {"on"} and a.args[1] == b.args[1] and _is_platform(world, a.args[1]):
        return f"{_name(world, a.args[1])} holds one object, not {_places(world, a, b, 0)}"
    if pair == {"robot_at"} and a.args[1] == b.args[1]:
        return f"{_name(world, a.args[1])} holds one robot, not {_places(world, a, b, 0)}"
    if pair == {"holding", "on"}:
        held, on = (a, b) if a.predicate == "holding" else (b, a)
        if held.args[1] == on.args[0]:
            return (
                f"{_name(world, on.args[0])} cannot be held by {_name(world, held.args[0])}"
                f" and on {_name(world, on.args[1])} at once"
            )
    return None


def _places(world: World, a: Atom, b: Atom, arg: int = 1) -> str:
    return " and ".join(_name(world, x.args[arg]) for x in (a, b))


def _is_platform(world: World, surface: str) -> bool:
    return surface in world.surfaces and world.surfaces[surface].carried_by is not None


def _name(world: World, entity_id: str) -> str:
    for table in (world.objects, world.surfaces, world.stations, world.robots):
        if entity_id in table:
            label = table[entity_id].label
            return entity_id if label == entity_id else f"{entity_id} ({label})"
    return entity_id
