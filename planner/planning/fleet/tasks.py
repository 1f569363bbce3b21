"""The transports a goal asks for: its "object on a station's surface" clauses not yet true.

An object may rest on a station's surface, or be held by a robot (in its gripper or on its
platform: a transport under way when a plan was cut short); the holder then finishes it.
"""

from __future__ import annotations

from dataclasses import dataclass

from domain.goals.goal import Goal
from domain.predicates import OFF_STATION, Atom
from domain.world.entities import InGripper, OnSurface
from domain.world.model import World


@dataclass(frozen=True)
class Task:
    """Carry ``obj`` from ``src_surface`` (worked from station ``src``) to ``dst_surface``
    (worked from ``dst``); ``clause``: the goal clause's index. ``holder``: the robot that holds
    the object (gripper or platform: ``src_surface`` is then its platform, or ""), standing at
    ``src`` (a station, or off every station)."""

    clause: int
    obj: str
    src: str
    dst: str
    src_surface: str
    dst_surface: str
    holder: str | None = None


def tasks(world: World, goal: Goal) -> list[Task]:
    """The goal's positive "object on surface" clauses not yet true whose object rests on a
    surface and whose two surfaces are worked from stations, in clause order."""
    out = []
    for k, c in enumerate(goal.clauses):
        if not isinstance(c, Atom) or c.predicate != "on" or not c.positive or c.holds(world):
            continue
        obj, dst = c.args
        loc = world.objects[obj].location if obj in world.objects else None
        b = world.surface(dst).station
        if b is None or loc is None:
            continue
        if isinstance(loc, InGripper):
            out.append(Task(k, obj, _at(world, loc.robot), b, "", dst, loc.robot))
        elif isinstance(loc, OnSurface):
            surface = world.surface(loc.surface)
            if surface.carried_by is not None:
                at = _at(world, surface.carried_by)
                out.append(Task(k, obj, at, b, surface.id, dst, surface.carried_by))
            elif surface.station is not None:
                out.append(Task(k, obj, surface.station, b, loc.surface, dst))
    return out


def _at(world: World, robot: str) -> str:
    return world.robot(robot).station or OFF_STATION


def only_tasks(world: World, goal: Goal, todo: list[Task]) -> bool:
    """Whether every clause of ``goal`` is one of ``todo`` or an atom true already."""
    mine = {t.clause for t in todo}
    return bool(todo) and all(
        k in mine or (isinstance(c, Atom) and c.holds(world)) for k, c in enumerate(goal.clauses)
    )
