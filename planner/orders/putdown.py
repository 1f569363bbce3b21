"""Objects of cancelled orders put down: a robot that holds an object for an order cancelled
while it ran puts it on the station surface nearest to it that has room (not the cancelled
destination), once its running step ends."""

from __future__ import annotations

import logging
from collections.abc import Collection

from domain.goals.goal import Goal
from domain.predicates import Atom
from domain.world.model import World
from planner.orders.goals import holder_of, places, put_down_place, things

log = logging.getLogger(__name__)


class PutDowns:
    def __init__(self) -> None:
        self.clauses: dict[str, tuple[str, Atom]] = {}  # object -> (cancelled order, clause)
        self._waiting: dict[str, Goal] = {}  # cancelled while running: their goals, until then

    def __bool__(self) -> bool:
        return bool(self.clauses or self._waiting)

    def later(self, oid: str, goal: Goal) -> None:
        """The order ``oid`` was cancelled while running: once the running steps end, an
        object a robot holds for it is put down (:meth:`now`)."""
        self._waiting[oid] = goal

    def goals(self) -> list[Atom]:
        """The put-downs still to plan, as goal clauses."""
        return [c for _, c in self.clauses.values()]

    def prune(self, world: World) -> None:
        """Forget the put-downs that hold in ``world``."""
        for obj, (_, clause) in list(self.clauses.items()):
            if clause.holds(world):
                del self.clauses[obj]

    def clear(self) -> None:
        self.clauses.clear()

    def due(self) -> list[str]:
        """The cancelled orders whose objects are to be put down now."""
        return list(self._waiting)

    def now(self, oid: str, world: World, needed: Collection[str]) -> list[str]:
        """Put-downs for what robots hold for the cancelled order ``oid`` (not an object in
        ``needed`` by an order in hand); each as "OBJECT on the SURFACE" (labels)."""
        goal = self._waiting.pop(oid, None)
        if goal is None:
            return []
        said = []
        for obj in sorted(things(goal)):
            robot = holder_of(world, obj) if obj in world.objects else None
            if robot is None or obj in needed:
                continue
            surface = put_down_place(world, obj, robot, places(goal))
            if surface is None:
                log.warning("order %s: no surface has room for %s; %s keeps it", oid, obj, robot)
                continue
            self.clauses[obj] = (oid, Atom("on", (obj, surface)))
            said.append(f"{world.objects[obj].label} on the {world.surfaces[surface].label}")
        return said
