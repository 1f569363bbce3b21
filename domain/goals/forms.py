"""The goal forms beyond one clause: what a clause adds to the goal besides its literals, and how
the parts of a goal text are put together into one :class:`~domain.goals.goal.Goal`.

- emptiness: ``clear X [onto Y]``, ``empty X``, ``nothing on X``, ``X is clear``: X is cleared;
  each object on X when the goal is said goes to Y if given, else to any surface that is not a
  robot's platform, not cleared and has room for it (domain/goals/capacity.py); the planner
  picks the cheapest (the nearest) and the plan's chosen options say where;
- a robot addressed: ``ROBOT: clause`` or ``ROBOT <verb>s ...`` ("the little helper brings box1
  to the press table"): the clause is read for that robot, and the objects it moves may be
  moved by that robot only;
- a count (``two boxes on table 2``): that many clauses, a ``distinct`` group;
- ``the other`` / ``another``: a clause about a thing that an earlier clause about the same kind
  of thing did not choose: the two join a ``distinct`` group.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from domain.errors import GoalError
from domain.goals.capacity import has_room
from domain.goals.goal import AnyOf, Clause, Goal, options_of
from domain.goals.names import find
from domain.goals.slots import Slot, place_slot, split_determiner
from domain.predicates import Atom
from domain.world.model import World

CLEAR_VERBS = "clear off|clean off|clean up|clear away|clear|empty|unload|free up"
NOTHING = "(?:nothing|no objects?|no boxes|no things) (?:(?:is|are|left|remains|stays) )?(?:on top of|on|at|in)"
_ADDRESS_VERBS = {
    **{v: v for v in ["put", "place", "set", "lay", "bring", "move", "take", "carry", "deliver", "transport", "fetch", "get", "send", "drive", "go", "navigate", "travel", "head", "return", "pick", "grab", "grasp", "hold", "clear", "empty", "unload"]},
    **{v + "s": v for v in ["put", "place", "set", "lay", "bring", "move", "take", "deliver", "transport", "get", "send", "drive", "navigate", "travel", "head", "return", "pick", "grab", "grasp", "hold", "clear", "unload"]},
    "carries": "carry", "fetches": "fetch", "goes": "go", "empties": "empty",
}  # fmt: skip
_MODALS = frozenset({"should", "must", "will", "can", "please", "shall", "to"})


@dataclass(frozen=True)
class Part:
    """What one clause of the text says: its literals, the surfaces it clears, the (object,
    robot) pairs it addresses, whether its clauses need pairwise different things (``group``,
    a count) and whether it is about "the other" thing (``other``)."""

    clauses: tuple[Clause, ...]
    cleared: tuple[str, ...] = ()
    handlers: tuple[tuple[str, str], ...] = ()
    group: bool = False
    other: bool = False


def part_of(slot: Slot, clauses: Sequence[Clause]) -> Part:
    """The part of clauses expanded from ``slot`` (a count groups them)."""
    return Part(tuple(clauses), group=slot.quantifier == "count", other=slot.other)


def addressed(clause: str, world: World) -> tuple[str, str] | None:
    """(robot id, the clause said to it) when ``clause`` begins with a robot's name and a verb
    ("pr2 put the box on table 2", "little helper brings box1 to ..."), else None."""
    tokens = clause.split()
    for i in range(1, len(tokens) - 1):
        verb, skip = tokens[i], i + 1
        if verb in _MODALS and tokens[skip] in _ADDRESS_VERBS:
            verb, skip = tokens[skip], skip + 1
        if verb not in _ADDRESS_VERBS:
            continue
        who = find(" ".join(tokens[:i]), world, ("robot",))
        if len(who.matches) == 1 and who.tier != "prefix":
            return who.matches[0].id, " ".join([_ADDRESS_VERBS[verb], *tokens[skip:]])
    return None


def with_handler(part: Part, robot: str) -> Part:
    """``part`` said to ``robot``: the objects it places are moved by that robot only."""
    items = {o.args[0] for c in part.clauses for o in options_of(c) if o.predicate == "on"}
    return replace(part, handlers=(*part.handlers, *((i, robot) for i in sorted(items))))


def clear_part(place: str, onto: str, world: World, clause: str) -> Part:
    """The part of 'clear PLACE [onto ONTO]' (PLACE may end in 'is clear', 'is empty')."""
    place = _strip_suffix(place)
    determiner, name = split_determiner(place)
    cleared = place_slot(name if determiner == "all" else place, world, "item").ids
    dest = _destinations(onto, cleared, world)
    clauses: list[Clause] = []
    for item in sorted(o.id for s in cleared for o in world.objects_on(s)):
        options = _with_room(world, item, dest) or dest
        atoms = tuple(Atom("on", (item, d)) for d in options)
        clauses.append(atoms[0] if len(atoms) == 1 else AnyOf(atoms, clause))
    return Part(tuple(clauses), cleared=tuple(cleared))


def _strip_suffix(place: str) -> str:
    for end in (" is clear", " are clear", " is empty", " are empty", " clear", " empty"):
        for tail in ("", "ed"):
            if place.endswith(end + tail):
                return place.removesuffix(end + tail)
    return place


def _destinations(onto: str, cleared: Sequence[str], world: World) -> tuple[str, ...]:
    if onto:
        dest = tuple(s for s in place_slot(onto, world, "item").ids if s not in cleared)
        if not dest:
            raise GoalError(
                f"contradictory goal: {onto!r} is the place being cleared; name another place"
            )
        return dest
    return tuple(
        s.id
        for s in sorted(world.surfaces.values(), key=lambda s: s.id)
        if s.carried_by is None and s.id not in cleared
    )


def _with_room(world: World, item: str, dest: Sequence[str]) -> tuple[str, ...]:
    here = {s: [o.id for o in world.objects_on(s)] for s in dest}
    return tuple(s for s in dest if has_room(world, s, [*here[s], item]))


def assemble(parts: Sequence[Part], text: str, world: World) -> Goal:
    """One goal from the parts of a text: clauses in order (repeats of a plain clause dropped),
    ``distinct`` groups from counts and "the other", options on cleared surfaces dropped."""
    clauses: list[Clause] = []
    groups: list[list[int]] = []
    for part in parts:
        mine = _add(clauses, part)
        if part.group and len(mine) > 1:
            groups.append(mine)
        if part.other:
            _join_other(clauses, groups, mine)
    cleared = tuple(dict.fromkeys(s for p in parts for s in p.cleared))
    handlers = tuple(dict.fromkeys(h for p in parts for h in p.handlers))
    _check_handlers(handlers, world)
    kept = tuple(_off_cleared(c, cleared, world) for c in clauses)
    return Goal(kept, text, tuple(tuple(g) for g in groups), cleared, handlers)


def _add(clauses: list[Clause], part: Part) -> list[int]:
    mine = []
    for clause in part.clauses:
        if clause in clauses and not (part.group or part.other):
            continue
        clauses.append(clause)
        mine.append(len(clauses) - 1)
    return mine


def _join_other(clauses: list[Clause], groups: list[list[int]], mine: list[int]) -> None:
    """Join the clauses of "the other ..." with the latest earlier clause about those things."""
    things = {o.args[0] for k in mine for o in options_of(clauses[k])}
    earlier = [
        k
        for k in range(min(mine, default=0))
        if things & {o.args[0] for o in options_of(clauses[k])}
    ]
    if not earlier:
        raise GoalError(
            "'the other' needs an earlier clause about the same kind of thing, e.g. 'a box on"
            " table 1 and the other box on table 2'"
        )
    for group in groups:
        if earlier[-1] in group:
            group.extend(mine)
            return
    groups.append([earlier[-1], *mine])


def _check_handlers(handlers: Sequence[tuple[str, str]], world: World) -> None:
    by_item: dict[str, str] = {}
    for item, robot in handlers:
        if by_item.setdefault(item, robot) != robot:
            raise GoalError(
                f"contradictory goal: {item} is addressed to both {by_item[item]} and {robot};"
                " say which robot moves it"
            )


def _off_cleared(clause: Clause, cleared: Sequence[str], world: World) -> Clause:
    """``clause`` without its options on cleared surfaces (none left: a contradiction)."""
    if not cleared:
        return clause
    kept = tuple(o for o in options_of(clause) if not _on_any(o, cleared))
    if not kept:
        where = options_of(clause)[0].args[1]
        said = clause.phrase if isinstance(clause, AnyOf) and clause.phrase else str(clause)
        raise GoalError(
            f"contradictory goal: {said!r} puts an object on {where}, which the goal clears."
            " Drop one of the two, or name another place"
        )
    if isinstance(clause, Atom) or len(kept) == len(clause.options):
        return clause
    return kept[0] if len(kept) == 1 else AnyOf(kept, clause.phrase)


def _on_any(atom: Atom, surfaces: Sequence[str]) -> bool:
    return atom.predicate == "on" and atom.positive and atom.args[1] in surfaces
