"""Seeded perturbations of a world for reliability trials: object poses and masses."""

from __future__ import annotations

import math
import random
from dataclasses import replace

from domain.world.entities import OnSurface
from domain.world.model import World
from domain.world.pose import Pose


def _overlaps(world: World, obj_id: str, x: float, y: float, clearance: float) -> bool:
    """Whether a spot is too close to an already placed object of the same surface."""
    obj = world.object(obj_id)
    loc = obj.location
    assert isinstance(loc, OnSurface)
    for other in world.objects_on(loc.surface):
        if other.id == obj_id or not isinstance(other.location, OnSurface):
            continue
        ox, oy = other.location.local.position[:2]
        need = (math.hypot(*obj.size[:2]) + math.hypot(*other.size[:2])) / 2 + clearance
        if math.hypot(x - ox, y - oy) < need:
            return True
    return False


def perturb(
    world: World,
    seed: int,
    *,
    position: float = 0.05,
    yaw_deg: float = 15.0,
    mass: tuple[float, float] = (0.3, 1.5),
    clearance: float = 0.02,
) -> World:
    """A copy of ``world`` with every resting object moved by up to ±``position`` [m] in x and y
    and turned by up to ±``yaw_deg``, and its mass drawn from ``mass`` [kg]; spots stay on the
    surface and clear of the other objects (a draw that is not is tried again, up to 50 times)."""
    rng = random.Random(seed)
    out = world.copy()
    for obj in sorted(out.objects.values(), key=lambda o: o.id):
        out.objects[obj.id] = replace(obj, mass=round(rng.uniform(*mass), 3))
        loc = obj.location
        if not isinstance(loc, OnSurface):
            continue
        surface = out.surface(loc.surface)
        x0, y0 = loc.local.position[:2]
        half = math.hypot(*obj.size[:2]) / 2
        for _ in range(50):
            x, y = x0 + rng.uniform(-position, position), y0 + rng.uniform(-position, position)
            if surface.contains(x, y, margin=half) and not _overlaps(out, obj.id, x, y, clearance):
                yaw = loc.local.yaw + math.radians(rng.uniform(-yaw_deg, yaw_deg))
                out.put_on(obj.id, surface.id, Pose.from_xyz_yaw(x, y, loc.local.position[2], yaw))
                break
    return out
