"""The argument slots of a goal clause: a noun phrase resolved to ids with a quantifier.

    noun phrase := [determiner] name
    determiner  := the                                   definite: must name exactly one
                 | a | an | any | some | one | either
                   | any of the | one of the             indefinite: any one of them
                 | all | all the | all of the | every | each | both
                                                         universal: each of them
                 | NUMBER | NUMBER of the                a count: that many different ones
                 | the other | another | other           indefinite, and not the one an
                                                         earlier clause chose
    name        := NAME | NAME "and" NAME ...            a collective subject: each of them
                 | NAME "or" NAME ...                    (places only) any one of them

NUMBER is a digit string or a number word up to twelve ("two boxes", "3 boxes").

A bare name (no determiner) that matches several entities is indefinite; a bare or ``the``
plural ("boxes", "the boxes") is universal. A place (where something goes) is never universal.
Abbreviations (prefix matches) must be unique whatever the determiner.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from domain.errors import GoalError
from domain.goals.goal import AnyOf, Clause
from domain.goals.names import (
    TYPE_WORDS,
    Named,
    Resolution,
    find,
    is_plural,
    resolve,
    type_words,
)
from domain.predicates import Atom, EntityType
from domain.world.model import World

Determiner = Literal["the", "a", "all", "other", "count", ""]
Quantifier = Literal["one", "any", "all", "count"]

NUMBERS = {
    w: n
    for n, w in enumerate(
        [
            "zero",
            "one",
            "two",
            "three",
            "four",
            "five",
            "six",
            "seven",
            "eight",
            "nine",
            "ten",
            "eleven",
            "twelve",
        ]
    )
}
"""Number words a count may be said in (digits work too)."""

_DETERMINERS: tuple[tuple[tuple[str, ...], Determiner], ...] = (
    (("the", "other"), "other"),
    (("another",), "other"),
    (("other",), "other"),
    (("all", "of", "the"), "all"),
    (("all", "the"), "all"),
    (("any", "of", "the"), "a"),
    (("one", "of", "the"), "a"),
    (("all",), "all"),
    (("every",), "all"),
    (("each",), "all"),
    (("both",), "all"),
    (("the",), "the"),
    (("a",), "a"),
    (("an",), "a"),
    (("any",), "a"),
    (("some",), "a"),
    (("either",), "a"),
)


@dataclass(frozen=True)
class Slot:
    """One argument of a clause: the ``ids`` it may be and how they combine.

    one: a single entity; any: any one of ``ids`` (existential); all: each of ``ids``;
    count: ``count`` different ones of ``ids``. ``other``: said "the other" (not the one an
    earlier clause chose).
    """

    phrase: str
    type: EntityType
    ids: tuple[str, ...]
    quantifier: Quantifier
    count: int = 0
    other: bool = False


def split_determiner(phrase: str) -> tuple[Determiner, str]:
    """('all', 'boxes') for 'all of the boxes'; ('', 'box') for 'box'; ('count', 'boxes')
    for 'two boxes' (see :func:`count_of`)."""
    said = phrase.split()
    if len(said) > 1 and count_of(phrase) is not None:
        skip = 3 if said[1:3] == ["of", "the"] and len(said) > 3 else 1
        return "count", " ".join(said[skip:])
    for lead, determiner in _DETERMINERS:
        if tuple(said[: len(lead)]) == lead and len(said) > len(lead):
            return determiner, " ".join(said[len(lead) :])
    return "", phrase


def count_of(phrase: str) -> int | None:
    """The number a phrase begins with ("two boxes" -> 2, "3 boxes" -> 3), or None."""
    first = phrase.split()[0] if phrase.split() else ""
    if first.isdigit():
        return int(first)
    return NUMBERS.get(first) if first != "one" else None


def thing_slot(phrase: str, world: World, types: tuple[EntityType, ...], robot: str | None) -> Slot:
    """The slot of a thing moved, held or standing somewhere (an item or a robot).

    ``robot`` (the robot the goal is for, if given) narrows a non-universal robot phrase that
    includes it ("robot", "the robot") to that robot. A phrase that names nothing as a whole
    but whose parts joined by 'and' each do is a collective subject: each of them.
    """
    determiner, name = split_determiner(phrase)
    if " and " in name and not find(name, world, types).matches:
        return _collective(phrase, world, types, robot)
    found = resolve(name, world, types)
    kind = _one_type(found)
    matches = found.matches
    if robot is not None and kind == "robot" and determiner != "all" and robot in found.ids:
        matches = tuple(m for m in matches if m.id == robot)
    if determiner == "count":
        return _counted(phrase, kind, tuple(m.id for m in matches), world)
    if determiner == "other":
        return Slot(phrase, kind, tuple(m.id for m in matches), "any", other=True)
    if len(matches) == 1:
        return Slot(phrase, kind, (matches[0].id,), "one")
    plural = is_plural(name, world, types) and determiner in ("the", "")
    if determiner == "all" or plural:
        return Slot(phrase, kind, tuple(m.id for m in matches), "all")
    if determiner == "the" or found.tier == "prefix":
        raise ambiguous(phrase, matches, found.tier == "prefix")
    return Slot(phrase, kind, tuple(m.id for m in matches), "any")


def _collective(
    phrase: str, world: World, types: tuple[EntityType, ...], robot: str | None
) -> Slot:
    """'box1 and box2': each part's slot, all of them together (a part may not be 'a box')."""
    parts = [thing_slot(p, world, types, robot) for p in phrase.split(" and ")]
    loose = [p.phrase for p in parts if p.quantifier not in ("one", "all")]
    if loose:
        raise GoalError(
            f"{phrase!r}: {loose[0]!r} names any one of several things inside a list joined by"
            " 'and'; name each thing, or write it as a clause of its own"
        )
    if len({p.type for p in parts}) > 1:
        raise GoalError(f"{phrase!r} mixes objects and robots; write a clause for each")
    ids = tuple(dict.fromkeys(i for p in parts for i in p.ids))
    return Slot(phrase, parts[0].type, ids, "all" if len(ids) > 1 else "one")


