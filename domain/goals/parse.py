"""Operator goal text -> :class:`~domain.goals.goal.Goal`, with names resolved against a World.

Grammar (case, articles and punctuation do not matter; ``please`` is ignored)::

    goal     := clause { ("and" | "," | ";") clause }
    clause   := THING ["is" | "are"] ("on" | "onto" | "on top of" | "at" | "in" | "to") PLACE
              | ("put" | "place" | "set" | "lay" | "bring" | "move" | "take" | "carry"
                 | "deliver" | "transport" | "fetch" | "get" | "send" | "drive")
                THING ("to" | "onto" | "into" | "on to" | "on top of" | "on" | "at" | "in") PLACE
              | ("go" | "drive" | "navigate" | "travel" | "head" | "move" | "return")
                ["back"] "to" PLACE
              | ROBOT ["is" | "are"] ("holding" | "holds" | "grasping" | "has") ITEM
              | ("holding" | "hold" | "pick up" | "pick" | "grab" | "grasp") ITEM ["up"]
    THING    := noun phrase naming items or robots   (see domain/goal_slots.py)
    PLACE    := noun phrase naming surfaces or stations
    ROBOT, ITEM := noun phrases naming robots, items

The first clause form whose words fit is used. A name may contain a relation word ("crate on
wheels on table 2") or "and" ("nuts and bolts bin on table 2"): a clause splits at the first
relation word whose both sides resolve, and a part that does not read alone is read together
with the parts after it.

Meaning: an item THING gives ``on(item, surface)``; a station PLACE then means any surface worked
from it. A robot THING gives ``robot_at(robot, station)``; a surface PLACE then means the
station it is worked from. ``holding`` gives ``holding(robot, item)``. Where the robot is left
out (``holding box``, ``go to warehouse``) it is the ``robot`` argument, else the only robot,
else any robot. Several matches combine as domain/goal_slots.py describes.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from domain.errors import GoalError
from domain.goals.check import check_consistent
from domain.goals.forms import (
    CLEAR_VERBS,
    NOTHING,
    Part,
    addressed,
    assemble,
    clear_part,
    part_of,
    with_handler,
)
from domain.goals.goal import Goal
from domain.goals.limits import check_goal_text
from domain.goals.names import resolve
from domain.goals.slots import Slot, ambiguous, expand, implied_robot, place_slot, thing_slot
from domain.world.model import World

_TOKEN = re.compile(r"\w+(?:[.\-'’/]\w+)*")
_SEPARATOR = re.compile(r"[,;\n]")
_IS = "(?:(?:is|are) )?"
_MOVE_VERBS = "put|place|set|lay|bring|move|take|carry|deliver|transport|fetch|get|send|drive"
_GO_VERBS = "go|drive|navigate|travel|head|move|return"
_PICK_VERBS = "holding|hold|pick up|pick|grab|grasp"
_PREPOSITIONS = "to|onto|into|on to|on top of|on|at|in"

Builder = Callable[[str, str, World, str | None, str], Part]


@dataclass(frozen=True)
class _Form:
    """One accepted clause shape: a ``head`` (leading verbs) and, for two-part clauses, the
    ``relation`` words between the parts. ``build(first, second, world, robot, clause)``."""

    head: re.Pattern[str]
    relation: re.Pattern[str] | None
    build: Builder
    yields: bool = False  # when it fails, the later forms are tried ("empty rotor box on ...")


def parse_goal(text: str, world: World, robot: str | None = None) -> Goal:
    """Parse operator goal ``text`` against ``world``; ``robot`` (an id or label) is the robot
    the goal is for: it stands in for an implied robot and narrows the phrase "robot".

    Raises :class:`~domain.errors.GoalError` for an empty, unreadable, unresolvable, ambiguous
    or self-contradicting goal, and for one over the limits of domain/goal_limits.py.
    """
    check_goal_text(text, world)
    robot_id = _robot_argument(world, robot)
    parts = [
        p for part in _SEPARATOR.split(text) for p in _parse_part(_pieces(part), world, robot_id)
    ]
    goal = assemble(parts, text, world)
    if not goal.clauses and not goal.cleared:
        raise GoalError(f"empty goal: say what should be true. {_forms_help(world)}")
    check_consistent(goal, world)
    return goal


def split_clauses(text: str) -> list[str]:
    """The normalised clauses of ``text`` (split at 'and', commas, semicolons, line breaks):
    lower-case words separated by single spaces; punctuation inside a word (``box.1``,
    ``table-2``) is kept, around it dropped."""
    return [piece for part in _SEPARATOR.split(text) for piece in _pieces(part)]


def _pieces(part: str) -> list[str]:
    """The normalised pieces of ``part`` between the words 'and' (none empty)."""
    pieces: list[list[str]] = [[]]
    for token in _TOKEN.findall(part.lower()):
        if token == "and":
            pieces.append([])
        elif token != "please":
            pieces[-1].append(token)
    return [" ".join(p) for p in pieces if p]


def _parse_part(pieces: list[str], world: World, robot: str | None) -> list[Part]:
    """The clauses of pieces once joined by 'and'; a piece that does not read alone is read
    together with the pieces after it, else its own error is raised."""
    out: list[Part] = []
    start = 0
    while start < len(pieces):
        try:
            clauses = _parse_clause(pieces[start], world, robot, len(pieces) > 1)
            start += 1
        except GoalError as alone:
            start, clauses = _read_joined(pieces, start, world, robot, alone)
        out.append(clauses)
    return out


def _read_joined(
    pieces: list[str], start: int, world: World, robot: str | None, alone: GoalError
) -> tuple[int, Part]:
    for end in range(start + 2, len(pieces) + 1):
        try:
            return end, _parse_clause(" and ".join(pieces[start:end]), world, robot, False)
        except GoalError:
            continue
    raise alone


def _parse_clause(clause: str, world: World, robot: str | None, several: bool) -> Part:
    """The clauses of the first form that fits; a two-part clause splits at the first relation
    word whose both sides resolve ("box on wheels on table 2"), else reports the first split's
    error. ``several``: the clause is one of several joined by 'and' (for the hint). A clause
    that begins with a robot and a verb ("pr2: put ...", "the little helper brings ...") is
    read as said to that robot."""
    said = addressed(clause, world)
    if said is not None:
        who, rest = said
        return with_handler(_parse_clause(rest, world, who, several), who)
    errors: list[GoalError] = []
    for form in _FORMS:
        head = form.head.match(clause)
        rest = clause[head.end() :] if head else ""
        splits = _splits(rest, form.relation)
        if not splits:
            continue
        mine = len(errors)
        for first, second in splits:
            try:
                return form.build(first, second, world, robot, clause)
            except GoalError as e:
                errors.append(e)
        if not form.yields:
            raise errors[mine]
    if errors:
        raise errors[0]
    raise GoalError(f"cannot read {clause!r} as a goal. {_forms_help(world)}")


def _splits(rest: str, relation: re.Pattern[str] | None) -> list[tuple[str, str]]:
    """(before, after) at each occurrence of ``relation`` in ``rest``, left to right; for a
    one-part form, ``[(rest, "")]``; empty when the form does not fit."""
    if not rest:
        return []
    if relation is None:
        return [(rest, "")]
    out = []
    for m in relation.finditer(rest):
        before, after = rest[: m.start()], rest[m.end("words") + 1 :]
        if before and after:
            out.append((before, after))
    return out


def _placed(thing: str, place: str, world: World, robot: str | None, clause: str) -> Part:
    slot = thing_slot(thing, world, ("item", "robot"), robot)
    return _at(slot, place, world, clause)


def _go(place: str, _: str, world: World, robot: str | None, clause: str) -> Part:
    return _at(implied_robot(world, robot), place, world, clause)


def _holds(holder: str, item: str, world: World, robot: str | None, clause: str) -> Part:
    who = thing_slot(holder, world, ("robot",), robot)
    what = thing_slot(item, world, ("item",), robot)
    return part_of(what, expand("holding", who, what, clause))


def _hold(item: str, _: str, world: World, robot: str | None, clause: str) -> Part:
    what = thing_slot(item.removesuffix(" up"), world, ("item",), robot)
    return part_of(what, expand("holding", implied_robot(world, robot), what, clause))


def _at(thing: Slot, place: str, world: World, clause: str) -> Part:
    where = place_slot(place, world, thing.type)
    pred = "on" if thing.type == "item" else "robot_at"
    return part_of(thing, expand(pred, thing, where, clause))


def _clear(place: str, onto: str, world: World, robot: str | None, clause: str) -> Part:
    return clear_part(place, onto, world, clause)


def _head(verbs: str) -> re.Pattern[str]:
    return re.compile(rf"(?:{verbs}) " if verbs else "")


def _relation(words: str) -> re.Pattern[str]:
    return re.compile(rf"(?= (?P<words>{words}) )")


_FORMS: tuple[_Form, ...] = (
    _Form(_head(CLEAR_VERBS), _relation(_PREPOSITIONS), _clear, yields=True),
    _Form(_head(CLEAR_VERBS), None, _clear, yields=True),
    _Form(_head(NOTHING), None, _clear),
    _Form(_head(rf"(?:{_GO_VERBS}) (?:back )?to"), None, _go),
    _Form(_head(_MOVE_VERBS), _relation(_PREPOSITIONS), _placed),
    _Form(_head(_PICK_VERBS), None, _hold),
    _Form(_head(""), _relation(f"{_IS}(?:holding|holds|grasping|has)"), _holds),
    _Form(_head(""), _relation(f"{_IS}(?:on top of|onto|on|at|in|to)"), _placed),
    _Form(re.compile(r"(?=.+ (?:is |are )?(?:clear|empty|cleared|emptied)$)"), None, _clear),
)


def _robot_argument(world: World, robot: str | None) -> str | None:
    if robot is None:
        return None
    found = resolve(robot, world, ("robot",))
    if len(found.matches) > 1:
        raise ambiguous(robot, found.matches, found.tier == "prefix")
    return found.matches[0].id


def _forms_help(world: World) -> str:
    item = _first_label(world.objects, "box1")
    surface = _first_label(world.surfaces, "press table")
    station = _first_label(world.stations, "warehouse")
    robot = _first_label(world.robots, "little helper")
    return (
        "Write one or more clauses joined by 'and' or commas, each one of:\n"
        f"  <object> on <surface or station>       {item} on {surface}\n"
        f"  <robot> at <station>                   {robot} at {station}\n"
        f"  <robot> holding <object>               {robot} holding {item}\n"
        f"  holding <object>                       holding {item}   (the robot is implied)\n"
        f"  put/place <object> on <surface>        put the {item} on the {surface}\n"
        f"  bring/move/take/carry/deliver <object> to <surface or station>\n"
        f"                                         bring the {item} to the {station}\n"
        f"  go/drive to <station>                  go to {station}\n"
        f"  drive <robot> to <station>             drive {robot} to {station}\n"
        f"  clear <surface> [onto <surface>]       clear the {surface}   (or: nothing on ...)\n"
        f"  <object> and <object> on <place>       {item} and ... on the {surface}\n"
        f"  <count> <objects> on <place>           two boxes on the {surface}\n"
        f"  <object> on <place> or <place>         {item} on the {surface} or ...\n"
        f"  a box on ... and the other box on ...  (a different one)\n"
        f"  <robot>: <clause>                      {robot}: put the {item} on the {surface}\n"
        "Say 'a box' for any one box, 'all boxes' for each box, 'the box' only if there is one."
    )


def _first_label(table: Mapping[str, object], default: str) -> str:
    for key in sorted(table):
        return str(getattr(table[key], "label", key))
    return default
