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


def count_words(n: int) -> str:
    """'one object', 'two objects', '13 objects'."""
    words = [
        "no",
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
    said = words[n] if 0 <= n < len(words) else str(n)
    return f"{said} object" + ("" if n == 1 else "s")
