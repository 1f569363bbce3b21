"""How many objects a surface holds: the counting behind capacity refusals and clearing.

A surface of size (L, W) holds at most ``floor(L / l) * floor(W / w)`` objects of footprint
(l, w), the better of the two orientations (a grid of that footprint; the placement sampler
puts objects side by side, not interlocked); a robot's platform holds
:data:`~domain.predicates.PLATFORM_CAPACITY`. Objects of different sizes share a surface by
fractions: each object of a kind the surface holds ``n`` of takes ``1 / n`` of it, and the
fractions on one surface add up to at most 1.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from domain.goals.goal import AnyOf, Clause, Goal, options_of
from domain.goals.refusal import Cause, Refusal
from domain.predicates import PLATFORM_CAPACITY
from domain.world.entities import Surface, WorldObject
from domain.world.model import World

_SLACK = 1e-9  # fractions that add up to 1 within rounding fit


def holds_at_most(surface: Surface, item: WorldObject) -> int:
    """The most objects of ``item``'s footprint that ``surface`` holds (0: it does not fit)."""
    if surface.carried_by is not None:
        return PLATFORM_CAPACITY if _fits(surface.size, item.size[:2]) else 0
    (length, width), (a, b) = surface.size, item.size[:2]
    grid = max(_grid(length, width, a, b), _grid(length, width, b, a))
    return grid


def _grid(length: float, width: float, a: float, b: float) -> int:
    if a <= 0 or b <= 0:
        return 0
    return math.floor(length / a + _SLACK) * math.floor(width / b + _SLACK)


def _fits(size: tuple[float, float], footprint: tuple[float, ...]) -> bool:
    (length, width), (a, b) = size, footprint[:2]
    return (a <= length and b <= width) or (b <= length and a <= width)


def occupancy(world: World, surface_id: str, items: Iterable[str]) -> float:
    """The fraction of ``surface_id`` the objects ``items`` take (over 1: they do not fit;
    ``inf`` when one of them does not fit at all)."""
    surface = world.surface(surface_id)
    total = 0.0
    for item in items:
        n = holds_at_most(surface, world.object(item))
        total += math.inf if n == 0 else 1.0 / n
    return total


def has_room(world: World, surface_id: str, items: Iterable[str]) -> bool:
    """Whether the objects ``items`` fit on ``surface_id`` together."""
    return occupancy(world, surface_id, items) <= 1.0 + _SLACK


def number_word(n: int) -> str:
    """'one', 'two', ... 'twelve', then digits."""
    words = "no one two three four five six seven eight nine ten eleven twelve".split()  # noqa: SIM905
    return words[n] if 0 <= n < len(words) else str(n)


def count_words(n: int) -> str:
    """'one object', 'two objects', '13 objects'."""
    return f"{number_word(n)} object" + ("" if n == 1 else "s")


def over_capacity(world: World, goal: Goal) -> Refusal | None:
    """The first surface the goal surely overfills, as a refusal: the clauses that each put an
    object on that one surface (a choice of objects counts its smallest), or None."""
    on: dict[str, list[tuple[Clause, WorldObject]]] = {}
    for clause in goal.clauses:
        options = [o for o in options_of(clause) if o.predicate == "on" and o.positive]
        places = {o.args[1] for o in options}
        if len(options) == len(options_of(clause)) and len(places) == 1:
            (place,) = places
            surface = world.surface(place)
            smallest = max(options, key=lambda o: holds_at_most(surface, world.object(o.args[0])))
            on.setdefault(place, []).append((clause, world.object(smallest.args[0])))
    for place, said in on.items():
        refusal = _overfilled(world, world.surface(place), said)
        if refusal is not None:
            return refusal
    return None


def _overfilled(
    world: World, surface: Surface, said: list[tuple[Clause, WorldObject]]
) -> Refusal | None:
    counts = [holds_at_most(surface, item) for _, item in said]
    if sum(math.inf if n == 0 else 1.0 / n for n in counts) <= 1.0 + _SLACK:
        return None
    clause = _said(said[-1][0])
    others = _roomy(world, surface, said[-1][1])
    elsewhere = f", e.g. on {', '.join(others[:3])}" if others else ""
    if 0 in counts:
        item = said[counts.index(0)][1]
        return Refusal(
            _said(said[counts.index(0)][0]),
            Cause.CAPACITY,
            f"{item.label} ({_cm(item.size[:2])}) does not fit on {surface.label}"
            f" ({_cm(surface.size)})",
            f"Put it on a larger surface{elsewhere}",
        )
    if len(set(counts)) == 1:
        reason = (
            f"{surface.label} holds {count_words(counts[0])} of that size; the goal puts"
            f" {number_word(len(said))} there"
        )
    else:
        listed = ", ".join(item.label for _, item in said)
        reason = f"{listed} do not fit on {surface.label} together"
    return Refusal(clause, Cause.CAPACITY, reason, f"Put some of them elsewhere{elsewhere}")


def _roomy(world: World, full: Surface, item: WorldObject) -> list[str]:
    return [
        s.label
        for s in sorted(world.surfaces.values(), key=lambda s: s.id)
        if s.id != full.id and s.carried_by is None and holds_at_most(s, item) > 0
    ]


def _said(clause: Clause) -> str:
    if isinstance(clause, AnyOf) and clause.phrase:
        return clause.phrase
    atoms = options_of(clause)
    return " or ".join(f"{a.args[0]} on {a.args[1]}" for a in atoms)


def _cm(size: tuple[float, ...]) -> str:
    return " x ".join(f"{100 * v:.0f}" for v in size[:2]) + " cm"
