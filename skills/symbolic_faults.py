"""What each fault does to the ground truth of the symbolic backend (a person moving things, a
slipping grasp, a blocked aisle). Each function decides the change (a :class:`~skills.faults.Change`)
without making it, or returns None if the fault could not apply here (it then stays armed);
:func:`apply` makes it, when the fired fault is on record (and again on a resume)."""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Mapping
from typing import Any

from domain.world.entities import OnSurface
from domain.world.model import World
from skills.faults import Change, Disturbance, Spot
from skills.geometry import occupants

DISPLACEMENT = (0.05, 0.12)  # how far object_displaced moves an object [m]


def free_spot(
    truth: World, rng: random.Random, obj_id: str, surface_id: str, near: tuple[float, ...] = ()
) -> tuple[float, float] | None:
    """A random free spot for the object on the surface; when ``near`` (x, y) is given, one
    5-12 cm away from it (a nudge)."""
    s, obj = truth.surface(surface_id), truth.object(obj_id)
    half = max(obj.size[:2]) / 2
    for _ in range(200):
        if near:
            r, a = rng.uniform(*DISPLACEMENT), rng.uniform(-math.pi, math.pi)
            x, y = near[0] + r * math.cos(a), near[1] + r * math.sin(a)
        else:
            x, y = rng.uniform(0, s.size[0]), rng.uniform(0, s.size[1])
        if s.contains(x, y, margin=half) and not occupants(truth, surface_id, obj, x, y, gap=0.02):
            return round(x, 3), round(y, 3)
    return None


def object_displaced(truth: World, rng: random.Random, b: Mapping[str, Any]) -> Change | None:
    obj_id = b["object"]
    loc = truth.object(obj_id).location if obj_id in truth.objects else None
    if not isinstance(loc, OnSurface):
        return None
    spot = free_spot(truth, rng, obj_id, loc.surface, loc.local.position[:2])
    if spot is None:
        return None
    put = Spot(loc.surface, spot[0], spot[1], round(rng.uniform(-0.3, 0.3), 4))
    return Change(obj_id, put, f"{obj_id} displaced on {loc.surface} to {spot}")


def object_moved(truth: World, rng: random.Random, b: Mapping[str, Any]) -> Change | None:
    obj_id = b["object"]
    loc = truth.object(obj_id).location if obj_id in truth.objects else None
    if not isinstance(loc, OnSurface):
        return None
    here = truth.surface(loc.surface).station
    others = sorted(s.id for s in truth.surfaces.values() if s.station not in (None, here))
    rng.shuffle(others)
    for surface in others:
        spot = free_spot(truth, rng, obj_id, surface)
        if spot is not None:
            put = Spot(surface, spot[0], spot[1], 0.0)
            return Change(obj_id, put, f"{obj_id} moved from {loc.surface} to {surface} at {spot}")
    return None


def object_removed(truth: World, rng: random.Random, b: Mapping[str, Any]) -> Change | None:
    obj_id = b["object"]
    if obj_id not in truth.objects:
        return None
    return Change(obj_id, None, f"{obj_id} was taken out of the factory")


def place_occupied(truth: World, rng: random.Random, b: Mapping[str, Any]) -> Change | None:
    """Another resting object is put where the place is about to go."""
    spot = Spot(b["surface"], float(b["x"]), float(b["y"]))
    movable = sorted(
        o.id
        for o in truth.objects.values()
        if isinstance(o.location, OnSurface) and o.id != b["object"]
    )
    for other in movable:
        what = f"{other} put on {b['surface']} at {(spot.x, spot.y)}, where {b['object']} was to go"
        return Change(other, spot, what)
    return None


def apply(truth: World, d: Disturbance) -> None:
    """Make the change of a lasting disturbance in the ground truth (an object gone since is
    left alone)."""
    if d.object is None or d.object not in truth.objects:
        return
    if d.removes:
        truth.remove_object(d.object)
    elif d.put is not None:
        truth.put_on_at(d.object, d.put.surface, d.put.x, d.put.y, d.put.yaw)


FaultFn = Callable[[World, random.Random, Mapping[str, Any]], Change | None]
BEFORE: dict[str, FaultFn] = {
    "object_displaced": object_displaced,
    "object_moved": object_moved,
    "object_removed": object_removed,
    "place_occupied": place_occupied,
}
