"""The transports a goal asks for: its "object on a station's surface" clauses not yet true."""

from __future__ import annotations

from dataclasses import dataclass

from domain.goals.goal import Goal
from domain.predicates import Atom
from domain.world.entities import OnSurface
from domain.world.model import World


@dataclass(frozen=True)
class Task:
    """Carry ``obj`` from ``src_surface`` (worked from station ``src``) to ``dst_surface``
    (worked from ``dst``); ``clause``: the goal clause's index."""

    clause: int
    obj: str
    src: str
    dst: str
    src_surface: str
    dst_surface: str


def tasks(world: World, goal: Goal) -> list[Task]:
    """The goal's positive "object on surface" clauses not yet true whose object rests on a
    surface and whose two surfaces are worked from stations, in clause order."""
    out = []
    for k, c in enumerate(goal.clauses):
        if not isinstance(c, Atom) or c.predicate != "on" or not c.positive or c.holds(world):
            continue
        obj, dst = c.args
        loc = world.objects[obj].location if obj in world.objects else None
        if not isinstance(loc, OnSurface):
            continue
        a, b = world.surface(loc.surface).station, world.surface(dst).station
        if a is not None and b is not None:
            out.append(Task(k, obj, a, b, loc.surface, dst))
    return out


def only_tasks(world: World, goal: Goal, todo: list[Task]) -> bool:
    """Whether every clause of ``goal`` is one of ``todo`` or an atom true already."""
    mine = {t.clause for t in todo}
    return bool(todo) and all(
        k in mine or (isinstance(c, Atom) and c.holds(world)) for k, c in enumerate(goal.clauses)
    )