def _counted(phrase: str, kind: EntityType, ids: tuple[str, ...], world: World) -> Slot:
    n = count_of(phrase) or 0
    if n < 1:
        raise GoalError(f"{phrase!r}: a count must be at least one")
    if n > len(ids):
        listed = ", ".join(ids)
        raise GoalError(
            f"contradictory goal: {phrase!r} asks for {n}, but the world has {len(ids)}"
            f" ({listed}). Ask for at most {len(ids)}, or add objects to the scenario"
        )
    if n == len(ids):
        return Slot(phrase, kind, ids, "all" if n > 1 else "one")
    return Slot(phrase, kind, ids, "count", count=n)


def place_slot(phrase: str, world: World, thing: EntityType) -> Slot:
    """The slot of where a thing goes: surfaces for an item, stations for a robot.

    The phrase may name a surface or a station. For an item a station means any surface worked
    from it; for a robot a surface means the station it is worked from. Places joined by 'or'
    are a choice: any one of them.
    """
    determiner, name = split_determiner(phrase)
    if " or " in name and not find(name, world, ("surface", "station")).matches:
        parts = [place_slot(p, world, thing) for p in name.split(" or ")]
        ids = tuple(sorted({i for p in parts for i in p.ids}))
        return Slot(phrase, parts[0].type, ids, "one" if len(ids) == 1 else "any")
    if determiner == "all":
        raise GoalError(
            f"{phrase!r}: 'all', 'every', 'each' and 'both' may only quantify what is moved, held"
            " or standing, not where it goes; name one place, or say 'a table' for any of them"
        )
    found = resolve(name, world, ("surface", "station"))
    targets = {m: _targets(world, m, thing) for m in found.matches}
    distinct = set(targets.values())
    if len(distinct) > 1 and (determiner == "the" or found.tier == "prefix"):
        raise ambiguous(phrase, found.matches, found.tier == "prefix", each=False)
    ids = tuple(sorted(set().union(*distinct)))
    if not ids:
        raise _nowhere(phrase, found.matches, world, thing)
    kind: EntityType = "surface" if thing == "item" else "station"
    return Slot(phrase, kind, ids, "one" if len(ids) == 1 else "any")


