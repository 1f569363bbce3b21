"""Resolving the names an operator types to the world's entities.

A phrase names entities of the expected types (item, surface, station, robot) by their id, label
or kind. Robots are also named by their model and by the word ``robot``; stations by the word
``station``; a robot's platform by the robot's name and the platform's label ("little helper's
platform"). Both the phrase and the names are normalised first: lower case; punctuation, ``_``,
``-`` and ``.`` separate words (``box.1`` = ``box 1`` = ``box_1``); articles and a possessive
``'s`` are dropped; simple plurals fold to the singular (boxes -> box, assemblies -> assembly).

Matching tiers, best first; the best tier with any match wins and all its matches are returned:

    exact    the phrase's words are a name's words, or are them with the spaces removed
             ("box 1" = "box1"); a kind or the word "robot" names every entity of that kind
    subset   every word of the phrase is a word of one name ("press table" -> "rotor press table")
    prefix   every word of the phrase begins a word of one name ("rot" -> "rotor press table");
             numbers never abbreviate ("table 1" does not match "table 10")
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal, TypeVar

from domain.errors import GoalError, closest
from domain.predicates import ENTITY_TYPES, EntityType
from domain.world.entities import Surface
from domain.world.model import World

Tier = Literal["exact", "subset", "prefix"]
TIERS: tuple[Tier, ...] = ("exact", "subset", "prefix")

TYPE_WORDS: dict[EntityType, str] = {
    "item": "object",
    "surface": "surface",
    "station": "station",
    "robot": "robot",
}
ARTICLES = frozenset({"the", "a", "an"})
_V = TypeVar("_V")
_KNOWN_SHOWN = 12  # how many known names an error message lists at most


@dataclass(frozen=True)
class Named:
    """A world entity as names see it: its type, id, label and every name it answers to."""

    type: EntityType
    id: str
    label: str
    names: tuple[str, ...]

    def __str__(self) -> str:
        return self.id if self.label == self.id else f"{self.id} ({self.label})"


@dataclass(frozen=True)
class Resolution:
    """What a phrase names: ``matches`` (sorted by id) of the best ``tier``; empty if none."""

    phrase: str
    tier: Tier | None
    matches: tuple[Named, ...]

    @property
    def ids(self) -> tuple[str, ...]:
        return tuple(m.id for m in self.matches)

    @property
    def types(self) -> frozenset[EntityType]:
        return frozenset(m.type for m in self.matches)


def words(text: str) -> tuple[str, ...]:
    """The normalised words of ``text``: lower case, split at punctuation, articles dropped."""
    text = re.sub(r"['’]s\b", "", text.lower())
    return tuple(w for w in re.split(r"[\W_]+", text) if w and w not in ARTICLES)


def singular(word: str) -> str:
    """A simple singular of an English plural: boxes -> box, trays -> tray, glass -> glass."""
    if len(word) > 4 and word.endswith("ies"):
        return word[:-3] + "y"
    if word.endswith(("sses", "xes", "zes", "ches", "shes")):
        return word[:-2]
    if len(word) > 3 and word.endswith("s") and not word.endswith(("ss", "us", "is")):
        return word[:-1]
    return word


def entities(world: World, types: Iterable[EntityType]) -> list[Named]:
    """Every entity of the given types, as :class:`Named`, in the order of ``types``, then id."""
    out: list[Named] = []
    for t in dict.fromkeys(types):
        out.extend(_of_type(world, t))
    return out


def _of_type(world: World, t: EntityType) -> list[Named]:
    if t == "item":
        return [Named(t, o.id, o.label, (o.id, o.label, o.kind)) for o in _by_id(world.objects)]
    if t == "surface":
        return [Named(t, s.id, s.label, _surface_names(world, s)) for s in _by_id(world.surfaces)]
    if t == "station":
        return [Named(t, s.id, s.label, (s.id, s.label, "station")) for s in _by_id(world.stations)]
    robots = _by_id(world.robots)
    return [Named(t, r.id, r.label, (r.id, r.label, r.model, "robot")) for r in robots]


def _surface_names(world: World, surface: Surface) -> tuple[str, ...]:
    names = (surface.id, surface.label, surface.kind)
    carrier = world.robots.get(surface.carried_by or "")
    if carrier is None:
        return names
    return (*names, f"{carrier.label} {surface.label}", f"{carrier.id} {surface.label}")


def _by_id(table: dict[str, _V]) -> list[_V]:
    return [table[k] for k in sorted(table)]


def tier_of(phrase: tuple[str, ...], name: tuple[str, ...]) -> Tier | None:
    """How well the normalised ``phrase`` words match one name's words, or None."""
    if not phrase or not name:
        return None
    p = tuple(singular(w) for w in phrase)
    n = tuple(singular(w) for w in name)
    if p == n or "".join(phrase) == "".join(name):
        return "exact"
    if set(p) <= set(n):
        return "subset"
    if all(any(_abbreviates(pw, nw) for nw in name) for pw in phrase):
        return "prefix"
    return None


