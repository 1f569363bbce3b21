"""The placement sampler: a free, reachable spot on a surface for an object."""

from __future__ import annotations

import numpy as np

from domain.entities import WorldObject
from skills.context import SkillContext
from skills.geometry import fits_on, occupants, place_target

STEP = 0.05  # grid step [m]


def sample_spot(
    ctx: SkillContext, surface_id: str, obj: WorldObject, base: object = None
) -> tuple[float, float] | None:
    """A free spot (x, y) [m] on the surface, within reach of the robot's base pose, preferring
    spots near the middle of the reachable area; seeded by ``ctx.rng``. None if there is none."""
    surface = ctx.world.surface(surface_id)
    robot_base = ctx.world.robot(ctx.robot).pose
    if surface.station is not None and ctx.world.robot(ctx.robot).station != surface.station:
        robot_base = ctx.profile.model.base_at(ctx.world.station(surface.station).pose)
    shoulder = np.array(ctx.profile.shoulder(robot_base))
    spots: list[tuple[float, float, float]] = []
    for x in np.arange(STEP / 2, surface.size[0], STEP):
        for y in np.arange(STEP / 2, surface.size[1], STEP):
            if not fits_on(ctx.world, surface_id, obj, x, y):
                continue
            p = place_target(ctx.world, surface_id, obj, x, y).t
            if not ctx.profile.within_reach(robot_base, (float(p[0]), float(p[1]), float(p[2]))):
                continue
            if occupants(ctx.world, surface_id, obj, x, y, gap=0.03):
                continue
            d = float(np.linalg.norm(p[:2] - shoulder[:2]))
            spots.append((d + ctx.rng.uniform(0, 0.02), float(x), float(y)))
    if not spots:
        return None
    target = float(np.median([s[0] for s in spots]))
    best = min(spots, key=lambda s: abs(s[0] - target))
    return round(best[1], 3), round(best[2], 3)