def implied_robot(world: World, robot: str | None) -> Slot:
    """The robot of 'holding box' / 'go to X': the given one, the only one, or any of them."""
    if robot is not None:
        return Slot("", "robot", (robot,), "one")
    ids = tuple(sorted(world.robots))
    if not ids:
        raise GoalError("this goal needs a robot, but the world has none")
    return Slot("", "robot", ids, "one" if len(ids) == 1 else "any")


def expand(predicate: str, first: Slot, second: Slot, phrase: str) -> list[Clause]:
    """The clauses of ``predicate(first, second)``: one per choice of the universal slots, each
    an Atom, or an AnyOf over the product of the existential slots' choices; a counted first
    slot gives ``count`` such clauses (the caller makes them a ``distinct`` group)."""
    axes = [[(i,) for i in s.ids] if s.quantifier == "all" else [s.ids] for s in (first, second)]
    axes[0] = axes[0] * max(first.count, 1)
    out: list[Clause] = []
    for firsts, seconds in itertools.product(*axes):
        options = tuple(Atom(predicate, (a, b)) for a in firsts for b in seconds)
        out.append(options[0] if len(options) == 1 else AnyOf(options, phrase))
    return out


def ambiguous(
    phrase: str, matches: Sequence[Named], abbreviation: bool = False, each: bool = True
) -> GoalError:
    """The error for a phrase that must name one entity but names several; ``each``: whether
    to suggest the universal 'every ...' (not for places)."""
    listed = ", ".join(str(m) for m in matches)
    kinds = type_words(sorted({m.type for m in matches}), plural=True)
    if abbreviation:
        return GoalError(
            f"{phrase!r} is an abbreviation of {len(matches)} {kinds}: {listed}. Type more of"
            " the name, or its id"
        )
    bare = _bare(phrase)
    every = f", 'every {bare}' for each" if each else ""
    return GoalError(
        f"{phrase!r} is ambiguous: it names {len(matches)} {kinds}: {listed}. Name one of them"
        f" by id or label; or say 'a {bare}' for any one of them{every}"
    )


def _bare(phrase: str) -> str:
    return split_determiner(phrase)[1]


def _one_type(found: Resolution) -> EntityType:
    if len(found.types) > 1:
        listed = ", ".join(f"the {TYPE_WORDS[m.type]} {m}" for m in found.matches)
        raise GoalError(
            f"{found.phrase!r} is ambiguous: it names {listed}. Use an id or a full label"
        )
    return found.matches[0].type


def _targets(world: World, named: Named, thing: EntityType) -> frozenset[str]:
    """The surfaces (for an item) or stations (for a robot) a place match stands for; none
    for a station without surfaces, or for a robot's platform as a place to stand."""
    if thing == "item":
        if named.type == "surface":
            return frozenset({named.id})
        return frozenset(s.id for s in world.surfaces.values() if s.station == named.id)
    if named.type == "station":
        return frozenset({named.id})
    station = world.surface(named.id).station
    return frozenset() if station is None else frozenset({station})


def _nowhere(phrase: str, matches: Sequence[Named], world: World, thing: EntityType) -> GoalError:
    listed = ", ".join(str(m) for m in matches)
    if thing == "item":
        return GoalError(
            f"{phrase!r} names {listed}, where nothing can be put: no surface is worked from it."
            " Name a surface instead"
        )
    stations = ", ".join(repr(s.label) for s in world.stations.values())
    return GoalError(
        f"{phrase!r} names {listed}, carried by a robot: not a place to stand at. A robot stands"
        f" at a station, e.g. {stations}"
    )
