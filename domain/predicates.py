"""The symbols skills and goals speak in: predicates over world entities.

One declaration, two uses: each :class:`Predicate` becomes a unified-planning fluent (PDDL export)
and is evaluated on a :class:`~domain.world.model.World` at run time.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

from domain.world.entities import InGripper, OnSurface
from domain.world.model import World

EntityType = Literal["robot", "station", "surface", "item"]
ENTITY_TYPES: tuple[EntityType, ...] = ("robot", "station", "surface", "item")

Evaluator = Callable[[World, Sequence[str]], bool]

PLATFORM_CAPACITY = 1
"""Objects a robot's platform carries at once (a modelling choice: the paper carries one box)."""

OFF_STATION = "off_station"
"""Where a robot that stands at no station is, symbolically (a reserved station id)."""


def _robot_at(w: World, a: Sequence[str]) -> bool:
    return (w.robot(a[0]).station or OFF_STATION) == a[1]


def _on(w: World, a: Sequence[str]) -> bool:
    loc = w.objects[a[0]].location if a[0] in w.objects else None
    return isinstance(loc, OnSurface) and loc.surface == a[1]


def _holding(w: World, a: Sequence[str]) -> bool:
    loc = w.objects[a[1]].location if a[1] in w.objects else None
    return isinstance(loc, InGripper) and loc.robot == a[0]


def _gripper_empty(w: World, a: Sequence[str]) -> bool:
    return w.held_by(a[0]) is None


def _platform_free(w: World, a: Sequence[str]) -> bool:
    s = w.surface(a[0])
    return s.carried_by is not None and len(w.objects_on(s.id)) < PLATFORM_CAPACITY


def _station_free(w: World, a: Sequence[str]) -> bool:
    return a[0] == OFF_STATION or all(r.station != a[0] for r in w.robots.values())


def _parking(w: World, a: Sequence[str]) -> bool:
    return a[0] == OFF_STATION


def _station_known(w: World, a: Sequence[str]) -> bool:
    return a[0] in w.stations


def _may_reach(w: World, a: Sequence[str]) -> bool:
    return (a[0], a[1]) not in w.out_of_reach


def _may_place(w: World, a: Sequence[str]) -> bool:
    return (a[0], a[1]) not in w.cannot_place


def _surface_at(w: World, a: Sequence[str]) -> bool:
    return w.surface(a[0]).station == a[1]


def _carries(w: World, a: Sequence[str]) -> bool:
    return w.surface(a[1]).carried_by == a[0]


def _drives_holding(w: World, a: Sequence[str]) -> bool:
    return w.robot(a[0]).capabilities.may_drive_holding


def _drives_empty_only(w: World, a: Sequence[str]) -> bool:
    return not w.robot(a[0]).capabilities.may_drive_holding


@dataclass(frozen=True)
class Predicate:
    """A named relation over typed entities. ``static``: never changed by a skill."""

    name: str
    params: tuple[EntityType, ...]
    evaluate: Evaluator
    static: bool = False
    doc: str = ""


PREDICATES: dict[str, Predicate] = {
    p.name: p
    for p in (
        Predicate(
            "robot_at", ("robot", "station"), _robot_at, doc="the robot stands at the station"
        ),
        Predicate("on", ("item", "surface"), _on, doc="the object rests on the surface"),
        Predicate(
            "holding", ("robot", "item"), _holding, doc="the object is in the robot's gripper"
        ),
        Predicate("gripper_empty", ("robot",), _gripper_empty, doc="the robot's gripper is empty"),
        Predicate("platform_free", ("surface",), _platform_free, doc="a platform with room"),
        Predicate("station_free", ("station",), _station_free, doc="no robot stands there"),
        Predicate("station_known", ("station",), _station_known, True, "a station of the map"),
        Predicate("parking", ("station",), _parking, True, "off every station: a parking place"),
        Predicate("may_reach", ("robot", "item"), _may_reach, True, "not found out of its reach"),
        Predicate("may_place", ("robot", "surface"), _may_place, True, "a spot within its reach"),
        Predicate("surface_at", ("surface", "station"), _surface_at, True, "worked from station"),
        Predicate("carries", ("robot", "surface"), _carries, True, "the surface is its platform"),
        Predicate("drives_holding", ("robot",), _drives_holding, True, "may drive holding"),
        Predicate("drives_empty_only", ("robot",), _drives_empty_only, True, "drives empty only"),
    )
}


@dataclass(frozen=True)
class Atom:
    """A ground literal over world ids, e.g. ``on(box1, rotor_press_table)``."""

    predicate: str
    args: tuple[str, ...]
    positive: bool = True

    def holds(self, world: World) -> bool:
        return PREDICATES[self.predicate].evaluate(world, self.args) == self.positive

    def __str__(self) -> str:
        s = f"{self.predicate}({', '.join(self.args)})"
        return s if self.positive else f"not {s}"
