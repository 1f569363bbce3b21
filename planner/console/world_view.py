"""The world model as the console draws it: a top-down map (floor, stations, surfaces,
obstacles, robots, objects in world x, y [m]) and the world table (every object and where the
robots believe it is)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from domain.world.entities import InGripper, Missing, OnSurface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose

Json = dict[str, Any]


def world_view(world: World, last_seen: Mapping[str, float] | None = None) -> Json:
    """The map and table of ``world`` (the robots' belief); ``last_seen``: object id -> the
    time [s since the epoch] a committed step last checked or moved it."""
    seen = last_seen or {}
    return {
        "name": world.name,
        "floor": list(world.floor),
        "stations": [_station(world, s) for s in sorted(world.stations)],
        "surfaces": [_surface(world, s) for s in sorted(world.surfaces)],
        "obstacles": [_obstacle(world, o) for o in sorted(world.obstacles)],
        "robots": [_robot(world, r) for r in sorted(world.robots)],
        "objects": [_object(world, world.objects[o], seen.get(o)) for o in sorted(world.objects)],
    }


def _xy(pose: Pose) -> list[float]:
    return [round(pose.position[0], 4), round(pose.position[1], 4)]


def _corners(pose: Pose, x0: float, y0: float, x1: float, y1: float) -> list[list[float]]:
    """The corners of the rectangle [x0, x1] x [y0, y1] of ``pose``'s frame, in the world."""
    points = ((x0, y0, 0.0), (x1, y0, 0.0), (x1, y1, 0.0), (x0, y1, 0.0))
    return [[round(float(v), 4) for v in pose.apply(p)[:2]] for p in points]


def _station(world: World, sid: str) -> Json:
    s = world.stations[sid]
    return {"id": s.id, "label": s.label, "xy": _xy(s.pose), "yaw": round(s.pose.yaw, 4)}


def _surface(world: World, sid: str) -> Json:
    s = world.surfaces[sid]
    corners = _corners(world.surface_pose(sid), 0.0, 0.0, s.size[0], s.size[1])
    return {
        "id": s.id,
        "label": s.label,
        "kind": s.kind,
        "corners": corners,
        "station": s.station,
        "carried_by": s.carried_by,
    }


def _obstacle(world: World, oid: str) -> Json:
    o = world.obstacles[oid]
    hx, hy = o.size[0] / 2, o.size[1] / 2
    return {"id": o.id, "label": o.label, "corners": _corners(o.pose, -hx, -hy, hx, hy)}


def _robot(world: World, rid: str) -> Json:
    r = world.robots[rid]
    held = world.held_by(rid)
    return {
        "id": r.id,
        "label": r.label,
        "model": r.model,
        "xy": _xy(r.pose),
        "yaw": round(r.pose.yaw, 4),
        "station": r.station,
        "holding": held.id if held else None,
    }


def _object(world: World, obj: WorldObject, last_seen: float | None) -> Json:
    pose = world.object_pose(obj.id)
    hx, hy = obj.size[0] / 2, obj.size[1] / 2
    return {
        "id": obj.id,
        "label": obj.label,
        "kind": obj.kind,
        "xy": _xy(pose),
        "corners": _corners(pose, -hx, -hy, hx, hy),
        "state": _state(obj),
        "where": where(obj),
        "last_seen": last_seen,
    }


def _state(obj: WorldObject) -> str:
    loc = obj.location
    if isinstance(loc, InGripper):
        return "held"
    return "missing" if isinstance(loc, Missing) else "on"


def where(obj: WorldObject) -> str:
    """Where the robots believe ``obj`` is, in words."""
    loc = obj.location
    if isinstance(loc, OnSurface):
        x, y = loc.local.position[0], loc.local.position[1]
        return f"on {loc.surface} at ({x:.2f}, {y:.2f})"
    if isinstance(loc, InGripper):
        return f"held by {loc.robot}"
    return f"missing (last known on {loc.surface})"
