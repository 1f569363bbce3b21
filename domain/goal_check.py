"""Self-contradicting goals: clauses that can never hold together.

Two atoms conflict when they give one thing two places at once:

    on(o, s1)       and on(o, s2)          an object on two surfaces
    robot_at(r, a)  and robot_at(r, b)     a robot at two stations
    holding(r, o1)  and holding(r, o2)     a robot holding two objects
    holding(r1, o)  and holding(r2, o)     an object in two grippers
    holding(r, o)   and on(o, s)           an object both held and resting on a surface

Atoms (definite clauses, including each atom of a universal phrase) are checked pairwise; an
AnyOf contradicts the goal only when every one of its options conflicts with some atom.
"""

from __future__ import annotations

from collections.abc import Sequence

from domain.errors import GoalError
from domain.goal import AnyOf, Clause
from domain.predicates import Atom
from domain.world import World


def check_consistent(clauses: Sequence[Clause], world: World) -> None:
    """Raise :class:`GoalError` naming the first contradiction among ``clauses``."""
    atoms = [c for c in clauses if isinstance(c, Atom)]
    for i, later in enumerate(atoms):
        for earlier in atoms[:i]:
            why = conflict(earlier, later, world)
            if why is not None:
                raise GoalError(f"contradictory goal: {why}. Drop or change one of the two")
    for clause in clauses:
        if isinstance(clause, AnyOf):
            _check_any_of(clause, atoms, world)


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
    if pair == {"holding", "on"}:
        held, on = (a, b) if a.predicate == "holding" else (b, a)
        if held.args[1] == on.args[0]:
            return (
                f"{_name(world, on.args[0])} cannot be held by {_name(world, held.args[0])}"
                f" and on {_name(world, on.args[1])} at once"
            )
    return None


def _places(world: World, a: Atom, b: Atom) -> str:
    return " and ".join(_name(world, x.args[1]) for x in (a, b))


def _name(world: World, entity_id: str) -> str:
    for table in (world.objects, world.surfaces, world.stations, world.robots):
        if entity_id in table:
            label = table[entity_id].label
            return entity_id if label == entity_id else f"{entity_id} ({label})"
    return entity_id