def _abbreviates(short: str, word: str) -> bool:
    return word == short or (not short.isdigit() and word.startswith(short))


def find(phrase: str, world: World, types: Iterable[EntityType]) -> Resolution:
    """The entities of ``types`` that ``phrase`` names, best tier only (maybe none)."""
    said = words(phrase)
    found: dict[Tier, list[Named]] = {t: [] for t in TIERS}
    for entity in entities(world, types):
        tiers = [tier_of(said, words(n)) for n in entity.names]
        best = min((TIERS.index(t) for t in tiers if t is not None), default=None)
        if best is not None:
            found[TIERS[best]].append(entity)
    for tier in TIERS:
        if found[tier]:
            return Resolution(phrase, tier, tuple(sorted(found[tier], key=lambda e: e.id)))
    return Resolution(phrase, None, ())


def resolve(phrase: str, world: World, types: Iterable[EntityType]) -> Resolution:
    """Like :func:`find`, but a phrase that names nothing raises :class:`GoalError` (with the
    closest names and the known ones)."""
    wanted = tuple(types)
    found = find(phrase, world, wanted)
    if not found.matches:
        raise unknown_name(phrase, world, wanted)
    return found


def is_plural(phrase: str, world: World, types: Iterable[EntityType]) -> bool:
    """Whether the phrase's last word is a plural that no name of ``types`` spells as such."""
    said = words(phrase)
    if not said or singular(said[-1]) == said[-1]:
        return False
    spelled = {w for e in entities(world, types) for n in e.names for w in words(n)}
    return said[-1] not in spelled


def type_words(types: Iterable[EntityType], plural: bool = False) -> str:
    """'object or robot' for ('item', 'robot'); 'objects or robots' if ``plural``."""
    return " or ".join(TYPE_WORDS[t] + ("s" if plural else "") for t in types)


def unknown_name(phrase: str, world: World, types: tuple[EntityType, ...]) -> GoalError:
    """The error for a phrase that names no entity of ``types``."""
    pool = entities(world, types)
    what = type_words(types)
    message = f"no {what} is called {phrase!r}."
    others = find(phrase, world, [t for t in ENTITY_TYPES if t not in types])
    if others.matches:
        named = ", ".join(f"the {TYPE_WORDS[m.type]} {m}" for m in others.matches[:3])
        message += f" {phrase!r} names {named}, which is not a {what} here."
    by_lower = {n.lower(): n for e in pool for n in (e.id, e.label)}
    hint = closest(" ".join(words(phrase)) or phrase.lower(), sorted(by_lower))
    if hint:
        message += f" Did you mean {', '.join(repr(by_lower[h]) for h in hint)}?"
    known = ", ".join(str(e) for e in pool[:_KNOWN_SHOWN])
    more = f" and {len(pool) - _KNOWN_SHOWN} more" if len(pool) > _KNOWN_SHOWN else ""
    message += f" Known {type_words(types, plural=True)}: {known or 'none'}{more}."
    return GoalError(message)
